// RunLocalCluster: start the learner, wait for its endpoints.json, start the relay (with
// --relay) and the workers, watch.
#include "tools/local_launcher.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <thread>

#include "common/app/status_client.h"
#include "common/base/child_process.h"

namespace dronerl {
namespace {

std::atomic<int> g_signal{0};
extern "C" void OnLauncherSignal(int signal) {
  g_signal.store(signal);
}

std::string ThisProgramDir() {
  std::error_code error;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::string(".") : exe.parent_path().string();
}

std::string DefaultRunDir() {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof(stamp), "%Y%m%d-%H%M%S", std::gmtime(&now));
  return std::string("runs/") + stamp;
}

}  // namespace

int RunLocalCluster(const LocalLaunchOptions& options) {
  const std::string bin = options.bin_dir.empty() ? ThisProgramDir() : options.bin_dir;
  const std::string run_dir = options.run_dir.empty() ? DefaultRunDir() : options.run_dir;
  std::filesystem::create_directories(run_dir);
  std::filesystem::remove(run_dir + "/endpoints.json");  // a stale one names a dead learner

  std::vector<std::string> learner_args = {bin + "/dronerl-learner", "--config",
                                           options.config_path, "--run-dir", run_dir};
  for (const auto& s : options.sets) learner_args.insert(learner_args.end(), {"--set", s});
  // The first iteration waits for every worker, so a local run uses all of them from the start.
  learner_args.insert(learner_args.end(),
                      {"--set", "cluster.min_workers=" + std::to_string(options.workers)});
  if (options.resume) learner_args.push_back("--resume");

  g_signal.store(0);
  auto previous_int = std::signal(SIGINT, OnLauncherSignal);
  auto previous_term = std::signal(SIGTERM, OnLauncherSignal);
  struct RestoreHandlers {
    decltype(previous_int) i, t;
    ~RestoreHandlers() {
      std::signal(SIGINT, i);
      std::signal(SIGTERM, t);
    }
  } restore{previous_int, previous_term};

  ChildProcess learner(learner_args);
  std::string control;
  for (int waited = 0; control.empty(); waited += 20) {
    std::string error;
    control = EndpointFromRunDir(run_dir, "control", &error);
    if (!control.empty()) break;
    if (!learner.running()) {
      const int code = learner.Wait(0).value_or(1);
      spdlog::error("the learner exited with code {} before it listened", code);
      return code == 0 ? 1 : code;
    }
    if (g_signal.load() || waited > 120000) {
      learner.Stop(5000);
      spdlog::error("the learner did not start listening");
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  ChildProcess relay;  // started only with options.relay
  std::string relay_endpoint;
  if (options.relay) {
    std::string error;
    const std::string learner_weights = EndpointFromRunDir(run_dir, "weights", &error);
    const std::string endpoint_file = run_dir + "/relay.endpoint";
    std::filesystem::remove(endpoint_file);  // a stale one names a dead relay
    relay = ChildProcess({bin + "/dronerl-relay", "--learner-weights", learner_weights,
                          "--bind-host", "127.0.0.1", "--endpoint-file", endpoint_file},
                         run_dir + "/relay.log");
    for (int waited = 0; relay_endpoint.empty(); waited += 20) {
      std::ifstream(endpoint_file) >> relay_endpoint;
      if (!relay_endpoint.empty()) break;
      if (!relay.running() || g_signal.load() || waited > 30000) {
        spdlog::error("the relay did not start (log: {}/relay.log)", run_dir);
        learner.Stop(5000);
        return 1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }

  std::vector<ChildProcess> workers;
  for (int i = 0; i < options.workers; ++i) {
    std::vector<std::string> args = {bin + "/dronerl-worker", "--learner", control, "--role",
                                     "train"};
    if (options.envs_per_worker > 0)
      args.insert(args.end(), {"--envs", std::to_string(options.envs_per_worker)});
    if (!relay_endpoint.empty()) args.insert(args.end(), {"--weights-endpoint", relay_endpoint});
    workers.emplace_back(args, run_dir + "/worker-" + std::to_string(i + 1) + ".log");
  }
  spdlog::info(
      "launched a learner ({}) and {} workers; run dir {}; status: dronerl status "
      "--run-dir {}",
      control, options.workers, run_dir, run_dir);

  bool forwarded = false;
  std::vector<bool> reported(workers.size(), false);
  while (learner.running()) {
    if (g_signal.load() && !forwarded) {
      spdlog::info("stopping: the learner checkpoints, then the workers stop");
      learner.Signal(SIGTERM);
      forwarded = true;
    }
    for (size_t i = 0; i < workers.size(); ++i) {
      if (!reported[i] && !workers[i].running()) {
        spdlog::warn("worker {} exited with code {} (log: {}/worker-{}.log)", i + 1,
                     workers[i].Wait(0).value_or(-1), run_dir, i + 1);
        reported[i] = true;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const int code = learner.Wait(-1).value_or(1);
  for (auto& w : workers) w.Stop(3000);
  if (options.relay) relay.Stop(3000);
  if (code != 0) spdlog::error("the learner failed with exit code {}", code);
  return code;
}

}  // namespace dronerl

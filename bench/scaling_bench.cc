// RunScalingBench: per round, serial training in this process for `seconds`, then a learner
// and W worker processes measured over `seconds` of steady training via the status socket.
#include "bench/scaling_bench.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "bench/bench_scratch.h"
#include "bench/learner_process.h"
#include "common/app/config.h"
#include "common/app/status_client.h"
#include "common/base/build_info.h"
#include "common/base/child_process.h"
#include "common/base/json.h"
#include "learner/serial_trainer.h"

namespace dronerl {
namespace {

using Clock = std::chrono::steady_clock;

double SerialRate(const ScalingBenchOptions& o, const std::filesystem::path& dir) {
  const Config config = LoadConfig(o.config_path, LongRunSets(o.sets, o.seconds));
  const TrainResult result = RunSerialTraining(config, {dir.string(), false});
  return static_cast<double>(result.env_steps) / result.wall_s;
}

bool Status(const std::string& endpoint, wire::StatusReport* report) {
  const StatusAnswer answer = QueryStatus(endpoint, 2000, 2);
  std::string error;
  return answer.ok && ParseStatusJson(answer.json, report, &error);
}

double DistributedRate(const ScalingBenchOptions& o, const std::string& bin, int envs_per_worker,
                       const std::filesystem::path& dir) {
  std::vector<std::string> args = {bin + "/dronerl-learner", "--config", o.config_path, "--run-dir",
                                   dir.string()};
  for (const auto& s : LongRunSets(o.sets, o.seconds + 60)) args.insert(args.end(), {"--set", s});
  args.insert(args.end(), {"--set", "cluster.min_workers=" + std::to_string(o.workers)});
  std::filesystem::create_directories(dir);
  ChildProcess learner(args, (dir / "learner.out").string());
  std::string control, status, error;
  for (int i = 0; i < 1000 && control.empty(); ++i) {
    if (!learner.running()) throw std::runtime_error("the learner exited at start");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    control = EndpointFromRunDir(dir.string(), "control", &error);
    status = EndpointFromRunDir(dir.string(), "status", &error);
  }
  if (control.empty()) throw std::runtime_error("the learner did not listen: " + error);
  std::vector<ChildProcess> workers;
  workers.reserve(o.workers);
  for (int w = 0; w < o.workers; ++w)
    workers.emplace_back(
        std::vector<std::string>{bin + "/dronerl-worker", "--learner", control, "--envs",
                                 std::to_string(envs_per_worker), "--role", "train"},
        (dir / ("worker-" + std::to_string(w) + ".out")).string());
  wire::StatusReport report;
  const auto warm_deadline = Clock::now() + std::chrono::seconds(60);
  while (!(Status(status, &report) && report.iteration() >= 20)) {
    if (Clock::now() > warm_deadline) throw std::runtime_error("the cluster never trained");
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  const double steps0 = report.env_steps();
  const auto t0 = Clock::now();
  std::this_thread::sleep_for(std::chrono::duration<double>(o.seconds));
  if (!Status(status, &report)) throw std::runtime_error("the learner stopped answering");
  const double elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  for (auto& w : workers) w.Stop(2000);
  learner.Stop(5000);
  return (report.env_steps() - steps0) / elapsed;
}

}  // namespace

ScalingBenchResult RunScalingBench(const ScalingBenchOptions& o) {
  const Config config = LoadConfig(o.config_path, o.sets);
  if (config.train.num_envs % o.workers != 0)
    throw std::runtime_error("train.num_envs must divide evenly among the workers");
  const std::string bin = o.bin_dir.empty() ? ProgramDir() : o.bin_dir;
  const auto level = spdlog::get_level();
  spdlog::set_level(spdlog::level::warn);  // serial mode's progress lines would mix with JSON
  ScratchDir scratch;
  ScalingBenchResult r;
  r.workers = o.workers;
  r.total_envs = config.train.num_envs;
  r.n_steps = config.a2c.n_steps;
  r.rounds = o.rounds;
  r.seconds = o.seconds;
  for (int round = 0; round < o.rounds; ++round) {
    const auto tag = std::to_string(round);
    r.serial_steps_per_sec += SerialRate(o, scratch.path / ("serial-" + tag)) / o.rounds;
    r.distributed_steps_per_sec +=
        DistributedRate(o, bin, config.train.num_envs / o.workers, scratch.path / ("dist-" + tag)) /
        o.rounds;
  }
  spdlog::set_level(level);
  r.ratio = r.distributed_steps_per_sec / r.serial_steps_per_sec;
  return r;
}

std::string ToJson(const ScalingBenchResult& r) {
  return JsonLine(Json{{"bench", "scaling"},
                       {"build", std::string(BuildLine())},
                       {"serial_steps_per_sec", Fixed(r.serial_steps_per_sec, 0)},
                       {"distributed_steps_per_sec", Fixed(r.distributed_steps_per_sec, 0)},
                       {"ratio", Fixed(r.ratio, 3)},
                       {"workers", r.workers},
                       {"total_envs", r.total_envs},
                       {"n_steps", r.n_steps},
                       {"rounds", r.rounds},
                       {"seconds_each", Fixed(r.seconds, 1)},
                       {"transport", "tcp loopback"}});
}

}  // namespace dronerl

// `dronerl status --learner tcp://HOST:PORT | --run-dir DIR [--json] [--watch] [--open]`: asks
// a learner for its status (Lazy Pirate time-outs) and prints a summary with a table of
// workers, or the raw JSON; --open prints the address of the learner's dashboard instead.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <thread>

#include "common/app/status_client.h"
#include "common/net/socket_security.h"
#include "common/net/zmq_sockets.h"
#include "tools/commands.h"

namespace dronerl {
namespace {

std::atomic<bool> g_stop_watch{false};
extern "C" void StopWatch(int) {
  g_stop_watch.store(true);
}

void PrintSummary(const std::string& endpoint, const wire::StatusReport& s) {
  std::printf("learner %s  state %s  iteration %u  policy_version %u  uptime %.0f s\n",
              endpoint.c_str(), s.state().c_str(), s.iteration(), s.policy_version(), s.uptime_s());
  std::printf("env_steps %.0f  steps/s %.0f  episodes %.0f  success_rate %.3f  mean_return %.2f\n",
              s.env_steps(), s.steps_per_sec(), s.episodes(), s.success_rate(), s.mean_return());
  std::printf("workers alive %u of %d  bad_messages %u  last checkpoint %s\n", s.workers_alive(),
              s.workers_size(), s.bad_messages(),
              s.last_checkpoint().empty() ? "(none yet)" : s.last_checkpoint().c_str());
  const auto& t = s.iteration_us();
  if (t.update() > 0)
    std::printf(
        "per iteration: waiting %.0f us (workers stepping %.0f us), update %.0f us, "
        "publish %.0f us\n",
        t.waiting(), t.collect(), t.update(), t.publish());
  if (s.rows_per_iteration() > 0)
    std::printf(
        "rows/iteration %.0f  rollout spread p50 %.0f us, p99 %.0f us  stragglers preempted "
        "%.0f\n",
        s.rows_per_iteration(), s.rollout_spread_us_p50(), s.rollout_spread_us_p99(),
        s.stragglers_preempted());
  if (s.workers_size() == 0) return;
  std::printf("%5s  %-20s %-5s %-5s %10s %12s %8s %5s %8s\n", "id", "host", "role", "alive",
              "heard_ms", "env_steps", "dropped", "envs", "pid");
  for (const auto& w : s.workers())
    std::printf("%5u  %-20s %-5s %-5s %10.0f %12.0f %8u %5d %8d\n", w.id(),
                w.host().substr(0, 20).c_str(), w.role().c_str(), w.alive() ? "yes" : "no",
                w.last_heartbeat_ms(), w.env_steps(), w.rollouts_dropped(), w.envs(), w.pid());
}

// One query and print; returns the exit code.
int ShowOnce(const std::string& endpoint, bool json, int timeout_ms) {
  const StatusAnswer answer = QueryStatus(endpoint, timeout_ms, 3);
  if (!answer.ok) {
    std::cerr << "dronerl status: " << answer.error << "\n";
    return 1;
  }
  if (json) {
    std::cout << answer.json << std::endl;
    return 0;
  }
  wire::StatusReport report;
  std::string error;
  if (!ParseStatusJson(answer.json, &report, &error)) {
    std::cerr << "dronerl status: " << error << "\n";
    return 1;
  }
  PrintSummary(endpoint, report);
  std::fflush(stdout);
  return 0;
}

// The dashboard's address from the run directory's metrics endpoint
// (http://HOST:PORT/metrics -> http://HOST:PORT/); a wildcard host becomes 127.0.0.1.
int PrintDashboardAddress(const std::string& run_dir) {
  std::string error;
  std::string metrics = EndpointFromRunDir(run_dir, "metrics", &error);
  if (metrics.empty()) {
    std::cerr << "dronerl status: " << error << " (cluster.metrics_port -1 turns the page off)\n";
    return 1;
  }
  const std::string wildcard = "http://0.0.0.0:";
  if (metrics.rfind(wildcard, 0) == 0)
    metrics = "http://127.0.0.1:" + metrics.substr(wildcard.size());
  const size_t path = metrics.find('/', std::string("http://").size());
  std::cout << metrics.substr(0, path) << "/" << std::endl;
  return 0;
}

}  // namespace

void AddStatusCommand(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("status", "ask a running learner how training goes");
  auto learner = std::make_shared<std::string>();
  auto run_dir = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  auto watch = std::make_shared<bool>(false);
  auto timeout_ms = std::make_shared<int>(1500);
  auto* by_address =
      cmd->add_option("--learner", *learner, "the learner's control or status endpoint");
  auto* by_dir = cmd->add_option("--run-dir", *run_dir, "a run directory (its endpoints.json)");
  by_address->excludes(by_dir);
  cmd->add_flag("--json", *json, "print the raw JSON the learner answers");
  cmd->add_flag("--watch", *watch, "refresh every second until Ctrl-C");
  auto open = std::make_shared<bool>(false);
  cmd->add_flag("--open", *open,
                "print the address of the learner's dashboard (a web page on its metrics port; "
                "needs --run-dir)");
  cmd->add_option("--timeout-ms", *timeout_ms, "wait per try (3 tries)")
      ->check(CLI::Range(1, 60000));
  auto keys = std::make_shared<CurveClientOptions>();
  cmd->add_option("--server-public-key", keys->server_public_key_file,
                  "the learner's CURVE public key file (a learner whose status needs keys)");
  cmd->add_option("--secret-key", keys->secret_key_file,
                  "your CURVE secret key file; its public key must be on the allow-list");
  cmd->callback([=] {
    UseClientKeys(*keys);
    if (*open) {
      if (run_dir->empty()) {
        std::cerr << "dronerl status: --open reads the page's address from --run-dir DIR's "
                     "endpoints.json\n";
        *exit_code = 2;
        return;
      }
      *exit_code = PrintDashboardAddress(*run_dir);
      return;
    }
    std::string endpoint = *learner;
    if (endpoint.empty()) {
      if (run_dir->empty()) {
        std::cerr << "dronerl status: give --learner tcp://HOST:PORT or --run-dir DIR\n";
        *exit_code = 2;
        return;
      }
      std::string error;
      endpoint = EndpointFromRunDir(*run_dir, "status", &error);
      if (endpoint.empty()) {
        std::cerr << "dronerl status: " << error << "\n";
        *exit_code = 1;
        return;
      }
    }
    if (!*watch) {
      *exit_code = ShowOnce(endpoint, *json, *timeout_ms);
      return;
    }
    std::signal(SIGINT, StopWatch);
    std::signal(SIGTERM, StopWatch);
    const bool tty = isatty(STDOUT_FILENO);
    while (!g_stop_watch.load()) {
      if (tty && !*json) std::cout << "\033[H\033[2J" << std::flush;
      *exit_code = ShowOnce(endpoint, *json, *timeout_ms);
      for (int i = 0; i < 20 && !g_stop_watch.load(); ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  });
}

}  // namespace dronerl

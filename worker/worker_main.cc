// dronerl-worker: parses flags, runs a WorkerClient until SIGINT/SIGTERM.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>

#include "common/base/build_info.h"
#include "common/base/cli_table.h"
#include "common/base/guard_main.h"
#include "common/base/stop_signal.h"
#include "common/net/socket_security.h"
#include "common/net/zmq_sockets.h"
#include "worker/worker_client.h"

namespace {

int Run(int argc, char** argv) {
  CLI::App app{"dronerl-worker: steps environments for a dronerl learner"};
  app.set_version_flag("--version", std::string(dronerl::BuildLine()),
                       "print the commit and build flags of this program, then exit");
  dronerl::WorkerOptions options;
  std::string role = "any";
  app.add_option("--learner", options.learner, "the learner's control endpoint tcp://HOST:PORT")
      ->required();
  app.add_option("--envs", options.envs, "environments to step (default: the learner's)")
      ->check(CLI::Range(0, 4096));
  app.add_option("--role", role, "train, eval or any")
      ->check(CLI::IsMember({"train", "eval", "any"}));
  dronerl::CurveClientOptions keys;
  app.add_option("--server-public-key", keys.server_public_key_file,
                 "the learner's CURVE public key file (security on: with --secret-key)");
  app.add_option("--secret-key", keys.secret_key_file,
                 "this worker's CURVE secret key file; its public key must be on the allow-list");
  app.add_option("--weights-endpoint", options.weights_endpoint,
                 "take the weights broadcasts from this dronerl-relay tcp://HOST:PORT instead of "
                 "from the learner");
  app.add_option("--sim-latency-scale", options.sim_latency_scale,
                 "multiply the config's env.sim_latency_ms for this worker (an emulated slower "
                 "host; 1 = as configured)")
      ->check(CLI::Range(0.0, 1000.0));
  std::string weights_server_key;
  app.add_option("--weights-server-public-key", weights_server_key,
                 "the relay's CURVE public key file (security on, with --weights-endpoint)");
  dronerl::AddCliTableFlag(app);
  CLI11_PARSE(app, argc, argv);
  options.role = role == "train"  ? dronerl::wire::ROLE_TRAIN
                 : role == "eval" ? dronerl::wire::ROLE_EVAL
                                  : dronerl::wire::ROLE_ANY;
  const std::atomic<bool>& stop = dronerl::InstallStopSignals();
  try {
    if (!weights_server_key.empty())
      options.weights_keys = {weights_server_key, keys.secret_key_file};
    dronerl::UseClientKeys(keys);
    dronerl::WorkerClient worker(options);
    return worker.Run(stop);
  } catch (const std::exception& e) {
    spdlog::error("worker failed: {}", e.what());
    return 1;
  }
}

}  // namespace

// CLI11's set-up can throw before Run's own handlers: nothing escapes main (guard_main.h).
int main(int argc, char** argv) {
  return dronerl::GuardMain([&] { return Run(argc, argv); },
                            [](const char* why) { spdlog::error("worker failed: {}", why); });
}

// dronerl-learner: parses flags, runs the LearnerServer until training ends or SIGINT/SIGTERM.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>

#include "common/app/config.h"
#include "common/base/build_info.h"
#include "common/base/cli_table.h"
#include "common/base/guard_main.h"
#include "common/base/stop_signal.h"
#include "learner/learner_server.h"

namespace {

int Run(int argc, char** argv) {
  CLI::App app{"dronerl-learner: the synchronous A2C learner that workers connect to"};
  app.set_version_flag("--version", std::string(dronerl::BuildLine()),
                       "print the commit and build flags of this program, then exit");
  std::string config_path;
  std::vector<std::string> sets;
  std::string run_dir;  // empty: runs/<UTC timestamp>, as serial mode
  bool resume = false;
  app.add_option("--config", config_path, "YAML config file")->required();
  app.add_option("--set", sets, "override a field: section.key=value (repeatable)");
  app.add_option("--run-dir", run_dir, "run directory (metrics, checkpoints, endpoints.json)");
  app.add_flag("--resume", resume, "continue from the newest good checkpoint in --run-dir");
  dronerl::AddCliTableFlag(app);
  CLI11_PARSE(app, argc, argv);
  const std::atomic<bool>& stop = dronerl::InstallStopSignals();
  try {
    const dronerl::Config config = dronerl::LoadConfig(config_path, sets);
    dronerl::LearnerServer server(config, run_dir, resume);
    return server.Run(stop);
  } catch (const dronerl::ConfigError& e) {
    spdlog::error("config error: {}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("learner failed: {}", e.what());
    return 1;
  }
}

}  // namespace

// CLI11's set-up can throw before Run's own handlers: nothing escapes main (guard_main.h).
int main(int argc, char** argv) {
  return dronerl::GuardMain([&] { return Run(argc, argv); },
                            [](const char* why) { spdlog::error("learner failed: {}", why); });
}

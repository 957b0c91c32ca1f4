// `dronerl train --serial --config FILE [--set k=v]... [--run-dir DIR] [--resume]`: trains a
// policy. Serial mode runs envs and learner in one process; the distributed mode joins this
// command as another branch of the same dispatch.
#include <memory>
#include <string>
#include <vector>

#include "common/app/config.h"
#include "learner/serial_trainer.h"
#include "tools/commands.h"
#include "tools/local_launcher.h"

namespace dronerl {

void AddTrainCommand(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("train", "train an A2C policy");
  struct Flags {
    std::string config;
    std::vector<std::string> sets;
    std::string run_dir;
    bool resume = false;
    bool serial = false;
    int workers = 0;
    bool relay = false;
  };
  auto flags = std::make_shared<Flags>();
  cmd->add_option("--config", flags->config, "YAML config file")->required();
  cmd->add_option("--set", flags->sets, "override a field: section.key=value (repeatable)");
  cmd->add_option("--run-dir", flags->run_dir, "run directory (default runs/<timestamp>)");
  cmd->add_flag("--resume", flags->resume, "continue from the run dir's newest good checkpoint");
  cmd->add_flag("--serial", flags->serial, "envs and learner in this one process");
  auto* workers =
      cmd->add_option("--workers", flags->workers,
                      "a learner and N worker processes on this machine (tools/local_launcher.h)")
          ->check(CLI::Range(1, 256))
          ->excludes("--serial");
  cmd->add_flag("--relay", flags->relay,
                "with --workers: the workers take their weights through one dronerl-relay")
      ->needs(workers);
  cmd->callback([=] {
    const Config config = LoadConfig(flags->config, flags->sets);
    if (flags->resume && flags->run_dir.empty())
      throw CLI::ValidationError("--resume", "needs --run-dir (the run to continue)");
    if (flags->workers > 0) {
      LocalLaunchOptions launch;
      launch.config_path = flags->config;
      launch.sets = flags->sets;
      launch.run_dir = flags->run_dir;
      launch.resume = flags->resume;
      launch.workers = flags->workers;
      launch.relay = flags->relay;
      *exit_code = RunLocalCluster(launch);
      return;
    }
    if (!flags->serial)
      throw CLI::ValidationError("train", "choose a mode: --serial (one process) or --workers N");
    const TrainResult result = RunSerialTraining(config, {flags->run_dir, flags->resume});
    *exit_code = 0;
    (void)result;
  });
}

}  // namespace dronerl

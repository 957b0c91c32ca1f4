// `dronerl train --workers N`: a learner and N workers on this machine as child processes.
// The learner's log goes to the terminal (its progress lines), each worker's to
// RUN_DIR/worker-<i>.log (and with a relay, its own to RUN_DIR/relay.log); Ctrl-C (or SIGTERM)
// stops the learner, which checkpoints, then the workers. Every child is killed when the launcher
// ends, whatever happens.
#pragma once

#include <string>
#include <vector>

namespace dronerl {

struct LocalLaunchOptions {
  std::string config_path;
  std::vector<std::string> sets;  // --set overrides, passed to the learner
  std::string run_dir;            // empty: runs/<timestamp>
  bool resume = false;
  int workers = 2;
  int envs_per_worker = 0;  // 0: the config's train.num_envs
  // The workers take their weights through one dronerl-relay (relay/weights_relay.h), as a
  // host of a cluster does: the learner's weights socket then has one subscriber.
  bool relay = false;
  std::string bin_dir;  // where dronerl-learner, -worker and -relay are; empty: beside
                        // this program
};

// Runs the cluster until the learner exits; returns the learner's exit code (non-zero when it
// failed or could not start). Installs SIGINT/SIGTERM handlers for its duration.
int RunLocalCluster(const LocalLaunchOptions& options);

}  // namespace dronerl

// The scaling benchmark: serial mode (E envs, one process) against a learner plus W workers
// (E/W envs each) over TCP loopback, same config and seed, alternated in rounds within one
// run so machine noise hits both; prints both env-step rates and their ratio.
#pragma once

#include <string>
#include <vector>

namespace dronerl {

struct ScalingBenchOptions {
  std::string config_path;
  std::vector<std::string> sets;
  double seconds = 5.0;  // measured time of each mode in each round
  int rounds = 2;
  int workers = 2;
  std::string bin_dir;  // dronerl-learner / dronerl-worker; empty: beside this program
};

struct ScalingBenchResult {
  double serial_steps_per_sec = 0;
  double distributed_steps_per_sec = 0;
  double ratio = 0;  // distributed / serial
  int workers = 0;
  int total_envs = 0;
  int n_steps = 0;
  int rounds = 0;
  double seconds = 0;
};

// Throws std::runtime_error when a process cannot start or a learner never trains.
ScalingBenchResult RunScalingBench(const ScalingBenchOptions& options);
std::string ToJson(const ScalingBenchResult& result);

}  // namespace dronerl

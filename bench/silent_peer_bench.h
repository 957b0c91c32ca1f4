// The silent-peer benchmark: a learner and one real training worker, measured without and
// then with a peer that says hello as a training worker and only heartbeats (bench/
// wire_peers.h). After cluster.max_missed_barriers barrier time-outs the barrier stops
// waiting for the peer (learner/barrier_lag.h); the bar is >= 50% of the throughput without it.
#pragma once

#include <string>
#include <vector>

namespace dronerl {

struct SilentPeerBenchOptions {
  std::string config_path;
  std::vector<std::string> sets;
  double seconds = 5.0;  // measured time of each phase
  int envs = 0;          // the worker's envs; 0: train.num_envs
  std::string bin_dir;   // empty: beside this program
};

struct SilentPeerBenchResult {
  double steps_per_sec_without = 0;
  double steps_per_sec_with = 0;
  double ratio = 0;           // with / without
  double seconds_to_lag = 0;  // peer's hello -> status shows it lagging
  int barrier_timeout_ms = 0;
  int max_missed_barriers = 0;
  unsigned peer_missed_barriers = 0;  // in all, as the status counts them
  bool peer_lagging = false;
  int envs = 0;
  double seconds = 0;
};

// Throws std::runtime_error when a process cannot start or the learner never trains.
SilentPeerBenchResult RunSilentPeerBench(const SilentPeerBenchOptions& options);
std::string ToJson(const SilentPeerBenchResult& result);

}  // namespace dronerl

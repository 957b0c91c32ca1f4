// The learner capacity benchmark: P load-generating peers replay prepared (really collected)
// rollout messages to a real dronerl-learner as fast as it publishes weights, so the figure
// is the env steps per second one learner ingests and trains on, against one worker core's
// collection rate measured in the same run. An in-process profile of the same steps
// (decode + check, merge, A2C update, weights encode) shows where the learner's time goes,
// and the message sizes give the bytes on the wire. With a list of thread counts, the profile
// and the real learner run once per count (cluster.learner_threads), one after the other in
// this process, on the same prepared rollouts: how the learner's capacity grows with its cores.
#pragma once

#include <string>
#include <vector>

namespace dronerl {

struct CapacityBenchOptions {
  std::string config_path;
  std::vector<std::string> sets;
  double seconds = 5.0;
  int peers = 4;             // virtual workers, all in the barrier
  int envs_per_peer = 0;     // envs of each replayed rollout; 0: 64 per 4 learner threads, >= 64
  std::vector<int> threads;  // learner thread counts to run in turn; empty: cluster.learner_threads
  std::string bin_dir;       // empty: beside this program
};

// One learner thread count's figures.
struct CapacityByThreads {
  int threads = 0;
  double learner_steps_per_sec = 0;  // end to end, the real learner process
  double update_us = 0;              // in-process A2CLearner::Update, one iteration
  double profile_steps_per_sec = 0;  // env steps / (decode + merge + update + encode)
};

struct CapacityBenchResult {
  double learner_steps_per_sec = 0;      // end to end, real learner process over loopback
  double worker_core_steps_per_sec = 0;  // one core collecting with the policy
  double ratio = 0;                      // learner / worker core
  int peers = 0;
  int envs_per_peer = 0;
  int n_steps = 0;
  // Profile of one iteration (P rollouts), microseconds, in this process.
  double decode_us = 0;  // DecodeEnvelope + shape check + copy, all P
  double merge_us = 0;
  double update_us = 0;  // A2CLearner::Update
  double weights_encode_us = 0;
  double profile_steps_per_sec = 0;  // env steps / (sum of the above)
  int update_threads = 1;            // the last thread count's
  // The update's arithmetic: multiply-adds of the forward and backward passes of both
  // networks, as flops per env step, and the rate the profile reached. 8x a worker core's
  // step rate needs 8 * worker_core_steps_per_sec * update_flops_per_env_step flop/s.
  double update_flops_per_env_step = 0;
  double update_gflop_per_sec = 0;
  // Bytes on the wire.
  double rollout_bytes_per_env_step = 0;
  double rollout_message_bytes = 0;
  double weights_broadcast_bytes = 0;
  double weights_bytes_per_env_step = 0;  // one broadcast per iteration, over its steps
  // Every thread count asked for, in order; the fields above are the last one's.
  std::vector<CapacityByThreads> by_threads;
  double thread_scaling = 0;         // learner_steps_per_sec, last count over the first
  double update_thread_scaling = 0;  // the in-process update alone, first update_us over last
};

CapacityBenchResult RunCapacityBench(const CapacityBenchOptions& options);
std::string ToJson(const CapacityBenchResult& result);

}  // namespace dronerl

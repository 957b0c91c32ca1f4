// The chaos soak: a learner, three training workers and one eval worker with periodic
// evaluation, and for `minutes` random faults every few seconds: kill -9 and SIGSTOP/SIGCONT
// of workers; garbage, oversized, silent and always-rejected peers (bench/wire_peers.h);
// kill -9 of the learner followed by --resume on the same control port. Then a fault-free
// recovery window. Cut links need network namespaces and are not injected here (the
// multi-host cluster test covers them). Prints one JSON object.
#pragma once

#include <string>
#include <vector>

namespace dronerl {

struct ChaosBenchOptions {
  std::string config_path;
  std::vector<std::string> sets;
  double minutes = 5.0;      // of faults
  double recovery_s = 60.0;  // fault-free, measured at the end
  double warmup_s = 15.0;    // fault-free, measured before the first fault
  int envs = 8;              // per training worker
  unsigned seed = 1;
  std::string bin_dir;  // empty: beside this program
};

struct ChaosBenchResult {
  int faults_injected = 0;
  int worker_kills = 0, worker_stops = 0, garbage_peers = 0, oversized_peers = 0, silent_peers = 0,
      rejected_peers = 0, learner_kills = 0;
  double steps_per_sec_before = 0;
  double steps_per_sec_recovered = 0;
  double throughput_recovered_pct = 0;
  double rss_growth_mib = 0;  // the worst process slot, end of recovery vs end of warm-up
  std::string rss_growth_worst;
  int checkpoints_checked = 0;
  double checkpoints_loadable_pct = 0;
  long lost_iterations_max = 0;  // per learner kill: last iteration seen - resumed iteration
  int checkpoint_every_iters = 0;
  int eval_jobs_completed = 0, eval_jobs_failed = 0;
  double eval_jobs_completed_pct = 0;
  double minutes = 0;
  double recovery_s = 0;
};

// Throws std::runtime_error when the cluster cannot start or never trains.
ChaosBenchResult RunChaosBench(const ChaosBenchOptions& options);
std::string ToJson(const ChaosBenchResult& result);

}  // namespace dronerl

// The outside-peers benchmark: issue 25's probes 4-6 against a learner and one real training
// worker, measured inside one run in alternating windows, without the peer and with it
// (`seconds`, default 40, of windows with it after it first joins; between them it is paused,
// or the flood holds off); the ratio is the mean rate of the windows with it over the mean of
// those without, so the load of a shared machine falls on both alike. Probes
// (bench/wire_peers.h):
//   eval-flood         20,000 one-route EvalJobs on one connection (status answered, RSS kept);
//   task-hoarder       role "any": takes the periodic check's tasks and never answers;
//   rehello            a train peer that says hello every 4 s and never sends a rollout;
//   rehello-reconnect  the same, on a new connection for every hello.
// The bars: ratio >= 0.9; for eval-flood every status answered in <= 20 ms, RSS growth <= 64 MiB.
#pragma once

#include <string>
#include <vector>

namespace dronerl {

struct OutsidePeersBenchOptions {
  std::string config_path;
  std::vector<std::string> sets;
  std::string probe = "task-hoarder";
  double seconds = 40.0;  // measured after the peer joins
  double window_s = 10.0;
  int envs = 0;         // the worker's envs; 0: train.num_envs
  std::string bin_dir;  // empty: beside this program
};

struct OutsidePeersBenchResult {
  std::string probe;
  std::vector<double> iterations_per_s_without, iterations_per_s_with;  // per window
  double ratio = 0;
  double status_ms_max = 0, status_ms_p99 = 0;  // every status query while the peer ran
  double rss_growth_mib = 0;                    // peak while the peer ran minus before
  int records = 0;                              // worker rows in the status at the end
  double jobs_refused = 0;
  unsigned peer_tasks_expired = 0;
  std::string load_before, load_after;  // /proc/loadavg
};

// Throws std::runtime_error when a process cannot start or the learner never trains.
OutsidePeersBenchResult RunOutsidePeersBench(const OutsidePeersBenchOptions& options);
std::string ToJson(const OutsidePeersBenchResult& result);

}  // namespace dronerl

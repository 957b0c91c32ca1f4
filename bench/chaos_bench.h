// The chaos soak: a learner, three training workers and one eval worker with periodic
// evaluation, and for `minutes` random faults every few seconds: kill -9 and SIGSTOP/SIGCONT
// of workers; garbage, oversized, silent and always-rejected peers, task hoarders (role "any",
// never answering a task), peers that say hello again on a new connection every 4 s, and
// floods of 2,000 one-route evaluation jobs (bench/wire_peers.h);
// kill -9 of the learner followed by --resume on the same control port. Then a fault-free
// recovery window. Cut links, where network namespaces can be made (root, iproute2): one
// training worker sits behind a veth link (bench/netns_link.h) that is cut for 1.5-4 s, longer
// than the heartbeat time-out, so the learner drops it and it rejoins. Prints one JSON object.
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
  std::string bin_dir;    // empty: beside this program
  bool cut_links = true;  // where namespaces can be made; the JSON says why not otherwise
  // The kinds to inject, by their JSON names (kChaosFaultNames); empty: all.
  std::vector<std::string> faults;
};

// The fault kinds, as the JSON's "faults" object names them.
inline const std::vector<std::string> kChaosFaultNames = {
    "worker_kill9",      "worker_sigstop", "garbage_peer",         "oversized_peer",
    "silent_peer",       "rejected_peer",  "learner_kill9_resume", "cut_link",
    "task_hoarder_peer", "rehello_peer",   "eval_job_flood"};

struct ChaosBenchResult {
  int faults_injected = 0;
  int worker_kills = 0, worker_stops = 0, garbage_peers = 0, oversized_peers = 0, silent_peers = 0,
      rejected_peers = 0, learner_kills = 0, cut_links = 0, task_hoarders = 0, rehello_peers = 0,
      eval_job_floods = 0;
  std::string cut_links_unavailable;  // why no link was cut; empty when they were
  int linked_worker_reconnects = 0;   // "learner silent" in the linked worker's log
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

// Throws std::runtime_error when the cluster cannot start or never trains, or for an unknown
// fault name.
ChaosBenchResult RunChaosBench(const ChaosBenchOptions& options);
std::string ToJson(const ChaosBenchResult& result);

}  // namespace dronerl

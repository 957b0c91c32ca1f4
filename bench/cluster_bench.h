// The cluster benchmark: a real learner and real worker processes on emulated hosts
// (bench/emulated_cluster.h: a network namespace each, one tbf-shaped link each into a
// bridge), so the learner's one link carries every rollout and every weights copy. First one
// worker alone on one host, then W = hosts x per-host workers for each per-host count; each
// point measured over `seconds` of steady training after a warm-up, from the learner's status
// and its link's kernel counters. With the relay, each host runs one dronerl-relay and its
// workers take the weights from it; with a straggler factor F, one worker waits F times the
// configured simulator latency.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace dronerl {

struct ClusterBenchOptions {
  std::string config_path = "configs/default.yaml";
  std::vector<std::string> sets;
  int hosts = 4;
  std::vector<int> workers_per_host = {1, 2, 4, 8};
  double link_mbit = 1000;
  bool relay = true;
  double straggler_factor = 1.0;  // 1: no straggler
  double seconds = 10.0;          // measured per point
  double warmup_s = 5.0;          // trained before each point's measurement
  std::string bin_dir;            // the dronerl programs; empty: beside this program
};

struct ClusterPoint {
  int workers = 0;
  double steps_per_sec = 0;
  double efficiency = 0;  // steps_per_sec / (workers x one worker alone)
  double learner_egress_bytes_per_iteration = 0;
  double learner_ingress_bytes_per_iteration = 0;
  double waiting_us = 0, collect_us = 0, update_us = 0, publish_us = 0;  // status iteration_us
  double update_share = 0;  // update / (waiting + update + publish)
  double stragglers_preempted = 0;
  double rows_per_iteration = 0;
  double rollout_spread_us_p50 = 0, rollout_spread_us_p99 = 0;
  double iterations = 0;  // during the measurement
  // The whole machine's cores busy during it (every emulated host shares them): where it
  // nears 1, the figure measures this machine, not the cluster.
  double machine_cpu_busy = 0;
};

struct ClusterBenchResult {
  std::string skipped;  // why the bench cannot run here ("" when it ran)
  ClusterBenchOptions options;
  double broadcast_bytes = 0;  // one encoded weights message
  int envs_per_worker = 0;
  double single_worker_steps_per_sec = 0;
  std::map<int, ClusterPoint> by_workers;
};

// Throws std::runtime_error when a process cannot start or a learner never trains.
ClusterBenchResult RunClusterBench(const ClusterBenchOptions& options);
std::string ToJson(const ClusterBenchResult& result);

}  // namespace dronerl

// Options of the distributed system: where the learner binds, the barrier, heartbeats, limits.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>

#include "common/config/config_fields.h"

namespace dronerl {

struct ClusterOptions {
  std::string bind_host = "127.0.0.1";
  int control_port = 0;  // 0 = pick a free port
  int weights_port = 0;
  int status_port = 0;
  // Prometheus GET /metrics over plain HTTP: 0 = a free port, -1 = off. It binds where status
  // does (bind_host; 127.0.0.1 with security on, as HTTP carries no CURVE) unless
  // metrics_bind_host names another address.
  int metrics_port = 0;
  std::string metrics_bind_host;
  int barrier_timeout_ms = 5000;
  // Barriers in a row a training worker may miss (no accepted rollout) before the barrier
  // stops waiting for it; it re-enters with its next accepted rollout (learner/barrier_lag.h).
  int max_missed_barriers = 2;
  int heartbeat_interval_ms = 500;
  int heartbeat_liveness = 6;           // missed heartbeats before a peer is dropped
  int worker_start_timeout_ms = 60000;  // a welcomed worker's time to build its envs
  // A peer's hellos (learner/worker_registry.h): one sooner than this after its last is
  // refused (counted as a bad message), so re-hellos cannot churn its record.
  int min_hello_interval_ms = 1000;
  int max_message_mb = 64;  // one message; the socket drops a peer sending over twice this
  int min_workers = 1;      // training workers that must have joined before iteration 1
  // After the stop criteria: keep serving evaluation jobs on every worker (state "serving")
  // until SIGTERM/SIGINT, instead of exiting.
  bool serve_after_training = false;
  // Threads of the learner's A2C update (0: one per hardware thread). The workers wait for
  // weights while it runs, so on a shared machine the update may use every core. Any count
  // gives the same weights; serial mode always updates on its one thread.
  int learner_threads = 0;
  // DD-PPO's preemption of stragglers: once ceil(sync_fraction x members) of a barrier's
  // members have delivered, the learner tells the rest to stop collecting (1.0: wait for all,
  // never preempt). A preempted worker sends what it has, but at least
  // ceil(min_rollout_fraction x a2c.n_steps) steps.
  double sync_fraction = 1.0;
  double min_rollout_fraction = 0.25;

  // Members that must have delivered before the rest are preempted, of `members`.
  size_t SyncQuorum(size_t members) const { return CeilOf(sync_fraction, members); }
  // The fewest steps a preempted worker sends, of `n_steps`.
  int MinRolloutSteps(int n_steps) const {
    return static_cast<int>(CeilOf(min_rollout_fraction, static_cast<size_t>(n_steps)));
  }
  bool preempts() const { return sync_fraction < 1.0; }

  template <class V>
  void Visit(V& v) {
    v.Field("bind_host", bind_host);
    v.Field("control_port", control_port, InRange(0, 65535));
    v.Field("weights_port", weights_port, InRange(0, 65535));
    v.Field("status_port", status_port, InRange(0, 65535));
    v.Field("metrics_port", metrics_port, InRange(-1, 65535));
    v.Field("metrics_bind_host", metrics_bind_host);
    v.Field("barrier_timeout_ms", barrier_timeout_ms, Positive());
    v.Field("max_missed_barriers", max_missed_barriers, InRange(1, 1000000));
    v.Field("heartbeat_interval_ms", heartbeat_interval_ms, Positive());
    v.Field("heartbeat_liveness", heartbeat_liveness, Positive());
    v.Field("worker_start_timeout_ms", worker_start_timeout_ms, Positive());
    v.Field("min_hello_interval_ms", min_hello_interval_ms, NonNegative());
    v.Field("max_message_mb", max_message_mb, InRange(1, 1024));
    v.Field("min_workers", min_workers, InRange(1, 4096));
    v.Field("serve_after_training", serve_after_training);
    v.Field("learner_threads", learner_threads, InRange(0, 256));
    v.Field("sync_fraction", sync_fraction, InOpenClosed(0.0, 1.0));
    v.Field("min_rollout_fraction", min_rollout_fraction, InOpenClosed(0.0, 1.0));
  }

 private:
  // ceil(fraction x n) in [1, n] (n > 0); the epsilon keeps 0.7 x 10 at 7, not 8.
  static size_t CeilOf(double fraction, size_t n) {
    const auto k = static_cast<size_t>(std::ceil(fraction * static_cast<double>(n) - 1e-9));
    return std::clamp<size_t>(k, 1, std::max<size_t>(n, 1));
  }
};

}  // namespace dronerl

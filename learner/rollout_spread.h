// How far apart an iteration's rollouts arrive: the time, on the learner's own clock, from the
// first accepted rollout of an iteration to its last (what preempting stragglers,
// cluster.sync_fraction, shortens). The last 1000 iterations' spreads are kept in a ring for
// the status's p50 and p99. Single-threaded (the training loop owns it).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace dronerl {

class RolloutSpread {
 public:
  static constexpr size_t kWindow = 1000;  // iterations

  // A rollout of the current iteration was accepted at `now_us`.
  void OnAccepted(int64_t now_us);
  // The iteration's update: its spread (0 with one rollout) joins the window.
  void OnIteration();
  // The q-quantile (0..1, nearest rank) of the window's spreads in microseconds; 0 when empty.
  double Quantile(double q) const;

 private:
  std::optional<int64_t> first_us_;
  int64_t last_us_ = 0;
  std::vector<int64_t> ring_;
  size_t next_ = 0;  // where the next spread goes once the ring is full
};

}  // namespace dronerl

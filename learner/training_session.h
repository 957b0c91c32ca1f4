// One training run's loop state, shared by serial mode and the distributed learner: the A2C
// learner, the run directory, the recent-episode window, metrics.csv, checkpoints, --resume,
// the stop criteria and best.pb. A block of experience goes in, the next weights version comes
// out. Single-threaded (the caller's loop).
#pragma once

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "common/app/config.h"
#include "common/rl/a2c_learner.h"
#include "common/rl/checkpoint.h"
#include "common/rl/rollout.h"
#include "common/rl/training_progress.h"
#include "common/rl/training_state.h"
#include "learner/run_directory.h"
#include "wire.pb.h"

namespace dronerl {

class TrainingSession {
 public:
  // A fresh run in `run_dir` (empty: runs/<timestamp>), or with `resume` the newest good
  // checkpoint there (counters, window, weights and optimizer continue). The update runs on
  // `learner_threads` threads (0: cluster.learner_threads; the same bits for any count).
  // Throws std::runtime_error / std::invalid_argument with one clear line on start-up problems.
  TrainingSession(const Config& config, const std::string& run_dir, bool resume,
                  int learner_threads = 0);

  // Serial mode owns its collector's RNGs: `source` gives their state for every checkpoint,
  // and a resumed run's state is resumed_collector_rng() ("" when none was saved).
  void SetCollectorRngSource(std::function<std::string()> source) {
    collector_rng_ = std::move(source);
  }
  const std::string& resumed_collector_rng() const { return resumed_collector_rng_; }
  const A2CLearner& learner() const { return *learner_; }

  const std::filesystem::path& run_dir() const { return run_.path(); }
  int obs_size() const { return obs_size_; }
  int action_count() const { return action_count_; }
  // The round the barrier and the broadcasts count: the weights' version plus the updates
  // skipped. A skipped update keeps the weights and their version, but its rollouts are spent,
  // and workers roll once per new round, so the round still advances.
  uint64_t version() const {
    return learner_->version() + static_cast<uint64_t>(learner_->skipped_updates());
  }
  int64_t iterations() const { return counters_.iterations; }
  int64_t env_steps() const { return learner_->env_steps(); }
  int64_t episodes() const { return counters_.episodes; }
  const EpisodeWindow& window() const { return window_; }
  const std::string& last_checkpoint() const { return last_checkpoint_; }
  // The policy of version() for acting (actor-only: policy.proto), and the envelope that
  // carries it, ready to encode.
  const wire::Weights& weights() const { return weights_envelope_.weights(); }
  wire::Envelope& weights_envelope() { return weights_envelope_; }

  // One A2C update from one block of experience (serial mode's rollout, or a barrier's merged
  // by learner/rollout_merge.h so that the update sees exactly serial mode's batch);
  // checkpoints every checkpoint_every_iters.
  void Update(const Rollout& block);

  // A metrics.csv row and a progress line (with the ETA to the stop criterion) when
  // log_every_s has passed (or `force`).
  void MaybeLog(bool force = false);

  // The stop criterion that holds ("total_env_steps", "max_wall_s", "target_success_rate"),
  // or "".
  std::string StopReason() const;

  double wall_s() const;  // training wall time, continued across --resume
  double steps_per_sec() const { return steps_per_sec_; }

  // Writes checkpoint-<iteration>.pb, then retries a best.pb whose write failed. A failure
  // (full disk, read-only directory, a planted link) is logged and kept as
  // last_checkpoint_error() until a checkpoint and the pending best.pb both succeed; training
  // goes on.
  [[nodiscard]] Status SaveCheckpoint();
  // The last failed checkpoint or best.pb write, and metrics.csv row; "" after a success.
  const std::string& last_checkpoint_error() const { return last_checkpoint_error_; }
  const std::string& last_metrics_error() const { return last_metrics_error_; }

  // A periodic evaluation starts on this version: keep its checkpoint until the result.
  void HoldBestCandidate();
  // That evaluation's success rate (0..1): written in the next metrics.csv row, and the held
  // checkpoint becomes checkpoints/best.pb when the rate beats every earlier one of this run
  // (across --resume). A failed best.pb write is logged and retried at each later checkpoint
  // until it succeeds (a newer best replaces it); training goes on.
  void NoteEvalSuccess(double rate);
  double best_eval_rate() const { return counters_.best_eval_rate; }
  int64_t skipped_updates() const { return learner_->skipped_updates(); }
  const std::string& best_checkpoint() const { return best_checkpoint_; }

 private:
  void RefreshWeights();
  proto::Checkpoint MakeCheckpointNow();
  void NoteCheckpointError(const std::string& error);
  // Writes best.pb; on failure keeps it as unwritten_best_. True when written.
  bool WriteBest(proto::Checkpoint best);

  Config config_;
  RunDirectory run_;
  CheckpointStore store_;
  int obs_size_ = 0;
  int actor_obs_size_ = 0;
  int action_count_ = 0;
  std::unique_ptr<A2CLearner> learner_;
  EpisodeWindow window_;
  TrainingCounters counters_;
  std::unique_ptr<MetricsCsv> metrics_;
  std::string config_yaml_;
  std::string last_checkpoint_;
  std::string last_checkpoint_error_;
  std::string last_metrics_error_;
  wire::Envelope weights_envelope_;
  A2CStats last_stats_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  double wall_before_s_ = 0.0;
  double last_log_s_ = 0.0;
  int64_t steps_at_last_log_ = 0;
  double steps_per_sec_ = 0.0;
  double pending_eval_success_ = -1.0;
  std::optional<proto::Checkpoint> best_candidate_;
  std::string best_checkpoint_;
  std::optional<proto::Checkpoint> unwritten_best_;  // a best.pb still to write
  std::function<std::string()> collector_rng_;
  std::string resumed_collector_rng_;
};

}  // namespace dronerl

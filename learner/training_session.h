// The distributed learner's training state: the A2C learner (the same update as serial
// mode), the run's counters and recent-episode window, metrics.csv and checkpoints. A barrier
// batch goes in, the next weights version comes out. Single-threaded (the learner's loop).
#pragma once

#include <cstdint>
#include <deque>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "common/config.h"
#include "common/rollout.h"
#include "learner/a2c_learner.h"
#include "wire.pb.h"

namespace dronerl {

struct TrainingProgress {
  int64_t iteration = 0;
  int64_t env_steps = 0;
  int64_t episodes = 0;
  double success_rate = 0.0;  // over the recent window
  double mean_return = 0.0;   // over the recent window
  double wall_s = 0.0;        // training wall time, continued across --resume
  std::string last_checkpoint;
};

class TrainingSession {
 public:
  // A fresh run in `run_dir` (created), or with `resume` the newest good checkpoint there.
  // Throws std::runtime_error (or ConfigError) with one clear line on any start-up problem.
  TrainingSession(const Config& config, const std::string& run_dir, bool resume);
  ~TrainingSession();

  int obs_size() const { return obs_size_; }
  int action_count() const { return action_count_; }
  uint64_t version() const { return learner_->version(); }
  const wire::Weights& weights() const { return weights_; }  // of version()
  const TrainingProgress& progress() const { return progress_; }

  // One A2C update from a barrier's rollouts (ordered by worker id), merged into one block
  // so the update sees exactly serial mode's batch. `wall_s` is the run's wall time now.
  A2CStats Update(std::span<const Rollout> batch, double wall_s);

  // A metrics.csv row (and a progress log line) when log_every_s has passed.
  void MaybeLog(double wall_s, double steps_per_sec, bool force = false);

  // The stop criteria: total_env_steps, max_wall_s or target_success_rate reached.
  bool Finished(double wall_s) const;

  // Writes a checkpoint now (atomically), keeping the last train.keep_checkpoints.
  void SaveCheckpoint(double wall_s);

 private:
  void RefreshWeights();
  void RecordEpisodes(const std::vector<EpisodeSummary>& episodes);

  Config config_;
  std::string run_dir_;
  int obs_size_ = 0;
  int action_count_ = 0;
  std::unique_ptr<A2CLearner> learner_;
  wire::Weights weights_;
  TrainingProgress progress_;
  std::deque<EpisodeSummary> recent_;
  Rollout merged_;
  A2CStats last_stats_;
  std::ofstream metrics_;
  double last_log_wall_s_ = -1e9;
  double wall_offset_s_ = 0.0;  // wall time of the run before this process (resume)
};

}  // namespace dronerl

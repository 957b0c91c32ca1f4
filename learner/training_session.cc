// TrainingSession: merge -> A2CLearner::Update -> counters, episode window, weights message.
#include "learner/training_session.h"

#include <spdlog/spdlog.h>

#include <filesystem>
#include <stdexcept>

#include "common/env_factory.h"
#include "common/policy_weights.h"
#include "learner/rollout_merge.h"

namespace dronerl {

TrainingSession::TrainingSession(const Config& config, const std::string& run_dir, bool resume)
    : config_(config), run_dir_(run_dir) {
  std::filesystem::create_directories(run_dir_);
  {
    const auto probe = MakeEnv(config_);  // the env's sizes shape the network
    obs_size_ = probe->observation_size();
    action_count_ = probe->action_count();
  }
  learner_ = std::make_unique<A2CLearner>(config_.network, config_.a2c,
                                          ShapeFor(config_.network, obs_size_, action_count_),
                                          config_.train.seed, config_.train.total_env_steps);
  if (resume) throw std::runtime_error("--resume: no checkpoint support in this build yet");
  const std::string metrics_path = run_dir_ + "/metrics.csv";
  const bool fresh = !std::filesystem::exists(metrics_path) || !resume;
  metrics_.open(metrics_path, fresh ? std::ios::trunc : std::ios::app);
  if (!metrics_) throw std::runtime_error("cannot write " + metrics_path);
  if (fresh)
    metrics_ << "iteration,env_steps,wall_s,steps_per_sec,episodes,mean_return,success_rate,"
                "policy_loss,value_loss,entropy,grad_norm,learning_rate\n";
  RefreshWeights();
}

TrainingSession::~TrainingSession() = default;

void TrainingSession::RefreshWeights() {
  weights_.set_version(learner_->version());
  *weights_.mutable_policy() =
      ToProto(learner_->net(), learner_->normalizer(), learner_->version());
}

A2CStats TrainingSession::Update(std::span<const Rollout> batch, double wall_s) {
  MergeRollouts(batch, &merged_);
  last_stats_ = learner_->Update({&merged_, 1});
  RecordEpisodes(merged_.episodes);
  progress_.iteration = static_cast<int64_t>(learner_->version());
  progress_.env_steps = learner_->env_steps();
  progress_.wall_s = wall_offset_s_ + wall_s;
  RefreshWeights();
  if (progress_.iteration % config_.train.checkpoint_every_iters == 0) SaveCheckpoint(wall_s);
  return last_stats_;
}

void TrainingSession::RecordEpisodes(const std::vector<EpisodeSummary>& episodes) {
  for (const auto& e : episodes) {
    recent_.push_back(e);
    if (recent_.size() > static_cast<size_t>(config_.train.success_window)) recent_.pop_front();
  }
  progress_.episodes += static_cast<int64_t>(episodes.size());
  if (recent_.empty()) return;
  double returns = 0.0;
  int reached = 0;
  for (const auto& e : recent_) {
    returns += e.episode_return;
    reached += e.outcome == Outcome::kReached;
  }
  progress_.mean_return = returns / static_cast<double>(recent_.size());
  progress_.success_rate = static_cast<double>(reached) / static_cast<double>(recent_.size());
}

void TrainingSession::MaybeLog(double wall_s, double steps_per_sec, bool force) {
  if (!force && wall_s - last_log_wall_s_ < config_.train.log_every_s) return;
  last_log_wall_s_ = wall_s;
  const auto& p = progress_;
  const auto& s = last_stats_;
  metrics_ << p.iteration << ',' << p.env_steps << ',' << wall_offset_s_ + wall_s << ','
           << steps_per_sec << ',' << p.episodes << ',' << p.mean_return << ',' << p.success_rate
           << ',' << s.policy_loss << ',' << s.value_loss << ',' << s.entropy << ',' << s.grad_norm
           << ',' << s.learning_rate << '\n';
  metrics_.flush();
  spdlog::info(
      "iteration {} env_steps {} steps/s {:.0f} episodes {} mean_return {:.2f} "
      "success {:.3f}",
      p.iteration, p.env_steps, steps_per_sec, p.episodes, p.mean_return, p.success_rate);
}

bool TrainingSession::Finished(double wall_s) const {
  const auto& p = progress_;
  return p.env_steps >= config_.train.total_env_steps ||
         wall_offset_s_ + wall_s >= config_.train.max_wall_s ||
         (p.episodes >= config_.train.success_window &&
          p.success_rate >= config_.train.target_success_rate);
}

void TrainingSession::SaveCheckpoint(double wall_s) {
  (void)wall_s;  // written through common/checkpoint once that lands
}

}  // namespace dronerl

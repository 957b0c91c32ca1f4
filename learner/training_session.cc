// TrainingSession: merge -> A2CLearner::Update -> window, counters, metrics, checkpoints.
#include "learner/training_session.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <stdexcept>

#include "common/rl/policy_weights.h"
#include "common/sim/env_factory.h"

namespace dronerl {
namespace {

// Towns from kHeldOutTownSeed up measure generalisation: training on one would spoil it.
const Config& RefuseHeldOutTowns(const Config& config) {
  if (config.env.kind != "drone") return config;
  const TownOptions& town = config.env.town;
  const bool held_out = town.train_seeds.empty()
                            ? town.seed >= kHeldOutTownSeed
                            : static_cast<uint64_t>(town.train_seeds[1]) >= kHeldOutTownSeed;
  if (held_out)
    throw std::invalid_argument(
        "env.town: training on town seeds >= " + std::to_string(kHeldOutTownSeed) +
        " is refused: they are held out for evaluation (set env.town.seed or "
        "env.town.train_seeds below it; evaluate held-out towns with dronerl eval --towns)");
  return config;
}

}  // namespace

TrainingSession::TrainingSession(const Config& config, const std::string& run_dir, bool resume,
                                 int learner_threads)
    : config_(RefuseHeldOutTowns(config)),
      run_(run_dir, config, resume),
      store_(run_.checkpoints(), config.train.keep_checkpoints),
      window_(config.train.success_window),
      config_yaml_(ConfigToYaml(config)) {
  {
    const auto probe = MakeEnv(config_.env);  // the env's sizes shape the network
    obs_size_ = probe->observation_size();
    actor_obs_size_ = probe->actor_observation_size();
    action_count_ = probe->action_count();
  }
  learner_ = std::make_unique<A2CLearner>(
      config_.network, config_.a2c,
      ShapeFor(config_.network, obs_size_, action_count_, actor_obs_size_), config_.train.seed,
      config_.train.total_env_steps,
      learner_threads > 0 ? learner_threads : config_.cluster.learner_threads);
  if (resume) {
    proto::Checkpoint checkpoint;
    std::string newest_refusal;  // why the newest file was refused, for the error below
    const auto path = store_.LoadNewest(
        [&](const proto::Checkpoint& c) {
          // The observation first: a suite of another size would also fail the network's
          // shape, but this names the sensors.
          Status s = CheckCheckpointObservation(c, config_.env);
          if (s.ok()) s = CheckCheckpointFits(c, *learner_);
          if (!s.ok() && newest_refusal.empty()) newest_refusal = s.message();
          return s;
        },
        &checkpoint);
    if (!path)
      throw std::runtime_error(
          "--resume: no loadable checkpoint in " + store_.dir().string() +
          (newest_refusal.empty() ? "" : " (the newest: " + newest_refusal + ")"));
    RestoreCheckpoint(checkpoint, learner_.get(), &counters_, &window_);
    store_.AdoptSeries(counters_.iterations);
    wall_before_s_ = counters_.wall_s;
    resumed_collector_rng_ = checkpoint.collector_rng();
    last_checkpoint_ = path->string();
    spdlog::info("resumed from {}: {} env steps, iteration {}", path->string(),
                 learner_->env_steps(), counters_.iterations);
  }
  metrics_ = std::make_unique<MetricsCsv>(run_.metrics_csv());
  steps_at_last_log_ = learner_->env_steps();
  last_log_s_ = wall_before_s_;  // a resumed run's first rate counts from the resume
  RefreshWeights();
}

double TrainingSession::wall_s() const {
  return wall_before_s_ +
         std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void TrainingSession::RefreshWeights() {
  wire::Weights* weights = weights_envelope_.mutable_weights();
  weights->set_version(version());
  // The actor is all that acting needs, unless the policy is recurrent: a worker then also
  // moves each env's critic state on, which the rollout carries to the update.
  ToProto(learner_->net(), learner_->normalizer(), version(),
          /*actor_only=*/!learner_->net().shape().recurrent(), weights->mutable_policy());
}

void TrainingSession::Update(const Rollout& block) {
  last_stats_ = learner_->Update(block);
  ++counters_.iterations;
  for (const EpisodeSummary& e : block.episodes) window_.Add(e.episode_return, e.outcome);
  counters_.episodes += static_cast<int64_t>(block.episodes.size());
  RefreshWeights();
  if (counters_.iterations % config_.train.checkpoint_every_iters == 0)
    (void)SaveCheckpoint();  // a failure is logged and shown in the status
}

void TrainingSession::MaybeLog(bool force) {
  const double now = wall_s();
  const double since = now - last_log_s_;
  if (!force && since < config_.train.log_every_s) return;
  if (force && last_log_s_ > 0 && learner_->env_steps() == steps_at_last_log_ &&
      pending_eval_success_ < 0)
    return;
  if (since > 0)
    steps_per_sec_ = static_cast<double>(learner_->env_steps() - steps_at_last_log_) / since;
  MetricsRow row;
  row.env_steps = learner_->env_steps();
  row.wall_s = now;
  row.steps_per_sec = steps_per_sec_;
  row.mean_return = window_.mean_return();
  row.success_rate = window_.success_rate();
  row.stats = last_stats_;
  row.eval_success_rate = pending_eval_success_;
  pending_eval_success_ = -1.0;
  if (const Status s = metrics_->Append(row); !s.ok()) {
    if (last_metrics_error_.empty())
      spdlog::error("metrics row lost, training goes on: {}", s.message());
    last_metrics_error_ = s.message();
  } else if (!last_metrics_error_.empty()) {
    spdlog::info("metrics.csv writes again (the last error was: {})", last_metrics_error_);
    last_metrics_error_.clear();
  }
  const TrainOptions& train = config_.train;
  const double eta = std::min(static_cast<double>(train.total_env_steps - learner_->env_steps()) /
                                  std::max(steps_per_sec_, 1e-9),
                              train.max_wall_s - now);
  spdlog::info(
      "iter {} | steps {} | {:.0f} steps/s | return {:.2f} | success {:.1f}% ({} "
      "episodes) | entropy {:.3f} | ETA {}",
      counters_.iterations, learner_->env_steps(), steps_per_sec_, row.mean_return,
      100.0 * row.success_rate, window_.size(), last_stats_.entropy, FormatDuration(eta));
  last_log_s_ = now;
  steps_at_last_log_ = learner_->env_steps();
}

std::string TrainingSession::StopReason() const {
  const TrainOptions& train = config_.train;
  if (learner_->env_steps() >= train.total_env_steps) return "total_env_steps";
  if (wall_s() >= train.max_wall_s) return "max_wall_s";
  if (window_.full() && window_.success_rate() >= train.target_success_rate)
    return "target_success_rate";
  return "";
}

proto::Checkpoint TrainingSession::MakeCheckpointNow() {
  counters_.wall_s = wall_s();
  // Workers own their collectors' RNGs (a resumed run's workers start fresh episodes); serial
  // mode's collector state comes from its source.
  return MakeCheckpoint(*learner_, counters_, window_, collector_rng_ ? collector_rng_() : "",
                        config_yaml_);
}

void TrainingSession::HoldBestCandidate() {
  best_candidate_ = MakeCheckpointNow();
}

void TrainingSession::NoteEvalSuccess(double rate) {
  pending_eval_success_ = rate;
  std::optional<proto::Checkpoint> candidate = std::move(best_candidate_);
  best_candidate_.reset();
  // The best rate is checkpointed (counters), so a resumed run keeps a better earlier best.pb.
  if (!candidate || rate <= counters_.best_eval_rate) return;
  counters_.best_eval_rate = rate;
  candidate->mutable_counters()->set_best_eval_rate(rate);
  (void)WriteBest(std::move(*candidate));
}

bool TrainingSession::WriteBest(proto::Checkpoint best) {
  try {
    best_checkpoint_ = store_.WriteAs(best, "best.pb").string();
  } catch (const std::exception& e) {  // a full or read-only disk: training goes on
    NoteCheckpointError(std::string("best.pb not written: ") + e.what());
    unwritten_best_ = std::move(best);
    return false;
  }
  unwritten_best_.reset();
  spdlog::info("best so far: {:.1f}% on the training routes at iteration {} -> {}",
               100.0 * best.counters().best_eval_rate(), best.counters().iterations(),
               best_checkpoint_);
  return true;
}

Status TrainingSession::SaveCheckpoint() {
  try {
    const auto path = store_.Write(MakeCheckpointNow(), counters_.iterations);
    last_checkpoint_ = path.string();
  } catch (const std::exception& e) {
    // A full or read-only disk must not end the run: the previous checkpoints stay, and the
    // next one retries.
    NoteCheckpointError(std::string("checkpoint not written: ") + e.what());
    return Status::IoError(last_checkpoint_error_);
  }
  // A best.pb that could not be written is retried here until it is, its error kept until then
  // (else the run's best would be lost for good and the status would say all is well).
  if (unwritten_best_ && !WriteBest(*unwritten_best_))
    return Status::IoError(last_checkpoint_error_);
  if (!last_checkpoint_error_.empty()) {
    spdlog::info("checkpoints are written again: {} (the last error was: {})", last_checkpoint_,
                 last_checkpoint_error_);
    last_checkpoint_error_.clear();
  }
  return Status::Ok();
}

void TrainingSession::NoteCheckpointError(const std::string& error) {
  spdlog::error("{}; training goes on", error);
  last_checkpoint_error_ = error;
}

}  // namespace dronerl

// MakeCheckpoint / CheckCheckpointFits / RestoreCheckpoint.
#include "common/rl/training_state.h"

#include <stdexcept>

#include "common/base/build_info.h"
#include "common/config/options_yaml.h"
#include "common/rl/policy_weights.h"
#include "common/sim/observation_layout.h"

namespace dronerl {

proto::Checkpoint MakeCheckpoint(const A2CLearner& learner, const TrainingCounters& counters,
                                 const EpisodeWindow& window, const std::string& collector_rng,
                                 const std::string& config_yaml) {
  proto::Checkpoint c;
  *c.mutable_weights() = ToProto(learner.net(), learner.normalizer(), learner.version());
  auto* opt = c.mutable_optimizer();
  opt->set_kind(learner.optimizer().kind());
  opt->set_step(learner.optimizer().step_count());
  opt->mutable_first()->Add(learner.optimizer().first_moment().begin(),
                            learner.optimizer().first_moment().end());
  opt->mutable_second()->Add(learner.optimizer().second_moment().begin(),
                             learner.optimizer().second_moment().end());
  auto* k = c.mutable_counters();
  k->set_env_steps(learner.env_steps());
  k->set_iterations(counters.iterations);
  k->set_episodes(counters.episodes);
  k->set_skipped_updates(learner.skipped_updates());
  k->set_wall_s(counters.wall_s);
  k->set_best_eval_rate(counters.best_eval_rate);
  c.set_config_yaml(config_yaml);
  c.set_collector_rng(collector_rng);
  c.set_build(std::string(BuildLine()));
  for (double r : window.returns()) c.mutable_recent()->add_returns(r);
  for (Outcome o : window.outcomes()) c.mutable_recent()->add_outcomes(static_cast<int>(o));
  return c;
}

Status CheckCheckpointFits(const proto::Checkpoint& c, const A2CLearner& learner) {
  PolicySnapshot snapshot;
  const NetworkShape& shape = learner.net().shape();
  if (c.weights().actor_only())
    return Status::Mismatch("weights: actor only (a broadcast, not a checkpoint)");
  if (Status s = FromProto(c.weights(), &snapshot, &shape); !s.ok()) return s;
  const auto& o = c.optimizer();
  if (o.kind() != learner.optimizer().kind())
    return Status::Mismatch("optimizer " + o.kind() + ", configured " + learner.optimizer().kind());
  if (static_cast<size_t>(o.second_size()) != learner.optimizer().second_moment().size() ||
      static_cast<size_t>(o.first_size()) != learner.optimizer().first_moment().size())
    return Status::Mismatch("optimizer state does not match the parameter count");
  if (c.recent().returns_size() != c.recent().outcomes_size())
    return Status::InvalidArgument("recent-episode window is inconsistent");
  if (c.counters().env_steps() < 0 || c.counters().iterations() < 0)
    return Status::InvalidArgument("negative counters");
  return Status::Ok();
}

Status CheckCheckpointObservation(const proto::Checkpoint& c, const EnvOptions& configured) {
  if (c.config_yaml().empty()) return Status::Ok();
  EnvOptions trained;
  try {
    // Only the env section decides what the policy reads; the rest is the programs' business.
    trained =
        ParseOptionsSection<EnvOptions>(c.config_yaml(), "env", "the checkpoint's saved config");
  } catch (const ConfigError& e) {
    return Status::InvalidArgument(e.what());
  }
  if (trained.kind != configured.kind)
    return Status::Mismatch("its policy was trained on env.kind " + trained.kind +
                            ", this config is " + configured.kind);
  if (trained.kind != "drone") return Status::Ok();
  const std::string was = ObservationLayoutKey(trained), now = ObservationLayoutKey(configured);
  if (was == now) return Status::Ok();
  return Status::Mismatch(
      "its policy reads another observation (env.sensors.range or history differs): trained on " +
      was + "; this config gives " + now);
}

void RestoreCheckpoint(const proto::Checkpoint& c, A2CLearner* learner, TrainingCounters* counters,
                       EpisodeWindow* window) {
  if (const Status s = CheckCheckpointFits(c, *learner); !s.ok())
    throw std::invalid_argument(s.message());
  PolicySnapshot snapshot;
  const NetworkShape& shape = learner->net().shape();
  if (const Status s = FromProto(c.weights(), &snapshot, &shape); !s.ok())
    throw std::logic_error(s.message());  // CheckCheckpointFits passed it
  OptimizerOptions oo;
  oo.kind = c.optimizer().kind();
  Optimizer optimizer(oo, snapshot.net.param_count());
  optimizer.SetState(c.optimizer().kind(), c.optimizer().step(),
                     {c.optimizer().first().begin(), c.optimizer().first().end()},
                     {c.optimizer().second().begin(), c.optimizer().second().end()});
  learner->Restore(snapshot.net, snapshot.norm, snapshot.version, optimizer,
                   c.counters().env_steps(), c.counters().skipped_updates());
  counters->iterations = c.counters().iterations();
  counters->episodes = c.counters().episodes();
  counters->wall_s = c.counters().wall_s();
  // Checkpoints written before the field existed read 0: no rate then.
  counters->best_eval_rate =
      c.counters().has_best_eval_rate() ? c.counters().best_eval_rate() : -1.0;
  for (int i = 0; i < c.recent().returns_size(); ++i) {
    const int o = c.recent().outcomes(i);
    window->Add(c.recent().returns(i),
                (o >= 0 && o < kOutcomeCount) ? static_cast<Outcome>(o) : Outcome::kRunning);
  }
}

}  // namespace dronerl

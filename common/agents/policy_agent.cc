// PolicyAgent: greedy actions of the actor over normalised observations.
#include "common/agents/policy_agent.h"

#include <stdexcept>

namespace dronerl {

PolicyAgent::PolicyAgent(std::shared_ptr<const PolicySnapshot> policy)
    : policy_(std::move(policy)), obs_(kDroneObservationSize), norm_obs_(kDroneObservationSize) {
  const NetworkShape& shape = policy_->net.shape();
  if (shape.obs_size != kDroneObservationSize || shape.action_count != kDroneActionCount)
    throw std::invalid_argument("the policy (" + shape.ToString() +
                                ") does not fit the drone (obs " +
                                std::to_string(kDroneObservationSize) + ", actions " +
                                std::to_string(kDroneActionCount) + ")");
}

RouteResult PolicyAgent::Fly(DroneEnv& env, const Route& route, uint64_t noise_seed) {
  env.Reset(route, noise_seed, obs_);
  trajectory_.clear();
  StepResult step;
  do {
    policy_->norm.Normalize(obs_, norm_obs_);
    policy_->net.Logits(Eigen::Map<const MatrixRM>(norm_obs_.data(), 1, kDroneObservationSize),
                        &logits_);
    step = env.Step(GreedyAction({logits_.data(), static_cast<size_t>(logits_.cols())}), obs_);
    if (record_) trajectory_.push_back(env.position());
  } while (!step.done());
  const EpisodeSummary s = env.summary();
  RouteResult r;
  r.outcome = s.outcome;
  r.flight_time_s = s.sim_time_s;
  r.path_length_m = s.path_length_m;
  r.steps = s.steps;
  r.episode_return = s.episode_return;
  return r;
}

}  // namespace dronerl

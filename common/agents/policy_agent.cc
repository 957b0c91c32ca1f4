// PolicyAgent: the actor's greedy (or sampled) actions over normalised observations.
#include "common/agents/policy_agent.h"

#include <random>
#include <stdexcept>

#include "common/base/uniform_unit.h"
#include "common/nn/finite_observation.h"

namespace dronerl {

PolicyAgent::PolicyAgent(std::shared_ptr<const PolicySnapshot> policy, bool sample)
    : policy_(std::move(policy)),
      obs_size_(static_cast<size_t>(policy_->net.shape().obs_size)),
      norm_obs_(obs_size_),
      sample_(sample) {
  const NetworkShape& shape = policy_->net.shape();
  // A drone frame holds the state and the suite's range sensors (observation_layout.h); Begin
  // checks the whole size against the env it flies.
  if (shape.obs_size < kDroneStateSize || shape.action_count != kDroneActionCount)
    throw std::invalid_argument(
        "the policy (" + shape.ToString() + ") does not fit the drone (obs at least " +
        std::to_string(kDroneStateSize) + ", actions " + std::to_string(kDroneActionCount) + ")");
}

void PolicyAgent::Begin(DroneEnv& env, std::span<const float> obs, uint64_t noise_seed) {
  if (env.observation_size() != static_cast<int>(obs_size_))
    throw std::invalid_argument("the policy takes " + std::to_string(obs_size_) +
                                " observation floats, the drone env gives " +
                                std::to_string(env.observation_size()) +
                                " (env.sensors.range or history differs from the training config)");
  trajectory_.clear();
  readings_.clear();
  if (record_) readings_.push_back(ReadFlight(env, obs));
  // Its own stream, apart from the sensor noise's (which noise_seed also seeds).
  action_rng_.seed(noise_seed ^ 0x5a3c9e1d27b4f608ULL);
  state_.assign(static_cast<size_t>(policy_->net.shape().actor_state_size()), 0.0f);  // new episode
}

DroneCommand PolicyAgent::Decide(DroneEnv& /*env*/, std::span<const float> obs) {
  int action = 0;
  if (const Status s = Act(obs, action_rng_, &action); !s.ok())
    throw std::runtime_error("the policy agent got a bad observation from the drone env: " +
                             s.message());
  return DroneCommand::Action(action);
}

void PolicyAgent::Stepped(DroneEnv& env, std::span<const float> obs, const StepResult& /*step*/) {
  if (!record_) return;
  trajectory_.push_back(env.position());
  readings_.push_back(ReadFlight(env, obs));
}

Status PolicyAgent::Act(std::span<const float> obs, std::mt19937_64& rng, int* action) {
  if (obs.size() != obs_size_)
    return Status::InvalidArgument("the policy takes " + std::to_string(obs_size_) +
                                   " observation floats, not " + std::to_string(obs.size()));
  if (Status s = CheckFiniteObservations(obs, obs.size()); !s.ok()) return s;
  policy_->norm.Normalize(obs, norm_obs_);
  const NetworkShape& shape = policy_->net.shape();
  if (state_.size() != static_cast<size_t>(shape.actor_state_size()))
    state_.assign(static_cast<size_t>(shape.actor_state_size()), 0.0f);
  logits_.resize(static_cast<size_t>(shape.action_count));
  policy_->net.ActorStep(norm_obs_.data(), norm_obs_.size(), 1, state_.data(), state_.size(),
                         logits_.data());
  const std::span<const float> logits{logits_};
  *action = sample_ ? SampleAction(logits, UniformUnit(rng)) : GreedyAction(logits);
  return Status::Ok();
}

}  // namespace dronerl

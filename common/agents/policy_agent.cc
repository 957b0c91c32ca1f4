// PolicyAgent: the actor's greedy (or sampled) actions over normalised observations.
#include "common/agents/policy_agent.h"

#include <random>
#include <stdexcept>

#include "common/base/uniform_unit.h"

namespace dronerl {

PolicyAgent::PolicyAgent(std::shared_ptr<const PolicySnapshot> policy, bool sample)
    : policy_(std::move(policy)),
      obs_(static_cast<size_t>(policy_->net.shape().obs_size)),
      norm_obs_(obs_.size()),
      sample_(sample) {
  const NetworkShape& shape = policy_->net.shape();
  // A drone frame holds the state and the suite's range sensors (observation_layout.h); Fly
  // checks the whole size against the env it flies.
  if (shape.obs_size < kDroneStateSize || shape.action_count != kDroneActionCount)
    throw std::invalid_argument(
        "the policy (" + shape.ToString() + ") does not fit the drone (obs at least " +
        std::to_string(kDroneStateSize) + ", actions " + std::to_string(kDroneActionCount) + ")");
}

RouteResult PolicyAgent::Fly(DroneEnv& env, const Route& route, uint64_t noise_seed) {
  if (env.observation_size() != static_cast<int>(obs_.size()))
    throw std::invalid_argument("the policy takes " + std::to_string(obs_.size()) +
                                " observation floats, the drone env gives " +
                                std::to_string(env.observation_size()) +
                                " (env.sensors.range or history differs from the training config)");
  env.Reset(route, noise_seed, obs_);
  trajectory_.clear();
  readings_.clear();
  if (record_) readings_.push_back(ReadFlight(env, obs_));
  StepResult step;
  // Its own stream, apart from the sensor noise's (which noise_seed also seeds).
  std::mt19937_64 actions(noise_seed ^ 0x5a3c9e1d27b4f608ULL);
  const NetworkShape& shape = policy_->net.shape();
  state_.assign(static_cast<size_t>(shape.actor_state_size()), 0.0f);  // a new episode
  logits_.resize(shape.action_count);
  do {
    policy_->norm.Normalize(obs_, norm_obs_);
    policy_->net.ActorStep(norm_obs_.data(), norm_obs_.size(), 1, state_.data(), state_.size(),
                           logits_.data());
    const std::span<const float> logits{logits_};
    step =
        env.Step(sample_ ? SampleAction(logits, UniformUnit(actions)) : GreedyAction(logits), obs_);
    if (record_) {
      trajectory_.push_back(env.position());
      readings_.push_back(ReadFlight(env, obs_));
    }
  } while (!step.done());
  return RouteResultFromEpisode(env.summary());
}

}  // namespace dronerl

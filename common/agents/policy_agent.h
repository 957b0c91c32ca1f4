// The trained policy as a RouteAgent: each decision normalises the observation with the
// snapshot's normaliser and takes the greedy (most probable) action, or one drawn from the
// actor's distribution. A recurrent actor's state starts at zero with each flight (Begin) and
// moves on with every decision.
#pragma once

#include <memory>
#include <random>
#include <span>

#include "common/agents/flight_readings.h"
#include "common/agents/route_eval.h"
#include "common/base/status.h"
#include "common/rl/policy_weights.h"

namespace dronerl {

class PolicyAgent : public RouteAgent {
 public:
  // Shares the snapshot (read-only) with the other threads' agents. Throws
  // std::invalid_argument when the policy does not fit the drone's observation/action sizes.
  // `sample`: draw each action from softmax(logits) with an RNG seeded by the route's
  // noise_seed, so a route flies the same way every time (eval.sample_actions).
  explicit PolicyAgent(std::shared_ptr<const PolicySnapshot> policy, bool sample = false);
  // Zeroes the recurrent state and seeds the action RNG from `noise_seed` (its own stream,
  // apart from the sensor noise's). Throws std::invalid_argument when the env's observation
  // size is not the policy's.
  void Begin(DroneEnv& env, std::span<const float> obs, uint64_t noise_seed) override;
  // Act's action. Throws std::runtime_error when the env gives an observation that is not
  // finite (Act's error; FlyRoutes passes it on, and a worker answers the task with it).
  DroneCommand Decide(DroneEnv& env, std::span<const float> obs) override;
  // Records the step when recording.
  void Stepped(DroneEnv& env, std::span<const float> obs, const StepResult& step) override;

  // The action for one raw observation (the policy's obs_size floats): the greedy one, or one
  // drawn with `rng` when sampling. InvalidArgument, and no action, when a float is NaN or
  // infinite, or the size is wrong. A recurrent actor's state moves on with each call (Begin
  // zeroes it when a flight starts). Not thread-safe (the agent's scratch).
  Status Act(std::span<const float> obs, std::mt19937_64& rng, int* action);

  // Records the drone's position after every control step of the next flights (for traces),
  // and its readings: readings()[0] at the start, readings()[i + 1] after step i.
  void set_record_trajectory(bool on) { record_ = on; }
  const std::vector<Eigen::Vector3d>& trajectory() const { return trajectory_; }
  const std::vector<FlightReadings>& readings() const { return readings_; }

 private:
  std::shared_ptr<const PolicySnapshot> policy_;
  size_t obs_size_;  // the policy's observation floats
  std::vector<float> norm_obs_;
  std::vector<float> state_;  // a recurrent actor's state, zero when a flight starts
  std::vector<float> logits_;
  bool sample_ = false;
  std::mt19937_64 action_rng_;  // the flight's action draws, seeded at Begin
  bool record_ = false;
  std::vector<Eigen::Vector3d> trajectory_;
  std::vector<FlightReadings> readings_;
};

}  // namespace dronerl

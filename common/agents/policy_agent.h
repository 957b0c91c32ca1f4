// The trained policy as a RouteAgent: normalise the observation with the snapshot's
// normaliser, take the greedy (most probable) action, or one drawn from the actor's
// distribution, step, until the episode ends. A recurrent actor's state starts at zero with
// each flight and moves on with every step.
#pragma once

#include <memory>

#include "common/agents/flight_readings.h"
#include "common/agents/route_eval.h"
#include "common/rl/policy_weights.h"

namespace dronerl {

class PolicyAgent : public RouteAgent {
 public:
  // Shares the snapshot (read-only) with the other threads' agents. Throws
  // std::invalid_argument when the policy does not fit the drone's observation/action sizes.
  // `sample`: draw each action from softmax(logits) with an RNG seeded by the route's
  // noise_seed, so a route flies the same way every time (eval.sample_actions).
  explicit PolicyAgent(std::shared_ptr<const PolicySnapshot> policy, bool sample = false);
  RouteResult Fly(DroneEnv& env, const Route& route, uint64_t noise_seed) override;

  // Records the drone's position after every control step of the next flights (for traces),
  // and its readings: readings()[0] at the start, readings()[i + 1] after step i.
  void set_record_trajectory(bool on) { record_ = on; }
  const std::vector<Eigen::Vector3d>& trajectory() const { return trajectory_; }
  const std::vector<FlightReadings>& readings() const { return readings_; }

 private:
  std::shared_ptr<const PolicySnapshot> policy_;
  std::vector<float> obs_, norm_obs_;
  std::vector<float> state_;  // a recurrent actor's state, zero when a flight starts
  std::vector<float> logits_;
  bool sample_ = false;
  bool record_ = false;
  std::vector<Eigen::Vector3d> trajectory_;
  std::vector<FlightReadings> readings_;
};

}  // namespace dronerl

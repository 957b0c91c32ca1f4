// N drones in one town (env.swarm.drones): one CollisionWorld holds the town and every drone's
// sphere, so each drone's range sensors, depth grid and the A* agent's LiDAR see the others,
// and Bullet's broadphase finds the contacts between them. Each drone is a slot with its own
// route, episodes and observation (a DroneEnv on the shared world), and all move in lock-step:
//   a command per flying drone -> each physics step: every drone moves, then every contact is
//   checked -> each drone's reward and observation
// A contact between two drones ends both episodes (Outcome::kDroneContact). A drone whose
// episode ends leaves the world at once. Training (Env's ResetAgent) starts the slot's next
// episode right away, on a route whose start is clear of the others, so the world keeps N
// drones; evaluation (StartFlight) flies the routes it is given. The moving obstacles follow
// the swarm's clock, not an episode's. A swarm flies one town (env.town.train_seeds empty).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "common/sim/collision_world.h"
#include "common/sim/drone_env.h"
#include "common/sim/env.h"
#include "common/sim/world.h"

namespace dronerl {

class SwarmEnv : public Env {
 public:
  // world->options().swarm.drones drones, none flying yet.
  explicit SwarmEnv(std::shared_ptr<const World> world);

  int observation_size() const override { return drones_[0]->observation_size(); }
  int actor_observation_size() const override { return drones_[0]->actor_observation_size(); }
  int action_count() const override { return kDroneActionCount; }
  int agent_count() const override { return static_cast<int>(drones_.size()); }

  // A swarm has no single agent: these throw std::logic_error (ResetAgent, StepAgents).
  void Reset(uint64_t episode_seed, std::span<float> obs) override;
  StepResult Step(int action, std::span<float> obs) override;
  EpisodeSummary summary() const override { return agent_summary(0); }

  // obs in ResetAgent and StartFlight: drone k's own observation.
  // Training: drone k's next episode, on the first of a few route draws from episode_seed whose
  // start is env.swarm.separation_m from every other drone (else the clearest of them).
  void ResetAgent(int k, uint64_t episode_seed, std::span<float> obs) override;
  // Every drone's action, then Advance. obs: agent_count() observations back to back.
  void StepAgents(std::span<const int> actions, std::span<float> obs,
                  std::span<StepResult> results) override;
  EpisodeSummary agent_summary(int k) const override { return drones_[k]->summary(); }

  // Evaluation: drone k flies `route` from its start (a DroneEnv::Reset onto it).
  void StartFlight(int k, const Route& route, uint64_t noise_seed, std::span<float> obs);
  // Drone k's next decision: an action or a velocity set-point (as DroneEnv's Step and
  // StepVelocity). std::logic_error when drone k is not flying.
  void Command(int k, int action);
  void CommandVelocity(int k, const Eigen::Vector3d& setpoint_mps);
  // One control step of every flying drone, each commanded since the last Advance
  // (std::logic_error otherwise). Writes the flying drones' observations (obs[k]) and results.
  void Advance(std::span<float> obs, std::span<StepResult> results);

  bool flying(int k) const { return drones_[k]->running(); }
  // Drone k as agents read it: position, velocity, route, its view of the town.
  DroneEnv& drone(int k) { return *drones_[k]; }
  const DroneEnv& drone(int k) const { return *drones_[k]; }
  double clock_s() const { return clock_s_; }

 private:
  // Drone k's neighbours sensor and nearest other drone, seen from `position` / `velocity`.
  SwarmView ViewOf(int k, const Eigen::Vector3d& position, const Eigen::Vector3d& velocity);
  void StartDrone(int k, const Route& route, uint64_t noise_seed, std::span<float> obs);
  void Park(int k);  // drone k leaves the world
  std::span<float> ObsOf(std::span<float> obs, int k) const;

  std::shared_ptr<const World> world_;
  CollisionWorld collision_;
  std::vector<std::unique_ptr<DroneEnv>> drones_;
  std::vector<uint8_t> commanded_;
  std::vector<uint8_t> active_;    // flying in this Advance's physics steps
  std::vector<uint8_t> in_world_;  // its body is in the CollisionWorld
  std::vector<Outcome> outcomes_;
  double clock_s_ = 0.0;
  // ViewOf's scratch.
  std::vector<float> neighbours_;
  std::vector<std::pair<double, int>> by_distance_;
};

}  // namespace dronerl

// The drone navigation task as an Env: fly a route of the shared World from start to target
// through the town. One DroneEnv per thread; it owns its CollisionWorld, drone, wind and
// sensors.
//   action / velocity set-point -> physics steps (moving obstacles moved and collisions checked
//   at each) -> reward, outcome -> sensors -> observation
//
//   auto world = World::Build(config.env);         // once per process, shared by all envs
//   DroneEnv env(world);                           // one per thread
//   std::vector<float> obs(env.observation_size());  // layout: observation_layout.h
//   env.Reset(episode_seed, obs);                  // training; or Reset(world->route("eval", i),
//   StepResult r = env.Step(kPlusX, obs);          //   noise_seed, obs); or StepVelocity(v, obs)
//   if (r.done()) report(env.summary());           // then Reset before the next Step
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "common/sim/collision_world.h"
#include "common/sim/drone_dynamics.h"
#include "common/sim/env.h"
#include "common/sim/observation_layout.h"
#include "common/sim/range_sensor.h"
#include "common/sim/training_towns.h"
#include "common/sim/wind.h"
#include "common/sim/world.h"

namespace dronerl {

class SwarmEnv;

// What a swarm (swarm_env.h) tells one drone's observation: the neighbours sensor's floats
// (env.sensors.neighbours) and the nearest other drone's distance (its proximity penalty).
struct SwarmView {
  std::span<const float> neighbours;
  double nearest_drone_m = std::numeric_limits<double>::infinity();
};

class DroneEnv : public Env {
 public:
  // Shares `world` (immutable); builds this env's own CollisionWorld from its town. With
  // `towns`, each training episode flies a town drawn from them (evaluation routes always fly
  // `world`); the CollisionWorld is rebuilt only when the drawn town changes.
  explicit DroneEnv(std::shared_ptr<const World> world,
                    std::shared_ptr<const TrainingTowns> towns = nullptr);

  int observation_size() const override { return observation_size_; }
  int actor_observation_size() const override { return DroneActorObservationSize(options_); }
  int action_count() const override { return kDroneActionCount; }

  // A training episode: the town (with training towns) and the route, train_routes()[uniform
  // draw], come from episode_seed, and so does the sensor noise. obs.size() must be >=
  // observation_size() (std::invalid_argument).
  void Reset(uint64_t episode_seed, std::span<float> obs) override;

  // A given route (evaluation) of the env's own world, with the given noise seed.
  void Reset(const Route& route, uint64_t noise_seed, std::span<float> obs);

  // One decision: applies a DroneAction (drone_dynamics.h), runs
  // drone.physics_steps_per_control physics steps, checking obstacle, floor, world limits and
  // the target radius at each, then the timeout. Reward = progress_scale * metres gained
  // towards the target, plus reach_bonus or the failure's penalty at the step that ends it.
  // Throws std::invalid_argument for an action outside [0, 6), std::logic_error when the
  // episode is over or never started (Reset first).
  StepResult Step(int action, std::span<float> obs) override;

  // The same decision with a continuous velocity set-point (the A* agent), under the same
  // limits. Throws std::invalid_argument when a component is not finite.
  StepResult StepVelocity(const Eigen::Vector3d& setpoint_mps, std::span<float> obs);

  EpisodeSummary summary() const override { return summary_; }

  // What the A* agent and tools need. References stay valid for the env's lifetime.
  // The world being flown: the env's own, or a training town during a training episode.
  const World& world() const { return *world_; }
  const std::shared_ptr<const World>& shared_world() const { return world_; }
  int town_switches() const { return town_switches_; }  // CollisionWorld rebuilds (training)
  // The town as this drone's sensors see it (in a swarm: the others, not itself).
  CollisionWorld& collision_world() { return collision(); }
  const DroneState& state() const { return drone_.state(); }
  const Eigen::Vector3d& position() const { return drone_.state().position; }
  const Eigen::Vector3d& velocity() const { return drone_.state().velocity; }
  const Eigen::Vector3d& setpoint() const { return drone_.setpoint(); }
  const Wind& wind() const { return wind_; }  // env.wind: the air at the last physics step
  const Route& route() const { return route_; }
  double sim_time_s() const { return sim_time_s_; }
  double control_dt_s() const { return control_dt_s_; }
  bool running() const { return running_; }

 private:
  // A swarm's drone k (SwarmEnv builds them): flies `swarm_world`, shared with the others,
  // whose clock moves the moving obstacles.
  friend class SwarmEnv;
  DroneEnv(std::shared_ptr<const World> world, std::shared_ptr<const TrainingTowns> towns,
           CollisionWorld* swarm_world, int drone_index);
  CollisionWorld& collision() {
    if (swarm_world_ == nullptr) return *collision_;
    swarm_world_->SetViewer(drone_index_);
    return *swarm_world_;
  }
  void Start(const Route& route, uint64_t noise_seed, std::span<float> obs,
             const SwarmView& view = {});
  // The drone's route draw for a training episode (the town drawn first, with towns_).
  const Route& TrainingRoute(uint64_t episode_seed, uint64_t* noise_seed);
  void CheckCommand(std::span<float> obs) const;  // before a step: running, obs large enough
  StepResult Advance(std::span<float> obs);       // the physics steps after the set-point changed
  void PhysicsStep();                             // one physics step of the drone and its clock
  Outcome CheckPhysicsStep();                     // the outcome after one physics step, if any
  // The step's end: the timeout, the reward, the observation.
  StepResult FinishStep(Outcome outcome, std::span<float> obs, const SwarmView& view = {});
  void WriteObservation(std::span<float> obs, bool first, const SwarmView& view);
  // env.reward's optional per-step penalties.
  double ShapingPenalty(float front_m, double nearest_drone_m) const;
  void FlyWorld(std::shared_ptr<const World> world, int town_index);
  void CheckObsSize(std::span<float> obs) const;

  std::shared_ptr<const World> home_;  // the env's own world: evaluation routes
  std::shared_ptr<const TrainingTowns> towns_;
  std::shared_ptr<const World> world_;  // the world being flown
  int town_index_ = -1;                 // world_'s index in towns_, -1 for home_
  int town_switches_ = 0;
  const EnvOptions& options_;  // home_'s; every training town has the same but its seed
  int observation_size_;
  std::optional<CollisionWorld> collision_;  // the env's own; empty for a swarm's drone
  CollisionWorld* swarm_world_ = nullptr;    // a swarm's, shared
  int drone_index_ = -1;                     // in the swarm
  std::vector<float> history_;               // the previous frames, newest first
  DroneDynamics drone_;
  Wind wind_;
  std::vector<RangeSensor> range_;  // env.sensors.range then the depth grid, in frame order
  int front_index_ = -1;            // the sensor named front, which the proximity penalty reads
  int frame_size_;
  Route route_;
  double control_dt_s_;
  double sim_time_s_ = 0.0;
  double distance_to_target_m_ = 0.0;
  bool running_ = false;
  EpisodeSummary summary_;
};

}  // namespace dronerl

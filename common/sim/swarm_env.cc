// SwarmEnv: N DroneEnvs on one shared CollisionWorld, stepped in lock-step.
#include "common/sim/swarm_env.h"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/base/split_mix64.h"
#include "common/sim/observation_layout.h"

namespace dronerl {
namespace {

// Route draws per training episode before the clearest one is taken.
constexpr int kRouteDraws = 16;

}  // namespace

SwarmEnv::SwarmEnv(std::shared_ptr<const World> world)
    : world_(std::move(world)), collision_(world_->town()) {
  const EnvOptions& options = world_->options();
  const int n = options.swarm.drones;
  collision_.AddDrones(n, options.drone.radius_m);
  for (int k = 0; k < n; ++k)
    drones_.push_back(std::unique_ptr<DroneEnv>(new DroneEnv(world_, nullptr, &collision_, k)));
  commanded_.assign(n, 0);
  active_.assign(n, 0);
  in_world_.assign(n, 0);
  outcomes_.assign(n, Outcome::kRunning);
  neighbours_.resize(static_cast<size_t>(kNeighbourFloats) *
                     static_cast<size_t>(options.sensors.neighbours));
}

void SwarmEnv::Reset(uint64_t, std::span<float>) {
  throw std::logic_error("a swarm of " + std::to_string(agent_count()) +
                         " drones resets one drone at a time: SwarmEnv::ResetAgent");
}

StepResult SwarmEnv::Step(int, std::span<float>) {
  throw std::logic_error("a swarm of " + std::to_string(agent_count()) +
                         " drones steps all its drones at once: SwarmEnv::StepAgents");
}

std::span<float> SwarmEnv::ObsOf(std::span<float> obs, int k) const {
  const size_t size = static_cast<size_t>(observation_size());
  if (obs.size() < size * drones_.size())
    throw std::invalid_argument("a swarm of " + std::to_string(drones_.size()) + " drones writes " +
                                std::to_string(size * drones_.size()) +
                                " observation floats; the buffer holds " +
                                std::to_string(obs.size()));
  return obs.subspan(static_cast<size_t>(k) * size, size);
}

SwarmView SwarmEnv::ViewOf(int k, const Eigen::Vector3d& position,
                           const Eigen::Vector3d& velocity) {
  SwarmView view;
  const EnvOptions& options = world_->options();
  if (neighbours_.empty() && options.reward.drone_proximity_penalty <= 0) return view;
  // A sensor's arithmetic over the others' centres (contacts are Bullet's): O(N) per drone.
  by_distance_.clear();
  for (int j = 0; j < agent_count(); ++j) {
    if (j == k || !in_world_[j]) continue;
    const double d = (drones_[j]->position() - position).norm();
    by_distance_.emplace_back(d, j);
    view.nearest_drone_m = std::min(view.nearest_drone_m, d);
  }
  const size_t wanted =
      std::min(by_distance_.size(), static_cast<size_t>(options.sensors.neighbours));
  std::partial_sort(by_distance_.begin(), by_distance_.begin() + static_cast<long>(wanted),
                    by_distance_.end());
  std::fill(neighbours_.begin(), neighbours_.end(), 0.0f);
  for (size_t i = 0; i < wanted; ++i) {
    const DroneEnv& other = *drones_[by_distance_[i].second];
    const Eigen::Vector3d dp = other.position() - position, dv = other.velocity() - velocity;
    float* out = neighbours_.data() + i * kNeighbourFloats;
    for (int a = 0; a < 3; ++a) {
      out[a] = static_cast<float>(dp[a]);
      out[3 + a] = static_cast<float>(dv[a]);
    }
  }
  view.neighbours = neighbours_;
  return view;
}

void SwarmEnv::StartDrone(int k, const Route& route, uint64_t noise_seed, std::span<float> obs) {
  DroneEnv& drone = *drones_[k];
  drone.Start(route, noise_seed, obs, ViewOf(k, route.start, Eigen::Vector3d::Zero()));
  collision_.MoveDrone(k, route.start);
  in_world_[k] = 1;
  commanded_[k] = 0;
}

void SwarmEnv::Park(int k) {
  collision_.ParkDrone(k);
  in_world_[k] = 0;
}

void SwarmEnv::ResetAgent(int k, uint64_t episode_seed, std::span<float> obs) {
  const double separation = world_->options().swarm.separation_m;
  DroneEnv& drone = *drones_[k];
  const Route* best = nullptr;
  uint64_t best_noise = 0;
  double best_clearance = -1.0;
  for (int draw = 0; draw < kRouteDraws; ++draw) {
    uint64_t noise = 0;
    const Route& route = drone.TrainingRoute(
        draw == 0 ? episode_seed : SplitMix64::Hash(episode_seed + static_cast<uint64_t>(draw)),
        &noise);
    double clearance = std::numeric_limits<double>::infinity();
    for (int j = 0; j < agent_count(); ++j)
      if (j != k && in_world_[j])
        clearance = std::min(clearance, (drones_[j]->position() - route.start).norm());
    if (clearance > best_clearance) {
      best = &route;
      best_noise = noise;
      best_clearance = clearance;
    }
    if (clearance >= separation) break;
  }
  StartDrone(k, *best, best_noise, obs);
}

void SwarmEnv::StartFlight(int k, const Route& route, uint64_t noise_seed, std::span<float> obs) {
  StartDrone(k, route, noise_seed, obs);
}

void SwarmEnv::Command(int k, int action) {
  if (!flying(k))
    throw std::logic_error("SwarmEnv::Command: drone " + std::to_string(k) + " is not flying");
  drones_[k]->drone_.ApplyAction(action);
  commanded_[k] = 1;
}

void SwarmEnv::CommandVelocity(int k, const Eigen::Vector3d& setpoint_mps) {
  if (!flying(k))
    throw std::logic_error("SwarmEnv::CommandVelocity: drone " + std::to_string(k) +
                           " is not flying");
  drones_[k]->drone_.SetVelocitySetpoint(setpoint_mps);
  commanded_[k] = 1;
}

void SwarmEnv::StepAgents(std::span<const int> actions, std::span<float> obs,
                          std::span<StepResult> results) {
  for (int k = 0; k < agent_count(); ++k)
    if (flying(k)) Command(k, actions[k]);
  Advance(obs, results);
}

void SwarmEnv::Advance(std::span<float> obs, std::span<StepResult> results) {
  const int n = agent_count();
  int flying_count = 0;
  for (int k = 0; k < n; ++k) {
    active_[k] = flying(k);
    if (!active_[k]) continue;
    if (!commanded_[k])
      throw std::logic_error("SwarmEnv::Advance: flying drone " + std::to_string(k) +
                             " has no command for this step");
    outcomes_[k] = Outcome::kRunning;
    ++flying_count;
  }
  const EnvOptions& options = world_->options();
  const double dt = drones_[0]->drone_.physics_dt_s();
  for (int i = 0; i < options.drone.physics_steps_per_control && flying_count > 0; ++i) {
    clock_s_ += dt;
    if (collision_.moving_count() > 0) collision_.SetTime(clock_s_);
    for (int k = 0; k < n; ++k)
      if (active_[k]) drones_[k]->PhysicsStep();
    for (int k = 0; k < n; ++k)
      if (active_[k]) collision_.MoveDrone(k, drones_[k]->position());
    // Every drone checked where all stand now; those that ended leave the world after.
    for (int k = 0; k < n; ++k)
      if (active_[k]) outcomes_[k] = drones_[k]->CheckPhysicsStep();
    for (int k = 0; k < n; ++k) {
      if (!active_[k] || outcomes_[k] == Outcome::kRunning) continue;
      active_[k] = 0;
      Park(k);
      --flying_count;
    }
  }
  for (int k = 0; k < n; ++k) {
    if (!flying(k)) continue;
    DroneEnv& drone = *drones_[k];
    results[k] = drone.FinishStep(outcomes_[k], ObsOf(obs, k),
                                  ViewOf(k, drone.position(), drone.velocity()));
    commanded_[k] = 0;
    if (results[k].done() && in_world_[k]) Park(k);  // a timeout ends it too
  }
}

}  // namespace dronerl

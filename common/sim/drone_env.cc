// DroneEnv: the drone, its two range sensors and its own CollisionWorld on a shared World.
#include "common/sim/drone_env.h"

#include <stdexcept>
#include <string>

namespace dronerl {
namespace {

// SplitMix64: spreads nearby episode seeds over the route set and the noise streams.
uint64_t Mix(uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

DroneEnv::DroneEnv(std::shared_ptr<const World> world)
    : world_(std::move(world)),
      options_(world_->options()),
      collision_(world_->town()),
      drone_(options_.drone),
      front_(RangeSensor::Front(options_.sensors)),
      bottom_(RangeSensor::Bottom(options_.sensors)),
      control_dt_s_(1.0 / options_.drone.control_hz) {}

void DroneEnv::CheckObsSize(std::span<float> obs) {
  if (obs.size() < static_cast<size_t>(kDroneObservationSize))
    throw std::invalid_argument("observation buffer holds " + std::to_string(obs.size()) +
                                " floats, DroneEnv writes " +
                                std::to_string(kDroneObservationSize));
}

void DroneEnv::Reset(uint64_t episode_seed, std::span<float> obs) {
  const auto& train = world_->train_routes();
  if (train.empty()) throw std::logic_error("DroneEnv::Reset: the world has no training routes");
  const uint64_t mixed = Mix(episode_seed);
  Reset(train[mixed % train.size()], Mix(mixed), obs);
}

void DroneEnv::Reset(const Route& route, uint64_t noise_seed, std::span<float> obs) {
  CheckObsSize(obs);
  route_ = route;
  drone_.Reset(route.start);
  front_.SeedNoise(Mix(noise_seed ^ 0x66726f6e74ULL));     // "front"
  bottom_.SeedNoise(Mix(noise_seed ^ 0x626f74746f6dULL));  // "bottom"
  sim_time_s_ = 0.0;
  distance_to_target_m_ = (route.target - route.start).norm();
  running_ = true;
  summary_ = EpisodeSummary{};
  WriteObservation(obs);
}

StepResult DroneEnv::Step(int action, std::span<float> obs) {
  if (!running_) throw std::logic_error("DroneEnv::Step after the episode ended: Reset first");
  CheckObsSize(obs);
  drone_.ApplyAction(action);
  return Advance(obs);
}

StepResult DroneEnv::StepVelocity(const Eigen::Vector3d& setpoint_mps, std::span<float> obs) {
  if (!running_) throw std::logic_error("DroneEnv::Step after the episode ended: Reset first");
  CheckObsSize(obs);
  drone_.SetVelocitySetpoint(setpoint_mps);
  return Advance(obs);
}

Outcome DroneEnv::CheckPhysicsStep() {
  const Eigen::Vector3d& p = drone_.state().position;
  const Contact contact = collision_.SphereContact(p, options_.drone.radius_m);
  if (contact.kind == ContactKind::kObstacle) return Outcome::kCollision;
  if (contact.kind == ContactKind::kFloor) return Outcome::kGroundContact;
  const AxisBox& limits = world_->town().limits;
  if (!limits.Contains(p)) return Outcome::kOutOfBounds;
  if ((route_.target - p).squaredNorm() <=
      options_.reward.target_radius_m * options_.reward.target_radius_m)
    return Outcome::kSuccess;
  return Outcome::kRunning;
}

StepResult DroneEnv::Advance(std::span<float> obs) {
  Outcome outcome = Outcome::kRunning;
  const double dt = drone_.physics_dt_s();
  for (int i = 0; i < options_.drone.physics_steps_per_control; ++i) {
    const Eigen::Vector3d before = drone_.state().position;
    drone_.PhysicsStep();
    summary_.path_length_m += (drone_.state().position - before).norm();
    sim_time_s_ += dt;
    outcome = CheckPhysicsStep();
    if (outcome != Outcome::kRunning) break;
  }
  // A small tolerance: the sum of physics steps may fall a rounding error short of the limit.
  if (outcome == Outcome::kRunning && sim_time_s_ >= options_.episode.max_flight_s - 1e-9)
    outcome = Outcome::kTimeout;

  const RewardOptions& r = options_.reward;
  const double distance = (route_.target - drone_.state().position).norm();
  double reward = r.progress_scale * (distance_to_target_m_ - distance);
  distance_to_target_m_ = distance;
  StepResult result;
  switch (outcome) {
    case Outcome::kRunning:
      break;
    case Outcome::kSuccess:
      reward += r.reach_bonus;
      break;
    case Outcome::kCollision:
      reward += r.crash_obstacle;
      break;
    case Outcome::kGroundContact:
      reward += r.crash_floor;
      break;
    case Outcome::kTimeout:
      reward += r.timeout;
      break;
    case Outcome::kOutOfBounds:
      reward += r.out_of_bounds;
      break;
  }
  result.reward = static_cast<float>(reward);
  result.outcome = outcome;
  result.truncated = outcome == Outcome::kTimeout;
  result.terminated = outcome != Outcome::kRunning && !result.truncated;
  running_ = outcome == Outcome::kRunning;

  summary_.outcome = outcome;
  summary_.episode_return += reward;
  summary_.steps += 1;
  summary_.sim_time_s = sim_time_s_;
  WriteObservation(obs);
  return result;
}

void DroneEnv::WriteObservation(std::span<float> obs) {
  const DroneState& s = drone_.state();
  const Eigen::Vector3d to_target = route_.target - s.position;
  obs[kObsDx] = static_cast<float>(to_target.x());
  obs[kObsDy] = static_cast<float>(to_target.y());
  obs[kObsDz] = static_cast<float>(to_target.z());
  obs[kObsVx] = static_cast<float>(s.velocity.x());
  obs[kObsVy] = static_cast<float>(s.velocity.y());
  obs[kObsVz] = static_cast<float>(s.velocity.z());
  obs[kObsPitch] = static_cast<float>(s.pitch_rad);
  obs[kObsYaw] = static_cast<float>(s.yaw_rad);
  obs[kObsRoll] = static_cast<float>(s.roll_rad);
  obs[kObsAltitude] = static_cast<float>(s.position.z());
  obs[kObsFront] = static_cast<float>(front_.Measure(collision_, s));
  obs[kObsBottom] = static_cast<float>(bottom_.Measure(collision_, s));
}

}  // namespace dronerl

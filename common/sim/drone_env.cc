// DroneEnv: the drone, its wind, its range sensors and its own CollisionWorld on a shared World.
#include "common/sim/drone_env.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "common/base/split_mix64.h"

namespace dronerl {
namespace {

// SplitMix64's hash: spreads nearby episode seeds over the route set and the noise streams.
uint64_t Mix(uint64_t x) {
  return SplitMix64::Hash(x);
}

// A range sensor's noise stream tag: its name's first 8 bytes packed big-endian (so "front" and
// "bottom" keep the paper suite's streams), the next 8 mixed in.
uint64_t NoiseTag(const std::string& name) {
  uint64_t head = 0, tail = 0;
  for (size_t i = 0; i < name.size(); ++i) {
    uint64_t& part = i < 8 ? head : tail;
    part = (part << 8) | static_cast<unsigned char>(name[i]);
  }
  return name.size() > 8 ? head ^ Mix(tail) : head;
}

int FrontIndex(const SensorOptions& options) {
  for (size_t i = 0; i < options.range.size(); ++i)
    if (options.range[i].name == "front") return static_cast<int>(i);
  return -1;
}

}  // namespace

DroneEnv::DroneEnv(std::shared_ptr<const World> world, std::shared_ptr<const TrainingTowns> towns)
    : DroneEnv(std::move(world), std::move(towns), nullptr, -1) {}

DroneEnv::DroneEnv(std::shared_ptr<const World> world, std::shared_ptr<const TrainingTowns> towns,
                   CollisionWorld* swarm_world, int drone_index)
    : home_(std::move(world)),
      towns_(std::move(towns)),
      world_(home_),
      options_(home_->options()),
      observation_size_(DroneObservationSize(options_)),
      swarm_world_(swarm_world),
      drone_index_(drone_index),
      history_(static_cast<size_t>(observation_size_ - DroneFrameSize(options_))),
      drone_(options_.drone),
      wind_(options_.wind, drone_.physics_dt_s()),
      range_(RangeSensorSuite(options_.sensors)),
      front_index_(FrontIndex(options_.sensors)),
      frame_size_(DroneFrameSize(options_)),
      control_dt_s_(1.0 / options_.drone.control_hz) {
  if (swarm_world_ == nullptr) collision_.emplace(home_->town());
}

void DroneEnv::CheckObsSize(std::span<float> obs) const {
  if (obs.size() < static_cast<size_t>(observation_size_))
    throw std::invalid_argument("observation buffer holds " + std::to_string(obs.size()) +
                                " floats, DroneEnv writes " + std::to_string(observation_size_));
}

void DroneEnv::FlyWorld(std::shared_ptr<const World> world, int town_index) {
  world_ = std::move(world);
  town_index_ = town_index;
  collision_.emplace(world_->town());  // about a microsecond per obstacle
  ++town_switches_;
}

const Route& DroneEnv::TrainingRoute(uint64_t episode_seed, uint64_t* noise_seed) {
  if (towns_) {
    const int index = towns_->IndexFor(episode_seed);
    if (index != town_index_) FlyWorld(towns_->Get(index), index);
  }
  const auto& train = world_->train_routes();
  if (train.empty()) throw std::logic_error("DroneEnv::Reset: the world has no training routes");
  const uint64_t mixed = Mix(episode_seed);
  *noise_seed = Mix(mixed);
  return train[mixed % train.size()];
}

void DroneEnv::Reset(uint64_t episode_seed, std::span<float> obs) {
  if (swarm_world_ != nullptr)
    throw std::logic_error("a swarm's drone starts through SwarmEnv (ResetAgent, StartFlight)");
  uint64_t noise_seed = 0;
  const Route& route = TrainingRoute(episode_seed, &noise_seed);
  Start(route, noise_seed, obs);
}

void DroneEnv::Reset(const Route& route, uint64_t noise_seed, std::span<float> obs) {
  if (swarm_world_ != nullptr)
    throw std::logic_error("a swarm's drone starts through SwarmEnv (ResetAgent, StartFlight)");
  if (town_index_ >= 0) FlyWorld(home_, -1);  // evaluation flies the env's own town
  Start(route, noise_seed, obs);
}

void DroneEnv::Start(const Route& route, uint64_t noise_seed, std::span<float> obs,
                     const SwarmView& view) {
  CheckObsSize(obs);
  route_ = route;
  drone_.Reset(route.start);
  const auto& named = options_.sensors.range;
  for (size_t i = 0; i < range_.size(); ++i) {
    const uint64_t tag =
        i < named.size() ? NoiseTag(named[i].name) : NoiseTag("depth") ^ Mix(i - named.size() + 1);
    range_[i].SeedNoise(Mix(noise_seed ^ tag));
  }
  if (wind_.enabled()) wind_.Reset(Mix(noise_seed ^ 0x77696e64ULL));  // "wind"
  sim_time_s_ = 0.0;
  // A pure function of time: of the episode's, or of a swarm's clock (the swarm sets it).
  if (swarm_world_ == nullptr && collision_->moving_count() > 0) collision_->SetTime(0.0);
  distance_to_target_m_ = (route.target - route.start).norm();
  running_ = true;
  summary_ = EpisodeSummary{};
  WriteObservation(obs, /*first=*/true, view);
}

void DroneEnv::CheckCommand(std::span<float> obs) const {
  if (swarm_world_ != nullptr)
    throw std::logic_error("a swarm's drone steps with the others: SwarmEnv::Advance");
  if (!running_) throw std::logic_error("DroneEnv::Step after the episode ended: Reset first");
  CheckObsSize(obs);
}

StepResult DroneEnv::Step(int action, std::span<float> obs) {
  CheckCommand(obs);
  drone_.ApplyAction(action);
  return Advance(obs);
}

StepResult DroneEnv::StepVelocity(const Eigen::Vector3d& setpoint_mps, std::span<float> obs) {
  CheckCommand(obs);
  drone_.SetVelocitySetpoint(setpoint_mps);
  return Advance(obs);
}

Outcome DroneEnv::CheckPhysicsStep() {
  const Eigen::Vector3d& p = drone_.state().position;
  const Contact contact = collision().SphereContact(p, options_.drone.radius_m);
  if (contact.kind == ContactKind::kObstacle) return Outcome::kCollision;
  if (contact.kind == ContactKind::kDrone) return Outcome::kDroneContact;
  if (contact.kind == ContactKind::kFloor) return Outcome::kGroundContact;
  const AxisBox& limits = world_->town().limits;
  if (!limits.Contains(p)) return Outcome::kOutOfBounds;
  if ((route_.target - p).squaredNorm() <=
      options_.reward.target_radius_m * options_.reward.target_radius_m)
    return Outcome::kSuccess;
  return Outcome::kRunning;
}

void DroneEnv::PhysicsStep() {
  const Eigen::Vector3d before = drone_.state().position;
  if (wind_.enabled()) {
    drone_.PhysicsStep(wind_.Step());
  } else {
    drone_.PhysicsStep();  // still air: the paper's world
  }
  summary_.path_length_m += (drone_.state().position - before).norm();
  sim_time_s_ += drone_.physics_dt_s();
}

StepResult DroneEnv::Advance(std::span<float> obs) {
  Outcome outcome = Outcome::kRunning;
  for (int i = 0; i < options_.drone.physics_steps_per_control; ++i) {
    PhysicsStep();
    // Moving obstacles stand where they are at this step's time for its contact check and
    // for the sensors after the last step.
    if (collision_->moving_count() > 0) collision_->SetTime(sim_time_s_);
    outcome = CheckPhysicsStep();
    if (outcome != Outcome::kRunning) break;
  }
  return FinishStep(outcome, obs);
}

StepResult DroneEnv::FinishStep(Outcome outcome, std::span<float> obs, const SwarmView& view) {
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
    case Outcome::kDroneContact:
      reward += r.crash_drone;
      break;
    case Outcome::kFailure:  // not a drone outcome
      break;
  }
  WriteObservation(obs, /*first=*/false, view);
  // Config validation guarantees a front sensor whenever the proximity penalty is on.
  reward -= ShapingPenalty(front_index_ >= 0 ? obs[kObsFirstRange + front_index_]
                                             : static_cast<float>(options_.sensors.range_max_m),
                           view.nearest_drone_m);
  result.reward = static_cast<float>(reward);
  result.outcome = outcome;
  result.truncated = outcome == Outcome::kTimeout;
  result.terminated = outcome != Outcome::kRunning && !result.truncated;
  running_ = outcome == Outcome::kRunning;

  summary_.outcome = outcome;
  summary_.episode_return += reward;
  summary_.steps += 1;
  summary_.sim_time_s = sim_time_s_;
  return result;
}

double DroneEnv::ShapingPenalty(float front_m, double nearest_drone_m) const {
  const RewardOptions& r = options_.reward;
  const DroneState& s = drone_.state();
  double penalty = 0.0;
  if (r.proximity_penalty > 0 && front_m < r.proximity_m)
    penalty += r.proximity_penalty * s.velocity.norm() * (1.0 - front_m / r.proximity_m);
  if (r.low_altitude_penalty > 0 && s.position.z() < r.min_altitude_m)
    penalty += r.low_altitude_penalty * (r.min_altitude_m - s.position.z());
  if (r.limits_penalty > 0) {
    const AxisBox& limits = world_->town().limits;
    const double to_limit =
        std::min({s.position.x() - limits.min.x(), limits.max.x() - s.position.x(),
                  s.position.y() - limits.min.y(), limits.max.y() - s.position.y(),
                  limits.max.z() - s.position.z()});
    if (to_limit < r.limits_margin_m)
      penalty += r.limits_penalty * (1.0 - std::max(to_limit, 0.0) / r.limits_margin_m);
  }
  if (r.drone_proximity_penalty > 0 && nearest_drone_m < r.drone_proximity_m)
    penalty += r.drone_proximity_penalty * (1.0 - nearest_drone_m / r.drone_proximity_m);
  if (r.clearance_penalty > 0) {
    const double gap =
        std::max(world_->town().DistanceToNearest(s.position) - options_.drone.radius_m, 0.0);
    if (gap < r.clearance_m) penalty += r.clearance_penalty * (1.0 - gap / r.clearance_m);
  }
  return penalty;
}

void DroneEnv::WriteObservation(std::span<float> obs, bool first, const SwarmView& view) {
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
  const RangeSensor::Attitude attitude = RangeSensor::Attitude::Of(s);
  CollisionWorld& seen = collision();
  // The frame: the named range sensors, the neighbours sensor's floats, the depth grid's rays.
  const size_t named = options_.sensors.range.size();
  const size_t neighbours =
      static_cast<size_t>(kNeighbourFloats) * static_cast<size_t>(options_.sensors.neighbours);
  for (size_t i = 0; i < range_.size(); ++i)
    obs[kObsFirstRange + i + (i < named ? 0 : neighbours)] =
        static_cast<float>(range_[i].Measure(seen, s, attitude));
  if (neighbours > 0) {
    float* out = obs.data() + kObsFirstRange + named;
    std::fill_n(out, neighbours, 0.0f);
    std::copy_n(view.neighbours.begin(), std::min(neighbours, view.neighbours.size()), out);
  }
  if (history_.empty()) return;
  // obs = [frame t, frames t-1 .. t-H+1]; history_ keeps the previous frames, newest first.
  // An episode's first observation repeats its first frame.
  const size_t frame = static_cast<size_t>(frame_size_);
  if (first) {
    for (size_t k = 0; k < history_.size(); k += frame)
      std::copy(obs.begin(), obs.begin() + frame, history_.begin() + k);
  }
  std::copy(history_.begin(), history_.end(), obs.begin() + frame);
  std::copy_backward(history_.begin(), history_.end() - frame, history_.end());
  std::copy(obs.begin(), obs.begin() + frame, history_.begin());
}

}  // namespace dronerl

// The drone's flight: a velocity set-point (moved by discrete actions, or set directly) that a
// controller tracks under speed, acceleration and tilt limits; we integrate the rigid-body
// motion ourselves at the physics rate (Bullet only checks collisions, see collision_world.h).
//   action / set-point -> controller -> desired thrust -> attitude (lagged) -> accel -> v, p
#pragma once

#include <Eigen/Core>

#include "common/sim/world_options.h"

namespace dronerl {

// The six discrete actions: each adds drone.action_increment_mps to one set-point axis.
enum DroneAction : int {
  kPlusX = 0,   // forward, towards the finish zone
  kMinusX = 1,  // backward
  kPlusY = 2,   // left
  kMinusY = 3,  // right
  kPlusZ = 4,   // up
  kMinusZ = 5,  // down
};
inline constexpr int kDroneActionCount = 6;

// Attitude in radians (ZYX Euler angles, z up, body x forward, body y left): positive pitch
// tilts the nose down (accelerating along +x), positive roll tilts towards -y.
struct DroneState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
  double yaw_rad = 0.0;  // fixed: the front sensor looks along +x
};

class DroneDynamics {
 public:
  explicit DroneDynamics(const DroneOptions& options);

  // At rest at `position`, level, set-point zero.
  void Reset(const Eigen::Vector3d& position);

  // Adds the action's increment to the set-point, then clamps its norm to max_speed_mps.
  // Throws std::invalid_argument unless 0 <= action < kDroneActionCount.
  void ApplyAction(int action);

  // Sets the set-point directly (the A* agent), norm clamped to max_speed_mps.
  // Throws std::invalid_argument when a component is not finite.
  void SetVelocitySetpoint(const Eigen::Vector3d& setpoint_mps);

  // Advances the motion by one physics step of physics_dt_s() in still air.
  void PhysicsStep() { PhysicsStep(Eigen::Vector3d::Zero()); }

  // The same in air moving at `air_velocity_mps` (world frame, env.wind): the drag acts on the
  // velocity relative to the air. The controller does not know the wind: it feeds forward the
  // drag of the ground velocity, and only its integral term (drone.velocity_integral_gain_per_s2)
  // learns a steady wind from the velocity error.
  void PhysicsStep(const Eigen::Vector3d& air_velocity_mps);

  const DroneState& state() const { return state_; }
  const Eigen::Vector3d& setpoint() const { return setpoint_; }
  double physics_dt_s() const { return dt_; }
  const DroneOptions& options() const { return options_; }

 private:
  void ClampSetpoint();

  DroneOptions options_;
  double dt_;
  double max_tilt_rad_;
  double tan_max_tilt_;
  double attitude_blend_;  // fraction of the attitude error closed per physics step
  DroneState state_;
  Eigen::Vector3d setpoint_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_error_integral_ = Eigen::Vector3d::Zero();  // m, since Reset
};

}  // namespace dronerl

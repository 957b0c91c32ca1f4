// Velocity tracking for a quadrotor in the manner of AirSim's moveByVelocity, integrated with
// semi-implicit Euler: the controller asks for an acceleration, the thrust direction (attitude)
// follows it with a lag, and the thrust along the actual attitude drives the body.
#include "common/sim/drone_dynamics.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

namespace dronerl {
namespace {
constexpr double kGravityMps2 = 9.81;
}

DroneDynamics::DroneDynamics(const DroneOptions& options)
    : options_(options),
      dt_(1.0 / (options.control_hz * options.physics_steps_per_control)),
      max_tilt_rad_(options.max_tilt_deg * std::numbers::pi / 180.0),
      tan_max_tilt_(std::tan(max_tilt_rad_)),
      attitude_blend_(1.0 - std::exp(-dt_ / options.attitude_time_constant_s)) {}

void DroneDynamics::Reset(const Eigen::Vector3d& position) {
  state_ = DroneState{};
  state_.position = position;
  setpoint_.setZero();
  velocity_error_integral_.setZero();
}

void DroneDynamics::ApplyAction(int action) {
  if (action < 0 || action >= kDroneActionCount)
    throw std::invalid_argument("drone action " + std::to_string(action) +
                                " outside the action set [0, " + std::to_string(kDroneActionCount) +
                                ")");
  const int axis = action / 2;
  const double sign = (action % 2 == 0) ? 1.0 : -1.0;
  setpoint_[axis] += sign * options_.action_increment_mps;
  ClampSetpoint();
}

void DroneDynamics::SetVelocitySetpoint(const Eigen::Vector3d& setpoint_mps) {
  if (!setpoint_mps.allFinite())
    throw std::invalid_argument(
        "velocity set-point must be finite, got (" + std::to_string(setpoint_mps.x()) + ", " +
        std::to_string(setpoint_mps.y()) + ", " + std::to_string(setpoint_mps.z()) + ")");
  setpoint_ = setpoint_mps;
  ClampSetpoint();
}

void DroneDynamics::ClampSetpoint() {
  const double norm = setpoint_.norm();
  if (norm > options_.max_speed_mps) setpoint_ *= options_.max_speed_mps / norm;
}

void DroneDynamics::PhysicsStep(const Eigen::Vector3d& air_velocity_mps) {
  // 1. The controller's acceleration command, within max_accel and the tilt limit.
  // The drag term is fed forward so the set-point is held exactly in steady flight in still air.
  Eigen::Vector3d accel = options_.velocity_gain_per_s * (setpoint_ - state_.velocity) +
                          options_.drag_per_s * state_.velocity;
  if (options_.velocity_integral_gain_per_s2 > 0) {
    // Conditional integration against wind-up: the integral grows only while the command it
    // feeds stays within max_accel, so a big set-point change does not charge it.
    const double ki = options_.velocity_integral_gain_per_s2;
    const Eigen::Vector3d grown = velocity_error_integral_ + dt_ * (setpoint_ - state_.velocity);
    if ((accel + ki * grown).norm() <= options_.max_accel_mps2) velocity_error_integral_ = grown;
    accel += ki * velocity_error_integral_;
  }
  const double accel_norm = accel.norm();
  if (accel_norm > options_.max_accel_mps2) accel *= options_.max_accel_mps2 / accel_norm;
  // Thrust per unit mass needed: accel + gravity; its tilt from vertical is bounded.
  Eigen::Vector3d thrust = accel + Eigen::Vector3d(0, 0, kGravityMps2);
  thrust.z() = std::max(thrust.z(), 0.1 * kGravityMps2);  // never command free fall or worse
  const double horizontal = thrust.head<2>().norm();
  const double max_horizontal = thrust.z() * tan_max_tilt_;
  if (horizontal > max_horizontal) thrust.head<2>() *= max_horizontal / horizontal;

  // 2. Attitude: pitch and roll follow the thrust direction with a first-order lag.
  const double thrust_norm = thrust.norm();
  const double pitch_cmd = std::atan2(thrust.x(), thrust.z());
  const double roll_cmd = std::asin(-thrust.y() / thrust_norm);
  state_.pitch_rad += attitude_blend_ * (pitch_cmd - state_.pitch_rad);
  state_.roll_rad += attitude_blend_ * (roll_cmd - state_.roll_rad);

  // 3. Thrust along the actual body z axis (R = Ry(pitch) Rx(roll), yaw 0), sized to hold the
  // commanded vertical acceleration; gravity and the drag of the air-relative velocity.
  const double sp = std::sin(state_.pitch_rad), cp = std::cos(state_.pitch_rad);
  const double sr = std::sin(state_.roll_rad), cr = std::cos(state_.roll_rad);
  const Eigen::Vector3d body_z(cr * sp, -sr, cr * cp);
  const double magnitude = thrust.z() / body_z.z();
  const Eigen::Vector3d actual = magnitude * body_z - Eigen::Vector3d(0, 0, kGravityMps2) -
                                 options_.drag_per_s * (state_.velocity - air_velocity_mps);

  // 4. Semi-implicit Euler.
  state_.velocity += dt_ * actual;
  state_.position += dt_ * state_.velocity;
}

}  // namespace dronerl

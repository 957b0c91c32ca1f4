// The air's velocity at the drone, one value per physics step: env.wind's steady component plus
// a gust per axis from an Ornstein-Uhlenbeck process, reseeded at every episode.
//   episode seed -> Reset -> Step() at each physics step -> air velocity -> DroneDynamics' drag
// The wind is uniform in space (the town casts no wind shadow) and never seen by the sensors:
// the drone feels it only through its motion.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "common/sim/gaussian_stream.h"
#include "common/sim/wind_options.h"

namespace dronerl {

class Wind {
 public:
  // `physics_dt_s` > 0: the step the gusts advance by at each Step().
  Wind(const WindOptions& options, double physics_dt_s);

  // Starts an episode's wind. The gusts start from a draw of their stationary distribution, so
  // their mean and stdev hold from the first step; the same seed gives the same wind.
  void Reset(uint64_t seed);

  // Advances the gusts by one physics step and returns the air velocity (m/s, world frame).
  // The update is the OU process's exact discretisation, g <- a g + sigma sqrt(1 - a^2) n with
  // a = exp(-dt / gust_correlation_s), so the statistics do not depend on the physics rate.
  const Eigen::Vector3d& Step();

  const Eigen::Vector3d& velocity() const { return velocity_; }  // steady + gust
  const Eigen::Vector3d& gust() const { return gust_; }
  bool enabled() const { return enabled_; }

 private:
  bool enabled_;
  Eigen::Vector3d steady_;
  Eigen::Vector3d sigma_;       // stationary stdev per axis
  double decay_;                // a
  Eigen::Vector3d innovation_;  // sigma sqrt(1 - a^2) per axis
  Eigen::Vector3d gust_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d velocity_ = Eigen::Vector3d::Zero();
  GaussianStream normal_;
};

}  // namespace dronerl

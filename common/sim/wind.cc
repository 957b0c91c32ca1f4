// Wind: steady air plus three independent OU gusts, one GaussianStream for all three.
#include "common/sim/wind.h"

#include <cmath>

namespace dronerl {

Wind::Wind(const WindOptions& options, double physics_dt_s)
    : enabled_(options.enabled()),
      steady_(options.steady_mps[0], options.steady_mps[1], options.steady_mps[2]),
      sigma_(options.gust_sigma_mps, options.gust_sigma_mps, options.gust_vertical_sigma_mps),
      decay_(std::exp(-physics_dt_s / options.gust_correlation_s)),
      innovation_(sigma_ * std::sqrt(1.0 - decay_ * decay_)),
      velocity_(steady_) {}

void Wind::Reset(uint64_t seed) {
  normal_.Seed(seed);
  for (int axis = 0; axis < 3; ++axis) gust_[axis] = sigma_[axis] * normal_.Next();
  velocity_ = steady_ + gust_;
}

const Eigen::Vector3d& Wind::Step() {
  for (int axis = 0; axis < 3; ++axis)
    gust_[axis] = decay_ * gust_[axis] + innovation_[axis] * normal_.Next();
  velocity_ = steady_ + gust_;
  return velocity_;
}

}  // namespace dronerl

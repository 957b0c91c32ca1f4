// Options of the wind (common/sim/wind.h): a steady component plus gusts from a seeded
// Ornstein-Uhlenbeck process, felt by the drone only through the drag on its velocity relative
// to the air. All zero (the default) is still air: the paper's world, bit for bit.
#pragma once

#include <vector>

#include "common/config/config_fields.h"

namespace dronerl {

struct WindOptions {
  std::vector<double> steady_mps = {0.0, 0.0, 0.0};  // world frame: x, y (left), z (up)
  // Gusts: each component an OU process with this stationary stdev and correlation time,
  // drawn afresh for every episode from the episode's seed.
  double gust_sigma_mps = 0.0;           // x and y
  double gust_vertical_sigma_mps = 0.0;  // z
  double gust_correlation_s = 2.0;

  // False: still air, and the env does not step the wind at all.
  bool enabled() const {
    return steady_mps[0] != 0.0 || steady_mps[1] != 0.0 || steady_mps[2] != 0.0 ||
           gust_sigma_mps > 0.0 || gust_vertical_sigma_mps > 0.0;
  }

  template <class V>
  void Visit(V& v) {
    v.Field("steady_mps", steady_mps, Vector3());
    v.Field("gust_sigma_mps", gust_sigma_mps, NonNegative());
    v.Field("gust_vertical_sigma_mps", gust_vertical_sigma_mps, NonNegative());
    v.Field("gust_correlation_s", gust_correlation_s, Positive());
  }
};

}  // namespace dronerl

// Hand-built scenes for the world's tests: a small open box of a world with obstacles placed
// where a test needs them, and options with exact (noise-free) sensors.
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "common/sim/env_options.h"
#include "common/sim/world.h"

namespace dronerl::testing {

// A 60 x 40 x 20 m world (x in [-10, 50], |y| <= 20, ceiling 20 m), zones at either end.
inline Town OpenTown(std::vector<Obstacle> obstacles = {}) {
  Town town;
  town.limits = {Eigen::Vector3d(-10, -20, 0), Eigen::Vector3d(50, 20, 20)};
  town.start_zone = {Eigen::Vector3d(0, -10, 2), Eigen::Vector3d(5, 10, 10)};
  town.finish_zone = {Eigen::Vector3d(40, -10, 2), Eigen::Vector3d(45, 10, 10)};
  town.obstacles = std::move(obstacles);
  return town;
}

// Bit for bit: the floats' representations, not their values (a -0 or a NaN would differ).
inline bool SameBits(const float* a, const float* b, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (std::bit_cast<uint32_t>(a[i]) != std::bit_cast<uint32_t>(b[i])) return false;
  return true;
}

inline EnvOptions ExactOptions() {
  EnvOptions o;
  o.sensors.noise = false;
  o.routes.train_routes = 1;
  o.routes.eval_routes = 1;
  return o;
}

inline std::shared_ptr<const World> SceneWorld(std::vector<Obstacle> obstacles,
                                               std::vector<Route> routes,
                                               const EnvOptions& options = ExactOptions()) {
  return World::FromTown(options, OpenTown(std::move(obstacles)), routes, routes);
}

}  // namespace dronerl::testing

// The routes a swarm flies together in evaluation: routes kN .. kN+N-1 of a set fly as one
// group of N drones (env.swarm.drones), and a start or target that lies within
// env.swarm.separation_m of an earlier member's is moved to a clear point of its zone. One
// seeded rule, so local, pool and periodic evaluations fly the same swarms.
//   group of routes + group index -> SwarmRouteSeparator::Separate -> the routes flown
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "common/sim/world.h"

namespace dronerl {

// Which group route `route` of a set flies in, with `drones` per swarm.
inline int SwarmGroupOf(int route, int drones) {
  return route / drones;
}

class SwarmRouteSeparator {
 public:
  // Computes the zones' candidate points (RoutePoints) once.
  explicit SwarmRouteSeparator(const World& world);

  // `group` in order; member m keeps its start unless it lies within separation_m of an
  // earlier member's start, else takes the first clear point of the start zone's lattice,
  // scanning from a place drawn from (group_index, m); the same for targets in the finish
  // zone. A member that finds no clear point keeps its own.
  std::vector<Route> Separate(std::span<const Route> group, uint64_t group_index) const;

 private:
  double separation_m_;
  std::vector<Eigen::Vector3d> starts_, targets_;
};

}  // namespace dronerl

// The town: world limits, a start and a finish zone, the static obstacles between them and
// the moving ones (env.town.moving), generated from TownOptions as a pure function (same
// options, same town, on any run).
// A Town is plain data: tests and tools may also build one by hand.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "common/sim/moving_obstacle.h"
#include "common/sim/obstacle.h"
#include "common/sim/world_options.h"

namespace dronerl {

struct Town {
  AxisBox limits;       // the world box: min.z() = 0 is the ground, max.z() the ceiling
  AxisBox start_zone;   // where route starts lie (z: the routes' altitude range)
  AxisBox finish_zone;  // where route targets lie
  std::vector<Obstacle> obstacles;
  // Moving obstacles: their paths lie inside the town's footprint, clear of the zones and of
  // every static obstacle. Indexed after the static ones where one index names any obstacle
  // (CollisionWorld: obstacles.size() + j).
  std::vector<MovingObstacle> moving;

  // Distance from p to the nearest static obstacle surface (0 inside one; +inf with none).
  // Moving obstacles never come near the zones, whose route points this measures.
  double DistanceToNearest(const Eigen::Vector3d& p) const;
};

// The default town in the manner of AirSim's Blocks: buildings of many footprints and heights
// (tall_building_fraction of them above the ceiling), balls (some floating) and cylinders,
// each footprint inside the town's x range and |y| limit and min_gap_m from every other;
// then town.moving's obstacles from a stream of their own (the static town does not change
// with them). Zones take their altitude range from `routes`. Pure: depends only on its arguments.
Town GenerateTown(const TownOptions& town, const RouteOptions& routes);

}  // namespace dronerl

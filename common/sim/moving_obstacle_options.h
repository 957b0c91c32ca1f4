// Options of the town's moving obstacles (env.town.moving; common/sim/moving_obstacle.h): K
// balls and cylinders, each on a seeded path (back and forth along a segment, or round a
// circle) in free space inside the town, so never through the start or finish zones.
// count 0 (the default) is the static town: the env then steps nothing new, bit for bit.
#pragma once

#include "common/config/config_fields.h"

namespace dronerl {

inline constexpr int kMaxMovingObstacles = 64;

struct MovingObstacleOptions {
  int count = 0;               // K; kinds take turns (ball, cylinder, ball, ...)
  double min_speed_mps = 0.5;  // each obstacle's speed along its path, drawn in [min, max]
  double max_speed_mps = 2.0;
  double circle_fraction = 0.5;    // the share of circular paths; the rest are segments
  double min_path_extent_m = 6.0;  // a segment's length or a circle's diameter
  double max_path_extent_m = 20.0;
  double ball_min_radius_m = 0.75;  // balls fly at route altitudes, where they are in the way
  double ball_max_radius_m = 1.5;
  double cylinder_min_radius_m = 0.5;  // cylinders stand on the ground, above route altitudes
  double cylinder_max_radius_m = 1.0;
  // Plan-view gap between the ground swept by a moving obstacle and every static obstacle and
  // every other moving obstacle's swept ground: they never pass through anything.
  double clearance_m = 2.0;
  // Draws per obstacle before it is left out: a path 6-20 m long is harder to fit between the
  // static obstacles than one footprint (town.placement_attempts).
  int placement_attempts = 2000;

  bool enabled() const { return count > 0; }

  template <class V>
  void Visit(V& v) {
    v.Field("count", count, InRange(0, kMaxMovingObstacles));
    v.Field("min_speed_mps", min_speed_mps, NonNegative());
    v.Field("max_speed_mps", max_speed_mps, Positive());
    v.Field("circle_fraction", circle_fraction, InRange(0, 1));
    v.Field("min_path_extent_m", min_path_extent_m, Positive());
    v.Field("max_path_extent_m", max_path_extent_m, Positive());
    v.Field("ball_min_radius_m", ball_min_radius_m, Positive());
    v.Field("ball_max_radius_m", ball_max_radius_m, Positive());
    v.Field("cylinder_min_radius_m", cylinder_min_radius_m, Positive());
    v.Field("cylinder_max_radius_m", cylinder_max_radius_m, Positive());
    v.Field("clearance_m", clearance_m, NonNegative());
    v.Field("placement_attempts", placement_attempts, Positive());
  }
};

}  // namespace dronerl

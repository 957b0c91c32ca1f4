// A moving obstacle: a ball or an upright cylinder on a seeded horizontal path, back and forth
// along a segment or round a circle at a constant speed. Its position is a pure function of
// the episode's sim time, so a reset is t = 0 and runs repeat by seed.
//   TownOptions.moving + town seed -> GenerateMovingObstacles -> PositionAt(t) at each physics
//   step (CollisionWorld::SetTime moves its Bullet object)
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "common/sim/obstacle.h"
#include "common/sim/world_options.h"

namespace dronerl {

enum class MovingPathKind : uint8_t { kSegment = 0, kCircle = 1 };

struct MovingObstacle {
  Obstacle shape;  // a sphere or a cylinder; centre: where it is at t = 0 (z never changes)
  MovingPathKind path = MovingPathKind::kSegment;
  double speed_mps = 0.0;  // along the path
  // Segment: back and forth between `from` and `to`; phase_m of the 2|to - from| round trip
  // is already travelled at t = 0.
  Eigen::Vector2d from = Eigen::Vector2d::Zero();
  Eigen::Vector2d to = Eigen::Vector2d::Zero();
  double phase_m = 0.0;
  // Circle: about `centre` at `radius_m`, at angle angle0_rad + angular_rate_rad_s * t
  // (counter-clockwise for a positive rate).
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius_m = 0.0;
  double angle0_rad = 0.0;
  double angular_rate_rad_s = 0.0;

  static MovingObstacle Segment(const Obstacle& shape, const Eigen::Vector2d& from,
                                const Eigen::Vector2d& to, double speed_mps, double phase_m);
  static MovingObstacle Circle(const Obstacle& shape, const Eigen::Vector2d& centre,
                               double radius_m, double angle0_rad, double angular_rate_rad_s);

  // The shape's centre at sim time t_s (>= 0).
  Eigen::Vector3d PositionAt(double t_s) const;
  // The shape as it stands at t_s.
  Obstacle At(double t_s) const;
  // Bounds every point the shape ever covers: a query outside it cannot touch the obstacle,
  // wherever it is.
  AxisBox SweptBox() const;
  // Points of the path of the shape's centre, at most step_m apart along it (plan view).
  std::vector<Eigen::Vector2d> PathSamples(double step_m) const;
};

// town.moving's obstacles, from their own stream of the town seed: kinds take turns (ball,
// cylinder, ...). Each swept footprint lies inside the town's x range and |y| limit (so never
// over the start or finish zone) and keeps moving.clearance_m from every static obstacle's
// footprint and every other moving obstacle's swept footprint; a path that cannot be placed in
// moving.placement_attempts draws is left out, as for static obstacles. Balls fly at route
// altitudes (routes' range), cylinders stand on the ground and rise above them. Pure.
std::vector<MovingObstacle> GenerateMovingObstacles(const TownOptions& town,
                                                    const RouteOptions& routes,
                                                    const std::vector<Obstacle>& statics);

}  // namespace dronerl

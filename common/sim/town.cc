// Town generation: obstacles placed one by one by rejection, each footprint inside the town
// and min_gap_m from every other in plan view, from one seeded generator (a pure function).
#include "common/sim/town.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "common/base/uniform_unit.h"

namespace dronerl {
namespace {

// Plan-view distance between two footprints (boxes are axis-aligned rectangles, spheres and
// cylinders circles); 0 when they overlap.
double FootprintGap(const Obstacle& a, const Obstacle& b) {
  const bool a_round = a.kind != ObstacleKind::kBox;
  const bool b_round = b.kind != ObstacleKind::kBox;
  const Eigen::Vector2d d = (b.centre - a.centre).head<2>();
  if (a_round && b_round) return std::max(0.0, d.norm() - a.half_extents.x() - b.half_extents.x());
  if (!a_round && !b_round) {
    const Eigen::Vector2d gap =
        (d.cwiseAbs() - a.half_extents.head<2>() - b.half_extents.head<2>()).cwiseMax(0.0);
    return gap.norm();
  }
  const Obstacle& box = a_round ? b : a;
  const Obstacle& circle = a_round ? a : b;
  const Eigen::Vector2d rel = (circle.centre - box.centre).head<2>().cwiseAbs();
  const Eigen::Vector2d outside = (rel - box.half_extents.head<2>()).cwiseMax(0.0);
  return std::max(0.0, outside.norm() - circle.half_extents.x());
}

}  // namespace

double Town::DistanceToNearest(const Eigen::Vector3d& p) const {
  double best = std::numeric_limits<double>::infinity();
  for (const Obstacle& o : obstacles) best = std::min(best, o.DistanceTo(p));
  return best;
}

Town GenerateTown(const TownOptions& t, const RouteOptions& routes) {
  Town town;
  town.limits.min = Eigen::Vector3d(t.world_min_x_m, -t.world_half_width_m, 0.0);
  town.limits.max = Eigen::Vector3d(t.world_max_x_m, t.world_half_width_m, t.ceiling_m);
  town.start_zone.min =
      Eigen::Vector3d(t.start_zone_min_x_m, -t.zone_half_width_m, routes.min_altitude_m);
  town.start_zone.max =
      Eigen::Vector3d(t.start_zone_max_x_m, t.zone_half_width_m, routes.max_altitude_m);
  town.finish_zone.min =
      Eigen::Vector3d(t.finish_zone_min_x_m, -t.zone_half_width_m, routes.min_altitude_m);
  town.finish_zone.max =
      Eigen::Vector3d(t.finish_zone_max_x_m, t.zone_half_width_m, routes.max_altitude_m);

  std::mt19937_64 rng(t.seed);
  // Tries `make` until its footprint fits inside the town and clear of the others.
  auto place = [&](auto make) {
    for (int attempt = 0; attempt < t.placement_attempts; ++attempt) {
      const Obstacle o = make();
      const Eigen::Vector3d& h = o.half_extents;
      if (o.centre.x() - h.x() < t.town_min_x_m || o.centre.x() + h.x() > t.town_max_x_m ||
          std::abs(o.centre.y()) + h.y() > t.town_half_width_m)
        continue;
      const bool clear =
          std::all_of(town.obstacles.begin(), town.obstacles.end(),
                      [&](const Obstacle& other) { return FootprintGap(o, other) >= t.min_gap_m; });
      if (!clear) continue;
      town.obstacles.push_back(o);
      return;
    }
  };
  auto random_xy = [&](double margin) {
    return Eigen::Vector2d(
        Uniform(rng, t.town_min_x_m + margin, t.town_max_x_m - margin),
        Uniform(rng, -t.town_half_width_m + margin, t.town_half_width_m - margin));
  };

  // Kinds take turns so a crowded town still gets some of each.
  const int rounds = std::max({t.buildings, t.balls, t.cylinders});
  for (int i = 0; i < rounds; ++i) {
    if (i < t.buildings) {
      place([&] {
        const double sx = Uniform(rng, t.building_min_side_m, t.building_max_side_m);
        const double sy = Uniform(rng, t.building_min_side_m, t.building_max_side_m);
        const bool tall = Uniform(rng, 0.0, 1.0) < t.tall_building_fraction;
        const double height = tall ? Uniform(rng, t.ceiling_m * 1.05, t.ceiling_m * 1.5)
                                   : Uniform(rng, t.building_min_height_m, t.ceiling_m * 0.9);
        const Eigen::Vector2d xy = random_xy(0.5 * std::max(sx, sy));
        return Obstacle::Box(Eigen::Vector3d(xy.x(), xy.y(), 0.5 * height),
                             Eigen::Vector3d(0.5 * sx, 0.5 * sy, 0.5 * height));
      });
    }
    if (i < t.cylinders) {
      place([&] {
        const double r = Uniform(rng, t.cylinder_min_radius_m, t.cylinder_max_radius_m);
        const double height = Uniform(rng, t.cylinder_min_height_m, t.ceiling_m * 1.2);
        const Eigen::Vector2d xy = random_xy(r);
        return Obstacle::Cylinder(Eigen::Vector3d(xy.x(), xy.y(), 0.5 * height), r, 0.5 * height);
      });
    }
    if (i < t.balls) {
      place([&] {
        const double r = Uniform(rng, t.ball_min_radius_m, t.ball_max_radius_m);
        const bool floating = Uniform(rng, 0.0, 1.0) < t.floating_ball_fraction;
        // A floating ball hangs at route altitudes, where it is in the way.
        const double z = floating ? r + Uniform(rng, 1.0, std::max(1.0, routes.max_altitude_m)) : r;
        const Eigen::Vector2d xy = random_xy(r);
        return Obstacle::Sphere(Eigen::Vector3d(xy.x(), xy.y(), z), r);
      });
    }
  }
  town.moving = GenerateMovingObstacles(t, routes, town.obstacles);
  return town;
}

}  // namespace dronerl

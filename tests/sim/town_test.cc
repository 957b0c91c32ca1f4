// Town and route generation: deterministic, valid (obstacles apart, routes clear), Blocks-like
// (straight lines mostly blocked, some obstacles above the ceiling) and solvable at a fixed
// altitude (a plan-view flood fill reaches every eval target).
#include "common/sim/town.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <queue>
#include <set>
#include <utility>

#include "common/sim/env_options.h"
#include "common/sim/world.h"

namespace dronerl {
namespace {

EnvOptions SmallRouteCounts() {
  EnvOptions o;
  o.routes.train_routes = 2000;
  o.routes.eval_routes = 300;
  return o;
}

// Plan-view gap between two footprints, written independently of town.cc: sampled boundary
// points of `a` against the exact footprint distance of `b` (a lower bound up to sampling).
double PlanDistance(const Obstacle& b, const Eigen::Vector2d& p) {
  const Eigen::Vector2d rel = p - b.centre.head<2>();
  if (b.kind == ObstacleKind::kBox)
    return (rel.cwiseAbs() - b.half_extents.head<2>()).cwiseMax(0.0).norm();
  return std::max(0.0, rel.norm() - b.half_extents.x());
}
double SampledGap(const Obstacle& a, const Obstacle& b) {
  double best = 1e9;
  for (int i = 0; i < 256; ++i) {
    const double t = 2 * M_PI * i / 256;
    Eigen::Vector2d p;
    if (a.kind == ObstacleKind::kBox) {
      // Walk the rectangle's perimeter.
      const double hx = a.half_extents.x(), hy = a.half_extents.y();
      const double s = 4.0 * i / 256;
      const int side = static_cast<int>(s);
      const double f = s - side;
      const Eigen::Vector2d c[4] = {{-hx, -hy}, {hx, -hy}, {hx, hy}, {-hx, hy}};
      p = c[side] + f * (c[(side + 1) % 4] - c[side]);
    } else {
      p = a.half_extents.x() * Eigen::Vector2d(std::cos(t), std::sin(t));
    }
    best = std::min(best, PlanDistance(b, a.centre.head<2>() + p));
  }
  return best;
}

TEST(TownTest, GenerationIsAPureFunctionOfTheSeed) {
  const EnvOptions o;
  const Town a = GenerateTown(o.town, o.routes);
  const Town b = GenerateTown(o.town, o.routes);
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (size_t i = 0; i < a.obstacles.size(); ++i) {
    EXPECT_EQ(a.obstacles[i].kind, b.obstacles[i].kind);
    EXPECT_EQ(a.obstacles[i].centre, b.obstacles[i].centre);  // bit-identical
    EXPECT_EQ(a.obstacles[i].half_extents, b.obstacles[i].half_extents);
  }
  TownOptions other = o.town;
  other.seed = 2;
  EXPECT_NE(GenerateTown(other, o.routes).obstacles[0].centre, a.obstacles[0].centre);
}

TEST(TownTest, ObstaclesStayInsideTheTownAndApart) {
  const EnvOptions o;
  const Town town = GenerateTown(o.town, o.routes);
  ASSERT_GE(town.obstacles.size(), 30u);
  for (size_t i = 0; i < town.obstacles.size(); ++i) {
    const Obstacle& a = town.obstacles[i];
    EXPECT_GE(a.centre.x() - a.half_extents.x(), o.town.town_min_x_m - 1e-9);
    EXPECT_LE(a.centre.x() + a.half_extents.x(), o.town.town_max_x_m + 1e-9);
    EXPECT_LE(std::abs(a.centre.y()) + a.half_extents.y(), o.town.town_half_width_m + 1e-9);
    EXPECT_GE(a.centre.z() - a.half_extents.z(), -1e-9);  // nothing below the ground
    for (size_t j = 0; j < town.obstacles.size(); ++j) {
      if (i != j) {
        EXPECT_GE(SampledGap(a, town.obstacles[j]), o.town.min_gap_m - 1e-6) << i << " " << j;
      }
    }
  }
}

TEST(TownTest, DefaultTownResemblesBlocks) {
  const auto world = World::Build(SmallRouteCounts());
  const Town& town = world->town();
  int kinds[3] = {0, 0, 0}, above_ceiling = 0, floating = 0;
  for (const Obstacle& ob : town.obstacles) {
    ++kinds[static_cast<int>(ob.kind)];
    above_ceiling += ob.top_z() > town.limits.max.z();
    floating += ob.kind == ObstacleKind::kSphere && ob.centre.z() - ob.half_extents.z() > 0.5;
  }
  EXPECT_GE(kinds[0], 10);
  EXPECT_GE(kinds[1], 5);
  EXPECT_GE(kinds[2], 5);
  EXPECT_GE(above_ceiling, 3);
  EXPECT_GE(floating, 2);
  // Most straight lines hit something; some are blocked even just under the ceiling.
  int blocked = 0, blocked_high = 0;
  const double r = world->options().drone.radius_m;
  for (const Route& route : world->eval_routes()) {
    blocked += world->SegmentBlocked(route.start, route.target, r);
    Eigen::Vector3d a = route.start, b = route.target;
    a.z() = b.z() = town.limits.max.z() - 2 * r;
    blocked_high += world->SegmentBlocked(a, b, r);
  }
  const double n = world->eval_routes().size();
  EXPECT_GT(blocked / n, 0.6);
  EXPECT_GT(blocked_high / n, 0.2);
  EXPECT_LT(blocked_high / n, 1.0);
}

TEST(TownTest, RoutesAreValidDisjointAndDeterministic) {
  const EnvOptions o = SmallRouteCounts();
  const auto world = World::Build(o);
  const auto again = World::Build(o);
  ASSERT_EQ(world->train_routes().size(), 2000u);
  ASSERT_EQ(world->eval_routes().size(), 300u);
  std::set<std::pair<std::vector<double>, std::vector<double>>> train;
  auto key = [](const Route& r) {
    return std::make_pair(std::vector<double>{r.start.x(), r.start.y(), r.start.z()},
                          std::vector<double>{r.target.x(), r.target.y(), r.target.z()});
  };
  const Town& town = world->town();
  for (const char* set : {"train", "eval"}) {
    const auto& routes = world->routes(set);
    for (size_t i = 0; i < routes.size(); ++i) {
      const Route& r = routes[i];
      EXPECT_TRUE(town.start_zone.Contains(r.start));
      EXPECT_TRUE(town.finish_zone.Contains(r.target));
      EXPECT_GE(town.DistanceToNearest(r.start), o.routes.clearance_m);
      EXPECT_GE(town.DistanceToNearest(r.target), o.routes.clearance_m);
      EXPECT_EQ(r.start, again->route(set, i).start);
      EXPECT_EQ(r.target, again->route(set, i).target);
    }
  }
  for (const Route& r : world->train_routes()) train.insert(key(r));
  EXPECT_EQ(train.size(), world->train_routes().size());  // no duplicates
  for (const Route& r : world->eval_routes()) EXPECT_FALSE(train.count(key(r)));
}

TEST(TownTest, EvalSetDoesNotDependOnTrainCount) {
  EnvOptions a = SmallRouteCounts(), b = SmallRouteCounts();
  b.routes.train_routes = 10;
  b.routes.eval_routes = 100;
  const auto wa = World::Build(a), wb = World::Build(b);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(wa->route("eval", i).start, wb->route("eval", i).start);
}

TEST(TownTest, RouteSetsByNameRejectUnknownNamesAndIndices) {
  const auto world = World::Build(SmallRouteCounts());
  EXPECT_THROW(world->routes("test"), std::invalid_argument);
  EXPECT_THROW(world->route("eval", 300), std::out_of_range);
  EXPECT_THROW(world->route("train", -1), std::out_of_range);
}

TEST(TownTest, TooManyRoutesForTheZonesIsAConfigError) {
  EnvOptions o;
  o.routes.point_spacing_m = 5.0;  // 3 x 17 x 2 points per zone
  o.routes.train_routes = 10000;
  EXPECT_THROW(World::Build(o), ConfigError);
}

// Solvable at a locked altitude: a flood fill on a 0.5 m plan grid at the route's start
// altitude, with obstacles inflated by the drone's radius plus 0.5 m, reaches the target.
TEST(TownTest, EveryEvalRouteIsSolvableAtItsStartAltitude) {
  const auto world = World::Build(SmallRouteCounts());
  const Town& town = world->town();
  const double cell = 0.5, inflate = world->options().drone.radius_m + 0.5;
  const int nx = static_cast<int>((town.limits.max.x() - town.limits.min.x()) / cell);
  const int ny = static_cast<int>((town.limits.max.y() - town.limits.min.y()) / cell);
  auto centre = [&](int i, int j) {
    return Eigen::Vector2d(town.limits.min.x() + (i + 0.5) * cell,
                           town.limits.min.y() + (j + 0.5) * cell);
  };
  std::map<double, std::vector<int>> labels_by_altitude;  // connected-component labels
  auto labels_at = [&](double z) -> const std::vector<int>& {
    auto [it, fresh] = labels_by_altitude.try_emplace(z);
    if (!fresh) return it->second;
    std::vector<int>& label = it->second;
    label.assign(nx * ny, 0);
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j) {
        const Eigen::Vector2d c = centre(i, j);
        if (town.DistanceToNearest(Eigen::Vector3d(c.x(), c.y(), z)) <= inflate)
          label[i * ny + j] = -1;
      }
    int next = 0;
    for (int s = 0; s < nx * ny; ++s) {
      if (label[s] != 0) continue;
      ++next;
      std::queue<int> q;
      q.push(s);
      label[s] = next;
      while (!q.empty()) {
        const int k = q.front();
        q.pop();
        const int i = k / ny, j = k % ny;
        const int nb[4][2] = {{i + 1, j}, {i - 1, j}, {i, j + 1}, {i, j - 1}};
        for (const auto& n : nb) {
          if (n[0] < 0 || n[0] >= nx || n[1] < 0 || n[1] >= ny) continue;
          const int m = n[0] * ny + n[1];
          if (label[m] == 0) {
            label[m] = next;
            q.push(m);
          }
        }
      }
    }
    return label;
  };
  auto cell_of = [&](const Eigen::Vector3d& p) {
    const int i = static_cast<int>((p.x() - town.limits.min.x()) / cell);
    const int j = static_cast<int>((p.y() - town.limits.min.y()) / cell);
    return i * ny + j;
  };
  int solvable = 0;
  for (const Route& r : world->eval_routes()) {
    const auto& label = labels_at(r.start.z());
    const int a = label[cell_of(r.start)], b = label[cell_of(r.target)];
    solvable += a > 0 && a == b;
  }
  EXPECT_EQ(solvable, static_cast<int>(world->eval_routes().size()));
}

}  // namespace
}  // namespace dronerl

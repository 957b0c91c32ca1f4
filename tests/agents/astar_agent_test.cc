// The A* agent in real Bullet worlds built by hand: a wall to go around, a gap to go through,
// an obstacle hidden behind another until the drone is close, a sphere just above the locked
// altitude; plus the known-map reference path, the LiDAR map and evaluation over threads.
#include "common/agents/astar_agent.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "common/agents/eval_report.h"
#include "common/agents/known_town_grid.h"
#include "common/agents/route_eval.h"
#include "common/sim/collision_world.h"

namespace dronerl {
namespace {

// A 70 m x 60 m world with the drone flying along +x from x = 0 to x = 40.
Town SceneTown(std::vector<Obstacle> obstacles) {
  Town town;
  town.limits.min = Eigen::Vector3d(-10, -30, 0);
  town.limits.max = Eigen::Vector3d(60, 30, 30);
  town.start_zone = {Eigen::Vector3d(-5, -25, 2), Eigen::Vector3d(5, 25, 10)};
  town.finish_zone = {Eigen::Vector3d(35, -25, 2), Eigen::Vector3d(45, 25, 10)};
  town.obstacles = std::move(obstacles);
  return town;
}

struct Flight {
  AStarRouteResult result;
  std::vector<Eigen::Vector3d> trajectory;
  double reference_m = -1.0;
};

Flight FlyScene(const Town& town, const Route& route, AStarOptions options = {}) {
  const EnvOptions env_options;
  const auto world = World::FromTown(env_options, town, {route}, {route});
  DroneEnv env(world);
  AStarAgent agent(*world, options);
  agent.set_record_trajectory(true);
  Flight f;
  f.result = agent.FlyDetailed(env, route, 1);
  f.trajectory = agent.trajectory();
  GridPlanner planner;
  const ReferencePath ref =
      KnownMapShortestPath(town, route, env_options.drone.radius_m, options, planner);
  f.reference_m = ref.found ? ref.length_m : -1.0;
  return f;
}

// Where the trajectory crosses the plane x = `x` (first crossing).
double CrossingY(const std::vector<Eigen::Vector3d>& trajectory, double x) {
  for (size_t i = 1; i < trajectory.size(); ++i) {
    if (trajectory[i - 1].x() < x && trajectory[i].x() >= x) return trajectory[i].y();
  }
  return NAN;
}

TEST(AStarAgentTest, GoesAroundAWall) {
  // A tall wall across the straight line: 20 m wide, so the first (optimistic) plan is wrong.
  const Town town = SceneTown({Obstacle::Box({20, 0, 15}, {0.5, 10, 15})});
  const Route route{{0, 0, 5}, {40, 0, 5}};
  const Flight f = FlyScene(town, route);
  EXPECT_EQ(f.result.outcome, Outcome::kSuccess) << OutcomeName(f.result.outcome);
  EXPECT_GE(f.result.replans, 1);
  EXPECT_GT(std::abs(CrossingY(f.trajectory, 20.0)), 10.0);
  // The known-map path goes round the wall's end, keeping the drone's radius plus the margin
  // (0.8 m) and at most two cells of rasterisation more.
  EXPECT_GT(f.reference_m, 2 * std::hypot(19.5, 10.8) + 1.0);
  EXPECT_LT(f.reference_m, 2 * std::hypot(19.5, 11.8 + 0.5) + 1.0);
  // Discovered late, so longer than the known-map path, but not by much.
  EXPECT_LT(f.result.path_length_m, 1.5 * f.reference_m);
  for (const auto& p : f.trajectory) EXPECT_NEAR(p.z(), 5.0, 0.3);
}

TEST(AStarAgentTest, GoesThroughAGap) {
  // A wall across the whole world with a 4 m gap (the town's min_gap_m), y in [-2, 2].
  const Town narrow = SceneTown(
      {Obstacle::Box({20, -16, 15}, {0.5, 14, 15}), Obstacle::Box({20, 16, 15}, {0.5, 14, 15})});
  const Route route{{0, -12, 4}, {40, 12, 6}};  // also climbs 2 m: the altitude is locked at 6
  const Flight f = FlyScene(narrow, route);
  EXPECT_EQ(f.result.outcome, Outcome::kSuccess) << OutcomeName(f.result.outcome);
  EXPECT_LT(std::abs(CrossingY(f.trajectory, 20.0)), 2.0);
  EXPECT_GT(f.reference_m, 0.0);
  for (const auto& p : f.trajectory) {
    if (p.x() > 10.0) {
      EXPECT_NEAR(p.z(), 6.0, 0.3);  // climbed on the way, then locked
    }
  }
}

TEST(AStarAgentTest, HandlesAnObstacleFoundLate) {
  // A: a wall the drone sees at once; B: a second wall in A's shadow seen from the start, right
  // across the way the drone takes once it has passed A's end.
  const Obstacle a = Obstacle::Box({15, -4, 15}, {0.5, 6, 15});    // y in [-10, 2]
  const Obstacle b = Obstacle::Box({20, -1.9, 15}, {0.5, 4, 15});  // y in [-5.9, 2.1]
  const Town town = SceneTown({a, b});
  const Route route{{0, 0, 5}, {40, -4, 5}};
  // The premise: from the start, B is hidden behind A.
  CollisionWorld collision(town);
  for (double y : {-5.0, -2.0, 0.0, 2.0}) {
    const auto hit = collision.RayCast(route.start, Eigen::Vector3d(20, y, 5));
    ASSERT_TRUE(hit.has_value());
    EXPECT_LT(hit->point.x(), 15.0) << "B is visible from the start at y = " << y;
  }
  const EnvOptions env_options;
  const auto world = World::FromTown(env_options, town, {route}, {route});
  DroneEnv env(world);
  AStarAgent agent(*world, AStarOptions{});
  agent.set_record_trajectory(true);
  const AStarRouteResult r = agent.FlyDetailed(env, route, 1);
  EXPECT_EQ(r.outcome, Outcome::kSuccess) << OutcomeName(r.outcome);
  EXPECT_GE(r.replans, 2);  // once for A, once more for B
  // B ended up in the map, and the drone passed above its end.
  const OccupancyGrid& seen = agent.map().seen();
  EXPECT_EQ(seen.at(seen.WorldToCell({19.5, 0.0})), CellState::kBlocked);
  EXPECT_GT(CrossingY(agent.trajectory(), 20.0), 2.1);
}

TEST(AStarAgentTest, SeesASphereJustAboveTheLockedAltitude) {
  // A floating ball whose bottom is 0.2 m above the locked altitude, on the straight line: the
  // level sweep passes under it, the drone (0.3 m radius) would not.
  const Town town = SceneTown({Obstacle::Sphere({20, 0, 5 + 0.2 + 3}, 3)});
  const Route route{{0, 0, 5}, {40, 0, 5}};
  AStarOptions one_sweep;
  one_sweep.lidar_sweeps = 1;
  EXPECT_EQ(FlyScene(town, route, one_sweep).result.outcome, Outcome::kCollision);
  const Flight f = FlyScene(town, route);
  EXPECT_EQ(f.result.outcome, Outcome::kSuccess) << OutcomeName(f.result.outcome);
}

TEST(AStarAgentTest, LidarGridMapStampsHitsOnce) {
  OccupancyGrid empty(40, 20, 0.5, {0, 0}, CellState::kUnknown);
  LidarGridMap map(empty, 0.8, 0.3);
  EXPECT_EQ(map.inflated().at({10, 10}), CellState::kUnknown);
  EXPECT_EQ(map.inflated().at({0, 5}), CellState::kBlocked);  // border
  const int added = map.InsertPoint({5.1, 5.1});
  EXPECT_EQ(added, 25);                       // 0.8 m at 0.5 m cells: +-2 cells
  EXPECT_EQ(map.InsertPoint({5.2, 5.2}), 0);  // same cell
  EXPECT_EQ(map.seen().at({10, 10}), CellState::kBlocked);
  EXPECT_EQ(map.tight().at({12, 10}), CellState::kUnknown);
  EXPECT_EQ(map.tight().at({11, 10}), CellState::kBlocked);
  map.Reset();
  EXPECT_EQ(map.inflated().at({10, 10}), CellState::kUnknown);
  EXPECT_EQ(map.seen().CountCells(CellState::kBlocked), 2 * 40 + 2 * 18);
}

// A scan from `origin` of `rays` rays, each ending at `range_m` unless hit_at says where.
LidarScan ScanFrom(const Eigen::Vector3d& origin, int rays, double range_m,
                   const std::vector<std::pair<int, Eigen::Vector3d>>& hit_at) {
  LidarScan scan;
  scan.origin = origin;
  scan.ranges_m.assign(rays, range_m);
  scan.hit.assign(rays, false);
  scan.hit_points.resize(rays);
  for (int i = 0; i < rays; ++i) {
    const double a = 2 * M_PI * i / rays;
    scan.hit_points[i] = origin + range_m * Eigen::Vector3d(std::cos(a), std::sin(a), 0);
  }
  for (const auto& [i, p] : hit_at) {
    scan.hit[i] = true;
    scan.hit_points[i] = p;
    scan.ranges_m[i] = (p - origin).norm();
  }
  return scan;
}

TEST(AStarAgentTest, LidarGridMapForgetsWhatItSeesEmptyButNotWhatItCannotSee) {
  OccupancyGrid empty(80, 40, 0.5, {0, 0}, CellState::kUnknown);
  LidarGridMap map(empty, 0.8, 0.3, /*decay_s=*/1.0);
  const LidarGridMap fresh(empty, 0.8, 0.3, 1.0);
  const int border_inflated = fresh.inflated().CountCells(CellState::kBlocked);
  const Eigen::Vector3d origin(5.1, 10.1, 3);
  // Ray 0 (along +x) hits something at x = 15.1: cell (30, 20).
  EXPECT_EQ(map.Insert(ScanFrom(origin, 360, 30, {{0, {15.1, 10.1, 3}}}), 0.0), 25);
  EXPECT_EQ(map.seen().at({30, 20}), CellState::kBlocked);
  // Hit again at 0.8 s; at 1.5 s ray 0 runs on to 30 m: seen empty, but last hit only 0.7 s
  // ago, so kept; at 2.0 s, 1.2 s after its last hit, it goes.
  map.Insert(ScanFrom(origin, 360, 30, {{0, {15.1, 10.1, 3}}}), 0.8);
  EXPECT_EQ(map.Decay(0.8), 0);
  map.Insert(ScanFrom(origin, 360, 30, {}), 1.5);
  EXPECT_EQ(map.Decay(1.5), 0);
  EXPECT_EQ(map.seen().at({30, 20}), CellState::kBlocked);
  map.Insert(ScanFrom(origin, 360, 30, {}), 2.0);
  EXPECT_EQ(map.Decay(2.0), 25);
  EXPECT_EQ(map.seen().at({30, 20}), CellState::kUnknown);
  EXPECT_EQ(map.inflated().CountCells(CellState::kBlocked), border_inflated);
  // Out of sight is not forgotten: a hit behind something nearer on the same ray, long ago.
  map.Insert(ScanFrom(origin, 360, 30, {{0, {25.1, 10.1, 3}}}), 3.0);  // cell (50, 20)
  for (double t = 3.1; t < 10; t += 0.1) {
    map.Insert(ScanFrom(origin, 360, 30, {{0, {15.1, 10.1, 3}}}), t);  // (30, 20) in front
    map.Decay(t);
  }
  EXPECT_EQ(map.seen().at({50, 20}), CellState::kBlocked);
  EXPECT_EQ(map.seen().at({30, 20}), CellState::kBlocked);
  // The border never decays, and a hit on it adds nothing.
  EXPECT_EQ(map.InsertPoint({0.1, 3.0}, 10.0), 0);
  map.Insert(ScanFrom({20.1, 10.1, 3}, 360, 30, {}), 20.0);
  map.Decay(20.0);
  EXPECT_EQ(map.seen().at({0, 6}), CellState::kBlocked);
  EXPECT_EQ(map.seen().at({50, 20}), CellState::kUnknown);  // now in sight and empty
  // Without a decay time nothing is forgotten.
  LidarGridMap keeps(empty, 0.8, 0.3);
  keeps.Insert(ScanFrom(origin, 360, 30, {{0, {15.1, 10.1, 3}}}), 0.0);
  keeps.Insert(ScanFrom(origin, 360, 30, {}), 5.0);
  EXPECT_EQ(keeps.Decay(5.0), 0);
  EXPECT_EQ(keeps.seen().at({30, 20}), CellState::kBlocked);
}

TEST(AStarAgentTest, EvaluationIsTheSameOnAnyThreadCount) {
  EnvOptions options;
  options.routes.train_routes = 10;
  options.routes.eval_routes = 6;
  const auto world = World::Build(options);
  std::vector<int> ids(6);
  std::iota(ids.begin(), ids.end(), 0);
  auto fly = [&](int threads) {
    auto results = FlyRoutes(world, "eval", ids, threads,
                             [&] { return std::make_unique<AStarAgent>(*world, AStarOptions{}); });
    AddReferenceLengths(world, AStarOptions{}, "eval", results);
    return results;
  };
  const std::vector<RouteResult> one = fly(1);
  const std::vector<RouteResult> two = fly(2);
  ASSERT_EQ(one.size(), 6u);
  for (size_t i = 0; i < ids.size(); ++i) {
    EXPECT_EQ(one[i].route, ids[i]);
    EXPECT_EQ(one[i].outcome, Outcome::kSuccess) << "route " << i;
    EXPECT_EQ(one[i].outcome, two[i].outcome);
    EXPECT_EQ(one[i].steps, two[i].steps);
    EXPECT_EQ(one[i].path_length_m, two[i].path_length_m);
    EXPECT_EQ(one[i].reference_length_m, two[i].reference_length_m);
    EXPECT_GT(one[i].reference_length_m, 80.0);  // start zone to finish zone
    EXPECT_GE(one[i].plans, 1);
  }
  const EvalReport report = Aggregate("astar", "eval", one, 1.0);
  EXPECT_GT(report.spl, 0.9);
  EXPECT_LE(report.spl, 1.0);
  EXPECT_GT(report.plan_ms_mean, 0.0);
}

TEST(AStarAgentTest, SplByHand) {
  std::vector<RouteResult> results(3);
  results[0].outcome = Outcome::kSuccess;  // flew 120 m where 100 m would do: 100 / 120
  results[0].path_length_m = 120;
  results[0].reference_length_m = 100;
  results[1].outcome = Outcome::kSuccess;  // shorter than the reference (stops 2 m early): 1
  results[1].path_length_m = 98;
  results[1].reference_length_m = 100;
  results[2].outcome = Outcome::kCollision;  // failed: 0
  results[2].path_length_m = 50;
  results[2].reference_length_m = 100;
  results[2].replans = 3;
  results[2].plans = 4;
  results[2].plan_ms_total = 2.0;
  results[2].plan_ms_max = 1.5;
  const EvalReport r = Aggregate("astar", "eval", results, 1.0);
  EXPECT_NEAR(r.spl, (100.0 / 120.0 + 1.0 + 0.0) / 3.0, 1e-12);
  EXPECT_DOUBLE_EQ(r.replans_mean, 1.0);
  EXPECT_DOUBLE_EQ(r.plan_ms_mean, 0.5);
  EXPECT_DOUBLE_EQ(r.plan_ms_max, 1.5);
  const Json json = Json::parse(ReportToJson(r));
  EXPECT_EQ(json["spl"], 0.6111);
  EXPECT_EQ(json["replans_mean"], 1.0);
  EXPECT_EQ(json["plan_ms_max"], 1.5);
}

}  // namespace
}  // namespace dronerl

// The A* baseline: flies one route of a DroneEnv with continuous velocity set-points, seeing
// the town only through a dense LiDAR at a locked altitude.
//   LiDAR sweeps (at the sensor's rate) -> LidarGridMap -> A* on the inflated grid (re-planned
//   when the path ahead is seen blocked, throttled) -> line-of-sight shortening
//   -> PathFollower -> DroneEnv::StepVelocity
// Altitude: locked at the target's altitude, so the env's 3-D target-radius test is met in the
// horizontal plane. The drone climbs or descends to it at the start: with
// astar.climb_while_flying (the default) while already flying its plan, the climb taking what
// it needs of the speed limit first, and the map holding everything the sweeps saw on the way
// (more than is there at the locked altitude: safe); on arrival the map starts afresh at the
// locked altitude and the path is re-planned. Without it, straight up or down first.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "common/agents/eval_options.h"
#include "common/agents/flight_readings.h"
#include "common/agents/lidar_grid_map.h"
#include "common/agents/path_follower.h"
#include "common/agents/route_eval.h"
#include "common/plan/grid_planner.h"
#include "common/sim/drone_env.h"
#include "common/sim/lidar.h"

namespace dronerl {

// What one flown route gives.
struct AStarRouteResult {
  Outcome outcome = Outcome::kRunning;
  double flight_time_s = 0.0;  // simulated seconds
  double path_length_m = 0.0;  // distance flown
  int steps = 0;               // control steps
  int plans = 0;               // searches run, the first included
  int replans = 0;             // searches after the first
  int failed_plans = 0;        // searches that found no path (on both clearances)
  int scans = 0;               // LiDAR scans (each of lidar_sweeps sweeps)
  int64_t expansions = 0;
  double plan_ms_total = 0.0;
  double plan_ms_max = 0.0;
  double max_deviation_m = 0.0;  // farthest the drone got from its path (plan view)
  Eigen::Vector3d final_position = Eigen::Vector3d::Zero();  // where the flight ended
};

// One agent per thread; it reuses its map, planner and scan buffers across routes. A
// RouteAgent, so FlyRoutes (common/agents/route_eval.h) and `dronerl eval --agent astar` run it:
// each Decide scans when a scan is due, re-plans when needed and gives the follower's velocity
// set-point.
class AStarAgent : public RouteAgent {
 public:
  // `world` fixes the grid's extent; the drone's limits come from its options.
  AStarAgent(const World& world, const AStarOptions& options);

  // A flight starts on env.route(): a fresh map, the altitude locked at the target's. `env`
  // must be built on a world with the same town limits as the agent's. noise_seed seeds the
  // env's distance-sensor noise, which the agent does not use.
  void Begin(DroneEnv& env, std::span<const float> obs, uint64_t noise_seed) override;
  // The next velocity set-point: the climb first (without climb_while_flying), then the scans
  // (when due), re-plans (when needed) and the follower's command.
  DroneCommand Decide(DroneEnv& env, std::span<const float> obs) override;
  // Counts the step, records it, and the farthest deviation from the path.
  void Stepped(DroneEnv& env, std::span<const float> obs, const StepResult& step) override;
  // The flight's result (reference_length_m left unknown: see AddReferenceLengths), with the
  // planner's counts; last_result() has the details.
  RouteResult Finish(DroneEnv& env) override;

  // Fly (Reset `env` to `route` and fly it until the episode ends) with the detailed result.
  AStarRouteResult FlyDetailed(DroneEnv& env, const Route& route, uint64_t noise_seed);
  // The detailed result of the flight under way (counts so far), or of the last one once
  // Finish ran.
  const AStarRouteResult& last_result() const { return result_; }

  // Keep the positions of the last flight, one per control step (off by default), and its
  // readings: readings()[0] at the start, readings()[i + 1] after step i.
  void set_record_trajectory(bool on) { record_ = on; }
  const std::vector<Eigen::Vector3d>& trajectory() const { return trajectory_; }
  const std::vector<FlightReadings>& readings() const { return readings_; }
  const LidarGridMap& map() const { return map_; }
  const PathFollower& follower() const { return follower_; }

 private:
  // One scan (every sweep); returns how many inflated cells became blocked.
  int Scan(DroneEnv& env, AStarRouteResult& result);
  // Plans from the drone's position to the target on the inflated layer (then the tight one);
  // false when neither has a path.
  bool Plan(const Eigen::Vector3d& position, AStarRouteResult& result);
  // Arc length along the current path of its first blocked point from the drone on, or +inf.
  double FirstBlockedArc() const;
  // astar.evade_m: `horizontal` changed so as not to close in on the last scan's nearest hit,
  // and to back away from it when inside evade_m.
  Eigen::Vector2d Evade(const Eigen::Vector2d& p, Eigen::Vector2d horizontal) const;
  // The vertical set-point towards the locked altitude: as fast as braking allows.
  double ClimbSpeed(const DroneEnv& env) const;
  bool AtAltitude(const DroneEnv& env) const;
  // The flight at the locked altitude starts: a scan at once, then a plan.
  void StartFlying(const DroneEnv& env);

  enum class Phase {
    kClimbFirst,  // without climb_while_flying: straight up or down to the locked altitude
    kFlying,      // scans, plans, follows (with climb_while_flying, climbing at first)
  };

  AStarOptions options_;
  DroneOptions drone_;
  double target_radius_m_;
  Lidar lidar_;       // the main sweep, at the locked altitude
  Lidar side_lidar_;  // the sweeps just above and below it
  LidarGridMap map_;
  GridPlanner planner_;
  PathFollower follower_;
  LidarScan scan_;
  Route route_;
  double altitude_m_ = 0.0;
  bool has_nearest_hit_ = false;  // the last scan's nearest hit in plan view (evasion)
  Eigen::Vector2d nearest_hit_ = Eigen::Vector2d::Zero();
  // The flight under way.
  AStarRouteResult result_;
  Phase phase_ = Phase::kFlying;
  double next_scan_ = 0.0;  // sim time of the next scan
  double last_plan_ = 0.0;  // sim time of the last search
  bool replan_ = true;      // a search is wanted
  bool climbing_ = false;   // flying while still climbing to the locked altitude
  bool record_ = false;
  std::vector<Eigen::Vector3d> trajectory_;
  std::vector<FlightReadings> readings_;
};

}  // namespace dronerl

#include "common/agents/astar_agent.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "common/agents/known_town_grid.h"

namespace dronerl {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

FollowerLimits LimitsOf(const DroneOptions& drone, const AStarOptions& o) {
  FollowerLimits l;
  l.max_speed_mps = drone.max_speed_mps;
  l.brake_accel_mps2 = o.brake_accel_fraction * drone.max_accel_mps2;
  l.drone_velocity_gain_per_s = drone.velocity_gain_per_s;
  l.tracking_gain_per_s = std::max(drone.velocity_gain_per_s, o.tracking_gain_per_s);
  l.response_time_s = 1.0 / l.tracking_gain_per_s;
  l.corner_speed_mps = o.corner_speed_mps;
  l.cross_track_gain_per_s = o.cross_track_gain_per_s;
  return l;
}

SensorOptions SideSweepSensor(SensorOptions sensors, const AStarOptions& o) {
  sensors.lidar_rays = o.side_sweep_rays;
  sensors.lidar_range_m = o.side_sweep_range_m;
  return sensors;
}

// The nearest passable cell to `c` within `reach` cells (rings outwards), or `c` itself.
GridCell NearestPassable(const OccupancyGrid& grid, GridCell c, int reach) {
  if (grid.Passable(c)) return c;
  for (int r = 1; r <= reach; ++r) {
    GridCell best = c;
    double best_d = kInf;
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        if (std::max(std::abs(dx), std::abs(dy)) != r) continue;
        const GridCell n{c.x + dx, c.y + dy};
        const double d = std::hypot(dx, dy);
        if (grid.Passable(n) && d < best_d) {
          best = n;
          best_d = d;
        }
      }
    }
    if (best_d < kInf) return best;
  }
  return c;
}

}  // namespace

AStarAgent::AStarAgent(const World& world, const AStarOptions& options)
    : options_(options),
      drone_(world.options().drone),
      target_radius_m_(world.options().reward.target_radius_m),
      lidar_(world.options().sensors),
      side_lidar_(SideSweepSensor(world.options().sensors, options)),
      map_(EmptyTownGrid(world.town(), options.cell_m),
           InflationRadius(world.options().drone.radius_m, options), world.options().drone.radius_m,
           options.map_decay_s),
      planner_(options.max_expansions),
      follower_(LimitsOf(world.options().drone, options)) {}

int AStarAgent::Scan(DroneEnv& env, AStarRouteResult& result) {
  ++result.scans;
  const Eigen::Vector3d p = env.position();
  int added = 0;
  const std::vector<double> sweeps = SweepAltitudes(p.z(), drone_.radius_m, options_);
  double nearest = kInf;
  has_nearest_hit_ = false;
  for (size_t i = 0; i < sweeps.size(); ++i) {
    const Lidar& lidar = sweeps.size() == 1 || i == 1 ? lidar_ : side_lidar_;
    lidar.Scan(env.collision_world(), Eigen::Vector3d(p.x(), p.y(), sweeps[i]), &scan_);
    added += map_.Insert(scan_, env.sim_time_s());
    if (options_.evade_m <= 0) continue;
    for (size_t k = 0; k < scan_.hit.size(); ++k) {
      if (!scan_.hit[k] || scan_.ranges_m[k] >= nearest) continue;
      nearest = scan_.ranges_m[k];
      nearest_hit_ = scan_.hit_points[k].head<2>();
      has_nearest_hit_ = true;
    }
  }
  return added;
}

bool AStarAgent::Plan(const Eigen::Vector3d& position, AStarRouteResult& result) {
  const PlanePoint from{position.x(), position.y()};
  const PlanePoint to{route_.target.x(), route_.target.y()};
  for (const OccupancyGrid* grid : {&map_.inflated(), &map_.tight()}) {
    // The drone may have drifted into the inflated band (or found an obstacle close by): plan
    // from the nearest cell outside it. Likewise for a target close to an obstacle.
    const int reach = static_cast<int>(std::ceil(2.0 * InflationRadius(drone_.radius_m, options_) /
                                                 options_.cell_m)) +
                      2;
    const GridCell start = NearestPassable(*grid, grid->WorldToCell(from), reach);
    const GridCell goal = NearestPassable(*grid, grid->WorldToCell(to), reach);
    const PlanResult r = planner_.Plan(*grid, start, goal);
    ++result.plans;
    result.expansions += r.expansions;
    result.plan_ms_total += r.ms;
    result.plan_ms_max = std::max(result.plan_ms_max, r.ms);
    if (!r.found()) continue;
    std::vector<PlanePoint> points = PathPoints(*grid, ShortenPath(*grid, r.cells), from, to);
    if (points.size() < 2) points = {from, to};
    // Started off-grid-path (drifted into the band): first go to the start cell's centre.
    if (!(grid->WorldToCell(from) == start))
      points.insert(points.begin() + 1, grid->CellCenter(start));
    const double end_speed =
        std::sqrt(2.0 * options_.brake_accel_fraction * drone_.max_accel_mps2 * target_radius_m_);
    follower_.SetPath(std::move(points), end_speed);
    return true;
  }
  ++result.failed_plans;
  return false;
}

double AStarAgent::FirstBlockedArc() const {
  if (!follower_.has_path()) return kInf;
  const OccupancyGrid& grid = map_.inflated();
  const auto& pts = follower_.points();
  const double step = 0.5 * options_.cell_m;
  double arc = 0.0;
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const double len = std::hypot(pts[i + 1].x - pts[i].x, pts[i + 1].y - pts[i].y);
    if (static_cast<int>(i) >= follower_.segment()) {
      // From the drone's projection on its segment on, sampled at half a cell.
      const double from = static_cast<int>(i) == follower_.segment() ? follower_.arc_m() - arc : 0;
      for (double s = std::max(0.0, from); s <= len; s += step) {
        const double f = len > 0 ? s / len : 0.0;
        const PlanePoint q{pts[i].x + f * (pts[i + 1].x - pts[i].x),
                           pts[i].y + f * (pts[i + 1].y - pts[i].y)};
        if (!grid.Passable(grid.WorldToCell(q))) return arc + s;
      }
    }
    arc += len;
  }
  return kInf;
}

Eigen::Vector2d AStarAgent::Evade(const Eigen::Vector2d& p, Eigen::Vector2d horizontal) const {
  if (options_.evade_m <= 0 || !has_nearest_hit_) return horizontal;
  const Eigen::Vector2d away = p - nearest_hit_;
  const double d = away.norm();
  if (d >= options_.evade_m || d < 1e-6) return horizontal;
  const Eigen::Vector2d u = away / d;
  const double closing = -horizontal.dot(u);
  if (closing > 0) horizontal += closing * u;
  horizontal += options_.evade_gain_per_s * (options_.evade_m - d) * u;
  const double norm = horizontal.norm();
  if (norm > drone_.max_speed_mps) horizontal *= drone_.max_speed_mps / norm;
  return horizontal;
}

// The vertical set-point towards the locked altitude: as fast as braking allows.
double AStarAgent::ClimbSpeed(const DroneEnv& env) const {
  const double vmax = drone_.max_speed_mps;
  const double brake = options_.brake_accel_fraction * drone_.max_accel_mps2;
  const double lag_s = 1.0 / drone_.velocity_gain_per_s;
  const double dz = altitude_m_ - env.position().z();
  const double reach = std::max(0.0, std::abs(dz) - std::abs(env.velocity().z()) * lag_s);
  const double speed = std::min(
      vmax, std::max(std::sqrt(2 * brake * reach), options_.altitude_gain_per_s * std::abs(dz)));
  return std::copysign(speed, dz);
}

bool AStarAgent::AtAltitude(const DroneEnv& env) const {
  return std::abs(altitude_m_ - env.position().z()) < 0.1 && std::abs(env.velocity().z()) < 0.3;
}

void AStarAgent::StartFlying(const DroneEnv& env) {
  phase_ = Phase::kFlying;
  next_scan_ = env.sim_time_s();
  last_plan_ = -kInf;
  replan_ = true;
  climbing_ = !AtAltitude(env);
}

void AStarAgent::Begin(DroneEnv& env, std::span<const float> obs, uint64_t /*noise_seed*/) {
  result_ = AStarRouteResult{};
  route_ = env.route();
  altitude_m_ = route_.target.z();
  map_.Reset();
  has_nearest_hit_ = false;
  trajectory_.clear();
  readings_.clear();
  if (record_) readings_.push_back(ReadFlight(env, obs));
  // 1. Without climb_while_flying: straight up or down to the locked altitude first (Decide
  // starts the flight once there). 2. With it, the flight at once.
  if (options_.climb_while_flying) {
    StartFlying(env);
  } else {
    phase_ = Phase::kClimbFirst;
  }
}

DroneCommand AStarAgent::Decide(DroneEnv& env, std::span<const float> /*obs*/) {
  if (phase_ == Phase::kClimbFirst) {
    if (!AtAltitude(env)) return DroneCommand::Velocity(Eigen::Vector3d(0.0, 0.0, ClimbSpeed(env)));
    StartFlying(env);
  }
  // 2. The flight at the locked altitude (with climb_while_flying, the climb goes on at first:
  // the map then holds what the sweeps saw at every altitude passed, a superset of the locked
  // altitude's obstacles; once there, the map starts afresh and the path is re-planned).
  const double vmax = drone_.max_speed_mps;
  if (climbing_ && AtAltitude(env)) {
    climbing_ = false;
    map_.Reset();
    next_scan_ = env.sim_time_s();
    replan_ = true;
    last_plan_ = -kInf;
  }
  const double now = env.sim_time_s();
  if (now >= next_scan_ - 1e-9) {
    next_scan_ += lidar_.scan_period_s();
    const bool added = Scan(env, result_) > 0;
    map_.Decay(now);  // after the scan: what it saw empty, and did not hit, goes
    if (added && FirstBlockedArc() < kInf) replan_ = true;
  }
  if (follower_.has_path() && follower_.deviation_m() > options_.deviation_replan_m) {
    replan_ = true;
  }
  if (replan_ && now - last_plan_ >= options_.replan_min_interval_s - 1e-9) {
    if (result_.plans > 0) ++result_.replans;
    if (Plan(env.position(), result_)) replan_ = false;
    last_plan_ = now;
  }
  const Eigen::Vector3d& p = env.position();
  const Eigen::Vector3d& v = env.velocity();
  // While a re-plan waits for its turn, brake so as to stop before the blocked point.
  const double stop = replan_ ? FirstBlockedArc() - options_.cell_m : kInf;
  Eigen::Vector2d horizontal = follower_.has_path()
                                   ? follower_.Command(p.head<2>(), v.head<2>(), stop)
                                   : Eigen::Vector2d::Zero();
  horizontal = Evade(p.head<2>(), horizontal);
  double vz = std::clamp(options_.altitude_gain_per_s * (altitude_m_ - p.z()), -vmax, vmax);
  if (climbing_) {
    // The climb has the first claim on the speed limit; the horizontal flight gets the rest.
    vz = ClimbSpeed(env);
    const double room = std::sqrt(std::max(0.0, vmax * vmax - vz * vz));
    if (horizontal.norm() > room) horizontal *= room / horizontal.norm();
  }
  return DroneCommand::Velocity(Eigen::Vector3d(horizontal.x(), horizontal.y(), vz));
}

void AStarAgent::Stepped(DroneEnv& env, std::span<const float> obs, const StepResult& /*step*/) {
  ++result_.steps;
  if (record_) {
    trajectory_.push_back(env.position());
    readings_.push_back(ReadFlight(env, obs));
  }
  // The climb-first phase follows no path.
  if (phase_ == Phase::kFlying)
    result_.max_deviation_m = std::max(result_.max_deviation_m, follower_.deviation_m());
}

RouteResult AStarAgent::Finish(DroneEnv& env) {
  const EpisodeSummary s = env.summary();
  result_.outcome = s.outcome;
  result_.flight_time_s = s.sim_time_s;
  result_.path_length_m = s.path_length_m;
  result_.final_position = env.position();
  RouteResult r = RouteResultFromEpisode(s);
  r.steps = result_.steps;  // the velocity set-points A* sent
  r.plans = result_.plans;
  r.replans = result_.replans;
  r.plan_ms_total = result_.plan_ms_total;
  r.plan_ms_max = result_.plan_ms_max;
  return r;
}

AStarRouteResult AStarAgent::FlyDetailed(DroneEnv& env, const Route& route, uint64_t noise_seed) {
  Fly(env, route, noise_seed);
  return result_;
}

}  // namespace dronerl

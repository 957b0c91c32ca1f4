// Cross-field checks of the drone world's options, run once when a config is loaded: each
// failure is a ConfigError naming the key, its value and what it must satisfy.
#include "common/sim/env_options.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace dronerl {
namespace {

void Require(bool ok, const std::string& key, double value, const std::string& problem) {
  if (!ok) throw ConfigError("env." + key, ToConfigString(value), problem);
}

}  // namespace

void EnvOptions::Validate() const {
  const TownOptions& t = town;
  // Along x: world start < start zone < town < finish zone < world end.
  Require(t.start_zone_min_x_m > t.world_min_x_m, "town.start_zone_min_x_m", t.start_zone_min_x_m,
          "must be > town.world_min_x_m (the zone lies inside the world)");
  Require(t.start_zone_max_x_m > t.start_zone_min_x_m, "town.start_zone_max_x_m",
          t.start_zone_max_x_m, "must be > town.start_zone_min_x_m");
  Require(t.town_min_x_m >= t.start_zone_max_x_m, "town.town_min_x_m", t.town_min_x_m,
          "must be >= town.start_zone_max_x_m (the town lies between the zones)");
  Require(t.town_max_x_m > t.town_min_x_m, "town.town_max_x_m", t.town_max_x_m,
          "must be > town.town_min_x_m");
  Require(t.finish_zone_min_x_m >= t.town_max_x_m, "town.finish_zone_min_x_m",
          t.finish_zone_min_x_m, "must be >= town.town_max_x_m (the town lies between the zones)");
  Require(t.finish_zone_max_x_m > t.finish_zone_min_x_m, "town.finish_zone_max_x_m",
          t.finish_zone_max_x_m, "must be > town.finish_zone_min_x_m");
  Require(t.world_max_x_m > t.finish_zone_max_x_m, "town.finish_zone_max_x_m",
          t.finish_zone_max_x_m, "must be < town.world_max_x_m (the zone lies inside the world)");
  Require(t.zone_half_width_m < t.world_half_width_m, "town.zone_half_width_m", t.zone_half_width_m,
          "must be < town.world_half_width_m (zones inside the world)");
  Require(t.town_half_width_m <= t.world_half_width_m, "town.town_half_width_m",
          t.town_half_width_m, "must be <= town.world_half_width_m");
  Require(t.building_max_side_m >= t.building_min_side_m, "town.building_max_side_m",
          t.building_max_side_m, "must be >= town.building_min_side_m");
  Require(t.building_min_height_m < 0.9 * t.ceiling_m, "town.building_min_height_m",
          t.building_min_height_m, "must be < 0.9 * town.ceiling_m");
  Require(t.ball_max_radius_m >= t.ball_min_radius_m, "town.ball_max_radius_m", t.ball_max_radius_m,
          "must be >= town.ball_min_radius_m");
  Require(t.cylinder_max_radius_m >= t.cylinder_min_radius_m, "town.cylinder_max_radius_m",
          t.cylinder_max_radius_m, "must be >= town.cylinder_min_radius_m");
  Require(t.cylinder_min_height_m < 1.2 * t.ceiling_m, "town.cylinder_min_height_m",
          t.cylinder_min_height_m, "must be < 1.2 * town.ceiling_m");

  // Altitudes: the drone starts clear of the floor and below the ceiling.
  Require(routes.min_altitude_m > drone.radius_m, "routes.min_altitude_m", routes.min_altitude_m,
          "must be > drone.radius_m (a route must not start on the floor)");
  Require(routes.max_altitude_m >= routes.min_altitude_m, "routes.max_altitude_m",
          routes.max_altitude_m, "must be >= routes.min_altitude_m");
  Require(routes.max_altitude_m < t.ceiling_m, "routes.max_altitude_m", routes.max_altitude_m,
          "must be < town.ceiling_m");

  // Sensors.
  Require(sensors.range_min_m < sensors.range_max_m, "sensors.range_min_m", sensors.range_min_m,
          "must be < sensors.range_max_m");
  const auto& range = sensors.range;
  if (range.size() > kMaxRangeSensors)
    throw ConfigError("env.sensors.range", std::to_string(range.size()) + " sensors",
                      "at most " + std::to_string(kMaxRangeSensors) + " range sensors");
  for (size_t i = 0; i < range.size(); ++i) {
    for (size_t j = 0; j < i; ++j)
      if (range[j].name == range[i].name)
        throw ConfigError("env.sensors.range[" + std::to_string(i) + "].name", range[i].name,
                          "repeats env.sensors.range[" + std::to_string(j) +
                              "]'s name (each sensor needs its own)");
  }
  if (sensors.depth.enabled() &&
      static_cast<long long>(sensors.depth.width) * sensors.depth.height > kMaxDepthRays)
    throw ConfigError(
        "env.sensors.depth",
        std::to_string(sensors.depth.width) + " x " + std::to_string(sensors.depth.height),
        "at most " + std::to_string(kMaxDepthRays) + " rays (width * height)");
  // The actor reads a prefix of the observation, so the grid must close it: one frame.
  if (sensors.depth.critic_only && !(sensors.depth.enabled() && sensors.history == 1))
    throw ConfigError("env.sensors.depth.critic_only", "true",
                      "needs a depth grid (width and height > 0) and env.sensors.history 1");
  const bool has_front = std::any_of(range.begin(), range.end(),
                                     [](const RangeSensorOptions& r) { return r.name == "front"; });
  Require(reward.proximity_penalty == 0 || has_front, "reward.proximity_penalty",
          reward.proximity_penalty,
          "reads the range sensor named front, and env.sensors.range has none");

  // Physics: at top speed one physics step moves less than the drone's radius, so no
  // collision slips between two checks.
  const double physics_hz = drone.control_hz * drone.physics_steps_per_control;
  Require(drone.max_speed_mps / physics_hz < drone.radius_m, "drone.physics_steps_per_control",
          drone.physics_steps_per_control,
          "too few: at max_speed_mps one physics step moves " +
              ToConfigString(drone.max_speed_mps / physics_hz) +
              " m, more than drone.radius_m; raise it or control_hz");
  Require(episode.max_flight_s >= 1.0 / drone.control_hz, "episode.max_flight_s",
          episode.max_flight_s, "must be >= one control step (1 / drone.control_hz)");
  Require(reward.target_radius_m > drone.radius_m, "reward.target_radius_m", reward.target_radius_m,
          "must be > drone.radius_m");
  // Wind pushes the drone through its drag alone.
  Require(!wind.enabled() || drone.drag_per_s > 0, "drone.drag_per_s", drone.drag_per_s,
          "must be > 0 when env.wind is on (the wind acts through the drone's drag)");
  // Moving obstacles: ranges in order, and the drone and an obstacle closing head-on at top
  // speed move less than their radii in one physics step, so no contact slips between checks.
  const MovingObstacleOptions& m = t.moving;
  if (m.enabled()) {
    Require(m.max_speed_mps >= m.min_speed_mps, "town.moving.max_speed_mps", m.max_speed_mps,
            "must be >= town.moving.min_speed_mps");
    Require(m.max_path_extent_m >= m.min_path_extent_m, "town.moving.max_path_extent_m",
            m.max_path_extent_m, "must be >= town.moving.min_path_extent_m");
    Require(m.ball_max_radius_m >= m.ball_min_radius_m, "town.moving.ball_max_radius_m",
            m.ball_max_radius_m, "must be >= town.moving.ball_min_radius_m");
    Require(m.cylinder_max_radius_m >= m.cylinder_min_radius_m, "town.moving.cylinder_max_radius_m",
            m.cylinder_max_radius_m, "must be >= town.moving.cylinder_min_radius_m");
    const double closing_m = (drone.max_speed_mps + m.max_speed_mps) / physics_hz;
    const double smallest_m =
        drone.radius_m + std::min(m.ball_min_radius_m, m.cylinder_min_radius_m);
    Require(closing_m < smallest_m, "town.moving.max_speed_mps", m.max_speed_mps,
            "too fast: with drone.max_speed_mps the two close " + ToConfigString(closing_m) +
                " m in one physics step, more than the drone's and the smallest obstacle's "
                "radii");
  }
  // A swarm flies one town: every drone's route is in it.
  if (swarm.drones > 1 && !t.train_seeds.empty())
    throw ConfigError("env.town.train_seeds", "a range",
                      "must be empty with env.swarm.drones > 1 (a swarm flies one town)");
  if (swarm.drones > 1 && kind != "drone")
    throw ConfigError("env.swarm.drones", std::to_string(swarm.drones),
                      "must be 1 unless env.kind is drone");
  Require(swarm.drones == 1 || swarm.separation_m > 2 * drone.radius_m, "swarm.separation_m",
          swarm.separation_m, "must be > 2 * drone.radius_m (drones must not start touching)");
  // Route capacity needs the generated town: World::Build checks it (common/sim/world.cc).
}

}  // namespace dronerl

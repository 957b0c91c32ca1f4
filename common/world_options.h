// Options of the drone world: the town, the routes, the drone, its sensors, the reward and the
// episode limits. Units are in the names; x points from the start zone to the finish zone,
// z is up, the ground is z = 0.
#pragma once

#include <cstdint>

#include "common/config_fields.h"

namespace dronerl {

struct TownOptions {
  uint64_t seed = 1;             // the town's layout is a pure function of this seed
  double world_min_x_m = -10.0;  // world limits: leaving this box ends the episode
  double world_max_x_m = 170.0;
  double world_half_width_m = 60.0;  // |y| limit
  double ceiling_m = 30.0;
  double start_zone_min_x_m = 0.0;  // start zone: x range, full width minus a margin
  double start_zone_max_x_m = 10.0;
  double town_min_x_m = 20.0;  // obstacles lie in this x range
  double town_max_x_m = 140.0;
  double finish_zone_min_x_m = 150.0;
  double finish_zone_max_x_m = 160.0;
  double zone_half_width_m = 50.0;  // |y| range of the zones' route points
  int buildings = 60;
  int balls = 25;
  int cylinders = 25;

  template <class V>
  void Visit(V& v) {
    v.Field("seed", seed);
    v.Field("world_min_x_m", world_min_x_m, Finite());
    v.Field("world_max_x_m", world_max_x_m, Finite());
    v.Field("world_half_width_m", world_half_width_m, Positive());
    v.Field("ceiling_m", ceiling_m, Positive());
    v.Field("start_zone_min_x_m", start_zone_min_x_m, Finite());
    v.Field("start_zone_max_x_m", start_zone_max_x_m, Finite());
    v.Field("town_min_x_m", town_min_x_m, Finite());
    v.Field("town_max_x_m", town_max_x_m, Finite());
    v.Field("finish_zone_min_x_m", finish_zone_min_x_m, Finite());
    v.Field("finish_zone_max_x_m", finish_zone_max_x_m, Finite());
    v.Field("zone_half_width_m", zone_half_width_m, Positive());
    v.Field("buildings", buildings, NonNegative());
    v.Field("balls", balls, NonNegative());
    v.Field("cylinders", cylinders, NonNegative());
  }
};

struct RouteOptions {
  uint64_t seed = 7;
  int train_routes = 10000;
  int eval_routes = 1000;
  double clearance_m = 2.0;     // no route point closer than this to an obstacle
  double min_altitude_m = 2.0;  // route points' altitude range
  double max_altitude_m = 10.0;

  template <class V>
  void Visit(V& v) {
    v.Field("seed", seed);
    v.Field("train_routes", train_routes, NonNegative());
    v.Field("eval_routes", eval_routes, NonNegative());
    v.Field("clearance_m", clearance_m, NonNegative());
    v.Field("min_altitude_m", min_altitude_m, Positive());
    v.Field("max_altitude_m", max_altitude_m, Positive());
  }
};

struct DroneOptions {
  double radius_m = 0.3;              // collision sphere, quadrotor-sized
  double action_increment_mps = 1.0;  // each discrete action adds this to the set-point
  double max_speed_mps = 5.0;
  double max_accel_mps2 = 5.0;
  double max_tilt_deg = 30.0;
  double control_hz = 10.0;           // decisions per simulated second
  int physics_steps_per_control = 5;  // physics at control_hz * this

  template <class V>
  void Visit(V& v) {
    v.Field("radius_m", radius_m, Positive());
    v.Field("action_increment_mps", action_increment_mps, Positive());
    v.Field("max_speed_mps", max_speed_mps, Positive());
    v.Field("max_accel_mps2", max_accel_mps2, Positive());
    v.Field("max_tilt_deg", max_tilt_deg, InRange(1, 89));
    v.Field("control_hz", control_hz, Positive());
    v.Field("physics_steps_per_control", physics_steps_per_control, Positive());
  }
};

struct SensorOptions {
  double range_min_m = 0.2;  // AirSim's distance-sensor defaults
  double range_max_m = 40.0;
  double noise_sigma_m = 0.2;
  bool noise = true;
  int lidar_rays = 360;  // horizontal sweep for the A* agent
  double lidar_range_m = 40.0;
  double lidar_hz = 10.0;

  template <class V>
  void Visit(V& v) {
    v.Field("range_min_m", range_min_m, NonNegative());
    v.Field("range_max_m", range_max_m, Positive());
    v.Field("noise_sigma_m", noise_sigma_m, NonNegative());
    v.Field("noise", noise);
    v.Field("lidar_rays", lidar_rays, Positive());
    v.Field("lidar_range_m", lidar_range_m, Positive());
    v.Field("lidar_hz", lidar_hz, Positive());
  }
};

struct RewardOptions {
  double progress_scale = 1.0;  // reward per metre gained towards the target
  double reach_bonus = 100.0;
  double target_radius_m = 2.0;
  double crash_obstacle = -100.0;
  double crash_floor = -100.0;
  double timeout = -100.0;
  double out_of_bounds = -100.0;

  template <class V>
  void Visit(V& v) {
    v.Field("progress_scale", progress_scale, Finite());
    v.Field("reach_bonus", reach_bonus, Finite());
    v.Field("target_radius_m", target_radius_m, Positive());
    v.Field("crash_obstacle", crash_obstacle, Finite());
    v.Field("crash_floor", crash_floor, Finite());
    v.Field("timeout", timeout, Finite());
    v.Field("out_of_bounds", out_of_bounds, Finite());
  }
};

struct EpisodeOptions {
  double max_flight_s = 120.0;  // simulated seconds before a timeout (a truncation)

  template <class V>
  void Visit(V& v) {
    v.Field("max_flight_s", max_flight_s, Positive());
  }
};

}  // namespace dronerl

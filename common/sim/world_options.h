// Options of the drone world: the town, the routes, the drone, its sensors, the reward and the
// episode limits. Units are in the names; x points from the start zone to the finish zone,
// z is up, the ground is z = 0. Cross-field checks: EnvOptions::Validate (env_options.cc).
#pragma once

#include <cstdint>
#include <vector>

#include "common/config/config_fields.h"
#include "common/sim/depth_grid_options.h"
#include "common/sim/moving_obstacle_options.h"
#include "common/sim/range_sensor_options.h"

namespace dronerl {

// Town seeds from here up are held out for testing generalisation: never trained on.
inline constexpr uint64_t kHeldOutTownSeed = 1000000;

// The town's layout (town.h), in the manner of AirSim's Blocks: start zone, town, finish zone
// along +x. Obstacles keep their whole footprint inside the town's x range and |y| limit, and
// keep min_gap_m apart from each other in plan view, so a passage always exists at any altitude.
struct TownOptions {
  uint64_t seed = 1;  // the town's layout is a pure function of these options
  // Training draws each episode's town from seeds A..B (inclusive) when set, [A, B]; empty:
  // town `seed` only. Evaluation always flies town `seed`. Seeds from kHeldOutTownSeed up are
  // the held-out range: training refuses them (no shipped config uses them).
  std::vector<int> train_seeds;
  double world_min_x_m = -10.0;  // world limits: leaving this box ends the episode
  double world_max_x_m = 110.0;
  double world_half_width_m = 60.0;  // |y| limit
  double ceiling_m = 30.0;
  double start_zone_min_x_m = 0.0;  // start zone: x range, |y| <= zone_half_width_m
  double start_zone_max_x_m = 10.0;
  double town_min_x_m = 20.0;  // obstacles lie in this x range ...
  double town_max_x_m = 80.0;
  double town_half_width_m = 50.0;  // ... and in |y| <= this
  double finish_zone_min_x_m = 90.0;
  double finish_zone_max_x_m = 100.0;
  double zone_half_width_m = 40.0;  // |y| range of the zones' route points
  double min_gap_m = 5.0;           // plan-view gap between any two obstacles (passage width)
  int buildings = 28;               // requested counts; a crowded town may place fewer
  int balls = 8;
  int cylinders = 8;
  double building_min_side_m = 4.0;  // footprint side lengths
  double building_max_side_m = 10.0;
  double building_min_height_m = 4.0;
  double tall_building_fraction = 0.35;  // buildings taller than the ceiling
  double ball_min_radius_m = 1.5;
  double ball_max_radius_m = 4.0;
  double floating_ball_fraction = 0.5;  // balls whose bottom is above the ground
  double cylinder_min_radius_m = 1.0;
  double cylinder_max_radius_m = 3.0;
  double cylinder_min_height_m = 6.0;
  int placement_attempts = 200;  // tries per obstacle before it is left out
  MovingObstacleOptions moving;  // none by default: the static town

  template <class V>
  void Visit(V& v) {
    v.Field("seed", seed);
    v.Field("train_seeds", train_seeds, SeedRange());
    v.Field("world_min_x_m", world_min_x_m, Finite());
    v.Field("world_max_x_m", world_max_x_m, Finite());
    v.Field("world_half_width_m", world_half_width_m, Positive());
    v.Field("ceiling_m", ceiling_m, Positive());
    v.Field("start_zone_min_x_m", start_zone_min_x_m, Finite());
    v.Field("start_zone_max_x_m", start_zone_max_x_m, Finite());
    v.Field("town_min_x_m", town_min_x_m, Finite());
    v.Field("town_max_x_m", town_max_x_m, Finite());
    v.Field("town_half_width_m", town_half_width_m, Positive());
    v.Field("finish_zone_min_x_m", finish_zone_min_x_m, Finite());
    v.Field("finish_zone_max_x_m", finish_zone_max_x_m, Finite());
    v.Field("zone_half_width_m", zone_half_width_m, Positive());
    v.Field("min_gap_m", min_gap_m, NonNegative());
    v.Field("buildings", buildings, NonNegative());
    v.Field("balls", balls, NonNegative());
    v.Field("cylinders", cylinders, NonNegative());
    v.Field("building_min_side_m", building_min_side_m, Positive());
    v.Field("building_max_side_m", building_max_side_m, Positive());
    v.Field("building_min_height_m", building_min_height_m, Positive());
    v.Field("tall_building_fraction", tall_building_fraction, InRange(0, 1));
    v.Field("ball_min_radius_m", ball_min_radius_m, Positive());
    v.Field("ball_max_radius_m", ball_max_radius_m, Positive());
    v.Field("floating_ball_fraction", floating_ball_fraction, InRange(0, 1));
    v.Field("cylinder_min_radius_m", cylinder_min_radius_m, Positive());
    v.Field("cylinder_max_radius_m", cylinder_max_radius_m, Positive());
    v.Field("cylinder_min_height_m", cylinder_min_height_m, Positive());
    v.Field("placement_attempts", placement_attempts, Positive());
    v.Section("moving", moving);
  }
};

// Route points lie on a lattice of point_spacing_m inside the zones (x range, |y| <= zone half
// width, altitude range), at least clearance_m from every obstacle. Train and eval are drawn
// from separate streams of `seed`; no eval (start, target) pair is a train pair.
struct RouteOptions {
  uint64_t seed = 7;
  int train_routes = 10000;
  int eval_routes = 1000;
  double clearance_m = 2.0;     // no route point closer than this to an obstacle's surface
  double min_altitude_m = 2.0;  // route points' altitude range
  double max_altitude_m = 10.0;
  double point_spacing_m = 1.0;  // lattice of candidate route points

  template <class V>
  void Visit(V& v) {
    v.Field("seed", seed);
    v.Field("train_routes", train_routes, NonNegative());
    v.Field("eval_routes", eval_routes, NonNegative());
    v.Field("clearance_m", clearance_m, NonNegative());
    v.Field("min_altitude_m", min_altitude_m, Positive());
    v.Field("max_altitude_m", max_altitude_m, Positive());
    v.Field("point_spacing_m", point_spacing_m, Positive());
  }
};

// The drone (drone_dynamics.h): a sphere for collisions, a velocity set-point controller.
struct DroneOptions {
  double radius_m = 0.3;                  // collision sphere, quadrotor-sized
  double action_increment_mps = 1.0;      // each discrete action adds this to the set-point
  double max_speed_mps = 5.0;             // the set-point's norm is clamped to this
  double max_accel_mps2 = 5.0;            // the controller's commanded acceleration limit
  double max_tilt_deg = 30.0;             // pitch/roll limit; bounds horizontal acceleration too
  double velocity_gain_per_s = 2.0;       // commanded accel = gain * (set-point - velocity)
  double attitude_time_constant_s = 0.1;  // pitch/roll follow their command with this lag
  double drag_per_s = 0.05;               // linear drag: accel -= drag * (velocity - wind velocity)
  // Integral action on the velocity error, so the set-point is held under a steady wind
  // (env.wind); it integrates only while the command stays within max_accel_mps2, so it does
  // not wind up. 0: none (the paper's P controller).
  double velocity_integral_gain_per_s2 = 0.0;
  double control_hz = 10.0;           // decisions per simulated second
  int physics_steps_per_control = 5;  // physics at control_hz * this

  template <class V>
  void Visit(V& v) {
    v.Field("radius_m", radius_m, Positive());
    v.Field("action_increment_mps", action_increment_mps, Positive());
    v.Field("max_speed_mps", max_speed_mps, Positive());
    v.Field("max_accel_mps2", max_accel_mps2, Positive());
    v.Field("max_tilt_deg", max_tilt_deg, InRange(1, 89));
    v.Field("velocity_gain_per_s", velocity_gain_per_s, Positive());
    v.Field("attitude_time_constant_s", attitude_time_constant_s, Positive());
    v.Field("drag_per_s", drag_per_s, NonNegative());
    v.Field("velocity_integral_gain_per_s2", velocity_integral_gain_per_s2, NonNegative());
    v.Field("control_hz", control_hz, Positive());
    v.Field("physics_steps_per_control", physics_steps_per_control, Positive());
  }
};

// The range sensors (range_sensor.h; the paper's front and bottom ones by default) and the A*
// agent's LiDAR (lidar.h).
struct SensorOptions {
  // The range sensors, in observation order: a name and a body-frame direction each.
  std::vector<RangeSensorOptions> range = PaperRangeSensors();
  DepthGridOptions depth;    // optional: its rays follow the range sensors in the frame
  double range_min_m = 0.2;  // AirSim's distance-sensor defaults, shared by every range sensor
  double range_max_m = 40.0;
  double noise_sigma_m = 0.2;
  bool noise = true;       // false: exact readings
  bool body_fixed = true;  // sensors tilt with pitch/roll (as AirSim); false: gimballed
  int lidar_rays = 360;    // horizontal sweep for the A* agent
  double lidar_range_m = 40.0;
  double lidar_hz = 10.0;  // how often the A* agent scans (simulated)
  // Observation history: the observation holds the current frame and the history - 1
  // previous ones, newest first (frame size * history floats); 1 is the paper's observation.
  // At most 64 frames.
  int history = 1;
  // A swarm's radio (env.swarm): the relative position and velocity (other minus own, m and
  // m/s, in the body frame, whose yaw is fixed at 0: the world's axes, as dx dy dz) of the
  // `neighbours` nearest other drones, nearest first, zero-padded; 6 floats each, after the
  // range sensors and before the depth grid. 0: none.
  int neighbours = 0;

  template <class V>
  void Visit(V& v) {
    v.List("range", range);
    v.Section("depth", depth);
    v.Field("range_min_m", range_min_m, NonNegative());
    v.Field("range_max_m", range_max_m, Positive());
    v.Field("noise_sigma_m", noise_sigma_m, NonNegative());
    v.Field("noise", noise);
    v.Field("body_fixed", body_fixed);
    v.Field("lidar_rays", lidar_rays, Positive());
    v.Field("lidar_range_m", lidar_range_m, Positive());
    v.Field("lidar_hz", lidar_hz, Positive());
    v.Field("history", history, InRange(1, 64));  // a huge value would allocate at start-up
    v.Field("neighbours", neighbours, InRange(0, 63));
  }
};

// The paper's reward: progress towards the target each step, a bonus on reaching it, and a
// penalty for each failure (added to that step's progress term).
struct RewardOptions {
  double progress_scale = 1.0;  // reward per metre gained towards the target
  double reach_bonus = 100.0;
  double target_radius_m = 2.0;
  double crash_obstacle = -100.0;
  double crash_floor = -100.0;
  double timeout = -100.0;
  double out_of_bounds = -100.0;
  double crash_drone = -100.0;  // touched another drone of the swarm (env.swarm)
  // Shaping, the paper's own next steps; each is off at 0. Penalties are per decision step.
  // Slow down next to obstacles: proximity_penalty * speed (m/s) * (1 - front / proximity_m)
  // while the front sensor reads less than proximity_m.
  double proximity_m = 5.0;
  double proximity_penalty = 0.0;
  // Keep a minimum altitude: low_altitude_penalty * (min_altitude_m - z) below it.
  double min_altitude_m = 2.0;
  double low_altitude_penalty = 0.0;
  // Keep off the world's limits (its sides and ceiling): limits_penalty * (1 - d / margin)
  // within limits_margin_m of one.
  double limits_margin_m = 5.0;
  double limits_penalty = 0.0;
  // Keep apart in a swarm: drone_proximity_penalty * (1 - d / drone_proximity_m) while the
  // nearest other drone's centre is d < drone_proximity_m away.
  double drone_proximity_m = 3.0;
  double drone_proximity_penalty = 0.0;
  // Keep a margin from what the sensors no longer see: clearance_penalty * (1 - gap /
  // clearance_m) while the gap between the drone's sphere and the nearest static obstacle's
  // surface is under clearance_m. The gap is the simulator's, not a sensor's: it shapes the
  // reward only, and the flying policy still reads the paper's sensors alone.
  double clearance_m = 1.0;
  double clearance_penalty = 0.0;

  template <class V>
  void Visit(V& v) {
    v.Field("progress_scale", progress_scale, Finite());
    v.Field("reach_bonus", reach_bonus, Finite());
    v.Field("target_radius_m", target_radius_m, Positive());
    v.Field("crash_obstacle", crash_obstacle, Finite());
    v.Field("crash_floor", crash_floor, Finite());
    v.Field("timeout", timeout, Finite());
    v.Field("out_of_bounds", out_of_bounds, Finite());
    v.Field("crash_drone", crash_drone, Finite());
    v.Field("proximity_m", proximity_m, Positive());
    v.Field("proximity_penalty", proximity_penalty, NonNegative());
    v.Field("min_altitude_m", min_altitude_m, NonNegative());
    v.Field("low_altitude_penalty", low_altitude_penalty, NonNegative());
    v.Field("limits_margin_m", limits_margin_m, Positive());
    v.Field("limits_penalty", limits_penalty, NonNegative());
    v.Field("drone_proximity_m", drone_proximity_m, Positive());
    v.Field("drone_proximity_penalty", drone_proximity_penalty, NonNegative());
    v.Field("clearance_m", clearance_m, Positive());
    v.Field("clearance_penalty", clearance_penalty, NonNegative());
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

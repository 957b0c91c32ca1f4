// Options of evaluation runs and of the A* agent (LiDAR occupancy grid, planner, path following).
#pragma once

#include <string>

#include "common/config/config_fields.h"

namespace dronerl {

// The A* agent (common/agents/astar_agent.h). Its speed and acceleration limits are the drone's
// (env.drone): these fields only shape how it uses them.
struct AStarOptions {
  double cell_m = 0.5;                 // occupancy grid resolution
  double inflate_margin_m = 0.5;       // added to the drone's radius when inflating obstacles
  double replan_min_interval_s = 0.5;  // at most one re-plan per this much flight time
  int max_expansions = 2'000'000;      // a search past this reports "no path"
  // LiDAR sweeps per scan: 1 = at the locked altitude only; 3 = also at the locked altitude
  // +- (drone radius + vertical_margin_m), so roofs and ball tops just below the drone and
  // ball bottoms just above it are seen too (a single level sweep passes them by).
  int lidar_sweeps = 3;
  double vertical_margin_m = 0.15;
  // The upper and lower sweeps only need to see what is close (what the drone could touch
  // soon), so they are sparser and shorter than the main one (sensors.lidar_*): a third of the
  // cost each.
  int side_sweep_rays = 120;
  double side_sweep_range_m = 10.0;
  double corner_speed_mps = 1.5;        // speed through a 90-degree corner of the path
  double brake_accel_fraction = 0.6;    // planned braking, as a fraction of drone.max_accel_mps2
  double cross_track_gain_per_s = 1.5;  // lateral set-point per metre off the path
  // How fast the follower wants the drone's velocity to converge (per second); its set-points
  // lead by the ratio to drone.velocity_gain_per_s (a slower drone loop is not sped up past it).
  double tracking_gain_per_s = 4.0;
  double altitude_gain_per_s = 1.5;  // vertical set-point per metre off the locked altitude
  double deviation_replan_m = 1.5;   // re-plan when the drone is this far off its path
  // Climb (or descend) to the locked altitude while already flying the plan, rather than
  // straight up first; see common/agents/astar_agent.h.
  bool climb_while_flying = true;
  // A LiDAR hit cell that a later ray sees empty, and that is not hit again for this long, is
  // forgotten (common/agents/lidar_grid_map.h), so a place a moving obstacle has left stops
  // being blocked; cells out of sight are kept. 0: never forgotten, right for the static town
  // (configs/moving.yaml sets it).
  double map_decay_s = 0.0;
  // Evasion, for obstacles that come at the drone: within evade_m (plan view) of the nearest
  // LiDAR hit of the last scan, the drone stops closing in on it and backs away at
  // evade_gain_per_s per metre inside. 0: off (the static town needs none: the plan keeps
  // its clearance).
  double evade_m = 0.0;
  double evade_gain_per_s = 2.0;

  template <class V>
  void Visit(V& v) {
    v.Field("cell_m", cell_m, Positive());
    v.Field("inflate_margin_m", inflate_margin_m, NonNegative());
    v.Field("replan_min_interval_s", replan_min_interval_s, NonNegative());
    v.Field("max_expansions", max_expansions, Positive());
    v.Field("lidar_sweeps", lidar_sweeps,
            [](int n) -> std::string { return n == 1 || n == 3 ? "" : "must be 1 or 3"; });
    v.Field("vertical_margin_m", vertical_margin_m, NonNegative());
    v.Field("side_sweep_rays", side_sweep_rays, Positive());
    v.Field("side_sweep_range_m", side_sweep_range_m, Positive());
    v.Field("corner_speed_mps", corner_speed_mps, Positive());
    v.Field("brake_accel_fraction", brake_accel_fraction, InRange(0.05, 1.0));
    v.Field("cross_track_gain_per_s", cross_track_gain_per_s, NonNegative());
    v.Field("tracking_gain_per_s", tracking_gain_per_s, Positive());
    v.Field("altitude_gain_per_s", altitude_gain_per_s, Positive());
    v.Field("deviation_replan_m", deviation_replan_m, Positive());
    v.Field("climb_while_flying", climb_while_flying);
    v.Field("map_decay_s", map_decay_s, NonNegative());
    v.Field("evade_m", evade_m, NonNegative());
    v.Field("evade_gain_per_s", evade_gain_per_s, NonNegative());
  }
};

struct EvalOptions {
  int threads = 0;      // 0 = one per core
  int every_iters = 0;  // periodic evaluation during training; 0 = off
  int routes_during_training = 100;
  // A task of an evaluation job on the pool (10 routes) must answer within this, or it goes
  // to another worker; after max_task_attempts tries of one task the job fails, naming the
  // routes (learner/eval_scheduler.h).
  double task_timeout_s = 120.0;
  int max_task_attempts = 3;
  // The periodic check's tasks flown beside training (background tasks, 25 routes each at the
  // default config) must answer within this, or they go to another worker and the silent one
  // gets no task until it answers (lagging for tasks): a few times a task's measured flight.
  double background_task_timeout_s = 10.0;
  // Outside evaluation jobs the learner holds at once (learner/pool_evaluation.h), while
  // training as while serving: per client (control-socket connection), in all, and their
  // routes in all. A job beyond any of them is refused at once, naming the bound.
  int max_jobs_per_client = 4;
  int max_queued_jobs = 64;
  int max_queued_routes = 100'000;
  // A job not finished this long after it came in is dropped with an error (ROUTER tells no
  // disconnect, so the deadline decides that its client is gone).
  double job_deadline_s = 3600.0;
  // The policy agent's actions: false, the most probable one (greedy, as the paper's
  // evaluation); true, drawn from the actor's distribution, seeded per route (the same route
  // flies the same way). Every policy flight follows it: the periodic check behind best.pb,
  // `dronerl eval` and its pool jobs.
  bool sample_actions = false;
  AStarOptions astar;

  template <class V>
  void Visit(V& v) {
    v.Field("threads", threads, NonNegative());
    v.Field("every_iters", every_iters, NonNegative());
    v.Field("routes_during_training", routes_during_training, Positive());
    v.Field("task_timeout_s", task_timeout_s, Positive());
    v.Field("max_task_attempts", max_task_attempts, InRange(1, 1000));
    v.Field("background_task_timeout_s", background_task_timeout_s, Positive());
    v.Field("max_jobs_per_client", max_jobs_per_client, InRange(1, 1'000'000));
    v.Field("max_queued_jobs", max_queued_jobs, InRange(1, 1'000'000));
    v.Field("max_queued_routes", max_queued_routes, InRange(1, 1'000'000'000));
    v.Field("job_deadline_s", job_deadline_s, Positive());
    v.Field("sample_actions", sample_actions);
    v.Section("astar", astar);
  }
};

}  // namespace dronerl

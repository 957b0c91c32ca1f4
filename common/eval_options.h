// Options of evaluation runs and of the A* agent (LiDAR occupancy grid and planner).
#pragma once

#include "common/config_fields.h"

namespace dronerl {

struct AStarOptions {
  double cell_m = 0.5;            // occupancy grid resolution
  double inflate_margin_m = 0.5;  // added to the drone's radius when inflating obstacles
  double replan_min_interval_s = 0.5;
  int max_expansions = 2'000'000;  // a search past this reports "no path"

  template <class V>
  void Visit(V& v) {
    v.Field("cell_m", cell_m, Positive());
    v.Field("inflate_margin_m", inflate_margin_m, NonNegative());
    v.Field("replan_min_interval_s", replan_min_interval_s, NonNegative());
    v.Field("max_expansions", max_expansions, Positive());
  }
};

struct EvalOptions {
  int threads = 0;      // 0 = one per core
  int every_iters = 0;  // periodic evaluation during training; 0 = off
  int routes_during_training = 100;
  AStarOptions astar;

  template <class V>
  void Visit(V& v) {
    v.Field("threads", threads, NonNegative());
    v.Field("every_iters", every_iters, NonNegative());
    v.Field("routes_during_training", routes_during_training, Positive());
    v.Section("astar", astar);
  }
};

}  // namespace dronerl

// How many drones fly one town at once (env.swarm): 1 is the single-drone world of the paper,
// bit for bit; N > 1 puts N drones in one world (common/sim/swarm_env.h), each an obstacle to
// the others and each a row of the rollout.
#pragma once

#include "common/config/config_fields.h"

namespace dronerl {

struct SwarmOptions {
  int drones = 1;
  // Starts (and the targets of routes flown together) at least this far apart, centre to
  // centre: two drones never start touching.
  double separation_m = 2.0;

  template <class V>
  void Visit(V& v) {
    // The exact ray caster tests moving shapes one by one; 64 bounds that work per ray.
    v.Field("drones", drones, InRange(1, 64));
    v.Field("separation_m", separation_m, Positive());
  }
};

}  // namespace dronerl

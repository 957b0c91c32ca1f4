// Which environment a run uses, and its options: the drone world (world_options.h) or the
// classic CartPole (cartpole_options.h) that proves the learner on a task with a known answer.
#pragma once

#include <string>

#include "common/config/config_fields.h"
#include "common/sim/cartpole_options.h"
#include "common/sim/swarm_options.h"
#include "common/sim/wind_options.h"
#include "common/sim/world_options.h"

namespace dronerl {

struct EnvOptions {
  std::string kind = "drone";  // "drone" or "cartpole"
  TownOptions town;
  RouteOptions routes;
  DroneOptions drone;
  SensorOptions sensors;
  RewardOptions reward;
  EpisodeOptions episode;
  WindOptions wind;
  SwarmOptions swarm;
  CartPoleOptions cartpole;
  // An emulated slow simulator (common/sim/simulator_latency.h): each training decision step
  // of a process's envs first waits this long, sleeping, as one call to an external batched
  // simulator (AirSim, Gazebo) would. 0 = no wait (Bullet's own cost only). For scaling
  // studies; no shipped training config sets it. Evaluation flights never wait.
  double sim_latency_ms = 0;
  // Sigma of the wait's lognormal (its median is sim_latency_ms); 0 = every wait the same.
  double sim_latency_jitter = 0;

  template <class V>
  void Visit(V& v) {
    v.Field("kind", kind, OneOf({"drone", "cartpole"}));
    v.Section("town", town);
    v.Section("routes", routes);
    v.Section("drone", drone);
    v.Section("sensors", sensors);
    v.Section("reward", reward);
    v.Section("episode", episode);
    v.Section("wind", wind);
    v.Section("swarm", swarm);
    v.Section("cartpole", cartpole);
    // Bounds: a wait of a minute, or a sigma whose tail reaches hours, is a typo, not a study.
    v.Field("sim_latency_ms", sim_latency_ms, InRange(0, 60000));
    v.Field("sim_latency_jitter", sim_latency_jitter, InRange(0, 2));
  }
  void Validate() const;  // cross-section checks (zones inside the world, ...): env_options.cc
};

}  // namespace dronerl

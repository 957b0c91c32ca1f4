// Which environment a run uses, and its options: the drone world (world_options.h) or the
// classic CartPole (cartpole_options.h) that proves the learner on a task with a known answer.
#pragma once

#include <string>

#include "common/config/config_fields.h"
#include "common/sim/cartpole_options.h"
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
  CartPoleOptions cartpole;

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
    v.Section("cartpole", cartpole);
  }
  void Validate() const;  // cross-section checks (zones inside the world, ...): env_options.cc
};

}  // namespace dronerl

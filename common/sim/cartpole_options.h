// Options of the classic CartPole-v1 task (Gymnasium's dynamics, reward and step limit).
#pragma once

#include "common/config/config_fields.h"

namespace dronerl {

struct CartPoleOptions {
  int max_episode_steps = 500;  // Gymnasium's CartPole-v1 limit (a truncation)

  template <class V>
  void Visit(V& v) {
    v.Field("max_episode_steps", max_episode_steps, Positive());
  }
};

}  // namespace dronerl

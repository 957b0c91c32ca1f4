// Options of the actor and critic networks (the network section): layer sizes, activation and
// the observation normaliser. rl turns them into a NetworkShape (common/rl/a2c_learner.h).
#pragma once

#include <string>
#include <vector>

#include "common/config/config_fields.h"

namespace dronerl {

struct NetworkOptions {
  std::vector<int> hidden = {64, 64};  // hidden layer sizes, the same for actor and critic
  std::string activation = "tanh";     // "tanh" or "relu"
  bool normalize_observations = true;  // running mean/variance, saved with the weights
  double obs_clip = 10.0;              // normalised observations are clipped to +-obs_clip

  template <class V>
  void Visit(V& v) {
    v.Field("hidden", hidden, PositiveList());
    v.Field("activation", activation, OneOf({"tanh", "relu"}));
    v.Field("normalize_observations", normalize_observations);
    v.Field("obs_clip", obs_clip, Positive());
  }
};

}  // namespace dronerl

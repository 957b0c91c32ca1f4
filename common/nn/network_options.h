// Options of the actor and critic networks (the network section): layer sizes, activation,
// an optional recurrent core and the observation normaliser. rl turns them into a NetworkShape
// (common/rl/a2c_learner.h).
#pragma once

#include <string>
#include <vector>

#include "common/config/config_fields.h"

namespace dronerl {

// A recurrent core after the hidden layers, in the actor and in the critic (each its own).
struct RecurrentOptions {
  std::string kind = "none";  // "none" (feed-forward) or "gru"
  int size = 128;             // the GRU's state size

  template <class V>
  void Visit(V& v) {
    v.Field("kind", kind, OneOf({"none", "gru"}));
    v.Field("size", size, InRange(1, 4096));
  }
};

struct NetworkOptions {
  std::vector<int> hidden = {64, 64};  // hidden layer sizes, the same for actor and critic
  std::string activation = "tanh";     // "tanh" or "relu"
  bool normalize_observations = true;  // running mean/variance, saved with the weights
  double obs_clip = 10.0;              // normalised observations are clipped to +-obs_clip
  RecurrentOptions recurrent;

  template <class V>
  void Visit(V& v) {
    v.Field("hidden", hidden, PositiveList());
    v.Field("activation", activation, OneOf({"tanh", "relu"}));
    v.Field("normalize_observations", normalize_observations);
    v.Field("obs_clip", obs_clip, Positive());
    v.Section("recurrent", recurrent);
  }
};

}  // namespace dronerl

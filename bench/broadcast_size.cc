// WeightsBroadcastBytes: a fresh learner of the config's shape, its weights encoded once.
#include "bench/broadcast_size.h"

#include "common/rl/a2c_learner.h"
#include "common/rl/policy_weights.h"
#include "common/sim/env_factory.h"
#include "common/wire/wire.h"

namespace dronerl {

double WeightsBroadcastBytes(const Config& config) {
  const auto env = MakeEnv(config.env);
  const NetworkShape shape = ShapeFor(config.network, env->observation_size(), env->action_count(),
                                      env->actor_observation_size());
  const A2CLearner learner(config.network, config.a2c, shape, config.train.seed,
                           config.train.total_env_steps, 1);
  wire::Envelope weights;
  weights.mutable_weights()->set_version(1);
  *weights.mutable_weights()->mutable_policy() =
      ToProto(learner.net(), learner.normalizer(), 1, /*actor_only=*/true);
  return static_cast<double>(EncodeEnvelope(weights).size());
}

}  // namespace dronerl

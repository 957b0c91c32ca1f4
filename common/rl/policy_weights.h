// Conversion between the in-memory policy (ActorCritic + RunningNorm + version) and the
// proto::PolicyWeights message that weight broadcasts and checkpoints carry.
#pragma once

#include <cstdint>
#include <string>

#include "common/base/status.h"
#include "common/nn/actor_critic.h"
#include "common/nn/running_norm.h"
#include "policy.pb.h"

namespace dronerl {

// A policy as it runs anywhere: the networks, the normaliser they expect, and the version.
struct PolicySnapshot {
  ActorCritic net;
  RunningNorm norm;
  uint64_t version = 0;
  bool has_critic = true;  // false when it came from actor-only weights (its critic is zero)
};

// `actor_only`: the actor's parameters alone, for broadcasts (see policy.proto).
proto::PolicyWeights ToProto(const ActorCritic& net, const RunningNorm& norm, uint64_t version,
                             bool actor_only = false);
// The same, written into an existing message (reuses its storage: no allocation once warm).
void ToProto(const ActorCritic& net, const RunningNorm& norm, uint64_t version, bool actor_only,
             proto::PolicyWeights* out);
proto::PolicyArchitecture ArchitectureToProto(const NetworkShape& shape);

// The shape a message declares; throws std::invalid_argument when it is not a valid shape.
NetworkShape ShapeFromProto(const proto::PolicyArchitecture& architecture);

// Decodes and checks a message: a valid architecture, exactly as many parameters as it needs
// (both networks, or the actor's with actor_only), all finite, a normaliser of obs_size finite
// entries. Returns Ok and fills `out` (reusing its storage when the shape is the same), or
// InvalidArgument (Mismatch for an architecture other than `expected`, when given) with a
// one-line reason, leaving `out` untouched.
Status FromProto(const proto::PolicyWeights& message, PolicySnapshot* out,
                 const NetworkShape* expected = nullptr);

}  // namespace dronerl

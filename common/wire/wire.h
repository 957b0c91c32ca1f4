// Encoding and checked decoding of the wire protocol (proto/wire.proto): bytes from a socket
// become an Envelope only after every bound is checked, and a wire Rollout becomes a
// common/rl/rollout.h Rollout only when its arrays match its declared shape and hold finite
// numbers. Nothing here throws on bad input: a bad message comes back as an InvalidArgument Status
// that the caller counts, logs once per peer and drops.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>

#include "common/base/status.h"
#include "common/rl/rollout.h"
#include "common/wire/wire_limits.h"
#include "wire.pb.h"

namespace dronerl {

// The shape a receiver expects of a rollout; a field of 0 is not checked.
struct RolloutShape {
  int num_envs = 0;
  int n_steps = 0;
  int obs_size = 0;
  int action_count = 0;  // actions must lie in [0, action_count)
  // With n_steps: a preempted worker's shorter rollout (cluster.sync_fraction < 1) may hold
  // from this many steps up to n_steps; 0 admits n_steps exactly.
  int min_n_steps = 0;
  // A recurrent policy's state floats per env (initial_state holds num_envs of them); -1: not
  // checked beyond fitting num_envs.
  int state_size = -1;
};

// Serialises `envelope` after stamping the current protocol version. Never fails.
std::string EncodeEnvelope(wire::Envelope& envelope);

// Parses `size` bytes into `out`: first the pre-parse bounds (common/wire/wire_bounds.h: sizes
// and counts, before anything is materialised), then protobuf well-formedness, protocol
// version, a body present, and the body's own checks. A rollout body is checked once, here,
// against `limits` and `expected_rollout` (CheckRollout): the learner passes the shape it
// expects of the sender, so a rollout that decodes is one it can merge and train on as it is.
// After an error in a body's own checks `out` holds the parsed envelope (body_case() names the
// body refused); after a protocol mismatch it holds only the peer's protocol_version (see
// ProtocolMismatchReject; the status's code is then kMismatch, and kInvalidArgument for every
// other failure); after any earlier error it is empty.
Status DecodeEnvelope(const void* data, size_t size, const WireLimits& limits,
                      const RolloutShape& expected_rollout, wire::Envelope* out);
inline Status DecodeEnvelope(const void* data, size_t size, const WireLimits& limits,
                             wire::Envelope* out) {
  return DecodeEnvelope(data, size, limits, RolloutShape{}, out);
}

// After DecodeEnvelope refused an envelope for its protocol version (`decoded`, and what it
// left in `refused`): the Reject that answers it, naming both versions; nothing after any other
// failure.
std::optional<wire::Envelope> ProtocolMismatchReject(const Status& decoded,
                                                     const wire::Envelope& refused);

// The structural checks of a wire rollout: dimensions within `limits` and `expected`, every
// array length equal to what the dimensions declare, flags 0/1, truncation indices valid and
// increasing, every float finite, observations within limits.max_abs_observation, episode
// outcomes valid.
Status CheckRollout(const wire::Rollout& rollout, const WireLimits& limits,
                    const RolloutShape& expected = {});

// One episode summary of a checked wire rollout, as common/sim/env.h has it.
EpisodeSummary EpisodeFromWire(const wire::Episode& episode);

// Copies a wire rollout that passed CheckRollout into `out` (whose buffers are reused).
void RolloutFromWire(const wire::Rollout& rollout, Rollout* out);

// Copies `rollout` into the wire form, replacing what `out` held.
void RolloutToWire(const Rollout& rollout, wire::Rollout* out);

}  // namespace dronerl

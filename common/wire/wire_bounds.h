// The pre-parse scan of a wire envelope: walks the protobuf wire format with
// google::protobuf::io::CodedInputStream, counting every repeated field of every message it
// passes through and measuring every body and string, and rejects the envelope BEFORE
// ParseFromArray materialises anything. Without it, a hello with tens of millions of empty
// `capabilities` entries, or a rollout with millions of empty episodes, costs gigabytes and
// seconds to parse before any check could see it (a 2-byte entry becomes a 32-byte string).
//
// What it bounds (WireLimits, common/wire/wire_limits.h):
// - each body's size: small bodies (hello, heartbeat, weights request, reject, preempt) at
//   max_small_body_bytes; bodies only a learner sends, when the limits refuse them;
// - each repeated field's count: rollout arrays from max_envs x max_n_steps x max_obs_size,
//   route ids and results at max_routes, capabilities, hidden layers, policy parameters; any
//   other repeated field whose elements cost more in memory than on the wire at
//   max_repeated_default (fixed-width numbers cost no more than their bytes);
// - each string field's length, unknown fields per message, and malformed wire data.
// Singular message fields that occur more than once are merged by protobuf, so their counts
// add up here too. The scan allocates nothing per element and stops at the first excess.
#pragma once

#include <cstddef>

#include "common/base/status.h"
#include "common/wire/wire_limits.h"

namespace dronerl {

// Ok when the `size` bytes at `data` are well-formed wire data of a dronerl::wire::Envelope
// within `limits`; else InvalidArgument naming the field and the bound. Does not check the
// protocol version or a body's meaning (DecodeEnvelope does, after parsing).
Status CheckEnvelopeBounds(const void* data, size_t size, const WireLimits& limits);

}  // namespace dronerl

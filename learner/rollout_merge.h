// Joins the decoded rollouts of one barrier (wire form, ordered by worker id) into one block of
// all their envs, exactly as one process stepping every env would have produced it: env axis
// concatenated, time-major kept. This is the only copy between a worker's message and the A2C
// update's normalised matrix: the barrier keeps each message as protobuf parsed it, and the
// merge reads it straight into the block. The update then sees the same batch as serial
// mode's, bit for bit.
#pragma once

#include <span>

#include "common/rl/rollout.h"
#include "wire.pb.h"

namespace dronerl {

// `parts` passed DecodeEnvelope's rollout check against the learner's shape and share obs_size
// and policy_version (the barrier guarantees it); std::invalid_argument otherwise. Parts of
// different n_steps (preempted workers' shorter rollouts) give the uneven layout of
// common/rl/rollout.h (steps_per_env); parts of one n_steps the uniform one, as before.
// `out` is overwritten (its buffers reused).
void MergeRollouts(std::span<const wire::Rollout* const> parts, Rollout* out);

}  // namespace dronerl

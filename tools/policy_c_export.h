// A policy as plain C99 for a flight computer (`dronerl export --format c`): policy.h and
// policy.c with the weights and the normaliser as constant arrays, float only, no allocation,
// nothing but <math.h>. The arithmetic is the C++ agents' own, operation for operation: the
// normaliser's (raw - mean) * scale clamped to +-clip, each affine output summed left to right
// from its bias (common/nn/affine_rows.h), Eigen's fast tanh as the same polynomials, the
// first largest logit. Under IEEE single precision without contraction (ISO C's default,
// which -std=c99 keeps) the exported logits equal the C++ ones bit for bit. A recurrent policy
// exports dronerl_policy_step(state, obs) with DRONERL_STATE_SIZE floats of caller-owned
// state, its GRU step computed as Gru::StepRows computes it.
#pragma once

#include <string>

#include "common/rl/policy_weights.h"

namespace dronerl {

struct ExportedC {
  std::string header;         // policy.h
  std::string source;         // policy.c
  long long const_bytes = 0;  // the constant data: weights, biases, normaliser
  long long flops_per_decision = 0;
};

// `origin` names the checkpoint in the files' opening comment. Throws std::invalid_argument
// for a policy whose layers it cannot export (none today: tanh and relu MLPs, with or without
// a GRU core).
ExportedC ExportPolicyC(const PolicySnapshot& policy, const std::string& origin);

}  // namespace dronerl

// CheckFiniteObservations: the check every policy inference entry point makes before it
// normalises an observation (PolicyAgent::Act, the Python Policy; the exported C policy makes
// the same check in C, tools/policy_c_export.cc). A NaN passes the normaliser's clamp as NaN
// and an infinity as +-clip, and either comes out as some action (action 0 for a NaN, with no
// sign of trouble), so a float that is not finite is an error instead.
#pragma once

#include <cstddef>
#include <span>

#include "common/base/status.h"

namespace dronerl {

// Ok when every float of `obs` (rows of `row_width` floats) is finite; else InvalidArgument
// naming the first bad one's row and index ("observation row 2, float 7 is nan").
Status CheckFiniteObservations(std::span<const float> obs, size_t row_width);

}  // namespace dronerl

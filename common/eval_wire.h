// Evaluation results on the wire: common/eval_report.h RouteResult <-> wire.proto RouteResult,
// and the checks a received result must pass before it is counted (learner/eval_scheduler.h).
#pragma once

#include <string>

#include "common/eval_report.h"
#include "wire.pb.h"

namespace dronerl {

void RouteResultToWire(const RouteResult& result, wire::RouteResult* out);

// A result that passed CheckWireRouteResult back in common form. The SPL reference length is
// not on the wire: the reporting side computes it (common/known_town_grid.h).
RouteResult RouteResultFromWire(const wire::RouteResult& result);

// "" when `result` is a finished route's result (outcome 1..5, finite non-negative numbers),
// else one line saying what is wrong.
std::string CheckWireRouteResult(const wire::RouteResult& result);

}  // namespace dronerl

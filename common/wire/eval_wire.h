// Evaluation results on the wire: common/eval_report.h RouteResult <-> wire.proto RouteResult,
// and the checks a received result must pass before it is counted (learner/eval_scheduler.h).
#pragma once

#include <string>

#include "common/agents/eval_report.h"
#include "common/base/status.h"
#include "wire.pb.h"

namespace dronerl {

void RouteResultToWire(const RouteResult& result, wire::RouteResult* out);

// A result that passed CheckWireRouteResult back in common form. The SPL reference length is
// not on the wire: the reporting side computes it (common/known_town_grid.h).
RouteResult RouteResultFromWire(const wire::RouteResult& result);

// Ok when `result` is a finished route's result (a finished outcome, finite non-negative
// numbers), else InvalidArgument saying what is wrong.
Status CheckWireRouteResult(const wire::RouteResult& result);

}  // namespace dronerl

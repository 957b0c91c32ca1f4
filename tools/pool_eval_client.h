// `dronerl eval --learner`: one EvalJob to the learner's control socket (a DEALER, as any
// worker) -> wait, bounded by a time-out -> the EvalJobResult's routes in common form.
// Any thread; no state.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "common/agents/eval_report.h"
#include "wire.pb.h"

namespace dronerl {

struct PoolEvalAnswer {
  std::vector<RouteResult> results;  // in the job's route order
  std::string config_yaml;           // the learner's config: the world the routes were flown in
  double wall_s = 0.0;               // the learner's wall time for the job
  uint32_t workers_used = 0;
  uint32_t tasks_reassigned = 0;
  uint32_t duplicates_ignored = 0;
};

// Sends `job` to `control_endpoint` (tcp://HOST:PORT) and waits up to `timeout_ms` for its
// result. Throws std::runtime_error with one clear line on a time-out, a refusal or a
// malformed answer. `on_progress` (optional) gets the routes done and the total as the
// learner reports them.
PoolEvalAnswer RunPoolEvaluation(
    const std::string& control_endpoint, const wire::EvalJob& job, int timeout_ms,
    const std::function<void(uint32_t done, uint32_t total)>& on_progress = {});

}  // namespace dronerl

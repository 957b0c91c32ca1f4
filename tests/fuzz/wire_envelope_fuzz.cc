// The wire envelope and every body: DecodeEnvelope under a worker's limits and under the
// learner's (tight shape checked in the decode, learner-only bodies refused), then what each
// receiver does with a body that passed: a rollout's copy and round trip, each route result's
// check and copy.
#include <cstddef>
#include <cstdint>

#include "common/wire/eval_wire.h"
#include "common/wire/wire.h"

namespace {

void Use(const dronerl::wire::Envelope& envelope, const dronerl::WireLimits& limits) {
  using dronerl::wire::Envelope;
  switch (envelope.body_case()) {
    case Envelope::kRollout: {
      const dronerl::RolloutShape shape{2, 5, 12, 6};
      if (dronerl::CheckRollout(envelope.rollout(), limits, shape).ok()) {
        dronerl::Rollout copy;
        dronerl::RolloutFromWire(envelope.rollout(), &copy);
        dronerl::wire::Rollout back;
        dronerl::RolloutToWire(copy, &back);
        if (!dronerl::CheckRollout(back, limits, shape).ok()) __builtin_trap();  // round trip
      }
      break;
    }
    case Envelope::kTaskResult:
      for (const auto& r : envelope.task_result().results())
        if (dronerl::CheckWireRouteResult(r).ok()) (void)dronerl::RouteResultFromWire(r);
      break;
    case Envelope::kEvalJobResult:
      for (const auto& r : envelope.eval_job_result().results())
        if (dronerl::CheckWireRouteResult(r).ok()) (void)dronerl::RouteResultFromWire(r);
      break;
    default:
      break;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  dronerl::WireLimits worker;
  worker.max_message_bytes = 1 << 20;
  dronerl::wire::Envelope envelope;
  if (dronerl::DecodeEnvelope(data, size, worker, &envelope).ok()) Use(envelope, worker);

  dronerl::WireLimits learner = worker;
  learner.max_n_steps = 5;
  learner.max_obs_size = 12;
  learner.max_policy_params = 100000;
  learner.max_abs_observation = 1e4;
  learner.allow_learner_bodies = false;
  dronerl::wire::Envelope at_learner;
  // As the learner decodes a member's message: its rollouts checked against the shape it
  // expects, so a rollout that decodes must pass that check again (Use).
  const dronerl::RolloutShape expected{2, 5, 12, 6};
  if (dronerl::DecodeEnvelope(data, size, learner, expected, &at_learner).ok()) {
    if (at_learner.has_rollout() &&
        !dronerl::CheckRollout(at_learner.rollout(), learner, expected).ok())
      __builtin_trap();
    Use(at_learner, learner);
  }
  return 0;
}

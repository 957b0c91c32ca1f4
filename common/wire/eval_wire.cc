// Field-by-field copies; the checks keep a bad worker's numbers out of a report.
#include "common/wire/eval_wire.h"

#include <cmath>

namespace dronerl {

void RouteResultToWire(const RouteResult& r, wire::RouteResult* out) {
  out->set_route_id(r.route);
  out->set_outcome(static_cast<int>(r.outcome));
  out->set_flight_time_s(r.flight_time_s);
  out->set_path_length_m(r.path_length_m);
  out->set_collisions(r.outcome == Outcome::kCollision || r.outcome == Outcome::kGroundContact);
  out->set_steps(r.steps);
  out->set_episode_return(r.episode_return);
  out->set_plans(r.plans);
  out->set_replans(r.replans);
  out->set_plan_ms_total(r.plan_ms_total);
  out->set_plan_ms_max(r.plan_ms_max);
}

RouteResult RouteResultFromWire(const wire::RouteResult& w) {
  RouteResult r;
  r.route = w.route_id();
  r.outcome = static_cast<Outcome>(w.outcome());
  r.flight_time_s = w.flight_time_s();
  r.path_length_m = w.path_length_m();
  r.steps = w.steps();
  r.episode_return = w.episode_return();
  r.plans = w.plans();
  r.replans = w.replans();
  r.plan_ms_total = w.plan_ms_total();
  r.plan_ms_max = w.plan_ms_max();
  return r;
}

Status CheckWireRouteResult(const wire::RouteResult& w) {
  const std::string route = "route " + std::to_string(w.route_id());
  if (w.outcome() < 1 || w.outcome() >= kOutcomeCount)
    return Status::InvalidArgument(route + ": outcome " + std::to_string(w.outcome()) +
                                   " is not a finished episode's");
  for (double v : {w.flight_time_s(), w.path_length_m(), w.plan_ms_total(), w.plan_ms_max()})
    if (!std::isfinite(v) || v < 0)
      return Status::InvalidArgument(route + ": a negative or non-finite number");
  if (!std::isfinite(w.episode_return()))
    return Status::InvalidArgument(route + ": non-finite return");
  if (w.steps() < 0 || w.plans() < 0 || w.replans() < 0)
    return Status::InvalidArgument(route + ": negative counts");
  return Status::Ok();
}

}  // namespace dronerl

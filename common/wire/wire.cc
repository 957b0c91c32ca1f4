// Checked decoding of the wire protocol: every bound before any use.
#include "common/wire/wire.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/wire/wire_bounds.h"

namespace dronerl {
namespace {

template <class Array>
bool AllFinite(const Array& values) {
  for (float v : values)
    if (!std::isfinite(v)) return false;
  return true;
}

// True when every value lies within +-bound (NaN never does).
template <class Array>
bool AllWithin(const Array& values, double bound) {
  for (float v : values)
    if (!(std::fabs(static_cast<double>(v)) <= bound)) return false;
  return true;
}

bool Finite(double v) {
  return std::isfinite(v);
}

std::string Mismatch(const char* name, int64_t got, int64_t want) {
  return std::string("rollout.") + name + " has " + std::to_string(got) +
         " elements, its shape declares " + std::to_string(want);
}

}  // namespace

std::string EncodeEnvelope(wire::Envelope& envelope) {
  envelope.set_protocol_version(wire::PROTOCOL_VERSION_CURRENT);
  return envelope.SerializeAsString();
}

std::optional<wire::Envelope> ProtocolMismatchReject(const Status& decoded,
                                                     const wire::Envelope& refused) {
  if (decoded.code() != Status::Code::kMismatch) return std::nullopt;
  const auto peer = static_cast<uint32_t>(refused.protocol_version());
  wire::Envelope reject;
  auto* body = reject.mutable_reject();
  body->set_learner_protocol_version(wire::PROTOCOL_VERSION_CURRENT);
  body->set_peer_protocol_version(peer);
  body->set_reason("protocol version mismatch: this peer speaks " + std::to_string(peer) +
                   ", this learner speaks " + std::to_string(wire::PROTOCOL_VERSION_CURRENT) +
                   "; run programs of the same build");
  return reject;
}

Status DecodeEnvelope(const void* data, size_t size, const WireLimits& limits,
                      const RolloutShape& expected_rollout, wire::Envelope* out) {
  if (Status bounds = CheckEnvelopeBounds(data, size, limits); !bounds.ok()) {
    out->Clear();
    return bounds;
  }
  if (!out->ParseFromArray(data, static_cast<int>(size))) {
    out->Clear();
    return Status::InvalidArgument("not a dronerl wire envelope (protobuf parse failed)");
  }
  if (out->protocol_version() != wire::PROTOCOL_VERSION_CURRENT) {
    const auto version = out->protocol_version();
    // A Reject's reason reads the same in every version: pass on what the other side says.
    const std::string says =
        out->has_reject() ? "; the other side says: " + out->reject().reason() : "";
    out->Clear();
    out->set_protocol_version(version);  // for the caller's answer (ProtocolMismatchReject)
    return Status::Mismatch("protocol version " + std::to_string(version) + ", this build speaks " +
                            std::to_string(wire::PROTOCOL_VERSION_CURRENT) + says);
  }
  switch (out->body_case()) {
    case wire::Envelope::BODY_NOT_SET:
      return Status::InvalidArgument("envelope without a body");
    case wire::Envelope::kRollout:
      return CheckRollout(out->rollout(), limits, expected_rollout);
    case wire::Envelope::kHello: {
      const auto& h = out->hello();
      if (h.envs() < 0 || h.envs() > limits.max_envs)
        return Status::InvalidArgument("hello.envs " + std::to_string(h.envs()) + " out of range");
      if (h.host().size() > 256) return Status::InvalidArgument("hello.host longer than 256 bytes");
      return Status::Ok();
    }
    case wire::Envelope::kWelcome: {
      const auto& w = out->welcome();
      if (w.envs() <= 0 || w.envs() > limits.max_envs)
        return Status::InvalidArgument("welcome.envs " + std::to_string(w.envs()) +
                                       " out of range");
      if (w.env_offset() < 0) return Status::InvalidArgument("welcome.env_offset is negative");
      if (w.heartbeat_interval_ms() <= 0 || w.heartbeat_liveness() <= 0)
        return Status::InvalidArgument("welcome without heartbeat settings");
      return Status::Ok();
    }
    case wire::Envelope::kTaskResult:
      for (const auto& r : out->task_result().results())
        if (!Finite(r.flight_time_s()) || !Finite(r.path_length_m()))
          return Status::InvalidArgument("task result with a non-finite number");
      return Status::Ok();
    default:
      return Status::Ok();
  }
}

Status CheckRollout(const wire::Rollout& r, const WireLimits& limits,
                    const RolloutShape& expected) {
  if (r.num_envs() <= 0 || r.num_envs() > limits.max_envs)
    return Status::InvalidArgument("rollout.num_envs " + std::to_string(r.num_envs()) +
                                   " out of range");
  if (r.n_steps() <= 0 || r.n_steps() > limits.max_n_steps)
    return Status::InvalidArgument("rollout.n_steps " + std::to_string(r.n_steps()) +
                                   " out of range");
  if (r.obs_size() <= 0 || r.obs_size() > limits.max_obs_size)
    return Status::InvalidArgument("rollout.obs_size " + std::to_string(r.obs_size()) +
                                   " out of range");
  if (expected.num_envs && r.num_envs() != expected.num_envs)
    return Status::InvalidArgument("rollout.num_envs " + std::to_string(r.num_envs()) +
                                   ", expected " + std::to_string(expected.num_envs));
  if (expected.n_steps && expected.min_n_steps &&
      (r.n_steps() < expected.min_n_steps || r.n_steps() > expected.n_steps))
    return Status::InvalidArgument("rollout.n_steps " + std::to_string(r.n_steps()) +
                                   ", expected " + std::to_string(expected.min_n_steps) + " to " +
                                   std::to_string(expected.n_steps));
  if (expected.n_steps && !expected.min_n_steps && r.n_steps() != expected.n_steps)
    return Status::InvalidArgument("rollout.n_steps " + std::to_string(r.n_steps()) +
                                   ", expected " + std::to_string(expected.n_steps));
  if (expected.obs_size && r.obs_size() != expected.obs_size)
    return Status::InvalidArgument("rollout.obs_size " + std::to_string(r.obs_size()) +
                                   ", expected " + std::to_string(expected.obs_size));

  // Each factor is bounded above, so these products fit in 64 bits.
  const int64_t steps = int64_t{r.num_envs()} * r.n_steps();
  const int64_t obs = r.obs_size();
  if (r.observations().size() != steps * obs)
    return Status::InvalidArgument(Mismatch("obs", r.observations().size(), steps * obs));
  if (r.actions().size() != steps)
    return Status::InvalidArgument(Mismatch("actions", r.actions().size(), steps));
  if (r.rewards().size() != steps)
    return Status::InvalidArgument(Mismatch("rewards", r.rewards().size(), steps));
  if (static_cast<int64_t>(r.terminated().size()) != steps)
    return Status::InvalidArgument(Mismatch("terminated", r.terminated().size(), steps));
  if (static_cast<int64_t>(r.truncated().size()) != steps)
    return Status::InvalidArgument(Mismatch("truncated", r.truncated().size(), steps));
  if (r.last_obs().size() != r.num_envs() * obs)
    return Status::InvalidArgument(Mismatch("last_obs", r.last_obs().size(), r.num_envs() * obs));
  const int64_t cut = r.truncated_index().size();
  if (r.truncated_obs().size() != cut * obs)
    return Status::InvalidArgument(Mismatch("truncated_obs", r.truncated_obs().size(), cut * obs));

  for (int64_t i = 0; i < steps; ++i) {
    const auto term = static_cast<uint8_t>(r.terminated()[i]);
    const auto trunc = static_cast<uint8_t>(r.truncated()[i]);
    if (term > 1 || trunc > 1) return Status::InvalidArgument("rollout flags must be 0 or 1");
    if (r.actions(i) < 0 || (expected.action_count && r.actions(i) >= expected.action_count))
      return Status::InvalidArgument("rollout.actions holds " + std::to_string(r.actions(i)) +
                                     ", outside the action space");
  }
  int64_t previous = -1;
  for (int32_t index : r.truncated_index()) {
    if (index <= previous || index >= steps)
      return Status::InvalidArgument("rollout.truncated_index not increasing or out of range");
    if (r.truncated()[index] != 1)
      return Status::InvalidArgument("rollout.truncated_index names a step that was not truncated");
    previous = index;
  }
  if (!AllFinite(r.observations()) || !AllFinite(r.rewards()) || !AllFinite(r.last_obs()) ||
      !AllFinite(r.truncated_obs()))
    return Status::InvalidArgument("rollout holds a non-finite number (NaN or infinity)");
  const double bound = limits.max_abs_observation;
  if (!AllWithin(r.observations(), bound) || !AllWithin(r.last_obs(), bound) ||
      !AllWithin(r.truncated_obs(), bound))
    return Status::InvalidArgument("rollout holds an observation beyond +-" +
                                   std::to_string(bound) + " (a2c.max_abs_observation)");
  const int64_t state = r.initial_state().size();
  if (state % r.num_envs() != 0 ||
      (expected.state_size >= 0 && state != r.num_envs() * int64_t{expected.state_size}))
    return Status::InvalidArgument(
        Mismatch("initial_state", r.initial_state().size(),
                 r.num_envs() * int64_t{std::max(expected.state_size, 0)}) +
        " (a recurrent policy's state per env)");
  if (!AllWithin(r.initial_state(), 1.0))  // a GRU's state is a blend of tanh values
    return Status::InvalidArgument("rollout.initial_state holds a value outside [-1, 1]");
  if (!AllWithin(r.rewards(), limits.max_abs_reward))
    return Status::InvalidArgument("rollout holds a reward beyond +-" +
                                   std::to_string(limits.max_abs_reward) + " (a2c.max_abs_reward)");
  if (!(r.collect_seconds() >= 0 && r.collect_seconds() <= limits.max_collect_seconds))
    return Status::InvalidArgument("rollout.collect_seconds must be within 0 and " +
                                   std::to_string(limits.max_collect_seconds));
  if (r.episodes().size() > steps)
    return Status::InvalidArgument("rollout has more episodes than steps");
  for (const auto& e : r.episodes()) {
    if (e.outcome() < 1 || e.outcome() >= kOutcomeCount)
      return Status::InvalidArgument("rollout episode with an invalid outcome");
    if (e.env_index() < 0 || e.env_index() >= r.num_envs() || e.steps() < 0)
      return Status::InvalidArgument("rollout episode with an invalid env index or step count");
    if (!Finite(e.episode_return()) || !Finite(e.flight_time_s()) || !Finite(e.path_length_m()))
      return Status::InvalidArgument("rollout episode holds a non-finite number");
    const double return_bound = limits.max_abs_reward * std::max<double>(1.0, e.steps());
    if (!(std::fabs(e.episode_return()) <= return_bound))
      return Status::InvalidArgument(
          "rollout episode's return " + std::to_string(e.episode_return()) + " is beyond +-" +
          std::to_string(return_bound) + " (a2c.max_abs_reward x its steps)");
  }
  return Status::Ok();
}

EpisodeSummary EpisodeFromWire(const wire::Episode& e) {
  EpisodeSummary s;
  s.outcome = static_cast<Outcome>(e.outcome());
  s.episode_return = e.episode_return();
  s.steps = e.steps();
  s.sim_time_s = e.flight_time_s();
  s.path_length_m = e.path_length_m();
  return s;
}

void RolloutFromWire(const wire::Rollout& r, Rollout* out) {
  out->num_envs = r.num_envs();
  out->n_steps = r.n_steps();
  out->obs_size = r.obs_size();
  out->policy_version = r.policy_version();
  out->obs.assign(r.observations().begin(), r.observations().end());
  out->actions.assign(r.actions().begin(), r.actions().end());
  out->rewards.assign(r.rewards().begin(), r.rewards().end());
  out->terminated.assign(r.terminated().begin(), r.terminated().end());
  out->truncated.assign(r.truncated().begin(), r.truncated().end());
  out->last_obs.assign(r.last_obs().begin(), r.last_obs().end());
  out->truncated_index.assign(r.truncated_index().begin(), r.truncated_index().end());
  out->truncated_obs.assign(r.truncated_obs().begin(), r.truncated_obs().end());
  out->state_size = r.num_envs() > 0 ? r.initial_state().size() / r.num_envs() : 0;
  out->initial_state.assign(r.initial_state().begin(), r.initial_state().end());
  out->episodes.clear();
  out->episodes.reserve(r.episodes().size());
  for (const auto& e : r.episodes()) out->episodes.push_back(EpisodeFromWire(e));
}

void RolloutToWire(const Rollout& r, wire::Rollout* out) {
  out->Clear();
  out->set_policy_version(r.policy_version);
  out->set_num_envs(r.num_envs);
  out->set_n_steps(r.n_steps);
  out->set_obs_size(r.obs_size);
  out->mutable_observations()->Add(r.obs.begin(), r.obs.end());
  out->mutable_actions()->Add(r.actions.begin(), r.actions.end());
  out->mutable_rewards()->Add(r.rewards.begin(), r.rewards.end());
  out->set_terminated(std::string(r.terminated.begin(), r.terminated.end()));
  out->set_truncated(std::string(r.truncated.begin(), r.truncated.end()));
  out->mutable_last_obs()->Add(r.last_obs.begin(), r.last_obs.end());
  out->mutable_truncated_index()->Add(r.truncated_index.begin(), r.truncated_index.end());
  out->mutable_truncated_obs()->Add(r.truncated_obs.begin(), r.truncated_obs.end());
  out->mutable_initial_state()->Add(r.initial_state.begin(), r.initial_state.end());
  for (const auto& s : r.episodes) {
    auto* e = out->add_episodes();
    e->set_outcome(static_cast<int32_t>(s.outcome));
    e->set_episode_return(s.episode_return);
    e->set_steps(s.steps);
    e->set_flight_time_s(s.sim_time_s);
    e->set_path_length_m(s.path_length_m);
  }
}

}  // namespace dronerl

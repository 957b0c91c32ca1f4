// PolicyWeights <-> ActorCritic/RunningNorm: every field checked before anything is replaced.
#include "common/rl/policy_weights.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dronerl {

proto::PolicyArchitecture ArchitectureToProto(const NetworkShape& shape) {
  proto::PolicyArchitecture a;
  a.set_obs_size(shape.obs_size);
  if (shape.actor_input() != shape.obs_size) a.set_actor_obs_size(shape.actor_input());
  a.set_action_count(shape.action_count);
  for (int h : shape.hidden) a.add_hidden(h);
  a.set_activation(ActivationName(shape.activation));
  if (shape.recurrent()) {
    a.set_recurrent_kind("gru");
    a.set_recurrent_size(shape.recurrent_size);
  }
  return a;
}

void ToProto(const ActorCritic& net, const RunningNorm& norm, uint64_t version, bool actor_only,
             proto::PolicyWeights* m) {
  *m->mutable_architecture() = ArchitectureToProto(net.shape());
  const auto params = net.params().first(actor_only ? net.actor_param_count() : net.param_count());
  auto* out = m->mutable_params();
  out->Resize(static_cast<int>(params.size()), 0.0f);
  std::copy(params.begin(), params.end(), out->mutable_data());
  auto* n = m->mutable_normalizer();
  n->set_enabled(norm.enabled());
  n->mutable_mean()->Assign(norm.mean().begin(), norm.mean().end());
  n->mutable_var()->Assign(norm.var().begin(), norm.var().end());
  n->set_count(norm.count());
  n->set_clip(norm.clip());
  m->set_version(version);
  m->set_actor_only(actor_only);
}

proto::PolicyWeights ToProto(const ActorCritic& net, const RunningNorm& norm, uint64_t version,
                             bool actor_only) {
  proto::PolicyWeights m;
  ToProto(net, norm, version, actor_only, &m);
  return m;
}

NetworkShape ShapeFromProto(const proto::PolicyArchitecture& a) {
  constexpr int kMaxWidth = 1 << 14;  // bounds a hostile message's allocation
  constexpr int kMaxRecurrent = 1 << 12;
  if (a.obs_size() <= 0 || a.obs_size() > kMaxWidth || a.action_count() <= 0 ||
      a.action_count() > kMaxWidth)
    throw std::invalid_argument("architecture: obs_size/action_count out of range");
  if (a.hidden().empty() || a.hidden_size() > 16)
    throw std::invalid_argument("architecture: 1 to 16 hidden layers expected");
  if (a.actor_obs_size() < 0 || a.actor_obs_size() > a.obs_size())
    throw std::invalid_argument("architecture: actor_obs_size outside [0, obs_size]");
  NetworkShape shape;
  shape.obs_size = a.obs_size();
  shape.actor_obs_size = a.actor_obs_size();
  shape.action_count = a.action_count();
  shape.hidden.clear();
  for (int h : a.hidden()) {
    if (h <= 0 || h > kMaxWidth) throw std::invalid_argument("architecture: bad hidden size");
    shape.hidden.push_back(h);
  }
  shape.activation = ParseActivation(a.activation());
  if (a.recurrent_kind().empty()) {
    if (a.recurrent_size() != 0)
      throw std::invalid_argument("architecture: recurrent_size without a recurrent_kind");
  } else if (a.recurrent_kind() == "gru") {
    if (a.recurrent_size() <= 0 || a.recurrent_size() > kMaxRecurrent)
      throw std::invalid_argument("architecture: recurrent_size outside [1, " +
                                  std::to_string(kMaxRecurrent) + "]");
    shape.recurrent_size = a.recurrent_size();
  } else {
    throw std::invalid_argument("architecture: unknown recurrent_kind (gru or none)");
  }
  return shape;
}

Status FromProto(const proto::PolicyWeights& m, PolicySnapshot* out, const NetworkShape* expected) {
  NetworkShape shape;
  try {
    shape = ShapeFromProto(m.architecture());
  } catch (const std::invalid_argument& e) {
    return Status::InvalidArgument(e.what());
  }
  if (expected && !(shape == *expected))
    return Status::Mismatch("architecture " + shape.ToString() + " differs from the configured " +
                            expected->ToString());
  const size_t needed =
      m.actor_only() ? ActorCritic::ActorParamCount(shape) : ActorCritic::ParamCount(shape);
  if (static_cast<size_t>(m.params_size()) != needed)
    return Status::InvalidArgument("weights: " + std::to_string(m.params_size()) +
                                   " parameters, the architecture needs " + std::to_string(needed) +
                                   (m.actor_only() ? " (actor only)" : ""));
  bool finite = true;
  for (float p : m.params()) finite &= std::isfinite(p);
  if (!finite) return Status::InvalidArgument("weights: non-finite parameter");
  const auto& n = m.normalizer();
  if (!std::isfinite(n.clip()) || n.clip() <= 0)
    return Status::InvalidArgument("normaliser: clip must be > 0");
  RunningNorm norm(shape.obs_size, n.enabled(), n.clip());
  try {
    norm.SetState({n.mean().begin(), n.mean().end()}, {n.var().begin(), n.var().end()}, n.count());
  } catch (const std::invalid_argument& e) {
    return Status::InvalidArgument(e.what());
  }
  if (!(out->net.shape() == shape)) out->net = ActorCritic(shape);
  const auto params = out->net.params();
  std::copy(m.params().begin(), m.params().end(), params.begin());
  std::fill(params.begin() + static_cast<long>(needed), params.end(), 0.0f);
  out->norm = std::move(norm);
  out->version = m.version();
  out->has_critic = !m.actor_only();
  return Status::Ok();
}

}  // namespace dronerl

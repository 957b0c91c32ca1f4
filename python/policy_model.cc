// PolicyModel: RunningNorm::Normalize then ActorCritic::ActorStep (row-exact), as PolicyAgent
// does, a batch at a time.
#include "python/policy_model.h"

#include <stdexcept>
#include <vector>

#include "common/nn/finite_observation.h"
#include "common/rl/checkpoint.h"

namespace dronerl {

PolicyModel PolicyModel::Load(const std::string& checkpoint_path) {
  proto::Checkpoint checkpoint;
  if (const Status s = ReadCheckpointFile(checkpoint_path, &checkpoint); !s.ok())
    throw std::invalid_argument("checkpoint " + checkpoint_path + ": " + s.message());
  auto policy = std::make_shared<PolicySnapshot>();
  if (const Status s = FromProto(checkpoint.weights(), policy.get()); !s.ok())
    throw std::invalid_argument("checkpoint " + checkpoint_path + ": " + s.message());
  PolicyModel model;
  model.policy_ = std::move(policy);
  model.config_yaml_ = checkpoint.config_yaml();
  return model;
}

Status PolicyModel::Logits(const float* obs, int rows, float* state, float* logits) const {
  const size_t width = observation_size();
  std::vector<float> normalised(static_cast<size_t>(rows) * width);
  if (Status s = CheckFiniteObservations({obs, normalised.size()}, width); !s.ok()) return s;
  policy_->norm.Normalize({obs, normalised.size()}, normalised);
  policy_->net.ActorStep(normalised.data(), width, rows, state, state_size(), logits);
  return Status::Ok();
}

Status PolicyModel::Act(const float* obs, int rows, float* state, int64_t* actions) const {
  const size_t count = action_count();
  std::vector<float> logits(static_cast<size_t>(rows) * count);
  if (Status s = Logits(obs, rows, state, logits.data()); !s.ok()) return s;
  for (int r = 0; r < rows; ++r) actions[r] = GreedyAction({logits.data() + r * count, count});
  return Status::Ok();
}

}  // namespace dronerl

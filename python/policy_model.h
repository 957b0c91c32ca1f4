// A checkpoint's greedy policy for Python (dronerl.Policy): raw observations -> the
// checkpoint's normaliser -> the actor's row-exact logits -> the most probable action, the
// same arithmetic as the C++ PolicyAgent, so the actions are the ones `dronerl eval` flies.
// A recurrent actor also takes and returns each row's state (zero when an episode starts).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "common/base/status.h"
#include "common/rl/policy_weights.h"

namespace dronerl {

class PolicyModel {
 public:
  // Reads and verifies a checkpoint file; std::invalid_argument with the reason otherwise.
  static PolicyModel Load(const std::string& checkpoint_path);

  int observation_size() const { return policy_->net.shape().obs_size; }
  int action_count() const { return policy_->net.shape().action_count; }
  uint64_t version() const { return policy_->version; }
  const std::string& config_yaml() const { return config_yaml_; }
  const PolicySnapshot& snapshot() const { return *policy_; }

  // Floats of state per row: the recurrent actor's (0: feed-forward).
  int state_size() const { return policy_->net.shape().actor_state_size(); }

  // obs [rows][observation_size()] raw; logits [rows][action_count()], actions [rows];
  // state [rows][state_size()], moved on in place (unused when feed-forward).
  // InvalidArgument, naming the row and the float, when an observation float is NaN or
  // infinite; then nothing is written (the state neither). Thread-safe (no shared scratch).
  Status Logits(const float* obs, int rows, float* state, float* logits) const;
  Status Act(const float* obs, int rows, float* state, int64_t* actions) const;

 private:
  std::shared_ptr<const PolicySnapshot> policy_;
  std::string config_yaml_;  // the run's config, saved in the checkpoint
};

}  // namespace dronerl

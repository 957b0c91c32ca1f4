// The bounds every decode of the wire protocol enforces (common/wire/wire.h), in one struct so
// that the pre-parse scan (common/wire/wire_bounds.h) and the checks after parsing agree. The
// defaults are generous for any real run; the learner tightens them to its own config (its
// n_steps, observation size and network) so that a hostile peer cannot make it allocate more
// than a small multiple of what it sent, nor more than a real rollout needs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>

namespace dronerl {

struct WireLimits {
  size_t max_message_bytes = 64u << 20;     // one envelope, all frames together
  size_t max_small_body_bytes = 64u << 10;  // hello, heartbeat, weights request, reject, preempt
  size_t max_string_bytes = 1u << 20;       // any string field (config_yaml is the longest)
  int max_envs = 4096;                      // per rollout
  int max_n_steps = 65536;
  int max_obs_size = 4096;
  int max_capabilities = 16;             // hello.capabilities entries
  int max_routes = 100000;               // route ids of a task or job, results of one
  int max_hidden_layers = 64;            // policy architecture
  int64_t max_policy_params = 64 << 20;  // floats of one policy's parameters
  int max_unknown_fields = 16;           // per message: fields this build does not know
  int max_repeated_default = 1024;       // any other repeated field that costs more than its bytes
  // Observations (rollout obs, last_obs, truncated_obs) beyond +-this are a bad message: finite
  // but huge values would poison the learner's observation normaliser (a2c.max_abs_observation).
  double max_abs_observation = std::numeric_limits<double>::infinity();
  // Rewards beyond +-this, and episode returns beyond +-this x max(1, the episode's steps),
  // are a bad message (a2c.max_abs_reward).
  double max_abs_reward = std::numeric_limits<double>::infinity();
  // A rollout's collect_seconds (shown in the status, timed into the iteration's spread) is at
  // most this: a real rollout is collected in seconds.
  double max_collect_seconds = 3600.0;
  // Bodies only a learner sends (welcome, weights, task, reject, preempt, eval job result). The
  // learner sets this false, so that one arriving there is refused before it is parsed.
  bool allow_learner_bodies = true;

  // Steps (envs x n_steps) of the largest rollout these limits admit.
  int64_t max_rollout_steps() const { return int64_t{max_envs} * max_n_steps; }
};

}  // namespace dronerl

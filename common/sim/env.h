// The environment interface, in the EnvPool manner: a concrete env writes Reset and Step;
// the caller owns batching, threads and buffers. An env owns no threads and no sockets, and
// one instance is used by one thread at a time.
#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace dronerl {

// How an episode ended; exactly one per finished episode. The codes are shared by every env
// and travel on the wire and in checkpoints; each env uses those that fit it.
enum class Outcome : uint8_t {
  kRunning = 0,
  kSuccess = 1,        // the task's goal (the drone: its target reached)
  kCollision = 2,      // touched an obstacle
  kGroundContact = 3,  // touched the ground
  kTimeout = 4,        // out of time: a truncation
  kOutOfBounds = 5,    // left the allowed space (the drone's world, CartPole's track)
  kFailure = 6,        // failed in the env's own way (CartPole: the pole fell)
  kDroneContact = 7,   // touched another drone of the swarm (both episodes end)
};
inline constexpr int kOutcomeCount = 8;
const char* OutcomeName(Outcome outcome);  // "running", "success", "collision", ...

// What one Step returns. Terminated and truncated follow Gymnasium: a timeout is a truncation
// (the learner bootstraps from the final observation), everything else that ends an episode
// is a termination.
struct StepResult {
  float reward = 0.0f;
  bool terminated = false;
  bool truncated = false;
  Outcome outcome = Outcome::kRunning;  // set when the episode ended at this step
  bool done() const { return terminated || truncated; }
};

// The figures of one finished episode.
struct EpisodeSummary {
  Outcome outcome = Outcome::kRunning;
  double episode_return = 0.0;
  int steps = 0;
  double sim_time_s = 0.0;     // simulated seconds
  double path_length_m = 0.0;  // distance travelled
};

class Env {
 public:
  virtual ~Env() = default;
  virtual int observation_size() const = 0;
  // The floats at the start of each observation that the actor reads (the critic reads all).
  virtual int actor_observation_size() const { return observation_size(); }
  virtual int action_count() const = 0;

  // Starts a training episode chosen by `episode_seed` (the drone picks a training route and
  // seeds its sensor noise from it) and writes the first observation. Same seed, same episode.
  virtual void Reset(uint64_t episode_seed, std::span<float> obs) = 0;

  // Applies `action` (0 <= action < action_count(), else std::invalid_argument) and writes the
  // next observation. After a step that ended the episode, obs holds the final observation and
  // the caller must Reset before stepping again (Step throws std::logic_error otherwise).
  virtual StepResult Step(int action, std::span<float> obs) = 0;

  // The current (or just finished) episode's figures.
  virtual EpisodeSummary summary() const = 0;

  // Several agents in one env (a drone swarm, swarm_env.h): each is a row of the rollout, with
  // its own episodes, and all act at once. A single-agent env (every env but the swarm) is
  // agent 0 of these, through Reset, Step and summary.
  virtual int agent_count() const { return 1; }
  // Starts agent `agent`'s next training episode; obs: its observation.
  virtual void ResetAgent(int agent, uint64_t episode_seed, std::span<float> obs) {
    Reset(episode_seed, obs);
  }
  // One decision of every agent: actions[k] for agent k; obs holds agent_count() observations
  // back to back, results one StepResult each. An agent whose episode ended must be reset
  // before the next StepAgents.
  virtual void StepAgents(std::span<const int> actions, std::span<float> obs,
                          std::span<StepResult> results) {
    results[0] = Step(actions[0], obs);
  }
  virtual EpisodeSummary agent_summary(int agent) const { return summary(); }
};

}  // namespace dronerl

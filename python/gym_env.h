// One env with Gymnasium's conventions, the C++ half of dronerl.make_env: Reset(seed, options)
// re-seeds the episode generator when given a seed and continues it otherwise (seeded from
// entropy if never seeded), so the same seed gives the same episodes; options fly a given
// route of a route set with that route's fixed sensor noise, exactly as `dronerl eval` does.
// No Python here: python/module.cc binds it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "common/app/config.h"
#include "common/base/split_mix64.h"
#include "common/sim/drone_env.h"
#include "common/sim/env.h"

namespace dronerl {

// options={"route": i, "route_set": "eval"}: fly route i of the set.
struct RouteChoice {
  int route = 0;
  std::string route_set = "eval";  // "eval" or "train"
};

// How the observation space is bounded, per element (the drone's sensors are clamped to
// their range; everything else is unbounded).
struct ObservationBounds {
  std::vector<float> low, high;
};

class GymEnv {
 public:
  // Throws ConfigError / std::invalid_argument when the env cannot be built from `config`.
  explicit GymEnv(const Config& config);

  int observation_size() const { return env_->observation_size(); }
  int action_count() const { return env_->action_count(); }
  const Config& config() const { return config_; }
  ObservationBounds bounds() const;

  // Starts an episode and writes its first observation. `seed` re-seeds the episode
  // generator; `route` flies a given route (the drone only). std::invalid_argument, naming
  // the option, for a route outside its set or an unknown set.
  void Reset(std::optional<uint64_t> seed, const RouteChoice* route, std::span<float> obs);

  // One action. std::invalid_argument for an action outside [0, action_count()),
  // std::logic_error before the first Reset or after the episode ended (reset first).
  StepResult Step(int action, std::span<float> obs);

  // The figures of the current (or just finished) episode.
  EpisodeSummary summary() const { return env_->summary(); }
  bool episode_over() const { return !running_; }

 private:
  uint64_t NextEpisodeSeed();

  Config config_;
  std::unique_ptr<Env> env_;
  DroneEnv* drone_ = nullptr;  // env_ when it is the drone, else null
  SplitMix64 episode_seeds_;
  bool seeded_ = false;
  bool running_ = false;
};

}  // namespace dronerl

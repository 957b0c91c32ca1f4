// GymEnv: episode seeds from a splitmix64 stream, routes through the shared World.
#include "python/gym_env.h"

#include <limits>
#include <random>
#include <stdexcept>

#include "common/agents/route_eval.h"
#include "common/sim/env_factory.h"

namespace dronerl {

GymEnv::GymEnv(const Config& config) : config_(config), env_(MakeEnv(config_.env)) {
  if (env_->agent_count() > 1)
    throw std::invalid_argument("env.swarm.drones is " + std::to_string(env_->agent_count()) +
                                ": the Python module steps one drone per env (set it to 1)");
  drone_ = dynamic_cast<DroneEnv*>(env_.get());
}

ObservationBounds GymEnv::bounds() const {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  ObservationBounds b{std::vector<float>(observation_size(), -kInf),
                      std::vector<float>(observation_size(), kInf)};
  if (drone_ != nullptr) {
    const auto& sensors = config_.env.sensors;
    // Every frame's range sensors (observation_layout.h).
    const int frame = DroneFrameSize(config_.env);
    // The neighbours sensor's floats (after the named range sensors) are unbounded.
    const int neighbours_begin = kDroneStateSize + static_cast<int>(sensors.range.size());
    const int neighbours_end = neighbours_begin + kNeighbourFloats * sensors.neighbours;
    for (int start = 0; start < observation_size(); start += frame) {
      for (int i = kDroneStateSize; i < frame; ++i) {
        if (i >= neighbours_begin && i < neighbours_end) continue;
        b.low[start + i] = static_cast<float>(sensors.range_min_m);
        b.high[start + i] = static_cast<float>(sensors.range_max_m);
      }
    }
  }
  return b;
}

// Every episode seed a fresh 64-bit draw of one SplitMix64 stream.
uint64_t GymEnv::NextEpisodeSeed() {
  if (!seeded_) {
    std::random_device entropy;
    episode_seeds_ = SplitMix64((static_cast<uint64_t>(entropy()) << 32) ^ entropy());
    seeded_ = true;
  }
  return episode_seeds_.Next();
}

void GymEnv::Reset(std::optional<uint64_t> seed, const RouteChoice* route, std::span<float> obs) {
  if (seed) {
    episode_seeds_ = SplitMix64(*seed);
    seeded_ = true;
  }
  if (route == nullptr) {
    env_->Reset(NextEpisodeSeed(), obs);
  } else {
    if (drone_ == nullptr)
      throw std::invalid_argument("options['route'] needs the drone env; this env is " +
                                  config_.env.kind);
    if (route->route_set != "eval" && route->route_set != "train")
      throw std::invalid_argument("options['route_set'] must be 'eval' or 'train', not '" +
                                  route->route_set + "'");
    const auto& routes = drone_->world().routes(route->route_set);
    if (route->route < 0 || route->route >= static_cast<int>(routes.size()))
      throw std::invalid_argument("options['route'] = " + std::to_string(route->route) +
                                  " is outside the " + route->route_set + " set's " +
                                  std::to_string(routes.size()) + " routes");
    drone_->Reset(routes[route->route], RouteNoiseSeed(route->route_set, route->route), obs);
  }
  running_ = true;
}

StepResult GymEnv::Step(int action, std::span<float> obs) {
  if (action < 0 || action >= action_count())
    throw std::invalid_argument("action " + std::to_string(action) + " is outside [0, " +
                                std::to_string(action_count()) + ")");
  if (!running_)
    throw std::logic_error("step() needs reset() first: the episode " +
                           std::string(seeded_ ? "has ended" : "was never started"));
  const StepResult r = env_->Step(action, obs);
  if (r.done()) running_ = false;
  return r;
}

}  // namespace dronerl

// RunSwarmBench: a swarm and a single drone, stepped in alternating slices.
#include "bench/swarm_bench.h"

#include <algorithm>
#include <chrono>
#include <random>
#include <vector>

#include "common/base/json.h"
#include "common/sim/drone_dynamics.h"
#include "common/sim/env_factory.h"

namespace dronerl {
namespace {

using Clock = std::chrono::steady_clock;

double Median(std::vector<double> v) {
  std::nth_element(v.begin(), v.begin() + static_cast<long>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// One env (any agent count) with random actions, auto-reset per agent as the collector does.
class RandomFlyer {
 public:
  explicit RandomFlyer(const EnvOptions& options)
      : env_(MakeEnv(options)),
        agents_(env_->agent_count()),
        size_(static_cast<size_t>(env_->observation_size())),
        obs_(size_ * agents_),
        actions_(agents_),
        results_(agents_) {
    for (int k = 0; k < agents_; ++k) env_->ResetAgent(k, rng_(), Obs(k));
  }
  // One decision of every agent.
  void Step() {
    for (int& a : actions_) a = static_cast<int>(rng_() % kDroneActionCount);
    env_->StepAgents(actions_, obs_, results_);
    for (int k = 0; k < agents_; ++k) {
      if (!results_[k].done()) continue;
      ++episodes_;
      outcomes_[static_cast<int>(env_->agent_summary(k).outcome)] += 1;
      env_->ResetAgent(k, rng_(), Obs(k));
    }
  }
  int agents() const { return agents_; }
  long long episodes() const { return episodes_; }
  double OutcomePct(Outcome o) const {
    return episodes_ > 0 ? 100.0 * outcomes_[static_cast<int>(o)] / episodes_ : 0.0;
  }

 private:
  std::span<float> Obs(int k) { return {obs_.data() + k * size_, size_}; }
  std::unique_ptr<Env> env_;
  int agents_;
  size_t size_;
  std::vector<float> obs_;
  std::vector<int> actions_;
  std::vector<StepResult> results_;
  std::mt19937_64 rng_{12345};
  long long episodes_ = 0;
  long long outcomes_[kOutcomeCount] = {};
};

}  // namespace

SwarmBenchResult RunSwarmBench(const EnvOptions& options, double seconds) {
  EnvOptions single = options;
  single.swarm.drones = 1;
  single.sensors.neighbours = options.sensors.neighbours;
  RandomFlyer swarm(options), alone(single);
  SwarmBenchResult result;
  result.drones = swarm.agents();
  // Slices of about the same number of drone-steps for both.
  const int world_slice = std::max(1, 2000 / swarm.agents());
  constexpr int kAloneSlice = 2000;
  std::vector<double> swarm_times, alone_times;
  const auto start = Clock::now();
  auto since = [](Clock::time_point t) {
    return std::chrono::duration<double>(Clock::now() - t).count();
  };
  while (since(start) < seconds) {
    auto t0 = Clock::now();
    for (int i = 0; i < world_slice; ++i) swarm.Step();
    swarm_times.push_back(since(t0));
    t0 = Clock::now();
    for (int i = 0; i < kAloneSlice; ++i) alone.Step();
    alone_times.push_back(since(t0));
    result.drone_steps += static_cast<long long>(world_slice) * swarm.agents();
  }
  result.seconds = since(start);
  result.drone_steps_per_sec = world_slice * swarm.agents() / Median(swarm_times);
  result.world_steps_per_sec = result.drone_steps_per_sec / swarm.agents();
  result.single_drone_steps_per_sec = kAloneSlice / Median(alone_times);
  result.cost_per_drone_ratio = result.single_drone_steps_per_sec / result.drone_steps_per_sec;
  result.episodes = swarm.episodes();
  result.crash_drone_pct = swarm.OutcomePct(Outcome::kDroneContact);
  result.crash_obstacle_pct = swarm.OutcomePct(Outcome::kCollision);
  return result;
}

std::string ToJson(const SwarmBenchResult& r) {
  Json json = Json::object();
  json["bench"] = "swarm_env";
  json["drones"] = r.drones;
  json["drone_steps_per_sec"] = Fixed(r.drone_steps_per_sec, 0);
  json["world_steps_per_sec"] = Fixed(r.world_steps_per_sec, 0);
  json["single_drone_steps_per_sec"] = Fixed(r.single_drone_steps_per_sec, 0);
  json["cost_per_drone_ratio"] = Fixed(r.cost_per_drone_ratio, 3);
  json["drone_steps"] = r.drone_steps;
  json["episodes"] = r.episodes;
  json["crash_drone_pct"] = Fixed(r.crash_drone_pct, 2);
  json["crash_obstacle_pct"] = Fixed(r.crash_obstacle_pct, 2);
  json["seconds"] = Fixed(r.seconds, 2);
  return JsonLine(json);
}

}  // namespace dronerl

// Flies a list of routes of a World with an agent, in threads over the cores (one DroneEnv and
// one agent per thread): route ids -> RouteAgent::Fly -> RouteResult per route, in id order.
// The greedy policy and the A* agent are both RouteAgents: steppers that decide one command at
// a time (Begin/Decide/Stepped/Finish), flown by RouteAgent::Fly's one loop.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "common/agents/eval_report.h"
#include "common/sim/drone_env.h"
#include "common/sim/world.h"

namespace dronerl {

// What an agent sends the drone for one decision: a discrete action (the policy) or a
// continuous velocity set-point (A*).
struct DroneCommand {
  int action = -1;  // >= 0: DroneEnv::Step(action); < 0: DroneEnv::StepVelocity(setpoint)
  Eigen::Vector3d setpoint = Eigen::Vector3d::Zero();  // m/s, when action < 0

  static DroneCommand Action(int a) { return {.action = a}; }
  static DroneCommand Velocity(const Eigen::Vector3d& v) { return {.action = -1, .setpoint = v}; }
};

// Applies one command to `env` (Step or StepVelocity), writing the next observation to `obs`
// (env.observation_size() floats).
StepResult ApplyCommand(DroneEnv& env, const DroneCommand& command, std::span<float> obs);

// An agent decides; the caller flies. One flight of one drone, as Fly runs it:
//   env.Reset(route, noise_seed, obs); Begin(env, obs, noise_seed);
//   do { step = ApplyCommand(env, Decide(env, obs), obs); Stepped(env, obs, step); }
//   while (!step.done());
//   result = Finish(env);
// A caller may run that loop itself, e.g. for several drones in lock-step, each with its own
// env (or drone) and agent. The caller owns the observation buffer. One agent instance flies
// one drone at a time, on one thread at a time.
class RouteAgent {
 public:
  virtual ~RouteAgent() = default;
  // A flight starts: `env` was just Reset onto its route (env.route()) with `noise_seed`;
  // `obs` is its first observation.
  virtual void Begin(DroneEnv& env, std::span<const float> obs, uint64_t noise_seed) = 0;
  // The next decision, from the drone's state (env) and its observation. Called only while the
  // episode runs (after Begin, or after a step that was not done).
  virtual DroneCommand Decide(DroneEnv& env, std::span<const float> obs) = 0;
  // After each step the caller made with Decide's command (recording, counters): `obs` is the
  // observation the step wrote. Default: nothing.
  virtual void Stepped(DroneEnv& env, std::span<const float> obs, const StepResult& step);
  // Once the episode ended: the flight's result. Default: RouteResultFromEpisode(env.summary()).
  virtual RouteResult Finish(DroneEnv& env);

  // Flies `route` alone: Reset(route, noise_seed) of `env`, Begin, then Decide -> ApplyCommand
  // -> Stepped until the step is done, then Finish. The one flight loop (FlyRoutes, traces).
  RouteResult Fly(DroneEnv& env, const Route& route, uint64_t noise_seed);
};

// A finished episode's summary as the route's result: outcome, flight time, path length, steps
// and return (the planner's counts and the SPL reference are the caller's to fill in).
RouteResult RouteResultFromEpisode(const EpisodeSummary& episode);

// The sensor-noise seed of route `index` of `set`: fixed, so every agent and every run meets
// the same noise on the same route.
uint64_t RouteNoiseSeed(const std::string& set, int index);

// The flying threads of FlyRoutes and FlySwarmRoutes: `threads` threads (0 = one per core; the
// caller is one of them), each making its own flying state once with `make_flyer`, then flying
// item after item of [0, count) from a shared cursor. The first exception stops the others
// after their current item and is rethrown here.
void FlyItemsOnThreads(size_t count, int threads,
                       const std::function<std::function<void(size_t)>()>& make_flyer);

// Flies routes[ids[i]] of `set` with agents from `make_agent` on `threads` threads (0 = one
// per core). Results come back in the order of `ids`. Exceptions of an agent propagate.
// `on_progress`, when given, is called with the count of routes flown so far after each route,
// from the flying threads (one call at a time). A swarm world (env.swarm.drones > 1) flies its
// routes N at a time (swarm_flight.h).
std::vector<RouteResult> FlyRoutes(std::shared_ptr<const World> world, const std::string& set,
                                   std::span<const int> ids, int threads,
                                   const std::function<std::unique_ptr<RouteAgent>()>& make_agent,
                                   const std::function<void(size_t done)>& on_progress = {});

}  // namespace dronerl

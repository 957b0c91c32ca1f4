// RouteAgent::Fly, the one flight loop; FlyRoutes: a shared atomic cursor over the route ids,
// one env + agent per thread.
#include "common/agents/route_eval.h"

#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

#include "common/agents/swarm_flight.h"

namespace dronerl {

StepResult ApplyCommand(DroneEnv& env, const DroneCommand& command, std::span<float> obs) {
  return command.action >= 0 ? env.Step(command.action, obs)
                             : env.StepVelocity(command.setpoint, obs);
}

void RouteAgent::Stepped(DroneEnv& /*env*/, std::span<const float> /*obs*/,
                         const StepResult& /*step*/) {}

RouteResult RouteAgent::Finish(DroneEnv& env) {
  return RouteResultFromEpisode(env.summary());
}

RouteResult RouteAgent::Fly(DroneEnv& env, const Route& route, uint64_t noise_seed) {
  std::vector<float> obs(static_cast<size_t>(env.observation_size()));
  env.Reset(route, noise_seed, obs);
  Begin(env, obs, noise_seed);
  StepResult step;
  do {
    step = ApplyCommand(env, Decide(env, obs), obs);
    Stepped(env, obs, step);
  } while (!step.done());
  return Finish(env);
}

RouteResult RouteResultFromEpisode(const EpisodeSummary& episode) {
  return {.outcome = episode.outcome,
          .flight_time_s = episode.sim_time_s,
          .path_length_m = episode.path_length_m,
          .steps = episode.steps,
          .episode_return = episode.episode_return};
}

uint64_t RouteNoiseSeed(const std::string& set, int index) {
  uint64_t h = 1469598103934665603ull;  // FNV-1a over the set name, then the index
  for (unsigned char c : set) h = (h ^ c) * 1099511628211ull;
  h = (h ^ static_cast<uint64_t>(index)) * 1099511628211ull;
  return h;
}

void FlyItemsOnThreads(size_t count, int threads,
                       const std::function<std::function<void(size_t)>()>& make_flyer) {
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::min<int>(threads, static_cast<int>(std::max<size_t>(1, count)));
  std::atomic<size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto run = [&] {
    try {
      const std::function<void(size_t)> fly = make_flyer();
      for (size_t i; (i = next.fetch_add(1)) < count;) fly(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next = count;  // the other threads stop after their current item
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(run);
  run();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

std::vector<RouteResult> FlyRoutes(std::shared_ptr<const World> world, const std::string& set,
                                   std::span<const int> ids, int threads,
                                   const std::function<std::unique_ptr<RouteAgent>()>& make_agent,
                                   const std::function<void(size_t done)>& on_progress) {
  if (world->options().swarm.drones > 1)  // N drones at a time, in lock-step
    return FlySwarmRoutes(std::move(world), set, ids, threads, make_agent, on_progress);
  const auto& routes = world->routes(set);
  for (int id : ids)
    if (id < 0 || static_cast<size_t>(id) >= routes.size())
      throw std::out_of_range("route " + std::to_string(id) + " is not in the " + set + " set (" +
                              std::to_string(routes.size()) + " routes)");
  std::vector<RouteResult> results(ids.size());
  size_t done = 0;
  std::mutex progress_mutex;
  FlyItemsOnThreads(ids.size(), threads, [&]() -> std::function<void(size_t)> {
    auto env = std::make_shared<DroneEnv>(world);
    std::shared_ptr<RouteAgent> agent = make_agent();
    return [&, env, agent](size_t i) {
      results[i] = agent->Fly(*env, routes[ids[i]], RouteNoiseSeed(set, ids[i]));
      results[i].route = ids[i];
      if (on_progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        on_progress(++done);
      }
    };
  });
  return results;
}

}  // namespace dronerl

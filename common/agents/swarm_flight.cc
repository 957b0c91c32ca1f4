// FlySwarm: one lock-step loop over a swarm's agents; FlySwarmRoutes: groups over threads.
#include "common/agents/swarm_flight.h"

#include <algorithm>
#include <mutex>
#include <stdexcept>
#include <unordered_set>

namespace dronerl {

std::vector<RouteResult> FlySwarm(SwarmEnv& swarm, std::span<const Route> routes,
                                  std::span<const uint64_t> noise_seeds,
                                  std::span<RouteAgent* const> agents) {
  const int n = static_cast<int>(routes.size());
  if (n > swarm.agent_count() || noise_seeds.size() != routes.size() ||
      agents.size() != routes.size())
    throw std::invalid_argument("FlySwarm: " + std::to_string(n) + " routes for a swarm of " +
                                std::to_string(swarm.agent_count()) +
                                " drones, with one noise seed and one agent each");
  const size_t obs_size = static_cast<size_t>(swarm.observation_size());
  std::vector<float> obs(obs_size * swarm.agent_count());
  auto obs_of = [&](int k) { return std::span<float>(obs.data() + k * obs_size, obs_size); };
  std::vector<StepResult> steps(static_cast<size_t>(swarm.agent_count()));
  std::vector<RouteResult> results(routes.size());
  std::vector<uint8_t> flying(routes.size(), 1);
  for (int k = 0; k < n; ++k) {
    swarm.StartFlight(k, routes[k], noise_seeds[k], obs_of(k));
    agents[k]->Begin(swarm.drone(k), obs_of(k), noise_seeds[k]);
  }
  for (int left = n; left > 0;) {
    for (int k = 0; k < n; ++k) {
      if (!flying[k]) continue;
      const DroneCommand command = agents[k]->Decide(swarm.drone(k), obs_of(k));
      if (command.action >= 0) {
        swarm.Command(k, command.action);
      } else {
        swarm.CommandVelocity(k, command.setpoint);
      }
    }
    swarm.Advance(obs, steps);
    for (int k = 0; k < n; ++k) {
      if (!flying[k]) continue;
      agents[k]->Stepped(swarm.drone(k), obs_of(k), steps[k]);
      if (!steps[k].done()) continue;
      results[k] = agents[k]->Finish(swarm.drone(k));
      flying[k] = 0;
      --left;
    }
  }
  return results;
}

std::vector<RouteResult> FlySwarmRoutes(
    std::shared_ptr<const World> world, const std::string& set, std::span<const int> ids,
    int threads, const std::function<std::unique_ptr<RouteAgent>()>& make_agent,
    const std::function<void(size_t done)>& on_progress) {
  const auto& routes = world->routes(set);
  const int drones = world->options().swarm.drones;
  // Groups: [group_start[g], group_start[g + 1]) of ids.
  std::vector<size_t> group_start;
  for (size_t i = 0; i < ids.size(); ++i) {
    if (ids[i] < 0 || static_cast<size_t>(ids[i]) >= routes.size())
      throw std::out_of_range("route " + std::to_string(ids[i]) + " is not in the " + set +
                              " set (" + std::to_string(routes.size()) + " routes)");
    if (i == 0 || SwarmGroupOf(ids[i], drones) != SwarmGroupOf(ids[i - 1], drones))
      group_start.push_back(i);
  }
  const size_t groups = group_start.size();
  group_start.push_back(ids.size());
  std::unordered_set<int> seen;
  for (size_t g = 0; g < groups; ++g)
    if (!seen.insert(SwarmGroupOf(ids[group_start[g]], drones)).second)
      throw std::invalid_argument("the ids of swarm group " +
                                  std::to_string(SwarmGroupOf(ids[group_start[g]], drones)) +
                                  " are not consecutive");
  const SwarmRouteSeparator separator(*world);
  std::vector<RouteResult> results(ids.size());
  std::mutex progress_mutex;
  size_t done = 0;
  FlyItemsOnThreads(groups, threads, [&]() -> std::function<void(size_t)> {
    auto swarm = std::make_shared<SwarmEnv>(world);
    auto owned = std::make_shared<std::vector<std::unique_ptr<RouteAgent>>>();
    std::vector<RouteAgent*> agents;
    for (int k = 0; k < drones; ++k) {
      owned->push_back(make_agent());
      agents.push_back(owned->back().get());
    }
    return [&, swarm, owned, agents](size_t g) {
      const size_t begin = group_start[g], end = group_start[g + 1];
      std::vector<Route> group;
      std::vector<uint64_t> seeds;
      for (size_t i = begin; i < end; ++i) {
        group.push_back(routes[ids[i]]);
        seeds.push_back(RouteNoiseSeed(set, ids[i]));
      }
      const std::vector<Route> flown =
          separator.Separate(group, static_cast<uint64_t>(SwarmGroupOf(ids[begin], drones)));
      const std::vector<RouteResult> r =
          FlySwarm(*swarm, flown, seeds, std::span<RouteAgent* const>(agents.data(), end - begin));
      for (size_t i = begin; i < end; ++i) {
        results[i] = r[i - begin];
        results[i].route = ids[i];
      }
      if (on_progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        done += end - begin;
        on_progress(done);
      }
    };
  });
  return results;
}

}  // namespace dronerl

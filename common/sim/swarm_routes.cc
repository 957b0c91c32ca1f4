// SwarmRouteSeparator: moves clashing starts and targets of a swarm's routes apart.
#include "common/sim/swarm_routes.h"

#include "common/base/split_mix64.h"

namespace dronerl {
namespace {

bool ClearOf(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& taken,
             double separation_m) {
  for (const Eigen::Vector3d& q : taken)
    if ((p - q).norm() < separation_m) return false;
  return true;
}

// `own` if clear of `taken`, else the first clear candidate from a seeded offset.
Eigen::Vector3d Place(const Eigen::Vector3d& own, const std::vector<Eigen::Vector3d>& candidates,
                      const std::vector<Eigen::Vector3d>& taken, double separation_m,
                      uint64_t seed) {
  if (ClearOf(own, taken, separation_m) || candidates.empty()) return own;
  const size_t first = SplitMix64::Hash(seed) % candidates.size();
  for (size_t i = 0; i < candidates.size(); ++i) {
    const Eigen::Vector3d& c = candidates[(first + i) % candidates.size()];
    if (ClearOf(c, taken, separation_m)) return c;
  }
  return own;
}

}  // namespace

SwarmRouteSeparator::SwarmRouteSeparator(const World& world)
    : separation_m_(world.options().swarm.separation_m),
      starts_(RoutePoints(world.town(), world.town().start_zone, world.options().routes)),
      targets_(RoutePoints(world.town(), world.town().finish_zone, world.options().routes)) {}

std::vector<Route> SwarmRouteSeparator::Separate(std::span<const Route> group,
                                                 uint64_t group_index) const {
  std::vector<Route> routes(group.begin(), group.end());
  std::vector<Eigen::Vector3d> starts, targets;
  for (size_t m = 0; m < routes.size(); ++m) {
    const uint64_t seed = group_index * 128 + m;
    routes[m].start = Place(routes[m].start, starts_, starts, separation_m_, 2 * seed);
    routes[m].target = Place(routes[m].target, targets_, targets, separation_m_, 2 * seed + 1);
    starts.push_back(routes[m].start);
    targets.push_back(routes[m].target);
  }
  return routes;
}

}  // namespace dronerl

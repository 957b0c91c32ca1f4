// Building the World: the town from its seed, then eval and train routes drawn as distinct
// (start, target) lattice pairs from two streams of the route seed.
#include "common/sim/world.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <unordered_set>

#include "common/config/config_fields.h"

namespace dronerl {
namespace {

// Draws `count` distinct pairs (start index, target index) not in `taken`, adding them to it.
std::vector<Route> DrawRoutes(int count, uint64_t seed, const std::vector<Eigen::Vector3d>& starts,
                              const std::vector<Eigen::Vector3d>& targets,
                              std::unordered_set<uint64_t>* taken) {
  std::vector<Route> routes;
  routes.reserve(count);
  std::mt19937_64 rng(seed);
  const uint64_t n_targets = targets.size();
  const uint64_t capacity = starts.size() * n_targets;
  if (static_cast<uint64_t>(count) + taken->size() > capacity / 2) {
    // Crowded: enumerate the free pairs and shuffle them (Fisher-Yates with our own draws).
    std::vector<uint64_t> free_pairs;
    for (uint64_t k = 0; k < capacity; ++k)
      if (!taken->count(k)) free_pairs.push_back(k);
    for (int i = 0; i < count; ++i) {
      const uint64_t j = i + rng() % (free_pairs.size() - i);
      std::swap(free_pairs[i], free_pairs[j]);
      taken->insert(free_pairs[i]);
      routes.push_back({starts[free_pairs[i] / n_targets], targets[free_pairs[i] % n_targets]});
    }
    return routes;
  }
  while (static_cast<int>(routes.size()) < count) {
    const uint64_t s = rng() % starts.size();
    const uint64_t t = rng() % n_targets;
    if (!taken->insert(s * n_targets + t).second) continue;
    routes.push_back({starts[s], targets[t]});
  }
  return routes;
}

}  // namespace

std::vector<Eigen::Vector3d> RoutePoints(const Town& town, const AxisBox& zone,
                                         const RouteOptions& options) {
  std::vector<Eigen::Vector3d> points;
  const double s = options.point_spacing_m;
  const Eigen::Vector3d extent = zone.max - zone.min;
  // A small tolerance so a zone edge that is a multiple of the spacing is on the lattice.
  const int nx = static_cast<int>(std::floor(extent.x() / s + 1e-9)) + 1;
  const int ny = static_cast<int>(std::floor(extent.y() / s + 1e-9)) + 1;
  const int nz = static_cast<int>(std::floor(extent.z() / s + 1e-9)) + 1;
  if (extent.minCoeff() < 0) return points;
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (int k = 0; k < nz; ++k) {
        const Eigen::Vector3d p = zone.min + s * Eigen::Vector3d(i, j, k);
        if (town.DistanceToNearest(p) >= options.clearance_m) points.push_back(p);
      }
  return points;
}

World::World(const EnvOptions& options, Town town, std::vector<Route> train,
             std::vector<Route> eval)
    : options_(options), town_(std::move(town)), train_(std::move(train)), eval_(std::move(eval)) {}

std::shared_ptr<const World> World::Build(const EnvOptions& options) {
  Town town = GenerateTown(options.town, options.routes);
  const RouteOptions& r = options.routes;
  const auto starts = RoutePoints(town, town.start_zone, r);
  const auto targets = RoutePoints(town, town.finish_zone, r);
  const uint64_t capacity = starts.size() * targets.size();
  const uint64_t wanted = static_cast<uint64_t>(r.train_routes) + r.eval_routes;
  if (wanted > capacity)
    throw ConfigError("env.routes.train_routes", std::to_string(r.train_routes),
                      "train_routes + eval_routes = " + std::to_string(wanted) +
                          " but the zones hold only " + std::to_string(capacity) +
                          " distinct routes with clearance_m = " + ToConfigString(r.clearance_m) +
                          " and point_spacing_m = " + ToConfigString(r.point_spacing_m));
  std::unordered_set<uint64_t> taken;
  // Eval first, from its own stream: the eval set does not change with train_routes, and a
  // smaller eval set is a prefix of a larger one.
  std::vector<Route> eval = DrawRoutes(r.eval_routes, r.seed * 2 + 1, starts, targets, &taken);
  std::vector<Route> train = DrawRoutes(r.train_routes, r.seed * 2, starts, targets, &taken);
  return std::shared_ptr<const World>(
      new World(options, std::move(town), std::move(train), std::move(eval)));
}

std::shared_ptr<const World> World::FromTown(const EnvOptions& options, Town town,
                                             std::vector<Route> train, std::vector<Route> eval) {
  return std::shared_ptr<const World>(
      new World(options, std::move(town), std::move(train), std::move(eval)));
}

const std::vector<Route>& World::routes(std::string_view set) const {
  if (set == "train") return train_;
  if (set == "eval") return eval_;
  throw std::invalid_argument("unknown route set '" + std::string(set) +
                              "': expected train or eval");
}

const Route& World::route(std::string_view set, int index) const {
  const auto& all = routes(set);
  if (index < 0 || index >= static_cast<int>(all.size()))
    throw std::out_of_range("route " + std::to_string(index) + " outside the " + std::string(set) +
                            " set of " + std::to_string(all.size()));
  return all[index];
}

bool World::SegmentBlocked(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                           double radius_m) const {
  const double length = (b - a).norm();
  const double step = std::max(0.05, radius_m / 4);
  const int samples = static_cast<int>(std::ceil(length / step)) + 1;
  const Eigen::Vector3d lo = a.cwiseMin(b).array() - radius_m;
  const Eigen::Vector3d hi = a.cwiseMax(b).array() + radius_m;
  for (const Obstacle& o : town_.obstacles) {
    // Skip obstacles whose bounding box misses the segment's.
    if (((o.centre - o.half_extents).array() > hi.array()).any() ||
        ((o.centre + o.half_extents).array() < lo.array()).any())
      continue;
    for (int i = 0; i < samples; ++i) {
      const double t = samples == 1 ? 0.0 : static_cast<double>(i) / (samples - 1);
      if (o.DistanceTo(a + t * (b - a)) <= radius_m) return true;
    }
  }
  return false;
}

}  // namespace dronerl

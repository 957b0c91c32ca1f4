// The drone world of one process: an immutable town and its route sets, built once from
// EnvOptions and shared (read-only, any thread) by every DroneEnv of the process.
//   EnvOptions -> World::Build -> shared_ptr<const World> -> DroneEnv (one CollisionWorld each)
#pragma once

#include <Eigen/Core>
#include <memory>
#include <string_view>
#include <vector>

#include "common/sim/env_options.h"
#include "common/sim/town.h"

namespace dronerl {

// A route: fly from start to target.
struct Route {
  Eigen::Vector3d start = Eigen::Vector3d::Zero();
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  double length_m() const { return (target - start).norm(); }
};

// The candidate route points of one zone: the lattice of options.point_spacing_m inside
// `zone`, keeping those at least options.clearance_m from every obstacle of `town`.
// Ordered by x, then y, then z (deterministic).
std::vector<Eigen::Vector3d> RoutePoints(const Town& town, const AxisBox& zone,
                                         const RouteOptions& options);

class World {
 public:
  // Generates the town and draws the route sets. Throws ConfigError naming
  // env.routes.train_routes when the zones cannot hold that many distinct routes.
  static std::shared_ptr<const World> Build(const EnvOptions& options);

  // A hand-made world (tests, tools): the given town and routes, nothing generated. Routes are
  // taken as they are (no clearance check), so tests can place the drone where they need it.
  static std::shared_ptr<const World> FromTown(const EnvOptions& options, Town town,
                                               std::vector<Route> train, std::vector<Route> eval);

  const EnvOptions& options() const { return options_; }
  const Town& town() const { return town_; }

  // Route sets by name: "train" or "eval" (std::invalid_argument otherwise).
  const std::vector<Route>& routes(std::string_view set) const;
  // One route; std::out_of_range when index is outside the set.
  const Route& route(std::string_view set, int index) const;
  const std::vector<Route>& train_routes() const { return train_; }
  const std::vector<Route>& eval_routes() const { return eval_; }

  // True when a sphere of `radius_m` moving straight from a to b touches an obstacle (the
  // segment is sampled every max(radius_m / 4, 5 cm); the ground is not an obstacle here).
  // Pure and thread-safe: the town figures and tests use it, no Bullet involved.
  bool SegmentBlocked(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius_m) const;

 private:
  World(const EnvOptions& options, Town town, std::vector<Route> train, std::vector<Route> eval);

  EnvOptions options_;
  Town town_;
  std::vector<Route> train_;
  std::vector<Route> eval_;
};

}  // namespace dronerl

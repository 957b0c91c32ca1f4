// `dronerl town [--config F] [--set k=v]... --json`: the town's figures (obstacles by kind,
// straight-line blocking, tall buildings, route lengths), its obstacles, zones and limits.
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "common/app/config.h"
#include "common/sim/world.h"
#include "tools/commands.h"

namespace dronerl {
namespace {

std::string Vec(const Eigen::Vector3d& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%.3f, %.3f, %.3f]", v.x(), v.y(), v.z());
  return buf;
}

std::string Box(const AxisBox& b) {
  return "{\"min\": " + Vec(b.min) + ", \"max\": " + Vec(b.max) + "}";
}

void PrintTownJson(const World& world) {
  const Town& town = world.town();
  const double radius = world.options().drone.radius_m;
  const double ceiling = town.limits.max.z();
  int counts[3] = {0, 0, 0};
  int above_ceiling = 0;
  for (const Obstacle& o : town.obstacles) {
    ++counts[static_cast<int>(o.kind)];
    if (o.top_z() >= ceiling) ++above_ceiling;
  }
  // Blocked: the straight segment start -> target touches an obstacle. Over-blocked: even the
  // same plan-view segment flown just under the ceiling does (going over is impossible).
  int blocked = 0, blocked_at_ceiling = 0;
  double length_sum = 0.0;
  const auto& eval = world.eval_routes();
  for (const Route& r : eval) {
    length_sum += r.length_m();
    if (world.SegmentBlocked(r.start, r.target, radius)) ++blocked;
    Eigen::Vector3d a = r.start, b = r.target;
    a.z() = b.z() = ceiling - 2 * radius;
    if (world.SegmentBlocked(a, b, radius)) ++blocked_at_ceiling;
  }
  const double n = eval.empty() ? 1.0 : static_cast<double>(eval.size());
  const double n_obstacles = town.obstacles.empty() ? 1.0 : town.obstacles.size();
  std::printf("{\"obstacles\": %zu, \"boxes\": %d, \"spheres\": %d, \"cylinders\": %d,\n",
              town.obstacles.size(), counts[0], counts[1], counts[2]);
  std::printf(" \"eval_routes\": %zu, \"train_routes\": %zu,\n", eval.size(),
              world.train_routes().size());
  std::printf(" \"straight_line_blocked_fraction\": %.4f,\n", blocked / n);
  std::printf(" \"blocked_under_ceiling_fraction\": %.4f,\n", blocked_at_ceiling / n);
  std::printf(" \"taller_than_ceiling_fraction\": %.4f,\n", above_ceiling / n_obstacles);
  std::printf(" \"mean_route_length_m\": %.3f,\n", length_sum / n);
  std::printf(" \"limits\": %s,\n \"start_zone\": %s,\n \"finish_zone\": %s,\n",
              Box(town.limits).c_str(), Box(town.start_zone).c_str(),
              Box(town.finish_zone).c_str());
  std::printf(" \"obstacle_list\": [\n");
  for (size_t i = 0; i < town.obstacles.size(); ++i) {
    const Obstacle& o = town.obstacles[i];
    std::printf("  {\"kind\": \"%s\", \"centre\": %s, \"half_extents\": %s}%s\n",
                ObstacleKindName(o.kind), Vec(o.centre).c_str(), Vec(o.half_extents).c_str(),
                i + 1 < town.obstacles.size() ? "," : "");
  }
  // env.town.moving: where each stands at t = 0 and its path (common/sim/moving_obstacle.h).
  std::printf(" ],\n \"moving_list\": [\n");
  for (size_t j = 0; j < town.moving.size(); ++j) {
    const MovingObstacle& m = town.moving[j];
    const bool circle = m.path == MovingPathKind::kCircle;
    std::printf(
        "  {\"kind\": \"%s\", \"centre\": %s, \"half_extents\": %s, \"path\": \"%s\", "
        "\"speed_mps\": %.6g, ",
        ObstacleKindName(m.shape.kind), Vec(m.shape.centre).c_str(),
        Vec(m.shape.half_extents).c_str(), circle ? "circle" : "segment", m.speed_mps);
    if (circle) {
      std::printf("\"circle_centre\": [%.6g, %.6g], \"radius_m\": %.6g}", m.centre.x(),
                  m.centre.y(), m.radius_m);
    } else {
      std::printf("\"from\": [%.6g, %.6g], \"to\": [%.6g, %.6g]}", m.from.x(), m.from.y(), m.to.x(),
                  m.to.y());
    }
    std::printf("%s\n", j + 1 < town.moving.size() ? "," : "");
  }
  std::printf(" ]}\n");
}

}  // namespace

void AddTownCommand(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("town", "print the town's figures, obstacles, zones and limits");
  auto path = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  cmd->add_option("--config", *path, "YAML config file (default: built-in defaults)");
  cmd->add_option("--set", *sets, "override a field: section.key=value (repeatable)");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "print JSON (the only format)");
  cmd->callback([=] {
    const Config config =
        path->empty() ? ParseConfig("", "defaults", *sets) : LoadConfig(*path, *sets);
    PrintTownJson(*World::Build(config.env));
    *exit_code = 0;
  });
}

}  // namespace dronerl

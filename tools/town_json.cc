// TownJson: the town's figures, obstacles, zones and limits.
#include "tools/town_json.h"

#include <utility>

namespace dronerl {
namespace {

Json Box(const AxisBox& b) {
  return Json{{"min", Vec3Json(b.min)}, {"max", Vec3Json(b.max)}};
}

}  // namespace

Json Vec3Json(const Eigen::Vector3d& v) {
  return Json::array({Fixed(v.x(), 3), Fixed(v.y(), 3), Fixed(v.z(), 3)});
}

Json TownJson(const World& world) {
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
  Json json;
  json["obstacles"] = town.obstacles.size();
  json["boxes"] = counts[0];
  json["spheres"] = counts[1];
  json["cylinders"] = counts[2];
  json["eval_routes"] = eval.size();
  json["train_routes"] = world.train_routes().size();
  json["straight_line_blocked_fraction"] = Fixed(blocked / n, 4);
  json["blocked_under_ceiling_fraction"] = Fixed(blocked_at_ceiling / n, 4);
  json["taller_than_ceiling_fraction"] = Fixed(above_ceiling / n_obstacles, 4);
  json["mean_route_length_m"] = Fixed(length_sum / n, 3);
  json["limits"] = Box(town.limits);
  json["start_zone"] = Box(town.start_zone);
  json["finish_zone"] = Box(town.finish_zone);
  Json& obstacles = json["obstacle_list"] = Json::array();
  for (const Obstacle& o : town.obstacles)
    obstacles.push_back(Json{{"kind", ObstacleKindName(o.kind)},
                             {"centre", Vec3Json(o.centre)},
                             {"half_extents", Vec3Json(o.half_extents)}});
  // env.town.moving: where each stands at t = 0 and its path (common/sim/moving_obstacle.h).
  Json& moving = json["moving_list"] = Json::array();
  for (const MovingObstacle& m : town.moving) {
    const bool circle = m.path == MovingPathKind::kCircle;
    Json one{{"kind", ObstacleKindName(m.shape.kind)},
             {"centre", Vec3Json(m.shape.centre)},
             {"half_extents", Vec3Json(m.shape.half_extents)},
             {"path", circle ? "circle" : "segment"},
             {"speed_mps", m.speed_mps}};
    if (circle) {
      one["circle_centre"] = Json::array({m.centre.x(), m.centre.y()});
      one["radius_m"] = m.radius_m;
    } else {
      one["from"] = Json::array({m.from.x(), m.from.y()});
      one["to"] = Json::array({m.to.x(), m.to.y()});
    }
    moving.push_back(std::move(one));
  }
  return json;
}

}  // namespace dronerl

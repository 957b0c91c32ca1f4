// Moving obstacles: closed-form positions, and their placement by rejection on sampled paths.
#include "common/sim/moving_obstacle.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "common/base/uniform_unit.h"

namespace dronerl {
namespace {

constexpr double kSampleStepM = 0.25;  // path sampling for the clearance checks

double Radius(const MovingObstacle& m) {
  return m.shape.half_extents.x();
}

// Plan-view bounds of the swept footprint.
void FootprintBounds(const MovingObstacle& m, Eigen::Vector2d* lo, Eigen::Vector2d* hi) {
  const AxisBox box = m.SweptBox();
  *lo = box.min.head<2>();
  *hi = box.max.head<2>();
}

// Whether the swept footprints of a and b keep `gap` apart (conservative: sampled paths, with
// the sampling step added to the gap).
bool SweptApart(const MovingObstacle& a, const MovingObstacle& b, double gap,
                const std::vector<Eigen::Vector2d>& a_samples) {
  Eigen::Vector2d alo, ahi, blo, bhi;
  FootprintBounds(a, &alo, &ahi);
  FootprintBounds(b, &blo, &bhi);
  const Eigen::Vector2d box_gap = (blo - ahi).cwiseMax(alo - bhi).cwiseMax(0.0);
  if (box_gap.norm() >= gap) return true;
  const double need = Radius(a) + Radius(b) + gap + kSampleStepM;
  for (const Eigen::Vector2d& q : b.PathSamples(kSampleStepM))
    for (const Eigen::Vector2d& p : a_samples)
      if ((p - q).squaredNorm() < need * need) return false;
  return true;
}

}  // namespace

MovingObstacle MovingObstacle::Segment(const Obstacle& shape, const Eigen::Vector2d& from,
                                       const Eigen::Vector2d& to, double speed_mps,
                                       double phase_m) {
  MovingObstacle m;
  m.shape = shape;
  m.path = MovingPathKind::kSegment;
  m.from = from;
  m.to = to;
  m.speed_mps = speed_mps;
  m.phase_m = phase_m;
  m.shape.centre.head<2>() = m.PositionAt(0.0).head<2>();
  return m;
}

MovingObstacle MovingObstacle::Circle(const Obstacle& shape, const Eigen::Vector2d& centre,
                                      double radius_m, double angle0_rad,
                                      double angular_rate_rad_s) {
  MovingObstacle m;
  m.shape = shape;
  m.path = MovingPathKind::kCircle;
  m.centre = centre;
  m.radius_m = radius_m;
  m.angle0_rad = angle0_rad;
  m.angular_rate_rad_s = angular_rate_rad_s;
  m.speed_mps = std::abs(angular_rate_rad_s) * radius_m;
  m.shape.centre.head<2>() = m.PositionAt(0.0).head<2>();
  return m;
}

Eigen::Vector3d MovingObstacle::PositionAt(double t_s) const {
  Eigen::Vector2d xy;
  if (path == MovingPathKind::kCircle) {
    const double angle = angle0_rad + angular_rate_rad_s * t_s;
    xy = centre + radius_m * Eigen::Vector2d(std::cos(angle), std::sin(angle));
  } else {
    const double length = (to - from).norm();
    if (length <= 0.0) {
      xy = from;
    } else {
      // A triangle wave over the round trip: out along the segment, then back.
      const double s = std::fmod(phase_m + speed_mps * t_s, 2.0 * length);
      const double u = (s <= length ? s : 2.0 * length - s) / length;
      xy = from + u * (to - from);
    }
  }
  return Eigen::Vector3d(xy.x(), xy.y(), shape.centre.z());
}

Obstacle MovingObstacle::At(double t_s) const {
  Obstacle o = shape;
  o.centre = PositionAt(t_s);
  return o;
}

AxisBox MovingObstacle::SweptBox() const {
  Eigen::Vector2d lo, hi;
  if (path == MovingPathKind::kCircle) {
    lo = centre.array() - radius_m;
    hi = centre.array() + radius_m;
  } else {
    lo = from.cwiseMin(to);
    hi = from.cwiseMax(to);
  }
  const Eigen::Vector3d& h = shape.half_extents;
  AxisBox box;
  box.min = Eigen::Vector3d(lo.x() - h.x(), lo.y() - h.y(), shape.centre.z() - h.z());
  box.max = Eigen::Vector3d(hi.x() + h.x(), hi.y() + h.y(), shape.centre.z() + h.z());
  return box;
}

std::vector<Eigen::Vector2d> MovingObstacle::PathSamples(double step_m) const {
  std::vector<Eigen::Vector2d> samples;
  if (path == MovingPathKind::kCircle) {
    const int n =
        std::max(8, static_cast<int>(std::ceil(2 * std::numbers::pi * radius_m / step_m)));
    for (int i = 0; i < n; ++i) {
      const double angle = 2 * std::numbers::pi * i / n;
      samples.push_back(centre + radius_m * Eigen::Vector2d(std::cos(angle), std::sin(angle)));
    }
    return samples;
  }
  const int n = std::max(1, static_cast<int>(std::ceil((to - from).norm() / step_m)));
  for (int i = 0; i <= n; ++i) samples.push_back(from + (static_cast<double>(i) / n) * (to - from));
  return samples;
}

std::vector<MovingObstacle> GenerateMovingObstacles(const TownOptions& t,
                                                    const RouteOptions& routes,
                                                    const std::vector<Obstacle>& statics) {
  const MovingObstacleOptions& m = t.moving;
  std::vector<MovingObstacle> placed;
  if (!m.enabled()) return placed;
  std::mt19937_64 rng(t.seed ^ 0x6d6f76696e67ULL);  // "moving": a stream of its own

  auto draw = [&](bool ball, bool circle) {
    const double r = ball ? Uniform(rng, m.ball_min_radius_m, m.ball_max_radius_m)
                          : Uniform(rng, m.cylinder_min_radius_m, m.cylinder_max_radius_m);
    Obstacle shape;
    if (ball) {
      const double lo = std::max(routes.min_altitude_m, r + 0.5);
      shape = Obstacle::Sphere(
          Eigen::Vector3d(0, 0, Uniform(rng, lo, std::max(lo, routes.max_altitude_m))), r);
    } else {
      const double lo = std::min(routes.max_altitude_m + 2.0, t.ceiling_m);
      const double height = Uniform(rng, lo, t.ceiling_m);
      shape = Obstacle::Cylinder(Eigen::Vector3d(0, 0, 0.5 * height), r, 0.5 * height);
    }
    const double extent = Uniform(rng, m.min_path_extent_m, m.max_path_extent_m);
    const double speed = Uniform(rng, m.min_speed_mps, m.max_speed_mps);
    const Eigen::Vector2d mid(Uniform(rng, t.town_min_x_m, t.town_max_x_m),
                              Uniform(rng, -t.town_half_width_m, t.town_half_width_m));
    const double angle = Uniform(rng, 0.0, 2 * std::numbers::pi);
    if (circle) {
      const double radius = 0.5 * extent;
      const double rate = (Uniform(rng, 0.0, 1.0) < 0.5 ? 1.0 : -1.0) * speed / radius;
      return MovingObstacle::Circle(shape, mid, radius, angle, rate);
    }
    const Eigen::Vector2d half = 0.5 * extent * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    return MovingObstacle::Segment(shape, mid - half, mid + half, speed,
                                   Uniform(rng, 0.0, 2.0 * extent));
  };

  auto fits = [&](const MovingObstacle& o) {
    const AxisBox box = o.SweptBox();
    if (box.min.x() < t.town_min_x_m || box.max.x() > t.town_max_x_m ||
        box.min.y() < -t.town_half_width_m || box.max.y() > t.town_half_width_m)
      return false;
    const std::vector<Eigen::Vector2d> samples = o.PathSamples(kSampleStepM);
    const double need = Radius(o) + m.clearance_m + kSampleStepM;
    for (const Obstacle& s : statics) {
      // Skip static footprints far from the swept one.
      const Eigen::Vector2d gap =
          ((s.centre - s.half_extents).head<2>() - box.max.head<2>())
              .cwiseMax(box.min.head<2>() - (s.centre + s.half_extents).head<2>())
              .cwiseMax(0.0);
      if (gap.norm() >= need) continue;
      for (const Eigen::Vector2d& p : samples)
        if (s.FootprintDistanceTo(p) < need) return false;
    }
    for (const MovingObstacle& other : placed)
      if (!SweptApart(o, other, m.clearance_m, samples)) return false;
    return true;
  };

  for (int i = 0; i < m.count; ++i) {
    const bool ball = i % 2 == 0;
    // The path's kind is drawn once per obstacle: redrawn with each attempt, the narrower
    // segments would win nearly every place and circles would hardly appear. A circle that
    // finds no room in placement_attempts draws tries as a segment before it is left out.
    const bool circle = Uniform(rng, 0.0, 1.0) < m.circle_fraction;
    bool done = false;
    for (const bool kind : {circle, false}) {
      for (int attempt = 0; attempt < m.placement_attempts && !done; ++attempt) {
        const MovingObstacle o = draw(ball, kind);
        if (fits(o)) {
          placed.push_back(o);
          done = true;
        }
      }
      if (done || !kind) break;
    }
  }
  return placed;
}

}  // namespace dronerl

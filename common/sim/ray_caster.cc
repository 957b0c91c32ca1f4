// Ray casts by geometry: slab, quadratic and cap tests per shape, a 2-D grid walk for the
// static town.
#include "common/sim/ray_caster.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace dronerl {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTiny = 1e-12;  // a direction component below this is taken as zero

// The stretch [t0, t1] of the ray within [0, max_m] that lies inside the slabs
// lo[k] <= x[k] <= hi[k] of the first `axes` axes; nothing when it misses them.
std::optional<std::pair<double, double>> SlabSpan(const Eigen::Vector3d& lo,
                                                  const Eigen::Vector3d& hi,
                                                  const Eigen::Vector3d& o,
                                                  const Eigen::Vector3d& d, double max_m,
                                                  int axes) {
  double t0 = 0.0, t1 = max_m;
  for (int k = 0; k < axes; ++k) {
    if (std::abs(d[k]) < kTiny) {
      if (o[k] < lo[k] || o[k] > hi[k]) return std::nullopt;
      continue;
    }
    const double inv = 1.0 / d[k];
    double ta = (lo[k] - o[k]) * inv, tb = (hi[k] - o[k]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::nullopt;
  }
  return std::make_pair(t0, t1);
}

std::optional<double> SphereEntry(const Eigen::Vector3d& c, double r, const Eigen::Vector3d& o,
                                  const Eigen::Vector3d& d, double max_m) {
  const Eigen::Vector3d oc = o - c;
  const double c2 = oc.squaredNorm() - r * r;
  if (c2 <= 0.0) return 0.0;  // inside
  const double b = oc.dot(d);
  if (b >= 0.0) return std::nullopt;  // outside and heading away
  const double disc = b * b - c2;
  if (disc < 0.0) return std::nullopt;
  const double t = -b - std::sqrt(disc);
  if (t > max_m) return std::nullopt;
  return t;
}

std::optional<double> CylinderEntry(const Eigen::Vector3d& c, double r, double h,
                                    const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                    double max_m) {
  const double ox = o.x() - c.x(), oy = o.y() - c.y(), oz = o.z() - c.z();
  const double radial2 = ox * ox + oy * oy - r * r;     // > 0: outside the infinite cylinder
  if (radial2 <= 0.0 && std::abs(oz) <= h) return 0.0;  // inside
  double best = kInf;
  // The side, entered from outside: the nearer root of a t^2 + 2 b t + radial2, written
  // so that a nearly vertical ray (a tiny) keeps its precision.
  const double a = d.x() * d.x() + d.y() * d.y();
  if (radial2 > 0.0 && a > 0.0) {
    const double b = ox * d.x() + oy * d.y();
    const double disc = b * b - a * radial2;
    if (b < 0.0 && disc >= 0.0) {
      const double t = radial2 / (-b + std::sqrt(disc));
      if (std::abs(oz + t * d.z()) <= h) best = t;
    }
  }
  // The cap facing the origin.
  if (std::abs(d.z()) > kTiny && std::abs(oz) > h) {
    const double cap = oz > 0.0 ? h : -h;
    const double t = (cap - oz) / d.z();
    if (t >= 0.0 && t < best) {
      const double px = ox + t * d.x(), py = oy + t * d.y();
      if (px * px + py * py <= r * r) best = t;
    }
  }
  if (best > max_m) return std::nullopt;
  return best;
}

}  // namespace

std::optional<double> RayEntry(const Obstacle& shape, const Eigen::Vector3d& origin,
                               const Eigen::Vector3d& direction, double max_m) {
  switch (shape.kind) {
    case ObstacleKind::kBox: {
      const auto span = SlabSpan(shape.centre - shape.half_extents,
                                 shape.centre + shape.half_extents, origin, direction, max_m, 3);
      if (!span) return std::nullopt;
      return span->first;
    }
    case ObstacleKind::kSphere:
      return SphereEntry(shape.centre, shape.half_extents.x(), origin, direction, max_m);
    case ObstacleKind::kCylinder:
      return CylinderEntry(shape.centre, shape.half_extents.x(), shape.half_extents.z(), origin,
                           direction, max_m);
  }
  return std::nullopt;
}

RayCaster::RayCaster(const Town& town) : obstacles_(town.obstacles) {
  tested_.assign(obstacles_.size(), 0);
  if (obstacles_.empty()) return;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(kInf), hi = -lo;
  for (const Obstacle& o : obstacles_) {
    lo = lo.cwiseMin((o.centre - o.half_extents).head<2>());
    hi = hi.cwiseMax((o.centre + o.half_extents).head<2>());
    max_top_z_ = std::max(max_top_z_, o.top_z());
  }
  // About four cells per obstacle: a ray then meets few obstacles per cell and few empty
  // cells between them (default town: 4.2 m cells, 25 x 15).
  // A millimetre of margin: the outermost faces then lie inside the grid, not on its edge,
  // whatever the rounding of a ray's entry into it.
  lo.array() -= 1e-3;
  hi.array() += 1e-3;
  const Eigen::Vector2d span = hi - lo;
  cell_m_ = std::max(0.25, std::sqrt(span.x() * span.y() / (4.0 * obstacles_.size())));
  nx_ = std::max(1, static_cast<int>(std::ceil(span.x() / cell_m_)));
  ny_ = std::max(1, static_cast<int>(std::ceil(span.y() / cell_m_)));
  x0_ = lo.x();
  y0_ = lo.y();
  // Counting sort of (cell, obstacle) pairs into cell_start_ / cell_obstacles_.
  auto cell_range = [&](const Obstacle& o, int* i0, int* i1, int* j0, int* j1) {
    auto index = [&](double v, double origin, int n) {
      return std::clamp(static_cast<int>(std::floor((v - origin) / cell_m_)), 0, n - 1);
    };
    *i0 = index(o.centre.x() - o.half_extents.x(), x0_, nx_);
    *i1 = index(o.centre.x() + o.half_extents.x(), x0_, nx_);
    *j0 = index(o.centre.y() - o.half_extents.y(), y0_, ny_);
    *j1 = index(o.centre.y() + o.half_extents.y(), y0_, ny_);
  };
  cell_start_.assign(static_cast<size_t>(nx_) * ny_ + 1, 0);
  int i0, i1, j0, j1;
  for (const Obstacle& o : obstacles_) {
    cell_range(o, &i0, &i1, &j0, &j1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i) ++cell_start_[j * nx_ + i + 1];
  }
  for (size_t k = 1; k < cell_start_.size(); ++k) cell_start_[k] += cell_start_[k - 1];
  cell_obstacles_.resize(cell_start_.back());
  std::vector<uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (size_t n = 0; n < obstacles_.size(); ++n) {
    cell_range(obstacles_[n], &i0, &i1, &j0, &j1);
    for (int j = j0; j <= j1; ++j)
      for (int i = i0; i <= i1; ++i)
        cell_obstacles_[fill[j * nx_ + i]++] = static_cast<uint32_t>(n);
  }
}

std::optional<RayHit> RayCaster::Cast(const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                                      std::span<const Obstacle> moving) const {
  const double length = (to - from).norm();
  if (!(length > 0.0) || !std::isfinite(length)) return std::nullopt;
  const Eigen::Vector3d d = (to - from) / length;
  double best = kInf;
  int best_index = kGroundIndex;
  // The nearest surface; at a tie the lower index (the ground first), whatever the order
  // of the tests, so the grid walk answers as testing every obstacle in order would.
  auto consider = [&](const Obstacle& shape, int index, double max_m) {
    const std::optional<double> t = RayEntry(shape, from, d, max_m);
    if (t && (*t < best || (*t == best && index < best_index))) {
      best = *t;
      best_index = index;
    }
  };

  // The ground, which also bounds how far the obstacles need looking for.
  if (from.z() <= 0.0) {
    best = 0.0;
  } else if (d.z() < 0.0 && -from.z() / d.z() <= length) {
    best = -from.z() / d.z();
  }
  // How far the grid walk goes: above every static obstacle and not descending, the ray
  // meets none after that. Only the walk stops there; each shape is tested to min(length,
  // best), so a hit on the tallest roof survives the rounding of this bound.
  double reach = std::min(length, best);
  if (d.z() > 0.0) {
    reach = std::min(reach, std::max(0.0, (max_top_z_ - from.z()) / d.z()) + 1e-6);
  } else if (d.z() == 0.0 && from.z() > max_top_z_) {
    reach = -1.0;
  }

  for (size_t j = 0; j < moving.size(); ++j)
    consider(moving[j], static_cast<int>(obstacles_.size() + j), std::min(length, best));

  if (nx_ > 0 && reach >= 0.0 && best > 0.0) {
    // The ray's stretch over the grid's plan-view rectangle.
    const auto over =
        SlabSpan(Eigen::Vector3d(x0_, y0_, 0.0),
                 Eigen::Vector3d(x0_ + nx_ * cell_m_, y0_ + ny_ * cell_m_, 0.0), from, d, reach, 2);
    if (over) {
      const auto [t_in, t_out] = *over;
      if (++ray_ == 0) {  // the stamp wrapped: forget every mark
        std::fill(tested_.begin(), tested_.end(), 0);
        ray_ = 1;
      }
      const Eigen::Vector3d entry = from + t_in * d;
      int i = std::clamp(static_cast<int>(std::floor((entry.x() - x0_) / cell_m_)), 0, nx_ - 1);
      int j = std::clamp(static_cast<int>(std::floor((entry.y() - y0_) / cell_m_)), 0, ny_ - 1);
      const int step_i = d.x() > 0 ? 1 : -1, step_j = d.y() > 0 ? 1 : -1;
      auto next_edge = [&](int cell, int step, double origin, int k) {
        if (std::abs(d[k]) < kTiny) return kInf;
        const double edge = origin + (cell + (step > 0 ? 1 : 0)) * cell_m_;
        return (edge - from[k]) / d[k];
      };
      double t_next_x = next_edge(i, step_i, x0_, 0), t_next_y = next_edge(j, step_j, y0_, 1);
      const double dt_x = std::abs(d.x()) < kTiny ? kInf : cell_m_ / std::abs(d.x());
      const double dt_y = std::abs(d.y()) < kTiny ? kInf : cell_m_ / std::abs(d.y());
      while (true) {
        const int cell = j * nx_ + i;
        for (uint32_t k = cell_start_[cell]; k < cell_start_[cell + 1]; ++k) {
          const uint32_t n = cell_obstacles_[k];
          if (tested_[n] == ray_) continue;
          tested_[n] = ray_;
          consider(obstacles_[n], static_cast<int>(n), std::min(length, best));
        }
        // Past this cell's exit lies nothing nearer than `best` (a tie at the exit may
        // still have a lower index in the next cell).
        const double t_exit = std::min(t_next_x, t_next_y);
        if (best < t_exit || t_exit > t_out) break;
        if (t_next_x < t_next_y) {
          i += step_i;
          t_next_x += dt_x;
          if (i < 0 || i >= nx_) break;
        } else {
          j += step_j;
          t_next_y += dt_y;
          if (j < 0 || j >= ny_) break;
        }
      }
    }
  }
  if (best > length) return std::nullopt;
  RayHit hit;
  hit.distance_m = best;
  hit.point = from + best * d;
  hit.obstacle = best_index;
  return hit;
}

}  // namespace dronerl

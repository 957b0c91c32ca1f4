#include "common/agents/path_follower.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace dronerl {
namespace {

Eigen::Vector2d V(PlanePoint p) {
  return {p.x, p.y};
}

}  // namespace

double PathFollower::CornerSpeed(double turn_rad) const {
  // The velocity change a corner asks for grows with sin(turn / 2); holding it to what a
  // 90-degree corner at corner_speed_mps asks keeps the overshoot alike for every corner.
  const double s = std::sin(0.5 * std::clamp(turn_rad, 0.0, std::numbers::pi));
  if (s < 1e-6) return limits_.max_speed_mps;
  return std::min(limits_.max_speed_mps,
                  limits_.corner_speed_mps * std::sin(std::numbers::pi / 4) / s);
}

void PathFollower::SetPath(std::vector<PlanePoint> points, double end_speed_mps) {
  points_ = std::move(points);
  segment_ = 0;
  arc_m_ = 0.0;
  deviation_m_ = 0.0;
  arc_.assign(points_.size(), 0.0);
  point_speed_.assign(points_.size(), limits_.max_speed_mps);
  for (size_t i = 1; i < points_.size(); ++i) {
    arc_[i] = arc_[i - 1] + (V(points_[i]) - V(points_[i - 1])).norm();
  }
  for (size_t i = 1; i + 1 < points_.size(); ++i) {
    const Eigen::Vector2d in = V(points_[i]) - V(points_[i - 1]);
    const Eigen::Vector2d out = V(points_[i + 1]) - V(points_[i]);
    if (in.norm() < 1e-9 || out.norm() < 1e-9) continue;
    const double cos_turn = std::clamp(in.dot(out) / (in.norm() * out.norm()), -1.0, 1.0);
    point_speed_[i] = CornerSpeed(std::acos(cos_turn));
  }
  if (!points_.empty()) point_speed_.back() = std::min(end_speed_mps, limits_.max_speed_mps);
}

Eigen::Vector2d PathFollower::Command(const Eigen::Vector2d& p, const Eigen::Vector2d& v,
                                      double stop_arc_m) {
  if (!has_path()) return Eigen::Vector2d::Zero();
  const int last_segment = static_cast<int>(points_.size()) - 2;
  Eigen::Vector2d a, b, dir;
  double len = 0.0, t = 0.0;
  for (;;) {
    a = V(points_[segment_]);
    b = V(points_[segment_ + 1]);
    len = (b - a).norm();
    dir = len > 1e-9 ? Eigen::Vector2d((b - a) / len) : Eigen::Vector2d::Zero();
    t = len > 1e-9 ? (p - a).dot(dir) : len;
    // Passed the segment's end (or within a few centimetres of it): on to the next one.
    if (segment_ < last_segment && t >= len - 0.05) {
      ++segment_;
      continue;
    }
    break;
  }
  const double along = std::clamp(t, 0.0, len);
  const Eigen::Vector2d q = a + along * dir;
  deviation_m_ = (p - q).norm();
  arc_m_ = arc_[segment_] + along;

  // Speed: the braking curve to every corner ahead, looked at from where the drone will be one
  // response time from now (the drone follows its set-point with that lag).
  const double lag_m = v.norm() * limits_.response_time_s;
  const double brake = limits_.brake_accel_mps2;
  double speed = limits_.max_speed_mps;
  const double horizon = limits_.max_speed_mps * limits_.max_speed_mps / (2 * brake) + lag_m;
  for (size_t i = segment_ + 1; i < points_.size(); ++i) {
    const double d = arc_[i] - arc_m_;
    if (d > horizon) break;
    const double vc = point_speed_[i];
    speed = std::min(speed, std::sqrt(vc * vc + 2 * brake * std::max(0.0, d - lag_m)));
  }
  if (std::isfinite(stop_arc_m)) {
    speed = std::min(speed, std::sqrt(2 * brake * std::max(0.0, stop_arc_m - arc_m_ - lag_m)));
  }
  // Along the segment, plus a lateral pull towards it.
  const Eigen::Vector2d lateral = q - p;
  Eigen::Vector2d cmd = speed * dir + limits_.cross_track_gain_per_s * lateral;
  if (len <= 1e-9) cmd = limits_.cross_track_gain_per_s * (b - p);
  double norm = cmd.norm();
  if (norm > limits_.max_speed_mps) cmd *= limits_.max_speed_mps / norm;
  // Lead the wanted velocity so the drone's slower velocity loop converges at tracking_gain.
  Eigen::Vector2d setpoint =
      v + (limits_.tracking_gain_per_s / limits_.drone_velocity_gain_per_s) * (cmd - v);
  norm = setpoint.norm();
  if (norm > limits_.max_speed_mps) setpoint *= limits_.max_speed_mps / norm;
  return setpoint;
}

}  // namespace dronerl

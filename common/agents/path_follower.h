// Flies a plan-view polyline with velocity set-points: along each segment at the fastest speed
// from which the drone can still slow down for the corners ahead (and for a stop point, when
// the path ahead is known to be blocked), plus a lateral correction towards the segment.
//   path + drone position/velocity -> horizontal velocity set-point
#pragma once

#include <Eigen/Core>
#include <limits>
#include <vector>

#include "common/plan/occupancy_grid.h"

namespace dronerl {

struct FollowerLimits {
  double max_speed_mps = 5.0;
  double brake_accel_mps2 = 3.0;  // planned deceleration
  double response_time_s = 0.5;   // the drone's velocity lag (1 / its velocity gain)
  double corner_speed_mps = 1.5;  // through a 90-degree corner
  double cross_track_gain_per_s = 1.5;
  // The drone's own velocity gain (DroneOptions::velocity_gain_per_s) and the faster gain the
  // follower wants: the set-point leads the wanted velocity by their ratio, so the drone
  // reaches it sooner (within the same speed and acceleration limits).
  double drone_velocity_gain_per_s = 2.0;
  double tracking_gain_per_s = 4.0;
};

class PathFollower {
 public:
  explicit PathFollower(const FollowerLimits& limits) : limits_(limits) {}

  // A new path (>= 2 points; the first is where the drone is now). end_speed_mps: the speed the
  // drone may have at the last point (the target area ends the flight before it).
  void SetPath(std::vector<PlanePoint> points, double end_speed_mps);

  // The horizontal set-point for a drone at `p` moving at `v`. The drone keeps able to stop
  // before arc length stop_arc_m along the path (+inf: no stop). Advances the current segment.
  Eigen::Vector2d Command(const Eigen::Vector2d& p, const Eigen::Vector2d& v,
                          double stop_arc_m = std::numeric_limits<double>::infinity());

  // The fastest speed allowed at a corner turning by turn_rad (0 = straight on).
  double CornerSpeed(double turn_rad) const;

  bool has_path() const { return points_.size() >= 2; }
  const std::vector<PlanePoint>& points() const { return points_; }
  int segment() const { return segment_; }             // points_[segment_] -> points_[segment_+1]
  double arc_m() const { return arc_m_; }              // arc position of the last projection
  double deviation_m() const { return deviation_m_; }  // distance from the path, last command
  double length_m() const { return arc_.empty() ? 0.0 : arc_.back(); }

 private:
  FollowerLimits limits_;
  std::vector<PlanePoint> points_;
  std::vector<double> arc_;          // arc length at each point
  std::vector<double> point_speed_;  // allowed speed at each point (corners, end)
  int segment_ = 0;
  double arc_m_ = 0.0;
  double deviation_m_ = 0.0;
};

}  // namespace dronerl

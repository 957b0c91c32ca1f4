// Options of the optional depth grid (common/sim/depth_grid.h): width x height range rays over
// a horizontal and a vertical field of view around the body's +x axis, appended to the frame
// after the range sensors, row-major from the top-left ray. Range limits, noise and
// body_fixed are env.sensors' own. Off (0 x 0) by default. With critic_only the grid feeds the
// critic alone (an asymmetric actor-critic): the actor, the policy that flies, reads only the
// frame's floats before the grid.
#pragma once

#include "common/config/config_fields.h"

namespace dronerl {

inline constexpr int kMaxDepthRays = 1024;  // width * height; EnvOptions::Validate

struct DepthGridOptions {
  int width = 0;   // rays across (left to right); 0: no grid
  int height = 0;  // rays down (top to bottom); 0: no grid
  double horizontal_fov_deg = 90.0;
  double vertical_fov_deg = 30.0;
  bool critic_only = false;  // the actor does not see the grid; needs env.sensors.history 1

  bool enabled() const { return width > 0 && height > 0; }
  int rays() const { return enabled() ? width * height : 0; }

  template <class V>
  void Visit(V& v) {
    v.Field("width", width, NonNegative());
    v.Field("height", height, NonNegative());
    v.Field("horizontal_fov_deg", horizontal_fov_deg, InRange(1, 179));
    v.Field("vertical_fov_deg", vertical_fov_deg, InRange(1, 179));
    v.Field("critic_only", critic_only);
  }
};

}  // namespace dronerl

// The depth grid's rays (env.sensors.depth): width x height body-frame directions spread
// evenly in angle over the fields of view around +x, row-major from the top-left ray:
//   azimuth(c)   = hfov/2 - (c + 0.5) hfov/width    (positive towards +y, the left)
//   elevation(r) = vfov/2 - (r + 0.5) vfov/height   (positive up)
//   direction    = (cos el cos az, cos el sin az, sin el)
// Each ray is measured as a RangeSensor (range limits, noise, body_fixed) cast by the exact
// caster (CollisionWorld::RayCastExact), so a grid of W x H costs W x H casts of ~0.13 us
// per decision.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "common/sim/depth_grid_options.h"

namespace dronerl {

// Unit vectors, row-major (index r * width + c); empty when the grid is off.
std::vector<Eigen::Vector3d> DepthGridDirections(const DepthGridOptions& options);

// The layout's name of ray (row, col): "depth[r,c]".
std::string DepthRayName(int row, int col);

}  // namespace dronerl

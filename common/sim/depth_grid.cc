// Depth grid directions: an equiangular grid over the fields of view.
#include "common/sim/depth_grid.h"

#include <cmath>
#include <numbers>

namespace dronerl {

std::vector<Eigen::Vector3d> DepthGridDirections(const DepthGridOptions& options) {
  std::vector<Eigen::Vector3d> directions;
  if (!options.enabled()) return directions;
  const double rad = std::numbers::pi / 180.0;
  const double hfov = options.horizontal_fov_deg * rad, vfov = options.vertical_fov_deg * rad;
  directions.reserve(static_cast<size_t>(options.rays()));
  for (int r = 0; r < options.height; ++r) {
    const double el = vfov / 2 - (r + 0.5) * vfov / options.height;
    for (int c = 0; c < options.width; ++c) {
      const double az = hfov / 2 - (c + 0.5) * hfov / options.width;
      directions.emplace_back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
    }
  }
  return directions;
}

std::string DepthRayName(int row, int col) {
  return "depth[" + std::to_string(row) + "," + std::to_string(col) + "]";
}

}  // namespace dronerl

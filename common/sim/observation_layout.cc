// The observation's names and its one-line key, from env.sensors.
#include "common/sim/observation_layout.h"

#include <sstream>

#include "common/sim/depth_grid.h"

namespace dronerl {

std::vector<std::string> DroneFrameNames(const EnvOptions& options) {
  std::vector<std::string> names = {"dx", "dy",    "dz",  "vx",   "vy",
                                    "vz", "pitch", "yaw", "roll", "altitude"};
  for (const RangeSensorOptions& r : options.sensors.range) names.push_back("range." + r.name);
  for (int i = 0; i < options.sensors.neighbours; ++i)
    for (const char* part : {"dx", "dy", "dz", "dvx", "dvy", "dvz"})
      names.push_back("neighbour[" + std::to_string(i) + "]." + part);
  const DepthGridOptions& depth = options.sensors.depth;
  if (depth.enabled())
    for (int r = 0; r < depth.height; ++r)
      for (int c = 0; c < depth.width; ++c) names.push_back(DepthRayName(r, c));
  return names;
}

std::string DescribeObservationLayout(const EnvOptions& options) {
  const std::vector<std::string> names = DroneFrameNames(options);
  const int frame = DroneFrameSize(options), history = options.sensors.history;
  std::ostringstream out;
  out << "# observation: " << frame * history << " floats, " << history << " frame(s) of " << frame
      << " (env.sensors.history), newest first; frame k holds floats "
      << "[k * " << frame << ", (k + 1) * " << frame << ")\n";
  if (options.sensors.depth.critic_only)
    out << "# the actor reads floats [0, " << DroneActorObservationSize(options)
        << "); the depth grid feeds the critic only (env.sensors.depth.critic_only)\n";
  const size_t named = kDroneStateSize + options.sensors.range.size();
  const size_t neighbours =
      static_cast<size_t>(kNeighbourFloats) * static_cast<size_t>(options.sensors.neighbours);
  const std::vector<Eigen::Vector3d> depth = DepthGridDirections(options.sensors.depth);
  for (size_t i = 0; i < names.size(); ++i) {
    out << "#   " << i << " " << names[i];
    if (i >= named && i < named + neighbours) {
      out << " (m or m/s, another drone of the swarm minus this one, nearest first; 0: none)";
    } else if (i >= static_cast<size_t>(kDroneStateSize)) {
      Eigen::Vector3d d;
      if (i < named) {
        const auto& v = options.sensors.range[i - kDroneStateSize].direction;
        d = Eigen::Vector3d(v[0], v[1], v[2]);
      } else {
        d = depth[i - named - neighbours];
      }
      out << " (m, body direction [" << d[0] << ", " << d[1] << ", " << d[2] << "], "
          << options.sensors.range_min_m << "-" << options.sensors.range_max_m << ")";
    }
    out << "\n";
  }
  return out.str();
}

std::string ObservationLayoutKey(const EnvOptions& options) {
  std::ostringstream out;
  out.precision(17);
  out << "history " << options.sensors.history << ":";
  for (const std::string& name : DroneFrameNames(options)) out << " " << name;
  for (const RangeSensorOptions& r : options.sensors.range)
    out << "; " << r.name << " [" << r.direction[0] << ", " << r.direction[1] << ", "
        << r.direction[2] << "]";
  const DepthGridOptions& depth = options.sensors.depth;
  if (depth.enabled())
    out << "; depth " << depth.width << " x " << depth.height << " over "
        << depth.horizontal_fov_deg << " x " << depth.vertical_fov_deg << " deg"
        << (depth.critic_only ? ", critic only" : "");
  return out.str();
}

}  // namespace dronerl

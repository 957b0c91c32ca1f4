// The observation's names and its one-line key, from env.sensors.
#include "common/sim/observation_layout.h"

#include <sstream>

namespace dronerl {

std::vector<std::string> DroneFrameNames(const EnvOptions& options) {
  std::vector<std::string> names = {"dx", "dy",    "dz",  "vx",   "vy",
                                    "vz", "pitch", "yaw", "roll", "altitude"};
  for (const RangeSensorOptions& r : options.sensors.range) names.push_back("range." + r.name);
  return names;
}

std::string DescribeObservationLayout(const EnvOptions& options) {
  const std::vector<std::string> names = DroneFrameNames(options);
  const int frame = DroneFrameSize(options), history = options.sensors.history;
  std::ostringstream out;
  out << "# observation: " << frame * history << " floats, " << history << " frame(s) of " << frame
      << " (env.sensors.history), newest first; frame k holds floats "
      << "[k * " << frame << ", (k + 1) * " << frame << ")\n";
  for (size_t i = 0; i < names.size(); ++i) {
    out << "#   " << i << " " << names[i];
    if (i >= static_cast<size_t>(kDroneStateSize)) {
      const auto& d = options.sensors.range[i - kDroneStateSize].direction;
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
  return out.str();
}

}  // namespace dronerl

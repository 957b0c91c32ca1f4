// One range sensor of env.sensors.range (common/sim/range_sensor.h): a name and a body-frame
// direction. The list's order is the observation's (common/sim/observation_layout.h); range
// limits and noise are shared by every sensor (SensorOptions). Names must differ and each
// seeds its own noise stream: EnvOptions::Validate.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "common/config/config_fields.h"

namespace dronerl {

inline constexpr size_t kMaxRangeSensors = 64;

// 1 to 16 characters of a-z, 0-9 and _: the name appears in the observation layout
// ("range.left") and, packed into an integer, in the sensor's noise seed.
inline auto SensorName() {
  return [](const std::string& v) -> std::string {
    if (v.empty() || v.size() > 16) return "must be 1 to 16 characters";
    for (char c : v)
      if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_'))
        return "must use only a-z, 0-9 and _";
    return "";
  };
}

struct RangeSensorOptions {
  std::string name;
  // Unit vector in the body frame: x forward, y left, z up ([1, 0, 0] looks ahead, [0, 0, -1]
  // down). It tilts with pitch and roll when sensors.body_fixed.
  std::vector<double> direction;

  template <class V>
  void Visit(V& v) {
    v.Field("name", name, SensorName());
    v.Field("direction", direction, UnitVector3());
  }
};

// The paper's two: front and bottom.
inline std::vector<RangeSensorOptions> PaperRangeSensors() {
  return {{"front", {1.0, 0.0, 0.0}}, {"bottom", {0.0, 0.0, -1.0}}};
}

}  // namespace dronerl

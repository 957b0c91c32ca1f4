// Moving AI map and scen files: the input's first NUL-separated part is a map, the second a
// scenario file. Bad input ends in MovingAiFormatError; scenarios that parse are validated
// against the map.
#include <cstddef>
#include <cstdint>
#include <sstream>

#include "common/plan/movingai.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto parts = dronerl::fuzz::SplitAtNul(data, size);
  try {
    std::istringstream map_text(parts[0]);
    const dronerl::OccupancyGrid map = dronerl::ParseMovingAiMap(map_text, "fuzz.map");
    if (parts.size() < 2) return 0;
    std::istringstream scen_text(parts[1]);
    const auto scenarios = dronerl::ParseMovingAiScenarios(scen_text, "fuzz.map.scen");
    dronerl::ValidateScenarios(scenarios, map, "fuzz.map.scen");
  } catch (const dronerl::MovingAiFormatError&) {
  }
  return 0;
}

// Config YAML with --set: the input's first NUL-separated part is the YAML text, the others are
// `section.key=value` overrides. Bad input must end in a ConfigError (one line naming the key),
// never in another exception or a crash; a config that parses round-trips through its YAML.
#include <cstddef>
#include <cstdint>

#include "common/app/config.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  auto parts = dronerl::fuzz::SplitAtNul(data, size);
  const std::string yaml = parts.front();
  parts.erase(parts.begin());
  try {
    const dronerl::Config config = dronerl::ParseConfig(yaml, "fuzz.yaml", parts);
    const std::string text = dronerl::ConfigToYaml(config);
    if (dronerl::ConfigToYaml(dronerl::ParseConfig(text, "resolved.yaml")) != text)
      __builtin_trap();  // ParseConfig(ConfigToYaml(c)) == c
  } catch (const dronerl::ConfigError&) {
  }
  return 0;
}

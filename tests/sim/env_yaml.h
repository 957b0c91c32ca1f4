// The env section of YAML text or of a config file, read the way a run reads it (the other
// sections of a run's config are the programs', not sim's), and written and read back the
// way a run's saved config is.
#pragma once

#include <string>
#include <vector>

#include "common/config/options_yaml.h"
#include "common/sim/env_options.h"

namespace dronerl::testing {

inline EnvOptions EnvFromYaml(const std::string& text, const std::string& source,
                              const std::vector<std::string>& overrides = {}) {
  return ParseOptionsSection<EnvOptions>(text, "env", source, overrides);
}

inline EnvOptions EnvFromFile(const std::string& path,
                              const std::vector<std::string>& overrides = {}) {
  return LoadOptionsSection<EnvOptions>(path, "env", overrides);
}

inline EnvOptions EnvRoundTrip(const EnvOptions& env) {
  return ReadOptions<EnvOptions>(ParseYamlText(OptionsToYaml(env), "written"), "written");
}

}  // namespace dronerl::testing

// LoadConfig, ParseConfig, ConfigToYaml: the whole Config as the root of the generic options
// reader and writer (common/config/options_yaml.h).
#include "common/app/config.h"

#include "common/config/options_yaml.h"

namespace dronerl {

Config LoadConfig(const std::string& path, const std::vector<std::string>& overrides) {
  return ReadOptions<Config>(LoadYamlFile(path), path, overrides);
}

Config ParseConfig(const std::string& yaml_text, const std::string& source,
                   const std::vector<std::string>& overrides) {
  return ReadOptions<Config>(ParseYamlText(yaml_text, source), source, overrides);
}

std::string ConfigToYaml(const Config& config) {
  return OptionsToYaml(config);
}

}  // namespace dronerl

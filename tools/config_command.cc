// `dronerl config --config FILE [--set k=v]...`: validates a config and prints it resolved.
#include <iostream>
#include <string>
#include <vector>

#include "common/config/config.h"
#include "tools/commands.h"

namespace dronerl {

void AddConfigCommand(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("config", "validate a config and print it with every default");
  auto path = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  cmd->add_option("--config", *path, "YAML config file")->required();
  cmd->add_option("--set", *sets, "override a field: section.key=value (repeatable)");
  cmd->callback([=] {
    std::cout << ConfigToYaml(LoadConfig(*path, *sets));
    *exit_code = 0;
  });
}

}  // namespace dronerl

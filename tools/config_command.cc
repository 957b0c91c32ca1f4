// `dronerl config --config FILE [--set k=v]...`: validates a config and prints it resolved,
// then the drone's observation layout as YAML comments.
#include <iostream>
#include <string>
#include <vector>

#include "common/app/config.h"
#include "common/sim/observation_layout.h"
#include "tools/commands.h"

namespace dronerl {

void AddConfigCommand(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("config", "validate a config and print it with every default");
  auto path = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  cmd->add_option("--config", *path, "YAML config file")->required();
  cmd->add_option("--set", *sets, "override a field: section.key=value (repeatable)");
  cmd->callback([=] {
    const Config config = LoadConfig(*path, *sets);
    std::cout << ConfigToYaml(config);
    // The observation this config gives, as comments, so the output still loads as a config.
    if (config.env.kind == "drone") std::cout << DescribeObservationLayout(config.env);
    *exit_code = 0;
  });
}

}  // namespace dronerl

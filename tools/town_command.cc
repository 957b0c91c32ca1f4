// `dronerl town [--config F] [--set k=v]... --json`: the town's figures (obstacles by kind,
// straight-line blocking, tall buildings, route lengths), its obstacles, zones and limits
// (tools/town_json.h).
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "common/app/config.h"
#include "common/sim/world.h"
#include "tools/commands.h"
#include "tools/town_json.h"

namespace dronerl {

void AddTownCommand(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("town", "print the town's figures, obstacles, zones and limits");
  auto path = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  cmd->add_option("--config", *path, "YAML config file (default: built-in defaults)");
  cmd->add_option("--set", *sets, "override a field: section.key=value (repeatable)");
  auto json = std::make_shared<bool>(false);
  cmd->add_flag("--json", *json, "print JSON (the only format)");
  cmd->callback([=] {
    const Config config =
        path->empty() ? ParseConfig("", "defaults", *sets) : LoadConfig(*path, *sets);
    std::cout << JsonIndented(TownJson(*World::Build(config.env)));
    *exit_code = 0;
  });
}

}  // namespace dronerl

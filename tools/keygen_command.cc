// `dronerl keygen --out DIR [--name NAME]`: writes a CURVE key pair, DIR/NAME.secret (mode 0600)
// and DIR/NAME.public, for the learner (security.server_*_key_file) or a worker (its flags).
#include <iostream>
#include <memory>
#include <string>

#include "common/net/curve_keys.h"
#include "tools/commands.h"

namespace dronerl {

void AddKeygenCommand(CLI::App& app, int* exit_code) {
  auto* cmd = app.add_subcommand("keygen", "write a CURVE key pair (NAME.secret, NAME.public)");
  auto dir = std::make_shared<std::string>();
  auto name = std::make_shared<std::string>("dronerl");
  cmd->add_option("--out", *dir, "directory for the key files (created if missing)")->required();
  cmd->add_option("--name", *name, "base name of the key files")->capture_default_str();
  cmd->callback([=] {
    const CurveKeyPair keys = WriteCurveKeyPair(*dir, *name);
    std::cout << "wrote " << *dir << "/" << *name << ".secret (mode 0600) and " << *dir << "/"
              << *name << ".public\npublic key: " << keys.public_key << "\n";
    *exit_code = 0;
  });
}

}  // namespace dronerl

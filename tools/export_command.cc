// `dronerl export --checkpoint F --format c --out DIR`: writes DIR/policy.h and DIR/policy.c,
// the checkpoint's greedy policy as C99 for a flight computer (tools/policy_c_export.h).
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>

#include "common/rl/checkpoint.h"
#include "common/rl/policy_weights.h"
#include "tools/commands.h"
#include "tools/policy_c_export.h"

namespace dronerl {

void AddExportCommand(CLI::App& app, int* exit_code) {
  auto* cmd =
      app.add_subcommand("export", "write a checkpoint's policy as C99 (policy.h, policy.c)");
  struct Flags {
    std::string checkpoint, format = "c", out;
  };
  auto f = std::make_shared<Flags>();
  cmd->add_option("--checkpoint", f->checkpoint, "checkpoint file")->required();
  cmd->add_option("--format", f->format, "output format: c")->check(CLI::IsMember({"c"}));
  cmd->add_option("--out", f->out, "directory for policy.h and policy.c")->required();
  cmd->callback([=] {
    proto::Checkpoint checkpoint;
    if (const Status s = ReadCheckpointFile(f->checkpoint, &checkpoint); !s.ok())
      throw std::runtime_error("checkpoint " + f->checkpoint + " refused: " + s.message());
    PolicySnapshot policy;
    if (const Status s = FromProto(checkpoint.weights(), &policy); !s.ok())
      throw std::runtime_error("checkpoint " + f->checkpoint + ": " + s.message());
    const ExportedC c =
        ExportPolicyC(policy, std::filesystem::path(f->checkpoint).filename().string());
    std::filesystem::create_directories(f->out);
    const std::filesystem::path dir(f->out);
    WriteFileAtomically(dir / "policy.h", c.header);
    WriteFileAtomically(dir / "policy.c", c.source);
    spdlog::info("wrote {} and {}: {} bytes of constants, {} flops per decision",
                 (dir / "policy.h").string(), (dir / "policy.c").string(), c.const_bytes,
                 c.flops_per_decision);
    *exit_code = 0;
  });
}

}  // namespace dronerl

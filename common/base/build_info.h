// The line that names this build: "dronerl 0.1.0 commit ada9dba-dirty, RelWithDebInfo,
// -march=native, GNU 12.2.0" (the commit as `git describe --always --dirty` gave it when CMake
// configured, the build type, the CPU target and the compiler). Generated into the build tree
// (common/base/build_info.cc.in). `--version` of every program prints it; config.yaml (a
// comment line), checkpoints (Checkpoint.build), status ("build") and every bench JSON
// ("build") record it, so a result can be traced to the code and flags that produced it.
#pragma once

#include <string_view>

namespace dronerl {

std::string_view BuildLine();

}  // namespace dronerl

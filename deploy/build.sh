#!/usr/bin/env bash
# Configures and builds dronerl into build/ (programs in build/bin/). JOBS sets parallelism;
# DRONERL_MARCH the CPU to build for (default native: this machine, where the build runs).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDRONERL_MARCH="${DRONERL_MARCH-native}" \
  >/dev/null
cmake --build build -j "${JOBS:-$(nproc)}"

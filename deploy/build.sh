#!/usr/bin/env bash
# Configures and builds dronerl into build/ (programs in build/bin/). JOBS sets parallelism;
# DRONERL_MARCH the CPU to build for (default native: this machine, where the build runs).
# ccache, where installed, caches compiles across build trees.
#   deploy/build.sh                      everything: programs, tests, the Python module
#   deploy/build.sh TARGET...            only these targets and what they need (the main job:
#                                        dronerl dronerl-learner dronerl-worker)
set -euo pipefail
cd "$(dirname "$0")/.."
launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDRONERL_MARCH="${DRONERL_MARCH-native}" \
  "${launcher[@]}" >/dev/null
targets=()
for t in "$@"; do targets+=(--target "$t"); done
cmake --build build -j "${JOBS:-$(nproc)}" "${targets[@]}"

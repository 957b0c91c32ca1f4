#!/usr/bin/env bash
# Configures and builds dronerl into build/ (programs in build/bin/). JOBS sets parallelism.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j "${JOBS:-$(nproc)}"

#!/usr/bin/env bash
# The README's test command: installs what is missing, builds, runs every test with ctest.
# DRONERL_SLOW_TESTS=1 adds the container tests (podman; they build the image) and what they need.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ "${DRONERL_SLOW_TESTS:-}" = "1" ]; then
  bash deploy/install-deps.sh --containers
else
  bash deploy/install-deps.sh
fi
bash deploy/build.sh
cd build && ctest --output-on-failure -j "${JOBS:-$(nproc)}" --timeout 600

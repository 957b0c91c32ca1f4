#!/usr/bin/env bash
# The README's main job: installs what is missing, builds, then runs the main job.
set -euo pipefail
cd "$(dirname "$0")/.."
bash deploy/install-deps.sh
bash deploy/build.sh
build/bin/dronerl config --config configs/default.yaml > /dev/null
echo "main job: config valid"

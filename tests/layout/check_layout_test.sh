#!/usr/bin/env bash
# deploy/check-layout.sh passes on the tree, and fails, naming file and line, on a copy of the
# tree with one planted violation at a time: an upward include, a sideways include between
# learner/ and worker/, a test helper borrowed across folders, a file directly in common/.
set -euo pipefail
src=${1:?usage: check_layout_test.sh SOURCE_DIR}
check="$src/deploy/check-layout.sh"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

bash "$check" "$src" >/dev/null || { echo "FAIL: check-layout.sh rejects the tree itself"; exit 1; }
echo "ok: the tree passes"

# plant FILE LINE_TEXT EXPECTED: copy the tree, append LINE_TEXT to FILE, expect a failure
# whose output names EXPECTED.
plant() {
  local file=$1 text=$2 expected=$3 copy="$scratch/tree"
  rm -rf "$copy" && mkdir -p "$copy"
  (cd "$src" && tar -c common learner worker tools bench proto python tests) | tar -x -C "$copy"
  mkdir -p "$(dirname "$copy/$file")"
  echo "$text" >>"$copy/$file"
  local out rc=0
  out=$(bash "$check" "$copy" 2>&1) || rc=$?
  if [ "$rc" -eq 0 ]; then
    echo "FAIL: '$text' in $file was not caught"
    exit 1
  fi
  if ! grep -qF -- "$expected" <<<"$out"; then
    echo "FAIL: '$text' in $file: the output does not name '$expected':"
    echo "$out"
    exit 1
  fi
  echo "ok: caught $file ($expected)"
}

lines_of() { wc -l <"$src/$1" | tr -d ' '; }
plant common/sim/world.h '#include "common/rl/rollout.h"' \
  "common/sim/world.h:$(($(lines_of common/sim/world.h) + 1)): sim may not include rl"
plant common/base/thread_team.h '#include "learner/learner_server.h"' \
  "common/base/thread_team.h:$(($(lines_of common/base/thread_team.h) + 1)): base may not include learner"
plant common/plan/grid_planner.cc '#include "common/sim/world.h"' "plan may not include sim"
plant learner/learner_server.cc '#include "worker/worker_client.h"' "learner may not include worker"
plant worker/worker_client.cc '#include "learner/learner_server.h"' "worker may not include learner"
plant common/net/wire.cc '#include "tools/commands.h"' "net may not include tools"
plant python/gym_env.cc '#include "tools/commands.h"' "python may not include tools"
plant common/rl/rollout.h '#include "python/gym_env.h"' "rl may not include python"
plant tests/plan/grid_planner_test.cc '#include "common/sim/town.h"' "plan may not include sim"
plant tests/rl/a2c_test.cc '#include "tests/sim/test_scenes.h"' "a helper of another test folder"
plant common/stray.h '// a file outside every library' "common/stray.h: a source file directly in common/"

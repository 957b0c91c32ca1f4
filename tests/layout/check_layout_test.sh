#!/usr/bin/env bash
# deploy/check-layout.sh passes on the tree, and fails, naming file and line, on a copy of the
# tree with one planted violation at a time: upward and sideways includes, quoted and angle;
# a test helper borrowed across folders; a file directly in common/; a folder the rule does not
# name, inside common/ and at the top of the tree; CMake link lines that point upward, in a
# library's dronerl_folder_library, a target_link_libraries and a test binary's declaration.
set -euo pipefail
src=${1:?usage: check_layout_test.sh SOURCE_DIR}
check="$src/deploy/check-layout.sh"
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

bash "$check" "$src" >/dev/null || { echo "FAIL: check-layout.sh rejects the tree itself"; exit 1; }
echo "ok: the tree passes"

# One copy of the whole tree but its build trees and git data; each plant changes one file of
# it and puts the file back afterwards (copying the tree per plant costs too much).
copy="$scratch/tree"
mkdir -p "$copy"
(cd "$src" && tar -c --exclude=./.git --exclude-tag-all=CMakeCache.txt .) | tar -x -C "$copy"
bash "$check" "$copy" >/dev/null || { echo "FAIL: the copy of the tree does not pass"; exit 1; }

# plant FILE LINE_TEXT EXPECTED: append LINE_TEXT to FILE (created, with its folders, where it
# is new), expect a failure whose output names EXPECTED, then restore the copy.
plant() {
  local file=$1 text=$2 expected=$3
  local target="$copy/$file" top="$copy/${1%%/*}" new_top="" backup=""
  [ -e "$top" ] || new_top="$top"
  if [ -e "$target" ]; then
    backup="$scratch/backup"
    cp -p "$target" "$backup"
  fi
  mkdir -p "$(dirname "$target")"
  printf '%s\n' "$text" >>"$target"
  local out rc=0
  out=$(bash "$check" "$copy" 2>&1) || rc=$?
  if [ -n "$backup" ]; then
    mv "$backup" "$target"
  else
    rm -f "$target"
    rmdir -p "$(dirname "$target")" 2>/dev/null || true  # only the folders it made are empty
  fi
  [ -z "$new_top" ] || rm -rf "$new_top"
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

next_line() { echo $(($(wc -l <"$src/$1") + 1)); }

# Quoted includes.
plant common/sim/world.h '#include "common/rl/rollout.h"' \
  "common/sim/world.h:$(next_line common/sim/world.h): sim may not include rl"
plant common/base/thread_team.h '#include "learner/learner_server.h"' \
  "common/base/thread_team.h:$(next_line common/base/thread_team.h): base may not include learner"
plant common/plan/grid_planner.cc '#include "common/sim/world.h"' "plan may not include sim"
plant learner/learner_server.cc '#include "worker/worker_client.h"' "learner may not include worker"
plant worker/worker_client.cc '#include "learner/learner_server.h"' "worker may not include learner"
plant learner/learner_server.cc '#include "relay/weights_relay.h"' "learner may not include relay"
plant worker/worker_client.cc '#include "relay/weights_relay.h"' "worker may not include relay"
plant relay/weights_relay.cc '#include "worker/worker_client.h"' "relay may not include worker"
plant relay/weights_relay.cc '#include "common/wire/wire.h"' "relay may not include wire"
plant common/net/zmq_sockets.cc '#include "common/wire/wire.h"' "net may not include wire"
plant common/wire/wire.cc '#include "common/net/zmq_sockets.h"' "wire may not include net"
plant common/net/curve_keys.cc '#include "common/agents/eval_report.h"' "net may not include agents"
plant common/sim/env_factory.cc '#include "common/app/config.h"' "sim may not include app"
plant common/wire/wire.cc '#include "tools/commands.h"' "wire may not include tools"
plant python/gym_env.cc '#include "tools/commands.h"' "python may not include tools"
plant common/rl/rollout.h '#include "python/gym_env.h"' "rl may not include python"
plant tests/plan/grid_planner_test.cc '#include "common/sim/town.h"' "plan may not include sim"
plant tests/sim/town_test.cc '#include "common/app/config.h"' "tests/sim may not include app"
plant tests/rl/a2c_test.cc '#include "tests/sim/test_scenes.h"' "a helper of another test folder"
plant common/sim/world.h '#include "world_helpers.h"' \
  'includes "world_helpers.h", which names no library'

# Angle includes, which the compiler finds just the same through the project's include root.
plant common/sim/town.h '#include <common/rl/rollout.h>' \
  "common/sim/town.h:$(next_line common/sim/town.h): sim may not include rl (<common/rl/rollout.h>)"
plant common/net/zmq_sockets.h '#  include <common/rl/rollout.h>' "net may not include rl"
plant worker/task_runner.cc '#include <learner/learner_server.h>' "worker may not include learner"
plant common/config/config_fields.h '#include <wire.pb.h>' "config may not include proto"

# Folders: a file directly in common/, a library folder the rule does not name, and a new
# top-level folder with sources.
plant common/stray.h '// a file outside every library' \
  "common/stray.h: a source file directly in common/"
plant common/extra/extra.h '// a library the rule does not know' \
  'folder "common/extra" is not in the rule'
plant gadgets/gadget.cc '#include "common/base/status.h"' \
  'top-level folder "gadgets" holds sources but is not in the rule'
plant gadgets/CMakeLists.txt 'dronerl_folder_library(gadgets dronerl_base)' \
  'top-level folder "gadgets"'
plant tests/gadgets/gadget_test.cc '// tests of no library' \
  'folder "tests/gadgets" is not in the rule'

# CMake link lines.
plant common/sim/CMakeLists.txt 'target_link_libraries(dronerl_sim PUBLIC dronerl_rl)' \
  "common/sim/CMakeLists.txt:$(next_line common/sim/CMakeLists.txt): sim may not link dronerl_rl"
plant common/net/CMakeLists.txt 'dronerl_folder_library(dronerl_net dronerl_agents proto)' \
  "net may not link dronerl_agents (agents)"
plant common/nn/CMakeLists.txt 'target_link_libraries(dronerl_nn
  PUBLIC
    dronerl_sim)' "nn may not link dronerl_sim (sim)"
plant worker/CMakeLists.txt 'target_link_libraries(dronerl-worker PRIVATE learner)' \
  "worker may not link learner (learner)"
plant python/CMakeLists.txt 'target_link_libraries(dronerl_python_core PUBLIC tools)' \
  "python may not link tools (tools)"
plant tests/CMakeLists.txt 'dronerl_test_binary(plan dronerl_plan dronerl_sim)' \
  "tests/plan may not link dronerl_sim (sim)"
plant tests/CMakeLists.txt 'target_link_libraries(dronerl_wire_tests PRIVATE dronerl_net)' \
  "tests/wire may not link dronerl_net (net)"
plant common/agents/CMakeLists.txt 'target_link_libraries(dronerl_agents PUBLIC dronerl_gadgets)' \
  "links dronerl_gadgets, which names no library"
bash "$check" "$copy" >/dev/null || {
  echo "FAIL: the copy was not restored after the plants"
  exit 1
}
echo "ok: every planted violation was caught"

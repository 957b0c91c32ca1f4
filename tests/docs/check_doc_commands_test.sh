#!/usr/bin/env bash
# The commands README.md, docs/ and deploy/*/README.md show fit the programs' own option tables
# (tests/docs/check_doc_commands.py), and the check fails, naming file, line and word, on a
# page with one planted fault at a time: a misspelt flag, a misspelt subcommand, a flag of
# another subcommand, a misspelt worker or learner flag, a stray word, a script and a config
# that do not exist, a link to no file, a link to no heading, a docs/ page the README does not
# link.
# Usage: check_doc_commands_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
src=$(cd "${1:?usage: check_doc_commands_test.sh SOURCE_DIR BIN_DIR}" && pwd)
bin=${2:?usage: check_doc_commands_test.sh SOURCE_DIR BIN_DIR}
check=(python3 "$src/tests/docs/check_doc_commands.py" "$src" "$bin")
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT

# Each program prints its table, and the table knows a flag the docs use.
for program in dronerl dronerl-learner dronerl-worker dronerl-relay; do
  "$bin/$program" --print-cli-table | python3 -c 'import json, sys; json.load(sys.stdin)' ||
    { echo "FAIL: $program --print-cli-table is not JSON"; exit 1; }
done
"$bin/dronerl" --print-cli-table | python3 -c '
import json, sys
commands = json.load(sys.stdin)["commands"]
assert "train" in commands[""]["subcommands"] and commands["train"]["options"]["--config"]
assert "bench chaos" in commands and commands["bench env"]["options"]["--json"] is False
' || { echo "FAIL: the table of dronerl lacks train --config, bench chaos or bench env --json"; exit 1; }
if "$bin/dronerl" --help | grep -q print-cli-table; then
  echo "FAIL: --print-cli-table shows in --help (it belongs to the hidden group)"
  exit 1
fi

"${check[@]}" || { echo "FAIL: README.md or docs/ show a command the programs do not have"; exit 1; }
echo "ok: every command of README.md and docs/ fits"

# The planted pages are checked against the same tables, printed once: a bin folder whose
# programs print the saved table keeps each run from starting the three real programs again.
mkdir -p "$scratch/bin"
for program in dronerl dronerl-learner dronerl-worker dronerl-relay; do
  "$bin/$program" --print-cli-table >"$scratch/bin/$program.json"
  printf '#!/bin/sh\ncat "%s"\n' "$scratch/bin/$program.json" >"$scratch/bin/$program"
  chmod +x "$scratch/bin/$program"
done
check=(python3 "$src/tests/docs/check_doc_commands.py" "$src" "$scratch/bin")

# plant NAME MARKDOWN EXPECTED: the check must fail on a page holding MARKDOWN and name
# EXPECTED (file:line and the offending word).
plant() {
  local name=$1 text=$2 expected=$3 page="$scratch/$1.md" out rc=0
  printf '# A page\n\nSome prose.\n\n%s\n' "$text" >"$page"
  out=$("${check[@]}" "$page" 2>&1) || rc=$?
  if [ "$rc" -eq 0 ]; then
    echo "FAIL: $name was not caught:"
    echo "$text"
    exit 1
  fi
  if ! grep -qF -- "$expected" <<<"$out"; then
    echo "FAIL: $name: the output does not name '$expected':"
    echo "$out"
    exit 1
  fi
  echo "ok: caught $name ($expected)"
}

# A page in every notation the docs use passes.
cat >"$scratch/fine.md" <<'MD'
# Fine

```sh
build/bin/dronerl eval --agent policy|astar [--checkpoint FILE] --routes eval --count 1000 \
    (--local | --learner tcp://HOST:PORT [--timeout-s 600]) --json OUT.json [--csv ROUTES.csv]
MAIN_JOB_SKIP_BUILD=1 bash deploy/run-main-job.sh
"$B/dronerl" config --config configs/smoke.yaml --set train.seed=2 | awk '{print}' >x.yaml
build/bin/dronerl bench env|learner|scaling --json   # a comment --not-a-flag
$ dronerl-learner --config configs/default.yaml --run-dir runs/big --set=a.b=1
```

Prose with `dronerl-worker --learner tcp://HOST:5555 [--envs 16] [--role train|eval|any]` and
`dronerl report a.json b.json --md t.md` and a span over a line break: `dronerl train --serial
--config configs/default.yaml`.
MD
"${check[@]}" "$scratch/fine.md" || { echo "FAIL: a page of good commands was refused"; exit 1; }
echo "ok: a page of good commands in every notation passes"

plant misspelt-flag $'```sh\nbuild/bin/dronerl train --confg configs/smoke.yaml\n```' \
  'misspelt-flag.md:6: `dronerl train` has no option --confg'
plant misspelt-subcommand 'Run `dronerl evaluate --agent astar --local` to fly.' \
  'misspelt-subcommand.md:5: `dronerl` has no subcommand evaluate'
plant flag-of-another-subcommand 'Then `build/bin/dronerl status --agent astar`.' \
  '`dronerl status` has no option --agent'
plant continued-line $'```sh\ndronerl eval --agent astar \\\n    --locl --json x.json\n```' \
  'continued-line.md:6: `dronerl eval` has no option --locl'
plant worker-flag 'Start `DRONERL_X=1 dronerl-worker --learner tcp://H:1 --env 16`.' \
  '`dronerl-worker` has no option --env'
plant learner-flag $'```\ndronerl-learner --config configs/smoke.yaml --resum\n```' \
  '`dronerl-learner` has no option --resum'
plant alternative-subcommand $'```bash\nbuild/bin/dronerl bench env|lerner --json\n```' \
  '`dronerl bench` has no subcommand lerner'
plant nested-flag $'```sh\nbuild/bin/dronerl bench chaos --minute 5 --json\n```' \
  '`dronerl bench chaos` has no option --minute'
plant stray-word 'Try `dronerl train --serial config configs/smoke.yaml`.' \
  "\`dronerl train\` takes no argument 'config'"
plant missing-script 'Run `bash deploy/run-everything.sh` first.' \
  'deploy/run-everything.sh does not exist'
plant missing-config $'```sh\ndronerl train --serial --config configs/smok.yaml\n```' \
  'configs/smok.yaml does not exist'
plant broken-link 'See [the task](docs/tsk.md).' 'the link docs/tsk.md leads to no file'
plant broken-anchor "See [A*]($src/docs/task.md#a-star)." 'names no heading of'
# A page of docs/ that the README does not link.
mkdir -p "$scratch/tree"
cp -r "$src/README.md" "$src/docs" "$src/configs" "$src/deploy" "$scratch/tree/"
echo '# A new study' >"$scratch/tree/docs/results/unlinked-study.md"
out=$(python3 "$src/tests/docs/check_doc_commands.py" "$scratch/tree" "$scratch/bin" 2>&1) &&
  { echo "FAIL: a page the README does not link was not caught"; exit 1; }
grep -qF 'README.md: no link to docs/results/unlinked-study.md' <<<"$out" ||
  { echo "FAIL: the unlinked page is not named:"; echo "$out"; exit 1; }
echo "ok: caught a docs/ page the README does not link"
echo "ok: every planted fault is caught"

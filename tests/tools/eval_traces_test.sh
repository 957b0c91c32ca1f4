#!/usr/bin/env bash
# `dronerl eval --traces K`: the traces are the report's own flights, one route each, and a
# swarm's K rounds up to whole swarms (a partial swarm would fly a different flight).
#   tests/tools/eval_traces_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
src=$1
bin=$2/dronerl
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

traced_routes() { tail -n +2 "$1" | cut -d, -f1 | sort -un | tr '\n' ' '; }

# One drone: exactly K routes, 0 .. K-1.
"$bin" eval --local --agent astar --config "$src/configs/smoke.yaml" --count 6 --traces 3 \
  --json "$tmp/one.json" > "$tmp/one.log" 2>&1
got=$(traced_routes "$tmp/one_traces.csv")
[ "$got" = "0 1 2 " ] || { echo "one drone: traced routes '$got', want '0 1 2 '"; exit 1; }

# A swarm of 4: --traces 3 traces the first whole swarm, routes 0 .. 3, each as the report flew it.
"$bin" eval --local --agent astar --config "$src/configs/smoke.yaml" --count 8 --traces 3 \
  --set env.swarm.drones=4 --json "$tmp/swarm.json" > "$tmp/swarm.log" 2>&1
got=$(traced_routes "$tmp/swarm_traces.csv")
[ "$got" = "0 1 2 3 " ] || { echo "swarm: traced routes '$got', want '0 1 2 3 '"; exit 1; }
grep -q "4 routes traced, whole swarms of 4" "$tmp/swarm.log" ||
  { echo "swarm: no rounding line"; cat "$tmp/swarm.log"; exit 1; }
if grep -q "differs from its evaluated flight" "$tmp/one.log" "$tmp/swarm.log"; then
  echo "a trace differs from the report's flight"
  grep "differs" "$tmp"/*.log
  exit 1
fi
echo "eval traces: ok"

#!/usr/bin/env bash
# The README's main job, on a fresh Debian 12 machine, within 20 minutes on 2 cores:
#   1. installs what is missing (deploy/install-deps.sh) and builds the three programs it runs
#      (deploy/build.sh dronerl dronerl-learner dronerl-worker: no tests, no Python module;
#      tools/plots.py needs only matplotlib);
#   2. trains A2C with a learner and two workers on configs/main.yaml (dronerl train
#      --workers 2: the recurrent recipe, 50M env steps) for at most the budget, counted from
#      the end of the build, minus what the evaluations need, with the config's periodic
#      evaluation (eval.every_iters on eval.routes_during_training training routes ->
#      metrics.csv eval_success_rate and checkpoints/best.pb, flown by the two training workers
#      beside training); the learner then stays up serving evaluation jobs
#      (cluster.serve_after_training);
#   3. evaluates A2C (the last checkpoint; MAIN_JOB_POLICY=best: best.pb) and A* on the 1,000
#      evaluation routes THROUGH THE POOL (dronerl eval --learner), writing eval_policy.json /
#      eval_astar.json, per-route CSVs and traces;
#   4. stops the cluster (SIGTERM: the learner checkpoints, then the workers stop), writes
#      town.json, prints the side-by-side table (table.md) and draws the pictures (plots.py)
#      and two flight replays (dronerl replay: replay_reached.mp4, replay_crashed.mp4).
# Usage: deploy/run-main-job.sh [RUN_DIR] [--set section.key=value]...   (extra sets: training)
# Environment: MAIN_JOB_BUDGET_S (default 1200), EVAL_RESERVE_S (default 180: both 1,000-route
# evaluations, the held-out towns, the pictures, the two replays and shutdown, about 40 s
# here), TRACES (routes with flown paths, default 8), MAIN_JOB_SKIP_BUILD=1 (use the programs
# already in build/bin), MAIN_JOB_POLICY (last, the default, or best), MAIN_JOB_CONFIG
# (default configs/main.yaml; configs/default.yaml is the paper's feed-forward A2C),
# HELD_OUT_TOWNS (default 1000000-1000009: towns no config trains on, flown after Table 1 with
# the same policy; HELD_OUT_ROUTES routes each, default 1000).
set -euo pipefail
cd "$(dirname "$0")/.."
t0=$(date +%s)
RUN="runs/main-$(date -u +%Y%m%dT%H%M%SZ)"
if [ $# -gt 0 ] && [ "${1#--}" = "$1" ]; then RUN="$1"; shift; fi
SETS=("$@")
BUDGET_S=${MAIN_JOB_BUDGET_S:-1200}
RESERVE_S=${EVAL_RESERVE_S:-180}
TRACES=${TRACES:-8}
CONFIG=${MAIN_JOB_CONFIG:-configs/main.yaml}
HELD_OUT_TOWNS=${HELD_OUT_TOWNS:-1000000-1000009}
HELD_OUT_ROUTES=${HELD_OUT_ROUTES:-1000}
POLICY=${MAIN_JOB_POLICY:-last}
case "$POLICY" in last | best) ;; *)
  echo "main job: MAIN_JOB_POLICY must be last or best, not '$POLICY'" >&2
  exit 2
  ;;
esac
B=build/bin
# Debian's python3 has python3-matplotlib; a python3 first on PATH (pyenv, venv) may not.
PY=${PYTHON:-python3}
[ -n "${PYTHON:-}" ] || [ ! -x /usr/bin/python3 ] || PY=/usr/bin/python3

bash deploy/install-deps.sh --main-job
if [ -z "${MAIN_JOB_SKIP_BUILD:-}" ]; then bash deploy/build.sh dronerl dronerl-learner dronerl-worker; fi
built=$(( $(date +%s) - t0 ))
# The budget starts once the programs are built: a fresh machine's build never shortens
# training, so its table is the one a machine with the programs built prints.
train_s=$(( BUDGET_S - RESERVE_S ))
[ "$train_s" -ge 60 ] || train_s=60
echo "main job: built in ${built} s; training for ${train_s} s of wall time; run dir ${RUN}"
mkdir -p "$RUN"

# The config's train.num_envs (after the extra sets) split over the two workers, since
# train.num_envs is per worker in a cluster: configs/main.yaml's 32 become 16 + 16, the
# batch serial mode trains with, so the distributed learner computes exactly serial mode's
# updates (MAIN_JOB_CONFIG=configs/depth_multitown.yaml: 64 become 32 + 32).
# awk reads to the end: stopping at the match would close the pipe under `dronerl config`,
# whose SIGPIPE would then fail the pipeline (pipefail) and end this script without a word.
total_envs=$("$B/dronerl" config --config "$CONFIG" "${SETS[@]}" |
  awk '/^train:/{t=1} t && !n && /^  num_envs:/{n=$2} END{print n}') || {
  echo "main job: cannot read train.num_envs from $CONFIG" >&2
  exit 1
}
envs_per_worker=$(( (total_envs + 1) / 2 ))
"$B/dronerl" train --workers 2 --config "$CONFIG" --run-dir "$RUN" \
  --set cluster.serve_after_training=true --set "train.max_wall_s=${train_s}" "${SETS[@]}" \
  --set "train.num_envs=${envs_per_worker}" \
  >"$RUN/train.log" 2>&1 &
cluster_pid=$!
stop_cluster() {
  if kill -0 "$cluster_pid" 2>/dev/null; then
    kill -TERM "$cluster_pid" 2>/dev/null || true
    wait "$cluster_pid" 2>/dev/null || true
  fi
}
trap stop_cluster EXIT

state() {
  "$B/dronerl" status --run-dir "$RUN" --json 2>/dev/null |
    python3 -c 'import json,sys; print(json.load(sys.stdin)["state"])' 2>/dev/null || echo unreachable
}
deadline=$(( $(date +%s) + train_s + 120 ))
last_print=0
while [ "$(state)" != serving ]; do
  if ! kill -0 "$cluster_pid" 2>/dev/null; then
    echo "main job: the training cluster exited early; see $RUN/train.log" >&2
    tail -n 20 "$RUN/train.log" >&2
    exit 1
  fi
  if [ "$(date +%s)" -gt "$deadline" ]; then
    echo "main job: training did not finish within ${train_s} s + 120 s" >&2
    exit 1
  fi
  now=$(date +%s)
  if [ $(( now - last_print )) -ge 60 ]; then
    grep "iter " "$RUN/train.log" | tail -n 1 || true
    last_print=$now
  fi
  sleep 2
done
echo "main job: training done: $(grep 'training stopped' "$RUN/train.log" | tail -n 1)"
control=$(python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["control"])' \
  "$RUN/endpoints.json")
checkpoint=$("$B/dronerl" status --run-dir "$RUN" --json |
  python3 -c 'import json,sys; print(json.load(sys.stdin)["last_checkpoint"])')
# MAIN_JOB_POLICY=last (the default): the run's last checkpoint, the converged policy of a
# learning rate annealed to zero; across three seeds of configs/main.yaml it kept flights
# within 1.25x A*'s where best.pb did not (docs/results/recurrent-policy.md).
# MAIN_JOB_POLICY=best: checkpoints/best.pb, the policy that did best on the periodic check
# (training routes, never the evaluation routes), else the last one.
if [ "$POLICY" = best ] && [ -f "$RUN/checkpoints/best.pb" ]; then
  checkpoint="$RUN/checkpoints/best.pb"
fi
echo "main job: evaluating $checkpoint"

evaluate() {  # agent, extra flags...
  local agent=$1
  shift
  local start rc=0
  start=$(date +%s)
  "$B/dronerl" eval --agent "$agent" "$@" --routes eval --count 1000 --learner "$control" \
    --timeout-s 600 --json "$RUN/eval_${agent}.json" --csv "$RUN/eval_${agent}_routes.csv" \
    --traces "$TRACES" >"$RUN/eval_${agent}.log" 2>&1 || rc=$?
  echo "main job: ${agent} on 1,000 eval routes through the pool: rc ${rc}, $(( $(date +%s) - start )) s wall"
  return $rc
}
evaluate policy --checkpoint "$checkpoint" || {
  tail -n 5 "$RUN/eval_policy.log" >&2
  exit 1
}
reports=("$RUN/eval_policy.json")
if evaluate astar; then
  reports=("$RUN/eval_astar.json" "${reports[@]}")
else
  echo "main job: A* evaluation failed (see $RUN/eval_astar.log); the table shows A2C only" >&2
fi
stop_cluster
trap - EXIT

# The same policy on towns it never trained on: each town's own evaluation routes.
start=$(date +%s)
if "$B/dronerl" eval --agent policy --checkpoint "$checkpoint" --towns "$HELD_OUT_TOWNS" \
  --count "$HELD_OUT_ROUTES" --local --json "$RUN/eval_policy_heldout.json" \
  >"$RUN/eval_heldout.log" 2>&1; then
  echo "main job: A2C on held-out towns ${HELD_OUT_TOWNS} (${HELD_OUT_ROUTES} routes each):" \
    "$(( $(date +%s) - start )) s wall"
  python3 - "$RUN/eval_policy.json" "$RUN/eval_policy_heldout.json" <<'PY'
import json, sys
own, held = (json.load(open(p)) for p in sys.argv[1:])
print(f"| A2C ({own['checkpoint']['path'].rsplit('/', 1)[-1]}) | reached | crash obstacle | worst town |")
print("|---|---|---|---|")
print(f"| default town (seed 1), Table 1 | {own['reached_pct']:.1f} % | {own['crash_obstacle_pct']:.1f} % | - |")
print(f"| {len(held['towns'])} held-out towns, pooled | {held['reached_pct']:.1f} % | "
      f"{held['crash_obstacle_pct']:.1f} % | {held['worst_town_reached_pct']:.1f} % |")
PY
else
  echo "main job: the held-out evaluation failed (see $RUN/eval_heldout.log)" >&2
fi

"$B/dronerl" town --config "$CONFIG" "${SETS[@]}" --json >"$RUN/town.json"
echo
"$B/dronerl" report "${reports[@]}" --md "$RUN/table.md"
echo
if "$PY" tools/plots.py "$RUN"; then
  echo "main job: pictures in $RUN/: $(cd "$RUN" && ls *.png 2>/dev/null | tr '\n' ' ')"
else
  echo "main job: tools/plots.py failed; the JSON and CSV files are in $RUN" >&2
fi

# Two flight replays beside the pictures (dronerl replay, tools/replay.py): the first evaluation
# route A2C reached and the first it crashed on (an obstacle or the floor), from its per-route
# CSV; the same flights as the report's (same policy, route and noise seed).
read -r reached crashed < <("$PY" - "$RUN/eval_policy_routes.csv" <<'PY' || echo "- -"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
first = lambda outcomes: next((r["route"] for r in rows if r["outcome"] in outcomes), "-")
print(first({"reached"}), first({"crash_obstacle", "crash_floor"}))
PY
)
replay() {  # route, name
  local start rc=0
  start=$(date +%s)
  PYTHON="$PY" "$B/dronerl" replay --checkpoint "$checkpoint" --route "$1" \
    --out "$RUN/replay_$2.mp4" >"$RUN/replay_$2.log" 2>&1 || rc=$?
  echo "main job: replay of eval route $1 ($2): rc ${rc}, $(( $(date +%s) - start )) s wall"
  [ "$rc" -eq 0 ] || tail -n 3 "$RUN/replay_$2.log" >&2
}
if [ "$reached" != "-" ]; then replay "$reached" reached; else
  echo "main job: A2C reached no evaluation route: no replay_reached.mp4"; fi
if [ "$crashed" != "-" ]; then replay "$crashed" crashed; else
  echo "main job: A2C crashed on no evaluation route: no replay_crashed.mp4"; fi
echo "main job: done in $(( $(date +%s) - t0 )) s; run dir $RUN (table: $RUN/table.md)"

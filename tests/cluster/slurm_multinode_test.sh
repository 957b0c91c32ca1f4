#!/usr/bin/env bash
# Slurm across machines, for real on one machine: slurmctld and three slurmd nodes (n1, n2, n3),
# each in its own network namespace with its own address on a bridge (tests/cluster/
# netns_hosts.sh, slurm_cluster.sh), one munged. deploy/slurm/dronerl.sbatch runs the learner
# on n1 and two workers on each of n2 and n3 (checked against the namespaces' own pid lists),
# and one dronerl-relay on each of n2 and n3: the learner's weights port must have exactly one
# TCP peer per worker node, that node's relay, and each relay the two workers of its node (the
# kernel's socket tables in each namespace, `ss -p`); without the relays the learner would have
# four weights peers, one per worker.
# Mid-job, n3's link is cut for longer than the heartbeat time-out: the learner drops its
# workers and trains on with n2's; the link comes back and they rejoin (the learner's
# status shows each stage). The job ends by its wall-time limit: it must complete with exit
# code 0:0 and a checkpoint, the workers must exit 0 on the SIGTERM that stops them, and the
# job's output must hold no "error" or "Killed" line from srun or slurmstepd (nor the relays'
# logs an error), and the relays must exit 0 too.
#   tests/cluster/slurm_multinode_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
SOURCE_DIR=$(cd "$1" && pwd)
BIN_DIR=$(cd "$2" && pwd)
HERE=$(cd "$(dirname "$0")" && pwd)
NETNS_HOSTS=(ctl n1 n2 n3)
declare -A NETNS_ADDR=([ctl]=198.18.77.10 [n1]=198.18.77.11 [n2]=198.18.77.12 [n3]=198.18.77.13)
source "$HERE/test_helpers.sh"
source "$HERE/netns_hosts.sh"
source "$HERE/slurm_cluster.sh"
slurm_cluster_can_run
netns_hosts_can_run
command -v nsenter > /dev/null || { echo "SKIP: nsenter (util-linux) is not installed"; exit 77; }

TMP=$(mktemp -d /tmp/dronerl-slurm-multinode-test.XXXXXX)
chmod 755 "$TMP"
JOB_ID=""
cleanup() {
  local rc=$?
  trap "" INT TERM  # a second signal must not cut the clean-up short
  set +e            # nor a failing command
  [ -n "$JOB_ID" ] && slurm_cancel_and_wait "$JOB_ID"
  slurm_cluster_stop
  netns_hosts_down
  if [ "$rc" -ne 0 ]; then
    echo "--- job output and slurm logs (test failed with $rc) ---"
    cat "$TMP/shared/job.out" 2> /dev/null
    tail -n 15 "$TMP"/slurm/log/*.log 2> /dev/null
  fi
  rm -rf "$TMP"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Stage messages carry the seconds since the test started.
say() { echo "[${SECONDS} s] $*"; }
netns_hosts_up
say "namespaces up: ${NETNS_HOSTS[*]}"
SLURM_REAPER_REMOVES=$TMP SLURM_REAPER_NETNS=$(for h in sw "${NETNS_HOSTS[@]}"; do printf "%s " "$(netns_name "$h")"; done) \
  slurm_netns_cluster_start "$TMP/slurm" n1 n2 n3
slurm() { "${SLURM_CLIENT[@]}" "$@"; }

RUN_DIR=$TMP/shared/run
KEYS=$TMP/shared/keys
"$BIN_DIR/dronerl" keygen --out "$KEYS" --name learner > /dev/null
"$BIN_DIR/dronerl" keygen --out "$KEYS" --name worker > /dev/null
"$BIN_DIR/dronerl" keygen --out "$KEYS" --name relay > /dev/null
grep -hv '^#' "$KEYS/worker.public" "$KEYS/relay.public" > "$KEYS/allowed_keys"

# Heartbeats every 200 ms, dropped after 5 missed: a 1 s time-out; the cut lasts 3 s at least.
# The job stops itself after 40 s of training: every stage below took under 20 s of it on this
# 2-core machine with a load average of 18 (before the relay check; with it, 2026-12-18, at a
# load average of 10: 21 s).
HEARTBEAT_MS=200
LIVENESS=5
TIMEOUT_MS=$((HEARTBEAT_MS * LIVENESS))
CUT_S=3
# Two tasks per node: the learner on n1 (both CPUs), two workers on n2 and two on n3, and a
# relay on each of n2 and n3 (the script's default). Each namespace is its own host, so the
# script's default ports (5555-5557, the relays' 5560) and bind address (0.0.0.0) serve as they are.
JOB_ID=$(DRONERL_BIN=$BIN_DIR DRONERL_CONFIG=$SOURCE_DIR/configs/smoke.yaml \
  DRONERL_SET="--set train.total_env_steps=1000000000 --set train.max_wall_s=40
    --set cluster.heartbeat_interval_ms=$HEARTBEAT_MS --set cluster.heartbeat_liveness=$LIVENESS
    --set cluster.barrier_timeout_ms=500" \
  DRONERL_RUN_DIR=$RUN_DIR DRONERL_KEYS=$KEYS DRONERL_ENVS=4 \
  slurm sbatch --parsable --nodes=3 --ntasks-per-node=2 --time=3 --chdir="$TMP/shared" \
  -o "$TMP/shared/job.out" "$SOURCE_DIR/deploy/slurm/dronerl.sbatch")
say "submitted job $JOB_ID"

job_state() { slurm scontrol show job "$JOB_ID" -o | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p'; }
# Status is key-less on the learner's loopback: ask from inside n1's namespace.
status() { netns_run n1 "$PYTHON" "$HERE/status_probe.py" "$RUN_DIR" 1000; }
# Polls status until the Python condition $1 on it (d) holds, for up to $2 seconds.
await() {
  local deadline=$((SECONDS + $2)) s=""
  while [ $SECONDS -lt $deadline ]; do
    if [ -s "$RUN_DIR/endpoints.json" ] && s=$(status 2> /dev/null) && python3_json "$s" "$1"; then
      LAST_STATUS=$s
      return 0
    fi
    sleep 0.2
  done
  LAST_STATUS=${s:-}
  return 1
}
# The pids of program $2 running in host $1's namespace (the kernel's own list, not Slurm's),
# sorted, comma-separated; fails when there is none.
pids_in() {
  local pid found=()
  for pid in $(ip netns pids "$(netns_name "$1")"); do
    [ "$(cat "/proc/$pid/comm" 2> /dev/null)" = "$2" ] && found+=("$pid")
  done
  [ ${#found[@]} -gt 0 ] || return 1
  printf '%s\n' "${found[@]}" | sort -n | paste -sd, -
}
# Host $1's established TCP connections (IPv4), one line each: "LOCAL_PORT PEER_ADDRESS
# PEER_PORT PROGRAM PID", from the kernel's socket table of that namespace (ss). PROGRAM and
# PID come with $2 = -p (which reads every process's fds: slow on a busy machine), else "-".
tcp_table() {
  # shellcheck disable=SC2086  # $2 is an optional flag
  netns_run "$1" ss -Htn ${2:-} state established |
    awk '{ split($3, l, ":"); split($4, p, ":"); prog = "-"; pid = "-"
           if (match($0, /users:\(\("[^"]*",pid=[0-9]+/)) {
             split(substr($0, RSTART + 9, RLENGTH - 9), u, "\",pid="); prog = u[1]; pid = u[2] }
           print l[2], p[1], p[2], prog, pid }'
}

alive_pids='sorted(w["pid"] for w in d["workers"] if w["alive"])'
await "d['workers_alive'] == 4 and d['iteration'] >= 10" 60 ||
  fail "four workers did not train together (job $(job_state)): $LAST_STATUS"
LEARNER_PID=$(pids_in n1 dronerl-learner) || fail "no learner runs on n1"
W2=$(pids_in n2 dronerl-worker) || fail "no worker runs on n2"
W3=$(pids_in n3 dronerl-worker) || fail "no worker runs on n3"
if [ "$(tr , ' ' <<< "$W2" | wc -w)" != 2 ] || [ "$(tr , ' ' <<< "$W3" | wc -w)" != 2 ]; then
  fail "not two workers on each of n2 ($W2) and n3 ($W3)"
fi
! pids_in n1 dronerl-worker > /dev/null || fail "a worker runs on the learner's node n1"
python3_json "$LAST_STATUS" "$alive_pids == sorted([$W2, $W3])" ||
  fail "the learner's workers are not the processes on n2 and n3: $LAST_STATUS"
say "--- status: learner (pid $LEARNER_PID) on n1, workers on n2 (pids $W2) and n3 (pids $W3) ---"
echo "$LAST_STATUS"

# One weights copy per node: the learner's weights port (5556) has one peer per worker node,
# at that node's address, and on that node it is the relay; each relay's port (5560, on its
# node's loopback) has that node's two workers as peers, and no worker holds a connection to
# the learner's weights port. ZeroMQ connects in the background: poll for 10 s.
one_peer_per_node() {
  learner_peers=$(tcp_table n1 | awk '$1 == 5556 { print $2 }' | sort | paste -sd' ' -)
  [ "$learner_peers" = "${NETNS_ADDR[n2]} ${NETNS_ADDR[n3]}" ]
}
deadline=$((SECONDS + 10))
until one_peer_per_node || [ $SECONDS -ge $deadline ]; do sleep 0.2; done
one_peer_per_node || fail "the learner's weights port has the peers [$learner_peers], not one per" \
  "worker node (${NETNS_ADDR[n2]} ${NETNS_ADDR[n3]})"
R2=$(pids_in n2 dronerl-relay) || fail "no relay runs on n2"
R3=$(pids_in n3 dronerl-relay) || fail "no relay runs on n3"
# The pids (column 5) of host table $1's lines where column $2 is $3, sorted, comma-separated.
pids_where() { awk -v c="$2" -v v="$3" '$c == v { print $5 }' <<< "$1" | sort -n | paste -sd, -; }
relays_serve() {
  one_peer_per_node || return 1
  local node relay workers table
  for node in n2 n3; do
    relay=$R2 workers=$W2
    [ "$node" = n3 ] && relay=$R3 workers=$W3
    table=$(tcp_table "$node" -p)
    TABLES[$node]=$table
    # to the learner's weights port: the relay alone
    [ "$(pids_where "$table" 3 5556)" = "$relay" ] || return 1
    # the relay's port: both ends on this node, the relay's two and the two workers'
    [ "$(pids_where "$table" 1 5560)" = "$relay,$relay" ] || return 1
    [ "$(pids_where "$table" 3 5560)" = "$workers" ] || return 1
  done
}
declare -A TABLES=()
deadline=$((SECONDS + 10))
until relays_serve || [ $SECONDS -ge $deadline ]; do sleep 0.2; done
if ! relays_serve; then
  fail "the weights do not go through one relay per node (relays $R2 $R3, workers $W2 $W3):" \
    "learner's weights peers [$learner_peers] (want ${NETNS_ADDR[n2]} ${NETNS_ADDR[n3]});" \
    "n2's connections (local port, peer, peer port, program, pid): [${TABLES[n2]:-}];" \
    "n3's: [${TABLES[n3]:-}]"
fi
say "one weights copy per node: the learner's weights peers are the relays of n2 (pid $R2) and n3 (pid $R3), each serving its node's two workers"

# The link stays cut for CUT_S s, and longer if the learner (or this test's status probes, on
# a busy machine) need more time to show the drop and training without n3.
netns_link_down n3
cut_at_ms=$(($(date +%s%N) / 1000000))
say "cut the link of n3 (heartbeat time-out ${TIMEOUT_MS} ms)"
await "$alive_pids == [$W2]" 10 || fail "the learner did not drop n3's workers after the cut: $LAST_STATUS"
say "the learner dropped n3's workers"
iteration_at_drop=$(python3_json "$LAST_STATUS" 'print(d["iteration"]) or True')
await "d['iteration'] >= $iteration_at_drop + 10 and $alive_pids == [$W2]" 10 ||
  fail "training did not go on with n2's workers alone: $LAST_STATUS"
say "--- status: n3 cut off, training goes on with n2 ---"
echo "$LAST_STATUS"
left_ms=$((CUT_S * 1000 - ($(date +%s%N) / 1000000 - cut_at_ms)))
[ "$left_ms" -gt 0 ] && sleep "$(printf '%d.%03d' $((left_ms / 1000)) $((left_ms % 1000)))"
netns_link_up n3
cut_ms=$(($(date +%s%N) / 1000000 - cut_at_ms))
say "restored the link of n3 after ${cut_ms} ms"
await "$alive_pids == sorted([$W2, $W3]) and all(w['env_steps'] > 0 for w in d['workers'] if w['alive'])" 15 ||
  fail "n3's workers did not rejoin and train: $LAST_STATUS"
say "--- status: n3's workers rejoined ---"
echo "$LAST_STATUS"

# The job ends by itself (train.max_wall_s).
state=""
for _ in $(seq 600); do
  state=$(job_state)
  case "$state" in PENDING | RUNNING | CONFIGURING | COMPLETING) sleep 0.2 ;; *) break ;; esac
done
job_line=$(slurm scontrol show job "$JOB_ID" -o)
JOB_ID_DONE=$JOB_ID
JOB_ID=""  # finished: nothing to cancel
exit_code=$(sed -n 's/.* ExitCode=\([0-9:]*\).*/\1/p' <<< "$job_line")
say "--- job output ---"
cat "$TMP/shared/job.out"
say "--- job $JOB_ID_DONE: state $state, exit code $exit_code ---"
[ "$state" = COMPLETED ] || fail "job state is '$state', not COMPLETED"
[ "$exit_code" = "0:0" ] || fail "job exit code is '$exit_code', not 0:0"
grep -q "learner exited with 0" "$TMP/shared/job.out" || fail "the learner did not exit 0"
grep -q "workers exited with 0" "$TMP/shared/job.out" || fail "the workers did not exit 0 on SIGTERM"
grep -q "relays exited with 0" "$TMP/shared/job.out" || fail "the relays did not exit 0 on SIGTERM"
bad=$(grep -iwE 'error|killed' "$TMP/shared/job.out" || true)
[ -z "$bad" ] || fail "the job's output has error or Killed lines: $bad"
for node in n2 n3; do
  log=$RUN_DIR/relay-$node.log
  [ -s "$log" ] || fail "no relay log $log"
  ! grep -iwE 'error|killed' "$log" || fail "the relay log of $node has error lines"
  grep -q "relay: 2 subscribers" "$log" || fail "the relay of $node never had its two workers: $(cat "$log")"
done
checkpoint=$(find "$RUN_DIR/checkpoints" -type f -name 'checkpoint-*.pb' 2> /dev/null | head -n 1)
[ -n "$checkpoint" ] || fail "no checkpoint in $RUN_DIR/checkpoints: $(ls -R "$RUN_DIR")"
say "PASS: learner on n1, two workers each on n2 and n3, their weights through one relay per node; n3 cut off ${cut_ms} ms, dropped, rejoined; job $JOB_ID_DONE completed 0:0 with $checkpoint; workers exited 0"

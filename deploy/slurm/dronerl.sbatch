#!/bin/bash
# dronerl on Slurm: the learner runs on the job's first node, workers run with srun on the
# others (on a one-node job they share it), all sharing a run directory on shared storage;
# when the learner ends, the workers get SIGTERM, and the job exits with the learner's exit code.
# One dronerl-relay runs on each worker node (a step of one task per node): it subscribes once
# to the learner's weights and republishes them on the node's loopback, where that node's
# workers take them (--weights-endpoint), so the learner's link carries one weights copy per
# node instead of one per worker. DRONERL_RELAY=0 turns that off.
#
#   sbatch --nodes=4 --ntasks-per-node=8 deploy/slurm/dronerl.sbatch
#   (the learner on node 1 with its 8 CPUs, 24 workers on nodes 2-4; see deploy/slurm/README.md
#   for sizing and the variables below)
#
#SBATCH --job-name=dronerl
#SBATCH --nodes=1
#SBATCH --ntasks-per-node=2
#SBATCH --time=24:00:00
#SBATCH --output=dronerl-%j.out
#
# Settings (environment variables; sbatch passes the submitting shell's environment):
#   DRONERL_BIN          directory of dronerl, dronerl-learner, dronerl-worker, dronerl-relay (build/bin)
#   DRONERL_CONFIG       the YAML config (configs/default.yaml)
#   DRONERL_RUN_DIR      run directory on storage every node sees ($SLURM_SUBMIT_DIR/runs/slurm-$SLURM_JOB_ID)
#   DRONERL_ENVS         envs per worker (the learner's train.num_envs divided by the workers is a good start)
#   DRONERL_BIND_HOST    address the learner binds (0.0.0.0: every interface of its node)
#   DRONERL_CONTROL_PORT, DRONERL_WEIGHTS_PORT, DRONERL_STATUS_PORT   fixed ports (5555-5557)
#   DRONERL_KEYS         directory from `dronerl keygen` holding learner.secret, learner.public,
#                        worker.secret, relay.secret, relay.public and allowed_keys (the worker's
#                        and the relay's public keys): turns CURVE security on (recommended)
#   DRONERL_RELAY        1 (default): a dronerl-relay per worker node; 0: workers subscribe to
#                        the learner's weights themselves
#   DRONERL_RELAY_PORT   the relay's port on each node's loopback (5560)
#   DRONERL_SET          extra "--set key=value" arguments for the learner, space separated
#   DRONERL_RESUME=1     resume the run directory's newest checkpoint
set -euo pipefail

BIN=${DRONERL_BIN:-$SLURM_SUBMIT_DIR/build/bin}
CONFIG=${DRONERL_CONFIG:-$SLURM_SUBMIT_DIR/configs/default.yaml}
RUN_DIR=${DRONERL_RUN_DIR:-$SLURM_SUBMIT_DIR/runs/slurm-$SLURM_JOB_ID}
BIND_HOST=${DRONERL_BIND_HOST:-0.0.0.0}
CONTROL_PORT=${DRONERL_CONTROL_PORT:-5555}
WEIGHTS_PORT=${DRONERL_WEIGHTS_PORT:-5556}
STATUS_PORT=${DRONERL_STATUS_PORT:-5557}
RELAY=${DRONERL_RELAY:-1}
RELAY_PORT=${DRONERL_RELAY_PORT:-5560}
NTASKS=${SLURM_NTASKS:-1}
NNODES=${SLURM_JOB_NUM_NODES:-1}
# The learner's host is the job's first node, named by Slurm itself; the batch script runs there.
NODES=$(scontrol show hostnames "$SLURM_JOB_NODELIST")
LEARNER_HOST=$(head -n 1 <<< "$NODES")
# The first entry of "8(x4)" or "8,4(x3)": what the job holds on the learner's node.
first_count() { local first=${1%%,*}; echo "${first%%(*}"; }
if [ "$NNODES" -gt 1 ]; then
  # The learner has its node to itself, with every CPU the job holds there (its update
  # threads); the workers fill the tasks of the other nodes.
  WORKER_NODES=$(tail -n +2 <<< "$NODES" | paste -sd, -)
  WORKERS=$((NTASKS - $(first_count "${SLURM_TASKS_PER_NODE:-1}")))
  LEARNER_CPUS=$(first_count "${SLURM_JOB_CPUS_PER_NODE:-1}")
else
  WORKER_NODES=$LEARNER_HOST
  WORKERS=$((NTASKS - 1))
  LEARNER_CPUS=${SLURM_CPUS_PER_TASK:-1}
fi
if [ "$WORKERS" -lt 1 ]; then
  echo "dronerl.sbatch: no task is left for a worker (job: $NTASKS tasks on $NNODES nodes)" >&2
  exit 2
fi
# Workers connect to the address Slurm itself reaches the learner's node at (NodeAddr; the
# node name where they are the same).
LEARNER_ADDR=$(scontrol show node "$LEARNER_HOST" | sed -n 's/.*NodeAddr=\([^ ]*\).*/\1/p')
LEARNER_ADDR=${LEARNER_ADDR:-$LEARNER_HOST}
mkdir -p "$RUN_DIR"
echo "dronerl.sbatch: job $SLURM_JOB_ID, learner on $LEARNER_HOST ($LEARNER_ADDR, $LEARNER_CPUS CPUs), $WORKERS workers on $WORKER_NODES, run dir $RUN_DIR"

learner_args=(--config "$CONFIG" --run-dir "$RUN_DIR"
  --set "cluster.bind_host=$BIND_HOST" --set "cluster.control_port=$CONTROL_PORT"
  --set "cluster.weights_port=$WEIGHTS_PORT" --set "cluster.status_port=$STATUS_PORT"
  --set "cluster.min_workers=$WORKERS")
worker_args=(--learner "tcp://$LEARNER_ADDR:$CONTROL_PORT")
[ -n "${DRONERL_ENVS:-}" ] && worker_args+=(--envs "$DRONERL_ENVS")
# The relay binds its node's loopback: only that node's workers reach it.
relay_args=(--learner-weights "tcp://$LEARNER_ADDR:$WEIGHTS_PORT" --bind-host 127.0.0.1
  --port "$RELAY_PORT")
[ "$RELAY" = 1 ] && worker_args+=(--weights-endpoint "tcp://127.0.0.1:$RELAY_PORT")
if [ -n "${DRONERL_KEYS:-}" ]; then
  learner_args+=(--set security.enabled=true
    --set "security.server_secret_key_file=$DRONERL_KEYS/learner.secret"
    --set "security.server_public_key_file=$DRONERL_KEYS/learner.public"
    --set "security.allowed_keys_file=$DRONERL_KEYS/allowed_keys")
  worker_args+=(--server-public-key "$DRONERL_KEYS/learner.public"
    --secret-key "$DRONERL_KEYS/worker.secret")
  if [ "$RELAY" = 1 ]; then
    for f in relay.secret relay.public; do
      [ -s "$DRONERL_KEYS/$f" ] || {
        echo "dronerl.sbatch: $DRONERL_KEYS/$f is missing: dronerl keygen --out $DRONERL_KEYS --name relay, and add relay.public to allowed_keys (or DRONERL_RELAY=0)" >&2
        exit 2
      }
    done
    # Towards the learner the relay is a client with its own key (on the learner's
    # allow-list); towards its workers a server with that key pair and the workers' list.
    relay_args+=(--server-public-key "$DRONERL_KEYS/learner.public"
      --secret-key "$DRONERL_KEYS/relay.secret"
      --relay-secret-key "$DRONERL_KEYS/relay.secret" --relay-public-key "$DRONERL_KEYS/relay.public"
      --allowed-keys "$DRONERL_KEYS/allowed_keys")
    worker_args+=(--weights-server-public-key "$DRONERL_KEYS/relay.public")
  fi
fi
[ "${DRONERL_RESUME:-0}" = 1 ] && learner_args+=(--resume)
# shellcheck disable=SC2206  # DRONERL_SET is a list of --set words on purpose
[ -n "${DRONERL_SET:-}" ] && learner_args+=(${DRONERL_SET})

# Each step takes exactly the CPUs of its tasks (--exact), so learner and workers never share.
srun --job-name=dronerl-learner --nodes=1 --ntasks=1 --ntasks-per-node=1 --cpus-per-task="$LEARNER_CPUS" \
  --nodelist="$LEARNER_HOST" --exact --kill-on-bad-exit=1 \
  "$BIN/dronerl-learner" "${learner_args[@]}" &
learner_pid=$!

# Workers need the learner listening; they reconnect with back-off anyway, so waiting for
# endpoints.json only keeps their logs quiet.
for _ in $(seq 600); do
  [ -s "$RUN_DIR/endpoints.json" ] && break
  kill -0 "$learner_pid" 2>/dev/null || break
  sleep 0.1
done
echo "dronerl.sbatch: learner endpoints $(cat "$RUN_DIR/endpoints.json" 2>/dev/null || echo '(none yet)')"

WORKER_NODE_COUNT=$(tr , '\n' <<< "$WORKER_NODES" | wc -l)
relays_pid=""
if [ "$RELAY" = 1 ]; then
  # One relay task per worker node. --overlap: it shares the CPUs of the workers' step (it
  # only copies one message per update), so it takes no worker's task. Each writes its log to
  # relay-NODE.log and its endpoint to relay-NODE.endpoint in the run directory (NODE: the
  # Slurm node name).
  rm -f "$RUN_DIR"/relay-*.endpoint  # stale ones name relays of an earlier job
  # shellcheck disable=SC2016  # the single-quoted script expands on each node
  srun --job-name=dronerl-relays --overlap --nodes="$WORKER_NODE_COUNT" --nodelist="$WORKER_NODES" \
    --ntasks="$WORKER_NODE_COUNT" --ntasks-per-node=1 --kill-on-bad-exit=0 bash -c \
    'exec "$1" "${@:3}" --endpoint-file "$2/relay-$SLURMD_NODENAME.endpoint" > "$2/relay-$SLURMD_NODENAME.log" 2>&1' \
    relay "$BIN/dronerl-relay" "$RUN_DIR" "${relay_args[@]}" &
  relays_pid=$!
  # Workers reconnect to a relay that is not up yet; waiting only keeps their start orderly.
  for _ in $(seq 300); do
    [ "$(find "$RUN_DIR" -maxdepth 1 -name 'relay-*.endpoint' | wc -l)" -ge "$WORKER_NODE_COUNT" ] && break
    kill -0 "$relays_pid" 2>/dev/null || break
    sleep 0.1
  done
  echo "dronerl.sbatch: relays (file:endpoint) $(cd "$RUN_DIR" && grep -H . relay-*.endpoint 2>/dev/null | xargs)"
fi

srun --job-name=dronerl-workers --nodes="$WORKER_NODE_COUNT" --nodelist="$WORKER_NODES" \
  --ntasks="$WORKERS" --exact --kill-on-bad-exit=0 \
  "$BIN/dronerl-worker" "${worker_args[@]}" &
workers_pid=$!

# A cancelled or timed-out job: pass the signal on, so the learner writes its checkpoint.
stop_all() {
  kill -TERM "$learner_pid" "$workers_pid" ${relays_pid:+"$relays_pid"} 2>/dev/null || true
}
trap stop_all TERM INT

# Stops a step (the workers, then the relays) with a plain SIGTERM to its own pids, sent on
# each worker node, and waits for its srun: stop_step NAME SRUN_PID, sets step_rc. Not through
# Slurm: srun answers a SIGTERM of its own by SIGKILLing its tasks ("forcing job termination",
# "task 0: Killed"), and scancel --signal=TERM makes slurmstepd mark the step cancelled with an
# error line even when every task exits 0. The pids come from the local slurmstepd: scontrol
# listpids.
stop_step() {
  local name=$1 pid=$2 step
  step=$(squeue -h -s -j "$SLURM_JOB_ID" -o '%i %j' | awk -v n="$name" '$2 == n { print $1 }')
  if [ -n "$step" ]; then
    # shellcheck disable=SC2016  # the single-quoted script expands on each worker node
    srun --job-name=dronerl-stop --overlap --nodes="$WORKER_NODE_COUNT" \
      --nodelist="$WORKER_NODES" --ntasks="$WORKER_NODE_COUNT" --ntasks-per-node=1 bash -c \
      'scontrol listpids "$1" "$SLURMD_NODENAME" | awk "NR > 1 { print \$1 }" | xargs -r kill -TERM' \
      stop "$step" || true
  fi
  # Should that not reach them (a node down), srun ends the step after 30 s (with SIGKILL).
  for _ in $(seq 300); do
    kill -0 "$pid" 2>/dev/null || break
    sleep 0.1
  done
  kill -TERM "$pid" 2>/dev/null || true
  step_rc=0
  wait "$pid" || step_rc=$?
}

# A trapped signal interrupts `wait`; keep waiting while the learner writes its checkpoint.
learner_rc=0
while :; do
  learner_rc=0
  wait "$learner_pid" || learner_rc=$?
  kill -0 "$learner_pid" 2>/dev/null || break
done
echo "dronerl.sbatch: learner exited with $learner_rc; stopping the workers (SIGTERM)"
stop_step dronerl-workers "$workers_pid"
echo "dronerl.sbatch: workers exited with $step_rc"
if [ -n "$relays_pid" ]; then
  stop_step dronerl-relays "$relays_pid"
  echo "dronerl.sbatch: relays exited with $step_rc"
fi
exit "$learner_rc"

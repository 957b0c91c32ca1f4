#!/usr/bin/env bash
# The Slurm launch, for real: starts a single-node Slurm cluster on this machine (munged,
# slurmctld, slurmd; tests/cluster/slurm_cluster.sh), submits deploy/slurm/dronerl.sbatch with
# configs/smoke.yaml and CURVE keys, asks the learner for its status while the job runs, and
# checks the job's exit code, state and checkpoint, and that the worker stopped at the end
# exited 0 with no error line from srun. The worker takes its weights from the node's
# dronerl-relay (the script's default), which must serve it and exit 0 too. Every daemon is stopped on any exit.
#   tests/cluster/slurm_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
SOURCE_DIR=$(cd "$1" && pwd)
BIN_DIR=$(cd "$2" && pwd)
HERE=$(dirname "$0")
source "$HERE/slurm_cluster.sh"
source "$HERE/test_helpers.sh"
slurm_cluster_can_run

TMP=$(mktemp -d /tmp/dronerl-slurm-test.XXXXXX)
chmod 755 "$TMP"
JOB_ID=""
cleanup() {
  local rc=$?
  trap "" INT TERM  # a second signal must not cut the clean-up short
  set +e            # nor a failing command
  [ -n "$JOB_ID" ] && slurm_cancel_and_wait "$JOB_ID"
  slurm_cluster_stop
  if [ "$rc" -ne 0 ]; then
    echo "--- slurm logs (test failed with $rc) ---"
    tail -n 30 "$TMP"/slurm/log/*.log 2>/dev/null || true
  fi
  rm -rf "$TMP"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

SLURM_REAPER_REMOVES=$TMP slurm_cluster_start "$TMP/slurm"

# The job's shared storage is $TMP/shared; the key directory holds the learner's key pair, one
# worker key pair, the relay's key pair and the allow-list naming the worker and the relay.
RUN_DIR=$TMP/shared/run
KEYS=$TMP/shared/keys
"$BIN_DIR/dronerl" keygen --out "$KEYS" --name learner > /dev/null
"$BIN_DIR/dronerl" keygen --out "$KEYS" --name worker > /dev/null
"$BIN_DIR/dronerl" keygen --out "$KEYS" --name relay > /dev/null
grep -hv '^#' "$KEYS/worker.public" "$KEYS/relay.public" > "$KEYS/allowed_keys"

CONFIG=$SOURCE_DIR/configs/smoke.yaml
# Learner + 1 worker: one task per CPU of a 2-CPU machine, with the script's --exact steps.
JOB_ID=$(DRONERL_BIN=$BIN_DIR DRONERL_CONFIG=$CONFIG \
  DRONERL_SET="--set train.total_env_steps=40000 --set train.max_wall_s=20" \
  DRONERL_RUN_DIR=$RUN_DIR DRONERL_KEYS=$KEYS DRONERL_ENVS=4 DRONERL_BIND_HOST=127.0.0.1 \
  DRONERL_CONTROL_PORT=$(free_port) DRONERL_WEIGHTS_PORT=$(free_port) \
  DRONERL_STATUS_PORT=$(free_port) DRONERL_RELAY_PORT=$(free_port) \
  sbatch --parsable --ntasks=2 --time=3 --chdir="$TMP/shared" -o "$TMP/shared/job.out" \
  "$SOURCE_DIR/deploy/slurm/dronerl.sbatch")
echo "submitted job $JOB_ID"

# While the job runs: ask the learner for its status (loopback status needs no key).
status_json=""
state=""
for _ in $(seq 900); do
  state=$(scontrol show job "$JOB_ID" -o | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
  case "$state" in PENDING | RUNNING | CONFIGURING | COMPLETING) ;; *) break ;; esac
  if [ "$state" = RUNNING ] && [ -s "$RUN_DIR/endpoints.json" ]; then
    if json=$(probe_status "$RUN_DIR" 500 2> /dev/null); then
      case "$json" in *'"iteration"'*) status_json=$json ;; esac
    fi
  fi
  sleep 0.1
done
JOB_ID_DONE=$JOB_ID
JOB_ID=""  # finished: nothing to cancel
job_line=$(scontrol show job "$JOB_ID_DONE" -o)
exit_code=$(sed -n 's/.* ExitCode=\([0-9:]*\).*/\1/p' <<< "$job_line")

echo "--- job output ($TMP/shared/job.out) ---"
cat "$TMP/shared/job.out"
echo "--- status seen during the run ---"
echo "$status_json"
echo "--- job: state $state, exit code $exit_code ---"

[ "$state" = COMPLETED ] || fail "job state is '$state', not COMPLETED"
[ "$exit_code" = "0:0" ] || fail "job exit code is '$exit_code', not 0:0"
[ -n "$status_json" ] || fail "the learner never answered status during the run"
grep -q '"policy_version"' <<< "$status_json" || fail "status lacks policy_version"
checkpoints=$(find "$RUN_DIR" -type f \( -name '*.ckpt' -o -name 'checkpoint*' \) | head -n 5)
[ -n "$checkpoints" ] || fail "no checkpoint in $RUN_DIR: $(ls -R "$RUN_DIR")"
echo "checkpoint: $checkpoints"
grep -q "learner exited with 0" "$TMP/shared/job.out" || fail "the batch script did not see the learner end cleanly"
grep -q "workers exited with 0" "$TMP/shared/job.out" || fail "the worker did not exit 0 on SIGTERM"
grep -q "relays exited with 0" "$TMP/shared/job.out" || fail "the relay did not exit 0 on SIGTERM"
grep -q "relay: 1 subscribers" "$RUN_DIR/relay-$SLURM_NODE.log" ||
  fail "the node's relay never served the worker: $(cat "$RUN_DIR/relay-$SLURM_NODE.log")"
bad=$(grep -iwE 'error|killed' "$TMP/shared/job.out" || true)
[ -z "$bad" ] || fail "the job's output has error or Killed lines: $bad"
echo "PASS: Slurm job $JOB_ID_DONE completed with exit code 0:0, status answered, checkpoint written, the worker's weights came through the node's relay"

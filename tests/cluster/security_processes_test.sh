#!/usr/bin/env bash
# CURVE security with real processes on loopback: a learner with security on, one worker with
# an allowed key, and four intruders (an unknown key, no key, the wrong learner public key, and
# the operator's client key posing as a worker). The allowed worker trains; no intruder ever
# joins, gets weights or adds a rollout; the refusals are counted in status. Status here needs
# a key too (allow_loopback_status: false): `dronerl status` with the operator's client key
# (security.client_keys_file) answers, without a key it does not.
#   tests/cluster/security_processes_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
SOURCE_DIR=$(cd "$1" && pwd)
BIN_DIR=$(cd "$2" && pwd)
HERE=$(cd "$(dirname "$0")" && pwd)
source "$HERE/test_helpers.sh"

TMP=$(mktemp -d /tmp/dronerl-security-test.XXXXXX)
PIDS=()
cleanup() {
  local rc=$?
  trap "" INT TERM  # a second signal must not cut the clean-up short
  set +e            # nor a failing command
  stop_pids "${PIDS[@]}"
  [ "$rc" -ne 0 ] && tail -n 20 "$TMP"/*.log
  rm -rf "$TMP"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

K=$TMP/keys
for name in learner worker operator intruder impostor; do
  "$BIN_DIR/dronerl" keygen --out "$K" --name "$name" > /dev/null
done
grep -hv '^#' "$K/worker.public" > "$K/allowed_keys"
grep -hv '^#' "$K/operator.public" > "$K/client_keys"
WORKER_KEY=$(grep -v '^#' "$K/worker.public")
INTRUDER_KEY=$(grep -v '^#' "$K/intruder.public")

CONFIG=$SOURCE_DIR/configs/smoke.yaml
"$BIN_DIR/dronerl-learner" --config "$CONFIG" --run-dir "$TMP/run" \
  --set train.max_wall_s=60 --set train.total_env_steps=100000000 \
  --set security.enabled=true --set "security.server_secret_key_file=$K/learner.secret" \
  --set "security.server_public_key_file=$K/learner.public" \
  --set "security.allowed_keys_file=$K/allowed_keys" --set "security.client_keys_file=$K/client_keys" \
  --set security.allow_loopback_status=false \
  > "$TMP/learner.log" 2>&1 &
PIDS+=($!)
wait_for_file "$TMP/run/endpoints.json" 10 || fail "the learner wrote no endpoints.json"
CONTROL=$(json_field "$TMP/run/endpoints.json" control)

worker() {  # name, then worker flags
  local name=$1
  shift
  "$BIN_DIR/dronerl-worker" --learner "$CONTROL" --envs 4 "$@" > "$TMP/$name.log" 2>&1 &
  PIDS+=($!)
}
worker allowed --server-public-key "$K/learner.public" --secret-key "$K/worker.secret"
worker allowed_eval --role eval --server-public-key "$K/learner.public" --secret-key "$K/worker.secret"
worker unknown_key --server-public-key "$K/learner.public" --secret-key "$K/intruder.secret"
worker no_key
worker wrong_server_key --server-public-key "$K/impostor.public" --secret-key "$K/worker.secret"
worker client_as_worker --server-public-key "$K/learner.public" --secret-key "$K/operator.secret"

# Wait until training is under way and every kind of refusal has been counted.
status=""
for _ in $(seq 100); do
  sleep 0.1
  status=$("$BIN_DIR/dronerl" status --run-dir "$TMP/run" --json --timeout-ms 500 \
    --server-public-key "$K/learner.public" --secret-key "$K/operator.secret" 2> /dev/null) || continue
  python3_json "$status" 'd["iteration"] >= 5 and d["security"]["refused_key"] >= 1 and d["security"]["refused_handshake"] >= 2' && break
done
echo "status: $status"
[ -n "$status" ] || fail "the learner never answered status"
python3_json "$status" 'd["security"]["enabled"] and d["security"]["status_access"] == "curve"' ||
  fail "status does not report security on with keyed status"
if "$BIN_DIR/dronerl" status --run-dir "$TMP/run" --json --timeout-ms 300 > /dev/null 2>&1; then
  fail "status answered a client without a key"
fi
python3_json "$status" 'd["iteration"] >= 5' || fail "the allowed worker did not train"
python3_json "$status" "sorted(w['key'] for w in d['workers']) == ['$WORKER_KEY'] * 2" ||
  fail "the workers in status are not exactly the allowed key"
python3_json "$status" "all(w['env_steps'] > 0 for w in d['workers'] if w['role'] != 'eval')" ||
  fail "the allowed worker's rollouts were not counted"
python3_json "$status" 'd["security"]["refused_key"] >= 1' || fail "the unknown key's refusal was not counted"
python3_json "$status" 'd["security"]["refused_handshake"] >= 2' ||
  fail "the no-key and wrong-server-key refusals were not counted"
grep -qF "refused key $INTRUDER_KEY" "$TMP/learner.log" || fail "the unknown key's refusal was not logged"
grep -q "hello from a client key" "$TMP/learner.log" || fail "the client key's hello was not refused"
python3_json "$status" 'd["security"]["client_keys"] == 1' || fail "status does not count the client key"
for name in unknown_key no_key wrong_server_key client_as_worker; do
  if grep -q "joined" "$TMP/$name.log"; then fail "intruder $name joined the learner"; fi
done
grep -q "joined" "$TMP/allowed.log" || fail "the allowed worker never joined"

# An evaluation job through the secured pool: with the operator's key it is flown; without a
# key the learner never hears the job.
"$BIN_DIR/dronerl" eval --agent astar --routes eval --count 3 --learner "$CONTROL" --timeout-s 60 \
  --json "$TMP/eval.json" --server-public-key "$K/learner.public" --secret-key "$K/operator.secret" \
  > "$TMP/eval.log" 2>&1 || { cat "$TMP/eval.log"; fail "eval --learner with an allowed key failed"; }
python3_json "$(cat "$TMP/eval.json")" 'd["routes"] == 3' || fail "the keyed evaluation did not fly 3 routes"
if "$BIN_DIR/dronerl" eval --agent astar --routes eval --count 3 --learner "$CONTROL" --timeout-s 2 \
  --json "$TMP/eval_nokey.json" > /dev/null 2>&1; then
  fail "eval --learner without a key was answered"
fi
echo "PASS: the allowed worker trains (key $WORKER_KEY); unknown key, no key, wrong learner key and a client key posing as a worker refused and counted; keyed status answers a client key, not a key-less client; eval --learner flies with a client key, not without"

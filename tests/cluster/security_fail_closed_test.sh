#!/usr/bin/env bash
# Security fails closed, with real processes on loopback: a learner whose ZAP handler fails
# (DRONERL_TEST_ZAP_FAIL_AFTER, as on an internal error) after admitting a first worker's two
# connections refuses the next worker, and exits with code 3 and a clear message. A secret key
# file readable by group is refused at start-up.
#   tests/cluster/security_fail_closed_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
SOURCE_DIR=$(cd "$1" && pwd)
BIN_DIR=$(cd "$2" && pwd)
HERE=$(cd "$(dirname "$0")" && pwd)
source "$HERE/test_helpers.sh"

TMP=$(mktemp -d /tmp/dronerl-fail-closed-test.XXXXXX)
PIDS=()
cleanup() {
  local rc=$?
  trap "" INT TERM
  set +e
  stop_pids "${PIDS[@]}"
  [ "$rc" -ne 0 ] && tail -n 20 "$TMP"/*.log
  rm -rf "$TMP"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

K=$TMP/keys
for name in learner worker; do "$BIN_DIR/dronerl" keygen --out "$K" --name "$name" > /dev/null; done
grep -hv '^#' "$K/worker.public" > "$K/allowed_keys"
learner_args=(--config "$SOURCE_DIR/configs/smoke.yaml" --run-dir "$TMP/run"
  --set train.max_wall_s=60 --set train.total_env_steps=100000000
  --set security.enabled=true --set "security.server_secret_key_file=$K/learner.secret"
  --set "security.allowed_keys_file=$K/allowed_keys")

# A group-readable secret: refused at start-up, naming the file.
chmod 640 "$K/learner.secret"
if "$BIN_DIR/dronerl-learner" "${learner_args[@]}" > "$TMP/refused.log" 2>&1; then
  fail "a learner started with a group-readable secret key"
fi
grep -q "learner.secret is readable or writable by group or others" "$TMP/refused.log" ||
  fail "the refusal does not name the secret file: $(cat "$TMP/refused.log")"
chmod 600 "$K/learner.secret"

DRONERL_TEST_ZAP_FAIL_AFTER=2 "$BIN_DIR/dronerl-learner" "${learner_args[@]}" \
  > "$TMP/learner.log" 2>&1 &
LEARNER=$!
PIDS+=($LEARNER)
wait_for_file "$TMP/run/endpoints.json" 10 || fail "the learner wrote no endpoints.json"
CONTROL=$(json_field "$TMP/run/endpoints.json" control)
worker() {
  "$BIN_DIR/dronerl-worker" --learner "$CONTROL" --envs 2 --server-public-key "$K/learner.public" \
    --secret-key "$K/worker.secret" > "$TMP/$1.log" 2>&1 &
  PIDS+=($!)
}
worker first
for _ in $(seq 100); do grep -q "joined" "$TMP/first.log" && break; sleep 0.1; done
grep -q "joined" "$TMP/first.log" || fail "the first worker never joined"
worker second
rc=""
for _ in $(seq 100); do
  if ! kill -0 "$LEARNER" 2> /dev/null; then
    set +e
    wait "$LEARNER"
    rc=$?
    set -e
    break
  fi
  sleep 0.1
done
[ -n "$rc" ] || fail "the learner did not exit after its ZAP handler stopped"
[ "$rc" -eq 3 ] || fail "the learner exited with $rc, not 3"
grep -q "ZAP handler stopped" "$TMP/learner.log" || fail "no clear message in the learner's log"
if grep -q "joined" "$TMP/second.log"; then fail "a worker joined after the ZAP handler stopped"; fi
echo "PASS: a group-readable secret is refused; after the ZAP handler stopped the next worker was refused and the learner exited 3"

#!/usr/bin/env bash
# Training across "hosts": the learner in one network namespace, a worker in each of two others
# (tests/cluster/netns_hosts.sh), talking CURVE over a bridge. One worker's link is cut: the
# learner drops it within the heartbeat time-out and keeps training with the other; the link
# comes back: the worker rejoins. Prints the status JSON seen at each stage.
#   tests/cluster/multihost_test.sh SOURCE_DIR BIN_DIR
set -euo pipefail
SOURCE_DIR=$(cd "$1" && pwd)
BIN_DIR=$(cd "$2" && pwd)
HERE=$(cd "$(dirname "$0")" && pwd)
source "$HERE/test_helpers.sh"
source "$HERE/netns_hosts.sh"
netns_hosts_can_run

TMP=$(mktemp -d /tmp/dronerl-multihost-test.XXXXXX)
PIDS=()
cleanup() {
  local rc=$?
  trap "" INT TERM  # a second signal must not cut the clean-up short
  set +e            # nor a failing command
  stop_pids "${PIDS[@]}"
  netns_hosts_down
  [ "$rc" -ne 0 ] && tail -n 15 "$TMP"/*.log
  rm -rf "$TMP"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
netns_hosts_up

HEARTBEAT_MS=200
LIVENESS=5
TIMEOUT_MS=$((HEARTBEAT_MS * LIVENESS))
K=$TMP/keys
for name in learner w1 w2; do "$BIN_DIR/dronerl" keygen --out "$K" --name "$name" > /dev/null; done
grep -hv '^#' "$K/w1.public" "$K/w2.public" > "$K/allowed_keys"

LEARNER_ADDR=${NETNS_ADDR[learner]}
CONFIG=$SOURCE_DIR/configs/smoke.yaml
# `ip netns exec` execs the program, so $! is the program's own pid.
ip netns exec "$(netns_name learner)" "$BIN_DIR/dronerl-learner" --config "$CONFIG" --run-dir "$TMP/run" \
  --set "cluster.bind_host=$LEARNER_ADDR" --set cluster.min_workers=2 \
  --set "cluster.heartbeat_interval_ms=$HEARTBEAT_MS" --set "cluster.heartbeat_liveness=$LIVENESS" \
  --set cluster.barrier_timeout_ms=500 \
  --set train.max_wall_s=90 --set train.total_env_steps=1000000000 \
  --set security.enabled=true --set "security.server_secret_key_file=$K/learner.secret" \
  --set "security.allowed_keys_file=$K/allowed_keys" > "$TMP/learner.log" 2>&1 &
PIDS+=($!)
wait_for_file "$TMP/run/endpoints.json" 10 || fail "the learner wrote no endpoints.json"
CONTROL=$(json_field "$TMP/run/endpoints.json" control)
echo "learner in namespace $(netns_name learner) at $CONTROL"
case "$CONTROL" in "tcp://$LEARNER_ADDR:"*) ;; *) fail "the learner is not bound to $LEARNER_ADDR" ;; esac

declare -A WORKER_PID
for host in w1 w2; do
  ip netns exec "$(netns_name "$host")" "$BIN_DIR/dronerl-worker" --learner "$CONTROL" --envs 4 \
    --server-public-key "$K/learner.public" --secret-key "$K/$host.secret" > "$TMP/$host.log" 2>&1 &
  PIDS+=($!)
  WORKER_PID[$host]=$!
done

# Status is key-less on the learner's loopback: ask from inside its namespace.
status() { netns_run learner "$PYTHON" "$HERE/status_probe.py" "$TMP/run" 1000; }
# Polls status until the Python condition $1 on it (d) holds, for up to $2 seconds.
await() {
  local deadline=$((SECONDS + $2))
  while [ $SECONDS -lt $deadline ]; do
    if s=$(status) && python3_json "$s" "$1"; then
      LAST_STATUS=$s
      return 0
    fi
    sleep 0.1
  done
  LAST_STATUS=${s:-}
  return 1
}
alive_pids='sorted(w["pid"] for w in d["workers"] if w["alive"])'
W1=${WORKER_PID[w1]}
W2=${WORKER_PID[w2]}

await "$alive_pids == sorted([$W1, $W2]) and d['iteration'] >= 10" 30 ||
  fail "both workers did not train together: $LAST_STATUS"
echo "--- status, both workers training across namespaces ---"
echo "$LAST_STATUS"

netns_link_down w1
cut_at=$(date +%s%N)
echo "cut the link of w1 (pid $W1)"
await "$alive_pids == [$W2]" 10 || fail "the learner did not drop w1 after its link was cut: $LAST_STATUS"
dropped_ms=$((($(date +%s%N) - cut_at) / 1000000))
echo "learner dropped w1 ${dropped_ms} ms after the cut (heartbeat time-out ${TIMEOUT_MS} ms)"
[ "$dropped_ms" -le $((TIMEOUT_MS + 3000)) ] || fail "dropping w1 took ${dropped_ms} ms"
iteration_at_drop=$(python3_json "$LAST_STATUS" 'print(d["iteration"]) or True' | tail -n1)
await "d['iteration'] >= $iteration_at_drop + 20 and $alive_pids == [$W2]" 15 ||
  fail "training did not go on with w2 alone: $LAST_STATUS"
echo "--- status, w1 cut off, training goes on with w2 ---"
echo "$LAST_STATUS"

netns_link_up w1
echo "restored the link of w1"
await "$alive_pids == sorted([$W1, $W2])" 30 || fail "w1 did not rejoin: $LAST_STATUS"
rejoined=$LAST_STATUS
await "all(w['env_steps'] > 0 for w in d['workers'] if w['alive'])" 15 ||
  fail "the rejoined w1 contributes no rollouts: $LAST_STATUS"
echo "--- status, w1 rejoined ---"
echo "$LAST_STATUS"
python3_json "$rejoined" 'd["security"]["refused"] == 0' || fail "an allowed worker was refused"
echo "PASS: trained across namespaces; w1 dropped ${dropped_ms} ms after its link was cut, training went on, w1 rejoined"

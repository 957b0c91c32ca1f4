#!/usr/bin/env bash
# ClusterContainersTest: the image of deploy/Dockerfile, built here with podman, runs the learner
# and two workers as containers on one podman network, each non-root (the image's uid 10001) on
# a read-only root file system with no capabilities, tini as PID 1. The learner has the
# ConfigMap's config (deploy/k8s/configmap.yaml: CURVE on, keyed status) and a named volume for
# its run directory; the CURVE keys are podman secrets. The test reads status through the
# learner's published status port with the operator's key, kills one worker container (training
# goes on with the other), stops the rest with SIGTERM (each must exit 0), and loads the newest
# checkpoint of the volume in the image (`dronerl eval` flies 5 routes with it).
# Skips (77) without DRONERL_SLOW_TESTS=1 or where podman cannot run.
#   tests/cluster/containers_test.sh SOURCE_DIR   (it runs only the image's programs: no build of the tree is needed)
set -euo pipefail
SOURCE_DIR=$(cd "$1" && pwd)
HERE=$(cd "$(dirname "$0")" && pwd)
source "$HERE/test_helpers.sh"
source "$HERE/container_helpers.sh"
container_test_preflight

P=dronerl-ct-$$  # this run's prefix for every podman object
TMP=$(mktemp -d /tmp/dronerl-containers-test.XXXXXX)
KEYS=$TMP/keys
cleanup() {
  local rc=$?
  trap "" INT TERM
  set +e
  if [ "$rc" -ne 0 ]; then
    for c in $(podman ps -a --format '{{.Names}}' --filter "name=^$P-"); do
      echo "--- logs of $c (exit $(exit_code "$c"))"
      podman logs "$c" 2>&1 | tail -n 15
    done
  fi
  podman rm -f -t 0 $(podman ps -a -q --filter "name=^$P-") > /dev/null 2>&1
  podman network rm -f "$P-net" > /dev/null 2>&1
  podman volume rm -f "$P-run" > /dev/null 2>&1
  for s in learner.secret learner.public allowed_keys worker.secret; do
    podman secret rm "$P-$s" > /dev/null 2>&1
  done
  rm -rf "$TMP"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

build_image
make_keys "$KEYS"
configmap_config "$TMP/config.yaml"
for s in learner.secret learner.public allowed_keys worker.secret; do
  podman secret create "$P-$s" "$KEYS/$s" > /dev/null
done
secret() { echo "$P-$1,type=mount,target=/etc/dronerl/keys/$1,uid=10001,gid=10001,mode=0400"; }
podman network create "$P-net" > /dev/null
podman volume create "$P-run" > /dev/null
HARDEN=(--read-only --cap-drop ALL --security-opt no-new-privileges --network "$P-net")

# The learner, reachable on the network as dronerl-learner (the Service's name in deploy/k8s),
# its status port published on the host's loopback only.
podman run -d --name "$P-learner" "${HARDEN[@]}" --network-alias dronerl-learner \
  -p 127.0.0.1::5557 -v "$P-run:/var/lib/dronerl/run" \
  -v "$TMP/config.yaml:/etc/dronerl/config.yaml:ro" \
  --secret "$(secret learner.secret)" --secret "$(secret learner.public)" \
  --secret "$(secret allowed_keys)" \
  "$IMAGE" dronerl-learner --config /etc/dronerl/config.yaml --run-dir /var/lib/dronerl/run \
  "${SMOKE_SETS[@]}" > /dev/null
for w in 1 2; do
  podman run -d --name "$P-worker-$w" "${HARDEN[@]}" \
    --secret "$(secret learner.public)" --secret "$(secret worker.secret)" \
    "$IMAGE" dronerl-worker --learner tcp://dronerl-learner:5555 \
    --server-public-key /etc/dronerl/keys/learner.public \
    --secret-key /etc/dronerl/keys/worker.secret > /dev/null
done
HOST_PORT=$(podman port "$P-learner" 5557/tcp | head -n 1)
STATUS_EP=tcp://$HOST_PORT
echo "learner status published at $STATUS_EP"
podman exec "$P-learner" id | grep -q 'uid=10001' || fail "the learner does not run as uid 10001"
if podman exec "$P-learner" touch /usr/local/bin/x 2> /dev/null; then fail "the root file system is writable"; fi
podman exec "$P-learner" cat /proc/1/comm | grep -qx tini || fail "PID 1 of the learner is not tini"

wait_status 'd["workers_alive"] == 2 and d["iteration"] >= 30' 120 ||
  fail "the learner and two workers did not train: $STATUS"
echo "two workers: $STATUS" | cut -c1-400
python3_json "$STATUS" 'd["security"]["enabled"] and d["security"]["status_access"] == "curve"' ||
  fail "status does not report CURVE on with keyed status"
before=$(python3_json_field "$STATUS" iteration)

# A worker container dies (SIGKILL): the learner drops it and trains on with the other.
podman kill --signal KILL "$P-worker-2" > /dev/null
wait_status "d['workers_alive'] == 1 and d['iteration'] >= $before + 30" 90 ||
  fail "training did not go on with one worker after the other was killed: $STATUS"
echo "one worker left: $STATUS" | cut -c1-400
steps_per_s=$(python3_json_field "$STATUS" steps_per_sec | cut -d. -f1)

# SIGTERM everything: the learner writes a final checkpoint; every container exits 0.
podman stop -t 30 "$P-learner" "$P-worker-1" > /dev/null
for c in "$P-learner" "$P-worker-1"; do
  code=$(exit_code "$c")
  [ "$code" = 0 ] || fail "$c exited $code on SIGTERM, not 0"
done
[ "$(exit_code "$P-worker-2")" = 137 ] || fail "the killed worker's exit code is not 137"
podman logs "$P-worker-1" 2>&1 | grep -q joined || fail "worker 1 never logged that it joined"

# The newest checkpoint on the volume loads: the greedy policy flies 5 evaluation routes.
newest=$(podman run --rm --read-only --network none -v "$P-run:/var/lib/dronerl/run:ro" "$IMAGE" \
  sh -c 'ls /var/lib/dronerl/run/checkpoints/checkpoint-*.pb | tail -n 1')
[ -n "$newest" ] || fail "no checkpoint on the run volume"
report=$(eval_checkpoint "$P-run" "$newest") || fail "the checkpoint $newest did not load"
python3_json "$report" 'd["routes"] == 5' || fail "the evaluation did not fly 5 routes: $report"
echo "PASS: learner + 2 worker containers trained (CURVE secrets, ConfigMap config, read-only," \
  "uid 10001, tini); status via $STATUS_EP; training went on after a worker was killed" \
  "(${steps_per_s} env steps/s with one worker); SIGTERM: every container exited 0;" \
  "$(basename "$newest") loads and flies 5 routes"

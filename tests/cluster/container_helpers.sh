# Shared by the container tests (containers_test.sh, kube_play_test.sh): the skip rules, the one
# image build, the ConfigMap's config, CURVE keys, status through a published port.
# Sourced after test_helpers.sh, with SOURCE_DIR set. They run only the image's programs.

skip() {
  echo "SKIP: $*"
  exit 77
}

# Skips (exit 77) with the reason where these tests cannot or should not run.
container_test_preflight() {
  [ "${DRONERL_SLOW_TESTS:-}" = "1" ] ||
    skip "container tests build the image (10-40 min on 2 cores); set DRONERL_SLOW_TESTS=1 to run them"
  [ "$(id -u)" -eq 0 ] || skip "rootful podman needs root"
  command -v podman > /dev/null || skip "no podman; deploy/install-deps.sh --containers installs it"
  command -v runc > /dev/null || skip "no runc; deploy/install-deps.sh --containers installs it"
  export CONTAINERS_CONF=$SOURCE_DIR/deploy/containers.conf
  podman info > /dev/null 2>&1 || skip "podman cannot run here: $(podman info 2>&1 | tail -n 1)"
  if ! podman image exists docker.io/library/debian:12; then
    command -v debootstrap > /dev/null ||
      skip "no base image and no debootstrap; deploy/install-deps.sh --containers installs it"
  fi
}

# Builds (or takes from podman's layer cache) the image of this tree: IMAGE.
IMAGE=localhost/dronerl:test
build_image() {
  local start=$SECONDS
  JOBS=${DRONERL_IMAGE_JOBS:-1} bash "$SOURCE_DIR/deploy/container-image.sh" "$IMAGE" ||
    fail "the image did not build"
  echo "image ready in $((SECONDS - start)) s"
}

# The config of deploy/k8s/configmap.yaml, written to $1.
configmap_config() {
  "$PYTHON" -c "import sys, yaml
docs = [d for d in yaml.safe_load_all(open(sys.argv[1])) if d and d['kind'] == 'ConfigMap']
open(sys.argv[2], 'w').write(docs[0]['data']['config.yaml'])" "$SOURCE_DIR/deploy/k8s/configmap.yaml" "$1"
}

# CURVE keys in $1, made by the image's `dronerl keygen`: the learner's pair, the worker
# pool's, the per-node relays', the operator's (status); allowed_keys (all but the learner's). (The tests use only the image's programs.)
make_keys() {
  local name
  mkdir -p "$1" && chown 10001:10001 "$1"
  for name in learner worker relay operator; do
    podman run --rm --read-only --network none -v "$1:/keys" "$IMAGE" \
      dronerl keygen --out /keys --name "$name" > /dev/null || fail "keygen $name"
  done
  grep -hv '^#' "$1/worker.public" "$1/relay.public" "$1/operator.public" > "$1/allowed_keys"
}

# Training of a few seconds' size on the ConfigMap's config (the smoke config's town and routes,
# 4 envs per worker), long enough that the test stops it, with a checkpoint every 20 iterations.
SMOKE_SETS=(--set train.num_envs=4 --set env.routes.train_routes=200 --set env.routes.eval_routes=50
  --set train.total_env_steps=1000000000 --set train.max_wall_s=900 --set train.log_every_s=1
  --set train.checkpoint_every_iters=20)

# Status JSON through the endpoint $1 (a port published on the host's loopback), asked with the
# operator's key by the image's `dronerl status` in a container on the host's network.
keyed_status() {
  podman run --rm --read-only --network host -v "$KEYS:/keys:ro" "$IMAGE" \
    dronerl status --learner "$1" --json --timeout-ms 1000 \
    --server-public-key /keys/learner.public --secret-key /keys/operator.secret 2> /dev/null
}

# Waits up to $2 s until the Python condition $1 holds for the status (bound to d) at $STATUS_EP;
# leaves the last status in $STATUS.
STATUS=""
wait_status() {
  local deadline=$((SECONDS + $2))
  while [ $SECONDS -lt $deadline ]; do
    STATUS=$(keyed_status "$STATUS_EP") && python3_json "$STATUS" "$1" && return 0
    sleep 1
  done
  return 1
}

# Exit code of container $1 once it has stopped.
exit_code() { podman inspect --format '{{.State.ExitCode}}' "$1"; }

# Loads checkpoint $2 of the run volume $1 in the image: the greedy policy flies 5 evaluation
# routes; prints the report's JSON.
eval_checkpoint() {
  podman run --rm --read-only --cap-drop ALL --security-opt no-new-privileges --network none \
    -v "$1:/var/lib/dronerl/run:ro" "$IMAGE" sh -c \
    "dronerl eval --agent policy --checkpoint '$2' --routes eval --count 5 --local \
       --json /tmp/eval.json > /tmp/eval.log 2>&1 || { cat /tmp/eval.log >&2; exit 1; }
     cat /tmp/eval.json"
}

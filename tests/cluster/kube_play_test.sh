#!/usr/bin/env bash
# ClusterKubePlayTest: `podman kube play` runs the manifests that `kubectl kustomize deploy/k8s`
# renders (offline), with only the image name (this tree's image, built here) and the worker
# replicas (2) changed, and the dronerl-keys Secret made as docs/operations.md says (`kubectl create
# secret generic ... --dry-run=client -o yaml`). The learner pod, the relay pod and both worker
# pods come up and train, the workers' weights coming through the relay: the learner's weights
# port has exactly one established connection (its pod's /proc/net/tcp), the relay's; then a
# second play of the worker Deployment adds a replica, which joins the running learner (kubectl
# scale's growth) and subscribes to the relay too (still one weights connection at the learner,
# the relay's log counts 3 subscribers); SIGTERM stops every pod, every container exits 0, and
# the newest checkpoint on the PersistentVolumeClaim's volume loads in the image.
#
# What podman 4.3's kube play cannot express, and how the test maps it (the manifests stay
# those of a real cluster):
# - The Service: kube play ignores Services. Its DNS name, dronerl-learner, is given to the
#   learner pod as a network alias (`--network NET:alias=dronerl-learner`), so the workers dial
#   tcp://dronerl-learner:5555 as in Kubernetes. Status is read by name through it too, from a
#   client container on the network (kube play 4.3 has no --publish; the manifests publish no
#   host port).
# - Secret volumes: kube play 4.3 writes a Secret's data into the pod's volume still
#   base64-encoded (and ignores items and defaultMode). The test plays the pods with
#   --start=false, decodes the files podman wrote, gives them Kubernetes' owner and mode
#   (root:fsGroup, 0440), then starts the pods.
# - Scaling: a second play of a Deployment fails on its pods' names, so the growth is the
#   same worker Deployment played again as dronerl-worker-scaled with the added replica.
# - The relay DaemonSet: kube play 4.3 plays no DaemonSet ("YAML document does not contain any
#   supported kube kind"), and this machine is one node, so the test plays it as a Deployment
#   of one replica (its pod spec unchanged but for the hostPort). The workers reach their
#   node's relay at the node's address (the downward API's status.hostIP at the relay's
#   hostPort 5560); here the relay pod gets the network alias dronerl-relay-node instead,
#   and the workers' tcp://$(NODE_IP):5560 becomes tcp://dronerl-relay-node:5560 (the NODE_IP
#   env var is dropped). So the test covers the relay's pod spec, keys and flags and the
#   workers' weights through it, not the hostPort nor the downward API.
# Skips (77) without DRONERL_SLOW_TESTS=1, where podman cannot run, or without kubectl.
#   tests/cluster/kube_play_test.sh SOURCE_DIR   (it runs only the image's programs: no build of the tree is needed)
set -euo pipefail
SOURCE_DIR=$(cd "$1" && pwd)
HERE=$(cd "$(dirname "$0")" && pwd)
source "$HERE/test_helpers.sh"
source "$HERE/container_helpers.sh"
container_test_preflight
command -v kubectl > /dev/null || skip "no kubectl to render deploy/k8s (kubectl kustomize)"

P=dronerl-kp-$$
NET=$P-net
TMP=$(mktemp -d /tmp/dronerl-kube-play-test.XXXXXX)
KEYS=$TMP/keys
PARTS=()  # the YAML files played, for kube down
cleanup() {
  local rc=$?
  trap "" INT TERM
  set +e
  if [ "$rc" -ne 0 ]; then
    for c in $(podman ps -a --format '{{.Names}}' --filter label=app.kubernetes.io/name=dronerl); do
      echo "--- logs of $c (exit $(exit_code "$c"))"
      podman logs "$c" 2>&1 | tail -n 15
    done
  fi
  for f in "${PARTS[@]}"; do podman kube down "$f" > /dev/null 2>&1; done
  podman volume rm -f dronerl-run dronerl-keys dronerl-config > /dev/null 2>&1
  podman secret rm dronerl-keys "$P-operator.secret" "$P-learner.public" > /dev/null 2>&1
  podman network rm -f "$NET" > /dev/null 2>&1
  rm -rf "$TMP"
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

# Leftovers of an earlier run of this test would collide with the manifests' fixed names.
if podman pod exists dronerl-learner-pod-0 || podman volume exists dronerl-run ||
  podman secret inspect dronerl-keys > /dev/null 2>&1; then
  echo "removing the dronerl pods, volumes and Secret left by an earlier run"
  podman pod rm -f $(podman pod ps -q --filter name=dronerl-) > /dev/null 2>&1 || true
  podman volume rm -f dronerl-run dronerl-keys dronerl-config > /dev/null 2>&1 || true
  podman secret rm dronerl-keys > /dev/null 2>&1 || true
fi

build_image
make_keys "$KEYS"
kubectl create secret generic dronerl-keys --dry-run=client -o yaml \
  --from-file=learner.secret="$KEYS/learner.secret" --from-file=learner.public="$KEYS/learner.public" \
  --from-file=worker.secret="$KEYS/worker.secret" --from-file=relay.secret="$KEYS/relay.secret" \
  --from-file=relay.public="$KEYS/relay.public" --from-file=allowed_keys="$KEYS/allowed_keys" \
  > "$TMP/secret.yaml"
kubectl kustomize "$SOURCE_DIR/deploy/k8s" > "$TMP/rendered.yaml" || fail "kubectl kustomize failed"

# The rendered manifests, split for the plays: the learner's part (ConfigMap, Service, PVC,
# learner Deployment, the Secret), the relay (its DaemonSet as a one-replica Deployment) and
# the workers' Deployment. Only image, replicas and the relay's address change (see above).
"$PYTHON" - "$TMP" "$IMAGE" << 'EOF'
import copy, sys, yaml
tmp, image = sys.argv[1], sys.argv[2]
docs = [d for d in yaml.safe_load_all(open(f"{tmp}/rendered.yaml")) if d]
secret = yaml.safe_load(open(f"{tmp}/secret.yaml"))
for d in docs:
    if d["kind"] in ("Deployment", "DaemonSet"):
        for c in d["spec"]["template"]["spec"]["containers"]:
            assert c["image"] == "dronerl:0.1.0", c["image"]
            c["image"] = image
worker = next(d for d in docs if d["kind"] == "Deployment" and d["metadata"]["name"] == "dronerl-worker")
relay = next(d for d in docs if d["kind"] == "DaemonSet" and d["metadata"]["name"] == "dronerl-relay")
learner_part = [d for d in docs if d is not worker and d is not relay] + [secret]
yaml.safe_dump_all(learner_part, open(f"{tmp}/learner-part.yaml", "w"))
# The DaemonSet on this one node: a Deployment of one replica, reached by its network alias.
relay["kind"] = "Deployment"
relay["spec"]["replicas"] = 1
relay["spec"].pop("updateStrategy", None)
for c in relay["spec"]["template"]["spec"]["containers"]:
    for port in c.get("ports", []):
        port.pop("hostPort", None)
yaml.safe_dump(relay, open(f"{tmp}/relay.yaml", "w"))
container = worker["spec"]["template"]["spec"]["containers"][0]
args = container["args"]
i = args.index("--weights-endpoint")
assert args[i + 1] == "tcp://$(NODE_IP):5560", args[i + 1]
args[i + 1] = "tcp://dronerl-relay-node:5560"
container["env"] = [e for e in container.get("env", []) if e["name"] != "NODE_IP"]
if not container["env"]:
    del container["env"]
worker["spec"]["replicas"] = 2
yaml.safe_dump(worker, open(f"{tmp}/workers.yaml", "w"))
scaled = copy.deepcopy(worker)
scaled["metadata"]["name"] = "dronerl-worker-scaled"
scaled["spec"]["replicas"] = 1
yaml.safe_dump(scaled, open(f"{tmp}/workers-scaled.yaml", "w"))
EOF

# podman 4.3 leaves a Secret's data base64-encoded in the pod's volume: decode what it wrote.
fix_secret_volume() {
  local dir f key
  dir=$(podman volume inspect dronerl-keys --format '{{.Mountpoint}}')
  for key in learner.secret learner.public worker.secret relay.secret relay.public allowed_keys; do
    f=$dir/$key
    [ -f "$f" ] || fail "the Secret's volume has no $key"
    if cmp -s "$f" "$KEYS/$key"; then continue; fi  # a podman that decodes
    [ "$(cat "$f")" = "$(base64 -w0 "$KEYS/$key")" ] || fail "the Secret's volume holds an unknown $key"
    base64 -d "$f" > "$f.new" && mv "$f.new" "$f"
  done
  # As Kubernetes makes a Secret volume's files with defaultMode 0440 and fsGroup 10001 (which
  # kube play 4.3 ignores): root:10001, 0440. The non-root pods read them through the group.
  chown 0:10001 "$dir"/* && chmod 0440 "$dir"/*
}
play() {  # YAML file, then kube play flags
  local file=$1
  shift
  PARTS+=("$file")
  podman kube play --start=false "$@" "$file" > "$TMP/play.log" 2>&1 ||
    { cat "$TMP/play.log"; fail "kube play $(basename "$file") failed"; }
  fix_secret_volume
  for pod in $(podman pod ps --format '{{.Name}}' --filter status=created); do
    podman pod start "$pod" > /dev/null
  done
}

podman network create "$NET" > /dev/null
play "$TMP/learner-part.yaml" --network "$NET:alias=dronerl-learner"
play "$TMP/relay.yaml" --network "$NET:alias=dronerl-relay-node"
play "$TMP/workers.yaml" --network "$NET"
podman pod ps --format '{{.Name}} {{.Status}}'

# Established TCP connections on the learner's weights port (5556 = 0x15B4), from its pod's
# own /proc/net/tcp: the relay's alone, however many workers train.
weights_peers() {
  { podman exec dronerl-learner-pod-0-learner cat /proc/net/tcp /proc/net/tcp6 2> /dev/null || true; } |
    awk '$2 ~ /:15B4$/ && $4 == "01"' | wc -l
}
relay_log() { podman logs dronerl-relay-pod-0-relay 2>&1; }

# Status by the Service's name from a client container on the network, with the operator's key.
podman secret create "$P-operator.secret" "$KEYS/operator.secret" > /dev/null
podman secret create "$P-learner.public" "$KEYS/learner.public" > /dev/null
keyed_status() {
  podman run --rm --read-only --network "$NET" \
    --secret "$P-operator.secret,type=mount,target=/keys/operator.secret,uid=10001,mode=0400" \
    --secret "$P-learner.public,type=mount,target=/keys/learner.public,uid=10001,mode=0400" \
    "$IMAGE" dronerl status --learner tcp://dronerl-learner:5557 --json --timeout-ms 1000 \
    --server-public-key /keys/learner.public --secret-key /keys/operator.secret 2> /dev/null
}
STATUS_EP=unused
wait_status 'd["workers_alive"] == 2 and d["iteration"] >= 30' 150 ||
  fail "the learner pod and two worker pods did not train: $STATUS"
echo "two worker pods: $STATUS" | cut -c1-400
peers=$(weights_peers)
[ "$peers" = 1 ] || fail "the learner's weights port has $peers connections, not the relay's one"
relay_log | grep -q "relay: 2 subscribers" || fail "the relay does not serve the two workers: $(relay_log | tail -n 5)"
before=$(python3_json_field "$STATUS" iteration)

# Growth: one more worker replica joins the running learner.
play "$TMP/workers-scaled.yaml" --network "$NET"
wait_status "d['workers_alive'] == 3 and d['iteration'] >= $before + 30 and all(w['env_steps'] > 0 for w in d['workers'] if w['alive'])" 120 ||
  fail "the added worker replica did not join the running learner: $STATUS"
echo "three worker pods: $STATUS" | cut -c1-400
peers=$(weights_peers)
[ "$peers" = 1 ] || fail "with three workers the learner's weights port has $peers connections, not the relay's one"
relay_log | grep -q "relay: 3 subscribers" || fail "the added worker does not take its weights from the relay: $(relay_log | tail -n 5)"
steps_per_s=$(python3_json_field "$STATUS" steps_per_sec | cut -d. -f1)

# SIGTERM to every pod (the learner writes its final checkpoint); every container exits 0.
pods=$(podman pod ps --format '{{.Name}}' --filter label=app.kubernetes.io/name=dronerl)
[ "$(echo "$pods" | wc -w)" -eq 5 ] || fail "expected 5 pods (learner, relay, 3 workers), found: $pods"
podman pod stop -t 30 $pods > /dev/null
for c in $(podman ps -a --format '{{.Names}}' --filter label=app.kubernetes.io/name=dronerl); do
  code=$(exit_code "$c")
  [ "$code" = 0 ] || fail "container $c exited $code on SIGTERM, not 0"
done
newest=$(podman run --rm --read-only --network none -v "dronerl-run:/var/lib/dronerl/run:ro" "$IMAGE" \
  sh -c 'ls /var/lib/dronerl/run/checkpoints/checkpoint-*.pb | tail -n 1')
[ -n "$newest" ] || fail "no checkpoint on the PersistentVolumeClaim's volume"
report=$(eval_checkpoint dronerl-run "$newest") || fail "the checkpoint $newest did not load"
python3_json "$report" 'd["routes"] == 5' || fail "the evaluation did not fly 5 routes: $report"
echo "PASS: kube play of the kustomize-rendered manifests: learner pod + relay pod + 2 worker pods trained" \
  "(Service name as a network alias), the weights through the relay (one connection at the learner);" \
  "a third worker replica joined the running learner and the relay" \
  "(${steps_per_s} env steps/s); SIGTERM: every container exited 0; $(basename "$newest") loads"

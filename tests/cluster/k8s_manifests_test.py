#!/usr/bin/env python3
"""Checks deploy/k8s/ and deploy/Dockerfile as far as a machine without Kubernetes or a
container engine can: every manifest parses, the Service, the containers and the config name
the same three ports, the worker dials the Service's control port, images agree, the config is
a valid dronerl config (checked by the real `dronerl config`), every key file the config names
is mounted from the Secret, and the programs' flags exist. The relay: a DaemonSet (one per
node) with a hostPort, dialing the Service's weights port, and every worker takes its weights
from its own node's relay (the downward API's status.hostIP at the relay's hostPort), with
CURVE keys on both of the relay's sides.

    k8s_manifests_test.py SOURCE_DIR BIN_DIR
"""
import os
import re
import subprocess
import sys
import tempfile

try:
    import yaml
except ImportError:
    print("SKIP: python3-yaml is not installed; deploy/install-deps.sh installs it")
    sys.exit(77)

SOURCE, BIN = sys.argv[1], sys.argv[2]
K8S = os.path.join(SOURCE, "deploy", "k8s")
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)


docs = {}
for name in sorted(os.listdir(K8S)):
    if name.endswith(".yaml"):
        with open(os.path.join(K8S, name)) as f:
            for doc in yaml.safe_load_all(f):
                if doc:
                    docs[(doc["kind"], doc.get("metadata", {}).get("name", name))] = doc

learner = docs[("Deployment", "dronerl-learner")]
worker = docs[("Deployment", "dronerl-worker")]
relay = docs.get(("DaemonSet", "dronerl-relay"))
service = docs[("Service", "dronerl-learner")]
config_map = docs[("ConfigMap", "dronerl-config")]
secret = docs[("Secret", "dronerl-keys")]
check(("PersistentVolumeClaim", "dronerl-run") in docs, "no PersistentVolumeClaim for the run dir")
kustomization = yaml.safe_load(open(os.path.join(K8S, "kustomization.yaml")))
check("secret.yaml" not in kustomization["resources"],
      "kustomization must not apply the placeholder Secret over the real one")
check(relay is not None, "no DaemonSet dronerl-relay (one weights relay per node)")
check("relay.yaml" in kustomization["resources"], "kustomization does not apply relay.yaml")
if relay is None:
    print("FAIL:\n  " + "\n  ".join(failures))
    sys.exit(1)

config = yaml.safe_load(config_map["data"]["config.yaml"])
cluster = config["cluster"]
ports = {"control": cluster["control_port"], "weights": cluster["weights_port"],
         "status": cluster["status_port"]}

# Ports: the config, the learner container and the Service agree.
learner_container = learner["spec"]["template"]["spec"]["containers"][0]
container_ports = {p["name"]: p["containerPort"] for p in learner_container["ports"]}
service_ports = {p["name"]: (p["port"], p["targetPort"]) for p in service["spec"]["ports"]}
zmq_container_ports = {k: v for k, v in container_ports.items() if k != "metrics"}
check(zmq_container_ports == ports, f"learner containerPorts {zmq_container_ports} != config {ports}")
# Prometheus's pod discovery scrapes the annotated port: the learner serves /metrics there, on
# an address other pods reach.
annotations = learner["spec"]["template"]["metadata"].get("annotations", {})
metrics_port = cluster.get("metrics_port", 0)
check(annotations.get("prometheus.io/scrape") == "true", "the learner pod is not annotated for scraping")
check(str(metrics_port) == annotations.get("prometheus.io/port") == str(container_ports.get("metrics")),
      f"metrics port: config {metrics_port}, annotation {annotations.get('prometheus.io/port')}, "
      f"containerPort {container_ports.get('metrics')} must agree")
check(cluster.get("metrics_bind_host") == "0.0.0.0",
      "cluster.metrics_bind_host must be 0.0.0.0 for the scraper's pod to reach /metrics")
for name, port in ports.items():
    check(service_ports.get(name) == (port, name),
          f"Service port {name} is {service_ports.get(name)}, want ({port}, '{name}')")
check(cluster["bind_host"] == "0.0.0.0", "the learner must bind 0.0.0.0 to be reachable in a pod")
check(service["spec"]["selector"] == learner["spec"]["selector"]["matchLabels"],
      "the Service does not select the learner's pods")
check(learner["spec"]["replicas"] == 1 and learner["spec"]["strategy"]["type"] == "Recreate",
      "exactly one learner, replaced not rolled")

# The worker dials the Service's control port and has the flags the worker program takes.
worker_container = worker["spec"]["template"]["spec"]["containers"][0]
worker_args = worker_container["args"]
learner_address = worker_args[worker_args.index("--learner") + 1]
check(learner_address == f"tcp://{service['metadata']['name']}:{ports['control']}",
      f"worker dials {learner_address}, not the Service's control port")
check(learner_container["image"] == worker_container["image"], "learner and worker images differ")
image_name = learner_container["image"].split(":")[0]
check(any(i["name"] == image_name for i in kustomization.get("images", [])),
      "kustomization does not pin the image")

# One relay per node, and each worker takes its weights from its own node's relay: the relay
# DaemonSet dials the Service's weights port and listens on a hostPort (its --port, on every
# address of the pod); the worker's --weights-endpoint is that port at the node's address, an
# env var from the downward API's status.hostIP that Kubernetes expands in args ($(VAR)).
def flag(args, name):
    return args[args.index(name) + 1] if name in args else None

relay_container = relay["spec"]["template"]["spec"]["containers"][0]
relay_args = relay_container["args"]
relay_port = flag(relay_args, "--port")
relay_ports = relay_container.get("ports", [])
check(relay_port is not None and any(str(p.get("hostPort")) == relay_port == str(p.get("containerPort"))
                                     for p in relay_ports),
      f"the relay's --port {relay_port} is not a hostPort of its container ({relay_ports})")
check(flag(relay_args, "--bind-host") == "0.0.0.0", "the relay must bind 0.0.0.0 for its hostPort")
check(flag(relay_args, "--learner-weights") == f"tcp://{service['metadata']['name']}:{ports['weights']}",
      f"the relay dials {flag(relay_args, '--learner-weights')}, not the Service's weights port")
check(relay["spec"]["selector"]["matchLabels"] == relay["spec"]["template"]["metadata"]["labels"],
      "the relay DaemonSet does not select its own pods")
check(relay["spec"]["selector"]["matchLabels"] != learner["spec"]["selector"]["matchLabels"],
      "the relay's pods must not match the learner's Service selector")
worker_env = {e["name"]: e for e in worker_container.get("env", [])}
endpoint = flag(worker_args, "--weights-endpoint") or ""
m = re.fullmatch(r"tcp://\$\((\w+)\):(\d+)", endpoint)
check(m is not None, f"the worker's --weights-endpoint {endpoint!r} is not tcp://$(VAR):PORT")
if m:
    field = worker_env.get(m.group(1), {}).get("valueFrom", {}).get("fieldRef", {}).get("fieldPath")
    check(field == "status.hostIP", f"the worker's {m.group(1)} is {field}, not the node's status.hostIP")
    check(m.group(2) == relay_port, f"the worker dials the relay's port {m.group(2)}, the relay has {relay_port}")
check(relay_container["image"] == learner_container["image"], "relay and learner images differ")

# Every key file the config names, and every file the worker names, is mounted from the Secret.
def mounted_files(pod_spec, container):
    files = {}
    volumes = {v["name"]: v for v in pod_spec["volumes"]}
    for mount in container["volumeMounts"]:
        volume = volumes[mount["name"]]
        if "secret" in volume:
            check(volume["secret"]["secretName"] == secret["metadata"]["name"], "wrong Secret")
            for item in volume["secret"]["items"]:
                check(item["key"] in secret["stringData"], f"Secret has no key {item['key']}")
                files[os.path.join(mount["mountPath"], item["path"])] = item["key"]
    return files

security = config["security"]
learner_files = mounted_files(learner["spec"]["template"]["spec"], learner_container)
for field in ("server_secret_key_file", "server_public_key_file", "allowed_keys_file"):
    check(security[field] in learner_files, f"security.{field} {security[field]} is not mounted")
worker_files = mounted_files(worker["spec"]["template"]["spec"], worker_container)
for name in ("--server-public-key", "--secret-key", "--weights-server-public-key"):
    path = flag(worker_args, name)
    check(path in worker_files, f"worker {name} {path} is not mounted")
check("learner.secret" not in worker_files.values(), "workers must never get the learner's secret")
# The relay: CURVE towards the learner (the learner's public key, its own secret key) and to
# its workers (its own key pair, the allow-list); the workers trust the relay's public key.
relay_files = mounted_files(relay["spec"]["template"]["spec"], relay_container)
relay_keys = {}
for name in ("--server-public-key", "--secret-key", "--relay-secret-key", "--relay-public-key",
             "--allowed-keys"):
    path = flag(relay_args, name)
    check(path in relay_files, f"relay {name} {path} is not mounted")
    relay_keys[name] = relay_files.get(path)
check(relay_keys["--server-public-key"] == "learner.public", "the relay must trust the learner's public key")
check(relay_keys["--secret-key"] == relay_keys["--relay-secret-key"] == "relay.secret" and
      relay_keys["--relay-public-key"] == "relay.public", f"the relay's key pair is not relay.*: {relay_keys}")
check(relay_keys["--allowed-keys"] == "allowed_keys", "the relay's allow-list is not the workers' allowed_keys")
check(worker_files.get(flag(worker_args, "--weights-server-public-key")) == relay_keys["--relay-public-key"],
      "the workers' --weights-server-public-key is not the relay's public key")
check("learner.secret" not in relay_files.values() and "worker.secret" not in relay_files.values(),
      "the relay must get neither the learner's nor the workers' secret key")

# The learner's --config is the ConfigMap's config.yaml where the ConfigMap is mounted.
learner_volumes = {v["name"]: v for v in learner["spec"]["template"]["spec"]["volumes"]}
config_files = set()
for mount in learner_container["volumeMounts"]:
    volume = learner_volumes[mount["name"]]
    if volume.get("configMap", {}).get("name") == config_map["metadata"]["name"]:
        config_files.add(mount["mountPath"] if mount.get("subPath") == "config.yaml"
                         else os.path.join(mount["mountPath"], "config.yaml"))
config_flag = re.search(r"--config (\S+)", " ".join(learner_container["command"] + learner_container["args"]))
check(config_flag is not None and config_flag.group(1) in config_files,
      f"the learner's --config is not the mounted ConfigMap's config.yaml ({config_files})")

# Non-root everywhere, and the same user as the image.
dockerfile = open(os.path.join(SOURCE, "deploy", "Dockerfile")).read()
check(len(re.findall(r"^FROM debian:12", dockerfile, re.M)) >= 2, "Dockerfile is not a multi-stage Debian 12 build")
user = re.search(r"^USER (\d+)", dockerfile, re.M)
check(user is not None and user.group(1) != "0", "the image must run as a non-root numeric USER")
for deployment in (learner, worker, relay):
    ctx = deployment["spec"]["template"]["spec"]["securityContext"]
    check(ctx.get("runAsNonRoot") is True and str(ctx.get("runAsUser")) == (user.group(1) if user else ""),
          f"{deployment['metadata']['name']} does not run as the image's non-root user")
dockerfile_lines = re.sub(r"\\\n", " ", dockerfile)  # continued lines joined
for program in ("dronerl-learner", "dronerl-worker", "dronerl-relay"):
    check(re.search(rf"^COPY .*/{program}\b", dockerfile_lines, re.M) is not None and
          re.search(rf"--target .*\b{program}\b", dockerfile_lines) is not None,
          f"the image does not build and contain {program}")
    check(any(program in " ".join(c["command"] + c["args"])
              for c in (learner_container, worker_container, relay_container)),
          f"no container runs {program}")
for port in list(ports.values()) + [metrics_port, int(relay_port or 0)]:
    check(re.search(rf"^EXPOSE .*\b{port}\b", dockerfile, re.M) is not None, f"image does not EXPOSE {port}")
# The image's build stage has every C++ library package the build needs (install-deps.sh's;
# and libjs-d3, which the learner embeds),
# and its runtime stage the runtime package of each shared library the programs link.
install_deps = open(os.path.join(SOURCE, "deploy", "install-deps.sh")).read()
packages = re.search(r"^packages=\((.*?)^\)", install_deps, re.M | re.S).group(1).split()
build_stage, runtime_stage = dockerfile.split("\nFROM debian:12-slim", 1)
for package in packages:
    if re.fullmatch(r"(lib\S+-dev|cppzmq-dev|protobuf-compiler|libjs-\S+)", package):
        check(re.search(rf"\b{re.escape(package)}\b", build_stage) is not None,
              f"the Dockerfile's build stage lacks {package} (deploy/install-deps.sh has it)")
programs = [os.path.join(BIN, p) for p in ("dronerl", "dronerl-learner", "dronerl-worker", "dronerl-relay")]
if all(os.access(p, os.X_OK) for p in programs):
    for program in programs:  # the libraries it names itself (NEEDED); apt brings their own
        needed = re.findall(r"\(NEEDED\).*\[(.+)\]",
                            subprocess.run(["readelf", "-d", program], capture_output=True, text=True).stdout)
        where = dict(re.findall(r"^\s*(\S+) => (/\S+)", subprocess.run(["ldd", program], capture_output=True,
                                                                       text=True).stdout, re.M))
        for lib in needed:
            owner = subprocess.run(["dpkg", "-S", os.path.realpath(where.get(lib, lib))],
                                   capture_output=True, text=True)
            package = owner.stdout.split(":")[0] if owner.returncode == 0 else None
            if package is None or package.startswith(("libc6", "libgcc-s", "libstdc++")):
                continue  # in every Debian image
            check(re.search(rf"\b{re.escape(package)}\b", runtime_stage) is not None,
                  f"the image's runtime stage lacks {package} ({lib}, needed by {os.path.basename(program)})")

# The ConfigMap's config is a valid dronerl config: the real validator says so (key files are
# only read at learner start-up, so their absence here is fine).
with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as f:
    f.write(config_map["data"]["config.yaml"])
result = subprocess.run([os.path.join(BIN, "dronerl"), "config", "--config", f.name],
                        capture_output=True, text=True)
os.unlink(f.name)
check(result.returncode == 0, f"dronerl config rejects the ConfigMap: {(result.stdout + result.stderr).strip()}")

# The flags the manifests pass exist in the programs (when they are built).
for program, container in (("dronerl-learner", learner_container), ("dronerl-worker", worker_container),
                           ("dronerl-relay", relay_container)):
    path = os.path.join(BIN, program)
    if not os.access(path, os.X_OK):
        print(f"note: {program} is not built; its flags are not checked")
        continue
    help_text = subprocess.run([path, "--help"], capture_output=True, text=True).stdout
    flags = set(re.findall(r"(?<![\w-])--[a-z][a-z-]+", " ".join(container["args"])))
    check(flags, f"no flags found for {program}")
    for flag in sorted(flags):
        check(flag in help_text, f"{program} has no flag {flag}")

if failures:
    print("FAIL:\n  " + "\n  ".join(failures))
    sys.exit(1)
print(f"PASS: {len(docs)} manifests parse; ports {ports}; worker dials {learner_address}, its weights "
      f"{endpoint} (its node's relay, a DaemonSet with hostPort {relay_port}); "
      f"image {learner_container['image']} runs as uid {user.group(1)}; config valid")

#!/usr/bin/env python3
"""A real Prometheus server (Debian's prometheus) scrapes a running learner's /metrics:
a learner and a worker train on the smoke config, Prometheus scrapes every second, and its
HTTP API is asked until dronerl_env_steps_total > 0 and the per-worker series exists. Then
garbage on the metrics port, and the learner still answers. Everything on 127.0.0.1.

    prometheus_scrape_test.py SOURCE_DIR BIN_DIR
"""
import json
import os
import shutil
import socket
import subprocess
import sys
import tempfile
import time
import urllib.parse
import urllib.request

src, bin_dir = sys.argv[1], sys.argv[2]
prometheus = shutil.which("prometheus")
if prometheus is None:
    print("FAIL: prometheus is not installed (deploy/install-deps.sh installs Debian's prometheus)")
    sys.exit(1)

scratch = tempfile.mkdtemp(prefix="dronerl-prom-")
procs = []


def start(args, log):
    p = subprocess.Popen(args, stdout=open(os.path.join(scratch, log), "w"), stderr=subprocess.STDOUT)
    procs.append(p)
    return p


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(what, timeout_s, probe):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        try:
            value = probe()
            if value:
                return value
        except (OSError, ValueError, KeyError):
            pass
        time.sleep(0.25)
    logs = {n: open(os.path.join(scratch, n)).read()[-1500:] for n in os.listdir(scratch) if n.endswith(".log")}
    raise AssertionError(f"timed out after {timeout_s} s waiting for {what}; logs: {logs}")


def get(url, timeout=2):
    with urllib.request.urlopen(url, timeout=timeout) as r:
        return r.read().decode()


def query(api, expr):
    answer = json.loads(get(f"{api}/api/v1/query?" + urllib.parse.urlencode({"query": expr})))
    assert answer["status"] == "success", answer
    return answer["data"]["result"]


try:
    run = os.path.join(scratch, "run")
    start([os.path.join(bin_dir, "dronerl-learner"), "--config", os.path.join(src, "configs/smoke.yaml"),
           "--run-dir", run, "--set", "train.total_env_steps=1000000000", "--set", "train.max_wall_s=90"],
          "learner.log")
    endpoints = wait_for("endpoints.json", 30, lambda: json.load(open(os.path.join(run, "endpoints.json"))))
    metrics = endpoints["metrics"]
    assert metrics.startswith("http://127.0.0.1:") and metrics.endswith("/metrics"), metrics
    text = get(metrics)
    assert "# TYPE dronerl_env_steps_total counter" in text, text
    print(f"ok: {metrics} answers ({len(text)} bytes)")
    start([os.path.join(bin_dir, "dronerl-worker"), "--learner", endpoints["control"], "--envs", "2"],
          "worker.log")

    target = metrics[len("http://"):-len("/metrics")]
    web = free_port()
    with open(os.path.join(scratch, "prometheus.yml"), "w") as f:
        f.write("global:\n  scrape_interval: 1s\n  scrape_timeout: 1s\n"
                "scrape_configs:\n  - job_name: dronerl-learner\n    metrics_path: /metrics\n"
                f"    static_configs:\n      - targets: ['{target}']\n")
    start([prometheus, f"--config.file={scratch}/prometheus.yml", f"--storage.tsdb.path={scratch}/tsdb",
           f"--web.listen-address=127.0.0.1:{web}"], "prometheus.log")
    api = f"http://127.0.0.1:{web}"

    def scraped():
        if procs[-1].poll() is not None:  # e.g. its port was taken meanwhile
            raise AssertionError("prometheus exited: " + open(os.path.join(scratch, "prometheus.log")).read()[-2000:])
        return query(api, "dronerl_env_steps_total > 0")

    steps = wait_for("dronerl_env_steps_total > 0 in Prometheus", 90,
                     scraped)
    print(f"ok: Prometheus has dronerl_env_steps_total = {steps[0]['value'][1]}")
    up = query(api, 'up{job="dronerl-learner"}')
    assert up and up[0]["value"][1] == "1", up
    workers = wait_for("the per-worker series", 30, lambda: query(api, "dronerl_worker_env_steps_total > 0"))
    assert workers[0]["metric"]["host"], workers
    phases = {r["metric"]["phase"] for r in query(api, "dronerl_iteration_seconds")}
    assert phases == {"wait", "collect", "update", "publish"}, phases
    rss = query(api, "dronerl_process_resident_memory_bytes")
    assert float(rss[0]["value"][1]) > 1e6, rss
    print(f"ok: up = 1, worker series {workers[0]['metric']}, phases {sorted(phases)}")

    # Garbage on the metrics port: the learner goes on training and serving.
    host, port = target.rsplit(":", 1)
    for junk in (b"\x00\xff" * 500, b"POST /metrics HTTP/1.1\r\nContent-Length: 99999999\r\n\r\n", b"GET /"):
        with socket.create_connection((host, int(port)), timeout=2) as s:
            s.sendall(junk)
    before = float(steps[0]["value"][1])
    wait_for("env steps to grow after garbage", 30,
             lambda: float(query(api, "dronerl_env_steps_total")[0]["value"][1]) > before)
    assert procs[0].poll() is None, "the learner died"
    print("ok: garbage on the metrics port changed nothing")
finally:
    for p in reversed(procs):
        p.kill()
        p.wait()
    if os.environ.get("KEEP_SCRATCH") is None:
        shutil.rmtree(scratch, ignore_errors=True)

#!/usr/bin/env python3
"""What the dashboard's requests cost training: one `dronerl train --workers N` run, in
alternating windows (default 20 s) with and without a client that does what the page does
(opened afresh at the window's start: GET /, its scripts, d3 and all of metrics.csv; then
every second /status.json and metrics.csv's new rows, ?from=BYTE). A window's env steps/s is
the difference of the learner's env_steps over it (status.json read at both ends, in both
kinds of window). Prints one JSON object: each window, the means, and on/off (the bar: >= 0.97).
A browser is left out on purpose: it would share the cores with training.

usage: tools/dashboard_load_bench.py [--config configs/default.yaml] [--workers 1]
       [--window-s 20] [--pairs 3] [--warmup-s 15] [--bin build/bin]"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request


def get(url, timeout=5.0):
    with urllib.request.urlopen(url, timeout=timeout) as r:
        return r.read(), r.headers


class PageLikeClient(threading.Thread):
    """Polls like the page until stopped; counts its requests and bytes."""

    def __init__(self, base, period_s=1.0):
        super().__init__(daemon=True)
        self.base, self.period_s = base, period_s
        self.stop = threading.Event()
        self.requests = self.bytes = self.errors = 0
        self.latencies_ms = []

    def fetch(self, path):
        try:
            started = time.monotonic()
            body, headers = get(self.base + path)
            self.latencies_ms.append(1000 * (time.monotonic() - started))
            self.requests += 1
            self.bytes += len(body)
            return headers
        except OSError:
            self.errors += 1
            return None

    def run(self):
        for asset in ("/", "/dashboard.css", "/d3.min.js", "/metrics_feed.js", "/line_chart.js",
                      "/status_view.js", "/dashboard.js", "/config.yaml"):
            self.fetch(asset)
        offset = 0
        while not self.stop.is_set():
            started = time.monotonic()
            self.fetch("/status.json")
            for _ in range(64):  # whole file on the first poll, then the new rows
                headers = self.fetch(f"/metrics.csv?from={offset}")
                if headers is None or headers.get("X-Next-Offset") is None:
                    break
                offset = int(headers["X-Next-Offset"])
                if offset >= int(headers["X-File-Size"]):
                    break
            self.stop.wait(max(0.0, self.period_s - (time.monotonic() - started)))


def env_steps(base):
    return json.loads(get(base + "/status.json")[0])["env_steps"]


def cpu_s(pid):
    """The process's user + system CPU seconds (/proc/PID/stat), all its threads."""
    with open(f"/proc/{pid}/stat") as f:
        fields = f.read().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def load_average():
    with open("/proc/loadavg") as f:
        return [float(x) for x in f.read().split()[:3]]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--config", default="configs/default.yaml")
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--window-s", type=float, default=20.0)
    ap.add_argument("--pairs", type=int, default=3)
    ap.add_argument("--warmup-s", type=float, default=15.0)
    ap.add_argument("--bin", default="build/bin")
    args = ap.parse_args()
    run_dir = tempfile.mkdtemp(prefix="dronerl-dashboard-load-")
    load_before = load_average()
    train = subprocess.Popen(
        [os.path.join(args.bin, "dronerl"), "train", "--config", args.config, "--workers",
         str(args.workers), "--run-dir", run_dir, "--set", "train.max_wall_s=100000",
         "--set", "train.total_env_steps=1000000000000"],
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 60
        base = None
        while base is None and time.monotonic() < deadline:
            try:
                with open(os.path.join(run_dir, "endpoints.json")) as f:
                    base = json.load(f)["metrics"].rsplit("/", 1)[0]
            except (OSError, ValueError, KeyError):
                time.sleep(0.2)
        if base is None:
            print(json.dumps({"error": "the learner wrote no endpoints.json"}))
            return 1
        while time.monotonic() < deadline:
            status = json.loads(get(base + "/status.json")[0])
            if status["state"] == "training" and status["env_steps"] > 0:
                break
            time.sleep(0.5)
        with open(os.path.join(run_dir, "lock")) as f:  # the learner holds it, its pid inside
            learner_pid = int(f.read().split()[0])
        time.sleep(args.warmup_s)
        windows = []
        for pair in range(args.pairs):
            # Alternate which kind goes first, so a drift over the run does not favour one.
            order = ("off", "on") if pair % 2 == 0 else ("on", "off")
            for kind in order:
                client = PageLikeClient(base) if kind == "on" else None
                start_steps, t0, cpu0 = env_steps(base), time.monotonic(), cpu_s(learner_pid)
                if client:
                    client.start()
                time.sleep(args.window_s)
                end_steps, t1, cpu1 = env_steps(base), time.monotonic(), cpu_s(learner_pid)
                if client:
                    client.stop.set()
                    client.join()
                window = {"kind": kind, "steps_per_sec": round((end_steps - start_steps) / (t1 - t0), 1),
                          "learner_cpu_s_per_s": round((cpu1 - cpu0) / (t1 - t0), 3)}
                if client:
                    lat = sorted(client.latencies_ms)
                    window.update(requests=client.requests, bytes=client.bytes, errors=client.errors,
                                  latency_ms_p50=round(lat[len(lat) // 2], 2),
                                  latency_ms_max=round(lat[-1], 2))
                windows.append(window)
        on = [w["steps_per_sec"] for w in windows if w["kind"] == "on"]
        off = [w["steps_per_sec"] for w in windows if w["kind"] == "off"]
        status = json.loads(get(base + "/status.json")[0])
        result = {
            "bench": "dashboard-load", "config": args.config, "workers": args.workers,
            "window_s": args.window_s, "windows": windows,
            "steps_per_sec_off": round(sum(off) / len(off), 1),
            "steps_per_sec_on": round(sum(on) / len(on), 1),
            "on_over_off": round(sum(on) / len(on) / (sum(off) / len(off)), 4),
            # Each pair's own ratio: on a shared machine the spread says how much is noise.
            "pair_ratios": [round(a["steps_per_sec"] / b["steps_per_sec"], 3) if a["kind"] == "on"
                            else round(b["steps_per_sec"] / a["steps_per_sec"], 3)
                            for a, b in zip(windows[0::2], windows[1::2])],
            "metrics_csv_bytes": os.path.getsize(os.path.join(run_dir, "metrics.csv")),
            "load_average_before": load_before, "load_average_after": load_average(),
            "cpus": os.cpu_count(), "build": status.get("build", ""),
        }
        print(json.dumps(result))
        return 0
    finally:
        train.terminate()
        try:
            train.wait(timeout=30)
        except subprocess.TimeoutExpired:
            train.kill()
            train.wait()
        shutil.rmtree(run_dir, ignore_errors=True)


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""`dronerl bench cluster` on 2 emulated hosts x 2 workers for 10 s (the smoke config with a
20 ms simulator step): the JSON has every documented key; four workers train at least 3x one
worker's rate (the simulator wait dominates, so about 4x); with the relay the learner's link
carries about one weights copy per host per iteration, not one per worker. Exits 77 where the
bench cannot make namespaces (it says why).
    tests/cluster/cluster_bench_test.py SOURCE_DIR BIN_DIR"""
import json
import subprocess
import sys

source, bin_dir = sys.argv[1], sys.argv[2]
command = [f"{bin_dir}/dronerl", "bench", "cluster", "--config", f"{source}/configs/smoke.yaml",
           "--hosts", "2", "--workers-per-host", "2", "--link-mbit", "1000", "--seconds", "10",
           "--warmup-s", "2", "--set", "env.sim_latency_ms=20", "--json"]
run = subprocess.run(command, capture_output=True, text=True, timeout=400)
sys.stderr.write(run.stderr[-3000:])
if run.returncode == 77:
    sys.exit(77)
assert run.returncode == 0, f"bench cluster exited {run.returncode}"
result = json.loads(run.stdout)
print(json.dumps(result, indent=1))
for key in ("hosts", "link_mbit", "relay", "straggler_factor", "broadcast_bytes",
            "single_worker_steps_per_sec", "by_workers"):
    assert key in result, f"no {key}"
assert result["hosts"] == 2 and result["relay"] is True
assert list(result["by_workers"]) == ["4"], result["by_workers"].keys()
point = result["by_workers"]["4"]
for key in ("steps_per_sec", "efficiency", "learner_egress_bytes_per_iteration",
            "learner_ingress_bytes_per_iteration", "iteration_us", "update_share",
            "stragglers_preempted", "rows_per_iteration", "rollout_spread_us_p50",
            "rollout_spread_us_p99"):
    assert key in point, f"no {key} at W=4"
single = result["single_worker_steps_per_sec"]
assert single > 0
assert point["steps_per_sec"] >= 3 * single, (point["steps_per_sec"], single)
assert abs(point["efficiency"] - point["steps_per_sec"] / (4 * single)) < 0.01
egress, copy = point["learner_egress_bytes_per_iteration"], result["broadcast_bytes"]
# Two relays subscribe: two copies and the acknowledgements of what the learner received.
assert 2 * copy <= egress <= 1.2 * 2 * copy, (egress, copy)
assert point["learner_ingress_bytes_per_iteration"] > 0
assert point["rows_per_iteration"] > 0
for part in ("waiting", "collect", "update", "publish"):
    assert point["iteration_us"][part] >= 0
print("cluster bench: OK")

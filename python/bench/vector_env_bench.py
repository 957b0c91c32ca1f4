#!/usr/bin/env python3
"""VectorEnv's throughput from Python against the C++ env bench's own, in one process on one
core, printed as one JSON object (a benchmark, not a test):

    PYTHONPATH=build/python python3 python/bench/vector_env_bench.py [--envs 32] [--seconds 4]

Python steps `--envs` drone envs with random actions (drawn beforehand, as a policy's would
arrive) through VectorEnv.step, timed in slices of 50 calls; between its rounds the C++ bench
(`dronerl bench env`, one DroneEnv, random actions) runs pinned to the same core. Rates are
median slices, which resist the other processes of a shared machine; the rounds alternate so
machine noise hits both alike.
"""

import argparse
import json
import os
import subprocess
import time

import numpy as np

import dronerl

BAR = 150_000


def python_round(envs, seconds, actions):
    envs.reset(seed=0)
    slice_calls, slices, total_steps, total_time = 50, [], 0, 0.0
    i, end = 0, time.perf_counter() + seconds
    while time.perf_counter() < end:
        t0 = time.perf_counter()
        for _ in range(slice_calls):
            envs.step(actions[i % len(actions)])
            i += 1
        dt = time.perf_counter() - t0
        slices.append(dt)
        total_steps += slice_calls * envs.num_envs
        total_time += dt
    return slice_calls * envs.num_envs / float(np.median(slices)), total_steps / total_time


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--envs", type=int, default=32)
    p.add_argument("--seconds", type=float, default=4.0, help="per round and side")
    p.add_argument("--rounds", type=int, default=2)
    p.add_argument("--config", default="configs/default.yaml")
    p.add_argument("--autoreset-mode", default="next_step")
    p.add_argument("--dronerl", default=os.path.join(dronerl._core.SOURCE_DIR, "build/bin/dronerl"),
                   help="the dronerl program, for the C++ bench")
    args = p.parse_args()
    config = args.config
    if not os.path.exists(config):
        config = os.path.join(dronerl._core.SOURCE_DIR, config)
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})  # one core; children inherit it
    envs = dronerl.VectorEnv(args.envs, config=config, autoreset_mode=args.autoreset_mode)
    actions = np.random.default_rng(0).integers(0, 6, size=(1024, args.envs))
    py_rates, py_wall, cpp_rates = [], [], []
    for _ in range(args.rounds):
        cpp = json.loads(subprocess.run([args.dronerl, "bench", "env", "--config", config, "--seconds",
                                         str(args.seconds), "--json"], check=True, capture_output=True,
                                        text=True).stdout.strip().splitlines()[-1])
        cpp_rates.append(cpp["steps_per_sec"])
        rate, wall = python_round(envs, args.seconds, actions)
        py_rates.append(rate)
        py_wall.append(wall)
    py, cpp = float(np.median(py_rates)), float(np.median(cpp_rates))
    print(json.dumps({
        "bench": "python_vector_env", "num_envs": args.envs, "autoreset_mode": args.autoreset_mode,
        "steps_per_sec": round(py), "steps_per_sec_wall": round(float(np.median(py_wall))),
        "cpp_env_steps_per_sec": round(cpp), "python_over_cpp": round(py / cpp, 3),
        "rounds": {"python": [round(r) for r in py_rates], "cpp": [round(r) for r in cpp_rates]},
        "bar_steps_per_sec": BAR, "bar_met": py >= BAR}))


if __name__ == "__main__":
    main()

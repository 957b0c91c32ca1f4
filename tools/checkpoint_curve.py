#!/usr/bin/env python3
"""Held-out success against env steps: flies every checkpoint of a training run.

  python3 tools/checkpoint_curve.py RUN_DIR [--towns A-B] [--count N] [--dronerl PATH]
                                    [--threads N]

For each RUN_DIR/checkpoints/checkpoint-*.pb (and best.pb), runs `dronerl eval --local` on
the default town's first N (1,000) evaluation routes and on the towns A-B (default the held-out
1000000-1000009), keeping each report in RUN_DIR/checkpoint_evals/ (a report already there
is reused, so an interrupted sweep resumes). The env steps of a checkpoint are its own (the
report's "checkpoint" counters), right for serial and distributed runs alike. Writes
RUN_DIR/checkpoint_curve.csv:
  checkpoint, iteration, env_steps, default_reached_pct, default_crash_obstacle_pct,
  towns_reached_pct, worst_town_reached_pct
and draws RUN_DIR/checkpoint_curve.png (tools/plots.py draws it too).
"""
import argparse
import csv
import glob
import json
import os
import re
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))


def fly(dronerl, checkpoint, out, threads, extra):
    """One `dronerl eval --local` report, or the one already at `out` (if it names its
    checkpoint's counters: reports of older builds do not, and are flown again)."""
    if os.path.exists(out):
        with open(out) as f:
            report = json.load(f)
        if "checkpoint" in report:
            return report
    cmd = [dronerl, "eval", "--local", "--agent", "policy", "--checkpoint", checkpoint,
           "--threads", str(threads), "--json", out] + extra
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    with open(out) as f:
        return json.load(f)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("run_dir")
    parser.add_argument("--towns", default="1000000-1000009")
    parser.add_argument("--count", type=int, default=1000, help="default-town eval routes")
    parser.add_argument("--dronerl", default=os.path.join(HERE, "..", "build", "bin", "dronerl"))
    parser.add_argument("--threads", type=int, default=0)
    a = parser.parse_args()
    if not os.path.isdir(os.path.join(a.run_dir, "checkpoints")):
        sys.exit(f"checkpoint_curve: {a.run_dir}/checkpoints does not exist")
    evals = os.path.join(a.run_dir, "checkpoint_evals")
    os.makedirs(evals, exist_ok=True)
    paths = sorted(glob.glob(os.path.join(a.run_dir, "checkpoints", "checkpoint-*.pb")))
    best = os.path.join(a.run_dir, "checkpoints", "best.pb")
    if os.path.exists(best):
        paths.append(best)
    rows = []
    for path in paths:
        name = os.path.basename(path)[:-3]
        match = re.search(r"(\d+)$", name)
        iteration = int(match.group(1)) if match else -1
        default = fly(a.dronerl, path, os.path.join(evals, f"{name}.default.json"), a.threads,
                      ["--routes", "eval", "--count", str(a.count)])
        towns = fly(a.dronerl, path, os.path.join(evals, f"{name}.towns.json"), a.threads,
                    ["--towns", a.towns])
        rows.append({
            "checkpoint": name,
            "iteration": iteration,
            "env_steps": default["checkpoint"]["env_steps"] if iteration >= 0 else "",
            "default_reached_pct": default["reached_pct"],
            "default_crash_obstacle_pct": default["crash_obstacle_pct"],
            "towns_reached_pct": towns["reached_pct"],
            "worst_town_reached_pct": towns["worst_town_reached_pct"],
        })
        print(f"checkpoint_curve: {name}: default {default['reached_pct']}%, towns "
              f"{towns['reached_pct']}% (worst {towns['worst_town_reached_pct']}%)", flush=True)
    out = os.path.join(a.run_dir, "checkpoint_curve.csv")
    with open(out, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0].keys()) if rows else ["checkpoint"])
        writer.writeheader()
        writer.writerows(rows)
    print(f"checkpoint_curve: {out}")
    sys.path.insert(0, HERE)
    import plots  # noqa: E402 (matplotlib only when drawing)
    print(f"checkpoint_curve: {plots.draw_checkpoint_curve(a.run_dir)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

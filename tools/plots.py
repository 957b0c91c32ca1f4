#!/usr/bin/env python3
"""Draws dronerl's pictures from the files its programs write into a run directory.

  python3 tools/plots.py RUN_DIR

Reads (each optional; a picture whose inputs are missing is skipped with a message):
  town.json                       `dronerl town --json`: obstacles, zones, limits
  metrics.csv                     training metrics (env_steps, wall_s, success_rate, mean_return)
  eval_<agent>.json               `dronerl eval --json` reports (agent, *_pct ...)
  eval_<agent>_traces.csv         flown paths of a few routes: route,t_s,x,y,z (then attitude and
                                  range readings, docs/evaluation.md; not drawn here)
  checkpoint_curve.csv            tools/checkpoint_curve.py: every checkpoint flown on the
                                  default town and on held-out towns
Writes map.png, learning_curve.png, outcomes.png and checkpoint_curve.png into RUN_DIR.

  python3 tools/plots.py --ablation CSV PNG

Draws an ablation's grouped bars from CSV rows of `suite, world` and the reached figures
`default_reached_pct`, `towns_reached_pct`, `worst_town_reached_pct` (an empty cell: not run),
e.g. docs/figures/worlds_ablation.csv.

  python3 tools/plots.py --scaling PNG JSON [JSON ...]

Draws env steps/s and efficiency against the number of workers W, one line per
`dronerl bench cluster --json` output (relay, link rate, straggler and --set in its label).
"""
import csv
import glob
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches as patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {"policy": "tab:blue", "astar": "tab:orange"}
OUTCOMES = [
    ("reached_pct", "reached", "tab:green"),
    ("crash_obstacle_pct", "crash: obstacle", "tab:red"),
    ("crash_floor_pct", "crash: floor", "tab:brown"),
    ("crash_drone_pct", "crash: drone", "tab:pink"),
    ("timeout_pct", "timeout", "tab:gray"),
    ("out_of_bounds_pct", "out of bounds", "tab:purple"),
]


def save(fig, path, name):
    """Lays out, writes and closes `fig`; returns `name`, the line main() prints."""
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return name


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def reports(run_dir):
    found = {}
    for path in sorted(glob.glob(os.path.join(run_dir, "eval_*.json"))):
        with open(path) as f:
            report = json.load(f)
        found[report.get("agent", os.path.basename(path))] = report
    return found


def draw_map(run_dir):
    town_path = os.path.join(run_dir, "town.json")
    if not os.path.exists(town_path):
        return "map.png skipped: no town.json"
    with open(town_path) as f:
        town = json.load(f)
    fig, ax = plt.subplots(figsize=(12, 8))
    lim = town["limits"]
    ax.set_xlim(lim["min"][0], lim["max"][0])
    ax.set_ylim(lim["min"][1], lim["max"][1])
    ceiling = lim["max"][2]
    for name, colour in (("start_zone", "tab:green"), ("finish_zone", "tab:blue")):
        z = town[name]
        ax.add_patch(patches.Rectangle((z["min"][0], z["min"][1]), z["max"][0] - z["min"][0],
                                       z["max"][1] - z["min"][1], color=colour, alpha=0.12,
                                       label=name.replace("_", " ")))
    for o in town["obstacle_list"]:
        (cx, cy, cz), (hx, hy, hz) = o["centre"], o["half_extents"]
        tall = cz + hz >= ceiling
        face = "black" if tall else "dimgray"
        if o["kind"] == "box":
            shape = patches.Rectangle((cx - hx, cy - hy), 2 * hx, 2 * hy, color=face, alpha=0.7)
        else:
            shape = patches.Circle((cx, cy), hx, color=face if o["kind"] == "cylinder"
                                   else "slategray", alpha=0.7)
        ax.add_patch(shape)
    for i, m in enumerate(town.get("moving_list", [])):
        draw_moving_obstacle(ax, m, first=i == 0)
    for agent in sorted(COLOURS):
        path = os.path.join(run_dir, f"eval_{agent}_traces.csv")
        if not os.path.exists(path):
            continue
        rows = read_csv(path)
        by_route = {}
        for r in rows:
            by_route.setdefault(r["route"], []).append((float(r["x"]), float(r["y"])))
        for i, (route, points) in enumerate(sorted(by_route.items())):
            xs, ys = zip(*points)
            ax.plot(xs, ys, color=COLOURS[agent], lw=1.4, alpha=0.9,
                    label=f"{agent} paths" if i == 0 else None)
            ax.plot(xs[0], ys[0], "o", color=COLOURS[agent], ms=3)
            ax.plot(xs[-1], ys[-1], "x", color=COLOURS[agent], ms=5)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m), towards the finish zone")
    ax.set_ylabel("y (m)")
    ax.set_title("The town from above (black: taller than the ceiling; dashed: a moving "
                 "obstacle's path) and flown paths")
    ax.legend(loc="upper right", fontsize=8)
    return save(fig, os.path.join(run_dir, "map.png"), "map.png")


def draw_moving_obstacle(ax, m, first):
    """A moving obstacle: its path (dashed), the ground it sweeps (light) and where it is at
    t = 0 (the shape, outlined)."""
    r = m["half_extents"][0]
    colour = "tab:red"
    label = "moving obstacle (t = 0), its path and swept ground" if first else None
    if m["path"] == "circle":
        (cx, cy), radius = m["circle_centre"], m["radius_m"]
        ax.add_patch(patches.Circle((cx, cy), radius, fill=False, ls="--", color=colour, lw=1))
        ax.add_patch(patches.Annulus((cx, cy), radius + r, min(2 * r, radius + r),
                                     color=colour, alpha=0.08))
    else:
        (x0, y0), (x1, y1) = m["from"], m["to"]
        ax.plot([x0, x1], [y0, y1], ls="--", color=colour, lw=1)
        length = max(((x1 - x0) ** 2 + (y1 - y0) ** 2) ** 0.5, 1e-9)
        nx, ny = -(y1 - y0) / length * r, (x1 - x0) / length * r  # r across the path
        ax.add_patch(patches.Polygon([(x0 + nx, y0 + ny), (x1 + nx, y1 + ny),
                                      (x1 - nx, y1 - ny), (x0 - nx, y0 - ny)],
                                     color=colour, alpha=0.08, lw=0))
        for x, y in ((x0, y0), (x1, y1)):
            ax.add_patch(patches.Circle((x, y), r, color=colour, alpha=0.08))
    cx, cy = m["centre"][0], m["centre"][1]
    ax.add_patch(patches.Circle((cx, cy), r, fill=False, color=colour, lw=1.5, label=label))


def draw_learning_curve(run_dir):
    path = os.path.join(run_dir, "metrics.csv")
    if not os.path.exists(path):
        return "learning_curve.png skipped: no metrics.csv"
    rows = [r for r in read_csv(path) if r.get("env_steps")]
    if not rows:
        return "learning_curve.png skipped: metrics.csv is empty"
    steps = [float(r["env_steps"]) for r in rows]
    wall = [float(r["wall_s"]) for r in rows]
    success = [100 * float(r["success_rate"]) for r in rows]
    ret = [float(r["mean_return"]) for r in rows]
    fig, axes = plt.subplots(2, 2, figsize=(12, 7), sharey="row")
    for col, (xs, label) in enumerate(((steps, "env steps"), (wall, "wall time (s)"))):
        axes[0][col].plot(xs, success, color="tab:green", label="training episodes")
        if "eval_success_rate" in rows[0]:
            pts = [(x, 100 * float(r["eval_success_rate"])) for x, r in zip(xs, rows)
                   if r["eval_success_rate"] not in ("", "nan")]
            if pts:
                axes[0][col].plot(*zip(*pts), "o-", color="tab:blue", label="greedy, training routes")
        axes[0][col].set_ylabel("success rate (%)")
        axes[0][col].axhline(62.5, ls="--", color="gray", lw=0.8, label="paper's A2C (62.5 %)")
        axes[0][col].legend(fontsize=8)
        axes[1][col].plot(xs, ret, color="tab:blue")
        axes[1][col].set_ylabel("mean episode return")
        axes[1][col].set_xlabel(label)
    fig.suptitle("A2C learning curve")
    return save(fig, os.path.join(run_dir, "learning_curve.png"), "learning_curve.png")


def draw_outcomes(run_dir):
    found = reports(run_dir)
    if not found:
        return "outcomes.png skipped: no eval_*.json"
    fig, ax = plt.subplots(figsize=(8, 2 + 0.8 * len(found)))
    agents = sorted(found)
    for row, agent in enumerate(agents):
        left = 0.0
        for key, label, colour in OUTCOMES:
            value = float(found[agent].get(key, 0.0))
            ax.barh(row, value, left=left, color=colour, label=label if row == 0 else None)
            if value >= 4:
                ax.text(left + value / 2, row, f"{value:.1f}", ha="center", va="center",
                        color="white", fontsize=8)
            left += value
    ax.set_yticks(range(len(agents)))
    ax.set_yticklabels([f"{a} ({found[a].get('routes', '?')} routes)" for a in agents])
    ax.set_xlim(0, 100)
    ax.set_xlabel("% of evaluation routes")
    ax.legend(ncol=3, fontsize=8, loc="upper center", bbox_to_anchor=(0.5, -0.35))
    ax.set_title("Outcome of every evaluation route")
    return save(fig, os.path.join(run_dir, "outcomes.png"), "outcomes.png")


def draw_checkpoint_curve(run_dir):
    path = os.path.join(run_dir, "checkpoint_curve.csv")
    if not os.path.exists(path):
        return "checkpoint_curve.png skipped: no checkpoint_curve.csv (tools/checkpoint_curve.py)"
    rows = [r for r in read_csv(path) if r.get("env_steps")]
    if not rows:
        return "checkpoint_curve.png skipped: no numbered checkpoint in checkpoint_curve.csv"
    steps = [float(r["env_steps"]) / 1e6 for r in rows]
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for key, label, colour in (
        ("default_reached_pct", "default town (seed 1), 1,000 eval routes", "tab:blue"),
        ("towns_reached_pct", "held-out towns, pooled", "tab:green"),
        ("worst_town_reached_pct", "held-out towns, worst", "tab:red"),
    ):
        ax.plot(steps, [float(r[key]) for r in rows], "o-", color=colour, label=label)
    ax.axhline(62.5, ls="--", color="gray", lw=0.8, label="paper's A2C (62.5 %)")
    ax.set_xlabel("env steps (millions)")
    ax.set_ylabel("reached target (%)")
    ax.set_ylim(0, 100)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower right")
    ax.set_title("A2C: success on towns it never trained on, by training checkpoint")
    return save(fig, os.path.join(run_dir, "checkpoint_curve.png"), "checkpoint_curve.png")


ABLATION_FIGURES = (
    ("default_reached_pct", "default town", "tab:blue"),
    ("towns_reached_pct", "held-out towns, pooled", "tab:green"),
    ("worst_town_reached_pct", "held-out towns, worst", "tab:red"),
)


def draw_ablation(csv_path, png_path):
    rows = read_csv(csv_path)
    if not rows:
        return f"{png_path} skipped: no rows in {csv_path}"
    width = 0.8 / len(ABLATION_FIGURES)
    fig, ax = plt.subplots(figsize=(max(6, 1.3 * len(rows)), 4.5))
    for k, (key, label, colour) in enumerate(ABLATION_FIGURES):
        xs = [i + (k - 1) * width for i, r in enumerate(rows) if r.get(key)]
        ys = [float(r[key]) for r in rows if r.get(key)]
        ax.bar(xs, ys, width, color=colour, label=label)
    for i, r in enumerate(rows):
        if not any(r.get(key) for key, _, _ in ABLATION_FIGURES):
            ax.text(i, 2, "not run", ha="center", fontsize=8, color="gray")
    ax.set_xticks(range(len(rows)))
    ax.set_xticklabels([f"{r['suite']}\n{r['world']}" for r in rows], fontsize=8)
    ax.axhline(62.5, ls="--", color="gray", lw=0.8, label="paper's A2C (62.5 %)")
    ax.set_ylim(0, 112)
    ax.set_ylabel("reached target (%)")
    ax.grid(axis="y", alpha=0.3)
    ax.legend(fontsize=8, loc="upper center", ncol=4)
    ax.set_title("A2C by sensor suite and world, same budget")
    return save(fig, png_path, png_path)


def scaling_label(result):
    label = f"relay {'on' if result['relay'] else 'off'}, {result['link_mbit']} Mbit/s"
    if result.get("straggler_factor", 1) != 1:
        label += f", straggler x{result['straggler_factor']:g}"
    extra = [s for s in result.get("sets", []) if "jitter" in s or "sync_fraction" in s]
    return label + "".join(f", {s.split('.', 1)[-1]}" for s in extra)


def draw_scaling(png_path, json_paths):
    fig, (rate, eff) = plt.subplots(1, 2, figsize=(11, 4.2))
    for path in json_paths:
        with open(path) as f:
            result = json.load(f)
        points = sorted((int(w), p) for w, p in result["by_workers"].items())
        ws = [1] + [w for w, _ in points]
        label = scaling_label(result)
        rate.plot(ws, [result["single_worker_steps_per_sec"]] + [p["steps_per_sec"] for _, p in points],
                  marker="o", label=label)
        eff.plot(ws, [1.0] + [p["efficiency"] for _, p in points], marker="o", label=label)
    ws_ideal = sorted({int(w) for path in json_paths for w in json.load(open(path))["by_workers"]})
    for ax, title, ylabel in ((rate, "training throughput", "env steps/s"),
                              (eff, "efficiency (steps/s over W x one worker)", "efficiency")):
        ax.set_xscale("log", base=2)
        ax.set_xticks([1] + ws_ideal)
        ax.set_xticklabels([str(w) for w in [1] + ws_ideal])
        ax.set_xlabel("workers W")
        ax.set_ylabel(ylabel)
        ax.set_title(title, fontsize=10)
        ax.grid(alpha=0.3)
    eff.axhline(0.9, ls="--", color="gray", lw=0.8, label="0.90 (the bar)")
    eff.set_ylim(0, 1.1)
    eff.legend(fontsize=7, loc="lower left")
    fig.suptitle("dronerl bench cluster: emulated hosts (namespaces, tbf links)", fontsize=10)
    return save(fig, png_path, png_path)


def main():
    if len(sys.argv) >= 4 and sys.argv[1] == "--scaling":
        print(f"plots: {draw_scaling(sys.argv[2], sys.argv[3:])}")
        return 0
    if len(sys.argv) == 4 and sys.argv[1] == "--ablation":
        print(f"plots: {draw_ablation(sys.argv[2], sys.argv[3])}")
        return 0
    if len(sys.argv) != 2 or not os.path.isdir(sys.argv[1]):
        print(__doc__.strip(), file=sys.stderr)
        return 2
    for draw in (draw_map, draw_learning_curve, draw_outcomes, draw_checkpoint_curve):
        print(f"plots: {draw(sys.argv[1])}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Why a policy crashes into obstacles: each obstacle crash of an evaluation, classified.

  python3 tools/crash_causes.py --routes ROUTES.csv --traces TRACES.csv --town TOWN.json
                                [--seen-m 5] [--window 10]

Reads what `dronerl eval ... --csv ROUTES.csv --json R.json --traces K` wrote (the per-route
outcomes and R_traces.csv, the flown paths of the first K routes) and the town it flew
(`dronerl town --config C --json`, the same config). For every traced route that ended in
crash_obstacle it finds the static obstacle nearest the last position and prints one JSON
object to stdout:
  crash_obstacle   the traced obstacle crashes;
  seen / unseen    whether the front sensor read under --seen-m at any of the last --window
                   decisions (10: one second at 10 Hz): "unseen" is a crash into what the
                   paper's front ray never showed, such as a side face or a corner the centre
                   ray passes while the 0.3 m sphere touches it;
  by_motion        the dominant axis of the last decision's motion (x+ is forward);
  by_face          the face of the obstacle's bounding box the drone is outside of most
                   (front: -x, back: +x, side: +-y, top, bottom), "corner" when two faces
                   are within 10 % of each other;
  by_kind          box, sphere, cylinder.
Moving obstacles (env.town.moving) are not in the town's static list: their crashes count
under the nearest static obstacle, so use the tool on static towns.
"""
import argparse
import collections
import csv
import json
import math
import sys


def surface_distance(obstacle, p):
    c, h = obstacle["centre"], obstacle["half_extents"]
    if obstacle["kind"] == "sphere":
        return math.dist(c, p) - h[0]
    if obstacle["kind"] == "cylinder":
        radial = math.hypot(p[0] - c[0], p[1] - c[1]) - h[0]
        return max(radial, abs(p[2] - c[2]) - h[2])
    return max(abs(p[i] - c[i]) - h[i] for i in range(3))


def face(obstacle, p):
    """The bounding-box face the point is furthest outside of, in half-extent units."""
    c, h = obstacle["centre"], obstacle["half_extents"]
    rel = [(p[i] - c[i]) / h[i] for i in range(3)]
    order = sorted(range(3), key=lambda i: -abs(rel[i]))
    if abs(rel[order[0]]) - abs(rel[order[1]]) < 0.1 * abs(rel[order[0]]):
        return "corner"
    axis = order[0]
    if axis == 0:
        return "front" if rel[0] < 0 else "back"
    if axis == 1:
        return "side"
    return "top" if rel[2] > 0 else "bottom"


def classify(routes_csv, traces_csv, town, seen_m, window):
    with open(routes_csv, newline="") as f:
        outcome = {int(r["route"]): r["outcome"] for r in csv.DictReader(f)}
    paths = collections.defaultdict(list)
    with open(traces_csv, newline="") as f:
        for r in csv.DictReader(f):
            paths[int(r["route"])].append(r)
    obstacles = town["obstacle_list"]
    summary = {"traced_routes": len(paths), "crash_obstacle": 0, "seen": 0, "unseen": 0,
               "by_motion": collections.Counter(), "by_face": collections.Counter(),
               "by_kind": collections.Counter()}
    for route, path in sorted(paths.items()):
        if outcome.get(route) != "crash_obstacle" or len(path) < 2 or not obstacles:
            continue
        summary["crash_obstacle"] += 1
        before, last = path[-2], path[-1]
        p = [float(last[k]) for k in "xyz"]
        motion = [p[i] - float(before[k]) for i, k in enumerate("xyz")]
        axis = max(range(3), key=lambda i: abs(motion[i]))
        summary["by_motion"]["xyz"[axis] + ("+" if motion[axis] >= 0 else "-")] += 1
        seen = any(float(r["range_front"]) < seen_m for r in path[-window:])
        summary["seen" if seen else "unseen"] += 1
        hit = min(obstacles, key=lambda o: surface_distance(o, p))
        summary["by_face"][face(hit, p)] += 1
        summary["by_kind"][hit["kind"]] += 1
    for key in ("by_motion", "by_face", "by_kind"):
        summary[key] = dict(summary[key].most_common())
    return summary


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--routes", required=True, help="dronerl eval --csv file")
    parser.add_argument("--traces", required=True, help="dronerl eval's *_traces.csv")
    parser.add_argument("--town", required=True, help="dronerl town --json file")
    parser.add_argument("--seen-m", type=float, default=5.0)
    parser.add_argument("--window", type=int, default=10, help="decisions before the crash")
    args = parser.parse_args()
    if args.window < 1:
        parser.error("--window must be at least 1")
    try:
        with open(args.town) as f:
            town = json.load(f)
        summary = classify(args.routes, args.traces, town, args.seen_m, args.window)
    except (OSError, KeyError, ValueError) as e:
        sys.exit(f"crash_causes: {e}")
    json.dump(summary, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()

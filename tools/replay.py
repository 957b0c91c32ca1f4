#!/usr/bin/env python3
"""Draws one route's flight as an animation: `dronerl replay` writes the scene and runs this.

    python3 tools/replay.py SCENE.json OUT.mp4|OUT.gif [--fps 25] [--max-frames 300]

SCENE.json (tools/replay_command.cc): the town (`dronerl town --json`'s object), the route's
start and target, the range sensors (names, body-frame directions, body_fixed, range_max_m)
and one entry per flight (agent, outcome, its trace CSV: route,t_s,x,y,z,roll,pitch,yaw,
range_NAME...). Each flight gets a column: the town from above and, below it, from the side
(the obstacles whose y extent overlaps the flown paths' y range, within 3 m). Frames are
evenly spaced in flight time, at most --max-frames of them (the last second of them holds the
end and its outcome), so a replay takes seconds to write whatever the flight's length. .mp4 is
written by ffmpeg (H.264, yuv420p: plays in browsers), .gif by pillow. Drawn with Agg: no
display needed.
"""
import argparse
import csv
import json
import math
import sys

import shutil
import subprocess

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import patches  # noqa: E402
from PIL import Image  # noqa: E402  (python3-pil: a dependency of python3-matplotlib)

OUTCOME_COLOURS = {"reached": "tab:green"}  # every other outcome is a failure: red
AGENT_COLOURS = {"policy": "tab:blue", "astar": "tab:orange"}
MOVING_COLOURS = [*AGENT_COLOURS.values(), "tab:red", "tab:green", "0.6", "black"]  # GIF palette


def read_trace(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise SystemExit(f"replay.py: {path} has no rows")
    return {key: [float(r[key]) for r in rows] for key in rows[0] if key != "route"}


def ray_direction(body, roll, pitch, body_fixed):
    """The sensor's world direction: R = Ry(pitch) * Rx(roll), as common/sim/range_sensor.cc."""
    if not body_fixed:
        return body
    x, y, z = body
    sr, cr, sp, cp = math.sin(roll), math.cos(roll), math.sin(pitch), math.cos(pitch)
    y, z = cr * y - sr * z, sr * y + cr * z
    return (cp * x + sp * z, y, -sp * x + cp * z)


def draw_town(ax_top, ax_side, scene, y_band):
    """The static picture: obstacles from above (all) and from the side (those in y_band)."""
    town = scene["town"]
    lim = town["limits"]
    ceiling = lim["max"][2]
    for zone, colour in (("start_zone", "tab:green"), ("finish_zone", "tab:purple")):
        (x0, y0, _), (x1, y1, _) = town[zone]["min"], town[zone]["max"]
        ax_top.add_patch(patches.Rectangle((x0, y0), x1 - x0, y1 - y0, color=colour, alpha=0.08))
    for o in town["obstacle_list"] + town.get("moving_list", []):
        (cx, cy, cz), (hx, hy, hz) = o["centre"], o["half_extents"]
        moving = "path" in o
        face = "tab:red" if moving else ("black" if cz + hz >= ceiling else "slategray")
        alpha = 0.35 if moving else 0.7
        if o["kind"] == "box":
            ax_top.add_patch(patches.Rectangle((cx - hx, cy - hy), 2 * hx, 2 * hy, color=face,
                                               alpha=alpha, lw=0))
        else:
            ax_top.add_patch(patches.Circle((cx, cy), hx, color=face, alpha=alpha, lw=0))
        if cy + hy >= y_band[0] and cy - hy <= y_band[1]:
            if o["kind"] == "sphere":
                shape = patches.Circle((cx, cz), hx, color=face, alpha=alpha, lw=0)
            else:
                shape = patches.Rectangle((cx - hx, cz - hz), 2 * hx, 2 * hz, color=face,
                                          alpha=alpha, lw=0)
            ax_side.add_patch(shape)
    start, target = scene["route"]["start"], scene["route"]["target"]
    radius = scene["target_radius_m"]
    for ax, (i, j) in ((ax_top, (0, 1)), (ax_side, (0, 2))):
        ax.plot(start[i], start[j], "o", color="tab:green", ms=6, zorder=5)
        ax.add_patch(patches.Circle((target[i], target[j]), radius, fill=False,
                                    color="tab:purple", lw=1.5, zorder=5))
        ax.plot(target[i], target[j], "*", color="tab:purple", ms=9, zorder=5)
    ax_top.set_xlim(lim["min"][0], lim["max"][0])
    ax_top.set_ylim(lim["min"][1], lim["max"][1])
    ax_side.set_xlim(lim["min"][0], lim["max"][0])
    ax_side.set_ylim(0, lim["max"][2])
    ax_side.axhline(ceiling, color="gray", lw=0.8, ls=":")
    ax_top.set_aspect("equal")
    ax_top.set_ylabel("y (m)")
    ax_side.set_xlabel("x (m)")
    ax_side.set_ylabel("z (m)")
    ax_side.set_title(f"from the side (obstacles at y {y_band[0]:.0f} to {y_band[1]:.0f} m)",
                      fontsize=8)


class FlightArtists:
    """One flight's moving parts in its two views: the path so far, the drone, its rays."""

    def __init__(self, ax_top, ax_side, flight, scene):
        self.flight, self.scene = flight, scene
        self.trace = read_trace(flight["trace"])
        self.sensors = scene["sensors"]
        colour = AGENT_COLOURS.get(flight["agent"], "tab:blue")
        self.views = []
        for ax, (i, j) in ((ax_top, ("x", "y")), (ax_side, ("x", "z"))):
            path, = ax.plot([], [], color=colour, lw=1.5, zorder=6)
            drone, = ax.plot([], [], "o", color=colour, ms=5, zorder=7)
            rays = [ax.plot([], [], color="tab:red", lw=1, alpha=0.8, zorder=6)[0]
                    for _ in self.sensors]
            self.views.append((i, j, path, drone, rays))
        self.title = ax_top.set_title(" ", fontsize=10)
        self.end_marker = [ax.plot([], [], "X", ms=11, zorder=8)[0] for ax in (ax_top, ax_side)]
        # What moves: drawn over the static picture each frame (animated: not in the picture).
        self.moving = [self.title] + self.end_marker
        for _, _, path, drone, rays in self.views:
            self.moving += [path, drone] + rays
        for artist in self.moving:
            artist.set_animated(True)

    def rows_until(self, t):
        """How many rows have t_s <= t (at least 1)."""
        times = self.trace["t_s"]
        lo, hi = 1, len(times)
        while lo < hi:  # the first index with times[index] > t
            mid = (lo + hi) // 2
            if times[mid] <= t:
                lo = mid + 1
            else:
                hi = mid
        return lo

    def draw(self, t, speed):
        tr, n = self.trace, self.rows_until(t)
        k = n - 1
        pos = {a: tr[a][k] for a in ("x", "y", "z")}
        for i, j, path, drone, rays in self.views:
            path.set_data(tr[i][:n], tr[j][:n])
            drone.set_data([pos[i]], [pos[j]])
            for sensor, ray in zip(self.sensors, rays):
                reading = tr["range_" + sensor["name"]][k]
                d = ray_direction(sensor["direction"], tr["roll"][k], tr["pitch"][k],
                                  self.scene["body_fixed"])
                end = {a: pos[a] + reading * d[c] for c, a in enumerate(("x", "y", "z"))}
                ray.set_data([pos[i], end[i]], [pos[j], end[j]])
                hit = reading < self.scene["range_max_m"] - 1e-6
                ray.set_color("tab:red" if hit else "0.6")
        label = self.flight["label"]
        done = n == len(tr["t_s"])
        if done:
            outcome = self.flight["outcome"]
            colour = OUTCOME_COLOURS.get(outcome, "tab:red")
            for (i, j, *_), marker in zip(self.views, self.end_marker):
                marker.set_data([pos[i]], [pos[j]])
                marker.set_color(colour)
            self.title.set_text(f"{label}: {outcome} at t = {tr['t_s'][-1]:.1f} s, "
                                f"path {self.flight['path_length_m']:.1f} m")
            self.title.set_color(colour)
        else:
            self.title.set_text(f"{label}: t = {tr['t_s'][k]:.1f} s (x{speed:.1f}), "
                                f"z {pos['z']:.1f} m, pitch {math.degrees(tr['pitch'][k]):.0f} deg, "
                                f"roll {math.degrees(tr['roll'][k]):.0f} deg")
            self.title.set_color("black")


class FrameSink:
    """RGBA frames -> OUT.mp4 (ffmpeg: H.264, yuv420p) or OUT.gif (pillow)."""

    def __init__(self, out, width, height, fps):
        self.out, self.size, self.fps = out, (width, height), fps
        self.gif = out.endswith(".gif")
        self.frames, self.ffmpeg = [], None

    def __enter__(self):
        if not self.gif:
            if shutil.which("ffmpeg") is None:
                raise SystemExit("replay.py: ffmpeg is not installed (apt-get install ffmpeg)")
            self.ffmpeg = subprocess.Popen(
                ["ffmpeg", "-v", "error", "-y", "-f", "rawvideo", "-pix_fmt", "rgba",
                 "-s", f"{self.size[0]}x{self.size[1]}", "-r", str(self.fps), "-i", "-",
                 "-c:v", "libx264", "-pix_fmt", "yuv420p", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2",
                 self.out], stdin=subprocess.PIPE)
        return self

    def add(self, rgba):
        if self.gif:  # one palette for every frame: the first frame's and what moves
            frame = Image.frombuffer("RGBA", self.size, bytes(rgba)).convert("RGB")
            if not self.frames:
                swatches = Image.new("RGB", (16 * len(MOVING_COLOURS), self.size[1]))
                for i, colour in enumerate(MOVING_COLOURS):
                    rgb = tuple(round(255 * c) for c in matplotlib.colors.to_rgb(colour))
                    swatches.paste(rgb, (16 * i, 0, 16 * (i + 1), self.size[1]))
                sample = Image.new("RGB", (self.size[0] + swatches.width, self.size[1]))
                sample.paste(frame, (0, 0))
                sample.paste(swatches, (self.size[0], 0))
                self.palette = sample.quantize(colors=64)
            self.frames.append(frame.quantize(palette=self.palette, dither=Image.Dither.NONE))
        else:
            self.ffmpeg.stdin.write(bytes(rgba))

    def __exit__(self, *exc):
        if self.gif:
            self.frames[0].save(self.out, save_all=True, append_images=self.frames[1:],
                                duration=round(1000 / self.fps), loop=0)
            return False
        self.ffmpeg.stdin.close()
        if self.ffmpeg.wait() != 0 and exc[0] is None:
            raise SystemExit(f"replay.py: ffmpeg failed writing {self.out}")
        return False


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("scene")
    ap.add_argument("out")
    ap.add_argument("--fps", type=int, default=25)
    ap.add_argument("--max-frames", type=int, default=300)
    args = ap.parse_args()
    with open(args.scene) as f:
        scene = json.load(f)
    flights = scene["flights"]
    n = len(flights)
    fig, axes = plt.subplots(2, n, figsize=(7 * n, 7.2), dpi=100, squeeze=False,
                             gridspec_kw={"height_ratios": [3, 1.2]})
    artists = []
    ys = [y for fl in flights for y in read_trace(fl["trace"])["y"]]
    y_band = (min(ys) - 3.0, max(ys) + 3.0)
    for c, flight in enumerate(flights):
        draw_town(axes[0][c], axes[1][c], scene, y_band)
    route = scene["route"]
    fig.suptitle(f"{route['set']} route {route['id']}", fontsize=11)
    for c, flight in enumerate(flights):
        artists.append(FlightArtists(axes[0][c], axes[1][c], flight, scene))
    fig.tight_layout()

    # Frames evenly spaced in flight time, then about a second holding the end.
    end_t = max(a.trace["t_s"][-1] for a in artists)
    rows = max(len(a.trace["t_s"]) for a in artists)
    hold = min(args.fps, args.max_frames // 4)
    moving = max(2, min(rows, args.max_frames - hold))
    times = [end_t * k / (moving - 1) for k in range(moving)] + [end_t] * hold
    speed = end_t / max(moving / args.fps, 1e-9)

    # The static picture is drawn once; each frame restores it and draws what moves on it.
    fig.canvas.draw()
    background = fig.canvas.copy_from_bbox(fig.bbox)
    width, height = fig.canvas.get_width_height()
    with FrameSink(args.out, width, height, args.fps) as sink:
        for t in times:
            fig.canvas.restore_region(background)
            for a in artists:
                a.draw(t, speed)
                for artist in a.moving:
                    fig.draw_artist(artist)
            sink.add(fig.canvas.buffer_rgba())
    print(f"replay.py: {args.out}: {len(times)} frames at {args.fps} fps "
          f"({len(times) / args.fps:.1f} s), flight {end_t:.1f} s, "
          f"{', '.join(f['label'] + ' ' + f['outcome'] for f in flights)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

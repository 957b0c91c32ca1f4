"""tools/checkpoint_curve.py on a real run: every checkpoint is flown on the default town and
on held-out towns, the CSV's env steps are each checkpoint's own (serial or distributed), and a
second sweep reuses the reports it kept."""
import csv
import os
import subprocess
import sys

from conftest import BIN_DIR, SMOKE, SOURCE_DIR

TOOL = os.path.join(SOURCE_DIR, "tools", "checkpoint_curve.py")


def train(run, mode, *sets):
    """A smoke run into `run` (mode: ["--serial"] or ["--workers", "N"]), checkpoints every 50
    iterations."""
    cmd = [os.path.join(BIN_DIR, "dronerl"), "train", *mode, "--config", SMOKE,
           "--run-dir", str(run), "--set", "train.checkpoint_every_iters=50",
           "--set", "train.keep_checkpoints=10"]
    for kv in sets:
        cmd += ["--set", kv]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   timeout=120)


def test_every_checkpoint_is_flown_and_a_second_sweep_reuses_the_reports(tmp_path):
    run = tmp_path / "run"
    train(run, ["--serial"], "train.total_env_steps=4000", "eval.every_iters=50",
          "eval.routes_during_training=5")
    numbered = sorted((run / "checkpoints").glob("checkpoint-*.pb"))
    assert len(numbered) >= 3
    cmd = [sys.executable, TOOL, str(run), "--towns", "1000000-1000001", "--count", "10",
           "--threads", "1", "--dronerl", os.path.join(BIN_DIR, "dronerl")]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, timeout=300)
    with open(run / "checkpoint_curve.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    assert [r["checkpoint"] for r in rows] == [p.stem for p in numbered] + ["best"]
    for r in rows[:-1]:
        # smoke.yaml: 4 envs x 5 steps per iteration
        assert int(r["env_steps"]) == int(r["iteration"]) * 4 * 5
        for key in ("default_reached_pct", "towns_reached_pct", "worst_town_reached_pct"):
            assert 0.0 <= float(r[key]) <= 100.0
        assert float(r["worst_town_reached_pct"]) <= float(r["towns_reached_pct"])
    assert rows[-1]["env_steps"] == ""
    assert (run / "checkpoint_curve.png").stat().st_size > 1000
    assert len(list((run / "checkpoint_evals").glob("*.json"))) == 2 * len(rows)
    kept = {p: p.stat().st_mtime_ns for p in (run / "checkpoint_evals").glob("*.json")}
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, timeout=300)
    with open(run / "checkpoint_curve.csv", newline="") as f:
        assert list(csv.DictReader(f)) == rows
    # the kept reports, not a new flight
    assert {p: p.stat().st_mtime_ns for p in (run / "checkpoint_evals").glob("*.json")} == kept


def test_a_distributed_runs_env_steps_are_its_checkpoints_own(tmp_path):
    # Two workers of 2 envs: 4 envs x 5 steps an iteration, where the run's config.yaml says
    # train.num_envs 2 (a worker's).
    run = tmp_path / "run"
    train(run, ["--workers", "2"], "train.num_envs=2", "train.total_env_steps=3000",
          "eval.every_iters=0")
    numbered = sorted((run / "checkpoints").glob("checkpoint-*.pb"))
    assert len(numbered) >= 2
    subprocess.run([sys.executable, TOOL, str(run), "--towns", "1000000-1000000", "--count", "5",
                    "--threads", "1", "--dronerl", os.path.join(BIN_DIR, "dronerl")],
                   check=True, stdout=subprocess.DEVNULL, timeout=300)
    with open(run / "checkpoint_curve.csv", newline="") as f:
        rows = [r for r in csv.DictReader(f) if r["checkpoint"] != "best"]
    assert len(rows) == len(numbered)
    for r in rows:
        assert int(r["env_steps"]) == int(r["iteration"]) * 2 * 2 * 5

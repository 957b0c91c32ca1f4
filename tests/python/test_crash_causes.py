"""tools/crash_causes.py on a real evaluation: a smoke policy's traced obstacle crashes are all
classified, each once in every breakdown, and bad input is a clear error."""
import csv
import json
import os
import subprocess
import sys

from conftest import BIN_DIR, SMOKE, SOURCE_DIR

TOOL = os.path.join(SOURCE_DIR, "tools", "crash_causes.py")
DRONERL = os.path.join(BIN_DIR, "dronerl")


def test_every_traced_obstacle_crash_is_classified_once(tmp_path):
    run = tmp_path / "run"
    subprocess.run([DRONERL, "train", "--serial", "--config", SMOKE, "--run-dir", str(run)],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=120)
    checkpoint = sorted((run / "checkpoints").glob("checkpoint-*.pb"))[-1]
    routes, report = tmp_path / "routes.csv", tmp_path / "eval.json"
    subprocess.run([DRONERL, "eval", "--agent", "policy", "--checkpoint", str(checkpoint),
                    "--routes", "eval", "--local",
                    "--csv", str(routes), "--json", str(report), "--traces", "40"],
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, timeout=120)
    town = tmp_path / "town.json"
    with open(town, "w") as f:
        subprocess.run([DRONERL, "town", "--config", SMOKE, "--json"], check=True, stdout=f,
                       timeout=60)
    out = subprocess.run([sys.executable, TOOL, "--routes", str(routes), "--traces",
                          str(tmp_path / "eval_traces.csv"), "--town", str(town)],
                         check=True, capture_output=True, text=True, timeout=60)
    summary = json.loads(out.stdout)
    with open(routes, newline="") as f:
        outcomes = [r["outcome"] for r in csv.DictReader(f)][:40]
    crashes = outcomes.count("crash_obstacle")
    assert crashes > 0, outcomes  # a 4,000-step policy still hits things
    assert summary["traced_routes"] == 40
    assert summary["crash_obstacle"] == crashes
    assert summary["seen"] + summary["unseen"] == crashes
    for key in ("by_motion", "by_face", "by_kind"):
        assert sum(summary[key].values()) == crashes, (key, summary)
    assert set(summary["by_kind"]) <= {"box", "sphere", "cylinder"}

    missing = subprocess.run([sys.executable, TOOL, "--routes", str(routes), "--traces",
                              str(tmp_path / "none.csv"), "--town", str(town)],
                             capture_output=True, text=True, timeout=60)
    assert missing.returncode != 0
    assert "crash_causes:" in missing.stderr and "none.csv" in missing.stderr

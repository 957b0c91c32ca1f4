"""tools/plots.py's map from a real `dronerl town --json`: the static town, and a town with
moving obstacles, whose paths it draws too."""
import json
import os
import subprocess
import sys

from conftest import BIN_DIR, SOURCE_DIR

PLOTS = os.path.join(SOURCE_DIR, "tools", "plots.py")


def town_json(run_dir, config):
    out = subprocess.run([os.path.join(BIN_DIR, "dronerl"), "town", "--json", "--config",
                          os.path.join(SOURCE_DIR, "configs", config)],
                         check=True, capture_output=True, text=True, timeout=60).stdout
    (run_dir / "town.json").write_text(out)
    return json.loads(out)


def draw(run_dir):
    out = subprocess.run([sys.executable, PLOTS, str(run_dir)], check=True, capture_output=True,
                         text=True, timeout=120).stdout
    assert "plots: map.png" in out
    return (run_dir / "map.png").stat().st_size


def test_draws_the_static_town(tmp_path):
    town = town_json(tmp_path, "default.yaml")
    assert town["moving_list"] == []
    assert draw(tmp_path) > 10000


def test_draws_moving_obstacles_and_their_paths(tmp_path):
    static_dir, moving_dir = tmp_path / "static", tmp_path / "moving"
    static_dir.mkdir()
    moving_dir.mkdir()
    town_json(static_dir, "default.yaml")
    town = town_json(moving_dir, "moving.yaml")
    paths = {m["path"] for m in town["moving_list"]}
    assert len(town["moving_list"]) == 8 and paths == {"segment", "circle"}
    # The same static town with more drawn on it: a larger picture.
    assert draw(moving_dir) > draw(static_dir)

"""tools/plots.py --ablation: grouped bars from an ablation CSV, cells left empty where a run
was not made; a CSV without rows draws nothing and says so."""
import os
import subprocess
import sys

from conftest import SOURCE_DIR

PLOTS = os.path.join(SOURCE_DIR, "tools", "plots.py")
HEADER = "suite,world,default_reached_pct,towns_reached_pct,worst_town_reached_pct\n"


def test_draws_the_bars_and_marks_runs_not_made(tmp_path):
    table = tmp_path / "ablation.csv"
    table.write_text(HEADER + "2 sensors,static,73.3,68.1,56.6\n"
                     "depth grid,moving,,,\n"
                     "5 sensors,windy,71.4,72.51,60.3\n")
    png = tmp_path / "ablation.png"
    out = subprocess.run([sys.executable, PLOTS, "--ablation", str(table), str(png)],
                         check=True, capture_output=True, text=True, timeout=120).stdout
    assert str(png) in out
    assert png.stat().st_size > 1000


def test_an_empty_table_draws_nothing(tmp_path):
    table = tmp_path / "empty.csv"
    table.write_text(HEADER)
    png = tmp_path / "none.png"
    out = subprocess.run([sys.executable, PLOTS, "--ablation", str(table), str(png)],
                         check=True, capture_output=True, text=True, timeout=120).stdout
    assert "skipped" in out
    assert not png.exists()

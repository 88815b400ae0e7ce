"""examples/lecture_tour.py runs to its end (so that it cannot rot): without
matplotlib it draws nothing and says so; with it, it writes its PNG."""

import subprocess
import sys

import pytest

from conftest import ROOT

SCRIPT = ROOT / "examples" / "lecture_tour.py"

# runs the script as `python SCRIPT --plot PATH`, matplotlib hidden when asked
RUNNER = """
import runpy, sys
script, png, hide = sys.argv[1:4]
if hide == "1":
    sys.modules["matplotlib"] = None
sys.argv = [script, "--plot", png]
runpy.run_path(script, run_name="__main__")
"""


def tour(png, hide_matplotlib):
    r = subprocess.run(
        [sys.executable, "-c", RUNNER, str(SCRIPT), str(png), "1" if hide_matplotlib else "0"],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert r.returncode == 0, r.stderr
    return r.stdout


def test_the_tour_runs_without_matplotlib(tmp_path):
    png = tmp_path / "tour.png"
    out = tour(png, hide_matplotlib=True)
    assert "growth vector [2, 3, 4]" in out
    assert "status reached" in out
    assert "a batch of 200 runs" in out
    assert "matplotlib not installed: no picture" in out
    assert not png.exists()


def test_the_tour_draws_with_matplotlib(tmp_path):
    pytest.importorskip("matplotlib")
    png = tmp_path / "tour.png"
    out = tour(png, hide_matplotlib=False)
    assert f"picture written to {png}" in out
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

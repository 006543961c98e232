"""The calibration report: its rows, its tolerances, and the command, on a tiny run."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from cobot_drake.study.calibration import calibrate
from cobot_drake.stats import wilson_interval as wilson
from cobot_drake.scenario import ScenarioConfig
from tests.conftest import run_cli

REPO = Path(__file__).resolve().parents[2]


def test_wilson_interval_by_hand():
    low, high = wilson(17, 20)
    assert low == pytest.approx(0.640, abs=1e-3) and high == pytest.approx(0.948, abs=1e-3)
    assert wilson(0, 10)[0] == 0.0 and wilson(10, 10)[1] == 1.0


def test_a_tiny_calibration_report(tmp_path):
    report = calibrate(ScenarioConfig(reactions="logged"), scenarios=1, out=tmp_path, jobs=1)
    rows = report["rows"]
    names = [r["name"] for r in rows]
    assert "alone: success, tasks 1-10" in names and "alone: grasp attempts per task" in names
    assert any(n.startswith("reactive: take-overs refused, begun at") for n in names)
    assert any(n.startswith("proactive: take-overs refused, her state") for n in names)
    assert any(n.startswith("step duration: TaskHuman / idle") for n in names)
    for prefix in ("world: her first grasp attempt", "world: first take-overs during her grasp",
                   "world: gap to her next step, first quartile", "world: she tries again after a refusal",
                   "world: stop gesture after the take-over", "world: her type tired"):
        assert any(n.startswith(prefix) for n in names), prefix
    assert report["world_total"] == sum(n.startswith("world:") for n in names) and report["older_total"] == 54
    for r in rows:
        assert set(r) >= {"name", "ours", "authors", "tolerance", "pass"}
        assert r["pass"] == (r["ours"] is not None and r["low"] - 1e-12 <= r["ours"] <= r["high"] + 1e-12)
    step = next(r for r in rows if r["name"] == "step duration: TaskHuman / idle")
    assert step["pass"]  # the calibrated first look: drawn around 4.1 s, within the logged 3.1-5.6 s
    saved = json.loads((tmp_path / "calibration.json").read_text())
    assert saved["passed"] == sum(r["pass"] for r in rows) and saved["reactions"] == "logged"
    assert saved["provenance"]["inputs"]["models/human_tired.yaml"]  # what produced it
    assert "at commit" in (tmp_path / "calibration.md").read_text()
    md = (tmp_path / "calibration.md").read_text()
    assert "| row | ours | authors | accepted range | tolerance | n (ours) | pass |" in md


def test_the_calibrate_command(calibrated):
    out, proc = calibrated
    assert proc.returncode == 0, proc.stderr
    assert "rows pass" in proc.stdout and (out / "calibration.md").is_file()
    assert json.loads((out / "calibration.json").read_text())["reactions"] == "paper"  # the default human
    bad = subprocess.run([sys.executable, str(REPO / "run_scenario.py"), "calibrate", "--scenarios", "0"],
                         capture_output=True, text=True, timeout=120)
    assert bad.returncode == 2 and "--scenarios" in bad.stderr


def _calibrate_cli(out: Path, *extra) -> list[str]:
    """A calibration of one scenario: three runs (the human alone, the proactive and the reactive robot)."""
    return [sys.executable, str(REPO / "run_scenario.py"), "calibrate", "--scenarios", "1", "--jobs", "1",
            "--out", str(out), *extra]


@pytest.fixture(scope="module")
def calibrated(tmp_path_factory):
    """One uninterrupted calibration (its folder and the command's result), read by several tests."""
    out = tmp_path_factory.mktemp("calibration") / "whole"
    return out, run_cli(_calibrate_cli(out)[2:])


def test_a_killed_calibration_resumes_to_the_files_of_an_uninterrupted_one(tmp_path, calibrated):
    from tests.study.killing import files as _files, kill_after_the_first_run
    whole, proc = calibrated
    assert proc.returncode == 0, proc.stderr
    out = tmp_path / "killed"
    assert 1 <= kill_after_the_first_run(_calibrate_cli(out), out) < 3 and not (out / "calibration.json").exists()
    resumed = run_cli(_calibrate_cli(out)[2:])
    assert resumed.returncode == 0, resumed.stderr
    assert _files(out) == _files(whole)
    other = run_cli(_calibrate_cli(out, "--reactions", "logged")[2:])
    assert other.returncode == 2 and "other settings" in other.stderr  # a folder is claimed for its settings
    assert "reactions 'paper' there, 'logged' here" in other.stderr, other.stderr  # and says which differ

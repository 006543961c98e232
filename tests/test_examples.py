"""The scripts in examples/ run (smoke tests on small settings), as a new user would run them."""

import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
ENV = {**os.environ, "DRAKE_ALLOW_NETWORK": "meshcat", "PYTHONPATH": str(REPO)}


def _run(*args, cwd):
    proc = subprocess.run([sys.executable, *map(str, args)], capture_output=True, text=True, timeout=600, cwd=cwd,
                          env=ENV)
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return proc.stdout


def test_simulate_and_plot_belief(tmp_path):
    out = _run(REPO / "examples" / "simulate_and_plot_belief.py", "--tasks", "1", "--out", tmp_path / "b.png",
               cwd=tmp_path)
    assert "belief samples" in out and (tmp_path / "b.png").read_bytes()[:4] == b"\x89PNG"


def test_human_from_pomdpx(tmp_path):
    out = _run(REPO / "examples" / "human_from_pomdpx.py", "--scenarios", "1", "--tasks", "6", cwd=tmp_path)
    lines = [line for line in out.splitlines() if "success" in line]
    assert len(lines) == 2 and "shipped YAML type" in lines[0] and "despot_style.pomdpx" in lines[1]
    assert lines[0].split("success")[1] == lines[1].split("success")[1]  # the same human, either way


def test_the_leafsystem_unit_test_example(tmp_path):
    out = _run("-m", "pytest", "-q", "-p", "no:cacheprovider", REPO / "examples" / "test_one_system.py", cwd=tmp_path)
    assert "1 passed" in out

"""Crash-safe experiments: a SIGKILL and a resume give the files of an uninterrupted run; a half
written run folder is redone; a second experiment on a busy --out is refused; an unwritable or
full --out is one line and exit 2."""

import errno
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from cobot_drake.study import OutputError, output_folder, run_dir
from tests.conftest import run_cli
from tests.study.killing import files as _files, kill_after_the_first_run

REPO = Path(__file__).resolve().parents[2]
# a small experiment on the plant-free runner (the same task logs as the diagram)
ARGS = ["experiment", "--scenarios", "2", "--tasks", "4", "--engine", "runner", "--jobs", "1"]


def _cli(out: Path, *extra) -> list[str]:
    return [sys.executable, str(REPO / "run_scenario.py"), *ARGS, "--out", str(out), *extra]


def _env():
    return {**os.environ, "DRAKE_ALLOW_NETWORK": "meshcat"}


@pytest.fixture(scope="module")
def uninterrupted(tmp_path_factory):
    out = tmp_path_factory.mktemp("whole") / "exp"
    assert run_cli([*ARGS, "--out", out]).returncode == 0
    return _files(out)


def test_sigkill_after_the_first_run_then_resume_gives_identical_files(tmp_path, uninterrupted):
    out = tmp_path / "exp"
    assert 1 <= kill_after_the_first_run(_cli(out), out, _env()) < 6, "killed after the first run, before the last"
    assert not (out / "table1.json").exists()
    # every folder under its final name is whole: its task logs beside its summary
    for folder in out.glob("runs/*/scenario_???"):
        assert {p.name for p in folder.iterdir()} == {"tasks.json", "summary.json"}, folder
    resumed = run_cli([*ARGS, "--out", out])
    assert resumed.returncode == 0, resumed.stderr
    assert _files(out) == uninterrupted


def test_ctrl_c_in_a_one_job_experiment_keeps_its_finished_runs(tmp_path, uninterrupted, monkeypatch):
    """One job runs its runs in the command's process: Ctrl-C there ends the command with 130 and
    the finished runs kept, and the rerun resumes to the files of an uninterrupted experiment."""
    from cobot_drake.study import runs
    real, started = runs.run_folder, []

    def interrupted_at_the_second(*args, **kwargs):
        started.append(args[:2])
        if len(started) == 2:
            raise KeyboardInterrupt
        return real(*args, **kwargs)
    monkeypatch.setattr(runs, "run_folder", interrupted_at_the_second)
    out = tmp_path / "exp"
    stopped = run_cli([*ARGS, "--out", out])
    assert stopped.returncode == 130 and "rerun the same command to resume" in stopped.stderr, stopped.stderr
    assert len(list(out.glob("runs/*/scenario_*/summary.json"))) == 1 and not (out / "table1.json").exists()
    monkeypatch.setattr(runs, "run_folder", real)
    resumed = run_cli([*ARGS, "--out", out])
    assert resumed.returncode == 0, resumed.stderr
    assert _files(out) == uninterrupted


def test_a_half_written_run_folder_is_never_taken_as_complete(tmp_path, uninterrupted):
    out = tmp_path / "exp"
    # a run killed while writing (its .partial folder), and a final folder without its summary
    partial = run_dir(out, "reactive", 0).with_name("scenario_000.partial")
    partial.mkdir(parents=True)
    (partial / "tasks.json").write_text("[{")
    torn = run_dir(out, "proactive", 1)
    torn.mkdir(parents=True)
    (torn / "tasks.json").write_text("[]")
    done = run_cli([*ARGS, "--out", out])
    assert done.returncode == 0, done.stderr
    assert _files(out) == uninterrupted  # both redone, and the .partial folder is gone


def test_a_second_experiment_on_a_busy_out_is_refused(tmp_path):
    out = tmp_path / "exp"
    with output_folder(out):  # this process holds the lock, as a running experiment does
        busy = subprocess.run(_cli(out), env=_env(), capture_output=True, text=True, timeout=120)
        assert busy.returncode == 2
        assert busy.stderr.strip().count("\n") == 0, busy.stderr
        assert f"another experiment (pid {os.getpid()}) is writing to {out}" in busy.stderr
        assert not (out / "experiment.json").exists() and not (out / "runs").exists()
    with output_folder(out):  # released at the end of the block, and re-entrant within a process
        with output_folder(out):
            pass


def test_an_out_below_a_file_is_one_line_and_exit_2(tmp_path, capsys):
    from cobot_drake import cli as run_scenario
    (tmp_path / "file").write_text("")
    assert run_scenario.main([*ARGS, "--out", str(tmp_path / "file" / "exp")]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"error: cannot create the output folder {tmp_path / 'file' / 'exp'}: Not a directory"
    assert run_scenario.main([*ARGS, "--out", str(tmp_path / "file")]) == 2
    assert capsys.readouterr().err.strip() == f"error: cannot create the output folder {tmp_path / 'file'}: it is a file"


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into read-only folders")
def test_a_read_only_out_is_one_line_and_exit_2(tmp_path, capsys):
    from cobot_drake import cli as run_scenario
    (tmp_path / "ro").mkdir()
    (tmp_path / "ro").chmod(0o500)
    try:
        assert run_scenario.main([*ARGS, "--out", str(tmp_path / "ro")]) == 2
    finally:
        (tmp_path / "ro").chmod(0o700)
    assert "Permission denied" in capsys.readouterr().err


def test_a_full_out_is_one_line_and_exit_2(tmp_path, monkeypatch, capsys):
    from cobot_drake import cli as run_scenario

    def full(self, data):
        raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(self))
    monkeypatch.setattr(Path, "write_bytes", full)  # the probe write before any run
    assert run_scenario.main([*ARGS, "--out", str(tmp_path / "exp")]) == 2
    err = capsys.readouterr().err.strip()
    assert err == f"error: cannot write to the output folder {tmp_path / 'exp'}: No space left on device"
    with pytest.raises(OutputError):
        with output_folder(tmp_path / "exp2"):
            pass


def _mount_tiny_tmpfs(where: Path) -> bool:
    where.mkdir()
    if shutil.which("mount") is None or os.geteuid() != 0:
        return False
    return subprocess.run(["mount", "-t", "tmpfs", "-o", "size=48k", "tmpfs", str(where)],
                          capture_output=True).returncode == 0


def test_a_disk_that_fills_during_the_runs_is_one_line_and_exit_2(tmp_path):
    disk = tmp_path / "disk"
    if not _mount_tiny_tmpfs(disk):
        pytest.skip("cannot mount a small tmpfs here (needs root)")
    try:
        # 48 KiB take the probe and the settings but not the runs' task logs: a run's write fails
        full = run_cli([*ARGS, "--out", disk / "exp"])
    finally:
        subprocess.run(["umount", str(disk)], check=True)
    assert full.returncode == 2, full.stderr
    last = full.stderr.strip().splitlines()[-1]
    assert last.startswith("error: cannot write the run ") and last.endswith(": No space left on device"), last
    assert "Traceback" not in full.stderr

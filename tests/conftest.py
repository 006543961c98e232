"""Shared fixtures. The authors' reference models live in ../shared (beside the checkout);
tests that read them are skipped when that folder is absent."""

from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
REFERENCE_DIR = REPO.parent / "shared" / "reference"
HRI2018 = REFERENCE_DIR / "hri2018"


def edited_model(tmp_path: Path, name: str, old: str, new: str) -> Path:
    """A copy of the shipped model file ``name`` in ``tmp_path`` with ``old`` replaced by ``new`` once."""
    from cobot_drake.collab.config import model_path
    text = model_path(name).read_text()
    assert old in text, old
    path = tmp_path / name
    path.write_text(text.replace(old, new, 1))
    return path


def run_cli(args, cwd: Path | None = None):
    """``run_scenario.py ARGS`` run in this process (``cobot_drake.cli.main``): its exit code and
    captured streams in a ``subprocess.CompletedProcess``, as ``subprocess.run`` gives a
    subprocess's. A command's own start (a fresh interpreter, its imports, the compiled kernels
    loaded) costs about 2 CPU s, so only the tests of the entry point itself, of a kill or of what a
    fresh process sees start one. An exception that
    escapes the command fails the test, as its traceback on a subprocess's stderr would."""
    import contextlib
    import io
    import os
    import subprocess
    import warnings
    from cobot_drake.cli import main
    out, err, shown, here = io.StringIO(), io.StringIO(), warnings.showwarning, os.getcwd()
    try:
        if cwd is not None:
            os.chdir(cwd)
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                code = main([str(a) for a in args])
            except SystemExit as stop:  # argparse's usage errors, as the command's exit
                code = stop.code if isinstance(stop.code, int) else (0 if stop.code is None else 1)
                if isinstance(stop.code, str):
                    print(stop.code, file=err)
    finally:
        warnings.showwarning = shown
        os.chdir(here)
    return subprocess.CompletedProcess(args, int(code or 0), out.getvalue(), err.getvalue())


def reference_file(name: str) -> Path:
    path = HRI2018 / name
    if not path.is_file():
        pytest.skip(f"reference material not present: {path}")
    return path


@pytest.fixture
def proactive_reference():
    from cobot_drake.pomdp import read_pomdpx
    return read_pomdpx(reference_file("proactive_robot_pomdp.pomdpx"), ["GlobalSuccess", "GlobalFail"])


@pytest.fixture
def reactive_reference():
    from cobot_drake.pomdp import read_pomdpx
    return read_pomdpx(reference_file("reactive_robot_pomdp.pomdpx"))


# --- property-based fuzzing (Hypothesis) ---------------------------------------------------
# make test runs a bounded, derandomized number of examples per property, so it is quick and
# repeatable; FUZZ_EXAMPLES=N (and FUZZ_RANDOM=1 for fresh random inputs) widens a run on demand.
import os as _os

from hypothesis import HealthCheck, settings as _hyp_settings

FUZZ_EXAMPLES = int(_os.environ.get("FUZZ_EXAMPLES", "60"))
_hyp_settings.register_profile(
    "fuzz", max_examples=FUZZ_EXAMPLES, deadline=None, derandomize=not _os.environ.get("FUZZ_RANDOM"),
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture, HealthCheck.data_too_large],
    database=None)
_hyp_settings.load_profile("fuzz")


def _tracked_changes() -> str | None:
    """``git status`` of the checkout's tracked files, or None outside a git checkout."""
    import subprocess
    if not (REPO / ".git").exists():
        return None
    try:
        return subprocess.run(["git", "-C", str(REPO), "status", "--porcelain", "--untracked-files=no"],
                              capture_output=True, text=True, timeout=30).stdout
    except (OSError, subprocess.SubprocessError):
        return None


def pytest_configure(config):
    """Each test process (the session's, every xdist worker) exits as the command does, without
    the final collection over its heap (:func:`cobot_drake.process_exit.skip_final_collection`)."""
    from cobot_drake.process_exit import skip_final_collection
    skip_final_collection()


def pytest_sessionstart(session):
    if not hasattr(session.config, "workerinput"):  # the controlling process, not an xdist worker
        session.config._tracked_at_start = _tracked_changes()


def pytest_sessionfinish(session, exitstatus):
    """A test that writes into the checkout (a tracked file changed during the run) fails the run:
    it would also make the runs' provenance read '+changes' halfway through."""
    before = getattr(session.config, "_tracked_at_start", None)
    after = _tracked_changes() if before is not None else None
    if before is not None and after != before:
        print(f"\nthe tests changed tracked files of the checkout:\n{after}", flush=True)
        session.exitstatus = 1


def pytest_collection_modifyitems(config, items):
    """The tests that share a module- or session-scoped fixture of this suite run on one xdist
    worker (``--dist loadgroup``, set in pyproject.toml), so the fixture is built once, not once a
    worker. A test that shares none is dealt out as before."""
    for item in items:
        info = getattr(item, "_fixtureinfo", None)
        shared = sorted(f"{defs[-1].baseid}::{name}" for name, defs in (info.name2fixturedefs if info else {}).items()
                        if defs and defs[-1].scope in ("module", "package", "session")
                        and defs[-1].baseid.startswith("tests"))
        if shared:
            item.add_marker(pytest.mark.xdist_group(shared[0]))

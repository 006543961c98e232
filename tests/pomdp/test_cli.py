import io
import json
import subprocess
import sys

import pytest

from cobot_drake.pomdp.cli import main
from cobot_drake.pomdp import write_pomdpx
from cobot_drake.pomdp.problems import tiger


@pytest.fixture
def tiger_file(tmp_path):
    path = tmp_path / "tiger.pomdpx"
    write_pomdpx(tiger(), path)
    return path


def _run(argv):
    out = io.StringIO()
    code = main(argv, out=out)
    return code, out.getvalue()


def test_solve_json(tiger_file, tmp_path):
    code, out = _run(["solve", str(tiger_file), "--time-limit", "5", "--json", "-o", str(tmp_path / "t.policy")])
    assert code == 0 and (tmp_path / "t.policy").is_file()
    result = json.loads(out.strip().splitlines()[-1])
    assert result["lower_bound"] <= 19.38 <= result["upper_bound"] + 0.05


@pytest.mark.parametrize("planner", ["despot", "pomcp", "offline"])
def test_evaluate_json(tiger_file, planner):
    code, out = _run(["evaluate", str(tiger_file), "--planner", planner, "--episodes", "3", "--steps", "4",
                      "--budget-ms", "10", "--offline-time", "2", "--seed", "1", "--json"])
    assert code == 0
    result = json.loads(out.strip().splitlines()[-1])
    assert set(result) == {"mean_return", "ci95", "ms_per_decision_median", "ms_per_decision_p95", "episodes"}
    assert result["episodes"] == 3


def test_evaluate_is_reproducible_with_a_trial_cap(tiger_file):
    argv = ["evaluate", str(tiger_file), "--episodes", "3", "--steps", "5", "--trials", "10", "--seed", "4", "--json"]
    a = json.loads(_run(argv)[1].splitlines()[-1])
    b = json.loads(_run(argv)[1].splitlines()[-1])
    assert a["mean_return"] == b["mean_return"]


@pytest.mark.parametrize("argv, message", [
    (["solve", "missing.pomdpx"], "cannot read"),
    (["evaluate", "{tiger}", "--terminal", "nope"], "unknown terminal state"),
    (["evaluate", "{tiger}", "--episodes", "0"], "must be > 0"),
    (["evaluate", "{tiger}", "--planner", "magic"], "invalid choice"),
    (["fly"], "invalid choice"),
    ([], "required"),
])
def test_bad_input_one_line_exit_2(tiger_file, capsys, argv, message):
    argv = [a.replace("{tiger}", str(tiger_file)) for a in argv]
    assert main(argv, out=io.StringIO()) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1


def test_module_entry_point(tiger_file, tmp_path):
    proc = subprocess.run([sys.executable, "-m", "cobot_drake.pomdp", "solve", str(tiger_file), "--time-limit", "2",
                           "--json"], capture_output=True, text=True, timeout=120, cwd=tmp_path)  # out.policy there
    assert proc.returncode == 0 and "lower_bound" in proc.stdout.splitlines()[-1]
    proc = subprocess.run([sys.executable, "-m", "cobot_drake.pomdp", "solve", "nope.pomdpx"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "Traceback" not in proc.stderr


def test_a_policy_that_could_not_be_kept_is_refused_before_the_solve(tiger_file, capsys):
    code, out = _run(["solve", str(tiger_file), "--time-limit", "1", "-o", "/proc/no-such-folder/t.policy"])
    assert code == 2 and "cannot write the policy to /proc/no-such-folder/t.policy" in capsys.readouterr().err
    assert "time_s" not in out  # no solve began


def test_ctrl_c_ends_a_solve_and_keeps_its_policy(tiger_file, tmp_path, capsys, monkeypatch):
    """The first Ctrl-C ends the solve as its time limit would: the policy so far is written,
    its bounds are said, and the exit code is 130."""
    import os
    import signal
    from cobot_drake.pomdp import cli
    real = cli.solve

    def interrupted_at_once(*args, **kwargs):
        os.kill(os.getpid(), signal.SIGINT)  # handled by the command: the solve stops at its first check
        return real(*args, **kwargs)
    monkeypatch.setattr(cli, "solve", interrupted_at_once)
    policy, before = tmp_path / "t.policy", signal.getsignal(signal.SIGINT)
    code, out = _run(["solve", str(tiger_file), "--time-limit", "600", "--target-gap", "1e-12", "-o", str(policy)])
    err = capsys.readouterr().err
    assert code == 130 and policy.is_file() and "interrupted after 0 trials" in err and "is written to" in err
    assert signal.getsignal(signal.SIGINT) is before  # the command's handler is gone


def test_a_stopped_solve_returns_valid_bounds_at_once():
    from cobot_drake.pomdp.offline import solve
    from cobot_drake.pomdp.problems import rock_sample
    asked = []

    def stop():
        asked.append(1)
        return len(asked) > 40
    ticks = iter(range(1, 10 ** 9))  # the solver's clock: 1 ms a reading, so no reading of it is wall time
    sol = solve(rock_sample(), time_limit=600, target_gap=1e-12, stop=stop, clock=lambda: 0.001 * next(ticks))
    assert sol.lower_bound <= sol.upper_bound and 0 < sol.trials < 40 and sol.elapsed_s < 600


def test_ctrl_c_ends_an_evaluation_after_its_episode_and_reports_those_done(tiger_file, capsys, monkeypatch):
    import os
    import signal
    from cobot_drake.pomdp import cli
    real = cli.evaluate

    def interrupted_at_once(*args, **kwargs):
        os.kill(os.getpid(), signal.SIGINT)  # handled by the command: the episode under way still ends
        return real(*args, **kwargs)
    monkeypatch.setattr(cli, "evaluate", interrupted_at_once)
    code, out = _run(["evaluate", str(tiger_file), "--planner", "despot", "--episodes", "50", "--steps", "3",
                      "--trials", "5", "--json"])
    assert code == 130 and "interrupted after 1 of 50 episodes" in capsys.readouterr().err
    assert json.loads(out.strip().splitlines()[-1])["episodes"] == 1

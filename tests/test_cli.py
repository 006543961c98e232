"""The command: cobot-drake / python -m cobot_drake / run_scenario.py, its subcommands, help and main job."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

from cobot_drake import __version__, cli, cli_args, cli_run, cli_study

REPO = Path(__file__).resolve().parents[1]
PARSERS = {"run": cli_run.run_parser, "experiment": cli_study._experiment_parser,
           "ablation": cli_study._ablation_parser, "calibrate": cli_study._calibrate_parser}


@pytest.mark.parametrize("command", PARSERS)
def test_every_flag_has_help_and_shows_its_default(command):
    for action in PARSERS[command]()._actions:
        assert action.help, (command, action.option_strings)
        if action.default not in (None, False, "==SUPPRESS==") and action.option_strings != ["-h", "--help"]:
            assert "default" in action.help, (command, action.option_strings, action.default)


def test_every_flag_of_the_pomdp_command_has_help_and_shows_its_default():
    from cobot_drake.pomdp.cli import _parser
    subparsers = next(a for a in _parser()._actions if a.__class__.__name__ == "_SubParsersAction")
    assert set(subparsers.choices) == {"solve", "simulate", "evaluate"}
    for name, sub in subparsers.choices.items():
        for action in sub._actions:
            assert action.help, (name, action.option_strings or action.dest)
            if action.default not in (None, False, "", "==SUPPRESS==") and action.option_strings != ["-h", "--help"]:
                assert "default" in action.help, (name, action.option_strings, action.default)


def test_the_usage_line_names_every_command():
    usage = cli_run.run_parser().format_usage()
    for command in cli_args.COMMANDS:
        assert command in usage, command


def _outside(*args, timeout=120):
    """The command run from a folder outside the checkout."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    return subprocess.run(list(args), capture_output=True, text=True, timeout=timeout, cwd="/", env=env)


def test_python_m_cobot_drake_works_from_any_folder():
    proc = _outside(sys.executable, "-m", "cobot_drake", "--help")
    assert proc.returncode == 0 and "cobot-drake experiment" in proc.stdout, proc.stderr
    assert "usage: cobot-drake [run]" in proc.stdout
    version = _outside(sys.executable, "-m", "cobot_drake", "--version")
    assert version.returncode == 0 and version.stdout.strip() == f"cobot-drake {__version__}"


def test_the_installed_command_works_from_any_folder():
    command = Path(sys.executable).parent / "cobot-drake"
    if not command.is_file():
        pytest.skip("the package is not installed in this environment (pip install . makes the command)")
    proc = _outside(str(command), "experiment", "--help")
    assert proc.returncode == 0 and "usage: cobot-drake experiment" in proc.stdout, proc.stderr
    pomdp = _outside(str(command), "pomdp", "--help")
    assert pomdp.returncode == 0 and "solve" in pomdp.stdout, pomdp.stderr


def test_an_unknown_command_is_misuse(capsys):
    assert cli.main(["experimnet"]) == 2
    err = capsys.readouterr().err
    assert "unknown command 'experimnet'" in err and "experiment" in err


@pytest.mark.parametrize("command, argv, message", [
    ("experiment", ["--first-seed", "-1"], "cobot-drake experiment: argument --first-seed: must be >= 0, got -1"),
    ("ablation", ["--first-seed", "-2"], "cobot-drake ablation: argument --first-seed: must be >= 0, got -2"),
    ("calibrate", ["--first-seed", "-3"], "cobot-drake calibrate: argument --first-seed: must be >= 0, got -3"),
    ("calibrate", ["--jobs", "0"], "cobot-drake calibrate: argument --jobs: must be >= 1, got 0"),
    ("ablation", ["--tasks", "0"], "cobot-drake ablation: argument --tasks: must be >= 1, got 0"),
])
def test_a_studys_counts_and_first_seed_are_checked_before_it_runs(command, argv, message, tmp_path, capsys):
    assert cli.main([command, *argv, "--out", str(tmp_path / "out")]) == 2
    assert capsys.readouterr().err.strip() == message
    assert not (tmp_path / "out").exists()


def test_the_version_matches_the_package_metadata():
    from importlib.metadata import PackageNotFoundError, version
    try:
        assert version("cobot-drake") == __version__
    except PackageNotFoundError:
        pytest.skip("not installed")
    assert (REPO / "LICENSE").read_text().startswith("BSD 3-Clause License")


def _table(conditions):
    from cobot_drake.collab.metrics import METRICS
    row = {k: 0.5 for k in METRICS}
    row["ci95"] = {k: 0.05 for k in METRICS}
    return {**{c: dict(row) for c in conditions}, "_meta": {"reactions": "logged"}}


def test_the_brief_table_fits_100_columns():
    from cobot_drake.study import CONDITIONS, brief_table, headline
    four = _table(("proactive", "reactive", "human_alone", "authors_proactive"))
    text = brief_table(four)
    assert max(map(len, text.splitlines())) <= 100 and "Success rate" in text and "authors' proactive" in text
    every = _table(tuple(CONDITIONS))  # too many for one line: a line per condition, still within 100
    text = brief_table(every)
    assert max(map(len, text.splitlines())) <= 100 and all(CONDITIONS[c].label in text for c in CONDITIONS)
    sentence = headline(four, [{"claim": "proactive succeeds more than reactive (long run)", "tasks": "21–40",
                                "p_value": 0.01, "verdict": "supported"}])
    assert sentence == ("Under the logged human, our proactive robot succeeded in 50.0 % with 0.50 warnings per "
                        "scenario, against the reactive robot's 50.0 % with 0.50 warnings per scenario (tasks 21–40: "
                        "paired p = 0.010, supported); the authors' proactive robot 50.0 % with 0.50 warnings per "
                        "scenario.")
    four["authors_proactive"]["warnings_per_scenario"] = 2.5  # each robot's warnings beside its own success
    four["_meta"]["reactions"] = "paper"
    sentence = headline(four, [])
    assert sentence.startswith("Under the paper's human,")
    assert sentence.endswith("the authors' proactive robot 50.0 % with 2.50 warnings per scenario.")


@pytest.mark.slow
def test_the_main_job_prints_no_line_over_100_columns(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    monkeypatch.setitem(cli_study.MAIN_JOB, "scenarios", 1)
    monkeypatch.setitem(cli_study.MAIN_JOB, "tasks", 3)
    monkeypatch.setattr(os, "cpu_count", lambda: 1)  # its default --jobs: the runs in this process
    assert cli.main([]) == 0
    out = capsys.readouterr().out
    assert max(map(len, out.splitlines())) <= 100, out
    assert "our proactive robot succeeded in" in out and "The full" in out
    assert (tmp_path / "out" / "main" / "table1.md").is_file()


def test_a_study_says_which_settings_of_its_scenario_file_it_does_not_read(tmp_path, capsys):
    """A study sets the robot, the tasks and the human for each run itself: a scenario file that
    sets them is told so, and its shared settings are read."""
    path = tmp_path / "s.yaml"
    path.write_text("robot: reactive\ntasks: 3\nreactions: logged\n")
    args = cli_study._experiment_parser().parse_args(["--scenario", str(path)])
    cfg = cli_args.scenario_config(args, "cobot-drake experiment", cli_args.EXPERIMENT_FIELDS)
    err = capsys.readouterr().err
    assert cfg.reactions == "logged"
    assert err.startswith(f"warning: {path}: robot, tasks set there are not read by cobot-drake experiment")
    args = cli_run.run_parser().parse_args(["--scenario", str(path)])
    cli_args.scenario_config(args, "cobot-drake run", cli_args.RUN_FIELDS)
    assert capsys.readouterr().err == ""  # a single run reads them all

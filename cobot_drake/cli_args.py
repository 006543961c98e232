"""The command's shared pieces: its name, its usage errors, the scenario fields it takes as flags,
and the arguments several subcommands share."""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import io
import os
import sys
from pathlib import Path
from cobot_drake.collab.config import ConfigError
from cobot_drake.pomdp.usage import UsageError
from cobot_drake import scenario as schema



OVERVIEW = """cobot-drake: the inspection cell of Görür et al. (HRI 2018) on Drake, with a simulated worker.

    cobot-drake                   the main job: the authors' experiment in small (the logged human;
                                  proactive, reactive, human alone and the authors' proactive robot)
    cobot-drake run --robot R     one run: DIR/tasks.csv, steps.csv, summary.json ("run" may be left out)
    cobot-drake experiment        Table 1 and Figures 6-7: table1.md/.json, fig6.png, fig7.png, report.md;
                                  reruns resume
    cobot-drake calibrate         the simulated human against the authors' logs: calibration.md/.json
    cobot-drake ablation          one setting at a time: ablation.csv and a plot per axis
    cobot-drake pomdp             solve, simulate and evaluate POMDP files (.pomdpx, .pomdp)

The same command is `python -m cobot_drake` and, in a checkout, `python run_scenario.py`.
`cobot-drake COMMAND --help` lists a command's flags with their defaults.
"""  # the command's help, for `cobot-drake --help`

# the command's name in its messages: the checkout's script, or the installed command
PROG = "run_scenario.py" if Path(sys.argv[0]).name == "run_scenario.py" else "cobot-drake"


COMMANDS = ("run", "experiment", "calibrate", "ablation", "pomdp")


RUN_FIELDS = schema.field_names()  # a single run takes every field with a flag
EXPERIMENT_FIELDS = schema.field_names("shared")  # a study sets robot, tasks and seed per run; no operator


ABLATION_FIELDS = ("reactions", "models_dir")  # the shared settings an ablation takes from the command line


def scenario_config(args, prog: str, names, base=None):
    """The scenario YAML (if any) over ``base``, then the command-line flags; a bad flag is a usage error."""
    start = base or schema.ScenarioConfig()
    cfg = schema.load_scenario(args.scenario, start) if args.scenario else start
    if args.scenario:  # a study sets the other fields per run: a file that sets them is told so
        ignored = [n for n, f in schema.FIELDS.items()
                   if f.scope != "shared" and n not in names and getattr(cfg, n) != getattr(start, n)]
        if ignored:
            print(f"warning: {args.scenario}: {', '.join(ignored)} set there {'is' if len(ignored) == 1 else 'are'} "
                  f"not read by {prog}, which sets {'it' if len(ignored) == 1 else 'them'} for each run itself",
                  file=sys.stderr)
    try:
        cfg = apply_arguments(cfg, args, names)
    except ConfigError as exc:
        raise UsageError(f"{prog}: argument {exc.field}: {exc.reason} (value: {exc.value!r})") from None
    try:  # the files it names, before anything runs (a scenario file's own were checked as it was read)
        return schema.check_files(cfg, "command line")
    except ConfigError as exc:
        raise UsageError(f"{prog}: argument {_flag_of(exc.field)}: {exc.reason} (value: {exc.value!r})") from None


def add_size_arguments(p, scenarios: int, tasks: int | None, out: str,
                        what: str = "a rerun with the same settings resumes it") -> None:
    p.add_argument("--scenarios", type=int, default=scenarios, metavar="N",
                   help=f"scenarios per condition, each on its own seed (default: {scenarios})")
    if tasks is not None:
        p.add_argument("--tasks", type=int, default=tasks, metavar="N", help=f"tasks per scenario (default: {tasks})")
    p.add_argument("--out", type=Path, default=Path(out), metavar="DIR",
                   help=f"the output folder; {what} (default: {out})")


def add_seed_argument(p) -> None:
    p.add_argument("--first-seed", type=int, default=0, metavar="N",
                   help="scenario k runs on seed N + k (default 0), so a study can use seeds nobody tuned on")


def _cluster_address(text: str) -> str:
    """--cluster's value, checked as it is parsed (a usage error, exit 2, before anything runs)."""
    import argparse
    from cobot_drake.executor import ExecutorError, check_cluster
    try:
        return check_cluster(text)
    except ExecutorError as exc:
        raise argparse.ArgumentTypeError(str(exc).removeprefix("--cluster ")) from None


def add_executor_arguments(p) -> None:
    p.add_argument("--jobs", type=int, default=os.cpu_count() or 1,
                   help="local worker processes (default: one a core; 1 runs them in this process)")
    p.add_argument("--cluster", metavar="ADDRESS", type=_cluster_address,
                   help="run on the Dask scheduler at ADDRESS (tcp://host:8786), "
                   "or on a Dask LocalCluster with 'local' or 'local:N'; the files are the same as with --jobs")


def parse_floats(text: str, name: str):
    try:
        return tuple(float(x) for x in text.split(",") if x.strip())
    except ValueError:
        raise UsageError(f"{PROG} ablation: argument --{name}: expected comma-separated numbers, "
                         f"got {text!r}") from None


def check_counts(args, prog: str) -> None:
    """The study's counts (each >= 1) and its first seed (>= 0), those of them the command has."""
    for name, least in (("scenarios", 1), ("tasks", 1), ("jobs", 1), ("first_seed", 0)):
        if hasattr(args, name) and getattr(args, name) < least:
            flag = "--" + name.replace("_", "-")
            raise UsageError(f"{prog}: argument {flag}: must be >= {least}, got {getattr(args, name)}")


@contextlib.contextmanager
def folder_refusals(prog: str):
    """A study folder refused (:class:`cobot_drake.provenance.FolderError`: other settings, or a
    changed input without ``--redo-changed``) becomes a usage error of ``prog``."""
    from cobot_drake.provenance import FolderError
    try:
        yield
    except FolderError as exc:
        raise UsageError(f"{prog}: {exc}") from None


def add_redo_argument(p) -> None:
    p.add_argument("--redo-changed", action="store_true",
                   help="redo the runs in --out if a model file or the code changed since they were made "
                        "(without it, such an --out is refused)")


def show_warning(message, category, *args, **kwargs):
    print(f"warning: {message}", file=sys.stderr)


def stacks_on_request() -> None:
    """``kill -USR1 PID`` prints every thread's stack to stderr: where a run that does not answer is."""
    import faulthandler
    import signal
    if hasattr(signal, "SIGUSR1"):
        try:
            faulthandler.register(signal.SIGUSR1, all_threads=True)
        except (ValueError, RuntimeError, io.UnsupportedOperation, AttributeError):  # no usable stderr
            pass


# --- the scenario's flags, derived from its fields ----------------------------------------------
def _flag_of(field: str, spec: schema.Field | None = None) -> str:
    """How an error in ``field`` names it on the command line: the flag of ``spec`` (default: the
    field's own), with the part (``--human-model (human_models.tired)``) where the error is in one."""
    spec = spec or schema.FIELDS.get(field.split(".")[0])
    if spec is None or not spec.cli:
        return field
    return spec.cli if field == spec.name else f"{spec.cli} ({field})"


def _default_text(name: str, spec: schema.Field) -> str:
    """' (default: X)' for a field whose help does not say its default already."""
    default = schema.ScenarioConfig.__dataclass_fields__[name].default
    if "default" in spec.help or spec.kind == "flag":
        return ""
    if default is None:
        return " (default: the model files')"
    if default == ():
        return " (default: none)"
    if name == "planner":
        return f" (default: {default.kind})"
    return f" (default: {default})"


def add_arguments(parser: argparse.ArgumentParser, names=None) -> None:
    """Add a flag for each scenario field named (default: all that have one), derived from :data:`.scenario.FIELDS`."""
    for name, spec in schema.FIELDS.items():
        if spec.cli is None or (names is not None and name not in names):
            continue
        kw: dict = {"dest": name, "default": None, "help": spec.help + _default_text(name, spec)}
        if spec.kind == "choice":
            kw["choices"] = list(spec.choices)
        elif spec.kind in ("count", "seed"):
            kw["type"] = int
        elif spec.kind == "number":
            kw["type"] = float
        elif spec.kind == "human_models":
            kw.update(action="append", metavar="TYPE=FILE[:terminal=GS,GF]")
        elif spec.kind == "flag":
            kw.update(action="store_const", const=True)
        parser.add_argument(spec.cli, **kw)


def apply_arguments(cfg: schema.ScenarioConfig, args: argparse.Namespace, names=None) -> schema.ScenarioConfig:
    """``cfg`` with every flag given on the command line; errors name the flag (field ``--flag``)."""
    for name, spec in schema.FIELDS.items():
        if spec.cli is None or (names is not None and name not in names):
            continue
        value = getattr(args, name, None)
        if value is None:
            continue
        if spec.kind == "human_models":
            items = []
            for item in value:
                type_name, sep, rest = item.partition("=")
                file, opt, states = rest.rpartition(":terminal=") if ":terminal=" in rest else (rest, "", "")
                if not sep or not type_name or not file:
                    raise ConfigError("command line", spec.cli, item, "expected TYPE=FILE[:terminal=GS,GF]")
                items.append((type_name, file, tuple(n for n in states.split(",") if n) if opt else None))
            value = tuple(items)
        try:
            cfg = dataclasses.replace(cfg, **{name: value})
        except ConfigError as exc:
            raise ConfigError("command line", _flag_of(exc.field, spec), exc.value, exc.reason) from None
    return cfg

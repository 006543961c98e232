"""The scenario schema: one typed, validated config for a run, from YAML, the command line or code.

    robot: proactive        # proactive | reactive | none
    tasks: 40
    seed: 0
    har: model              # model | oracle
    planner: {kind: despot, scenarios: 200, trials: 30}   # or pomcp / offline (cobot_drake.pomdp.planners)
    har_noise_m: 0.022      # optional: HAR sensor noise (default: the calibrated one)
    trust_probability: 0.67 # optional
    t_max_s: 30.0           # optional: the task's time limit
    models_dir: my_models   # optional: model files replacing the shipped ones of the same names
    human_models: {stubborn: stubborn.pomdpx}   # optional: human types from POMDPX MDPs

:class:`ScenarioConfig` validates every field on construction (also on ``dataclasses.replace``)
and raises :class:`~cobot_drake.collab.config.ConfigError` naming the field and the value;
:func:`load_scenario` names the file too. The command-line flags of ``run_scenario.py`` are
derived from :data:`FIELDS` (:func:`add_arguments`, :func:`apply_arguments`), so the YAML keys,
the flags and their checks are one list. Pure Python: checking a scenario never imports pydrake.
"""

from __future__ import annotations

import argparse
import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

from .collab.config import ConfigError, load_yaml
from .collab.prior import Prior
from .pomdp.planners import PLANNERS, SettingError, planner_kind

ROBOTS = ("proactive", "reactive", "none")
HAR_KINDS = ("model", "oracle")
# The cell's planner defaults where they differ from the engine's: a trial cap instead of a
# wall-clock budget, so a run is a pure function of its seed, and budgets that keep a 40-task
# scenario to about a minute on one core.
CELL_PLANNER_DEFAULTS = {"despot": {"scenarios": 200, "trials": 30}, "pomcp": {"trials": 300},
                         "offline": {"solve_time_s": 30.0, "target_gap": 0.02}}
SOURCE = "scenario"  # the file name in errors raised on construction (the loaders put in the real one)


@dataclass(frozen=True)
class PlannerConfig:
    """A planner kind from :data:`~cobot_drake.pomdp.planners.PLANNERS` with all its settings."""

    kind: str = "despot"
    settings: tuple[tuple[str, Any], ...] = ()

    def __post_init__(self):
        try:
            spec = planner_kind(self.kind)
            given = {**CELL_PLANNER_DEFAULTS.get(self.kind, {}), **dict(self.settings)}
            full = spec.settings_from(given)
        except SettingError as exc:
            field = "planner.kind" if exc.field == "kind" else f"planner.{exc.field}"
            raise ConfigError(SOURCE, field, exc.value, exc.reason) from None
        object.__setattr__(self, "settings", tuple(full.items()))

    @classmethod
    def parse(cls, value) -> "PlannerConfig":
        """From ``"despot"``, ``{"kind": "pomcp", "trials": 300}`` or ``"despot:trials=50,scenarios=100"``."""
        if isinstance(value, PlannerConfig):
            return value
        if isinstance(value, str):
            kind, _, rest = value.partition(":")
            settings = {}
            for item in filter(None, rest.split(",")):
                key, sep, text = item.partition("=")
                if not sep:
                    raise ConfigError(SOURCE, "planner", value, "expected KIND or KIND:key=value,...")
                try:
                    settings[key.strip()] = float(text) if any(c in text for c in ".eE") else int(text)
                except ValueError:
                    raise ConfigError(SOURCE, f"planner.{key.strip()}", text, "expected a number") from None
            return cls(kind.strip(), tuple(settings.items()))
        if isinstance(value, Mapping):
            if "kind" not in value:
                raise ConfigError(SOURCE, "planner.kind", None, f"missing; one of {list(PLANNERS)}")
            return cls(value["kind"], tuple((k, v) for k, v in value.items() if k != "kind"))
        raise ConfigError(SOURCE, "planner", value, "expected a planner kind or a mapping with 'kind'")

    def get(self, name: str):
        return dict(self.settings)[name]

    def as_dict(self) -> dict:
        return {"kind": self.kind, **dict(self.settings)}

    def with_settings(self, **settings) -> "PlannerConfig":
        return PlannerConfig(self.kind, tuple({**dict(self.settings), **settings}.items()))


@dataclass(frozen=True)
class Field:
    """One scenario field: how it is checked, and its command-line flag (``flag=None``: not on
    the command line; ``yaml=False``: set from code only)."""

    name: str
    kind: str  # choice | count | seed | number | planner | path | human_models | period
    help: str
    choices: tuple[str, ...] = ()
    low: float = 0.0
    high: float = 0.0
    optional: bool = False
    flag: str | None = ""  # "" → --name-with-dashes
    yaml: bool = True

    @property
    def cli(self) -> str | None:
        return None if self.flag is None else (self.flag or "--" + self.name.replace("_", "-"))

    def check(self, value):
        """The value converted, or :class:`ConfigError`."""
        if value is None and self.optional:
            return None
        bad = lambda reason: ConfigError(SOURCE, self.name, value, reason)  # noqa: E731
        if self.kind == "choice":
            if value not in self.choices:
                raise bad(f"expected one of {list(self.choices)}")
            return value
        if self.kind in ("count", "seed"):
            if isinstance(value, bool) or not isinstance(value, int) or value < (1 if self.kind == "count" else 0):
                raise bad("expected a positive integer" if self.kind == "count" else "expected a non-negative integer")
            return value
        if self.kind in ("number", "period"):
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not self.low <= value <= self.high:
                raise bad(f"expected a number in [{self.low}, {self.high}]")
            return float(value)
        if self.kind == "planner":
            return PlannerConfig.parse(value)
        if self.kind == "path":
            if not isinstance(value, (str, Path)) or not Path(value).is_dir():
                raise bad("expected an existing folder")
            return str(value)
        if self.kind == "file":
            if not isinstance(value, (str, Path)) or not Path(value).is_file():
                raise bad("no such file")
            return str(value)
        if self.kind == "name":
            if not isinstance(value, str) or not value.isidentifier():
                raise bad("expected a name")
            return value
        if self.kind == "flag":
            if not isinstance(value, bool):
                raise bad("expected true or false")
            return value
        if self.kind == "human_models":
            items = tuple(value.items()) if isinstance(value, Mapping) else tuple(value)
            out = []
            for item in items:
                if isinstance(item, (tuple, list)) and len(item) == 2 and isinstance(item[1], Mapping):
                    spec = dict(item[1])  # {file: ..., terminal: [...]}
                    if set(spec) - {"file", "terminal"} or "file" not in spec:
                        raise ConfigError(SOURCE, f"{self.name}.{item[0]}", spec, "expected {file: F, terminal: [S, ...]}")
                    item = (item[0], spec["file"], spec.get("terminal"))
                if not (isinstance(item, (tuple, list)) and len(item) in (2, 3)
                        and all(isinstance(x, (str, Path)) for x in item[:2])):
                    raise bad("expected a mapping of type: POMDPX file")
                terminal = item[2] if len(item) == 3 else None
                if terminal is not None:
                    if isinstance(terminal, str) or not all(isinstance(x, str) for x in terminal):
                        raise ConfigError(SOURCE, f"{self.name}.{item[0]}.terminal", terminal,
                                          "expected a list of state names")
                    terminal = tuple(terminal)
                out.append((str(item[0]), str(item[1]), terminal))
            return tuple(out)
        raise AssertionError(self.kind)


FIELDS: dict[str, Field] = {f.name: f for f in (
    Field("robot", "choice", "which robot works beside the human", ROBOTS),
    Field("tasks", "count", "tasks in the scenario"),
    Field("seed", "seed", "the scenario's seed: every random stream derives from it"),
    Field("har", "choice", "model: the recognizer on noisy joints; oracle: the true gestures", HAR_KINDS),
    Field("planner", "planner", "the proactive robot's planner: KIND or KIND:key=value,... "
          f"(kinds: {', '.join(PLANNERS)})"),
    Field("robot_model", "file", "the proactive robot's POMDP from a POMDPX file (the authors' 12-observation "
          "model, or one with our 180 observations); default: models/proactive_robot.yaml", optional=True),
    Field("reactive_rules", "choice", "how the reactive robot reads its state: the authors' rules (REFERENCE §2) "
          "or our earlier variant", ("authors", "ours")),
    Field("reactions", "name", "how the simulated human answers the robot: a reaction model, the file "
          "models/reactions_NAME.yaml (paper: our reading of the paper; logged: the human of the authors' logs)"),
    Field("proactive_model", "choice", "our proactive robot's model: timed (its clock and paces derived from "
          "models/timing.yaml, models/proactive_timed.yaml) or v2 (models/proactive_robot.yaml, its clock typed)",
          ("timed", "v2")),
    Field("learning", "choice", "whether our proactive robot learns her answers to its take-overs and reminders "
          "across the tasks of a scenario (unseen-accepted: also counting a take-over the task's end cut short as "
          "accepted)", ("on", "off", "unseen-accepted")),
    Field("prior_weight", "number", "the weight, in observations, of the designed answers the robot starts from",
          low=1e-6, high=1e6),
    Field("hazards", "choice", "the timed model's hazard of losing the product: each phase's own (the chance that "
          "the next decision comes after the last chance), or the late phase's only", ("phases", "late")),
    Field("last_chance", "choice", "whether the timed robot also decides at its last chance to take over when her "
          "step is still going on", ("on", "off")),
    Field("pace", "number", "scales every step length of the human (the robot's model is derived from the same "
          "scaled timing)", low=0.1, high=10.0),
    Field("step_lengths", "choice", "her step lengths: drawn from the log-normals fitted to the logged lengths "
          "(models/timing.yaml), or fixed at their medians", ("drawn", "fixed")),
    Field("human", "choice", "who plays the worker: the simulated types, or a person at the Meshcat panel "
          "(needs --meshcat)", ("simulated", "operator")),
    Field("operator_fallback", "choice", "what an operator human does in a step nobody picked for: idle, or her "
          "type's policy", ("idle", "policy")),
    Field("har_noise_m", "number", "HAR sensor noise σ in metres (default: the calibrated 0.022)", low=0.0, high=1.0,
          optional=True),
    Field("trust_probability", "number", "P(the human trusts the robot), per scenario", low=0.0, high=1.0,
          optional=True),
    Field("t_max_s", "number", "the task's time limit in seconds", low=1.0, high=3600.0, optional=True),
    Field("models_dir", "path", "a folder of model files (human types, schedule, ...): each replaces the shipped "
          "file of its name, the others stay",
          optional=True),
    Field("human_models", "human_models", "a human type from a POMDPX MDP, solved as the file defines it: "
          "TYPE=FILE[:terminal=GS,GF] (terminal: force these states terminal)", flag="--human-model"),
    Field("strict", "flag", "refuse a human type loaded from POMDPX that cannot finish a task alone "
          "(default: warn on stderr)"),
    Field("period_s", "period", "tick of the scheduler, human, planner and executor", low=1e-3, high=1.0, flag=None,
          yaml=False),
    Field("time_step_s", "period", "the plant's time step", low=1e-4, high=0.1, flag=None, yaml=False),
)}


@dataclass(frozen=True)
class ScenarioConfig:
    """One run of the cell. Every field is checked on construction (see :data:`FIELDS`)."""

    robot: str = "proactive"
    tasks: int = 40
    seed: int = 0
    har: str = "model"
    planner: PlannerConfig = PlannerConfig()
    robot_model: str | None = None  # None: models/proactive_robot.yaml
    reactive_rules: str = "authors"
    reactions: str = "paper"  # models/reactions_<name>.yaml
    proactive_model: str = "timed"  # timed | v2
    learning: str = "on"  # on | off | unseen-accepted: our proactive robot learns her answers
    prior_weight: float = Prior.weight  # its reason: cobot_drake.collab.prior.Prior
    hazards: str = "phases"  # phases | late (the timed model)
    last_chance: str = "on"  # on | off: the timed robot decides at its last chance too
    pace: float = 1.0  # her step lengths, scaled
    step_lengths: str = "drawn"  # drawn | fixed (the medians of models/timing.yaml)
    human: str = "simulated"  # simulated | operator (a person picks her gestures)
    operator_fallback: str = "idle"
    har_noise_m: float | None = None  # None: the calibrated default
    trust_probability: float | None = None
    t_max_s: float | None = None
    models_dir: str | None = None  # None: the shipped models
    human_models: tuple[tuple[str, str, tuple[str, ...] | None], ...] = ()  # (type, POMDPX file, terminal|None)
    strict: bool = False
    period_s: float = 0.05
    # one plant step per tick: the arm follows its executor's path about as closely as at 10 ms
    # (palm 7 mm off on average either way, 59 mm against 42 mm at worst over a 40-task run:
    # benchmarks/bench_diagram.py), and no task rule reads the plant (the same task logs)
    time_step_s: float = 0.05

    def __post_init__(self):
        for name, spec in FIELDS.items():
            object.__setattr__(self, name, spec.check(getattr(self, name)))
        from .collab.reactions import reaction_models
        known_reactions = reaction_models(self.models_dir)
        if self.reactions not in known_reactions:
            raise ConfigError(SOURCE, "reactions", self.reactions, "no such reaction model; available: "
                              f"{', '.join(known_reactions)} (files reactions_NAME.yaml)")
        if self.human_models:
            from .collab.schedule import load_schedule
            from .collab.config import model_file
            known = load_schedule(model_file("schedule.yaml", self.models_dir)).type_names
            for type_name, file, _ in self.human_models:
                if type_name not in known:
                    raise ConfigError(SOURCE, f"human_models.{type_name}", type_name,
                                      f"not a registered human type; registered: {', '.join(known)}")
                if not Path(file).is_file():
                    raise ConfigError(SOURCE, f"human_models.{type_name}", file, "no such file")

    def as_dict(self) -> dict:
        """Plain values (the planner as a mapping), e.g. for JSON."""
        d = dataclasses.asdict(self)
        d["planner"] = self.planner.as_dict()
        d["human_models"] = {t: {"file": f, "terminal": None if term is None else list(term)}
                             for t, f, term in self.human_models}
        return d


def _with_source(source, exc: ConfigError) -> ConfigError:
    return ConfigError(source, exc.field, exc.value, exc.reason)


def _relative_to(folder: Path, spec):
    """A human model's file (``FILE`` or ``{file: FILE, ...}``) read from ``folder`` when relative."""
    if isinstance(spec, Mapping):
        return {**spec, "file": str(folder / str(spec["file"]))} if "file" in spec else spec
    return str(folder / str(spec))


def load_scenario(path, base: ScenarioConfig = ScenarioConfig()) -> ScenarioConfig:
    """A scenario YAML file over ``base``; relative paths are read from the file's folder.
    Errors name the file, the key and the value."""
    path, data = load_yaml(path, allow_empty=True)
    values = {}
    for key, value in data.items():
        spec = FIELDS.get(key)
        if spec is None or not spec.yaml:
            allowed = ", ".join(n for n, f in FIELDS.items() if f.yaml)
            raise ConfigError(path, key, value, f"unknown key; allowed: {allowed}")
        if key in ("models_dir", "robot_model") and isinstance(value, str):
            value = str(path.parent / value)
        if key == "human_models" and isinstance(value, Mapping):
            value = {t: _relative_to(path.parent, spec) for t, spec in value.items()}
        values[key] = value
    try:
        return dataclasses.replace(base, **values)
    except ConfigError as exc:
        raise _with_source(path, exc) from None


# --- the command line ---------------------------------------------------------------------------
def _default_text(name: str, spec: Field) -> str:
    """' (default: X)' for a field whose help does not say its default already."""
    default = ScenarioConfig.__dataclass_fields__[name].default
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
    """Add a flag for each scenario field named (default: all that have one), derived from :data:`FIELDS`."""
    for name, spec in FIELDS.items():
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


def apply_arguments(cfg: ScenarioConfig, args: argparse.Namespace, names=None) -> ScenarioConfig:
    """``cfg`` with every flag given on the command line; errors name the flag (field ``--flag``)."""
    for name, spec in FIELDS.items():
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
            flag = spec.cli if exc.field == name else f"{spec.cli} ({exc.field})"
            raise ConfigError("command line", flag, exc.value, exc.reason) from None
    return cfg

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
:func:`load_scenario` names the file too. Each field declares its check, flag, help and scope on
the dataclass itself (:func:`setting`); :data:`FIELDS` gathers them, and the command-line flags
are derived from it (:func:`field_names`; :mod:`cobot_drake.cli_args` makes the flags), so the
YAML keys, the flags and their checks are one list. Constructing a config reads no file
(:func:`check_files` does, when the cell is made). Pure Python: it never imports pydrake.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

from .collab.config import ConfigError, load_yaml
from .collab.prior import Prior
from .pomdp.planners import PLANNERS, SettingError, planner_kind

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
class ProactiveSettings:
    """What configures the proactive robot (the :class:`ScenarioConfig` fields of these names)."""

    planner: PlannerConfig
    robot_model: str | None
    proactive_model: str
    learning: str
    prior_weight: float
    hazards: str
    last_chance: str
    late_takeovers: str
    belief: str
    particles: int


@dataclass(frozen=True)
class ReactiveSettings:
    """What configures the reactive robot."""

    reactive_rules: str


@dataclass(frozen=True)
class NoSettings:
    """The null robot (the human alone) reads nothing."""


# each robot and its typed settings (ScenarioConfig.robot_settings): a field of one is that robot's
ROBOT_SETTINGS = {"proactive": ProactiveSettings, "reactive": ReactiveSettings, "none": NoSettings}
ROBOTS = tuple(ROBOT_SETTINGS)


SCOPES = ("run", "single", "shared")  # see Field.scope


@dataclass(frozen=True)
class Field:
    """One scenario field: how it is checked, its command-line flag (``flag=None``: not on the
    command line; ``yaml=False``: set from code only), and its scope: ``run``, a setting a study
    gives each of its runs (robot, tasks, seed); ``single``, of a single run only (a person at the
    panel); ``shared``, a setting every run of a study shares. ``robot``: the robot it configures
    (None: the world, or every robot). Declared on the :class:`ScenarioConfig` field itself
    (:func:`setting`); the name is the field's."""

    name: str
    kind: str  # choice | count | seed | number | planner | path | file | name | flag | human_models | period
    help: str
    choices: tuple[str, ...] = ()
    low: float = 0.0
    high: float = 0.0
    optional: bool = False
    flag: str | None = ""  # "" → --name-with-dashes
    yaml: bool = True
    scope: str = "shared"
    robot: str | None = None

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
        if self.kind in ("path", "file"):  # whether it exists is checked when the cell is made (check_files)
            if not isinstance(value, (str, Path)) or not str(value):
                raise bad("expected a folder" if self.kind == "path" else "expected a file name")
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


def setting(default, kind: str, help: str, **spec):
    """A :class:`ScenarioConfig` field with its :class:`Field` (kind, help, flag, scope, ...)."""
    return dataclasses.field(default=default, metadata={"setting": dict(kind=kind, help=help, **spec)})


@dataclass(frozen=True)
class ScenarioConfig:
    """One run of the cell. Each field carries its check, flag, help and scope (:class:`Field`,
    gathered in :data:`FIELDS`) and is checked on construction; whether its files exist is checked
    when the cell is made (:func:`check_files`)."""

    robot: str = setting("proactive", "choice", "which robot works beside the human", choices=ROBOTS, scope="run")
    tasks: int = setting(40, "count", "tasks in the scenario", scope="run")
    seed: int = setting(0, "seed", "the scenario's seed: every random stream derives from it", scope="run")
    har: str = setting("model", "choice", "model: the recognizer on noisy joints; oracle: the true gestures",
                       choices=HAR_KINDS)
    planner: PlannerConfig = setting(PlannerConfig(), "planner", "the proactive robot's planner: KIND or "
                                     f"KIND:key=value,... (kinds: {', '.join(PLANNERS)})")
    robot_model: str | None = setting(None, "file", "the proactive robot's POMDP from a POMDPX file (the authors' "
                                      "12-observation model, or one with our 180 observations) in place of our own model "
                                      "(--proactive-model)", optional=True)
    reactive_rules: str = setting("authors", "choice", "how the reactive robot reads its state: the authors' rules "
                                  "(REFERENCE §2) or our earlier variant", choices=("authors", "ours"))
    reactions: str = setting("paper", "name", "how the simulated human answers the robot: a reaction model, the file "
                             "models/reactions_NAME.yaml (paper: our reading of the paper; logged: the human of the "
                             "authors' logs)")
    proactive_model: str = setting("timed", "choice", "our proactive robot's model: timed (its clock and paces derived "
                                   "from models/timing.yaml, models/proactive_timed.yaml) or v2 "
                                   "(models/proactive_robot.yaml, its clock typed)", choices=("timed", "v2"))
    learning: str = setting("on", "choice", "whether our proactive robot learns her answers to its take-overs and "
                            "reminders across the tasks of a scenario (unseen-accepted: also counting a take-over the "
                            "task's end cut short as accepted; thompson: acting each task on answer rows drawn from "
                            "what it learned, not on their means)", choices=("on", "off", "unseen-accepted", "thompson"))
    prior_weight: float = setting(Prior.weight, "number", "the weight, in observations, of the designed answers the "
                                  "robot starts from (its reason: cobot_drake.collab.prior.Prior)", low=1e-6, high=1e6)
    hazards: str = setting("phases", "choice", "the timed model's hazard of losing the product: each phase's own (the "
                           "chance that the next decision comes after the last chance), or the late phase's only",
                           choices=("phases", "late"))
    last_chance: str = setting("on", "choice", "whether the timed robot also decides at its last chance to take over "
                               "when her step is still going on", choices=("on", "off"))
    late_takeovers: str = setting("off", "choice", "whether the timed robot may begin a take-over after its last "
                                  "chance, when the arm can no longer lift the product before it falls",
                                  choices=("off", "on"))
    belief: str = setting("exact", "choice", "how our proactive robot folds each observation into its belief: the "
                          "exact Bayes filter, or a particle filter of --particles states",
                          choices=("exact", "particles"))
    # 2000 particles: a state's share is then off by at most √(¼/2000) ≈ 1.1 points (one σ)
    particles: int = setting(2000, "count", "the particle filter's particles")
    pace: float = setting(1.0, "number", "scales every step length of the human (the robot's model is derived from the "
                          "same scaled timing)", low=0.1, high=10.0)
    step_lengths: str = setting("drawn", "choice", "her step lengths: drawn from the log-normals fitted to the logged "
                                "lengths (models/timing.yaml), or fixed at their medians", choices=("drawn", "fixed"))
    human: str = setting("simulated", "choice", "who plays the worker: the simulated types, or a person at the "
                         "Meshcat panel (needs --meshcat)", choices=("simulated", "operator"), scope="single")
    operator_fallback: str = setting("idle", "choice", "what an operator human does in a step nobody picked for: "
                                     "idle, or her type's policy", choices=("idle", "policy"), scope="single")
    har_noise_m: float | None = setting(None, "number", "HAR sensor noise σ in metres (default: the calibrated 0.022)",
                                        low=0.0, high=1.0, optional=True)
    trust_probability: float | None = setting(None, "number", "P(the human trusts the robot), per scenario", low=0.0,
                                              high=1.0, optional=True)
    t_max_s: float | None = setting(None, "number", "the task's time limit in seconds", low=1.0, high=3600.0,
                                    optional=True)
    models_dir: str | None = setting(None, "path", "a folder of model files (human types, schedule, ...): each "
                                     "replaces the shipped file of its name, the others stay", optional=True)
    human_models: tuple[tuple[str, str, tuple[str, ...] | None], ...] = setting(
        (), "human_models", "a human type from a POMDPX MDP, solved as the file defines it: "
        "TYPE=FILE[:terminal=GS,GF] (terminal: force these states terminal)", flag="--human-model")
    strict: bool = setting(False, "flag", "refuse a human type loaded from POMDPX that cannot finish a task alone "
                           "(default: warn on stderr)")
    period_s: float = setting(0.05, "period", "tick of the scheduler, human, planner and executor", low=1e-3, high=1.0,
                              flag=None, yaml=False)
    # one plant step per tick: the arm follows its executor's path about as closely as at 10 ms
    # (palm 7 mm off on average either way, 59 mm against 42 mm at worst over a 40-task run:
    # benchmarks/bench_diagram.py), and no task rule reads the plant (the same task logs)
    time_step_s: float = setting(0.05, "period", "the plant's time step", low=1e-4, high=0.1, flag=None, yaml=False)

    def __post_init__(self):
        for name, spec in FIELDS.items():
            object.__setattr__(self, name, spec.check(getattr(self, name)))

    @property
    def robot_settings(self):
        """This run's robot's settings, typed by its entry of :data:`ROBOT_SETTINGS`."""
        kind = ROBOT_SETTINGS[self.robot]
        return kind(**{name: getattr(self, name) for name in kind.__dataclass_fields__})

    def as_dict(self) -> dict:
        """Plain values (the planner as a mapping), e.g. for JSON."""
        d = dataclasses.asdict(self)
        d["planner"] = self.planner.as_dict()
        d["human_models"] = {t: {"file": f, "terminal": None if term is None else list(term)}
                             for t, f, term in self.human_models}
        return d


def _robot_of(name: str) -> str | None:
    """The robot whose typed settings hold field ``name`` (None: the world's, or every robot's)."""
    return next((robot for robot, kind in ROBOT_SETTINGS.items() if name in kind.__dataclass_fields__), None)


# every field's Field, from the dataclass: the YAML keys, the flags and their checks are this one list
FIELDS: dict[str, Field] = {f.name: Field(f.name, **f.metadata["setting"], robot=_robot_of(f.name))
                            for f in dataclasses.fields(ScenarioConfig)}


def field_names(*scopes: str) -> tuple[str, ...]:
    """The fields with a command-line flag whose scope is one of ``scopes`` (default: every scope)."""
    unknown = set(scopes) - set(SCOPES)
    if unknown:
        raise ValueError(f"unknown scope(s) {sorted(unknown)}; scopes: {', '.join(SCOPES)}")
    return tuple(n for n, f in FIELDS.items() if f.cli is not None and (not scopes or f.scope in scopes))


def settings_of_other_robots(cfg: ScenarioConfig) -> tuple[str, ...]:
    """The fields set away from their defaults that configure a robot other than ``cfg.robot``
    (each field's ``robot``): settings a single run of this robot would ignore."""
    defaults = ScenarioConfig.__dataclass_fields__
    return tuple(n for n, f in FIELDS.items() if f.robot is not None and f.robot != cfg.robot
                 and getattr(cfg, n) != defaults[n].default)


def check_files(cfg: ScenarioConfig, source=SOURCE) -> ScenarioConfig:
    """``cfg`` if every file and folder it names exists (the models folder, the robot's model, the
    reaction model, the human models and their types); else :class:`ConfigError` naming ``source``,
    the field and the value. The cell calls it when it is made; the command line before it runs."""
    if cfg.models_dir is not None and not Path(cfg.models_dir).is_dir():
        raise ConfigError(source, "models_dir", cfg.models_dir, "expected an existing folder")
    if cfg.robot_model is not None and not Path(cfg.robot_model).is_file():
        raise ConfigError(source, "robot_model", cfg.robot_model, "no such file")
    from .collab.reactions import reaction_models
    known_reactions = reaction_models(cfg.models_dir)
    if cfg.reactions not in known_reactions:
        raise ConfigError(source, "reactions", cfg.reactions, "no such reaction model; available: "
                          f"{', '.join(known_reactions)} (files reactions_NAME.yaml)")
    if cfg.human_models:
        from .collab.schedule import load_schedule
        from .collab.config import model_file
        known = load_schedule(model_file("schedule.yaml", cfg.models_dir)).type_names
        for type_name, file, _ in cfg.human_models:
            if type_name not in known:
                raise ConfigError(source, f"human_models.{type_name}", type_name,
                                  f"not a registered human type; registered: {', '.join(known)}")
            if not Path(file).is_file():
                raise ConfigError(source, f"human_models.{type_name}", file, "no such file")
    return cfg


def _with_source(source, exc: ConfigError) -> ConfigError:
    return ConfigError(source, exc.field, exc.value, exc.reason)


def _relative_to(folder: Path, spec):
    """A human model's file (``FILE`` or ``{file: FILE, ...}``) read from ``folder`` when relative."""
    if isinstance(spec, Mapping):
        return {**spec, "file": str(folder / str(spec["file"]))} if "file" in spec else spec
    return str(folder / str(spec))


def load_scenario(path, base: ScenarioConfig = ScenarioConfig()) -> ScenarioConfig:
    """A scenario YAML file over ``base``; relative paths are read from the file's folder, and the
    files it names must exist (:func:`check_files`). Errors name the file, the key and the value."""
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
        return check_files(dataclasses.replace(base, **values), path)
    except ConfigError as exc:
        raise _with_source(path, exc) from None

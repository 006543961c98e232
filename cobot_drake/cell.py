"""The cell's plain-Python parts for one scenario, built once from a :class:`~.scenario.ScenarioConfig`.

:func:`make_cell` derives every random stream from the scenario seed (one stream per concern:
the human, HAR sensor noise, the planner, the worker's body) and loads every model file from
``cfg.models_dir`` (default: the shipped models). The Drake station (:func:`.station.build_station`)
and the plant-free runner (:class:`.collab.episode.ScenarioRunner`) both start from it, so they
run the same objects on the same random numbers. Pure Python.
"""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass, replace

import numpy as np

from .collab.config import ConfigError
from .collab.har import GestureClassifier, HARConfig, Person
from .collab.human_types import HUMAN_ACTIONS, WORKING_STATES, HumanType, load_human_type_pomdpx, load_human_types
from .collab.human import Human
from .collab.schedule import Schedule, load_schedule
from .collab.reactions import load_reactions, reactions_file
from .collab.config import model_file
from .collab.layout import Layout, load_layout
from .collab.robot_models import load_pomdpx_robot, load_proactive_clock, load_proactive_model, \
    load_reactive_model, reactive_help_timeout
from .collab.robots import NullRobot, ProactiveRobot, ReactiveRobot, Robot
from .collab.timing import Timing, check_timing, load_timing
from .collab.task import TaskRules
from .scenario import ProactiveSettings, ReactiveSettings, ScenarioConfig, check_files


@dataclass
class Cell:
    config: ScenarioConfig
    rules: TaskRules
    layout: Layout
    human: Human
    person: Person
    types: dict[str, HumanType]
    recognizer: GestureClassifier | None  # None: the null robot, nothing observes her
    rng_har: np.random.Generator
    robot: Robot  # ProactiveRobot, ReactiveRobot or NullRobot (the human alone)

    @property
    def timing(self) -> Timing:
        return self.rules.timing


def make_cell(cfg: ScenarioConfig) -> Cell:
    """The human, the recognizer, the robot and the task rules of scenario ``cfg`` (the files it
    names are checked first: :func:`.scenario.check_files`)."""
    check_files(cfg)
    models = cfg.models_dir
    timing = world_timing(cfg)
    layout = load_layout(model_file("layout.yaml", models))
    rules = TaskRules(cfg.tasks, timing, belt_speed=layout.belt_speed(timing))
    # one stream per concern (a child of the seed keeps its stream whatever streams follow it)
    rng_human, rng_har, rng_planner, rng_person, rng_belief, rng_learning = (
        np.random.default_rng(s) for s in np.random.SeedSequence(cfg.seed).spawn(6))
    schedule = load_schedule(model_file("schedule.yaml", models))
    types = load_human_types(models, schedule)
    for name, file, terminal in cfg.human_models:
        types[name] = load_human_type_pomdpx(file, name, base=types[name], terminal=terminal)
        problems = check_human_type(types[name], cfg)
        if problems and cfg.strict:
            raise ConfigError(file, f"human_models.{name}", file, "; ".join(problems))
        for problem in problems:
            warnings.warn(f"human type '{name}' from {file}: {problem}", HumanModelWarning, stacklevel=2)
    reactions = load_reactions(reactions_file(cfg.reactions, models))
    if cfg.trust_probability is not None:
        reactions = replace(reactions, trust_probability=cfg.trust_probability)
    human = Human.create(rng_human, types, reactions, schedule)
    if cfg.human == "operator":
        from .collab.operator import OperatorChoices
        human.chooser = OperatorChoices(cfg.operator_fallback)
    person = Person.sample(rng_person)
    robot = make_robot(cfg, timing, RobotStreams(rng_planner, rng_belief, rng_learning))
    recognizer = None  # the null robot sees nothing
    if not isinstance(robot, NullRobot):
        har = HARConfig() if cfg.har_noise_m is None else HARConfig(sensor_noise_m=cfg.har_noise_m)
        recognizer = GestureClassifier(har, oracle=cfg.har == "oracle")
    return Cell(cfg, rules, layout, human, person, types, recognizer, rng_har, robot)


def world_timing(cfg: ScenarioConfig) -> Timing:
    """The timing the cell of ``cfg`` runs on: ``timing.yaml`` of its models, with the scenario's
    t_max and pace applied and checked again (:func:`.collab.timing.check_timing`); an error then
    names the file with the scenario's change, e.g. ``.../timing.yaml with t_max_s = 2``."""
    timing = load_timing(model_file("timing.yaml", cfg.models_dir))
    changes = ([f"t_max_s = {cfg.t_max_s:g}"] if cfg.t_max_s is not None else []) + \
        ([f"pace = {cfg.pace:g}"] if cfg.pace != 1.0 else [])
    if cfg.t_max_s is not None:
        timing = replace(timing, t_max=cfg.t_max_s)
    timing = replace(timing.scaled(cfg.pace), drawn=timing.drawn and cfg.step_lengths == "drawn")
    if changes:
        timing = check_timing(replace(timing, source=f"{timing.source} with {', '.join(changes)}"))
    return timing


def check_world(cfg: ScenarioConfig) -> ScenarioConfig:
    """``cfg`` if its cell's timing holds, and its robot's model can be derived from it (the timed
    proactive model); else the :class:`ConfigError` of the first that does not. Cheap: a study
    calls it for each condition before any run."""
    timing = world_timing(cfg)
    s = cfg.robot_settings
    if cfg.robot == "proactive" and s.robot_model is None and s.proactive_model == "timed":
        from .collab.timed_model import derive
        derive(timing)
    return cfg


def scenario_runner(cfg: ScenarioConfig):
    """The plant-free runner of the cell that ``cfg`` makes."""
    from .collab.episode import ScenarioRunner
    return ScenarioRunner(make_cell(cfg))


@dataclass(frozen=True)
class RobotStreams:
    """The robot's random streams, one per concern, each derived from the scenario's seed."""

    planner: np.random.Generator
    belief: np.random.Generator  # the particle filter's
    learning: np.random.Generator  # Thompson sampling's draws from what it learned


def make_robot(cfg: ScenarioConfig, timing: Timing, streams: RobotStreams):
    """The scenario's robot, made by its entry of :data:`ROBOT_BUILDERS` from its typed settings
    (:attr:`.scenario.ScenarioConfig.robot_settings`)."""
    return ROBOT_BUILDERS[cfg.robot](cfg.robot_settings, cfg, timing, streams)


def _reactive_robot(s: ReactiveSettings, cfg: ScenarioConfig, timing: Timing, streams: RobotStreams) -> ReactiveRobot:
    """The reactive rules and MDP."""
    path = model_file("reactive_robot.yaml", cfg.models_dir)
    return ReactiveRobot(load_reactive_model(path, model_file("robot_rewards.yaml", cfg.models_dir)),
                         reactive_help_timeout(path), s.reactive_rules)


def _proactive_robot(s: ProactiveSettings, cfg: ScenarioConfig, timing: Timing, streams: RobotStreams) -> ProactiveRobot:
    """The proactive POMDP with its planner (our timed model derived from ``timing``, our v2 model,
    or a POMDPX file), learning her answers where ``s.learning`` says so (our models only), its
    belief updated by the filter ``s.belief`` names (the particle filter draws from its own stream)."""
    from .collab.prior import Prior
    from .collab.timed_model import AnswerLearner, load_timed_proactive_model
    from .pomdp.planners import PlannerFactory
    models = cfg.models_dir
    rewards = model_file("robot_rewards.yaml", models)
    code, learner = None, None
    if s.robot_model is not None:
        model, code = load_pomdpx_robot(s.robot_model)
        clock = load_proactive_clock(timing.t_max, model_file("proactive_robot.yaml", models))
    elif s.proactive_model == "v2":
        path = model_file("proactive_robot.yaml", models)
        model, clock = load_proactive_model(path, rewards), load_proactive_clock(timing.t_max, path)
    else:
        model, clock, derived = load_timed_proactive_model(timing, model_file("proactive_timed.yaml", models), rewards,
                                                           hazards=s.hazards)
    if s.robot_model is None and s.learning != "off":
        learner = AnswerLearner(model, Prior(s.prior_weight), count_unseen=s.learning == "unseen-accepted",
                                rng=streams.learning if s.learning == "thompson" else None)

    planner_for = PlannerFactory(s.planner.kind, streams.planner, dict(s.planner.settings))
    timed = s.robot_model is None and s.proactive_model == "timed"
    # the last decision at which a take-over lands, four ticks before the last chance: the decision,
    # the arm's start, its status and the product's place each take a tick before the lift counts.
    # The timed robot also decides then, and starts no take-over later
    deadline = derived.last_chance_s - 4 * cfg.period_s if timed else None
    last_chance = deadline if s.last_chance == "on" else None
    updater = None  # the exact filter
    if s.belief == "particles":
        from .pomdp.belief import Recovery
        from .pomdp.planning import ParticleUpdater
        updater = ParticleUpdater(s.particles, streams.belief, Recovery.LIKELIHOOD)
    return ProactiveRobot(model, planner_for(model), observation_code=code, clock=clock, learner=learner,
                          planner_for=planner_for, plan_while_waiting=timed, phase_from_clock=timed,
                          last_chance_s=last_chance, takeover_deadline_s=deadline if s.late_takeovers == "off" else None,
                          updater=updater)


# each robot of the schema and how the cell makes it from its typed settings (scenario.ROBOT_SETTINGS)
ROBOT_BUILDERS = {"proactive": _proactive_robot, "reactive": _reactive_robot,
                  "none": lambda s, cfg, timing, streams: NullRobot()}


class HumanModelWarning(UserWarning):
    """A human type loaded from a file looks unable to do the task (see :func:`check_human_type`)."""


def check_human_type(t: HumanType, cfg: ScenarioConfig, tasks: int = 10) -> list[str]:
    """Why type ``t`` could not finish a task alone, if it could not: it (almost) never chooses
    graspAttempt in any working state (under 1 % everywhere), or it wins none of ``tasks``
    human-alone tasks (tasks 1..n, when grasps seldom fail) on the plant-free runner."""
    from .collab.episode import ScenarioRunner
    problems = []
    grasp = HUMAN_ACTIONS.index("graspAttempt")
    chance = {s: float(t.policy[t.mdp.state_index(s), grasp]) for s in WORKING_STATES}
    if max(chance.values()) < 0.01:
        likely = {s: HUMAN_ACTIONS[int(t.policy[t.mdp.state_index(s)].argmax())] for s in WORKING_STATES}
        problems.append("it never chooses graspAttempt in a working state (most likely: "
                        + ", ".join(f"{s} → {a}" for s, a in likely.items()) + ")")
    alone = dataclasses.replace(cfg, robot="none", tasks=tasks, seed=0, human_models=())
    cell = make_cell(alone)
    cell.human.types = {t.name: t}
    cell.human.schedule = Schedule({}, cell.human.schedule.grasp_failure, t.name)
    won = sum(log.outcome == "success" for log in ScenarioRunner(cell).run())
    if won == 0:
        problems.append(f"alone it won none of {tasks} tasks (every one failed at t_max)")
    return problems

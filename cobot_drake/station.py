"""The one place that builds the Diagram: the inspection cell plant and the five systems.

    plant (conveyor cell + arm) ─ scene graph ─ [Meshcat]
    TaskScheduler → task_info → HumanSimulator → human_step, joints → ActivityRecognizer → recognized
    → RobotPlanner → decision → RobotExecutor → arm_desired_state → plant;  arm_status → human, scene
    Scene (product + mannequin) → product_status → TaskScheduler, RobotPlanner;  ScenarioLogger reads all

Systems are added with AddNamedSystem and connected by port name only.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.multibody.tree import PdControllerGains
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource
from pydrake.common.value import AbstractValue

from .collab.har import ActivityRecognizer as Recognizer, HARConfig, Person
from .collab.human import Human, default_human_types, load_reactions, load_schedule
from .collab.messages import Decision, Recognized
from .collab.robot_models import load_proactive_clock, load_proactive_model, load_reactive_model, reactive_help_timeout
from .collab.robots import ProactiveRobot, ReactiveRobot, load_timing
from .pomdp import DESPOT, DESPOTConfig, AlphaVectorPolicy, solve
from .resources import make_parser, models_dir
from .systems.activity_recognizer import ActivityRecognizer
from .systems.human_simulator import HumanSimulator
from .systems.logger import ScenarioLogger
from .systems.robot_executor import RobotExecutor
from .systems.robot_planner import RobotPlanner
from .systems.scene import Scene
from .systems.task_scheduler import TaskScheduler

ARM_BASE = RigidTransform([0.0, 0.55, 0.8])


@dataclass(frozen=True)
class StationConfig:
    robot: str = "proactive"  # proactive | reactive | none
    tasks: int = 40
    seed: int = 0
    har: str = "model"  # model | oracle
    planner: str = "despot"  # despot | offline (proactive robot only)
    despot_scenarios: int = 200
    despot_trials: int = 30  # trial cap per decision: results depend on the seed only
    har_noise_m: float | None = None  # None: the calibrated default
    trust_probability: float | None = None
    t_max_s: float | None = None
    period_s: float = 0.05  # tick of the scheduler, human, planner and executor
    time_step_s: float = 0.01  # plant
    human_models: tuple[tuple[str, object], ...] = ()  # (type, HumanType) overrides


@dataclass
class Station:
    diagram: object
    plant: object
    scene_graph: object
    scheduler: TaskScheduler
    logger: ScenarioLogger
    config: StationConfig
    systems: dict = field(default_factory=dict)
    simulated_s: float = 0.0  # simulator time at the end of the last run

    def run(self, realtime: bool = False):
        """Simulate until the scheduler's monitor ends the scenario; returns the task logs.

        Every task ends by t_max + drop time, so reaching the horizon first is a bug, reported."""
        sim = Simulator(self.diagram)
        sim.set_monitor(self.scheduler.monitor)
        if realtime:
            sim.set_target_realtime_rate(1.0)
        sim.Initialize()
        horizon = self.config.tasks * (self.scheduler.t_max + 10.0) + 10.0
        sim.AdvanceTo(horizon)
        self.simulated_s = sim.get_context().get_time()
        if len(self.logger.tasks) != self.config.tasks:
            raise RuntimeError(f"simulation reached {horizon:.0f} s with {len(self.logger.tasks)} of "
                               f"{self.config.tasks} tasks logged")
        return self.logger.tasks


def build_station(cfg: StationConfig, meshcat=None, on_task=None) -> Station:
    if cfg.robot not in ("proactive", "reactive", "none"):
        raise ValueError(f"robot must be proactive, reactive or none, got {cfg.robot!r}")
    timing = load_timing()
    if cfg.t_max_s is not None:
        timing = replace(timing, t_max=cfg.t_max_s)
    seeds = np.random.SeedSequence(cfg.seed).spawn(4)
    rng_human, rng_har, rng_planner, rng_person = (np.random.default_rng(s) for s in seeds)
    types = dict(default_human_types())
    types.update(dict(cfg.human_models))
    reactions = load_reactions()
    if cfg.trust_probability is not None:
        reactions = replace(reactions, trust_probability=cfg.trust_probability)
    human = Human.create(rng_human, types, reactions, load_schedule())
    person = Person.sample(rng_person)

    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlant(
        MultibodyPlantConfig(time_step=cfg.time_step_s, discrete_contact_approximation="lagged"), builder)
    parser = make_parser(plant)
    parser.AddModels(url="package://cobot_drake/cell.sdf")
    arm, = parser.AddModels(url="package://cobot_drake/arm.sdf")
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("base", arm), ARM_BASE)
    plant.Finalize()
    for idx in plant.GetJointActuatorIndices(arm):  # after Finalize (see DRAKE-NOTES)
        plant.get_joint_actuator(idx).set_controller_gains(PdControllerGains(p=600.0, d=40.0))

    p = cfg.period_s
    scheduler = builder.AddNamedSystem("task_scheduler", TaskScheduler(cfg.tasks, timing.t_max, p))
    human_sim = builder.AddNamedSystem("human_simulator", HumanSimulator(human, timing, person, p))
    palm = plant.GetBodyByName("palm", arm).index()
    scene = builder.AddNamedSystem("scene", Scene(scene_graph, models_dir() / "products.sdf",
                                                  models_dir() / "mannequin.sdf", timing, person, p, palm))
    executor = builder.AddNamedSystem("robot_executor", RobotExecutor(timing, p))
    systems = {"task_scheduler": scheduler, "human_simulator": human_sim, "scene": scene, "robot_executor": executor}

    reward_fn = None
    if cfg.robot == "none":
        no_decision = builder.AddNamedSystem("no_decision", ConstantValueSource(AbstractValue.Make(Decision())))
        no_recognition = builder.AddNamedSystem("no_recognition", ConstantValueSource(AbstractValue.Make(Recognized())))
        builder.Connect(no_decision.get_output_port(), executor.GetInputPort("decision"))
        builder.Connect(no_recognition.get_output_port(), executor.GetInputPort("recognized"))
    else:
        cfg_har = HARConfig() if cfg.har_noise_m is None else HARConfig(sensor_noise_m=cfg.har_noise_m)
        har = builder.AddNamedSystem("activity_recognizer",
                                     ActivityRecognizer(Recognizer(cfg_har, oracle=cfg.har == "oracle"), rng_har))
        robot = _make_robot(cfg, rng_planner, timing.t_max)
        reward_fn = robot.reward
        planner = builder.AddNamedSystem("robot_planner", RobotPlanner(robot, p))
        systems.update(activity_recognizer=har, robot_planner=planner)
        builder.Connect(human_sim.GetOutputPort("joints"), har.GetInputPort("joints"))
        builder.Connect(human_sim.GetOutputPort("human_step"), har.GetInputPort("human_step"))
        builder.Connect(har.GetOutputPort("recognized"), planner.GetInputPort("recognized"))
        builder.Connect(har.GetOutputPort("recognized"), executor.GetInputPort("recognized"))
        builder.Connect(scene.GetOutputPort("product_status"), planner.GetInputPort("product_status"))
        builder.Connect(scheduler.GetOutputPort("task_info"), planner.GetInputPort("task_info"))
        builder.Connect(executor.GetOutputPort("arm_status"), planner.GetInputPort("arm_status"))
        builder.Connect(planner.GetOutputPort("decision"), executor.GetInputPort("decision"))

    builder.Connect(scheduler.GetOutputPort("task_info"), human_sim.GetInputPort("task_info"))
    builder.Connect(executor.GetOutputPort("arm_status"), human_sim.GetInputPort("arm_status"))
    builder.Connect(scheduler.GetOutputPort("task_info"), executor.GetInputPort("task_info"))
    builder.Connect(scheduler.GetOutputPort("task_info"), scene.GetInputPort("task_info"))
    builder.Connect(human_sim.GetOutputPort("human_step"), scene.GetInputPort("human_step"))
    builder.Connect(human_sim.GetOutputPort("joints"), scene.GetInputPort("joints"))
    builder.Connect(executor.GetOutputPort("arm_status"), scene.GetInputPort("arm_status"))
    builder.Connect(plant.get_body_poses_output_port(), scene.GetInputPort("body_poses"))
    builder.Connect(scene.GetOutputPort("geometry_pose"), scene_graph.get_source_pose_port(scene.source_id))
    builder.Connect(scene.GetOutputPort("product_status"), scheduler.GetInputPort("product_status"))
    builder.Connect(executor.GetOutputPort("arm_desired_state"), plant.get_desired_state_input_port(arm))

    logger = builder.AddNamedSystem("logger", ScenarioLogger(p, None if cfg.robot == "none" else cfg.robot,
                                                             reward_fn, on_task))
    builder.Connect(scheduler.GetOutputPort("task_info"), logger.GetInputPort("task_info"))
    builder.Connect(scene.GetOutputPort("product_status"), logger.GetInputPort("product_status"))
    for name in ("resolved_steps", "finished_task"):
        builder.Connect(human_sim.GetOutputPort(name), logger.GetInputPort(name))
    builder.Connect(executor.GetOutputPort("executed_actions"), logger.GetInputPort("executed_actions"))
    if cfg.robot == "none":
        empty = builder.AddNamedSystem("no_decisions", ConstantValueSource(AbstractValue.Make(())))
        builder.Connect(empty.get_output_port(), logger.GetInputPort("decisions"))
    else:
        builder.Connect(systems["robot_planner"].GetOutputPort("decisions"), logger.GetInputPort("decisions"))

    if meshcat is not None:
        from pydrake.geometry import MeshcatVisualizer
        from .systems.meshcat_display import MeshcatDisplay
        MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat)
        if cfg.robot != "none":
            planner = systems["robot_planner"]
            display = builder.AddNamedSystem("meshcat_display", MeshcatDisplay(meshcat, planner.states))
            builder.Connect(planner.GetOutputPort("belief"), display.GetInputPort("belief"))
            builder.Connect(human_sim.GetOutputPort("human_step"), display.GetInputPort("human_step"))
    diagram = builder.Build()
    diagram.set_name("cobot_cell")
    return Station(diagram, plant, scene_graph, scheduler, logger, cfg, systems)


def _make_robot(cfg: StationConfig, rng, t_max_s: float):
    if cfg.robot == "reactive":
        return ReactiveRobot(load_reactive_model(), reactive_help_timeout())
    model, clock = load_proactive_model(), load_proactive_clock(t_max_s)
    if cfg.planner == "offline":
        return ProactiveRobot(model, AlphaVectorPolicy(solve(model, time_limit=30.0, target_gap=0.02)), clock=clock)
    if cfg.planner != "despot":
        raise ValueError(f"planner must be despot or offline, got {cfg.planner!r}")
    return ProactiveRobot(model, DESPOT(model, rng, DESPOTConfig(scenarios=cfg.despot_scenarios, budget_s=None,
                                                                 max_trials=cfg.despot_trials)), clock=clock)

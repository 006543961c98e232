"""The one place that builds the Diagram: the inspection cell plant and the systems.

    plant (conveyor cell + arm) ─ scene graph ─ [Meshcat]
    TaskScheduler → task_info → HumanSimulator → body, joints → ActivityRecognizer → recognized
    → RobotPlanner → decision → RobotExecutor → arm_desired_state → plant;  arm_status → human, scene
    Scene (product + mannequin) → product_status → TaskScheduler, RobotPlanner
    HumanSimulator → ground_truth, resolved_steps → ScenarioLogger, [MeshcatDisplay] (never the robot)

Systems are added with AddNamedSystem and connected by port name only. Each system runs a process
of :mod:`cobot_drake.collab.processes` on the objects of :func:`cobot_drake.cell.make_cell`, exactly
as the plant-free runner (:mod:`cobot_drake.collab.episode`) does.

    station = build_station(ScenarioConfig(robot="reactive", tasks=5, seed=1))
    logs = station.run()          # one TaskLog per task
"""

from __future__ import annotations

from dataclasses import dataclass, field

from pydrake.math import RigidTransform
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.multibody.tree import PdControllerGains
from pydrake.systems.analysis import Simulator, SimulatorStatus
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import ConstantValueSource
from pydrake.common.value import AbstractValue

from .cell import make_cell
from .collab.arm_motion import ArmPoses
from .collab.human_types import HUMAN_ACTIONS, HUMAN_STATES
from .collab.messages import Decision, Recognized
from .collab.processes import ExecutorProcess, HumanProcess, RecognizerProcess
from .collab.task import Product
from .collab.config import shipped_models_dir
from .resources import make_parser
from .scenario import ScenarioConfig
from .systems.activity_recognizer import ActivityRecognizer
from .systems.human_simulator import HumanSimulator
from .systems.logger import ScenarioLogger
from .systems.robot_executor import RobotExecutor
from .systems.robot_planner import RobotPlanner
from .systems.scene import Scene
from .systems.task_scheduler import TaskScheduler


@dataclass
class Station:
    diagram: object
    plant: object
    scene_graph: object
    scheduler: TaskScheduler
    logger: ScenarioLogger
    config: ScenarioConfig
    systems: dict = field(default_factory=dict)
    simulated_s: float = 0.0  # simulator time at the end of the last run
    cell: object = None  # the plain-Python parts (cobot_drake.cell.Cell)
    extras: object = None  # what build_station's ``extend`` returned
    simulator: object = None  # the Simulator of the last run

    def run(self, realtime_rate: float = 0.0):
        """Simulate until the scheduler's monitor ends the scenario; returns the task logs.
        ``realtime_rate``: simulated seconds per wall-clock second (0: as fast as possible).

        Every task ends by t_max + drop time, so a run that stops any other way (the horizon, a
        system's failure) is an error, reported with the simulator's own message."""
        sim = Simulator(self.diagram)
        sim.set_monitor(self.scheduler.monitor)
        if realtime_rate > 0:
            sim.set_target_realtime_rate(realtime_rate)
        sim.Initialize()
        horizon = self.config.tasks * (self.scheduler.rules.timing.t_max + 10.0) + 10.0
        status = sim.AdvanceTo(horizon)
        self.simulator = sim  # kept: its context holds every system's final state (and a logger's log)
        self.simulated_s = sim.get_context().get_time()
        if status.reason() != SimulatorStatus.ReturnReason.kReachedTerminationCondition:
            raise RuntimeError(f"simulation stopped at {self.simulated_s:.1f} s before the scenario ended, with "
                               f"{len(self.logger.tasks)} of {self.config.tasks} tasks logged: {status.FormatMessage()}")
        if len(self.logger.tasks) != self.config.tasks:
            raise RuntimeError(f"the scenario ended with {len(self.logger.tasks)} of {self.config.tasks} tasks logged")
        return self.logger.tasks


def add_cell_plant(builder, time_step_s: float, layout):
    """The cell's finalized plant (conveyor cell welded, the arm on its base with PD-controlled
    actuators) and scene graph, added to ``builder``: (plant, scene_graph, arm model instance)."""
    plant, scene_graph = AddMultibodyPlant(
        MultibodyPlantConfig(time_step=time_step_s, discrete_contact_approximation="lagged"), builder)
    parser = make_parser(plant)
    parser.AddModels(url="package://cobot_drake/cell.sdf")
    arm, = parser.AddModels(url="package://cobot_drake/arm.sdf")
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("base", arm), RigidTransform(layout.arm_base))
    plant.Finalize()
    for idx in plant.GetJointActuatorIndices(arm):  # after Finalize (see DRAKE-NOTES)
        plant.get_joint_actuator(idx).set_controller_gains(PdControllerGains(p=600.0, d=40.0))
    return plant, scene_graph, arm


def build_station(cfg: ScenarioConfig, meshcat=None, on_task=None, extend=None, illustration=None) -> Station:
    """The cell's Diagram for scenario ``cfg``: the plant, the scene and the named systems.

    ``meshcat`` (a pydrake ``Meshcat``) adds the visualizer and the belief display; ``on_task``
    is called with each TaskLog as its task ends. ``extend(builder, systems)``, if given, is
    called before the diagram is built, to add systems of your own (a logger on a port, say;
    ``systems`` maps names to the station's systems); what it returns is ``station.extras``.
    ``illustration``: register the products' and the mannequin's geometry with the scene graph
    (default: when ``meshcat`` is given; pass True for a visualizer of your own). Build a fresh
    station for every run."""
    if illustration is None:
        illustration = meshcat is not None
    cell = make_cell(cfg)
    layout, timing = cell.layout, cell.timing

    builder = DiagramBuilder()
    plant, scene_graph, arm = add_cell_plant(builder, cfg.time_step_s, layout)

    p = cfg.period_s
    scheduler = builder.AddNamedSystem("task_scheduler", TaskScheduler(cell.rules, p))
    human_sim = builder.AddNamedSystem("human_simulator", HumanSimulator(HumanProcess(timing, cell.person),
                                                                         cell.human, p))
    palm = plant.GetBodyByName("palm", arm).index()
    scene = builder.AddNamedSystem("scene", Scene(scene_graph, shipped_models_dir() / "products.sdf",
                                                  shipped_models_dir() / "mannequin.sdf", Product(cell.rules), layout,
                                                  cell.person, p, palm, illustration=illustration))
    executor = builder.AddNamedSystem("robot_executor",
                                      RobotExecutor(ExecutorProcess(timing, ArmPoses.from_layout(layout)), p))
    # the arm starts where the executor first wants it, not swinging there
    plant.SetDefaultPositions(arm, executor.initial_joint_positions())
    systems = {"task_scheduler": scheduler, "human_simulator": human_sim, "scene": scene, "robot_executor": executor}
    connect = lambda a, out, b, inp: builder.Connect(a.GetOutputPort(out), b.GetInputPort(inp))  # noqa: E731

    reward_fn = None
    if cell.robot is None:
        no_decision = builder.AddNamedSystem("no_decision", ConstantValueSource(AbstractValue.Make(Decision())))
        no_recognition = builder.AddNamedSystem("no_recognition", ConstantValueSource(AbstractValue.Make(Recognized())))
        builder.Connect(no_decision.get_output_port(), executor.GetInputPort("decision"))
        builder.Connect(no_recognition.get_output_port(), executor.GetInputPort("recognized"))
    else:
        har = builder.AddNamedSystem("activity_recognizer",
                                     ActivityRecognizer(RecognizerProcess(cell.recognizer, timing.perception_delay),
                                                        cell.rng_har))
        reward_fn = cell.robot.reward
        planner = builder.AddNamedSystem("robot_planner", RobotPlanner(cell.robot, p))
        systems.update(activity_recognizer=har, robot_planner=planner)
        connect(human_sim, "joints", har, "joints")
        connect(human_sim, "body", har, "body")
        if har.oracle:
            connect(human_sim, "ground_truth", har, "ground_truth")
        connect(har, "recognized", planner, "recognized")
        connect(har, "recognized", executor, "recognized")
        connect(scene, "product_status", planner, "product_status")
        connect(scheduler, "task_info", planner, "task_info")
        connect(executor, "arm_status", planner, "arm_status")
        connect(planner, "decision", executor, "decision")

    connect(scheduler, "task_info", human_sim, "task_info")
    connect(executor, "arm_status", human_sim, "arm_status")
    connect(scheduler, "task_info", executor, "task_info")
    connect(scheduler, "task_info", scene, "task_info")
    connect(human_sim, "body", scene, "body")
    connect(human_sim, "joints", scene, "joints")
    connect(executor, "arm_status", scene, "arm_status")
    builder.Connect(plant.get_body_poses_output_port(), scene.GetInputPort("body_poses"))
    if scene.source_id is not None:
        builder.Connect(scene.GetOutputPort("geometry_pose"), scene_graph.get_source_pose_port(scene.source_id))
    connect(scene, "product_status", scheduler, "product_status")
    builder.Connect(executor.GetOutputPort("arm_desired_state"), plant.get_desired_state_input_port(arm))

    kind = None if cell.robot is None else cell.robot.kind
    logger = builder.AddNamedSystem("logger", ScenarioLogger(p, kind, reward_fn, on_task))
    connect(scheduler, "task_info", logger, "task_info")
    connect(scene, "product_status", logger, "product_status")
    for name in ("resolved_steps", "finished_task"):
        connect(human_sim, name, logger, name)
    connect(executor, "executed_actions", logger, "executed_actions")
    if cell.robot is None:
        empty = builder.AddNamedSystem("no_decisions", ConstantValueSource(AbstractValue.Make(())))
        builder.Connect(empty.get_output_port(), logger.GetInputPort("decisions"))
    else:
        connect(systems["robot_planner"], "decisions", logger, "decisions")

    if meshcat is not None:
        from pydrake.geometry import MeshcatVisualizer
        from .systems.meshcat_display import MeshcatDisplay
        MeshcatVisualizer.AddToBuilder(builder, scene_graph, meshcat)
        from .systems.camera_buttons import CameraButtons
        systems["camera_buttons"] = builder.AddNamedSystem("camera_buttons", CameraButtons(meshcat,
                                                                                        cell.layout.worker_at))
        if cell.human.chooser is not None:  # a person plays the worker at the Meshcat panel
            from .systems.operator_panel import OperatorPanel
            systems["operator_panel"] = builder.AddNamedSystem("operator_panel", OperatorPanel(meshcat,
                                                                                            cell.human.chooser))
        if cell.robot is not None:
            planner = systems["robot_planner"]
            colours = {name: t.colour for name, t in cell.types.items()}
            display = builder.AddNamedSystem("meshcat_display", MeshcatDisplay(
                meshcat, planner.states, colours, actions=cell.robot.model.actions, tasks=cfg.tasks,
                worker_actions=HUMAN_ACTIONS, worker_states=HUMAN_STATES))
            connect(planner, "belief", display, "belief")
            connect(human_sim, "ground_truth", display, "ground_truth")
            connect(scheduler, "task_info", display, "task_info")
            connect(planner, "decision", display, "decision")
    extras = None if extend is None else extend(builder, {**systems, "plant": plant, "logger": logger})
    diagram = builder.Build()
    diagram.set_name("cobot_cell")
    return Station(diagram, plant, scene_graph, scheduler, logger, cfg, systems, cell=cell, extras=extras)

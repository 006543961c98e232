"""The one place that builds the Diagram: the inspection cell plant and the systems.

    plant (conveyor cell + arm) ─ scene graph ─ [Meshcat]
    TaskScheduler → task_info → HumanSimulator → body, joints → ActivityRecognizer → recognized
    → RobotPlanner → decision → RobotExecutor → arm_desired_state → plant;  arm_status → human, scene
    Scene (product + mannequin) → product_status → TaskScheduler, RobotPlanner
    HumanSimulator → ground_truth, resolved_steps → ScenarioLogger, [MeshcatDisplay] (never the robot)

:func:`add_station` adds the cell to a builder (the human alone runs the null robot, with the same
ports), :func:`add_meshcat` composes the viewer's add-ons onto it, and :func:`build_station` does
both and exports the ports of :data:`EXPORTED`. Each system runs a process of
:mod:`cobot_drake.collab.processes` on the objects of :func:`cobot_drake.cell.make_cell`, exactly
as the plant-free runner (:mod:`cobot_drake.collab.episode`) does, and keeps its state in the Context.

    station = build_station(ScenarioConfig(robot="reactive", tasks=5, seed=1))
    logs, simulator = simulate(station)   # one TaskLog per task; again from a fresh Context: the same logs
"""

from __future__ import annotations

from dataclasses import dataclass, field

from pydrake.math import RigidTransform
from pydrake.multibody.plant import AddMultibodyPlant, MultibodyPlantConfig
from pydrake.multibody.tree import PdControllerGains
from pydrake.systems.analysis import Simulator, SimulatorStatus
from pydrake.systems.framework import DiagramBuilder

from .cell import make_cell
from .collab.arm_motion import ArmPoses
from .collab.human_types import HUMAN_ACTIONS, HUMAN_STATES
from .collab.messages import Recognized
from .collab.processes import ExecutorProcess, HumanProcess, RecognizerProcess
from .collab.task import Product
from .collab.config import shipped_models_dir
from .resources import add_shipped_model, make_parser
from .scenario import ScenarioConfig
from .systems.activity_recognizer import ActivityRecognizer
from .systems.constant_source import ConstantAbstractSource
from .systems.human_simulator import HumanSimulator
from .systems.logger import ScenarioLogger
from .systems.robot_executor import RobotExecutor
from .systems.robot_planner import RobotPlanner
from .systems.scene import Scene
from .systems.task_scheduler import TaskScheduler


@dataclass
class Station:
    """The built cell: its Diagram (with the ports of :data:`EXPORTED` exported), the plant, and
    the named systems. Its runs' state lives in their Contexts: simulate it with :func:`simulate`,
    as often as you like, each time from a fresh Context."""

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
        """:func:`simulate` this station from a fresh Context; keeps the simulator and its end time."""
        logs, self.simulator = simulate(self, realtime_rate)
        self.simulated_s = self.simulator.get_context().get_time()
        return logs


def simulate(station: Station, realtime_rate: float = 0.0, context=None):
    """Simulate ``station`` from ``context`` (default: a fresh one) until every task is logged;
    returns (task logs, the Simulator). ``realtime_rate``: simulated seconds per wall-clock second
    (0: as fast as possible).

    Every task ends by t_max + drop time, so a run that stops any other way (the horizon, a
    system's failure) is an error, reported with the simulator's own message."""
    from pydrake.systems.framework import EventStatus
    logger, n = station.logger, station.config.tasks
    sim = Simulator(station.diagram, context if context is not None else station.diagram.CreateDefaultContext())

    def monitor(root):  # the scheduler ended the last task, and the logger has logged every task
        return station.scheduler.monitor(root) if len(logger.tasks(root)) == n else EventStatus.DidNothing()
    sim.set_monitor(monitor)
    if realtime_rate > 0:
        sim.set_target_realtime_rate(realtime_rate)
    sim.Initialize()
    horizon = n * (station.scheduler.rules.timing.t_max + 10.0) + 10.0
    status = sim.AdvanceTo(horizon)
    logs = list(logger.tasks(sim.get_context()))
    if status.reason() != SimulatorStatus.ReturnReason.kReachedTerminationCondition:
        raise RuntimeError(f"simulation stopped at {sim.get_context().get_time():.1f} s before the scenario ended, "
                           f"with {len(logs)} of {n} tasks logged: {status.FormatMessage()}")
    return logs, sim


def add_cell_plant(builder, time_step_s: float, layout):
    """The cell's finalized plant (conveyor cell welded, the arm on its base with PD-controlled
    actuators) and scene graph, added to ``builder``: (plant, scene_graph, arm model instance)."""
    # The plant's step is a discrete update, after the tick's process updates, not an unrestricted
    # update beside them: a tick on which no process changes anything then writes no state back.
    # The executor sends the arm at a change's tick the motion it replaced
    # (ExecutorProcess.commanded), so the arm's states are those of a step taken before the updates.
    plant, scene_graph = AddMultibodyPlant(
        MultibodyPlantConfig(time_step=time_step_s, discrete_contact_approximation="lagged",
                             use_sampled_output_ports=False), builder)
    parser = make_parser(plant)
    add_shipped_model(parser, "cell.sdf")
    arm, = add_shipped_model(parser, "arm.sdf")
    plant.WeldFrames(plant.world_frame(), plant.GetFrameByName("base", arm), RigidTransform(layout.arm_base))
    plant.Finalize()
    for idx in plant.GetJointActuatorIndices(arm):  # after Finalize (see DRAKE-NOTES)
        plant.get_joint_actuator(idx).set_controller_gains(PdControllerGains(p=600.0, d=40.0))
    return plant, scene_graph, arm


# the station's exported output ports, by the name they are exported under: (system, its port;
# None: its only output: "recognized_by" is the recognizer, or the null robot's nothing-recognised source)
EXPORTED = {"task_info": ("task_scheduler", "task_info"), "ground_truth": ("human_simulator", "ground_truth"),
            "decision": ("robot_planner", "decision"), "belief": ("robot_planner", "belief"),
            "arm_status": ("robot_executor", "arm_status"), "product_status": ("scene", "product_status"),
            "recognized": ("recognized_by", None)}


def build_station(cfg: ScenarioConfig, meshcat=None, on_task=None, extend=None, illustration=None) -> Station:
    """The cell's Diagram for scenario ``cfg``: :func:`add_station` on a new builder, the Meshcat
    add-ons (:func:`add_meshcat`) when ``meshcat`` (a pydrake ``Meshcat``) is given, and
    ``extend(builder, systems)``, if given, to add systems of your own (a logger on a port, say;
    ``systems`` maps names to the station's systems); what it returns is ``station.extras``.
    ``on_task`` is called with each TaskLog as its task ends. ``illustration``: register the
    products' and the mannequin's geometry with the scene graph (default: when ``meshcat`` is
    given; pass True for a visualizer of your own)."""
    builder = DiagramBuilder()
    station = add_station(builder, cfg, on_task, meshcat is not None if illustration is None else illustration)
    if meshcat is not None:
        add_meshcat(builder, station, meshcat)
    station.extras = None if extend is None else extend(builder, {**station.systems, "plant": station.plant,
                                                                  "logger": station.logger})
    for name, (system, port) in EXPORTED.items():
        sys_ = station.systems[system]
        builder.ExportOutput(sys_.get_output_port() if port is None else sys_.GetOutputPort(port), name)
    station.diagram = builder.Build()
    station.diagram.set_name("cobot_cell")
    return station


def add_station(builder, cfg: ScenarioConfig, on_task=None, illustration: bool = False) -> Station:
    """Add the cell of scenario ``cfg`` to ``builder``: the plant, the scene and the named systems,
    connected by port name. The human alone runs the null robot, which has every robot's ports and
    is fed no recognizer. Returns the Station, its ``diagram`` still to build."""
    cell = make_cell(cfg)
    layout, timing, robot = cell.layout, cell.timing, cell.robot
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
    planner = builder.AddNamedSystem("robot_planner", RobotPlanner(robot, p))
    if cell.recognizer is not None:
        sees = builder.AddNamedSystem("activity_recognizer",
                                      ActivityRecognizer(RecognizerProcess(cell.recognizer, timing.perception_delay),
                                                         cell.rng_har))
        builder.Connect(human_sim.GetOutputPort("joints"), sees.GetInputPort("joints"))
        builder.Connect(human_sim.GetOutputPort("body"), sees.GetInputPort("body"))
        if sees.oracle:
            builder.Connect(human_sim.GetOutputPort("ground_truth"), sees.GetInputPort("ground_truth"))
    else:  # the null robot: nothing recognises her
        sees = builder.AddNamedSystem("nothing_recognized", ConstantAbstractSource(Recognized()))
    sees_port = sees.get_output_port()
    systems = {"task_scheduler": scheduler, "human_simulator": human_sim, "scene": scene, "robot_executor": executor,
               "robot_planner": planner, "recognized_by": sees}
    if cell.recognizer is not None:
        systems["activity_recognizer"] = sees
    connect = lambda a, out, b, inp: builder.Connect(a.GetOutputPort(out), b.GetInputPort(inp))  # noqa: E731

    builder.Connect(sees_port, planner.GetInputPort("recognized"))
    builder.Connect(sees_port, executor.GetInputPort("recognized"))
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

    logger = builder.AddNamedSystem("logger", ScenarioLogger(p, robot.kind, robot.reward, on_task))
    connect(scheduler, "task_info", logger, "task_info")
    connect(scene, "product_status", logger, "product_status")
    for name in ("resolved_steps", "finished_task"):
        connect(human_sim, name, logger, name)
    connect(executor, "executed_actions", logger, "executed_actions")
    connect(planner, "decisions", logger, "decisions")
    return Station(None, plant, scene_graph, scheduler, logger, cfg, systems, cell=cell)


def add_meshcat(builder, station: Station, meshcat) -> None:
    """The Meshcat add-ons: the visualizer, the camera buttons, the operator panel (when a person
    plays the worker) and the belief display (when the robot has a belief to show)."""
    from pydrake.geometry import MeshcatVisualizer
    from .systems.camera_buttons import CameraButtons
    from .systems.meshcat_display import MeshcatDisplay
    cell, systems = station.cell, station.systems
    MeshcatVisualizer.AddToBuilder(builder, station.scene_graph, meshcat)
    systems["camera_buttons"] = builder.AddNamedSystem("camera_buttons", CameraButtons(meshcat, cell.layout.worker_at))
    if cell.human.chooser is not None:  # a person plays the worker at the Meshcat panel
        from .systems.operator_panel import OperatorPanel
        systems["operator_panel"] = builder.AddNamedSystem("operator_panel", OperatorPanel(meshcat, cell.human.chooser))
    planner = systems["robot_planner"]
    if planner.n_states:
        colours = {name: t.colour for name, t in cell.types.items()}
        display = builder.AddNamedSystem("meshcat_display", MeshcatDisplay(
            meshcat, planner.states, colours, actions=cell.robot.model.actions, tasks=station.config.tasks,
            worker_actions=HUMAN_ACTIONS, worker_states=HUMAN_STATES))
        builder.Connect(planner.GetOutputPort("belief"), display.GetInputPort("belief"))
        for system, port in (("human_simulator", "ground_truth"), ("task_scheduler", "task_info"),
                             ("robot_planner", "decision")):
            builder.Connect(systems[system].GetOutputPort(port), display.GetInputPort(port))

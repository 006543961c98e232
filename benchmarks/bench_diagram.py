"""Real-time factor, peak memory and arm tracking of a full scenario on the Drake diagram (plant
in the loop), at the plant's default time step and at 10 ms (today's baseline), measured in the
same run; and where the time goes: the same plant alone for the same simulated time, stepping
through the run's own arm motion (:func:`arm_commands`: the desired states it read, replayed by a
C++ source, so it steps through the very states it did in the run; checked every time).

Target: the proactive 40-task run at >= 100x real time with the full plant in the loop
and the same planner settings, under 2 GiB.

    python benchmarks/bench_diagram.py [--tasks 40] [--robot proactive] [--seed 0] [--time-steps 0.05 0.01] [--rounds 3]
        [--decompose ROUNDS]

For each plant time step it prints the wall time, the real-time factor, whether the task logs are
those of the first time step's run (the robot's decisions never read the plant: tests/test_parity.py),
and how far the palm is from where the executor's desired joint angles put it (sampled every tick).
The framework's floor is what the same number of Python systems costs with their work taken out
(:func:`framework_floor`): the part of "Python systems and framework" no change to the systems'
Python can remove while each keeps its periodic update. ``--decompose ROUNDS`` splits the time
beyond the plant on the station itself (:func:`decompose`): its wiring with every update doing
nothing, its quiet tests, its work on busy ticks, and the rest.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import os
import pkgutil
import resource
import statistics
import sys
import time

import numpy as np

os.environ.setdefault("DRAKE_ALLOW_NETWORK", "meshcat")

from pydrake.common.value import AbstractValue  # noqa: E402
from pydrake.systems.analysis import Simulator  # noqa: E402
from pydrake.systems.framework import DiagramBuilder, LeafSystem, PortDataType  # noqa: E402
from pydrake.systems.primitives import ConstantVectorSource, TrajectorySource, VectorLogSink  # noqa: E402
from pydrake.trajectories import PiecewisePolynomial  # noqa: E402

from cobot_drake.cell import make_cell, scenario_runner  # noqa: E402
from cobot_drake.collab.processes import ExecutorProcess  # noqa: E402
from cobot_drake.scenario import ScenarioConfig  # noqa: E402
from cobot_drake.station import add_cell_plant, build_station  # noqa: E402
from cobot_drake.systems._ports import StateSlot  # noqa: E402
from cobot_drake.systems.robot_executor import desired_state  # noqa: E402


def run_diagram(cfg: ScenarioConfig, palm: bool = True):
    """(task logs, simulated s, wall s, palm tracking errors in m, the plant's states sampled every
    tick) of one diagram run; ``palm=False``: no tracking errors (None), which take a while."""
    def loggers(builder, systems):
        plant = systems["plant"]
        actual = builder.AddSystem(VectorLogSink(plant.num_multibody_states(), cfg.period_s))
        desired = builder.AddSystem(VectorLogSink(16, cfg.period_s))
        builder.Connect(plant.get_state_output_port(), actual.get_input_port())
        builder.Connect(systems["robot_executor"].GetOutputPort("arm_desired_state"), desired.get_input_port())
        return actual, desired

    station = build_station(cfg, extend=loggers)
    t0 = time.perf_counter()
    logs = station.run()
    wall = time.perf_counter() - t0
    ctx = station.simulator.get_context()
    actual, desired = (s.FindLog(ctx).data() for s in station.extras)  # from the root context
    if not palm:
        return logs, station.simulated_s, wall, None, actual
    plant = station.plant
    pc = plant.CreateDefaultContext()
    palm = plant.GetBodyByName("palm")
    n = plant.num_positions()

    def palm_at(q):
        plant.SetPositions(pc, q)
        return plant.EvalBodyPoseInWorld(pc, palm).translation()

    errors = np.array([np.linalg.norm(palm_at(actual[:n, k]) - palm_at(desired[:n, k]))
                       for k in range(actual.shape[1])])
    return logs, station.simulated_s, wall, errors, actual


def arm_commands(cfg: ScenarioConfig) -> tuple[np.ndarray, np.ndarray]:
    """(tick times, desired states as columns): what the station's plant reads at each of its steps
    in a run of ``cfg``: the executor's desired state from its state after the previous tick, at this
    tick's time (the arm takes up a new motion one tick after it is decided:
    ``ExecutorProcess.commanded``). Recorded here from the executor's state before each tick's update
    on the plant-free runner, whose executor states are the diagram's (tests/test_parity.py); the
    plant must step at the tick."""
    if cfg.time_step_s != cfg.period_s:
        raise ValueError(f"the plant's step {cfg.time_step_s} s is not the tick {cfg.period_s} s: "
                         "the runner has no executor state between ticks")
    times, values = [], []
    original = ExecutorProcess.update

    def update(process, s, *inputs_and_time):
        t = inputs_and_time[-1]
        times.append(t)
        values.append(desired_state(process, s, t))
        return original(process, s, *inputs_and_time)
    ExecutorProcess.update = update
    try:
        scenario_runner(cfg).run()
    finally:
        ExecutorProcess.update = original
    return np.array(times), np.array(values).T


def plant_alone(cfg: ScenarioConfig, simulated_s: float, commands=None, state_log: bool = False):
    """Wall seconds of the station's plant alone (same models, contact settings and gains) for
    ``simulated_s``: the part of a run no Python system can shorten. ``commands`` (from
    :func:`arm_commands`): the plant steps through the run's own arm motion, its desired states
    replayed by a C++ source; without them it is held at its home pose, which costs it less.
    With ``state_log``: (wall s, the plant's state sampled every tick, as :func:`run_diagram` logs it)."""
    builder = DiagramBuilder()
    plant, _, arm = add_cell_plant(builder, cfg.time_step_s, make_cell(cfg).layout)
    if commands is None:
        source = builder.AddSystem(ConstantVectorSource(np.zeros(2 * plant.num_positions(arm))))
    else:
        times, values = commands
        plant.SetDefaultPositions(arm, values[:plant.num_positions(arm), 0])  # where the station's arm starts
        source = builder.AddSystem(TrajectorySource(PiecewisePolynomial.ZeroOrderHold(times, values)))
    builder.Connect(source.get_output_port(), plant.get_desired_state_input_port(arm))
    log = builder.AddSystem(VectorLogSink(plant.num_multibody_states(), cfg.period_s)) if state_log else None
    if log is not None:
        builder.Connect(plant.get_state_output_port(), log.get_input_port())
    sim = Simulator(builder.Build())
    sim.Initialize()
    t0 = time.perf_counter()
    sim.AdvanceTo(simulated_s)
    wall = time.perf_counter() - t0
    return (wall, log.FindLog(sim.get_context()).data()) if state_log else wall


class _Idle:
    """A state Drake's copies of a port's value share, as the stations' states (CheapCopy) are shared."""

    def __deepcopy__(self, memo):
        return self

    def fork(self):
        return self


class _FloorSystem(LeafSystem):
    """One of the station's Python systems with its work taken out: the same abstract input
    ports, state slot (:class:`cobot_drake.systems._ports.StateSlot`) and tick; each tick it reads
    its inputs and stores a new state, as a process update does."""

    def __init__(self, n_inputs: int, period: float):
        super().__init__()
        self.inputs = [self.DeclareAbstractInputPort(f"u{i}", AbstractValue.Make(_Idle())) for i in range(n_inputs)]
        self.slot = StateSlot(self, _Idle())
        self.DeclareAbstractOutputPort("y", lambda: AbstractValue.Make(_Idle()), self._out,
                                       prerequisites_of_calc={self.all_state_ticket()})
        self.DeclarePeriodicUnrestrictedUpdateEvent(period, 0.0, self._update)

    def _out(self, context, output):
        output.set_value(self.slot.get(context))

    def _update(self, context, state):
        for port in self.inputs:
            port.Eval(context)
        self.slot.get(context)
        self.slot.put(context, state, _Idle())


def framework_floor(cfg: ScenarioConfig, simulated_s: float) -> tuple[float, int]:
    """(wall s, systems) of the framework's own cost for the station's Python systems: one
    :class:`_FloorSystem` per system with a process update (its abstract inputs and its tick), each
    input fed by another's output, for ``simulated_s`` and without the plant."""
    station = build_station(cfg)
    shapes = [(sum(s.get_input_port(i).get_data_type() == PortDataType.kAbstractValued
                   for i in range(s.num_input_ports())), s.update_period_s)
              for s in station.diagram.GetSystems() if hasattr(s, "update_period_s")]
    builder = DiagramBuilder()
    floor = [builder.AddSystem(_FloorSystem(n, period)) for n, period in shapes]
    for k, system in enumerate(floor):
        for i, port in enumerate(system.inputs):
            builder.Connect(floor[(k + i + 1) % len(floor)].get_output_port(), port)
    sim = Simulator(builder.Build())
    sim.Initialize()
    t0 = time.perf_counter()
    sim.AdvanceTo(simulated_s)
    return time.perf_counter() - t0, len(floor)


@contextlib.contextmanager
def _process_updates(mode: str, clock=time.perf_counter):
    """Stations built inside run their process updates as ``mode`` says: ``"none"``, every update
    returns at once (the wiring's own cost: callbacks, Drake's copies, the arm's desired state);
    ``"timed"``, as they are, with the time in their quiet tests and in their work summed into
    the dict yielded (``{"quiet": s, "work": s}``)."""
    import cobot_drake.systems as package
    from cobot_drake.systems import _ports
    spent = {"quiet": 0.0, "work": 0.0}
    original = _ports.process_update

    def process_update(system, period, index, step, quiet=None):
        if mode == "none":
            def update(context, state):
                return _ports._NOTHING
            system.DeclarePeriodicUnrestrictedUpdateEvent(period, 0.0, update)
            system.update_period_s = period
            return

        def timed_quiet(context, stored):
            t0 = clock()
            try:
                return quiet(context, stored)
            finally:
                spent["quiet"] += clock() - t0

        def timed_step(context, s):
            t0 = clock()
            try:
                step(context, s)
            finally:
                spent["work"] += clock() - t0
        original(system, period, index, timed_step, timed_quiet if quiet is not None else None)

    modules = [importlib.import_module(f"{package.__name__}.{m.name}") for m in pkgutil.iter_modules(package.__path__)]
    patched = [m for m in modules if m is not _ports and getattr(m, "process_update", None) is original]
    for m in patched:
        m.process_update = process_update
    try:
        yield spent
    finally:
        for m in patched:
            m.process_update = original


def _advance(cfg: ScenarioConfig, simulated_s: float) -> float:
    """Wall seconds of a fresh station of ``cfg`` advanced to ``simulated_s`` (no monitor)."""
    station = build_station(cfg)
    sim = Simulator(station.diagram)
    sim.Initialize()
    t0 = time.perf_counter()
    sim.AdvanceTo(simulated_s)
    return time.perf_counter() - t0


def decompose(cfg: ScenarioConfig, simulated_s: float, rounds: int) -> None:
    """Where the Python systems' and framework's time goes, in ``rounds`` alternating rounds: the
    station with no work in its updates, the station as it is (its quiet tests and its work
    timed), and the plant alone; each as seconds beyond the plant alone of its round."""
    rows = {k: [] for k in ("wiring (updates doing nothing)", "whole station", "  its quiet tests",
                            "  its work (busy ticks)", "  the rest: ports read, copies, arm, framework")}
    commands = arm_commands(cfg) if cfg.time_step_s == cfg.period_s else None
    for _ in range(rounds):
        with _process_updates("none"):
            bare = _advance(cfg, simulated_s)
        with _process_updates("timed") as spent:
            whole = _advance(cfg, simulated_s)
        alone = plant_alone(cfg, simulated_s, commands)
        rows["wiring (updates doing nothing)"].append((bare - alone) / alone)
        rows["whole station"].append((whole - alone) / alone)
        rows["  its quiet tests"].append(spent["quiet"] / alone)
        rows["  its work (busy ticks)"].append(spent["work"] / alone)
        rows["  the rest: ports read, copies, arm, framework"].append((whole - alone - spent["quiet"] - spent["work"]) / alone)
    print(f"\nwhere the time beyond the plant goes, {rounds} alternating rounds, {simulated_s:.0f} simulated s "
          "(each as a multiple of the plant alone in its round):\n")
    print("| part | median | min | max |\n|---|---|---|---|")
    for name, values in rows.items():
        print(f"| {name} | {statistics.median(values):.2f}x | {min(values):.2f}x | {max(values):.2f}x |")


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--tasks", type=int, default=40)
    p.add_argument("--robot", default="proactive", choices=["proactive", "reactive", "none"])
    p.add_argument("--seed", type=int, default=0)
    default_step = ScenarioConfig().time_step_s
    p.add_argument("--time-steps", type=float, nargs="+", default=sorted({default_step, 0.01}, reverse=True),
                   help=f"plant time steps to run (default: ours, {default_step}, and today's baseline, 0.01)")
    p.add_argument("--rounds", type=int, default=3, metavar="N",
                   help="rounds of the diagram and its plant alone, one after the other, for the ratio (default 3)")
    p.add_argument("--decompose", type=int, default=0, metavar="ROUNDS",
                   help="also split the time beyond the plant into its parts, in ROUNDS alternating rounds")
    args = p.parse_args(argv)
    print(f"robot {args.robot}, {args.tasks} tasks, seed {args.seed}\n")
    print("The plant alone steps through the run's own arm motion (its desired states replayed; the same plant "
          "states, checked) where the plant steps at the tick, and is held at its home pose otherwise, "
          "which costs it less (the column beside).\n")
    print("| plant time step | simulated s | wall s | real time | plant alone s | plant alone, held still s "
          "| Python systems and framework s | of which the framework's floor s | palm error mean / max (mm) "
          "| task logs as the first row |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    first = None
    factors, sim_by_step = {}, {}
    for step in args.time_steps:
        cfg = ScenarioConfig(robot=args.robot, tasks=args.tasks, seed=args.seed, time_step_s=step)
        logs, sim_s, wall, errors, plant_states = run_diagram(cfg)
        still = plant_alone(cfg, sim_s)
        alone, replayed = still, "–"
        commands = arm_commands(cfg) if step == cfg.period_s else None
        if commands is not None:
            alone, states = plant_alone(cfg, sim_s, commands, state_log=True)
            replayed = f"{still:.1f}"
            if not np.array_equal(states, plant_states):
                print(f"the replayed plant's states differ from the run's at {1e3 * step:g} ms", file=sys.stderr)
                return 1
        floor, systems = framework_floor(cfg, sim_s)
        first = logs if first is None else first
        factors[step] = sim_s / wall
        sim_by_step[step] = sim_s
        print(f"| {1e3 * step:g} ms | {sim_s:.0f} | {wall:.1f} | {sim_s / wall:.1f}x | {alone:.1f} | {replayed} "
              f"| {wall - alone:.1f} | {floor:.1f} ({systems} systems) | {1e3 * errors.mean():.0f} / {1e3 * errors.max():.0f} "
              f"| {logs == first} |", flush=True)
        ratios = [(wall - alone) / alone]
        for _ in range(args.rounds - 1):  # the machine's speed drifts: the ratio of each round, one after the other
            station = build_station(cfg)
            t0 = time.perf_counter()
            station.run()
            w = time.perf_counter() - t0
            a = plant_alone(cfg, station.simulated_s, commands)
            ratios.append((w - a) / a)
        ratio = statistics.median(ratios)
        print(f"\nPython systems and framework / plant alone, {len(ratios)} rounds: "
              f"{', '.join(f'{r:.2f}x' for r in ratios)}; median {ratio:.2f}x (target <= 1x: "
              f"{'met' if ratio <= 1 else 'MISSED'}); the framework's floor / plant alone: {floor / alone:.1f}x\n",
              flush=True)
    if args.decompose > 0:
        decompose(ScenarioConfig(robot=args.robot, tasks=args.tasks, seed=args.seed, time_step_s=args.time_steps[0]),
                  sim_by_step[args.time_steps[0]], args.decompose)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    best = factors.get(default_step, max(factors.values()))
    print(f"\npeak memory {peak:.0f} MiB; at the default time step ({1e3 * default_step:g} ms): {best:.1f}x real time; "
          f"target >= 100x: {'met' if best >= 100 else 'MISSED'}; < 2 GiB: {'met' if peak < 2048 else 'MISSED'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

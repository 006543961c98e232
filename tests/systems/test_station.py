"""The scene and the whole diagram."""

import filecmp
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cobot_drake.collab.arm_motion import inverse_kinematics
from cobot_drake.collab.layout import load_layout
from cobot_drake.scenario import ScenarioConfig
from cobot_drake.station import build_station, simulate
from tests.conftest import run_cli

REPO = Path(__file__).resolve().parents[2]


def test_scene_parses_and_finalizes():
    st = build_station(ScenarioConfig(robot="proactive", tasks=1))
    plant = st.plant
    assert plant.is_finalized() and plant.num_positions() == 8 and plant.num_actuators() == 8
    names = {st.diagram.GetSubsystemByName(n).get_name() for n in
             ("task_scheduler", "human_simulator", "activity_recognizer", "robot_planner", "robot_executor", "scene")}
    assert len(names) == 6


def test_inverse_kinematics_reaches_the_product():
    st = build_station(ScenarioConfig(robot="none", tasks=1))
    plant = st.plant
    ctx = plant.CreateDefaultContext()
    arm = plant.GetModelInstanceByName("arm")
    spot = load_layout().product_spot
    plant.SetPositions(ctx, arm, np.concatenate([inverse_kinematics(spot), [0.0, 0.0]]))
    palm = plant.GetBodyByName("palm", arm)
    tip = plant.EvalBodyPoseInWorld(ctx, palm).multiply(np.array([0.0, 0.0, 0.1]))
    assert np.linalg.norm(tip - spot) < 0.03, tip


def test_the_cell_sdf_agrees_with_the_layout():
    """models/cell.sdf draws what models/layout.yaml says: containers, belt and pedestal."""
    import xml.etree.ElementTree as ET
    from cobot_drake.collab.config import shipped_models_dir
    lay = load_layout()
    poses = {v.get("name"): np.array([float(x) for x in v.find("pose").text.split()[:3]])
             for v in ET.parse(shipped_models_dir() / "cell.sdf").getroot().iter("visual")}
    sizes = {v.get("name"): np.array([float(x) for x in v.find("geometry/box/size").text.split()])
             for v in ET.parse(shipped_models_dir() / "cell.sdf").getroot().iter("visual")}
    for name in ("green_human", "green_robot", "red"):
        floor = poses[f"{name}_floor"]
        assert np.allclose(floor[:2], getattr(lay, name)[:2]) and floor[2] < getattr(lay, name)[2], name
    assert np.allclose(poses["pedestal"][:2], lay.arm_base[:2])
    assert poses["pedestal"][2] + sizes["pedestal"][2] / 2 == pytest.approx(lay.arm_base[2])  # the weld is on top
    belt_top = poses["belt"][2] + sizes["belt"][2] / 2
    assert lay.belt_end_x == pytest.approx(sizes["belt"][0] / 2) and belt_top < lay.product_spot[2]


def test_a_run_that_stops_before_the_scenario_ends_is_an_error(monkeypatch):
    from cobot_drake.collab.task import Scheduler
    monkeypatch.setattr(Scheduler, "finished", lambda self, s, t: False)  # the monitor never ends the run
    st = build_station(ScenarioConfig(robot="none", tasks=1, t_max_s=12.0))
    with pytest.raises(RuntimeError, match="before the scenario ended"):
        st.run()


def test_the_scene_poses_geometry_only_for_a_run_that_shows_it():
    """Headless, the products and the mannequin are not registered (nobody would look); with
    ``illustration=True`` they are, and the task logs are the same either way."""
    cfg = ScenarioConfig(robot="proactive", tasks=2, seed=3)
    headless, shown = build_station(cfg), build_station(cfg, illustration=True)
    assert headless.systems["scene"].source_id is None
    inspector = shown.scene_graph.model_inspector()
    names = {inspector.GetName(f).split("::")[-1] for f in inspector.GetAllFrameIds()}
    assert {"mannequin_head", "mannequin_bone_head_neck"} <= names and any(n.startswith("product_") for n in names)
    assert headless.run() == shown.run()


def test_the_arm_starts_at_home_and_follows_its_path():
    """The plant's arm starts where the executor first wants it and follows the desired path at
    the palm (one plant step per tick): within 1 cm on average, and within 6 cm at its worst
    instant, the start of a fast motion (bench_diagram.py measures 7 mm and 59 mm over 40 tasks)."""
    import sys as _sys
    _sys.path.insert(0, str(REPO / "benchmarks"))
    from bench_diagram import run_diagram
    _, _, _, errors, _ = run_diagram(ScenarioConfig(robot="proactive", tasks=2, seed=1))
    assert errors[0] < 1e-6 and errors.mean() < 0.01 and errors.max() < 0.06, (errors[0], errors.mean(), errors.max())


def test_the_arm_is_commanded_a_tick_after_the_executor_changes_its_motion():
    """At each tick the plant steps with the executor's motion as it was before the tick's
    updates: the commands the runner records, replayed to the benchmark's plant alone, give the
    run's very states (in task 6 of this seed, the arm moved at once, the states part by 3.2 rad)."""
    import sys as _sys
    _sys.path.insert(0, str(REPO / "benchmarks"))
    from bench_diagram import arm_commands, plant_alone, run_diagram
    cfg = ScenarioConfig(robot="proactive", tasks=6, seed=1)
    _, simulated_s, _, _, states = run_diagram(cfg, palm=False)
    _, replayed = plant_alone(cfg, simulated_s, arm_commands(cfg), state_log=True)
    assert replayed.shape == states.shape and np.array_equal(replayed, states)


def test_the_benchmarks_timed_updates_change_no_log_and_are_undone():
    """bench_diagram's decomposition times each update's quiet test and work without changing
    what the station does, and puts the systems' own update back afterwards."""
    import sys as _sys
    _sys.path.insert(0, str(REPO / "benchmarks"))
    from bench_diagram import _process_updates
    import cobot_drake.systems.human_simulator as human_module
    from cobot_drake.systems._ports import process_update
    cfg = ScenarioConfig(robot="proactive", tasks=1, seed=1)
    with _process_updates("timed") as spent:
        timed = build_station(cfg).run()
    assert timed == build_station(cfg).run() and spent["quiet"] > 0 and spent["work"] > 0
    assert human_module.process_update is process_update


def test_three_task_run_ends_by_its_monitor():
    st = build_station(ScenarioConfig(robot="proactive", tasks=3, seed=4))
    logs = st.run()
    assert [t.index for t in logs] == [1, 2, 3]
    assert all(t.outcome in ("success", "fail") and t.decisions for t in logs)


def test_a_task_nobody_completes_fails_at_t_max(monkeypatch):
    # a human who only looks around and a robot that never acts: the belt drops the product
    import cobot_drake.collab.human as human_mod
    monkeypatch.setattr(human_mod.Human, "choose_action", lambda self, now=None, step=0: "lookAround")
    st = build_station(ScenarioConfig(robot="none", tasks=1, t_max_s=12.0, period_s=0.05))
    log, = st.run()
    timing_drop = 12.0 + 2.4
    assert log.outcome == "fail" and log.who == "none"
    assert abs(log.duration_s - timing_drop) <= 0.05 + 1e-9


RUN = ["--robot", "proactive", "--tasks", "2", "--seed", "5"]


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """One run of ``RUN`` in this process, recorded: its folder (with ``replay.html``)."""
    out = tmp_path_factory.mktemp("recorded") / "r"
    proc = run_cli([*RUN, "--out", out, "--record", out / "replay.html"])
    assert proc.returncode == 0, proc.stderr
    return out


def test_same_seed_gives_byte_identical_tasks_csv(tmp_path, recorded):
    """A fresh process (its own hash seed) and this one write the same bytes, recorded or not."""
    a = subprocess.run([sys.executable, str(REPO / "run_scenario.py"), *RUN, "--out", str(tmp_path / "a")],
                       capture_output=True, text=True, timeout=600)
    assert a.returncode == 0, a.stderr
    for name in ("tasks.csv", "steps.csv", "summary.json"):
        assert filecmp.cmp(tmp_path / "a" / name, recorded / name, shallow=False), name


def test_recording_is_self_contained(recorded):
    html = (recorded / "replay.html").read_text()
    assert "<script src" not in html and len(html) > 100_000
    assert _recorded_paths_contain(html, b"/cobot/belief")  # the belief bars are in the recording
    assert _recorded_paths_contain(html, b"mannequin")
    # the board's labels travel with it: state names, legend and status as textured glTF quads
    for needle in (b"/cobot/board/names/0", b"/cobot/board/legend/truth", b"/cobot/board/action/grasp",
                   b"/cobot/board/time_digits/4/0", b"KHR_materials_unlit"):
        assert _recorded_paths_contain(html, needle), needle


def test_a_recording_takes_at_most_50_kb_per_simulated_second():
    from pydrake.geometry import Meshcat, MeshcatParams
    from cobot_drake.scenario import ScenarioConfig
    from cobot_drake.station import build_station
    from cobot_drake.view import RECORDING_FPS
    meshcat = Meshcat(MeshcatParams(host="localhost"))
    # two tasks (37 s): a single short task (11 s for seed 1) leaves each task's own frames (the
    # board's new labels) spread over too few seconds to measure the steady cost per second
    station = build_station(ScenarioConfig(robot="proactive", tasks=2, seed=1), meshcat=meshcat)
    scene = len(meshcat.StaticHtml())  # the viewer and the scene, before any frame
    meshcat.StartRecording(frames_per_second=RECORDING_FPS)
    station.run()
    meshcat.StopRecording()
    meshcat.PublishRecording()
    per_s = (len(meshcat.StaticHtml()) - scene) / station.simulated_s
    assert 20_000 < per_s <= 50_000, per_s  # the arm, the products and the mannequin move in it


def test_the_board_records_every_visibility_from_its_first_frame():
    """A recording's track holds its first value before its first frame: each toggled label must
    be sent at the first publish, not only when it first changes."""
    from pydrake.geometry import Meshcat, MeshcatParams
    from pydrake.systems.analysis import Simulator
    from cobot_drake.scenario import ScenarioConfig
    from cobot_drake.station import build_station
    meshcat = Meshcat(MeshcatParams(host="localhost"))
    station = build_station(ScenarioConfig(robot="proactive", tasks=1, seed=3), meshcat=meshcat)
    display = station.diagram.GetSubsystemByName("meshcat_display")
    toggled = {lab.path for lab in display.board.labels if not lab.visible}
    sim = Simulator(station.diagram)
    sim.Initialize()
    assert toggled <= display._recorded  # all of them, at time 0
    sim.AdvanceTo(3.0)
    shown = {p for p in toggled if display._sent[p]}
    assert "/cobot/board/action/idle" in shown and "/cobot/board/type_name/normal" in shown
    assert sum(p.startswith("/cobot/board/action/") for p in shown) == 1


def _recorded_paths_contain(html: str, needle: bytes) -> bool:
    """Meshcat embeds its commands as base64 msgpack: decode the blobs and look inside."""
    import base64
    import re
    for m in re.finditer(r"[A-Za-z0-9+/]{200,}={0,2}", html):
        blob = m.group()
        try:
            data = base64.b64decode(blob + "=" * (-len(blob) % 4))
        except ValueError:
            continue
        if needle in data:
            return True
    return False


@pytest.mark.parametrize("argv, message", [
    (["--robot", "robo"], "invalid choice"),
    (["--robot", "none", "--tasks", "0"], "positive integer"),
    (["--robot", "none", "--human-model", "normal"], "expected TYPE=FILE"),
    (["--robot", "none", "--human-model", "grumpy=x.pomdpx"], "not a registered human type"),
    (["--robot", "none", "--planner", "pomcp:trials=0"], "planner.trials"),
    (["--robot", "none", "--planner", "sarsop"], "unknown planner"),
])
def test_cli_misuse_exit_2(argv, message):
    proc = run_cli(argv)  # a real process's misuse: test_bad_scenario_file_names_file_key_and_value
    assert proc.returncode == 2 and message in proc.stderr and "Traceback" not in proc.stderr


def test_bad_scenario_file_names_file_key_and_value(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("robot: reactive\nmood: sad\n")
    proc = subprocess.run([sys.executable, str(REPO / "run_scenario.py"), "--scenario", str(bad)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and str(bad) in proc.stderr and "'mood'" in proc.stderr and "'sad'" in proc.stderr


def test_cli_human_model_from_pomdpx(tmp_path):
    from cobot_drake.collab.human_types import default_human_types
    from cobot_drake.pomdp import write_pomdpx
    path = tmp_path / "normal.pomdpx"
    write_pomdpx(default_human_types()["normal"].mdp, path)
    proc = run_cli(["--robot", "none", "--tasks", "1", "--out", tmp_path / "o", "--human-model", f"normal={path}"])
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "o" / "tasks.csv").read_text().count("\n") == 2


def test_a_scenario_yaml_chooses_pomcp(tmp_path):
    yaml_file = tmp_path / "pomcp.yaml"
    yaml_file.write_text("robot: proactive\ntasks: 2\nseed: 3\nplanner: {kind: pomcp, trials: 100}\n")
    proc = run_cli(["--scenario", yaml_file, "--out", tmp_path / "o"])
    assert proc.returncode == 0, proc.stderr
    import json
    summary = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert summary["robot"] == "proactive" and summary["tasks"] == 2
    steps = (tmp_path / "o" / "steps.csv").read_text().splitlines()
    assert len(steps) > 2  # the POMCP robot decided every observed step


def test_the_live_bars_show_the_belief():
    """Read the live scene after a few steps: each bar's box carries its belief as its height
    (scale), and no transform is set on the box itself, which in the viewer would reset that scale
    (a transform is the object's whole matrix); its place is its parent's transform."""
    import msgpack
    from pydrake.geometry import Meshcat, MeshcatParams
    meshcat = Meshcat(MeshcatParams(host="localhost"))
    station = build_station(ScenarioConfig(robot="proactive", tasks=1, seed=1), meshcat=meshcat)
    from pydrake.systems.analysis import Simulator
    display = station.diagram.GetSubsystemByName("meshcat_display")
    simulator = Simulator(station.diagram)
    simulator.Initialize()
    simulator.AdvanceTo(8.0)  # two decisions in
    belief = display.GetInputPort("belief").Eval(display.GetMyContextFromRoot(simulator.get_context()))
    assert belief.max() > belief.min()  # bars of different heights
    for i, s in enumerate(display.states):
        scale = msgpack.unpackb(meshcat._GetPackedProperty(f"/cobot/belief/{s}/bar", "scale"))["value"]
        _, h = display.board.bar(i, belief[i])
        assert scale[2] == pytest.approx(h, abs=2e-3), s
        assert meshcat._GetPackedTransform(f"/cobot/belief/{s}/bar") == b""  # nothing resets the scale
        assert meshcat._GetPackedTransform(f"/cobot/belief/{s}") != b""
    step = display.GetInputPort("ground_truth").Eval(display.GetMyContextFromRoot(simulator.get_context()))
    for kind, name in (("action", step.action), ("state", step.state)):  # the board names her gesture and situation
        path = display.board.worker_path(kind, name)
        assert msgpack.unpackb(meshcat._GetPackedProperty(path, "visible"))["value"] is True, path
    other = next(a for a in display.board.worker_actions if a != step.action)
    assert msgpack.unpackb(meshcat._GetPackedProperty(display.board.worker_path("action", other), "visible"))[
        "value"] is False


def test_a_single_run_that_fails_at_its_start_keeps_the_earlier_tasks_csv(tmp_path):
    """A bad model file is found while starting: the earlier run's tasks.csv is left as it was,
    and nothing is written beside it, even when the run was asked to replace it; a folder the
    run made for itself goes too."""
    import shutil
    out = tmp_path / "o"
    out.mkdir()
    (out / "tasks.csv").write_text("the earlier run's tasks\n")
    models = tmp_path / "models"
    shutil.copytree(REPO / "models", models)
    (models / "timing.yaml").write_text((models / "timing.yaml").read_text().replace("t_max: [30.0,", "t_max: [-1,"))
    proc = run_cli(["--robot", "none", "--tasks", "1", "--out", out, "--models-dir", models, "--overwrite"])
    assert proc.returncode == 2 and "timing.yaml" in proc.stderr and "t_max" in proc.stderr
    assert sorted(p.name for p in out.iterdir()) == ["tasks.csv"]
    assert (out / "tasks.csv").read_text() == "the earlier run's tasks\n"
    fresh = tmp_path / "fresh" / "o"  # a folder the run would make is not left behind, empty
    proc = run_cli(["--robot", "none", "--tasks", "1", "--out", fresh, "--models-dir", models])
    assert proc.returncode == 2 and "timing.yaml" in proc.stderr and not fresh.parent.exists()


def test_a_single_run_never_replaces_an_earlier_run_unless_asked(tmp_path):
    """A second run into a folder that holds a run is refused before simulating, naming the files,
    and leaves them as they were; --overwrite replaces them. An interruption says it cannot resume."""
    out = tmp_path / "o"
    out.mkdir()
    (out / "tasks.csv.partial").write_text("an interrupted run's tasks\n")
    cli = ["--robot", "none", "--tasks", "1", "--out", out]
    refused = run_cli(cli)
    assert refused.returncode == 2 and "holds an earlier run (tasks.csv.partial)" in refused.stderr, refused.stderr
    assert "--overwrite" in refused.stderr and "Traceback" not in refused.stderr
    assert (out / "tasks.csv.partial").read_text() == "an interrupted run's tasks\n"
    assert not (out / "tasks.csv").exists()
    replaced = run_cli(cli + ["--overwrite"])
    assert replaced.returncode == 0, replaced.stderr
    assert (out / "tasks.csv").read_text().count("\n") == 2 and not (out / "tasks.csv.partial").exists()


def test_an_interrupted_single_run_does_not_promise_a_resume(monkeypatch, tmp_path, capsys):
    from cobot_drake import cli as run_scenario, cli_run

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt
    monkeypatch.setattr(cli_run, "run_single", interrupted)
    assert run_scenario.main(["--robot", "none", "--tasks", "1", "--out", str(tmp_path)]) == 130
    err = capsys.readouterr().err
    assert "cannot resume" in err and "resume" not in err.replace("cannot resume", "")


def test_a_record_without_meshcat_allowed_is_one_line_naming_the_setting(tmp_path, monkeypatch):
    monkeypatch.setenv("DRAKE_ALLOW_NETWORK", "none")
    proc = run_cli(["--robot", "none", "--tasks", "1", "--out", tmp_path / "o", "--record", tmp_path / "r.html"])
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert "--record needs Meshcat" in proc.stderr and "DRAKE_ALLOW_NETWORK=none" in proc.stderr
    assert not (tmp_path / "o").exists()


def test_a_record_path_that_cannot_be_written_is_refused_before_simulating(tmp_path):
    record = Path("/proc/no-such-folder/replay.html")
    proc = run_cli(["--robot", "none", "--tasks", "40", "--out", tmp_path / "o", "--record", record])
    assert proc.returncode == 2 and "/proc/no-such-folder" in proc.stderr, proc.stderr
    assert "--record" in proc.stderr and not (tmp_path / "o").exists()  # the flag named; no folder left behind
    a_file = tmp_path / "a_file"
    a_file.write_text("")
    under_a_file = run_cli(["--robot", "none", "--tasks", "1", "--out", tmp_path / "o", "--record", a_file / "r.html"])
    assert under_a_file.returncode == 2 and f"--record {a_file / 'r.html'} cannot be written" in under_a_file.stderr
    as_out = run_cli(["--robot", "none", "--tasks", "1", "--out", a_file])
    assert as_out.returncode == 2 and f"--out {a_file} is a file" in as_out.stderr
    out = tmp_path / "o"
    assert not (out / "tasks.csv.partial").exists() and not (out / "tasks.csv").exists()  # before the first task


def test_one_diagram_simulated_twice_from_fresh_contexts_gives_the_same_logs():
    """Every run's state (the human's, the recognizer's and the planner's generators, what the robot
    learns, the logger's records) lives in the Context, so a second run of the same diagram from a
    fresh Context repeats the first, and both are the plant-free runner's."""
    from cobot_drake.cell import scenario_runner
    cfg = ScenarioConfig(robot="proactive", tasks=3, seed=5)
    st = build_station(cfg)
    first, earlier = simulate(st)
    second, later = simulate(st, context=st.diagram.CreateDefaultContext())
    assert first == second == scenario_runner(cfg).run()
    assert st.cell.robot.learner.version == 0  # the declared robot is never the one that runs
    assert list(st.logger.tasks(earlier.get_context())) == first  # the first run's Context still reads its states
    slots = [s for s in st.diagram.GetSystems() if hasattr(s, "slot")]
    assert len(slots) == 7
    for system in slots:  # each Context holds its state and at most the one stored after it, however long the run
        own = system.GetMyContextFromRoot(later.get_context())
        assert len(own.get_abstract_parameter(system.slot.store_index).get_value().objects) <= 2, system.get_name()
        assert system.slot._cached  # no run cloned a Context: each slot still reads a tick from its last state


def test_a_context_cloned_mid_run_finishes_the_run_on_its_own():
    """A clone of a running diagram's Context reads the states its keys name after the original
    has moved on and dropped them, and both finish with the logs of an unbroken run."""
    from pydrake.systems.analysis import InitializeParams, Simulator
    from pydrake.systems.framework import EventStatus
    cfg = ScenarioConfig(robot="proactive", tasks=3, seed=5)
    st = build_station(cfg)

    def finish(context):  # go on from where the Context is: its initialization is behind it
        sim = Simulator(st.diagram, context)
        sim.set_monitor(lambda root: st.scheduler.monitor(root) if len(st.logger.tasks(root)) == cfg.tasks
                        else EventStatus.DidNothing())
        sim.Initialize(InitializeParams(suppress_initialization_events=True))
        sim.AdvanceTo(200.0)
        return list(st.logger.tasks(context))
    sim = Simulator(st.diagram, st.diagram.CreateDefaultContext())
    sim.Initialize()
    sim.AdvanceTo(40.0)  # into the second task
    twin = sim.get_context().Clone()
    first = finish(sim.get_context())
    assert len(first) == cfg.tasks and finish(twin) == first == simulate(st)[0]


def test_the_human_alone_station_has_every_robots_ports_and_exports_them():
    """The null robot has the planner's ports, so the human alone is wired like any robot; the
    diagram exports the station's ports (EXPORTED) whichever robot it has."""
    from cobot_drake.station import EXPORTED
    alone, reactive = (build_station(ScenarioConfig(robot=r, tasks=1)) for r in ("none", "reactive"))
    ports = [{d.get_output_port(i).get_name() for i in range(d.num_output_ports())}
             for d in (alone.diagram, reactive.diagram)]
    assert ports[0] == ports[1] == set(EXPORTED)
    planner = alone.systems["robot_planner"]
    assert planner.robot_kind == "none" and planner.n_states == 0
    assert "activity_recognizer" not in alone.systems and "activity_recognizer" in reactive.systems
    ctx = alone.diagram.CreateDefaultContext()
    assert alone.diagram.GetOutputPort("recognized").Eval(ctx).step == 0  # nothing recognises her


def test_no_system_looks_a_port_up_by_name_while_it_runs(monkeypatch):
    """The systems keep their port handles: once built, a run asks no system for a port by name."""
    from pydrake.systems.framework import LeafSystem
    st = build_station(ScenarioConfig(robot="reactive", tasks=1, seed=2))
    calls = []
    for name in ("GetInputPort", "GetOutputPort"):
        real = getattr(LeafSystem, name)
        monkeypatch.setattr(LeafSystem, name, lambda self, n, _real=real: calls.append(n) or _real(self, n))
    logs, _ = simulate(st)
    assert len(logs) == 1 and calls == []


def test_a_single_run_writes_the_record_every_study_run_writes(tmp_path):
    """One record of a run: a single run's tasks.json is the study's, byte for byte (the diagram and
    the runner give the same logs), beside its tasks.csv and steps.csv."""
    from cobot_drake.cli_run import run_single
    from cobot_drake.study.runs import run_dir, run_folder
    cfg = ScenarioConfig(robot="reactive", tasks=2, seed=4)
    run_single(cfg, tmp_path / "single", wait=False)
    run_folder("reactive", 0, cfg, tmp_path / "study", engine="runner")
    single, study = tmp_path / "single", run_dir(tmp_path / "study", "reactive", 0)
    assert (single / "tasks.json").read_bytes() == (study / "tasks.json").read_bytes()
    assert all((single / name).is_file() for name in ("tasks.csv", "steps.csv", "summary.json"))

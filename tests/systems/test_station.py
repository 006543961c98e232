"""The scene and the whole diagram."""

import filecmp
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cobot_drake.collab.arm_motion import PRODUCT_AT, inverse_kinematics
from cobot_drake.station import StationConfig, build_station

REPO = Path(__file__).resolve().parents[2]


def test_scene_parses_and_finalizes():
    st = build_station(StationConfig(robot="proactive", tasks=1))
    plant = st.plant
    assert plant.is_finalized() and plant.num_positions() == 8 and plant.num_actuators() == 8
    names = {st.diagram.GetSubsystemByName(n).get_name() for n in
             ("task_scheduler", "human_simulator", "activity_recognizer", "robot_planner", "robot_executor", "scene")}
    assert len(names) == 6


def test_inverse_kinematics_reaches_the_product():
    st = build_station(StationConfig(robot="none", tasks=1))
    plant = st.plant
    ctx = plant.CreateDefaultContext()
    arm = plant.GetModelInstanceByName("arm")
    plant.SetPositions(ctx, arm, np.concatenate([inverse_kinematics(PRODUCT_AT), [0.0, 0.0]]))
    palm = plant.GetBodyByName("palm", arm)
    tip = plant.EvalBodyPoseInWorld(ctx, palm).multiply(np.array([0.0, 0.0, 0.1]))
    assert np.linalg.norm(tip - PRODUCT_AT) < 0.03, tip


def test_three_task_run_ends_by_its_monitor():
    st = build_station(StationConfig(robot="proactive", tasks=3, seed=4))
    logs = st.run()
    assert [t.index for t in logs] == [1, 2, 3]
    assert all(t.outcome in ("success", "fail") and t.decisions for t in logs)


def test_a_task_nobody_completes_fails_at_t_max(monkeypatch):
    # a human who only looks around and a robot that never acts: the belt drops the product
    import cobot_drake.collab.human as human_mod
    monkeypatch.setattr(human_mod.Human, "choose_action", lambda self: "lookAround")
    st = build_station(StationConfig(robot="none", tasks=1, t_max_s=12.0, period_s=0.05))
    log, = st.run()
    timing_drop = 12.0 + 2.4
    assert log.outcome == "fail" and log.who == "none"
    assert abs(log.duration_s - timing_drop) <= 0.05 + 1e-9


def _run_cli(out, *extra):
    return subprocess.run([sys.executable, str(REPO / "run_scenario.py"), "--robot", "proactive", "--tasks", "2",
                           "--seed", "5", "--out", str(out), *extra], capture_output=True, text=True, timeout=600)


def test_same_seed_gives_byte_identical_tasks_csv(tmp_path):
    a, b = _run_cli(tmp_path / "a"), _run_cli(tmp_path / "b")
    assert a.returncode == 0 and b.returncode == 0, a.stderr + b.stderr
    for name in ("tasks.csv", "steps.csv", "summary.json"):
        assert filecmp.cmp(tmp_path / "a" / name, tmp_path / "b" / name, shallow=False), name


def test_recording_is_self_contained(tmp_path):
    proc = _run_cli(tmp_path / "r", "--record", str(tmp_path / "r" / "replay.html"))
    assert proc.returncode == 0, proc.stderr
    html = (tmp_path / "r" / "replay.html").read_text()
    assert "<script src" not in html and len(html) > 100_000
    assert _recorded_paths_contain(html, b"/cobot/belief")  # the belief bars are in the recording
    assert _recorded_paths_contain(html, b"mannequin")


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
    (["--robot", "none", "--human-model", "grumpy=x.pomdpx"], "expected TYPE=FILE"),
])
def test_cli_misuse_exit_2(argv, message):
    proc = subprocess.run([sys.executable, str(REPO / "run_scenario.py"), *argv], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 2 and message in proc.stderr and "Traceback" not in proc.stderr


def test_bad_scenario_file_names_file_key_and_value(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("robot: reactive\nmood: sad\n")
    proc = subprocess.run([sys.executable, str(REPO / "run_scenario.py"), "--scenario", str(bad)],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and str(bad) in proc.stderr and "'mood'" in proc.stderr and "'sad'" in proc.stderr


def test_cli_human_model_from_pomdpx(tmp_path):
    from cobot_drake.collab.human import default_human_types
    from cobot_drake.pomdp import write_pomdpx
    path = tmp_path / "normal.pomdpx"
    write_pomdpx(default_human_types()["normal"].mdp, path)
    proc = subprocess.run([sys.executable, str(REPO / "run_scenario.py"), "--robot", "none", "--tasks", "1",
                           "--out", str(tmp_path / "o"), "--human-model", f"normal={path}"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "o" / "tasks.csv").read_text().count("\n") == 2

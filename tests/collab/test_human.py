from collections import Counter

import numpy as np
import pytest

from cobot_drake.collab.human_types import HUMAN_ACTIONS, HUMAN_STATES, default_human_types
from cobot_drake.collab.config import ConfigError
from cobot_drake.collab.human import Human
from cobot_drake.collab.human_types import Counters
from cobot_drake.collab.reactions import Reactions, load_reactions
from cobot_drake.collab.schedule import load_schedule


@pytest.fixture(scope="module")
def types():
    return default_human_types()


def _human(types, seed=0, **kw):
    h = Human(types, kw.pop("reactions", load_reactions()), load_schedule(), np.random.default_rng(seed), **kw)
    h.start_task(1)
    return h


def test_every_type_loads_with_reasoned_numbers(types):
    assert set(types) == {"normal", "stubborn", "distracted", "tired"}
    for t in types.values():
        assert t.mdp.states == HUMAN_STATES and t.mdp.actions == HUMAN_ACTIONS
        assert np.allclose(t.policy.sum(axis=1), 1.0)


# --- reaction rules, one by one ------------------------------------------------------------
R = Reactions(warn_when_not_needed=0.9, approve_when_tired=0.95, distraction_steps_for_full_approval=4,
              approve_after_failure=0.8, trust_probability=2 / 3, distrust_approval_scale=0.5)


def test_a_type_file_read_again_is_the_same_type_and_an_edited_one_is_read_afresh(tmp_path):
    """Loading is cached by the file's path and whole text: the same text gives the same immutable
    type, an edit on the same path gives the edit (its MDP solved again)."""
    import shutil
    from cobot_drake.collab.config import shipped_models_dir
    from cobot_drake.collab.human_types import load_human_type
    path = tmp_path / "human_normal.yaml"
    shutil.copy(shipped_models_dir() / "human_normal.yaml", path)
    first = load_human_type(path)
    assert load_human_type(path) is first
    assert not first.policy.flags.writeable and not first.mdp.T.flags.writeable  # nothing can change a shared one
    path.write_text(path.read_text().replace("type: normal", "type: careful", 1))
    edited = load_human_type(path)
    assert edited.name == "careful" and first.name == "normal"
    path.unlink()
    with pytest.raises(ConfigError, match="cannot read"):
        load_human_type(path)  # a file gone is an error, never the type it held


def test_rule_warns_when_help_is_not_needed():
    assert R.approval_probability("Evaluating", "idle", Counters(), True) == pytest.approx(0.1)
    assert R.approval_probability("TaskHuman", "idle", Counters(), True) == pytest.approx(0.1)


def test_rule_never_approves_while_still_grasping():
    assert R.approval_probability("FailedToGrasp", "graspAttempt", Counters(failed=1), True) == 0.0


def test_rule_tired_approves():
    assert R.approval_probability("Tired", "idle", Counters(tired=1), True) == 0.95
    assert R.approval_probability("Recovery", "walkAway", Counters(), True) == 0.95


def test_rule_distraction_approval_grows_with_time():
    p = [R.approval_probability("NoAttention", "lookAround", Counters(no_attention=n), True) for n in (1, 2, 4, 6)]
    assert p == [0.25, 0.5, 1.0, 1.0]


def test_rule_after_failure_more_likely_to_approve():
    assert R.approval_probability("FailedToGrasp", "idle", Counters(failed=1), True) == 0.8


def test_rule_trust_scales_approval():
    assert R.approval_probability("Tired", "idle", Counters(), False) == pytest.approx(0.475)


def test_pointing_brings_a_distracted_human_back(types):
    h = _human(types)
    h.state = "NoAttention"
    assert h.step("lookAround", "point").next_state == "Evaluating"


def test_intervention_gives_takeover_or_warning(types):
    outcomes = Counter()
    for seed in range(300):
        h = _human(types, seed)
        h.state = "Tired"
        outcomes[h.step("idle", "grasp").next_state] += 1
    assert set(outcomes) <= {"TaskRobot", "WarningTheRobot"}
    assert 0.9 < outcomes["TaskRobot"] / 300 < 0.99
    h = _human(types)
    h.state = "WarningTheRobot"
    assert h.choose_action() == "warnRobot"


@pytest.mark.slow
def test_trust_drawn_per_scenario_with_two_thirds(types):
    reactions, schedule = load_reactions(), load_schedule()  # read once: 900 people, the same files
    trust = [Human.create(np.random.default_rng(s), types=types, reactions=reactions, schedule=schedule).trust
             for s in range(900)]
    assert abs(np.mean(trust) - 2 / 3) < 0.05


def test_human_state_follows_the_physical_world(types):
    h = _human(types)
    h.state = "Evaluating"
    assert h.step("graspAttempt", None, grasp_success=False).next_state == "FailedToGrasp"
    out = h.step("graspAttempt", None, grasp_success=True)
    assert out.grasp_succeeded and out.next_state != "GlobalSuccess"  # only the trays say success
    h.set_outcome(True)
    assert h.state == "GlobalSuccess"
    rng_states = set()
    for seed in range(200):  # no step ever samples GlobalSuccess or GlobalFail by itself
        h = _human(types, seed)
        for _ in range(8):
            a = h.choose_action()
            rng_states.add(h.step(a, None).next_state)
    assert not rng_states & {"GlobalSuccess", "GlobalFail"}


def test_walking_away_keeps_her_away_for_the_task(types):
    h = _human(types)
    h.state = "Tired"
    h.step("walkAway", None)
    assert h.state == "Recovery" and not h.present and h.choose_action() == "walkAway"
    h.start_task(2)
    assert h.present and h.state == "TaskHuman"


# --- each type's behaviour, on sampled statistics --------------------------------------------
def _statistics(types, type_name, tasks=300, steps=8, seed=0):
    h = _human(types, seed)
    actions, states = Counter(), Counter()
    for k in range(tasks):
        h.start_task(25, type_name)
        for _ in range(steps):
            a = h.choose_action()
            actions[a] += 1
            out = h.step(a, None)
            states[out.next_state] += 1
            if out.grasp_succeeded:
                break
    return actions, states


def test_stubborn_stalls_in_evaluating_and_wins_less(types):
    """Our stubborn type is the authors' thinker, calibrated to their logs (AUTHORS-LOGS §3): she
    idles in 72 % of her Evaluating steps and makes few attempts, where the normal worker idles in
    about 31 % (both idle far more than they look around)."""
    normal_a, _ = _statistics(types, "normal")
    stub_a, _ = _statistics(types, "stubborn")
    assert stub_a["idle"] > 1.3 * normal_a["idle"] and stub_a["graspAttempt"] < normal_a["graspAttempt"]
    E = HUMAN_STATES.index("Evaluating")
    assert abs(types["stubborn"].policy[E, HUMAN_ACTIONS.index("idle")] - 0.71) < 0.02
    assert abs(types["normal"].policy[E, HUMAN_ACTIONS.index("idle")] - 0.31) < 0.02


def test_distracted_looks_around_more(types):
    normal_a, _ = _statistics(types, "normal")
    dis_a, dis_s = _statistics(types, "distracted")
    assert dis_a["lookAround"] > 3 * normal_a["lookAround"]
    assert dis_s["NoAttention"] > 2 * _statistics(types, "normal")[1]["NoAttention"]


def test_tired_walks_away(types):
    normal_a, _ = _statistics(types, "normal")
    tired_a, tired_s = _statistics(types, "tired")
    assert tired_a["walkAway"] > 5 * max(1, normal_a["walkAway"]) and tired_s["Recovery"] > 0


# --- schedule and grasp physics --------------------------------------------------------------
def test_schedule_probabilities():
    s = load_schedule()
    assert s.type_probabilities(1) == {"normal": 1.0, "stubborn": 0.0, "distracted": 0.0, "tired": 0.0}
    assert s.type_probabilities(11)["stubborn"] == pytest.approx(0.20)
    p35 = s.type_probabilities(35)
    assert p35 == pytest.approx({"normal": 0.0, "stubborn": 0.46, "distracted": 0.16, "tired": 0.38})
    for k in range(1, 41):
        assert sum(s.type_probabilities(k).values()) == pytest.approx(1.0)
    rng = np.random.default_rng(0)
    draws = Counter(s.draw_type(35, rng) for _ in range(4000))
    assert abs(draws["tired"] / 4000 - 0.38) < 0.03 and draws["normal"] == 0


def test_grasp_failure_rises_with_the_task_index():
    s = load_schedule()
    assert [s.grasp_failure_probability(k) for k in (1, 20, 21, 30, 31, 40)] == \
        pytest.approx([0.2, 0.55, 0.6, 0.6, 0.7, 0.7])  # calibrated to the logged attempts (schedule.yaml)


def test_first_task_is_always_normal(types):
    for seed in range(20):
        h = _human(types, seed)
        h.start_task(1)
        assert h.type_name == "normal"


def test_a_type_loads_from_a_pomdpx_mdp(tmp_path, types):
    from cobot_drake.collab.human_types import load_human_type_pomdpx
    from cobot_drake.pomdp import write_pomdpx
    path = tmp_path / "tired.pomdpx"
    write_pomdpx(types["tired"].mdp, path)
    loaded = load_human_type_pomdpx(path, "tired", policy="softmax", temperature=0.4)
    assert np.array_equal(loaded.mdp.T, types["tired"].mdp.T) and np.array_equal(loaded.mdp.R, types["tired"].mdp.R)
    assert np.allclose(loaded.policy, types["tired"].policy)


def test_walking_away_during_a_take_over_leaves_her_away(types):
    assert R.approval_probability("Evaluating", "walkAway", Counters(), True) == 0.95  # she leaves it to the robot
    outcomes = Counter()
    for seed in range(100):
        h = _human(types, seed)
        h.state = "Evaluating"
        outcomes[h.step("walkAway", "grasp").next_state] += 1
        assert not h.present and h.choose_action() == "walkAway"
    assert set(outcomes) == {"TaskRobot", "Recovery"} and outcomes["TaskRobot"] > 80


# --- the type registry --------------------------------------------------------------------------
def _models_copy(tmp_path):
    import shutil
    from cobot_drake.collab.config import model_path
    folder = tmp_path / "models"
    shutil.copytree(model_path("schedule.yaml").parent, folder, ignore=shutil.ignore_patterns("__pycache__", "*.py"))
    return folder


def test_the_registry_is_the_schedule_and_the_type_files(tmp_path):
    from cobot_drake.collab.config import ConfigError
    from cobot_drake.collab.human_types import load_human_types
    assert tuple(load_human_types()) == load_schedule().type_names == ("normal", "stubborn", "distracted", "tired")
    folder = _models_copy(tmp_path)
    (folder / "human_sleepy.yaml").write_text((folder / "human_tired.yaml").read_text().replace("type: tired",
                                                                                              "type: sleepy"))
    with pytest.raises(ConfigError, match="never names"):  # a type file nobody schedules is not ignored
        load_human_types(folder)
    (folder / "human_sleepy.yaml").unlink()
    schedule = folder / "schedule.yaml"
    schedule.write_text(schedule.read_text().replace("  tired:\n", "  sleepy:\n"))
    with pytest.raises(ConfigError, match="no model file"):  # a scheduled type needs its file
        load_human_types(folder)


def test_a_models_folder_overlays_the_shipped_models(tmp_path):
    """A folder holding only human_tired.yaml replaces that file and keeps every other shipped one."""
    from cobot_drake.collab.config import model_files, model_path
    from cobot_drake.collab.human_types import load_human_types
    from cobot_drake.collab.reactions import reaction_models
    (tmp_path / "human_tired.yaml").write_text(model_path("human_tired.yaml").read_text().replace(
        "temperature: [0.4,", "temperature: [0.9,"))
    types = load_human_types(tmp_path)
    assert tuple(types) == ("normal", "stubborn", "distracted", "tired")
    assert types["tired"].temperature == 0.9 and types["normal"].temperature == load_human_types()["normal"].temperature
    files = model_files(tmp_path)
    assert files["human_tired.yaml"] == tmp_path / "human_tired.yaml" and files["timing.yaml"] == model_path("timing.yaml")
    assert reaction_models(tmp_path) == reaction_models() == ("logged", "paper")


def test_an_unknown_type_is_an_error_not_normal(types):
    h = _human(types)
    with pytest.raises(KeyError, match="not registered"):
        h.start_task(2, "grumpy")


def test_exhaustion_sets_in_no_earlier_than_her_onset_step(types):
    """The tired type becomes Tired only from her third step of a task (models/human_tired.yaml: onset)."""
    tired = types["tired"]
    assert dict(tired.onset) == {"Tired": 3} and not types["normal"].onset
    assert tired.next_state_probabilities("Evaluating", "idle", 2)[HUMAN_STATES.index("Tired")] == 0.0
    p = tired.next_state_probabilities("Evaluating", "idle", 3)
    assert p[HUMAN_STATES.index("Tired")] == pytest.approx(0.5) and p.sum() == pytest.approx(1.0)
    first_tired = Counter()
    for seed in range(300):
        h = _human(types, seed)
        h.start_task(35, "tired")
        for step in range(1, 6):
            h.step(h.choose_action(), None)
            if h.state == "Tired":
                first_tired[step] += 1
                break
    assert first_tired and min(first_tired) == 3


@pytest.mark.parametrize("value, match", [("[0, \"x\"]", ">= 1"), ("[2.5, \"x\"]", "whole number"),
                                          ("2", "reason")])
def test_a_bad_onset_names_the_file_and_the_field(tmp_path, value, match):
    from cobot_drake.collab.config import ConfigError, model_path
    from cobot_drake.collab.human_types import load_human_type
    text = model_path("human_tired.yaml").read_text()
    start = text.index("  Tired: [3,")
    path = tmp_path / "human_tired.yaml"
    path.write_text(text[:start] + f"  Tired: {value}\n" + text[text.index("\n", start) + 1:])
    with pytest.raises(ConfigError, match=match) as err:
        load_human_type(path)
    assert "human_tired.yaml" in str(err.value) and "onset.Tired" in str(err.value)

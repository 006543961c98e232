"""The ceiling of what any robot could win (cobot_drake.ceiling)."""

from cobot_drake.ceiling import ScriptedTakeover, scenario_ceiling, scripted_outcomes, share_of_gain
from cobot_drake.cell import scenario_runner
from cobot_drake.scenario import ScenarioConfig


def test_no_script_is_the_human_alone_and_the_best_is_at_least_every_script():
    cfg = ScenarioConfig(reactions="logged", tasks=6, seed=7)
    alone = [t.outcome == "success" for t in scenario_runner(
        ScenarioConfig(robot="none", reactions="logged", tasks=6, seed=7)).run()]
    assert scripted_outcomes(cfg, None) == alone  # her draws do not depend on a robot that never acts
    r = scenario_ceiling(cfg, max_decision=3)
    assert r["alone"] == alone and all(b >= a for a, b in zip(r["alone"], r["best"]))
    for k in (1, 2, 3):
        assert all(b >= s for s, b in zip(scripted_outcomes(cfg, k), r["best"]))


def test_a_script_takes_over_at_its_decision_and_plans_before():
    robot = ScriptedTakeover(3)
    actions = []
    for _ in range(4):
        robot.observe(None, 0.0)
        actions.append(robot.decide())
    assert actions == ["graspPlanning", "graspPlanning", "grasp", "idle"]


def test_share_of_gain():
    assert abs(share_of_gain(0.8, 0.5, 1.0) - 0.6) < 1e-12
    assert share_of_gain(0.5, 0.5, 0.5) is None

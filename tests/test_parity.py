"""The plant-free runner and the Drake diagram describe one world.

Both run the processes of cobot_drake.collab.task on the objects of cobot_drake.cell.make_cell,
and the runner ticks them in the order Drake's Simulator does (collab/episode.py's docstring), so
on the same config every task log is the same: outcome, who succeeded, warnings, the robot's
actions and estimates, rewards, and the event times themselves (not merely within one tick). The
only part of the diagram the runner leaves out is the arm's physics, which no rule reads.
"""

import pytest

from cobot_drake.cell import scenario_runner
from cobot_drake.scenario import ScenarioConfig
from cobot_drake.station import build_station

CASES = [ScenarioConfig(robot="reactive", tasks=12, seed=0),
         ScenarioConfig(robot="proactive", tasks=12, seed=1),
         ScenarioConfig(robot="none", tasks=12, seed=2),
         ScenarioConfig(robot="proactive", tasks=8, seed=3, har="oracle", t_max_s=20.0),
         # the logged human: take-overs during her grasp (one lands), refusals held until her gesture
         ScenarioConfig(robot="reactive", tasks=12, seed=3, reactions="logged")]


@pytest.mark.parametrize("cfg", CASES, ids=lambda c: f"{c.robot}-{c.har}-seed{c.seed}")
def test_runner_and_diagram_give_the_same_task_logs(cfg):
    runner = scenario_runner(cfg).run()
    diagram = build_station(cfg).run()
    assert len(runner) == len(diagram) == cfg.tasks
    for a, b in zip(runner, diagram):
        assert (a.index, a.human_type, a.outcome, a.who, a.warnings) == (b.index, b.human_type, b.outcome, b.who,
                                                                         b.warnings)
        assert [(d.action, d.estimate, d.observation) for d in a.decisions] == \
               [(d.action, d.estimate, d.observation) for d in b.decisions]
        assert abs(a.duration_s - b.duration_s) <= cfg.period_s  # the stated bound; in fact equal
        assert a.to_dict() == b.to_dict()  # everything, times and rewards included
    assert {t.outcome for t in runner} >= {"success"}
    if cfg.robot != "none":
        assert any(d.action != "idle" for t in runner for d in t.decisions)  # the robot acted in these runs
    # her step lengths are drawn: more distinct lengths than the timing has medians
    assert len({round(d, 6) for t in runner for _, _, _, d in t.human_steps}) > 20
    if cfg.reactions == "logged":  # the new event order is exercised and equal in both
        in_flight = [t.who for t in runner for time, _, _ in t.takeovers for _, a, start, d in t.human_steps
                     if a == "graspAttempt" and start <= time < start + d]
        assert "human" in in_flight and any(t.warnings for t in runner)

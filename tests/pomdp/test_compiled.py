"""The warm-up compiles every specialisation the cell's robots use, so a package built with it
(setup.py) compiles nothing on first use."""

import pytest


@pytest.mark.slow
def test_after_the_warm_up_a_robots_run_compiles_nothing_new():
    from cobot_drake.cell import make_cell
    from cobot_drake.collab.episode import ScenarioRunner
    from cobot_drake.pomdp import _despot_kernel, _offline_kernel
    from cobot_drake.pomdp.compiled import warm_up
    from cobot_drake.scenario import ScenarioConfig
    warm_up()
    kernels = {(m.__name__, n): getattr(m, n) for m in (_despot_kernel, _offline_kernel) for n in dir(m)
               if hasattr(getattr(m, n), "signatures")}
    before = {key: len(k.signatures) for key, k in kernels.items()}
    for cfg in (ScenarioConfig(robot="proactive", tasks=1), ScenarioConfig(robot="proactive", tasks=1,
                                                                           proactive_model="v2")):
        ScenarioRunner(make_cell(cfg)).run()
    assert {key for key, k in kernels.items() if len(k.signatures) > before[key]} == set()

"""The warm-up compiles every specialisation the cell's robots use, so a package built with it
(setup.py) compiles nothing on first use; a command says so while it prepares them."""

import io

import pytest

from cobot_drake.pomdp import compiled


@pytest.mark.slow
def test_after_the_warm_up_a_robots_run_compiles_nothing_new():
    from cobot_drake.cell import make_cell
    from cobot_drake.collab.episode import ScenarioRunner
    from cobot_drake.pomdp import _bound_kernel, _despot_kernel, _offline_kernel
    from cobot_drake.pomdp.compiled import warm_up
    from cobot_drake.scenario import ScenarioConfig
    warm_up(kernels=("DESPOT",))  # what a run or a study prepares
    kernels = {(m.__name__, n): getattr(m, n) for m in (_despot_kernel, _offline_kernel, _bound_kernel)
               for n in dir(m)
               if hasattr(getattr(m, n), "signatures")}
    before = {key: len(k.signatures) for key, k in kernels.items()}
    for cfg in (ScenarioConfig(robot="proactive", tasks=1), ScenarioConfig(robot="proactive", tasks=1,
                                                                           proactive_model="v2")):
        ScenarioRunner(make_cell(cfg)).run()
    assert {key for key, k in kernels.items() if len(k.signatures) > before[key]} == set()


def test_a_command_says_which_kernels_it_prepares_and_how_long_it_took(monkeypatch):
    ran, err = [], io.StringIO()
    monkeypatch.setitem(compiled.KERNELS, "a solver", lambda: ran.append("a solver"))
    compiled.prepare(("a solver",), err=err, clock=iter([10.0, 12.5]).__next__)  # an injected clock
    assert ran == ["a solver"]
    assert err.getvalue() == ("preparing the compiled kernels of a solver (compiled on first use, then cached) ... "
                              "2.5 s\n")


def test_the_warm_up_runs_only_the_kernels_named(monkeypatch):
    ran = []
    for name in list(compiled.KERNELS):
        monkeypatch.setitem(compiled.KERNELS, name, lambda name=name: ran.append(name))
    compiled.warm_up(kernels=("DESPOT",))
    assert ran == ["DESPOT"]
    compiled.warm_up()
    assert ran == ["DESPOT", *compiled.KERNELS]


def test_a_study_prepares_the_kernels_of_its_conditions_planners_only():
    """An experiment of robots that do not plan prepares nothing (and says nothing); one with the
    proactive robots prepares each planner they run, once."""
    from cobot_drake.scenario import ScenarioConfig
    from cobot_drake.study import CONDITIONS
    from cobot_drake.study.runs import planner_kernels
    base = ScenarioConfig()

    def _kernels(base, conditions):
        return planner_kernels(CONDITIONS[c].config(base, k) for c in conditions for k in range(2))
    assert _kernels(base, ("reactive", "human_alone")) == ()
    assert _kernels(base, ("proactive", "reactive", "authors_proactive")) == ("DESPOT",)
    assert _kernels(base, ("proactive", "proactive_offline")) == ("DESPOT", "the offline solver")
    err = io.StringIO()
    compiled.prepare((), err=err)
    assert err.getvalue() == ""

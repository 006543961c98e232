"""cobot_drake.study.runs.run_all: the kernels it prepares where the runs go, and what it starts
early while a worker would wait."""

import threading
import time

import pytest

import cobot_drake.executor
from cobot_drake.scenario import ScenarioConfig
from cobot_drake.study.runs import run_all, run_dir


class _Executor:
    """Hands back each run as done without running it, and notes at each how many were done when
    ``started`` was first set."""

    def __init__(self, started: threading.Event):
        self.started, self.done, self.done_when_started = started, 0, None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        pass

    def imap_unordered(self, fn, items, **kwargs):
        for item in items:
            time.sleep(0.05)  # the thread started at the previous run gets to run
            if self.started.is_set() and self.done_when_started is None:
                self.done_when_started = self.done
            self.done += 1
            yield item, None


def test_the_executor_prepares_the_kernels_of_the_runs_left_to_do(tmp_path, monkeypatch):
    """Those of the planners the runs not done yet plan with, each once; none once every run is
    done (a resumed study loads nothing); the study's progress flag says whether it is said."""
    asked = []

    def make_executor(jobs, cluster=None, kernels=(), progress=False):
        asked.append((kernels, progress))
        return _Executor(threading.Event())
    monkeypatch.setattr(cobot_drake.executor, "make_executor", make_executor)
    runs = [(robot, k, ScenarioConfig(robot=robot, tasks=2, seed=k), tmp_path)
            for robot in ("reactive", "proactive") for k in range(2)]
    run_all(runs, 2, progress=True, engine="runner")
    run_all(runs[:2], 2, progress=False, engine="runner")
    for k in range(2):  # the proactive runs done: nothing of theirs to prepare
        run_dir(tmp_path, "proactive", k).mkdir(parents=True)
        (run_dir(tmp_path, "proactive", k) / "summary.json").write_text("{}")
    run_all(runs, 2, progress=True, engine="runner")
    assert asked == [(("DESPOT",), True), ((), False), ((), True)]


@pytest.mark.parametrize("jobs, n_runs", [(1, 5), (2, 5), (3, 5), (3, 2)])
def test_what_the_study_needs_next_starts_once_a_worker_would_wait(tmp_path, monkeypatch, jobs, n_runs):
    started, finished = threading.Event(), threading.Event()
    calls = []
    executor = _Executor(started)
    monkeypatch.setattr(cobot_drake.executor, "make_executor", lambda jobs, cluster=None, kernels=(), progress=False: executor)

    def early():
        calls.append(threading.current_thread() is not threading.main_thread())
        started.set()
        time.sleep(0.2)
        finished.set()

    runs = [("reactive", k, ScenarioConfig(robot="reactive", tasks=2, seed=k), tmp_path) for k in range(n_runs)]
    run_all(runs, jobs, progress=False, engine="runner", while_idle=early)
    if jobs == 1:  # one job: no worker ever waits while runs are left
        assert calls == []
        return
    # started once, on a thread, as the run that left fewer runs than jobs came back (at once with fewer
    # runs than jobs); joined before the return
    assert calls == [True] and finished.is_set()
    assert executor.done_when_started == max(0, n_runs - jobs + 1)


def test_an_error_of_what_starts_early_is_left_to_the_study(tmp_path, monkeypatch):
    """No traceback from the thread: the study meets the error when it makes the call itself."""
    monkeypatch.setattr(cobot_drake.executor, "make_executor", lambda jobs, cluster=None, kernels=(), progress=False: _Executor(threading.Event()))
    escaped, calls = [], []
    monkeypatch.setattr(threading, "excepthook", escaped.append)

    def broken():
        calls.append(1)
        raise ImportError("no matplotlib")

    runs = [("reactive", k, ScenarioConfig(robot="reactive", tasks=2, seed=k), tmp_path) for k in range(3)]
    run_all(runs, 2, progress=False, engine="runner", while_idle=broken)
    assert calls == [1] and escaped == []



class _Stop(Exception):
    pass


def test_both_studies_start_their_reports_libraries_early(tmp_path, monkeypatch):
    """What the experiment and the ablation start while a worker waits is the report's first
    imports: pyplot and the statistics' quantiles."""
    import cobot_drake.study.ablation as ablation
    import cobot_drake.study.figures as figures
    import cobot_drake.study.runs as runs
    called, passed = [], []
    monkeypatch.setattr(figures, "pyplot", lambda: called.append("pyplot"))
    monkeypatch.setattr(figures, "preload", lambda: called.append("scipy.special"))
    figures.report_libraries()
    assert called == ["pyplot", "scipy.special"]

    def run_all(*args, while_idle=None, **kwargs):
        passed.append(while_idle)
        raise _Stop
    monkeypatch.setattr(runs, "run_all", run_all)
    monkeypatch.setattr(ablation, "run_all", run_all)
    cfg = ScenarioConfig(tasks=2)
    with pytest.raises(_Stop):
        runs.run_experiment(cfg, 1, tmp_path / "experiment", 2, progress=False)
    with pytest.raises(_Stop):
        ablation.run_ablation(cfg, {"trust": [0.5]}, 1, tmp_path / "ablation", 2, progress=False)
    assert passed == [figures.report_libraries] * 2

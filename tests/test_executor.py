"""The executors: a local pool and Dask give the same files; a lost worker's runs are retried;
a run's own error is re-raised, not retried."""

import json
import multiprocessing
import os
import subprocess
import sys
import textwrap
from concurrent.futures.process import BrokenProcessPool
from pathlib import Path

import pytest

from cobot_drake import executor
from cobot_drake.executor import WORKER_THREADS, DaskExecutor, ExecutorError, InProcess, LocalPool, make_executor
from cobot_drake.study import run_experiment
from cobot_drake.scenario import ScenarioConfig
from tests.executor_jobs import blas_threads, die_once, fail, pid, square

os.environ.setdefault("DRAKE_ALLOW_NETWORK", "meshcat")


def _files(root: Path) -> dict[str, bytes]:
    return {str(p.relative_to(root)): p.read_bytes() for p in sorted(root.rglob("*"))
            if p.is_file() and p.name != ".lock"}


def test_local_pool_returns_every_item_with_its_result(monkeypatch):
    """Every item with its result; the workers run their BLAS on one thread, and this process's
    environment is left as it was."""
    for name in WORKER_THREADS:  # unset here, and as it was after the test
        monkeypatch.delenv(name, raising=False)
    with LocalPool(2) as ex:
        got = dict(ex.imap_unordered(square, [(i,) for i in range(6)], progress=False))
        threads = {v for _, v in ex.imap_unordered(blas_threads, [(i,) for i in range(4)], progress=False)}
        assert not set(WORKER_THREADS) & set(os.environ)
    assert got == {(i,): i * i for i in range(6)}
    assert threads == {"1"}
    monkeypatch.setenv("OPENBLAS_NUM_THREADS", "2")  # a setting of the user's own is the workers' too
    with LocalPool(2) as ex:
        threads = {v for _, v in ex.imap_unordered(blas_threads, [(i,) for i in range(4)], progress=False)}
    assert threads == {"2"} and os.environ["OPENBLAS_NUM_THREADS"] == "2"


_FORKED = textwrap.dedent("""
    import contextlib, io, json, os
    from cobot_drake.executor import LocalPool
    from tests.executor_jobs import loaded

    def facts(progress=False):
        with LocalPool(2, kernels=("DESPOT",), progress=progress) as ex:
            return sorted({v for _, v in ex.imap_unordered(loaded, [(i,) for i in range(4)], progress=False)})
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        first = facts(progress=True)
        again = facts(progress=True)  # the same server: nothing to load, nothing said
    os.environ["COBOT_TEST_MARK"] = "changed"
    changed = facts()
    del os.environ["COBOT_TEST_MARK"]
    print(json.dumps({"pid": os.getpid(), "first": first, "again": again, "changed": changed,
                      "restored": facts(), "err": err.getvalue()}))
""")


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the fork server serves the pools on Linux")
def test_a_pools_workers_are_forked_from_a_server_that_loaded_the_engine_its_kernels_and_the_recognizer():
    """A fresh process's pools: the workers' parent is the fork server (not the process), which
    loaded the engine, the kernels named and the default recognizer before any job, and said so
    once. A pool under another environment spawns workers that see it; the old environment back,
    the server serves again. The server is gone once the process has ended."""
    root = Path(__file__).resolve().parents[1]
    proc = subprocess.run([sys.executable, "-c", _FORKED], cwd=root, capture_output=True, text=True, timeout=300,
                          env={**os.environ, "PYTHONPATH": str(root)})
    assert proc.returncode == 0, proc.stderr
    got = json.loads(proc.stdout)
    (server, *first), = got["first"]
    assert server != got["pid"] and first == [True, True, True, None]
    assert got["again"] == got["restored"] == got["first"]
    assert got["changed"] == [[got["pid"], False, False, False, "changed"]]  # spawned, with the new environment
    assert got["err"].count("preparing the compiled kernels of DESPOT in the workers' fork server") == 1
    with pytest.raises(ProcessLookupError):  # capture_output waited for the server's streams to close
        for _ in range(100):
            os.kill(server, 0)
            subprocess.run(["sleep", "0.05"])


def test_a_fork_server_that_cannot_start_leaves_the_workers_spawned(monkeypatch, capsys):
    """The workers are spawned then, and the kernels are loaded here first, said so."""
    class NoServer:
        def __init__(self, **_):
            pass

        def start(self):
            raise EOFError("the server died as it started")
    monkeypatch.setitem(executor._server, "environment", None)
    monkeypatch.setattr(multiprocessing.get_context("forkserver"), "Process", NoServer)
    loaded = []
    monkeypatch.setattr(executor, "warm_up", lambda kernels: loaded.append(kernels))

    def prepare(kernels, where="", load=None):
        loaded.append((kernels, where))
        if load is not None:
            load()
    monkeypatch.setattr(executor, "prepare", prepare)
    assert executor._worker_context(("DESPOT",), progress=False).get_start_method() == "spawn"
    assert executor._server["environment"] is None and loaded == [("DESPOT",)]
    assert executor._worker_context(("DESPOT",), progress=True).get_start_method() == "spawn"
    assert loaded[1:] == [(("DESPOT",), " in the workers' fork server"), (("DESPOT",), "")]  # then here, said


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="the fork server serves the pools on Linux")
def test_a_running_servers_later_pool_loads_nothing_here(monkeypatch):
    """Its workers fork from the server; a kernel it did not load, each loads on first use."""
    loaded = []
    monkeypatch.setattr(executor, "warm_up", lambda **kw: loaded.append(kw))
    monkeypatch.setattr(executor, "prepare", lambda *a, **kw: loaded.append(a))
    with executor._worker_threads():
        monkeypatch.setitem(executor._server, "environment", dict(os.environ))
    assert executor._worker_context(("POMCP",), progress=True).get_start_method() == "forkserver"
    assert loaded == []
    monkeypatch.setenv("COBOT_TEST_MARK", "another")  # another environment: spawned, once loaded here
    assert executor._worker_context(("POMCP",), progress=True).get_start_method() == "spawn"
    assert loaded == [(("POMCP",),)]


def test_a_script_that_starts_a_study_unguarded_is_told_to_guard_it(tmp_path):
    """Each worker imports the script that started its pool; one that starts a study at import
    starts it again in every worker. There the study is refused, naming the guard (not "another
    experiment is writing", the script itself holding the folder), and so is the script's call."""
    script = tmp_path / "mine.py"
    script.write_text("from pathlib import Path\n"
                      "from cobot_drake.scenario import ScenarioConfig\n"
                      "from cobot_drake.study import run_experiment\n"
                      f"run_experiment(ScenarioConfig(tasks=1), 2, Path({str(tmp_path / 'out')!r}), 2, progress=False,"
                      " engine='runner')\n")
    root = Path(__file__).resolve().parents[1]
    proc = subprocess.run([sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True, timeout=300,
                          env={**os.environ, "PYTHONPATH": str(root)})
    assert proc.returncode == 1
    guard = 'if __name__ == "__main__":'
    assert f"one of its worker processes imported the script that started it: call it under `{guard}`" in proc.stderr
    assert "is writing to" not in proc.stderr  # the lock held by the script itself
    last = proc.stderr.rstrip().splitlines()[-1]
    assert last.endswith(f"from a script of your own, start the study under `{guard}`)")


def test_local_pool_retries_the_runs_of_a_lost_worker(tmp_path):
    with LocalPool(2, retries=2) as ex:
        got = dict(ex.imap_unordered(die_once, [(i, str(tmp_path)) for i in range(4)], progress=False))
    assert {k[0]: v for k, v in got.items()} == {0: 100, 1: 101, 2: 102, 3: 103}
    assert (tmp_path / "died-1").exists()


def test_a_worker_lost_while_the_runs_are_submitted_has_them_retried(monkeypatch):
    """A worker that dies before the last run is submitted breaks the pool at a submit (a script's
    worker dying at its import does): every run is still done, once each."""
    new_pool, broken = LocalPool._new_pool, []

    def breaking_at_the_second_submit(self):
        pool = new_pool(self)
        if not broken:  # the first pool only
            broken.append(pool)
            submit, calls = pool.submit, []

            def submit_once(*args, **kwargs):
                calls.append(args)
                if len(calls) == 2:
                    raise BrokenProcessPool("a child process terminated abruptly")
                return submit(*args, **kwargs)
            pool.submit = submit_once
        return pool
    monkeypatch.setattr(LocalPool, "_new_pool", breaking_at_the_second_submit)
    with LocalPool(2, retries=2) as ex:
        got = list(ex.imap_unordered(square, [(i,) for i in range(5)], progress=False))
    assert broken and sorted(got) == [((i,), i * i) for i in range(5)]


def test_one_job_runs_in_this_process_in_order():
    """One job and no cluster: no worker to start, the runs execute here, one after the other (the
    files are a cluster's: the two-worker test below)."""
    with make_executor(1) as ex:
        assert isinstance(ex, InProcess)
        assert list(ex.imap_unordered(pid, [(i,) for i in range(3)], progress=False)) == [((i,), os.getpid())
                                                                                          for i in range(3)]
        with pytest.raises(ValueError, match="bad item 3"):
            list(ex.imap_unordered(fail, [(3,)], progress=False))
    assert isinstance(make_executor(2), LocalPool)


def test_a_runs_own_error_is_raised_not_retried():
    with LocalPool(1) as ex:
        with pytest.raises(ValueError, match="bad item 3"):
            list(ex.imap_unordered(fail, [(3,)], progress=False))


def test_unreachable_cluster_is_a_clear_error():
    with pytest.raises(ExecutorError, match="cannot reach the Dask scheduler at tcp://127.0.0.1:9"):
        DaskExecutor("tcp://127.0.0.1:9", connect_timeout_s=0.25)
    with pytest.raises(ExecutorError, match="positive worker count"):
        make_executor(1, "local:x")


@pytest.mark.parametrize("address", ["bogus", "tcp://127.0.0.1", "http://host:1", "host:99999", "local:0", ":8786"])
def test_a_cluster_address_that_cannot_be_one_is_refused_before_anything_connects(address):
    from cobot_drake.executor import check_cluster
    with pytest.raises(ExecutorError, match="--cluster"):
        check_cluster(address)
    with pytest.raises(ExecutorError):
        make_executor(1, address)
    assert check_cluster("tcp://[::1]:8786") and check_cluster("head:8786") and check_cluster("local:2")


def test_the_cli_names_a_bad_cluster_address_in_one_line(tmp_path, capsys):
    from cobot_drake import cli
    assert cli.main(["experiment", "--cluster", "bogus", "--out", str(tmp_path / "e")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "argument --cluster" in err and "'bogus'" in err
    assert not (tmp_path / "e").exists()


@pytest.fixture(scope="module")
def local_cluster():
    with make_executor(2, "local:2") as ex:
        yield ex


def test_dask_cluster_retries_a_lost_worker(local_cluster, tmp_path):
    got = dict(local_cluster.imap_unordered(die_once, [(i, str(tmp_path)) for i in range(4)], progress=False))
    assert sorted(got.values()) == [100, 101, 102, 103]


def test_a_two_worker_local_cluster_writes_the_same_files_as_one_job(tmp_path, local_cluster):
    """The files of a Dask cluster's two workers are those of one job (run in this process)."""
    cfg = ScenarioConfig(tasks=3)
    run_experiment(cfg, 2, tmp_path / "one", jobs=1, engine="runner", progress=False)
    address = local_cluster.client.scheduler.address  # an already running scheduler, as with --cluster
    run_experiment(cfg, 2, tmp_path / "dask", jobs=1, engine="runner", progress=False, cluster=address)
    one, dask = _files(tmp_path / "one"), _files(tmp_path / "dask")
    assert len(one) == 6 * 2 + 7  # 6 runs of 2 files; experiment.json, table1.json/.md, per_task.csv, report.md, 2 figures
    assert one == dask

"""Where the runs of an experiment, an ablation or a calibration execute, behind one interface.

    with make_executor(jobs=2) as ex:                      # a local pool of 2 worker processes
    with make_executor(jobs=1) as ex:                      # one job: the runs execute in this process
        for item, result in ex.imap_unordered(fn, items, desc="experiment"):
            ...
    with make_executor(cluster="tcp://host:8786") as ex:   # a running Dask scheduler
    with make_executor(cluster="local:2") as ex:           # a Dask LocalCluster of 2 processes

``fn`` must be a module-level function and every item a picklable tuple of its arguments; results
come back as they complete, each paired with its item, under one progress bar (tqdm, on stderr).

The local pool is the default: it opens no ports and starts no scheduler or nanny processes; here
its first start took 1.0 s (its fork server's load of the engine, below) against the
``LocalCluster``'s 0.9–1.1 s, a worker's proportional share of memory was 28 MiB against about
47 MiB a Dask worker, and a small experiment after them took 2.9–3.3 s against 3.7–4.9 s
(``benchmarks/bench_executors.py`` measures both in one run). Both retry the runs of a lost worker: the
pool by restarting itself (``BrokenProcessPool``) up to ``retries`` times, Dask through its
scheduler (``distributed.scheduler.allowed-failures``). An exception raised by ``fn`` itself is
not retried: it is re-raised here, as from a plain call.

With one job and no cluster the runs execute in the calling process, one after the other: a worker
would only add its start-up (a fresh interpreter importing the package and loading the compiled
kernels the command has loaded already; about 2 CPU s a command here). A run killed there takes the
command with it; its folder stays ``.partial``, and the rerun resumes from the finished runs.

A pool's workers are never forked from this process: a parent that already runs pydrake's or
BLAS's threads can deadlock a fork. On Linux they are forked from multiprocessing's fork server,
a fresh single-threaded process started once per process, which has loaded the engine and the
runs' compiled kernels first (:mod:`.pool_worker`): a worker then starts in milliseconds, where a
spawned one imports the package and loads the kernels itself (about 1.2 s here). A pool whose
environment is not the one the server started with spawns its workers, as do pools elsewhere,
once this process has loaded the kernels (so that a cold cache compiles once, not in each worker).
A spawned worker's exit skips the final garbage collection (:mod:`.process_exit`): the pool's
close waits for it, about half a second of each study otherwise; a forked one exits at once.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import sys
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Callable, Iterable, Iterator

from .pomdp.compiled import prepare, warm_up
from .process_exit import skip_final_collection


class ExecutorError(RuntimeError):
    """The executor cannot run (a cluster that cannot be reached, workers that keep dying)."""


# a pool's worker imports the script that started it first (Python's multiprocessing); so a script
# of one's own must start a study under this guard, or each worker starts the study again
MAIN_GUARD = 'if __name__ == "__main__":'


def refuse_while_a_worker_imports() -> None:
    """An :class:`ExecutorError` if this process is a pool's worker still importing the script
    that started the pool: a study begun there would start again in every worker (and each would
    find its output folder held by the script that started them)."""
    if getattr(multiprocessing.current_process(), "_inheriting", False):
        raise ExecutorError("a study was started while one of its worker processes imported the script that "
                            f"started it: call it under `{MAIN_GUARD}`, since each worker imports that script first")


class _Lines:
    """A stream for tqdm when stderr is not a terminal (a CI log, a file): each refresh becomes a
    line of its own instead of a carriage-return overwrite."""

    def __init__(self, stream):
        self.stream = stream

    def write(self, text: str) -> None:
        text = text.replace("\r", "").strip("\n")
        if text.strip():
            self.stream.write(text + "\n")

    def flush(self) -> None:
        self.stream.flush()


def progress_bar(total: int, initial: int = 0, desc: str = "", unit: str = "run", enabled: bool = True):
    """A tqdm bar on stderr; when stderr is not a terminal, one line a step (at most one every 10 s
    after the first), so logs stay readable."""
    from tqdm import tqdm
    tty = sys.stderr.isatty()
    return tqdm(total=total, initial=initial, desc=desc, unit=unit, file=sys.stderr if tty else _Lines(sys.stderr),
                disable=not enabled, dynamic_ncols=tty, mininterval=0.5 if tty else 10.0, ascii=not tty, leave=True)


def _bar(n_items: int, desc: str, progress: bool, initial: int, total: int | None):
    """An executor's bar over its ``n_items`` runs, after ``initial`` done (of ``total``, default all)."""
    return progress_bar(initial + n_items if total is None else total, initial, desc, enabled=progress)


# a run is single-threaded: its matrices are small, and a worker's BLAS threads would only compete
# with the other workers for the cores (docs/performance.md, "The evaluation's plant-alone bound")
WORKER_THREADS = {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1"}


@contextlib.contextmanager
def _worker_threads():
    """:data:`WORKER_THREADS` in this process's environment, where it sets none itself, while workers
    are spawned (a spawned worker reads them as it starts, before numpy); the environment as it was
    afterwards, so nothing else this process starts inherits them."""
    added = {name: value for name, value in WORKER_THREADS.items() if name not in os.environ}
    os.environ.update(added)
    try:
        yield
    finally:
        for name in added:
            os.environ.pop(name, None)


POOL_KERNELS = "COBOT_DRAKE_POOL_KERNELS"  # the kernels the fork server loads (its start's environment only)
_server = {"environment": None}  # os.environ as this process's fork server started with it


def _ready() -> None:
    """A process forked from the fork server as soon as it has loaded :mod:`.pool_worker`."""


def _start_server(kernels: tuple[str, ...], progress: bool) -> bool:
    """Start this process's fork server (with :data:`WORKER_THREADS` applied, the caller's part),
    loading :mod:`.pool_worker` and ``kernels``, and wait until it forks: whether it does. Said
    on stderr while it loads, if ``progress`` and there are kernels."""
    from . import pool_worker
    context = multiprocessing.get_context("forkserver")
    context.set_forkserver_preload([pool_worker.__name__])
    environment = dict(os.environ)
    os.environ[POOL_KERNELS] = ",".join(kernels)

    def fork_one():
        process = context.Process(target=_ready)
        process.start()  # returns once the server has loaded what it preloads and forked
        process.join()
    try:
        if progress and kernels:
            prepare(kernels, where=" in the workers' fork server", load=fork_one)
        else:
            fork_one()
    except (OSError, EOFError):  # a server that could not start: the workers are spawned
        return False
    finally:
        os.environ.pop(POOL_KERNELS, None)
    _server["environment"] = environment
    return True


def _worker_context(kernels: tuple[str, ...], progress: bool):
    """How a pool's workers start: forked from the fork server (Linux), started now if it is not,
    while this process's environment is the one it started with; else spawned, once this process
    has compiled or loaded ``kernels`` (so that a cold cache compiles once, not in each worker).
    Kernels that a running server did not load (a later pool's other planner) each forked worker
    loads on first use, from the cache that the install step or an earlier use has filled."""
    if sys.platform.startswith("linux"):
        with _worker_threads():
            if _server["environment"] is None and _start_server(kernels, progress) or \
                    _server["environment"] == dict(os.environ):
                return multiprocessing.get_context("forkserver")
    _load_here(kernels, progress)
    return multiprocessing.get_context("spawn")


def _load_here(kernels: tuple[str, ...], progress: bool) -> None:
    """Compile or load ``kernels`` in this process, said so on stderr if ``progress``."""
    if progress:
        prepare(kernels)
    elif kernels:
        warm_up(kernels=kernels)


class LocalPool:
    """``jobs`` worker processes on this machine (``concurrent.futures``). The workers start with
    :data:`WORKER_THREADS` where this process's environment sets none, so each runs its BLAS on
    one thread; this process's own environment is left as it was. ``kernels`` (names of
    :data:`cobot_drake.pomdp.compiled.KERNELS`) are the compiled kernels the runs plan with,
    loaded before the first run starts and said so on stderr if ``progress``."""

    name = "local process pool"

    def __init__(self, jobs: int, retries: int = 2, kernels: tuple[str, ...] = (), progress: bool = False):
        self.jobs, self.retries = max(1, int(jobs)), retries
        self.kernels, self.progress = tuple(kernels), progress
        self._pool = self._context = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close(wait=exc[0] is None)

    def close(self, wait: bool = True) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=wait, cancel_futures=True)
            self._pool = None

    def _start_method(self):
        """How this pool's workers start (:func:`_worker_context`), decided once."""
        if self._context is None:
            self._context = _worker_context(self.kernels, self.progress)
        return self._context

    def _new_pool(self):
        self.close(wait=False)
        self._pool = ProcessPoolExecutor(max_workers=self.jobs, mp_context=self._start_method(),
                                         initializer=skip_final_collection)  # a worker's exit is waited for
        return self._pool

    def imap_unordered(self, fn: Callable, items: Iterable[tuple], desc: str = "", progress: bool = True,
                       initial: int = 0, total: int | None = None) -> Iterator:
        items = list(items)
        self._start_method()  # before the bar, which its line would break
        with _bar(len(items), desc, progress, initial, total) as bar:
            todo, attempts = list(items), 0
            while todo:
                pool = self._new_pool()
                pending, done = {}, set()  # future -> index into todo; the indices yielded
                try:
                    with _worker_threads():  # a pool starts its workers as work is submitted
                        for i, item in enumerate(todo):  # a worker may die before the last is in
                            pending[pool.submit(fn, *item)] = i
                    while pending:
                        finished, _ = wait(pending, return_when=FIRST_COMPLETED)
                        for f in finished:
                            result = f.result()  # a worker's own error is re-raised here
                            i = pending.pop(f)
                            done.add(i)
                            bar.update(1)
                            yield todo[i], result
                    todo = []
                except BrokenProcessPool:  # a worker died (killed, out of memory): run what is left again
                    attempts += 1
                    todo = [item for i, item in enumerate(todo) if i not in done]
                    if attempts > self.retries:
                        raise ExecutorError(f"worker processes died {attempts} times; {len(todo)} runs not done "
                                            f"(out of memory? try fewer --jobs; from a script of your own, start "
                                            f"the study under `{MAIN_GUARD}`)") from None
                    bar.write(f"a worker process died; running its {len(todo)} unfinished runs again "
                              f"({attempts}/{self.retries})", file=sys.stderr)
                except BaseException:
                    self.close(wait=False)
                    raise


class InProcess:
    """The runs executed in this process, in order (one job, no cluster). ``kernels`` and
    ``progress`` as :class:`LocalPool`'s: the kernels are loaded here, as the executor opens."""

    name = "this process"

    def __init__(self, kernels: tuple[str, ...] = (), progress: bool = False):
        self.kernels, self.progress = tuple(kernels), progress

    def __enter__(self):
        if self.progress:  # else the first run loads them
            prepare(self.kernels)
        return self

    def __exit__(self, *exc):
        pass

    def imap_unordered(self, fn: Callable, items: Iterable[tuple], desc: str = "", progress: bool = True,
                       initial: int = 0, total: int | None = None) -> Iterator:
        items = list(items)
        with _bar(len(items), desc, progress, initial, total) as bar:
            for item in items:
                result = fn(*item)
                bar.update(1)
                yield item, result


class DaskExecutor:
    """A Dask cluster: a running scheduler at ``address`` (``tcp://host:8786``), or, with
    ``address=None``, a ``LocalCluster`` of ``jobs`` single-threaded worker processes."""

    name = "dask"

    def __init__(self, address: str | None = None, jobs: int = 1, connect_timeout_s: float = 10.0):
        try:
            from distributed import Client, LocalCluster
        except ImportError as exc:  # pragma: no cover - a dependency of the package
            raise ExecutorError(f"--cluster needs dask.distributed: {exc}") from None
        self._cluster = None
        try:
            if address is None:
                self._cluster = LocalCluster(n_workers=max(1, int(jobs)), threads_per_worker=1, processes=True,
                                             dashboard_address=None, host="127.0.0.1")
                self.client = Client(self._cluster)
            else:
                self.client = Client(address, timeout=f"{connect_timeout_s}s")
        except OSError as exc:
            self.close()
            raise ExecutorError(f"cannot reach the Dask scheduler at {address}: {exc}") from None
        self.name = f"dask ({address or f'LocalCluster of {jobs}'})"

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def close(self, wait: bool = True) -> None:
        client = getattr(self, "client", None)
        if client is not None:
            client.close()
            self.client = None
        if self._cluster is not None:
            self._cluster.close()
            self._cluster = None

    def imap_unordered(self, fn: Callable, items: Iterable[tuple], desc: str = "", progress: bool = True,
                       initial: int = 0, total: int | None = None) -> Iterator:
        from distributed import as_completed
        items = list(items)
        with _bar(len(items), desc, progress, initial, total) as bar:
            futures = {}
            for item in items:
                futures[self.client.submit(fn, *item, pure=False)] = item
            try:
                for f in as_completed(list(futures)):
                    result = f.result()  # re-raises the run's error (or KilledWorker after repeated losses)
                    bar.update(1)
                    yield futures[f], result
            except BaseException:
                self.client.cancel(list(futures))
                raise


DASK_SCHEMES = ("tcp", "tls", "ucx", "ws", "wss")  # the address schemes dask.distributed speaks


def check_cluster(address: str) -> str:
    """``address`` if it is ``local``, ``local:N`` (N >= 1) or a scheduler address
    ``[SCHEME://]HOST:PORT`` (SCHEME one of :data:`DASK_SCHEMES`); else :class:`ExecutorError`
    saying what is wrong with it."""
    if address == "local":
        return address
    if address.startswith("local:"):
        n = address.partition(":")[2]
        if not (n.isdigit() and int(n) >= 1):
            raise ExecutorError(f"--cluster local:N needs a positive worker count, got {address!r}")
        return address
    scheme, sep, rest = address.partition("://")
    if not sep:
        scheme, rest = "tcp", address
    host, colon, port = rest.rpartition(":")
    if scheme not in DASK_SCHEMES or not colon or not host or not (port.isdigit() and 0 < int(port) < 65536):
        raise ExecutorError(f"--cluster expects 'local', 'local:N' or a Dask scheduler address "
                            f"[{'|'.join(DASK_SCHEMES)}://]HOST:PORT, got {address!r}")
    return address


def make_executor(jobs: int = 1, cluster: str | None = None, kernels: tuple[str, ...] = (), progress: bool = False):
    """The executor for ``--jobs``/``--cluster``: ``cluster=None`` a local process pool of
    ``jobs``, or this process for one job; ``"local"`` or ``"local:N"`` a Dask LocalCluster (of
    N, default ``jobs``); anything else the address of a running Dask scheduler. ``kernels``, the
    compiled kernels the runs plan with, are loaded before the first run where the runs execute
    (for a cluster, here first: a cold cache compiles once), said so on stderr if ``progress``."""
    refuse_while_a_worker_imports()
    if cluster is None:
        return InProcess(kernels, progress) if int(jobs) <= 1 else LocalPool(jobs, kernels=kernels, progress=progress)
    check_cluster(cluster)
    _load_here(tuple(kernels), progress)
    if cluster == "local" or cluster.startswith("local:"):
        n = cluster.partition(":")[2]
        return DaskExecutor(None, int(n) if n else jobs)
    return DaskExecutor(cluster)

"""A quick exit still runs every exit handler, flushes what was written and keeps the exit code."""

import subprocess
import sys
import textwrap

from cobot_drake import cli, executor, process_exit


def test_the_exit_freezes_the_heap_after_the_handlers_and_loses_nothing(tmp_path):
    out = tmp_path / "left_open.txt"
    script = textwrap.dedent(f"""
        import atexit, gc, sys
        atexit.register(lambda: print("frozen at exit:", gc.get_freeze_count() > before[0]))  # after the freeze
        from cobot_drake.process_exit import skip_final_collection
        skip_final_collection()
        before = [gc.get_freeze_count()]  # the interpreter's start may freeze a few objects itself
        atexit.register(lambda: print("frozen before:", gc.get_freeze_count() > before[0]))  # before it
        f = open({str(out)!r}, "w")
        f.write("written, never closed")  # buffered: flushed as the file object is torn down
        sys.exit(3)
    """)
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=60)
    assert done.returncode == 3, done.stderr
    assert done.stdout.split("\n")[:2] == ["frozen before: False", "frozen at exit: True"]
    assert out.read_text() == "written, never closed"


def test_the_command_and_every_pool_worker_exit_quickly(monkeypatch):
    calls = []
    monkeypatch.setattr(cli, "skip_final_collection", lambda: calls.append("command"))
    monkeypatch.setattr(cli, "main", lambda: 0)
    assert cli.command() == 0 and calls == ["command"]
    pool = executor.LocalPool(1)
    try:
        assert pool._new_pool()._initializer is process_exit.skip_final_collection
    finally:
        pool.close()


def test_the_pools_fork_server_exits_quickly_too(monkeypatch):
    """The server that the pools' workers are forked from holds the engine; it ends with the
    process that started it, and its exit skips the final collection as theirs would."""
    import importlib
    from cobot_drake import pool_worker
    calls = []
    monkeypatch.setattr(process_exit, "skip_final_collection", lambda: calls.append("server"))
    try:
        importlib.reload(pool_worker)
    finally:
        monkeypatch.undo()
        importlib.reload(pool_worker)
    assert calls == ["server"]

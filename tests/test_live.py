"""The live Meshcat view: the clock waits for a viewer, the replay stays served until Ctrl-C,
and --no-wait runs unattended."""

import io
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

from cobot_drake.live import CONNECTED, ENTER, TIMEOUT, serve_until_interrupted, wait_for_viewer
from tests.conftest import run_cli

REPO = Path(__file__).resolve().parents[1]


class FakeClock:
    def __init__(self):
        self.t = 0.0

    def __call__(self):
        return self.t

    def sleep(self, dt):
        self.t += dt


def test_it_waits_until_a_browser_connects():
    clock, counts = FakeClock(), iter([0, 0, 0, 1])
    out = io.StringIO()
    assert wait_for_viewer(lambda: next(counts), stdin=None, out=out, clock=clock, sleep=clock.sleep) == CONNECTED
    assert abs(clock.t - 0.3) < 1e-9  # three polls of 0.1 s
    assert "waiting for a browser to connect" in out.getvalue() and "a browser connected: starting" in out.getvalue()


def test_it_waits_at_most_wait_s():
    clock = FakeClock()
    assert wait_for_viewer(lambda: 0, wait_s=2.0, out=io.StringIO(), clock=clock, sleep=clock.sleep) == TIMEOUT
    assert 2.0 <= clock.t < 2.2


def test_enter_starts_the_clock():
    r, w = os.pipe()
    with os.fdopen(r) as stdin, os.fdopen(w, "w") as writer:
        writer.write("\n")
        writer.flush()
        assert wait_for_viewer(lambda: 0, wait_s=5.0, stdin=stdin, out=io.StringIO(), sleep=lambda _: None) == ENTER


def test_a_closed_stdin_is_no_enter():
    r, w = os.pipe()
    os.close(w)
    clock = FakeClock()
    with os.fdopen(r) as stdin:
        assert wait_for_viewer(lambda: 0, wait_s=1.0, stdin=stdin, out=io.StringIO(), clock=clock,
                               sleep=clock.sleep) == TIMEOUT


def test_serving_stops_on_ctrl_c():
    out = io.StringIO()

    def interrupt(_):
        raise KeyboardInterrupt
    serve_until_interrupted(out, sleep=interrupt)
    assert "serving until Ctrl-C" in out.getvalue() and "stopped" in out.getvalue()


def test_ctrl_c_ends_serving_even_when_the_run_was_started_with_sigint_blocked_or_ignored(tmp_path):
    script = ("import signal, sys; sys.path.insert(0, %r)\n"
              "from cobot_drake.live import serve_until_interrupted\n"
              "serve_until_interrupted()\n") % str(REPO)

    def blocked_and_ignored():
        signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
        signal.signal(signal.SIGINT, signal.SIG_IGN)
    proc = subprocess.Popen([sys.executable, "-c", script], stderr=subprocess.PIPE, text=True,
                            preexec_fn=blocked_and_ignored)
    assert "serving until Ctrl-C" in proc.stderr.readline()
    proc.send_signal(signal.SIGINT)
    assert proc.wait(timeout=30) == 0 and "stopped" in proc.stderr.read()


def _cli(tmp_path, *extra):
    return [sys.executable, str(REPO / "run_scenario.py"), "--robot", "none", "--tasks", "1", "--seed", "2",
            "--out", str(tmp_path), "--meshcat", "--realtime-rate", "0", *extra]


def test_no_wait_runs_unattended(tmp_path):
    proc = run_cli(_cli(tmp_path, "--no-wait")[2:])
    assert proc.returncode == 0, proc.stderr
    assert "Meshcat: http://localhost" in proc.stderr and "waiting for a browser" not in proc.stderr
    assert (tmp_path / "summary.json").is_file()


def test_a_live_run_waits_then_serves_its_replay_until_ctrl_c(tmp_path):
    # the test process's own signal state, which a child inherits: blocked or ignored SIGINT is reported
    parent = f"blocked here: {signal.pthread_sigmask(signal.SIG_BLOCK, [])}, handler: {signal.getsignal(signal.SIGINT)}"
    proc = subprocess.Popen(_cli(tmp_path, "--wait-s", "0.5"), stderr=subprocess.PIPE, stdout=subprocess.PIPE,
                            stdin=subprocess.DEVNULL, text=True)
    lines, deadline = [], time.monotonic() + 240
    while time.monotonic() < deadline:
        line = proc.stderr.readline()
        lines.append(line)
        if "serving until Ctrl-C" in line or not line:
            break
    assert any("waiting for a browser" in x for x in lines) and any("the wait ran out" in x for x in lines), lines
    assert (tmp_path / "summary.json").is_file() and proc.poll() is None  # the run is over, the page still served
    proc.send_signal(signal.SIGINT)
    try:
        code = proc.wait(timeout=30)
    except subprocess.TimeoutExpired:  # say where it hung: its last words after Ctrl-C and every thread's stack
        proc.send_signal(signal.SIGUSR1)
        time.sleep(2)
        proc.kill()
        _, rest = proc.communicate(timeout=30)
        raise AssertionError(f"no exit 30 s after Ctrl-C ({parent}); stderr after the signal, with the stacks: "
                             f"{rest[-6000:]}") from None
    assert code == 0


def test_meshcat_host_beyond_localhost_warns(tmp_path):
    proc = run_cli(_cli(tmp_path, "--no-wait", "--meshcat-host", "0.0.0.0")[2:])
    assert proc.returncode == 0, proc.stderr
    assert "warning: Meshcat listens on 0.0.0.0, not only on localhost" in proc.stderr
    assert "Meshcat: http://" in proc.stderr


def test_meshcat_host_default_is_localhost_without_warning():
    from cobot_drake import cli as run_scenario, cli_run
    assert cli_run.run_parser().parse_args(["--robot", "none"]).meshcat_host == "localhost"
    assert cli_run.meshcat_host_warning("localhost") is None
    assert cli_run.meshcat_host_warning("127.0.0.1") is None
    assert "anyone who can reach" in cli_run.meshcat_host_warning("192.168.1.5")
    assert run_scenario.main(["--robot", "none", "--meshcat-host", "0.0.0.0"]) == 2  # without --meshcat: misuse

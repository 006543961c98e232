"""``cobot-drake pomdp solve|simulate|evaluate`` (or ``python -m cobot_drake.pomdp``): pomdpsol's
solve with its --timeout and -o policy file, pomdpsim's simulate of a policy file (its --simLen,
--simNum), and closed-loop evaluation of an online planner, as despot_pomdpx. Models are POMDPX
or Cassandra .pomdp files."""

from __future__ import annotations

import argparse
import contextlib
import json
import signal
import sys
import threading

import numpy as np

from .belief import ImpossibleObservation
from .compiled import prepare
from .evaluate import evaluate, simulate_alpha_policy
from .model import ModelError
from .offline import solve
from .planners import PLANNERS, SettingError, make_planner
from .policy import PolicyFile, write_policy
from .sparse import SparsePOMDP
from .files import read_model
from .usage import Parser, UsageError, check_writable

# flag → planner setting; a planner takes the ones it declares (cobot_drake.pomdp.planners)
_SETTING_OF_FLAG = {"scenarios": "scenarios", "trials": "trials", "budget_ms": "budget_ms",
                    "offline_time": "solve_time_s"}


def _positive(kind):
    def parse(text):
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        if value <= 0:
            raise argparse.ArgumentTypeError(f"must be > 0, got {text!r}")
        return value
    return parse


def _parser(prog: str = "python -m cobot_drake.pomdp") -> argparse.ArgumentParser:
    p = Parser(prog=prog, description=__doc__)
    sub = p.add_subparsers(dest="command", required=True, parser_class=Parser)
    common = Parser(add_help=False)
    common.add_argument("model", help="the model: a POMDPX file, or Cassandra's .pomdp")
    common.add_argument("--terminal", default="", help="comma-separated terminal state names")
    common.add_argument("--normalize", action="store_true",
                        help="rescale probability rows that do not sum to 1 (each fix is logged)")
    common.add_argument("--json", action="store_true", help="end with one JSON object on the last line")
    s = sub.add_parser("solve", parents=[common], help="offline bounds at the initial belief, and the policy "
                       "(as pomdpsol)")
    s.add_argument("--timeout", "--time-limit", dest="time_limit", type=_positive(float), default=60.0, metavar="S",
                   help="seconds of solving, as pomdpsol's --timeout (default 60)")
    s.add_argument("--target-gap", type=_positive(float), default=1e-3,
                   help="stop when (upper-lower)/max(1,|lower|) falls below this (default 1e-3)")
    s.add_argument("-o", "--output", default="out.policy", metavar="FILE",
                   help="the policy's alpha vectors in SARSOP's .policy XML, which pomdpsim reads (default: "
                        "out.policy, as pomdpsol)")
    m = sub.add_parser("simulate", parents=[common], help="simulate a policy file (as pomdpsim)")
    m.add_argument("--policy-file", required=True, metavar="FILE", help="a .policy file (ours or pomdpsol's)")
    m.add_argument("--simLen", "--steps", dest="steps", type=_positive(int), default=100,
                   help="steps per run, as pomdpsim's --simLen (default 100)")
    m.add_argument("--simNum", "--episodes", dest="episodes", type=_positive(int), default=1000,
                   help="runs, as pomdpsim's --simNum (default 1000)")
    m.add_argument("--seed", type=int, default=0, help="the seed of the simulated world (default 0)")
    e = sub.add_parser("evaluate", parents=[common], help="closed-loop simulation of a planner")
    e.add_argument("--planner", choices=list(PLANNERS), default="despot", help="the planner (default despot)")
    e.add_argument("--episodes", type=_positive(int), default=100, help="episodes (default 100)")
    e.add_argument("--steps", type=_positive(int), default=30, help="decisions per episode (default 30)")
    e.add_argument("--budget-ms", type=_positive(float), default=None,
                   help="time per decision for the online planners (default 1000 unless --trials is given)")
    e.add_argument("--trials", type=_positive(int), default=None,
                   help="trial/simulation cap per decision (with it, results do not depend on the machine)")
    e.add_argument("--scenarios", type=_positive(int), default=None, help="DESPOT's K (default 500)")
    e.add_argument("--offline-time", type=_positive(float), default=None, metavar="S",
                   help="solve time for --planner offline (default 60)")
    e.add_argument("--seed", type=int, default=0, help="the seed of the world and the planner (default 0)")
    return p


def _load(args):
    terminal = [t for t in args.terminal.split(",") if t]
    try:
        return read_model(args.model, terminal, normalize=args.normalize)
    except ModelError as exc:
        raise UsageError(str(exc)) from None


@contextlib.contextmanager
def _first_interrupt_stops():
    """A list that the first Ctrl-C (SIGINT) appends to instead of interrupting; a second one
    interrupts as usual. Outside the main thread, where no handler can be set, Ctrl-C interrupts."""
    seen: list = []
    if threading.current_thread() is not threading.main_thread():
        yield seen
        return

    def first(signum, frame):
        seen.append(signum)
        signal.signal(signal.SIGINT, previous)
    previous = signal.signal(signal.SIGINT, first)
    try:
        yield seen
    finally:
        signal.signal(signal.SIGINT, previous)


def _solve(args, out):
    model = _load(args)
    try:  # before the solve: a long solve never ends in a policy that cannot be kept
        check_writable(args.output)
    except OSError as exc:
        raise UsageError(f"cannot write the policy to {args.output}: {exc.strerror}") from None
    print(f"{model!r}", file=out)
    print(f"{'time_s':>8} {'trials':>7} {'lower':>12} {'upper':>12} {'gap':>10}", file=out)

    def progress(t, n, lb, ub):
        print(f"{t:8.1f} {n:7d} {lb:12.6f} {ub:12.6f} {ub - lb:10.6f}", file=out, flush=True)

    prepare(("the offline solver",))
    with _first_interrupt_stops() as interrupted:  # Ctrl-C ends the solve and keeps its policy
        sol = solve(model, time_limit=args.time_limit, target_gap=args.target_gap, progress=progress,
                    stop=lambda: bool(interrupted))
    progress(sol.elapsed_s, sol.trials, sol.lower_bound, sol.upper_bound)
    print(f"alpha vectors: {len(sol.alphas)}, upper-bound points: {len(sol.point_values)}", file=out)
    try:
        write_policy(sol.alphas, sol.alpha_actions, args.output, model_file=str(args.model))
    except OSError as exc:
        raise UsageError(f"cannot write the policy to {args.output}: {exc.strerror}") from None
    print(f"policy written to {args.output}", file=out)
    if args.json:
        print(json.dumps({"lower_bound": sol.lower_bound, "upper_bound": sol.upper_bound,
                          "gap": sol.gap, "trials": sol.trials, "elapsed_s": sol.elapsed_s}), file=out)
    if interrupted:
        print(f"interrupted after {sol.trials} trials ({sol.elapsed_s:.1f} s): the policy so far, its bounds "
              f"[{sol.lower_bound:.6f}, {sol.upper_bound:.6f}], is written to {args.output}", file=sys.stderr)
        return 130


def _evaluate(args, out):
    model = _dense(_load(args), "evaluate", args.planner)
    seeds = np.random.SeedSequence(args.seed).spawn(2)
    world_rng, planner_rng = np.random.default_rng(seeds[0]), np.random.default_rng(seeds[1])
    declared = {s.name for s in PLANNERS[args.planner].settings}
    settings = {name: getattr(args, flag) for flag, name in _SETTING_OF_FLAG.items()
                if name in declared and getattr(args, flag) is not None}
    try:
        planner = make_planner(args.planner, model, planner_rng, **settings)
    except SettingError as exc:
        raise UsageError(str(exc)) from None
    print(f"{model!r}, planner {args.planner}", file=out)

    def progress(done, total):
        if sys.stderr.isatty():
            print(f"\r  episode {done}/{total}", end="" if done < total else "\n", file=sys.stderr, flush=True)

    try:
        with _first_interrupt_stops() as interrupted:  # Ctrl-C ends it after the episode under way
            ev = evaluate(model, planner, args.episodes, args.steps, world_rng, progress=progress,
                          stop=lambda: bool(interrupted))
    except ImpossibleObservation as exc:
        raise UsageError(str(exc)) from None
    print(f"mean discounted return {ev.mean_return:.4f} ± {ev.ci95:.4f} (95 % CI, {ev.episodes} episodes, "
          f"{args.steps} steps)", file=out)
    print(f"ms per decision: median {ev.ms_per_decision_median:.2f}, p95 {ev.ms_per_decision_p95:.2f}", file=out)
    if args.json:
        print(json.dumps(ev.as_dict()), file=out)
    if interrupted:
        print(f"interrupted after {ev.episodes} of {args.episodes} episodes: the figures above are theirs",
              file=sys.stderr)
        return 130


def _dense(model, command: str, planner: str | None = None):
    """The model, if it has dense tables or the command takes sparse rows (``evaluate`` with
    DESPOT); else a usage error naming what does take it."""
    if isinstance(model, SparsePOMDP) and planner != "despot":
        raise UsageError(f"{command}: {model.name} was read into the sparse model ({model.n_states} states); "
                         f"{command} needs dense tables{f' with --planner {planner}' if planner else ''}: 'solve' "
                         f"and 'evaluate --planner despot' take it")
    return model


def _simulate(args, out):
    model = _dense(_load(args), "simulate")
    try:
        policy = PolicyFile.read(args.policy_file, model)
    except ModelError as exc:
        raise UsageError(str(exc)) from None
    rng = np.random.default_rng(args.seed)
    print(f"{model!r}, policy {args.policy_file} ({len(policy.alphas)} vectors)", file=out)
    try:
        ev = simulate_alpha_policy(model, policy.alphas, policy.actions, args.episodes, args.steps, rng)
    except ImpossibleObservation as exc:
        raise UsageError(str(exc)) from None
    print(f"mean discounted return {ev.mean_return:.4f} ± {ev.ci95:.4f} (95 % CI, {ev.episodes} runs of "
          f"{args.steps} steps); the policy's value at the initial belief {policy.value(model.initial_belief):.4f}",
          file=out)
    if args.json:
        print(json.dumps({**ev.as_dict(), "policy_value": policy.value(model.initial_belief)}), file=out)


def main(argv=None, out=None, prog: str = "python -m cobot_drake.pomdp") -> int:
    out = out or sys.stdout
    try:
        args = _parser(prog).parse_args(argv)
        code = {"solve": _solve, "evaluate": _evaluate, "simulate": _simulate}[args.command](args, out)
        if code:
            return code
    except UsageError as exc:
        print(str(exc).splitlines()[0] if str(exc) else "usage error", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130
    return 0

"""Swap in a human type loaded from a POMDPX file, and compare it with the shipped one.

    python examples/human_from_pomdpx.py [--file FILE.pomdpx] [--type stubborn] [--scenarios 3] [--tasks 10]

Without --file, the shipped type is written the way a DESPOT user writes an MDP (no terminal
state; an absorbing GlobalSuccess that pays on every step, cobot_drake.collab.human_types.despot_style)
and read back as its file defines it. The type enters the scenario through
ScenarioConfig.human_models, as `--human-model TYPE=FILE` does on the command line; the plant-free
runner (the same task logs as the diagram) keeps the comparison quick.
"""

import argparse
import dataclasses
import tempfile
from pathlib import Path

from cobot_drake.cell import scenario_runner
from cobot_drake.collab.human_types import default_human_types, despot_style
from cobot_drake.pomdp import write_pomdpx
from cobot_drake.scenario import ScenarioConfig


def success(cfg: ScenarioConfig, scenarios: int, human_type: str) -> tuple[float, int]:
    """The human type's success rate (and its tasks) over scenarios 0..n-1 with the reactive robot."""
    outcomes = [t.outcome == "success" for k in range(scenarios)
                for t in scenario_runner(dataclasses.replace(cfg, seed=k)).run() if t.human_type == human_type]
    return (sum(outcomes) / len(outcomes) if outcomes else float("nan")), len(outcomes)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--file", type=Path, help="a POMDPX MDP over the human's states and actions")
    p.add_argument("--type", default="stubborn", help="the registered type it replaces")
    p.add_argument("--scenarios", type=int, default=3)
    p.add_argument("--tasks", type=int, default=10)
    args = p.parse_args(argv)
    with tempfile.TemporaryDirectory() as tmp:
        file = args.file
        if file is None:
            file = Path(tmp) / f"{args.type}_despot_style.pomdpx"
            write_pomdpx(despot_style(default_human_types()[args.type]), file)
        base = ScenarioConfig(robot="reactive", tasks=args.tasks)
        swapped = dataclasses.replace(base, human_models=((args.type, str(file), None),))
        for label, cfg in (("shipped YAML type", base), (f"from {file.name}", swapped)):
            rate, n = success(cfg, args.scenarios, args.type)
            print(f"{args.type:>10} {label:<40} success {100 * rate:5.1f} % of {n} tasks")


if __name__ == "__main__":
    main()

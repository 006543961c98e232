"""How much any robot could win, beside what each robot wins (cobot_drake.ceiling).

    python benchmarks/bench_ceiling.py --study out/study_logged --reactions logged
    python benchmarks/bench_ceiling.py --study out/study_paper --reactions paper

Runs the scripted take-overs on the study's seeds (its experiment.json: first seed, scenarios,
tasks) on the plant-free runner, and prints the ceiling (each task won if any script wins it),
the human alone, and each condition of the study's table1.json with its share of the ceiling's
gain over the human alone. Writes STUDY/ceiling.json. A study made by other code or from other
model files is refused (exit 2): rerun it with --redo-changed first.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from multiprocessing import Pool
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from cobot_drake.ceiling import scenario_ceiling, share_of_gain  # noqa: E402
from cobot_drake.provenance import differences, provenance  # noqa: E402
from cobot_drake.study import CONDITIONS  # noqa: E402
from cobot_drake.scenario import ScenarioConfig  # noqa: E402


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--study", type=Path, required=True, help="an experiment folder (experiment.json, table1.json)")
    p.add_argument("--reactions", help="the study's human (default: the one its experiment.json records); "
                   "another is refused")
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--max-decision", type=int, default=8)
    args = p.parse_args()
    if args.jobs < 1 or args.max_decision < 0:
        p.error(f"--jobs must be >= 1 and --max-decision >= 0 (values: {args.jobs}, {args.max_decision})")
    try:
        settings = json.loads((args.study / "experiment.json").read_text())
        table = json.loads((args.study / "table1.json").read_text())
    except (OSError, ValueError) as e:
        print(f"error: {args.study} is not a finished experiment folder (experiment.json and table1.json): {e}",
              file=sys.stderr)
        return 2
    n, first = table["_meta"]["scenarios"], settings.get("first_seed", 0)
    args.reactions = args.reactions or settings["reactions"]
    base = ScenarioConfig(reactions=args.reactions, tasks=settings["tasks"], pace=settings.get("pace", 1.0))
    if settings["reactions"] != args.reactions:
        print(f"the study ran under --reactions {settings['reactions']}, not {args.reactions}", file=sys.stderr)
        return 2
    changed = differences(settings.get("provenance", {}), provenance(base))
    if changed:  # its robots' rows would be set beside a ceiling of other code or models
        print(f"error: {args.study}: {changed}; rerun the study with --redo-changed first", file=sys.stderr)
        return 2
    start = time.perf_counter()
    cfgs = [dataclasses.replace(base, seed=first + k) for k in range(n)]
    with Pool(args.jobs) as pool:
        per = pool.starmap(scenario_ceiling, [(c, args.max_decision) for c in cfgs])
    alone = sum(sum(r["alone"]) for r in per) / sum(len(r["alone"]) for r in per)
    best = sum(sum(r["best"]) for r in per) / sum(len(r["best"]) for r in per)
    rows = [("ceiling (best scripted take-over in hindsight)", best, None), ("human alone, scripted", alone, None)]
    for cond, row in table.items():
        if cond.startswith("_") or row.get("success_rate") is None:
            continue
        rows.append((CONDITIONS[cond].label, row["success_rate"], share_of_gain(row["success_rate"], alone, best)))
    print(f"{n} scenarios from seed {first}, {settings['tasks']} tasks, reactions {args.reactions}, "
          f"{args.max_decision + 1} scripts, {time.perf_counter() - start:.0f} s")
    print("| robot | success | share of the ceiling's gain over the human alone |\n|---|---|---|")
    for name, success, share in rows:
        print(f"| {name} | {100 * success:.1f} % | {'' if share is None else f'{round(100 * share) + 0:d} %'} |")
    (args.study / "ceiling.json").write_text(json.dumps(
        {"scenarios": n, "first_seed": first, "ceiling": best, "alone": alone,
         "robots": {name: {"success": s, "share": sh} for name, s, sh in rows[2:]}}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

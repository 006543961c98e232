"""Simulate one scenario headless from Python and plot what the proactive robot believed.

    python examples/simulate_and_plot_belief.py [--tasks 3] [--seed 1] [--out belief.png]

The station is the project's one Diagram (cobot_drake.station.build_station). `extend` adds a
system of our own before it is built: Drake's LogVectorOutput on the planner's `belief` port,
so the belief over the robot's situations is sampled every 0.1 s of simulated time.
"""

import argparse
import os

os.environ.setdefault("DRAKE_ALLOW_NETWORK", "meshcat")  # every model is the project's own

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from pydrake.systems.primitives import LogVectorOutput  # noqa: E402

from cobot_drake.scenario import ScenarioConfig  # noqa: E402
from cobot_drake.station import build_station  # noqa: E402


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--tasks", type=int, default=3)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--out", default="belief.png")
    args = p.parse_args(argv)

    cfg = ScenarioConfig(robot="proactive", tasks=args.tasks, seed=args.seed)
    station = build_station(cfg, extend=lambda builder, systems: LogVectorOutput(
        systems["robot_planner"].GetOutputPort("belief"), builder, publish_period=0.1))
    tasks = station.run()  # simulate until every task has ended

    log = station.extras.FindLog(station.simulator.get_context())  # the logger's log, from the root context
    states = station.systems["robot_planner"].states
    fig, ax = plt.subplots(figsize=(10, 4))
    ax.stackplot(log.sample_times(), log.data(), labels=states, colors=plt.cm.tab20.colors[:len(states)])
    ax.set_xlabel("simulated time (s)")
    ax.set_ylabel("belief")
    ax.set_title(f"the proactive robot's belief, {args.tasks} tasks, seed {args.seed}: "
                 + ", ".join(f"task {t.index} {t.outcome} ({t.who})" for t in tasks), fontsize=9)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.0, 1.0))
    fig.tight_layout()
    fig.savefig(args.out, dpi=100)
    print(f"{len(log.sample_times())} belief samples over {log.sample_times()[-1]:.0f} s; plot in {args.out}")


if __name__ == "__main__":
    main()

"""The command's entry: it dispatches to the subcommands (:data:`.cli_args.OVERVIEW`)."""

from __future__ import annotations

import os
import sys
import warnings

os.environ.setdefault("DRAKE_ALLOW_NETWORK", "meshcat")  # every model is ours: never download

from cobot_drake import __version__  # noqa: E402
from cobot_drake.collab.config import ConfigError  # noqa: E402
from cobot_drake.executor import ExecutorError  # noqa: E402
from cobot_drake.pomdp.model import ModelError  # noqa: E402
from cobot_drake.pomdp.usage import UsageError  # noqa: E402
from cobot_drake.process_exit import skip_final_collection  # noqa: E402
from cobot_drake import scenario as schema  # noqa: E402

from . import cli_run  # noqa: E402
from .cli_args import COMMANDS, PROG, RUN_FIELDS, scenario_config, show_warning, stacks_on_request  # noqa: E402
from .cli_study import ablation, calibrate, experiment, main_job  # noqa: E402


def command() -> int:
    """The ``cobot-drake`` command as a process: :func:`main` on ``sys.argv``, and a quick exit
    (:func:`cobot_drake.process_exit.skip_final_collection`)."""
    skip_final_collection()
    return main()


def main(argv=None) -> int:
    warnings.showwarning = show_warning  # one line on stderr, without the source line
    stacks_on_request()
    single, args = False, None
    try:
        argv = sys.argv[1:] if argv is None else list(argv)
        if not argv:  # the main job: the authors' experiment in small
            return main_job()
        if argv[0] in ("--version", "-V"):
            print(f"cobot-drake {__version__}")
            return 0
        if argv[0] == "experiment":
            return experiment(argv[1:])
        if argv[0] == "ablation":
            return ablation(argv[1:])
        if argv[0] == "calibrate":
            return calibrate(argv[1:])
        if argv[0] == "pomdp":
            from cobot_drake.pomdp.cli import main as pomdp_main
            return pomdp_main(argv[1:], prog=f"{PROG} pomdp")
        if argv[0] == "run":
            argv = argv[1:]
        elif argv[0] and not argv[0].startswith("-"):
            raise UsageError(f"{PROG}: unknown command {argv[0]!r}; commands: {', '.join(COMMANDS)} "
                             f"(or flags of 'run')")
        args, single = cli_run.run_parser().parse_args(argv), True
        if args.robot is None and not args.scenario:
            raise UsageError(f"{PROG}: give --robot (or --scenario), or use 'experiment'")
        cfg = scenario_config(args, f"{PROG}", RUN_FIELDS)
        ignored = schema.settings_of_other_robots(cfg)
        if ignored:  # each robot's settings are its own: one given for another robot is a mistake
            raise UsageError(f"{PROG}: " + "; ".join(f"{schema.FIELDS[n].cli} configures the {schema.FIELDS[n].robot} "
                                                     f"robot, and this run's robot is {cfg.robot}" for n in ignored))
        for name in ("wait_s", "realtime_rate"):
            value = getattr(args, name)
            if value is not None and not value >= 0:
                raise UsageError(f"{PROG}: argument --{name.replace('_', '-')}: must be >= 0, got {value}")
        if args.meshcat_host != "localhost" and not (args.meshcat or args.record):
            raise UsageError(f"{PROG}: --meshcat-host needs --meshcat or --record")
        cli_run.run_single(cfg, args.out, args.meshcat, args.record, args.realtime_rate, not args.no_wait, args.wait_s,
                args.meshcat_host, args.overwrite)
    except UsageError as exc:
        print(str(exc), file=sys.stderr)
        return 2
    except (ConfigError, ModelError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except ExecutorError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:  # an unwritable, full or busy --out, a lost cluster: one line, no traceback
        where = f"{exc.filename}: " if getattr(exc, "filename", None) else ""
        print(f"error: {where}{exc.strerror or exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        if single:
            print(f"\ninterrupted: the tasks it finished are in {args.out / 'tasks.csv.partial'}; a single run "
                  "cannot resume: rerun with --overwrite to start it over, or with another --out", file=sys.stderr)
        else:
            print("\ninterrupted: finished runs are kept; rerun the same command to resume", file=sys.stderr)
        return 130
    return 0


if __name__ == "__main__":
    sys.exit(main())

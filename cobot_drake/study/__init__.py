"""Studies: the conditions, their runs in resumable output folders, the report, the figures,
ablations and the calibration of the simulated human against the authors' logs.

    table = run_experiment(ScenarioConfig(tasks=40), scenarios=5, out=Path("out/exp"), jobs=2)

A rerun on the same folder resumes its runs; one with other settings, or after a model file or
the code changed, raises :class:`cobot_drake.provenance.FolderError` (``redo_changed=True`` redoes
the runs of changed inputs).
"""

from .ablation import ABLATION_AXES, Axis, run_ablation
from .calibration import calibrate
from .conditions import AUTHORS_PROACTIVE_MODEL, CONDITIONS, DEFAULT_CONDITIONS, Condition, conditions_from
from .folders import OutputError, output_folder, write_atomic
from .report import brief_table, check_claims, headline
from .runs import ENGINES, aggregate, check_worlds, load_runs, read_per_task, run_all, run_dir, run_experiment, run_folder

__all__ = ["ABLATION_AXES", "AUTHORS_PROACTIVE_MODEL", "Axis", "CONDITIONS", "Condition", "DEFAULT_CONDITIONS",
           "ENGINES", "OutputError", "aggregate", "brief_table", "calibrate", "check_claims", "conditions_from",
           "check_worlds", "headline", "load_runs", "output_folder", "read_per_task", "run_ablation", "run_all", "run_dir",
           "run_experiment", "run_folder", "write_atomic"]

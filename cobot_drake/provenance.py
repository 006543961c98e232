"""What produced a run: a content hash of every model file it may read, the package version and
the git commit. Pure Python.

    record = provenance(cfg)          # {"inputs": {file: sha256}, "version": ..., "commit": ...}
    changed = differences(old, record) # the first input that changed, as one line, or None

An experiment keeps the record in its ``experiment.json`` and every run folder in its
``summary.json``; a resume compares it, so a changed model file is never reused silently.
"""

from __future__ import annotations

import functools
import hashlib
import subprocess
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]


def _sha256(path: Path) -> str:
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


@functools.lru_cache(maxsize=1)  # the running code's: once a process (every run of an experiment asks)
def _version() -> str:
    try:
        from importlib.metadata import version
        return version("cobot-drake")
    except Exception:  # not installed (run from a checkout)
        return "unknown"


@functools.lru_cache(maxsize=1)
def _commit() -> str | None:
    """The checkout's git commit, with '+changes' when files git tracks differ from it; None outside git."""
    if not (REPO / ".git").exists():
        return None
    try:
        head = subprocess.run(["git", "-C", str(REPO), "rev-parse", "HEAD"], capture_output=True, text=True,
                              timeout=10).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(REPO), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=10).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return None
    return (head + ("+changes" if dirty else "")) or None


def model_files(cfg) -> dict[str, Path]:
    """Every model file a run of ``cfg`` may read, by the name it is reported under: the models
    folder's files, the robot's POMDPX file and the human types' POMDPX files."""
    from .collab.config import model_files as folder_files
    files = {f"models/{name}": p for name, p in folder_files(cfg.models_dir).items()}
    if cfg.robot_model is not None:
        files[f"robot_model:{cfg.robot_model}"] = Path(cfg.robot_model)
    for name, file, _ in cfg.human_models:
        files[f"human_model {name}:{file}"] = Path(file)
    return files


def provenance(cfg) -> dict:
    """The record of what produces runs of ``cfg``."""
    return {"inputs": {name: _sha256(path) for name, path in model_files(cfg).items()},
            "version": _version(), "commit": _commit()}


def differences(old: dict, new: dict, made: str = "these runs were") -> str | None:
    """The first way ``new`` differs from ``old`` (what ``made`` names was made from ``old``), as
    one line naming the file (or None)."""
    before, after = old.get("inputs", {}), new.get("inputs", {})
    for name in sorted(set(before) | set(after)):
        if before.get(name) != after.get(name):
            what = "is new" if name not in before else "is gone" if name not in after else "changed"
            return f"the model file {name} {what} since {made} made"
    for key in ("version", "commit"):
        if old.get(key) != new.get(key):
            return f"the code's {key} changed since {made} made ({old.get(key)} → {new.get(key)})"
    return None


class FolderError(ValueError):
    """An output folder holds runs made with other settings, or from changed inputs."""


def _setting_differences(old: dict, new: dict, shown: int = 3) -> str:
    """Which settings differ, each as 'name there -> here' (unset where one lacks it), the first
    ``shown`` of them, each value cut to 40 characters."""
    unset = object()

    def value(d, k):
        return "unset" if k not in d else (repr(d[k]) if len(repr(d[k])) <= 40 else repr(d[k])[:37] + "...")
    keys = sorted(k for k in old.keys() | new.keys() if old.get(k, unset) != new.get(k, unset))
    more = f" and {len(keys) - shown} more" if len(keys) > shown else ""
    return ", ".join(f"{k} {value(old, k)} there, {value(new, k)} here" for k in keys[:shown]) + more


def claim_folder(meta: Path, settings: dict, record: dict, redo_changed: bool) -> str | None:
    """Check the record file ``meta`` of an output folder against this call's ``settings`` and
    provenance ``record``, then write them to it. Other settings are refused (:class:`FolderError`
    naming ``meta``); a changed input is refused unless ``redo_changed``, in which case the change
    is returned (one line) and the caller redoes the folder's runs. None: the runs there can be
    reused. Call it holding the folder's lock."""
    if meta.is_file():
        import json
        old = json.loads(meta.read_text())
        old_settings = {k: v for k, v in old.items() if k != "provenance"}
        if old_settings != settings:
            raise FolderError(f"{meta.parent} holds runs with other settings ({meta}: "
                              f"{_setting_differences(old_settings, settings)}); choose another --out")
        changed = differences(old.get("provenance", {}), record)
        if changed and not redo_changed:
            raise FolderError(f"{meta.parent}: {changed}; rerun with --redo-changed to redo its runs, "
                              "or choose another --out")
    else:
        changed = None
    _write_json(meta, {**settings, "provenance": record})
    return changed


def study_settings(base, ignored=(), **extra) -> dict:
    """The settings a study folder's runs are made with, for its record file: the shared config of
    ``base`` but the robot and the seed (each run sets them) and ``ignored``, its first seed, then ``extra``."""
    skipped = ("robot", "seed", *ignored)
    return {**{k: v for k, v in base.as_dict().items() if k not in skipped}, "first_seed": base.seed, **extra}


def _run_holders(out: Path) -> list[Path]:
    """The folders of a study's folder that hold its runs: ``out/runs`` and each ablation point's
    ``out/AXIS=VALUE``."""
    return [out / "runs", *out.glob("*=*")]


def finished_runs(out: Path) -> bool:
    """Whether a study's folder holds a finished run (a run's ``summary.json``)."""
    return any(any(folder.glob("**/summary.json")) for folder in _run_holders(out))


def _runs_changed(out: Path, record: dict) -> str | None:
    """The first way a finished run of ``out`` was made from other inputs than ``record`` (its
    ``summary.json``'s provenance: the files both name, the version and the commit; a condition's
    own files, such as its robot's POMDPX, are its run's alone), as one line, or None."""
    import json
    for holder in _run_holders(out):
        for summary in sorted(holder.glob("**/summary.json")):
            made = json.loads(summary.read_text()).get("provenance", {})
            shared = made.get("inputs", {}).keys() & record.get("inputs", {}).keys()
            changed = differences({**made, "inputs": {k: made["inputs"][k] for k in shared}},
                                  {**record, "inputs": {k: record["inputs"][k] for k in shared}},
                                  f"the run {summary.parent.relative_to(out)} was")
            if changed:
                return changed
    return None


def claim_runs(out: Path, name: str, settings: dict, record: dict, redo_changed: bool) -> str | None:
    """:func:`claim_folder` for the record file ``out/name`` of a study's folder; when an input
    changed and ``redo_changed`` asks for it, the runs made from the old inputs are removed, so
    they are redone. A folder with no finished run holds nothing to reuse, so it is claimed
    afresh whatever made it (a study that failed before its first run ended, say on a model file
    since fixed). A folder with finished runs and no record file is judged by its runs' own
    records (each ``summary.json`` holds the provenance it was made from). Returns the change
    (one line) or None."""
    unrecorded = None  # how the runs of a folder without a record file differ from this record
    if not finished_runs(out):
        (out / name).unlink(missing_ok=True)
    elif not (out / name).is_file():
        unrecorded = _runs_changed(out, record)
        if unrecorded and not redo_changed:
            raise FolderError(f"{out}: holds runs without a record of their settings, and {unrecorded}; rerun "
                              "with --redo-changed to redo them, or choose another --out")
    changed = claim_folder(out / name, settings, record, redo_changed) or unrecorded
    if changed:
        import shutil
        for runs in _run_holders(out):
            shutil.rmtree(runs, ignore_errors=True)
    return changed


def _write_json(path: Path, data: dict) -> None:
    import json
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(data, indent=2) + "\n")
    tmp.replace(path)

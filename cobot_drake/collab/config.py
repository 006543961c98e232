"""YAML model files: every number comes with a one-line reason, and every error names the file,
the field and the value.

A *reasoned number* is written ``[0.25, "why this value"]``. A probability row maps outcome
names to reasoned numbers and may end with ``rest: [p, "why"]``, which spreads p equally over
the outcomes not listed. Rows must sum to 1 (±1e-6).
"""

from __future__ import annotations

import copy
import functools
import math
from pathlib import Path
from typing import Any, Mapping, Sequence

import numpy as np
import yaml

CHECKOUT_MODELS = Path(__file__).resolve().parents[2] / "models"  # the shipped models, in a checkout


class ConfigError(ValueError):
    """A model/scenario file is wrong; the message names file, field and value."""

    def __init__(self, file, field: str, value: Any, reason: str):
        self.file, self.field, self.value, self.reason = str(file), field, value, reason
        super().__init__(f"{file}: field '{field}': {reason} (value: {value!r})")

    def __reduce__(self):  # so an error raised in a worker process reaches the parent intact
        return ConfigError, (self.file, self.field, self.value, self.reason)


def shipped_models_dir() -> Path:
    """The folder of the shipped models (installed as the package data of ``cobot_drake.models``,
    or ``models/`` of the checkout): the one place that locates them."""
    try:
        from importlib.resources import files
        path = Path(str(files("cobot_drake.models")))
        if (path / "package.xml").is_file():
            return path
    except ModuleNotFoundError:
        pass
    return CHECKOUT_MODELS


def model_path(name: str) -> Path:
    """A file shipped in ``models/``."""
    return shipped_models_dir() / name


def model_files(models_dir=None) -> dict[str, Path]:
    """The model files a run reads, by file name: the shipped ones, each replaced by the file of
    that name in ``models_dir`` where it has one (an overlay; a new name there is added)."""
    shipped = shipped_models_dir()
    files = {p.name: p for p in sorted(shipped.iterdir()) if p.is_file() and p.suffix != ".py"}
    if models_dir is not None:
        files.update({p.name: p for p in sorted(Path(models_dir).iterdir()) if p.is_file() and p.suffix != ".py"})
    return files


# libyaml's parser where PyYAML was built with it: the safe loader's data (the same constructors),
# parsed about 8x faster (the shipped models: tests/collab/test_config_errors.py)
SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


@functools.lru_cache(maxsize=128)
def _parsed(text: str):
    """A YAML text's data, parsed once a process: every run of a study reads the same files, and a
    copy of the data costs a tenth of parsing it again (the constructors are Python)."""
    return yaml.load(text, Loader=SAFE_LOADER)


def load_yaml(path, allow_empty: bool = False, text: str | None = None) -> tuple[Path, dict]:
    """Read a YAML mapping; ``allow_empty`` reads an empty file as an empty mapping; ``text``, the
    file's text already read, is parsed instead of reading it again. The data is the caller's own
    (a copy of the parse of that text)."""
    path = Path(path)
    try:
        data = copy.deepcopy(_parsed(path.read_text() if text is None else text))
    except OSError as exc:
        raise ConfigError(path, "<file>", str(path), f"cannot read: {exc.strerror}") from None
    except yaml.YAMLError as exc:
        raise ConfigError(path, "<file>", str(path), f"not valid YAML: {str(exc).splitlines()[0]}") from None
    if data is None and allow_empty:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(path, "<top level>", data, "expected a mapping")
    return path, data


class Fields:
    """Typed access to one mapping of a YAML file; unknown keys are errors."""

    def __init__(self, file, prefix: str, data: Any, allowed: Sequence[str] | None = None):
        if not isinstance(data, Mapping):
            raise ConfigError(file, prefix or "<top level>", data, "expected a mapping")
        self.file, self.prefix, self.data = file, prefix, data
        if allowed is not None:
            unknown = [k for k in data if k not in allowed]
            if unknown:
                raise ConfigError(file, self.name(str(unknown[0])), data[unknown[0]],
                                  f"unknown key; allowed: {', '.join(allowed)}")

    def name(self, key: str) -> str:
        return f"{self.prefix}.{key}" if self.prefix else key

    def has(self, key: str) -> bool:
        return key in self.data

    def raw(self, key: str, default: Any = ...):
        if key not in self.data:
            if default is ...:
                raise ConfigError(self.file, self.name(key), None, "missing")
            return default
        return self.data[key]

    def sub(self, key: str, allowed: Sequence[str] | None = None) -> "Fields":
        return Fields(self.file, self.name(key), self.raw(key), allowed)

    def string(self, key: str, default: Any = ..., choices: Sequence[str] | None = None) -> str:
        v = self.raw(key, default)
        if not isinstance(v, str):
            raise ConfigError(self.file, self.name(key), v, "expected a string")
        if choices is not None and v not in choices:
            raise ConfigError(self.file, self.name(key), v, f"expected one of {list(choices)}")
        return v

    def number(self, key: str, default: Any = ..., low: float | None = None, high: float | None = None,
               reasoned: bool = True) -> float:
        """A number; with ``reasoned`` it must be written [value, "reason"]."""
        v = self.raw(key, default)
        return check_number(self.file, self.name(key), v, low, high, reasoned=reasoned and v is not default)

    def integer(self, key: str, default: Any = ..., low: int | None = None) -> int:
        v = self.raw(key, default)
        if isinstance(v, bool) or not isinstance(v, int):
            raise ConfigError(self.file, self.name(key), v, "expected an integer")
        if low is not None and v < low:
            raise ConfigError(self.file, self.name(key), v, f"must be >= {low}")
        return v

    def names(self, key: str) -> tuple[str, ...]:
        v = self.raw(key)
        if not isinstance(v, list) or not v or not all(isinstance(x, str) for x in v):
            raise ConfigError(self.file, self.name(key), v, "expected a non-empty list of names")
        if len(set(v)) != len(v):
            raise ConfigError(self.file, self.name(key), v, "names must be unique")
        return tuple(v)


def check_number(file, field, v, low=None, high=None, reasoned=True) -> float:
    if reasoned:
        if not (isinstance(v, list) and len(v) == 2 and isinstance(v[1], str) and v[1].strip()):
            raise ConfigError(file, field, v, 'expected [number, "reason"]')
        v = v[0]
    if isinstance(v, bool) or not isinstance(v, (int, float)):
        raise ConfigError(file, field, v, "expected a number")
    try:
        v = float(v)
    except OverflowError:  # an integer beyond any float
        raise ConfigError(file, field, v, "expected a finite number") from None
    if not math.isfinite(v):  # .nan, .inf: every comparison below would let NaN through
        raise ConfigError(file, field, v, "expected a finite number")
    if low is not None and v < low:
        raise ConfigError(file, field, v, f"must be >= {low}")
    if high is not None and v > high:
        raise ConfigError(file, field, v, f"must be <= {high}")
    return v


# a log-normal's quartiles lie at median * exp(±Z75 * sigma)
Z75 = 0.6744897501960817


def duration(file, field: str, raw: Any, low: float = 0.0) -> tuple[float, float]:
    """A duration as (median, log-normal sigma): ``{median: m, iqr: [q1, q3], why: "..."}`` is a
    log-normal with median m whose spread fits the inter-quartile range (sigma = ln(q3/q1) / (2 Z75));
    ``[m, "why"]`` is a fixed length (sigma 0)."""
    if isinstance(raw, list):
        return check_number(file, field, raw, low=low), 0.0
    f = Fields(file, field, raw, ["median", "iqr", "why"])
    f.string("why")
    median = check_number(file, f.name("median"), f.raw("median"), reasoned=False)
    if median <= low:
        raise ConfigError(file, f.name("median"), median, f"a median must be > {low:g} s")
    iqr = f.raw("iqr")
    if not (isinstance(iqr, list) and len(iqr) == 2):
        raise ConfigError(file, f.name("iqr"), iqr, "expected [first quartile, third quartile]")
    q1 = check_number(file, f.name("iqr[0]"), iqr[0], reasoned=False)
    q3 = check_number(file, f.name("iqr[1]"), iqr[1], reasoned=False)
    if not 0.0 < q1 < q3:
        raise ConfigError(file, f.name("iqr"), iqr, "the spread must be positive: need 0 < q1 < q3")
    if not q1 <= median <= q3:
        raise ConfigError(file, f.name("median"), median, f"the median must lie within the iqr {iqr}")
    return median, math.log(q3 / q1) / (2.0 * Z75)


def lognormal_draw(median: float, sigma: float, rng) -> float:
    """One length from the log-normal of :func:`duration`; ``median`` itself when ``sigma`` is 0
    (and then nothing is drawn)."""
    if sigma <= 0:
        return median
    return float(median * np.exp(sigma * rng.standard_normal()))


def probability_row(file, field: str, row: Any, outcomes: Sequence[str]) -> list[float]:
    """Parse ``{outcome: [p, reason], ..., rest: [p, reason]}`` into a full probability list."""
    if not isinstance(row, Mapping) or not row:
        raise ConfigError(file, field, row, "expected a mapping of outcome: [probability, reason]")
    probs = [0.0] * len(outcomes)
    listed = set()
    rest = 0.0
    for key, value in row.items():
        if key == "rest":
            rest = check_number(file, f"{field}.rest", value, 0.0, 1.0)
            continue
        if key not in outcomes:
            raise ConfigError(file, f"{field}.{key}", value, f"unknown name '{key}'; known: {', '.join(outcomes)}")
        probs[outcomes.index(key)] = check_number(file, f"{field}.{key}", value, 0.0, 1.0)
        listed.add(key)
    unlisted = [i for i, o in enumerate(outcomes) if o not in listed]
    if rest > 0:
        if not unlisted:
            raise ConfigError(file, f"{field}.rest", rest, "every outcome is listed; nothing left for 'rest'")
        for i in unlisted:
            probs[i] = rest / len(unlisted)
    total = sum(probs)
    if abs(total - 1.0) > 1e-6:
        raise ConfigError(file, field, {k: (v[0] if isinstance(v, list) else v) for k, v in row.items()},
                          f"probabilities sum to {total:.6g}, not 1")
    return probs


def model_file(name: str, models_dir=None) -> Path:
    """``name`` in ``models_dir`` where it is there, else the shipped model file of that name
    (``models_dir`` overlays the shipped models: :func:`~.config.model_files`)."""
    if models_dir is not None and (Path(models_dir) / name).is_file():
        return Path(models_dir) / name
    return model_path(name)

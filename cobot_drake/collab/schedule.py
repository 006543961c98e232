"""Which type runs each task, and how often a grasp fails (``schedule.yaml``)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .config import ConfigError, Fields, check_number, load_yaml, model_path


# --- grasp physics and the type schedule ----------------------------------------------------
@dataclass(frozen=True)
class Bands:
    """Piecewise-linear values over task indices: each band (first, last, start, end)."""

    bands: tuple[tuple[int, int, float, float], ...]

    def at(self, task: int) -> float:
        for first, last, start, end in self.bands:
            if first <= task <= last:
                return start if last == first else start + (end - start) * (task - first) / (last - first)
        return 0.0


@dataclass(frozen=True)
class Schedule:
    """P(type | task index) and P(grasp fails | task index); task indices start at 1. The first
    task and whatever probability the bands leave go to ``default_type``."""

    type_bands: dict[str, Bands]  # for every type but the default one
    grasp_failure: Bands
    default_type: str = "normal"
    source: str = "schedule"
    landing_while_arm_reaches: float = 1.0  # P(her lift lands | the arm reaches for the product during it)

    @property
    def type_names(self) -> tuple[str, ...]:
        """Every scheduled type: the default one first, then the banded ones in file order."""
        return (self.default_type,) + tuple(self.type_bands)

    def type_probabilities(self, task: int) -> dict[str, float]:
        d = self.default_type
        p = {t: self.type_bands[t].at(task) for t in self.type_bands}
        p[d] = 1.0 - sum(p.values())
        if p[d] < -1e-9:
            raise ValueError(f"schedule: type probabilities for task {task} exceed 1: {p}")
        p[d] = max(p[d], 0.0)
        return {t: p[t] for t in self.type_names}

    def draw_type(self, task: int, rng: np.random.Generator) -> str:
        p = self.type_probabilities(task)
        return str(rng.choice(self.type_names, p=np.array(list(p.values())) / sum(p.values())))

    def grasp_failure_probability(self, task: int) -> float:
        return self.grasp_failure.at(task)


def _bands(file, f: Fields, key: str, low=0.0, high=1.0) -> Bands:
    raw = f.raw(key)
    if not isinstance(raw, list) or not raw:
        raise ConfigError(file, f.name(key), raw, "expected a list of bands")
    out = []
    for i, band in enumerate(raw):
        b = Fields(file, f"{f.name(key)}[{i}]", band, ["tasks", "values", "why"])
        tasks = b.raw("tasks")
        if not (isinstance(tasks, list) and len(tasks) == 2 and all(isinstance(t, int) for t in tasks)
                and 1 <= tasks[0] <= tasks[1]):
            raise ConfigError(file, b.name("tasks"), tasks, "expected [first, last] task indices, 1 <= first <= last")
        values = b.raw("values")
        if not (isinstance(values, list) and len(values) == 2):
            raise ConfigError(file, b.name("values"), values, "expected [value at first, value at last]")
        start = check_number(file, b.name("values[0]"), values[0], low, high, reasoned=False)
        end = check_number(file, b.name("values[1]"), values[1], low, high, reasoned=False)
        b.string("why")
        out.append((tasks[0], tasks[1], start, end))
    return Bands(tuple(out))


def load_schedule(path=None) -> Schedule:
    path, data = load_yaml(path or model_path("schedule.yaml"))
    f = Fields(path, "", data, ["description", "default_type", "types", "grasp_failure", "landing_while_arm_reaches"])
    default = f.string("default_type", "normal")
    types = f.sub("types")
    for name in types.data:
        if not isinstance(name, str) or not name.isidentifier() or name == default:
            raise ConfigError(path, f"types.{name}", name, "a type name is a single word, other than default_type")
    type_bands = {t: _bands(path, types, t) for t in types.data}
    landing = f.number("landing_while_arm_reaches", low=0.0, high=1.0) if f.has("landing_while_arm_reaches") else 1.0
    sched = Schedule(type_bands, _bands(path, f, "grasp_failure"), default, str(path), landing)
    for k in range(1, 201):
        try:
            sched.type_probabilities(k)
        except ValueError as exc:
            raise ConfigError(path, "types", k, str(exc)) from None
    return sched

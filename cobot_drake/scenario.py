"""Scenario files: a typed YAML form of :class:`~cobot_drake.station.StationConfig`.

    robot: proactive        # proactive | reactive | none
    tasks: 40
    seed: 0
    har: model              # model | oracle
    planner: despot         # despot | offline
    despot_scenarios: 200
    despot_trials: 30
    har_noise_m: 0.022      # optional
    trust_probability: 0.67 # optional
    t_max_s: 30.0           # optional

An unknown key or a bad value is an error naming the file, the key and the value.
"""

from __future__ import annotations

import dataclasses
from .collab.config import ConfigError, load_yaml
from .station import StationConfig

CHOICES = {"robot": ("proactive", "reactive", "none"), "har": ("model", "oracle"), "planner": ("despot", "offline")}
POSITIVE_INT = ("tasks", "despot_scenarios", "despot_trials")
OPTIONAL_FLOAT = {"har_noise_m": (0.0, 1.0), "trust_probability": (0.0, 1.0), "t_max_s": (1.0, 3600.0)}
SETTABLE = ("robot", "tasks", "seed", "har", "planner", "despot_scenarios", "despot_trials") + tuple(OPTIONAL_FLOAT)


def check_value(file, key: str, value):
    """Validate one scenario setting; returns it converted."""
    if key in CHOICES:
        if value not in CHOICES[key]:
            raise ConfigError(file, key, value, f"expected one of {list(CHOICES[key])}")
        return value
    if key in POSITIVE_INT or key == "seed":
        if isinstance(value, bool) or not isinstance(value, int) or (key != "seed" and value < 1) or value < 0:
            raise ConfigError(file, key, value, "expected a positive integer" if key != "seed" else
                              "expected a non-negative integer")
        return value
    if key in OPTIONAL_FLOAT:
        low, high = OPTIONAL_FLOAT[key]
        if value is None:
            return None
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not low <= value <= high:
            raise ConfigError(file, key, value, f"expected a number in [{low}, {high}]")
        return float(value)
    raise ConfigError(file, key, value, f"unknown key; allowed: {', '.join(SETTABLE)}")


def load_scenario(path, base: StationConfig = StationConfig()) -> StationConfig:
    path, data = load_yaml(path, allow_empty=True)
    values = {k: check_value(path, k, v) for k, v in data.items()}
    return dataclasses.replace(base, **values)

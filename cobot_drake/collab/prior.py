"""The prior of what the robot learns of her answers: the designed rows' weight, in observations."""

from __future__ import annotations

import math
from dataclasses import dataclass

from .config import ConfigError


@dataclass(frozen=True)
class Prior:
    """The designed answers' weight, in observations: how many of her answers they count for."""

    weight: float = 2.0
    reason: str = ("the designed rows are guesses from the task, written without data (the paper's rule): "
                   "two of her own answers count as much as they do, so she overrules them within a few tasks")

    def __post_init__(self):
        if not (isinstance(self.weight, (int, float)) and math.isfinite(self.weight) and self.weight > 0):
            raise ConfigError("answers", "prior_weight", self.weight, "the prior's weight must be > 0 observations")

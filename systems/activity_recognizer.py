"""ActivityRecognizer (HAR): the recognizer process (cobot_drake.collab.processes.RecognizerProcess)
at its own rate. It reads what a camera sees, the joints and the ``body`` view; an oracle
recognizer (HAR out of the loop) also reads the performed gesture from ``ground_truth``."""

from __future__ import annotations

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from cobot_drake.collab.har import JOINTS
from cobot_drake.collab.messages import BodyView, HumanStep, Recognized
from cobot_drake.collab.processes import RecognizerProcess, RecognizerState

from ._ports import abstract_input, abstract_output, process_update, read


class ActivityRecognizer(LeafSystem):
    def __init__(self, process: RecognizerProcess, rng: np.random.Generator):
        super().__init__()
        self.process, self.oracle = process, process.recognizer.oracle
        self.DeclareVectorInputPort("joints", 3 * len(JOINTS))
        abstract_input(self, "body", BodyView())
        if self.oracle:
            abstract_input(self, "ground_truth", HumanStep())
        self.DeclareAbstractState(AbstractValue.Make(RecognizerState(rng)))
        process_update(self, process.period_s, self._step)
        abstract_output(self, "recognized", Recognized(), lambda s: s.recognized)

    def _step(self, context, s):
        gesture = read(self, context, "ground_truth").action if self.oracle else None
        self.process.update(s, read(self, context, "body"), lambda: self.GetInputPort("joints").Eval(context),
                            context.get_time(), gesture)

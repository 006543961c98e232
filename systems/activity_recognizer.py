"""ActivityRecognizer (HAR): the recognizer process (cobot_drake.collab.processes.RecognizerProcess)
at its own rate. It reads what a camera sees, the joints and the ``body`` view; an oracle
recognizer (HAR out of the loop) also reads the performed gesture from ``ground_truth``."""

from __future__ import annotations

import numpy as np
from pydrake.systems.framework import LeafSystem

from cobot_drake.collab.har import JOINTS
from cobot_drake.collab.messages import BodyView, HumanStep, Recognized
from cobot_drake.collab.processes import RecognizerProcess, RecognizerState

from ._ports import abstract_input, abstract_output, abstract_state, process_update


class ActivityRecognizer(LeafSystem):
    def __init__(self, process: RecognizerProcess, rng: np.random.Generator):
        super().__init__()
        self.process, self.oracle = process, process.recognizer.oracle
        self._joints = self.DeclareVectorInputPort("joints", 3 * len(JOINTS))
        self._body = abstract_input(self, "body", BodyView())
        self._truth = abstract_input(self, "ground_truth", HumanStep()) if self.oracle else None
        self.slot = k = abstract_state(self, RecognizerState(rng))
        process_update(self, process.period_s, k, self._step,
                       lambda ctx, s: process.quiet(s, self._body.Eval(ctx), ctx.get_time()))
        abstract_output(self, "recognized", Recognized(), lambda s: s.recognized, k)

    def _step(self, context, s):
        gesture = self._truth.Eval(context).action if self.oracle else None
        self.process.update(s, self._body.Eval(context), lambda: self._joints.Eval(context), context.get_time(), gesture)

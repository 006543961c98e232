"""ActivityRecognizer (HAR): samples the body joints at its own rate, adds sensor noise, and
labels each human step's gesture once a window of joints is in (cobot_drake.collab.har)."""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.systems.framework import LeafSystem

from cobot_drake.collab.har import JOINTS, ActivityRecognizer as Recognizer
from cobot_drake.collab.messages import HumanStep, Recognized

from ._ports import CheapCopy, abstract_input, abstract_output, read


@dataclass
class _State(CheapCopy):
    rng: np.random.Generator
    key: tuple[int, int] = (0, 0)
    frames: tuple = ()
    recognized: Recognized = Recognized()

    # the generator is shared, not copied: Drake commits every update of this discrete diagram in
    # order (nothing is rolled back), so the draws are the same as with copies, at a fraction of the cost


class ActivityRecognizer(LeafSystem):
    def __init__(self, recognizer: Recognizer, rng: np.random.Generator):
        super().__init__()
        self.recognizer = recognizer
        cfg = recognizer.config
        self.DeclareVectorInputPort("joints", 3 * len(JOINTS))
        abstract_input(self, "human_step", HumanStep())
        self.DeclareAbstractState(AbstractValue.Make(_State(rng)))
        self.DeclarePeriodicUnrestrictedUpdateEvent(1.0 / cfg.rate_hz, 0.0, self._update)
        abstract_output(self, "recognized", Recognized(), lambda s: s.recognized)

    def _update(self, context, state):
        s = copy.deepcopy(context.get_abstract_state(0).get_value())
        step = read(self, context, "human_step")
        key = (step.task, step.step)
        if key != s.key:
            s.key, s.frames = key, ()
        cfg = self.recognizer.config
        if step.step > 0 and (s.recognized.task, s.recognized.step) != key:
            joints = self.GetInputPort("joints").Eval(context).reshape(len(JOINTS), 3)
            s.frames = s.frames + (joints + s.rng.normal(0.0, cfg.sensor_noise_m, joints.shape),)
            if len(s.frames) >= cfg.frames:
                rec = self.recognizer.classify(np.stack(s.frames), step.action)
                s.recognized = Recognized(step.task, step.step, rec.gesture, rec.confidence, step.present,
                                          context.get_time())
        state.get_mutable_abstract_state(0).set_value(s)

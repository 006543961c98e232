"""MeshcatDisplay: what the robot thinks against what is true, on a board beside the cell.

The board (:class:`cobot_drake.view.Board`) shows one bar per robot situation (its height the
belief; the reactive robot's observed state is a one-hot belief) named underneath, a red sphere
over the true situation, a cube in the colour of the human's true type and its name, the task,
the simulated time, the robot's last action, her gesture and situation, and a legend. It reads the ground truth, which the
robot never sees. Only changes are sent, each with its simulation time, so they are part of a
Meshcat recording and a recording stays small."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
from pydrake.geometry import Box, Mesh, Rgba, Sphere
from pydrake.math import RigidTransform, RotationMatrix
from pydrake.systems.framework import LeafSystem

from cobot_drake.collab.messages import Decision, HumanStep, TaskInfo
from cobot_drake.view import BAR_DEPTH, BAR_WIDTH, BEHIND, FACING_YAW, Board, along

from ._ports import abstract_input

BAR_RGBA = Rgba(0.15, 0.45, 0.85, 1.0)
FACING = RotationMatrix.MakeZRotation(FACING_YAW)


class MeshcatDisplay(LeafSystem):
    def __init__(self, meshcat, states, type_colours: dict[str, tuple[float, float, float]], actions=(),
                 tasks: int = 40, period: float = 0.1, worker_actions=(), worker_states=()):
        super().__init__()
        self.meshcat, self.states = meshcat, tuple(states)
        self.board = Board(self.states, tuple(actions), dict(type_colours), tasks, tuple(worker_actions),
                           tuple(worker_states))
        self._belief = self.DeclareVectorInputPort("belief", len(self.states))
        self._truth = abstract_input(self, "ground_truth", HumanStep())
        self._task_info = abstract_input(self, "task_info", TaskInfo())
        self._decision = abstract_input(self, "decision", Decision())
        self.DeclarePeriodicPublishEvent(period, 0.0, self._publish)
        self._sent: dict = {}  # what the viewer shows now, by path: only changes are sent
        self._recorded: set = set()  # paths whose visibility has been sent with a time
        with tempfile.TemporaryDirectory() as folder:  # Meshcat reads each file as it is set
            files = self.board.write_labels(Path(folder))
            for lab in self.board.labels:
                meshcat.SetObject(lab.path, Mesh(str(files[lab.path])))
                meshcat.SetTransform(lab.path, RigidTransform(FACING, along(lab.x, lab.z)))
                self._visible(lab.path, lab.visible, None)
        for i, s in enumerate(self.states):
            # the bar's height is the scale of its box, and its place the transform of the box's parent:
            # a viewer applies a transform as the whole matrix, which would reset a scale set on the same path
            meshcat.SetObject(f"/cobot/belief/{s}/bar", Box(BAR_WIDTH, BAR_DEPTH, 1.0), BAR_RGBA)
            meshcat.SetObject(f"/cobot/belief_base/{s}", Box(BAR_WIDTH + 0.02, BAR_DEPTH, 0.01), Rgba(0.3, 0.3, 0.3, 1))
            meshcat.SetTransform(f"/cobot/belief_base/{s}", RigidTransform(FACING, along(self.board.bar_x(i), 0.0)
                                                                           + BEHIND))
        meshcat.SetObject("/cobot/true_state", Sphere(0.04), Rgba(0.9, 0.1, 0.1, 1))
        for t, rgb in self.board.types.items():
            meshcat.SetObject(f"/cobot/human_type/{t}", Box(0.15, 0.15, 0.15), Rgba(*rgb, 1.0))
            meshcat.SetTransform(f"/cobot/human_type/{t}", RigidTransform(FACING, self.board.type_cube()))
            self._visible(f"/cobot/human_type/{t}", False, None)

    def _visible(self, path: str, visible: bool, t) -> None:
        """Show or hide ``path`` if that changes what the viewer shows. The first timed call for a
        path is always sent: a recording's track holds its first value before its first frame,
        so every track must start with the value it really had."""
        if t is None:
            self.meshcat.SetProperty(path, "visible", visible)
            self._sent[path] = visible
        elif self._sent.get(path) != visible or path not in self._recorded:
            self._sent[path] = visible
            self._recorded.add(path)
            self.meshcat.SetProperty(path, "visible", visible, time_in_recording=t)

    def _publish(self, context):
        t = context.get_time()
        b = self._belief.Eval(context)
        for i, s in enumerate(self.states):
            centre, h = self.board.bar(i, b[i])
            path = f"/cobot/belief/{s}"
            if abs(self._sent.get(path, -1.0) - h) > 2e-3:
                self._sent[path] = h
                self.meshcat.SetProperty(f"{path}/bar", "scale", [1.0, 1.0, h], time_in_recording=t)
                self.meshcat.SetTransform(path, RigidTransform(FACING, centre), time_in_recording=t)
        step = self._truth.Eval(context)
        truth = step.truth if step.truth in self.states else step.reactive_truth
        if truth in self.states and self._sent.get("/cobot/true_state") != truth:
            self._sent["/cobot/true_state"] = truth
            self.meshcat.SetTransform("/cobot/true_state", RigidTransform(self.board.marker(self.states.index(truth))),
                                      time_in_recording=t)
        for a in self.board.worker_actions:
            self._visible(self.board.worker_path("action", a), a == step.action, t)
        for s in self.board.worker_states:
            self._visible(self.board.worker_path("state", s), s == step.state, t)
        for name in self.board.types:
            self._visible(f"/cobot/human_type/{name}", name == step.type_name, t)
            self._visible(f"/cobot/board/type_name/{name}", name == step.type_name, t)
        for path, on in self.board.digits("task", self._task_info.Eval(context).index).items():
            self._visible(path, on, t)
        for path, on in self.board.digits("time", int(np.floor(t))).items():
            self._visible(path, on, t)
        action = self._decision.Eval(context).action
        for a in self.board.actions:
            self._visible(f"/cobot/board/action/{a}", a == action, t)

"""MeshcatDisplay: what the robot thinks against what is true, drawn beside the cell.

One bar per robot state, its height the belief (the reactive robot's observed state is a
one-hot belief); a red marker over the bar of the true robot-view state; a cube coloured by the
human's true type (each type's ``colour`` in its YAML file). It reads the ground truth, which
the robot never sees. Every change is sent with its simulation time, so it is part of a Meshcat
recording."""

from __future__ import annotations

import numpy as np
from pydrake.geometry import Box, Rgba, Sphere
from pydrake.math import RigidTransform
from pydrake.systems.framework import LeafSystem

from cobot_drake.collab.messages import HumanStep

from ._ports import abstract_input, read

ORIGIN = np.array([-1.2, 1.1, 0.9])
SPACING = 0.12


class MeshcatDisplay(LeafSystem):
    def __init__(self, meshcat, states, type_colours: dict[str, tuple[float, float, float]], period: float = 0.1):
        super().__init__()
        self.meshcat, self.states = meshcat, tuple(states)
        self.type_colours = {name: Rgba(*rgb, 1.0) for name, rgb in type_colours.items()}
        self.DeclareVectorInputPort("belief", len(self.states))
        abstract_input(self, "ground_truth", HumanStep())
        self.DeclarePeriodicPublishEvent(period, 0.0, self._publish)
        for i, s in enumerate(self.states):
            meshcat.SetObject(f"/cobot/belief/{s}", Box(0.08, 0.08, 1.0), Rgba(0.15, 0.45, 0.85, 0.9))
            meshcat.SetObject(f"/cobot/belief_base/{s}", Box(0.1, 0.1, 0.01), Rgba(0.3, 0.3, 0.3, 1))
            meshcat.SetTransform(f"/cobot/belief_base/{s}", RigidTransform(ORIGIN + [i * SPACING, 0, 0]))
        meshcat.SetObject("/cobot/true_state", Sphere(0.04), Rgba(0.9, 0.1, 0.1, 1))
        for t, colour in self.type_colours.items():
            meshcat.SetObject(f"/cobot/human_type/{t}", Box(0.15, 0.15, 0.15), colour)

    def _publish(self, context):
        t = context.get_time()
        b = self.GetInputPort("belief").Eval(context)
        for i, s in enumerate(self.states):
            h = max(float(b[i]), 1e-3)
            path = f"/cobot/belief/{s}"
            self.meshcat.SetProperty(path, "scale", [1.0, 1.0, h], time_in_recording=t)
            self.meshcat.SetTransform(path, RigidTransform(ORIGIN + [i * SPACING, 0, h / 2]), time_in_recording=t)
        step = read(self, context, "ground_truth")
        truth = step.truth if step.truth in self.states else step.reactive_truth
        if truth in self.states:
            k = self.states.index(truth)
            self.meshcat.SetTransform("/cobot/true_state", RigidTransform(ORIGIN + [k * SPACING, 0, 1.1]),
                                      time_in_recording=t)
        for name in self.type_colours:
            self.meshcat.SetProperty(f"/cobot/human_type/{name}", "visible", name == step.type_name,
                                     time_in_recording=t)
            self.meshcat.SetTransform(f"/cobot/human_type/{name}", RigidTransform([-0.6, -0.9, 1.9]),
                                      time_in_recording=t)

"""Scene: the product's place by the task rules (cobot_drake.collab.task.Product) and the
kinematic geometry of the products and the human mannequin, registered with SceneGraph from
models/products.sdf and models/mannequin.sdf at the places of the cell layout (models/layout.yaml).
Products are not plant bodies (no contact cost): a carried product follows the gripper's pose
from the plant, inside the diagram. The geometry has the illustration role only, so it is
registered only for a run that shows it (``illustration=False``: the product's place, no poses)."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from dataclasses import dataclass

import numpy as np
from pydrake.common.value import AbstractValue
from pydrake.geometry import (Box, Cylinder, FramePoseVector, GeometryFrame, GeometryInstance,
                              MakePhongIllustrationProperties, Sphere)
from pydrake.common.eigen_geometry import AngleAxis
from pydrake.math import RigidTransform, RollPitchYaw, RotationMatrix
from pydrake.systems.framework import LeafSystem

from cobot_drake.collab.har import JOINTS, Person, pose
from cobot_drake.collab.layout import GRAVITY, Layout
from cobot_drake.collab.messages import ArmStatus, BodyView, ProductStatus, TaskInfo
from cobot_drake.collab.task import CheapCopy, Product

from ._ports import abstract_input, abstract_output, abstract_state, process_update

BONES = [("head", "neck"), ("neck", "torso"), ("neck", "l_shoulder"), ("l_shoulder", "l_elbow"), ("l_elbow", "l_hand"),
         ("neck", "r_shoulder"), ("r_shoulder", "r_elbow"), ("r_elbow", "r_hand"), ("torso", "l_hip"),
         ("l_hip", "l_knee"), ("l_knee", "l_foot"), ("torso", "r_hip"), ("r_hip", "r_knee"), ("r_knee", "r_foot")]


def read_visuals(path):
    """{link: (shape_kind, dims, X_LG, rgba)} for the simple visual-only SDF files of models/."""
    out = {}
    for link in ET.parse(path).getroot().iter("link"):
        vis = link.find("visual")
        geo = vis.find("geometry")
        pose_el = vis.find("pose")
        xyzrpy = [float(x) for x in pose_el.text.split()] if pose_el is not None else [0.0] * 6
        X = RigidTransform(RollPitchYaw(xyzrpy[3:]), xyzrpy[:3])
        rgba = [float(x) for x in vis.find("material/diffuse").text.split()]
        if geo.find("box") is not None:
            shape = ("box", [float(x) for x in geo.find("box/size").text.split()])
        elif geo.find("cylinder") is not None:
            shape = ("cylinder", [float(geo.find("cylinder/radius").text), float(geo.find("cylinder/length").text)])
        else:
            shape = ("sphere", [float(geo.find("sphere/radius").text)])
        out[link.get("name")] = (shape, X, rgba)
    return out


def _shape(kind, dims, length=None):
    if kind == "box":
        return Box(*dims)
    if kind == "cylinder":
        return Cylinder(dims[0], length if length is not None else dims[1])
    return Sphere(dims[0])


def to_world(p_local, worker_at):
    """Worker frame (x toward the belt) to world, for a worker standing at ``worker_at``."""
    p = np.asarray(p_local)
    return np.array([-p[..., 1], p[..., 0], p[..., 2]]).T + worker_at if p.ndim == 2 else \
        np.array([-p[1], p[0], p[2]]) + worker_at


@dataclass
class _State(CheapCopy):
    product: ProductStatus = ProductStatus()
    poses: tuple = ()  # (frame id, RigidTransform) computed at the last tick


class Scene(LeafSystem):
    def __init__(self, scene_graph, products_sdf, mannequin_sdf, product: Product, layout: Layout, person: Person,
                 period: float, gripper_body_index=None, illustration: bool = True):
        super().__init__()
        self.product, self.layout, self.gripper_body_index = product, layout, gripper_body_index
        self.t_max = product.rules.timing.t_max
        self.belt_speed = product.rules.belt_speed  # derived by the cell: the belt meets the drop time
        self._task_info = abstract_input(self, "task_info", TaskInfo())
        self._body = abstract_input(self, "body", BodyView())
        self._arm_status = abstract_input(self, "arm_status", ArmStatus())
        self._joints = self.DeclareVectorInputPort("joints", 3 * len(JOINTS))
        self.body_poses_port = self.DeclareAbstractInputPort("body_poses", AbstractValue.Make([RigidTransform()]))
        self.slot = k = abstract_state(self, _State())
        process_update(self, period, k, self._update, self._quiet)
        abstract_output(self, "product_status", ProductStatus(), lambda s: s.product, k)

        self.source_id = None  # no geometry: nothing to pose
        self.product_frames, self.joint_frames, self.bone_frames = [], [], []
        if illustration:
            self._register(scene_graph, products_sdf, mannequin_sdf, person)

    def _register(self, scene_graph, products_sdf, mannequin_sdf, person):
        """The products' and the mannequin's frames and geometry, and the port that poses them."""
        self.source_id = scene_graph.RegisterSource("scene")
        for name, (shape, X, rgba) in read_visuals(products_sdf).items():
            f = scene_graph.RegisterFrame(self.source_id, GeometryFrame(f"product_{name}"))
            g = scene_graph.RegisterGeometry(self.source_id, f, GeometryInstance(X, _shape(*shape), name))
            scene_graph.AssignRole(self.source_id, g, MakePhongIllustrationProperties(rgba))
            self.product_frames.append(f)
        skeleton = pose("idle", 0.0, person)
        man = read_visuals(mannequin_sdf)
        for j in JOINTS:
            shape, X, rgba = man[j]
            f = scene_graph.RegisterFrame(self.source_id, GeometryFrame(f"mannequin_{j}"))
            g = scene_graph.RegisterGeometry(self.source_id, f, GeometryInstance(X, _shape(*shape), j))
            scene_graph.AssignRole(self.source_id, g, MakePhongIllustrationProperties(rgba))
            self.joint_frames.append(f)
        for a, b in BONES:
            shape, X, rgba = man[f"bone_{a}_{b}"]
            length = float(np.linalg.norm(skeleton[JOINTS.index(a)] - skeleton[JOINTS.index(b)]))
            f = scene_graph.RegisterFrame(self.source_id, GeometryFrame(f"mannequin_bone_{a}_{b}"))
            g = scene_graph.RegisterGeometry(self.source_id, f, GeometryInstance(X, _shape(*shape, length=length),
                                                                                 f"bone_{a}_{b}"))
            scene_graph.AssignRole(self.source_id, g, MakePhongIllustrationProperties(rgba))
            self.bone_frames.append((JOINTS.index(a), JOINTS.index(b), f))
        # poses are computed once per tick and served from state: SceneGraph pulls them at every
        # plant evaluation, and recomputing them there cost more than the whole plant
        self.DeclareAbstractOutputPort("geometry_pose", lambda: AbstractValue.Make(FramePoseVector()), self._output,
                                       prerequisites_of_calc={self.all_state_ticket()})

    # -- where the product is: the task rules ----------------------------------------------------
    def _quiet(self, context, s) -> bool:
        """Nothing to pose, and the product where it was (its rule is a function of its status)."""
        return self.source_id is None and self.product.update(
            s.product, self._task_info.Eval(context), self._body.Eval(context), self._arm_status.Eval(context),
            context.get_time()) is s.product

    def _update(self, context, s):
        info = self._task_info.Eval(context)
        s.product = self.product.update(s.product, info, self._body.Eval(context), self._arm_status.Eval(context),
                                        context.get_time())
        if self.source_id is not None:
            s.poses = self._poses(context, s.product, info)

    # -- geometry ----------------------------------------------------------------------------
    def _product_pose(self, context, p: ProductStatus, info: TaskInfo) -> RigidTransform:
        lay = self.layout
        spot, red = lay.product_spot, lay.red
        if p.where == "belt":
            since = context.get_time() - info.start_s
            if since < lay.arrival_s:
                x = lay.belt_start_x + (spot[0] - lay.belt_start_x) * max(0.0, since) / lay.arrival_s
                return RigidTransform([x, 0.0, spot[2]])
            late = context.get_time() - (info.start_s + self.t_max)
            x = spot[0] + max(0.0, late) * self.belt_speed
            if x > lay.belt_end_x:  # falling off the end toward the red container
                fall = (x - lay.belt_end_x) / self.belt_speed
                return RigidTransform([min(x, red[0]), 0.0, max(red[2], spot[2] - 0.5 * GRAVITY * fall ** 2)])
            return RigidTransform([x, 0.0, spot[2]])
        if p.where == "gripper" and self.gripper_body_index is not None:
            poses = self.body_poses_port.Eval(context)
            return poses[int(self.gripper_body_index)] @ RigidTransform([0.0, 0.0, 0.1])
        return RigidTransform(lay.place(p.where))

    def _poses(self, context, p: ProductStatus, info: TaskInfo) -> tuple:
        hidden = RigidTransform(self.layout.hidden)
        current = (p.task - 1) % len(self.product_frames) if p.task > 0 else -1
        out = []
        for i, f in enumerate(self.product_frames):
            out.append((f, self._product_pose(context, p, info) if i == current and p.where != "none" else hidden))
        joints = to_world(self._joints.Eval(context).reshape(len(JOINTS), 3), self.layout.worker_at)
        for j, f in enumerate(self.joint_frames):
            out.append((f, RigidTransform(joints[j])))
        for a, b, f in self.bone_frames:
            out.append((f, RigidTransform(_rotation_z_to(joints[b] - joints[a]), 0.5 * (joints[a] + joints[b]))))
        return tuple(out)

    def _output(self, context, output):
        s = self.slot.get(context)
        poses = FramePoseVector()
        for f, X in s.poses or self._initial_poses():
            poses.set_value(f, X)
        output.set_value(poses)

    def _initial_poses(self):
        hidden = RigidTransform(self.layout.hidden)
        return tuple((f, hidden) for f in self.product_frames + self.joint_frames + [f for _, _, f in self.bone_frames])


def _rotation_z_to(d):
    """A rotation taking the z axis to the direction of ``d`` (about the axis z × d)."""
    n = math.sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2])
    if n < 1e-9:
        return RotationMatrix()
    x, y, z = d[0] / n, d[1] / n, d[2] / n
    s = math.hypot(x, y)  # |z × d|
    if s < 1e-9:
        return RotationMatrix() if z > 0 else RotationMatrix(RollPitchYaw(math.pi, 0.0, 0.0))
    return RotationMatrix(AngleAxis(math.atan2(s, z), np.array([-y / s, x / s, 0.0])))

"""The shipped models parsed from their text are the models parsed from their files."""

import re

import pytest

from cobot_drake import resources
from cobot_drake.collab.config import shipped_models_dir

SDF_FILES = sorted(p.name for p in shipped_models_dir().glob("*.sdf"))


def _plant_facts(load):
    """What a plant built by ``load(parser)`` holds: its instances, bodies (mass, inertia), joints
    (limits, damping, default positions), actuators (effort limits) and every geometry (name,
    role, shape, pose, friction or colour)."""
    from pydrake.geometry import Role
    from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
    from pydrake.multibody.tree import BodyIndex, JointIndex, ModelInstanceIndex
    from pydrake.systems.framework import DiagramBuilder
    plant, scene_graph = AddMultibodyPlantSceneGraph(DiagramBuilder(), 0.01)
    load(resources.make_parser(plant))
    plant.Finalize()
    inspector = scene_graph.model_inspector()
    facts = [plant.GetModelInstanceName(ModelInstanceIndex(i)) for i in range(plant.num_model_instances())]
    for i in range(plant.num_bodies()):
        body = plant.get_body(BodyIndex(i))
        spatial = body.default_spatial_inertia()
        facts.append((body.scoped_name().to_string(), body.default_mass(),
                      tuple(spatial.CalcRotationalInertia().CopyToFullMatrix3().ravel()),
                      tuple(spatial.get_com())))
    for i in range(plant.num_joints()):
        joint = plant.get_joint(JointIndex(i))
        facts.append((joint.name(), joint.type_name(), tuple(joint.position_lower_limits()),
                      tuple(joint.position_upper_limits()), tuple(joint.velocity_lower_limits()),
                      tuple(joint.velocity_upper_limits()), tuple(joint.default_damping_vector()),
                      tuple(joint.default_positions())))
    for i in plant.GetJointActuatorIndices():
        actuator = plant.get_joint_actuator(i)
        facts.append((actuator.name(), actuator.joint().name(), actuator.effort_limit()))
    for g in inspector.GetAllGeometryIds(Role.kProximity):
        friction = inspector.GetProximityProperties(g).GetProperty("material", "coulomb_friction")
        facts.append((inspector.GetName(g), "proximity", repr(inspector.GetShape(g)),
                      tuple(inspector.GetPoseInFrame(g).GetAsMatrix34().ravel()),
                      friction.static_friction(), friction.dynamic_friction()))
    for g in inspector.GetAllGeometryIds(Role.kIllustration):
        facts.append((inspector.GetName(g), "illustration", repr(inspector.GetShape(g)),
                      tuple(inspector.GetPoseInFrame(g).GetAsMatrix34().ravel()),
                      repr(inspector.GetIllustrationProperties(g).GetProperty("phong", "diffuse"))))
    return [repr(f) for f in facts]  # the world body's mass is NaN, equal only as text


def test_the_cells_models_from_their_text_are_those_from_their_files():
    def by_file(parser):
        parser.AddModels(url="package://cobot_drake/cell.sdf")
        parser.AddModels(url="package://cobot_drake/arm.sdf")

    def by_text(parser):
        resources.add_shipped_model(parser, "cell.sdf")
        resources.add_shipped_model(parser, "arm.sdf")
    facts = _plant_facts(by_text)
    assert len(facts) > 40  # bodies, joints and every box of the cell
    assert facts == _plant_facts(by_file)


@pytest.mark.parametrize("name", SDF_FILES)
def test_a_shipped_model_names_every_file_by_its_package_url(name):
    """Parsed as text, a relative reference would have no folder to resolve against."""
    text = (shipped_models_dir() / name).read_text()
    refs = re.findall(r"<(?:uri|include)[^>]*>\s*([^<]*)", text)
    assert all(r.strip().startswith("package://cobot_drake/") for r in refs), refs


def test_a_model_that_does_not_parse_is_named(tmp_path, monkeypatch):
    from pydrake.multibody.plant import MultibodyPlant
    (tmp_path / "broken.sdf").write_text('<?xml version="1.0"?><sdf version="1.9"><model name="m"><link name="l">'
                                         "<visual name='v'><geometry><box><size>1 1</size></box></geometry></visual>"
                                         "</link></model></sdf>")
    plant = MultibodyPlant(0.01)
    parser = resources.make_parser(plant)
    monkeypatch.setattr(resources, "shipped_models_dir", lambda: tmp_path)
    with pytest.raises(RuntimeError, match=re.escape(str(tmp_path / "broken.sdf"))):
        resources.add_shipped_model(parser, "broken.sdf")

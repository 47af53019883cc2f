import math

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from clothlab.errors import ConfigError, UnknownNameError
from clothlab.robots import assets
from clothlab.robots.mjcf import (
    BASE_JOINTS,
    COLLISION_MODES,
    TEAMS,
    build_team_model,
    get_team,
    robot_mjcf_xml,
    robot_mjspec,
)
from clothlab.robots.registry import ROBOTS, get_robot


def _compiled(name, collision="primitive"):
    model = robot_mjspec(name, collision).compile()
    return model, mujoco.MjData(model)


def _set_joints(model, data, values):
    for name, value in values.items():
        data.qpos[model.joint(name).qposadr[0]] = value
    mujoco.mj_kinematics(model, data)


@pytest.mark.parametrize("collision", COLLISION_MODES)
@pytest.mark.parametrize("name", sorted(ROBOTS))
def test_every_robot_builds(name, collision):
    spec = get_robot(name)
    model, _ = _compiled(name, collision)
    base = len(BASE_JOINTS) if spec.base == "planar" else 0
    assert model.nq == base + len(spec.arm_joints) + len(spec.gripper.finger_joints)
    for i, joint in enumerate(spec.arm_joints):
        lo, hi = model.joint(joint).range
        assert lo == pytest.approx(spec.limits.position_min[i], abs=1e-4)
        assert hi == pytest.approx(spec.limits.position_max[i], abs=1e-4)
    for frame in (spec.ee_frame, spec.ft_frame):
        assert model.site(frame).id >= 0


def test_primitive_collisions_are_simple():
    model, _ = _compiled("panda")
    kinds = {mujoco.mjtGeom(t).name for t in model.geom_type}
    assert kinds == {"mjGEOM_CAPSULE", "mjGEOM_BOX"}  # capsule proxies and finger-pad boxes
    tiago, _ = _compiled("tiago")
    assert mujoco.mjtGeom.mjGEOM_MESH not in set(tiago.geom_type)


def test_bad_names_list_the_choices():
    with pytest.raises(ConfigError, match="primitive, mesh"):
        robot_mjspec("panda", collision="convex")
    with pytest.raises(UnknownNameError, match="panda-pair"):
        get_team("panda-trio")


@pytest.mark.parametrize("team", sorted(TEAMS))
def test_every_team_compiles_with_members_mapped_by_name(team):
    tm = build_team_model(team)
    model = tm.model
    assert set(tm.members) == {m.prefix for m in get_team(team).members}
    for prefix, member in tm.members.items():
        spec = member.spec
        assert len(member.arm_qpos) == len(spec.arm_joints)
        for joint, adr in zip(spec.arm_joints, member.arm_qpos, strict=True):
            assert model.joint(f"{prefix}/{joint}").qposadr[0] == adr
        assert member.ee_site == f"{prefix}/{spec.ee_frame}"
        assert model.site(member.ee_site).id >= 0 and model.site(member.ft_site).id >= 0
        assert len(member.base_qpos) == (3 if spec.base == "planar" else 0)
        assert member.hand_geoms and set(member.gripper_geoms) <= set(member.hand_geoms)
    assert model.geom("table").id in tm.obstacle_geoms
    assert build_team_model(team) is tm  # built once per process


def test_panda_pair_structure():
    tm = build_team_model("panda-pair")
    assert tm.model.nq == 18  # 2 × (7 arm + 2 finger joints)
    arm = [
        tm.model.joint(j).name
        for j in range(tm.model.njnt)
        if "panda_joint" in tm.model.joint(j).name
    ]
    assert len(arm) == 14 and sum(n.startswith("left/") for n in arm) == 7
    data = tm.data
    data.qpos[:] = tm.home_qpos()
    mujoco.mj_kinematics(tm.model, data)
    left, right = (data.site(tm.members[p].ee_site).xpos for p in ("left", "right"))
    # home TCP is 0.307 m in front of and 0.4869 m above each base on the table top (z = 0.73 m)
    np.testing.assert_allclose(left, (-0.5 + 0.307, 0.0, 0.73 + 0.4869), atol=1e-4)
    np.testing.assert_allclose(right, (0.5 - 0.307, 0.0, 0.73 + 0.4869), atol=1e-4)


def test_panda_tcp_at_home():
    spec = get_robot("panda")
    model, data = _compiled("panda")
    _set_joints(model, data, dict(zip(spec.arm_joints, spec.home, strict=True)))
    np.testing.assert_allclose(data.site(spec.ee_frame).xpos, (0.307, 0.0, 0.4869), atol=1e-4)


@pytest.mark.parametrize("name", ["panda", "tiago"])
def test_mujoco_fk_equals_pinocchio_fk(name):
    spec = get_robot(name)
    model, data = _compiled(name)
    pmodel = pin.buildModelFromUrdf(str(assets.urdf_path(spec)))
    pdata = pmodel.createData()
    rng = np.random.default_rng(7)
    lo, hi = np.array(spec.limits.position_min), np.array(spec.limits.position_max)
    for _ in range(5):
        values = dict(zip(spec.arm_joints, rng.uniform(lo, hi), strict=True))
        values.update({j: rng.uniform(0.0, 0.04) for j in spec.gripper.finger_joints})
        _set_joints(model, data, values)
        q = pin.neutral(pmodel)
        for joint, value in values.items():
            q[pmodel.joints[pmodel.getJointId(joint)].idx_q] = value
        pin.framesForwardKinematics(pmodel, pdata, q)
        for frame in (spec.ee_frame, spec.ft_frame):
            placement = pdata.oMf[pmodel.getFrameId(frame)]
            np.testing.assert_allclose(data.site(frame).xpos, placement.translation, atol=1e-6)
            np.testing.assert_allclose(
                data.site(frame).xmat.reshape(3, 3), placement.rotation, atol=1e-6
            )


def test_tiago_planar_base_moves_the_tool():
    tm = build_team_model("tiago-pair")
    member, data = tm.members["left"], tm.data
    q = tm.home_qpos()
    data.qpos[:] = q
    mujoco.mj_kinematics(tm.model, data)
    at_home = data.site(member.ee_site).xpos.copy()
    q[list(member.base_qpos)] = (0.1, 0.0, 0.0)  # forward: the left TIAGo faces +y
    data.qpos[:] = q
    mujoco.mj_kinematics(tm.model, data)
    np.testing.assert_allclose(data.site(member.ee_site).xpos - at_home, (0, 0.1, 0), atol=1e-9)
    q[list(member.base_qpos)] = (0.0, 0.0, math.pi)  # half a turn about the base origin
    data.qpos[:] = q
    mujoco.mj_kinematics(tm.model, data)
    mount = np.array(member.cfg.base_xyz_m)
    turned = data.site(member.ee_site).xpos - mount
    np.testing.assert_allclose(turned[:2], -(at_home - mount)[:2], atol=1e-9)


def test_obstacle_box_is_added():
    team = get_team("panda-pair").with_obstacle_box("head", (0.0, 0.0, 0.85), (0.2, 0.2, 0.24))
    tm = build_team_model(team)
    assert tm.model.geom("head").id in tm.obstacle_geoms
    np.testing.assert_allclose(tm.model.geom("head").size, (0.1, 0.1, 0.12))
    with pytest.raises(ConfigError, match="already"):
        team.with_obstacle_box("head", (0.0, 0.0, 1.0), (0.1, 0.1, 0.1))


def test_cache_is_regenerated_when_missing(tmp_path, monkeypatch):
    monkeypatch.setenv("CLOTHLAB_CACHE", str(tmp_path))
    text = robot_mjcf_xml("tiago")
    xml = list(tmp_path.glob("robots/tiago-primitive-*/tiago.xml"))
    assert len(xml) == 1 and list(tmp_path.glob("robots/tiago-primitive-*/tiago.urdf"))
    assert list(tmp_path.glob("robots/meshes/*.stl"))  # TIAGo's .dae meshes, converted
    assert "package://" not in text
    stamp = xml[0].stat().st_mtime_ns
    assert robot_mjcf_xml("tiago") == text and xml[0].stat().st_mtime_ns == stamp  # reused
    xml[0].unlink()
    assert robot_mjcf_xml("tiago") == text and xml[0].is_file()  # regenerated


def test_team_fk_matches_the_robot_within_xml_rounding():
    spec = get_robot("panda")
    model, data = _compiled("panda")
    _set_joints(model, data, dict(zip(spec.arm_joints, spec.home, strict=True)))
    tm = build_team_model("panda-pair")
    tm.data.qpos[:] = tm.home_qpos()
    mujoco.mj_kinematics(tm.model, tm.data)
    left = tm.data.site("left/panda_hand_tcp").xpos - (-0.5, 0.0, 0.73)
    np.testing.assert_allclose(left, data.site(spec.ee_frame).xpos, atol=1e-5)

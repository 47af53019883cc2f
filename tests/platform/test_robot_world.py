"""Robots in the Newton cloth world: the same kinematics as MuJoCo, and who collides with cloth."""

import mujoco
import numpy as np
import pytest

from clothlab.cloth.objects import get_object
from clothlab.cloth.settle import cloth_mesh
from clothlab.errors import ConfigError
from clothlab.platform.scene import SceneCfg
from clothlab.platform.world import ClothWorld
from clothlab.robots.mjcf import build_team_model


def _world(team: str) -> ClothWorld:
    scene = SceneCfg(cloth=get_object("towel-small"), team=team)
    mesh = cloth_mesh(scene)
    return ClothWorld(scene, mesh, np.c_[mesh.rest_uv, np.full(mesh.vertex_count, 0.75)])


@pytest.fixture(scope="module")
def pandas():
    return _world("panda-pair")


def test_newton_tool_poses_equal_mujoco_team_model(pandas):
    team = build_team_model("panda-pair")
    rng = np.random.default_rng(4)
    data = team.data
    for _ in range(3):
        data.qpos[:] = team.home_qpos()
        for prefix, member in team.members.items():
            lo, hi = (
                np.array(member.spec.limits.position_min),
                np.array(member.spec.limits.position_max),
            )
            q = rng.uniform(lo, hi)
            data.qpos[list(member.arm_qpos)] = q
            pandas.set_joint_positions(prefix, dict(zip(member.spec.arm_joints, q, strict=True)))
        mujoco.mj_forward(team.model, data)
        for prefix, member in team.members.items():
            p, _ = pandas.body_pose(prefix, member.spec.ee_frame)
            np.testing.assert_allclose(
                p, data.site_xpos[team.model.site(member.ee_site).id], atol=1e-5
            )


def test_unknown_robot_joint_or_link_is_refused(pandas):
    with pytest.raises(ConfigError, match="panda_joint1"):
        pandas.set_joint_positions("left", {"elbow": 0.0})
    with pytest.raises(ConfigError, match="robots: left, right"):
        pandas.body_pose("middle", "panda_hand")


def test_tiago_hand_passes_through_cloth_but_its_arm_does_not():
    import newton

    w = _world("tiago-pair")
    flags = w.model.shape_flags.numpy()
    bodies = w.model.shape_body.numpy()
    member = w.member("left")
    collide = int(newton.ShapeFlags.COLLIDE_PARTICLES)

    def collides(link):
        shapes = np.flatnonzero(bodies == member.body_index[link])
        return [bool(flags[s] & collide) for s in shapes]

    assert collides("arm_3_link") and all(collides("arm_3_link"))
    hand = [link for link in member.body_index if link.startswith("hand_")]
    assert hand and not any(any(collides(link)) for link in hand)


def test_body_velocities_follow_the_commands_and_stop_with_them(pandas):
    joints = [f"panda_joint{i}" for i in range(1, 8)]
    home = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
    pandas.set_joint_positions("left", dict(zip(joints, home, strict=True)))
    pandas.step_frame()
    pandas.set_joint_positions("left", dict(zip(joints, home + 0.002, strict=True)))
    pandas.step_frame()
    hand = pandas.member("left").body_index["panda_hand"]
    assert np.abs(pandas.state_0.body_qd.numpy()[hand]).max() > 1e-3  # moving
    pandas.step_frame()  # no new command: the arm stands still
    assert np.abs(pandas.state_0.body_qd.numpy()[hand]).max() < 1e-9


def test_tiago_base_pose_moves_the_whole_robot():
    w = _world("tiago-pair")
    before, _ = w.body_pose("left", "arm_1_link")
    w.set_base_pose("left", 0.1, 0.0, 0.0)  # 0.1 m forward: the mount faces +y
    after, _ = w.body_pose("left", "arm_1_link")
    np.testing.assert_allclose(after - before, [0.0, 0.1, 0.0], atol=1e-5)
    with pytest.raises(ConfigError, match="fixed base"):
        _world("panda-pair").set_base_pose("left", 0.0, 0.0, 0.0)

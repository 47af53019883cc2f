"""Driving mobile bases: planned in step, executed in the world, the carried hand moving along."""

import numpy as np
import pytest

from clothlab.cloth.objects import get_object
from clothlab.cloth.settle import cloth_mesh
from clothlab.errors import ConfigError
from clothlab.platform.scene import SceneCfg
from clothlab.platform.world import ClothWorld
from clothlab.robots.episode import Episode
from clothlab.robots.ik import IKSolver, Pose
from clothlab.robots.mjcf import build_team_model
from clothlab.robots.motion import TeamMotion


@pytest.fixture(scope="module")
def spread_motion():
    model = build_team_model("tiago-pair-spread")
    return model, TeamMotion(model, IKSolver(model))


def test_plan_drive_reaches_goals_in_step_and_holds_the_arms(spread_motion):
    model, motion = spread_motion
    arms = {p: motion.arm_q(p).copy() for p in model.members}
    duration = motion.plan_drive({"left": (0.6, 0.0, 0.0), "right": (0.3, 0.0, 0.0)})
    assert duration > 0.6 / 1.0  # not faster than the 1 m/s default… [s]
    end = motion.sample_bases(duration + 1.0)
    np.testing.assert_allclose(end["left"], (0.6, 0.0, 0.0), atol=1e-6)
    np.testing.assert_allclose(end["right"], (0.3, 0.0, 0.0), atol=1e-6)  # early, then waits
    mid = motion.sample_bases(0.5 * duration)
    assert 0.0 < mid["left"][0] < 0.6 and abs(mid["left"][1]) < 1e-9  # straight, forward
    np.testing.assert_allclose(motion.base_pose("left"), (0.6, 0.0, 0.0), atol=1e-9)
    assert motion.sample(0.3) == {}  # no arm motion in a drive
    for p, q in arms.items():
        np.testing.assert_array_equal(motion.arm_q(p), q)


def test_arm_keyframes_hold_the_bases(spread_motion):
    model, motion = spread_motion
    before = motion.base_pose("left").copy()
    hand = (-1.2, float(model.members["left"].cfg.base_xyz_m[1]) + 0.55 + before[0], 1.1)
    motion.plan({"left": Pose(hand, None)})
    np.testing.assert_array_equal(motion.base_pose("left"), before)


def test_fixed_bases_cannot_drive():
    model = build_team_model("panda-pair")
    motion = TeamMotion(model, IKSolver(model))
    with pytest.raises(ConfigError, match="fixed base"):
        motion.plan_drive({"left": (0.1, 0.0, 0.0)})
    with pytest.raises(ConfigError, match="at least one"):
        motion.plan_drive({})


def test_episode_drive_carries_the_hand_in_the_world():
    scene = SceneCfg(cloth=get_object("towel-small"), team="tiago-pair-spread")
    mesh = cloth_mesh(scene)
    world = ClothWorld(scene, mesh, np.c_[mesh.rest_uv, np.full(mesh.vertex_count, 0.75)])
    model = build_team_model("tiago-pair-spread")
    ep = Episode(world, TeamMotion(model, IKSolver(model)), np.random.default_rng(0))
    p0 = {m: h.tool_pose()[0].copy() for m, h in ep.hands.items()}
    ep.drive({"left": (0.25, 0.0, 0.0), "right": (0.25, 0.0, 0.0)})
    for m, h in ep.hands.items():  # the mounts face +y: forward is world +y
        np.testing.assert_allclose(h.tool_pose()[0] - p0[m], (0.0, 0.25, 0.0), atol=1e-4)
    moves = [e for e in ep.rec.events if e.kind == "move"]
    assert moves[-1].detail["motion"] == "drive" and moves[-1].detail["members"] == [
        "left",
        "right",
    ]


def test_a_base_turns_in_place_under_a_hand_that_stays():
    model = build_team_model("tiago-pair-spread")
    motion = TeamMotion(model, IKSolver(model))
    motion.plan({"right": Pose((1.4 - 0.5, -1.1, 1.0), None)})  # reach out to its left (-x)
    motion.sample(100.0)
    hand = motion.tool_position("right")
    start = motion.base_pose("right")
    duration = motion.plan_drive({"right": (start[0], start[1], start[2] + 1.2)}, hold=["right"],
                                w_max_rad_s=0.4)  # fmt: skip
    assert set(motion.segment) == {"right"}
    for t in np.linspace(0.0, duration, 7):  # the whole-body motion keeps the hand
        q = motion.qpos.copy()
        member = model.member("right")
        q[list(member.base_qpos)] = motion.sample_bases(t)["right"]
        q[list(member.arm_qpos)] = motion.sample(t)["right"][0]
        saved, motion.qpos = motion.qpos, q
        np.testing.assert_allclose(motion.tool_position("right"), hand, atol=3e-3)
        motion.qpos = saved
    with pytest.raises(ConfigError, match="must be driven"):
        motion.plan_drive({"left": (0.0, 0.0, 0.0)}, hold=["right"])


def test_base_goals_from_world_poses_round_trip(spread_motion):
    model, motion = spread_motion
    for prefix in model.members:  # both mounts face +y from (∓1.40, -1.10)
        goal = motion.base_goal(prefix, (0.3, -0.4), 0.25)
        saved = motion.qpos.copy()
        motion.qpos[list(model.member(prefix).base_qpos)] = goal
        np.testing.assert_allclose(motion.base_world_pose(prefix), (0.3, -0.4, 0.25), atol=1e-12)
        motion.qpos = saved
    home = TeamMotion(model, IKSolver(model))
    x, y, heading = home.base_world_pose("right")
    assert (x, y) == pytest.approx(model.member("right").cfg.base_xyz_m[:2])
    assert heading == pytest.approx(np.pi / 2)

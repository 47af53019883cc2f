import mujoco
import numpy as np
import pytest

from clothlab.errors import ConfigError
from clothlab.robots.ik import IKCfg, IKSolver, Pose
from clothlab.robots.mjcf import build_team_model

DOWN_FACING_PLUS_X = np.diag([1.0, -1.0, -1.0])  # tool z down, tool x along world +x
DOWN_FACING_MINUS_X = np.diag([-1.0, 1.0, -1.0])
TOL_M, TOL_RAD = 1e-3, 0.01


@pytest.fixture(scope="module")
def pandas():
    tm = build_team_model("panda-pair")
    return tm, IKSolver(tm)


@pytest.fixture(scope="module")
def tiagos():
    tm = build_team_model("tiago-pair")
    return tm, IKSolver(tm)


def _reached(result, *keys):
    assert result.converged and result.unreachable == [], result
    assert result.stop_reason == "converged"
    for key in keys:
        assert result.position_error_m[key] <= TOL_M
        assert result.orientation_error_rad[key] <= TOL_RAD


def _site_pose(tm, q, site):
    data = mujoco.MjData(tm.model)
    data.qpos[:] = q
    mujoco.mj_kinematics(tm.model, data)
    return data.site(site).xpos.copy(), data.site(site).xmat.reshape(3, 3).copy()


def _check_pose(tm, q, site, pose):
    pos, rot = _site_pose(tm, q, site)
    assert np.linalg.norm(pos - pose.position_m) <= TOL_M
    target = Pose.from_matrix(pos, rot).quat_wxyz
    assert abs(np.dot(target, pose.quat_wxyz)) >= np.cos(TOL_RAD / 2)


def _hand_distance(tm, q):
    data = mujoco.MjData(tm.model)
    data.qpos[:] = q
    mujoco.mj_kinematics(tm.model, data)
    left, right = tm.members["left"], tm.members["right"]
    fromto = np.zeros(6)
    return min(
        mujoco.mj_geomDistance(tm.model, data, a, b, 1.0, fromto)
        for a in left.hand_geoms
        for b in right.hand_geoms
    )


def test_each_panda_reaches_a_grasp_above_the_table(pandas):
    tm, ik = pandas
    targets = {
        "left": Pose.from_matrix((-0.1, 0.1, 0.80), DOWN_FACING_PLUS_X),
        "right": Pose.from_matrix((0.1, -0.1, 0.80), DOWN_FACING_MINUS_X),
    }
    for prefix, pose in targets.items():
        result = ik.solve({prefix: pose})
        _reached(result, prefix)
        _check_pose(tm, result.q, tm.members[prefix].ee_site, pose)
        other = "right" if prefix == "left" else "left"
        np.testing.assert_array_equal(ik.arm_q(result.q, other), tm.members[other].spec.home)
    _reached(ik.solve(targets), "left", "right")


def test_tiago_whole_body_and_base_locked(tiagos):
    tm, ik = tiagos
    member = tm.members["left"]
    q = tm.home_qpos()
    q[list(member.arm_qpos)] = (0.25, 0.6, -0.4, -1.5, 1.6, -1.2, 0.6, 0.4)
    q[list(member.base_qpos)] = (0.12, 0.1, 0.3)
    pose = Pose.from_matrix(*_site_pose(tm, q, member.ee_site))
    whole_body = ik.solve({"left": pose})
    _reached(whole_body, "left")
    assert np.abs(whole_body.q[list(member.base_qpos)]).max() > 0.05  # the base took part

    q[list(member.base_qpos)] = 0.0
    pose = Pose.from_matrix(*_site_pose(tm, q, member.ee_site))
    locked = ik.solve({"left": pose}, frozen={"left/base"})
    _reached(locked, "left")
    np.testing.assert_array_equal(locked.q[list(member.base_qpos)], 0.0)


def test_tiago_reaches_over_the_table(tiagos):
    tm, ik = tiagos
    result = ik.solve({"right": Pose((-0.2, 0.3, 0.76), None)}, frozen={"right/base"})
    _reached(result, "right")
    np.testing.assert_array_equal(
        result.q[list(tm.members["left"].arm_qpos)], tm.members["left"].spec.home
    )


def test_the_table_keeps_the_forearm_out(pandas):
    tm, ik = pandas
    result = ik.solve({"left": Pose.from_matrix((-0.1, 0.0, 0.55), DOWN_FACING_PLUS_X)})
    assert result.unreachable == ["left"]  # 18 cm below the table top
    data = mujoco.MjData(tm.model)
    data.qpos[:] = result.q
    mujoco.mj_kinematics(tm.model, data)
    member, table = tm.members["left"], tm.model.geom("table").id
    forearm = set(member.hand_geoms) - set(member.gripper_geoms)
    fromto = np.zeros(6)
    gaps = [mujoco.mj_geomDistance(tm.model, data, g, table, 1.0, fromto) for g in forearm]
    assert min(gaps) >= IKCfg().obstacle_min_distance_m


def test_unreachable_target_is_reported(pandas):
    _, ik = pandas
    result = ik.solve(
        {
            "left": Pose.from_matrix((-3.5, 0.0, 1.0), DOWN_FACING_PLUS_X),  # 3 m behind its base
            "right": Pose.from_matrix((0.1, -0.1, 0.80), DOWN_FACING_MINUS_X),
        }
    )
    assert not result.converged
    assert result.unreachable == ["left"]
    assert result.position_error_m["left"] > 2.0
    assert result.position_error_m["right"] <= TOL_M
    assert result.stop_reason in ("no_progress", "blocked", "max_iterations")


def test_crossing_hands_stay_apart(pandas):
    tm, ik = pandas
    crossing = {
        "left": Pose.from_matrix((0.1, 0.0, 0.95), DOWN_FACING_PLUS_X),
        "right": Pose.from_matrix((-0.1, 0.0, 0.95), DOWN_FACING_MINUS_X),
    }
    result = ik.solve(crossing)
    assert not result.converged  # they would have to pass through each other
    assert _hand_distance(tm, result.q) >= 0.02
    unguarded = IKSolver(tm, IKCfg(collision_avoidance=False)).solve(crossing)
    assert unguarded.converged and _hand_distance(tm, unguarded.q) < 0.0


def test_start_outside_the_limits_is_clipped(pandas):
    tm, ik = pandas
    q0 = tm.home_qpos()
    q0[tm.members["left"].arm_qpos[3]] = 0.5  # panda_joint4 must stay below -0.0698
    result = ik.solve({"left": Pose.from_matrix((-0.1, 0.1, 0.80), DOWN_FACING_PLUS_X)}, q0=q0)
    assert result.clipped_joints == ("left/panda_joint4",)
    _reached(result, "left")


def test_bad_requests_list_the_choices(pandas, tiagos):
    _, ik = pandas
    with pytest.raises(ConfigError, match="left, right"):
        ik.solve({"middle": Pose((0.0, 0.0, 1.0))})
    with pytest.raises(ConfigError, match="choose from: left, right"):
        ik.solve({"left": Pose((0.0, 0.0, 1.0))}, frozen={"left/base"})
    with pytest.raises(ConfigError, match="shape"):
        ik.solve({"left": Pose((0.0, 0.0, 1.0))}, q0=np.zeros(3))
    with pytest.raises(ConfigError, match="unit"):
        Pose((0.0, 0.0, 1.0), (0.0, 0.0, 0.0, 0.0))
    with pytest.raises(ConfigError, match="dt_s"):
        IKCfg(dt_s=0.0)

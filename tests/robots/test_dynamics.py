"""Pinocchio dynamics against MuJoCo, finite differences and a momentum observer in the loop.

The MuJoCo models are built from the same URDFs with ``<visual>`` and ``<collision>`` stripped
(inertias are all gravity needs) and ``fusestatic`` off (keeps the TCP bodies). TIAGo's two base
antennas have non-physical inertia tensors that MuJoCo rejects: their rotational inertia is
replaced by a tiny isotropic one, keeping mass and centre of mass. That cannot change gravity
torques (which depend on masses and centres of mass only) nor anything else: the antennas hang
on the base, which is fixed in these comparisons. Joints are mapped between engines by name.
"""

from __future__ import annotations

import re

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from clothlab.errors import ConfigError, UnknownNameError
from clothlab.robots.assets import robots_dir
from clothlab.robots.dynamics import MomentumObserver, ObserverCfg, RobotDynamics
from clothlab.robots.registry import get_robot

ROBOT_NAMES = ("panda", "tiago")
PUSH_N = np.array([5.0, -3.0, -10.0])
TWIST_NM = np.array([0.2, -0.1, 0.3])


def _mujoco_model(name: str, lock_fingers: bool = False) -> tuple[mujoco.MjModel, list[str]]:
    """Compile the robot's URDF in MuJoCo; return the model and the sanitized body names."""
    spec = get_robot(name)
    text = (robots_dir() / spec.urdf).read_text()
    text = re.sub(r"<(visual|collision)\b.*?</\1>", "", text, flags=re.S)
    if lock_fingers:  # the plant of the observer test: fingers welded, as in RobotDynamics
        for joint in spec.gripper.finger_joints:
            text = text.replace(f'name="{joint}" type="prismatic"', f'name="{joint}" type="fixed"')
        text = re.sub(r"<mimic[^>]*/>", "", text)
    mj_spec = mujoco.MjSpec.from_string(text)
    mj_spec.compiler.fusestatic = False
    sanitized = []
    for body in mj_spec.bodies:
        full = np.asarray(body.fullinertia)
        if not np.all(np.isfinite(full)):
            continue
        ixx, iyy, izz, ixy, ixz, iyz = full
        tensor = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
        if np.linalg.eigvalsh(tensor).min() < 0:
            body.fullinertia = [np.nan] * 6
            body.inertia = [1e-9, 1e-9, 1e-9]
            sanitized.append(body.name)
    return mj_spec.compile(), sanitized


@pytest.fixture(scope="module", params=ROBOT_NAMES)
def pair(request) -> tuple[RobotDynamics, mujoco.MjModel]:
    model, sanitized = _mujoco_model(request.param)
    antennas = ["base_antenna_left_link", "base_antenna_right_link"]
    assert sanitized == (antennas if request.param == "tiago" else [])
    return RobotDynamics(get_robot(request.param)), model


def _random_q(dyn: RobotDynamics, rng: np.random.Generator, base: bool = True) -> np.ndarray:
    lim = dyn.spec.limits
    arm = rng.uniform(lim.position_min, lim.position_max)
    if not dyn.planar:
        return arm
    pose = rng.uniform([-2, -2, -np.pi], [2, 2, np.pi]) if base else np.zeros(3)
    return np.concatenate([pose, arm])


def _mujoco_state(dyn: RobotDynamics, model: mujoco.MjModel, q: np.ndarray) -> mujoco.MjData:
    data = mujoco.MjData(model)
    for j, value in zip(dyn.joint_names, q[-len(dyn.joint_names) :], strict=True):
        data.qpos[model.joint(j).qposadr[0]] = value
    mujoco.mj_forward(model, data)
    return data


def _arm_dofs(dyn: RobotDynamics, model: mujoco.MjModel) -> np.ndarray:
    return np.array([model.joint(j).dofadr[0] for j in dyn.joint_names])


def test_gravity_matches_mujoco_qfrc_bias(pair):
    dyn, model = pair
    rng = np.random.default_rng(0)
    dofs = _arm_dofs(dyn, model)
    arm = slice(dyn.nv - len(dofs), dyn.nv)
    for _ in range(10):
        q = _random_q(dyn, rng)  # TIAGo: any planar base pose, MuJoCo base fixed at the origin
        data = _mujoco_state(dyn, model, q)
        g = dyn.gravity(q)
        np.testing.assert_allclose(g[arm], data.qfrc_bias[dofs], atol=1e-6)
        assert np.allclose(g[: arm.start], 0.0, atol=1e-9)  # gravity does no work on x, y, yaw


def test_fk_and_mass_matrix_match_mujoco(pair):
    dyn, model = pair
    rng = np.random.default_rng(1)
    dofs = _arm_dofs(dyn, model)
    arm = slice(dyn.nv - len(dofs), dyn.nv)
    for _ in range(10):
        q = _random_q(dyn, rng, base=False)
        data = _mujoco_state(dyn, model, q)
        for frame in (dyn.spec.ee_frame, dyn.spec.ft_frame):
            pos, rot = dyn.fk(q, frame)
            np.testing.assert_allclose(pos, data.body(frame).xpos, atol=1e-6)
            np.testing.assert_allclose(rot, data.body(frame).xmat.reshape(3, 3), atol=1e-6)
        full = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, full)
        np.testing.assert_allclose(
            dyn.mass_matrix(q)[arm, arm], full[np.ix_(dofs, dofs)], atol=1e-8
        )


def test_inverse_dynamics_round_trip(pair):
    dyn, _ = pair
    rng = np.random.default_rng(2)
    for _ in range(10):
        q, v, tau = _random_q(dyn, rng), rng.normal(size=dyn.nv), 10 * rng.normal(size=dyn.nv)
        m = dyn.mass_matrix(q)
        np.testing.assert_allclose(m, m.T, atol=0)
        a = np.linalg.solve(m, tau - dyn.coriolis(q, v) @ v - dyn.gravity(q))
        np.testing.assert_allclose(dyn.inverse_dynamics(q, v, a), tau, atol=1e-8)


def _qdot(dyn: RobotDynamics, q: np.ndarray, v: np.ndarray) -> np.ndarray:
    """dq/dt of the public q for a public v (a planar base's v is in the base frame)."""
    if not dyn.planar:
        return v
    c, s = np.cos(q[2]), np.sin(q[2])
    return np.concatenate([[c * v[0] - s * v[1], s * v[0] + c * v[1]], v[2:]])


def test_wrench_from_torques_and_virtual_work(pair):
    dyn, _ = pair
    rng = np.random.default_rng(3)
    wrench = np.concatenate([PUSH_N, TWIST_NM])
    eps = 1e-6
    for _ in range(5):
        q = _random_q(dyn, rng)
        tau_ext = dyn.jacobian(q).T @ wrench
        force, torque = dyn.wrench_from_torques(q, tau_ext)
        np.testing.assert_allclose(np.concatenate([force, torque]), wrench, atol=1e-6)
        static = dyn.external_torques(
            q, np.zeros(dyn.nv), np.zeros(dyn.nv), dyn.gravity(q) - tau_ext
        )
        np.testing.assert_allclose(static, tau_ext, atol=1e-9)
        for i in range(dyn.nv):  # virtual work of the wrench = generalized force
            dq = eps * _qdot(dyn, q, np.eye(dyn.nv)[i])
            (xp, rp), (xm, rm) = dyn.fk(q + dq), dyn.fk(q - dq)
            work = PUSH_N @ (xp - xm) + TWIST_NM @ pin.log3(rp @ rm.T)
            assert work / (2 * eps) == pytest.approx(tau_ext[i], abs=1e-6)


def test_observer_recovers_tcp_push_in_mujoco():
    dyn = RobotDynamics(get_robot("panda"))
    model, _ = _mujoco_model("panda", lock_fingers=True)
    model.opt.timestep = 1e-3
    model.dof_damping[:] = 0.0  # the model has none: what the plant has, the observer reads
    data = mujoco.MjData(model)
    adr = np.array([model.joint(j).qposadr[0] for j in dyn.joint_names])
    dofs = _arm_dofs(dyn, model)
    q_ref = np.array(dyn.spec.home)
    data.qpos[adr] = q_ref
    kp = np.array([100.0, 100, 100, 100, 30, 30, 10])
    kd = np.array([10.0, 10, 10, 10, 2, 2, 0.5])
    observer = MomentumObserver(dyn, ObserverCfg(gain_per_s=50.0, dt_s=1e-3))
    tcp = model.body(dyn.spec.ee_frame).id
    t_on, steps, lag_s = 0.05, 300, None
    for k in range(steps):
        mujoco.mj_forward(model, data)
        q, v = data.qpos[adr].copy(), data.qvel[dofs].copy()
        tau = dyn.gravity(q) + kp * (q_ref - q) - kd * v
        observer.update(q, v, tau)
        force, torque = observer.wrench(q)
        if lag_s is None and force @ PUSH_N >= 0.9 * PUSH_N @ PUSH_N:
            lag_s = k * 1e-3 - t_on
        data.qfrc_applied[:] = 0.0
        data.qfrc_applied[dofs] = tau
        if k * 1e-3 >= t_on:
            push = np.zeros(model.nv)
            mujoco.mj_applyFT(model, data, PUSH_N, np.zeros(3), data.xpos[tcp], tcp, push)
            data.qfrc_applied += push
        mujoco.mj_step(model, data)
    assert (steps - 1) * 1e-3 - t_on >= 0.2
    assert np.linalg.norm(force - PUSH_N) <= 0.02 * np.linalg.norm(PUSH_N)
    assert np.linalg.norm(torque) <= 0.05
    assert lag_s == pytest.approx(np.log(10) / 50.0, abs=0.01)  # first-order lag: 46 ms to 90 %


def test_base_pose_and_errors():
    panda = get_robot("panda")
    home = np.array(panda.home)
    moved = RobotDynamics(panda, base_pose=((0.1, -0.2, 0.75), 0.5))
    pos0, rot0 = RobotDynamics(panda).fk(home)
    pos, rot = moved.fk(home)
    yaw = pin.utils.rotate("z", 0.5)
    np.testing.assert_allclose(pos, yaw @ pos0 + [0.1, -0.2, 0.75], atol=1e-12)
    np.testing.assert_allclose(rot, yaw @ rot0, atol=1e-12)
    with pytest.raises(UnknownNameError, match="panda_hand_tcp"):
        moved.fk(home, "no_such_link")
    with pytest.raises(ConfigError, match="7 entries"):
        moved.gravity(np.zeros(8))
    with pytest.raises(ConfigError, match="planar"):
        RobotDynamics(get_robot("tiago"), base_pose=((0, 0, 0), 0.0))
    with pytest.raises(ConfigError, match="below 1"):
        ObserverCfg(gain_per_s=2000.0, dt_s=1e-3)

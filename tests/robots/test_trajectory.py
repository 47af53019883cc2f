"""Jerk-limited trajectories: limits, waypoints, refusals, synchronisation, base, tracker.

Tolerances: ruckig's profiles never exceed the (scaled) velocity and acceleration limits, so the
samples are checked against them up to floating-point rounding. The jerk of a ruckig profile is
piecewise constant and the acceleration continuous and piecewise linear with slope |j| <= j_max,
so a finite difference of sampled accelerations is a mean of the jerk over one control period and
is bounded by j_max too (the mean-value theorem): sampling adds no tolerance, only rounding does.
Sampling can under-report a peak jerk (a jerk phase shorter than a period), never over-report it.
"""

from __future__ import annotations

import numpy as np
import pytest
import ruckig

from clothlab.errors import ClothlabError, ConfigError
from clothlab.robots import base_motion
from clothlab.robots import trajectory as tr
from clothlab.robots.base_motion import base_lateral_speed, plan_base_trajectory
from clothlab.robots.registry import ROBOTS
from clothlab.robots.tracker import OnlineTracker
from clothlab.robots.trajectory import JointTrajectory, TrajectoryCfg, plan_trajectory, synchronize

ROUNDING = 1e-9  # relative


def random_waypoints(spec, rng, k=4):
    lo, hi = np.array(spec.limits.position_min), np.array(spec.limits.position_max)
    pad = 0.05 * (hi - lo)
    return rng.uniform(lo + pad, hi - pad, size=(k, spec.limits.dof))


def assert_within_limits(traj: JointTrajectory, limits, cfg: TrajectoryCfg):
    vmax = np.array(limits.velocity) * cfg.velocity_scale
    amax = np.array(limits.acceleration) * cfg.acceleration_scale
    jmax = np.array(limits.jerk) * cfg.jerk_scale
    assert (np.abs(traj.velocity) <= vmax * (1 + ROUNDING)).all()
    assert (np.abs(traj.acceleration) <= amax * (1 + ROUNDING)).all()
    assert (np.abs(traj.jerk) <= jmax * (1 + ROUNDING)).all()
    jerk_fd = np.diff(traj.acceleration, axis=0) / cfg.control_dt_s
    assert (np.abs(jerk_fd) <= jmax * (1 + ROUNDING) + 1e-9).all()
    assert (traj.position >= np.array(limits.position_min)).all()
    assert (traj.position <= np.array(limits.position_max)).all()


def assert_through_waypoints(traj: JointTrajectory, waypoints):
    ends = np.cumsum([s.steps for s in traj.plan.segments])
    np.testing.assert_allclose(traj.position[ends], waypoints[1:], atol=1e-6)
    np.testing.assert_allclose(traj.velocity[ends], 0.0, atol=1e-9)
    np.testing.assert_allclose(traj.position[0], waypoints[0], atol=1e-12)


CFGS = [TrajectoryCfg(), TrajectoryCfg(velocity_scale=0.5, acceleration_scale=1.0, jerk_scale=0.3)]


@pytest.mark.parametrize("robot", ["panda", "tiago"])
@pytest.mark.parametrize("cfg", CFGS, ids=["default", "scaled"])
def test_random_waypoints_within_limits(robot, cfg):
    spec, rng = ROBOTS[robot], np.random.default_rng(7)
    for _ in range(3):
        wps = random_waypoints(spec, rng)
        traj = plan_trajectory(spec.limits, wps, cfg, spec.arm_joints)
        assert_within_limits(traj, spec.limits, cfg)
        assert_through_waypoints(traj, wps)
        for state in (traj.velocity, traj.acceleration):
            np.testing.assert_allclose(state[[0, -1]], 0.0, atol=1e-9)
        np.testing.assert_allclose(np.diff(traj.time_s), cfg.control_dt_s, rtol=1e-9)
        assert traj.time_s[-1] == pytest.approx(traj.duration_s)
        assert traj.position.shape == (len(traj.time_s), spec.limits.dof)


def test_waypoint_outside_limits_is_refused_with_joint_name():
    spec = ROBOTS["panda"]
    wps = np.array([spec.home, spec.home])
    wps[1, 3] = -0.05  # panda_joint4 stops at -0.0698
    with pytest.raises(ConfigError, match=r"panda_joint4 = -0\.05.*-0\.0708"):
        plan_trajectory(spec.limits, wps, joint_names=spec.arm_joints)
    wps[1, 3] = spec.limits.position_max[3]  # on the limit: inside the margin, refused too
    with pytest.raises(ConfigError, match="panda_joint4"):
        plan_trajectory(spec.limits, wps, joint_names=spec.arm_joints)


def test_overshoot_past_position_limit_is_refused():
    spec = ROBOTS["panda"]
    wps = np.array([spec.home, spec.home])
    wps[:, 0] = 2.85
    v0 = np.zeros(7)
    v0[0] = 2.0  # brakes over about 0.6 rad: past 2.8973, which ruckig does not prevent
    with pytest.raises(ClothlabError, match=r"panda_joint1 reaches .* above its limit 2\.8973"):
        plan_trajectory(spec.limits, wps, joint_names=spec.arm_joints, start_velocity=v0)


def test_cfg_validation():
    for bad in ({"velocity_scale": 0.0}, {"acceleration_scale": 1.5}, {"control_dt_s": 0.0}):
        with pytest.raises(ConfigError):
            TrajectoryCfg(**bad)


def test_synchronize_bimanual():
    rng, cfg = np.random.default_rng(3), TrajectoryCfg()
    panda, tiago = ROBOTS["panda"], ROBOTS["tiago"]
    wp_a, wp_b = random_waypoints(panda, rng, 3), random_waypoints(tiago, rng, 2)
    a = plan_trajectory(panda.limits, wp_a, cfg, panda.arm_joints)
    b = plan_trajectory(tiago.limits, wp_b, cfg, tiago.arm_joints)
    assert a.duration_s != b.duration_s
    sa, sb = synchronize([a, b])
    assert sa.duration_s == sb.duration_s == max(a.duration_s, b.duration_s)
    np.testing.assert_array_equal(sa.time_s, sb.time_s)
    for traj, spec, wps in ((sa, panda, wp_a), (sb, tiago, wp_b)):
        assert_within_limits(traj, spec.limits, cfg)
        assert_through_waypoints(traj, wps)
        np.testing.assert_allclose(traj.velocity[[0, -1]], 0.0, atol=1e-9)


def test_sample_and_concatenate():
    spec = ROBOTS["panda"]
    wps = random_waypoints(spec, np.random.default_rng(1), 3)
    a = plan_trajectory(spec.limits, wps[:2])
    b = plan_trajectory(spec.limits, wps[1:])
    ab = a.concatenate(b)
    assert ab.duration_s == pytest.approx(a.duration_s + b.duration_s)
    assert len(ab.time_s) == len(a.time_s) + len(b.time_s) - 1
    q, qd, _ = ab.sample(ab.duration_s + 5.0)
    np.testing.assert_allclose(q, wps[2], atol=1e-6)
    np.testing.assert_allclose(qd, 0.0, atol=1e-9)
    k = 123
    q, _, _ = ab.sample(ab.time_s[k] + 0.5 * a.dt_s)
    np.testing.assert_allclose(q, 0.5 * (ab.position[k] + ab.position[k + 1]))
    sa, sab = synchronize([a, ab])  # a concatenation keeps what synchronize needs
    assert sa.duration_s == sab.duration_s
    with pytest.raises(ConfigError, match="position"):
        b.concatenate(b)


def test_intermediate_waypoints_fall_back_to_stops(monkeypatch):
    real = tr._run_segment

    def offline(plan, state, seg, min_steps):  # what the pip build does without its cloud
        if len(seg.via):
            raise ClothlabError("ruckig could not plan") from ruckig.RuckigError()
        return real(plan, state, seg, min_steps)

    monkeypatch.setattr(tr, "_run_segment", offline)
    monkeypatch.setitem(tr._INTERMEDIATE, "available", True)
    spec = ROBOTS["panda"]
    wps = random_waypoints(spec, np.random.default_rng(5), 3)
    cfg = TrajectoryCfg(intermediate_waypoints=True)
    traj = plan_trajectory(spec.limits, wps, cfg)
    assert tr._INTERMEDIATE["available"] is False
    assert len(traj.plan.segments) == 2
    assert_through_waypoints(traj, wps)


@pytest.mark.parametrize(
    ("start", "goal"),
    [((0, 0, 0), (1.5, -0.7, 2.5)), ((0.3, 0.2, 3.0), (-1.0, 2.0, -3.0)), ((1, 1, 0), (1, 1, -2))],
)
def test_base_trajectory_reaches_goal_nonholonomically(start, goal):
    dt = 1e-3
    states = plan_base_trajectory(start, goal, dt_s=dt)
    np.testing.assert_allclose(states[0], start, atol=1e-12)
    np.testing.assert_allclose(states[-1, :2], goal[:2], atol=1e-3)
    assert abs(base_motion._wrap(states[-1, 2] - goal[2])) < 1e-3
    assert np.abs(base_lateral_speed(states, dt)).max() < 1e-9
    speed = np.hypot(*np.diff(states[:, :2], axis=0).T) / dt
    yaw_rate = np.abs(np.diff(states[:, 2])) / dt
    assert speed.max() <= 0.5 * (1 + 1e-6) and yaw_rate.max() <= 1.0 * (1 + 1e-6)
    assert ((speed < 1e-12) | (yaw_rate < 1e-12)).all()  # turns and drives never overlap


@pytest.mark.parametrize("robot", ["panda", "tiago"])
@pytest.mark.parametrize("feedforward", [True, False])
def test_online_tracker_follows_moving_target(robot, feedforward):
    spec, cfg = ROBOTS[robot], TrajectoryCfg()
    lo, hi = np.array(spec.limits.position_min), np.array(spec.limits.position_max)
    centre, amp, w = 0.5 * (lo + hi), 0.03 * (hi - lo), 0.5  # well inside TIAGo's 0.5 rad/s²
    tracker = OnlineTracker(spec.limits, lo + 0.3 * (hi - lo), cfg, spec.arm_joints)
    rows, errors = [], []
    for k in range(1, 20001):  # TIAGo (jerk 20 rad/s³) needs about 16 s to lock on
        t = k * cfg.control_dt_s
        target = centre + amp * np.sin(w * t)
        ff = (amp * w * np.cos(w * t), -amp * w * w * np.sin(w * t)) if feedforward else ()
        q, qd, qdd = tracker.step(target, *ff)
        rows.append((q, qd, qdd))
        errors.append(np.abs(q - target).max())
    q, qd, qdd = (np.array(x) for x in zip(*rows, strict=True))
    # with the target's velocity and acceleration it locks on; with its position only, it lags
    assert max(errors[-2000:]) < (1e-6 if feedforward else 0.02)
    traj = JointTrajectory(
        np.arange(len(q)) * cfg.control_dt_s, q, qd, qdd, np.zeros_like(q), 20.0, spec.arm_joints
    )
    assert_within_limits(traj, spec.limits, cfg)


def test_online_tracker_clamps_targets_at_limits():
    spec, cfg = ROBOTS["panda"], TrajectoryCfg()
    hi = np.array(spec.limits.position_max)
    tracker = OnlineTracker(spec.limits, np.array(spec.home), cfg)
    for _ in range(4000):
        q, qd, _ = tracker.step(hi + 1.0, np.full(7, 3.0))  # beyond the limits, too fast
    np.testing.assert_allclose(q, hi - cfg.position_margin_rad, atol=1e-9)
    np.testing.assert_allclose(qd, 0.0, atol=1e-9)

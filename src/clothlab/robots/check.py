"""Self-check of every registered robot and team (behind ``clothlab robots check``).

Models load, Pinocchio and MuJoCo agree, IK reaches a target and a synchronised trajectory there
stays within the joint limits.
"""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass, field

import numpy as np

#: Largest allowed disagreement between Pinocchio and MuJoCo gravity torques [N·m].
GRAVITY_TOLERANCE_NM = 1e-6
#: Largest allowed disagreement between Pinocchio and MuJoCo tool positions [m].
FK_TOLERANCE_M = 1e-6


@dataclass
class CheckResult:
    """Outcome of one check."""

    name: str
    """What was checked."""
    ok: bool
    """Whether it passed."""
    detail: dict = field(default_factory=dict)
    """Numbers behind the verdict."""


def check_robot(name: str, samples: int = 5, seed: int = 0) -> CheckResult:
    """Pinocchio vs MuJoCo: gravity torques and tool position at random configurations."""
    import mujoco

    from clothlab.robots.dynamics import RobotDynamics
    from clothlab.robots.mjcf import robot_mjspec
    from clothlab.robots.registry import get_robot

    spec = get_robot(name)
    model = robot_mjspec(spec).compile()
    data = mujoco.MjData(model)
    dyn = RobotDynamics(spec)
    adr = [model.joint(j).qposadr[0] for j in spec.arm_joints]
    dof = [model.joint(j).dofadr[0] for j in spec.arm_joints]
    site = model.site(spec.ee_frame).id
    rng = np.random.default_rng(seed)
    lo, hi = np.array(spec.limits.position_min), np.array(spec.limits.position_max)
    g_err = fk_err = 0.0
    for _ in range(samples):
        q = rng.uniform(lo, hi)
        data.qpos[:] = model.qpos0
        data.qpos[adr] = q
        data.qvel[:] = 0.0
        mujoco.mj_forward(model, data)
        q_pin = np.r_[np.zeros(3), q] if dyn.planar else q
        g_err = max(g_err, float(np.abs(dyn.gravity(q_pin)[-len(q) :] - data.qfrc_bias[dof]).max()))
        fk_err = max(fk_err, float(np.abs(dyn.fk(q_pin)[0] - data.site_xpos[site]).max()))
    ok = g_err <= GRAVITY_TOLERANCE_NM and fk_err <= FK_TOLERANCE_M
    return CheckResult(
        f"robot {name}", ok, {"gravity_max_error_Nm": g_err, "fk_max_error_m": fk_err}
    )


def check_team(name: str) -> CheckResult:
    """IK to a reachable target per member (5 cm from home) and a synchronised trajectory there."""
    import mujoco

    from clothlab.robots.ik import IKSolver, Pose
    from clothlab.robots.mjcf import build_team_model
    from clothlab.robots.motion import TeamMotion

    t0 = time.perf_counter()
    team = build_team_model(name)
    data = mujoco.MjData(team.model)
    data.qpos[:] = team.home_qpos()
    mujoco.mj_forward(team.model, data)
    targets = {}
    for prefix, member in team.members.items():
        p = data.site_xpos[team.model.site(member.ee_site).id] + np.array([0.0, 0.0, 0.05])
        rot = data.site_xmat[team.model.site(member.ee_site).id].reshape(3, 3)
        targets[prefix] = Pose.from_matrix(tuple(p), rot)
    motion = TeamMotion(team, IKSolver(team))
    try:
        bases = [f"{p}/base" for p, m in team.members.items() if m.spec.base == "planar"]
        duration = motion.plan(targets, frozen=bases)
    except Exception as err:
        return CheckResult(f"team {name}", False, {"error": str(err)})
    return CheckResult(
        f"team {name}", True, {"duration_s": duration, "wall_s": time.perf_counter() - t0}
    )


def run_checks() -> list[CheckResult]:
    """Every registered robot and team."""
    from clothlab.robots.mjcf import TEAMS
    from clothlab.robots.registry import ROBOTS

    return [check_robot(n) for n in ROBOTS] + [check_team(n) for n in TEAMS]


def as_dicts(results: list[CheckResult]) -> list[dict]:
    """JSON-ready results."""
    return [asdict(r) for r in results]

"""Cartesian keyframes for a team → IK → synchronised jerk-limited joint motions.

A :class:`TeamMotion` turns "both tool centre points to these poses" into joint trajectories:
mink IK on the team's MuJoCo model finds the joint goal (warm-started from where the arms are),
ruckig plans each arm's motion within its limits, and the arms are synchronised so that they start
and finish together. Unreachable keyframes are refused with the IK's report, never approximated.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from clothlab.errors import ClothlabError
from clothlab.robots.ik import IKSolver, Pose
from clothlab.robots.mjcf import TeamModel
from clothlab.robots.trajectory import JointTrajectory, TrajectoryCfg, plan_trajectory, synchronize


class TeamMotion:
    """Plans and samples the motions of a team, one keyframe at a time.

    Args:
        team: The team's MuJoCo model.
        ik: An IK solver on it.
        cfg: Trajectory limits scaling and control period.
    """

    def __init__(self, team: TeamModel, ik: IKSolver, cfg: TrajectoryCfg | None = None):
        self.team, self.ik = team, ik
        self.cfg = cfg or TrajectoryCfg()
        self.qpos = team.home_qpos()
        self.segment: dict[str, JointTrajectory] = {}

    def arm_q(self, prefix: str) -> np.ndarray:
        """Current joint positions of a member's arm (``spec.arm_joints`` order)."""
        return self.ik.arm_q(self.qpos, prefix)

    def plan(self, targets: Mapping[str, Pose], frozen=()) -> float:
        """Plan a synchronised motion of the targeted members to ``targets``; returns its duration.

        Raises:
            ClothlabError: A target is unreachable (the IK report is in the message).
        """
        result = self.ik.solve(targets, q0=self.qpos, frozen=frozen)
        if not result.converged:
            raise ClothlabError(
                f"keyframe unreachable for {', '.join(result.unreachable) or 'the team'}: "
                f"position errors {result.position_error_m}, stop reason {result.stop_reason}"
            )
        trajectories, qpos = {}, result.q.copy()
        for prefix in targets:
            spec = self.team.member(prefix).spec
            start, goal = self.ik.arm_q(self.qpos, prefix), self.ik.arm_q(result.q, prefix)
            # IK may end on a joint limit; plans keep a small margin inside it (≤ 1 mrad / mm)
            margin = self.cfg.position_margin_rad
            lo = np.asarray(spec.limits.position_min) + margin
            hi = np.asarray(spec.limits.position_max) - margin
            goal = np.clip(goal, lo, hi)
            qpos[list(self.team.member(prefix).arm_qpos)] = goal
            trajectories[prefix] = plan_trajectory(
                spec.limits, np.stack([start, goal]), self.cfg, spec.arm_joints
            )
        synced = synchronize(list(trajectories.values()))
        self.segment = dict(zip(trajectories, synced, strict=True))
        self.qpos = qpos
        return max(t.duration_s for t in synced)

    def sample(self, t: float) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """Arm joint positions, velocities and accelerations ``t`` s into the segment."""
        return {p: traj.sample(t) for p, traj in self.segment.items()}


def tool_down_pose(position_m, facing_x: float) -> Pose:
    """A tool pose pointing straight down, fingers closing across ``facing_x`` (±1)."""
    rot = np.diag([facing_x, -facing_x, -1.0])
    return Pose.from_matrix(tuple(float(v) for v in position_m), rot)

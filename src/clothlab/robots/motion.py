"""Cartesian keyframes for a team → IK → synchronised jerk-limited joint motions.

A :class:`TeamMotion` turns "both tool centre points to these poses" into joint trajectories:
mink IK on the team's MuJoCo model finds the joint goal (warm-started from where the arms are),
ruckig plans each arm's motion within its limits, and the arms are synchronised so that they start
and finish together. Unreachable keyframes are refused with the IK's report, never approximated.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from clothlab.errors import ClothlabError, ConfigError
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
            goal = self._clip(prefix, goal)  # IK may end on a joint limit (≤ 1 mrad / mm)
            qpos[list(self.team.member(prefix).arm_qpos)] = goal
            trajectories[prefix] = plan_trajectory(
                spec.limits, np.stack([start, goal]), self.cfg, spec.arm_joints
            )
        synced = synchronize(list(trajectories.values()))
        self.segment = dict(zip(trajectories, synced, strict=True))
        self.qpos = qpos
        return max(t.duration_s for t in synced)

    def plan_path(self, paths: Mapping[str, Sequence[Pose]], frozen=()) -> float:
        """Plan a synchronised Cartesian path: every member through its poses, in step.

        Dense IK: the team is solved at every waypoint in turn, each solve warm-started from the
        last, so the joints follow the Cartesian path (a line sampled finely, an arc); ruckig
        then times one jerk-limited trajectory through the joint waypoints. All members' paths
        must have the same number of poses (the k-th poses are reached together).

        Raises:
            ConfigError: Paths of different lengths, or an empty path.
            ClothlabError: A waypoint is unreachable (which one, and the IK report).
        """
        lengths = {len(p) for p in paths.values()}
        if len(lengths) != 1 or 0 in lengths:
            raise ConfigError(f"paths need the same, non-zero number of poses, got {lengths}")
        q, joint_wps = self.qpos.copy(), {p: [self.ik.arm_q(self.qpos, p)] for p in paths}
        for k in range(lengths.pop()):
            result = self.ik.solve({p: path[k] for p, path in paths.items()}, q0=q, frozen=frozen)
            if not result.converged:
                who = ", ".join(result.unreachable) or "the team"
                raise ClothlabError(
                    f"path waypoint {k} unreachable for {who}: "
                    f"position errors {result.position_error_m}, "
                    f"stop reason {result.stop_reason}"
                )
            q = result.q.copy()
            for p in paths:
                joint_wps[p].append(self._clip(p, self.ik.arm_q(q, p)))
        trajectories = {}
        for p, wps in joint_wps.items():
            spec = self.team.member(p).spec
            q[list(self.team.member(p).arm_qpos)] = wps[-1]
            trajectories[p] = plan_trajectory(spec.limits, np.stack(wps), self.cfg, spec.arm_joints)
        synced = synchronize(list(trajectories.values()))
        self.segment = dict(zip(trajectories, synced, strict=True))
        self.qpos = q
        return max(t.duration_s for t in synced)

    def _clip(self, prefix: str, q: np.ndarray) -> np.ndarray:
        """Joint positions kept a small margin inside the limits (IK may end on one)."""
        spec, margin = self.team.member(prefix).spec, self.cfg.position_margin_rad
        lo = np.asarray(spec.limits.position_min) + margin
        return np.clip(q, lo, np.asarray(spec.limits.position_max) - margin)

    def sample(self, t: float) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
        """Arm joint positions, velocities and accelerations ``t`` s into the segment."""
        return {p: traj.sample(t) for p, traj in self.segment.items()}


def tool_down_pose(position_m, facing_x: float) -> Pose:
    """A tool pose pointing straight down, fingers closing across ``facing_x`` (±1)."""
    rot = np.diag([facing_x, -facing_x, -1.0])
    return Pose.from_matrix(tuple(float(v) for v in position_m), rot)


def grasp_pose(team: TeamModel, prefix: str, position_m):
    """The pose a member's tool takes to pinch cloth at ``position_m``.

    A Panda points its tool straight down with the fingers closing across world y (they pinch
    cloth lying flat or hanging in an x–z plane); TIAGo's hand gets a position-only target.
    """
    member = team.member(prefix)
    if member.spec.name.startswith("panda"):
        return tool_down_pose(position_m, 1.0 if member.cfg.base_yaw_rad == 0.0 else -1.0)
    return Pose(tuple(float(v) for v in position_m), None)

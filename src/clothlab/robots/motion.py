"""Cartesian keyframes for a team → IK → synchronised jerk-limited joint motions.

A :class:`TeamMotion` turns "both tool centre points to these poses" into joint trajectories:
mink IK on the team's MuJoCo model finds the joint goal (warm-started from where the arms are),
ruckig plans each arm's motion within its limits, and the arms are synchronised so that they start
and finish together. Unreachable keyframes are refused with the IK's report, never approximated.

Mobile bases move only when driven (:meth:`TeamMotion.plan_drive`: differential-drive
trajectories, the arms holding their joints); the arm keyframes and paths solve with the bases
held, because the world executes exactly the joint motions planned here.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from clothlab.errors import ClothlabError, ConfigError, UnreachableError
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
        self.base_segment: dict[str, np.ndarray] = {}  # member → (T, 3) base poses per period

    @property
    def held_bases(self) -> tuple[str, ...]:
        """The ``"<prefix>/base"`` keys of the mobile members (held in every arm motion)."""
        return tuple(f"{p}/base" for p, m in self.team.members.items() if m.base_qpos)

    def base_pose(self, prefix: str) -> np.ndarray:
        """A mobile member's base pose relative to its mount (x [m], y [m], yaw [rad])."""
        member = self.team.member(prefix)
        if not member.base_qpos:
            raise ConfigError(f"{prefix!r} has a fixed base")
        return self.qpos[list(member.base_qpos)].copy()

    def base_world_pose(self, prefix: str) -> tuple[float, float, float]:
        """A mobile member's base in the world: x [m], y [m], heading [rad]."""
        x, y, yaw = self.base_pose(prefix)
        cfg = self.team.member(prefix).cfg
        c, s = np.cos(cfg.base_yaw_rad), np.sin(cfg.base_yaw_rad)
        mx, my = cfg.base_xyz_m[:2]
        return (float(mx + c * x - s * y), float(my + s * x + c * y), float(cfg.base_yaw_rad + yaw))

    def base_goal(self, prefix: str, xy_m, heading_rad: float) -> tuple[float, float, float]:
        """A goal for :meth:`plan_drive`: world ``xy_m`` and heading, relative to the mount.

        The inverse of :meth:`base_world_pose`.
        """
        cfg = self.team.member(prefix).cfg
        c, s = np.cos(cfg.base_yaw_rad), np.sin(cfg.base_yaw_rad)
        dx, dy = xy_m[0] - cfg.base_xyz_m[0], xy_m[1] - cfg.base_xyz_m[1]
        return (float(c * dx + s * dy), float(-s * dx + c * dy), heading_rad - cfg.base_yaw_rad)

    def arm_q(self, prefix: str) -> np.ndarray:
        """Current joint positions of a member's arm (``spec.arm_joints`` order)."""
        return self.ik.arm_q(self.qpos, prefix)

    def reachable(self, targets: Mapping[str, Pose], frozen=()) -> bool:
        """Whether one IK solve from the current joints reaches ``targets`` (nothing moves).

        The test :meth:`plan` makes before it plans, so a True here is a keyframe :meth:`plan`
        accepts from the same joints.
        """
        return self._solve(targets, frozen).converged

    def _solve(self, targets: Mapping[str, Pose], frozen=()):
        """One IK solve from the current joints, the mobile bases held."""
        return self.ik.solve(targets, q0=self.qpos, frozen={*frozen, *self.held_bases})

    def plan(self, targets: Mapping[str, Pose], frozen=()) -> float:
        """Plan a synchronised motion of the targeted members to ``targets``; returns its duration.

        Raises:
            UnreachableError: A target is unreachable (the IK report is in the message).
        """
        result = self._solve(targets, frozen)
        if not result.converged:
            raise UnreachableError(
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
        self.segment, self.base_segment = dict(zip(trajectories, synced, strict=True)), {}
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
            UnreachableError: A waypoint is unreachable (which one, and the IK report).
        """
        lengths = {len(p) for p in paths.values()}
        if len(lengths) != 1 or 0 in lengths:
            raise ConfigError(f"paths need the same, non-zero number of poses, got {lengths}")
        q, joint_wps = self.qpos.copy(), {p: [self.ik.arm_q(self.qpos, p)] for p in paths}
        frozen = {*frozen, *self.held_bases}
        for k in range(lengths.pop()):
            result = self.ik.solve({p: path[k] for p, path in paths.items()}, q0=q, frozen=frozen)
            if not result.converged:
                who = ", ".join(result.unreachable) or "the team"
                raise UnreachableError(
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
        self.segment, self.base_segment = dict(zip(trajectories, synced, strict=True)), {}
        self.qpos = q
        return max(t.duration_s for t in synced)

    def plan_drive(
        self,
        goals: Mapping[str, Sequence[float]],
        hold: Sequence[str] = (),
        hold_sample_s: float = 0.05,
        **limits,
    ) -> float:
        """Plan the mobile members' bases to ``goals``, in step; returns the duration [s].

        Each base turns towards its goal, drives straight and turns to the goal heading
        (:func:`~clothlab.robots.base_motion.plan_base_trajectory`, jerk-limited); a base that
        arrives early waits. The arms hold their joints, so what they carry moves with the base —
        except the members in ``hold``: their tool centre points keep their world position while
        the base moves under them (whole-body motion: the arm's IK is solved with the base at its
        planned pose every ``hold_sample_s``, and a clamped cubic spline through those solutions
        times the arm). A base turning in place under a hand that reaches sideways is how a
        differential-drive robot changes heading while it holds cloth still.

        Args:
            goals: Member → goal base pose relative to its mount (x [m], y [m], yaw [rad]).
            hold: Driven members whose hands stay where they are.
            hold_sample_s: Period of the whole-body IK samples [s].
            **limits: Speed, acceleration and jerk limits of ``plan_base_trajectory``.

        Raises:
            ConfigError: A member with a fixed base, no goals, or a held member not driven.
            ClothlabError: A held hand cannot stay (out of reach, or the arm would have to move
                faster than its joint velocity limits: drive slower).
        """
        from clothlab.robots.base_motion import plan_base_trajectory

        if not goals:
            raise ConfigError("plan_drive needs at least one goal")
        if set(hold) - set(goals):
            raise ConfigError(f"held members must be driven: {sorted(set(hold) - set(goals))}")
        dt, states = self.cfg.control_dt_s, {}
        for p, goal in goals.items():
            states[p] = plan_base_trajectory(self.base_pose(p), goal, dt_s=dt, **limits)
        n = max(len(s) for s in states.values())
        for p, s in states.items():
            states[p] = np.concatenate([s, np.repeat(s[-1:], n - len(s), axis=0)])
        arms = {p: self._hold_hand(p, states[p], hold_sample_s) for p in hold}
        for p in goals:
            self.qpos[list(self.team.member(p).base_qpos)] = states[p][-1]
        for p, traj in arms.items():
            self.qpos[list(self.team.member(p).arm_qpos)] = traj.position[-1]
        self.segment, self.base_segment = arms, states
        return (n - 1) * dt

    def tool_position(self, prefix: str) -> np.ndarray:
        """A member's tool centre point in the world for the planned joints [m]."""
        import mujoco

        data = self.team.data
        data.qpos[:] = self.qpos
        mujoco.mj_kinematics(self.team.model, data)
        return data.site_xpos[self.team.model.site(self.team.member(prefix).ee_site).id].copy()

    def _hold_hand(self, prefix: str, bases: np.ndarray, sample_s: float) -> JointTrajectory:
        """The arm motion that keeps ``prefix``'s hand still while its base follows ``bases``."""
        from scipy.interpolate import CubicSpline

        dt, member = self.cfg.control_dt_s, self.team.member(prefix)
        target = Pose(tuple(float(v) for v in self.tool_position(prefix)), None)
        step = max(1, round(sample_s / dt))
        idx = np.unique(np.r_[np.arange(0, len(bases), step), len(bases) - 1])
        q, arm = self.qpos.copy(), [self.arm_q(prefix)]
        for k in idx[1:]:
            q[list(member.base_qpos)] = bases[k]
            result = self.ik.solve({prefix: target}, q0=q, frozen=self.held_bases, stay=True)
            if not result.converged:
                raise ClothlabError(
                    f"{prefix}: the hand cannot stay at {target.position_m} while the base "
                    f"drives (at {k * dt:.2f} s: position error "
                    f"{result.position_error_m[prefix]:.3f} m)"
                )
            q = result.q.copy()
            arm.append(self._clip(prefix, self.ik.arm_q(q, prefix)))
        t = np.arange(len(bases)) * dt
        spline = CubicSpline(idx * dt, np.stack(arm), bc_type="clamped")
        vel = spline(t, 1)
        v_max = np.asarray(member.spec.limits.velocity)
        if (np.abs(vel) > v_max).any():
            worst = int(np.argmax((np.abs(vel) / v_max).max(axis=0)))
            raise ClothlabError(
                f"{prefix}: holding the hand still needs joint {member.spec.arm_joints[worst]} "
                f"faster than its limit ({np.abs(vel[:, worst]).max():.2f} > "
                f"{v_max[worst]:.2f}); drive slower"
            )
        acc = spline(t, 2)
        return JointTrajectory(
            time_s=t, position=spline(t), velocity=vel, acceleration=acc,
            jerk=np.zeros_like(acc), duration_s=float(t[-1]), joint_names=member.spec.arm_joints,
        )  # fmt: skip

    def sample_bases(self, t: float) -> dict[str, np.ndarray]:
        """The driven bases' poses ``t`` s into the segment (relative to their mounts)."""
        out = {}
        for p, s in self.base_segment.items():
            k = min(max(round(t / self.cfg.control_dt_s), 0), len(s) - 1)
            out[p] = s[k]
        return out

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


def leaning_down_pose(position_m, inward, tilt: float) -> Pose:
    """A tool pose pointing down and leaning ``tilt`` [rad] towards the horizontal ``inward``.

    The wrist sits outwards of the tool centre point and the fingers close across ``inward``:
    two Pandas facing the same way hold a collar between them so, their hands' bodies kept
    apart and off what lies between the hands (the dressing head).
    """
    up = np.array([0.0, 0.0, 1.0])
    inward = np.asarray(inward, dtype=float)
    inward = inward / np.linalg.norm(inward)
    approach = np.sin(tilt) * inward - np.cos(tilt) * up
    closing = np.cross(up, inward)
    rot = np.column_stack([np.cross(closing, approach), closing, approach])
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

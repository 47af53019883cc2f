"""Inverse kinematics of a robot team with mink (differential IK on the team's MuJoCo model).

One :class:`IKSolver` per :class:`~clothlab.robots.mjcf.TeamModel`: a frame task per target on
the members' tool-centre-point sites, a posture task towards home, and as hard limits the joint
ranges, the joint velocity limits and collision avoidance between the members' forearms and
hands and between the arms and the table. A target that is not reached within tolerance is
reported in :attr:`IKResult.unreachable`, never silently approximated.
"""

from __future__ import annotations

import functools
import time
from collections.abc import Collection, Mapping
from dataclasses import dataclass, field

import numpy as np

from clothlab.errors import ClothlabError, ConfigError
from clothlab.robots.mjcf import BASE_JOINTS, TeamModel

_SOLVER = "daqp"  # the only QP solver installed with mink here


@dataclass(frozen=True)
class Pose:
    """A target pose of a frame in the world frame."""

    position_m: tuple[float, float, float]
    """Position [m]."""
    quat_wxyz: tuple[float, float, float, float] | None = (1.0, 0.0, 0.0, 0.0)
    """Orientation as a unit quaternion, scalar first (w, x, y, z — MuJoCo's order);
    ``None`` for a position-only target."""

    def __post_init__(self) -> None:
        if len(self.position_m) != 3 or not np.all(np.isfinite(self.position_m)):
            raise ConfigError(f"pose position must be 3 finite numbers, got {self.position_m}")
        if self.quat_wxyz is not None:
            quat = np.asarray(self.quat_wxyz, dtype=float)
            if quat.shape != (4,) or not 0.5 < np.linalg.norm(quat) < 2.0:
                raise ConfigError(f"pose quat_wxyz must be a unit (w, x, y, z), got {quat}")
            object.__setattr__(
                self, "quat_wxyz", tuple(float(v) for v in quat / np.linalg.norm(quat))
            )

    @classmethod
    def from_matrix(cls, position_m: tuple[float, float, float], rotation: np.ndarray) -> Pose:
        """A pose from a position [m] and a 3 × 3 rotation matrix (frame axes as columns)."""
        import mujoco

        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, np.asarray(rotation, dtype=float).reshape(9))
        return cls(tuple(float(v) for v in position_m), tuple(float(v) for v in quat))


@dataclass(frozen=True)
class IKCfg:
    """Settings of the differential IK."""

    position_tolerance_m: float = 1e-3
    """A target counts as reached within this position error [m]."""
    orientation_tolerance_rad: float = 0.01
    """... and this orientation error [rad]."""
    max_iterations: int = 400
    """Iterations before giving up [-]."""
    dt_s: float = 0.05
    """Integration step of one iteration [s]; with the velocity limits it bounds each step."""
    damping: float = 1e-3
    """Levenberg–Marquardt damping of the QP on every dof [-]."""
    frame_lm_damping: float = 0.01
    """Levenberg–Marquardt damping of the frame tasks, scaled by their squared error [-]. mink
    adds it to every dof, so a large value lets one far target stall the other members."""
    position_cost: float = 1.0
    """Weight of the position error of a frame task [1/m]."""
    orientation_cost: float = 1.0
    """Weight of the orientation error of a frame task [1/rad]."""
    posture_cost: float = 1e-2
    """Weight pulling the arms to home (bases to their start) [1/rad]; dropped once stalled."""
    collision_avoidance: bool = True
    """Keep members apart and arms off the obstacles (the table)."""
    collision_min_distance_m: float = 0.025
    """Smallest distance kept between the hands/forearms of different members [m]."""
    obstacle_min_distance_m: float = 0.005
    """Smallest distance kept between forearms (not grippers) or bases and obstacles [m]."""
    collision_detection_distance_m: float = 0.1
    """Distance at which a collision pair starts to constrain the motion [m]."""
    velocity_limits: bool = True
    """Bound each step by the joint velocity limits of the specs times ``dt_s``."""
    base_speed_m_s: float = 1.0
    """Velocity limit of the planar base's x and y joints [m/s]."""
    base_yaw_rate_rad_s: float = 1.0
    """Velocity limit of the planar base's yaw joint [rad/s]."""
    clearance_buffer_m: float = 0.005
    """Extra distance the QP aims to keep beyond each minimum, so that steps sliding along a
    contact (closer to second order) stay above the minimum [m]."""
    collision_gain: float = 0.85
    """Fraction of the distance above the minimum a pair may close in one step (0, 1] [-]."""
    patience: int = 20
    """Iterations without progress (see ``progress_ratio``) that count as stalled [-]."""
    progress_ratio: float = 0.99
    """Progress: an unreached target's error, in tolerances, drops below this ratio of its best
    so far [-]."""

    def __post_init__(self) -> None:
        positive = ("position_tolerance_m", "orientation_tolerance_rad", "dt_s", "collision_gain")
        for name in positive:
            if getattr(self, name) <= 0:
                raise ConfigError(f"IKCfg.{name} must be > 0, got {getattr(self, name)}")
        if self.max_iterations < 1 or self.patience < 1:
            raise ConfigError("IKCfg.max_iterations and IKCfg.patience must be >= 1")
        if self.collision_gain > 1 or not 0 < self.progress_ratio < 1:
            raise ConfigError("IKCfg.collision_gain must be in (0, 1], progress_ratio in (0, 1)")


@dataclass(frozen=True)
class IKResult:
    """The outcome of one IK solve."""

    q: np.ndarray
    """Full qpos of the team model."""
    position_error_m: dict[str, float]
    """Per target: distance of the frame from its target position [m]."""
    orientation_error_rad: dict[str, float]
    """Per target: rotation angle between the frame and its target (0 if position-only) [rad]."""
    converged: bool
    """Every target reached within tolerance."""
    unreachable: list[str]
    """Targets not reached within tolerance."""
    iterations: int
    """Iterations run [-]."""
    wall_time_s: float
    """Wall-clock time of the solve [s]."""
    stop_reason: str = "converged"
    """Why the iterations stopped: ``converged``, ``max_iterations`` or ``no_progress`` (no
    unreached target got closer for ``patience`` iterations, with and then without posture)."""
    clipped_joints: tuple[str, ...] = field(default=())
    """Joints whose start value lay outside the limits and was clipped."""


class IKSolver:
    """Differential IK for the robots of one team model.

    Args:
        team_model: The team (see :func:`clothlab.robots.mjcf.build_team_model`).
        cfg: Settings.
    """

    def __init__(self, team_model: TeamModel, cfg: IKCfg | None = None):
        import mink

        self.team = team_model
        self.cfg = cfg or IKCfg()
        model = team_model.model
        self._configuration = mink.Configuration(model)
        self._posture = mink.PostureTask(model, cost=self.cfg.posture_cost)
        self._clearance_limits: list = []
        self._limits = [mink.ConfigurationLimit(model), *self._extra_limits()]
        self._lo, self._hi, self._limited = _joint_ranges(model)
        self._iteration_times: list[float] = []

    def _extra_limits(self) -> list:
        import mink

        cfg, model, limits = self.cfg, self.team.model, []
        if cfg.velocity_limits:
            limits.append(mink.VelocityLimit(model, self._velocities()))
        if cfg.collision_avoidance:
            for pairs, distance in (
                (self._member_pairs(), cfg.collision_min_distance_m),
                (self._obstacle_pairs(), cfg.obstacle_min_distance_m),
            ):
                if pairs:
                    limit = _clearance_limit_class()(
                        model,
                        pairs,
                        gain=cfg.collision_gain,
                        minimum_distance_from_collisions=distance + cfg.clearance_buffer_m,
                        collision_detection_distance=cfg.collision_detection_distance_m,
                    )
                    limits.append(limit)
                    self._clearance_limits.append(limit)
        return limits

    def _velocities(self) -> dict[str, float]:
        out: dict[str, float] = {}
        for m in self.team.members.values():
            for name, v in zip(m.spec.arm_joints, m.spec.limits.velocity, strict=True):
                out[f"{m.prefix}/{name}"] = v
            if m.base_qpos:
                rates = (self.cfg.base_speed_m_s,) * 2 + (self.cfg.base_yaw_rate_rad_s,)
                out.update({f"{m.prefix}/{j}": r for j, r in zip(BASE_JOINTS, rates, strict=True)})
        return out

    def _member_pairs(self) -> list[tuple[list[int], list[int]]]:
        ms = list(self.team.members.values())
        pairs = []
        for i, a in enumerate(ms):
            for b in ms[i + 1 :]:
                pairs.append((list(a.hand_geoms), list(b.hand_geoms + b.body_geoms)))
                pairs.append((list(a.body_geoms), list(b.hand_geoms)))
        return [p for p in pairs if p[0] and p[1]]

    def _obstacle_pairs(self) -> list[tuple[list[int], list[int]]]:
        obstacles = list(self.team.obstacle_geoms)
        pairs = []
        for m in self.team.members.values():
            forearm = [g for g in m.hand_geoms if g not in m.gripper_geoms]
            pairs.append((forearm, list(m.body_geoms)))  # self: arm vs own base and torso
            pairs.append((forearm, obstacles))
            if m.base_qpos:
                pairs.append((list(m.body_geoms), obstacles))
        return [p for p in pairs if p[0] and p[1]]

    @property
    def iteration_times_s(self) -> list[float]:
        """Wall-clock time of each iteration of the last solve [s]."""
        return list(self._iteration_times)

    def solve(
        self,
        targets: Mapping[str, Pose],
        q0: np.ndarray | None = None,
        frozen: Collection[str] = (),
        stay: bool = False,
    ) -> IKResult:
        """Move the targeted frames to their target poses.

        Args:
            targets: Target pose per member prefix (its tool centre point, ``"left"``) or per site
                name (``"left/panda_hand"``). Members without a target keep their joints.
            q0: Start qpos (default: every arm at home); values outside the limits are clipped.
            frozen: Member prefixes whose joints are held (``"left"``), or ``"<prefix>/base"`` to
                hold only a mobile member's base (arm-only IK). Grippers are always held.
            stay: Pull the arms towards ``q0`` rather than home (the smallest motion: for
                dense solves along a path).

        Returns:
            The result; check :attr:`IKResult.converged` and :attr:`IKResult.unreachable`.
        """
        import mink

        start = time.perf_counter()
        sites = self._resolve_targets(targets)
        q, clipped = self.clip(self.team.home_qpos() if q0 is None else q0)
        self._configuration.update(q)
        tasks = [self._frame_task(site, pose) for site, pose in sites.values()]
        self._posture.set_target(q.copy() if stay else self._posture_target(q))
        frozen_dofs = self._frozen_dofs(set(frozen), {k.split("/")[0] for k in sites})
        constraints = [mink.DofFreezingTask(self.team.model, frozen_dofs)] if frozen_dofs else []
        for limit in self._clearance_limits:
            limit.frozen_dofs = frozen_dofs
        iterations, reason = self._iterate(sites, tasks, constraints)
        errors = self._errors(sites)
        unreachable = self._unreached(errors)
        return IKResult(
            q=self._configuration.q.copy(),
            position_error_m={k: e[0] for k, e in errors.items()},
            orientation_error_rad={k: e[1] for k, e in errors.items()},
            converged=not unreachable,
            unreachable=unreachable,
            iterations=iterations,
            wall_time_s=time.perf_counter() - start,
            stop_reason=reason,
            clipped_joints=clipped,
        )

    def _iterate(self, sites, tasks: list, constraints: list) -> tuple[int, str]:
        """Step until every target is reached or progress stops; (iterations, stop reason)."""
        cfg, conf = self.cfg, self._configuration
        posture_on, progress = cfg.posture_cost > 0, _Progress(cfg)
        self._iteration_times = []
        errors = self._errors(sites)
        for iteration in range(cfg.max_iterations):
            if not self._unreached(errors):
                return iteration, "converged"
            tick = time.perf_counter()
            v = self._velocity([*tasks, self._posture] if posture_on else tasks, constraints)
            conf.integrate_inplace(v, cfg.dt_s)
            self._iteration_times.append(time.perf_counter() - tick)
            errors = self._errors(sites)
            if progress.stalled(self._scores(errors)):
                if not posture_on:  # first let go of the posture, then stop
                    return iteration + 1, "no_progress"
                posture_on, progress = False, _Progress(cfg)
        return cfg.max_iterations, "max_iterations" if self._unreached(errors) else "converged"

    def _velocity(self, tasks: list, constraints: list) -> np.ndarray:
        """One QP solve; if pushing every pair back out of its buffer is infeasible, only hold."""
        import mink

        cfg, conf = self.cfg, self._configuration
        for restoring in (True, False):
            for limit in self._clearance_limits:
                limit.restoring = restoring
            try:
                return mink.solve_ik(
                    conf, tasks, cfg.dt_s, _SOLVER,
                    damping=cfg.damping, limits=self._limits, constraints=constraints,
                )  # fmt: skip
            except mink.NoSolutionFound as error:
                if not restoring:
                    raise ClothlabError(
                        "IK step infeasible (the QP of joint, velocity and collision limits has "
                        "no solution); check that the start configuration is valid"
                    ) from error
        raise AssertionError("not reached")

    def clip(self, q: np.ndarray) -> tuple[np.ndarray, tuple[str, ...]]:
        """``q`` clipped into the joint limits, and the names of the joints that were outside."""
        q = np.array(q, dtype=float)
        model = self.team.model
        if q.shape != (model.nq,):
            raise ConfigError(f"q0 must have shape ({model.nq},), got {q.shape}")
        clipped = np.clip(q, self._lo, self._hi)
        moved = np.flatnonzero(np.abs(clipped - q) > 0)
        qpos_joint = {int(model.jnt_qposadr[j]): j for j in self._limited}
        return clipped, tuple(model.joint(qpos_joint[int(i)]).name for i in moved)

    def arm_q(self, q: np.ndarray, prefix: str) -> np.ndarray:
        """The member's ``spec.arm_joints`` values out of a full qpos."""
        return np.asarray(q)[list(self.team.member(prefix).arm_qpos)]

    def _resolve_targets(self, targets: Mapping[str, Pose]) -> dict[str, tuple[int, Pose]]:
        model, out = self.team.model, {}
        for key, pose in targets.items():
            name = self.team.members[key].ee_site if key in self.team.members else key
            site = model.site(name).id if _has_site(model, name) else -1
            if site < 0:
                sites = [model.site(i).name for i in range(model.nsite)]
                raise ConfigError(
                    f"unknown IK target {key!r}; use a member prefix "
                    f"({', '.join(self.team.members)}) or a site: {', '.join(sites)}"
                )
            out[key] = (site, pose)
        return out

    def _frame_task(self, site: int, pose: Pose):
        import mink

        cfg = self.cfg
        orientation_cost = 0.0 if pose.quat_wxyz is None else cfg.orientation_cost
        task = mink.FrameTask(
            site, "site", cfg.position_cost, orientation_cost, lm_damping=cfg.frame_lm_damping
        )
        quat = pose.quat_wxyz or (1.0, 0.0, 0.0, 0.0)
        task.set_target(mink.SE3(np.array([*quat, *pose.position_m])))
        return task

    def _posture_target(self, q: np.ndarray) -> np.ndarray:
        """Home for the arms; the start values for the bases and grippers."""
        target = q.copy()
        for m in self.team.members.values():
            target[list(m.arm_qpos)] = m.spec.home
        return target

    def _frozen_dofs(self, frozen: set[str], targeted: set[str]) -> list[int]:
        members, dofs = self.team.members, set()
        valid = [*members, *(f"{p}/base" for p, m in members.items() if m.base_qpos)]
        unknown = frozen - set(valid)
        if unknown:
            raise ConfigError(f"cannot freeze {sorted(unknown)}; choose from: {', '.join(valid)}")
        for prefix, m in members.items():
            dofs.update(m.finger_dof)
            if prefix in frozen or prefix not in targeted:
                dofs.update(m.arm_dof + m.base_dof)
            elif f"{prefix}/base" in frozen:
                dofs.update(m.base_dof)
        return sorted(dofs)

    def _errors(self, sites: dict[str, tuple[int, Pose]]) -> dict[str, tuple[float, float]]:
        data, out = self._configuration.data, {}
        for key, (site, pose) in sites.items():
            dp = float(np.linalg.norm(data.site_xpos[site] - pose.position_m))
            da = 0.0 if pose.quat_wxyz is None else _angle(data.site_xmat[site], pose.quat_wxyz)
            out[key] = (dp, da)
        return out

    def _scores(self, errors: dict[str, tuple[float, float]]) -> dict[str, float]:
        """Per unreached target, its error in units of the tolerance [-]."""
        cfg, unreached = self.cfg, set(self._unreached(errors))
        return {
            k: max(dp / cfg.position_tolerance_m, da / cfg.orientation_tolerance_rad)
            for k, (dp, da) in errors.items()
            if k in unreached
        }

    def _unreached(self, errors: dict[str, tuple[float, float]]) -> list[str]:
        cfg = self.cfg
        return [
            k
            for k, (dp, da) in errors.items()
            if dp > cfg.position_tolerance_m or da > cfg.orientation_tolerance_rad
        ]


class _Progress:
    """Counts iterations in which no unreached target got closer to its best error."""

    def __init__(self, cfg: IKCfg):
        self.cfg, self.best, self.idle = cfg, {}, 0

    def stalled(self, scores: dict[str, float]) -> bool:
        improved = False
        for key, score in scores.items():
            if score < self.cfg.progress_ratio * self.best.get(key, np.inf):
                self.best[key], improved = score, True
        self.idle = 0 if improved else self.idle + 1
        return self.idle >= self.cfg.patience


@functools.cache
def _clearance_limit_class() -> type:
    """The collision avoidance of mink with a per-iteration bound and a restoring buffer.

    mink 1.3 bounds the approach of a pair per iteration by ``gain (d - d_min) / dt`` — with
    ``dt < 1`` that lets pairs close far more than ``d - d_min`` in one step — and only holds
    (never separates) a pair found inside ``d_min``. This limit bounds the approach by
    ``gain (d - d_min)`` and, while ``restoring`` is set, asks a pair inside ``d_min`` to move
    apart by ``gain (d_min - d)``. Pairs that only frozen dofs could move are skipped.
    """
    import mink
    import mujoco
    from mink.limits.collision_avoidance_limit import compute_contact_normal_jacobian
    from mink.limits.limit import Constraint

    class ClearanceLimit(mink.CollisionAvoidanceLimit):
        restoring = True
        frozen_dofs: list[int] = []  # noqa: RUF012 (set per solve)

        def compute_qp_inequalities(self, configuration, dt: float) -> Constraint:
            model, data, n = self.model, configuration.data, self.max_num_contacts
            G, h = np.zeros((n, model.nv)), np.full(n, np.inf)
            far = self.collision_detection_distance
            for i in self._broadphase_survivors(data):
                g1, g2 = self.geom_id_pairs[i]
                d = mujoco.mj_geomDistance(model, data, g1, g2, far, self._fromto)
                if d >= far - 1e-12:
                    continue
                row = compute_contact_normal_jacobian(
                    model, data, g1, g2, self._fromto, self._normal, self._jac1, self._jac2
                )
                row[self.frozen_dofs] = 0.0
                if not np.any(row):
                    continue
                bound = self.gain * (d - self.minimum_distance_from_collisions)
                h[i] = bound if self.restoring else max(bound, 0.0)
                G[i] = -row if d >= 0 else row
            return Constraint(G=G, h=h)

    return ClearanceLimit


def _has_site(model, name: str) -> bool:
    import mujoco

    return mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_SITE, name) >= 0


def _angle(xmat: np.ndarray, quat_wxyz: tuple[float, float, float, float]) -> float:
    """Rotation angle [rad] between a frame (row-major 3 × 3 matrix) and a target quaternion."""
    import mujoco

    quat, diff = np.zeros(4), np.zeros(4)
    mujoco.mju_mat2Quat(quat, xmat)
    mujoco.mju_negQuat(diff, np.asarray(quat_wxyz))
    mujoco.mju_mulQuat(diff, diff, quat)
    return float(2.0 * np.arctan2(np.linalg.norm(diff[1:]), abs(diff[0])))


def _joint_ranges(model) -> tuple[np.ndarray, np.ndarray, list[int]]:
    """Per qpos lower and upper limits (±inf where unlimited) and the limited joint ids."""
    import mujoco

    lo, hi = np.full(model.nq, -np.inf), np.full(model.nq, np.inf)
    limited = []
    scalar = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))
    for j in range(model.njnt):
        if model.jnt_limited[j] and int(model.jnt_type[j]) in scalar:
            lo[model.jnt_qposadr[j]], hi[model.jnt_qposadr[j]] = model.jnt_range[j]
            limited.append(j)
    return lo, hi, limited

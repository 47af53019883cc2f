"""Rigid-body dynamics of one robot with Pinocchio, and the wrench estimated from joint torques.

Gravity, inverse dynamics, Jacobians, and the end-effector wrench from joint torques (the Panda's
way of sensing force), directly or through a generalized-momentum observer.

Coordinates. Every public array follows :attr:`RobotSpec.arm_joints` (URDF names, mapped by name
onto Pinocchio's joint order). A ``planar`` base (TIAGo) puts three base coordinates first:
q = (x [m], y [m], yaw [rad], arm ...) with x, y, yaw in the world, and
v = (forward [m/s], left [m/s], yaw rate [rad/s], arm ...) with the base velocity in the *base*
frame (Pinocchio's ``JointModelPlanar``); accelerations and generalized forces on the base use the
same base-frame axes (forward force [N], left force [N], torque about z [N·m]). Both q and v then
have :attr:`RobotDynamics.nv` entries; yaw becomes (cos, sin) only inside Pinocchio.

Signs. The equations of motion are M(q) a + C(q, v) v + g(q) = τ + τ_ext, where τ are the
actuator torques at the joints and τ_ext = Jᵀ(q) [F; T] are the joint torques produced by an
external wrench: the force F [N] and torque T [N·m] exerted ON the robot at the frame origin,
in world axes. :meth:`RobotDynamics.wrench_from_torques` and :meth:`MomentumObserver.wrench`
return that (F, T): a cloth pulling the gripper down reads as a negative F_z.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from clothlab.errors import ConfigError, UnknownNameError
from clothlab.robots.assets import robots_dir
from clothlab.robots.spec import RobotSpec

#: Damping λ of the pseudo-inverse F = (J Jᵀ + λ² I)⁻¹ J τ_ext [m, for the linear rows]. Its
#: relative bias is about (λ / σ_min)², with σ_min the smallest singular value of J (≥ ~0.05 for
#: the Panda TCP away from singularities): negligible at 1e-6. Near a singularity, pass a larger
#: value (1e-2) to bound the amplification of torque noise.
WRENCH_DAMPING = 1e-6

_REFERENCES = {"world": pin.LOCAL_WORLD_ALIGNED, "local": pin.LOCAL}
_BASE_NAMES = ("base_x", "base_y", "base_yaw")
_EYE6 = np.eye(6)


def wrench_map(jac: np.ndarray, damping: float = WRENCH_DAMPING) -> np.ndarray:
    """The damped pseudo-inverse ``(J Jᵀ + λ² I)⁻¹ J`` (6, nv): ``[F; T] = W τ_ext``.

    One factorisation serves every ``τ_ext`` at the same configuration (the control ticks of a
    frame); :meth:`RobotDynamics.wrench_from_torques` applies it.
    """
    return np.linalg.solve(jac @ jac.T + damping**2 * _EYE6, jac)


def _load_reduced_model(spec: RobotSpec) -> pin.Model:
    """Load ``spec.urdf`` and lock every joint that is not an arm joint at zero (neutral)."""
    path = robots_dir() / spec.urdf
    if not path.is_file():
        raise ConfigError(f"{spec.name}: URDF {spec.urdf!r} not found under {path.parent}")
    if spec.base == "planar":
        full = pin.buildModelFromUrdf(str(path), pin.JointModelPlanar())
    else:
        full = pin.buildModelFromUrdf(str(path))
    names = list(full.names)
    for j in spec.arm_joints:
        if j not in names or full.joints[full.getJointId(j)].nq != 1:
            raise ConfigError(f"{spec.name}: {j} is not a revolute or prismatic joint of the URDF")
    keep = {"universe", "root_joint", *spec.arm_joints}
    lock = [full.getJointId(n) for n in names if n not in keep]
    return pin.buildReducedModel(full, lock, pin.neutral(full))


def _place_fixed_base(model: pin.Model, base_pose: tuple[Sequence[float], float]) -> None:
    """Move everything attached to the world by the base pose ((x, y, z) [m], yaw [rad])."""
    xyz, yaw = base_pose
    xyz = np.asarray(xyz, dtype=float)
    if xyz.shape != (3,) or not np.all(np.isfinite(xyz)) or not np.isfinite(yaw):
        raise ConfigError(f"base_pose must be ((x, y, z) [m], yaw [rad]), got {base_pose!r}")
    world_T_base = pin.SE3(pin.utils.rotate("z", float(yaw)), xyz)
    for j in range(1, model.njoints):
        if model.parents[j] == 0:
            model.jointPlacements[j] = world_T_base * model.jointPlacements[j]
    for i, frame in enumerate(model.frames):
        if frame.parentJoint == 0 and frame.name != "universe":
            frame.placement = world_T_base * frame.placement
            model.frames[i] = frame


class RobotDynamics:
    """Pinocchio model of one robot, reduced to its actuated joints.

    Joints outside ``spec.arm_joints`` (fingers, wheels, casters, head) are locked at zero; a
    ``planar`` base becomes a ``JointModelPlanar`` root, so that :attr:`nq` = :attr:`nv` + 1.
    See the module docstring for coordinates and signs. Not thread-safe (one shared
    ``pin.Data``).

    Args:
        spec: The robot.
        base_pose: Pose of a fixed base in the world: ((x, y, z) [m], yaw [rad]); ``None`` puts
            it at the origin. A planar base's pose is part of q instead.

    Raises:
        ConfigError: The URDF does not match the spec, or a base pose was given for a planar
            base.
    """

    def __init__(
        self, spec: RobotSpec, base_pose: tuple[Sequence[float], float] | None = None
    ) -> None:
        self.spec = spec
        self.planar = spec.base == "planar"
        self.model = _load_reduced_model(spec)
        if base_pose is not None:
            if self.planar:
                raise ConfigError(
                    f"{spec.name}: the planar base's pose is q[:3] (x, y, yaw); "
                    "pass base_pose only for a fixed base"
                )
            _place_fixed_base(self.model, base_pose)
        self.data = self.model.createData()
        self.nq: int = self.model.nq
        """Size of Pinocchio's configuration (cos/sin of the base yaw) [-]."""
        self.nv: int = self.model.nv
        """Number of degrees of freedom; the size of every public q, v, a and τ [-]."""
        self.joint_names: tuple[str, ...] = spec.arm_joints
        self.coordinate_names: tuple[str, ...] = (
            _BASE_NAMES if self.planar else ()
        ) + spec.arm_joints
        ids = [self.model.getJointId(j) for j in spec.arm_joints]
        self._arm_q = np.array([self.model.joints[i].idx_q for i in ids], dtype=int)
        arm_v = [self.model.joints[i].idx_v for i in ids]
        base_v = list(range(3)) if self.planar else []
        self._perm = np.array(base_v + arm_v, dtype=int)  # public index -> Pinocchio v index
        self._same_order = bool(np.array_equal(self._perm, np.arange(self.nv)))
        self._lower = np.tril_indices(self.nv, -1)
        self._q_neutral = pin.neutral(self.model)

    def _vector(self, x: np.ndarray, name: str) -> np.ndarray:
        x = np.asarray(x, dtype=float)
        if x.shape != (self.nv,):
            raise ConfigError(
                f"{self.spec.name}: {name} must have {self.nv} entries "
                f"({', '.join(self.coordinate_names)}), got shape {x.shape}"
            )
        return x

    def _pin_q(self, q: np.ndarray) -> np.ndarray:
        q = self._vector(q, "q")
        q_pin = self._q_neutral.copy()
        if self.planar:
            q_pin[:4] = q[0], q[1], np.cos(q[2]), np.sin(q[2])
        q_pin[self._arm_q] = q[len(self._perm) - len(self._arm_q) :]
        return q_pin

    def _pin_v(self, v: np.ndarray, name: str) -> np.ndarray:
        v_pin = np.empty(self.nv)
        v_pin[self._perm] = self._vector(v, name)
        return v_pin

    def _pub(self, x: np.ndarray) -> np.ndarray:
        return x.copy() if self._same_order else x[..., self._perm]

    def _pub_square(self, m: np.ndarray) -> np.ndarray:
        return m.copy() if self._same_order else m[np.ix_(self._perm, self._perm)]

    def frame_id(self, frame: str | None = None) -> int:
        """Pinocchio index of a frame (URDF link name; ``None``: ``spec.ee_frame``)."""
        name = self.spec.ee_frame if frame is None else frame
        if not self.model.existFrame(name):
            choices = [f.name for f in self.model.frames if f.type == pin.FrameType.BODY]
            raise UnknownNameError(f"frame of robot {self.spec.name!r}", name, choices)
        return self.model.getFrameId(name)

    def fk(self, q: np.ndarray, frame: str | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Pose of a frame in the world.

        Args:
            q: Configuration (:attr:`coordinate_names`) [rad, m].
            frame: URDF link name; ``None`` for the TCP (``spec.ee_frame``).

        Returns:
            The frame origin (3,) [m] and its rotation matrix (3, 3) (frame axes in world axes).
        """
        fid = self.frame_id(frame)
        pin.framesForwardKinematics(self.model, self.data, self._pin_q(q))
        pose = self.data.oMf[fid]
        return pose.translation.copy(), pose.rotation.copy()

    def gravity(self, q: np.ndarray) -> np.ndarray:
        """Generalized gravity g(q) (nv,) [N·m, N]: the torques that hold the robot still."""
        g = pin.computeGeneralizedGravity(self.model, self.data, self._pin_q(q))
        return self._pub(g)

    def inverse_dynamics(self, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Torques τ = M(q) a + C(q, v) v + g(q) (RNEA) (nv,) [N·m, N] for q [rad, m], v, a."""
        tau = pin.rnea(
            self.model, self.data, self._pin_q(q), self._pin_v(v, "v"), self._pin_v(a, "a")
        )
        return self._pub(tau)

    def mass_matrix(self, q: np.ndarray) -> np.ndarray:
        """Joint-space inertia M(q) (nv, nv), full and symmetric [kg·m², kg]."""
        m = pin.crba(self.model, self.data, self._pin_q(q))  # upper triangle only
        m[self._lower] = m.T[self._lower]
        return self._pub_square(m)

    def coriolis(self, q: np.ndarray, v: np.ndarray) -> np.ndarray:
        """Coriolis matrix C(q, v) (nv, nv) [N·m·s]; Ṁ = C + Cᵀ (Pinocchio's factorization)."""
        c = pin.computeCoriolisMatrix(self.model, self.data, self._pin_q(q), self._pin_v(v, "v"))
        return self._pub_square(c)

    def jacobian(
        self, q: np.ndarray, frame: str | None = None, reference: str = "world"
    ) -> np.ndarray:
        """Frame Jacobian (6, nv), linear rows first.

        Args:
            q: Configuration [rad, m].
            frame: URDF link name; ``None`` for the TCP.
            reference: ``world`` (velocity of the frame origin in world axes,
                ``LOCAL_WORLD_ALIGNED``) or ``local`` (in the frame's own axes).

        Returns:
            J with [linear velocity [m/s]; angular velocity [rad/s]] = J v.
        """
        if reference not in _REFERENCES:
            raise UnknownNameError("Jacobian reference", reference, _REFERENCES)
        fid = self.frame_id(frame)
        jac = pin.computeFrameJacobian(
            self.model, self.data, self._pin_q(q), fid, _REFERENCES[reference]
        )
        return self._pub(jac)

    def wrench_from_torques(
        self,
        q: np.ndarray,
        tau_ext: np.ndarray,
        frame: str | None = None,
        damping: float = WRENCH_DAMPING,
    ) -> tuple[np.ndarray, np.ndarray]:
        """The wrench at a frame that explains external joint torques: [F; T] = pinv(Jᵀ) τ_ext.

        Uses the damped pseudo-inverse (J Jᵀ + λ² I)⁻¹ J with λ = ``damping`` and the world-
        aligned Jacobian, so τ_ext = Jᵀ [F; T] is inverted in the least-squares sense.

        Args:
            q: Configuration [rad, m].
            tau_ext: External joint torques (nv,) [N·m, N], e.g. :meth:`external_torques`.
            frame: URDF link name where the wrench acts; ``None`` for the TCP.
            damping: λ [m]; see :data:`WRENCH_DAMPING`.

        Returns:
            Force (3,) [N] and torque about the frame origin (3,) [N·m] exerted ON the robot,
            in world axes.
        """
        wrench = wrench_map(self.jacobian(q, frame), damping) @ self._vector(tau_ext, "tau_ext")
        return wrench[:3], wrench[3:]

    def external_torques(
        self, q: np.ndarray, v: np.ndarray, a: np.ndarray, tau_measured: np.ndarray
    ) -> np.ndarray:
        """Static (ideal-model) estimate τ_ext = RNEA(q, v, a) − τ_measured (nv,) [N·m, N].

        Needs the acceleration a [rad/s²], so it is noisy on a real robot; the
        :class:`MomentumObserver` avoids a. ``tau_measured`` are the actuator torques applied at
        the joints; with the sign convention of the module, a static push F at the TCP gives
        τ_measured = g − Jᵀ F and hence τ_ext = Jᵀ F.
        """
        return self.inverse_dynamics(q, v, a) - self._vector(tau_measured, "tau_measured")


@dataclass(frozen=True)
class ObserverCfg:
    """Generalized-momentum observer settings."""

    gain_per_s: float = 50.0
    """Observer gain K [1/s]: the estimate follows τ_ext as a first-order lag with time constant
    1/K (K = 50: 20 ms, 90 % after 46 ms)."""
    dt_s: float = 1e-3
    """Period between :meth:`MomentumObserver.update` calls [s]."""

    def __post_init__(self) -> None:
        if self.gain_per_s <= 0 or self.dt_s <= 0:
            raise ConfigError("observer: gain_per_s [1/s] and dt_s [s] must be > 0")
        if self.gain_per_s * self.dt_s >= 1.0:
            raise ConfigError(
                f"observer: gain_per_s × dt_s = {self.gain_per_s * self.dt_s:g} must be below 1 "
                "(lower the gain or sample faster)"
            )


class MomentumObserver:
    """Estimate external joint torques without accelerations (De Luca's momentum observer).

    r(t) = K [p(t) − p(0) − ∫ (τ + Cᵀ v − g + r) dt] with p = M v converges to τ_ext as a
    first-order lag of rate K. The integral uses the (q, v, τ) of the previous call over each
    period (zero-order hold), as a controller applies the torque it sent until the next sample.
    Any damping or friction the model lacks appears in r.

    Args:
        dynamics: The robot's dynamics model.
        cfg: Gain and period.
    """

    def __init__(self, dynamics: RobotDynamics, cfg: ObserverCfg | None = None) -> None:
        self.dynamics = dynamics
        self.cfg = ObserverCfg() if cfg is None else cfg
        self._p0: np.ndarray | None = None
        self._integral = np.zeros(dynamics.nv)
        self._beta: np.ndarray | None = None
        self._r = np.zeros(dynamics.nv)

    @property
    def tau_ext(self) -> np.ndarray:
        """The current estimate r of τ_ext (nv,) [N·m, N]."""
        return self._r.copy()

    def reset(self, q: np.ndarray, v: np.ndarray) -> None:
        """Restart at state (q, v) [rad, rad/s] with the estimate at zero."""
        self._p0 = self.dynamics.mass_matrix(q) @ self.dynamics._vector(v, "v")
        self._integral = np.zeros(self.dynamics.nv)
        self._beta = None
        self._r = np.zeros(self.dynamics.nv)

    def update(self, q: np.ndarray, v: np.ndarray, tau_measured: np.ndarray) -> np.ndarray:
        """Advance one period with the measured state and the actuator torques.

        Args:
            q: Measured configuration [rad, m].
            v: Measured velocity [rad/s, m/s].
            tau_measured: Actuator torques applied from this sample on (nv,) [N·m, N].

        Returns:
            The estimate r of τ_ext (nv,) [N·m, N]. The first call after construction resets.
        """
        dyn = self.dynamics
        v = dyn._vector(v, "v")
        if self._p0 is None:
            self.reset(q, v)
        if self._beta is not None:
            self._integral += (self._beta + self._r) * self.cfg.dt_s
        p = dyn.mass_matrix(q) @ v
        self._r = self.cfg.gain_per_s * (p - self._p0 - self._integral)
        tau = dyn._vector(tau_measured, "tau_measured")
        self._beta = tau + dyn.coriolis(q, v).T @ v - dyn.gravity(q)
        return self._r.copy()

    def wrench(self, q: np.ndarray, frame: str | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The current estimate as a wrench ON the robot at ``frame`` (world axes) [N, N·m]."""
        return self.dynamics.wrench_from_torques(q, self._r, frame)

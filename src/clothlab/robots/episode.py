"""An episode of a robot team handling cloth: move, grasp, hold, sense, record.

The control loop, per frame of the cloth world's clock: sample the planned joint trajectories,
pose the robots, move the held cloth with the hands, step the physics, then sense — converge the
held cloth's balance of forces — elastic, weight, drag and inertia (warm-started, at
``solve_rate_hz``; the wrist sensors sample the last
solution at their own rate in between), turn each hand's reaction into its wrist sensor reading,
and let a hand slip if its hold exceeds the friction bound.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clothlab.platform.equilibrium import EquilibriumCfg, EquilibriumSolver
from clothlab.platform.hands import Hand
from clothlab.platform.recording import Recording
from clothlab.platform.sensors import SensorFT, SensorFTCfg, wrench_on_hand
from clothlab.robots.motion import TeamMotion
from clothlab.robots.registry import get_robot
from clothlab.robots.solve_schedule import BACKOFF_MAX_S, SolveSchedule


@dataclass(frozen=True)
class JointTorqueCfg:
    """Link-side joint torque sensors (the Panda's), the source of the end-effector estimate."""

    noise_std_nm: float = 0.02
    """White noise on each joint torque [N·m]."""


def _fixed_base_dynamics(world) -> dict:
    """Pinocchio models of the fixed-base members, placed at their mounts."""
    from clothlab.robots.dynamics import RobotDynamics

    out = {}
    for prefix, m in world.robots.items():
        spec = get_robot(m.robot)
        if spec.base == "fixed":
            out[prefix] = RobotDynamics(spec, base_pose=(m.base_xyz_m, m.base_yaw_rad))
    return out


def equilibrium_cfg_for(world, precision: str = "float32") -> EquilibriumCfg:
    """The force solve's settings for the world's cloth, on the ``precision`` path.

    A limp garment (jersey: a tenth of a towel's bending stiffness, two layers) needs a longer
    cold solve (measured: 60 Newton iterations for a held T-shirt, 6 warm after it), and its
    balance closes only to the float32 floor: residuals of about 1e-3 N per vertex sum, like a
    random walk over its ~400 free vertices, to 0.015–0.03 N — 2–3.5 % of the 0.85 N ``hm-s``.
    It is judged at 4 % of its weight (34 mN, under a tenth of the smallest end-effector
    force the paper reports); every other cloth at the default 1 %.
    """
    if hasattr(world.mesh, "points"):
        return EquilibriumCfg(iterations=128, balance_tolerance=0.04, precision=precision)
    return EquilibriumCfg(precision=precision)


class Episode:
    """A cloth world with a robot team, its hands, wrist sensors, motion planner and recording.

    Args:
        world: The cloth world (built with a team).
        motion: The team's motion planner.
        rng: The trial's random generator (sensor noise).
        sensor: The wrist sensor model.
        solve_rate_hz: How often the held cloth's balance of forces is solved [Hz].
        joint_torque: The joint torque sensors (Pandas).
        backoff_max_s: After a solve that does not converge, the next waits twice as long, up
            to this [s]; a converged one restores ``solve_rate_hz``. Only converged readings
            count as forces (:mod:`clothlab.robots.solve_schedule` says what else they decide).
            Default: :data:`clothlab.robots.solve_schedule.BACKOFF_MAX_S`.
        patch: ``GraspCfg.patch`` for every hand's pinch, on each robot's pads
            (:class:`~clothlab.platform.hands.Hand`); None: the pads' default (off).
        force_precision: The force solve's path, ``float32`` (the default) or ``float64``
            (exact element Hessians; :class:`~clothlab.platform.equilibrium.EquilibriumCfg`).
    """

    def __init__(
        self,
        world,
        motion: TeamMotion,
        rng: np.random.Generator,
        sensor=None,
        solve_rate_hz: float = 100.0,
        joint_torque: JointTorqueCfg | None = None,
        backoff_max_s: float | None = None,
        patch: bool | None = None,
        force_precision: str = "float32",
    ):
        self.world, self.motion = world, motion
        self.schedule = SolveSchedule.from_rates(
            world.clock.frame_dt_s,
            solve_rate_hz,
            BACKOFF_MAX_S if backoff_max_s is None else backoff_max_s,
        )
        self.hands = {p: Hand(world, p, patch=patch) for p in world.robots}
        self.sensors = {p: SensorFT(sensor or SensorFTCfg(), rng) for p in world.robots}
        self.equilibrium = EquilibriumSolver(world, equilibrium_cfg_for(world, force_precision))
        self.rec = Recording()
        self.last_eq = None
        self._v_before = None  # cloth velocities before the last frame's step
        self._v_now = world.velocities()  # and after it
        self.last_sample: dict | None = None  # the last control tick's readings
        self.on_frame: list = []  # callables(episode) run after every frame (video, progress)
        self.joint_torque = joint_torque or JointTorqueCfg()
        self._rng = rng
        self.state: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]] = {}
        self.dynamics = _fixed_base_dynamics(world)
        self.head = world.cfg.head
        self._head_reach = 1.5 * world.cfg.resolved_material.thickness_m
        self.head_clearance_m = np.inf  # the robots' smallest distance to the head so far
        self._head_geoms: list[int] | None = None
        for prefix in world.robots:
            q = motion.arm_q(prefix)
            self._pose(prefix, (q, np.zeros_like(q), np.zeros_like(q)))

    def spawn_rng(self) -> np.random.Generator:
        """A generator for a strategy's own randomness, seeded from the trial's."""
        return np.random.default_rng(int(self._rng.integers(2**63 - 1)))

    def event(self, kind: str, **detail) -> None:
        """Record an event now."""
        self.rec.add_event(self.world.time_s, kind, **detail)

    def move(self, targets, frozen=()) -> None:
        """Plan and execute a synchronised move of the targeted tool centre points."""
        self._run(self.motion.plan(targets, frozen), sorted(targets))

    def reachable(self, targets, frozen=()) -> bool:
        """Whether the team could move to ``targets`` from here (:meth:`TeamMotion.reachable`)."""
        return self.motion.reachable(targets, frozen)

    def drive(self, goals, hold=(), **limits) -> None:
        """Drive mobile bases to ``goals`` (:meth:`TeamMotion.plan_drive`).

        The arms hold their joints, or keep the hands of the members in ``hold`` where they are.
        """
        for prefix, (q, _, _) in self.state.items():
            self.state[prefix] = (q, np.zeros_like(q), np.zeros_like(q))
        duration = self.motion.plan_drive(goals, hold=hold, **limits)
        self._run(duration, sorted(goals), motion="drive")

    def _run(self, duration: float, members: list[str], motion: str = "arms") -> None:
        self.event("move", members=members, duration_s=duration, motion=motion)
        t0 = self.world.time_s
        while self.world.time_s - t0 < duration - 1e-9:
            t = self.world.time_s - t0 + self.world.clock.frame_dt_s
            for prefix, qva in self.motion.sample(t).items():
                self._pose(prefix, qva)
            for prefix, (x, y, yaw) in self.motion.sample_bases(t).items():
                self.world.set_base_pose(prefix, float(x), float(y), float(yaw))
            self._frame()

    def move_path(self, paths, frozen=()) -> None:
        """Plan and execute synchronised Cartesian paths (:meth:`TeamMotion.plan_path`)."""
        self._run(self.motion.plan_path(paths, frozen), sorted(paths))

    def wait(self, seconds: float) -> None:
        """Hold still for ``seconds``, sensing."""
        t_end = self.world.time_s + seconds
        for prefix, (q, _, _) in self.state.items():
            self.state[prefix] = (q, np.zeros_like(q), np.zeros_like(q))
        while self.world.time_s < t_end - 1e-9:
            self._frame()

    def close(self, prefix: str) -> int:
        """Close a gripper; returns how many cloth vertices it caught."""
        n = self.hands[prefix].close()
        self.event("close", member=prefix, captured=n)
        return n

    def open(self, prefix: str) -> None:
        """Open a gripper."""
        self.hands[prefix].open()
        self.event("open", member=prefix)

    def _pose(self, prefix: str, qva: tuple[np.ndarray, np.ndarray, np.ndarray]) -> None:
        self.state[prefix] = qva
        joints = get_robot(self.world.member(prefix).robot).arm_joints
        self.world.set_joint_positions(prefix, dict(zip(joints, qva[0], strict=True)))

    def _arm_terms(self) -> dict:
        """Per arm with dynamics: this frame's inverse dynamics, F/T-frame Jacobian and wrench map.

        The frame's control ticks share the configuration, so they share these.
        """
        from clothlab.robots.dynamics import wrench_map

        out = {}
        for prefix, dyn in self.dynamics.items():
            q, qd, qdd = self.state[prefix]
            jac = dyn.jacobian(q, dyn.spec.ft_frame)
            out[prefix] = (dyn.inverse_dynamics(q, qd, qdd), jac, wrench_map(jac))
        return out

    def _joint_torques(self, terms: tuple, force: np.ndarray, torque: np.ndarray):
        """Measured joint torques and the end-effector force estimated back from them.

        The arm is position-controlled: its actuators produce what the commanded motion needs
        (inverse dynamics) against the cloth's wrench on the hand, ``τ = RNEA(q, q̇, q̈) − Jᵀ w``;
        the estimate inverts that as the paper's dressing baseline did,
        ``F̂ = pinv(Jᵀ) (RNEA − τ_measured)`` at the F/T frame (world axes). ``terms`` are the
        arm's entry of :meth:`_arm_terms`.
        """
        rnea, jac, to_wrench = terms
        tau = rnea - jac.T @ np.r_[force, torque]
        tau = tau + self._rng.normal(0.0, self.joint_torque.noise_std_nm, tau.shape)
        return tau, (to_wrench @ (rnea - tau))[:3]

    def _frame(self) -> None:
        for hand in self.hands.values():
            hand.follow()
        self._v_before = self._v_now
        self.world.step_frame()
        self._v_now = self.world.velocities()
        self._sense()
        for callback in self.on_frame:
            callback(self)

    def _head_contacts(self) -> dict:
        """The cloth vertices touching the head, as a unilateral contact group."""
        if self.head is None:
            return {}
        from clothlab.platform.head_scene import head_contacts

        w = self.world
        idx, normals = head_contacts(
            self.head, w.cfg.table.height_m, w.positions(), self._head_reach
        )
        return {"head": (idx, normals)} if idx.size else {}

    def _check_head(self) -> None:
        """Record the robots' clearance to the head; an event when a robot touches it."""
        if self.head is None or not self.state:
            return
        from clothlab.platform.head_scene import head_geoms, robot_head_clearance

        team, q = self.motion.team, self.motion.qpos.copy()
        if self._head_geoms is None:  # looked up once, not every frame
            self._head_geoms = head_geoms(team)
        for prefix, (arm_q, _, _) in self.state.items():
            q[list(team.member(prefix).arm_qpos)] = arm_q
        clearance, who = robot_head_clearance(team, q, heads=self._head_geoms)
        if clearance <= 0.0 and self.head_clearance_m > 0.0:
            self.event("head_collision", member=who, distance_m=clearance)
        self.head_clearance_m = min(self.head_clearance_m, clearance)

    def _sense(self) -> None:
        w = self.world
        self._check_head()
        groups = {h.anchor_name: h.vertices for h in self.hands.values() if h.vertices.size}
        contacts = self._head_contacts()  # they join every solve; only a grasp change forces one
        changed = self.last_eq is None or set(groups) != set(self.last_eq.forces_N) - {
            "support",
            "head",
        }
        if (groups or contacts) and (changed or self.schedule.due(w.frame)):
            v, a = self._motion()
            self.last_eq = self.equilibrium.solve(
                groups, accelerations=a, velocities=v, warm_start=True, contacts=contacts
            )
            # back off while the balance does not close (cloth dragged over the table, a shirt
            # bunched on the head: a solve takes long and its reading is unusable)
            self.schedule.solved(w.frame, self.last_eq.converged)
        elif not groups and not contacts:
            self.last_eq = None
        eq = self.last_eq
        truth = {}
        for prefix, hand in self.hands.items():
            p, r = hand.sensor_pose()
            truth[prefix] = (r, wrench_on_hand(eq, hand.anchor_name, p, r) if eq else np.zeros(6))
            # a converged reading decides a slip; for a loose sliding pinch also an unconverged
            # one whose hold force exceeds the bound by more than the force its balance leaves
            # unexplained (a pinch dragged along cloth; see docs/robots.md, grasping)
            held = eq is not None and hand.anchor_name in eq.forces_N
            loose = held and not eq.converged and hand.cfg.slip == "slide"
            held = held and (eq.converged or loose)
            margin = eq.balance_error_N if loose else 0.0
            if held and hand.check_slip(eq.forces_N[hand.anchor_name], margin):
                self.event("slip", member=prefix, bound_n=hand.bound_n, converged=eq.converged)
        ticks, dt = w.clock.ticks_per_frame, w.clock.control_dt_s
        arms = self._arm_terms()
        for k in range(ticks):  # every control tick is a sensor sample (1 kHz)
            self.last_sample = self._tick(truth, eq, arms)
            self.rec.add_sample(w.time_s - (ticks - 1 - k) * dt, **self.last_sample)

    def _motion(self) -> tuple[np.ndarray, np.ndarray]:
        """The velocities the last step started from, and the step's accelerations.

        VBD's implicit step satisfies ``m (v₊ − v) / Δt = f(x₊) + m g − c m v`` at convergence
        (``v`` the velocity it started from, ``v₊`` the one it produced, drag explicit in ``v``).
        Handing the solve that very acceleration and drag makes the simulated state its solution
        up to VBD's unconverged residual, so the solve converges in a few iterations and the
        wrist reads the dynamic load (weight, drag, inertia), not only the static one. With
        several substeps per frame it is the frame's mean acceleration.
        """
        w, v = self.world, self._v_now
        if self._v_before is None:
            return v, np.zeros_like(v)
        return self._v_before, (v - self._v_before) / w.clock.frame_dt_s

    def _tick(self, truth: dict, eq, arms: dict) -> dict:
        """One control tick's readings of every hand's sensors from the frame's true wrenches.

        ``arms``: :meth:`_arm_terms` of the frame.
        """
        samples = {}
        solved = bool(eq.converged) if eq else True  # nothing held: the true wrench is zero
        for prefix, (r, true) in truth.items():
            reading = self.sensors[prefix].read(true, valid=solved)
            samples[f"ft_{prefix}"] = reading
            samples[f"ft_force_world_{prefix}"] = r @ reading[:3]
            samples[f"true_force_world_{prefix}"] = r @ true[:3]
            if prefix in arms:
                tau, estimate = self._joint_torques(arms[prefix], r @ true[:3], r @ true[3:])
                samples[f"tau_{prefix}"] = tau
                samples[f"ee_force_estimate_world_{prefix}"] = estimate
        if self.head is not None:  # the cloth's force on the head (a load cell in its stand)
            on_head = eq.forces_N.get("head") if eq is not None else None
            samples["head_force_world"] = np.zeros(3) if on_head is None else -on_head
        samples["balance_error_N"] = eq.balance_error_N if eq else 0.0
        # a valid sample: a converged solve (or nothing held), and sensors whose filters hold
        # nothing of earlier unconverged ones (docs/forces.md)
        samples["force_converged"] = solved and all(s.last_valid for s in self.sensors.values())
        return samples

"""Pull and twist: the Paper D experiment on one textile sample, quasi-statically.

Two flat grippers clamp the strip's ends (each jaw over ``jaw_length_m`` of it, 20 N of grip).
The **passive** gripper stays still; the **active** one, in a window of ``window_s``, waits, then
moves with a jerk-limited profile (ruckig) and holds:

- **pull**: ``pull_m`` straight away from the passive gripper along the strip's axis;
- **twist**: a rotation of ``twist_rad`` about that axis while moving ``twist_pull_m`` away, so
  the strip stays taut.

Why quasi-static: the grippers move at about 1.5 cm/s and the strip weighs 7–17 g, so its
inertia (< 1 mN) is far below the sensor's noise; what the wrists feel is the strip's
*equilibrium* at each gripper pose. So every ``1 / solve_rate_hz`` the strip's static
equilibrium (membrane, bending and yarn springs of its Newton model, gravity, both clamps held)
is converged by :class:`~clothlab.platform.equilibrium.EquilibriumSolver`, warm-started from
the previous one; the wrench each clamp carries is taken to its wrist sensor (lever arm, frame),
the hand's own weight is added as the sensor would feel it (it was zeroed in the start pose),
the 1 kHz samples between two solves are linearly interpolated from the wrenches (a quasi-static
wrench is a smooth function of the pose), and each sample goes through the sensor model (noise,
bias, low-pass) and, if enabled, through the CAN stream.

Grip slip (Coulomb): a clamp holds at most ``μ × 2 faces × grip force`` along the strip; where
the tension would exceed it, the strip slides out of the active jaw until it does not (a few
extra solves), and the slid length stays — the next action starts slacker, as the real samples
did, which is why they were re-grasped at the starting points after every five actions. Twisting
slip (rotation in the jaw) is not modelled.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from clothlab.errors import ConfigError
from clothlab.platform.sensors import SensorFT, SensorFTCfg
from clothlab.textile.cards import MaterialCard
from clothlab.validate import require_positive, require_range


def optoforce_sensor() -> SensorFTCfg:
    """The wrist sensor model: an OptoForce HEX-E-class 6-axis sensor (Paper D's sensors).

    Ranges ±200 N and ±4 N·m (HEX-E 200 N), noise of the order of its data sheet's resolution,
    a 100 Hz low-pass as its DAQ's filter setting.
    """
    return SensorFTCfg(
        rate_hz=1000.0, force_noise_std_n=0.03, torque_noise_std_nm=0.002,
        lowpass_hz=100.0, force_range_n=200.0, torque_range_nm=4.0,
    )  # fmt: skip


@dataclass(frozen=True)
class ExperimentCfg:
    """Settings of the pull/twist experiment (SPEC §8); SI units."""

    grip_force_n: float = 20.0
    """Normal force of each flat gripper on the strip [N]."""
    jaw_length_m: float = 0.02
    """Length of strip under each jaw, along the pull axis [m]."""
    pull_m: float = 0.02
    """How far the active gripper moves away in a pull [m]."""
    twist_rad: float = math.pi / 2
    """Rotation of the active gripper about the pull axis in a twist [rad]."""
    twist_pull_m: float = 0.005
    """How far the active gripper moves away during a twist, to keep the strip taut [m]."""
    twist_pretension_n: float = 2.0
    """Tension the active arm pulls the strip to before a twist (a guarded move out of the
    start pose, so a strip left slack by a slip is stretched again) [N]."""
    window_s: float = 2.0
    """Recording window of one action [s]."""
    rate_hz: float = 1000.0
    """Sample rate of the recording [Hz]."""
    move_start_s: float = 0.2
    """When the motion starts within the window [s]."""
    move_duration_s: float = 1.4
    """How long the motion lasts [s] (the rest of the window holds)."""
    solve_rate_hz: float = 25.0
    """Equilibrium solves per second of motion [Hz]."""
    reps: int = 20
    """Pulls, and twists, per sample."""
    regrasp_every: int = 5
    """Actions between two re-grasps at the starting points."""
    cell_m: float = 0.02
    """Strip mesh cell side [m]."""
    lever_m: float = 0.1034
    """Distance from the wrist sensor's origin (the Panda's ``panda_hand`` frame) to the jaw
    centre (its tool centre point), along the tool axis [m]."""
    hand_mass_kg: float = 0.73
    """Mass of the gripper between sensor and strip [kg]."""
    hand_com_m: float = 0.05
    """Its centre of mass from the sensor origin, along the tool axis [m]."""
    height_m: float = 1.3
    """Height of the strip's axis [m]: 0.57 m above the Pandas' table-top mounts (lower,
    the IK finds no collision-free horizontal hand pose)."""
    slack_std_m: float = 0.002
    """Spread of how much slack (or pre-stretch) a grasp leaves in the strip [m]."""
    grasp_jitter_m: float = 0.001
    """Spread of the grasp point across the strip [m]."""
    sensor: SensorFTCfg = field(default_factory=optoforce_sensor)
    """Wrist sensor model (both arms)."""
    can: bool = True
    """Stream every sample through the CAN bus and record the decoded frames."""

    def __post_init__(self) -> None:
        require_positive("grip force", self.grip_force_n, "N")
        require_range("jaw length", self.jaw_length_m, 0.005, 0.1, "m")
        require_range("pull", self.pull_m, 0.0, 0.1, "m")
        require_range("twist", self.twist_rad, 0.0, math.pi, "rad")
        require_positive("window", self.window_s, "s")
        require_positive("rate", self.rate_hz, "Hz")
        require_positive("solve rate", self.solve_rate_hz, "Hz")
        require_positive("repetitions", self.reps)
        require_positive("re-grasp interval", self.regrasp_every)
        if self.move_start_s + self.move_duration_s > self.window_s:
            raise ConfigError("the motion must end inside the recording window")

    @property
    def samples(self) -> int:
        """Samples per arm per action."""
        return round(self.window_s * self.rate_hz)


def action_schedule(reps: int, every: int) -> list[tuple[str, int, bool]]:
    """The order of actions on one sample: ``(action, repetition, regrasp_before)``.

    Blocks of ``every`` actions of one kind alternate (five pulls, five twists, …); the strip is
    re-grasped at its starting points before every block.
    """
    out = []
    for block_start in range(0, reps, every):
        for action in ("pull", "twist"):
            for k, rep in enumerate(range(block_start, min(block_start + every, reps))):
                out.append((action, rep, k == 0))
    return out


def motion_profile(cfg: ExperimentCfg, t: np.ndarray) -> np.ndarray:
    """Path parameter ``s(t) ∈ [0, 1]`` of the active gripper: jerk-limited, from ruckig."""
    from ruckig import InputParameter, Result, Ruckig, Trajectory

    otg, inp, traj = Ruckig(1), InputParameter(1), Trajectory(1)
    inp.current_position, inp.target_position = [0.0], [1.0]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [10.0], [40.0], [400.0]
    inp.minimum_duration = cfg.move_duration_s
    if otg.calculate(inp, traj) not in (Result.Working, Result.Finished):
        raise ConfigError("ruckig found no motion profile for the action")
    s = np.zeros_like(t)
    for n, tk in enumerate(t - cfg.move_start_s):
        if tk <= 0.0:
            continue
        pos, _, _ = traj.at_time(min(tk, traj.duration))
        s[n] = pos[0]
    return np.clip(s, 0.0, 1.0)


def _rot_x(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


@dataclass
class GripState:
    """Where the strip sits in the grippers between actions."""

    slip_m: float = 0.0
    """Length of strip slid out of the active jaw since the last grasp [m]."""
    slack_m: float = 0.0
    """Slack the last grasp left (negative: pre-stretch) [m]."""
    lateral_m: float = 0.0
    """Offset of the active grasp across the strip [m]."""


def wrist_pose(cfg: ExperimentCfg, jaw_x: float, arm: str, offset_m: float = 0.0,
               angle_rad: float = 0.0) -> tuple[np.ndarray, np.ndarray]:  # fmt: skip
    """``(origin, rotation world ← sensor)`` of an arm's wrist sensor.

    Sensor axes are the Panda hand's (``panda_hand``): z along the tool towards the strip,
    y up in the start pose (the pads close along it), x = y × z. The passive jaw centre is at
    ``x = −jaw_x``, the active one at ``+jaw_x + offset_m``, turned by ``angle_rad`` about the
    pull axis (world x); the sensor sits ``cfg.lever_m`` behind its jaw centre.
    """
    if arm == "passive":
        z, origin = np.array([1.0, 0.0, 0.0]), np.array([-jaw_x - cfg.lever_m, 0.0, 0.0])
        turn = np.eye(3)
    else:
        z = np.array([-1.0, 0.0, 0.0])
        origin = np.array([jaw_x + cfg.lever_m + offset_m, 0.0, 0.0])
        turn = _rot_x(angle_rad)
    y = np.array([0.0, 0.0, 1.0])
    r0 = np.stack([np.cross(y, z), y, z], axis=1)
    return origin + np.array([0.0, 0.0, cfg.height_m]), turn @ r0


def jaw_centre_x(cfg: ExperimentCfg, length_m: float) -> float:
    """Distance of each jaw centre from the strip's middle [m]."""
    return 0.5 * length_m - 0.5 * cfg.jaw_length_m


class PullTwistRig:
    """The strip between the two grippers, and the sensors on the two wrists.

    Args:
        card: The sample's parameters.
        cfg: Experiment settings.
        rng: The sample's generator (grasp offsets, sensor noise).
        length_m: Sample length [m].
        width_m: Sample width [m].
    """

    def __init__(self, card: MaterialCard, cfg: ExperimentCfg, rng: np.random.Generator,
                 length_m: float = 0.40, width_m: float = 0.17):  # fmt: skip
        from clothlab.platform.equilibrium import EquilibriumCfg, EquilibriumSolver
        from clothlab.textile.strip import strip_world

        self.card, self.cfg, self.rng = card, cfg, rng
        self.length_m, self.width_m = length_m, width_m
        self.world, self.mesh = strip_world(card, length_m, width_m, cfg.cell_m)
        self.slip_limit_n = card.grip_friction * 2.0 * cfg.grip_force_n
        # a taut strip carries up to ~300× its weight: its balance is judged against the
        # largest force the jaws hold (0.5 % of it), not against the weight (float32 floor);
        # its moment balance too, so that a twist's torques close at both ends
        weight = self.world.cloth_mass_kg * self.world.cfg.gravity_m_s2
        tolerance = 5e-3 * self.slip_limit_n / weight
        moment = tolerance * weight * 0.5 * width_m  # the same force at half the width
        self.solver = EquilibriumSolver(
            self.world,
            EquilibriumCfg(
                iterations=48,
                balance_tolerance=tolerance,
                moment_tolerance_nm=moment,
                reaction_tolerance_n=tolerance * weight,
                precision="float64",
            ),
        )
        uv = self.mesh.rest_uv
        reach = cfg.jaw_length_m + 1e-6
        self.passive = np.flatnonzero(uv[:, 0] <= -0.5 * length_m + reach)
        self.active = np.flatnonzero(uv[:, 0] >= 0.5 * length_m - reach)
        self.rest = np.c_[uv, np.full(len(uv), cfg.height_m)]
        self._u_passive = uv[self.passive, 0].max()  # the jaws' inner edges
        self._u_active = uv[self.active, 0].min()
        self._inner_first = bool(np.argmin(uv[self.active, 0]) == 0)
        self.jaw_x = jaw_centre_x(cfg, length_m)  # jaw centres at ±jaw_x
        self.grip = GripState()
        self.axial_stiffness = card.stretch_along_n_m * width_m / (length_m - 2 * cfg.jaw_length_m)
        self.solves, self.unconverged, self.held_readings = 0, 0, 0
        n_solve = max(2, round(cfg.window_s * cfg.solve_rate_hz) + 1)
        t_solve = np.linspace(0.0, cfg.window_s, n_solve)  # the same for every action
        self._times = (np.arange(cfg.samples) / cfg.rate_hz, t_solve, motion_profile(cfg, t_solve))
        self._x = self.rest.copy()
        self.regrasp()

    # --- grasp and pose ---------------------------------------------------------------------
    def regrasp(self) -> None:
        """Put the strip back at its starting points, with a fresh grasp's small offsets."""
        c = self.cfg
        self.grip = GripState(
            slack_m=float(self.rng.normal(0.0, c.slack_std_m)),
            lateral_m=float(self.rng.normal(0.0, c.grasp_jitter_m)),
        )
        self._x, self._state = self.rest.copy(), None
        self._solve(0.0, 0.0)

    def _held(self, offset_m: float, angle_rad: float) -> np.ndarray:
        """Positions of the active jaw's vertices with the gripper ``offset_m`` out, turned."""
        g = self.grip
        centre = np.array([self.jaw_x, 0.0, self.cfg.height_m])
        local = self.rest[self.active] - centre
        local[:, 0] -= g.slip_m  # strip slid out of the jaw towards the middle
        local[:, 1] -= g.lateral_m
        moved = centre + np.array([offset_m - g.slack_m, 0.0, 0.0])
        return moved + local @ _rot_x(angle_rad).T

    def _predict(self, held: np.ndarray) -> np.ndarray:
        """Start positions: the active jaw's move spread linearly along the strip.

        Each free vertex moves by the fraction of the way from the passive to the active jaw it
        sits at, times the move of the active jaw's inner vertex in its column: a predictor that
        puts the strip near its new equilibrium, so a step costs a few Newton iterations.
        """
        nu, nv = self.mesh.grid_shape
        x = self._x.copy()
        move = (held - self._x[self.active]).reshape(-1, nv, 3)[0 if self._inner_first else -1]
        u = self.mesh.rest_uv[:, 0].reshape(nu, nv)[:, 0]
        w = np.clip((u - self._u_passive) / (self._u_active - self._u_passive), 0.0, 1.0)
        x = x.reshape(nu, nv, 3) + w[:, None, None] * move[None, :, :]
        x = self._sag(x, held, w)
        x = x.reshape(-1, 3)
        x[self.active] = held
        x[self.passive] = self.rest[self.passive]
        return x

    def _sag(self, x: np.ndarray, held: np.ndarray, w: np.ndarray) -> np.ndarray:
        """A slack strip starts sagging: columns shorter than their rest length hang as parabolas.

        A strip held with more length than the jaws' distance (a slack grasp, or after it slid
        in the jaw) buckles under gravity; from a straight, compressed start Newton cannot find
        that (the straight state is an unstable equilibrium), so the predictor puts each slack
        column on a downward parabola of its rest length (sag ``sqrt(3 L e / 8)`` for an excess
        ``e`` over a chord ``L``).
        """
        nv = self.mesh.grid_shape[1]
        inner_p = self.rest[self.passive].reshape(-1, nv, 3)[-1]
        inner_a = held.reshape(-1, nv, 3)[0 if self._inner_first else -1]
        rest_len = self._u_active - self._u_passive + self.grip.slip_m
        chord = np.linalg.norm(inner_a - inner_p, axis=1)
        excess = rest_len - chord
        free = (w > 0.0) & (w < 1.0)
        for j in np.flatnonzero(excess > 1e-4 * rest_len):
            sag = np.sqrt(3.0 * chord[j] * excess[j] / 8.0)
            line = inner_p[j] + w[free, None] * (inner_a[j] - inner_p[j])
            line[:, 2] -= 4.0 * sag * w[free] * (1.0 - w[free])
            x[free, j] = line
        return x

    def _solve(self, offset_m: float, angle_rad: float, depth: int = 0):
        """The strip's equilibrium with the active gripper at ``offset_m``, ``angle_rad``.

        Continuation: a step whose solve does not converge is bisected (from the last
        converged state, to the midpoint of offset, angle and slip, then on), up to twice;
        only a result that still does not converge counts as unconverged.
        """
        target = (offset_m, angle_rad, self.grip.slip_m)
        start_x, start = self._x, self._state
        eq = self.solver.solve(
            {"active": self.active, "passive": self.passive},
            positions=self._predict(self._held(offset_m, angle_rad)), support=False,
        )  # fmt: skip
        self.solves += 1
        if eq.converged:
            self._x, self._state = eq.positions, target
        elif depth < 2 and start is not None:
            self._x, slip = start_x, self.grip.slip_m
            self.grip.slip_m = 0.5 * (start[2] + target[2])
            self._solve(0.5 * (start[0] + offset_m), 0.5 * (start[1] + angle_rad), depth + 1)
            self.grip.slip_m = slip
            eq = self._solve(offset_m, angle_rad, depth + 1)
        if depth == 0:
            self.unconverged += int(not eq.converged)
        return eq

    def _solve_slipping(self, offset_m: float, angle_rad: float):
        """Solve; if the tension exceeds what the jaw holds, let the strip slide until it does."""
        eq = self._solve(offset_m, angle_rad)
        stiffness, last = self.axial_stiffness, None  # secant on the tension vs slip
        for _ in range(4):
            tension = float(eq.forces_N["active"][0])
            if tension <= self.slip_limit_n * 1.005:
                break
            if last is not None and last[1] > tension and self.grip.slip_m > last[0]:
                stiffness = (last[1] - tension) / (self.grip.slip_m - last[0])
            last = (self.grip.slip_m, tension)
            self.grip.slip_m += (tension - self.slip_limit_n) / stiffness
            eq = self._solve(offset_m, angle_rad)
        return eq

    # --- sensing ----------------------------------------------------------------------------
    def sensor_pose(self, arm: str, offset_m: float, angle_rad: float):
        """``(origin, rotation world ← sensor)`` of an arm's wrist sensor (:func:`wrist_pose`)."""
        if arm == "active":
            offset_m -= self.grip.slack_m
        return wrist_pose(self.cfg, self.jaw_x, arm, offset_m, angle_rad)

    def _hand_wrench(self, r: np.ndarray) -> np.ndarray:
        """The hand's weight on the sensor, in its frame (before zeroing)."""
        c = self.cfg
        f = r.T @ np.array([0.0, 0.0, -c.hand_mass_kg * self.world.cfg.gravity_m_s2])
        return np.r_[f, np.cross([0.0, 0.0, c.hand_com_m], f)]

    def _true(self, eq, offset_m: float, angle_rad: float) -> dict[str, np.ndarray]:
        from clothlab.platform.sensors import wrench_on_hand

        out = {}
        for arm in ("active", "passive"):
            p, r = self.sensor_pose(arm, offset_m, angle_rad)
            _, r0 = self.sensor_pose(arm, 0.0, 0.0)
            zeroed = self._hand_wrench(r) - self._hand_wrench(r0)
            out[arm] = wrench_on_hand(eq, arm, p, r) + zeroed
        return out

    # --- one action ---------------------------------------------------------------------------
    def _pretension(self, target_n: float) -> float:
        """Before a twist, pull the strip to ``target_n`` (a guarded move, not recorded).

        Returns the active gripper's offset at that tension [m].

        The strip goes taut where the gripper has taken up the slack it was left with (the
        grasp's slack and what slid out of the jaw); from there the tension grows with the
        strip's axial stiffness, and a few secant steps land on the target.
        """
        g, k = self.grip, self.axial_stiffness
        offset = max(0.0, g.slack_m + g.slip_m) + target_n / k
        for _ in range(4):
            tension = float(self._solve(offset, 0.0).forces_N["active"][0])
            if abs(tension - target_n) <= 0.1 * target_n:
                break
            offset += (target_n - tension) / k
        return offset

    def run(self, action: str) -> np.ndarray:
        """One recorded action: ``(2, samples, 6)`` sensor readings (active, passive)."""
        c = self.cfg
        t, t_solve, s = self._times
        n_solve = len(t_solve)
        pull = c.pull_m if action == "pull" else c.twist_pull_m
        angle = 0.0 if action == "pull" else c.twist_rad
        base = 0.0 if action == "pull" else self._pretension(c.twist_pretension_n)
        wrenches = np.zeros((2, n_solve, 6))
        last = None
        for k, sk in enumerate(s):
            if last is None or sk != last[0]:
                eq = self._solve_slipping(base + sk * pull, sk * angle)
                if eq.converged or last is None:
                    true = self._true(eq, base + sk * pull, sk * angle)
                else:  # an unconverged balance is no reading: the last converged one holds
                    true, self.held_readings = last[1], self.held_readings + 1
                last = (sk, true)
            wrenches[0, k], wrenches[1, k] = last[1]["active"], last[1]["passive"]
        readings = np.zeros((2, c.samples, 6))
        for a in range(2):  # a sensor settled in the start pose: its filter starts there
            sensor = SensorFT(c.sensor, self.rng)
            dense = np.stack([np.interp(t, t_solve, wrenches[a, :, ch]) for ch in range(6)], 1)
            readings[a] = [sensor.read(w) for w in dense]
        self._solve(0.0, 0.0)  # back to the start pose (not recorded); the slip stays
        return readings

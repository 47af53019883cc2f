"""Baseline Task 3: two Pandas pull a T-shirt's neck hole over the head, guided by the top view.

The paper's dressing baseline (SPEC §6, and its comments to the benchmark) moves the two end
effectors as a team — a centroid and a formation — and this counterpart follows its steps:

1. **Pre-position.** The team carries the shirt over the head's known position, the hem clear
   of the crown, the collar held open between the hands (the formation).
2. **Contact.** It moves down until the end-effector forces (estimated from the joint torques,
   as on the real Pandas) change by ``contact_force_n`` — the shirt met the head — or the
   collar reaches the crown.
3. **Dressing.** The top camera sees the head (its colour and position are known) through the
   neck opening; the head's circle is split in two halves along the formation and the free
   (visible) area of each is measured. The centroid moves towards the half with less free area
   (which centres the opening on the head), with small random wiggles in x, z and about z, a
   little lower each step; the formation closes a little each step and, at its narrowest,
   stretches back open. When both halves show more than ``free_fraction`` of their area free,
   the team moves down, wiggling, to the lowest height its hands can reach without touching
   the head (computed from the head's known shape), and lets go; the shirt slides the rest of
   the way down under its weight. Three steps come before letting go (clothlab's additions,
   on by default since 2026-12-24; each can be set to 0): a pull further down with the
   formation opened (``floor_pull_m``), a sweep to either side at the pull's depth
   (``floor_sweep_m``, ``sweep_after_pull``; without it, at the floor before the pull), and a
   twist of the formation there (``floor_twist_rad``). With the rib collar of Task 3's default
   T-shirt they slide the collar's arcs off the crown and past the head's widest part
   (docs/dressing.md).
4. **Restart.** An end-effector force above ``force_limit_n``, or a dressing step that runs out
   of time, sends the team back to the pre-position to start again from 2 (up to
   ``attempts`` times), unless both grasps have slipped: then MAN ends (event
   ``grasps_lost``), as nothing is left to dress with.

Grasps: the shirt is held at its collar's two neck points, where the collar meets the shoulder
seams (the paper's grasps were on the collar, the first near a shoulder seam). The formation runs
along x between the robots; the hands point down, lean ``tilt_rad`` outwards (wrists away from
the head) and close their fingers across the formation, so the hands' bodies stay off the head
while the fingers pass beside it. pg2 starts so (the user's pre-grasp); pg1 holds the left neck
point, and GR2 takes the right one from a pre-defined pose relative to the holding hand (blind,
as the paper's pre-defined grasp poses; it may fail). From the lying starts (cr, ft, fd) GR1 is
the paper's too: the left hand pinches at a pre-defined pose close to the table — on the collar
near the shoulder seam, predicted from the shirt's known position and layout, for ft and fd; where
the shirt lies for cr (the middle of its pixels in the top view: the shirt spreads as it drops
and no fixed pose finds it) (:mod:`clothlab.protocols.baselines.dressing_grasp`) — and carries
the shirt, round the head, to the pg1 hold; pg1's GR2 and MAN follow.

Assumptions: head position, colour and shape, the T-shirt's colour and dimensions, no change of
illumination (6 of 6 for pg2, pg1 and cr), and the T-shirt's position on the table for ft and fd
(7 of 7). Parameters are hand-tuned on the coarse preset.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from clothlab.cloth.start import get_start
from clothlab.errors import ClothlabError, ConfigError, UnreachableError
from clothlab.protocols.dressing_layout import DRESSING_BASE_Z_M
from clothlab.protocols.setup import TrialSetupCfg, hold_base_z
from clothlab.protocols.strategy import Strategy, TrialRun
from clothlab.robots.ik import Pose
from clothlab.robots.motion import leaning_down_pose as team_pose

#: The Panda hand's collision capsule (the primitive model): its centre this far above the tool
#: centre point along the tool axis [m], and its radius [m] (checked against the model by a test).
HAND_CAPSULE_OFFSET_M = 0.0734
HAND_CAPSULE_RADIUS_M = 0.05
#: Half-thickness of the fingers across the formation, at the tool centre point [m].
FINGER_HALF_WIDTH_M = 0.012
_Z = np.array([0.0, 0.0, 1.0])


@dataclass(frozen=True)
class BlindPinch:
    """GR2's pre-defined pinch of the other neck point, relative to the left hand."""

    offset_a: tuple[float, float, float]
    """The pinch's offset from the left hand's tool centre point, in neck widths A (x, y, z)."""
    inward: tuple[float, float, float] = (-1.0, 0.0, 0.0)
    """The horizontal direction the right hand leans towards (its wrist out the other way) and
    closes its fingers across (:func:`~clothlab.robots.motion.leaning_down_pose`)."""
    tilt_rad: float | None = None
    """The lean from pointing down [rad]; None: the strategy's ``tilt_rad``."""
    along_axis: bool = False
    """Come in along the tool's own axis; else straight down from above."""


#: GR2's blind pinch per start (:func:`gr2_pinch`), measured on the coarse ``hm-s`` with Task 3's
#: patch pinch where the held shirt's other neck point comes to rest
#: (``benchmarks/dressing_gr2_hang.py`` on recordings made with ``--snapshot-every``).
#: pg1: see :meth:`StrategyDressing.second_collar_poses`. ft: GR1's patch, caught lying flat,
#: keeps that orientation through the carry to the same hold, and the collar hangs under the
#: hand as a loop with the other neck point at its bottom: (−0.27, −0.19, −0.88) A from the
#: hand, at rest from GR2's start on (seed 0 trial 1, within 0.02 A from 9.9 s to 12.5 s). pg1's
#: pinch missed it by 1.07 A and caught nothing in 5 of 5 [sh] and 2 of 2 [bh] ft trials. The
#: right hand cannot come down onto it from above (its body would meet the left hand, 14 cm
#: above: out of reach by 6–8 cm at the strategy's 0.5 rad lean); leaning 1.3 rad towards
#: (−1, −0.5, 0) it comes in along its axis, in reach from the hold of both layouts with
#: 0.1 rad to spare (1.1 rad: out of reach by 1.2 cm). It caught the point in trials 1 and 3;
#: in trial 2 (another placement and yaw within the start's jitter) the loop fell the other
#: way, (0.30, −0.10, −0.97) A, 0.59 A from the pinch, and it caught nothing: one seed's hang
#: is not the start's. cr (the pile pinched at its middle, not at a neck point) has no
#: repeatable hang and takes pg1's.
GR2_PINCHES: dict[str, BlindPinch] = {
    "pg1": BlindPinch((0.78, 0.0, -0.82)),
    "ft": BlindPinch((-0.27, -0.19, -0.88), (-1.0, -0.5, 0.0), 1.3, along_axis=True),
}


def gr2_pinch(start: str) -> BlindPinch:
    """GR2's blind pinch after ``start``: :data:`GR2_PINCHES`, pg1's for a start without one."""
    return GR2_PINCHES.get(start, GR2_PINCHES["pg1"])


def centring_move(left: float, right: float, gain_m: float) -> float:
    """The team's move along y in one centring step: towards the half with less free area [m].

    Args:
        left: Free fraction of the head circle's half at −y (``head_free_halves``' first).
        right: Free fraction of the half at +y.
        gain_m: Move per unit of free-fraction difference [m].

    With the head seen through the neck opening, the freer half is where the opening already
    is; the opening must move towards the covered half to centre on the head. The loop used to
    move towards the freer half: measured on the coarse [sh] pg2 trial, it drove the team 3 cm
    to +y, into its clip, in six steps while the −y half's free fraction fell from 0.19 to 0
    (docs/dressing.md). Where the shirt's panel rather than the opening covers the head, this
    direction is wrong in turn (measured on the big head: docs/dressing.md); which case holds is
    not read from the picture yet.
    """
    return gain_m * (left - right)


STEER_BY = ("free_area", "ring_oracle", "cloth_centroid", "none")
"""How the centring finds the opening: ``free_area`` (the top view's free halves of the head,
the baseline), ``ring_oracle`` (the simulated neck ring's centroid: privileged state, for
diagnosing the motion, not for score sheets), ``cloth_centroid`` (the top view's cloth lying
on the head, whose centroid follows the ring's: :func:`~clothlab.protocols.baselines.vision.
head_cloth_centroid`) or ``none`` (no centring: the opening counts as found at the first step,
so the team goes down from where the pre-position and the way down left it; the vision
ablation ``dressing-blind``)."""


def ring_offset(positions: np.ndarray, neck_ring, axis_xy) -> np.ndarray:
    """World x, y of the neck ring's area centroid minus the head's axis [m].

    The ring's vertices, projected on the table plane in their order round the collar, make a
    polygon; its area centroid (the shoelace formula) does not lean towards where the vertices
    are denser. A folded ring's projection crosses itself, and its signed area can all but
    cancel: the area centroid then lies anywhere (measured, 5 m off a 0.4 m collar). Where it
    falls outside the ring's bounding box the centroid of the ring's outline stands in (each
    edge's midpoint weighted by its length), which does not lean towards dense vertices either.
    """
    ring = np.asarray(positions, dtype=float)[np.asarray(neck_ring, dtype=int), :2]
    x, y = ring[:, 0], ring[:, 1]
    xn, yn = np.roll(x, -1), np.roll(y, -1)
    cross = x * yn - xn * y
    area = 0.5 * cross.sum()
    centroid = None
    if abs(area) > 1e-12:
        centroid = np.array([((x + xn) * cross).sum(), ((y + yn) * cross).sum()]) / (6.0 * area)
        if np.any(centroid < ring.min(axis=0)) or np.any(centroid > ring.max(axis=0)):
            centroid = None
    if centroid is None:  # degenerate: the outline's centroid
        length = np.hypot(xn - x, yn - y)
        mid = 0.5 * (ring + np.c_[xn, yn])
        centroid = (mid * length[:, None]).sum(0) / max(length.sum(), 1e-12)
        if length.sum() < 1e-12:
            centroid = ring.mean(axis=0)
    return centroid - np.asarray(axis_xy, dtype=float)


class StrategyDressing(Strategy):
    """The Task 3 baseline (see the module docstring)."""

    name = "dressing"
    description = "Task 3 baseline: Panda pair, team motion guided by the head's free area"
    team = "panda-pair-dressing"
    supports: ClassVar[dict[str, tuple[str, ...]]] = {"dressing": ("pg2", "pg1", "cr", "ft", "fd")}
    assumptions = frozenset({"head_position", "head_color", "head_shape", "cloth_color",
                             "cloth_dimensions", "cloth_position", "illumination"})  # fmt: skip
    stretch = 1.05
    """Formation: the hands hold the neck points this many times the neck width A apart ..."""
    stretch_min = 0.90
    """... which closes by ``stretch_step`` per dressing step down to this, then re-opens [-]."""
    stretch_step = 0.02
    tilt_rad = 0.5
    """The hands lean this far from vertical, wrists outwards, keeping the hands' bodies off the
    head while the fingers pass beside it [rad]."""
    hover_margin_m = 0.02
    """Pre-position: the hem this far above the crown [m]."""
    contact_force_n = 0.2
    """A change of either estimated end-effector force's vertical part by this much (the head
    taking some of the shirt's 0.9 N weight) means contact [N]."""
    force_limit_n = 15.0
    """An estimated end-effector force above this restarts the attempt [N]."""
    free_fraction = 0.25
    """Go down when both halves of the head's circle show this fraction free [-] ..."""
    free_balance = 1.0
    """... and their free fractions differ by at most this (1: any difference; a lopsided
    opening sits off the head) [-]."""
    step_down_m = 0.01
    """Each dressing step lowers the team by this much [m] ..."""
    centre_gain_m = 0.03
    """... and moves it by this much times the halves' free-area difference (a fraction) [m],
    ..."""
    centre_range_m = 0.05
    """... staying within this of the head's axis in y [m]."""
    wiggle_m = 0.004
    """Standard deviation of the random wiggle in x and z [m] ..."""
    wiggle_yaw_rad = 0.06
    """... and about z [rad]."""
    steer_by = "free_area"
    """One of :data:`STEER_BY`. ``ring_oracle`` moves the team in y by ``oracle_gain`` times the
    neck ring's offset from the head's axis across the formation each step (within
    ``centre_range_m``) and goes down once that offset is within ``oracle_tolerance_m``; the
    free-area rule is then unused. ``cloth_centroid`` does the same with the offset estimated
    from the top view (``cloth_gain`` times the centroid of the cloth seen on the head). Like
    the free-area rule both leave x alone: along the formation the hands hold the ring's ends,
    beside the head on either side, and the ring's centroid there shows the arcs' shape, not a
    misplaced opening; moving the team after it brings one hand to the head, and the descent
    then cannot get below the cut (measured: an x correction of 1.2 cm kept the hands of a
    centred team 4 cm above it)."""
    oracle_gain = 0.7
    """``ring_oracle``, ``cloth_centroid``: share of the ring's (estimated) offset corrected per
    step [-] ..."""
    oracle_tolerance_m = 0.01
    """... and the offset across the formation at which the opening counts as found [m]."""
    cloth_gain = 1.9
    """``cloth_centroid``: the ring's offset across the formation per metre of the offset of the
    cloth's centroid on the head [-]. Fitted on the coarse [sh] pg2 recordings of 2026-12-22
    to 24 (288 distinct snapshots of the centring, at least a tenth of the head seen, the ring
    on the crown; correlation 0.79, residual 1.2 cm; ``benchmarks/dressing_view_vs_ring.py``,
    docs/dressing.md) ..."""
    cloth_seen_min = 0.10
    """... and the fraction of the head's circle that must be seen for the estimate to count;
    below it the step goes down without a correction [-]."""
    dressing_steps = 14
    """Most dressing steps of one attempt (its time limit) [-]."""
    attempts = 3
    """Attempts before giving up [-]."""
    step_s = 0.15
    """Pause after each step, sensing [s]."""
    clearance_m = 0.012
    """The hands stay this far from the head's surface [m]."""
    _commanded: tuple[np.ndarray, float, float] | None = None
    """The last formation sent (centre, opening, yaw); ``run`` resets it per trial."""
    retreat_step_m = 0.02
    """A restart first backs the team straight up in steps of this [m]."""
    sideways_clear_m = 0.10
    """A restart whose rise the arms cannot finish (off the head's axis, near their reach) goes
    to the pre-position from where it stopped, if the hands are this far above the crown [m]."""
    _sideways_clear_z: float | None = None
    """The height above which that is allowed; ``run`` sets it per trial [m]."""
    release_wait_s = 1.5
    """After letting go, the shirt falls this long before MAN ends [s]."""
    release_lift_m = 0.10
    """After letting go, the hands go this far up [m] ..."""
    release_out_m = 0.05
    """... and this far outwards along the formation, in one move [m]; ``release_lift_m = 0``
    moves them out level (for a team whose arms touch the cloth: what lies on a hand goes up
    with it; the dressing team's do not)."""
    floor_sweep_m = 0.05
    """At the descent's floor, before letting go, the team moves this far to −y, then to +y, then
    back, so that each of the collar's free arcs in turn is pulled off the head and can drop
    past its widest part [m]; 0: no sweep."""
    sweep_step_m = 0.02
    """The sweep moves in steps of at most this [m]."""
    sweep_after_pull = True
    """With a ``floor_pull_m``: sweep after the pull, at its depth and opened formation, instead
    of at the floor before it (the held neck points lower, dragging each arc further down the
    head's side)."""
    floor_twist_rad = 0.25
    """Last, at the lowest point the team reached (the pull's depth, or the floor), the
    formation turns about the vertical through its centre this far one way, then the other,
    then back, in steps of ``twist_step_rad``: a ring held still on the head's sides by
    friction slides while it turns, and then the pull down moves it too (a cork twisted as it
    is drawn) [rad]; 0: no twist."""
    twist_step_rad = 0.05
    """The twist turns in steps of at most this [rad]."""
    floor_pull_m = 0.05
    """After the floor (and its sweep), the team opens to ``stretch`` times the neck width, where
    the hands pass beside the head lower down, and goes down to this far below the head's cut
    plane before letting go, pulling the collar past the head's lower half [m]; 0: lets go at
    the floor."""
    descent_below_cut_m = 0.05
    """The descent goes no lower than this below the head's cut plane [m]. Off the head's
    axis the hands clear it all the way down; before this bound (2026-12-24) such a descent went
    to the table top beside the head, 30 cm under its cut on the ``pedestals`` layout, and the
    release from there brought an arm to the head's stand (measured: [sh] pg2, seed 0,
    trial 1)."""
    pull_stretch_max = 1.40
    """The pull opens to ``stretch`` times the neck width, or, where the hands would not get
    down to the pull's depth so (the big head), to the narrowest formation up to this many
    times it that does (or gets lowest) [-]; equal to ``stretch``: no wider. (Measured, [bh]
    pg2 trial 1 of seed 0's run on the ``pedestals`` layout: held 1.05 A apart the hands stopped
    9 cm above the cut and the collar stayed on the crown; opened to 1.28 A the pull took it
    2 cm under the cut, round the head's axis.)"""
    flat_pinch_height_m = 0.004
    """ft, fd: GR1 closes with the tool centre point this far above the table top [m] ..."""
    pile_pinch_height_m = 0.025
    """... cr: this far, into the crumpled pile (the fingers pass through cloth) [m]."""
    pile_reach_tries = 40
    """cr: at most this many shirt pixels are tried for a pinch in the left hand's reach [-]."""
    carry_lift_m = 0.25
    """cr, ft, fd: the carry's first move lifts the pinch straight up to this height over the
    table top [m]."""
    approach_points = 3
    """MAN's first move goes up, then across, through this many waypoints each [-]. The hands
    stop at every waypoint (the pip build of ruckig), so more waypoints slow the move: with 8
    each the pg1 approach took 7.5 s; the joint-space bow between waypoints shrinks with the
    square of their spacing."""
    gr2_wait_s = 1.0
    """GR2 first waits this long for the shirt hanging from one hand to stop swinging [s]."""
    approach_m = 0.08
    """GR1 comes down onto its pose from this far above it [m]."""
    carry_side_x_m = -0.40
    """GR1 carries the shirt to the pg1 hold through this world x, clear of the head [m] ..."""
    carry_height_m = 0.65
    """... with the hand this high above the robots' bases (the shirt hangs clear of the table
    in every layout) [m]."""

    setup = TrialSetupCfg(hold_centre_xy_m=(0.0, -0.28), hold_clearance_m=0.06, lean_rad=0.5,
                          hold_base_z_m=DRESSING_BASE_Z_M)  # fmt: skip
    """pg1/pg2: the collar's neck points (where it meets the shoulder seams) are held, the shirt
    hanging between the robots and the head, its hem 6 cm above the robots' bases (above the
    table in the ``table`` layout, 19 cm above it on ``pedestals``: the hold stays where the arms
    were tuned to reach it)."""

    def planned_grasps(self, task: str, start: str) -> dict[str, tuple[float, float]]:
        """The collar's two neck points (fractions of the flat shirt's width and height)."""
        return {"left neck point": (0.40, 1.0), "right neck point": (0.60, 1.0)}

    def run(self, trial: TrialRun) -> None:
        """GR1 (cr, ft, fd), GR2 (all but pg2), then MAN; stops at the first phase it cannot do."""
        head, shirt = trial.knowledge.head(), trial.knowledge.garment()
        rng = trial.episode.spawn_rng()
        self._last_forces, self._commanded = None, None
        lying = get_start(trial.start).held_points == 0  # cr, ft, fd
        if lying and not self._first_collar(trial, shirt):
            return
        if trial.start != "pg2" and not self._second_collar(trial, shirt):
            return
        table_z = trial.episode.world.cfg.table.height_m
        if self.steer_by not in STEER_BY:
            raise ConfigError(f"steer_by must be one of {STEER_BY}, got {self.steer_by!r}")
        with trial.phase("MAN", 0):
            if self.steer_by == "ring_oracle":
                trial.episode.event("privileged_state", steer_by=self.steer_by)
            hover = self._hover_height(head, shirt, table_z)
            self._sideways_clear_z = head.planes(table_z)["crown"] + self.sideways_clear_m
            for attempt in range(self.attempts):
                if attempt and not any(trial.observe().holding.values()):
                    # both grasps slipped: nothing is left to dress with (the grippers tell)
                    trial.episode.event("grasps_lost", attempt=attempt + 1)
                    break
                trial.episode.event("dressing_attempt", attempt=attempt + 1)
                if self._attempt(trial, head, table_z, hover, rng):
                    break
            self._release(trial)

    # -- the team -------------------------------------------------------------------------------

    def _hover_height(self, head, shirt, table_z: float) -> float:
        crown = head.planes(table_z)["crown"]
        return crown + shirt.length_m - shirt.back_drop_m + self.hover_margin_m

    def _formation(self, centre, opening: float, yaw: float) -> dict[str, Pose]:
        """Hand poses: the left robot's hand at the formation's −x end, the right's at +x."""
        axis = np.array([np.cos(yaw), np.sin(yaw), 0.0])  # the formation axis (+x at yaw 0)
        c = np.asarray(centre, dtype=float)
        return {
            "left": team_pose(c - 0.5 * opening * axis, axis, self.tilt_rad),
            "right": team_pose(c + 0.5 * opening * axis, -axis, self.tilt_rad),
        }

    def _go(self, trial: TrialRun, centre, opening: float, yaw: float) -> None:
        trial.episode.move(self._formation(centre, opening, yaw))
        self._commanded = (np.array(centre, dtype=float), float(opening), float(yaw))

    def _approach(self, trial: TrialRun, centre, opening: float, yaw: float) -> None:
        """The first move to the pre-position: straight up to its height, then straight across.

        The hands go in step along straight lines (:meth:`Episode.move_path`), so the distance
        between them stays between its values at the ends of each line: the collar is never
        pulled wider than the hold it starts from or the formation it goes to. A joint-space
        move bows the hands' paths: measured from the pg1 hold after GR2 (the neck points
        1.13 A apart, the back neckline already taut), it pulled them to 1.25 A within 0.14 s;
        held by Task 3's patch pinches both hands read 36 N and the left one slipped. Where a
        waypoint is out of reach the joint-space move stands in (event ``approach_joint_space``).
        """
        targets = self._formation(centre, opening, yaw)
        paths = self.approach_paths(trial.observe().tool_positions_m, targets, yaw)
        try:
            trial.episode.move_path(paths)
            self._commanded = (np.array(centre, dtype=float), float(opening), float(yaw))
        except UnreachableError as error:
            trial.episode.event("approach_joint_space", error=str(error)[:300])
            self._go(trial, centre, opening, yaw)

    def approach_paths(self, start, targets, yaw: float, up_first: bool = True) -> dict:
        """Each hand's two straight lines from ``start`` to its formation pose in ``targets``.

        ``up_first``: up to the goal's height over the start, then across (what MAN's first
        move does); else across at the start's height to over the goal, then up (for probes:
        ``benchmarks/dressing_approach_probe.py``).
        """
        axis = np.array([np.cos(yaw), np.sin(yaw), 0.0])
        inward = {"left": axis, "right": -axis}
        s = np.linspace(0.0, 1.0, self.approach_points + 1)[1:]
        paths = {}
        for m, goal in targets.items():
            a, b = np.asarray(start[m], dtype=float), np.asarray(goal.position_m, dtype=float)
            corner = np.array([a[0], a[1], b[2]]) if up_first else np.array([b[0], b[1], a[2]])
            points = [a + k * (corner - a) for k in s] + [corner + k * (b - corner) for k in s]
            paths[m] = [team_pose(p, inward[m], self.tilt_rad) for p in points]
        return paths

    def _retreat(self, trial: TrialRun, hover: float) -> None:
        """Back out of an attempt: straight up to ``hover`` before anything moves sideways.

        The formation (centre xy, opening, yaw) is kept; the team rises in ``retreat_step_m``
        steps.

        A restart used to go from wherever the attempt stopped (low, off-centre, the opening
        narrowed) to the centred pre-position in one joint-space move, which swung a hand
        through the head (measured: −0.2 mm, 0.2 s after the first restart of the [sh] pg2
        trial). Going up first keeps the hands on the vertical lines that were clear below.
        """
        if self._commanded is None:
            return
        centre, opening, yaw = self._commanded
        while centre[2] < hover - 1e-6:
            up = centre.copy()
            up[2] = min(centre[2] + self.retreat_step_m, hover)
            try:
                self._go(trial, up, opening, yaw)
            except UnreachableError as error:
                # Off the head's axis the arms may not reach the hover's height. Well above the
                # crown the pre-position's sideways move is clear of the head: go from here.
                if self._sideways_clear_z is None or centre[2] < self._sideways_clear_z:
                    raise
                trial.episode.event("retreat_stopped", z_m=float(centre[2]), error=str(error))
                return
            centre = up

    def _forces(self, trial: TrialRun, obs=None) -> dict[str, np.ndarray] | None:
        """The estimated end-effector forces, the last ones that were measurements.

        Only a converged solve's reading (or one with nothing held) is a measurement; an
        unconverged one is never used, as for the recorded forces and the slips. None until the
        trial's first measurement.

        ``obs``: an observation made now, if one is at hand (each one renders the top view).
        """
        obs = trial.observe() if obs is None else obs
        if obs.forces_converged:
            self._last_forces = obs.ee_force_world_N or obs.wrist_force_world_N
        return self._last_forces

    def _too_strong(self, trial: TrialRun, obs=None) -> bool:
        """Whether the last measured force on either hand exceeds ``force_limit_n``.

        False before the trial's first measurement.
        """
        forces = self._forces(trial, obs)
        return forces is not None and any(
            np.linalg.norm(f) > self.force_limit_n for f in forces.values()
        )

    def _lowest(self, head, table_z: float, centre_xy, opening: float) -> float:
        """The lowest tool height at which neither hand comes within ``clearance_m`` of the head."""
        crown = head.planes(table_z)["crown"]
        zs = np.arange(crown + 0.10, table_z, -0.005)
        for z in zs:
            if self._hand_gap(head, table_z, (*centre_xy, z), opening, 0.0) < self.clearance_m:
                return float(z + 0.005)
        return float(zs[-1])

    def _hand_gap(self, head, table_z: float, centre, opening: float, yaw: float) -> float:
        """The smallest distance of either hand (finger tips, hand body) from the head [m]."""
        from clothlab.platform.head_scene import head_distance

        axis = np.array([np.cos(yaw), np.sin(yaw), 0.0])
        gap = np.inf
        for side in (-1.0, 1.0):
            tcp = np.asarray(centre, dtype=float) + 0.5 * side * opening * axis
            lean = side * np.sin(self.tilt_rad) * axis + np.array([0, 0, np.cos(self.tilt_rad)])
            capsule = tcp + HAND_CAPSULE_OFFSET_M * lean
            d_hand = head_distance(head, table_z, capsule[None])[0][0] - HAND_CAPSULE_RADIUS_M
            d_tip = head_distance(head, table_z, tcp[None])[0][0] - FINGER_HALF_WIDTH_M
            gap = min(gap, d_hand, d_tip)
        return float(gap)

    def _attempt(self, trial: TrialRun, head, table_z: float, hover: float, rng) -> bool:
        """One attempt from the pre-position; True when the team got down past the head."""
        shirt = trial.knowledge.garment()
        hx, hy = head.xy_m
        crown = head.planes(table_z)["crown"]
        wide = self.stretch * shirt.neck_width_m
        self._retreat(trial, hover)
        centre, opening, yaw = np.array([hx, hy, hover]), wide, 0.0
        if self._commanded is None:  # from the hold the start or GR2 left the hands in
            self._approach(trial, centre, opening, yaw)
        else:
            self._go(trial, centre, opening, yaw)
        trial.episode.wait(self.step_s)
        base = self._forces(trial)  # None before the first measurement: then the first one
        ring = crown + 0.5 * shirt.front_drop_m  # the hands' height with the ring at the crown
        touched = False
        while centre[2] > ring + 1e-6:  # 2. down: the head meets the hem, rises in the shirt
            centre[2] = max(centre[2] - 0.02, ring)
            self._go(trial, centre, opening, yaw)
            trial.episode.wait(self.step_s)  # read the forces at rest, not while moving
            obs = trial.observe()
            f = self._forces(trial, obs)  # a reading is replaced, never changed in place
            base = f if base is None else base
            if (
                not touched
                and f is not None
                and any(abs(f[m][2] - base[m][2]) > self.contact_force_n for m in f)
            ):
                trial.episode.event("head_contact", z_m=float(centre[2]))
                touched = True
            if self._too_strong(trial, obs):
                trial.episode.event("dressing_restart", reason="force")
                return False
        floor = self._lowest(head, table_z, (hx, hy), wide)
        guided = self.steer_by in ("ring_oracle", "cloth_centroid")  # by the ring's offset
        for _ in range(self.dressing_steps):  # 3. centre the opening on the head
            obs = trial.observe()  # one picture and one force reading per step
            if self._too_strong(trial, obs):
                trial.episode.event("dressing_restart", reason="force")
                return False
            left, right = self._free_halves(obs, head, yaw)
            offset, record = self._opening_offset(trial, obs, head) if guided else (None, {})
            # the simulated ring's offset, for the analysis only: what every picture measure
            # is judged against (only ``ring_oracle`` steers by it)
            truth = [float(v) for v in self._ring_offset(trial, head)]
            trial.episode.event(
                "centring", free=[left, right], rim_cloth=self._rim_cloth(obs, head, yaw),
                y_m=float(centre[1]), z_m=float(centre[2]), ring_offset_m=truth, **record,
            )  # fmt: skip  # the loop's record: does the team move the opening towards the head?
            if self.steer_by == "none":
                ready = True
            elif guided:
                ready = offset is not None and abs(offset) <= self.oracle_tolerance_m
            else:
                ready = self.opening_ready(left, right)
            if ready:
                trial.episode.event("opening_found", free=[left, right], z_m=float(centre[2]))
                break
            wiggle = rng.normal(0.0, self.wiggle_m, 2)
            reach = self.centre_range_m
            if guided:  # no estimate (the head hidden): down without a correction
                move = 0.0 if offset is None else -self.oracle_gain * offset
            else:
                move = centring_move(left, right, self.centre_gain_m)
            centre[1] = np.clip(centre[1] + move + wiggle[0], hy - reach, hy + reach)
            centre[2] = max(centre[2] - self.step_down_m + wiggle[1], floor)
            yaw = float(np.clip(yaw + rng.normal(0.0, self.wiggle_yaw_rad), -0.2, 0.2))
            opening -= self.stretch_step * shirt.neck_width_m
            if opening < self.stretch_min * shirt.neck_width_m:
                opening = wide
            self._go(trial, centre, opening, yaw)
            trial.episode.wait(self.step_s)
        else:
            trial.episode.event("dressing_restart", reason="time")
            return False
        return self._descend(trial, head, table_z, centre, rng)  # 4. down past the head

    def opening_ready(self, left: float, right: float) -> bool:
        """Both halves' free fractions reach ``free_fraction`` and differ by ``free_balance``."""
        return min(left, right) >= self.free_fraction and abs(left - right) <= self.free_balance

    def _descend(self, trial: TrialRun, head, table_z: float, centre, rng) -> bool:
        """Down past the head from where the centring left the team, wiggling; True if done.

        The team keeps the centred xy: the opening sits over the head there, not where the
        head's own centre is (the collar hangs off-centre between the neck points, the front
        drop being deeper than the back's). The descent used to jump back to the head's xy,
        undoing the centring (measured: the [sh] pg2 trial found the opening with the team
        0.9 cm off the head's centre, then went down from the head's centre; the shirt ended
        beside the head).
        """
        centre = np.array(centre, dtype=float)
        shirt = trial.knowledge.garment()
        opening = self._descent_opening(head, table_z, centre[:2], shirt.neck_width_m)
        floor = self._descent_floor(head, table_z, centre[:2], opening)
        trial.episode.event("descent", opening_m=opening, floor_m=floor)
        while centre[2] > floor + 1e-6:
            if self._too_strong(trial):
                trial.episode.event("dressing_restart", reason="force")
                return False
            centre[2] = max(centre[2] - 0.02, floor)
            yaw = float(rng.normal(0.0, 0.5 * self.wiggle_yaw_rad))
            wiggle = np.array([0.0, rng.normal(0.0, self.wiggle_m), 0.0])
            self._go(trial, centre + wiggle, opening, yaw)
        late = self.sweep_after_pull and self.floor_pull_m > 0.0  # then _pull_down sweeps
        if not late and not self._sweep(trial, head, table_z, centre, opening):
            return False
        if self.floor_pull_m > 0.0:
            return self._pull_down(trial, head, table_z, centre, shirt.neck_width_m, opening)
        return self._twist(trial, head, table_z, centre, opening)

    def _twist(self, trial: TrialRun, head, table_z: float, centre, opening: float) -> bool:
        """The twist where the team stands (``floor_twist_rad``); False if a force restarts.

        Each way it turns only as far as the hands stay ``clearance_m`` from the head.
        """
        if self.floor_twist_rad <= 0.0:
            return True
        trial.episode.event("floor_twist", twist_rad=self.floor_twist_rad, z_m=float(centre[2]))
        turn = self.floor_twist_rad
        return self._stepped(
            trial, (turn, -turn, 0.0), self.twist_step_rad,
            lambda yaw: self._go(trial, centre, opening, yaw),
            lambda yaw: self._hand_gap(head, table_z, centre, opening, yaw) >= self.clearance_m,
        )  # fmt: skip

    def _sweep(self, trial: TrialRun, head, table_z: float, centre, opening: float) -> bool:
        """The sweep where the team stands: to −y, to +y, back; False if a force restarts.

        Each way it goes only as far as the hands stay ``clearance_m`` from the head: from a
        team on the head's axis that is all the way (the head is round), but from one off it,
        low beside the head, a sweep across the axis would bring a hand into it (measured: the
        left hand at the stand, [sh] pg2 seed-0 trial 1, the team 4.4 cm off the axis, 5 cm
        under the cut). Nothing happens without a ``floor_sweep_m``.
        """
        if self.floor_sweep_m <= 0.0:
            return True
        trial.episode.event("floor_sweep", sweep_m=self.floor_sweep_m, z_m=float(centre[2]))

        def at(y: float) -> np.ndarray:
            return centre + np.array([0.0, y, 0.0])

        # in steps of at most sweep_step_m: one joint-space move across the head can bring an arm
        # into it (measured: 8 cm each way, one move from -y to +y)
        side = self.floor_sweep_m
        return self._stepped(
            trial, (-side, side, 0.0), self.sweep_step_m,
            lambda y: self._go(trial, at(y), opening, 0.0),
            lambda y: self._hand_gap(head, table_z, at(y), opening, 0.0) >= self.clearance_m,
        )  # fmt: skip

    def _stepped(self, trial: TrialRun, ends, step: float, go, clear=None) -> bool:
        """From 0 through each of ``ends`` in turn, ``go(v)`` in increments of at most ``step``.

        Towards each end it stops at the last ``v`` for which ``clear(v)`` holds, if any fails
        (an event ``floor_step_limited`` says where). Pauses ``step_s`` at each end; False as
        soon as a force restarts the attempt.
        """
        at = 0.0
        for end in ends:
            n = max(1, int(np.ceil(abs(end - at) / step - 1e-9)))
            for v in np.linspace(at, end, n + 1)[1:]:
                if clear is not None and not clear(float(v)):
                    trial.episode.event("floor_step_limited", towards=float(end), at=at)
                    break
                if self._too_strong(trial):
                    trial.episode.event("dressing_restart", reason="force")
                    return False
                go(float(v))
                at = float(v)
            trial.episode.wait(self.step_s)
        return True

    def _pull_down(
        self, trial: TrialRun, head, table_z: float, centre, neck_w: float, opening: float
    ) -> bool:
        """From the floor, open to ``stretch`` and go down to ``floor_pull_m`` below the cut.

        The descent's narrow formation keeps the hands above the cut plane (they would meet the
        head's lower half); opened to ``stretch`` they pass beside it further down. The team
        opens at the floor first (the hands move away from the head), then goes down in 2 cm
        steps, as far as the opened hands clear the head. Where they do not clear it even at
        the floor (the big head), the team stays. With ``sweep_after_pull`` the sweep follows,
        at the pull's depth and opening (at the floor with the descent's ``opening`` where the
        pull was skipped). True unless a force restarts the attempt.
        """
        centre = np.array(centre, dtype=float)
        wide = self._pull_opening(head, table_z, centre[:2], neck_w)
        target = max(head.planes(table_z)["cut"] - self.floor_pull_m,
                     self._lowest(head, table_z, centre[:2], wide))  # fmt: skip
        if target >= centre[2] - 1e-6:
            trial.episode.event("floor_pull", opening_m=wide, z_m=float(centre[2]), skipped=True)
            if self.sweep_after_pull and not self._sweep(trial, head, table_z, centre, opening):
                return False
            return self._twist(trial, head, table_z, centre, opening)
        trial.episode.event("floor_pull", opening_m=wide, z_m=float(target), skipped=False)
        self._go(trial, centre, wide, 0.0)
        while centre[2] > target + 1e-6:
            if self._too_strong(trial):
                trial.episode.event("dressing_restart", reason="force")
                return False
            centre[2] = max(centre[2] - 0.02, target)
            self._go(trial, centre, wide, 0.0)
        trial.episode.wait(self.step_s)
        if self.sweep_after_pull and not self._sweep(trial, head, table_z, centre, wide):
            return False
        return self._twist(trial, head, table_z, centre, wide)

    def _descent_floor(self, head, table_z: float, centre_xy, opening: float) -> float:
        """The descent's lowest tool height [m].

        As low as the hands clear the head, but no lower than ``descent_below_cut_m`` under
        its cut plane.
        """
        cut = head.planes(table_z)["cut"]
        return max(self._lowest(head, table_z, centre_xy, opening), cut - self.descent_below_cut_m)

    def _pull_opening(self, head, table_z: float, centre_xy, neck_width_m: float) -> float:
        """The pull's formation: ``stretch`` times the neck width, wider where needed [m].

        Searched from ``stretch`` up to ``pull_stretch_max`` in steps of 0.01: the first whose
        hands clear the head down to the pull's depth, else the one that gets them lowest. Held
        wider, the collar's arcs straighten between the hands and must stretch round the head
        to pass it (the ``hm-s`` ring of 0.417 m spans at most 0.209 m between its neck points).
        """
        depth = head.planes(table_z)["cut"] - self.floor_pull_m
        best, best_z = self.stretch * neck_width_m, np.inf
        for f in np.arange(self.stretch, max(self.stretch, self.pull_stretch_max) + 1e-9, 0.01):
            z = self._lowest(head, table_z, centre_xy, f * neck_width_m)
            if z <= depth + 1e-9:
                return float(f * neck_width_m)
            if z < best_z - 1e-9:
                best, best_z = float(f * neck_width_m), z
        return best

    def _descent_opening(self, head, table_z: float, centre_xy, neck_width_m: float) -> float:
        """The descent's formation: the narrowest whose hands still get below the cut [m].

        Searched from ``stretch_min`` up to ``stretch`` times the neck width, against the
        head's cut plane (the lower plane of its top part).

        Held by its neck points, the collar is about an ellipse whose width across the
        formation shrinks as the hands part. The ``hm-s`` collar (0.417 m, from its measures)
        held 1.05 A = 16.2 cm apart is 10.0 cm across, 2 mm more on each side than the small
        head (9.6 cm); every measured small-head trial that went down so ended with the shirt
        beside the head (docs/dressing.md). At 0.95 A, the narrowest at which the hands clear
        the small head down past its cut plane (the team over its axis), it is 11.9 cm across.
        Where no opening in the range gets the hands below the cut (the big head, wider than
        the collar can span between hands that pass beside it), the descent keeps ``stretch``.
        """
        cut = head.planes(table_z)["cut"]
        for f in np.arange(self.stretch_min, self.stretch + 1e-9, 0.01):
            if self._lowest(head, table_z, centre_xy, f * neck_width_m) < cut:
                return float(f * neck_width_m)
        return float(self.stretch * neck_width_m)

    def _free_halves(self, obs, head, yaw: float) -> tuple[float, float]:
        from clothlab.protocols.baselines.vision import head_free_halves

        return head_free_halves(obs, head.xy_m, head.head.radius_m, yaw + np.pi / 2)

    def _opening_offset(self, trial: TrialRun, obs, head) -> tuple[float | None, dict]:
        """The opening's offset from the head's axis across the formation (world y) [m].

        By ``steer_by``: the simulated ring (``ring_oracle``) or the top view's cloth on the
        head (``cloth_centroid``; None where less than ``cloth_seen_min`` of the head is seen
        or no cloth lies on it). Also what the centring event records of it.
        """
        if self.steer_by == "ring_oracle":  # the centring event records the offset itself
            return float(self._ring_offset(trial, head)[1]), {}
        from clothlab.protocols.baselines.vision import head_cloth_centroid

        cloth, seen = head_cloth_centroid(obs, head.xy_m, head.head.radius_m)
        at = None if cloth is None else [float(v) for v in cloth]
        detail = {"head_seen": seen, "cloth_offset_m": at}
        if cloth is None or seen < self.cloth_seen_min:
            return None, detail
        return self.cloth_gain * float(cloth[1]), detail

    def _ring_offset(self, trial: TrialRun, head) -> np.ndarray:
        """``ring_oracle``: the simulated neck ring's centroid minus the head's axis, x, y [m]."""
        world = trial.episode.world
        return ring_offset(world.positions(), world.mesh.neck_ring, head.xy_m)

    def _rim_cloth(self, obs, head, yaw: float) -> list[float]:
        """Cloth fraction just outside each half of the head's circle, as the centring records it.

        Not used to steer yet: it may tell the opening over the head from a panel's edge.
        """
        from clothlab.protocols.baselines.vision import head_rim_cloth_halves

        halves = head_rim_cloth_halves(obs, head.xy_m, head.head.radius_m, yaw + np.pi / 2)
        return [float(v) for v in halves]

    def _release(self, trial: TrialRun) -> None:
        """Let go, move the hands out of the way, let the shirt fall."""
        ep = trial.episode
        for m in ("left", "right"):
            if ep.hands[m].closed:
                ep.open(m)
        obs = trial.observe()
        out = {"left": -1.0, "right": 1.0}
        away = {}
        for m, p in obs.tool_positions_m.items():
            x_out = np.array([out[m], 0.0, 0.0])
            target = p + self.release_lift_m * _Z + self.release_out_m * x_out
            away[m] = team_pose(target, -x_out, self.tilt_rad)
        with contextlib.suppress(ClothlabError):  # else the hands stay; the shirt is free anyway
            ep.move(away)
        ep.wait(self.release_wait_s)

    # -- cr, ft, fd -------------------------------------------------------------------------------

    def _first_collar(self, trial: TrialRun, shirt) -> bool:
        """GR1: the left hand pinches at a pre-defined pose, then carries the shirt to pg1's hold.

        See :mod:`~clothlab.protocols.baselines.dressing_grasp`.
        """
        from clothlab.protocols.baselines.dressing_grasp import predicted_neck_point

        ep = trial.episode
        table_z = ep.world.cfg.table.height_m
        with trial.phase("GR1", 0):
            if trial.start == "cr":  # the pile's middle, seen from above (its colour is known)
                z = table_z + self.pile_pinch_height_m
                xy = self._pile_point(trial, z)
            else:  # the collar's neck point on the left robot's side (−x)
                centre, yaw = trial.knowledge.cloth_pose()
                xy = predicted_neck_point(shirt, trial.start, centre, yaw, -1.0)
                z = table_z + self.flat_pinch_height_m
            target = np.array([xy[0], xy[1], z])
            ep.event("grasp_target", phase="GR1", member="left", position_m=target.tolist())
            try:
                for p in (target + self.approach_m * _Z, target):
                    ep.move(trial.grasp_poses({"left": p}))
                if not ep.close("left"):
                    return False
                self._carry_to_hold(trial, target, table_z, shirt)
            except ClothlabError as error:
                ep.event("unreachable", phase="GR1", segment=0, error=str(error))
                return False
            ep.wait(self.setup.settle_s)
        return True

    def _pile_point(self, trial: TrialRun, z: float) -> np.ndarray:
        """cr: the seen shirt's middle, or the shirt pixel nearest it that the left hand reaches.

        A pixel is reached when the pinch at height ``z``, the pose ``approach_m`` above it and
        the carry's lift over it are (:meth:`Episode.reachable`). The middle itself first; a
        pile that slid out of the left Panda's reach (measured: in 2 of 3 [sh] cr trials a GR1
        move stopped 7.7 cm and 2.6 mm short of its target) is pinched at its nearest reachable
        pixel, tried in order of distance from the middle (at most ``pile_reach_tries`` of
        them, evenly spread over that order). If none is reachable, the middle (the move then
        fails as unreachable).
        """
        from clothlab.cloth.garment_start import DROP_XY_M
        from clothlab.protocols.baselines.vision import cloth_points

        obs = trial.observe()
        seen = cloth_points(obs)
        if not len(seen):
            return np.asarray(DROP_XY_M, dtype=float)  # nothing seen: where it was dropped
        lift = self.carry_lift_m - self.pile_pinch_height_m  # the carry's first waypoint
        middle = seen.mean(axis=0)
        order = np.argsort(np.linalg.norm(seen - middle, axis=1), kind="stable")
        step = max(1, len(order) // self.pile_reach_tries)
        ups = (lift, self.approach_m, 0.0)
        for k in (order[0], *order[step::step]):
            point = np.array([*seen[k], z])
            poses = [trial.grasp_poses({"left": point + up * _Z}) for up in ups]
            if all(trial.episode.reachable(pose) for pose in poses):
                if k != order[0]:
                    shift = float(np.linalg.norm(seen[k] - seen[order[0]]))
                    trial.episode.event("pile_point_in_reach", phase="GR1", shift_m=shift)
                return seen[k]
        return seen[order[0]]

    def _carry_to_hold(self, trial: TrialRun, picked, table_z: float, shirt) -> None:
        """From the pinch to the pg1 hold (the setup's), the shirt kept off the head.

        Up 25 cm; out to ``carry_side_x_m`` and back towards the robots, the shirt dragging on
        the table; up to ``carry_height_m``, where the hanging shirt clears the table; forward
        past the head on its −x side; across to above the hold; down into the hold's pose. (A
        path at the hold's height dragged the shirt's far part over the head: measured in the
        first ft trial, the other neck point stayed behind the head on the table.) Each
        waypoint is in the left Panda's reach from the pinches of all three lying starts.
        """
        path, hold = self.carry_waypoints(picked, table_z, shirt)
        for point in path:
            trial.episode.move(trial.grasp_poses({"left": point}))
        trial.episode.move({"left": hold})

    def carry_waypoints(self, picked, table_z: float, shirt) -> tuple[list[np.ndarray], Pose]:
        """The carry's tool positions (the tool pointing down) and the pg1 hold's pose."""
        setup, x_side = self.setup, self.carry_side_x_m
        base_z = hold_base_z(setup, table_z)
        high = base_z + self.carry_height_m
        lift = min(shirt.length_m + setup.hold_clearance_m, setup.hold_height_max_m)
        hold = np.array([*setup.hold_centre_xy_m, base_z + lift])
        path = [
            (picked[0], picked[1], table_z + self.carry_lift_m),
            (x_side, min(picked[1], 0.15), table_z + 0.40),
            (x_side, 0.06, high),
            (x_side, hold[1], high),
            (hold[0], hold[1], high),
        ]
        return [np.array(p) for p in path], team_pose(hold, [1.0, 0.0, 0.0], setup.lean_rad)

    # -- pg1 --------------------------------------------------------------------------------------

    def second_collar_poses(self, held, shirt, start: str = "pg1") -> list[Pose]:
        """GR2's blind right-hand poses from the left hand's position: the approach, the pinch.

        The pinch of :func:`gr2_pinch`, approached from 6 cm above or, ``along_axis``, 6 cm back
        along the tool's axis.

        pg1: hung from one neck point, the shirt swings and its collar sags. Measured on the
        coarse ``hm-s`` pg1 start of the ``pedestals`` layout with Task 3's patch pinch
        (:func:`~clothlab.protocols.runner.patch_pinch`), the other neck point lies
        (0.74, 0.23, −0.79) A from the holding hand after the setup's 0.5 s, swings through
        (0.84, 0.22, −0.75) A at 1.5 s and rests at (0.78, 0.01, −0.82) A from 2.75 s on (trial
        seeds 1 and 3 agree to 0.01 A). GR2 waits ``gr2_wait_s``, and its pinch, at
        (0.78, 0, −0.82) A, closes after 3 s, coming down from 6 cm above with the hand leaning
        ``tilt_rad``, its wrist out at +x: the paper's "downward motion along the collar".
        (Until 2026-12-24 a single held vertex let the shirt spin about the vertical at 13°/s,
        so no blind pose could meet the point: the pinch at (0.40, −0.30, −0.92) A, set from a
        spinning shirt's earlier swing, caught nothing in 3 of 3 trials per head that day.)
        """
        pinch_cfg = gr2_pinch(start)
        tilt = self.tilt_rad if pinch_cfg.tilt_rad is None else pinch_cfg.tilt_rad
        pinch = np.asarray(held, dtype=float) + shirt.neck_width_m * np.asarray(pinch_cfg.offset_a)
        inward = np.asarray(pinch_cfg.inward, dtype=float)
        if pinch_cfg.along_axis:
            axis = np.sin(tilt) * inward / np.linalg.norm(inward) - np.cos(tilt) * _Z
            above = pinch - 0.06 * axis
        else:
            above = pinch + 0.06 * _Z
        return [team_pose(p, inward, tilt) for p in (above, pinch)]

    def _second_collar(self, trial: TrialRun, shirt) -> bool:
        """GR2: the right hand pinches the right neck point from a pre-defined pose (blind)."""
        with trial.phase("GR2", 0):
            trial.episode.wait(self.gr2_wait_s)  # the hanging shirt's swing dies down
            held = trial.observe().tool_positions_m["left"]
            try:
                for pose in self.second_collar_poses(held, shirt, trial.start):
                    trial.episode.move({"right": pose})
            except ClothlabError as error:
                trial.episode.event("unreachable", phase="GR2", segment=0, error=str(error))
                return False
            if not trial.episode.close("right"):
                return False
        return True

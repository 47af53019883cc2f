"""Baseline Task 1: two TIAGos carry a held tablecloth edge across the table with their bases.

The paper's spreading baseline grasped two corners of the tablecloth, one per TIAGo, and then
"moved across the table" with the robots' bases. This counterpart does that from the
pre-grasped start:

- **Setup** (:attr:`StrategyTableclothSpread.setup`): the robots stand beyond the table's short
  ends in front of its front long side (team ``tiago-pair-spread``) and hold the corners of the
  tablecloth's long edge 0.20 m in front of the table, 0.45 m above the table top; the cloth
  hangs to the floor, the rest of it lying on the floor away from the table.
- **pg2, MAN**: both bases drive straight forward, the arms holding still, until the held edge
  is just past the table's far long side: the cloth is dragged up over the near edge and across
  the top. Then the hands lay the edge down along a straight line to the table top's height,
  the cloth's side drop (``(c_w − t_w) / 2``) beyond the far side: the sheet between the hands
  and the near edge lies down flat and pulls the near side's overhang up to the same drop. The
  grippers open, the held edge falls over the far edge, the hands back away and the cloth
  settles.

Measured on the coarse preset, and why it is done this way: dragged low (0.10 m above the
table, straight to the final position) the middle of the held edge lagged 0.2 m behind the
corners — the table's and the floor's friction pull the cloth back and the coarse mesh is held
at one vertex per corner, which stretches (up to 27 % at the held vertex; 19 % at a 4× physics
rate) — and after the release the heavier near side pulled the cloth back off the table
(33 % covered). Carried high, the held edge stays straight (the drag acts lower on the sheet);
lowering it vertically past the far edge instead of along the laying line left the near side
hanging to the floor, and the released cloth slid back until 1 cm hung at the far side.

Only the sizes of the cloth and the table are used (the paper's baseline knew them too): the
crossing distance and the drop come from them. pg1, cr and fd are not attempted yet; the runner
refuses them (the paper's baseline reached 60 % on pg1 and 0 % on cr and fd).

Assumptions used: table position (where its far edge is), tablecloth dimensions, and tablecloth
colour (the top camera segments it to see the middle of the held edge) — 3 of 6.
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from clothlab.errors import ClothlabError
from clothlab.protocols.setup import TrialSetupCfg
from clothlab.protocols.strategy import Strategy, TrialRun

_UP = np.array([0.0, 0.0, 1.0])


class StrategyTableclothSpread(Strategy):
    """The Task 1 baseline (see the module docstring)."""

    name = "tablecloth-spread"
    description = "Task 1 baseline: TIAGo pair drives a held long edge across the table"
    team = "tiago-pair-spread"
    supports: ClassVar[dict[str, tuple[str, ...]]] = {"tablecloth": ("pg2", "pg1")}
    assumptions = frozenset({"table_position", "cloth_dimensions", "cloth_color"})
    setup = TrialSetupCfg(hold_centre_xy_m=(0.0, -0.55), hold_height_max_m=0.45)
    cross_past_m = 0.05
    """The carried edge stops this far beyond the table's far long side [m] ..."""
    lay_height_m = 0.05
    """... and is laid to this height above the table top [m] ..."""
    lay_points = 6
    """... along a straight line of this many waypoints [-]."""
    drive_speed_m_s = 0.3
    """Top speed of the bases while dragging the cloth [m/s]."""
    drive_accel_m_s2 = 0.3
    """Largest acceleration of the bases while dragging [m/s²]."""
    pull_tries = 2
    """Corrections of the middle's sag (:meth:`_pull_middle`) [-] ..."""
    pull_tolerance_m = 0.03
    """... made when the middle falls short by more than this [m] ..."""
    pull_max_m = 0.35
    """... by at most this much in all [m]."""
    settle_s = 2.5
    """Time the released cloth is given to come to rest before MAN ends [s]."""

    start_setups: ClassVar[dict] = {
        "pg1": TrialSetupCfg(
            hold_centre_xy_m=(0.0, -0.55), hold_height_max_m=0.45, pg1_offset_m=1.0
        )
    }
    """pg1: the left robot holds the corner 1.0 m left of the table's centre line."""
    trace_start_m = 0.40
    """pg1, GR2: the second hand grasps the long edge this far from the held corner [m] ..."""
    trace_grip_n = 5.0
    """... squeezing this lightly while it traces the edge, so that the edge slides through [N]
    (slip bound ``2 μ F_g`` = 8 N) ..."""
    trace_speed_m_s = 0.2
    """... driving at this speed [m/s]."""
    turn_rate_rad_s = 0.2
    """pg1: the tracing robot turns this fast under its held hand (TIAGo's torso, 0.07 m/s,
    limits the whole-body motion: 0.3 rad/s needed it slightly faster) [rad/s]."""
    station_reach_m = 0.50
    """pg1: the tracing robot drives with its hand this far to its left [m]."""

    def planned_grasps(self, task: str, start: str) -> dict[str, tuple[float, float]]:
        """The two corners of a long edge (material (u, v) fractions from the -u-v corner)."""
        return {"GR1": (0.0, 0.0), "GR2": (1.0, 0.0)}

    def run(self, trial: TrialRun) -> None:
        """pg2: MAN — carry the held edge across, lay it a side drop past the far side, release."""
        table = trial.knowledge.table()
        length, width = trial.knowledge.cloth_size_m()
        drop = 0.5 * (width - table.width_m)  # a centred spread hangs this far on each side
        if trial.start == "pg1" and not self._trace_edge(trial, length, width):
            return
        with trial.phase("MAN", 0):
            if trial.start == "pg1":
                self._square_up(trial, length)
            self._cross(trial, 0.5 * table.width_m + self.cross_past_m)
            self._lay(trial, 0.5 * table.width_m + drop, table.height_m + self.lay_height_m)
            self._pull_middle(trial, 0.5 * table.width_m + drop)
            self._release(trial)

    # -- motions -------------------------------------------------------------------------------

    def _trace_edge(self, trial: TrialRun, length: float, width: float) -> bool:
        """pg1, GR2: grasp the long edge next to the held corner and trace it to the corner.

        The edge point is assumed at a fixed place relative to the holding hand (as the paper's
        baseline assumed): a cloth hung from a corner hangs with its diagonal vertical, so the
        long edge leaves the corner at ``atan(c_w / c_l)`` from the vertical. The right robot
        drives there facing +x with its hand reaching to its left, pinches the edge lightly
        (``slide``), drives on along +x until its hand is the cloth's length from the held
        corner, squeezes, and turns to face +y with its hand held still (whole-body motion).
        """
        ep = trial.episode
        with trial.phase("GR2", 0):
            corner = trial.observe().tool_positions_m["left"]
            theta = np.arctan2(width, length)
            p = corner + self.trace_start_m * np.array([np.sin(theta), 0.0, -np.cos(theta)])
            y_base = float(p[1]) - self.station_reach_m
            try:
                ep.drive({"right": ep.motion.base_goal("right", (p[0] + 0.1, y_base), 0.0)})
                ep.move(trial.grasp_poses({"right": p}))
                ep.hands["right"].set_grip(self.trace_grip_n, slip="slide")
                if not ep.close("right"):
                    return False
                end = (float(corner[0]) + length + 0.1, y_base)
                goal = {"right": ep.motion.base_goal("right", end, 0.0)}
                ep.drive(goal, v_max_m_s=self.trace_speed_m_s, a_max_m_s2=self.drive_accel_m_s2)
                hand = ep.hands["right"]
                hand.set_grip(hand.spec.gripper.grip_force_n, slip="release")
                if not hand.vertices.size:
                    return False
                here = ep.motion.base_pose("right")
                turned = (here[0], here[1], here[2] + 0.5 * np.pi)
                ep.drive({"right": turned}, hold=["right"], w_max_rad_s=self.turn_rate_rad_s)
            except ClothlabError as error:
                ep.event("unreachable", phase="GR2", segment=0, error=str(error)[:300])
                return False
        return True

    def _square_up(self, trial: TrialRun, length: float) -> None:
        """Hold the traced edge straight, centred on the table, as pg2 starts."""
        hands = trial.observe().tool_positions_m
        y, z = np.mean([p[1] for p in hands.values()]), np.mean([p[2] for p in hands.values()])
        half = 0.5 * length
        trial.episode.move(trial.grasp_poses({"left": np.array([-half, y, z]),
                                               "right": np.array([half, y, z])}))  # fmt: skip
        trial.episode.wait(0.5)

    def _cross(self, trial: TrialRun, y_stop: float) -> None:
        """Drive every base along world +y until its hand reaches ``y_stop``."""
        ep = trial.episode
        goals = {}
        for m, p in trial.observe().tool_positions_m.items():
            x, y, heading = ep.motion.base_world_pose(m)
            goals[m] = ep.motion.base_goal(m, (x, y + y_stop - float(p[1])), heading)
        ep.drive(goals, v_max_m_s=self.drive_speed_m_s, a_max_m_s2=self.drive_accel_m_s2)

    def _lay(self, trial: TrialRun, y: float, z: float) -> None:
        """Move the hands along straight lines to world ``y`` and height ``z``."""
        hands = trial.observe().tool_positions_m
        goal = {m: np.array([p[0], y, z]) for m, p in hands.items()}
        s = np.linspace(0.0, 1.0, self.lay_points + 1)[1:]
        paths = {
            m: [trial.grasp_poses({m: p + k * (goal[m] - p)})[m] for k in s]
            for m, p in hands.items()
        }
        trial.episode.move_path(paths)

    def _pull_middle(self, trial: TrialRun, y_goal: float) -> None:
        """Drive on while the cloth, seen from above, ends short of ``y_goal`` in the middle.

        Held at its corners only, the edge sags in the middle, and the far drop at the middle
        comes out short. The top camera sees where the cloth ends in the middle column; while
        that is short of the goal, the bases drive on by the shortfall (at most ``pull_max_m``
        in all, ``pull_tries`` times). A middle that sags down over the far edge ends at the
        edge in the top view, so the correction then goes to its bound (measured on the coarse
        preset: E_l 27 % without it, 6 % with it, E_w 69 % either way, one trial each).
        """
        from clothlab.protocols.baselines.vision import far_edge_y

        ep, pulled = trial.episode, 0.0
        for _ in range(self.pull_tries):
            y_mid = far_edge_y(trial.observe(), 0.0, 0.0)
            short = y_goal - y_mid if y_mid is not None else 0.0
            step = min(short, self.pull_max_m - pulled)
            if step < self.pull_tolerance_m:
                return
            hands = trial.observe().tool_positions_m
            self._cross(trial, float(np.mean([p[1] for p in hands.values()])) + step)
            pulled += step
            ep.event("pull", shortfall_m=float(short), step_m=float(step))

    def _release(self, trial: TrialRun) -> None:
        ep = trial.episode
        for m in ep.hands:
            ep.open(m)
        ep.wait(0.3)
        hands = trial.observe().tool_positions_m
        away = {m: p + np.array([0.0, -0.10, 0.15]) for m, p in hands.items()}  # up, back
        ep.move(trial.grasp_poses(away))
        ep.wait(self.settle_s)

"""Baseline Task 2: two Pandas fold the towel in half, then try the second and third folds.

The paper's folding baseline replayed a demonstrated motion per robot, synchronised, from two
grasped corners. This counterpart does the same with a scripted motion:

- **pg2** (the robots hold the corners of a long edge, the towel hanging): carry the towel over
  the table's far half, then move the hands down and towards the front along a straight line so
  the towel lays itself down flat (the hands' horizontal travel equals the laid length), then
  fold: both hands swing the held edge over an arc onto the opposite edge and release it.
- **ft** (flat on the table): GR1 and GR2 pinch the two corners of the front long edge — found
  from the towel's known position and size — then the same fold.
- **pg1** (the left robot holds the long edge's first corner, the towel hanging below it):
  GR2 — the right hand pinches the towel near the long edge's other corner: where the towel
  reaches farthest towards it in the top view, at the height the towel's size gives (a cloth
  hung from a corner hangs with its diagonal vertical), 5 cm inside; then MAN — the hands spread
  the long edge horizontally above the table, and go on as from pg2.
- **cr** (crumpled on the table): GR1 — the left hand pinches the seen towel point nearest its
  robot and lifts it to the pg1 hold; then as pg1. A towel lifted by an arbitrary point does not
  hang from a corner, so GR2 is expected to miss (the paper's baseline did not attempt cr).
- **Folds 2 and 3** halve the towel's length: the hand at the far end must carry both layers'
  corners past the other end. The strategy plans it; on the Panda pair the waypoints are beyond
  the arms' reach, the IK says so, and the phase fails — as the real baseline reported only the
  first fold.

Where the fold puts the corners comes from the top camera: the towel (segmented by its known
colour) is followed from each hand across to its far edge, and the corner goes just inside it.

Assumptions used: table position, towel colour, towel position, towel dimensions, and no
illumination change (5 of 6; the table's colour is not used).
"""

from __future__ import annotations

from typing import ClassVar

import numpy as np

from clothlab.errors import ClothlabError
from clothlab.protocols.setup import TrialSetupCfg
from clothlab.protocols.strategy import Strategy, TrialRun

_UP = np.array([0.0, 0.0, 1.0])


class StrategyTowelFold(Strategy):
    """The Task 2 baseline (see the module docstring)."""

    name = "towel-fold"
    description = "Task 2 baseline: Panda pair, scripted lay-and-fold from two long-edge corners"
    team = "panda-pair-wide"
    supports: ClassVar[dict[str, tuple[str, ...]]] = {"towel": ("pg2", "pg1", "ft", "cr")}
    assumptions = frozenset({"table_position", "cloth_color", "cloth_position",
                             "cloth_dimensions", "illumination"})  # fmt: skip
    lift_m = 0.03
    """Height of the hands above the table top while laying and at the end of a fold [m]."""
    arc_points = 9
    """Waypoints of a fold's arc [-]."""
    edge_inset_m = 0.01
    """A corner is put down this far inside the far edge seen by the camera [m]."""

    start_setups: ClassVar[dict] = {"pg1": TrialSetupCfg(pg1_offset_m=0.10, hold_height_max_m=0.45)}
    """pg1 (and cr, after GR1): the held corner 0.10 m left of the table centre and 0.45 m above
    it, where both arms reach and the other corner of its long edge hangs within the right
    arm's reach."""
    corner_inset_m = 0.03
    """pg1/cr: the right hand's hold is taken as this far inside the corner [m]."""
    swing_wait_s = 1.5
    """pg1/cr: the towel hanging from one hand is left this long to stop swinging [s]."""
    gr2_inset_m = 0.05
    """pg1/cr: GR2 aims this far from the corner towards the holding hand, inside the cloth [m]."""

    def planned_grasps(self, task: str, start: str) -> dict[str, tuple[float, float]]:
        """First and second grasp on the front long edge's corners (material (u, v) from -u-v).

        From cr the first grasp is wherever the towel is nearest the robot (not planned).
        """
        grasps = {"GR1": (0.0, 0.0), "GR2": (1.0, 0.0), "fold 2": (1.0, 1.0)}
        if start == "cr":
            del grasps["GR1"]
        return grasps

    def run(self, trial: TrialRun) -> None:
        """All phases of all segments; stops at the first phase it cannot do."""
        length, width = trial.knowledge.cloth_size_m()
        table = trial.knowledge.table()
        z0 = table.height_m + self.lift_m
        if trial.start == "ft" and not self._grasp_front_edge(trial):
            return
        if trial.start == "cr" and not self._pick_up(trial, table):
            return
        if trial.start in ("pg1", "cr") and not self._second_corner(trial, length, width, table):
            return
        with trial.phase("MAN", 0):
            if trial.start in ("pg1", "cr"):
                self._spread_edge(trial, length, width, table)
            if trial.start != "ft":
                self._lay(trial, width, z0)
            starts = trial.observe().tool_positions_m
            targets = self._fold_targets(trial, width)
            self._arc(trial, starts, targets, z0)
            self._release(trial)
        self._fold_length(trial, length, width, z0)

    # -- motions -------------------------------------------------------------------------------

    def _fold_targets(self, trial: TrialRun, width: float) -> dict[str, np.ndarray]:
        """Where each hand puts its corner: just inside the far edge seen in the top view.

        Straight across from the hand; the towel's size stands in where no far edge is seen.
        """
        from clothlab.protocols.baselines.vision import far_edge_y

        obs, out = trial.observe(), {}
        for m, p in obs.tool_positions_m.items():
            far = far_edge_y(obs, float(p[0]), float(p[1]) + 0.5 * width)
            y = far - self.edge_inset_m if far is not None else p[1] + width
            out[m] = np.array([p[0], y, p[2]])
        return out

    def _lay(self, trial: TrialRun, width: float, z0: float) -> None:
        """Carry the hanging towel over the far half, then lay it down towards the front."""
        ep = trial.episode
        hands = trial.observe().tool_positions_m
        far = {m: np.array([p[0], 0.5 * width, z0 + width - 0.02]) for m, p in hands.items()}
        ep.move(trial.grasp_poses(far))
        s = np.linspace(0.0, 1.0, 8)[1:]
        paths = {
            m: [trial.grasp_poses({m: p + np.array([0.0, -width * k, -(width - 0.02) * k])})[m]
                for k in s]
            for m, p in far.items()
        }  # fmt: skip
        ep.move_path(paths)

    def _arc(self, trial: TrialRun, starts, targets, z0: float) -> None:
        """Swing each hand from its start over a half circle onto its target, in step."""
        theta = np.linspace(np.pi, 0.0, self.arc_points)[1:]
        paths = {}
        for m, a in starts.items():
            b = targets[m]
            mid, half = 0.5 * (a + b), 0.5 * (b - a)
            pts = [mid + np.cos(t) * half + (np.sin(t) * np.linalg.norm(half)) * _UP for t in theta]
            pts[-1] = np.array([b[0], b[1], z0])
            paths[m] = [trial.grasp_poses({m: p})[m] for p in pts]
        trial.episode.move_path(paths)

    def _release(self, trial: TrialRun) -> None:
        ep = trial.episode
        for m in ep.hands:
            ep.open(m)
        ep.wait(0.3)
        up = {m: p + 0.10 * _UP for m, p in trial.observe().tool_positions_m.items()}
        ep.move(trial.grasp_poses(up))
        ep.wait(0.5)

    def _grasp_front_edge(self, trial: TrialRun) -> bool:
        """GR1, GR2 from a flat towel: pinch the front long edge's corners."""
        centre, yaw = trial.knowledge.cloth_pose()
        length, width = trial.knowledge.cloth_size_m()
        c, s = np.cos(yaw), np.sin(yaw)
        inset = 0.01
        local = {"left": (-0.5 * length + inset, -0.5 * width + inset),
                 "right": (0.5 * length - inset, -0.5 * width + inset)}  # fmt: skip
        corner = {m: np.array([centre[0] + c * u - s * v, centre[1] + s * u + c * v, centre[2]])
                  for m, (u, v) in local.items()}  # fmt: skip
        ep = trial.episode
        for phase, member in (("GR1", "left"), ("GR2", "right")):
            with trial.phase(phase, 0):
                try:
                    p = corner[member]
                    ep.move(trial.grasp_poses({member: p + 0.08 * _UP}))
                    ep.move(trial.grasp_poses({member: p}))
                    if not ep.close(member):
                        return False
                    ep.move(trial.grasp_poses({member: p + 0.02 * _UP}))
                except ClothlabError:
                    return False
        return True

    def _pick_up(self, trial: TrialRun, table) -> bool:
        """GR1 from cr: pinch the seen towel point nearest the left robot, lift it to the hold."""
        from clothlab.protocols.baselines.vision import nearest_cloth_point

        ep = trial.episode
        with trial.phase("GR1", 0):
            base = ep.motion.team.member("left").cfg.base_xyz_m
            xy = nearest_cloth_point(trial.observe(), base[:2])
            if xy is None:
                return False
            p = np.array([xy[0], xy[1], table.height_m + 0.005])
            try:
                ep.move(trial.grasp_poses({"left": p + 0.08 * _UP}))
                ep.move(trial.grasp_poses({"left": p}))
                if not ep.close("left"):
                    return False
                ep.move(trial.grasp_poses({"left": p + 0.10 * _UP}))
                cfg = self.trial_setup("pg1")
                hold = np.array([-cfg.pg1_offset_m, 0.0, table.height_m + cfg.hold_height_max_m])
                ep.move(trial.grasp_poses({"left": hold}))
            except ClothlabError as error:
                ep.event("unreachable", phase="GR1", segment=0, error=str(error)[:300])
                return False
            ep.wait(0.5)
        return True

    def _second_corner(self, trial: TrialRun, length: float, width: float, table) -> bool:
        """GR2 from a towel hanging from one corner: pinch the long edge's other corner.

        The corner is where the towel reaches farthest towards the right robot in the top view;
        its height is the hanging diagonal's (the towel's size), no lower than the table.
        """
        from clothlab.protocols.baselines.vision import extreme_cloth_point

        ep = trial.episode
        with trial.phase("GR2", 0):
            hand = trial.observe().tool_positions_m["left"]
            theta = np.arctan2(width, length)  # the diagonal hangs vertically
            corner = hand + length * np.array([np.sin(theta), 0.0, -np.cos(theta)])
            corner[2] = max(corner[2], table.height_m + 0.02)
            side = np.array([0.10, 0.0, 0.0])  # approach along the sheet, from the right
            try:
                ep.move(trial.grasp_poses({"right": corner + 2.0 * side}))
                ep.wait(self.swing_wait_s)  # let the hanging towel stop swinging, then look
                seen = extreme_cloth_point(trial.observe(), (1.0, 0.0))  # the towel's +x end
                if seen is not None:
                    corner[:2] = seen
                inward = hand - corner
                p = corner + self.gr2_inset_m * inward / np.linalg.norm(inward)
                if corner[2] < table.height_m + 0.05:  # the corner lies on the table: pinch
                    p[2], side = table.height_m + 0.005, 0.08 * _UP  # it from above
                ep.move(trial.grasp_poses({"right": p + side}))
                ep.move(trial.grasp_poses({"right": p}))
                if not ep.close("right"):
                    return False
            except ClothlabError as error:
                ep.event("unreachable", phase="GR2", segment=0, error=str(error)[:300])
                return False
        return True

    def _spread_edge(self, trial: TrialRun, length: float, width: float, table) -> None:
        """Hold the long edge horizontally above the table centre (the pg2 hold)."""
        z = table.height_m + min(width + 0.08, self.trial_setup("pg1").hold_height_max_m)
        half = 0.5 * length - self.corner_inset_m
        trial.episode.move(trial.grasp_poses({"left": np.array([-half, 0.0, z]),
                                               "right": np.array([half, 0.0, z])}))  # fmt: skip
        trial.episode.wait(0.5)

    def _fold_length(self, trial: TrialRun, length: float, width: float, z0: float) -> None:
        """Folds 2 and 3: the far-end hand grasps the stacked corners and carries them over."""
        ep = trial.episode
        for seg in (1, 2):
            with trial.phase("GR1", seg):
                corner = np.array([0.5 * length - 0.01, 0.5 * width - 0.01, z0 - self.lift_m])
                try:
                    ep.move(trial.grasp_poses({"right": corner + 0.08 * _UP}))
                    ep.move(trial.grasp_poses({"right": corner}))
                    ep.close("right")
                except ClothlabError as error:
                    ep.event("unreachable", phase="GR1", segment=seg, error=str(error)[:300])
                    return
            with trial.phase("GR2", seg):
                other = corner - np.array([0.0, 0.5 * width - 0.02, 0.0])
                try:  # the left arm would have to reach the same end of the towel
                    ep.move(trial.grasp_poses({"left": other}))
                except ClothlabError as error:
                    ep.event("unreachable", phase="GR2", segment=seg, error=str(error)[:300])
                    ep.open("right")
                    return

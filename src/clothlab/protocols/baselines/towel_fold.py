"""Baseline Task 2: two Pandas fold the towel in half, then try the second and third folds.

The paper's folding baseline replayed a demonstrated motion per robot, synchronised, from two
grasped corners. This counterpart does the same with a scripted motion:

- **pg2** (the robots hold the corners of a long edge, the towel hanging): carry the towel over
  the table's far half, then move the hands down and towards the front along a straight line so
  the towel lays itself down flat (the hands' horizontal travel equals the laid length), then
  fold: both hands swing the held edge over an arc onto the opposite edge and release it.
- **ft** (flat on the table): GR1 and GR2 pinch the two corners of the front long edge — found
  from the towel's known position and size — then the same fold.
- **pg1** and **cr** are not attempted: the phases are recorded and judged as failures.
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

    def planned_grasps(self, task: str, start: str) -> dict[str, tuple[float, float]]:
        """First and second grasp on the front long edge's corners (material (u, v) from -u-v)."""
        return {"GR1": (0.0, 0.0), "GR2": (1.0, 0.0), "fold 2": (1.0, 1.0)}

    def run(self, trial: TrialRun) -> None:
        """All phases of all segments; stops at the first phase it cannot do."""
        if trial.start in ("pg1", "cr"):
            for p in trial.phases(0):
                with trial.phase(p, 0):
                    pass  # not attempted: judged as failed
            return
        length, width = trial.knowledge.cloth_size_m()
        table = trial.knowledge.table()
        z0 = table.height_m + self.lift_m
        if trial.start == "ft" and not self._grasp_front_edge(trial):
            return
        with trial.phase("MAN", 0):
            if trial.start == "pg2":
                self._lay(trial, width, z0)
            starts = trial.observe().tool_positions_m
            targets = self._fold_targets(trial, width)
            self._arc(trial, starts, targets, z0)
            self._release(trial)
        self._fold_length(trial, length, width, z0)

    # -- motions -------------------------------------------------------------------------------

    def _poses(self, trial: TrialRun, points: dict[str, np.ndarray]):
        from clothlab.robots.motion import grasp_pose

        model = trial.episode.motion.team
        return {m: grasp_pose(model, m, p) for m, p in points.items()}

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
        ep.move(self._poses(trial, far))
        s = np.linspace(0.0, 1.0, 8)[1:]
        paths = {
            m: [self._poses(trial, {m: p + np.array([0.0, -width * k, -(width - 0.02) * k])})[m]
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
            paths[m] = [self._poses(trial, {m: p})[m] for p in pts]
        trial.episode.move_path(paths)

    def _release(self, trial: TrialRun) -> None:
        ep = trial.episode
        for m in ep.hands:
            ep.open(m)
        ep.wait(0.3)
        up = {m: p + 0.10 * _UP for m, p in trial.observe().tool_positions_m.items()}
        ep.move(self._poses(trial, up))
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
                    ep.move(self._poses(trial, {member: p + 0.08 * _UP}))
                    ep.move(self._poses(trial, {member: p}))
                    if not ep.close(member):
                        return False
                    ep.move(self._poses(trial, {member: p + 0.02 * _UP}))
                except ClothlabError:
                    return False
        return True

    def _fold_length(self, trial: TrialRun, length: float, width: float, z0: float) -> None:
        """Folds 2 and 3: the far-end hand grasps the stacked corners and carries them over."""
        ep = trial.episode
        for seg in (1, 2):
            with trial.phase("GR1", seg):
                corner = np.array([0.5 * length - 0.01, 0.5 * width - 0.01, z0 - self.lift_m])
                try:
                    ep.move(self._poses(trial, {"right": corner + 0.08 * _UP}))
                    ep.move(self._poses(trial, {"right": corner}))
                    ep.close("right")
                except ClothlabError as error:
                    ep.event("unreachable", phase="GR1", segment=seg, error=str(error)[:300])
                    return
            with trial.phase("GR2", seg):
                other = corner - np.array([0.0, 0.5 * width - 0.02, 0.0])
                try:  # the left arm would have to reach the same end of the towel
                    ep.move(self._poses(trial, {"left": other}))
                except ClothlabError as error:
                    ep.event("unreachable", phase="GR2", segment=seg, error=str(error)[:300])
                    ep.open("right")
                    return

"""The simulated towel of the folding task and its declared pick-and-place primitive.

:class:`FoldSim` is a Newton VBD towel (self-contact on) lying flat on the table. The primitive
stands in for a robot's pick-and-place; it is declared, not a Panda:

1. **Grasp.** Every vertex within :attr:`~FoldTaskCfg.grasp_radius_m` (horizontally) of the pick
   point is anchored — all layers for ``h = 0``; for ``h = 1`` only those within
   :attr:`~FoldTaskCfg.top_layer_band_m` of the highest of them (the top layer). A pick where no
   cloth is grasps nothing, and the action does nothing.
2. **Carry.** The anchored vertices follow a minimum-jerk path to the release point, lifted on
   a sine arc of :attr:`~FoldTaskCfg.lift_ratio` × the carry length (at least 3 cm), and come
   down to :attr:`~FoldTaskCfg.release_gap_m` above the highest cloth under the release point
   (the table top if none) over :attr:`~FoldTaskCfg.travel_s`.
3. **Release** and let the cloth settle for :attr:`~FoldTaskCfg.settle_s`.

The anchored vertices are driven kinematically (the grasp model of ``docs/forces.md``); no force
is read here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clothlab.analysis.lsr.folding import FoldAction, FoldTaskCfg, corner_vertices, read_state

__all__ = ["Executed", "FoldSim"]

_MIN_LIFT_M = 0.03


@dataclass(frozen=True)
class Executed:
    """One executed pick-and-place."""

    pick_xy: np.ndarray
    """Executed pick point [m]."""
    release_xy: np.ndarray
    """Executed release point [m]."""
    top_layer: bool
    """``h``: the top layer only."""
    grasped: int
    """Vertices grasped (0: nothing happened)."""


class FoldSim:
    """A flat towel in a cloth world, and the fold primitive.

    Args:
        cfg: The task.
        device: Warp device.
    """

    def __init__(self, cfg: FoldTaskCfg | None = None, device: str = "cpu"):
        from clothlab.cloth.mesh import rectangle_mesh
        from clothlab.cloth.objects import custom_object
        from clothlab.cloth.resolution import ResolutionCfg
        from clothlab.platform.scene import SceneCfg, SolverCfg
        from clothlab.platform.world import ClothWorld

        cfg = cfg or FoldTaskCfg()
        self.cfg = cfg
        res = ResolutionCfg("folding", cfg.side_m / cfg.cells, cfg.cells, cfg.physics_rate_hz,
                            cfg.iterations)  # fmt: skip
        self.scene = SceneCfg(
            cloth=custom_object(cfg.side_m, cfg.side_m, cfg.material),
            resolution=res,
            solver=SolverCfg(self_contact=True),
            device=device,
        )
        self.mesh = rectangle_mesh(cfg.side_m, cfg.side_m, cfg.cells)
        self.corners = corner_vertices(self.mesh)
        self.table_z = self.scene.table.height_m
        thickness = self.scene.resolved_material.thickness_m
        flat = np.c_[self.mesh.rest_uv, np.full(self.mesh.vertex_count, self.table_z + thickness)]
        self.world = ClothWorld(self.scene, self.mesh, flat, anchor_capacity=self.mesh.vertex_count)
        self.world.step_frames(1)

    @property
    def faces(self) -> np.ndarray:
        """The mesh triangles."""
        return self.mesh.faces

    def positions(self) -> np.ndarray:
        """``(N, 3)`` vertex positions now [m]."""
        return self.world.positions()

    def state(self):
        """The true state (:func:`~clothlab.analysis.lsr.folding.read_state`); None: undefined."""
        return read_state(self.positions(), self.corners, self.cfg)

    def commanded(self, action: FoldAction) -> tuple[np.ndarray, np.ndarray]:
        """Pick point (the corner vertex now) and release point of a symbolic action [m]."""
        pick = self.positions()[self.corners[action.corner], :2]
        c = self.cfg
        release = (
            c.home_xy(action.corner) if action.kind == "unfold" else c.target_xy(action.corner)
        )
        return pick.copy(), release

    def do(self, action: FoldAction, rng: np.random.Generator) -> Executed:
        """Execute a symbolic action with the data's pick and release noise."""
        pick, release = self.commanded(action)
        pick = pick + rng.normal(0.0, self.cfg.pick_noise_m, 2)
        release = release + rng.normal(0.0, self.cfg.release_noise_m, 2)
        return self.execute(pick, release, action.top_layer)

    def execute(self, pick_xy, release_xy, top_layer: bool) -> Executed:
        """Pick at ``pick_xy``, carry, release at ``release_xy``, settle.

        Args:
            pick_xy: Pick point on the table plane [m].
            release_xy: Release point [m].
            top_layer: ``h = 1``: grasp the top layer only.
        """
        c, world = self.cfg, self.world
        pick_xy, release_xy = np.asarray(pick_xy, float), np.asarray(release_xy, float)
        p = self.positions()
        near = np.flatnonzero(np.linalg.norm(p[:, :2] - pick_xy, axis=1) < c.grasp_radius_m)
        if top_layer and len(near):
            near = near[p[near, 2] >= p[near, 2].max() - c.top_layer_band_m]
        done = Executed(pick_xy, release_xy, bool(top_layer), len(near))
        if not len(near):
            return done
        start = p[near]
        rest = np.setdiff1d(np.arange(len(p)), near)
        under = rest[np.linalg.norm(p[rest, :2] - release_xy, axis=1) < c.grasp_radius_m]
        surface = p[under, 2].max() if len(under) else self.table_z
        drop = surface + c.release_gap_m - start[:, 2].max()
        move = release_xy - pick_xy
        lift = max(_MIN_LIFT_M, c.lift_ratio * float(np.linalg.norm(move)))
        frames = max(1, round(c.travel_s / world.clock.frame_dt_s))
        world.anchor("pick", near)
        for k in range(1, frames + 1):
            s = k / frames
            s = s**3 * (10.0 - 15.0 * s + 6.0 * s**2)
            offset = np.r_[move * s, drop * s + lift * np.sin(np.pi * s)]
            world.move_anchor("pick", start + offset)
            world.step_frame()
        world.release("pick")
        world.step_frames(max(0, round(c.settle_s / world.clock.frame_dt_s)))
        return done

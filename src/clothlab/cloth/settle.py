"""Bring a cloth into a start configuration and let it settle, recording as it goes."""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from clothlab.cloth.mesh import ClothMesh, rectangle_mesh
from clothlab.cloth.objects import ClothObjectCfg
from clothlab.cloth.start import (
    StartCfg,
    flat_on_table,
    folded_on_table,
    get_start,
    hanging,
    held_vertices,
    hold_targets,
)
from clothlab.platform.motion import interpolate, move_duration
from clothlab.platform.recording import Recording
from clothlab.platform.scene import SceneCfg
from clothlab.platform.watchdog import check_state
from clothlab.platform.world import ClothWorld
from clothlab.validate import require_positive


@dataclass(frozen=True)
class SettleCfg:
    """When a cloth counts as settled, and what is recorded on the way."""

    rms_speed_tolerance_m_s: float = 0.01
    """Settled when the mass-weighted rms speed of the cloth stays below this [m/s] ..."""
    max_speed_tolerance_m_s: float = 0.10
    """... no vertex moves faster than this (a few vertices pop in self-contact) [m/s] ..."""
    settled_for_s: float = 0.2
    """... for this long [s]."""
    max_settle_s: float = 6.0
    """Give up waiting after this long in the settle stage [s] (end reason ``time-limit``)."""
    sample_rate_hz: float = 100.0
    """Rate of the scalar time series in the recording [Hz]."""
    snapshot_rate_hz: float = 10.0
    """Rate of the vertex-position snapshots in the recording [Hz]."""

    def __post_init__(self) -> None:
        require_positive("rms speed tolerance", self.rms_speed_tolerance_m_s, "m/s")
        require_positive("max speed tolerance", self.max_speed_tolerance_m_s, "m/s")
        require_positive("settled-for time", self.settled_for_s, "s")
        require_positive("max settle time", self.max_settle_s, "s")
        require_positive("sample rate", self.sample_rate_hz, "Hz")
        require_positive("snapshot rate", self.snapshot_rate_hz, "Hz")


@dataclass
class SettleResult:
    """The outcome of :func:`settle`."""

    world: ClothWorld
    """The world in its final state (anchors of ``pg1``/``pg2`` still hold)."""
    end_reason: str
    """``settled``, ``time-limit`` or a watchdog reason (``non-finite``, ``exploding``, ...)."""
    recording: Recording
    """Time series, events and snapshots of the run."""
    held: tuple[int, ...]
    """Vertices held at the end (pre-grasped configurations)."""

    @property
    def ok(self) -> bool:
        """True when the cloth settled."""
        return self.end_reason == "settled"


class _Runner:
    """Steps a world, samples it, and asks the watchdog, on one clock."""

    def __init__(self, world: ClothWorld, cfg: SettleCfg, rec: Recording, progress=None):
        self.world, self.cfg, self.rec, self.progress = world, cfg, rec, progress
        dt = world.clock.frame_dt_s
        self.sample_every = max(1, round(1.0 / (cfg.sample_rate_hz * dt)))
        self.check_every = max(1, round(world.cfg.watchdog.check_interval_s / dt))
        self.snapshot_every = max(1, round(1.0 / (cfg.snapshot_rate_hz * dt)))
        self.max_speed = np.inf
        self.rms_speed = np.inf
        self.lowest_z = np.nan

    def event(self, kind: str, **detail) -> None:
        """Record an event at the current time."""
        self.rec.add_event(self.world.time_s, kind, **detail)

    def frame(self) -> str | None:
        """Advance one frame; returns a watchdog reason or ``None``."""
        w = self.world
        w.step_frame()
        if w.frame % self.check_every and w.frame % self.sample_every:
            return None
        q, v = w.positions(), w.velocities()
        self.max_speed = float(np.sqrt(np.einsum("ij,ij->i", v, v).max()))
        energy = w.kinetic_energy(v)
        self.rms_speed = float(np.sqrt(2.0 * energy / w.cloth_mass_kg))
        self.lowest_z = float(q[:, 2].min())
        if w.frame % self.sample_every == 0:
            self.rec.add_sample(
                w.time_s,
                kinetic_energy_J=energy,
                max_speed_m_s=self.max_speed,
                lowest_z_m=self.lowest_z,
            )
        if w.frame % self.snapshot_every == 0:
            self.rec.add_snapshot(w.time_s, q)
        if w.frame % self.check_every == 0:
            if self.progress is not None:
                self.progress(w.time_s)
            return check_state(q, v, w.time_s, w.cfg.watchdog, w.cfg.table)
        return None

    def move_anchor(self, name: str, goal: np.ndarray, speed: float) -> str | None:
        """Carry anchor ``name`` to ``goal`` on a minimum-jerk path."""
        w = self.world
        start = w.anchors.targets(name)
        duration = move_duration(start, goal, speed, min_s=0.3)
        t0 = w.time_s
        while w.time_s - t0 < duration - 1e-9:
            w.move_anchor(
                name, interpolate(start, goal, w.time_s + w.clock.frame_dt_s - t0, duration)
            )
            if reason := self.frame():
                return reason
        return None

    def wait(self, seconds: float) -> str | None:
        """Advance for ``seconds`` with anchors held."""
        t_end = self.world.time_s + seconds
        while self.world.time_s < t_end - 1e-9:
            if reason := self.frame():
                return reason
        return None

    def settle(self) -> str:
        """Advance until settled (or a reason to stop)."""
        w, cfg = self.world, self.cfg
        t0, calm_since = w.time_s, None
        while w.time_s - t0 < cfg.max_settle_s:
            if reason := self.frame():
                return reason
            if w.frame % self.check_every:
                continue
            calm = self.rms_speed < cfg.rms_speed_tolerance_m_s
            if calm and self.max_speed < cfg.max_speed_tolerance_m_s:
                calm_since = w.time_s if calm_since is None else calm_since
                if w.time_s - calm_since >= cfg.settled_for_s:
                    return "settled"
            else:
                calm_since = None
        return "time-limit"


def cloth_mesh(scene: SceneCfg) -> ClothMesh:
    """The mesh of the scene's cloth (a rectangle, or a T-shirt) at the scene's resolution."""
    o = scene.cloth
    if not isinstance(o, ClothObjectCfg):  # a garment
        from clothlab.cloth.tshirt import tshirt_mesh_for

        return tshirt_mesh_for(o, scene.resolution)
    return rectangle_mesh(o.length_m, o.width_m, scene.resolution.cells_along_length(o.length_m))


def needs_self_contact(config, scene: SceneCfg) -> bool:
    """Whether settling ``scene``'s cloth in start ``config`` needs cloth–cloth contact.

    What the start needs (layers on layers), and for a garment in every lying start (none of
    its points held), whose two layers lie on each other. Laid flat (``ft``) without it, the
    front and back panels pass through each other and settle coincident, 3 mm above the table;
    VBD's self-contact, switched on for the trial, does not part layers that start in each
    other (its contact handling presumes separated geometry). Measured: settled so, the shirt
    lifted 0.3 m by its neck point stayed on the table, the held vertices pulling out a thread
    of stretched triangles; settled with contact, its other neck point rose 16 cm
    (``benchmarks/garment_lift.py``, docs/dressing.md).
    """
    garment = not isinstance(scene.cloth, ClothObjectCfg)
    return config.self_contact or (garment and config.held_points == 0)


def _garment_layout(start, mesh, scene, rng, cfg: StartCfg):
    from clothlab.cloth.garment_start import garment_flat, garment_folded, garment_hanging

    table, lay = scene.table, scene.resolved_material.thickness_m
    if start == "ft":
        return garment_flat(mesh, table, rng, cfg, lay), ()
    if start == "fd":
        return garment_folded(mesh, table, rng, cfg, lay), ()
    if start == "cr":  # the protocol's grasp point, lifted over the lying layout's place
        from clothlab.cloth.garment_start import DROP_XY_M

        grasp = (mesh.vertex("cr_grasp"),)
        rest = mesh.rest_uv
        reach = float(np.linalg.norm(rest - rest[grasp[0]], axis=1).max())
        xy = np.asarray(DROP_XY_M) + rng.uniform(
            -cfg.placement_jitter_m, cfg.placement_jitter_m, size=2
        )
        z = table.height_m + cfg.drop_clearance_m + cfg.drop_margin_m + reach
        yaw = rng.uniform(0.0, 2.0 * np.pi)
        across = np.array([np.cos(yaw), np.sin(yaw), 0.0])
        away = np.array([-across[1], across[0], 0.0])
        return garment_hanging(mesh, grasp, np.array([*xy, z]), across, away, 0.0, lay, lay), grasp
    held = held_vertices(start, mesh)
    top = hold_targets(start, mesh, table, cfg).mean(axis=0)
    x, y = np.array([1.0, 0.0, 0.0]), np.array([0.0, -1.0, 0.0])
    return garment_hanging(mesh, held, top, x, y, 0.0, lay, lay), held


def _layout(
    start: str, mesh: ClothMesh, scene: SceneCfg, rng: np.random.Generator, cfg: StartCfg
) -> tuple[np.ndarray, tuple[int, ...]]:
    """Initial positions of a start configuration and the vertices held at first."""
    if hasattr(mesh, "points"):
        return _garment_layout(start, mesh, scene, rng, cfg)
    table, lay = scene.table, scene.resolved_material.thickness_m
    if start == "ft":
        return flat_on_table(mesh, table, rng, cfg), ()
    if start == "fd":
        return folded_on_table(mesh, table, rng, cfg), ()
    if start == "cr":  # hang from a random vertex over the table, lowest point clear of it
        grasp = (int(rng.integers(mesh.vertex_count)),)
        yaw = rng.uniform(0.0, 2.0 * np.pi)
        across = np.array([np.cos(yaw), np.sin(yaw), 0.0])
        rest = mesh.rest_uv
        reach = float(np.linalg.norm(rest - rest[grasp[0]], axis=1).max())
        xy = rng.uniform(-cfg.placement_jitter_m, cfg.placement_jitter_m, size=2)
        z = table.height_m + cfg.drop_clearance_m + cfg.drop_margin_m + reach
        top = np.array([*xy, z])
        away = np.array([-across[1], across[0], 0.0])
        return hanging(mesh, grasp, top, across, away, 0.0, lay), grasp
    held = held_vertices(start, mesh)
    top = hold_targets(start, mesh, table, cfg).mean(axis=0)
    layout = hanging(
        mesh, held, top, np.array([1.0, 0.0, 0.0]), np.array([0.0, -1.0, 0.0]), 0.0, lay
    )
    return layout, held


def _crumple(run: _Runner, grasp: tuple[int, ...], cfg: StartCfg) -> str | None:
    """Let the cloth hang from the grasped vertex until it is clear of the table, then drop it."""
    table = run.world.cfg.table
    clear = table.height_m + cfg.drop_clearance_m
    for _ in range(20):  # hang for at least 0.2 s, at most 2 s, until the lowest point is clear
        if reason := run.wait(0.1):
            return reason
        if run.lowest_z > clear and run.world.time_s >= 0.2 - 1e-9:
            break
    run.event("release", lowest_z_m=run.lowest_z, clearance_m=run.lowest_z - table.height_m)
    run.world.release("held")
    return None


def _pregrasp(run: _Runner, code: str, cfg: StartCfg) -> str | None:
    """Bring the held vertices to their hold positions (a short move from the hanging layout)."""
    w = run.world
    goal = hold_targets(code, w.mesh, w.cfg.table, cfg)
    return run.move_anchor("held", goal, cfg.lift_speed_m_s)


def settle(
    scene: SceneCfg,
    start: str,
    seed: int = 0,
    start_cfg: StartCfg | None = None,
    settle_cfg: SettleCfg | None = None,
    self_contact: bool | None = None,
    progress: Callable[[float], None] | None = None,
) -> SettleResult:
    """Lay the scene's cloth out in a start configuration and let it settle.

    Args:
        scene: The scene (cloth object, table, resolution, device).
        start: Start configuration code (``ft``, ``fd``, ``cr``, ``pg1``, ``pg2``).
        seed: Seed of the trial's random generator.
        start_cfg: Parameters of the start procedures.
        settle_cfg: When the cloth counts as settled; what is recorded.
        self_contact: Override cloth–cloth contact (default: :func:`needs_self_contact`).
        progress: Called with the simulated time [s] every watchdog check (progress bars).
    """
    config = get_start(start)
    start_cfg = start_cfg or StartCfg()
    settle_cfg = settle_cfg or SettleCfg()
    contact = needs_self_contact(config, scene) if self_contact is None else self_contact
    if contact != scene.solver.self_contact:
        scene = dataclasses.replace(
            scene, solver=dataclasses.replace(scene.solver, self_contact=contact)
        )
    rng = np.random.default_rng(seed)
    mesh = cloth_mesh(scene)
    positions, held = _layout(start, mesh, scene, rng, start_cfg)
    world = ClothWorld(scene, mesh, positions)
    rec = Recording()
    run = _Runner(world, settle_cfg, rec, progress)
    run.event("start", start=start, seed=seed)
    if held:
        world.anchor("held", list(held))
        run.event("grasp", vertices=list(held))
    reason = None
    if start == "cr":
        reason = _crumple(run, held, start_cfg)
    elif start in ("pg1", "pg2"):
        reason = _pregrasp(run, start, start_cfg)
    reason = reason or run.settle()
    run.event("end", reason=reason)
    held_at_end = tuple(held_vertices(start, mesh))
    return SettleResult(world=world, end_reason=reason, recording=rec, held=held_at_end)

"""Batched worlds: N copies of one scene as N Newton worlds of one model, stepped together.

A :class:`ClothBatch` builds the scene of a :class:`~clothlab.platform.world.ClothWorld` once and
replicates it (``ModelBuilder.replicate``): world ``i`` owns cloth vertices
``[i·N, (i+1)·N)``, its own table, head and robots. Newton keeps worlds apart — a particle only
meets shapes of its own world, and VBD's self-contact BVH is grouped by world — so the copies
overlap in space without touching. One substep advances every world: on a GPU that is what
makes hundreds of trials cost little more than one.

Each world is driven through a :class:`WorldView`, which has the reading, anchor and robot
methods of a ``ClothWorld`` for its world alone (vertex indices, robot prefixes and anchor
names local to it). Stepping is collective: :meth:`ClothBatch.step_frame` advances all worlds.
When each world is driven by its own thread (its trial's code unchanged), :class:`Lockstep`
makes ``view.step_frame()`` wait until every live world has asked for the frame, then steps the
batch once — so no world is ever advanced behind its driver's back.

The quasi-static force solve (:mod:`clothlab.platform.equilibrium`) reads the cloth's rest data
from a single-world model: a view's ``model`` and ``solver`` are those of the batch's *force
twin*, one plain ``ClothWorld`` of the cloth alone (no robots, no head), built on first use and
shared by every view — the rest shape is the same in every world, and the solve is given the
world's positions.
"""

from __future__ import annotations

import dataclasses
import threading
from collections.abc import Sequence

import numpy as np

from clothlab.errors import ConfigError
from clothlab.platform.watchdog import check_state
from clothlab.platform.world import ClothWorld, find_member

__all__ = ["ClothBatch", "Lockstep", "WorldView"]


_FRAME_READS = ("positions", "velocities")
"""What :meth:`ClothBatch.frame_read` reads: :class:`ClothWorld`'s reads of the whole batch."""


class ClothBatch(ClothWorld):
    """``worlds`` copies of a scene in one Newton model.

    Args:
        cfg: The scene (every world's).
        mesh: The cloth mesh.
        positions: ``(worlds, N, 3)`` initial cloth positions per world [m].
        anchor_capacity: Most anchored vertices per world.
    """

    def __init__(self, cfg, mesh, positions, anchor_capacity: int = 64):
        positions = np.asarray(positions, dtype=np.float64)
        if positions.ndim != 3 or positions.shape[1:] != (mesh.vertex_count, 3):
            raise ConfigError(
                f"batched positions have shape {positions.shape}, expected "
                f"(worlds, {mesh.vertex_count}, 3)"
            )
        self.world_count = int(positions.shape[0])
        if self.world_count < 1:
            raise ConfigError("a batch needs at least one world")
        self._world_positions = positions
        self.vertices_per_world = mesh.vertex_count
        cap = min(anchor_capacity, mesh.vertex_count) * self.world_count
        super().__init__(cfg, mesh, positions[0], anchor_capacity=cap)
        self._frame_reads: dict[str, tuple[int, np.ndarray]] = {}
        self._twin: ClothWorld | None = None
        self._twin_lock = threading.Lock()
        self.lock = threading.RLock()
        """Held by every change of shared state (anchor slots, joint targets, the step): the
        worlds' driver threads call into one batch."""

    # --- building -------------------------------------------------------------------------
    def _build_model(self, positions: np.ndarray):
        proto = self._scene_builder(self._world_positions[0])
        b = self._newton.ModelBuilder(gravity=(0.0, 0.0, -self.cfg.gravity_m_s2))
        b.replicate(proto, self.world_count)
        n, wp = self.vertices_per_world, self._wp
        for i in range(1, self.world_count):
            for k, p in enumerate(self._world_positions[i]):
                b.particle_q[i * n + k] = wp.vec3(*p)
        self._body_stride = proto.body_count
        self._q_stride = len(proto.joint_q)
        model = self._finalize(b)
        last = self.world_count - 1  # labels repeat per world: the index maps found are the last
        self.world_robots = [
            {p: _shifted(m, (i - last) * self._q_stride, (i - last) * self._body_stride)
             for p, m in self.robots.items()}
            for i in range(self.world_count)
        ]  # fmt: skip
        self.robots = self.world_robots[0]
        return model

    def _build_gate(self):
        """A gate per world of the batch, and the solver without self-contact.

        On the CPU, :class:`~clothlab.platform.contact_gate.WorldsGate` (a k-d tree of each
        world's cloth on the host, 0.2–0.4 ms a world for the coarse towel); on a GPU,
        :class:`~clothlab.platform.grid_gate.GridWorldsGate` (one hash-grid kernel over all
        worlds on the card), where hundreds of k-d trees would cost more than the step.
        """
        gate, free = super()._build_gate()
        if gate is None:
            return None, None
        kind = batch_gate_class(self.device)
        args = (self.device,) if kind.on_device else ()
        return kind(gate, self.world_count, *args), free

    # --- whole-batch reading ----------------------------------------------------------------
    @property
    def particle_count(self) -> int:
        """Cloth vertices of all worlds."""
        return self.vertices_per_world * self.world_count

    def frame_read(self, name: str) -> np.ndarray:
        """The whole batch's ``positions`` or ``velocities``, read from the device once a frame.

        Every world's driver reads its own slice of it: one read a frame for the batch, not one
        a world (which grows as the square of the worlds). Not to be modified (views copy).
        """
        if name not in _FRAME_READS:
            raise ConfigError(f"frame_read: {name!r} is not one of {', '.join(_FRAME_READS)}")
        with self.lock:
            kept = self._frame_reads.get(name)
            if kept is None or kept[0] != self.frame:
                data = getattr(ClothWorld, name)(self)
                data.setflags(write=False)  # shared by every view: they copy their slices
                kept = self._frame_reads[name] = (self.frame, data)
            return kept[1]

    def positions(self) -> np.ndarray:
        """``(worlds·N, 3)`` positions [m], read from the device once per frame (a copy)."""
        return self.frame_read("positions").copy()

    def velocities(self) -> np.ndarray:
        """``(worlds·N, 3)`` velocities [m/s], read from the device once per frame (a copy)."""
        return self.frame_read("velocities").copy()

    def step_frame(self) -> None:
        """Advance every world by one frame."""
        with self.lock:
            if self._robots_moving:
                self._robots_dirty = True  # a world that got no command this frame stops
            try:
                super().step_frame()  # the frame reads are keyed by the frame they read
            finally:  # a step that raised half-way has moved the state but not the frame
                self._frame_reads.clear()

    @property
    def force_twin(self) -> ClothWorld:
        """A single-world ``ClothWorld`` of the cloth alone: the rest data the force solve reads."""
        with self._twin_lock:
            if self._twin is None:
                cfg = dataclasses.replace(self.cfg, team=None, head=None)
                self._twin = ClothWorld(cfg, self.mesh, self._world_positions[0], anchor_capacity=1)
            return self._twin

    def view(self, world: int) -> WorldView:
        """The :class:`WorldView` of world ``world``."""
        if not 0 <= world < self.world_count:
            raise ConfigError(f"world {world} out of range [0, {self.world_count})")
        return WorldView(self, world)

    def views(self) -> list[WorldView]:
        """A view of every world."""
        return [WorldView(self, i) for i in range(self.world_count)]


def batch_gate_class(device: str):
    """The per-world gate a batch on ``device`` uses (see :meth:`ClothBatch._build_gate`)."""
    if str(device).startswith("cuda"):
        from clothlab.platform.grid_gate import GridWorldsGate

        return GridWorldsGate
    from clothlab.platform.contact_gate import WorldsGate

    return WorldsGate


def _shifted(m, dq: int, db: int):
    return dataclasses.replace(
        m,
        q_index={k: v + dq for k, v in m.q_index.items()},
        base_q_start=None if m.base_q_start is None else m.base_q_start + dq,
        body_index={k: v + db for k, v in m.body_index.items()},
    )


class WorldView:
    """One world of a :class:`ClothBatch`, with the ``ClothWorld`` interface for it alone.

    Vertex indices are local (``0 … N-1``), anchor names are local to the world, robot prefixes
    are the team's. ``step_frame`` steps the whole batch, or waits for the others when a
    :class:`Lockstep` is attached (:meth:`Lockstep.attach`).
    """

    def __init__(self, batch: ClothBatch, world: int):
        self.batch = batch
        self.world = world
        self.cfg, self.mesh, self.clock = batch.cfg, batch.mesh, batch.clock
        self.device = batch.device
        self.team_cfg = batch.team_cfg
        self.robots = batch.world_robots[world]
        n = batch.vertices_per_world
        self._slice = slice(world * n, (world + 1) * n)
        self._offset = world * n
        self.lockstep: Lockstep | None = None
        self.anchors = _ViewAnchors(self)

    @property
    def model(self):
        """The force twin's model (rest data of one world's cloth; see the module docstring)."""
        return self.batch.force_twin.model

    @property
    def solver(self):
        """The force twin's solver (its particle adjacency)."""
        return self.batch.force_twin.solver

    # --- reading ------------------------------------------------------------------------------
    @property
    def time_s(self) -> float:
        """Simulated time [s] (every world's)."""
        return self.batch.time_s

    @property
    def frame(self) -> int:
        """Frames stepped (every world's)."""
        return self.batch.frame

    @property
    def particle_count(self) -> int:
        """Cloth vertices of this world."""
        return self.batch.vertices_per_world

    @property
    def masses(self) -> np.ndarray:
        """``(N,)`` vertex masses [kg]."""
        return self.batch.masses[self._slice]

    @property
    def cloth_mass_kg(self) -> float:
        """Cloth mass [kg]."""
        return float(self.masses.sum())

    def positions(self) -> np.ndarray:
        """``(N, 3)`` positions of this world's cloth [m] (a copy)."""
        return self.batch.frame_read("positions")[self._slice].copy()

    def velocities(self) -> np.ndarray:
        """``(N, 3)`` velocities of this world's cloth [m/s] (a copy)."""
        return self.batch.frame_read("velocities")[self._slice].copy()

    def kinetic_energy(self, velocities: np.ndarray | None = None) -> float:
        """Kinetic energy of this world's cloth [J]."""
        v = self.velocities() if velocities is None else velocities
        return float(0.5 * np.einsum("i,ij,ij->", self.masses, v, v))

    def check(self) -> str | None:
        """Ask the watchdog about this world; the reason to stop or ``None``."""
        return check_state(self.positions(), self.velocities(), self.time_s,
                           self.cfg.watchdog, self.cfg.table)  # fmt: skip

    # --- anchors ------------------------------------------------------------------------------
    def _name(self, name: str) -> str:
        return f"{self.world}:{name}"

    def _global(self, vertices) -> np.ndarray:
        v = np.asarray(vertices, dtype=np.int64).ravel()
        if v.size == 0 or v.min() < 0 or v.max() >= self.particle_count:
            raise ConfigError(f"vertex indices must lie in [0, {self.particle_count})")
        return v + self._offset

    def anchor(self, name: str, vertices, targets: np.ndarray | None = None) -> None:
        """Hold this world's ``vertices`` at their positions or at ``targets``."""
        with self.batch.lock:
            self.batch.anchor(self._name(name), self._global(vertices), targets)

    def move_anchor(self, name: str, targets: np.ndarray) -> None:
        """Move anchor ``name`` to ``targets`` ``(k, 3)`` over the next frame."""
        with self.batch.lock:
            self.batch.move_anchor(self._name(name), targets)

    def release(self, name: str) -> None:
        """Let go of anchor ``name``."""
        with self.batch.lock:
            self.batch.release(self._name(name))

    # --- robots -------------------------------------------------------------------------------
    def member(self, prefix: str):
        """Index maps of robot ``prefix`` in this world."""
        return find_member(self.robots, prefix)

    def set_joint_positions(self, prefix: str, positions: dict[str, float]) -> None:
        """Command joint positions of this world's robot ``prefix`` for the next frame."""
        with self.batch.lock:
            self.batch.command_joints(self.member(prefix), positions)

    def set_base_pose(self, prefix: str, x: float, y: float, yaw: float) -> None:
        """Command the planar base pose of this world's robot ``prefix`` [m, rad]."""
        with self.batch.lock:
            self.batch.command_base(self.member(prefix), x, y, yaw)

    def body_pose(self, prefix: str, link: str) -> tuple[np.ndarray, np.ndarray]:
        """World position [m] and rotation of link ``link`` of this world's robot ``prefix``."""
        with self.batch.lock:
            return self.batch.link_pose(self.member(prefix), link)

    # --- stepping -----------------------------------------------------------------------------
    def step_frame(self) -> None:
        """One frame: the whole batch now, or in lockstep with the other worlds' drivers."""
        if self.lockstep is None:
            self.batch.step_frame()
        else:
            self.lockstep.step(self.world)

    def step_frames(self, n: int) -> None:
        """``n`` frames."""
        for _ in range(n):
            self.step_frame()


class _ViewAnchors:
    """The anchors of one world, by local name and local vertex index (read-only)."""

    def __init__(self, view: WorldView):
        self._view = view
        self._prefix = f"{view.world}:"

    @property
    def groups(self) -> dict[str, np.ndarray]:
        """Local anchor name → slot indices."""
        n = len(self._prefix)
        return {k[n:]: v for k, v in self._view.batch.anchors.groups.items()
                if k.startswith(self._prefix)}  # fmt: skip

    def vertices(self, name: str) -> np.ndarray:
        """Local vertices held by anchor ``name``."""
        return self._view.batch.anchors.vertices(self._prefix + name) - self._view._offset

    def targets(self, name: str) -> np.ndarray:
        """End-of-frame targets of anchor ``name``."""
        return self._view.batch.anchors.targets(self._prefix + name)


class Lockstep:
    """Step a batch only when every live world's driver thread has asked for the next frame.

    Each world is driven by one thread (its trial). ``step(world)`` blocks until all live
    worlds are waiting, then the last to arrive steps the batch and wakes the rest. A driver
    that finishes (or fails) calls :meth:`leave` so the others no longer wait for it; its world
    is then carried along, untouched by any command.

    Args:
        batch: The batch.
        worlds: The worlds that have drivers (default: all).
    """

    def __init__(self, batch: ClothBatch, worlds: Sequence[int] | None = None):
        self.batch = batch
        self.live = set(range(batch.world_count) if worlds is None else worlds)
        self._waiting: set[int] = set()
        self._generation = 0
        self._cond = threading.Condition()
        self.frames_stepped = 0

    def attach(self, views: Sequence[WorldView]) -> None:
        """Make these views step through this lockstep."""
        for v in views:
            v.lockstep = self

    def step(self, world: int) -> None:
        """Wait for the others, then one frame for all."""
        with self._cond:
            if world not in self.live:
                raise ConfigError(f"world {world} left the lockstep and cannot step")
            self._waiting.add(world)
            if self._waiting >= self.live:
                self._advance()
                return
            generation = self._generation
            while self._generation == generation:
                self._cond.wait()

    def leave(self, world: int) -> None:
        """World ``world``'s driver is done; the others stop waiting for it."""
        with self._cond:
            self.live.discard(world)
            self._waiting.discard(world)
            if self.live and self._waiting and self._waiting >= self.live:
                self._advance()

    def _advance(self) -> None:
        try:
            self.batch.step_frame()
            self.frames_stepped += 1
        finally:
            self._waiting.clear()
            self._generation += 1
            self._cond.notify_all()


def run_lockstep(batch: ClothBatch, drivers: Sequence) -> list:
    """Run ``drivers[i](view_i)`` in one thread per world, stepping in lockstep.

    Returns:
        Each driver's return value, or the exception it raised, by world.
    """
    if batch.cfg.solver.graph_capture:  # captured here, in the thread that built the batch
        batch.graph()
        if batch._gate is not None:
            batch.graph(False)  # the frame without self-contact, for when every gate is closed
    views = batch.views()[: len(drivers)]
    lock = Lockstep(batch, range(len(drivers)))
    lock.attach(views)
    results: list = [None] * len(drivers)

    def work(i: int) -> None:
        try:
            results[i] = drivers[i](views[i])
        except Exception as error:  # reported per world, like a failed trial
            results[i] = error
        finally:
            lock.leave(i)

    threads = [threading.Thread(target=work, args=(i,), daemon=True) for i in range(len(drivers))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return results

"""The cloth world: a Newton model of floor, table and cloth, stepped by VBD on a fixed clock.

This is the one place that owns physics state. Everything else (start configurations, robots,
strategies, measurements) talks to it through this class: read positions and velocities, hold
vertices with anchors, advance by frames.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from clothlab.cloth.mesh import ClothMesh
from clothlab.errors import ConfigError, SimulationError
from clothlab.platform.engine import import_newton
from clothlab.platform.kernels import air_drag
from clothlab.platform.scene import SceneCfg
from clothlab.platform.watchdog import check_state


def _quat_xyzw_to_matrix(q: np.ndarray) -> np.ndarray:
    x, y, z, w = q / np.linalg.norm(q)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def _free_safe_qd(qd: np.ndarray, model) -> np.ndarray:
    """Joint velocities from differences; free joints (7 q, 6 qd) get zero velocity."""
    n_qd = model.joint_dof_count
    if n_qd == qd.size:
        return qd
    return np.zeros(n_qd)


def find_member(robots: dict, prefix: str):
    """``robots[prefix]``, or a ConfigError listing the prefixes there are."""
    if prefix not in robots:
        listed = ", ".join(robots) or "none"
        raise ConfigError(f"no robot {prefix!r} in the world; robots: {listed}")
    return robots[prefix]


class ClothWorld:
    """A simulated cloth on a table.

    Args:
        cfg: The scene.
        mesh: The cloth mesh (its rest shape defines the material).
        positions: ``(N, 3)`` initial world positions of the mesh vertices [m].
        anchor_capacity: Most vertices that can be anchored at once.
    """

    def __init__(
        self, cfg: SceneCfg, mesh: ClothMesh, positions: np.ndarray, anchor_capacity: int = 64
    ):
        positions = np.asarray(positions, dtype=np.float64)
        if positions.shape != (mesh.vertex_count, 3):
            raise ConfigError(
                f"initial positions have shape {positions.shape}, expected ({mesh.vertex_count}, 3)"
            )
        wp, newton = import_newton()
        # "cuda" names the calling thread's current device: resolve it here, once, so that
        # worker threads (batched trials, the force twin) use the same device and its streams
        # (measured on an H200: a graph captured in a lockstep thread failed, "unknown stream")
        device = str(wp.get_device(cfg.device))
        if device != cfg.device:
            cfg = dataclasses.replace(cfg, device=device)
        self.cfg = cfg
        self.mesh = mesh
        self.clock = cfg.clock
        self.time_s = 0.0
        self.frame = 0
        self._wp = wp
        self._newton = newton
        self.device = cfg.device
        self.model = self._build_model(positions)
        self.state_0 = self.model.state()
        self.state_1 = self.model.state()
        self.control = self.model.control()
        self.pipeline = newton.CollisionPipeline(self.model)
        self.contacts = self.pipeline.contacts()
        self.solver = self._build_solver()
        self._gate, self._solver_free = self._build_gate()
        self._active = self.solver
        from clothlab.platform.anchors import AnchorSlots

        self.anchors = AnchorSlots(min(anchor_capacity, self.particle_count), self.device)
        self._flags = self.model.particle_flags.numpy().copy()
        self._masses = self.model.particle_mass.numpy().astype(np.float64)
        self._graphs: dict[bool, object] = {}  # captured frame per self-contact state
        self._joint_q = self.model.joint_q.numpy().copy()
        self._joint_q_prev = self._joint_q.copy()
        self._robots_dirty = bool(self.robots)
        self._robots_moving = False
        self._commanded = False
        self._body_q: np.ndarray | None = None  # body poses read this frame (link_pose)

    # --- building -------------------------------------------------------------------------
    def _build_model(self, positions: np.ndarray):
        return self._finalize(self._scene_builder(positions))

    def _scene_builder(self, positions: np.ndarray):
        """A Newton builder of the scene: ground, table, head, robots, cloth at ``positions``."""
        wp, newton = self._wp, self._newton
        cfg, mat = self.cfg, self.cfg.resolved_material
        b = newton.ModelBuilder(gravity=(0.0, 0.0, -cfg.gravity_m_s2))
        ground = b.default_shape_cfg.copy()
        ground.mu = cfg.ground_friction
        ground.ke = cfg.solver.contact_stiffness_n_m
        b.add_ground_plane(cfg=ground)
        t = cfg.table
        top = b.default_shape_cfg.copy()
        top.mu = t.friction
        top.ke = cfg.solver.contact_stiffness_n_m
        hl, hw = t.half_extents_m
        b.add_shape_box(
            -1,
            xform=wp.transform((0.0, 0.0, 0.5 * t.height_m), wp.quat_identity()),
            hx=hl,
            hy=hw,
            hz=0.5 * t.height_m,
            cfg=top,
            label="table",
        )
        if cfg.head is not None:
            from clothlab.platform.head_scene import add_head

            add_head(b, cfg.head, t.height_m, wp, top)
        self.team_cfg = None
        if cfg.team is not None:
            from clothlab.platform.robot_bodies import add_team
            from clothlab.robots.mjcf import get_team

            self.team_cfg = get_team(cfg.team)
            add_team(b, self.team_cfg, wp)
        first_edge, first_tri = len(b.edge_rest_angle), len(b.tri_materials)
        b.add_cloth_mesh(
            pos=wp.vec3(0.0, 0.0, 0.0),
            rot=wp.quat_identity(),
            scale=1.0,
            vel=wp.vec3(0.0, 0.0, 0.0),
            vertices=[wp.vec3(u, v, 0.0) for u, v in self.mesh.rest_uv],
            indices=self.mesh.faces.ravel().tolist(),
            density=mat.areal_density_kg_m2,
            tri_ke=mat.stretch_stiffness_n_m,
            tri_ka=mat.area_stiffness_n_m,
            tri_kd=mat.membrane_damping_s,
            edge_ke=mat.bending_stiffness_n_m,
            edge_kd=mat.bending_damping_s,
            particle_radius=mat.thickness_m,
            label="cloth",
        )
        self._add_springs(b, mat)
        self._soften_collar(b, first_tri)
        # Bending rest angles come from the build positions; a garment is built with its panels
        # overlapping (folded flat at the seams), but its material is smooth there: flat rest.
        b.edge_rest_angle[first_edge:] = [0.0] * (len(b.edge_rest_angle) - first_edge)
        self._place(b, positions)
        return b

    def _finalize(self, b):
        """Colour and finalise a builder; contact settings; the robots' index maps."""
        cfg, mat = self.cfg, self.cfg.resolved_material
        b.color(include_bending=True)
        model = b.finalize(device=self.device)
        model.soft_contact_ke = cfg.solver.contact_stiffness_n_m
        model.soft_contact_kd = cfg.solver.contact_damping
        model.soft_contact_mu = mat.friction
        self.robots = {}
        if self.team_cfg is not None:
            from clothlab.platform.robot_bodies import member_bodies

            self.robots = {m.prefix: m for m in member_bodies(model, self.team_cfg)}
        return model

    def _soften_collar(self, builder, first_tri: int) -> None:
        """A garment's neckband: its triangles take the collar's membrane stiffness, if it has one.

        Only the stretch and area stiffness change (Newton's per-triangle ``tri_ke``, ``tri_ka``);
        damping stays stiffness-proportional, and mass, bending and contact are the body's.
        """
        stiffness = getattr(self.cfg.cloth, "collar_stretch_n_m", None)
        collar = getattr(self.mesh, "collar_faces", None)
        if stiffness is None or collar is None:
            return
        rows = builder.tri_materials
        if len(rows) - first_tri != len(collar):
            raise SimulationError(
                f"the garment has {len(collar)} triangles but Newton kept {len(rows) - first_tri} "
                "(degenerate ones dropped), so its neckband cannot be marked; use another "
                "resolution preset"
            )
        for f in np.flatnonzero(collar):
            _, _, kd, drag, lift = rows[first_tri + f]
            rows[first_tri + f] = (stiffness, stiffness, kd, drag, lift)

    def _add_springs(self, builder, mat) -> None:
        """The mesh's springs, if it has any (anisotropic textiles), at their flat rest lengths.

        Springs take their rest length from the particles' build positions, which are still the
        flat material coordinates here; their damping is stiffness-proportional like the
        membrane's (``kd = tri_kd × ke``).
        """
        springs = getattr(self.mesh, "springs", None)
        if springs is None or not len(springs):
            return
        start = len(builder.particle_q) - self.mesh.vertex_count
        for (i, j), ke in zip(springs, self.mesh.spring_stiffness_n_m, strict=True):
            builder.add_spring(
                start + int(i), start + int(j), float(ke), mat.membrane_damping_s * float(ke), 0.0
            )

    def _place(self, builder, positions: np.ndarray) -> None:
        """Move the (flat-built) cloth vertices to their initial positions.

        The cloth is added to the builder in its flat material shape, so the rest shape (triangle
        poses, areas, masses, flat bending rest angles) comes from the material coordinates, and
        only afterwards are the vertices placed where the start configuration wants them (a
        folded cloth must not take its folded shape as its rest shape).
        """
        start = len(builder.particle_q) - self.mesh.vertex_count
        for n, p in enumerate(positions):
            builder.particle_q[start + n] = self._wp.vec3(*p)

    def _build_solver(self, self_contact: bool | None = None):
        s, r = self.cfg.solver, self.cfg.resolution
        kwargs = {"iterations": r.iterations}
        if self.cfg.team is not None:
            kwargs["integrate_with_external_rigid_solver"] = True
        if s.self_contact if self_contact is None else self_contact:
            kwargs.update(
                particle_enable_self_contact=True,
                particle_self_contact_margin=self._contact_margin_m,
                particle_self_contact_gap=self._contact_gap_m,
                particle_vertex_contact_buffer_size=s.self_contact_buffer_vertex,
                particle_edge_contact_buffer_size=s.self_contact_buffer_edge,
            )
            from clothlab.platform.truncation import solver_class

            return solver_class(s.self_contact_truncation)(self.model, **kwargs)
        return self._newton.solvers.SolverVBD(self.model, **kwargs)

    def _build_gate(self):
        """The self-contact gate and the solver without self-contact, if the scene gates it."""
        s = self.cfg.solver
        if not (s.self_contact and s.self_contact_gated):
            return None, None
        from clothlab.platform.contact_gate import ContactGate

        query = self._contact_margin_m + self._contact_gap_m  # VBD's detection radius
        hold = round(s.self_contact_hold_s / self.clock.frame_dt_s)
        return ContactGate.for_mesh(self.mesh, query, hold), self._build_solver(self_contact=False)

    @property
    def _contact_margin_m(self) -> float:
        """Self-contact interaction distance: the cloth's thickness [m]."""
        return self.cfg.resolved_material.thickness_m

    @property
    def _contact_gap_m(self) -> float:
        """Self-contact detection slack beyond the margin: half the thickness [m]."""
        return 0.5 * self.cfg.resolved_material.thickness_m

    @property
    def self_contact_active(self) -> bool:
        """Whether the last frame stepped with self-contact."""
        return self._active is self.solver and self.cfg.solver.self_contact

    # --- reading ----------------------------------------------------------------------------
    @property
    def particle_count(self) -> int:
        """Number of cloth vertices."""
        return self.mesh.vertex_count

    @property
    def masses(self) -> np.ndarray:
        """``(N,)`` vertex masses [kg]."""
        return self._masses

    @property
    def cloth_mass_kg(self) -> float:
        """Total cloth mass [kg]."""
        return float(self._masses.sum())

    def positions(self) -> np.ndarray:
        """``(N, 3)`` vertex positions [m] (a copy)."""
        return self.state_0.particle_q.numpy().astype(np.float64)

    def velocities(self) -> np.ndarray:
        """``(N, 3)`` vertex velocities [m/s] (a copy)."""
        return self.state_0.particle_qd.numpy().astype(np.float64)

    def kinetic_energy(self, velocities: np.ndarray | None = None) -> float:
        """Kinetic energy of the cloth [J]."""
        v = self.velocities() if velocities is None else velocities
        return float(0.5 * np.einsum("i,ij,ij->", self._masses, v, v))

    def check(self) -> str | None:
        """Ask the watchdog; returns the reason to stop or ``None``."""
        return check_state(
            self.positions(), self.velocities(), self.time_s, self.cfg.watchdog, self.cfg.table
        )

    # --- anchors ----------------------------------------------------------------------------
    def anchor(self, name: str, vertices, targets: np.ndarray | None = None) -> None:
        """Hold ``vertices`` kinematically, at their current positions or at ``targets``."""
        vertices = np.asarray(vertices, dtype=np.int32).ravel()
        if vertices.size == 0 or vertices.min() < 0 or vertices.max() >= self.particle_count:
            raise ConfigError(
                f"anchor {name!r}: vertex indices must lie in [0, {self.particle_count})"
            )
        if targets is None:
            targets = self.positions()[vertices]
        self.anchors.add(name, vertices, np.asarray(targets, dtype=np.float64).reshape(-1, 3))
        self._flags[vertices] &= ~int(self._newton.ParticleFlags.ACTIVE)
        self.model.particle_flags.assign(self._flags)

    def move_anchor(self, name: str, targets: np.ndarray) -> None:
        """Move anchor ``name`` to ``targets`` ``(k, 3)`` over the next frame."""
        self.anchors.move(name, np.asarray(targets, dtype=np.float64).reshape(-1, 3))

    def release(self, name: str) -> None:
        """Let go of the vertices held by anchor ``name`` (they keep the anchor's velocity)."""
        vertices = self.anchors.release(name)
        self._flags[vertices] |= int(self._newton.ParticleFlags.ACTIVE)
        self.model.particle_flags.assign(self._flags)

    # --- robots -----------------------------------------------------------------------------
    def set_joint_positions(self, prefix: str, positions: dict[str, float]) -> None:
        """Command joint positions of robot ``prefix`` (URDF joint names) for the next frame."""
        self.command_joints(self._member(prefix), positions)

    def command_joints(self, member, positions: dict[str, float]) -> None:
        """:meth:`set_joint_positions` for a member's index maps (:meth:`member`)."""
        from clothlab.platform.robot_bodies import check_joint_names

        check_joint_names(member, positions)
        for name, value in positions.items():
            self._joint_q[member.q_index[name]] = value
        self._robots_dirty = self._commanded = True

    def set_base_pose(self, prefix: str, x: float, y: float, yaw: float) -> None:
        """Command the planar base pose of robot ``prefix`` relative to its mount [m, rad]."""
        self.command_base(self._member(prefix), x, y, yaw)

    def command_base(self, member, x: float, y: float, yaw: float) -> None:
        """:meth:`set_base_pose` for a member's index maps."""
        from clothlab.platform.robot_bodies import base_free_coordinates

        if member.base_q_start is None:
            raise ConfigError(f"robot {member.prefix!r} has a fixed base")
        s = member.base_q_start
        self._joint_q[s : s + 7] = base_free_coordinates(member, x, y, yaw)
        self._robots_dirty = self._commanded = True

    def body_pose(self, prefix: str, link: str) -> tuple[np.ndarray, np.ndarray]:
        """World position [m] and rotation matrix of link ``link`` of robot ``prefix``."""
        return self.link_pose(self._member(prefix), link)

    def link_pose(self, member, link: str) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`body_pose` for a member's index maps."""
        if link not in member.body_index:
            raise ConfigError(
                f"{member.prefix}: no link {link!r}; links: {', '.join(member.body_index)}"
            )
        self._update_robots()
        if self._body_q is None:  # one read from the device a frame: 4 link poses a frame
            self._body_q = self.state_0.body_q.numpy()
        x = self._body_q[member.body_index[link]].astype(np.float64)
        return x[:3], _quat_xyzw_to_matrix(x[3:])

    def member(self, prefix: str):
        """Index maps of robot ``prefix`` in the model (raises with the valid prefixes)."""
        return self._member(prefix)

    def _member(self, prefix: str):
        return find_member(self.robots, prefix)

    def _update_robots(self) -> None:
        """Pose the robot bodies from the commanded joints (forward kinematics), if changed.

        Joint velocities are the change since the last update over one frame.
        """
        if not self._robots_dirty:
            return
        qd = (self._joint_q - self._joint_q_prev) / self.clock.frame_dt_s
        self._robots_moving = bool(np.any(qd != 0.0))
        self.model.joint_q.assign(self._joint_q.astype(np.float32))
        self.model.joint_qd.assign(_free_safe_qd(qd, self.model).astype(np.float32))
        s0, s1 = self.state_0, self.state_1
        self._newton.eval_fk(self.model, self.model.joint_q, self.model.joint_qd, s0)
        self._wp.copy(s1.body_q, s0.body_q)  # both states, as one FK each would (one launch)
        self._wp.copy(s1.body_qd, s0.body_qd)
        self._body_q = None
        self._joint_q_prev = self._joint_q.copy()
        self._robots_dirty = False

    def step_frame(self) -> None:
        """Advance by one frame (:attr:`ClockCfg.frame_dt_s`); anchors reach their targets."""
        if self._robots_moving and not self._commanded:
            self._robots_dirty = True  # no new command: the robots stopped, zero velocity
        self._update_robots()
        self._commanded = False
        self.anchors.upload()
        contact = True
        if self._gate is not None:
            q = self.state_0.particle_q  # a gate on the device reads it there
            contact = self._gate.update(q if self._gate.on_device else q.numpy())
            self._active = self.solver if contact else self._solver_free
        if self.cfg.solver.graph_capture:
            self._wp.capture_launch(self.graph(contact))
        else:
            self._simulate_frame()
        self.anchors.hold()
        self._body_q = None
        self.time_s += self.clock.frame_dt_s
        self.frame += 1

    def step_frames(self, n: int) -> None:
        """Advance ``n`` frames with the anchors held where they are."""
        for _ in range(n):
            self.step_frame()

    def graph(self, self_contact: bool = True):
        """The captured frame for one state of the self-contact gate, captured on first use.

        ``self_contact`` is the gate's state (``True``: the world's own solver, with self-contact
        if the scene has it; ``False``: the gate's solver without it).

        Capture it from the thread that built the world before stepping from other threads
        (:func:`clothlab.platform.batch.run_lockstep` does): CUDA stream capture is tied to
        the capturing thread.
        """
        if self_contact not in self._graphs:
            active = self._active  # the capture records the solver it steps with
            if self._gate is not None:
                self._active = self.solver if self_contact else self._solver_free
            try:
                self._graphs[self_contact] = self._capture()
            finally:
                self._active = active
        return self._graphs[self_contact]

    def _capture(self):
        wp = self._wp
        # Run one frame uncaptured first: it compiles kernels and allocates lazy buffers. Its
        # physics is undone (measured: without this, the first frame of a world, and the first
        # of each gated solver, advanced the cloth two frames in one).
        arrays = [
            getattr(st, name)
            for st in (self.state_0, self.state_1)
            for name in ("particle_q", "particle_qd", "body_q", "body_qd")
            if getattr(st, name, None) is not None
        ]
        saved = [wp.clone(a) for a in arrays]
        self._simulate_frame()
        for a, b in zip(arrays, saved, strict=True):
            wp.copy(a, b)
        with wp.ScopedCapture(device=self.device) as capture:
            self._simulate_frame()
        return capture.graph

    def _simulate_frame(self) -> None:
        """Substeps of one frame. An even substep count keeps the state buffers in place."""
        n = self.clock.substeps_per_frame
        dt = self.clock.physics_dt_s
        frame_dt = self.clock.frame_dt_s
        damping = self.cfg.solver.air_damping_per_s
        s0, s1 = self.state_0, self.state_1
        for k in range(n):
            self.anchors.launch((k + 1) / n, frame_dt, s0, s1)
            s0.clear_forces()
            if damping > 0.0:
                self._wp.launch(
                    air_drag,
                    dim=self.particle_count,
                    inputs=[s0.particle_qd, self.model.particle_mass, damping],
                    outputs=[s0.particle_f],
                    device=self.device,
                )
            self.pipeline.collide(s0, self.contacts)
            self._active.step(s0, s1, self.control, self.contacts, dt)
            s0, s1 = s1, s0
        if n % 2 == 1:
            # Keep state_0 as "current" at frame end without relying on Python-side swaps, which
            # a captured graph cannot replay.
            self._wp.copy(self.state_0.particle_q, s0.particle_q)
            self._wp.copy(self.state_0.particle_qd, s0.particle_qd)

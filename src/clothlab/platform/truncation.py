"""VBD's penetration-free truncation with each edge-edge pair's plane built once.

After every colour of every iteration, Newton's VBD (1.8) truncates each vertex's move against
a division plane per self-contact record (``apply_planar_truncation_parallel_by_collision``).
Its edge-edge records are kept per edge, so a pair within the query radius is listed twice,
``(e1, e2)`` under ``e1`` and ``(e2, e1)`` under ``e2``, and the kernel builds the pair's plane
and truncates its four vertices against it twice. On a folded towel the edge-edge records are
85 % of all records and that kernel is half of the frame (docs/performance.md, "The folded
frame, kernel by kernel").

:func:`deduplicated_vbd` gives a subclass of ``SolverVBD`` whose truncation walks the same
records but skips ``(e1, e2)`` with ``e1 > e2`` when ``e2``'s list holds ``e1``: the pair's
plane is then built once, from ``e2``'s side. Which records to skip is found once after each
detection (:func:`mark_mirrored`), not in each of the truncations that follow. A record whose
mirror is missing (the detector is symmetric, but a full buffer or a distance at the radius's
rounding edge can drop one side) is truncated as before. Vertex-triangle records are walked as
Newton walks them.

Each plane is a certified separator on its own, so truncating against one of the two keeps the
penetration-free guarantee. The two builds of one pair are the same plane in exact arithmetic
but not always in float32: the separator search starts from the other edge and may settle on
another candidate axis, so a vertex's truncation factor (the smaller of the two before) may
differ, by up to 6e-4 measured. Where one side's build finds no strict separator and the
other does (a pair within float precision of touching), Newton's kernel truncated against the
valid one and this kernel may skip the pair, leaving it to the contact forces, as Newton does
when neither side finds one.
``tests/platform/test_truncation.py`` checks that the folded towel ends where Newton's own
kernel takes it, within a stated tolerance.

Everything else (rigid-soft DAT, the displacement cap) is Newton's: where rigid-soft DAT is on,
or self-contact is off, the solver falls back to Newton's method unchanged.
"""

from __future__ import annotations

import functools

import warp as wp
from newton._src.geometry.tri_mesh_collision import (
    TriMeshCollisionInfo,
    get_edge_colliding_edges_count,
    get_vertex_colliding_triangles_count,
)
from newton._src.solvers.vbd.particle_vbd_kernels import (
    NUM_THREADS_PER_COLLISION_PRIMITIVE,
    create_edge_edge_division_plane_closest_pt,
    create_vertex_triangle_division_plane_closest_pt,
)
from newton._src.solvers.vbd.rigid_vbd_kernels import planar_truncation_t

from clothlab.errors import ConfigError
from clothlab.platform.scene import SELF_CONTACT_TRUNCATIONS

_THREADS = wp.constant(NUM_THREADS_PER_COLLISION_PRIMITIVE)


@wp.func
def _truncate(
    x: wp.vec3,
    dx: wp.vec3,
    v: int,
    n: wp.vec3,
    d: wp.vec3,
    gamma: float,
    eps: float,
    truncation_t_out: wp.array[float],
):
    """Lower ``v``'s truncation factor to keep its move on ``n``'s side of the plane at ``d``."""
    t = planar_truncation_t(x, dx, n, d, gamma, eps)
    if t < 1.0:
        wp.atomic_min(truncation_t_out, v, t)


@wp.func
def _lists(collision_info: TriMeshCollisionInfo, e: int, other: int):
    """Whether edge ``e``'s stored collision list holds edge ``other``."""
    offset = collision_info.edge_colliding_edges_offsets[e]
    count = get_edge_colliding_edges_count(collision_info, e)
    for k in range(count):
        if collision_info.edge_colliding_edges[2 * (offset + k) + 1] == other:
            return True
    return False


@wp.kernel
def mark_mirrored(collision_info: TriMeshCollisionInfo, built_there: wp.array[wp.int32]):
    """Flag each stored record ``(e1, e2)`` with ``e1 > e2`` whose mirror ``e2``'s list holds."""
    e1 = wp.tid()
    offset = collision_info.edge_colliding_edges_offsets[e1]
    for k in range(get_edge_colliding_edges_count(collision_info, e1)):
        e2 = collision_info.edge_colliding_edges[2 * (offset + k) + 1]
        flag = 0
        if e2 != -1 and e1 > e2 and _lists(collision_info, e2, e1):
            flag = 1
        built_there[offset + k] = flag


@wp.kernel
def truncate_once_per_pair(
    pos: wp.array[wp.vec3],
    displacement_in: wp.array[wp.vec3],
    tri_indices: wp.array2d[wp.int32],
    edge_indices: wp.array2d[wp.int32],
    collision_info: TriMeshCollisionInfo,
    gamma: float,
    built_there: wp.array[wp.int32],
    truncation_t_out: wp.array[float],
):
    """Newton's per-record planar truncation, each mirrored edge-edge pair built once.

    ``built_there`` is :func:`mark_mirrored`'s flags for the records of the last detection.
    """
    t_id = wp.tid()
    primitive = t_id // _THREADS
    counter = t_id % _THREADS

    if primitive < collision_info.edge_colliding_edges_buffer_sizes.shape[0]:
        e1 = primitive
        offset = collision_info.edge_colliding_edges_offsets[e1]
        count = get_edge_colliding_edges_count(collision_info, e1)
        while counter < count:
            e2 = collision_info.edge_colliding_edges[2 * (offset + counter) + 1]
            # a flagged record's mirror (e2, e1) is walked under e2 and built there
            if e2 != -1 and built_there[offset + counter] == 0:
                a1 = edge_indices[e1, 2]
                a2 = edge_indices[e1, 3]
                b1 = edge_indices[e2, 2]
                b2 = edge_indices[e2, 3]
                xa1 = pos[a1]
                xa2 = pos[a2]
                xb1 = pos[b1]
                xb2 = pos[b2]
                da1 = displacement_in[a1]
                da2 = displacement_in[a2]
                db1 = displacement_in[b1]
                db2 = displacement_in[b2]
                valid, n, d, eps = create_edge_edge_division_plane_closest_pt(
                    xa1, da1, xa2, da2, xb1, db1, xb2, db2
                )
                if valid:  # no strict separator: left to the contact forces, as in Newton
                    _truncate(xa1, da1, a1, n, d, gamma, eps, truncation_t_out)
                    _truncate(xa2, da2, a2, n, d, gamma, eps, truncation_t_out)
                    _truncate(xb1, db1, b1, -n, d, gamma, eps, truncation_t_out)
                    _truncate(xb2, db2, b2, -n, d, gamma, eps, truncation_t_out)
            counter += _THREADS

    counter = t_id % _THREADS
    if primitive < collision_info.vertex_colliding_triangles_buffer_sizes.shape[0]:
        v = primitive
        xv = pos[v]
        dv = displacement_in[v]
        offset = collision_info.vertex_colliding_triangles_offsets[v]
        count = get_vertex_colliding_triangles_count(collision_info, v)
        while counter < count:
            tri = collision_info.vertex_colliding_triangles[(offset + counter) * 2 + 1]
            if tri != -1:
                a = tri_indices[tri, 0]
                b = tri_indices[tri, 1]
                c = tri_indices[tri, 2]
                xa = pos[a]
                xb = pos[b]
                xc = pos[c]
                da = displacement_in[a]
                db = displacement_in[b]
                dc = displacement_in[c]
                valid, n, d, eps = create_vertex_triangle_division_plane_closest_pt(
                    xv, dv, xa, da, xb, db, xc, dc
                )
                if valid:
                    _truncate(xv, dv, v, n, d, gamma, eps, truncation_t_out)
                    _truncate(xa, da, a, -n, d, gamma, eps, truncation_t_out)
                    _truncate(xb, db, b, -n, d, gamma, eps, truncation_t_out)
                    _truncate(xc, dc, c, -n, d, gamma, eps, truncation_t_out)
            counter += _THREADS


def solver_class(truncation: str):
    """The VBD solver class for a ``SolverCfg.self_contact_truncation`` name.

    ``"newton"`` is looked up in ``newton.solvers`` at each call (a benchmark may replace it).
    """
    if truncation == "newton":
        import newton.solvers

        return newton.solvers.SolverVBD
    if truncation == "once-per-pair":
        return deduplicated_vbd()
    raise ConfigError(
        f"unknown self-contact truncation {truncation!r}; choose one of "
        f"{', '.join(SELF_CONTACT_TRUNCATIONS)}"
    )


@functools.cache
def deduplicated_vbd():
    """``SolverVBD`` with :func:`truncate_once_per_pair` as its self-contact truncation."""
    from newton._src.solvers.vbd.particle_vbd_kernels import apply_truncation_ts
    from newton.solvers import SolverVBD

    class SolverVBDOncePerPair(SolverVBD):
        """Newton's VBD; the self-contact truncation builds each edge-edge plane once."""

        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            self._built_there = None
            """Per stored edge-edge record: 1 where its mirror is stored and built instead."""
            if self.particle_enable_self_contact:  # allocated here, never inside a capture
                records = self.trimesh_collision_info.edge_colliding_edges.shape[0] // 2
                self._built_there = wp.zeros(records, dtype=wp.int32, device=self.device)

        def _collision_detection_penetration_free(self, current_state, *, reset_reference=True):
            super()._collision_detection_penetration_free(
                current_state, reset_reference=reset_reference
            )
            if self._built_there is None:
                return
            info = self.trimesh_collision_info
            wp.launch(
                mark_mirrored,
                dim=info.edge_colliding_edges_offsets.shape[0] - 1,
                inputs=[info],
                outputs=[self._built_there],
                device=self.device,
            )

        def _penetration_free_truncation(self, state, contacts):
            if self._built_there is None or (self.rigid_soft_enable_dat and contacts is not None):
                return super()._penetration_free_truncation(state, contacts)
            # Newton's cap: half the detection slack per side, times the relaxation.
            cap = self._self_contact_query_radius * self.dat_conservative_bound_relaxation * 0.5
            self.truncation_ts.fill_(1.0)
            wp.launch(
                truncate_once_per_pair,
                dim=self.particle_self_contact_evaluation_kernel_launch_size,
                inputs=[
                    self.pos_prev_collision_detection,
                    self.particle_displacements,
                    self.model.tri_indices,
                    self.model.edge_indices,
                    self.trimesh_collision_info,
                    self.dat_conservative_bound_relaxation,
                    self._built_there,
                ],
                outputs=[self.truncation_ts],
                device=self.device,
            )
            wp.launch(
                apply_truncation_ts,
                dim=self.model.particle_count,
                inputs=[
                    self.pos_prev_collision_detection,
                    self.particle_displacements,
                    self.truncation_ts,
                    cap,
                ],
                outputs=[self.particle_displacements, state.particle_q],
                device=self.device,
            )
            return None

    return SolverVBDOncePerPair

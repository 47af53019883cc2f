"""The elastic stiffness matrix ``∂f/∂x`` of a Newton cloth model, by element finite differences.

Newton's VBD solver only needs (and only provides) each vertex's own 3 × 3 Hessian block. The
equilibrium solve (:mod:`clothlab.platform.equilibrium`) needs the whole sparse matrix, coupling
blocks included. This module differentiates Newton's own element force functions (the
Neo-Hookean membrane and the dihedral bending of :mod:`newton._src.solvers.vbd`) by central
differences, element by element, in one kernel launch:

- the vertices get a distance-2 colouring (no two vertices of a colour share an element, nor a
  neighbour), and one perturbed copy of the positions is made per colour, axis and sign;
- a thread per (element, perturbed vertex ``b``, axis ``d``) reads the copy in which ``b`` — the
  only vertex of its colour in that element — moved by ``±h`` along ``d``, and differences the
  element's force on each of its vertices: one column of the element's stiffness blocks;
- the element blocks are summed into a CSR matrix whose pattern is computed once.

The sum over elements of element differences is exactly the difference of the summed forces, so
the matrix is the central-difference Jacobian of :meth:`EquilibriumSolver.elastic_forces` with
about 1/5 of the work of differencing whole force evaluations and one launch instead of
``6 × colours``.
"""

from __future__ import annotations

import numpy as np

from clothlab.errors import SimulationError
from clothlab.platform.engine import import_newton

wp, _newton = import_newton()
from newton._src.solvers.vbd.particle_vbd_kernels import (  # noqa: E402
    compute_angle_derivative,
    compute_normalized_vector_derivative,
    evaluate_neo_hookean_membrane_force_hessian,
)


@wp.kernel
def _perturbed_copies(
    pos: wp.array(dtype=wp.vec3),
    colour: wp.array(dtype=wp.int32),
    h: float,
    out: wp.array2d(dtype=wp.vec3),
):
    k, i = wp.tid()  # copy k = 6 × colour + 2 × axis + (0: +h, 1: −h)
    x = pos[i]
    if colour[i] == k // 6:
        d = (k % 6) // 2
        s = h
        if k % 2 == 1:
            s = -h
        x[d] = x[d] + s
    out[k, i] = x


@wp.kernel
def _triangle_columns(
    copies: wp.array2d(dtype=wp.vec3),
    colour: wp.array(dtype=wp.int32),
    h: float,
    dt: float,
    tri_indices: wp.array2d(dtype=wp.int32),
    tri_poses: wp.array(dtype=wp.mat22),
    tri_materials: wp.array2d(dtype=float),
    tri_areas: wp.array(dtype=float),
    out: wp.array4d(dtype=wp.vec3),
):
    t, b, d = wp.tid()
    mu = tri_materials[t, 0]
    lmbd = tri_materials[t, 1]
    if mu <= 0.0 and lmbd <= 0.0:
        return
    k = 6 * colour[tri_indices[t, b]] + 2 * d
    plus = copies[k]
    minus = copies[k + 1]
    for a in range(3):
        fp, _hp = evaluate_neo_hookean_membrane_force_hessian(
            t, a, plus, plus, tri_indices, tri_poses[t], tri_areas[t], mu, lmbd,
            tri_materials[t, 2], dt,
        )  # fmt: skip
        fm, _hm = evaluate_neo_hookean_membrane_force_hessian(
            t, a, minus, minus, tri_indices, tri_poses[t], tri_areas[t], mu, lmbd,
            tri_materials[t, 2], dt,
        )  # fmt: skip
        out[t, a, b, d] = (fp - fm) / (2.0 * h)


_Mat43 = wp.types.matrix(shape=(4, 3), dtype=wp.float32)


@wp.func
def _bending_forces(
    x0: wp.vec3, x1: wp.vec3, x2: wp.vec3, x3: wp.vec3, k: float, rest_angle: float
) -> _Mat43:
    """Forces ``−k (θ − θ₀) ∂θ/∂x`` of a bending edge on its four vertices (rows).

    Newton's dihedral bending force (``evaluate_dihedral_angle_based_bending_force_hessian``,
    its damping left out), computed once for all four vertices: Newton's function returns one
    vertex's force and recomputes every angle derivative for each. Vertex order as Newton's:
    the two opposite vertices, then the edge.
    """
    f = _Mat43()
    x02, x03, x13, x12, edge = x2 - x0, x3 - x0, x3 - x1, x2 - x1, x3 - x2
    n1, n2 = wp.cross(x02, x03), wp.cross(x13, x12)
    l1, l2, le = wp.length(n1), wp.length(n2), wp.length(edge)
    if l1 < 1.0e-6 or l2 < 1.0e-6 or le < 1.0e-6:  # degenerate: no force, as Newton's
        return f
    n1h, n2h, eh = n1 / l1, n2 / l2, edge / le
    sin_t, cos_t = wp.dot(wp.cross(n1h, n2h), eh), wp.dot(n1h, n2h)
    de_dtheta = k * (wp.atan2(sin_t, cos_t) - rest_angle)
    s1, s2, se, zero = wp.skew(n1h), wp.skew(n2h), wp.skew(edge), wp.mat33(0.0)
    d1 = compute_normalized_vector_derivative(l1, n1h, se)
    d2 = compute_normalized_vector_derivative(l2, n2h, -se)
    f[0] = -de_dtheta * compute_angle_derivative(n1h, n2h, eh, d1, zero, sin_t, cos_t, s1, s2)
    f[1] = -de_dtheta * compute_angle_derivative(n1h, n2h, eh, zero, d2, sin_t, cos_t, s1, s2)
    d1 = compute_normalized_vector_derivative(l1, n1h, -wp.skew(x03))
    d2 = compute_normalized_vector_derivative(l2, n2h, wp.skew(x13))
    f[2] = -de_dtheta * compute_angle_derivative(n1h, n2h, eh, d1, d2, sin_t, cos_t, s1, s2)
    d1 = compute_normalized_vector_derivative(l1, n1h, wp.skew(x02))
    d2 = compute_normalized_vector_derivative(l2, n2h, -wp.skew(x12))
    f[3] = -de_dtheta * compute_angle_derivative(n1h, n2h, eh, d1, d2, sin_t, cos_t, s1, s2)
    return f


@wp.kernel
def _bending_columns(
    copies: wp.array2d(dtype=wp.vec3),
    colour: wp.array(dtype=wp.int32),
    h: float,
    edge_indices: wp.array2d(dtype=wp.int32),
    edge_rest_angles: wp.array(dtype=float),
    edge_rest_length: wp.array(dtype=float),
    edge_bending_properties: wp.array2d(dtype=float),
    out: wp.array4d(dtype=wp.vec3),
):
    e, b, d = wp.tid()
    stiffness = edge_bending_properties[e, 0]
    if stiffness <= 0.0 or edge_indices[e, 0] < 0 or edge_indices[e, 1] < 0:
        return
    k = 6 * colour[edge_indices[e, b]] + 2 * d
    plus = copies[k]
    minus = copies[k + 1]
    i0, i1, i2, i3 = edge_indices[e, 0], edge_indices[e, 1], edge_indices[e, 2], edge_indices[e, 3]
    ke, rest = stiffness * edge_rest_length[e], edge_rest_angles[e]
    fp = _bending_forces(plus[i0], plus[i1], plus[i2], plus[i3], ke, rest)
    fm = _bending_forces(minus[i0], minus[i1], minus[i2], minus[i3], ke, rest)
    for a in range(4):
        out[e, a, b, d] = (fp[a] - fm[a]) / (2.0 * h)


def coupling_graph(n: int, triangles: np.ndarray, bending_edges: np.ndarray):
    """Sparse boolean ``(n, n)`` matrix of vertices that share an element (stiffness pattern)."""
    from scipy import sparse

    rows, cols = [], []
    for elems in (triangles, bending_edges):
        for a in range(elems.shape[1]):
            for b in range(elems.shape[1]):
                ok = (elems[:, a] >= 0) & (elems[:, b] >= 0)
                rows.append(elems[ok, a])
                cols.append(elems[ok, b])
    r, c = np.concatenate(rows), np.concatenate(cols)
    g = sparse.coo_matrix((np.ones(r.size, dtype=bool), (r, c)), shape=(n, n)).tocsr()
    return (g + sparse.identity(n, dtype=bool, format="csr")).astype(bool)


def distance2_colouring(graph) -> np.ndarray:
    """Greedy distance-2 colouring: one colour index per vertex.

    No two vertices of a colour are neighbours or share a neighbour, so no element holds two
    vertices of one colour.
    """
    square = (graph.astype(np.int32) @ graph.astype(np.int32)).tocsr()
    n = graph.shape[0]
    colour = np.full(n, -1)
    for v in range(n):
        used = set(colour[square.indices[square.indptr[v] : square.indptr[v + 1]]].tolist())
        c = 0
        while c in used:
            c += 1
        colour[v] = c
    return colour


def _block_entries(elems: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Global (row, col) of every entry ``out[e, a, b, d][c]`` of an element-column array."""
    nv = elems.shape[1]
    va = np.broadcast_to(elems[:, :, None, None, None], (len(elems), nv, nv, 3, 3))
    vb = np.broadcast_to(elems[:, None, :, None, None], (len(elems), nv, nv, 3, 3))
    d = np.arange(3)[None, None, None, :, None]
    c = np.arange(3)[None, None, None, None, :]
    return (3 * va + c).ravel(), (3 * vb + d).ravel()


def _project_blocks(cols: np.ndarray) -> np.ndarray:
    """Element Jacobian columns ``[e, a, b, d, c]`` with each element's Hessian made PSD."""
    n, k = cols.shape[0], cols.shape[1]
    jac = cols.transpose(0, 1, 4, 2, 3).reshape(n, 3 * k, 3 * k).astype(np.float64)
    hess = -0.5 * (jac + jac.transpose(0, 2, 1))  # energy Hessian, symmetrised
    lam, vec = np.linalg.eigh(hess)
    hess = (vec * np.maximum(lam, 0.0)[:, None, :]) @ vec.transpose(0, 2, 1)  # 4× einsum
    return (-hess).reshape(n, k, 3, k, 3).transpose(0, 1, 3, 4, 2)


class StiffnessFD:
    """Assembles the elastic stiffness of a finalised Newton cloth model (see the module docs).

    Args:
        model: The Newton model (triangles and bending edges; no tetrahedra).
        device: Warp device the kernels run on.
        step_m: Central-difference step [m] (positions are float32; 1e-5 m balances truncation
            against round-off on cloth stiffness).
        dt: The physics step [s] (Newton's damping terms take it; they vanish here because each
            element is evaluated with its position as its own previous position).
    """

    def __init__(self, model, device, step_m: float, dt: float):
        from scipy import sparse

        if model.tet_count:
            raise SimulationError("the stiffness assembly handles cloth (triangles) only, no tets")
        self._m, self._device, self._h, self._dt = model, device, float(step_m), float(dt)
        n = model.particle_count
        tri, edges = model.tri_indices.numpy(), model.edge_indices.numpy()
        self.graph = coupling_graph(n, tri, edges)
        self.colour = distance2_colouring(self.graph)
        copies = 6 * (int(self.colour.max()) + 1)
        self._colour = wp.array(self.colour.astype(np.int32), dtype=wp.int32, device=device)
        self._x = wp.zeros(n, dtype=wp.vec3, device=device)
        self._copies = wp.zeros((copies, n), dtype=wp.vec3, device=device)
        self._tri_out = wp.zeros((len(tri), 3, 3, 3), dtype=wp.vec3, device=device)
        safe = np.where(edges < 0, 0, edges)  # boundary edges stay zero in the kernel
        self._edge_out = wp.zeros((len(edges), 4, 4, 3), dtype=wp.vec3, device=device)
        rows, cols = zip(*(_block_entries(e) for e in (tri, safe)), strict=True)
        rows, cols = np.concatenate(rows), np.concatenate(cols)
        keys = rows.astype(np.int64) * (3 * n) + cols
        unique, self._slot = np.unique(keys, return_inverse=True)
        r, c = np.divmod(unique, 3 * n)
        self._pattern = sparse.csr_matrix((np.zeros(unique.size), (r, c)), shape=(3 * n, 3 * n))
        if self._pattern.nnz != unique.size or not self._pattern.has_sorted_indices:
            raise SimulationError("internal: the stiffness pattern lost entries")  # keys: row-major
        self.copies = copies

    def __call__(self, positions: np.ndarray, project: bool = False):
        """Sparse CSR ``(3N, 3N)`` Jacobian of the elastic forces at ``positions`` [N/m].

        Args:
            positions: ``(N, 3)`` vertex positions [m].
            project: Make every element's energy Hessian positive semi-definite first (clamp
                its negative eigenvalues to zero): the "projected Newton" matrix, whose steps go
                downhill in energy even where the cloth is compressed or buckled.
        """
        m, dev, h = self._m, self._device, self._h
        self._x.assign(np.asarray(positions, dtype=np.float32))
        wp.launch(
            _perturbed_copies, dim=self._copies.shape, inputs=[self._x, self._colour, h],
            outputs=[self._copies], device=dev,
        )  # fmt: skip
        if self._tri_out.shape[0]:
            wp.launch(
                _triangle_columns, dim=(self._tri_out.shape[0], 3, 3),
                inputs=[self._copies, self._colour, h, self._dt, m.tri_indices, m.tri_poses,
                        m.tri_materials, m.tri_areas],
                outputs=[self._tri_out], device=dev,
            )  # fmt: skip
        if self._edge_out.shape[0]:
            wp.launch(
                _bending_columns, dim=(self._edge_out.shape[0], 4, 3),
                inputs=[self._copies, self._colour, h, m.edge_indices,
                        m.edge_rest_angle, m.edge_rest_length, m.edge_bending_properties],
                outputs=[self._edge_out], device=dev,
            )  # fmt: skip
        blocks = [self._tri_out.numpy(), self._edge_out.numpy()]
        if project:
            blocks = [_project_blocks(b) for b in blocks]
        vals = np.concatenate([b.ravel() for b in blocks])
        out = self._pattern.copy()
        out.data = np.bincount(self._slot, weights=vals.astype(np.float64),
                               minlength=out.data.size)  # fmt: skip
        return out

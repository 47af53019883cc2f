"""Converged hold forces: the cloth's nearest static equilibrium, found by a Newton solve.

Why: VBD runs a fixed number of Gauss–Seidel iterations per step. A cloth that looks still is then
at a fixed point of the truncated iteration, not at an equilibrium: every free vertex keeps a
residual force, and the element forces on held vertices are wrong by the sum of those residuals
(a towel hung by two corners read 21× its weight on the coarse preset; see docs/forces.md). That
bias is systematic, so averaging does not remove it.

What: starting from the simulated positions, this module converges the *static* problem of the
free vertices — elastic forces (Newton's own VBD membrane and bending terms, evaluated by its warp
functions), gravity and inertia (``−m a`` from the simulation) — with the held vertices fixed,
by a few proximal Newton iterations on a finite-difference stiffness matrix (assembled in
``3 × colours`` force evaluations with a distance-2 colouring of the mesh). The reactions of the
held groups at that equilibrium are the converged hold forces. Vertices resting on the table or
the floor form a ``support`` group that sticks (static friction), so a towel lying on the table
reads its weight there.

How you know it converged: internal forces cancel in sum, so ``Σ reactions + M g − M a`` equals
minus the sum of the free vertices' residuals. That sum (``balance_error_N``), against the cloth's
weight, is the certificate; the largest single residual is reported too.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clothlab.platform.engine import import_newton
from clothlab.validate import require_positive

wp, _newton = import_newton()
from newton._src.solvers.vbd.particle_vbd_kernels import (  # noqa: E402
    MeshAdjacencyData,
    accumulate_elasticity_force_and_hessian,
)


@wp.kernel
def _elastic_forces(
    dt: float,
    pos: wp.array(dtype=wp.vec3),
    tri_indices: wp.array2d(dtype=wp.int32),
    tri_poses: wp.array(dtype=wp.mat22),
    tri_materials: wp.array2d(dtype=float),
    tri_areas: wp.array(dtype=float),
    edge_indices: wp.array2d(dtype=wp.int32),
    edge_rest_angles: wp.array(dtype=float),
    edge_rest_length: wp.array(dtype=float),
    edge_bending_properties: wp.array2d(dtype=float),
    tet_indices: wp.array2d(dtype=wp.int32),
    tet_poses: wp.array(dtype=wp.mat33),
    tet_materials: wp.array2d(dtype=float),
    adjacency: MeshAdjacencyData,
    out: wp.array(dtype=wp.vec3),
):
    i = wp.tid()
    f, _h = accumulate_elasticity_force_and_hessian(
        i, dt, pos, pos, tri_indices, tri_poses, tri_materials, tri_areas, edge_indices,
        edge_rest_angles, edge_rest_length, edge_bending_properties, tet_indices, tet_poses,
        tet_materials, adjacency, wp.vec3(0.0), wp.mat33(0.0),
    )  # fmt: skip
    out[i] = f


@dataclass(frozen=True)
class EquilibriumCfg:
    """Settings of the equilibrium solve."""

    iterations: int = 3
    """Most Newton iterations [-]."""
    balance_tolerance: float = 0.005
    """Converged when the free vertices' residuals sum to less than this fraction of the cloth's
    weight (the force balance of the cloth then closes to that fraction) [-]."""
    fd_step_m: float = 1e-5
    """Finite-difference step of the stiffness assembly [m] (positions are float32)."""
    proximal_rate_per_s: float = 1.0
    """Proximal term ``m ω²`` added to the stiffness [1/s]: regularises the zero-stiffness
    modes of a hanging cloth (rotation about a single held point); small against the cloth's
    stiffness, so it barely slows convergence."""
    support_distance_m: float = 1.5
    """A vertex within this many cloth thicknesses of the table top or floor is supported."""

    def __post_init__(self) -> None:
        require_positive("equilibrium iterations", self.iterations)
        require_positive("balance tolerance", self.balance_tolerance)
        require_positive("finite-difference step", self.fd_step_m, "m")
        require_positive("proximal rate", self.proximal_rate_per_s, "1/s")
        require_positive("support distance", self.support_distance_m)


@dataclass(frozen=True)
class Equilibrium:
    """The converged static state and the reactions of the held groups."""

    positions: np.ndarray
    """``(N, 3)`` equilibrium positions [m]."""
    forces_N: dict[str, np.ndarray]
    """Group name → total force the holder exerts on the cloth, world axes [N]."""
    torques_Nm: dict[str, np.ndarray]
    """Group name → torque of those forces about the group's centroid, world axes [N·m]."""
    balance_error_N: float
    """Norm of the residual forces summed over the free vertices [N]: by how much
    ``Σ reactions + M g − M a`` fails to close (the convergence certificate)."""
    residual_max_N: float
    """Largest residual force left on one free vertex [N] (positions are float32, which puts a
    floor of about 1e-3 N under it on a stiff cloth)."""
    weight_N: float
    """The cloth's weight, the scale the balance is judged against [N]."""
    displacement_max_m: float
    """How far the equilibrium is from the simulated state [m]."""
    iterations: int
    """Newton iterations used."""
    converged: bool
    """``balance_error_N <= balance_tolerance × weight_N``."""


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


def distance2_colours(graph) -> list[np.ndarray]:
    """Greedy colouring in which no two vertices of a colour share a neighbour.

    Perturbing all vertices of one colour at once then changes each vertex's force through at
    most one perturbed vertex, so a stiffness column block can be read off one evaluation.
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
    return [np.flatnonzero(colour == c) for c in range(colour.max() + 1)]


class EquilibriumSolver:
    """Converges the static problem of a cloth world's free vertices (see the module docstring).

    Args:
        world: The cloth world (:class:`clothlab.platform.world.ClothWorld`).
        cfg: Solver settings.
    """

    def __init__(self, world, cfg: EquilibriumCfg | None = None):
        self.world = world
        self.cfg = cfg or EquilibriumCfg()
        m = world.model
        self._n = world.particle_count
        self._graph = coupling_graph(self._n, m.tri_indices.numpy(), m.edge_indices.numpy())
        self._colours = distance2_colours(self._graph)
        self._pos = wp.zeros(self._n, dtype=wp.vec3, device=world.device)
        self._out = wp.zeros(self._n, dtype=wp.vec3, device=world.device)
        g = np.array([0.0, 0.0, -world.cfg.gravity_m_s2])
        self._weight = world.masses[:, None] * g

    def elastic_forces(self, positions: np.ndarray) -> np.ndarray:
        """``(N, 3)`` elastic (membrane + bending) forces on every vertex at ``positions`` [N]."""
        m = self.world.model
        self._pos.assign(positions.astype(np.float32))
        wp.launch(
            _elastic_forces,
            dim=self._n,
            inputs=[
                self.world.clock.physics_dt_s, self._pos, m.tri_indices, m.tri_poses,
                m.tri_materials, m.tri_areas, m.edge_indices, m.edge_rest_angle,
                m.edge_rest_length, m.edge_bending_properties, m.tet_indices, m.tet_poses,
                m.tet_materials, self.world.solver.particle_adjacency,
            ],
            outputs=[self._out],
            device=self.world.device,
        )  # fmt: skip
        return self._out.numpy().astype(np.float64)

    def supported(self, positions: np.ndarray) -> np.ndarray:
        """Indices of vertices resting on the table top or the floor."""
        w = self.world
        reach = self.cfg.support_distance_m * w.cfg.resolved_material.thickness_m
        hl, hw = w.cfg.table.half_extents_m
        on_top = (
            (np.abs(positions[:, 0]) <= hl)
            & (np.abs(positions[:, 1]) <= hw)
            & (np.abs(positions[:, 2] - w.cfg.table.height_m) <= reach)
        )
        return np.flatnonzero(on_top | (positions[:, 2] <= reach))

    def stiffness(self, positions: np.ndarray):
        """Sparse ``(3N, 3N)`` Jacobian ``∂f/∂x`` of the elastic forces, by central differences."""
        from scipy import sparse

        eps, rows, cols, vals = self.cfg.fd_step_m, [], [], []
        for colour in self._colours:
            block = self._graph[colour].tocoo()  # (local owner j, neighbour k)
            owner, k = colour[block.row], block.col
            for d in range(3):
                plus, minus = positions.copy(), positions.copy()
                plus[colour, d] += eps
                minus[colour, d] -= eps
                df = (self.elastic_forces(plus) - self.elastic_forces(minus)) / (2.0 * eps)
                for c in range(3):
                    rows.append(3 * k + c)
                    cols.append(3 * owner + d)
                    vals.append(df[k, c])
        r, c, v = (np.concatenate(x) for x in (rows, cols, vals))
        return sparse.csr_matrix((v, (r, c)), shape=(3 * self._n, 3 * self._n))

    def solve(
        self,
        held: dict[str, np.ndarray],
        positions: np.ndarray | None = None,
        accelerations: np.ndarray | None = None,
        support: bool = True,
    ) -> Equilibrium:
        """Converge the free vertices and return the reactions of the held groups.

        Args:
            held: Group name → indices of vertices held in place (grasps, anchors).
            positions: ``(N, 3)`` start positions [m]; default the world's current state.
            accelerations: ``(N, 3)`` vertex accelerations to keep as inertia ``−m a`` [m/s²];
                default zero (quasi-static).
            support: Treat vertices on the table top or floor as a sticking ``support`` group.
        """
        x = self.world.positions() if positions is None else np.array(positions, dtype=float)
        groups = {k: np.asarray(v, dtype=np.int64).ravel() for k, v in held.items()}
        fixed = np.zeros(self._n, dtype=bool)
        for v in groups.values():
            fixed[v] = True
        if support and (sup := np.setdiff1d(self.supported(x), np.flatnonzero(fixed))).size:
            groups["support"] = sup
            fixed[sup] = True
        external = self._weight.copy()
        if accelerations is not None:
            external -= self.world.masses[:, None] * accelerations
        x0, free = x.copy(), np.repeat(~fixed, 3)
        weight = float(np.abs(self._weight[:, 2]).sum())
        for it in range(self.cfg.iterations + 1):
            r = self.elastic_forces(x) + external
            balance = float(np.linalg.norm(r[~fixed].sum(axis=0)))
            if balance <= self.cfg.balance_tolerance * weight or it == self.cfg.iterations:
                break
            x = self._newton_step(x, r, free)
        return self._result(x, x0, r, groups, fixed, balance, weight, it)

    def _newton_step(self, x: np.ndarray, r: np.ndarray, free: np.ndarray) -> np.ndarray:
        from scipy import sparse
        from scipy.sparse.linalg import spsolve

        jac = self.stiffness(x)[free][:, free]
        prox = np.repeat(self.world.masses, 3)[free] * self.cfg.proximal_rate_per_s**2
        delta = spsolve((-jac + sparse.diags(prox)).tocsc(), r.ravel()[free])
        step = x.ravel().copy()
        step[free] += delta
        return step.reshape(-1, 3)

    def _result(self, x, x0, r, groups, fixed, balance, weight, it) -> Equilibrium:
        forces, torques = {}, {}
        for name, v in groups.items():
            f = -r[v]
            forces[name] = f.sum(axis=0)
            torques[name] = np.cross(x[v] - x[v].mean(axis=0), f).sum(axis=0)
        return Equilibrium(
            positions=x,
            forces_N=forces,
            torques_Nm=torques,
            balance_error_N=balance,
            residual_max_N=float(np.abs(r[~fixed]).max(initial=0.0)),
            weight_N=weight,
            displacement_max_m=float(np.abs(x - x0).max()),
            iterations=it,
            converged=balance <= self.cfg.balance_tolerance * weight,
        )

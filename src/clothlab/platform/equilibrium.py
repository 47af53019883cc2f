"""Converged hold forces: the cloth's nearest static equilibrium, found by a Newton solve.

Why: VBD runs a fixed number of Gauss–Seidel iterations per step. A cloth that looks still is then
at a fixed point of the truncated iteration, not at an equilibrium: every free vertex keeps a
residual force, and the element forces on held vertices are wrong by the sum of those residuals
(a towel hung by two corners read 21× its weight on the coarse preset; see docs/forces.md). That
bias is systematic, so averaging does not remove it.

What: starting from the simulated positions, this module converges the *static* problem of the
free vertices — elastic forces (Newton's own VBD membrane and bending terms, evaluated by its warp
functions), gravity and inertia (``−m a`` from the simulation) — with the held vertices fixed,
by a few proximal Newton iterations on a finite-difference stiffness matrix (assembled element
by element in one kernel launch, :mod:`clothlab.platform.stiffness`). The reactions of the
held groups at that equilibrium are the converged hold forces. Vertices resting on the table or
the floor form a ``support`` group that sticks (static friction), so a towel lying on the table
reads its weight there.

How you know it converged: internal forces cancel in sum, so ``Σ reactions + M g − M a`` equals
minus the sum of the free vertices' residuals. That sum (``balance_error_N``), against the cloth's
weight, is the certificate; the largest single residual is reported too.
"""

from __future__ import annotations

import contextlib
import dataclasses
from dataclasses import dataclass

import numpy as np

from clothlab.errors import ConfigError
from clothlab.platform.engine import import_newton
from clothlab.platform.springs import SpringSet
from clothlab.platform.stiffness import StiffnessFD
from clothlab.validate import require_positive, require_range

PRECISIONS = ("float32", "float64")
"""The solve's paths (:attr:`EquilibriumCfg.precision`)."""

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

    iterations: int = 32
    """Most Newton iterations, rejected steps included [-]."""
    max_step_m: float = 0.01
    """Largest move of one vertex in one Newton step [m]: the trust region's largest radius."""
    first_step_m: float = 0.002
    """The trust region's first radius [m]; it doubles after a step that lowered the residual
    (up to ``max_step_m``) and halves after one that did not."""
    balance_tolerance: float = 0.01
    """Converged when the free vertices' residuals sum to less than this fraction of the cloth's
    weight (the force balance of the cloth then closes to that fraction) [-]."""
    fd_step_m: float = 1e-5
    """Finite-difference step of the stiffness assembly [m] (positions are float32)."""
    reject_damping: float = 3.0
    """A rejected step multiplies the damping by this [-] ..."""
    reject_shrink: float = 0.5
    """... and the trust radius by this [-]."""
    proximal_rate_per_s: float = 10.0
    """Proximal term ``m ω²`` added to the stiffness [1/s]: regularises the zero-stiffness
    modes of a hanging cloth (rotation about a single held point); small against the cloth's
    stiffness, so it barely slows convergence."""
    projected: bool = True
    """Newton steps use the projected stiffness (each element's Hessian clamped to positive
    semi-definite, :class:`~clothlab.platform.stiffness.StiffnessFD`): robust where the cloth
    is compressed, buckled or hanging slack, where the exact matrix is indefinite."""
    support_distance_m: float = 1.5
    """A vertex within this many cloth thicknesses of the table top or floor is supported."""
    friction_passes: int = 4
    """Most stick/slide passes of the support friction (each re-solves the equilibrium) [-]."""
    moment_tolerance_nm: float | None = None
    """If set, a solve is converged only when the free residuals' moment about the cloth's
    centroid is below this too [N·m]: the force balance alone misses residuals that cancel in
    sum but turn the cloth (measured: a strip twisted 90° read torques 7 % apart at its two
    ends with its force balance closed)."""
    precision: str = "float32"
    """``float32``: Newton's own force kernels, a finite-difference stiffness and residual-norm
    steps (fast, with a force floor of ~1e-3 N per element on stiff cloth); ``float64``: the
    same energies in float64 with exact element Hessians (:mod:`clothlab.platform.elastic64`),
    minimised by Levenberg–Marquardt Newton steps with a line search on the potential energy —
    for stiff textiles, whose soft (shear, bending, wrinkling) modes the float32 stiffness
    cannot resolve and whose residual norm misleads: measured on a woven strip twisted 90°,
    residual-norm steps climbed the energy towards a saddle and stalled at 1 N, energy steps
    converged to 5e-9 N in 45 iterations."""
    reaction_tolerance_n: float | None = None
    """``float64`` only. If set, a solve is converged only when the full Newton step from its
    final state — the first-order distance to the equilibrium, by the exact stiffness — would
    change no held group's force by more than this [N] (nor its torque by more than
    ``moment_tolerance_nm``, if set). The force and moment balances are sums, which residuals
    of opposite sign pass unseen (measured: a twisted strip with both balances closed had
    0.37 N left on single vertices); this test bounds the error of the readings themselves,
    and lets a solve stop where only soft modes that load no grip are still settling."""
    max_displacement_m: float | None = 0.10
    """A solve whose equilibrium lies further than this from the simulated positions (the
    largest coordinate change of any vertex, as ``Equilibrium.displacement_max_m``) is not
    converged: it is the balance of another configuration, not a
    reading of the simulated one [m]. Measured on the coarse big towel's lift, carry and
    lay-down: converged solves lay a median 26 mm (float32) and 48 mm (float64) away, and one
    float64 solve 23 cm away read 47 N where its neighbours read 1.5 N (docs/forces.md). None:
    no limit."""
    stall_iterations: int = 16
    """Stop when this many iterations in a row have not lowered the residual norm by 1 % below
    its best [-]: the float32 floor was reached and more iterations only cost time (measured on
    a held T-shirt: 128 iterations at a 1e-3 N residual floor, the balance unchanged)."""

    def __post_init__(self) -> None:
        require_positive("equilibrium iterations", self.iterations)
        require_positive("balance tolerance", self.balance_tolerance)
        require_positive("finite-difference step", self.fd_step_m, "m")
        require_positive("proximal rate", self.proximal_rate_per_s, "1/s")
        require_positive("max step", self.max_step_m, "m")
        require_positive("first step", self.first_step_m, "m")
        require_positive("friction passes", self.friction_passes)
        require_positive("stall iterations", self.stall_iterations)
        require_range("reject damping", self.reject_damping, 1.0, 1e6)
        require_range("reject shrink", self.reject_shrink, 1e-3, 1.0)
        require_positive("support distance", self.support_distance_m)
        if self.max_displacement_m is not None:
            require_positive("max displacement", self.max_displacement_m, "m")
        if self.precision not in PRECISIONS:
            raise ConfigError(
                f"equilibrium precision must be one of {', '.join(PRECISIONS)}, got "
                f"{self.precision!r}"
            )


@dataclass(frozen=True)
class Equilibrium:
    """The converged static state and the reactions of the held groups."""

    positions: np.ndarray
    """``(N, 3)`` equilibrium positions [m]."""
    forces_N: dict[str, np.ndarray]
    """Group name → total force the holder exerts on the cloth, world axes [N]."""
    torques_Nm: dict[str, np.ndarray]
    """Group name → torque of those forces about the group's centroid, world axes [N·m]."""
    centroids_m: dict[str, np.ndarray]
    """Group name → centroid of the group's vertices [m]."""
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

    def torque_about(self, group: str, point: np.ndarray) -> np.ndarray:
        """Torque of group ``group``'s forces about ``point`` (world axes) [N·m]."""
        lever = self.centroids_m[group] - np.asarray(point, dtype=float)
        return self.torques_Nm[group] + np.cross(lever, self.forces_N[group])


def _descends(d: np.ndarray | None, g: np.ndarray) -> bool:
    """Is ``d`` a finite step along which the potential (gradient ``−g``) goes down?"""
    return d is not None and bool(np.all(np.isfinite(d))) and float(g @ d) > 0.0


def _factor(matrix):
    """Sparse LU factorisation of a symmetric matrix (a stiffness, damped or not).

    SuperLU in its symmetric mode: a minimum-degree ordering of ``A + Aᵀ`` and pivots taken
    from the diagonal unless one is below 1 % of its column's largest entry. Measured on the
    969 free degrees of freedom of a big towel (coarse): 4.4 ms and 30 % less fill, against
    7.8 ms for the default column ordering with partial pivoting, residuals ~1e-13 both. Falls
    back to the default where the symmetric mode finds a matrix singular.

    Raises:
        RuntimeError: The matrix is singular.
    """
    from scipy.sparse.linalg import splu

    a = matrix.tocsc()
    try:
        return splu(
            a, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.01, options={"SymmetricMode": True}
        )
    except RuntimeError:
        return splu(a)


def _norm(r: np.ndarray, fixed: np.ndarray) -> float:
    """Euclidean norm of the residual forces on the free degrees of freedom [N]."""
    return float(np.linalg.norm(np.where(fixed, 0.0, r)))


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
        self._stiffness = StiffnessFD(m, world.device, self.cfg.fd_step_m, world.clock.physics_dt_s)
        self._springs = SpringSet(m, m.particle_count - self._n, self._n)
        self._exact = None
        if self.cfg.precision == "float64":
            from clothlab.platform.elastic64 import Elastic64

            self._exact = Elastic64(m, self._n)
        self._jac = None  # (positions, stiffness) of the last assembly
        self._pos = wp.zeros(self._n, dtype=wp.vec3, device=world.device)
        self._out = wp.zeros(self._n, dtype=wp.vec3, device=world.device)
        g = np.array([0.0, 0.0, -world.cfg.gravity_m_s2])
        self._weight = world.masses[:, None] * g
        self._weight_N = float(np.abs(self._weight[:, 2]).sum())
        self._last = None  # (fixed mask, equilibrium, simulated positions, converged) of the last
        self._lu = None
        self._lu_damping = None
        self._lu_free = None  # the free degrees of freedom the factorisation was made for
        self._groups_now: dict[str, np.ndarray] = {}
        self._settled_last = True  # the reaction test of the last float64 iteration

    def elastic_forces(self, positions: np.ndarray) -> np.ndarray:
        """``(N, 3)`` elastic (membrane, bending, springs) forces on every vertex [N]."""
        if self._exact is not None:
            f = self._exact.forces(positions)
            return f + self._springs.forces(positions) if self._springs.count else f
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
        f = self._out.numpy().astype(np.float64)
        return f + self._springs.forces(positions) if self._springs.count else f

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

    def stiffness(self, positions: np.ndarray, projected: bool | None = None):
        """Sparse ``(3N, 3N)`` Jacobian ``∂f/∂x`` of the elastic forces.

        Args:
            positions: ``(N, 3)`` positions [m].
            projected: Element Hessians clamped to semi-definite; default ``cfg.projected``.

        The last assembly is kept: asking again at the same positions (a rejected step that
        only raises the damping, a new friction pass) costs nothing.
        """
        projected = self.cfg.projected if projected is None else projected
        if (
            self._jac is None
            or self._jac[2] != projected
            or not np.array_equal(self._jac[0], positions)
        ):
            if self._exact is not None:
                jac = self._exact.stiffness(positions, projected)
            else:
                jac = self._stiffness(positions, projected)
            if self._springs.count:
                jac = jac + self._springs.stiffness(positions, projected)
            self._jac = (positions.copy(), jac, projected)
        return self._jac[1]

    def solve(
        self,
        held: dict[str, np.ndarray],
        positions: np.ndarray | None = None,
        accelerations: np.ndarray | None = None,
        velocities: np.ndarray | None = None,
        support: bool = True,
        warm_start: bool = False,
        contacts: dict[str, tuple[np.ndarray, np.ndarray]] | None = None,
    ) -> Equilibrium:
        """Converge the free vertices and return the reactions of the held groups.

        Args:
            held: Group name → indices of vertices held in place (grasps, anchors).
            positions: ``(N, 3)`` start positions [m]; default the world's current state.
            accelerations: ``(N, 3)`` vertex accelerations to keep as inertia ``−m a`` [m/s²];
                default zero (quasi-static).
            velocities: ``(N, 3)`` vertex velocities [m/s]; with them the simulation's air drag
                ``−c m v`` (``SolverCfg.air_damping_per_s``) joins the external forces.
            support: Vertices on the table top or floor form a ``support`` group held by
                Coulomb friction: they stick while their reaction stays inside the friction cone
                and slide (free in the plane, pushed back by ``μ N``) where it would leave it.
            warm_start: Start from the previous equilibrium, moved with the simulation since,
                and reuse its factorised stiffness while that converges (a sensor sampling a
                slowly moving cloth at 1 kHz needs one force evaluation per sample then).
            contacts: Group name → (vertex indices, ``(k, 3)`` outward unit normals) of cloth
                resting on a fixed rigid body (the dressing head). They stick (static friction
                without a cone: the reading is the load a sticking contact carries) and are
                unilateral: a vertex the body would have to pull lets go, and the solve repeats.
        """
        x_sim = self.world.positions() if positions is None else np.array(positions, dtype=float)
        groups = {k: np.asarray(v, dtype=np.int64).ravel() for k, v in held.items()}
        fixed = np.zeros((self._n, 3), dtype=bool)
        for v in groups.values():
            fixed[v] = True
        sup = np.setdiff1d(self.supported(x_sim), np.flatnonzero(fixed[:, 0])) if support else []
        if len(sup):
            groups["support"] = sup
            fixed[sup] = True
        external = self._weight.copy()
        if accelerations is not None:
            external -= self.world.masses[:, None] * accelerations
        if velocities is not None:
            drag = self.world.cfg.solver.air_damping_per_s
            external -= drag * self.world.masses[:, None] * np.asarray(velocities, dtype=float)
        contact_n = {}
        for name, (idx, normals) in (contacts or {}).items():
            idx = np.asarray(idx, dtype=np.int64).ravel()
            free = ~fixed[idx, 0]
            if free.any():
                groups[name] = idx[free]
                contact_n[name] = np.asarray(normals, dtype=float).reshape(-1, 3)[free]
                fixed[idx[free]] = True
        friction = np.zeros((self._n, 3))
        # never start from an equilibrium that did not converge; its factorisation is reused
        # only for the same fixed set, its positions (moved with the simulation) for any
        warm = warm_start and self._last is not None and self._last[3]
        reuse = warm and np.array_equal(self._last[0], fixed)
        x = np.where(fixed, x_sim, self._last[1] + (x_sim - self._last[2])) if warm else x_sim
        passes = self.cfg.friction_passes if len(sup) or contact_n else 1
        self._groups_now, self._settled_last = groups, True
        for _ in range(passes):
            x, r, it, balance = self._converge(x, fixed, external + friction, reuse)
            if balance > 10.0 * self.cfg.balance_tolerance * self._weight_N:
                # contact states (the supports' stick, slide and lift, the head's let-go) are
                # refined from a nearly converged pass only: the reactions of a pass that failed
                # are not the contact loads. Measured on the towel trial's first 3 s: 43 % of
                # the Newton steps went to passes after a first pass left open 10× the
                # tolerance, which had let go of most supports; 6 of those 53 passes closed.
                break
            slid = bool(len(sup)) and self._slide(sup, r, fixed, friction)
            if not self._let_go(groups, contact_n, r, fixed) and not slid:
                break
            reuse = False  # the next pass starts from this one's state, with a fresh stiffness
        eq = self._result(x, x_sim, r, friction, groups, fixed, balance, self._weight_N, it)
        converged = self._closed(balance, x, r, fixed, self._settled_last)
        limit = self.cfg.max_displacement_m
        if limit is not None and eq.displacement_max_m > limit:
            converged = False  # the balance of another configuration, not of the simulated one
        self._last = (fixed.copy(), x, x_sim, converged)
        return eq if eq.converged == converged else dataclasses.replace(eq, converged=converged)

    def _closed(
        self, balance: float, x: np.ndarray, r: np.ndarray, fixed: np.ndarray, settled=True
    ) -> bool:
        """The convergence test: the force balance and, if asked, the moment balance.

        ``settled`` is the reaction test of ``reaction_tolerance_n`` (float64 solves).
        """
        if not settled:
            return False
        if balance > self.cfg.balance_tolerance * self._weight_N:
            return False
        if self.cfg.moment_tolerance_nm is None:
            return True
        free_r = np.where(fixed, 0.0, r)
        moment = np.cross(x - x.mean(axis=0), free_r).sum(axis=0)
        return float(np.linalg.norm(moment)) <= self.cfg.moment_tolerance_nm

    def _converge(self, x, fixed, external, reuse):
        if self._exact is not None:
            return self._minimise(x, fixed, external)
        return self._converge_residual(x, fixed, external, reuse)

    def _potential(self, x: np.ndarray, external: np.ndarray) -> float:
        """Elastic energy minus the work of the (constant) external forces [J]."""
        return self._exact.energy(x) + self._springs.energy(x) - float((external * x).sum())

    def _minimise(self, x, fixed, external):
        """Levenberg–Marquardt Newton steps with an Armijo line search on the potential energy.

        The external forces of one solve (gravity, inertia, drag, friction of a pass) are
        constant, so the equilibrium is a stationary point of the potential
        ``Π = E(x) − f_ext · x``; steps must lower ``Π``, which keeps them off saddles. The
        exact stiffness is used while it gives descent; a factorisation that fails, or a
        direction that does not descend, raises the damping ``λ`` (towards gradient steps);
        a full step lowers it. Near a regular minimum this is Newton's method: quadratic.
        """
        from scipy import sparse

        free = ~fixed.ravel()
        r = self.elastic_forces(x) + external
        pot = self._potential(x, external)
        lam, best, since_best = 0.0, _norm(r, fixed), 0
        for it in range(self.cfg.iterations + 1):
            balance = float(np.linalg.norm(np.where(fixed, 0.0, r).sum(axis=0)))
            stiff = self.stiffness(x, projected=False)
            hess = -stiff[free][:, free]
            g = r.ravel()[free]  # −∇Π
            d = None
            # the full Newton step: tried when the damping has decayed to zero, and needed by
            # the reaction test (a damped iteration would factorise it only to discard it)
            if lam <= 1e-9 or self.cfg.reaction_tolerance_n is not None:
                with contextlib.suppress(RuntimeError):  # singular: no Newton step
                    d = _factor(hess).solve(g)
            self._settled_last = self._settled(x, stiff, free, d, g)
            if it == self.cfg.iterations or self._closed(balance, x, r, fixed, self._settled_last):
                break
            if since_best >= self.cfg.stall_iterations:
                break
            scale = float(np.abs(hess.diagonal()).mean()) or 1.0
            eye = sparse.identity(hess.shape[0], format="csc")
            lam = lam / 4.0 if lam > 1e-9 else 0.0
            if lam > 0.0 or not _descends(d, g):  # damp until the step goes downhill
                d, lam = None, max(lam, 1e-8)
                for _ in range(40):
                    with contextlib.suppress(RuntimeError):  # singular
                        d = _factor(hess + lam * scale * eye).solve(g)
                    if _descends(d, g):
                        break
                    d, lam = None, 4.0 * lam
                if d is None:
                    break  # no descent direction at any damping
            step, slope = 1.0, float(g @ d)
            for _ in range(30):
                x_try = x.ravel().copy()
                x_try[free] += step * d
                x_try = x_try.reshape(-1, 3)
                pot_try = self._potential(x_try, external)
                if pot_try <= pot - 1e-4 * step * slope:
                    break
                step *= 0.5
            else:
                break  # no descent at any step length: the float64 floor
            if step < 1.0:
                lam = max(4.0 * lam, 1e-8)
            x, pot = x_try, pot_try
            r = self.elastic_forces(x) + external
            since_best += 1
            if (norm := _norm(r, fixed)) < 0.99 * best:
                best, since_best = norm, 0
        return x, r, it, balance

    def _settled(self, x, stiff, free, d, g) -> bool:
        """The reaction test of ``reaction_tolerance_n``.

        Would the full Newton step ``d`` move every held group's force (and torque) by less
        than the tolerances?
        """
        tol = self.cfg.reaction_tolerance_n
        if tol is None:
            return True
        if not _descends(d, g):
            return False  # no descending Newton step: not near a minimum
        change = (stiff[:, free] @ d).reshape(-1, 3)  # Δ(elastic force) on every vertex
        for idx in self._groups_now.values():
            df = change[idx]
            if np.linalg.norm(df.sum(axis=0)) > tol:
                return False
            m_tol = self.cfg.moment_tolerance_nm
            if m_tol is not None:
                arm = x[idx] - x[idx].mean(axis=0)
                if np.linalg.norm(np.cross(arm, df).sum(axis=0)) > m_tol:
                    return False
        return True

    def _converge_residual(self, x, fixed, external, reuse):
        """Damped Newton iterations in a trust region, on the free degrees of freedom.

        A step is kept only if it lowers the free residual. Each step is capped at the trust
        radius per vertex, which doubles after a kept step (up to ``max_step_m``) and halves
        after a rejected one; a rejected step also triples the damping (towards small gradient
        steps), and one from a reused (stale) factorisation is first retried with a fresh
        stiffness. The soft modes of a hanging cloth (swinging, bending) make the full Newton
        step long and poor; short steps that grow while they work converge where a fixed 1 cm
        cap stalled (measured: a carried towel's solve from a 1.6 N to a 0.007 N balance error).
        """
        free = ~fixed.ravel()
        r = self.elastic_forces(x) + external
        norm, damping, refactor = _norm(r, fixed), self.cfg.proximal_rate_per_s**2, not reuse
        radius, best, since_best = self.cfg.first_step_m, norm, 0
        for it in range(self.cfg.iterations + 1):
            balance = float(np.linalg.norm(np.where(fixed, 0.0, r).sum(axis=0)))
            if it == self.cfg.iterations or self._closed(balance, x, r, fixed):
                break
            if since_best >= self.cfg.stall_iterations:
                break  # at the float32 floor: no further progress
            x_try = self._newton_step(x, r, free, refactor, damping, radius)
            r_try = self.elastic_forces(x_try) + external
            since_best += 1
            if (norm_try := _norm(r_try, fixed)) < norm:
                x, r, norm = x_try, r_try, norm_try
                if norm < 0.99 * best:
                    best, since_best = norm, 0
                damping, refactor = max(damping / 3.0, self.cfg.proximal_rate_per_s**2), False
                radius = min(2.0 * radius, self.cfg.max_step_m)
            elif not refactor:  # a stale factorisation: refresh it before shrinking
                refactor = True
            else:
                damping *= self.cfg.reject_damping
                radius *= self.cfg.reject_shrink
        return x, r, it, balance

    @staticmethod
    def _let_go(groups, normals, r, fixed) -> bool:
        """Free the contact vertices a rigid body would pull; True if any (then re-solve)."""
        changed = False
        for name, n in list(normals.items()):
            idx = groups[name]
            pull = np.einsum("ij,ij->i", -r[idx], n) < 0.0
            if pull.any():
                fixed[idx[pull]] = False
                groups[name], normals[name] = idx[~pull], n[~pull]
                changed = True
                if not groups[name].size:
                    del groups[name], normals[name]
        return changed

    def _slide(self, sup, r, fixed, friction) -> bool:
        """Update the supports' contact states; True if any changed (then re-solve).

        Unilateral contact: a support that pulls the cloth down (negative normal reaction) lets
        go. Coulomb friction: a sticking support whose reaction leaves the friction cone slides —
        free in the table plane, pushed by ``μ N`` against the pull it resisted while it stuck;
        ``N`` is refreshed from its normal reaction on every pass.
        """
        mu = float(
            np.sqrt(self.world.cfg.resolved_material.friction * self.world.cfg.table.friction)
        )
        active = sup[fixed[sup, 2]]
        normal = -r[active, 2]
        lift = active[normal < 0.0]
        fixed[lift], friction[lift] = False, 0.0
        active, normal = active[normal >= 0.0], normal[normal >= 0.0]
        sticking = fixed[active, 0]
        tangent = -r[active, :2]
        t_norm = np.linalg.norm(tangent, axis=1)
        outside = sticking & (t_norm > mu * normal * (1.0 + 1e-6))
        start = active[outside]
        friction[start, :2] = tangent[outside] / t_norm[outside, None]  # unit, scaled below
        fixed[start, :2] = False
        sliding = ~fixed[active, 0]
        unit = friction[active[sliding], :2]
        unit = unit / np.maximum(np.linalg.norm(unit, axis=1), 1e-12)[:, None]
        friction[active[sliding], :2] = (mu * normal[sliding])[:, None] * unit
        return bool(outside.any() or lift.size)

    def _newton_step(
        self, x: np.ndarray, r: np.ndarray, free: np.ndarray, refactor: bool, damping: float,
        radius: float,
    ) -> np.ndarray:  # fmt: skip
        from scipy import sparse

        # a warm solve reuses the last factorisation only for the very same free set: the last
        # solve's final pass may have let go of contacts or freed sliding supports after its
        # last factorisation (measured: a dressing trial crashed on a size mismatch there)
        stale = self._lu_free is None or not np.array_equal(self._lu_free, free)
        if refactor or stale or self._lu_damping != damping:
            # a change of damping alone refactors the last assembled stiffness (a modified
            # Newton step; the acceptance test keeps it honest, and a rejected one is retried
            # with a fresh stiffness): an assembly costs about ten factorisations
            fresh = refactor or stale or self._jac is None or self._jac[2] != self.cfg.projected
            jac = (self.stiffness(x) if fresh else self._jac[1])[free][:, free]
            mass = np.repeat(self.world.masses, 3)[free] * damping
            self._lu, self._lu_damping = _factor(-jac + sparse.diags(mass)), damping
            self._lu_free = free.copy()
        delta = self._lu.solve(r.ravel()[free])
        biggest = np.abs(delta).max(initial=0.0)
        if biggest > radius:
            delta *= radius / biggest
        step = x.ravel().copy()
        step[free] += delta
        return step.reshape(-1, 3)

    def _result(self, x, x0, r, friction, groups, fixed, balance, weight, it) -> Equilibrium:
        forces, torques, centroids = {}, {}, {}
        for name, v in groups.items():
            f = -np.where(fixed[v], r[v], 0.0) + friction[v]  # reactions plus table friction
            centroids[name] = x[v].mean(axis=0)
            forces[name] = f.sum(axis=0)
            torques[name] = np.cross(x[v] - centroids[name], f).sum(axis=0)
        return Equilibrium(
            positions=x,
            forces_N=forces,
            torques_Nm=torques,
            centroids_m=centroids,
            balance_error_N=balance,
            residual_max_N=float(np.abs(np.where(fixed, 0.0, r)).max(initial=0.0)),
            weight_N=weight,
            displacement_max_m=float(np.abs(x - x0).max()),
            iterations=it,
            converged=balance <= self.cfg.balance_tolerance * weight,
        )

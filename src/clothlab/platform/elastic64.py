"""Newton's cloth elasticity in float64, with element Hessians: the precise force backend.

Why: Newton evaluates its membrane and bending forces in float32. For a stiff textile that is
not precise enough to converge a static balance: positions near 1.3 m carry ~1e-7 m of rounding,
which a 1.6e4 N/m membrane turns into ~1e-3 N of force noise per element — and differencing those
forces over a 1e-5 m step (:mod:`clothlab.platform.stiffness`) makes ~100 N/m of noise in the
stiffness matrix, larger than a woven strip's shear (60 N/m) and bending (~2 N/m) stiffness, the
very modes a twist loads. Measured on a polyester strip twisted 90°: the Newton solve stalled at
1–2 N of residual norm (0.2–0.4 N on single vertices), and the jaw force it reported moved by
10 % (13.8–15.2 N) with the solver's settings.

What: the same energies as Newton's VBD force functions, in float64 numpy —

- membrane (stable Neo-Hookean for shells): per triangle of rest area ``A``,
  ``A [μ/2 (tr FᵀF − 2) + λ'/2 (J − α)²]`` with ``F = [f₀, f₁] = [x₁ − x₀, x₂ − x₀] D⁻¹``,
  ``J = |f₀ × f₁|``, ``λ' = λ + μ``, ``α = 1 + μ/λ'``; its gradient and its exact Hessian in
  closed form (``∂²ψ/∂F² = μ I + λ' ∇J ∇Jᵀ + λ' (J − α) ∇²J``, ``∇²J`` from ``c = f₀ × f₁``:
  ``Cᵀ (I − n nᵀ) C / J`` plus the bilinear term ``∓[n]ₓ`` between the columns);
- dihedral bending: per interior edge of rest length ``L``, ``½ k L (θ − θ₀)²``, ``θ`` the
  signed angle between the faces' normals ``n₁ = x₀₂ × x₀₃``, ``n₂ = x₁₃ × x₁₂`` about the edge
  (Newton's vertex order: two opposite vertices, then the edge), with the closed-form angle
  gradient of Bridson et al. (2003); its Hessian by central differences of that gradient in
  float64 (a 1e-7 m step: ~1e-8 relative error, far below any solver tolerance).

Each element's Hessian can be clamped to positive semi-definite ("projected Newton", as the
float32 backend does). Velocity damping is not part of it: the equilibrium is static. Tests
check the forces against Newton's own kernel on deformed meshes, and the Hessians against an
automatic-differentiation reference, so both backends describe one material.
"""

from __future__ import annotations

import numpy as np

__all__ = ["Elastic64"]

_FD_STEP_M = 1e-7


def _sum_rows(n: int, idx: np.ndarray, vals: np.ndarray) -> np.ndarray:
    """``(n, 3)``: ``vals`` ``(E, k, 3)`` added into rows ``idx`` ``(E, k)``."""
    flat = idx.ravel()
    v = vals.reshape(-1, 3)
    return np.stack([np.bincount(flat, v[:, d], minlength=n) for d in range(3)], axis=1)


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise cross products of ``(E, 3)`` arrays (faster than ``np.cross`` for many rows)."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[:, 0] = a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1]
    out[:, 1] = a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2]
    out[:, 2] = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]
    return out


def _dot(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise dot products of ``(E, 3)`` arrays."""
    return a[:, 0] * b[:, 0] + a[:, 1] * b[:, 1] + a[:, 2] * b[:, 2]


def _skew(v: np.ndarray) -> np.ndarray:
    """``(E, 3, 3)`` cross-product matrices ``[v]ₓ`` of ``(E, 3)`` vectors."""
    z = np.zeros(len(v))
    return np.stack(
        [np.stack([z, -v[:, 2], v[:, 1]], 1), np.stack([v[:, 2], z, -v[:, 0]], 1),
         np.stack([-v[:, 1], v[:, 0], z], 1)], axis=1,
    )  # fmt: skip


class Elastic64:
    """Membrane and bending forces and stiffness of a Newton cloth model, in float64.

    Args:
        model: The finalised Newton model.
        n: Number of cloth vertices (the model's last ``n`` particles).

    Raises:
        ValueError: The model has volumetric (tet) elements, which this backend does not cover,
            or elements that reach outside the cloth's vertices.
    """

    def __init__(self, model, n: int):
        first = int(model.particle_count) - n
        if int(getattr(model, "tet_count", 0) or 0):
            raise ValueError("the float64 elastic backend covers cloth (triangles, edges) only")
        self.n = n
        tri = model.tri_indices.numpy().astype(np.int64).reshape(-1, 3) - first
        mat = model.tri_materials.numpy().astype(np.float64).reshape(len(tri), -1)
        keep = (mat[:, 0] > 0.0) | (mat[:, 1] > 0.0)
        self.tri = tri[keep]
        dm = model.tri_poses.numpy().astype(np.float64).reshape(-1, 2, 2)[keep]
        # f0 = Σ a_v x_v, f1 = Σ b_v x_v over the triangle's vertices v = 0, 1, 2
        self._a = np.stack([-dm[:, 0, 0] - dm[:, 1, 0], dm[:, 0, 0], dm[:, 1, 0]], 1)
        self._b = np.stack([-dm[:, 0, 1] - dm[:, 1, 1], dm[:, 0, 1], dm[:, 1, 1]], 1)
        self._area = model.tri_areas.numpy().astype(np.float64)[keep]
        self._mu = mat[keep, 0]
        self._lam = mat[keep, 1] + mat[keep, 0]  # λ' = λ + μ
        self._alpha = 1.0 + self._mu / self._lam
        self.edges = np.zeros((0, 4), dtype=np.int64)
        self._k = self._rest = np.zeros(0)
        if int(getattr(model, "edge_count", 0) or 0):
            e = model.edge_indices.numpy().astype(np.int64).reshape(-1, 4)
            props = model.edge_bending_properties.numpy().astype(np.float64).reshape(len(e), -1)
            use = (e[:, 0] >= 0) & (e[:, 1] >= 0) & (props[:, 0] > 0.0)
            self.edges = e[use] - first
            self._k = props[use, 0] * model.edge_rest_length.numpy().astype(np.float64)[use]
            self._rest = model.edge_rest_angle.numpy().astype(np.float64)[use]
        for idx in (self.tri, self.edges):
            if idx.size and (idx.min() < 0 or idx.max() >= n):
                raise ValueError("the model's elements reach outside its cloth vertices")
        self._pattern = None

    # --- membrane -------------------------------------------------------------------------
    def _membrane(self, x: np.ndarray):
        """Per triangle: ``f0, f1, J, n, g0, g1`` (``g = ∂J/∂f``)."""
        p = x[self.tri]  # (T, 3, 3)
        f0 = np.einsum("tv,tvd->td", self._a, p)
        f1 = np.einsum("tv,tvd->td", self._b, p)
        c = _cross(f0, f1)
        j = np.maximum(np.linalg.norm(c, axis=1), 1e-20)
        n = c / j[:, None]
        return f0, f1, j, n, _cross(f1, n), _cross(n, f0)

    def _membrane_forces(self, x: np.ndarray) -> np.ndarray:
        f0, f1, j, _n, g0, g1 = self._membrane(x)
        s = (self._lam * (j - self._alpha))[:, None]
        p0 = self._mu[:, None] * f0 + s * g0  # first Piola–Kirchhoff columns
        p1 = self._mu[:, None] * f1 + s * g1
        grad = self._a[:, :, None] * p0[:, None] + self._b[:, :, None] * p1[:, None]
        return _sum_rows(self.n, self.tri, -self._area[:, None, None] * grad)

    def _membrane_hessians(self, x: np.ndarray) -> np.ndarray:
        """``(T, 9, 9)`` exact energy Hessians of the triangles."""
        f0, f1, j, n, g0, g1 = self._membrane(x)
        t = len(j)
        eye = np.broadcast_to(np.eye(3), (t, 3, 3))
        proj = (eye - n[:, :, None] * n[:, None, :]) / j[:, None, None]
        cols = (-_skew(f1), _skew(f0))  # ∂c/∂f0, ∂c/∂f1
        g = (g0, g1)
        s = self._lam * (j - self._alpha)
        skew_n = _skew(n)
        hf = [[None, None], [None, None]]  # ∂²ψ/∂f_p∂f_q, 3 × 3 each
        for p_ in range(2):
            for q in range(2):
                d2j = np.einsum("tki,tkl,tlj->tij", cols[p_], proj, cols[q])
                if p_ != q:
                    d2j = d2j + (-skew_n if p_ == 0 else skew_n)
                h = self._lam[:, None, None] * g[p_][:, :, None] * g[q][:, None, :]
                h = h + s[:, None, None] * d2j
                if p_ == q:
                    h = h + self._mu[:, None, None] * eye
                hf[p_][q] = h
        w = (self._a, self._b)
        out = np.zeros((t, 3, 3, 3, 3))  # vertex v, vertex u, 3 × 3
        for p_ in range(2):
            for q in range(2):
                out += (
                    w[p_][:, :, None, None, None]
                    * w[q][:, None, :, None, None]
                    * hf[p_][q][:, None, None]
                )
        out *= self._area[:, None, None, None, None]
        return out.transpose(0, 1, 3, 2, 4).reshape(t, 9, 9)

    # --- bending --------------------------------------------------------------------------
    def _bending_gradients(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(θ, ∂θ/∂x)`` per edge for ``p`` ``(E, 4, 3)``: ``(E,)`` and ``(E, 4, 3)``."""
        x0, x1, x2, x3 = p[:, 0], p[:, 1], p[:, 2], p[:, 3]
        e = x3 - x2
        n1 = _cross(x2 - x0, x3 - x0)
        n2 = _cross(x3 - x1, x2 - x1)
        le = np.sqrt(_dot(e, e))
        e_hat = e / le[:, None]
        a1, a2 = _dot(n1, n1), _dot(n2, n2)
        n1h, n2h = n1 / np.sqrt(a1)[:, None], n2 / np.sqrt(a2)[:, None]
        theta = np.arctan2(_dot(_cross(n1h, n2h), e_hat), _dot(n1h, n2h))
        u1 = n1 / a1[:, None]
        u2 = n2 / a2[:, None]
        d0 = -le[:, None] * u1
        d1 = -le[:, None] * u2
        t0 = _dot(x0 - x3, e_hat)[:, None]
        t1 = _dot(x1 - x3, e_hat)[:, None]
        s0 = _dot(x0 - x2, e_hat)[:, None]
        s1 = _dot(x1 - x2, e_hat)[:, None]
        d2 = -(t0 * u1 + t1 * u2)
        d3 = s0 * u1 + s1 * u2
        return theta, np.stack([d0, d1, d2, d3], axis=1)

    def _bending_grad_energy(self, p: np.ndarray, k=None, rest=None) -> np.ndarray:
        """``(E, 4, 3)`` energy gradients of the edges (``k``, ``rest`` default: the model's)."""
        k = self._k if k is None else k
        rest = self._rest if rest is None else rest
        theta, dtheta = self._bending_gradients(p)
        return (k * (theta - rest))[:, None, None] * dtheta

    def _bending_hessians(self, x: np.ndarray) -> np.ndarray:
        """``(E, 12, 12)`` energy Hessians of the edges (central differences, float64).

        All 24 perturbed copies of every edge go through one vectorised gradient evaluation.
        """
        p = x[self.edges]
        e = len(p)
        dp = np.zeros((12, 1, 12))
        dp[np.arange(12), 0, np.arange(12)] = _FD_STEP_M
        batch = p.reshape(1, e, 12) + np.concatenate([dp, -dp])  # (24, E, 12)
        grads = self._bending_grad_energy(
            batch.reshape(-1, 4, 3), np.tile(self._k, 24), np.tile(self._rest, 24)
        ).reshape(2, 12, e, 12)
        h = ((grads[0] - grads[1]) / (2.0 * _FD_STEP_M)).transpose(1, 2, 0)  # (E, row, col)
        return 0.5 * (h + h.transpose(0, 2, 1))

    # --- public -----------------------------------------------------------------------------
    def energy(self, positions: np.ndarray) -> float:
        """The elastic energy at ``positions`` [J]."""
        x = np.asarray(positions, dtype=np.float64)
        f0, f1, j, *_ = self._membrane(x)
        ic = (f0 * f0).sum(1) + (f1 * f1).sum(1)
        e = self._area * (0.5 * self._mu * (ic - 2.0) + 0.5 * self._lam * (j - self._alpha) ** 2)
        total = float(e.sum())
        if len(self.edges):
            theta, _ = self._bending_gradients(x[self.edges])
            total += float((0.5 * self._k * (theta - self._rest) ** 2).sum())
        return total

    def forces(self, positions: np.ndarray) -> np.ndarray:
        """``(N, 3)`` elastic forces ``−∂E/∂x`` on every vertex [N]."""
        x = np.asarray(positions, dtype=np.float64)
        f = self._membrane_forces(x)
        if len(self.edges):
            f -= _sum_rows(self.n, self.edges, self._bending_grad_energy(x[self.edges]))
        return f

    def element_hessians(self, positions: np.ndarray, project: bool = False):
        """The energy Hessians of the triangles ``(T, 9, 9)`` and the edges ``(E, 12, 12)``."""
        x = np.asarray(positions, dtype=np.float64)
        blocks = [self._membrane_hessians(x)]
        if len(self.edges):
            blocks.append(self._bending_hessians(x))
        return [_psd(b) for b in blocks] if project else blocks

    def stiffness(self, positions: np.ndarray, project: bool = False):
        """Sparse CSR ``(3N, 3N)`` Jacobian ``∂f/∂x = −∂²E/∂x²`` [N/m].

        Args:
            positions: ``(N, 3)`` positions [m].
            project: Clamp each element's Hessian to positive semi-definite first, so the
                matrix is negative semi-definite where the cloth is compressed or buckled.
        """
        from scipy import sparse

        blocks = self.element_hessians(positions, project)
        vals = -np.concatenate([b.ravel() for b in blocks])
        if self._pattern is None:  # the CSR structure, and where each element entry lands
            rows, cols = [], []
            for idx in (self.tri, self.edges):
                if not idx.size:
                    continue
                size = 3 * idx.shape[1]
                dof = (3 * idx[:, :, None] + np.arange(3)).reshape(len(idx), size)
                rows.append(np.repeat(dof, size, axis=1).ravel())
                cols.append(np.tile(dof, (1, size)).ravel())
            r, c = np.concatenate(rows), np.concatenate(cols)
            n3 = 3 * self.n
            key = r * n3 + c
            unique, slot = np.unique(key, return_inverse=True)
            indptr = np.searchsorted(unique // n3, np.arange(n3 + 1))
            self._pattern = (slot, unique % n3, indptr, len(unique))
        slot, indices, indptr, nnz = self._pattern
        data = np.bincount(slot, vals, minlength=nnz)
        n3 = 3 * self.n
        return sparse.csr_matrix((data, indices.copy(), indptr.copy()), shape=(n3, n3))


def _psd(h: np.ndarray) -> np.ndarray:
    """Each symmetric matrix of the batch with its negative eigenvalues set to zero."""
    w, v = np.linalg.eigh(0.5 * (h + h.transpose(0, 2, 1)))
    return (v * np.maximum(w, 0.0)[:, None, :]) @ v.transpose(0, 2, 1)

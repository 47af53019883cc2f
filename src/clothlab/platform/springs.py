"""Linear springs between cloth vertices: forces and exact stiffness for the equilibrium solve.

Newton's VBD solver simulates a model's springs (``ModelBuilder.add_spring``) beside its
membrane and bending elements, but its per-element force functions that the equilibrium solve
differentiates (:mod:`clothlab.platform.stiffness`) cover triangles and edges only. This module
adds the springs' part in closed form, with Newton's own law: ``f_i = k (l − L) d / l`` on
vertex ``i`` for the spring ``(i, j)``, ``d = x_j − x_i``, ``l = |d|``, rest length ``L``.

clothlab uses springs for anisotropic textiles (:mod:`clothlab.textile.strip`): an isotropic
membrane carries shear and area, springs along the grid's two directions add the yarn
directions' own stretch stiffness.
"""

from __future__ import annotations

import numpy as np


class SpringSet:
    """The springs of a Newton model, restricted to the cloth's vertices.

    Args:
        model: The finalised Newton model.
        first_particle: Index of the cloth's first particle in the model.
        n: Number of cloth vertices.
    """

    def __init__(self, model, first_particle: int, n: int):
        count = int(getattr(model, "spring_count", 0) or 0)
        self.n = n
        if count:
            ij = model.spring_indices.numpy().reshape(-1, 2).astype(np.int64) - first_particle
            self.i, self.j = ij[:, 0], ij[:, 1]
            self.rest = model.spring_rest_length.numpy().astype(np.float64)
            self.k = model.spring_stiffness.numpy().astype(np.float64)
        else:
            self.i = self.j = np.zeros(0, dtype=np.int64)
            self.rest = self.k = np.zeros(0)

    @property
    def count(self) -> int:
        """Number of springs."""
        return int(self.i.size)

    def energy(self, x: np.ndarray) -> float:
        """Elastic energy ``Σ ½ k (l − L)²`` of the springs at positions ``x`` [J]."""
        if not self.count:
            return 0.0
        length = np.linalg.norm(x[self.j] - x[self.i], axis=1)
        return float((0.5 * self.k * (length - self.rest) ** 2).sum())

    def forces(self, x: np.ndarray) -> np.ndarray:
        """``(N, 3)`` spring forces on every vertex at positions ``x`` [N]."""
        out = np.zeros((self.n, 3))
        if not self.count:
            return out
        d = x[self.j] - x[self.i]
        length = np.maximum(np.linalg.norm(d, axis=1), 1e-12)
        f = (self.k * (length - self.rest) / length)[:, None] * d
        np.add.at(out, self.i, f)
        np.add.at(out, self.j, -f)
        return out

    def stiffness(self, x: np.ndarray, project: bool = False):
        """Sparse CSR ``(3N, 3N)`` Jacobian ``∂f/∂x`` of the spring forces [N/m].

        Each spring's block is ``K = k [(1 − L/l) I + (L/l) n nᵀ]`` (``n`` its unit direction);
        ``∂f_i/∂x_i = ∂f_j/∂x_j = −K`` and ``∂f_i/∂x_j = ∂f_j/∂x_i = K``. With ``project`` a
        compressed spring drops its negative transverse part (``1 − L/l`` clamped at 0), so the
        matrix stays negative semi-definite as the projected membrane blocks do.
        """
        from scipy import sparse

        n3 = 3 * self.n
        if not self.count:
            return sparse.csr_matrix((n3, n3))
        d = x[self.j] - x[self.i]
        length = np.maximum(np.linalg.norm(d, axis=1), 1e-12)
        u = d / length[:, None]
        ratio = self.rest / length
        transverse = 1.0 - ratio
        if project:
            transverse = np.maximum(transverse, 0.0)
        blocks = self.k[:, None, None] * (
            transverse[:, None, None] * np.eye(3)
            + ratio[:, None, None] * u[:, :, None] * u[:, None, :]
        )
        rows, cols, vals = [], [], []
        for a, b, sign in ((self.i, self.i, -1.0), (self.j, self.j, -1.0),
                           (self.i, self.j, 1.0), (self.j, self.i, 1.0)):  # fmt: skip
            r = (3 * a)[:, None, None] + np.arange(3)[None, :, None]
            c = (3 * b)[:, None, None] + np.arange(3)[None, None, :]
            rows.append(np.broadcast_to(r, blocks.shape).ravel())
            cols.append(np.broadcast_to(c, blocks.shape).ravel())
            vals.append((sign * blocks).ravel())
        return sparse.csr_matrix(
            (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(n3, n3)
        )

"""Triangle meshes of cloth: the rest (material) shape, its faces and named vertices."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clothlab.errors import ConfigError

#: Corner names of a rectangular cloth, in the order of :attr:`ClothMesh.corner_indices`.
#: ``-u`` / ``+u`` are the two short edges, ``-v`` / ``+v`` the two long edges.
CORNER_NAMES = ("-u-v", "+u-v", "+u+v", "-u+v")


@dataclass(frozen=True)
class ClothMesh:
    """A cloth mesh in its rest state.

    Attributes:
        rest_uv: ``(N, 2)`` material coordinates of the vertices [m]; the flat rest shape.
        faces: ``(F, 3)`` vertex indices of the triangles, counter-clockwise seen from +w.
        corner_indices: Vertex index of each corner, in :data:`CORNER_NAMES` order (empty for
            meshes without corners).
        grid_shape: ``(nu, nv)`` vertex counts along u and v for grid meshes, else ``None``;
            vertex ``(i, j)`` has index ``i * nv + j``.
    """

    rest_uv: np.ndarray
    faces: np.ndarray
    corner_indices: tuple[int, ...] = ()
    grid_shape: tuple[int, int] | None = None

    @property
    def vertex_count(self) -> int:
        """Number of vertices."""
        return int(self.rest_uv.shape[0])

    @property
    def rest_area_m2(self) -> float:
        """Total area of the rest shape [m²]."""
        p = self.rest_uv[self.faces]
        e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
        return float(0.5 * np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]).sum())

    @property
    def corners(self) -> dict[str, int]:
        """Corner name → vertex index (empty for meshes without corners)."""
        if not self.corner_indices:
            return {}
        return dict(zip(CORNER_NAMES, self.corner_indices, strict=True))

    @property
    def named(self) -> dict[str, int]:
        """Every named vertex: the corners, and a garment's named points."""
        return {**self.corners, **getattr(self, "points", {})}

    def vertex(self, name: str) -> int:
        """The index of a named vertex (a corner ``-u-v``…, or a garment point ``neck_left``…)."""
        named = self.named
        if name not in named:
            raise ConfigError(
                f"the mesh has no point {name!r}; it has {', '.join(named) or 'none'}"
            )
        return named[name]

    def edges(self) -> np.ndarray:
        """``(E, 2)`` unique undirected edges, smaller index first."""
        e = np.concatenate([self.faces[:, [0, 1]], self.faces[:, [1, 2]], self.faces[:, [2, 0]]])
        return np.unique(np.sort(e, axis=1), axis=0)


def rectangle_mesh(length_m: float, width_m: float, cells_along_length: int) -> ClothMesh:
    """A regular triangulated rectangle centred on the origin of its material frame.

    The cell size is ``length_m / cells_along_length``; the number of cells across the width is
    rounded so that cells are as square as possible (at least one). Each quad is split along
    alternating diagonals, which keeps the in-plane stiffness free of a preferred shear direction.

    Args:
        length_m: Side along u [m].
        width_m: Side along v [m].
        cells_along_length: Number of cells along u (>= 1).
    """
    if cells_along_length < 1:
        raise ConfigError(f"cells_along_length must be >= 1, got {cells_along_length}")
    nu_cells = int(cells_along_length)
    nv_cells = max(1, round(nu_cells * width_m / length_m))
    u = np.linspace(-0.5 * length_m, 0.5 * length_m, nu_cells + 1)
    v = np.linspace(-0.5 * width_m, 0.5 * width_m, nv_cells + 1)
    uu, vv = np.meshgrid(u, v, indexing="ij")
    rest_uv = np.stack([uu.ravel(), vv.ravel()], axis=1)
    nv = nv_cells + 1
    faces = []
    for i in range(nu_cells):
        for j in range(nv_cells):
            a, b, c, d = i * nv + j, (i + 1) * nv + j, (i + 1) * nv + j + 1, i * nv + j + 1
            if (i + j) % 2 == 0:
                faces += [(a, b, c), (a, c, d)]
            else:
                faces += [(a, b, d), (b, c, d)]
    nu = nu_cells + 1
    corners = (0, (nu - 1) * nv, (nu - 1) * nv + nv - 1, nv - 1)
    return ClothMesh(
        rest_uv=rest_uv,
        faces=np.asarray(faces, dtype=np.int32),
        corner_indices=corners,
        grid_shape=(nu, nv),
    )

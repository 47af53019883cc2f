"""The dressing heads of Task 3 (partial dressing): geometry, a closed triangle mesh, STL files.

The benchmark's head comes in two sizes, small ``sh`` and big ``bh``, scaled to the T-shirt:
its diameter is ``d_h = alpha_h * L_n / pi`` with ``alpha_h`` = 0.72 (``sh``) or 1.11 (``bh``)
and ``L_n`` the length of the inner neck ring of the T-shirt. From the table up, the solid is

1. a truncated cone (the stand): radius ``d_h / 4`` on the table, narrowing to a 5 mm tip
   radius at height ``d_h / 2 + 30 mm``;
2. the flat cut face of the lower hemisphere, where the cone's tip meets the head (an annulus
   from the tip radius out to the cut radius ``sqrt(R**2 - c**2)``, with ``R = d_h / 2`` and
   ``c`` = 20 mm the part of the lower hemisphere that is kept);
3. the top 20 mm of a hemisphere of diameter ``d_h`` (a spherical zone up to its equator);
4. a 15 mm tall cylinder of diameter ``d_h``;
5. a hemisphere of diameter ``d_h`` on top (the crown).

All lengths are metres; the base stands on ``z = 0`` and the axis is ``+z``. The benchmark's
own generator script cuts the lower hemisphere 45 mm below the cylinder, whereas the protocol
text says 2 cm; :class:`HeadCfg` follows the text (``lower_cut_m = 0.020``).

:func:`head_mesh` revolves this profile into one closed, watertight, outward-oriented triangle
mesh; :func:`write_stl` and :func:`read_stl` store and load it as binary STL.
"""

from __future__ import annotations

import math
import os
import struct
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import numpy as np

from clothlab.errors import ClothlabError, ConfigError, UnknownNameError

__all__ = [
    "HEAD_ALPHA",
    "NECK_LENGTH_RANGE_M",
    "HeadCfg",
    "StlMesh",
    "head_mesh",
    "mesh_volume",
    "read_stl",
    "write_stl",
]

#: Ratio ``alpha_h`` of head circumference to neck-ring length, per head size [-] (protocol).
HEAD_ALPHA: dict[str, float] = {"sh": 0.72, "bh": 1.11}

#: Accepted inner neck-ring lengths ``L_n`` [m]; the paper's T-shirts had about 0.40 and 0.509.
NECK_LENGTH_RANGE_M = (0.2, 0.8)

_MAX_SEGMENTS = 4096
_MAX_RINGS = 1024


@dataclass(frozen=True)
class HeadCfg:
    """One benchmark head: its size, the T-shirt it is made for, section sizes, mesh resolution.

    Every ``z`` below is measured from the table (the cone's base) up the head's axis.

    Raises:
        ConfigError: A field is out of range or the sections do not fit together; the message
            says what is accepted (an unknown ``size`` lists the valid sizes).
    """

    size: str = "sh"
    """Head size: ``"sh"`` (small, alpha_h = 0.72) or ``"bh"`` (big, alpha_h = 1.11)."""
    neck_length_m: float = 0.396
    """Inner neck-ring length ``L_n`` of the T-shirt [m]; accepted 0.2–0.8."""
    cylinder_height_m: float = 0.015
    """Height of the cylinder between the two hemispheres [m]."""
    lower_cut_m: float = 0.020
    """Height of the part of the lower hemisphere that is kept, below the cylinder [m]."""
    cone_tip_radius_m: float = 0.005
    """Radius of the cone's tip, where it meets the head's flat cut face [m]."""
    cone_extra_height_m: float = 0.030
    """Cone height beyond ``d_h / 2`` [m]: the cone is ``d_h / 2 + cone_extra_height_m`` tall."""
    segments: int = 64
    """Mesh vertices around each ring (the circumferential resolution) [-]; at least 8."""
    rings_per_hemisphere: int = 16
    """Bands a full hemisphere's quarter arc is divided into [-]; at least 2. The kept zone of
    the lower hemisphere gets the same angular step (at least one band)."""

    def __post_init__(self) -> None:
        if self.size not in HEAD_ALPHA:
            raise UnknownNameError("head size", self.size, HEAD_ALPHA)
        lo, hi = NECK_LENGTH_RANGE_M
        for name, value in (
            ("neck length L_n", self.neck_length_m),
            ("cylinder height", self.cylinder_height_m),
            ("lower cut", self.lower_cut_m),
            ("cone tip radius", self.cone_tip_radius_m),
            ("cone extra height", self.cone_extra_height_m),
        ):
            if not isinstance(value, int | float) or not math.isfinite(value):
                raise ConfigError(f"head {name} must be a finite number of metres, got {value!r}")
        if not lo <= self.neck_length_m <= hi:
            raise ConfigError(
                f"head neck length L_n must lie in [{lo:g}, {hi:g}] m (the inner neck-ring "
                f"length of the T-shirt, e.g. 0.396), got {self.neck_length_m!r} m"
            )
        for name, value in (
            ("cylinder height", self.cylinder_height_m),
            ("lower cut", self.lower_cut_m),
            ("cone tip radius", self.cone_tip_radius_m),
        ):
            if value <= 0:
                raise ConfigError(f"head {name} must be > 0 m, got {value!r} m")
        if self.cone_extra_height_m < 0:
            raise ConfigError(
                f"head cone extra height must be >= 0 m, got {self.cone_extra_height_m!r} m"
            )
        if self.lower_cut_m >= self.radius_m:
            raise ConfigError(
                f"head lower cut ({self.lower_cut_m:g} m) must be smaller than the head radius "
                f"d_h/2 = {self.radius_m:.4f} m for size {self.size!r} and L_n = "
                f"{self.neck_length_m:g} m; lower the cut or lengthen L_n"
            )
        if self.cone_tip_radius_m >= self.cut_radius_m:
            raise ConfigError(
                f"head cone tip radius ({self.cone_tip_radius_m:g} m) must be smaller than the "
                f"radius of the cut face ({self.cut_radius_m:.4f} m)"
            )
        for name, value, least, most in (
            ("segments", self.segments, 8, _MAX_SEGMENTS),
            ("rings_per_hemisphere", self.rings_per_hemisphere, 2, _MAX_RINGS),
        ):
            if isinstance(value, bool) or not isinstance(value, int | np.integer):
                raise ConfigError(f"head {name} must be an integer, got {value!r}")
            if not least <= value <= most:
                raise ConfigError(f"head {name} must lie in [{least}, {most}], got {value!r}")

    # --- sizes -------------------------------------------------------------------------------

    @property
    def alpha(self) -> float:
        """The size's ratio ``alpha_h`` of head circumference to neck-ring length [-]."""
        return HEAD_ALPHA[self.size]

    @property
    def diameter_m(self) -> float:
        """Head diameter ``d_h = alpha_h * L_n / pi`` [m]."""
        return self.alpha * self.neck_length_m / math.pi

    @property
    def radius_m(self) -> float:
        """Head radius ``d_h / 2`` (hemispheres and cylinder) [m]."""
        return 0.5 * self.diameter_m

    @property
    def cone_base_radius_m(self) -> float:
        """Radius of the cone where it stands on the table, ``d_h / 4`` [m]."""
        return 0.25 * self.diameter_m

    @property
    def cone_height_m(self) -> float:
        """Height of the cone, ``d_h / 2 + cone_extra_height_m`` [m]."""
        return 0.5 * self.diameter_m + self.cone_extra_height_m

    @property
    def cut_radius_m(self) -> float:
        """Radius of the flat cut face of the lower hemisphere, ``sqrt(R² - lower_cut²)`` [m]."""
        return math.sqrt(self.radius_m**2 - self.lower_cut_m**2)

    # --- section boundaries ------------------------------------------------------------------

    @property
    def z_cone_base_m(self) -> float:
        """Height of the cone's base: the table, 0 [m]."""
        return 0.0

    @property
    def z_cut_m(self) -> float:
        """Height of the cone's tip and of the head's flat cut face [m]."""
        return self.cone_height_m

    @property
    def z_cylinder_bottom_m(self) -> float:
        """Height of the cylinder's bottom, the equator of the lower hemisphere [m]."""
        return self.z_cut_m + self.lower_cut_m

    @property
    def z_cylinder_top_m(self) -> float:
        """Height of the cylinder's top, the equator of the top hemisphere [m]."""
        return self.z_cylinder_bottom_m + self.cylinder_height_m

    @property
    def z_crown_m(self) -> float:
        """Height of the top of the head [m]."""
        return self.z_cylinder_top_m + self.radius_m

    @property
    def height_m(self) -> float:
        """Total height from the table to the crown, ``d_h + 65 mm`` by default [m]."""
        return self.z_crown_m

    def section_heights_m(self) -> dict[str, float]:
        """The ``z`` of every section boundary, bottom to top [m]."""
        return {
            "cone_base": self.z_cone_base_m,
            "cut_plane": self.z_cut_m,
            "cylinder_bottom": self.z_cylinder_bottom_m,
            "cylinder_top": self.z_cylinder_top_m,
            "crown": self.z_crown_m,
        }

    # --- analytic shape ----------------------------------------------------------------------

    @property
    def volume_m3(self) -> float:
        """Volume of the solid, the sum of its parts (frustum, zone, cylinder, hemisphere) [m³]."""
        r0, r1, h = self.cone_base_radius_m, self.cone_tip_radius_m, self.cone_height_m
        big_r, c = self.radius_m, self.lower_cut_m
        cone = math.pi * h / 3.0 * (r0 * r0 + r0 * r1 + r1 * r1)
        zone = math.pi * (big_r * big_r * c - c**3 / 3.0)
        cylinder = math.pi * big_r * big_r * self.cylinder_height_m
        crown = 2.0 / 3.0 * math.pi * big_r**3
        return cone + zone + cylinder + crown

    def radius_at(self, z: float | np.ndarray) -> np.ndarray:
        """Radius of the solid's horizontal cross-section at height ``z`` [m].

        At the cut plane itself the head's (outer) radius is returned; outside
        ``[0, height_m]`` the radius is 0.

        Args:
            z: Height or heights above the table [m].

        Returns:
            Radius per height [m], an array of the shape of ``z``.
        """
        z = np.asarray(z, dtype=np.float64)
        big_r = self.radius_m
        h = self.cone_height_m
        cone = self.cone_base_radius_m + (self.cone_tip_radius_m - self.cone_base_radius_m) * (
            z / h
        )
        below = self.z_cylinder_bottom_m - z
        above = z - self.z_cylinder_top_m
        lower = np.sqrt(np.clip(big_r * big_r - below * below, 0.0, None))
        upper = np.sqrt(np.clip(big_r * big_r - above * above, 0.0, None))
        r = np.select(
            [
                z < 0.0,
                z < self.z_cut_m,
                z < self.z_cylinder_bottom_m,
                z <= self.z_cylinder_top_m,
                z <= self.z_crown_m,
            ],
            [np.zeros_like(z), cone, lower, np.full_like(z, big_r), upper],
            default=0.0,
        )
        return r

    def profile(self) -> np.ndarray:
        """The mesh's profile: the ``(r, z)`` of every ring, bottom to top [m].

        The first and last entries are the poles on the axis (``r = 0``): the centre of the base
        and the crown. Straight parts (cone, cut face, cylinder) are one band each; the curved
        parts get ``rings_per_hemisphere`` bands per quarter arc.

        Returns:
            Array of shape ``(K, 2)``.
        """
        big_r, c = self.radius_m, self.lower_cut_m
        step = 0.5 * math.pi / self.rings_per_hemisphere
        cut_angle = math.asin(c / big_r)  # below the lower hemisphere's equator
        zone_bands = max(1, math.ceil(cut_angle / step - 1e-9))
        rows: list[tuple[float, float]] = [
            (0.0, 0.0),
            (self.cone_base_radius_m, 0.0),
            (self.cone_tip_radius_m, self.z_cut_m),
        ]
        z_eq = self.z_cylinder_bottom_m
        for phi in np.linspace(cut_angle, 0.0, zone_bands + 1):
            rows.append((big_r * math.cos(phi), z_eq - big_r * math.sin(phi)))
        rows[3] = (self.cut_radius_m, self.z_cut_m)  # exact, not through asin/sin
        rows[-1] = (big_r, z_eq)
        z_top = self.z_cylinder_top_m
        for phi in np.linspace(0.0, 0.5 * math.pi, self.rings_per_hemisphere + 1):
            rows.append((big_r * math.cos(phi), z_top + big_r * math.sin(phi)))
        rows[-1] = (0.0, self.z_crown_m)
        return np.asarray(rows, dtype=np.float64)


def head_mesh(cfg: HeadCfg) -> tuple[np.ndarray, np.ndarray]:
    """Revolve the head's profile into one closed triangle mesh.

    Each interior profile point becomes a ring of ``cfg.segments`` vertices (the first at
    angle 0 on +x); the two poles are single vertices. Neighbouring rings are joined by two
    triangles per segment, the poles by fans. The mesh is watertight (every edge is shared by
    exactly two faces), consistently oriented with outward normals (counter-clockwise seen from
    outside, positive signed volume), has no degenerate triangles, and its vertices lie on the
    analytic surface (the faces are inscribed chords of it).

    Args:
        cfg: The head.

    Returns:
        ``(vertices, faces)``: vertex positions, float64 of shape ``(N, 3)`` [m], base on
        ``z = 0`` and axis on ``z``; and vertex indices per triangle, int64 of shape ``(F, 3)``.
    """
    prof = cfg.profile()
    rings = prof[1:-1]
    n = cfg.segments
    k = len(rings)
    theta = 2.0 * np.pi * np.arange(n) / n
    cos_t, sin_t = np.cos(theta), np.sin(theta)
    ring_xyz = np.empty((k, n, 3))
    ring_xyz[:, :, 0] = rings[:, :1] * cos_t
    ring_xyz[:, :, 1] = rings[:, :1] * sin_t
    ring_xyz[:, :, 2] = rings[:, 1:2]
    vertices = np.concatenate([prof[:1, [0, 0, 1]], ring_xyz.reshape(-1, 3), prof[-1:, [0, 0, 1]]])
    vertices[0, :2] = 0.0
    vertices[-1, :2] = 0.0
    bottom, top = 0, 1 + k * n

    j = np.arange(n, dtype=np.int64)
    jn = (j + 1) % n

    def ring(i: int, col: np.ndarray) -> np.ndarray:
        return 1 + i * n + col

    faces = [np.stack([np.full(n, bottom), ring(0, jn), ring(0, j)], axis=1)]
    for i in range(k - 1):
        a, b = ring(i, j), ring(i, jn)
        c, d = ring(i + 1, j), ring(i + 1, jn)
        faces.append(np.stack([a, b, d], axis=1))
        faces.append(np.stack([a, d, c], axis=1))
    faces.append(np.stack([ring(k - 1, j), ring(k - 1, jn), np.full(n, top)], axis=1))
    return vertices, np.concatenate(faces).astype(np.int64)


def mesh_volume(vertices: np.ndarray, faces: np.ndarray) -> float:
    """Signed volume enclosed by a closed triangle mesh [m³]; positive when normals point out."""
    v = np.asarray(vertices, dtype=np.float64)[np.asarray(faces)]
    return float(np.einsum("ij,ij->i", v[:, 0], np.cross(v[:, 1], v[:, 2])).sum() / 6.0)


class StlMesh(NamedTuple):
    """A mesh read back from a binary STL file."""

    vertices: np.ndarray
    """Distinct vertex positions, float64 of shape ``(N, 3)``."""
    faces: np.ndarray
    """Vertex indices per triangle, int64 of shape ``(F, 3)``, in file order."""
    normals: np.ndarray
    """The facet normals stored in the file, float64 of shape ``(F, 3)``."""
    name: str
    """The 80-byte header with trailing padding removed."""


_STL_FACET = np.dtype([("normal", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])


def _stl_bytes(vertices: np.ndarray, faces: np.ndarray, name: str) -> bytes:
    try:
        header = name.encode("ascii")
    except UnicodeEncodeError:
        raise ConfigError(f"STL name must be ASCII, got {name!r}") from None
    if len(header) > 80:
        raise ConfigError(f"STL name must fit the 80-byte header, got {len(header)} bytes")
    if header.lstrip().lower().startswith(b"solid"):
        raise ConfigError(f"a binary STL name must not start with 'solid' (ASCII STL): {name!r}")
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    if v.ndim != 2 or v.shape[1] != 3 or f.ndim != 2 or f.shape[1] != 3:
        raise ConfigError(f"STL wants vertices (N, 3) and faces (F, 3), got {v.shape}, {f.shape}")
    if f.size and (f.min() < 0 or f.max() >= len(v)):
        raise ConfigError(f"STL faces index vertices 0..{len(v) - 1}, got {f.min()}..{f.max()}")
    tri = v[f]
    normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    length = np.linalg.norm(normal, axis=1, keepdims=True)
    normal = np.divide(normal, length, out=np.zeros_like(normal), where=length > 0)
    facets = np.zeros(len(f), dtype=_STL_FACET)
    facets["normal"] = normal
    facets["v"] = tri
    return header.ljust(80, b"\0") + struct.pack("<I", len(f)) + facets.tobytes()


def write_stl(
    path: str | os.PathLike[str], vertices: np.ndarray, faces: np.ndarray, name: str
) -> Path:
    """Write a triangle mesh as a binary STL file, atomically.

    Coordinates are stored as little-endian float32 (in the mesh's units, metres here); each
    facet's normal is the unit normal of its vertex order (right-hand rule). The file appears at
    ``path`` complete or not at all (:func:`clothlab.platform.atomic.write_bytes_atomic`).

    Args:
        path: Final path of the file (its folder is created if needed).
        vertices: Vertex positions, shape ``(N, 3)``.
        faces: Vertex indices per triangle, shape ``(F, 3)``.
        name: Text of the 80-byte header: ASCII, at most 80 characters, not starting with
            ``solid`` (which would make readers take the file for ASCII STL).

    Returns:
        The final path.

    Raises:
        ConfigError: The name or the arrays are not acceptable; nothing is written.
    """
    from clothlab.platform.atomic import write_bytes_atomic

    return write_bytes_atomic(path, _stl_bytes(vertices, faces, name))


def read_stl(path: str | os.PathLike[str]) -> StlMesh:
    """Read a binary STL file, merging bit-identical corner positions into shared vertices.

    Args:
        path: The file.

    Returns:
        The mesh; vertices are in order of first appearance in the file.

    Raises:
        ClothlabError: The file is not a binary STL (its size disagrees with its facet count).
    """
    data = Path(path).read_bytes()
    if len(data) < 84:
        raise ClothlabError(f"{path}: too short for a binary STL ({len(data)} bytes)")
    (count,) = struct.unpack_from("<I", data, 80)
    if len(data) != 84 + count * _STL_FACET.itemsize:
        raise ClothlabError(
            f"{path}: not a binary STL: {count} facets need {84 + count * 50} bytes, "
            f"the file has {len(data)}"
        )
    facets = np.frombuffer(data, dtype=_STL_FACET, count=count, offset=84)
    corners = facets["v"].reshape(-1, 3)
    keys = np.ascontiguousarray(corners).view(np.dtype((np.void, 12))).ravel()
    _, first, inverse = np.unique(keys, return_index=True, return_inverse=True)
    order = np.argsort(first)  # unique ids sorted by first appearance
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    vertices = corners[first[order]].astype(np.float64)
    faces = rank[inverse.ravel()].reshape(-1, 3).astype(np.int64)
    name = data[:80].rstrip(b"\0 ").decode("ascii", errors="replace")
    return StlMesh(vertices, faces, facets["normal"].astype(np.float64), name)

"""The six tablecloth drop lengths h1…h6 of Task 1 (spreading a tablecloth).

Station layout, seen from above (our reading of the benchmark's Figure C.4, derived from its
quality formulas and checked against the real baseline's filled sheet, where h4 + h6 ≈ c_l − t_l,
h2 + h5 ≈ c_w − t_w and h2 ≈ (h1 + h3) / 2)::

                         h5 (0, +t_w/2), outward +y
                 +--------------+--------------+
                 |                             |
     h4  (-t_l/2, 0)             table           (+t_l/2, 0)  h6
     outward -x  +              (origin)       +  outward +x
                 |                             |      +y
                 +--------------+--------------+       ^
                 h1             h2             h3       |
           (-t_l/2, -t_w/2)  (0, -t_w/2)  (+t_l/2, -t_w/2)   +--> +x
                    front long edge, outward -y

A drop length at a station ``p`` with outward horizontal unit normal ``n`` and edge tangent ``t``
is the arc length of cloth hanging beyond the edge there: the cloth mesh is cut by the vertical
plane through ``p`` with normal ``t`` (the plane holding ``n`` and z), the section segments are
clipped to ``(x − p)·n >= 0`` and their 3-D lengths summed. Nothing here knows the floor, so
cloth lying on the floor counts at full length, as the benchmark asks ("ignore the floor").

Vertices are classified half-open, ``(x − p)·t >= 0`` being the positive side, so a mesh edge lying
in the cutting plane is counted once (by the one adjacent triangle that has a vertex on the
negative side), never twice.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from clothlab.cloth.measure.topview import _check_state
from clothlab.errors import ConfigError
from clothlab.platform.table import TableCfg
from clothlab.validate import require_non_negative

#: Station layout independent of table size: name, point in half-extent units (multiply by
#: ``(t_l / 2, t_w / 2)``) and outward normal.
DROP_STATIONS: tuple[tuple[str, tuple[float, float], tuple[float, float]], ...] = (
    ("h1", (-1.0, -1.0), (0.0, -1.0)),
    ("h2", (0.0, -1.0), (0.0, -1.0)),
    ("h3", (1.0, -1.0), (0.0, -1.0)),
    ("h4", (-1.0, 0.0), (-1.0, 0.0)),
    ("h5", (0.0, 1.0), (0.0, 1.0)),
    ("h6", (1.0, 0.0), (1.0, 0.0)),
)

#: Distances to the edge plane below this count as on it, so cloth in that plane is kept [m].
_CLIP_EPS_M = 1e-9


@dataclass(frozen=True)
class DropStation:
    """One point of a table edge where a drop length is measured."""

    name: str
    """Drop name, "h1" … "h6"."""
    point_xy: tuple[float, float]
    """World x, y of the edge point [m]."""
    outward: tuple[float, float]
    """Horizontal unit normal of the edge, pointing away from the table [-]."""

    @property
    def tangent(self) -> tuple[float, float]:
        """Horizontal unit tangent of the edge (the cutting plane's normal) [-]."""
        return (-self.outward[1], self.outward[0])


def drop_stations(table: TableCfg, corner_inset_m: float = 0.0) -> tuple[DropStation, ...]:
    """The six stations of a table, in h1 … h6 order (see the module docstring).

    Args:
        table: The table.
        corner_inset_m: Move h1 and h3 this far along the front edge towards its middle [m]. At
            the very corner a draped cloth hangs diagonally (the corner fold), so a drop measured
            exactly there is longer than the skirt's; a small inset measures the skirt itself.
    """
    hl, hw = table.half_extents_m
    require_non_negative("corner inset", corner_inset_m, "m")
    if corner_inset_m >= hl:
        raise ConfigError(
            f"corner inset {corner_inset_m} m must be less than half the table length"
        )
    out = []
    for name, (sx, sy), normal in DROP_STATIONS:
        x = sx * (hl - corner_inset_m) if name in ("h1", "h3") else sx * hl
        out.append(DropStation(name, (x, sy * hw), normal))
    return tuple(out)


def _section(pos: np.ndarray, faces: np.ndarray, p: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Segments where the vertical plane through ``p`` with normal ``t`` cuts the mesh.

    Returns:
        ``(S, 2, 3)`` segment end points [m].
    """
    d = (pos[:, :2] - p) @ t
    side = d >= 0.0
    s = side[faces]
    crossing = s.any(axis=1) & ~s.all(axis=1)
    f = faces[crossing]
    if f.size == 0:
        return np.zeros((0, 2, 3))
    a, b = f, np.roll(f, -1, axis=1)  # edges (0,1), (1,2), (2,0)
    cut = side[a] != side[b]  # exactly two edges per crossing triangle
    da, db = d[a], d[b]
    w = np.where(cut, da / np.where(cut, da - db, 1.0), 0.0)
    pts = pos[a] + w[..., None] * (pos[b] - pos[a])
    pick = np.argsort(~cut, axis=1, kind="stable")[:, :2]
    return np.take_along_axis(pts, pick[..., None], axis=1)


def _clip_beyond(seg: np.ndarray, p: np.ndarray, n: np.ndarray) -> np.ndarray:
    """Parts of segments with ``(x − p)·n >= 0`` (distances under a nanometre snap to 0)."""
    s = (seg[..., :2] - p) @ n
    s = np.where(np.abs(s) < _CLIP_EPS_M, 0.0, s)
    keep = (s >= 0).any(axis=1)
    seg, s = seg[keep], s[keep]
    out = seg.copy()
    for i in range(2):
        neg = s[:, i] < 0
        w = s[neg, i] / (s[neg, i] - s[neg, 1 - i])
        out[neg, i] = seg[neg, i] + w[:, None] * (seg[neg, 1 - i] - seg[neg, i])
    return out


def _distance_to_segments(q: np.ndarray, seg: np.ndarray) -> np.ndarray:
    ab = seg[:, 1] - seg[:, 0]
    len2 = np.einsum("ij,ij->i", ab, ab)
    w = np.einsum("ij,ij->i", q - seg[:, 0], ab) / np.where(len2 > 0, len2, 1.0)
    closest = seg[:, 0] + np.clip(w, 0.0, 1.0)[:, None] * ab
    return np.linalg.norm(closest - q, axis=1)


def drop_length(
    positions: np.ndarray,
    faces: np.ndarray,
    station: DropStation,
    top_z_m: float,
    edge_tolerance_m: float = 0.03,
) -> float | None:
    """Arc length of cloth beyond one table-edge point [m], or ``None`` if none hangs there.

    Args:
        positions: ``(N, 3)`` world vertex positions, z up [m].
        faces: ``(F, 3)`` triangle vertex indices.
        station: Where and in which direction to measure.
        top_z_m: Height of the table top [m].
        edge_tolerance_m: The cloth hangs over the edge only if a clipped section segment passes
            within this distance of the edge point at table-top height [m].

    Returns:
        The summed 3-D length of the section beyond the edge [m]; ``None`` when the cloth does
        not cross the table edge at this station.
    """
    require_non_negative("edge_tolerance_m", edge_tolerance_m, "m")
    pos, tri = _check_state(positions, faces)
    p, n, t = (np.asarray(v, dtype=float) for v in (station.point_xy, station.outward,
                                                     station.tangent))  # fmt: skip
    seg = _clip_beyond(_section(pos, tri, p, t), p, n)
    if seg.shape[0] == 0:
        return None
    q = np.array([p[0], p[1], top_z_m])
    if _distance_to_segments(q, seg).min() > edge_tolerance_m:
        return None
    return float(np.linalg.norm(seg[:, 1] - seg[:, 0], axis=1).sum())


def mesh_edge_tolerance(positions: np.ndarray, faces: np.ndarray, floor_m: float = 0.03) -> float:
    """How close a draped mesh's section passes the table edge, at worst [m].

    A mesh drapes over the edge with straight triangle edges: a chord of length ``L`` across
    the right-angled edge passes up to ``L / 2`` from it. The tolerance is half the longest
    mesh edge, at least ``floor_m`` (a coarse tablecloth's 10 cm cells need about 7 cm).
    """
    pos, tri = _check_state(positions, faces)
    e = np.concatenate([pos[tri[:, 1]] - pos[tri[:, 0]], pos[tri[:, 2]] - pos[tri[:, 1]],
                        pos[tri[:, 0]] - pos[tri[:, 2]]])  # fmt: skip
    return max(floor_m, 0.5 * float(np.linalg.norm(e, axis=1).max()))


def drop_lengths(
    positions: np.ndarray,
    faces: np.ndarray,
    table: TableCfg,
    edge_tolerance_m: float | None = None,
    corner_inset_m: float = 0.0,
) -> dict[str, float | None]:
    """The six drop lengths h1 … h6 [m] (``None`` where the cloth does not hang over the edge).

    Args:
        positions: ``(N, 3)`` world vertex positions, z up [m].
        faces: ``(F, 3)`` triangle vertex indices.
        table: The table the cloth lies on.
        edge_tolerance_m: See :func:`drop_length` [m]; default :func:`mesh_edge_tolerance`.
        corner_inset_m: See :func:`drop_stations` [m].
    """
    if edge_tolerance_m is None:
        edge_tolerance_m = mesh_edge_tolerance(positions, faces)
    return {
        st.name: drop_length(positions, faces, st, table.height_m, edge_tolerance_m)
        for st in drop_stations(table, corner_inset_m)
    }

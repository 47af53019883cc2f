"""Graded triangle meshing of flat garment panels (the helpers of :mod:`clothlab.cloth.tshirt`).

A panel is a simple polygon in material coordinates whose boundary has already been sampled at
the local target edge length. :func:`mesh_panel` fills it with interior vertices and triangulates
it, keeping every boundary sample as a fixed vertex and every boundary segment as an edge, so
that two panels sampled alike along a seam can be joined vertex for vertex. The interior is
placed by a force-based smoothing in the manner of DistMesh (Persson & Strang, 2004): points
are repelled along the edges of a Delaunay triangulation until the edges have about the target
length, which gives near-equilateral triangles whose size follows the sizing function.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

__all__ = [
    "SizeFn",
    "mesh_panel",
    "points_in_polygon",
    "polygon_area",
    "sample_curve",
    "triangle_min_angles_deg",
]

#: A sizing function: ``(M, 2)`` points → ``(M,)`` target edge lengths there [m].
SizeFn = Callable[[np.ndarray], np.ndarray]

#: DistMesh constants: edge over-length factor, step size and re-triangulation threshold.
_F_SCALE = 1.2
_STEP = 0.2
_RETRIANGULATE = 0.1
#: Points per boundary segment in the wall's distance queries.
_PER_EDGE = 8


def sample_curve(curve: np.ndarray, size: SizeFn, min_segments: int = 1) -> np.ndarray:
    """Points along a polyline, spaced by the local target edge length.

    The number of segments is the integral of ``ds / size`` along the curve, rounded up unless
    that exceeds a whole number by less than 0.2 (at least ``min_segments``); the points are
    equally spaced in that integral, so the spacing follows ``size``, segments are at most ~1.2
    times their target length, and a constant size gives equal arc-length steps.

    Args:
        curve: ``(K, 2)`` dense polyline (K >= 2) that stands for the curve [m].
        size: Target edge length as a function of position.
        min_segments: Fewest segments to put on the curve.

    Returns:
        ``(n + 1, 2)`` points from ``curve[0]`` to ``curve[-1]`` (both included, exact).
    """
    seg = np.linalg.norm(np.diff(curve, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    inv_h = 1.0 / size(curve)
    w = np.concatenate([[0.0], np.cumsum(seg * 0.5 * (inv_h[:-1] + inv_h[1:]))])
    n = max(int(min_segments), math.ceil(float(w[-1]) - 0.2))
    s_k = np.interp(np.linspace(0.0, w[-1], n + 1), w, s)
    out = np.stack([np.interp(s_k, s, curve[:, 0]), np.interp(s_k, s, curve[:, 1])], axis=1)
    out[0], out[-1] = curve[0], curve[-1]
    return out


def polygon_area(poly: np.ndarray) -> float:
    """Signed area of a closed polygon ``(K, 2)`` [m²]; positive when counter-clockwise."""
    x, y = poly[:, 0], poly[:, 1]
    return float(0.5 * (np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1))))


def points_in_polygon(points: np.ndarray, poly: np.ndarray) -> np.ndarray:
    """Even-odd (ray casting) test of ``(M, 2)`` points against a closed polygon ``(K, 2)``.

    Returns:
        ``(M,)`` bool, true inside. Points exactly on an edge may fall either way.
    """
    a, b = poly, np.roll(poly, -1, axis=0)
    inside = np.zeros(len(points), dtype=bool)
    for start in range(0, len(points), 2048):
        p = points[start : start + 2048, None, :]
        straddles = (a[None, :, 1] > p[..., 1]) != (b[None, :, 1] > p[..., 1])
        with np.errstate(divide="ignore", invalid="ignore"):
            t = (p[..., 1] - a[None, :, 1]) / (b[None, :, 1] - a[None, :, 1])
        x_cross = a[None, :, 0] + t * (b[None, :, 0] - a[None, :, 0])
        crossings = straddles & (p[..., 0] < x_cross)
        inside[start : start + 2048] = (crossings.sum(axis=1) % 2) == 1
    return inside


def triangle_min_angles_deg(points: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Smallest interior angle of each triangle [deg] (0 for degenerate ones)."""
    p = points[faces]
    angles = []
    for i in range(3):
        e1 = p[:, (i + 1) % 3] - p[:, i]
        e2 = p[:, (i + 2) % 3] - p[:, i]
        n1, n2 = np.linalg.norm(e1, axis=1), np.linalg.norm(e2, axis=1)
        with np.errstate(divide="ignore", invalid="ignore"):
            c = np.einsum("ij,ij->i", e1, e2) / (n1 * n2)
        angles.append(np.degrees(np.arccos(np.clip(np.nan_to_num(c, nan=1.0), -1.0, 1.0))))
    return np.min(angles, axis=0)


def _densify_loop(loop: np.ndarray, per_edge: int) -> np.ndarray:
    """Points along every edge of a closed polygon, ``per_edge`` per edge."""
    t = np.arange(per_edge)[None, :, None] / per_edge
    a, b = loop[:, None, :], np.roll(loop, -1, axis=0)[:, None, :]
    return (a + t * (b - a)).reshape(-1, 2)


class _Wall:
    """The boundary of a panel, for distance and encroachment queries."""

    def __init__(self, loop: np.ndarray):
        from scipy.spatial import cKDTree

        self.a, self.b = loop, np.roll(loop, -1, axis=0)
        self.tree = cKDTree(_densify_loop(loop, _PER_EDGE))

    def clear(self, x: np.ndarray, min_dist: np.ndarray) -> np.ndarray:
        """Whether points are clear of the boundary.

        Clear means farther than ``min_dist`` from it and outside the diametral circles of the
        boundary segments near the point, which keeps every segment a Delaunay edge.
        """
        dist, k = self.tree.query(x)
        ok = dist > min_dist
        seg, n = k // _PER_EDGE, len(self.a)
        for shift in (-1, 0, 1):
            i = (seg + shift) % n
            mid, half = 0.5 * (self.a[i] + self.b[i]), 0.5 * (self.b[i] - self.a[i])
            ok &= np.einsum("ij,ij->i", x - mid, x - mid) > 1.1 * np.einsum("ij,ij->i", half, half)
        return ok


def _triangulate(points: np.ndarray, loop: np.ndarray, size: SizeFn) -> np.ndarray:
    """Delaunay triangles of ``points`` inside ``loop``, counter-clockwise, none degenerate."""
    from scipy.spatial import Delaunay

    faces = Delaunay(points).simplices
    p = points[faces]
    faces = faces[points_in_polygon(p.mean(axis=1), loop)]
    p = points[faces]
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    area2 = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    h = size(p.mean(axis=1))
    faces = np.where((area2 < 0)[:, None], faces[:, [0, 2, 1]], faces)
    return faces[np.abs(area2) > 1e-6 * h * h].astype(np.int64)


def _edges(faces: np.ndarray) -> np.ndarray:
    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    return np.unique(np.sort(e, axis=1), axis=0)


def mesh_panel(
    loop: np.ndarray,
    size: SizeFn,
    *,
    iterations: int = 80,
    seed: int = 0,
) -> tuple[np.ndarray, np.ndarray]:
    """Triangulate a polygonal panel whose boundary is already sampled.

    Args:
        loop: ``(B, 2)`` boundary samples, counter-clockwise, not repeating the first [m]. They
            become vertices ``0 .. B-1`` unchanged, and each ``(i, i+1 mod B)`` an edge.
        size: Target edge length as a function of position [m].
        iterations: Most smoothing steps.
        seed: Seed of the random thinning of the initial lattice (the result is deterministic).

    Returns:
        ``(points, faces)``: ``(N, 2)`` vertices (the boundary first) and ``(F, 3)``
        counter-clockwise triangles.

    Raises:
        RuntimeError: The triangulation lost a boundary segment (a bug, not a user error).
    """
    nb = len(loop)
    wall = _Wall(loop)
    h0 = float(size(loop).min())
    lo, hi = loop.min(axis=0), loop.max(axis=0)
    xs = np.arange(lo[0], hi[0] + h0, h0)
    ys = np.arange(lo[1], hi[1] + h0, h0 * np.sqrt(3.0) / 2.0)
    gx, gy = np.meshgrid(xs, ys)
    gx[1::2] += 0.5 * h0
    cand = np.stack([gx.ravel(), gy.ravel()], axis=1)
    cand = cand[points_in_polygon(cand, loop)]
    h = size(cand)
    clear = wall.clear(cand, 0.7 * h)
    cand, h = cand[clear], h[clear]
    rng = np.random.default_rng(seed)
    cand = cand[rng.random(len(cand)) < (h0 / h) ** 2]
    p = np.concatenate([loop, cand])

    p_tri = np.full_like(p, np.inf)
    for _ in range(iterations):
        h_p = size(p)
        if np.max(np.linalg.norm(p - p_tri, axis=1) / h_p) > _RETRIANGULATE:
            p_tri = p.copy()
            bars = _edges(_triangulate(p, loop, size))
        vec = p[bars[:, 1]] - p[bars[:, 0]]
        length = np.linalg.norm(vec, axis=1)
        h_bar = 0.5 * (h_p[bars[:, 0]] + h_p[bars[:, 1]])
        target = h_bar * _F_SCALE * np.sqrt(np.sum(length**2) / np.sum(h_bar**2))
        push = (np.maximum(target - length, 0.0) / length)[:, None] * vec
        force = np.zeros_like(p)
        np.add.at(force, bars[:, 0], -push)
        np.add.at(force, bars[:, 1], push)
        step = _STEP * force[nb:]
        moved = p[nb:] + step
        # A point may not leave the panel, come closer than 0.3 h to its boundary nor encroach
        # on a boundary segment. Only a step longer than the distance left may have crossed it.
        h_i, dist = h_p[nb:], wall.tree.query(moved)[0]
        ok = wall.clear(moved, 0.3 * h_i)
        check = ok & (np.linalg.norm(step, axis=1) + 0.1 * h_i >= dist)
        ok[check] = points_in_polygon(moved[check], loop)
        p[nb:][ok] = moved[ok]
        if np.max(np.linalg.norm(step[ok], axis=1) / h_i[ok], initial=0.0) < 1e-3:
            break

    faces = _triangulate(p, loop, size)
    used = np.unique(faces)
    if len(used) < len(p):  # drop interior points no triangle uses
        remap = np.full(len(p), -1)
        remap[used] = np.arange(len(used))
        p, faces = p[used], remap[faces]
    _check_boundary(faces, nb)
    return p, faces


def _check_boundary(faces: np.ndarray, nb: int) -> None:
    """Every boundary segment must be an edge of exactly one triangle, and nothing else."""
    directed = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    undirected, counts = np.unique(np.sort(directed, axis=1), axis=0, return_counts=True)
    boundary = {tuple(e) for e in undirected[counts == 1]}
    wanted = {tuple(sorted((i, (i + 1) % nb))) for i in range(nb)}
    if boundary != wanted or counts.max() > 2:
        raise RuntimeError(
            f"panel triangulation does not conform to its boundary ({len(wanted - boundary)} "
            f"segments missing, {len(boundary - wanted)} extra boundary edges)"
        )

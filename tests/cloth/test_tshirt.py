import dataclasses
import itertools
import math
from functools import cache

import numpy as np
import pytest

from clothlab.cloth.garment_mesh import triangle_min_angles_deg
from clothlab.cloth.materials import MATERIALS, get_material
from clothlab.cloth.resolution import get_resolution
from clothlab.cloth.tshirt import (
    NECK_CELLS,
    TSHIRTS,
    GarmentMesh,
    TShirtCfg,
    custom_tshirt,
    get_tshirt,
    tshirt_mesh,
    tshirt_mesh_for,
)
from clothlab.errors import ConfigError, UnknownNameError

RESOLUTIONS = ("coarse", "default")
CASES = [(n, r) for n in sorted(TSHIRTS) for r in RESOLUTIONS]


@cache
def mesh(name: str, res: str) -> GarmentMesh:
    return tshirt_mesh_for(get_tshirt(name), res)


def neck_cell(name: str, res: str) -> float:
    body = get_resolution(res).cell_size_m
    return min(body, get_tshirt(name).neck_length_m / NECK_CELLS[res])


def directed_edges(faces):
    return np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])


def boundary_loops(m: GarmentMesh) -> list[list[int]]:
    """Boundary loops, each in the direction its triangles give it."""
    directed = {tuple(e) for e in directed_edges(m.faces).tolist()}
    nxt = {}
    for a, b in directed:
        if (b, a) not in directed:
            assert a not in nxt, f"vertex {a} starts two boundary edges"
            nxt[a] = b
    loops, seen = [], set()
    for start in nxt:
        if start in seen:
            continue
        loop, v = [], start
        while v not in seen:
            seen.add(v)
            loop.append(v)
            v = nxt[v]
        assert v == start
        loops.append(loop)
    return loops


def same_cycle(a, b) -> bool:
    """Whether two sequences are the same cycle, in either direction."""
    if sorted(a) != sorted(b):
        return False
    i = b.index(a[0])
    rolled = b[i:] + b[:i]
    return list(a) == rolled or list(a) == [rolled[0], *rolled[:0:-1]]


def signed_areas(m: GarmentMesh) -> np.ndarray:
    p = m.rest_uv[m.faces]
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    return 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])


def seam_segments(cfg: TShirtCfg) -> list[tuple[np.ndarray, np.ndarray]]:
    o = {k: np.asarray(v) for k, v in cfg.outline_uv().items()}
    chains = (("hem_corner", "armpit", "cuff_bottom"), ("cuff_top", "shoulder", "neck"))
    segs = []
    for chain in chains:
        for a, b in itertools.pairwise(chain):
            for sign in (1.0, -1.0):
                segs.append((o[a] * (sign, 1.0), o[b] * (sign, 1.0)))
    return segs


def distance_to_segments(x: np.ndarray, segs) -> np.ndarray:
    d = np.full(len(x), np.inf)
    for a, b in segs:
        t = np.clip((x - a) @ (b - a) / np.dot(b - a, b - a), 0.0, 1.0)
        d = np.minimum(d, np.linalg.norm(x - (a + t[:, None] * (b - a)), axis=1))
    return d


@pytest.mark.parametrize(("name", "res"), CASES)
def test_measures_of_the_flat_shirt(name, res):
    cfg, m = get_tshirt(name), mesh(name, res)
    uv, pt = m.rest_uv, m.points
    tol = neck_cell(name, res)
    nl, nr = uv[pt["neck_left"]], uv[pt["neck_right"]]
    assert nr[0] - nl[0] == pytest.approx(cfg.neck_width_m, abs=tol)  # A
    assert nl[1] == pytest.approx(nr[1])
    assert nl[1] - uv[:, 1].min() == pytest.approx(cfg.length_m, abs=tol)  # B
    assert nl[1] - uv[pt["collar_back"], 1] == pytest.approx(cfg.back_drop_m, abs=tol)  # C
    assert nl[1] - uv[pt["collar_front"], 1] == pytest.approx(cfg.front_drop_m, abs=tol)  # D
    assert uv[:, 1].max() == pytest.approx(cfg.length_m)  # nothing above the neck points


@pytest.mark.parametrize(("name", "res"), CASES)
def test_neck_ring_is_the_neck_boundary_loop(name, res):
    cfg, m = get_tshirt(name), mesh(name, res)
    ring, pt = list(m.neck_ring), m.points
    assert len(set(ring)) == len(ring) >= 8
    assert ring[0] == pt["neck_left"]
    i_right = ring.index(pt["neck_right"])
    front, back = ring[1:i_right], ring[i_right + 1 :]
    assert pt["collar_front"] in front and pt["collar_back"] in back
    assert set(m.layer[front]) == {1} and set(m.layer[back]) == {-1}
    assert m.layer[pt["neck_left"]] == m.layer[pt["neck_right"]] == 0
    assert any(same_cycle(ring, loop) for loop in boundary_loops(m))
    steps = np.linalg.norm(m.rest_uv[ring] - np.roll(m.rest_uv[ring], -1, axis=0), axis=1)
    assert steps.max() < 1.25 * neck_cell(name, res)
    assert m.ring_length(m.rest_uv) == pytest.approx(cfg.neck_length_m, rel=0.02)
    p3 = np.column_stack([m.rest_uv, np.zeros(m.vertex_count)])
    assert m.ring_length(p3) == pytest.approx(m.ring_length(m.rest_uv))


@pytest.mark.parametrize("name", ["zara-l", "hm-s"])
def test_neck_length_matches_the_paper(name):
    cfg = get_tshirt(name)
    assert cfg.measured_neck_length_m is not None
    # zara-l: 0.5152 vs 0.509 (+1.2 %); hm-s: 0.4175 vs 0.40 (+4.4 %).
    assert cfg.neck_length_m == pytest.approx(cfg.measured_neck_length_m, rel=0.05)


def test_neck_length_of_a_circle():
    # A = 2 C = 2 D: two half circles of radius A/2 make one circle.
    cfg = custom_tshirt(0.15, 0.5, 0.05, 0.075, name="round", body_width_m=0.5)
    assert cfg.front_drop_m == 0.075
    a, b = 0.075, 0.05  # front: a half circle; back: a half ellipse (Ramanujan's formula)
    h = ((a - b) / (a + b)) ** 2
    back = 0.5 * math.pi * (a + b) * (1 + 3 * h / (10 + math.sqrt(4 - 3 * h)))
    assert cfg.neck_length_m == pytest.approx(math.pi * a + back, rel=1e-6)


@pytest.mark.parametrize(("name", "res"), CASES)
def test_mesh_topology_and_quality(name, res):
    cfg, m = get_tshirt(name), mesh(name, res)
    assert m.rest_uv.shape == (m.vertex_count, 2) and m.faces.shape[1] == 3
    assert m.corner_indices == () and m.grid_shape is None
    assert np.array_equal(np.unique(m.faces), np.arange(m.vertex_count))  # all used
    directed = directed_edges(m.faces)
    assert len({tuple(e) for e in directed.tolist()}) == len(directed)  # oriented consistently
    _, counts = np.unique(np.sort(directed, axis=1), axis=0, return_counts=True)
    assert counts.max() == 2  # edge-manifold
    loops = boundary_loops(m)
    assert len(loops) == 4  # hem, two cuffs, neck
    assert triangle_min_angles_deg(m.rest_uv, m.faces).min() >= 20.0
    assert np.abs(signed_areas(m)).min() > 1e-3 * neck_cell(name, res) ** 2
    assert m.rest_area_m2 == pytest.approx(cfg.area_m2, rel=0.03)


@pytest.mark.parametrize(("name", "res"), CASES)
def test_layers_and_seams(name, res):
    cfg, m = get_tshirt(name), mesh(name, res)
    area = signed_areas(m)
    front = np.zeros(m.vertex_count, bool)
    back = np.zeros(m.vertex_count, bool)
    front[m.faces[area > 0].ravel()] = True  # front: counter-clockwise in uv
    back[m.faces[area < 0].ravel()] = True
    assert m.layer.dtype == np.int8
    assert np.array_equal(m.layer == 0, front & back)
    assert np.array_equal(m.layer == 1, front & ~back)
    assert np.array_equal(m.layer == -1, back & ~front)
    d = distance_to_segments(m.rest_uv, seam_segments(cfg))
    assert d[m.layer == 0].max() < 1e-9  # seam vertices lie on the seams ...
    seam_len = sum(np.linalg.norm(b - a) for a, b in seam_segments(cfg))
    assert (m.layer == 0).sum() >= seam_len / get_resolution(res).cell_size_m
    assert np.array_equal(m.layer == 0, (d < 1e-9) & (front & back))
    # ... and both panels cover the same area apart from the necklines.
    necks = 0.25 * math.pi * cfg.neck_width_m * (cfg.front_drop_m - cfg.back_drop_m)
    assert area[area > 0].sum() + necks == pytest.approx(-area[area < 0].sum(), rel=0.01)


@pytest.mark.parametrize(("name", "res"), CASES)
def test_named_points(name, res):
    cfg, m = get_tshirt(name), mesh(name, res)
    uv, pt, o = m.rest_uv, m.points, cfg.outline_uv()
    assert set(pt) == {
        *(f"{p}_{s}" for p in ("neck", "shoulder", "cuff") for s in ("left", "right")),
        *(f"{p}_{s}" for p in ("collar", "hem") for s in ("front", "back")),
        "cr_grasp",
    }
    for base in ("neck", "shoulder", "cuff"):
        left, right = uv[pt[f"{base}_left"]], uv[pt[f"{base}_right"]]
        assert left[0] < 0 < right[0]
        np.testing.assert_allclose(left, right * (-1.0, 1.0), atol=1e-12)
        assert m.layer[pt[f"{base}_left"]] == 0
    np.testing.assert_allclose(uv[pt["shoulder_right"]], o["shoulder"], atol=1e-12)
    np.testing.assert_allclose(uv[pt["cuff_right"]], o["cuff_top"], atol=1e-12)
    assert uv[pt["collar_front"], 1] < uv[pt["collar_back"], 1] < cfg.length_m
    for p in ("collar_front", "collar_back", "hem_front", "hem_back"):
        assert uv[pt[p], 0] == pytest.approx(0.0, abs=1e-12)
    assert uv[pt["hem_front"], 1] == uv[pt["hem_back"], 1] == 0.0
    assert pt["hem_front"] != pt["hem_back"]
    assert m.layer[pt["collar_front"]] == m.layer[pt["hem_front"]] == 1
    assert m.layer[pt["collar_back"]] == m.layer[pt["hem_back"]] == -1
    assert pt["cr_grasp"] == pt["shoulder_left"]
    assert m.named["neck_left"] == pt["neck_left"]


def test_flat_positions_separate_the_panels():
    m = mesh("hm-s", "coarse")
    p = m.flat_positions(0.01)
    assert p.shape == (m.vertex_count, 3)
    np.testing.assert_array_equal(p[:, :2], m.rest_uv)
    np.testing.assert_array_equal(p[:, 2], 0.005 * m.layer)


def test_vertex_counts_suit_the_presets():
    assert 250 <= mesh("hm-s", "coarse").vertex_count <= 900  # a CPU run
    assert 1000 <= mesh("hm-s", "default").vertex_count <= 2500


def test_meshing_is_deterministic():
    cfg = get_tshirt("hm-female-s")
    a, b = tshirt_mesh_for(cfg, "coarse"), mesh("hm-female-s", "coarse")
    np.testing.assert_array_equal(a.rest_uv, b.rest_uv)
    np.testing.assert_array_equal(a.faces, b.faces)


def test_resolution_objects_and_unknown_presets():
    coarse = get_resolution("coarse")
    m = tshirt_mesh_for(get_tshirt("hm-s"), coarse)
    assert m.vertex_count == mesh("hm-s", "coarse").vertex_count
    other = dataclasses.replace(coarse, name="my-preset")  # neck ring in 40 segments
    assert len(tshirt_mesh_for(get_tshirt("hm-s"), other).neck_ring) > len(m.neck_ring)


def test_custom_tshirt():
    cfg = custom_tshirt(0.25, 0.5, 0.015, 0.13, body_width_m=0.6, sleeve_length_m=0.25)
    assert cfg.name == "tshirt-0.25-0.5-0.015-0.13"
    m = tshirt_mesh(cfg, 0.05, 0.02)
    assert len(boundary_loops(m)) == 4
    assert triangle_min_angles_deg(m.rest_uv, m.faces).min() >= 20.0
    assert m.rest_area_m2 == pytest.approx(cfg.area_m2, rel=0.03)


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        ({"neck_width_m": 0.12}, r"neck width A must lie in \[0.13, 0.25\] m.*0.12"),
        ({"neck_width_m": 0.26}, r"neck width A .*0.26"),
        ({"length_m": 0.45}, r"length B must be 0.5 m.*fixes it.*0.45"),
        ({"length_m": 0.51}, r"length B"),
        ({"back_drop_m": 0.01}, r"back neck drop C must lie in \[0.015, 0.05\] m"),
        ({"back_drop_m": 0.06}, r"back neck drop C"),
        ({"front_drop_m": 0.06}, r"front neck drop D must lie in \[0.07, 0.13\] m"),
        ({"front_drop_m": 0.14}, r"front neck drop D"),
        ({"front_drop_m": math.nan}, r"front neck drop D must be a finite number"),
        ({"body_width_m": 0.25}, r"body width"),
        ({"neck_width_m": 0.25, "body_width_m": 0.32}, r"neck width A .* between the shoulders"),
        ({"sleeve_length_m": 0.08}, r"sleeve is too short"),
        ({"sleeve_opening_m": 0.3, "sleeve_length_m": 0.35}, r"armpit would lie"),
        ({"measured_neck_length_m": 0.1}, r"L_n"),
    ],
)
def test_refusals_name_the_measure(changes, match):
    with pytest.raises(ConfigError, match=match):
        dataclasses.replace(get_tshirt("zara-l"), **changes)


def test_unknown_names_and_bad_cells():
    with pytest.raises(UnknownNameError, match="hm-s"):
        get_tshirt("uniqlo-m")
    with pytest.raises(UnknownNameError, match="cotton-jersey"):
        dataclasses.replace(get_tshirt("hm-s"), material="silk")
    with pytest.raises(ConfigError, match="body cell"):
        tshirt_mesh(get_tshirt("hm-s"), 0.2, 0.02)
    with pytest.raises(ConfigError, match="neck cell"):
        tshirt_mesh(get_tshirt("hm-s"), 0.02, 0.03)


@pytest.mark.parametrize("name", sorted(TSHIRTS))
def test_registry(name):
    cfg = get_tshirt(name)
    assert cfg.name == name and cfg is TSHIRTS[name]
    assert cfg.length_m == 0.5
    get_material(cfg.material)
    assert cfg.description
    assert 0.3 < cfg.area_m2 < 0.8


def test_presets_are_the_benchmarks():
    abcd = {
        n: (t.neck_width_m, t.length_m, t.back_drop_m, t.front_drop_m, t.measured_neck_length_m)
        for n, t in TSHIRTS.items()
    }
    assert abcd == {
        "zara-l": (0.19, 0.5, 0.029, 0.10, 0.509),
        "hm-s": (0.154, 0.5, 0.025, 0.08, 0.40),
        "hm-female-s": (0.19, 0.5, 0.045, 0.083, None),
    }


def test_cotton_jersey():
    m = get_material("cotton-jersey")
    assert m is MATERIALS["cotton-jersey"]
    assert (m.areal_density_kg_m2, m.stretch_stiffness_n_m, m.bending_stiffness_n_m) == (
        0.16,
        1.5e3,
        2e-4,
    )
    assert m.stretch_stiffness_n_m < get_material("cotton-tablecloth").stretch_stiffness_n_m


def _centroids(m: GarmentMesh) -> np.ndarray:
    return m.rest_uv[m.faces].mean(axis=1)


@pytest.mark.parametrize(("name", "res"), CASES)
def test_collar_band_follows_the_neckline(name, res):
    m, cfg = mesh(name, res), get_tshirt(name)
    band = m.collar_faces
    assert band.shape == (len(m.faces),) and band.dtype == bool
    ring = set(m.neck_ring)
    touching = np.array([bool(ring.intersection(f)) for f in m.faces.tolist()])
    assert band[touching].all()  # the first row of triangles on the neckline is band
    # The rest lie near the neckline, and the band is about its width times the ring's length
    # (coarse cells are as wide as the band, so only roughly).
    ring_uv = m.rest_uv[list(m.neck_ring)]
    d = np.linalg.norm(_centroids(m)[band & ~touching][:, None] - ring_uv[None], axis=2)
    assert (d.min(axis=1, initial=np.inf) <= cfg.collar_band_m + 0.5 * neck_cell(name, res)).all()
    p = m.rest_uv[m.faces[band]]
    e1, e2 = p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]
    band_area = 0.5 * np.abs(e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]).sum()
    assert band_area == pytest.approx(cfg.collar_band_m * cfg.neck_length_m, rel=0.6)


def test_a_wider_collar_band_holds_more_triangles():
    narrow = tshirt_mesh_for(dataclasses.replace(get_tshirt("hm-s"), collar_band_m=0.01))
    wide = tshirt_mesh_for(dataclasses.replace(get_tshirt("hm-s"), collar_band_m=0.04))
    assert (narrow.collar_faces <= wide.collar_faces).all()
    assert wide.collar_faces.sum() > 2 * narrow.collar_faces.sum()


@pytest.mark.parametrize(
    ("changes", "match"),
    [
        ({"collar_stretch_n_m": 5.0}, r"collar stretch stiffness"),
        ({"collar_stretch_n_m": math.inf}, r"collar stretch stiffness"),
        ({"collar_band_m": 0.001}, r"collar band width"),
        ({"collar_band_m": 0.1}, r"collar band width"),
    ],
)
def test_collar_refusals(changes, match):
    with pytest.raises(ConfigError, match=match):
        dataclasses.replace(get_tshirt("hm-s"), **changes)

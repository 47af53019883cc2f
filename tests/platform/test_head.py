"""The Task 3 dressing heads: sizes from L_n, a closed outward mesh on the analytic profile, STL."""

import math
from collections import Counter

import numpy as np
import pytest

from clothlab.errors import ClothlabError, ConfigError
from clothlab.platform.head import (
    HEAD_ALPHA,
    HeadCfg,
    head_mesh,
    mesh_volume,
    read_stl,
    write_stl,
)

SIZES = ("sh", "bh")
RESOLUTIONS = ((64, 16), (24, 5))  # (segments, rings per hemisphere): default and coarse


def test_alpha_table():
    assert HEAD_ALPHA == {"sh": 0.72, "bh": 1.11}


@pytest.mark.parametrize(
    ("size", "neck", "diameter"),
    [
        ("sh", 0.396, 0.09076),
        ("bh", 0.396, 0.13991),
        ("sh", 0.509, 0.72 * 0.509 / math.pi),
        ("bh", 0.40, 1.11 * 0.40 / math.pi),
    ],
)
def test_diameter_from_neck_length(size, neck, diameter):
    cfg = HeadCfg(size, neck_length_m=neck)
    assert cfg.diameter_m == pytest.approx(diameter, abs=1e-5)
    assert cfg.diameter_m == pytest.approx(HEAD_ALPHA[size] * neck / math.pi, rel=1e-12)
    assert cfg.radius_m == pytest.approx(cfg.diameter_m / 2)


@pytest.mark.parametrize("size", SIZES)
def test_heights_and_section_boundaries(size):
    cfg = HeadCfg(size)
    d = cfg.diameter_m
    z = cfg.section_heights_m()
    assert list(z) == ["cone_base", "cut_plane", "cylinder_bottom", "cylinder_top", "crown"]
    assert z["cone_base"] == 0.0
    assert z["cut_plane"] == pytest.approx(d / 2 + 0.030)
    assert z["cylinder_bottom"] == pytest.approx(d / 2 + 0.030 + 0.020)
    assert z["cylinder_top"] == pytest.approx(d / 2 + 0.030 + 0.020 + 0.015)
    assert z["crown"] == pytest.approx(d + 0.065)
    assert cfg.height_m == z["crown"] == cfg.z_crown_m
    assert cfg.cone_base_radius_m == pytest.approx(d / 4)
    assert cfg.cut_radius_m == pytest.approx(math.sqrt((d / 2) ** 2 - 0.02**2))
    assert cfg.cone_tip_radius_m == 0.005 < cfg.cut_radius_m
    assert 2 * cfg.cone_base_radius_m < d  # a stand narrower than the head, as the protocol asks


def _edges(faces):
    return np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])


@pytest.mark.parametrize("size", SIZES)
@pytest.mark.parametrize(("segments", "rings"), RESOLUTIONS)
def test_mesh_is_closed_outward_and_not_degenerate(size, segments, rings):
    cfg = HeadCfg(size, segments=segments, rings_per_hemisphere=rings)
    v, f = head_mesh(cfg)
    assert v.dtype == np.float64 and v.shape[1] == 3
    assert f.dtype == np.int64 and f.shape[1] == 3
    assert f.min() == 0 and f.max() == len(v) - 1  # every vertex used
    assert len(f) == 2 * len(v) - 4  # Euler: a closed genus-0 triangle mesh
    directed = Counter(map(tuple, _edges(f).tolist()))
    undirected = Counter(tuple(sorted(e)) for e in directed.elements())
    assert set(undirected.values()) == {2}  # watertight: every edge in exactly two faces
    assert set(directed.values()) == {1}  # consistently oriented: each use in opposite order
    assert all((b, a) in directed for a, b in directed)
    tri = v[f]
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    assert area.min() > 1e-9  # m²; no degenerate triangles
    assert mesh_volume(v, f) > 0  # outward normals
    # normals point away from the axis on the sides, down on the base: centroid test per face
    normal = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    centre = tri.mean(axis=1)
    base = np.isclose(centre[:, 2], 0.0)
    assert np.all(normal[base, 2] < 0)
    # the base on z = 0, the crown at the height, the axis on z
    assert v[:, 2].min() == 0.0
    assert v[:, 2].max() == pytest.approx(cfg.height_m, abs=1e-12)
    assert np.abs(v[:, :2].mean(axis=0)).max() < 1e-12
    r = np.hypot(v[:, 0], v[:, 1])
    assert r.max() == pytest.approx(cfg.radius_m, rel=1e-12)


@pytest.mark.parametrize("size", SIZES)
def test_mesh_vertices_lie_on_the_analytic_profile(size):
    cfg = HeadCfg(size)
    v, _ = head_mesh(cfg)
    assert np.array_equal(v[0], [0, 0, 0]) and np.array_equal(v[-1], [0, 0, cfg.height_m])
    v = v[1:-1]  # the poles: centre of the base, crown
    r = np.hypot(v[:, 0], v[:, 1])
    # the cut plane has two rings (cone tip and cut face): compare the others with radius_at
    off_cut = ~np.isclose(v[:, 2], cfg.z_cut_m)
    assert np.allclose(r[off_cut], cfg.radius_at(v[off_cut, 2]), atol=1e-12)
    on_cut = np.sort(np.unique(np.round(r[~off_cut], 12)))
    assert on_cut == pytest.approx([cfg.cone_tip_radius_m, cfg.cut_radius_m], abs=1e-12)


def _ray_radius(v, f, z, theta):
    """Distance from the axis at height z, along direction theta, to the mesh (Möller–Trumbore)."""
    origin = np.array([0.0, 0.0, z])
    direction = np.array([math.cos(theta), math.sin(theta), 0.0])
    tri = v[f]
    e1, e2 = tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]
    p = np.cross(direction, e2)
    det = np.einsum("ij,ij->i", e1, p)
    ok = np.abs(det) > 1e-18
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = origin - tri[:, 0]
    u = np.einsum("ij,ij->i", s, p) * inv
    q = np.cross(s, e1)
    w = (q @ direction) * inv
    t = np.einsum("ij,ij->i", e2, q) * inv
    hit = ok & (u >= 0) & (w >= 0) & (u + w <= 1) & (t > 0)
    assert hit.any(), (z, theta)
    return t[hit].max()


@pytest.mark.parametrize("size", SIZES)
@pytest.mark.parametrize(("segments", "rings"), RESOLUTIONS)
def test_mesh_radius_matches_the_profile_within_the_chord_error(size, segments, rings):
    cfg = HeadCfg(size, segments=segments, rings_per_hemisphere=rings)
    v, f = head_mesh(cfg)
    big_r = cfg.radius_m
    sagitta = big_r * (1 - math.cos(0.25 * math.pi / rings))  # arc vs chord, along the profile
    around = 1 - math.cos(math.pi / segments)  # circle vs chord, relative, around the axis
    rng = np.random.default_rng(7)
    boundaries = np.array(list(cfg.section_heights_m().values()))
    zs = rng.uniform(0.0, cfg.height_m, 200)
    zs = zs[np.min(np.abs(zs[:, None] - boundaries[None]), axis=1) > 1e-4]
    zs = np.concatenate([zs, boundaries[:4] + 1e-4, boundaries[1:4] - 1e-4])
    curved = (cfg.z_cut_m, cfg.z_cylinder_bottom_m), (cfg.z_cylinder_top_m, cfg.z_crown_m)
    checked = 0
    for z in zs:
        exact = float(cfg.radius_at(z))
        on_sphere = any(lo < z < hi for lo, hi in curved)
        if on_sphere and exact < 0.3 * big_r:
            continue  # near the crown a horizontal ray meets the surface at a grazing angle
        theta = rng.uniform(0, 2 * math.pi)
        got = _ray_radius(v, f, z, theta)
        # a point within `sagitta` of a circle of radius R, at distance r from the axis, is
        # within sagitta * R / r of it along the horizontal; straight parts (cone, cylinder)
        # have no error along the profile
        along = sagitta * big_r / got if on_sphere else 0.0
        tol = exact * around + along + 1e-12
        # the inscribed mesh is never outside the surface, and inside by at most the chord error
        assert exact - tol <= got <= exact + 1e-12, (z, theta, got, exact, tol)
        checked += 1
    assert checked > 100


def test_radius_at_sections():
    cfg = HeadCfg("bh")
    assert cfg.radius_at(0.0) == pytest.approx(cfg.cone_base_radius_m)
    assert cfg.radius_at(cfg.z_cut_m - 1e-12) == pytest.approx(cfg.cone_tip_radius_m)
    assert cfg.radius_at(cfg.z_cut_m) == pytest.approx(cfg.cut_radius_m)
    mid_cylinder = 0.5 * (cfg.z_cylinder_bottom_m + cfg.z_cylinder_top_m)
    assert cfg.radius_at(mid_cylinder) == pytest.approx(cfg.radius_m)
    assert cfg.radius_at(cfg.z_crown_m) == pytest.approx(0.0, abs=1e-8)
    assert cfg.radius_at(-0.01) == 0.0 and cfg.radius_at(cfg.height_m + 0.01) == 0.0
    assert cfg.radius_at(np.array([0.0, mid_cylinder])).shape == (2,)


def _analytic_volume(cfg):
    d = cfg.diameter_m
    big_r, c = d / 2, 0.020
    r0, r1, h = d / 4, 0.005, d / 2 + 0.030
    frustum = math.pi * h / 3 * (r0**2 + r0 * r1 + r1**2)
    zone = math.pi * (big_r**2 * c - c**3 / 3)  # top 20 mm of the lower hemisphere
    cylinder = math.pi * big_r**2 * 0.015
    hemisphere = 2 / 3 * math.pi * big_r**3
    return frustum + zone + cylinder + hemisphere


@pytest.mark.parametrize("size", SIZES)
def test_mesh_volume_approaches_the_analytic_volume(size):
    cfg = HeadCfg(size)
    exact = _analytic_volume(cfg)
    assert cfg.volume_m3 == pytest.approx(exact, rel=1e-12)
    coarse = HeadCfg(size, segments=16, rings_per_hemisphere=4)
    fine = HeadCfg(size, segments=256, rings_per_hemisphere=64)
    errors = [abs(mesh_volume(*head_mesh(c)) / exact - 1) for c in (coarse, cfg, fine)]
    assert errors[1] < 0.02  # the default resolution
    assert errors[0] > errors[1] > errors[2]  # converges
    assert errors[2] < 2e-4
    assert mesh_volume(*head_mesh(cfg)) < exact  # inscribed


def test_stl_round_trip(tmp_path):
    cfg = HeadCfg("sh", segments=32, rings_per_hemisphere=8)
    v, f = head_mesh(cfg)
    path = write_stl(tmp_path / "sub" / "head.stl", v, f, "clothlab test head")
    assert path == tmp_path / "sub" / "head.stl"
    assert path.stat().st_size == 84 + 50 * len(f)
    assert not [p for p in path.parent.iterdir() if p.name != "head.stl"]  # no temporaries
    mesh = read_stl(path)
    assert mesh.name == "clothlab test head"
    assert mesh.vertices.shape == v.shape and mesh.faces.shape == f.shape
    assert np.allclose(mesh.vertices[mesh.faces], v[f], atol=1e-7)  # float32 in the file
    assert np.array_equal(mesh.vertices[mesh.faces], v[f].astype(np.float32).astype(np.float64))
    tri = v[f]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    assert np.allclose(mesh.normals, n / np.linalg.norm(n, axis=1, keepdims=True), atol=1e-6)
    assert mesh_volume(mesh.vertices, mesh.faces) == pytest.approx(mesh_volume(v, f), rel=1e-5)


def test_stl_refuses_bad_names_and_files(tmp_path):
    v, f = head_mesh(HeadCfg(segments=8, rings_per_hemisphere=2))
    for name, message in [("solid head", "solid"), ("x" * 81, "80"), ("tête", "ASCII")]:
        with pytest.raises(ConfigError, match=message):
            write_stl(tmp_path / "bad.stl", v, f, name)
    with pytest.raises(ConfigError, match="index"):
        write_stl(tmp_path / "bad.stl", v, f + 1, "off by one")
    assert not list(tmp_path.iterdir())
    (tmp_path / "short.stl").write_bytes(b"\0" * 84 + b"\1")
    with pytest.raises(ClothlabError, match="not a binary STL"):
        read_stl(tmp_path / "short.stl")


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"size": "xl"}, "unknown head size 'xl'; choose one of: bh, sh"),
        ({"size": "small"}, "choose one of: bh, sh"),
        ({"neck_length_m": 0.1}, r"L_n must lie in \[0.2, 0.8\] m"),
        ({"neck_length_m": 396.0}, r"L_n must lie in \[0.2, 0.8\] m"),
        ({"neck_length_m": float("nan")}, "finite"),
        ({"cylinder_height_m": 0.0}, "cylinder height must be > 0"),
        ({"lower_cut_m": -0.01}, "lower cut must be > 0"),
        ({"lower_cut_m": 0.05}, "smaller than the head radius"),
        ({"cone_tip_radius_m": 0.045}, "smaller than the radius of the cut face"),
        ({"cone_extra_height_m": -0.1}, "cone extra height must be >= 0"),
        ({"segments": 4}, r"segments must lie in \[8, "),
        ({"segments": 64.0}, "segments must be an integer"),
        ({"rings_per_hemisphere": 1}, r"rings_per_hemisphere must lie in \[2, "),
    ],
)
def test_bad_configs_are_refused(kwargs, message):
    with pytest.raises(ConfigError, match=message):
        HeadCfg(**kwargs)


def test_config_is_frozen():
    cfg = HeadCfg()
    with pytest.raises(AttributeError):
        cfg.size = "bh"  # type: ignore[misc]

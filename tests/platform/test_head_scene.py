"""The dressing head in the cloth world: distance field, collider, force on it, clearance."""

from __future__ import annotations

import numpy as np
import pytest

from clothlab.errors import ConfigError
from clothlab.platform.head import HeadCfg
from clothlab.platform.head_scene import (
    HEAD_BGR,
    HeadPlacementCfg,
    head_contacts,
    head_distance,
    hidden_faces,
    top_view_with_head,
)

TABLE_Z = 0.73


@pytest.mark.parametrize("size", ["sh", "bh"])
def test_the_distance_field_is_the_heads_surface(size):
    place = HeadPlacementCfg(HeadCfg(size, 0.4175))
    h, o = place.head, place.frame(TABLE_Z)
    assert place.planes(TABLE_Z)["crown"] == pytest.approx(TABLE_Z + place.crown_height_m)
    # on the surface of the top part (above the cut plane) the distance is 0, with outward normals
    for z in np.linspace(h.z_cut_m + 1e-3, h.z_crown_m - 1e-3, 25):
        r = float(h.radius_at(z))
        for a in (0.0, 1.0, 2.5):
            p = o + np.array([r * np.cos(a), r * np.sin(a), z])
            d, n = head_distance(place, TABLE_Z, p[None])
            assert abs(d[0]) < 1e-6
            assert n[0] @ (p - o - [0, 0, z]) >= -1e-9
    d, _ = head_distance(place, TABLE_Z, (o + np.array([0, 0, h.z_crown_m + 0.01]))[None])
    assert d[0] == pytest.approx(0.01)
    d, _ = head_distance(place, TABLE_Z, (o + np.array([0, 0, h.z_cylinder_top_m]))[None])
    assert d[0] == pytest.approx(-h.radius_m)  # inside


def test_the_podium_makes_up_the_height_and_refuses_nonsense():
    small, big = HeadPlacementCfg(HeadCfg("sh", 0.4)), HeadPlacementCfg(HeadCfg("bh", 0.4))
    assert small.podium_height_m > big.podium_height_m > 0
    assert small.planes(TABLE_Z)["crown"] == pytest.approx(big.planes(TABLE_Z)["crown"])
    with pytest.raises(ConfigError, match="raise crown_height_m"):
        HeadPlacementCfg(HeadCfg("bh", 0.4), crown_height_m=0.1)
    with pytest.raises(ConfigError, match="narrower than the head"):
        HeadPlacementCfg(HeadCfg("sh", 0.4), podium_half_size_m=0.06)


def test_cloth_under_the_head_is_hidden_from_the_top_camera():
    place = HeadPlacementCfg(HeadCfg("sh", 0.4))
    o, crown = place.frame(TABLE_Z), place.planes(TABLE_Z)["crown"]
    tri = np.array([[0, 1, 2]])
    small = np.array([[0.0, 0.0, 0.0], [0.01, 0.0, 0.0], [0.0, 0.01, 0.0]])
    above = small + np.array([o[0], o[1], crown + 0.01])
    below = small + np.array([o[0], o[1], crown - 0.05])
    beside = small + np.array([o[0] + 0.2, o[1], crown - 0.05])
    assert hidden_faces(place, TABLE_Z, below, tri).tolist() == [True]
    assert hidden_faces(place, TABLE_Z, above, tri).tolist() == [False]
    assert hidden_faces(place, TABLE_Z, beside, tri).tolist() == [False]
    assert np.argmax(HEAD_BGR) != 0  # not blue-dominant: the cloth's segmentation ignores it


def test_the_camera_sees_the_head_where_no_cloth_lies_on_it():
    """A sheet over one half of the head shows there; one under the crown is hidden by it."""
    from clothlab.platform.table import TableCfg
    from clothlab.protocols.baselines.vision import cloth_mask, head_mask

    place, table = HeadPlacementCfg(HeadCfg("sh", 0.4)), TableCfg(height_m=TABLE_Z)
    o, crown, r = place.frame(TABLE_Z), place.planes(TABLE_Z)["crown"], place.head.radius_m

    def square(x0, x1, z):  # two triangles spanning x0..x1, ±2r in y, at height z
        p = np.array([[x0, -2 * r, z], [x1, -2 * r, z], [x1, 2 * r, z], [x0, 2 * r, z]])
        return p + np.array([o[0], o[1], 0.0]), np.array([[0, 1, 2], [0, 2, 3]])

    def pixels(pos, tri):
        image, view = top_view_with_head(pos, tri, table, place)
        mpp, (x0, y0) = view.metres_per_pixel, view.origin_xy
        col = lambda x: int((o[0] + x - x0) / mpp)  # noqa: E731
        row = int((y0 - o[1]) / mpp)
        return image, [(cloth_mask(image)[row, col(x)], head_mask(image)[row, col(x)])
                       for x in (-0.5 * r, 0.5 * r)]  # fmt: skip

    _, (left, right) = pixels(*square(-2 * r, 0.0, crown + 0.01))  # on top of the left half
    assert left == (True, False) and right == (False, True)
    _, (left, right) = pixels(*square(-2 * r, 2 * r, crown - 0.05))  # hanging under it
    assert left == right == (False, True)
    plain, _ = top_view_with_head(*square(-2 * r, 2 * r, crown - 0.05), table, None)
    assert not head_mask(plain).any() and cloth_mask(plain).any()


def test_the_head_reads_the_weight_of_cloth_draped_over_it():
    """Physical truth: a square draped over the big head, clear of the table, rests on it alone.

    The head's reaction from the equilibrium solve (unilateral sticking contacts) must carry the
    cloth's weight, vertical, to the solve's certified balance.
    """
    from clothlab.cloth.mesh import rectangle_mesh
    from clothlab.cloth.objects import custom_object
    from clothlab.platform.equilibrium import EquilibriumCfg, EquilibriumSolver
    from clothlab.platform.scene import SceneCfg
    from clothlab.platform.world import ClothWorld

    place = HeadPlacementCfg(HeadCfg("bh", 0.40), xy_m=(0.0, 0.0), crown_height_m=0.38)
    scene = SceneCfg(cloth=custom_object(0.24, 0.24), head=place)
    mesh = rectangle_mesh(0.24, 0.24, 8)
    crown = place.planes(scene.table.height_m)["crown"]
    w = ClothWorld(scene, mesh, np.c_[mesh.rest_uv, np.full(mesh.vertex_count, crown + 0.01)])
    w.step_frames(1000)
    assert w.positions()[:, 2].min() > scene.table.height_m + 0.1  # clear of the table
    reach = 1.5 * scene.resolved_material.thickness_m
    idx, normals = head_contacts(place, scene.table.height_m, w.positions(), reach)
    assert idx.size > 10
    eq = EquilibriumSolver(w, EquilibriumCfg(iterations=200)).solve(
        {}, contacts={"head": (idx, normals)}
    )
    weight = w.cloth_mass_kg * scene.gravity_m_s2
    assert eq.converged
    on_head = -eq.forces_N["head"]  # the cloth's force on the head
    assert on_head[2] == pytest.approx(-weight, rel=0.02)
    assert np.linalg.norm(on_head[:2]) < 0.02 * weight


def test_robot_head_clearance_sees_a_hand_in_the_head():
    from clothlab.platform.head_scene import head_obstacles, robot_head_clearance
    from clothlab.robots.ik import IKSolver
    from clothlab.robots.mjcf import build_team_model, get_team
    from clothlab.robots.motion import leaning_down_pose

    place = HeadPlacementCfg(HeadCfg("sh", 0.4175))
    team = get_team("panda-pair-dressing").with_obstacles(*head_obstacles(place, TABLE_Z))
    model = build_team_model(team)
    ik = IKSolver(model)
    far, _ = robot_head_clearance(model, model.home_qpos())
    assert far > 0.0
    crown = place.planes(TABLE_Z)["crown"]
    x, y = place.xy_m
    into = {"left": leaning_down_pose((x, y, crown - 0.02), (1.0, 0.0, 0.0), 0.0)}
    q = ik.solve(into, q0=model.home_qpos()).q
    near, who = robot_head_clearance(model, q)
    assert near < 0.0 and who == "left"

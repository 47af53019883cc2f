"""The pinch grasp: what it captures, its friction bound, and when a real load makes it slip."""

import numpy as np
import pytest

from clothlab.cloth.objects import get_object
from clothlab.cloth.settle import settle
from clothlab.cloth.start import StartCfg
from clothlab.errors import ConfigError
from clothlab.platform.equilibrium import EquilibriumSolver
from clothlab.platform.grasp import GraspCfg, captured, in_plane, slip_bound_n, slips
from clothlab.platform.scene import SceneCfg
from clothlab.robots.registry import get_robot

TOOL_DOWN = np.diag([1.0, -1.0, -1.0])  # tool z pointing down, fingers closing along world y


def test_capture_box_is_the_space_between_the_pads():
    cfg = GraspCfg()
    p = np.array([0.1, 0.2, 0.8])
    pts = p + np.array(
        [[0, 0, 0], [0.01, 0.011, 0.011], [0.02, 0, 0], [0, 0.02, 0], [0, 0, 0.02], [0, 0, -0.011]]
    )
    assert captured(pts, p, TOOL_DOWN, cfg).tolist() == [0, 1, 5]


def test_bound_is_two_pads_times_friction_times_grip_force():
    gripper = get_robot("panda").gripper
    assert slip_bound_n(gripper, 20.0) == pytest.approx(2 * gripper.pad_friction * 20.0)
    with pytest.raises(ConfigError, match="grip force"):
        slip_bound_n(gripper, gripper.grip_force_max_n + 1)


def test_only_the_in_plane_part_counts():
    # tool y is the pad normal: a push along it is carried by the pads, not by friction
    assert in_plane(np.array([0.0, 5.0, 0.0]), TOOL_DOWN) == pytest.approx(0.0)
    assert in_plane(np.array([3.0, 0.0, 4.0]), TOOL_DOWN) == pytest.approx(5.0)


@pytest.fixture(scope="module")
def corner_loads():
    """Converged hold forces of a towel hung by two corners (each carries half its weight)."""
    r = settle(
        SceneCfg(cloth=get_object("towel-small")), "pg2", start_cfg=StartCfg(hold_spread=1.0)
    )
    eq = EquilibriumSolver(r.world).solve({"a": [r.held[0]], "b": [r.held[1]]})
    assert eq.converged
    return eq.forces_N["a"], r.world.cloth_mass_kg * 9.81


def test_a_pinch_weaker_than_its_load_slips_and_a_stronger_one_holds(corner_loads):
    load, weight = corner_loads
    gripper = get_robot("panda").gripper
    share = in_plane(load, TOOL_DOWN)  # ≈ half the weight, plus the edge tension
    assert share == pytest.approx(np.hypot(0.5 * weight, load[0]), rel=0.02)
    grip_holds = 1.05 * share / (2 * gripper.pad_friction)
    grip_slips = 0.95 * share / (2 * gripper.pad_friction)
    assert not slips(load, TOOL_DOWN, slip_bound_n(gripper, grip_holds))
    assert slips(load, TOOL_DOWN, slip_bound_n(gripper, grip_slips))


def test_pads_between_vertices_pinch_the_triangle_they_close_on():
    from clothlab.cloth.mesh import rectangle_mesh
    from clothlab.platform.grasp import captured_surface, closest_points_on_triangles

    mesh = rectangle_mesh(1.0, 0.5, 10)  # 10 cm cells: wider than the 2.4 cm pads
    q = np.c_[mesh.rest_uv, np.zeros(mesh.vertex_count)]
    down = np.diag([1.0, -1.0, -1.0])  # tool z down onto the cloth, pads closing across y
    tool = np.array([0.037, 0.021, 0.005])  # between vertices, 5 mm above the surface
    cfg = GraspCfg()
    assert captured(q, tool, down, cfg).size == 0
    tri = captured_surface(q, mesh.faces, tool, down, cfg)
    assert tri.size == 3  # the triangle under the pads, whose corners are its vertices
    a, b, c = q[tri]
    lam = np.linalg.lstsq(np.c_[a[:2] - c[:2], b[:2] - c[:2]], tool[:2] - c[:2], rcond=None)[0]
    assert (lam >= -1e-9).all() and lam.sum() <= 1 + 1e-9
    high = tool + np.array([0.0, 0.0, 0.05])  # 5.5 cm above the cloth: beyond the pads
    assert captured_surface(q, mesh.faces, high, down, cfg).size == 0
    off = tool + np.array([2.0, 0.0, 0.0])  # beyond the cloth
    assert captured_surface(q, mesh.faces, off, down, cfg).size == 0
    # the closest point of a triangle: inside it, on an edge, at a corner
    t = np.array([[[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]])
    for p, want in (((0.2, 0.2, 0.3), (0.2, 0.2, 0.0)), ((0.5, -1.0, 0.0), (0.5, 0.0, 0.0)),
                    ((2.0, -1.0, 1.0), (1.0, 0.0, 0.0))):  # fmt: skip
        np.testing.assert_allclose(closest_points_on_triangles(np.array(p), t)[0], want)


def test_a_patch_pinch_holds_a_caught_vertexs_one_ring():
    """``GraspCfg.patch``: one or two caught vertices gain the one-ring of the one nearest the
    tool; none, or three and more, stay as they are."""
    from clothlab.cloth.mesh import rectangle_mesh
    from clothlab.platform.grasp import pinch_patch

    mesh = rectangle_mesh(0.5, 0.5, 5)
    q = np.c_[mesh.rest_uv, np.zeros(mesh.vertex_count)]
    v = int(np.argmin(np.linalg.norm(q - [0.2, 0.2, 0.0], axis=1)))  # an inner vertex
    ring = np.unique(mesh.faces[(mesh.faces == v).any(axis=1)])
    assert v in ring and ring.size >= 5
    np.testing.assert_array_equal(pinch_patch(np.array([v]), q, mesh.faces, q[v]), ring)
    other = int(ring[ring != v][0])  # two caught: the ring of the one nearer the tool
    got = pinch_patch(np.array([other, v]), q, mesh.faces, q[v] + [0.001, 0.0, 0.0])
    np.testing.assert_array_equal(got, np.union1d(ring, [other]))
    three = np.array(sorted(ring[:3]))
    np.testing.assert_array_equal(pinch_patch(three, q, mesh.faces, q[v]), three)
    assert pinch_patch(np.zeros(0, dtype=np.int64), q, mesh.faces, q[v]).size == 0


def test_a_patch_never_takes_what_another_hand_holds():
    """The vertex nearest the pads held by the other hand: the patch grows round the one this
    hand caught, and never takes the other hand's vertices."""
    from types import SimpleNamespace

    from clothlab.cloth.mesh import rectangle_mesh
    from clothlab.platform.hands import Hand

    mesh = rectangle_mesh(0.5, 0.5, 5)
    q = np.c_[mesh.rest_uv, np.zeros(mesh.vertex_count)]
    a = int(np.argmin(np.linalg.norm(q - [0.2, 0.2, 0.0], axis=1)))
    b = int(np.argmin(np.linalg.norm(q - [0.3, 0.2, 0.0], axis=1)))  # a's neighbour, 10 cm on
    anchored = {"grasp:right": np.array([a])}
    world = SimpleNamespace(
        mesh=mesh, positions=lambda: q,
        anchors=SimpleNamespace(groups=list(anchored), vertices=lambda n: anchored[n]),
        anchor=lambda name, v: anchored.__setitem__(name, np.asarray(v)),
    )  # fmt: skip
    hand = object.__new__(Hand)  # the capture alone, without a robot
    hand.world, hand.prefix, hand.vertices = world, "left", np.zeros(0, dtype=np.int64)
    hand.cfg = GraspCfg(pad_half_width_m=0.11, pad_half_length_m=0.05, capture_half_gap_m=0.01,
                        patch=True)  # fmt: skip
    hand.spec = SimpleNamespace(gripper=SimpleNamespace(opening_max_m=0.08))
    down = np.diag([1.0, -1.0, -1.0])  # pads close across y, a 22 cm wide box along x
    hand.tool_pose = lambda: (q[a] + [0.04, 0.0, 0.0], down)  # nearer a than b
    assert hand._capture() > 0
    held = set(anchored["grasp:left"].tolist())
    ring_b = set(np.unique(mesh.faces[(mesh.faces == b).any(axis=1)]).tolist())
    assert a not in held and held == ring_b - {a}


@pytest.mark.parametrize("patch", [False, True])
def test_the_trials_pinch_reaches_every_hand(patch):
    """``TrialSetupCfg.patch_pinch`` reaches every hand, on its robot's pads: the pg2 corners
    held by one vertex each without it, by the corner's one-ring with it."""
    from clothlab.cloth.resolution import get_resolution
    from clothlab.protocols.setup import TrialSetupCfg, build_trial

    scene = SceneCfg(cloth=get_object("towel-small"), resolution=get_resolution("coarse"),
                     team="panda-pair-wide")  # fmt: skip
    setup = TrialSetupCfg(patch_pinch=patch)
    ep, grasped = build_trial(scene, "pg2", 0, np.random.default_rng(0), setup)
    faces = ep.world.mesh.faces
    for member, corner in grasped.items():
        v = ep.world.mesh.vertex(corner)
        held = ep.hands[member].vertices
        cfg = ep.hands[member].cfg
        assert cfg.patch is patch and v in held
        assert cfg.pad_half_width_m == GraspCfg().pad_half_width_m  # the Panda's own pads
        if patch:
            np.testing.assert_array_equal(np.sort(held), np.unique(faces[(faces == v).any(1)]))
        else:
            np.testing.assert_array_equal(held, [v])  # the corner alone


@pytest.mark.parametrize("turns", [False, True])
def test_a_patch_follows_the_hands_position_and_turns_only_if_told(turns):
    """``patch_turns`` off (the default): a patch moves with the tool centre point and keeps the
    orientation it was caught in; on, it turns with the hand as a point pinch does."""
    from types import SimpleNamespace

    from clothlab.cloth.mesh import rectangle_mesh
    from clothlab.platform.hands import Hand

    mesh = rectangle_mesh(0.5, 0.5, 5)
    q = np.c_[mesh.rest_uv, np.zeros(mesh.vertex_count)]
    a = int(np.argmin(np.linalg.norm(q - [0.2, 0.2, 0.0], axis=1)))
    anchored, moved = {}, {}
    world = SimpleNamespace(
        mesh=mesh, positions=lambda: q,
        anchors=SimpleNamespace(groups=[], vertices=lambda n: anchored[n]),
        anchor=lambda name, v: anchored.__setitem__(name, np.asarray(v)),
        move_anchor=lambda name, x: moved.__setitem__(name, np.asarray(x)),
    )  # fmt: skip
    hand = object.__new__(Hand)
    hand.world, hand.prefix, hand.vertices = world, "left", np.zeros(0, dtype=np.int64)
    hand.cfg = GraspCfg(patch=True, patch_turns=turns)
    hand.spec = SimpleNamespace(gripper=SimpleNamespace(opening_max_m=0.08))
    hand.closed = True
    down = np.diag([1.0, -1.0, -1.0])
    hand.tool_pose = lambda: (q[a] + [0.0, 0.0, 0.005], down)
    assert hand._capture() > 1  # a vertex and its ring
    offsets = q[hand.vertices] - hand.tool_pose()[0]
    c, s_ = np.cos(0.5), np.sin(0.5)
    turned = np.array([[c, -s_, 0.0], [s_, c, 0.0], [0.0, 0.0, 1.0]]) @ down  # 0.5 rad about z
    new_p = q[a] + [0.1, 0.0, 0.2]
    hand.tool_pose = lambda: (new_p, turned)
    hand.follow()
    rotation = turned @ down.T if turns else np.eye(3)
    np.testing.assert_allclose(moved["grasp:left"], new_p + offsets @ rotation.T, atol=1e-12)

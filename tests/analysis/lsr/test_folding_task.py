"""The folding task's states, actions, geometry reading, camera mapping and pictures."""

import numpy as np
import pytest

from clothlab.analysis.lsr.folding import (
    CORNERS,
    FoldAction,
    FoldTaskCfg,
    all_fold_states,
    apply_fold,
    corner_vertices,
    format_fold_state,
    legal_fold_actions,
    parse_fold_state,
    read_state,
)
from clothlab.analysis.lsr.folding_pairs import action_pixels
from clothlab.analysis.lsr.folding_render import (
    FoldRenderCfg,
    pixel_to_xy,
    render_fold,
    xy_to_pixel,
)
from clothlab.analysis.lsr.jobs_fold import ideal_area_ratio, read_action
from clothlab.cloth.folding import fold_over_line
from clothlab.cloth.measure.topview import visible_area_m2
from clothlab.cloth.mesh import rectangle_mesh
from clothlab.errors import ConfigError

CFG = FoldTaskCfg()
MESH = rectangle_mesh(CFG.side_m, CFG.side_m, CFG.cells)
FLAT = np.c_[MESH.rest_uv, np.full(MESH.vertex_count, 0.75)]


def ideal(state) -> np.ndarray:
    """The towel with ``state``'s corner flaps mirrored over their fold lines, 4 mm up."""
    p = FLAT.copy()
    for c in CORNERS:
        if c in state:
            home, target = CFG.home_xy(c), CFG.target_xy(c)
            n = home / np.linalg.norm(home)
            d = (p[:, :2] - 0.5 * (home + target)) @ n
            flap = d > 1e-9
            p[flap, :2] -= 2.0 * d[flap, None] * n
            p[flap, 2] += 0.004
    return p


def test_the_analytic_helper_and_the_mirror_agree_on_one_fold():
    home, target = CFG.home_xy("TL"), CFG.target_xy("TL")
    rolled = fold_over_line(FLAT, 0.5 * (home + target), home / np.linalg.norm(home), 0.004)
    k = corner_vertices(MESH)["TL"]
    assert np.allclose(rolled[k, :2], ideal(frozenset({"TL"}))[k, :2], atol=0.01)


def test_sixteen_states_round_trip_their_text():
    states = all_fold_states()
    assert len(states) == 16 == len(set(states)) and states[0] == frozenset()
    for s in states:
        assert parse_fold_state(format_fold_state(s)) == s
    assert format_fold_state(frozenset({"BR", "TL"})) == "TL+BR"
    assert parse_fold_state(" bl+tr ") == frozenset({"BL", "TR"})
    assert format_fold_state(None) == "?"


@pytest.mark.parametrize("text", ["", "TL+TL", "XX", "TL+", "flat+TL", "TL,BR"])
def test_bad_state_text_is_refused(text):
    with pytest.raises(ConfigError, match="a folding state is"):
        parse_fold_state(text)


def test_actions_fold_and_unfold_every_corner():
    s = frozenset({"TR"})
    acts = legal_fold_actions(s)
    assert [str(a) for a in acts] == ["fold TL", "unfold TR", "fold BR", "fold BL"]
    assert apply_fold(s, FoldAction("fold", "BL")) == {"TR", "BL"}
    assert apply_fold(s, FoldAction("unfold", "TR")) == frozenset()
    assert FoldAction("unfold", "TR").top_layer and not FoldAction("fold", "TR").top_layer
    with pytest.raises(ConfigError, match="not legal"):
        apply_fold(s, FoldAction("fold", "TR"))


def test_cfg_refuses_odd_cells_and_a_small_view():
    with pytest.raises(ConfigError, match="even"):
        FoldTaskCfg(cells=9)
    with pytest.raises(ConfigError, match="larger than the towel"):
        FoldTaskCfg(view_side_m=0.3)


@pytest.mark.parametrize("state", ["flat", "TL", "TR+BL", "TL+TR+BR+BL"])
def test_read_state_of_ideal_folds(state):
    s = parse_fold_state(state)
    assert read_state(ideal(s), corner_vertices(MESH), CFG) == s


def test_a_corner_half_way_is_undefined():
    p = FLAT.copy()
    k = corner_vertices(MESH)["BR"]
    p[k, :2] = 0.5 * (CFG.home_xy("BR") + CFG.target_xy("BR"))
    assert read_state(p, corner_vertices(MESH), CFG) is None


def test_ideal_area_ratio_matches_the_measured_top_view():
    for before, action in [("flat", FoldAction("fold", "TL")),
                           ("TL+BR", FoldAction("fold", "TR")),
                           ("TL+BR", FoldAction("unfold", "BR"))]:  # fmt: skip
        s = parse_fold_state(before)
        a_i = visible_area_m2(ideal(s), MESH.faces)
        a_f = visible_area_m2(ideal(apply_fold(s, action)), MESH.faces)
        assert a_f / a_i == pytest.approx(ideal_area_ratio(s, action, CFG), rel=0.02)


def test_pixels_and_table_points_are_inverse():
    xy = np.array([[0.0, 0.0], [-0.2, 0.2], [0.13, -0.07]])
    rc = xy_to_pixel(xy, CFG.view_side_m)
    assert np.allclose(pixel_to_xy(rc, CFG.view_side_m), xy)
    # the view's top left corner is pixel (0, 0)'s outer corner; rows grow down, cols right
    assert np.allclose(xy_to_pixel([-0.21, 0.21], CFG.view_side_m), [-0.5, -0.5])
    r, c = xy_to_pixel(CFG.home_xy("BR"), CFG.view_side_m)
    assert r > 128 and c > 128


def test_action_pixels_follow_the_picture_transform_and_read_back():
    pick, release = CFG.home_xy("TR"), CFG.target_xy("TR")
    u = action_pixels(pick, release, 0, (np.eye(2), np.zeros(2)), CFG.view_side_m)
    assert read_action(np.array(u, float), CFG) == FoldAction("fold", "TR")
    rot = np.array([[0.0, -1.0], [1.0, 0.0]])  # 90° turns TR's home to TL's
    v = action_pixels(pick, release, 0, (rot, np.zeros(2)), CFG.view_side_m)
    assert read_action(np.array(v, float), CFG) == FoldAction("fold", "TL")
    back = action_pixels(release, pick, 1, (np.eye(2), np.zeros(2)), CFG.view_side_m)
    assert read_action(np.array(back, float), CFG) == FoldAction("unfold", "TR")
    wrong_h = np.array([*back[:4], 0], float)
    assert read_action(wrong_h, CFG) is None


def test_render_shows_the_back_of_a_folded_flap():
    cfg = FoldRenderCfg(image_size=64)
    flat, _ = render_fold(FLAT, MESH.faces, CFG.view_side_m, cfg)
    folded, _ = render_fold(ideal(frozenset({"TL"})), MESH.faces, CFG.view_side_m, cfg)
    assert flat.shape == (64, 64, 3) and flat.dtype == np.uint8

    def back(img):  # yellow-ish: red and green high, blue low
        return (img[..., 0] > 180) & (img[..., 1] > 150) & (img[..., 2] < 120)

    assert back(flat).sum() == 0 and back(folded).sum() > 40
    ys, xs = np.nonzero(back(folded))
    assert ys.mean() < 32 and xs.mean() < 32  # the TL flap is in the top left quarter


def test_render_noise_is_seeded_and_returned():
    cfg = FoldRenderCfg(image_size=32)
    a, (ra, ta) = render_fold(FLAT, MESH.faces, CFG.view_side_m, cfg, np.random.default_rng(4))
    b, (rb, tb) = render_fold(FLAT, MESH.faces, CFG.view_side_m, cfg, np.random.default_rng(4))
    c, _ = render_fold(FLAT, MESH.faces, CFG.view_side_m, cfg, np.random.default_rng(5))
    assert np.array_equal(a, b) and np.allclose(ra, rb) and np.allclose(ta, tb)
    assert not np.array_equal(a, c)
    assert np.abs(ta).max() <= cfg.shift_m and np.allclose(ra @ ra.T, np.eye(2))


def test_a_rendered_flap_sits_where_the_returned_transform_puts_it():
    cfg = FoldRenderCfg(image_size=256, gain=0.0)
    rng = np.random.default_rng(11)
    img, (rot, shift) = render_fold(ideal(frozenset({"BR"})), MESH.faces, CFG.view_side_m, cfg, rng)
    yellow = (img[..., 0] > 150) & (img[..., 1] > 120) & (img[..., 2] < 120)
    ys, xs = np.nonzero(yellow)
    # the BR flap is the triangle (target, two edge points): its centroid, moved like the cloth
    home, target = CFG.home_xy("BR"), CFG.target_xy("BR")
    edge = 0.5 * CFG.fold_fraction * CFG.side_m
    tri = np.array([target, home + np.array([-edge, 0.0]), home + np.array([0.0, edge])])
    centre = xy_to_pixel(tri.mean(axis=0) @ rot.T + shift, CFG.view_side_m)
    assert np.allclose([ys.mean(), xs.mean()], centre, atol=1.5)

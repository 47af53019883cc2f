import numpy as np
import pytest

from clothlab.analysis.lsr.stacking import (
    action_between,
    all_states,
    apply,
    grid_to_state,
    inverse_action,
    is_legal,
    is_valid_transition,
    legal_actions,
    state_index,
    state_to_grid,
    transition_count,
)
from clothlab.analysis.lsr.stacking_classify import StateClassifier, classifier_accuracy
from clothlab.analysis.lsr.stacking_pairs import StackPairsCfg, generate_stacking_pairs
from clothlab.analysis.lsr.stacking_render import StackRenderCfg, render_state
from clothlab.errors import ConfigError

S = ((0, 1), (2,), (3,))  # box 1 on box 0 in column 0; boxes 2 and 3 alone on the ground


def test_exactly_288_states_from_12_placements():
    states = all_states()
    assert len(states) == len(set(states)) == 288
    occupancy = {tuple(len(c) for c in s) for s in states}
    assert len(occupancy) == 12 and all(sum(h) == 4 and max(h) <= 3 for h in occupancy)
    assert all(sorted(b for c in s for b in c) == [0, 1, 2, 3] for s in states)
    assert [state_index(s) for s in states] == list(range(288))


@pytest.mark.parametrize(
    "u, legal",
    [
        ((1, 0, 1, 1), True),  # top box of column 0 onto box 2
        ((1, 0, 1, 2), True),  # ... onto box 3
        ((0, 1, 2, 0), True),  # box 2 onto box 1 (third level)
        ((0, 1, 1, 2), True),  # box 2 onto box 3
        ((0, 0, 1, 1), False),  # box 0 has box 1 on top of it
        ((1, 0, 2, 1), False),  # release would float above an empty cell
        ((1, 0, 0, 1), False),  # release into an occupied cell
        ((1, 0, 1, 0), False),  # release where it already is
        ((2, 0, 1, 1), False),  # nothing to pick there
    ],
)
def test_hand_made_moves(u, legal):
    assert is_legal(S, u) is legal
    if legal:
        assert is_valid_transition(S, apply(S, u))
    else:
        with pytest.raises(ConfigError, match="legal actions"):
            apply(S, u)


def test_full_column_refuses_a_fourth_box():
    full = ((0, 1, 2), (3,), ())
    assert (0, 1, 3, 0) not in legal_actions(full)
    assert sorted(legal_actions(full)) == [(0, 1, 0, 2), (2, 0, 0, 2), (2, 0, 1, 1)]


def test_apply_inverse_and_transition_consistency():
    for s in all_states():
        for u in legal_actions(s):
            t = apply(s, u)
            assert t != s and apply(t, inverse_action(u)) == s
            assert action_between(s, t) == u and is_valid_transition(t, s)
    assert transition_count() == 6 * 24 * 3 + 3 * 24 * 4 + 3 * 24 * 6  # (3,1,0), (2,2,0), (2,1,1)
    assert not is_valid_transition(S, S)
    two_moves = apply(apply(S, (1, 0, 1, 1)), (0, 0, 2, 1))
    assert not is_valid_transition(S, two_moves)


def test_grid_round_trip_and_refusals():
    for s in all_states()[::7]:
        assert grid_to_state(state_to_grid(s)) == s
    g = state_to_grid(S)
    assert g[1, 0] == 1 and g[0, 0] == 0 and g[2, 0] == -1
    floating = g.copy()
    floating[0, 2], floating[1, 2] = -1, 3
    with pytest.raises(ConfigError, match="above an empty"):
        grid_to_state(floating)
    with pytest.raises(ConfigError, match="exactly once"):
        state_to_grid(((0, 0), (2,), (3,)))


def test_renders_are_seeded_and_noise_is_the_only_randomness():
    cfg = StackRenderCfg(image_size=64)
    a, b = render_state(S, 7, cfg), render_state(S, 7, cfg)
    assert a.shape == (64, 64, 3) and a.dtype == np.uint8 and np.array_equal(a, b)
    twin = render_state(S, 8, cfg)
    assert not np.array_equal(a, twin)  # a no-action twin
    still = StackRenderCfg(image_size=64, position_noise=0.0)
    assert np.array_equal(render_state(S, 1, still), render_state(S, 2, still))
    hard = StackRenderCfg(image_size=64, variant="hard", position_noise=0.0)
    assert not np.array_equal(render_state(S, 1, hard), render_state(S, 2, hard))  # lighting
    assert render_state(S, 0).shape == (256, 256, 3)


@pytest.mark.parametrize("variant", ["normal", "hard"])
def test_classifier_recovers_states_of_clean_renders(variant):
    states = list(all_states()[::6])  # 48 states
    cfg = StackRenderCfg(variant=variant, image_size=64)
    images = np.stack([render_state(s, 100 + i, cfg) for i, s in enumerate(states)])
    clf = StateClassifier(variant)
    assert classifier_accuracy(clf, images, states) >= 0.99
    swapped = states[1:] + states[:1]
    assert classifier_accuracy(clf, images, swapped) < 0.1


def test_pair_generator_ratio_and_labels():
    cfg = StackPairsCfg(
        n_pairs=40, no_action_fraction=0.25, seed=3, render=StackRenderCfg(image_size=32)
    )
    images, pairs = generate_stacking_pairs(cfg)
    assert images.shape == (80, 32, 32, 3)
    assert sum(p.a == 0 for p in pairs) == 10
    for p in pairs:
        s1, s2 = (grid_to_state(np.array(g).reshape(3, 3)) for g in (p.s1, p.s2))
        assert not np.array_equal(images[p.i1], images[p.i2])
        if p.a:
            assert apply(s1, p.u) == s2
        else:
            assert s1 == s2 and p.u == ()
    again = generate_stacking_pairs(cfg)[0]
    assert np.array_equal(images, again)

import math

import numpy as np
import pytest
from lsr_toy import N_STATES, STATE_EDGES, centres, node_states, sample, toy_pairs

from clothlab.analysis.lsr.evaluation import (
    cluster_scores,
    covered_fraction,
    edge_correctness,
    evaluate_roadmap,
    legal_edges,
    majority_states,
    path_scores,
)
from clothlab.analysis.lsr.roadmap import RoadmapCfg, build_roadmap
from clothlab.errors import ConfigError

DIAMOND = ((0, 1), (0, 2), (1, 3), (2, 3), (3, 4))


def nearest_state(z):
    return int(np.abs(centres() - z).sum(axis=1).argmin())


def build(toy, tau=1.5, **cfg):
    return build_roadmap(toy.z1, toy.z2, toy.action, toy.u, RoadmapCfg(tau=tau, **cfg))


def valid_in(edges):
    return lambda a, b: (a, b) in set(edges)


def test_one_wrong_edge_gives_c_e_of_e_minus_one_over_e():
    toy = toy_pairs()
    rng = np.random.default_rng(5)
    z1 = np.vstack([toy.z1, sample(rng, np.array([2]))])
    z2 = np.vstack([toy.z2, sample(rng, np.array([5]))])
    states = np.concatenate([toy.s1, [2], toy.s2, [5]])
    rm = build_roadmap(z1, z2, np.append(toy.action, 1), None, RoadmapCfg(tau=1.5))
    assert rm.n_edges == len(STATE_EDGES) + 1
    legal = legal_edges(rm, states, valid_in(STATE_EDGES))
    assert sum(not ok for ok in legal) == 1
    assert edge_correctness(rm, states, valid_in(STATE_EDGES)) == pytest.approx(7 / 8)
    # undirected: an edge is legal only if valid both ways -> with a one-way checker none is
    und = build_roadmap(z1, z2, np.append(toy.action, 1), None, RoadmapCfg(tau=1.5, directed=False))
    assert edge_correctness(und, states, valid_in(STATE_EDGES)) == 0.0
    both = STATE_EDGES + tuple((b, a) for a, b in STATE_EDGES)
    assert edge_correctness(und, states, valid_in(both)) == pytest.approx(7 / 8)


def test_majority_state_breaks_ties_by_lowest_member():
    toy = toy_pairs()
    rm = build(toy)
    states = list(toy.states)
    names = node_states(rm, toy.states)
    assert majority_states(rm, states) == [names[v] for v in range(rm.n_nodes)]
    v = 0
    m = rm.members(v)
    relabelled = list(states)
    half = len(m) // 2
    for i in m[:half]:
        relabelled[i] = "x"
    for i in m[half : 2 * half]:
        relabelled[i] = "y"
    for i in m[2 * half :]:
        relabelled[i] = "z"
    # len(m) is even (pairs contribute two points), so "x" and "y" tie and "x" comes first
    assert len(m) % 2 == 0 and majority_states(rm, relabelled)[v] == "x"


def test_cluster_scores_on_perfect_and_merged_roadmaps():
    toy = toy_pairs()
    good = cluster_scores(build(toy), toy.states)
    assert good.homogeneity == pytest.approx(1.0) and good.completeness == pytest.approx(1.0)
    assert good.silhouette > 0.9
    one = cluster_scores(build(toy, tau=10.0), toy.states)
    assert one.homogeneity == pytest.approx(0.0) and one.completeness == pytest.approx(1.0)
    assert math.isnan(one.silhouette)
    split = cluster_scores(build(toy, tau=0.2), toy.states)
    assert split.homogeneity == pytest.approx(1.0) and split.completeness < 1.0


def test_path_scores_hand_computed_on_a_diamond_with_one_bad_route():
    toy = toy_pairs(edges=DIAMOND, n_states=5)
    rm = build(toy)
    valid = valid_in(((0, 1), (0, 2), (1, 3), (3, 4)))  # the roadmap's 2 -> 3 is "wrong"
    hold = centres()[:5] + 0.01
    pairs = [(0, 3), (0, 1), (2, 4), (4, 0)]
    s = path_scores(rm, hold, list(range(5)), valid, nearest_state, pairs=pairs, fallback=0)
    # (0,3): 0-1-3 ok, 0-2-3 bad -> any not all; (0,1): ok; (2,4): 2-3-4 bad; (4,0): no path
    assert s.n_pairs == 4 and s.n_no_path == 1
    assert s.pct_all == pytest.approx(25.0) and s.pct_any == pytest.approx(50.0)
    assert s.pct_trans == pytest.approx(100 * 5 / 7)
    # a misclassified goal makes an otherwise valid path wrong; decode is used for state_of
    calls = []

    def decode(z):
        calls.append(len(z))
        return list(z)

    wrong = path_scores(
        rm, hold, [0, 0, 2, 3, 4], valid, nearest_state, pairs=[(0, 1)], decode=decode
    )
    assert wrong.pct_any == 0.0 and wrong.pct_trans == 100.0 and calls == [1, 1]


def test_random_pairs_on_a_correct_roadmap_score_100():
    toy = toy_pairs()
    rm = build(toy)
    rng = np.random.default_rng(1)
    held_states = np.repeat(np.arange(N_STATES), 5)
    hold = sample(rng, held_states)
    valid = valid_in(STATE_EDGES)
    s = path_scores(rm, hold, held_states.tolist(), valid, nearest_state, n_pairs=200, seed=3)
    assert (s.pct_all, s.pct_any, s.pct_trans, s.n_no_path) == (100.0, 100.0, 100.0, 0)
    again = path_scores(rm, hold, held_states.tolist(), valid, nearest_state, n_pairs=200, seed=3)
    assert again == s
    report = evaluate_roadmap(
        rm, toy.states, hold, held_states, valid, nearest_state, n_pairs=50, z_out=hold + 20.0
    )
    assert (report.n_nodes, report.n_edges, report.edge_correctness) == (6, 7, 1.0)
    assert report.covered_in == 1.0 and report.covered_out == 0.0
    assert report.as_dict()["paths"]["pct_any"] == 100.0


def test_covered_fraction_hand_computed():
    toy = toy_pairs()
    rm = build(toy)
    c = centres()
    z = np.stack([c[0], c[3] + 0.01, c[0] + 5.0, (c[1] + c[2]) / 2])
    assert covered_fraction(rm, z) == 0.5


def test_state_count_must_match_the_roadmap():
    toy = toy_pairs()
    with pytest.raises(ConfigError, match="one true state per roadmap point"):
        edge_correctness(build(toy), toy.s1, valid_in(STATE_EDGES))

import numpy as np
import pytest
from lsr_toy import N_STATES, STATE_EDGES, node_states, toy_pairs

from clothlab.analysis.lsr.partition import LatentPairs, cluster_tree, partition
from clothlab.analysis.lsr.roadmap import LsrError
from clothlab.analysis.lsr.tau import TauSearchCfg, optimise_tau
from clothlab.errors import ConfigError


@pytest.fixture(scope="module")
def pairs():
    toy = toy_pairs()
    return LatentPairs.from_arrays(toy.z1, toy.z2, toy.action, toy.u)


def brute_force(pairs, c_max, grid):
    tree = cluster_tree(pairs)
    best = -1
    for tau in grid:
        p = partition(pairs, tree, tau)
        if p.n_components <= c_max:
            best = max(best, len(p.edges))
    return best


@pytest.mark.parametrize("c_max", [1, 10, 40])
@pytest.mark.parametrize("strategy", ["scan+brent", "brent", "exhaustive"])
def test_result_respects_c_max_and_is_the_best_evaluated(pairs, c_max, strategy):
    res = optimise_tau(pairs, search=TauSearchCfg(c_max=c_max, strategy=strategy))
    assert 0.0 <= res.tau <= 3.0
    assert res.n_components <= c_max
    assert res.roadmap.n_components == res.n_components
    assert res.roadmap.n_edges == res.n_edges and res.roadmap.cfg.tau == res.tau
    feasible = [e for e in res.evaluations if e.feasible]
    assert res.n_edges == max(e.n_edges for e in feasible)
    assert all(e.n_components > c_max for e in res.evaluations if not e.feasible)
    assert all(e.psi == -np.inf for e in res.evaluations if not e.feasible)


@pytest.mark.parametrize("c_max", [1, 10, 40])
def test_exhaustive_is_the_optimum_and_bounds_the_others(pairs, c_max):
    exact = optimise_tau(pairs, search=TauSearchCfg(c_max=c_max, strategy="exhaustive"))
    assert brute_force(pairs, c_max, np.linspace(0, 3, 400)) <= exact.n_edges
    for strategy in ("scan+brent", "brent"):
        res = optimise_tau(pairs, search=TauSearchCfg(c_max=c_max, strategy=strategy))
        assert res.n_edges <= exact.n_edges
    scan = optimise_tau(pairs, search=TauSearchCfg(c_max=c_max))
    scan_only = [e for e in scan.evaluations if e.stage == "scan" and e.feasible]
    assert scan.n_edges >= max(e.n_edges for e in scan_only)


def test_more_components_allowed_means_at_least_as_many_edges(pairs):
    found = [
        optimise_tau(pairs, search=TauSearchCfg(c_max=c, strategy="exhaustive")).n_edges
        for c in (1, 5, 20, 80)
    ]
    assert found == sorted(found) and found[-1] > found[0]


def test_c_max_one_recovers_the_state_graph():
    toy = toy_pairs()
    res = optimise_tau(toy.z1, toy.z2, toy.action, toy.u, search=TauSearchCfg(c_max=1))
    names = node_states(res.roadmap, toy.states)
    assert res.roadmap.n_nodes == N_STATES
    assert {(names[e.source], names[e.target]) for e in res.roadmap.edges} == set(STATE_EDGES)


def test_no_feasible_tau_is_an_actionable_error(pairs):
    with pytest.raises(LsrError, match="widen the interval or raise c_max"):
        optimise_tau(pairs, search=TauSearchCfg(lower=0.0, upper=0.01, c_max=1))


def test_bad_search_settings_are_refused():
    with pytest.raises(ConfigError, match="lower < upper"):
        TauSearchCfg(lower=3.0, upper=1.0)
    with pytest.raises(ConfigError, match="strategy"):
        TauSearchCfg(strategy="grid")
    with pytest.raises(ConfigError, match="c_max"):
        TauSearchCfg(c_max=0)

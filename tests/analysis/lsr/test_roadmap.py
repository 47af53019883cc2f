import numpy as np
import pytest
from lsr_toy import N_STATES, STATE_EDGES, node_states, toy_pairs

from clothlab.analysis.lsr.partition import LatentPairs, cluster_tree, partition, reference_graph
from clothlab.analysis.lsr.roadmap import LatentRoadmap, LsrError, RoadmapCfg, build_roadmap
from clothlab.errors import ConfigError


def build(toy, **cfg):
    return build_roadmap(toy.z1, toy.z2, toy.action, toy.u, RoadmapCfg(**cfg))


def state_edges(roadmap, toy):
    names = node_states(roadmap, toy.states)
    return {(names[e.source], names[e.target]) for e in roadmap.edges}


def test_recovers_the_known_directed_state_graph():
    toy = toy_pairs()
    rm = build(toy, tau=1.5)
    names = node_states(rm, toy.states)
    assert rm.n_nodes == N_STATES
    assert sorted(names.values()) == list(range(N_STATES))
    # every node is pure: all its members have the node's state
    for v, s in names.items():
        assert (toy.states[rm.members(v)] == s).all()
    assert state_edges(rm, toy) == set(STATE_EDGES)
    assert rm.n_edges == len(STATE_EDGES) and rm.n_components == 1
    assert all(e.count == 8 and e.reverse_actions.shape == (0, 2) for e in rm.edges)
    for e in rm.edges:
        assert (e.actions == [names[e.source], names[e.target]]).all()


def test_undirected_roadmap_keeps_actions_per_direction():
    toy = toy_pairs()
    # reverse half the pairs of edge (0, 1): they now run 1 -> 0
    flip = np.flatnonzero((toy.s1 == 0) & (toy.s2 == 1))[:3]
    toy.z1[flip], toy.z2[flip] = toy.z2[flip].copy(), toy.z1[flip].copy()
    rm = build(toy, tau=1.5, directed=False)
    names = node_states(rm, toy.states)
    assert {frozenset((names[e.source], names[e.target])) for e in rm.edges} == {
        frozenset(e) for e in STATE_EDGES
    }
    assert all(e.source < e.target for e in rm.edges)
    v0, v1 = (next(v for v, s in names.items() if s == want) for want in (0, 1))
    e = rm.edge(v0, v1)
    assert e is rm.edge(v1, v0) and e.count == 8
    assert len(e.actions_along(v0, v1)) == 5 and len(e.actions_along(v1, v0)) == 3


@pytest.mark.parametrize("tau", [0.01, 10.0])
def test_wrong_tau_does_not_recover_the_graph(tau):
    toy = toy_pairs()
    rm = build(toy, tau=tau)
    assert rm.n_nodes != N_STATES
    if tau > 1:
        assert rm.n_nodes == 1 and rm.n_edges == 0


def test_epsilon_and_representative_follow_the_definitions():
    from scipy.spatial.distance import pdist

    toy = toy_pairs()
    rm = build(toy, tau=1.5)
    for v in range(rm.n_nodes):
        zc = rm.z[rm.members(v)]
        d = pdist(zc, "cityblock")
        assert rm.epsilons[v] == pytest.approx(d.mean() + d.std())
        # Algorithm 2, line 3.4: the point of the covered region nearest the cluster mean is
        # the mean itself when it is covered (here every cluster is a tight ball around it)
        centre = zc.mean(axis=0)
        dist_to_mean = np.abs(zc - centre).sum(axis=1)
        assert dist_to_mean.min() <= rm.epsilons[v]
        assert np.allclose(rm.node_z[v], centre)
        assert rm.representatives[v] == rm.members(v)[np.argmin(dist_to_mean)]


def test_representative_is_the_nearest_covered_point_to_the_mean():
    from clothlab.analysis.lsr.roadmap import _representative

    # two members 4 apart with ε = 1: the mean (2, 0) is not covered; the nearest covered
    # point lies on the first member's ball, 1 from it towards the mean
    members = np.array([[0.0, 0.0], [4.0, 0.0]])
    assert np.allclose(_representative(members, 1.0, "cityblock"), [1.0, 0.0])
    assert np.allclose(_representative(members, 2.0, "cityblock"), [2.0, 0.0])
    # a single member (ε = 0) is its own representative
    assert np.allclose(_representative(members[1:], 0.0, "cityblock"), [4.0, 0.0])
    # the nodes a hold-out encoding is matched to are measured from those points
    toy = toy_pairs()
    rm = build(toy, tau=1.5)
    for v in range(rm.n_nodes):
        assert rm.covering(rm.node_z[v])[0, v]
        assert rm.nearest_nodes(rm.z[rm.members(v)].mean(axis=0), 1)[0] == v


def test_node_of_and_covered_region():
    toy = toy_pairs()
    rm = build(toy, tau=1.5)
    names = node_states(rm, toy.states)
    for s in range(N_STATES):
        m = rm.node_of(toy.centres[s] + 0.01)
        assert names[m.node] == s and m.covered
    far = rm.node_of(np.full(6, 20.0))
    assert not far.covered
    # half-way between two states: nearest node exists but it is not covered
    assert not rm.node_of((toy.centres[0] + toy.centres[1]) / 2).covered
    assert rm.is_covered(np.stack([toy.centres[2], np.full(6, 20.0)])).tolist() == [True, False]
    pts = np.vstack([toy.z1[:7], toy.centres + 1.0])
    assert np.array_equal(rm.covering(pts, chunk=2), rm.covering(pts))
    assert rm.covering(toy.z1).sum(axis=1).tolist() == [1] * len(toy.z1)  # own node only


def test_pruning_drops_small_clusters_and_weak_edges():
    toy = toy_pairs()
    # one outlier action pair from state 2 to a far point, and a weak extra edge 4 -> 1
    z1 = np.vstack([toy.z1, toy.centres[[2]], toy.centres[[4]]])
    z2 = np.vstack([toy.z2, np.full((1, 6), 9.0), toy.centres[[1]]])
    action = np.append(toy.action, [1, 1])
    u = np.vstack([toy.u, [[2, 9], [4, 1]]])
    full = build_roadmap(z1, z2, action, u, RoadmapCfg(tau=1.5))
    assert full.n_nodes == N_STATES + 1 and full.n_edges == len(STATE_EDGES) + 2
    pruned = build_roadmap(z1, z2, action, u, RoadmapCfg(tau=1.5, min_members=2, min_edge_count=2))
    assert pruned.n_nodes == N_STATES and pruned.n_edges == len(STATE_EDGES)
    assert (pruned.labels == -1).sum() == 1


def test_partition_matches_reference_graph_edges():
    toy = toy_pairs()
    pairs = LatentPairs.from_arrays(toy.z1, toy.z2, toy.action, toy.u)
    ref = reference_graph(pairs)
    assert ref.number_of_nodes() == 2 * len(toy.z1)
    assert ref.number_of_edges() == int(toy.action.sum())
    tree = cluster_tree(pairs)
    for tau in (0.2, 0.5, 1.5):
        part = partition(pairs, tree, tau)
        lab = part.labels
        expect = {(lab[a], lab[b]) for a, b in ref.edges if lab[a] != lab[b]}
        assert {tuple(e) for e in part.edges.tolist()} == expect
        rm = build_roadmap(pairs, cfg=RoadmapCfg(tau=tau), tree=tree)
        assert rm.n_edges == len(expect) and rm.n_components == part.n_components


def test_json_round_trip_is_exact_and_read_only():
    toy = toy_pairs()
    rm = build(toy, tau=1.5, directed=False)
    back = LatentRoadmap.from_json(rm.to_json())
    assert back.cfg == rm.cfg and back.n_edges == rm.n_edges
    assert np.array_equal(back.z, rm.z) and np.array_equal(back.labels, rm.labels)
    assert np.array_equal(back.epsilons, rm.epsilons)
    assert np.array_equal(back.node_z, rm.node_z)
    assert np.array_equal(back.representatives, rm.representatives)
    for a, b in zip(back.edges, rm.edges, strict=True):
        assert (a.source, a.target, a.count) == (b.source, b.target, b.count)
        assert np.array_equal(a.actions, b.actions)
        assert np.array_equal(a.reverse_actions, b.reverse_actions)
    with pytest.raises(ValueError):
        rm.z[0, 0] = 1.0
    with pytest.raises(LsrError):
        LatentRoadmap.from_json('{"format": "other"}')
    # a roadmap written before representative encodings were stored: its member points
    import json

    old = json.loads(rm.to_json())
    del old["node_z"]
    back = LatentRoadmap.from_json(json.dumps(old))
    assert np.array_equal(back.node_z, rm.z[rm.representatives])


def test_bad_input_is_refused():
    toy = toy_pairs()
    with pytest.raises(ConfigError, match="metric"):
        RoadmapCfg(metric="cosine")
    with pytest.raises(ConfigError, match="tau"):
        RoadmapCfg(tau=-1)
    with pytest.raises(ConfigError, match="action"):
        build_roadmap(toy.z1, toy.z2, toy.action * 2)
    with pytest.raises(ConfigError, match="shape"):
        build_roadmap(toy.z1, toy.z2[:-1], toy.action)

import numpy as np
import pytest
from lsr_toy import STATE_EDGES, node_states, sample, toy_pairs

from clothlab.analysis.lsr.planner import path_actions, plan, replan
from clothlab.analysis.lsr.roadmap import LsrError, RoadmapCfg, build_roadmap

DIAMOND = ((0, 1), (0, 2), (1, 3), (2, 3), (3, 4))


def roadmap_of(toy, **cfg):
    rm = build_roadmap(toy.z1, toy.z2, toy.action, toy.u, RoadmapCfg(tau=1.5, **cfg))
    names = node_states(rm, toy.states)
    return rm, names, {s: v for v, s in names.items()}


def test_all_shortest_paths_are_returned_for_two_equal_routes():
    toy = toy_pairs(edges=DIAMOND, n_states=5)
    rm, names, _ = roadmap_of(toy)
    p = plan(rm, toy.centres[0], toy.centres[4])
    assert p.found and p.fallback_rank == (0, 0) and p.n_steps == 3
    got = {tuple(names[v] for v in path) for path in p.paths}
    assert got == {(0, 1, 3, 4), (0, 2, 3, 4)}
    for path, z in zip(p.paths, p.latent, strict=True):
        assert np.array_equal(z, rm.node_z[list(path)])
    decoded = p.decode(lambda z: z.sum(axis=1))
    assert len(decoded) == 2 and decoded[0].shape == (4,)
    # one route only from 1: direction is respected (no 1 -> 0 -> 2 detours)
    assert [tuple(names[v] for v in q) for q in plan(rm, toy.centres[1], toy.centres[4]).paths] == [
        (1, 3, 4)
    ]


def test_directed_roadmap_cannot_go_backwards_but_undirected_can():
    toy = toy_pairs()
    rm, names, _ = roadmap_of(toy)
    p = plan(rm, toy.centres[1], toy.centres[0], fallback=0)
    assert [names[v] for v in p.paths[0]] == [1, 2, 3, 4, 5, 0]
    und, names_u, _ = roadmap_of(toy, directed=False)
    assert [names_u[v] for v in plan(und, toy.centres[1], toy.centres[0]).paths[0]] == [1, 0]


def test_falls_back_to_the_next_nearest_node_when_the_goal_is_unreachable():
    toy = toy_pairs(edges=((0, 1), (1, 2)), n_states=4)  # state 3 has no edges
    rm, names, _ = roadmap_of(toy)
    goal = 0.55 * toy.centres[3] + 0.45 * toy.centres[2]  # nearest: 3, next: 2
    assert names[rm.node_of(goal).node] == 3
    p = plan(rm, toy.centres[0], goal)
    assert p.fallback_rank == (0, 1)
    assert [names[v] for v in p.paths[0]] == [0, 1, 2]
    assert not plan(rm, toy.centres[0], goal, fallback=0).found


def test_same_node_is_a_zero_step_plan():
    toy = toy_pairs()
    rm, _, _ = roadmap_of(toy)
    p = plan(rm, toy.centres[2], toy.centres[2] + 0.01)
    assert p.n_steps == 0 and len(p.paths) == 1
    assert path_actions(rm, p.paths[0]).shape == (0, 2)


def test_actions_from_edges_or_a_proposal():
    toy = toy_pairs()
    rm, _, node = roadmap_of(toy)
    path = [node[0], node[3], node[4]]
    assert path_actions(rm, path).tolist() == [[0, 3], [3, 4]]
    proposed = path_actions(rm, path, propose=lambda a, b: np.full((len(a), 2), 7.0))
    assert proposed.tolist() == [[7, 7], [7, 7]]
    with pytest.raises(LsrError, match="no roadmap edge"):
        path_actions(rm, [node[0], node[2]])
    und, _, node_u = roadmap_of(toy, directed=False)
    with pytest.raises(LsrError, match="propose="):
        path_actions(und, [node_u[1], node_u[0]])


class FlakyToyWorld:
    """The 6-state toy task; an action fails (state unchanged) with probability p_fail."""

    def __init__(self, start, p_fail, seed):
        self.state, self.p_fail = start, p_fail
        self.rng = np.random.default_rng(seed)
        self.failures = 0

    def observe(self):
        return sample(self.rng, np.array([self.state]))[0]

    def act(self, u):
        a, b = round(float(u[0])), round(float(u[1]))
        assert a == self.state and (a, b) in STATE_EDGES, "planner sent an illegal action"
        if self.rng.random() < self.p_fail:
            self.failures += 1
        else:
            self.state = b


def test_replanning_reaches_the_goal_despite_failing_actions():
    toy = toy_pairs()
    rm, names, _ = roadmap_of(toy)
    world = FlakyToyWorld(start=1, p_fail=0.4, seed=3)
    run = replan(rm, toy.centres[0], world.observe, world.act, max_actions=40)
    assert run.reached and run.reason == "goal" and world.state == 0
    assert world.failures > 0
    assert run.n_actions == 5 + world.failures  # five moves 1 -> 2 -> 3 -> 4 -> 5 -> 0
    assert names[run.nodes[0]] == 1 and names[run.nodes[-1]] == 0


def test_replanning_gives_up_after_max_actions():
    toy = toy_pairs()
    rm, _, _ = roadmap_of(toy)
    world = FlakyToyWorld(start=1, p_fail=1.0, seed=0)
    run = replan(rm, toy.centres[0], world.observe, world.act, max_actions=4)
    assert not run.reached and run.reason == "max steps" and run.n_actions == 4

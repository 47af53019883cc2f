"""Why do a stacking roadmap's shortest paths fail? A breakdown of ``lsr eval``'s % any.

Loads a built run (``model.pt``, ``roadmap.json``) and recreates exactly the hold-out set, the
start/goal pairs and the node states (decoded representative, template classifier) that
``clothlab lsr eval`` uses, then explains every start/goal pair that has no correct shortest
path: no path; start or goal node showing the wrong state; or paths that exist with correct ends
but each contains a wrong step — split into *same-state* steps (both nodes show one state: an
over-split state joined to itself) and *far* steps (states more than one legal move apart: a
shortcut). It also compares the plan's length with the true number of moves, and traces the
illegal roadmap edges back to their training pairs (a member clustered into a node of another
majority state, or a training pair whose recorded states are not one move apart).

Usage::

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/lsr_diagnose.py data/lsr-gpu-scaled500b/normal \\
        [--data .gpu/stack64] [--pairs 1000] [--seed 0] [--json OUT.json]
"""

from __future__ import annotations

import argparse
import itertools
import json
from collections import Counter, deque
from pathlib import Path

import numpy as np

from clothlab.analysis.lsr.evaluation import legal_edges, majority_states, path_scores
from clothlab.analysis.lsr.jobs_build import load_built
from clothlab.analysis.lsr.jobs_eval import _grid_state, _holdout, _image_states
from clothlab.analysis.lsr.jobs_run import open_run, torch_threads
from clothlab.analysis.lsr.planner import plan
from clothlab.analysis.lsr.stacking import all_states, apply, is_valid_transition, legal_actions
from clothlab.analysis.lsr.stacking_classify import StateClassifier
from clothlab.analysis.lsr.train import encode


def move_distances() -> dict[tuple, dict[tuple, int]]:
    """True number of moves between every two of the 288 states (BFS on the stacking rules)."""
    out = {}
    for s in all_states():
        dist = {s: 0}
        todo = deque([s])
        while todo:
            a = todo.popleft()
            for u in legal_actions(a):
                b = apply(a, u)
                if b not in dist:
                    dist[b] = dist[a] + 1
                    todo.append(b)
        out[s] = dist
    return out


def pct(n: int, d: int) -> str:
    """``n (x.x %)``."""
    return f"{n} ({100.0 * n / d:.1f} %)" if d else f"{n}"


def main() -> None:
    """Print the breakdown."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run")
    ap.add_argument("--data", default=None)
    ap.add_argument("--pairs", type=int, default=1000)
    ap.add_argument("--holdout-pairs", type=int, default=1250)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", default=None, help="also write the numbers here")
    args = ap.parse_args()

    with torch_threads(1):
        opened = open_run(args.run, data_dir=args.data, device="cpu")
        roadmap, _ = load_built(args.run, device="cpu")
        pairs = opened.data.pairs
        states = [_grid_state(p.s1) for p in pairs] + [_grid_state(p.s2) for p in pairs]
        hold, _ = _holdout(opened, None, args.holdout_pairs, args.seed)
        h_images, h_states = _image_states(hold)
        z_hold = encode(opened.run, h_images)[0]
        classifier = StateClassifier("normal" if "normal" in opened.task else "hard")
        decoder = opened.decoder(roadmap)
        sigma = classifier.predict_many(decoder(roadmap.node_z))
    maj = majority_states(roadmap, states)
    dist = move_distances()
    rec: dict = {"run": args.run, "tau": roadmap.cfg.tau}
    print(
        f"run {args.run}: τ = {roadmap.cfg.tau:.4g}, |V| {roadmap.n_nodes}, |E| {roadmap.n_edges}"
    )

    # --- training data ------------------------------------------------------------------
    n = len(pairs)
    bad_act = sum(
        p.a == 1 and not is_valid_transition(states[i], states[n + i]) for i, p in enumerate(pairs)
    )
    bad_same = sum(p.a == 0 and states[i] != states[n + i] for i, p in enumerate(pairs))
    n_act = int(sum(p.a for p in pairs))
    print(
        f"\n[data] {n} pairs, {n_act} action pairs; action pairs not one legal move: {bad_act}; "
        f"no-action pairs with two states: {bad_same}; states seen: {len(set(states))}/288"
    )

    # --- nodes ----------------------------------------------------------------------------
    per_state = Counter(maj)
    split = {s: c for s, c in per_state.items() if c > 1}
    mis_pts = sum(states[i] != maj[roadmap.labels[i]] for i in range(len(states)))
    print(
        f"[nodes] majority states covered: {len(per_state)}/288; states split over >1 node: "
        f"{len(split)} (nodes {sum(split.values())}); decoded σ ≠ majority: "
        f"{sum(a != b for a, b in zip(sigma, maj, strict=True))}; points not of their node's "
        f"majority state: {pct(mis_pts, len(states))}"
    )
    sizes = np.bincount(roadmap.labels[roadmap.labels >= 0])
    print(
        f"        node sizes: median {np.median(sizes):.0f}, singletons {int((sizes == 1).sum())},"
        f" ≤ 3 points {int((sizes <= 3).sum())}"
    )
    rec["nodes"] = {
        "states_covered": len(per_state),
        "split_states": len(split),
        "split_nodes": sum(split.values()),
        "misclustered_points": mis_pts,
        "singletons": int((sizes == 1).sum()),
    }

    # --- edges ----------------------------------------------------------------------------
    legal = legal_edges(roadmap, states, is_valid_transition)
    kinds: Counter = Counter()
    cause: Counter = Counter()
    src_lab = roadmap.labels
    for e, ok in zip(roadmap.edges, legal, strict=True):
        a, b = maj[e.source], maj[e.target]
        if ok:
            kinds["legal"] += 1
            continue
        kinds["same state" if a == b else f"{dist[a][b]} moves"] += 1
        # which training pairs support it, and are their own ends of the nodes' states?
        sup = [
            i
            for i, p in enumerate(pairs)
            if p.a == 1 and {int(src_lab[i]), int(src_lab[n + i])} == {e.source, e.target}
        ]
        noisy = any(not is_valid_transition(states[i], states[n + i]) for i in sup)
        stray = all(
            states[i] != maj[src_lab[i]] or states[n + i] != maj[src_lab[n + i]] for i in sup
        )
        cause["noisy pair" if noisy else ("member of another state" if stray else "other")] += 1
        cause[f"support {min(len(sup), 3)}{'+' if len(sup) >= 3 else ''}"] += 1
    print(f"[edges] by majority state: {dict(kinds)}")
    print(f"        illegal edges' cause: {dict(cause)}")
    rec["edges"] = {"kinds": dict(kinds), "illegal_cause": dict(cause)}

    # --- start/goal pairs, as path_scores draws them -----------------------------------------
    rng = np.random.default_rng(args.seed)
    nh = len(h_states)
    start = rng.integers(nh, size=args.pairs)
    goal = (start + rng.integers(1, nh, size=args.pairs)) % nh
    sg = list(zip(start.tolist(), goal.tolist(), strict=True))
    cat: Counter = Counter()
    step_kinds: Counter = Counter()
    len_cmp: Counter = Counter()
    len_cmp_ok: Counter = Counter()
    assign = Counter()
    n_any = 0
    for i, j in sg:
        p = plan(roadmap, z_hold[i], z_hold[j])
        ts, tg = h_states[i], h_states[j]
        d_true = dist[ts][tg]
        for end, truth in ((p.start_node, ts), (p.goal_node, tg)):
            assign["σ right" if sigma[end] == truth else "σ wrong"] += 1
            assign["majority right" if maj[end] == truth else "majority wrong"] += 1
        if not p.found:
            cat["no path"] += 1
            continue
        ends_ok = sigma[p.start_node] == ts and sigma[p.goal_node] == tg
        correct = []
        pair_kinds = set()
        for path in p.paths:
            ok = [is_valid_transition(sigma[a], sigma[b]) for a, b in itertools.pairwise(path)]
            correct.append(ends_ok and all(ok))
            for a, b in itertools.pairwise(path):
                if not is_valid_transition(sigma[a], sigma[b]):
                    k = "same state" if sigma[a] == sigma[b] else "far"
                    pair_kinds.add(k)
        rel = {-1: "shorter", 0: "equal", 1: "longer"}[int(np.sign(p.n_steps - d_true))]
        if any(correct):
            n_any += 1
            cat["correct"] += 1
            len_cmp_ok[rel] += 1
            continue
        len_cmp[rel] += 1
        if not ends_ok:
            cat["start/goal node shows wrong state"] += 1
        else:
            key = "+".join(sorted(pair_kinds)) or "?"
            cat[f"ends right, every path has a wrong step ({key})"] += 1
            for k in pair_kinds:
                step_kinds[k] += 1
    print(f"\n[pairs] {len(sg)} start/goal pairs, % any = {100.0 * n_any / len(sg):.1f}")
    for k, v in cat.most_common():
        print(f"        {k}: {pct(v, len(sg))}")
    print(
        f"        plan length vs true moves, failing pairs: {dict(len_cmp)}; correct pairs: "
        f"{dict(len_cmp_ok)}"
    )
    print(f"        start/goal node assignment (2 ends per pair): {dict(assign)}")
    rec["pairs"] = {
        "pct_any": 100.0 * n_any / len(sg),
        "categories": dict(cat),
        "length_failing": dict(len_cmp),
        "length_correct": dict(len_cmp_ok),
        "assignment": dict(assign),
    }

    # --- latent separation of the states (Paper B Sec. 9.2.2) and node assignment ---------
    from dataclasses import replace

    from scipy.spatial.distance import cdist

    metric = roadmap.cfg.scipy_metric
    ids = {st: k for k, st in enumerate(sorted(set(states)))}
    y = np.array([ids[st] for st in states])
    cent = np.stack([roadmap.z[y == k].mean(axis=0) for k in range(len(ids))])
    intra = cdist(roadmap.z, cent, metric)[np.arange(len(y)), y]
    inter = cdist(cent, cent, metric)
    np.fill_diagonal(inter, np.inf)
    gap = inter.min(axis=1) - np.array([intra[y == k].max() for k in range(len(ids))])
    print(
        f"\n[latent] min inter-state centroid distance − max intra-state distance ≥ 0 for "
        f"{int((gap >= 0).sum())}/{len(ids)} states, mean {gap.mean():.2f} (Paper B normal "
        f"stacking: 284/288, 0.55); mean intra {intra.mean():.2f}, median nearest other "
        f"centroid {np.median(inter.min(axis=1)):.2f}"
    )
    hy = np.array([ids.get(st, -1) for st in h_states])
    maj_id = np.array([ids[m] for m in maj])
    live = roadmap.labels >= 0
    means = np.stack([roadmap.z[roadmap.labels == v].mean(axis=0) for v in range(roadmap.n_nodes)])
    by = {
        "nearest node representative (used)": maj_id[np.argmin(roadmap.distances(z_hold), 1)],
        "nearest cluster mean": maj_id[np.argmin(cdist(z_hold, means, metric), 1)],
        "node of nearest training point": maj_id[
            roadmap.labels[live][np.argmin(cdist(z_hold, roadmap.z[live], metric), 1)]
        ],
        "nearest true-state centroid (oracle)": np.argmin(cdist(z_hold, cent, metric), 1),
    }
    for k, v in by.items():
        print(f"        hold-out images whose {k} has their state: {100 * np.mean(v == hy):.1f} %")
    rec["latent"] = {
        "separated_states": int((gap >= 0).sum()),
        "mean_gap": float(gap.mean()),
        "assignment_pct": {k: float(100 * np.mean(v == hy)) for k, v in by.items()},
    }

    # --- counterfactuals: judge with majority states / perfect node assignment -------------
    maj_of = {tuple(roadmap.node_z[v]): maj[v] for v in range(roadmap.n_nodes)}

    def judged_by_majority(rm):
        """% any etc. of roadmap ``rm``, each node read as its majority state."""
        state = lambda z: maj_of[tuple(z)]  # noqa: E731
        return path_scores(rm, z_hold, h_states, is_valid_transition, state,
                           n_pairs=args.pairs, seed=args.seed)  # fmt: skip

    alt = judged_by_majority(roadmap)
    print(
        f"\n[what-if] σ := majority state of the node instead of the decoded image: "
        f"% any {alt.pct_any:.1f}, % all {alt.pct_all:.1f}, % trans {alt.pct_trans:.1f}"
    )
    rec["what_if_majority"] = alt.as_dict()
    pruned = replace(
        roadmap, edges=tuple(e for e, ok in zip(roadmap.edges, legal, strict=True) if ok)
    )
    pruned.__dict__.pop("graph", None)
    alt2 = judged_by_majority(pruned)
    print(
        f"[what-if] and the {roadmap.n_edges - pruned.n_edges} illegal edges removed (oracle): "
        f"% any {alt2.pct_any:.1f}, % all {alt2.pct_all:.1f}, % trans {alt2.pct_trans:.1f}, "
        f"no path {alt2.n_no_path}"
    )
    rec["what_if_no_illegal_edges"] = alt2.as_dict()
    if args.json:
        Path(args.json).write_text(json.dumps(rec, indent=1, default=str))


if __name__ == "__main__":
    main()

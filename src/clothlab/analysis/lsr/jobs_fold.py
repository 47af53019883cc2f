"""``lsr dataset folding`` and ``lsr fold``: the simulated folding task end to end.

``lsr fold`` runs visual action plans in the simulator. For every goal fold and repetition:

1. The goal picture: a fresh towel folded into the goal state by the scripted primitive (the
   goal's corners in :data:`~clothlab.analysis.lsr.folding.CORNERS` order, with the data's
   noise), seen by the top camera.
2. From a fresh flat towel: observe (render, encode), plan on the roadmap from the nearest node
   to the goal's nearest node (all shortest paths; the first is followed), let the APN propose
   the first step's action ``(pick row, pick col, release row, release col, h)``, execute it
   with the declared primitive, and re-plan — until the observation's nearest node is the goal's,
   no path exists, or ``max_actions`` were executed (Paper B's re-planning loop).
3. Scores, from the simulator's true state (:func:`~clothlab.analysis.lsr.folding.read_state`):
   *system success* (the final true state is the goal state), *transitions* (an executed action
   is correct when the true state after it is the state of the node the plan went to, and
   differs from the state before), the *initial plans* (visual plan P_I: every node of the first
   plan's first path has a state label one legal action from the previous, starting at the true
   start state and ending at the goal;
   action plan P_u: every proposed action of that path, read back as the nearest symbolic
   action, is the one between its node labels), and per executed fold the top-view area ratio
   ``A_f / A_i`` (the protocol's visible-area measurement) with
   ``E_f = (100 / r*) · |A_f / A_i − r*|`` [%], where ``r*`` is the ratio of the ideal corner
   fold (Task 2's ``E_f`` is this formula with the half fold's ``r* = 0.5``).

A node's state label is the most common true state of its member training images.
"""

from __future__ import annotations

import itertools
import json
import os
import time
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np

from clothlab.analysis.lsr.folding import (
    CORNERS,
    FoldAction,
    FoldTaskCfg,
    apply_fold,
    format_fold_state,
    legal_fold_actions,
    parse_fold_state,
)
from clothlab.analysis.lsr.jobs import LsrSummary
from clothlab.errors import ConfigError

__all__ = [
    "GOAL_FOLDS",
    "dataset_folding_job",
    "fold_job",
    "ideal_area_ratio",
    "node_states",
    "read_action",
    "top_layer",
]

_GOAL_ATTEMPTS = 3
"""Scripted tries at a goal picture before the run is left out of the scores."""
GOAL_FOLDS: tuple[str, ...] = ("TL", "TL+TR", "TL+BR", "TL+TR+BR", "TL+TR+BR+BL")
"""Five goal folds of increasing length (1, 2, 2, 3 and 4 folds from flat), as Paper B's five
T-shirt folds (2, 2, 3, 3, 4)."""


def dataset_folding_job(
    out: str | os.PathLike[str],
    *,
    n_pairs: int = 1283,
    no_action_fraction: float = 0.37,
    steps: int = 8,
    image_size: int = 64,
    seed: int = 0,
    executor: str = "local",
    workers: int = 1,
    address: str | None = None,
    device: str = "cpu",
    overwrite: bool = False,
    quiet: bool = False,
) -> LsrSummary:
    """Simulate folding episodes into a pair-dataset folder (``lsr dataset folding``)."""
    from clothlab.analysis.lsr.folding_pairs import FoldPairsCfg, write_folding_dataset
    from clothlab.analysis.lsr.folding_render import FoldRenderCfg

    folder = Path(out)
    if folder.exists() and not overwrite:
        raise ConfigError(f"{folder} exists; pass --overwrite to replace it")
    cfg = FoldPairsCfg(n_pairs=n_pairs, no_action_fraction=no_action_fraction, steps=steps,
                       seed=seed, render=FoldRenderCfg(image_size=image_size))  # fmt: skip
    bar = None
    if not quiet:
        from tqdm import tqdm

        bar = tqdm(total=cfg.n_action, unit="pair", desc="action pairs")

    def progress(done: int, total: int) -> None:
        if bar is not None:
            bar.n = done
            bar.refresh()

    t0 = time.perf_counter()
    try:
        folder = write_folding_dataset(folder, cfg, overwrite=overwrite, executor=executor,
                                       workers=workers, address=address, device=device,
                                       progress=progress)  # fmt: skip
    finally:
        if bar is not None:
            bar.close()
    m = json.loads((folder / "manifest.json").read_text(encoding="utf-8"))
    c = m["meta"]["counts"]
    text = (
        f"wrote {folder}: {m['n_pairs']} tuples ({m['n_action']} action, {m['n_no_action']} "
        f"no-action), {m['n_images']} images of {image_size} px, from {c['episodes']} episodes "
        f"({c['steps']} steps: {c['unchanged']} left the state unchanged, {c['undefined']} "
        f"ended undefined) in {time.perf_counter() - t0:.0f} s"
    )
    return LsrSummary(text, (folder,))


def ideal_area_ratio(state: frozenset, action: FoldAction, task: FoldTaskCfg) -> float:
    """``A_f / A_i`` of an ideal fold or unfold.

    Each folded corner hides a triangle of ``(f · side / 2)² / 2`` (the flaps of different
    corners never overlap).
    """
    tri = 0.5 * (0.5 * task.fold_fraction * task.side_m) ** 2
    before = task.side_m**2 - len(state) * tri
    after = before - tri if action.kind == "fold" else before + tri
    return after / before


def top_layer(u: np.ndarray) -> bool:
    """The pick height flag of a proposed action: ``h >= 0.5`` (the APN's output is real)."""
    return len(u) > 4 and float(u[4]) >= 0.5


def read_action(u: np.ndarray, task: FoldTaskCfg) -> FoldAction | None:
    """The symbolic action a proposed ``u`` stands for, or ``None`` if it is none of them.

    The pick and release pixels are matched to the nearest corner home or fold target; a fold
    picks at a home and releases at that corner's target with ``h = 0``, an unfold the reverse
    with ``h = 1``.
    """
    from clothlab.analysis.lsr.folding_render import pixel_to_xy

    u = np.asarray(u, dtype=float)
    pick, release = pixel_to_xy(u[0:2], task.view_side_m), pixel_to_xy(u[2:4], task.view_side_m)
    spots = [(c, "home", task.home_xy(c)) for c in CORNERS]
    spots += [(c, "target", task.target_xy(c)) for c in CORNERS]

    def nearest(xy):
        return min(spots, key=lambda s: float(np.linalg.norm(s[2] - xy)))[:2]

    (pc, pw), (rc, rw) = nearest(pick), nearest(release)
    h = int(top_layer(u))
    if pc != rc:
        return None
    if (pw, rw, h) == ("home", "target", 0):
        return FoldAction("fold", pc)
    if (pw, rw, h) == ("target", "home", 1):
        return FoldAction("unfold", pc)
    return None


def node_states(roadmap: Any, pairs: list) -> list[str]:
    """Each node's state label: the most common true state of its members (``?`` if none)."""
    n = len(pairs)
    labels = []
    for v in range(roadmap.n_nodes):
        seen = Counter(
            str(pairs[i % n].s1 if i < n else pairs[i % n].s2) for i in roadmap.members(v)
        )
        labels.append(seen.most_common(1)[0][0] if seen else "?")
    return labels


def _one_step(a: str, b: str) -> FoldAction | None:
    """The legal action from state text ``a`` to ``b``, if there is one."""
    if "?" in (a, b):
        return None
    sa = parse_fold_state(a)
    for act in legal_fold_actions(sa):
        if format_fold_state(apply_fold(sa, act)) == b:
            return act
    return None


def _initial_plans(p, roadmap, apn, labels, start: str, goal: str, task) -> dict[str, Any]:
    from clothlab.analysis.lsr.planner import path_actions

    if not p.found:
        return {"visual": False, "action": False, "path_states": []}
    path = p.paths[0]
    states = [labels[v] for v in path]
    steps = [_one_step(a, b) for a, b in itertools.pairwise(states)]
    visual = states[0] == start and states[-1] == goal and all(s is not None for s in steps)
    acts = path_actions(roadmap, path, apn.predict)
    action = visual and all(read_action(u, task) == s for u, s in zip(acts, steps, strict=True))
    return {"visual": bool(visual), "action": bool(action), "path_states": states}


def _no_plan(start: str, label: str, goal: str) -> dict[str, Any]:
    """The initial plans of a run whose first observation already matched the goal's node.

    Correct only if the towel really is in the goal state and the node says so.
    """
    ok = start == goal == label
    return {"visual": ok, "action": ok, "path_states": [label]}


def _goal_picture(goal: frozenset, task, render_cfg, rng, device):
    from clothlab.analysis.lsr.folding_render import render_fold
    from clothlab.analysis.lsr.folding_sim import FoldSim

    attempt = 0
    while attempt < _GOAL_ATTEMPTS:
        attempt += 1
        sim = FoldSim(task, device)
        for c in CORNERS:
            if c in goal:
                sim.do(FoldAction("fold", c), rng)
        if sim.state() == goal:
            break
    img, _ = render_fold(sim.positions(), sim.faces, task.view_side_m, render_cfg)
    return img, sim.state(), attempt


def _run_once(ctx, goal_text: str, rep: int, rng, out: Path) -> dict[str, Any]:
    from clothlab.analysis.lsr.folding_render import pixel_to_xy, render_fold
    from clothlab.analysis.lsr.folding_sim import FoldSim
    from clothlab.analysis.lsr.planner import path_actions, plan
    from clothlab.analysis.lsr.train import encode
    from clothlab.cloth.measure.topview import visible_area_m2

    task, render_cfg, roadmap = ctx["task"], ctx["render"], ctx["roadmap"]
    apn, labels = ctx["apn"], ctx["labels"]
    goal = parse_fold_state(goal_text)
    goal_img, goal_true, attempts = _goal_picture(goal, task, render_cfg, rng, ctx["sim_device"])
    tag = f"{goal_text.replace('+', '-')}-{rep}"
    ctx["write_png"](out / f"goal-{tag}.png", goal_img)
    if goal_true != goal:
        return {"goal": goal_text, "repeat": rep, "skipped": True,
                "reason": f"the scripted folds missed the goal {_GOAL_ATTEMPTS} times (last: "
                          f"{format_fold_state(goal_true)}); not scored"}  # fmt: skip
    z_goal = encode(ctx["run"], goal_img[None])[0][0]
    goal_node = int(roadmap.nearest_nodes(z_goal, 1)[0])
    sim = FoldSim(task, ctx["sim_device"])
    frames, steps, first = [], [], None
    reason = "max steps"
    while True:
        img, _ = render_fold(sim.positions(), sim.faces, task.view_side_m, render_cfg)
        frames.append(img)
        z = encode(ctx["run"], img[None])[0][0]
        here = int(roadmap.nearest_nodes(z, 1)[0])
        if here == goal_node:
            reason = "goal"
            break
        if len(steps) >= ctx["max_actions"]:
            break
        p = plan(roadmap, z, z_goal, fallback=ctx["fallback"])
        if first is None:
            first = _initial_plans(p, roadmap, apn, labels, format_fold_state(sim.state()),
                                   goal_text, task)  # fmt: skip
        if not p.found or p.n_steps == 0:
            reason = "no path"
            break
        path = p.paths[0]
        u = path_actions(roadmap, path[:2], apn.predict)[0]
        before_state = format_fold_state(sim.state())
        before_area = visible_area_m2(sim.positions(), sim.faces)
        pick = pixel_to_xy(u[0:2], task.view_side_m)
        release = pixel_to_xy(u[2:4], task.view_side_m)
        if ctx["noise"]:  # the primitive's execution error, as in the data
            pick = pick + rng.normal(0.0, task.pick_noise_m, 2)
            release = release + rng.normal(0.0, task.release_noise_m, 2)
        done = sim.execute(pick, release, top_layer(u))
        after_state = format_fold_state(sim.state())
        after_area = visible_area_m2(sim.positions(), sim.faces)
        planned = labels[path[1]]
        step = {"node": here, "next_node": int(path[1]), "planned_state": planned,
                "before": before_state, "after": after_state, "u": [float(x) for x in u],
                "read_as": str(read_action(u, task)), "grasped": done.grasped,
                "correct": after_state == planned and after_state != before_state,
                "area_ratio": after_area / before_area}  # fmt: skip
        act = _one_step(before_state, after_state)
        if act is not None and act.kind == "fold":
            r_star = ideal_area_ratio(parse_fold_state(before_state), act, task)
            step["ideal_ratio"] = r_star
            step["E_f_pct"] = 100.0 / r_star * abs(step["area_ratio"] - r_star)
        steps.append(step)
        if sim.world.check() is not None:
            reason = "unstable"
            break
    final = format_fold_state(sim.state())
    ctx["write_png"](out / f"run-{tag}.png", np.hstack([goal_img, *frames]))
    return {"goal": goal_text, "repeat": rep, "goal_picture_state": format_fold_state(goal_true),
            "goal_node": goal_node, "goal_node_state": labels[goal_node], "reason": reason,
            "final_state": final, "success": final == goal_text, "n_actions": len(steps),
            "goal_picture_attempts": attempts, "skipped": False, "steps": steps,
            "initial_plan": first or _no_plan(final, labels[goal_node], goal_text),
            "image": f"run-{tag}.png"}  # fmt: skip


def _summary(all_runs: list[dict[str, Any]]) -> dict[str, Any]:
    runs = [r for r in all_runs if not r["skipped"]]
    steps = [s for r in runs for s in r["steps"]]
    ef = [s["E_f_pct"] for s in steps if "E_f_pct" in s]

    def pct(xs):
        return 100.0 * float(np.mean(xs)) if len(xs) else float("nan")

    return {
        "runs": len(runs),
        "not_scored": len(all_runs) - len(runs),
        "system_success_pct": pct([r["success"] for r in runs]),
        "transitions_pct": pct([s["correct"] for s in steps]),
        "visual_plans_pct": pct([r["initial_plan"]["visual"] for r in runs]),
        "action_plans_pct": pct([r["initial_plan"]["action"] for r in runs]),
        "actions": len(steps),
        "E_f_mean_pct": float(np.mean(ef)) if ef else float("nan"),
        "E_f_std_pct": float(np.std(ef)) if ef else float("nan"),
    }


def _table(record: dict[str, Any]) -> str:
    lines = [
        "| goal | runs | system success % | transitions % | P_I % | P_u % | actions | E_f % |",
        "|---|---|---|---|---|---|---|---|",
    ]
    rows = [*record["per_goal"].items(), ("all", record["total"])]
    for g, s in rows:
        lines.append(
            f"| {g} | {s['runs']} | {s['system_success_pct']:.0f} | {s['transitions_pct']:.0f} | "
            f"{s['visual_plans_pct']:.0f} | {s['action_plans_pct']:.0f} | {s['actions']} | "
            f"{s['E_f_mean_pct']:.1f} ± {s['E_f_std_pct']:.1f} |"
        )
    skipped = record["total"]["not_scored"]
    if skipped:
        lines.append(f"\n{skipped} run(s) not scored: their goal picture missed the goal state.")
    return "\n".join(lines)


def fold_job(
    run_dir: str | os.PathLike[str],
    out: str | os.PathLike[str],
    *,
    goals: str = "all",
    repeats: int = 5,
    max_actions: int = 8,
    fallback: int = 3,
    seed: int = 0,
    noise: bool = True,
    data_dir: str | os.PathLike[str] | None = None,
    device: str | None = None,
    sim_device: str = "cpu",
    threads: int = 1,
    quiet: bool = False,
) -> LsrSummary:
    """Execute visual action plans in the simulator and score them (``lsr fold``).

    Args:
        run_dir: A run trained on a ``lsr dataset folding`` folder, after ``lsr build``.
        out: Output folder: ``fold.json``, ``fold.md``, a goal picture and a strip of the
            observations per run.
        goals: Comma-separated goal states (``TL+BR``), or ``all`` (:data:`GOAL_FOLDS`).
        repeats: Runs per goal (Paper B: 5).
        max_actions: Most actions per run.
        fallback: Further-away nodes tried when the nearest are not joined.
        seed: Seed of the goal pictures' fold noise and of the execution noise.
        noise: Execute proposed actions with the data's pick and release noise (3 mm and 6 mm
            std by default), so repetitions differ; False executes them exactly (and every
            repetition of a goal then repeats the first, up to its goal picture).
        data_dir: The training dataset, if it moved.
        device: torch device (default: the run's).
        sim_device: Warp device of the simulation.
        threads: torch CPU threads.
        quiet: No progress bar.

    Raises:
        ConfigError: Not a folding run, a malformed goal, or bad counts.
    """
    from clothlab.analysis.lsr.folding_pairs import FOLDING_TASK
    from clothlab.analysis.lsr.folding_render import FoldRenderCfg
    from clothlab.analysis.lsr.jobs_build import load_built
    from clothlab.analysis.lsr.jobs_run import open_run, write_png
    from clothlab.analysis.torch_threads import torch_threads
    from clothlab.platform.atomic import write_json_atomic

    if repeats < 1 or max_actions < 1:
        raise ConfigError("--repeats and --max-actions must be at least 1")
    names = list(GOAL_FOLDS) if goals.strip().lower() == "all" else goals.split(",")
    names = list(dict.fromkeys(format_fold_state(parse_fold_state(g)) for g in names))
    with torch_threads(threads):
        opened = open_run(run_dir, data_dir=data_dir, device=device, images=False)
        if opened.task != FOLDING_TASK:
            raise ConfigError(
                f"{run_dir} was trained on task {opened.task!r}, not {FOLDING_TASK!r}; lsr fold "
                "needs a run on a 'clothlab lsr dataset folding' folder"
            )
        roadmap, apn = load_built(run_dir, device=device)
        meta = opened.data.manifest["meta"]["cfg"]
        task = FoldTaskCfg(**meta["task"])
        stored = {k: tuple(v) if isinstance(v, list) else v for k, v in meta["render"].items()}
        render_cfg = FoldRenderCfg(**{**stored, "image_size": opened.image_size})
        ctx = {"task": task, "render": render_cfg, "roadmap": roadmap, "apn": apn,
               "labels": node_states(roadmap, list(opened.data.pairs)), "run": opened.run,
               "sim_device": sim_device, "max_actions": max_actions, "noise": noise,
               "fallback": fallback, "write_png": write_png}  # fmt: skip
        folder = Path(out)
        folder.mkdir(parents=True, exist_ok=True)
        rng = np.random.default_rng(seed)
        jobs = [(g, r) for g in names for r in range(repeats)]
        bar = None
        if not quiet:
            from tqdm import tqdm

            bar = tqdm(total=len(jobs), unit="run", desc="fold runs")
        runs = []
        t0 = time.perf_counter()
        for g, r in jobs:
            runs.append(_run_once(ctx, g, r, rng, folder))
            if bar is not None:
                bar.update()
        if bar is not None:
            bar.close()
    record = {
        "run": str(run_dir),
        "task": FOLDING_TASK,
        "repeats": repeats,
        "max_actions": max_actions,
        "execution_noise": noise,
        "wall_s": time.perf_counter() - t0,
        "per_goal": {g: _summary([r for r in runs if r["goal"] == g]) for g in names},
        "total": _summary(runs),
        "runs": runs,
    }
    write_json_atomic(folder / "fold.json", record)
    md = f"# lsr fold: {run_dir}\n\n{_table(record)}\n"
    (folder / "fold.md").write_text(md, encoding="utf-8")
    t = record["total"]
    text = (
        f"{t['runs']} runs: system success {t['system_success_pct']:.0f} %, transitions "
        f"{t['transitions_pct']:.0f} % of {t['actions']} actions; wrote {folder / 'fold.json'}, "
        f"{folder / 'fold.md'}\n{_table(record)}"
    )
    return LsrSummary(text, (folder / "fold.json", folder / "fold.md"))

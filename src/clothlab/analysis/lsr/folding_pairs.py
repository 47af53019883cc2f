"""Folding training tuples from simulated episodes, and their dataset folders.

An *episode* starts a fresh flat towel (:class:`~clothlab.analysis.lsr.folding_sim.FoldSim`)
and executes :attr:`FoldPairsCfg.steps` actions drawn uniformly from those the current true
state allows (a random walk over the 16 states), each with the data's pick and release noise.
Episodes are independent jobs for an executor (``local`` processes or ``ray``); each returns its
observations (vertex positions) and actions, and the driver renders and pairs them.

- **Action pairs**: every step whose true state before and after are both defined and differ.
  ``u = (pick row, pick col, release row, release col, h)``: the *executed* pick and release
  points in the canvas pixels of the first image's frame (so they match what that picture
  shows, its appearance shift included), and ``h`` (1: top layer only, the unfolds).
  A step that left the state unchanged (nothing grasped, a fold that slid back) is not a pair;
  a step into an undefined state ends its episode. The manifest counts both.
- **No-action pairs**: a defined observation drawn at random, rendered twice with independent
  appearance noise (:class:`~clothlab.analysis.lsr.folding_render.FoldRenderCfg`: the cloth a
  little shifted and rotated, a brightness change). Paper B perturbed the real cloth slightly;
  here the cloth's shape is the same in both images and only its placement and light differ.

Episodes run until the requested number of action pairs is reached (a round of more episodes
is started when failures left it short), then the no-action pairs are added to make
``no_action_fraction`` of the whole.
"""

from __future__ import annotations

import itertools
import math
import os
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from clothlab.analysis.lsr.data import PairRecord, write_pair_dataset
from clothlab.analysis.lsr.folding import (
    FoldTaskCfg,
    format_fold_state,
    legal_fold_actions,
)
from clothlab.analysis.lsr.folding_render import FoldRenderCfg, render_fold, xy_to_pixel
from clothlab.errors import ClothlabError, ConfigError

__all__ = [
    "FOLDING_TASK",
    "FoldPairsCfg",
    "action_pixels",
    "generate_folding_pairs",
    "run_episode",
    "write_folding_dataset",
]

FOLDING_TASK = "folding-towel-corners"
"""The dataset's task name (``task_defaults`` gives it the folding settings: c_max 5, τ in
[0, 3.5], directed)."""
_MAX_ROUNDS = 5


@dataclass(frozen=True)
class FoldPairsCfg:
    """What tuples to generate."""

    n_pairs: int = 1283
    """Number of tuples (Paper B's real folding set: 1283)."""
    no_action_fraction: float = 0.37
    """Share of no-action pairs (Paper B folding: about 37 %)."""
    steps: int = 8
    """Actions per episode (each episode starts flat)."""
    seed: int = 0
    """Seed of the episodes' actions and noise and of the renders."""
    task: FoldTaskCfg = field(default_factory=FoldTaskCfg)
    """The towel and the fold primitive."""
    render: FoldRenderCfg = field(default_factory=FoldRenderCfg)
    """Image size and appearance noise."""

    def __post_init__(self) -> None:
        if self.n_pairs < 2:
            raise ConfigError(f"n_pairs must be >= 2, got {self.n_pairs}")
        if not 0.0 <= self.no_action_fraction < 1.0:
            raise ConfigError(
                f"no_action_fraction must be in [0, 1), got {self.no_action_fraction}"
            )
        if self.n_action < 1:
            raise ConfigError(
                f"{self.n_pairs} tuples with a no-action share of {self.no_action_fraction} "
                "leave no action pair; use more pairs or a smaller share"
            )
        if not 1 <= self.steps <= 100:
            raise ConfigError(f"steps per episode must be in 1–100, got {self.steps}")

    @property
    def n_action(self) -> int:
        """Action pairs wanted."""
        return self.n_pairs - round(self.n_pairs * self.no_action_fraction)


def run_episode(job: tuple[FoldTaskCfg, int, int, str]) -> dict[str, Any]:
    """One episode (an executor job): ``(task, steps, seed, device)`` → observations, actions.

    Returns:
        ``positions`` (steps + 1 or fewer, N, 3) float32, ``states`` (text per observation),
        ``actions`` (per step: kind, corner, executed pick and release [m], h, grasped).
    """
    from clothlab.analysis.lsr.folding_sim import FoldSim

    task, steps, seed, device = job
    rng = np.random.default_rng(seed)
    sim = FoldSim(task, device)
    positions = [sim.positions().astype(np.float32)]
    states = [format_fold_state(sim.state())]
    actions = []
    for _ in range(steps):
        state = sim.state()
        if state is None or sim.world.check() is not None:
            break
        options = legal_fold_actions(state)
        action = options[int(rng.integers(len(options)))]
        e = sim.do(action, rng)
        positions.append(sim.positions().astype(np.float32))
        broken = sim.world.check() is not None
        states.append("?" if broken else format_fold_state(sim.state()))
        actions.append({"kind": action.kind, "corner": action.corner,
                        "pick_xy": e.pick_xy.tolist(), "release_xy": e.release_xy.tolist(),
                        "h": int(e.top_layer), "grasped": e.grasped})  # fmt: skip
    return {"positions": np.stack(positions), "states": states, "actions": actions}


def action_pixels(pick_xy, release_xy, h: int, transform, view_side_m: float) -> tuple[int, ...]:
    """``u`` in the canvas pixels of an image drawn with ``transform`` ``(R, t)``."""
    rot, shift = transform
    pts = np.array([pick_xy, release_xy], dtype=float) @ rot.T + shift
    rc = np.clip(np.round(xy_to_pixel(pts, view_side_m)), 0, 255).astype(int)
    return (int(rc[0, 0]), int(rc[0, 1]), int(rc[1, 0]), int(rc[1, 1]), int(h))


def _episodes(cfg: FoldPairsCfg, executor, workers, address, device, progress):
    from clothlab.platform.executors import get_executor

    seeds = np.random.SeedSequence(cfg.seed)
    episodes: list[dict[str, Any]] = []
    have, rounds = 0, 0
    while have < cfg.n_action:
        if rounds >= _MAX_ROUNDS:
            raise ClothlabError(
                f"after {len(episodes)} episodes only {have} of {cfg.n_action} action pairs "
                "succeeded; the fold primitive fails too often with these settings"
            )
        need = cfg.n_action - have
        n = max(1, math.ceil(1.1 * need / cfg.steps))
        children = seeds.spawn(n)
        jobs = [(cfg.task, cfg.steps, int(c.generate_state(1)[0]), device) for c in children]
        with get_executor(executor, workers, address) as ex:
            got = {}
            for job, result in ex.map_unordered(run_episode, jobs):
                got[job[2]] = result
                have += _count_action(result)
                if progress:
                    progress(min(have, cfg.n_action), cfg.n_action)
        episodes += [got[j[2]] for j in jobs]
        rounds += 1
    return episodes


def _count_action(ep: dict[str, Any]) -> int:
    s = ep["states"]
    return sum(1 for a, b in itertools.pairwise(s) if a != "?" and b != "?" and a != b)


def generate_folding_pairs(
    cfg: FoldPairsCfg,
    *,
    executor: str = "local",
    workers: int = 1,
    address: str | None = None,
    device: str = "cpu",
    progress: Callable[[int, int], None] | None = None,
) -> tuple[np.ndarray, list[PairRecord], dict[str, Any]]:
    """Simulate episodes and render ``cfg.n_pairs`` tuples.

    Returns:
        ``(images, pairs, counts)``; ``s1``/``s2`` are the state texts (``TL+BR``).
    """
    from clothlab.cloth.mesh import rectangle_mesh

    episodes = _episodes(cfg, executor, workers, address, device, progress)
    faces = rectangle_mesh(cfg.task.side_m, cfg.task.side_m, cfg.task.cells).faces
    rng = np.random.default_rng(np.random.SeedSequence(cfg.seed).spawn(1)[0].generate_state(2))
    side = cfg.task.view_side_m
    images: list[np.ndarray] = []
    pairs: list[PairRecord] = []
    defined: list[tuple[np.ndarray, str]] = []
    counts = {"episodes": len(episodes), "steps": 0, "unchanged": 0, "undefined": 0}

    def draw(p: np.ndarray):
        img, transform = render_fold(p, faces, side, cfg.render, rng)
        images.append(img)
        return len(images) - 1, transform

    for ep in episodes:
        s, pos = ep["states"], ep["positions"]
        defined += [(pos[k], s[k]) for k in range(len(s)) if s[k] != "?"]
        for k, act in enumerate(ep["actions"]):
            counts["steps"] += 1
            if s[k + 1] == "?":
                counts["undefined"] += 1
                continue
            if s[k] == s[k + 1]:
                counts["unchanged"] += 1
                continue
            if len(pairs) >= cfg.n_action:
                continue
            i1, transform = draw(pos[k])
            i2, _ = draw(pos[k + 1])
            u = action_pixels(act["pick_xy"], act["release_xy"], act["h"], transform, side)
            pairs.append(PairRecord(i1, i2, 1, u, s[k], s[k + 1]))
    for k in rng.integers(len(defined), size=cfg.n_pairs - len(pairs)):
        p, state = defined[int(k)]
        i1, _ = draw(p)
        i2, _ = draw(p)
        pairs.append(PairRecord(i1, i2, 0, (), state, state))
    order = rng.permutation(len(pairs))
    return np.stack(images), [pairs[i] for i in order], counts


def write_folding_dataset(
    out_dir: str | os.PathLike[str],
    cfg: FoldPairsCfg,
    *,
    overwrite: bool = False,
    **run: Any,
) -> Path:
    """Generate tuples with ``cfg`` and write them as a folder of task :data:`FOLDING_TASK`.

    ``run`` goes to :func:`generate_folding_pairs` (executor, workers, address, device,
    progress).
    """
    images, pairs, counts = generate_folding_pairs(cfg, **run)
    meta = {
        "generator": "clothlab.analysis.lsr.folding_pairs",
        "cfg": asdict(cfg),
        "counts": counts,
        "state_encoding": "folded corners joined by '+' (TL, TR, BR, BL), 'flat' for none",
        "u": "(pick_row, pick_col, release_row, release_col, h) on the 256 px canvas",
    }
    return write_pair_dataset(
        out_dir, images, pairs, task=FOLDING_TASK, seed=cfg.seed, meta=meta, overwrite=overwrite
    )

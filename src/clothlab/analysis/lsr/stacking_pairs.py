"""Box-stacking training tuples ``(I1, I2, a, u)`` and their dataset folders.

An *action pair* draws a state uniformly from the 288, a legal action uniformly from those the
state allows, and renders the state before and after it (independent position noise and, for
``hard``, lighting). A *no-action pair* renders one state twice with independent noise. Paper B
used 65 % action and 35 % no-action pairs for stacking (2500 tuples); the share is
:attr:`StackPairsCfg.no_action_fraction`, and the number of no-action pairs is
``round(n_pairs · no_action_fraction)``, shuffled among the action pairs.
"""

from __future__ import annotations

import os
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from clothlab.analysis.lsr.data import PairRecord, write_pair_dataset
from clothlab.analysis.lsr.stacking import all_states, apply, legal_actions, state_to_grid
from clothlab.analysis.lsr.stacking_render import StackRenderCfg, render_state
from clothlab.errors import ConfigError

__all__ = ["StackPairsCfg", "generate_stacking_pairs", "write_stacking_dataset"]


@dataclass(frozen=True)
class StackPairsCfg:
    """What tuples to generate."""

    n_pairs: int = 2500
    """Number of tuples (Paper B: 2500 for training, a separate 2500-image hold-out set)."""
    no_action_fraction: float = 0.35
    """Share of no-action pairs (Paper B stacking: 35 %)."""
    seed: int = 0
    """Seed of the whole set: states, actions, noise and lighting."""
    render: StackRenderCfg = field(default_factory=StackRenderCfg)
    """How states become images (variant, size, noise)."""

    def __post_init__(self) -> None:
        if self.n_pairs < 1:
            raise ConfigError(f"n_pairs must be >= 1, got {self.n_pairs}")
        if not 0.0 <= self.no_action_fraction <= 1.0:
            raise ConfigError(
                f"no_action_fraction must be in [0, 1], got {self.no_action_fraction}"
            )


def generate_stacking_pairs(cfg: StackPairsCfg) -> tuple[np.ndarray, list[PairRecord]]:
    """Render ``cfg.n_pairs`` tuples.

    Returns:
        ``(images, pairs)``: ``(2 · n_pairs, S, S, 3)`` uint8 images (tuple ``k`` uses images
        ``2k`` and ``2k + 1``) and the records, whose ``s1``/``s2`` are the 3 × 3 grids
        flattened row-major (row 0 = ground, ``-1`` empty).
    """
    rng = np.random.default_rng(cfg.seed)
    states = all_states()
    n_no = round(cfg.n_pairs * cfg.no_action_fraction)
    flags = np.array([0] * n_no + [1] * (cfg.n_pairs - n_no))
    rng.shuffle(flags)
    size = cfg.render.image_size
    images = np.empty((2 * cfg.n_pairs, size, size, 3), np.uint8)
    pairs: list[PairRecord] = []
    for k, a in enumerate(flags):
        s1 = states[int(rng.integers(len(states)))]
        u: tuple[int, ...] = ()
        s2 = s1
        if a:
            actions = legal_actions(s1)
            u = actions[int(rng.integers(len(actions)))]
            s2 = apply(s1, u)
        seeds = rng.integers(2**62, size=2)
        images[2 * k] = render_state(s1, np.random.default_rng(seeds[0]), cfg.render)
        images[2 * k + 1] = render_state(s2, np.random.default_rng(seeds[1]), cfg.render)
        pairs.append(
            PairRecord(
                2 * k,
                2 * k + 1,
                int(a),
                tuple(u),
                state_to_grid(s1).ravel().tolist(),
                state_to_grid(s2).ravel().tolist(),
            )
        )
    return images, pairs


def write_stacking_dataset(
    out_dir: str | os.PathLike[str], cfg: StackPairsCfg, *, overwrite: bool = False
) -> Path:
    """Generate tuples with ``cfg`` and write them as a folder (task ``stacking-<variant>``)."""
    images, pairs = generate_stacking_pairs(cfg)
    meta = {
        "generator": "clothlab.analysis.lsr.stacking_pairs",
        "cfg": asdict(cfg),
        "state_encoding": "3x3 grid, row-major, row 0 = ground, -1 = empty",
        "u": "(pick_row, pick_col, release_row, release_col)",
    }
    return write_pair_dataset(
        out_dir,
        images,
        pairs,
        task=f"stacking-{cfg.render.variant}",
        seed=cfg.seed,
        meta=meta,
        overwrite=overwrite,
    )

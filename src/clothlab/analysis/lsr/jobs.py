"""The ``clothlab lsr`` commands as functions: datasets, training, and what they share.

One function per command (the CLI only parses flags and prints the returned summary):

- :func:`dataset_stacking_job` (``lsr dataset stacking``): a box-stacking pair-dataset folder.
- :func:`render_job` (``lsr render``): one stacking state as a PNG (a start or goal picture).
- :func:`train_job` (``lsr train``): a mapping model run folder (resumable).
- :func:`~clothlab.analysis.lsr.jobs_build.build_job` (``lsr build``),
  :func:`~clothlab.analysis.lsr.jobs_plan.plan_job` (``lsr plan``) and
  :func:`~clothlab.analysis.lsr.jobs_eval.eval_job` (``lsr eval``) live in their own modules.
- the folding task's jobs live in :mod:`~clothlab.analysis.lsr.jobs_fold`.

Shared here: :class:`LsrSummary`, the per-task defaults (:data:`TASK_DEFAULTS`), the stacking
state text form (``01|2|3``: columns left to right, box ids ground first, ``-`` for an empty
column). Opening a trained run and the other shared helpers live in
:mod:`~clothlab.analysis.lsr.jobs_run`.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from clothlab.analysis.lsr.jobs_run import write_png
from clothlab.errors import ConfigError, UnknownNameError

__all__ = [
    "TASK_DEFAULTS",
    "LsrSummary",
    "dataset_stacking_job",
    "format_state",
    "parse_state",
    "render_job",
    "stacking_variant",
    "task_defaults",
    "train_job",
]

TASK_DEFAULTS: dict[str, dict[str, Any]] = {
    "stacking-normal": {"c_max": 1, "tau_range": (0.0, 3.0), "directed": False, "apn_epochs": 500},
    "stacking-hard": {"c_max": 20, "tau_range": (0.0, 3.0), "directed": False, "apn_epochs": 500},
    "folding": {"c_max": 5, "tau_range": (0.0, 3.5), "directed": True, "apn_epochs": 2000},
}
"""Paper B's τ search settings per task; stacking moves are reversible, so undirected. APN
epochs: Paper B's 500, except for the simulated folding task, where 500 left the APN's pick
points up to 9.6 mm inside the corners and 6 of 25 noisy ``lsr fold`` runs failed on bunched
folds; trained 2000 epochs (53 s on this CPU) all 25 succeeded (docs/lsr.md, "Measured")."""
_OTHER_TASK = {"c_max": 1, "tau_range": (0.0, 3.0), "directed": True, "apn_epochs": 500}


@dataclass(frozen=True)
class LsrSummary:
    """What a command did, for its report on the terminal."""

    text: str
    """Lines for the terminal."""
    files: tuple[Path, ...]
    """The files or folders written."""
    ok: bool = True
    """False when the command ran but did not achieve its aim (``lsr plan``: no path)."""


def task_defaults(task: str | None) -> dict[str, Any]:
    """c_max, τ range, edge direction and APN epochs for a dataset's ``task``."""
    if task and task.startswith("folding"):
        return TASK_DEFAULTS["folding"]
    return TASK_DEFAULTS.get(task or "", _OTHER_TASK)


def stacking_variant(task: str | None) -> str | None:
    """``normal``/``hard`` for a ``stacking-<variant>`` task, else None."""
    if task and task.startswith("stacking-"):
        return task.removeprefix("stacking-")
    return None


def format_state(state: Any) -> str:
    """A stacking state as text: ``01|2|-`` (columns left to right, box ids ground first)."""
    return "|".join("".join(str(b) for b in col) or "-" for col in state)


def parse_state(text: str) -> tuple:
    """Inverse of :func:`format_state`; also accepts ``/`` between columns.

    Raises:
        ConfigError: Not three columns of box digits, or a state the stacking rules forbid.
    """
    from clothlab.analysis.lsr.stacking import check_state

    cols = text.strip().replace("/", "|").split("|")
    if len(cols) != 3 or not all(c == "-" or c.isdigit() for c in cols):
        raise ConfigError(
            f"a stacking state is three columns of box ids 0-3 (ground first) separated by "
            f"'|', '-' for an empty column, e.g. '01|2|3' or '012|3|-'; got {text!r}"
        )
    return check_state(tuple(tuple(int(ch) for ch in c.strip("-")) for c in cols))


def dataset_stacking_job(
    out: str | os.PathLike[str],
    *,
    variant: str = "normal",
    n_pairs: int = 2500,
    no_action_fraction: float = 0.35,
    image_size: int = 256,
    seed: int = 0,
    overwrite: bool = False,
    gain_range: tuple[float, float] | None = None,
    gradient_max: float | None = None,
    tint: float | None = None,
) -> LsrSummary:
    """Render box-stacking training tuples into a pair-dataset folder (``lsr dataset stacking``).

    Args:
        out: The folder to write (must not exist unless ``overwrite``).
        variant: ``normal`` or ``hard``.
        n_pairs: Tuples (Paper B: 2500).
        no_action_fraction: Share of no-action pairs (Paper B: 0.35).
        image_size: Image side [px] (Paper B: 256).
        seed: Seed of states, actions, noise and lighting.
        overwrite: Replace an existing folder.
        gain_range: Hard variant's light gain range (default: :class:`StackRenderCfg`'s).
        gradient_max: Hard variant's largest gain gradient (default: the same).
        tint: Hard variant's per-channel tint half-width (default: the same).

    Raises:
        ConfigError: A lighting setting given for the normal variant (it has fixed light).
    """
    from clothlab.analysis.lsr.stacking_pairs import StackPairsCfg, write_stacking_dataset
    from clothlab.analysis.lsr.stacking_render import StackRenderCfg

    light = {
        k: v
        for k, v in (("gain_range", gain_range), ("gradient_max", gradient_max), ("tint", tint))
        if v is not None
    }
    if light and variant != "hard":
        raise ConfigError(
            f"the lighting settings {sorted(light)} apply to the hard variant only; the normal "
            "variant has fixed light (add --variant hard)"
        )
    cfg = StackPairsCfg(
        n_pairs=n_pairs,
        no_action_fraction=no_action_fraction,
        seed=seed,
        render=StackRenderCfg(variant=variant, image_size=image_size, **light),
    )
    folder = write_stacking_dataset(out, cfg, overwrite=overwrite)
    m = json.loads((folder / "manifest.json").read_text(encoding="utf-8"))
    text = (
        f"wrote {folder}: {m['n_pairs']} tuples of task {m['task']} ({m['n_action']} action, "
        f"{m['n_no_action']} no-action), {m['n_images']} images of {image_size} px"
    )
    return LsrSummary(text, (folder,))


def render_job(
    state: str,
    out: str | os.PathLike[str],
    *,
    variant: str = "normal",
    image_size: int = 256,
    seed: int = 0,
) -> LsrSummary:
    """Render one stacking state (text form, see :func:`parse_state`) as a PNG."""
    from clothlab.analysis.lsr.stacking_render import StackRenderCfg, render_state

    s = parse_state(state)
    img = render_state(s, seed, StackRenderCfg(variant=variant, image_size=image_size))
    path = write_png(out, img)
    text = f"wrote {path}: state {format_state(s)} ({variant}, {image_size} px)"
    return LsrSummary(text, (path,))


def train_job(
    data_dir: str | os.PathLike[str],
    out: str | os.PathLike[str],
    *,
    kind: str = "vae",
    latent: int = 12,
    epochs: int = 500,
    preset: str | None = None,
    recipe: str = "clothlab",
    action_latent: str | None = None,
    width: int | None = None,
    batch_size: int = 64,
    device: str = "cpu",
    seed: int = 0,
    threads: int = 1,
    action_term: bool = True,
    beta_max: float | None = None,
    gamma: float | None = None,
    precision: str = "fp32",
    objective: str = "pairwise",
    temperature: float = 0.2,
    dm_fixed: float | None = None,
    resume: bool = True,
    progress: bool = True,
) -> LsrSummary:
    """Train a mapping model on a pair dataset (``lsr train``); resumes an interrupted run.

    The image size comes from the dataset's manifest. Other arguments map onto
    :class:`~clothlab.analysis.lsr.losses.LSRTrainCfg` and the model preset
    (:meth:`~clothlab.analysis.lsr.models.VAECfg.preset`); ``width`` overrides the preset's.
    ``recipe`` names a set of training choices (:data:`~clothlab.analysis.lsr.losses.
    TRAIN_RECIPES`); ``preset`` and ``action_latent`` default to the recipe's. ``beta_max`` and
    ``gamma`` default to Paper B's scaled to the image size
    (:func:`~clothlab.analysis.lsr.losses.pixel_scaled_weights`). ``objective`` and
    ``temperature``: :class:`~clothlab.analysis.lsr.losses.LSRTrainCfg`'s (``ntxent``: Paper E's
    CE-Siamese). ``dm_fixed`` holds d_m at that value all along (Paper E's PC-Siamese: 0.5)
    instead of Paper B's schedule from 0.
    """
    from clothlab.analysis.lsr.data import load_pair_dataset
    from clothlab.analysis.lsr.losses import (
        RECIPE_PRESETS,
        TRAIN_RECIPES,
        LSRTrainCfg,
        pixel_scaled_weights,
    )
    from clothlab.analysis.lsr.models import VAECfg
    from clothlab.analysis.lsr.train import train_mapping

    if recipe not in TRAIN_RECIPES:
        raise UnknownNameError("training recipe", recipe, TRAIN_RECIPES)
    preset = RECIPE_PRESETS[recipe] if preset is None else preset

    data = Path(data_dir).resolve()
    manifest = load_pair_dataset(data, verify=False).manifest
    overrides: dict[str, Any] = {
        "kind": kind,
        "latent_dim": latent,
        "image_size": int(manifest["image_shape"][0]),
    }
    if dm_fixed is not None and not dm_fixed > 0:
        raise ConfigError(f"a fixed d_m must be > 0, got {dm_fixed}")
    if width is not None:
        if VAECfg.preset(preset).arch != "resnet":
            raise ConfigError(
                f"--width sizes clothlab's ResNet; the {preset} preset is a fixed network "
                "(leave --width out, or pick --preset cpu or paper)"
            )
        overrides["width"] = width
    if epochs < 1 or batch_size < 1:
        raise ConfigError(f"epochs and batch size must be >= 1, got {epochs} and {batch_size}")
    scaled = pixel_scaled_weights(overrides["image_size"])
    beta_max = scaled[0] if beta_max is None else beta_max
    gamma = scaled[1] if gamma is None else gamma
    cfg = LSRTrainCfg(
        model=VAECfg.preset(preset, **overrides),
        epochs=epochs,
        batch_size=batch_size,
        device=device,
        seed=seed,
        threads=threads,
        use_action_term=action_term,
        beta_max=beta_max,
        gamma=gamma,
        precision=precision,
        objective=objective,
        temperature=temperature,
        **({} if dm_fixed is None else {"dm_start": dm_fixed, "dm_step": 0.0}),
        **{
            **TRAIN_RECIPES[recipe],
            **({} if action_latent is None else {"action_latent": action_latent}),
        },
    )
    run = train_mapping(data, cfg, out, resume=resume, progress=progress)
    info = run.info
    last = info["history"][-1] if info["history"] else {}
    text = (
        f"trained {kind} ({recipe} recipe, {preset} preset, {info['parameters']:,} parameters, "
        f"latent {latent}) on "
        f"{info['data']['n_pairs']} tuples of {info['data']['task']}: {info['epochs_done']} "
        f"epochs in {info['seconds']:.1f} s, final loss {last.get('loss', float('nan')):.4g}, "
        f"d_m {info['dm']:.2f}; wrote {Path(out) / 'model.json'} and model.pt"
    )
    return LsrSummary(text, (Path(out) / "model.json", Path(out) / "model.pt"))

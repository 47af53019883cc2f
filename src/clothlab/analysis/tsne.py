"""Two-dimensional t-SNE projections of the textile datasets, as in Paper D's Fig. D.6 and D.8.

:func:`tsne_embedding` projects every row (one repetition of one sample) of a
:class:`~clothlab.textile.datasets.Dataset` to 2-D with scikit-learn's ``TSNE``. Input: ``X``
``(N, T, C)`` is standardised **per channel** (each channel's mean and standard deviation over
all rows and time bins, so forces in N and torques in N·m weigh alike; a constant channel
becomes 0), then flattened to ``(N, T·C)``. PCA initialisation, ``learning_rate="auto"``,
Barnes–Hut. The result is reproducible for a seed; with PCA initialisation it hardly depends on
the seed at all (the start is the data's own principal plane), which is why the layout is stable
from run to run. The seed is recorded all the same.

Perplexity: t-SNE looks at about ``3 × perplexity`` neighbours of each point, so a perplexity
above ``(N − 1) / 3`` is clipped to that value, and the embedding's :attr:`TsneEmbedding.note`
says so. Fewer than :data:`MIN_ROWS` rows are refused.

:func:`plot_tsne` draws one point per repetition coloured by construction or material, with
per-class counts in the legend and the dataset's Paper D name in the title;
:func:`tsne_for_dataset` writes both colourings and the coordinates (``.npz``). scikit-learn and
matplotlib are imported only inside the functions that need them.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from clothlab.errors import ConfigError, UnknownNameError
from clothlab.platform.atomic import atomic_path
from clothlab.textile.datasets import TARGETS, Dataset, dataset_spec

__all__ = [
    "MIN_ROWS",
    "TsneEmbedding",
    "max_perplexity",
    "plot_tsne",
    "standardise_flat",
    "thesis_label",
    "tsne_embedding",
    "tsne_file_names",
    "tsne_for_dataset",
]

MIN_ROWS = 4
"""The fewest rows t-SNE is run on."""
_DPI = 100
_FIGSIZE_IN = (6.4, 5.2)


@dataclass(frozen=True, eq=False)
class TsneEmbedding:
    """A 2-D t-SNE projection of one dataset, row for row."""

    coords: np.ndarray
    """``(N, 2)`` float64 coordinates, row ``i`` for row ``i`` of the dataset (no unit)."""
    dataset: str
    """Registry name of the projected dataset."""
    perplexity: float
    """The perplexity used (after clipping)."""
    requested_perplexity: float
    """The perplexity asked for."""
    seed: int
    """``random_state`` of ``TSNE``."""
    note: str = ""
    """Why the perplexity was clipped; empty when it was not."""


def standardise_flat(X: np.ndarray) -> np.ndarray:
    """Standardise ``(N, T, C)`` per channel over rows and time, then flatten to ``(N, T·C)``.

    A channel with zero spread is centred only (it becomes all zeros). Returns float64.
    """
    X = np.asarray(X, dtype=np.float64)
    if X.ndim != 3:
        raise ConfigError(f"expected X of shape (N, T, C), got {X.shape}")
    mean = X.mean(axis=(0, 1), keepdims=True)
    std = X.std(axis=(0, 1), keepdims=True)
    std[std == 0.0] = 1.0
    return ((X - mean) / std).reshape(X.shape[0], -1)


def max_perplexity(n_rows: int) -> float:
    """The largest perplexity used for ``n_rows`` points: ``(n_rows − 1) / 3``."""
    return (n_rows - 1) / 3.0


def tsne_embedding(
    ds: Dataset,
    seed: int = 0,
    perplexity: float = 30.0,
    max_iter: int = 1000,
    threads: int | None = None,
) -> TsneEmbedding:
    """Project a dataset to 2-D with t-SNE (see the module docstring for the recipe).

    Args:
        ds: The dataset; every row becomes one point.
        seed: ``random_state`` of ``TSNE``; equal seeds give equal embeddings.
        perplexity: Effective number of neighbours, ``> 0``; clipped to ``(N − 1) / 3``.
        max_iter: Optimisation iterations (scikit-learn needs at least 250).
        threads: Cap on OpenMP/BLAS threads while fitting (``None``: scikit-learn's default,
            every core). On a busy machine 1 can be many times faster than oversubscribing.

    Returns:
        The :class:`TsneEmbedding`.

    Raises:
        ConfigError: Fewer than :data:`MIN_ROWS` rows, a non-positive perplexity, or
            ``max_iter < 250``.
    """
    from sklearn.manifold import TSNE
    from threadpoolctl import threadpool_limits

    n = len(ds)
    if n < MIN_ROWS:
        raise ConfigError(f"t-SNE needs at least {MIN_ROWS} rows; dataset {ds.name!r} has {n}")
    if not perplexity > 0:
        raise ConfigError(f"perplexity must be positive, got {perplexity!r}")
    if max_iter < 250:
        raise ConfigError(f"max_iter must be at least 250 (scikit-learn's minimum), got {max_iter}")
    used, note = float(perplexity), ""
    if used > max_perplexity(n):
        used = max_perplexity(n)
        note = f"perplexity {perplexity:g} is too large for {n} rows; used (N - 1) / 3 = {used:.3g}"
    tsne = TSNE(
        n_components=2,
        perplexity=used,
        init="pca",
        learning_rate="auto",
        max_iter=int(max_iter),
        random_state=int(seed),
    )
    with threadpool_limits(threads):
        coords = tsne.fit_transform(standardise_flat(ds.X)).astype(np.float64)
    return TsneEmbedding(coords, ds.name, used, float(perplexity), int(seed), note)


def thesis_label(name: str) -> str:
    """Paper D's name of a dataset as matplotlib mathtext, e.g. ``$D_{active}^{pull}$``."""
    thesis = dataset_spec(name).thesis_name
    m = re.fullmatch(r"D(?:_(\w+))?\^(\w+)", thesis)
    if m is None:  # pragma: no cover - every registry name matches
        return thesis
    sub = rf"_{{\mathrm{{{m.group(1)}}}}}" if m.group(1) else ""
    return rf"$D{sub}^{{\mathrm{{{m.group(2)}}}}}$"


def _coords_of(embedding: TsneEmbedding | np.ndarray, ds: Dataset) -> np.ndarray:
    coords = embedding.coords if isinstance(embedding, TsneEmbedding) else np.asarray(embedding)
    if coords.shape != (len(ds), 2):
        raise ConfigError(
            f"embedding has shape {coords.shape}; dataset {ds.name!r} needs ({len(ds)}, 2)"
        )
    return coords


def plot_tsne(
    embedding: TsneEmbedding | np.ndarray,
    ds: Dataset,
    path: str | Path,
    colour_by: str = "construction",
) -> Path:
    """Draw a t-SNE embedding as a PNG: one point per repetition, one colour per class.

    Colours follow the class vocabulary (``C0``, ``C1`` … by index of ``ds.classes``), so a
    class has the same colour in every figure. The legend gives each class's point count; the
    title names the dataset as Paper D does (e.g. :math:`D_{active}^{pull}`) and the colouring.

    Args:
        embedding: A :class:`TsneEmbedding` or an ``(N, 2)`` array, row for row of ``ds``.
        ds: The dataset that was projected (for the labels).
        path: Where the PNG goes (written atomically; folders created).
        colour_by: ``construction`` or ``material``.

    Returns:
        The written path.

    Raises:
        UnknownNameError: ``colour_by`` is not a label target.
        ConfigError: The embedding does not have one 2-D point per row of ``ds``.
    """
    if colour_by not in TARGETS:
        raise UnknownNameError("t-SNE colouring", str(colour_by), TARGETS)
    coords = _coords_of(embedding, ds)
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    fig = Figure(figsize=_FIGSIZE_IN, dpi=_DPI, layout="constrained")
    ax = fig.subplots()
    labels = ds.labels(colour_by)
    for k, name in enumerate(ds.classes(colour_by)):
        mask = labels == k
        if mask.any():
            label = f"{name} (n = {int(mask.sum())})"
            ax.scatter(*coords[mask].T, s=12, alpha=0.8, color=f"C{k % 10}", label=label)
    ax.legend(title=colour_by, loc="best", fontsize="small")
    ax.set_xlabel("t-SNE 1")
    ax.set_ylabel("t-SNE 2")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(f"t-SNE of {thesis_label(ds.name)} by {colour_by}")
    if isinstance(embedding, TsneEmbedding):
        fig.supxlabel(
            f"perplexity {embedding.perplexity:.3g}, seed {embedding.seed}, {len(ds)} points",
            fontsize="small",
        )
    out = Path(path)
    with atomic_path(out) as tmp:
        fig.savefig(tmp, format="png", dpi=_DPI)
    return out


def tsne_file_names(name: str) -> dict[str, str]:
    """The file names :func:`tsne_for_dataset` writes for dataset ``name``."""
    return {
        "construction": f"tsne-{name}-construction.png",
        "material": f"tsne-{name}-material.png",
        "coords": f"tsne-{name}.npz",
    }


def _save_npz(path: Path, emb: TsneEmbedding, ds: Dataset) -> None:
    with atomic_path(path) as tmp, open(tmp, "wb") as f:
        np.savez(
            f,
            coords=emb.coords,
            dataset=np.array(ds.name),
            perplexity=np.array(emb.perplexity),
            requested_perplexity=np.array(emb.requested_perplexity),
            seed=np.array(emb.seed),
            note=np.array(emb.note),
            sample_ids=np.asarray(ds.sample_ids, dtype=str),
            reps=np.asarray(ds.reps),
            y_material=np.asarray(ds.y_material),
            y_construction=np.asarray(ds.y_construction),
            materials=np.array(ds.materials),
            constructions=np.array(ds.constructions),
        )


def tsne_for_dataset(
    ds: Dataset,
    out_dir: str | Path,
    seed: int = 0,
    perplexity: float = 30.0,
    threads: int | None = None,
) -> dict[str, Path]:
    """Embed a dataset and write both colourings and the coordinates into ``out_dir``.

    Files (see :func:`tsne_file_names`): ``tsne-<name>-construction.png``,
    ``tsne-<name>-material.png`` and ``tsne-<name>.npz`` with ``coords`` ``(N, 2)``, the row
    identities (``sample_ids``, ``reps``), both label arrays and vocabularies, and ``dataset``,
    ``perplexity``, ``requested_perplexity``, ``seed``, ``note``.

    Args:
        ds: The dataset to project.
        out_dir: Folder for the three files (created if needed).
        seed: t-SNE seed.
        perplexity: Requested perplexity (clipped for small datasets, see
            :func:`tsne_embedding`).
        threads: Thread cap while fitting (see :func:`tsne_embedding`).

    Returns:
        ``{"construction": png, "material": png, "coords": npz}``.
    """
    emb = tsne_embedding(ds, seed=seed, perplexity=perplexity, threads=threads)
    names = tsne_file_names(ds.name)
    out = Path(out_dir)
    paths = {key: out / file for key, file in names.items()}
    for target in ("construction", "material"):
        plot_tsne(emb, ds, paths[target], colour_by=target)
    _save_npz(paths["coords"], emb, ds)
    return paths

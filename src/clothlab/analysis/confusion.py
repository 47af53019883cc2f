"""Confusion-matrix figures: counts and row-normalised percentages in every cell.

Convention (scikit-learn's): row ``i`` is the true class ``classes[i]``, column ``j`` the
predicted class, and entry ``(i, j)`` counts test examples of class ``i`` predicted as ``j``.
Each row is normalised by its total, so a cell's percentage is the share of that true class
predicted as the column's class and the diagonal is the per-class recall. The colour of a cell
is that share (0–100 %). matplotlib is imported only when drawing.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from clothlab.errors import ConfigError
from clothlab.platform.atomic import atomic_path

__all__ = ["check_confusion", "plot_confusion", "row_percent"]

_DPI = 100


def check_confusion(
    matrix: Sequence[Sequence[float]] | np.ndarray, classes: Sequence[str]
) -> np.ndarray:
    """Validate a confusion matrix against its class names; returns it as a float64 array.

    Raises:
        ConfigError: It is not square, its size differs from ``len(classes)``, it has negative
            or non-finite entries, or ``classes`` is empty.
    """
    m = np.asarray(matrix, dtype=np.float64)
    n = len(classes)
    if n == 0:
        raise ConfigError("a confusion matrix needs at least one class name")
    if m.shape != (n, n):
        raise ConfigError(
            f"confusion matrix has shape {m.shape}; {n} classes ({', '.join(classes)}) need "
            f"({n}, {n}), rows = true class, columns = predicted class"
        )
    if not np.isfinite(m).all() or (m < 0).any():
        raise ConfigError("confusion matrix entries must be finite counts ≥ 0")
    return m


def row_percent(matrix: Sequence[Sequence[float]] | np.ndarray) -> np.ndarray:
    """Each row as a percentage of its total; rows with no examples become NaN."""
    m = np.asarray(matrix, dtype=np.float64)
    totals = m.sum(axis=1, keepdims=True)
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(totals > 0, 100.0 * m / totals, np.nan)


def _count_text(value: float) -> str:
    return f"{int(value)}" if float(value).is_integer() else f"{value:.1f}"


def plot_confusion(
    matrix: Sequence[Sequence[float]] | np.ndarray,
    classes: Sequence[str],
    path: str | Path,
    title: str,
) -> Path:
    """Draw a confusion matrix as a PNG with counts and row percentages in each cell.

    Args:
        matrix: ``(K, K)`` counts, rows = true class, columns = predicted class (e.g. summed
            over splits).
        classes: The ``K`` class names, in index order.
        path: Where the PNG goes (written atomically; folders created).
        title: Figure title (e.g. ``"CNN, D_active^pull, material"``).

    Returns:
        The written path.

    Raises:
        ConfigError: See :func:`check_confusion`.
    """
    m = check_confusion(matrix, classes)
    pct = row_percent(m)
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    k = len(classes)
    side = 2.0 + 1.1 * k
    fig = Figure(figsize=(side + 1.2, side), dpi=_DPI, layout="constrained")
    ax = fig.subplots()
    image = ax.imshow(np.nan_to_num(pct), cmap="Blues", vmin=0.0, vmax=100.0)
    for i in range(k):
        for j in range(k):
            share = "–" if np.isnan(pct[i, j]) else f"{pct[i, j]:.1f} %"
            dark = not np.isnan(pct[i, j]) and pct[i, j] > 60.0
            colour = "white" if dark else "black"
            text = f"{_count_text(m[i, j])}\n{share}"
            ax.text(j, i, text, ha="center", va="center", color=colour, fontsize="small")
    ax.set_xticks(range(k), labels=list(classes), rotation=30, ha="right")
    ax.set_yticks(range(k), labels=list(classes))
    ax.set_xlabel("predicted class")
    ax.set_ylabel("true class")
    ax.set_title(title)
    fig.colorbar(image, ax=ax, label="share of true class [%]")
    out = Path(path)
    with atomic_path(out) as tmp:
        fig.savefig(tmp, format="png", dpi=_DPI)
    return out

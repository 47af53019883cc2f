"""Grad-CAM on the last convolution of the Paper D CNN: which F/T channel, when.

For an example and a class ``c``, let ``A_k`` (``k = 1 … 4``) be the feature maps of the last
convolution block (after its ReLU, as the dense head sees them), each ``(T', C)``: time ×
F/T channel, and ``G_k = ∂y_c / ∂A_k`` the gradients of the class logit. The four maps collapse
into one, ``L = ReLU(Σ_k α_k ⊙ A_k)``, ``(T', C)``, with the weights ``α_k`` chosen by
``pooling``:

- ``element`` (default): ``α_k = G_k`` position by position (the HiResCAM form of Grad-CAM).
  Paper D's head is a dense layer over the *flattened* maps, with its own weight for every
  (time, channel) position, so ``Σ_k G_k ⊙ A_k`` is exactly each position's share of the
  (locally linear) logit. Averaging the gradients first mixes positions with unrelated weights.
  Measured on synthetic data with all class evidence in one channel (4 seeds × 3 classes,
  held-out rows): ``element`` ranked that channel first in 12 of 12 cases, 2.8–8.8 × above
  any other channel; ``global`` in 7 of 12, mostly by a factor of about 1.1.
- ``channel``: ``α_k`` = the mean of ``G_k`` over time within each F/T column.
- ``global``: ``α_k`` = the mean of ``G_k`` over all positions — the original Grad-CAM.

Because every kernel is 5 × 1, column ``j`` of every convolution output is computed from input
column ``j`` only, so ``L[:, j]`` is the evidence found in F/T channel ``j`` (``active.Fz`` …);
with ``same`` padding ``T' = T`` and row ``t`` is time bin ``t``. (With ``valid`` padding the
``T − 16`` rows, centred on input bins ``8 … T − 9``, are linearly interpolated onto the ``T``
bins.) Each map is divided by its own maximum, so it lies in ``[0, 1]`` (all zeros when no
position supports the class), and is returned transposed, ``(C, T)``: rows = F/T channels, as
in Paper D's Fig. D.10 / D.11. Like every Grad-CAM, a map shows evidence *for* a class; a class
recognised by the *absence* of a feature (a weaker force) can get a faint or noisy map.

:func:`class_channel_importance` averages the maps over time and over the examples of each
(true) class: a class × channel table of mean importance.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from clothlab.analysis.cnn import TrainedCNN, torch_threads
from clothlab.errors import ConfigError, UnknownNameError
from clothlab.platform.atomic import atomic_path
from clothlab.textile.datasets import Dataset

__all__ = [
    "POOLINGS",
    "ChannelImportance",
    "class_channel_importance",
    "gradcam_maps",
    "save_gradcam_png",
]

_LAST_CONV_BLOCK = "relu4"  # the ReLU after conv4: Grad-CAM's feature maps A_k
POOLINGS: tuple[str, ...] = ("element", "channel", "global")
"""How the gradients weight the feature maps (see the module docstring)."""


def _class_indices(trained: TrainedCNN, x, class_index) -> np.ndarray:
    n = len(x)
    if class_index is None:
        return trained.predict_index(x)
    idx = np.broadcast_to(np.asarray(class_index, dtype=np.int64), (n,)).copy()
    if idx.size and (idx.min() < 0 or idx.max() >= len(trained.classes)):
        raise ConfigError(
            f"class indices must be in 0 … {len(trained.classes) - 1} "
            f"({', '.join(trained.classes)})"
        )
    return idx


def _to_bins(cam: np.ndarray, n_bins: int) -> np.ndarray:
    """``(N, T', C)`` → ``(N, n_bins, C)``: rows of a ``valid`` map placed on the input bins."""
    t_out = cam.shape[1]
    if t_out == n_bins:
        return cam
    centres = np.arange(t_out) + (n_bins - t_out) / 2.0
    bins = np.arange(n_bins)
    out = np.empty((cam.shape[0], n_bins, cam.shape[2]), dtype=cam.dtype)
    for i in range(cam.shape[0]):
        for j in range(cam.shape[2]):
            out[i, :, j] = np.interp(bins, centres, cam[i, :, j])
    return out


def _cam_batch(features, head, x, classes, pooling: str) -> np.ndarray:
    """``(B, T', C)`` un-normalised maps ``ReLU(Σ_k α_k A_k)`` of one batch."""
    import torch

    with torch.no_grad():
        a = features(x)
    a.requires_grad_(True)
    with torch.enable_grad():
        score = head(a).gather(1, classes[:, None]).sum()
        (grad,) = torch.autograd.grad(score, a)
    if pooling == "element":
        alpha = grad
    else:
        dims = (2,) if pooling == "channel" else (2, 3)  # time (per F/T column) or time × columns
        alpha = grad.mean(dim=dims, keepdim=True)  # (B, 4, 1, C) or (B, 4, 1, 1)
    return torch.relu((alpha * a).sum(dim=1)).detach().numpy()


def gradcam_maps(
    trained: TrainedCNN,
    data: Dataset | np.ndarray,
    class_index: int | Sequence[int] | np.ndarray | None = None,
    batch_size: int = 256,
    pooling: str = "element",
) -> np.ndarray:
    """Grad-CAM maps of ``data`` for one class per example.

    Args:
        trained: The trained CNN.
        data: A dataset of the model's channels or an ``(N, T, C)`` array of raw traces.
        class_index: The class each map explains (index into ``trained.classes``): one for all,
            one per example, or ``None`` for each example's predicted class.
        batch_size: Examples per backward pass.
        pooling: ``element`` (gradient × activation per position), ``channel`` (gradients
            averaged over time per F/T column) or ``global`` (averaged over all positions, the
            original Grad-CAM); see the module docstring.

    Raises:
        UnknownNameError: ``pooling`` is not one of :data:`POOLINGS`.
        ConfigError: A class index is out of range.

    Returns:
        ``(N, C, T)`` float32 maps in ``[0, 1]``: F/T channel × time bin.
    """
    import torch

    if pooling not in POOLINGS:
        raise UnknownNameError("Grad-CAM pooling", str(pooling), POOLINGS)
    x = trained.inputs(data)
    classes = torch.from_numpy(_class_indices(trained, data, class_index))
    names = [name for name, _ in trained.model.named_children()]
    cut = names.index(_LAST_CONV_BLOCK) + 1
    features, head = trained.model[:cut], trained.model[cut:]
    parts = []
    with torch_threads(trained.cfg.threads):
        for i in range(0, len(x), batch_size):
            b = slice(i, i + batch_size)
            parts.append(_cam_batch(features, head, x[b], classes[b], pooling))
    if not parts:
        return np.zeros((0, len(trained.channels), trained.n_bins), np.float32)
    cam = _to_bins(np.concatenate(parts).astype(np.float64), trained.n_bins)
    peak = cam.max(axis=(1, 2), keepdims=True)
    cam = np.divide(cam, peak, out=np.zeros_like(cam), where=peak > 0)
    return cam.transpose(0, 2, 1).astype(np.float32)


@dataclass(frozen=True, eq=False)
class ChannelImportance:
    """Mean Grad-CAM importance per (true) class and F/T channel."""

    classes: tuple[str, ...]
    """Rows of :attr:`table`."""
    channels: tuple[str, ...]
    """Columns of :attr:`table`."""
    table: np.ndarray
    """``(K, C)`` mean over the class's examples and time of the maps (0–1; NaN: no examples)."""
    counts: np.ndarray
    """``(K,)`` examples averaged per class."""

    def top_channel(self, cls: str) -> str:
        """The channel with the largest importance for class ``cls``."""
        return self.channels[int(np.nanargmax(self.table[self.classes.index(cls)]))]

    def to_dict(self) -> dict:
        """``{"classes", "channels", "importance": K × C list, "counts"}`` (NaN → None)."""
        table = [[None if np.isnan(v) else float(v) for v in row] for row in self.table]
        return {
            "classes": list(self.classes),
            "channels": list(self.channels),
            "importance": table,
            "counts": self.counts.tolist(),
        }


def class_channel_importance(
    trained: TrainedCNN,
    data: Dataset | np.ndarray,
    labels: Sequence[int] | np.ndarray | None = None,
    correct_only: bool = False,
    pooling: str = "element",
) -> ChannelImportance:
    """Class × channel table: mean Grad-CAM importance of each channel for each true class.

    Each example's map explains its true class; the table averages the maps over time and over
    the examples of each class.

    Args:
        trained: The trained CNN.
        data: A dataset (its labels of ``trained.target`` are used) or an ``(N, T, C)`` array.
        labels: The true class index of each row (needed for an array; overrides a dataset's).
        correct_only: Average only the examples the CNN classifies right (as Paper D shows).
        pooling: As for :func:`gradcam_maps`.

    Raises:
        ConfigError: An array without ``labels``, or labels of the wrong length.
    """
    if labels is None:
        if not isinstance(data, Dataset):
            raise ConfigError("give the true labels of an array (a Dataset carries its own)")
        labels = data.labels(trained.target)
    y = np.asarray(labels, dtype=np.int64)
    n = len(data) if isinstance(data, Dataset) else len(np.asarray(data))
    if y.shape != (n,):
        raise ConfigError(f"need one label per row ({n}), got shape {y.shape}")
    maps = gradcam_maps(trained, data, y, pooling=pooling)
    keep = trained.predict_index(data) == y if correct_only else np.ones(n, dtype=bool)
    per_example = maps.mean(axis=2)  # (N, C): mean over time
    K = len(trained.classes)
    table = np.full((K, per_example.shape[1]), np.nan)
    counts = np.zeros(K, dtype=np.int64)
    for k in range(K):
        sel = keep & (y == k)
        counts[k] = int(sel.sum())
        if counts[k]:
            table[k] = per_example[sel].mean(axis=0)
    return ChannelImportance(tuple(trained.classes), tuple(trained.channels), table, counts)


def save_gradcam_png(
    cam: np.ndarray,
    channels: Sequence[str],
    path: str | Path,
    title: str | None = None,
    window_s: float | None = None,
) -> Path:
    """Draw one ``(C, T)`` map as a heat map, rows = F/T channels (Paper D Fig. D.10 / D.11).

    Args:
        cam: A map of :func:`gradcam_maps` (values 0–1).
        channels: The row labels, one per channel.
        path: The PNG to write (atomically).
        title: Figure title.
        window_s: If given, the time axis is labelled in seconds over this window, else in bins.

    Returns:
        ``path``.
    """
    from matplotlib.figure import Figure

    cam = np.asarray(cam, dtype=np.float64)
    if cam.ndim != 2 or cam.shape[0] != len(channels):
        raise ConfigError(f"need a (channels, time) map with {len(channels)} rows, got {cam.shape}")
    t_end = float(window_s) if window_s else float(cam.shape[1])
    fig = Figure(figsize=(8.0, 0.35 * len(channels) + 1.4), dpi=100, layout="constrained")
    ax = fig.add_subplot()
    im = ax.imshow(cam, aspect="auto", cmap="jet", vmin=0.0, vmax=1.0, interpolation="nearest",
                   extent=(0.0, t_end, len(channels) - 0.5, -0.5))  # fmt: skip
    ax.set_yticks(range(len(channels)), labels=list(channels))
    ax.set_xlabel("time [s]" if window_s else "time bin")
    if title:
        ax.set_title(title)
    fig.colorbar(im, ax=ax, label="importance")
    path = Path(path)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format="png")
    return path

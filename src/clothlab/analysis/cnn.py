"""The CNN of Paper D: 5 × 1 convolutions along time, one F/T channel per column.

Input ``(N, 1, T, C)``: one image per example, time (``T = 150`` bins) along the height and the
``C`` F/T channels (6, or 12 for both arms) along the width. Four ``Conv2d`` layers with 5 × 1
kernels and 24, 12, 8, 4 output maps, each followed by ReLU; flatten; ``Linear(4·T'·C, 48)``,
ReLU; ``Linear(48, n_classes)`` (logits; softmax gives the class probabilities). A 5 × 1 kernel
never mixes two columns, so every convolution output column belongs to one F/T channel.

Padding: ``same`` by default — two zero bins above and below each layer's input, so every layer
keeps all ``T`` bins (``T' = T``) and Grad-CAM maps land on the input bins one to one; the zero
padding touches only the first and last two bins of each layer. ``valid`` (no padding, as a
plain ``Conv2d`` does; ``T' = T − 16``) is available through :attr:`CNNCfg.padding`.

Training (:func:`train_cnn`): inputs standardised per channel with the mean and standard
deviation of the fitting rows (over examples and time); AdamW on the cross-entropy; a
validation part of whole samples drawn from the training rows only; early stopping on the
validation loss, keeping the weights of the best epoch. Runs are repeatable: the seed fixes the
initial weights, the validation part and the batch order, and torch's deterministic algorithms
are switched on during training (the global torch RNG and settings are restored afterwards).
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np

from clothlab.analysis.textile_data import (
    SplitAccuracy,
    check_model_input,
    check_split_settings,
    evaluate_splits,
    repeated_splits,
)
from clothlab.analysis.torch_threads import torch_threads
from clothlab.errors import ConfigError, UnknownNameError
from clothlab.textile.datasets import Dataset, split_by_sample

__all__ = [
    "CONV_CHANNELS",
    "HIDDEN_UNITS",
    "KERNEL",
    "CNNCfg",
    "CNNResult",
    "Normaliser",
    "TrainedCNN",
    "build_cnn",
    "cnn_accuracy",
    "torch_device",
    "torch_threads",
    "train_cnn",
]

CONV_CHANNELS: tuple[int, ...] = (24, 12, 8, 4)
"""Output feature maps of the four convolutions (Paper D)."""
KERNEL: tuple[int, int] = (5, 1)
"""Convolution kernel: 5 time bins × 1 channel."""
HIDDEN_UNITS = 48
"""Units of the fully connected hidden layer."""
PADDINGS: tuple[str, ...] = ("same", "valid")


@dataclass(frozen=True)
class CNNCfg:
    """How the CNN is trained and evaluated.

    Sized for a CPU: on one thread an epoch over the ~650 fitting rows of a full dataset takes
    about 0.6–1.5 s (6 or 12 channels), so a split takes at most about a minute and a half; a
    CUDA device (``device="cuda"``) took 0.2 s per epoch for 12 channels on an H100.
    """

    epochs: int = 60
    """Most passes over the fitting rows."""
    batch_size: int = 32
    """Examples per optimiser step."""
    lr: float = 1e-3
    """AdamW learning rate."""
    weight_decay: float = 1e-4
    """AdamW decoupled weight decay (per step, relative to the learning rate)."""
    patience: int = 10
    """Stop after this many epochs without a lower validation loss (0: never stop early)."""
    val_fraction: float = 0.1
    """Share of the training samples held out for early stopping (0: none, train all epochs)."""
    splits: int = 5
    """Repeated sample-level train/test splits for :func:`cnn_accuracy`."""
    test_fraction: float = 0.1
    """Share of the samples in each test side (Paper D: 90/10)."""
    seed: int = 0
    """Seed of the splits, initial weights and batch order."""
    stratify: str | None = "textile_class"
    """What test and validation splits are stratified on."""
    device: str = "cpu"
    """Where to train: ``cpu``, ``cuda`` or ``cuda:N``."""
    padding: str = "same"
    """Convolution padding: ``same`` (keep all time bins) or ``valid`` (none)."""
    threads: int = 1
    """torch CPU threads while training and predicting (0: torch's default). One thread is
    fastest for this small network on a shared CPU (two threads fighting another process were
    25× slower per step) and keeps CPU results independent of the core count."""

    def __post_init__(self) -> None:
        for name, least in (("epochs", 1), ("batch_size", 1), ("patience", 0), ("threads", 0)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < least:
                raise ConfigError(f"CNN {name} must be a whole number ≥ {least}, got {v!r}")
        if not float(self.lr) > 0 or float(self.weight_decay) < 0:
            raise ConfigError(f"need lr > 0, weight_decay ≥ 0; got {self.lr}, {self.weight_decay}")
        if not 0.0 <= float(self.val_fraction) < 1.0:
            raise ConfigError(f"val_fraction must be in [0, 1), got {self.val_fraction!r}")
        check_split_settings(self.splits, self.test_fraction, self.stratify)
        if self.padding not in PADDINGS:
            raise UnknownNameError("convolution padding", str(self.padding), PADDINGS)
        dev = str(self.device)
        if not (dev == "cpu" or dev == "cuda" or (dev.startswith("cuda:") and dev[5:].isdigit())):
            raise ConfigError(f"device must be 'cpu', 'cuda' or 'cuda:N', got {self.device!r}")


def torch_device(name: str) -> Any:
    """The ``torch.device`` called ``name``; a clear error if CUDA is asked for but absent."""
    import torch

    if name.startswith("cuda") and not torch.cuda.is_available():
        raise ConfigError(
            f"device {name!r} was asked for, but this torch ({torch.__version__}) sees no CUDA "
            "device; use device='cpu' (the default)"
        )
    return torch.device(name)


@dataclass(frozen=True, eq=False)
class Normaliser:
    """Per-channel standardisation ``(x − mean) / std`` over examples and time."""

    mean: np.ndarray
    """``(C,)`` float32 channel means of the fitting rows [the channel's unit]."""
    std: np.ndarray
    """``(C,)`` float32 channel standard deviations (0 → 1)."""

    @classmethod
    def fit(cls, X: np.ndarray) -> Normaliser:
        """Fit on ``(N, T, C)`` traces."""
        X = np.asarray(X, dtype=np.float64)
        mean, std = X.mean(axis=(0, 1)), X.std(axis=(0, 1))
        std[std == 0] = 1.0
        return cls(mean.astype(np.float32), std.astype(np.float32))

    def apply(self, X: np.ndarray) -> np.ndarray:
        """Standardised ``(N, T, C)`` float32."""
        return ((np.asarray(X, dtype=np.float32) - self.mean) / self.std).astype(np.float32)


def build_cnn(n_bins: int, n_channels: int, n_classes: int, padding: str = "same") -> Any:
    """The Paper D network as a ``torch.nn.Sequential`` (``conv1`` … ``conv4``, ``fc``, ``out``)."""
    from collections import OrderedDict

    from torch import nn

    pad = (KERNEL[0] // 2, 0) if padding == "same" else (0, 0)
    layers: OrderedDict[str, nn.Module] = OrderedDict()
    c_in, t = 1, n_bins
    for i, c_out in enumerate(CONV_CHANNELS, start=1):
        layers[f"conv{i}"] = nn.Conv2d(c_in, c_out, KERNEL, padding=pad)
        layers[f"relu{i}"] = nn.ReLU()
        c_in, t = c_out, t + 2 * pad[0] - (KERNEL[0] - 1)
    if t < 1:
        raise ConfigError(f"{n_bins} time bins are too few for four 5 × 1 'valid' convolutions")
    layers["flatten"] = nn.Flatten()
    layers["fc"] = nn.Linear(CONV_CHANNELS[-1] * t * n_channels, HIDDEN_UNITS)
    layers["relu_fc"] = nn.ReLU()
    layers["out"] = nn.Linear(HIDDEN_UNITS, n_classes)
    return nn.Sequential(layers)


@dataclass(frozen=True, eq=False)
class TrainedCNN:
    """A trained CNN (on the CPU, in eval mode) with what it needs to predict."""

    model: Any
    """The ``torch.nn.Sequential`` of :func:`build_cnn`."""
    normaliser: Normaliser
    classes: tuple[str, ...]
    """The target's vocabulary, in output order."""
    dataset: str
    action: str
    target: str
    channels: tuple[str, ...]
    """The dataset channels it takes, in order."""
    n_bins: int
    cfg: CNNCfg
    seed: int = 0
    """The seed this model was trained with (``cfg.seed``, or the split's seed)."""
    history: tuple[dict, ...] = ()
    """Per epoch: ``epoch``, ``train_loss``, ``val_loss``, ``val_accuracy`` (None without
    validation)."""
    best_epoch: int = 0
    """The epoch (0-based) whose weights were kept."""
    training_samples: tuple[str, ...] = ()
    validation_samples: tuple[str, ...] = ()

    kind: ClassVar[str] = "cnn"
    """What kind of model this is (``model.json``'s ``kind``)."""

    def inputs(self, data: Dataset | np.ndarray) -> Any:
        """Standardised ``(N, 1, T, C)`` float32 CPU tensor of a dataset or an array."""
        import torch

        what = f"CNN for {self.target} on {self.dataset}"
        X = check_model_input(data, self.channels, self.n_bins, self.action, what)
        return torch.from_numpy(self.normaliser.apply(X)).unsqueeze(1)

    def logits(self, data: Dataset | np.ndarray, batch_size: int = 256) -> np.ndarray:
        """``(N, n_classes)`` float32 logits."""
        import torch

        x = self.inputs(data)
        with torch.no_grad(), torch_threads(self.cfg.threads):
            parts = [self.model(x[i : i + batch_size]) for i in range(0, len(x), batch_size)]
        return torch.cat(parts).numpy() if parts else np.zeros((0, len(self.classes)), np.float32)

    def predict_index(self, data: Dataset | np.ndarray) -> np.ndarray:
        """``(N,)`` indices into :attr:`classes`."""
        return np.argmax(self.logits(data), axis=1).astype(np.int64)

    def predict(self, data: Dataset | np.ndarray) -> np.ndarray:
        """``(N,)`` predicted class names."""
        return np.asarray(self.classes)[self.predict_index(data)]


@contextmanager
def _repeatable(seed: int, threads: int):
    """Seed torch's CPU RNG, enable deterministic algorithms, set threads; restore all after."""
    import torch

    prev, prev_warn = (
        torch.are_deterministic_algorithms_enabled(),
        torch.is_deterministic_algorithms_warn_only_enabled(),
    )
    with torch.random.fork_rng(devices=[]), torch_threads(threads):
        torch.manual_seed(seed)
        torch.use_deterministic_algorithms(True, warn_only=True)
        try:
            yield
        finally:
            torch.use_deterministic_algorithms(prev, warn_only=prev_warn)


def _fit_and_val(ds: Dataset, rows: np.ndarray, cfg: CNNCfg, seed: int):
    """Split training ``rows`` into fitting and validation rows by sample (train only)."""
    if cfg.val_fraction == 0 or len(np.unique(ds.sample_ids[rows])) < 2:
        return rows, rows[:0]
    fit, val = split_by_sample(ds.subset(rows), cfg.val_fraction, seed, cfg.stratify)
    return rows[fit], rows[val]


def _epoch(model, opt, loss_fn, x, y, batch_size, gen) -> float:
    import torch

    model.train()
    total = 0.0
    for b in torch.randperm(len(x), generator=gen).split(batch_size):
        bx, by = x[b.to(x.device)], y[b.to(y.device)]
        opt.zero_grad()
        loss = loss_fn(model(bx), by)
        loss.backward()
        opt.step()
        total += float(loss.detach()) * len(b)
    return total / len(x)


def _evaluate(model, loss_fn, x, y) -> tuple[float, float]:
    import torch

    model.eval()
    with torch.no_grad():
        out = model(x)
        return float(loss_fn(out, y)), float((out.argmax(1) == y).float().mean())


def _fit_epochs(model, fit, val, cfg: CNNCfg, seed: int) -> tuple[list[dict], int]:
    """Train ``model`` in place on ``fit = (x, y)``; keep the epoch of least loss on ``val``."""
    import torch

    opt = torch.optim.AdamW(model.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    loss_fn, gen = torch.nn.CrossEntropyLoss(), torch.Generator().manual_seed(seed)
    history, best, best_epoch, best_state = [], np.inf, 0, None
    for epoch in range(cfg.epochs):
        train_loss = _epoch(model, opt, loss_fn, *fit, cfg.batch_size, gen)
        val_loss, val_acc = _evaluate(model, loss_fn, *val) if len(val[0]) else (None, None)
        history.append(
            {
                "epoch": epoch,
                "train_loss": train_loss,
                "val_loss": val_loss,
                "val_accuracy": val_acc,
            }
        )
        if val_loss is None or val_loss < best:  # without validation: keep the last epoch
            best, best_epoch = (np.inf if val_loss is None else val_loss), epoch
            best_state = copy.deepcopy(model.state_dict())
        elif cfg.patience and epoch - best_epoch >= cfg.patience:
            break
    model.load_state_dict(best_state)
    return history, best_epoch


def train_cnn(
    ds: Dataset,
    target: str,
    cfg: CNNCfg | None = None,
    train_idx: np.ndarray | Sequence[int] | None = None,
    seed: int | None = None,
) -> TrainedCNN:
    """Train the CNN on ``train_idx`` (default: every row) of ``ds`` for ``target``.

    Args:
        ds: The dataset.
        target: ``material`` or ``construction``.
        cfg: Training settings.
        train_idx: The training rows; the validation part is drawn from these, by sample.
        seed: Overrides ``cfg.seed`` for this run (used per split by :func:`cnn_accuracy`).

    Raises:
        UnknownNameError: Unknown target.
        ConfigError: CUDA was asked for but is not available.
    """
    import torch

    cfg = cfg or CNNCfg()
    seed = cfg.seed if seed is None else int(seed)
    classes, y_all = ds.classes(target), ds.labels(target)
    device = torch_device(cfg.device)
    rows = np.arange(len(ds)) if train_idx is None else np.asarray(train_idx, dtype=np.int64)
    fit, val = _fit_and_val(ds, rows, cfg, seed)
    norm = Normaliser.fit(ds.X[fit])

    def tensors(r):
        x = torch.from_numpy(norm.apply(ds.X[r])).unsqueeze(1).to(device)
        return x, torch.from_numpy(np.asarray(y_all[r], dtype=np.int64)).to(device)

    with _repeatable(seed, cfg.threads):
        model = build_cnn(ds.n_bins, ds.X.shape[2], len(classes), cfg.padding).to(device)
        history, best_epoch = _fit_epochs(model, tensors(fit), tensors(val), cfg, seed)
    return TrainedCNN(
        model=model.cpu().eval(),
        normaliser=norm,
        classes=tuple(classes),
        dataset=ds.name,
        action=ds.action,
        target=target,
        channels=tuple(ds.channels),
        n_bins=ds.n_bins,
        cfg=cfg,
        seed=seed,
        history=tuple(history),
        best_epoch=best_epoch,
        training_samples=tuple(sorted(set(ds.sample_ids[fit].tolist()))),
        validation_samples=tuple(sorted(set(ds.sample_ids[val].tolist()))),
    )


CNNResult = SplitAccuracy
"""The result of :func:`cnn_accuracy` (a :class:`~clothlab.analysis.textile_data.SplitAccuracy`;
``signals`` are all the dataset's channels, ``best_epochs`` the kept epoch of each split)."""


def cnn_accuracy(
    ds: Dataset,
    target: str,
    cfg: CNNCfg | None = None,
    on_model: Callable[[int, TrainedCNN], None] | None = None,
) -> CNNResult:
    """Mean test accuracy of the CNN over ``cfg.splits`` sample-level 90/10 splits.

    Split ``k`` trains with seed ``cfg.seed + k``; its validation part comes from its
    training side only.

    Args:
        ds: The dataset.
        target: ``material`` or ``construction``.
        cfg: Training and evaluation settings.
        on_model: Called as ``on_model(k, model)`` with each split's trained model, before it
            is scored (e.g. to keep split 0's model for Grad-CAM on its held-out rows).
    """
    cfg = cfg or CNNCfg()
    ds.labels(target)  # refuse an unknown target before any work
    splits = repeated_splits(ds, cfg.splits, cfg.test_fraction, cfg.seed, cfg.stratify)

    def fit(train: np.ndarray, k: int) -> TrainedCNN:
        model = train_cnn(ds, target, cfg, train, seed=cfg.seed + k)
        if on_model is not None:
            on_model(k, model)
        return model

    return evaluate_splits(ds, target, splits, fit, "cnn", tuple(ds.channels))

"""Linear SVM on F/T signals, as in Paper D's Table D.1.

A *signal* is one F/T channel name of :data:`~clothlab.textile.traces.CHANNELS` (``Fz``). On a
one-arm dataset it selects that channel; on a two-arm dataset (``pull``, ``twist``) it selects
that channel of both arms. A full channel name (``passive.Fz``) selects just that channel;
``None`` or ``"all"`` selects every channel. The features of one example are its selected
channels' 150 time bins side by side (``150 · k`` values), each standardised with the mean and
standard deviation of the training rows only (a constant feature gets scale 1).

Classifier: scikit-learn's ``SVC(kernel="linear")`` (libsvm; hinge loss, one-vs-one for the
three materials) — the linear-kernel SVM Paper D names. It is chosen over ``LinearSVC``
(liblinear, one-vs-rest) because one-vs-rest cannot single out a class that lies *between* two
others along a signal — cotton's pull force between wool's and polyester's, say — while every
one-vs-one pair still can: on a synthetic Fz ramp of that kind one-vs-rest scored 0.73 and
one-vs-one 1.0. libsvm is also deterministic (no random coordinate order). A linear SVC is
still one affine map per class pair, so a trained model is kept as plain arrays (npz + JSON, no
pickle): pair ``(i, j)`` votes for ``i`` when ``z·w + b > 0``, else for ``j``, and the class
with most votes wins (ties: the lower index) — libsvm's rule, which matched scikit-learn's
``predict`` on 200 random problems, ties included. scikit-learn is used only to fit; every
prediction, fresh or loaded, goes through :meth:`SVMModel.predict_index`. Cost: a fit on the
~720 training rows of a full dataset takes 0.1–1 s (slowest on channels without class signal),
so :func:`svm_table` with 10 splits takes one to two minutes per dataset on one CPU core.

Evaluation (:func:`svm_accuracy`): ``splits`` sample-level splits of
:func:`~clothlab.analysis.textile_data.repeated_splits` (whole samples on one side, 10 % of the
samples in test), one model per split; the result is the mean and spread of the test accuracies
and the summed confusion matrix.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import ClassVar

import numpy as np

from clothlab.analysis.textile_data import (
    SplitAccuracy,
    check_model_input,
    check_split_settings,
    evaluate_splits,
    repeated_splits,
)
from clothlab.errors import ConfigError, UnknownNameError
from clothlab.textile.datasets import Dataset, DatasetError
from clothlab.textile.traces import CHANNELS

__all__ = [
    "SIGNAL_ROWS",
    "SVMCfg",
    "SVMModel",
    "SVMResult",
    "fit_svm",
    "resolve_signals",
    "svm_accuracy",
    "svm_table",
]

SIGNAL_ROWS: tuple[str, ...] = (*CHANNELS, "all")
"""The rows of Table D.1: each F/T signal alone, then all together."""


@dataclass(frozen=True)
class SVMCfg:
    """How the linear SVM is trained and evaluated."""

    C: float = 1.0
    """Inverse regularisation strength (dimensionless; larger fits the training rows harder)."""
    splits: int = 10
    """Repeated sample-level train/test splits whose test accuracies are averaged."""
    test_fraction: float = 0.1
    """Share of the samples in each test side (Paper D: 90/10)."""
    seed: int = 0
    """Seed of the split seeds."""
    stratify: str | None = "textile_class"
    """What splits are stratified on; ``textile_class`` puts every material and every
    construction in each test side (one sample of each class with 40 samples)."""

    def __post_init__(self) -> None:
        if not float(self.C) > 0.0:
            raise ConfigError(f"SVM C must be > 0, got {self.C!r}")
        check_split_settings(self.splits, self.test_fraction, self.stratify)


def resolve_signals(
    channels: Sequence[str], signals: str | Sequence[str] | None
) -> tuple[int, ...]:
    """Indices into ``channels`` of the selected signals (see the module docstring).

    Raises:
        UnknownNameError: A name is neither an F/T signal, a channel of ``channels`` nor
            ``all``.
    """
    channels = tuple(channels)
    if signals is None or signals == "all":
        return tuple(range(len(channels)))
    names = (signals,) if isinstance(signals, str) else tuple(signals)
    picked: list[int] = []
    for name in names:
        if name in channels:
            hits = [channels.index(name)]
        else:
            hits = [i for i, ch in enumerate(channels) if ch.rsplit(".", 1)[-1] == name]
        if not hits:
            raise UnknownNameError("F/T signal", str(name), (*CHANNELS, *channels, "all"))
        picked.extend(i for i in hits if i not in picked)
    if not picked:
        raise ConfigError("no signals selected; name at least one of " + ", ".join(CHANNELS))
    return tuple(sorted(picked))


@dataclass(frozen=True, eq=False)
class SVMModel:
    """A trained linear SVM: standardisation and one affine map per class pair (read-only)."""

    dataset: str
    """Name of the dataset it was trained on."""
    action: str
    """``pull`` or ``twist``."""
    target: str
    """``material`` or ``construction``."""
    classes: tuple[str, ...]
    """The class names it predicts (those present in training, in label order); the class
    pairs of :attr:`coef` index this tuple."""
    dataset_channels: tuple[str, ...]
    """Channels of the dataset it takes (all of them, in order)."""
    channels: tuple[str, ...]
    """The channels it uses (the selected signals)."""
    n_bins: int
    """Time bins per channel."""
    mean: np.ndarray
    """``(F,)`` float64 feature means of the training rows."""
    scale: np.ndarray
    """``(F,)`` float64 feature standard deviations of the training rows (0 → 1)."""
    coef: np.ndarray
    """``(P, F)`` float64 weights on standardised features, one row per class pair ``(i, j)``,
    ``i < j``, in order (0, 1), (0, 2), …, (1, 2), …; ``P = 1`` for two classes."""
    intercept: np.ndarray
    """``(P,)`` float64 offsets."""
    cfg: SVMCfg
    """The configuration it was trained with."""
    training_samples: tuple[str, ...] = ()
    """The textile samples whose repetitions it was trained on."""

    kind: ClassVar[str] = "svm"
    """What kind of model this is (``model.json``'s ``kind``)."""

    def features(self, data: Dataset | np.ndarray) -> np.ndarray:
        """Standardised ``(N, F)`` features of a dataset or an ``(N, bins, C)`` array."""
        what = f"SVM for {self.target} on {self.dataset}"
        X = check_model_input(data, self.dataset_channels, self.n_bins, self.action, what)
        idx = [self.dataset_channels.index(ch) for ch in self.channels]
        return (_flat(X, idx) - self.mean) / self.scale

    def decision_function(self, data: Dataset | np.ndarray) -> np.ndarray:
        """``(N, P)`` pairwise decision values ``z·Wᵀ + b``."""
        return self.features(data) @ self.coef.T + self.intercept

    def predict_index(self, data: Dataset | np.ndarray) -> np.ndarray:
        """``(N,)`` indices into :attr:`classes` by one-vs-one vote (see the module docstring).

        With two classes, scikit-learn's sign convention holds: positive → the second class.
        """
        d = self.decision_function(data)
        k = len(self.classes)
        if k == 2:
            return (d[:, 0] > 0).astype(np.int64)
        votes = np.zeros((len(d), k), dtype=np.int64)
        rows = np.arange(len(d))
        pairs = [(i, j) for i in range(k) for j in range(i + 1, k)]
        for p, (i, j) in enumerate(pairs):
            np.add.at(votes, (rows, np.where(d[:, p] > 0, i, j)), 1)
        return np.argmax(votes, axis=1).astype(np.int64)

    def predict(self, data: Dataset | np.ndarray) -> np.ndarray:
        """``(N,)`` predicted class names."""
        return np.asarray(self.classes)[self.predict_index(data)]


def _flat(X: np.ndarray, idx: Sequence[int]) -> np.ndarray:
    """``(N, bins · k)`` float64: the selected channels' time bins side by side."""
    sel = np.asarray(X, dtype=np.float64)[:, :, list(idx)]
    return sel.transpose(0, 2, 1).reshape(sel.shape[0], -1)


def _fit(ds: Dataset, target: str, idx: tuple[int, ...], rows: np.ndarray, cfg: SVMCfg):
    """An :class:`SVMModel` trained on ``rows`` of ``ds``."""
    from sklearn.svm import SVC

    y = ds.labels(target)[rows]
    present = np.unique(y)
    if len(present) < 2:
        raise DatasetError(
            f"the training rows of {ds.name!r} hold one {target} class only "
            f"({ds.classes(target)[present[0]] if len(present) else 'none'}); an SVM needs two"
        )
    F = _flat(ds.X[rows], idx)
    mean = F.mean(axis=0)
    scale = F.std(axis=0)
    scale[scale == 0] = 1.0
    svc = SVC(kernel="linear", C=cfg.C).fit((F - mean) / scale, y)
    return SVMModel(
        dataset=ds.name,
        action=ds.action,
        target=target,
        classes=tuple(ds.classes(target)[int(c)] for c in svc.classes_),
        dataset_channels=tuple(ds.channels),
        channels=tuple(ds.channels[i] for i in idx),
        n_bins=ds.n_bins,
        mean=_ro(mean),
        scale=_ro(scale),
        coef=_ro(np.asarray(svc.coef_, dtype=np.float64)),
        intercept=_ro(np.asarray(svc.intercept_, dtype=np.float64)),
        cfg=cfg,
        training_samples=tuple(sorted(set(ds.sample_ids[rows].tolist()))),
    )


def _ro(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


def fit_svm(
    ds: Dataset,
    target: str,
    signals: str | Sequence[str] | None = None,
    cfg: SVMCfg | None = None,
    train_idx: np.ndarray | Sequence[int] | None = None,
) -> SVMModel:
    """Train one linear SVM on ``train_idx`` (default: every row) of ``ds``.

    Raises:
        UnknownNameError: Unknown ``target`` or signal.
        DatasetError: The training rows hold fewer than two classes.
    """
    cfg = cfg or SVMCfg()
    ds.labels(target)  # refuse an unknown target before any work
    rows = np.arange(len(ds)) if train_idx is None else np.asarray(train_idx, dtype=np.int64)
    return _fit(ds, target, resolve_signals(ds.channels, signals), rows, cfg)


SVMResult = SplitAccuracy
"""The result of :func:`svm_accuracy` (a :class:`~clothlab.analysis.textile_data.SplitAccuracy`)."""


def svm_accuracy(
    ds: Dataset,
    target: str,
    signals: str | Sequence[str] | None = None,
    cfg: SVMCfg | None = None,
) -> SVMResult:
    """Mean test accuracy of a linear SVM on ``signals`` over ``cfg.splits`` sample-level splits.

    Raises:
        UnknownNameError: Unknown ``target`` or signal.
        DatasetError: Fewer than two samples, or a training side with a single class.
    """
    cfg = cfg or SVMCfg()
    ds.labels(target)  # refuse an unknown target before any work
    idx = resolve_signals(ds.channels, signals)
    splits = repeated_splits(ds, cfg.splits, cfg.test_fraction, cfg.seed, cfg.stratify)
    used = tuple(ds.channels[i] for i in idx)
    return evaluate_splits(
        ds, target, splits, lambda tr, _k: _fit(ds, target, idx, tr, cfg), "svm", used
    )


def svm_table(ds: Dataset, cfg: SVMCfg | None = None) -> dict:
    """Table D.1 for one dataset: per signal row and target, mean and std test accuracy.

    Returns:
        ``{"dataset", "action", "channels", "cfg", "unit": "fraction", "rows": {row: {target:
        {"mean", "std", "accuracies"}}}, "train_s"}`` with rows ``Fx`` … ``Tz``, ``all``
        (:data:`SIGNAL_ROWS`); accuracies are fractions (0–1), not percent.
    """
    cfg = cfg or SVMCfg()
    rows: dict[str, dict] = {}
    seconds = 0.0
    for row in SIGNAL_ROWS:
        rows[row] = {}
        for target in ("material", "construction"):
            r = svm_accuracy(ds, target, row, cfg)
            seconds += r.train_s
            rows[row][target] = {"mean": r.mean, "std": r.std, "accuracies": list(r.accuracies)}
    return {
        "dataset": ds.name,
        "action": ds.action,
        "channels": list(ds.channels),
        "cfg": asdict(cfg),
        "unit": "fraction",
        "rows": rows,
        "train_s": seconds,
    }

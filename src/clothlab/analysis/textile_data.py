"""Load Paper D's datasets for the classifiers, say where they came from, and split them.

A *source* is either a collection directory (``collection.json`` + ``samples/*.npz``, written by
``clothlab textile collect``) or an export data file (``.parquet``, ``.h5``/``.hdf5``, or its
``.manifest.json``, written by ``clothlab textile export``). :func:`load_textile_dataset` turns
either into one of the six :class:`~clothlab.textile.datasets.Dataset` objects;
:func:`dataset_provenance` gathers what a model or a report needs to name its data (samples,
seeds, repetitions, experiment, versions) without loading any traces.

:func:`repeated_splits` is the evaluation protocol shared by the SVM and the CNN: ``splits``
sample-level train/test splits (:func:`~clothlab.textile.datasets.split_by_sample`) whose seeds
are drawn from one seed, so both classifiers see the same splits for the same seed.
:func:`evaluate_splits` trains one model per split and collects a :class:`SplitAccuracy`;
:func:`check_model_input` is the guard every trained model runs before it predicts.
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from clothlab.errors import ConfigError, UnknownNameError
from clothlab.textile.datasets import (
    DEFAULT_BINS,
    STRATIFY_TARGETS,
    Dataset,
    DatasetError,
    build_dataset,
    split_by_sample,
)
from clothlab.textile.traces import (
    ACTIONS,
    META_FILE,
    SAMPLES_DIR,
    CollectionMeta,
    check_lengths,
    load_collection,
)

__all__ = [
    "EXPORT_SUFFIXES",
    "ModelInputError",
    "SplitAccuracy",
    "check_model_input",
    "check_split_settings",
    "dataset_provenance",
    "evaluate_splits",
    "load_textile_dataset",
    "repeated_splits",
    "split_seeds",
]

EXPORT_SUFFIXES: tuple[str, ...] = (".parquet", ".h5", ".hdf5")
"""File suffixes read as a textile export (the ``.manifest.json`` beside one also works)."""
_MANIFEST_SUFFIX = ".manifest.json"


class ModelInputError(DatasetError):
    """Data given to a trained model does not match what it was trained on."""


def _source_kind(source: str | os.PathLike[str]) -> tuple[str, Path]:
    """``("collection" | "export", path)`` of a source, or a :class:`DatasetError`."""
    path = Path(source)
    if path.is_dir():
        if (path / META_FILE).is_file():
            return "collection", path
        raise DatasetError(
            f"{path} is a directory without {META_FILE}, so it is not a textile collection; "
            "give a collection made by 'clothlab textile collect --out DIR' or an export file "
            f"({', '.join(EXPORT_SUFFIXES)})"
        )
    if path.name.endswith(_MANIFEST_SUFFIX) or path.suffix.lower() in EXPORT_SUFFIXES:
        return "export", path
    if not path.exists():
        raise DatasetError(
            f"textile data source {path} does not exist; give a collection directory or an "
            f"export file ({', '.join(EXPORT_SUFFIXES)})"
        )
    raise DatasetError(
        f"{path} is neither a textile collection directory (with {META_FILE}) nor an export "
        f"file (suffix {', '.join(EXPORT_SUFFIXES)} or {_MANIFEST_SUFFIX})"
    )


def load_textile_dataset(
    source: str | os.PathLike[str], name: str, n: int = DEFAULT_BINS
) -> Dataset:
    """One of the six datasets of Paper D, from a collection directory or an export file.

    Raw traces (a collection, or an export without downsampling) are average-downsampled to
    ``n`` bins. An export that was downsampled already is used as it is when it has ``n`` bins,
    and refused otherwise (a mean of unequal bin means is not the mean of the raw samples).

    Args:
        source: A collection directory, or an export data file / its manifest.
        name: A dataset name (``active-pull`` …) or a Paper D alias (``D_active^pull``).
        n: Values per channel (150 as in Paper D).

    Returns:
        The :class:`~clothlab.textile.datasets.Dataset`.

    Raises:
        DatasetError: ``source`` is neither kind, holds no samples, is inconsistent, or is an
            export downsampled to another bin count.
        UnknownNameError: ``name`` is not a dataset.
    """
    kind, path = _source_kind(source)
    if kind == "collection":
        try:
            meta, samples = load_collection(path)
        except DatasetError:
            raise
        except ConfigError as exc:
            raise DatasetError(str(exc)) from exc
        check_lengths(meta, samples, ACTIONS, DatasetError)
        return build_dataset(samples, name, n)

    from clothlab.textile.loader import load_export, to_samples

    loaded = load_export(path)
    bins = loaded.samples_per_action
    if loaded.manifest.get("downsample") is None:
        return build_dataset(to_samples(loaded), name, n)
    if bins != n:
        raise DatasetError(
            f"{loaded.path} was exported downsampled to {bins} bins, but {n} were asked for; "
            f"re-export with '--downsample {n}' or without downsampling"
        )
    ds = build_dataset(to_samples(loaded), name, None)
    source_samples = int(loaded.manifest.get("source_samples_per_action") or 0)
    return replace(ds, source_samples=source_samples)


def _sample_entries(directory: Path) -> list[dict[str, Any]]:
    """Per-sample metadata of a collection, read without loading any trace array."""
    entries = []
    for f in sorted((directory / SAMPLES_DIR).glob("*.npz")):
        with np.load(f, allow_pickle=False) as z:
            meta = json.loads(str(z["meta"]))
            reps = {a: int(z[a].shape[0]) for a in ACTIONS}
        entries.append({**meta, "reps": reps})
    return entries


def _summarise(path: Path, kind: str, fmt: str, entries: list[dict], fields: dict) -> dict:
    classes: dict[str, int] = {}
    for e in entries:
        classes[e["textile_class"]] = classes.get(e["textile_class"], 0) + 1
    return {
        "source": str(path),
        "kind": kind,
        "data_format": fmt,
        "samples": [e["sample_id"] for e in entries],
        "sample_count": len(entries),
        "samples_per_class": dict(sorted(classes.items())),
        "seeds": {e["sample_id"]: (e.get("params") or {}).get("seed") for e in entries},
        "reps": {e["sample_id"]: dict(e.get("reps") or {}) for e in entries},
        **fields,
    }


def dataset_provenance(source: str | os.PathLike[str]) -> dict[str, Any]:
    """What a source holds and how it was made, as a JSON-able dict (no traces are loaded).

    Keys: ``source`` (the path), ``kind`` (``collection`` or ``export``), ``data_format``
    (``collection``, ``parquet``, ``hdf5``), ``samples`` (ids), ``sample_count``,
    ``samples_per_class``, ``seeds`` (sample id → the sample's seed), ``reps`` (sample id →
    repetitions per action), ``rate_hz``, ``window_s``, ``samples_per_action`` (values per trace
    as stored), ``downsample`` (None, or the export's bins), ``experiment`` and ``sensor`` (the
    resolved configurations), ``provenance`` (git revision, package versions, date of the
    collection) and, for an export, ``exported`` (its clothlab version, time, command) and
    ``sha256`` (of the data file).

    Raises:
        DatasetError: ``source`` is neither a collection nor a valid export.
    """
    kind, path = _source_kind(source)
    if kind == "collection":
        try:
            meta = CollectionMeta.load(path)
        except ConfigError as exc:
            raise DatasetError(str(exc)) from exc
        fields = {"rate_hz": meta.rate_hz, "window_s": meta.window_s}
        fields |= {"samples_per_action": meta.samples_per_action, "downsample": None}
        fields |= {"experiment": meta.experiment, "sensor": meta.sensor}
        fields["provenance"] = meta.provenance
        return _summarise(path, kind, kind, _sample_entries(path), fields)

    from clothlab.textile.loader import load_export

    m = load_export(path).manifest
    src = m.get("source") or {}
    fields = {k: m[k] for k in ("rate_hz", "window_s", "samples_per_action")}
    fields["downsample"] = (m.get("downsample") or {}).get("bins")
    fields |= {k: src.get(k, {}) for k in ("experiment", "sensor", "provenance")}
    fields["exported"] = m.get("exported", {})
    fields["sha256"] = ((m.get("checksums") or {}).get("data_file") or {}).get("sha256")
    return _summarise(path, kind, m["data_format"], m["samples"], fields)


# --------------------------------------------------------------------------- splits


def check_split_settings(splits: int, test_fraction: float, stratify: str | None) -> None:
    """Refuse repeated-split settings that :func:`repeated_splits` could not use.

    Raises:
        ConfigError: ``splits`` is not a whole number ≥ 1 or ``test_fraction`` not in (0, 1).
        UnknownNameError: ``stratify`` is not one of ``STRATIFY_TARGETS`` or None.
    """
    if isinstance(splits, bool) or not isinstance(splits, int) or splits < 1:
        raise ConfigError(f"splits must be a whole number ≥ 1, got {splits!r}")
    if isinstance(test_fraction, bool) or not 0.0 < float(test_fraction) < 1.0:
        raise ConfigError(f"test_fraction must be in (0, 1), got {test_fraction!r}")
    if stratify is not None and stratify not in STRATIFY_TARGETS:
        raise UnknownNameError("split stratification", str(stratify), STRATIFY_TARGETS)


def split_seeds(seed: int, splits: int) -> list[int]:
    """The ``splits`` split seeds drawn from ``seed`` (a pure function of both)."""
    if isinstance(splits, bool) or not isinstance(splits, int) or splits < 1:
        raise ConfigError(f"splits must be a whole number ≥ 1, got {splits!r}")
    rng = np.random.default_rng(seed)
    return [int(s) for s in rng.integers(0, 2**31 - 1, size=splits)]


def repeated_splits(
    ds: Dataset,
    splits: int,
    test_fraction: float,
    seed: int,
    stratify: str | None,
) -> list[tuple[np.ndarray, np.ndarray]]:
    """``splits`` sample-level ``(train_idx, test_idx)`` splits of ``ds``, seeded from ``seed``.

    Each is :func:`~clothlab.textile.datasets.split_by_sample` with one of
    :func:`split_seeds`; splits may repeat when there are few samples.
    """
    return [
        split_by_sample(ds, test_fraction=test_fraction, seed=s, stratify=stratify)
        for s in split_seeds(seed, splits)
    ]


@dataclass(frozen=True, eq=False)
class SplitAccuracy:
    """Test accuracies of one classifier over repeated sample-level splits."""

    dataset: str
    target: str
    classifier: str
    """``svm`` or ``cnn``."""
    signals: tuple[str, ...]
    """The channels used."""
    classes: tuple[str, ...]
    """The target's vocabulary: rows and columns of :attr:`confusion`."""
    accuracies: tuple[float, ...]
    """Test accuracy of each split (fraction of test rows right, 0–1)."""
    confusion: np.ndarray
    """``(K, K)`` int64 test counts summed over splits: row = true class, column = predicted."""
    train_s: float
    """Wall time of all fits [s]."""
    test_samples: tuple[tuple[str, ...], ...]
    """The test samples of each split."""
    best_epochs: tuple[int, ...] = ()
    """CNN only: the kept epoch of each split."""

    @property
    def mean(self) -> float:
        """Mean test accuracy over splits (0–1)."""
        return float(np.mean(self.accuracies))

    @property
    def std(self) -> float:
        """Standard deviation (``ddof = 0``) of the test accuracies over splits."""
        return float(np.std(self.accuracies))

    def to_dict(self) -> dict[str, Any]:
        """JSON-able summary (``mean`` and ``std`` included)."""
        out = {
            "dataset": self.dataset,
            "target": self.target,
            "classifier": self.classifier,
            "signals": list(self.signals),
            "classes": list(self.classes),
            "accuracies": list(self.accuracies),
            "mean": self.mean,
            "std": self.std,
            "confusion": self.confusion.tolist(),
            "train_s": self.train_s,
            "test_samples": [list(t) for t in self.test_samples],
        }
        return out | ({"best_epochs": list(self.best_epochs)} if self.best_epochs else {})


def evaluate_splits(
    ds: Dataset,
    target: str,
    splits: list[tuple[np.ndarray, np.ndarray]],
    fit: Callable[[np.ndarray, int], Any],
    classifier: str,
    signals: tuple[str, ...],
) -> SplitAccuracy:
    """Train ``fit(train_idx, k)`` on each split ``k`` and score it on that split's test rows.

    ``fit`` returns a model whose ``predict(X)`` gives class names of ``ds.classes(target)``
    (a CNN's ``best_epoch`` is collected if it has one).
    """
    classes, y = ds.classes(target), ds.labels(target)
    confusion = np.zeros((len(classes), len(classes)), dtype=np.int64)
    accs, tests, epochs, seconds = [], [], [], 0.0
    for k, (train, test) in enumerate(splits):
        t0 = time.perf_counter()
        model = fit(train, k)
        seconds += time.perf_counter() - t0
        pred = np.array([classes.index(n) for n in model.predict(ds.X[test])], dtype=np.int64)
        np.add.at(confusion, (y[test], pred), 1)
        accs.append(float(np.mean(pred == y[test])))
        tests.append(tuple(sorted(set(ds.sample_ids[test].tolist()))))
        if hasattr(model, "best_epoch"):
            epochs.append(int(model.best_epoch))
    confusion.setflags(write=False)
    return SplitAccuracy(
        dataset=ds.name,
        target=target,
        classifier=classifier,
        signals=signals,
        classes=tuple(classes),
        accuracies=tuple(accs),
        confusion=confusion,
        train_s=seconds,
        test_samples=tuple(tests),
        best_epochs=tuple(epochs),
    )


# --------------------------------------------------------------------------- model input


def check_model_input(
    data: Dataset | np.ndarray,
    channels: tuple[str, ...],
    n_bins: int,
    action: str,
    what: str,
) -> np.ndarray:
    """The ``(N, n_bins, C)`` float32 array of ``data``, if it fits a model; else an error.

    Args:
        data: A :class:`Dataset` (channel names and action are checked) or an array (only its
            shape can be checked).
        channels: The channel names the model was trained on, in order.
        n_bins: The time bins the model was trained on.
        action: The action (``pull`` / ``twist``) the model was trained on.
        what: The model in words, for the message (e.g. ``SVM for material on active-pull``).

    Raises:
        ModelInputError: Channels, bins, action or shape differ.
    """
    if isinstance(data, Dataset):
        if tuple(data.channels) != tuple(channels):
            raise ModelInputError(
                f"the {what} was trained on channels {list(channels)}, but dataset "
                f"{data.name!r} has {list(data.channels)}; use a dataset of the same arms"
            )
        if data.action != action:
            raise ModelInputError(
                f"the {what} was trained on {action} traces, but dataset {data.name!r} holds "
                f"{data.action} traces"
            )
        X = data.X
    else:
        X = np.asarray(data)
    if X.ndim != 3 or X.shape[1:] != (n_bins, len(channels)):
        raise ModelInputError(
            f"the {what} takes (N, {n_bins}, {len(channels)}) inputs (time bins × channels "
            f"{list(channels)}), got shape {X.shape}; downsample to {n_bins} bins"
        )
    return np.asarray(X, dtype=np.float32)

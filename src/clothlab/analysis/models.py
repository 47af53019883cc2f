"""Save, load and apply trained textile classifiers (linear SVM and CNN).

A model directory holds ``model.json`` and one weights file:

- ``model.json``: ``format`` (``clothlab-textile-model``), ``format_version``, ``kind``
  (``svm`` / ``cnn``), ``dataset``, ``action``, ``target``, ``classes`` (the class vocabulary,
  in output order), ``channels`` (the dataset channels the model takes), ``signals`` (the
  channels it uses), ``n_bins``, ``cfg``, ``seed``, ``training_samples`` (and the CNN's
  ``validation_samples``, ``history``, ``best_epoch``, ``architecture``, ``normaliser``),
  ``clothlab_version``, ``packages``, ``created_utc`` and ``weights`` (file name and SHA-256).
- ``svm.npz`` (SVM: ``mean``, ``scale``, ``coef``, ``intercept``, float64) or ``model.pt``
  (CNN: the network's ``state_dict``, read back with ``weights_only=True``). No pickles.

The weights are written first and ``model.json`` last, both atomically, so a directory with a
``model.json`` is complete. :func:`predict` refuses data whose channels, action or time bins
differ from the model's (:class:`~clothlab.analysis.textile_data.ModelInputError`).
"""

from __future__ import annotations

import json
import os
from dataclasses import asdict
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np

from clothlab.analysis.cnn import CONV_CHANNELS, HIDDEN_UNITS, KERNEL, TrainedCNN
from clothlab.analysis.svm import SVMCfg, SVMModel
from clothlab.errors import ConfigError
from clothlab.platform.atomic import atomic_path, write_json_atomic
from clothlab.textile.datasets import Dataset

__all__ = [
    "FORMAT_NAME",
    "FORMAT_VERSION",
    "MODEL_FILE",
    "ModelFileError",
    "load_model",
    "predict",
    "save_model",
]

FORMAT_NAME = "clothlab-textile-model"
"""``model.json``'s ``format``."""
FORMAT_VERSION = 1
"""The model directory layout this clothlab writes and reads."""
MODEL_FILE = "model.json"
_WEIGHTS = {"svm": "svm.npz", "cnn": "model.pt"}
_SVM_ARRAYS = ("mean", "scale", "coef", "intercept")

Model = SVMModel | TrainedCNN


class ModelFileError(ConfigError):
    """A model directory is missing, incomplete, corrupt or of an unknown format."""


def _sha256(path: Path) -> str:
    from clothlab.textile.export import sha256_file

    return sha256_file(path)


def _packages() -> dict[str, str | None]:
    from clothlab.platform.provenance import package_versions

    return package_versions(("clothlab", "numpy", "scikit-learn", "torch"))


def _common(model: Model) -> dict[str, Any]:
    import clothlab

    return {
        "format": FORMAT_NAME,
        "format_version": FORMAT_VERSION,
        "kind": model.kind,
        "dataset": model.dataset,
        "action": model.action,
        "target": model.target,
        "classes": list(model.classes),
        "n_bins": model.n_bins,
        "cfg": asdict(model.cfg),
        "clothlab_version": clothlab.__version__,
        "packages": _packages(),
        "created_utc": datetime.now(UTC).isoformat(timespec="seconds"),
        "training_samples": list(model.training_samples),
    }


def save_model(model: Model, directory: str | os.PathLike[str]) -> Path:
    """Write a trained SVM or CNN to ``directory`` (created if needed; files replaced).

    Returns:
        The directory.

    Raises:
        ConfigError: ``model`` is neither an :class:`SVMModel` nor a :class:`TrainedCNN`.
    """
    out = Path(directory)
    if not isinstance(model, SVMModel | TrainedCNN):
        raise ConfigError(f"can save an SVMModel or a TrainedCNN, not {type(model).__name__}")
    weights = out / _WEIGHTS[model.kind]
    meta = _common(model)
    with atomic_path(weights) as tmp:
        if isinstance(model, SVMModel):
            with open(tmp, "wb") as fh:
                np.savez(fh, **{k: getattr(model, k) for k in _SVM_ARRAYS})
        else:
            import torch

            torch.save(model.model.state_dict(), tmp)
    if isinstance(model, SVMModel):
        meta |= {
            "channels": list(model.dataset_channels),
            "signals": list(model.channels),
            "seed": model.cfg.seed,
        }
    else:
        meta |= {
            "channels": list(model.channels),
            "signals": list(model.channels),
            "seed": model.seed,
            "validation_samples": list(model.validation_samples),
            "history": list(model.history),
            "best_epoch": model.best_epoch,
            "architecture": {
                "conv_channels": list(CONV_CHANNELS),
                "kernel": list(KERNEL),
                "hidden_units": HIDDEN_UNITS,
                "padding": model.cfg.padding,
                "n_classes": len(model.classes),
            },
            "normaliser": {
                "mean": [float(v) for v in model.normaliser.mean],
                "std": [float(v) for v in model.normaliser.std],
            },
        }
    meta["weights"] = {"file": weights.name, "sha256": _sha256(weights)}
    write_json_atomic(out / MODEL_FILE, meta)
    return out


def _read_meta(directory: Path) -> dict[str, Any]:
    path = directory / MODEL_FILE
    if not path.is_file():
        raise ModelFileError(
            f"{directory} is not a saved textile model (no {MODEL_FILE}); save one with "
            "clothlab.analysis.models.save_model"
        )
    try:
        meta = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise ModelFileError(f"{path} is not readable JSON ({exc}); save the model again") from exc
    if not isinstance(meta, dict) or meta.get("format") != FORMAT_NAME:
        raise ModelFileError(f"{path} is not a {FORMAT_NAME} file")
    if meta.get("format_version") != FORMAT_VERSION:
        raise ModelFileError(
            f"{path} has format_version {meta.get('format_version')!r}; this clothlab reads "
            f"version {FORMAT_VERSION} — save the model again with this clothlab"
        )
    if meta.get("kind") not in _WEIGHTS:
        raise ModelFileError(f"{path}: kind {meta.get('kind')!r} is not one of {list(_WEIGHTS)}")
    weights = directory / meta["weights"]["file"]
    if not weights.is_file():
        raise ModelFileError(f"{weights} is missing; the model directory is incomplete")
    if _sha256(weights) != meta["weights"]["sha256"]:
        raise ModelFileError(
            f"{weights} does not match the SHA-256 in {MODEL_FILE} (changed or corrupt); "
            "save the model again"
        )
    return meta


def _ro(a: np.ndarray) -> np.ndarray:
    a = np.ascontiguousarray(a)
    a.setflags(write=False)
    return a


def _load_svm(meta: dict[str, Any], weights: Path) -> SVMModel:
    with np.load(weights, allow_pickle=False) as z:
        arrays = {k: _ro(z[k]) for k in _SVM_ARRAYS}
    return SVMModel(
        dataset=meta["dataset"],
        action=meta["action"],
        target=meta["target"],
        classes=tuple(meta["classes"]),
        dataset_channels=tuple(meta["channels"]),
        channels=tuple(meta["signals"]),
        n_bins=int(meta["n_bins"]),
        cfg=SVMCfg(**meta["cfg"]),
        training_samples=tuple(meta["training_samples"]),
        **arrays,
    )


def _load_cnn(meta: dict[str, Any], weights: Path) -> TrainedCNN:
    import torch

    from clothlab.analysis.cnn import CNNCfg, Normaliser, build_cnn

    cfg = CNNCfg(**meta["cfg"])
    model = build_cnn(int(meta["n_bins"]), len(meta["channels"]), len(meta["classes"]), cfg.padding)
    model.load_state_dict(torch.load(weights, map_location="cpu", weights_only=True))
    norm = meta["normaliser"]
    return TrainedCNN(
        model=model.eval(),
        normaliser=Normaliser(
            np.asarray(norm["mean"], dtype=np.float32), np.asarray(norm["std"], dtype=np.float32)
        ),
        classes=tuple(meta["classes"]),
        dataset=meta["dataset"],
        action=meta["action"],
        target=meta["target"],
        channels=tuple(meta["channels"]),
        n_bins=int(meta["n_bins"]),
        cfg=cfg,
        seed=int(meta["seed"]),
        history=tuple(meta.get("history") or ()),
        best_epoch=int(meta.get("best_epoch") or 0),
        training_samples=tuple(meta["training_samples"]),
        validation_samples=tuple(meta.get("validation_samples") or ()),
    )


def load_model(directory: str | os.PathLike[str]) -> Model:
    """Read a model written by :func:`save_model` (a CNN is loaded onto the CPU).

    Raises:
        ModelFileError: No ``model.json``, unknown format or version, missing or changed
            weights file.
    """
    d = Path(directory)
    meta = _read_meta(d)
    weights = d / meta["weights"]["file"]
    try:
        if meta["kind"] == "svm":
            return _load_svm(meta, weights)
        return _load_cnn(meta, weights)
    except (KeyError, TypeError, ValueError, RuntimeError) as exc:
        raise ModelFileError(f"{d} holds an inconsistent model ({exc}); save it again") from exc


def predict(model: Model, data: Dataset | np.ndarray) -> np.ndarray:
    """``(N,)`` predicted class names for a dataset or an ``(N, bins, C)`` array.

    Raises:
        ModelInputError: The data's channels, action or shape differ from the model's.
    """
    return model.predict(data)

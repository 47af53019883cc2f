"""The steps of the textile report pipeline, one function each (see ``textile_report_run``).

Each step function takes the run, the loaded dataset and the step's name, writes its figures
(and models) under the run's folder and returns its partial result: lists in the ``results``
schema of :mod:`clothlab.analysis.report` (``svm``, ``cnn``, ``confusion``, ``gradcam``,
``tsne``), with image paths relative to the run's folder, plus ``models`` (the model
directories it saved, relative too) where it saves any.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from clothlab.textile.datasets import TARGETS, Dataset

__all__ = ["STEP_FUNCTIONS", "ReportRun", "load_dataset", "model_dir_of"]


@dataclass(frozen=True)
class ReportRun:
    """What the steps of one pipeline run share."""

    source: Path
    """The collection directory or export file."""
    out: Path
    """The report folder."""
    cfg: Any
    """The :class:`~clothlab.analysis.textile_report_run.TextileReportCfg`."""
    window_s: float | None
    """The recording window [s], for the time axis of the Grad-CAM maps."""


def model_dir_of(out: Path, dataset: str, target: str) -> Path:
    """Where the CNN step saves split 0's model for ``dataset`` and ``target``."""
    return out / "models" / f"{dataset}-{target}-split0"


def load_dataset(run: ReportRun, name: str) -> Dataset:
    """The run's dataset ``name`` at its bin count."""
    from clothlab.analysis.textile_data import load_textile_dataset

    return load_textile_dataset(run.source, name, run.cfg.n_bins)


def _rel(*parts: str) -> str:
    return "/".join(parts)


def _figures(ds: Dataset) -> str:
    return f"figures/{ds.name}"


def svm_step(run: ReportRun, ds: Dataset, step: str) -> dict[str, Any]:
    """Table D.1 (every signal) or the ``all`` row of the SVM, both labels."""
    from clothlab.analysis.svm import svm_accuracy, svm_table

    cfg = run.cfg.svm_cfg()
    if ds.name in run.cfg.svm_tables:
        return {"svm": [svm_table(ds, cfg)]}
    results = {t: svm_accuracy(ds, t, "all", cfg) for t in TARGETS}
    cells = {t: {"mean": r.mean, "std": r.std, "accuracies": list(r.accuracies)}
             for t, r in results.items()}  # fmt: skip
    table = {"dataset": ds.name, "action": ds.action, "channels": list(ds.channels),
             "unit": "fraction", "rows": {"all": cells},
             "train_s": sum(r.train_s for r in results.values())}  # fmt: skip
    return {"svm": [table]}


def cnn_step(run: ReportRun, ds: Dataset, step: str) -> dict[str, Any]:
    """CNN accuracy for one label, its confusion PNG, and split 0's model saved."""
    from clothlab.analysis.cnn import cnn_accuracy
    from clothlab.analysis.confusion import plot_confusion
    from clothlab.analysis.models import save_model

    target = step.split("-", 1)[1]
    cfg = run.cfg.cnn_cfg()
    kept: dict[int, Any] = {}
    result = cnn_accuracy(ds, target, cfg, on_model=lambda k, m: kept.setdefault(k, m))
    model_dir = model_dir_of(run.out, ds.name, target)
    save_model(kept[0], model_dir)
    image = _rel(_figures(ds), f"confusion-cnn-{target}.png")
    title = f"CNN, {ds.name}, {target} ({cfg.splits} splits)"
    plot_confusion(result.confusion, result.classes, run.out / image, title)
    confusion = {"dataset": ds.name, "target": target, "image": image, "classifier": "cnn"}
    models = [model_dir.relative_to(run.out).as_posix()]
    return {"cnn": [result.to_dict()], "confusion": [confusion], "models": models}


def gradcam_step(run: ReportRun, ds: Dataset, step: str) -> dict[str, Any]:
    """Grad-CAM of split 0's CNN on split 0's held-out rows: class averages and importance."""
    from clothlab.analysis.gradcam import class_channel_importance, gradcam_maps, save_gradcam_png
    from clothlab.analysis.models import load_model
    from clothlab.analysis.textile_data import repeated_splits

    target = step.split("-", 1)[1]
    cfg = run.cfg.cnn_cfg()
    trained = load_model(model_dir_of(run.out, ds.name, target))
    _, test = repeated_splits(ds, cfg.splits, cfg.test_fraction, cfg.seed, cfg.stratify)[0]
    held = ds.subset(test)
    y = held.labels(target)
    maps = gradcam_maps(trained, held, y, pooling=run.cfg.pooling)
    table = class_channel_importance(trained, held, y, pooling=run.cfg.pooling).to_dict()
    images = []
    for k, cls in enumerate(trained.classes):
        if not (y == k).any():
            continue
        image = _rel(_figures(ds), f"gradcam-{target}-{cls}.png")
        title = f"{ds.name}, {target} = {cls}: mean of {int((y == k).sum())} held-out maps"
        save_gradcam_png(maps[y == k].mean(axis=0), ds.channels, run.out / image, title,
                         run.window_s)  # fmt: skip
        images.append(image)
    held_out = sorted(set(held.sample_ids.tolist()))
    entry = {"dataset": ds.name, "target": target, "images": images, "table": table}
    entry |= {"split": 0, "held_out_samples": held_out, "pooling": run.cfg.pooling}
    entry |= {"training_samples": list(trained.training_samples)}
    entry |= {"held_out_accuracy": float(np.mean(trained.predict_index(held) == y))}
    return {"gradcam": [entry]}


def tsne_step(run: ReportRun, ds: Dataset, step: str) -> dict[str, Any]:
    """t-SNE coloured by construction and by material."""
    from clothlab.analysis.tsne import tsne_for_dataset

    threads = run.cfg.threads or None
    paths = tsne_for_dataset(ds, run.out / _figures(ds), run.cfg.seed, run.cfg.perplexity, threads)
    entries = [
        {"dataset": ds.name, "colour_by": t, "image": paths[t].relative_to(run.out).as_posix()}
        for t in ("construction", "material")
    ]
    return {"tsne": entries}


STEP_FUNCTIONS = {"svm": svm_step, "cnn": cnn_step, "gradcam": gradcam_step, "tsne": tsne_step}
"""Step kind (the part of a step's name before ``-``) → its function."""

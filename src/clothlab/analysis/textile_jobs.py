"""The textile analysis commands as functions: each reads a source, computes, writes files.

One function per ``clothlab`` command (the CLI only parses flags and prints):

- :func:`train_svm_job` / :func:`train_cnn_job` (``clothlab train svm|cnn``): the model fit on
  *every* row (:func:`~clothlab.analysis.models.save_model`), ``accuracy.json`` from repeated
  sample-level splits (the model saved is not one of the split models) and ``confusion.png``
  (test counts summed over the splits).
- :func:`gradcam_job` (``clothlab explain gradcam``): per-example maps (capped, spread over the
  classes), one class-average map per class and the class × channel importance table.
- :func:`tsne_job` (``clothlab analyze tsne``) and :func:`predict_job` (``clothlab predict``).

A *source* is what :func:`~clothlab.analysis.textile_data.load_textile_dataset` reads (a
collection directory or an export file) or, for the commands that apply a trained model, also
a single sample file ``samples/<id>.npz`` of a collection (a new recording).
"""

from __future__ import annotations

import csv
import io
import os
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from clothlab.analysis.textile_data import dataset_provenance, load_textile_dataset, split_seeds
from clothlab.errors import ConfigError
from clothlab.platform.atomic import write_json_atomic, write_text_atomic
from clothlab.textile.datasets import DEFAULT_BINS, Dataset, DatasetError, build_dataset

__all__ = [
    "ACCURACY_FILE",
    "CONFUSION_FILE",
    "JobSummary",
    "gradcam_job",
    "load_source",
    "pick_examples",
    "predict_job",
    "source_window_s",
    "train_cnn_job",
    "train_svm_job",
    "tsne_job",
]

ACCURACY_FILE = "accuracy.json"
"""The repeated-split accuracy a ``train`` command writes next to the model."""
CONFUSION_FILE = "confusion.png"
"""The confusion matrix (summed over the splits) a ``train`` command writes."""


@dataclass(frozen=True)
class JobSummary:
    """What a command did, for its one-line report."""

    text: str
    """One line for the terminal."""
    files: tuple[Path, ...]
    """The files (or model directory) written."""


def load_source(source: str | os.PathLike[str], name: str, n: int = DEFAULT_BINS) -> Dataset:
    """Dataset ``name`` of a collection, an export, or one sample file (``.npz``).

    Raises:
        DatasetError: The source is none of these or unreadable.
        UnknownNameError: ``name`` is not one of the six datasets.
    """
    path = Path(source)
    if path.suffix.lower() != ".npz":
        return load_textile_dataset(path, name, n)
    from clothlab.textile.traces import SampleTraces

    if not path.is_file():
        raise DatasetError(f"sample file {path} does not exist")
    try:
        sample = SampleTraces.load(path)
    except (KeyError, ValueError, TypeError, OSError) as exc:
        raise DatasetError(
            f"{path} is not a textile sample file (samples/<id>.npz of 'clothlab textile "
            f"collect'): {exc}"
        ) from exc
    return build_dataset([sample], name, n)


def source_window_s(source: str | os.PathLike[str]) -> float | None:
    """The recording window of a collection or export [s] (None for a lone sample file)."""
    if Path(source).suffix.lower() == ".npz":
        return None
    return float(dataset_provenance(source)["window_s"])


def _accuracy_record(result, cfg, source, out: Path) -> dict[str, Any]:
    return {
        "format": "clothlab-textile-accuracy",
        "version": 1,
        **result.to_dict(),
        "unit": "fraction",
        "protocol": "repeated sample-level train/test splits (clothlab.analysis.textile_data)",
        "split_seeds": split_seeds(cfg.seed, cfg.splits),
        "cfg": asdict(cfg),
        "model_dir": str(out),
        "data": dataset_provenance(source),
    }


def _write_train_outputs(model, result, cfg, source, out: Path, what: str) -> JobSummary:
    from clothlab.analysis.confusion import plot_confusion
    from clothlab.analysis.models import save_model

    save_model(model, out)
    acc = write_json_atomic(out / ACCURACY_FILE, _accuracy_record(result, cfg, source, out))
    title = f"{what}, {result.dataset}, {result.target} ({cfg.splits} splits)"
    png = plot_confusion(result.confusion, result.classes, out / CONFUSION_FILE, title)
    n_val = len(getattr(model, "validation_samples", ()))
    held = f", {n_val} of them for early stopping" if n_val else ""
    text = (
        f"{what} {result.dataset} {result.target}: test accuracy {100 * result.mean:.1f} ± "
        f"{100 * result.std:.1f} % over {cfg.splits} sample-level splits; model trained on "
        f"all {len(model.training_samples) + n_val} samples{held}, in {out}"
    )
    return JobSummary(text, (out, acc, png))


def train_svm_job(
    source: str | os.PathLike[str],
    name: str,
    target: str,
    out: str | os.PathLike[str],
    signals: str | list[str] | None = None,
    cfg=None,
) -> JobSummary:
    """Fit a linear SVM on every row, measure it over repeated splits, write it to ``out``.

    Args:
        source: Collection directory or export file.
        name: Dataset name or Paper D alias.
        target: ``material`` or ``construction``.
        out: Model directory (``model.json``, ``svm.npz``, ``accuracy.json``,
            ``confusion.png``).
        signals: F/T signals (``Fz``, ``passive.Fz``; ``None`` or ``all``: every channel).
        cfg: An :class:`~clothlab.analysis.svm.SVMCfg` (default settings if None).
    """
    from clothlab.analysis.svm import SVMCfg, fit_svm, svm_accuracy

    cfg = cfg or SVMCfg()
    ds = load_source(source, name)
    result = svm_accuracy(ds, target, signals, cfg)
    model = fit_svm(ds, target, signals, cfg)
    return _write_train_outputs(model, result, cfg, source, Path(out), "SVM")


def train_cnn_job(
    source: str | os.PathLike[str],
    name: str,
    target: str,
    out: str | os.PathLike[str],
    cfg=None,
) -> JobSummary:
    """Train the CNN on every row, measure it over repeated splits, write it to ``out``.

    Args:
        source: Collection directory or export file.
        name: Dataset name or Paper D alias.
        target: ``material`` or ``construction``.
        out: Model directory (``model.json``, ``model.pt``, ``accuracy.json``,
            ``confusion.png``).
        cfg: A :class:`~clothlab.analysis.cnn.CNNCfg` (default settings if None).
    """
    from clothlab.analysis.cnn import CNNCfg, cnn_accuracy, train_cnn

    cfg = cfg or CNNCfg()
    ds = load_source(source, name)
    result = cnn_accuracy(ds, target, cfg)
    model = train_cnn(ds, target, cfg)
    return _write_train_outputs(model, result, cfg, source, Path(out), "CNN")


def _load_cnn(model_dir: str | os.PathLike[str]):
    from clothlab.analysis.cnn import TrainedCNN
    from clothlab.analysis.models import load_model

    model = load_model(model_dir)
    if not isinstance(model, TrainedCNN):
        raise ConfigError(
            f"{model_dir} holds an {model.kind} model; Grad-CAM explains a CNN — train one with "
            "'clothlab train cnn DATASET --dataset NAME --label LABEL --out DIR'"
        )
    return model


def pick_examples(y: np.ndarray, sample_ids: np.ndarray, reps: np.ndarray, cap: int) -> list[int]:
    """Up to ``cap`` row indices, round-robin over the classes in ``y``, new samples first."""
    queues = []
    for k in np.unique(y):
        rows = np.flatnonzero(y == k)
        order = np.lexsort((sample_ids[rows], reps[rows]))  # rep 0 of every sample first
        queues.append(list(rows[order]))
    picked: list[int] = []
    while len(picked) < cap and any(queues):
        for q in queues:
            if q and len(picked) < cap:
                picked.append(int(q.pop(0)))
    return picked


def _importance_csv(table: dict[str, Any]) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["class", "examples", *table["channels"]])
    for cls, n, row in zip(table["classes"], table["counts"], table["importance"], strict=True):
        w.writerow([cls, n, *("" if v is None else f"{v:.6f}" for v in row)])
    return buf.getvalue()


def _gradcam_pngs(trained, ds, maps, pred, out: Path, cap: int, window) -> list[Path]:
    """Per-example PNGs (``examples/``) and one class-average PNG per class present."""
    from clothlab.analysis.gradcam import save_gradcam_png

    y, written = ds.labels(trained.target), []
    for i in pick_examples(y, ds.sample_ids, ds.reps, cap):
        cls, sid, rep = trained.classes[y[i]], ds.sample_ids[i], int(ds.reps[i])
        title = f"{sid} rep {rep}: true {cls}, predicted {trained.classes[pred[i]]}"
        path = out / "examples" / f"{cls}-{sid}-rep{rep:02d}.png"
        written.append(save_gradcam_png(maps[i], ds.channels, path, title, window))
    for k, cls in enumerate(trained.classes):
        n = int((y == k).sum())
        if n:
            title = f"{ds.name}, {trained.target} = {cls}: mean of {n} maps"
            path = out / f"class-{cls}.png"
            written.append(
                save_gradcam_png(maps[y == k].mean(axis=0), ds.channels, path, title, window)
            )
    return written


def gradcam_job(
    model_dir: str | os.PathLike[str],
    source: str | os.PathLike[str],
    out: str | os.PathLike[str],
    name: str | None = None,
    max_examples: int = 12,
    pooling: str = "element",
    exclude_training: bool = False,
    correct_only: bool = False,
) -> JobSummary:
    """Grad-CAM maps of a trained CNN on a dataset: examples, class averages, importance.

    Every map explains the row's true class. Writes ``examples/<class>-<sample>-rep<NN>.png``
    (at most ``max_examples``, round-robin over the classes), ``class-<class>.png`` (the mean map
    of the class's rows), ``importance.json`` and ``importance.csv`` (mean importance per true
    class and channel).

    Args:
        model_dir: A CNN model directory (``clothlab train cnn``).
        source: Collection directory, export file or sample file.
        out: Output folder.
        name: Dataset name (default: the one the model was trained on).
        max_examples: Most per-example PNGs.
        pooling: ``element`` (default), ``channel`` or ``global`` (see
            :mod:`clothlab.analysis.gradcam`).
        exclude_training: Use only rows of samples the model was neither trained nor
            validated on (matched by sample id).
        correct_only: Average only rows the CNN classifies right (the examples are unaffected).

    Raises:
        ConfigError: The model is not a CNN, ``max_examples < 0``, or no rows are left.
    """
    from clothlab.analysis.gradcam import class_channel_importance, gradcam_maps

    if max_examples < 0:
        raise ConfigError(f"max_examples must be ≥ 0, got {max_examples}")
    trained = _load_cnn(model_dir)
    ds = load_source(source, name or trained.dataset, trained.n_bins)
    if exclude_training:
        seen = set(trained.training_samples) | set(trained.validation_samples)
        keep = np.flatnonzero([s not in seen for s in ds.sample_ids])
        if not len(keep):
            raise ConfigError(
                f"every sample of {source} was used to train the model; drop --exclude-training "
                "or give data of other samples"
            )
        ds = ds.subset(keep)
    y = ds.labels(trained.target)
    maps = gradcam_maps(trained, ds, y, pooling=pooling)
    pred = trained.predict_index(ds)
    ci = class_channel_importance(trained, ds, y, correct_only, pooling)
    out = Path(out)
    written = _gradcam_pngs(trained, ds, maps, pred, out, max_examples, source_window_s(source))
    record = {
        **ci.to_dict(),
        "model": str(model_dir),
        "dataset": ds.name,
        "target": trained.target,
        "pooling": pooling,
        "correct_only": correct_only,
        "rows": len(ds),
        "accuracy": float(np.mean(pred == y)),
        "samples": sorted(set(ds.sample_ids.tolist())),
    }
    written.append(write_json_atomic(out / "importance.json", record))
    written.append(write_text_atomic(out / "importance.csv", _importance_csv(ci.to_dict())))
    top = [f"{c} {ci.top_channel(c)}" for c, n in zip(ci.classes, ci.counts, strict=True) if n]
    text = (
        f"Grad-CAM of {len(ds)} rows of {ds.name} ({trained.target}); top channel: "
        f"{', '.join(top)}; files in {out}"
    )
    return JobSummary(text, tuple(written))


def tsne_job(
    source: str | os.PathLike[str],
    name: str,
    out: str | os.PathLike[str],
    seed: int = 0,
    perplexity: float = 30.0,
    threads: int | None = 1,
) -> JobSummary:
    """t-SNE of a dataset, both colourings and the coordinates (see ``tsne_for_dataset``)."""
    from clothlab.analysis.tsne import tsne_for_dataset

    ds = load_source(source, name)
    paths = tsne_for_dataset(ds, out, seed=seed, perplexity=perplexity, threads=threads)
    text = f"t-SNE of {len(ds)} rows of {ds.name}: " + ", ".join(str(p) for p in paths.values())
    return JobSummary(text, tuple(paths.values()))


def predict_job(
    model_dir: str | os.PathLike[str],
    source: str | os.PathLike[str],
    name: str | None = None,
    out: str | os.PathLike[str] | None = None,
) -> tuple[str, JobSummary]:
    """Apply a saved SVM or CNN to every row of a dataset.

    Returns:
        ``(csv_text, summary)``. The CSV has one row per repetition: ``row``, ``sample_id``,
        ``rep``, ``textile_class``, ``true``, ``predicted``, ``correct`` and, for a CNN, the
        class probabilities ``p_<class>``. It is also written to ``out`` if given.
    """
    from clothlab.analysis.models import load_model, predict

    model = load_model(model_dir)
    ds = load_source(source, name or model.dataset, model.n_bins)
    pred = predict(model, ds)
    true = np.asarray(ds.classes(model.target))[ds.labels(model.target)]
    probs = None
    if model.kind == "cnn":
        logits = model.logits(ds).astype(np.float64)
        e = np.exp(logits - logits.max(axis=1, keepdims=True))
        probs = e / e.sum(axis=1, keepdims=True)
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    extra = [f"p_{c}" for c in model.classes] if probs is not None else []
    w.writerow(["row", "sample_id", "rep", "textile_class", "true", "predicted", "correct", *extra])
    for i in range(len(ds)):
        p = [f"{v:.6f}" for v in probs[i]] if probs is not None else []
        w.writerow([i, ds.sample_ids[i], int(ds.reps[i]), ds.textile_classes[i], true[i],
                    pred[i], int(pred[i] == true[i]), *p])  # fmt: skip
    text = buf.getvalue()
    files: tuple[Path, ...] = ()
    if out is not None:
        files = (write_text_atomic(Path(out), text),)
    acc = float(np.mean(pred == true))
    line = (
        f"{model.kind.upper()} ({model.target}, trained on {model.dataset}) on {len(ds)} rows "
        f"of {ds.name}: {100 * acc:.1f} % match the data's labels"
        + (f"; predictions in {files[0]}" if files else "")
    )
    return text, JobSummary(line, files)

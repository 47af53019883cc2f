"""``clothlab train|explain|analyze|predict``: the Paper D classifiers, maps, projections, report.

Thin: every command parses its flags, calls one function of :mod:`clothlab.analysis` and prints
its one-line summary. Heavy libraries (torch, scikit-learn, matplotlib) load only when a
command runs.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

_DATASETS = "active-pull, passive-pull, active-twist, passive-twist, pull, twist"
_SOURCE_HELP = (
    "a textile collection directory ('clothlab textile collect --out DIR') or an export file "
    "('clothlab textile export', .parquet/.h5 or its .manifest.json)"
)
_DATASET_HELP = f"one of {_DATASETS} (Paper D names such as D_active^pull work too)"
_LABEL_HELP = (
    "what to classify: material (wool, polyester, cotton) or construction (woven, knitted)"
)


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``train``, ``explain``, ``analyze`` and ``predict`` command groups."""
    _register_train(sub)
    _register_explain(sub)
    _register_analyze(sub)
    _register_predict(sub)


def _source(p: argparse.ArgumentParser, extra: str = "") -> None:
    p.add_argument("source", metavar="DATASET", help=_SOURCE_HELP + extra)


def _train_common(p: argparse.ArgumentParser, splits: int) -> None:
    _source(p)
    p.add_argument("--dataset", dest="name", required=True, metavar="NAME", help=_DATASET_HELP)
    p.add_argument("--label", required=True, choices=("material", "construction"), help=_LABEL_HELP)
    p.add_argument(
        "--splits",
        type=int,
        default=splits,
        metavar="N",
        help=f"sample-level 90/10 train/test splits for accuracy.json (default {splits})",
    )
    p.add_argument("--seed", type=int, default=0, help="seed of the splits (default 0)")
    p.add_argument("--out", required=True, metavar="DIR", help="model directory to write")


def _register_train(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("train", help="train a textile classifier (linear SVM or CNN, Paper D)")
    group = p.add_subparsers(dest="train_command", metavar="SUBCOMMAND", required=True)
    outputs = (
        "Writes DIR/model.json and the weights ({weights}; fit on every row of the dataset), "
        "DIR/accuracy.json (test accuracy of each of --splits sample-level splits, whole "
        "samples on one side, 10 % of them in test; mean, std, summed confusion matrix) and "
        "DIR/confusion.png."
    )
    s = group.add_parser(
        "svm",
        help="linear SVM on chosen F/T signals",
        description="Train a linear SVM (scikit-learn SVC(kernel='linear'), one-vs-one) on the "
        "chosen signals' 150 time bins, standardised. " + outputs.format(weights="svm.npz"),
        epilog="Example: clothlab train svm coll/ --dataset active-pull --label material "
        "--signals Fz --out models/svm-fz",
    )
    _train_common(s, 10)
    s.add_argument(
        "--signals",
        default="all",
        metavar="Fz,…",
        help="comma-separated F/T signals: Fz = that channel of every arm of the dataset, "
        "passive.Fz = exactly that channel, all = every channel (default all)",
    )
    s.add_argument("--C", type=float, default=1.0, help="inverse regularisation (default 1.0)")
    s.set_defaults(run=run_train_svm)

    c = group.add_parser(
        "cnn",
        help="Paper D's CNN (5×1 convolutions along time) on all channels",
        description="Train Paper D's CNN (four 5×1 convolutions, 24/12/8/4 maps, dense 48) with "
        "AdamW and early stopping on a validation part of whole training samples. "
        + outputs.format(weights="model.pt"),
        epilog="Example: clothlab train cnn coll/ --dataset pull --label construction "
        "--epochs 60 --out models/cnn-pull",
    )
    _train_common(c, 5)
    c.add_argument("--epochs", type=int, default=60, help="most epochs per fit (default 60)")
    c.add_argument(
        "--patience", type=int, default=10, help="early-stopping patience, 0 = off (default 10)"
    )
    c.add_argument("--device", default="cpu", help="cpu (default), cuda or cuda:N")
    c.add_argument("--threads", type=int, default=1, help="CPU threads, 0 = all (default 1)")
    c.set_defaults(run=run_train_cnn)


def _register_explain(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("explain", help="explain a trained CNN (Grad-CAM)")
    group = p.add_subparsers(dest="explain_command", metavar="SUBCOMMAND", required=True)
    g = group.add_parser(
        "gradcam",
        help="Grad-CAM heat maps (F/T channel × time) of a trained CNN",
        description="Grad-CAM on the CNN's last convolution: one heat map per example, rows = "
        "F/T channels, 0–1, explaining the row's true class. Writes DIR/examples/*.png (at most "
        "--max-examples, spread over the classes), DIR/class-<class>.png (mean map per class), "
        "DIR/importance.json and DIR/importance.csv (mean importance per class and channel). "
        "For maps of unseen data, give samples the model was not trained on (or "
        "--exclude-training).",
    )
    g.add_argument("model", metavar="MODEL", help="a CNN model directory ('clothlab train cnn')")
    _source(g)
    g.add_argument(
        "--dataset",
        dest="name",
        metavar="NAME",
        help="dataset name (default: the model's, from model.json)",
    )
    g.add_argument(
        "--max-examples", type=int, default=12, metavar="N", help="per-example PNGs (default 12)"
    )
    g.add_argument(
        "--pooling",
        default="element",
        choices=("element", "channel", "global"),
        help="gradient weighting: element (default, per position, HiResCAM-style), channel, "
        "or global (the original Grad-CAM)",
    )
    g.add_argument(
        "--exclude-training",
        action="store_true",
        help="use only samples the model was neither trained nor validated on (by sample id)",
    )
    g.add_argument(
        "--correct-only",
        action="store_true",
        help="average only correctly classified rows in importance.* and the class maps' table",
    )
    g.add_argument("--out", required=True, metavar="DIR", help="output folder")
    g.set_defaults(run=run_gradcam)


def _register_analyze(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("analyze", help="t-SNE projections and the Paper D report")
    group = p.add_subparsers(dest="analyze_command", metavar="SUBCOMMAND", required=True)
    t = group.add_parser(
        "tsne",
        help="t-SNE of a dataset, coloured by construction and by material",
        description="Project every repetition to 2-D with t-SNE (channels standardised, PCA "
        "start). Writes DIR/tsne-<name>-construction.png, DIR/tsne-<name>-material.png and "
        "DIR/tsne-<name>.npz (coordinates, labels, perplexity, seed).",
    )
    _source(t)
    t.add_argument("--dataset", dest="name", required=True, metavar="NAME", help=_DATASET_HELP)
    t.add_argument("--seed", type=int, default=0, help="t-SNE seed (default 0)")
    t.add_argument(
        "--perplexity", type=float, default=30.0, help="perplexity, clipped to (N-1)/3 (30)"
    )
    t.add_argument("--threads", type=int, default=1, help="CPU threads, 0 = all (default 1)")
    t.add_argument("--out", required=True, metavar="DIR", help="output folder")
    t.set_defaults(run=run_tsne)
    _register_report(group)


def _register_report(group: argparse._SubParsersAction) -> None:
    r = group.add_parser(
        "textile-report",
        help="every classifier, map and projection, next to Paper D's numbers",
        description="For each dataset: the SVM (every signal for active-pull and active-twist, "
        "the 'all' row for the others), the CNN for material and construction with confusion "
        "matrices, Grad-CAM of split 0's CNN on that split's held-out rows, and t-SNE; then "
        "DIR/textile_report.md, DIR/textile_report.html (self-contained) and DIR/results.json "
        "with Paper D's trend checks. Resumable: each step's result is kept under DIR/parts/; a "
        "rerun with the same settings skips finished steps. Defaults (10 SVM splits, 3 CNN "
        "splits of at most 40 epochs) fit a laptop CPU for the 40-sample collection.",
        epilog="Smoke test: clothlab analyze textile-report coll/ --quick --out out/report",
    )
    r.add_argument("collection", metavar="DATASET_DIR", help=_SOURCE_HELP)
    r.add_argument(
        "--datasets",
        default="all",
        metavar="all|a,b",
        help=f"comma-separated datasets, or all (default): {_DATASETS}",
    )
    r.add_argument(
        "--svm-tables",
        default="active-pull,active-twist",
        metavar="all|a,b",
        help="datasets with every SVM signal row (default active-pull,active-twist, as Paper D)",
    )
    r.add_argument(
        "--splits", type=int, metavar="N", help="splits for the SVM and the CNN (default 10 / 3)"
    )
    r.add_argument("--epochs", type=int, metavar="N", help="most CNN epochs per split (40)")
    r.add_argument("--seed", type=int, default=0, help="seed of splits, weights, t-SNE (0)")
    r.add_argument("--device", default="cpu", help="CNN device: cpu (default), cuda, cuda:N")
    r.add_argument("--threads", type=int, default=1, help="CPU threads, 0 = all (default 1)")
    r.add_argument(
        "--quick",
        action="store_true",
        help="smoke test: 2 SVM splits, 2 CNN splits of 3 epochs (numbers not meaningful)",
    )
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    r.add_argument("--out", required=True, metavar="DIR", help="report folder")
    r.set_defaults(run=run_report)


def _register_predict(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "predict",
        help="apply a trained SVM or CNN to a dataset or a new recording",
        description="Predict the class of every repetition of DATASET with a saved model. "
        "DATASET may also be one sample file (samples/<id>.npz) of a collection. Without --out "
        "the CSV goes to stdout; the summary line goes to stderr then.",
    )
    p.add_argument("model", metavar="MODEL", help="a model directory ('clothlab train')")
    _source(p, ", or one sample file samples/<id>.npz")
    p.add_argument("--dataset", dest="name", metavar="NAME", help="dataset (default: the model's)")
    p.add_argument("--out", metavar="FILE.csv", help="write the predictions here")
    p.set_defaults(run=run_predict)


def _names(text: str, what: str) -> tuple[str, ...] | None:
    """``all`` → None, else the comma-separated names."""
    from clothlab.errors import ConfigError

    if text.strip() == "all":
        return None
    names = tuple(n.strip() for n in text.split(",") if n.strip())
    if not names:
        raise ConfigError(f"give {what} as 'all' or comma-separated names")
    return names


def run_train_svm(args: argparse.Namespace) -> int:
    """Train an SVM."""
    from clothlab.analysis.svm import SVMCfg
    from clothlab.analysis.textile_jobs import train_svm_job

    cfg = SVMCfg(C=args.C, splits=args.splits, seed=args.seed)
    signals = _names(args.signals, "--signals")
    summary = train_svm_job(args.source, args.name, args.label, args.out, signals, cfg)
    print(summary.text)
    return 0


def run_train_cnn(args: argparse.Namespace) -> int:
    """Train a CNN."""
    from clothlab.analysis.cnn import CNNCfg
    from clothlab.analysis.textile_jobs import train_cnn_job

    cfg = CNNCfg(epochs=args.epochs, patience=args.patience, splits=args.splits, seed=args.seed,
                 device=args.device, threads=args.threads)  # fmt: skip
    print(train_cnn_job(args.source, args.name, args.label, args.out, cfg).text)
    return 0


def run_gradcam(args: argparse.Namespace) -> int:
    """Explain a CNN."""
    from clothlab.analysis.textile_jobs import gradcam_job

    summary = gradcam_job(args.model, args.source, args.out, args.name, args.max_examples,
                          args.pooling, args.exclude_training, args.correct_only)  # fmt: skip
    print(summary.text)
    return 0


def run_tsne(args: argparse.Namespace) -> int:
    """Project a dataset."""
    from clothlab.analysis.textile_jobs import tsne_job

    threads = args.threads or None
    print(tsne_job(args.source, args.name, args.out, args.seed, args.perplexity, threads).text)
    return 0


def run_predict(args: argparse.Namespace) -> int:
    """Apply a model."""
    from clothlab.analysis.textile_jobs import predict_job

    text, summary = predict_job(args.model, args.source, args.name, args.out)
    if args.out is None:
        sys.stdout.write(text)
        print(summary.text, file=sys.stderr)
    else:
        print(summary.text)
    return 0


def run_report(args: argparse.Namespace) -> int:
    """Run the pipeline."""
    from dataclasses import replace

    from clothlab.analysis.textile_report_run import (
        TextileReportCfg,
        quick_cfg,
        run_textile_report,
    )

    cfg = quick_cfg() if args.quick else TextileReportCfg()
    changes = {"seed": args.seed, "device": args.device, "threads": args.threads}
    datasets = _names(args.datasets, "--datasets")
    tables = _names(args.svm_tables, "--svm-tables")
    changes |= {"datasets": datasets} if datasets else {}
    changes |= {"svm_tables": tables if tables else changes.get("datasets", cfg.datasets)}
    if args.splits is not None:
        changes |= {"svm_splits": args.splits, "cnn_splits": args.splits}
    if args.epochs is not None:
        changes["epochs"] = args.epochs
    md, html = run_textile_report(args.collection, args.out, replace(cfg, **changes),
                                  progress=not args.quiet)  # fmt: skip
    record = json.loads((Path(args.out) / "results.json").read_text(encoding="utf-8"))
    for key in dict.fromkeys(t["trend"] for t in record["trends"]):
        checks = [t for t in record["trends"] if t["trend"] == key]
        ok = sum(t["reproduced"] for t in checks)
        print(f"trend {key}: reproduced in {ok} of {len(checks)} comparisons")
    print(f"wrote {md} and {html}")
    return 0

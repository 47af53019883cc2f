"""The Paper D analysis pipeline: every classifier, map and projection, then one report.

:func:`run_textile_report` runs six *steps* per dataset (:data:`STEPS`) and hands the collected
results to :func:`~clothlab.analysis.report.write_textile_report`:

- ``svm``: Table D.1 (:func:`~clothlab.analysis.svm.svm_table`, every signal row) for the
  datasets of :attr:`TextileReportCfg.svm_tables`; the ``all`` row alone for the others (enough
  for the trend checks);
- ``cnn-material``, ``cnn-construction``: :func:`~clothlab.analysis.cnn.cnn_accuracy` with a
  confusion PNG; split 0's model is saved under ``models/<dataset>-<target>-split0/``;
- ``gradcam-material``, ``gradcam-construction``: that split-0 model explains the **held-out**
  rows of split 0 (samples it never saw, neither in fitting nor in validation); one
  class-average map per class and the class × channel importance table;
- ``tsne``: both colourings (:func:`~clothlab.analysis.tsne.tsne_for_dataset`).

Output folder::

    textile_report.md, textile_report.html, results.json   (the report)
    parts/<dataset>/<step>.json                            (one partial result per step)
    figures/<dataset>/…png                                 (confusion, Grad-CAM, t-SNE)
    models/<dataset>-<target>-split0/                      (the CNNs Grad-CAM explains)

Resuming: a step's partial result is written atomically when the step finishes, with a *key*
(SHA-256 of the step, the dataset, the settings that step depends on, and a fingerprint of the
data: the SHA-256 of every file of a collection, or an export's recorded checksum). A rerun
skips every step whose part has the same key and whose files still exist, so an interrupted
run continues where it stopped and a finished one only rewrites the report. Changing one
setting reruns only the steps it affects (``--epochs`` reruns the CNN and Grad-CAM steps, not
the SVM or t-SNE).
"""

from __future__ import annotations

import hashlib
import json
import os
import time
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Any

from clothlab.analysis.textile_data import dataset_provenance, split_seeds
from clothlab.analysis.textile_report_steps import STEP_FUNCTIONS, ReportRun, load_dataset
from clothlab.errors import ConfigError, UnknownNameError
from clothlab.platform.atomic import write_json_atomic
from clothlab.textile.datasets import DATASETS, DEFAULT_BINS, dataset_spec

__all__ = ["STEPS", "TextileReportCfg", "data_fingerprint", "quick_cfg", "run_textile_report"]

STEPS: tuple[str, ...] = (
    "svm",
    "cnn-material",
    "cnn-construction",
    "gradcam-material",
    "gradcam-construction",
    "tsne",
)
"""The steps run for every dataset, in order (Grad-CAM needs its CNN step's model)."""
_PART_FORMAT = 1


@dataclass(frozen=True)
class TextileReportCfg:
    """What the pipeline runs, and how.

    The defaults are sized for a laptop CPU on the full collection (40 samples × 20
    repetitions, 800 rows per dataset). On a synthetic collection of that size, one thread of a
    shared 2-core CPU ran all six datasets in 531 s (SVM 229 s, CNN 258 s with early stopping
    after 9–16 epochs, t-SNE 30 s, Grad-CAM 7 s); at 0.5 s (6 channels) to 0.7 s (12 channels)
    per epoch, CNN splits that all ran the full 40 epochs would make it about 18 minutes.
    """

    datasets: tuple[str, ...] = tuple(DATASETS)
    """Datasets to analyse (registry names or Paper D aliases; all six by default)."""
    svm_tables: tuple[str, ...] = ("active-pull", "active-twist")
    """Datasets that get the full per-signal SVM table (Paper D reports these two); the others
    get the ``all`` row only. Names not in :attr:`datasets` are ignored."""
    svm_splits: int = 10
    """Sample-level train/test splits per SVM accuracy."""
    svm_C: float = 1.0
    """SVM inverse regularisation strength."""
    cnn_splits: int = 3
    """Sample-level train/test splits per CNN accuracy (split 0's model feeds Grad-CAM)."""
    epochs: int = 40
    """Most CNN training epochs per split."""
    patience: int = 8
    """CNN early-stopping patience [epochs without a lower validation loss]."""
    test_fraction: float = 0.1
    """Share of the samples in each test side (Paper D: 90/10)."""
    seed: int = 0
    """One seed for the SVM and CNN splits, the CNN weights (split k: seed + k) and t-SNE."""
    device: str = "cpu"
    """Where the CNN trains: ``cpu``, ``cuda`` or ``cuda:N``."""
    threads: int = 1
    """CPU threads for the CNN and t-SNE (0: the libraries' defaults, every core)."""
    pooling: str = "element"
    """Grad-CAM pooling (``element``, ``channel`` or ``global``; see ``gradcam``)."""
    perplexity: float = 30.0
    """t-SNE perplexity (clipped for small datasets)."""
    n_bins: int = DEFAULT_BINS
    """Values per channel (150 as in Paper D)."""
    quick: bool = False
    """Whether this is the smoke-test configuration (:func:`quick_cfg`); noted in the report."""

    def __post_init__(self) -> None:
        if not self.datasets:
            raise ConfigError(f"choose at least one dataset of: {', '.join(DATASETS)}")
        names = tuple(dict.fromkeys(dataset_spec(n).name for n in self.datasets))
        object.__setattr__(self, "datasets", names)
        tables = tuple(dict.fromkeys(dataset_spec(n).name for n in self.svm_tables))
        object.__setattr__(self, "svm_tables", tables)
        from clothlab.analysis.gradcam import POOLINGS

        if self.pooling not in POOLINGS:
            raise UnknownNameError("Grad-CAM pooling", str(self.pooling), POOLINGS)
        if not float(self.perplexity) > 0:
            raise ConfigError(f"perplexity must be > 0, got {self.perplexity!r}")
        if isinstance(self.n_bins, bool) or not isinstance(self.n_bins, int) or self.n_bins < 17:
            raise ConfigError(f"n_bins must be a whole number ≥ 17, got {self.n_bins!r}")
        self.svm_cfg()  # validates splits, C, test fraction
        self.cnn_cfg()  # validates epochs, patience, device, threads

    def svm_cfg(self):
        """The :class:`~clothlab.analysis.svm.SVMCfg` of the SVM steps."""
        from clothlab.analysis.svm import SVMCfg

        return SVMCfg(
            C=self.svm_C, splits=self.svm_splits, test_fraction=self.test_fraction, seed=self.seed
        )

    def cnn_cfg(self):
        """The :class:`~clothlab.analysis.cnn.CNNCfg` of the CNN and Grad-CAM steps."""
        from clothlab.analysis.cnn import CNNCfg

        return CNNCfg(
            epochs=self.epochs,
            patience=self.patience,
            splits=self.cnn_splits,
            test_fraction=self.test_fraction,
            seed=self.seed,
            device=self.device,
            threads=self.threads,
        )


def quick_cfg(**overrides: Any) -> TextileReportCfg:
    """The smoke-test configuration: 2 SVM splits, 2 CNN splits of 3 epochs (then overrides)."""
    base = TextileReportCfg(svm_splits=2, cnn_splits=2, epochs=3, patience=0, quick=True)
    return replace(base, **overrides)


# --------------------------------------------------------------------------- keys, parts


def data_fingerprint(source: str | os.PathLike[str], prov: dict[str, Any]) -> str:
    """SHA-256 naming the data: of every file of a collection, or an export's checksum."""
    h = hashlib.sha256()
    path = Path(source)
    if prov["kind"] == "collection":
        files = [path / "collection.json", *sorted((path / "samples").glob("*.npz"))]
        for f in files:
            h.update(f.name.encode() + b"\0")
            with open(f, "rb") as fh:
                while block := fh.read(1 << 20):
                    h.update(block)
    else:
        fields = ("data_format", "sha256", "samples", "reps", "downsample")
        h.update(json.dumps({k: prov.get(k) for k in fields}, sort_keys=True).encode())
    return h.hexdigest()


def _step_params(cfg: TextileReportCfg, step: str, dataset: str) -> dict[str, Any]:
    if step == "svm":
        rows = "table" if dataset in cfg.svm_tables else "all"
        return {"svm": asdict(cfg.svm_cfg()), "rows": rows, "n_bins": cfg.n_bins}
    if step == "tsne":
        return {"seed": cfg.seed, "perplexity": cfg.perplexity, "n_bins": cfg.n_bins}
    cnn = {k: v for k, v in asdict(cfg.cnn_cfg()).items() if k != "threads"}
    params = {"cnn": cnn, "n_bins": cfg.n_bins}
    return params | ({"pooling": cfg.pooling} if step.startswith("gradcam") else {})


def _key(cfg: TextileReportCfg, step: str, dataset: str, fingerprint: str) -> str:
    record = {"format": _PART_FORMAT, "step": step, "dataset": dataset, "data": fingerprint}
    record["params"] = _step_params(cfg, step, dataset)
    return hashlib.sha256(json.dumps(record, sort_keys=True).encode()).hexdigest()


def _part_path(out: Path, dataset: str, step: str) -> Path:
    return out / "parts" / dataset / f"{step}.json"


def _files_of(part: dict[str, Any], out: Path) -> list[Path]:
    files = [out / e["image"] for kind in ("tsne", "confusion") for e in part.get(kind, [])]
    files += [out / p for e in part.get("gradcam", []) for p in e["images"]]
    return files + [out / m / "model.json" for m in part.get("models", [])]


def _finished(path: Path, key: str, out: Path) -> dict[str, Any] | None:
    """The stored part at ``path`` if it has ``key`` and its files exist, else None."""
    try:
        part = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(part, dict) or part.get("key") != key:
        return None
    files_there = all(f.is_file() for f in _files_of(part["results"], out))
    return part | {"reused": True} if files_there else None


# --------------------------------------------------------------------------- the run


def run_textile_report(
    source: str | os.PathLike[str],
    out_dir: str | os.PathLike[str],
    cfg: TextileReportCfg | None = None,
    progress: bool = True,
) -> tuple[Path, Path]:
    """Run every step for every chosen dataset (skipping finished ones), then write the report.

    Args:
        source: A collection directory or an export file.
        out_dir: The report folder (see the module docstring for its layout).
        cfg: The settings (:class:`TextileReportCfg` defaults if None).
        progress: Show a progress bar over the steps.

    Returns:
        ``(markdown_path, html_path)`` of the report.

    Raises:
        DatasetError: The source is unreadable or too small to split.
        ConfigError: Bad settings (e.g. CUDA asked for but absent).
    """
    from tqdm import tqdm

    from clothlab.analysis.report import write_textile_report

    cfg = cfg or TextileReportCfg()
    prov = dataset_provenance(source)
    fingerprint = data_fingerprint(source, prov)
    run = ReportRun(Path(source), Path(out_dir), cfg, prov.get("window_s"))
    parts: dict[str, dict[str, dict[str, Any]]] = {}
    started = time.perf_counter()
    bar = tqdm(total=len(cfg.datasets) * len(STEPS), unit="step", disable=not progress)
    try:
        for name in cfg.datasets:
            loaded: list = []  # the dataset, loaded once and only if a step must run
            for step in STEPS:
                bar.set_description(f"{name} {step}")
                key = _key(cfg, step, name, fingerprint)
                part = _finished(_part_path(run.out, name, step), key, run.out)
                if part is None:
                    loaded = loaded or [load_dataset(run, name)]
                    part = _run_step(run, loaded[0], step, key)
                parts.setdefault(name, {})[step] = part
                bar.update(1)
    finally:
        bar.close()
    results = _merge(parts, cfg)
    provenance = _provenance(prov, cfg, parts, time.perf_counter() - started)
    return write_textile_report(run.out, results, provenance)


def _run_step(run: ReportRun, ds, step: str, key: str) -> dict[str, Any]:
    """Run one step and store its part atomically; the part, marked as not reused."""
    t0 = time.perf_counter()
    results = STEP_FUNCTIONS[step.split("-")[0]](run, ds, step)
    part = {"key": key, "step": step, "dataset": ds.name, "results": results}
    part["wall_s"] = time.perf_counter() - t0
    write_json_atomic(_part_path(run.out, ds.name, step), part)
    return part | {"reused": False}


def _merge(parts: dict[str, dict[str, dict[str, Any]]], cfg: TextileReportCfg) -> dict[str, Any]:
    results: dict[str, list] = {k: [] for k in ("svm", "cnn", "gradcam", "tsne", "confusion")}
    for steps in parts.values():
        for part in steps.values():
            for kind, entries in part["results"].items():
                if kind in results:
                    results[kind] += entries
    return {**results, "notes": _notes(cfg)}


def _notes(cfg: TextileReportCfg) -> list[str]:
    tables = ", ".join(n for n in cfg.datasets if n in cfg.svm_tables) or "no dataset"
    stopping = (
        f"early stopping after {cfg.patience} epochs without a lower validation loss"
        if cfg.patience
        else "no early stopping (the epoch of least validation loss is kept)"
    )
    notes = [
        f"Accuracies: SVM over {cfg.svm_splits} and CNN over {cfg.cnn_splits} sample-level "
        f"train/test splits ({100 * cfg.test_fraction:g} % of the samples in test, stratified "
        f"by textile class), seed {cfg.seed}; CNN at most {cfg.epochs} epochs, {stopping}.",
        f"SVM: every signal row for {tables}; the 'all' row only for the others.",
        "GradCAM: for each dataset and label, the CNN of split 0 (trained on that split's "
        "training samples) explains the held-out rows of split 0; each image is the mean map "
        f"of one true class's held-out rows (pooling '{cfg.pooling}').",
    ]
    if cfg.quick:
        notes.insert(0, "QUICK RUN (smoke test): few splits and epochs; numbers not meaningful.")
    return notes


def _provenance(prov, cfg, parts, wall_s: float) -> dict[str, Any]:
    from clothlab.platform.provenance import provenance

    seeds = {
        "seed": cfg.seed,
        "svm_split_seeds": split_seeds(cfg.seed, cfg.svm_splits),
        "cnn_split_seeds": split_seeds(cfg.seed, cfg.cnn_splits),
        "cnn_weight_seeds": [cfg.seed + k for k in range(cfg.cnn_splits)],
        "tsne_seed": cfg.seed,
        "sample_seeds": prov.get("seeds"),
    }
    steps = {n: {s: round(p["wall_s"], 3) for s, p in st.items()} for n, st in parts.items()}
    reused = sum(p["reused"] for st in parts.values() for p in st.values())
    timings = {"step_wall_s": steps, "this_run_wall_s": round(wall_s, 3)}
    timings |= {"steps_run_now": sum(len(st) for st in parts.values()) - reused}
    timings |= {"steps_reused": reused}
    return {
        "dataset_source": prov,
        "config": asdict(cfg),
        "seeds": seeds,
        "versions": provenance(),
        "timings": timings,
    }

"""Paper D's real-robot classification results as data, and the trends they show.

Source: the thesis' Paper D (textile classification from wrist F/T while pulling and twisting),
as restated in ``SPEC.md`` §8:

- :data:`SVM_TABLE` — Table D.1: linear-SVM test accuracy on the **active** arm per F/T signal
  (``Fx`` … ``Tz``, and ``all`` six together), for pull and twist, material (3 classes) and
  construction (2 classes). Keyed by clothlab dataset name (``active-pull``, ``active-twist``).
- :data:`CNN_TABLE` — Table D.2: CNN test accuracy (90/10 split) for each of the six datasets,
  keyed by clothlab dataset name (see :data:`clothlab.textile.datasets.DATASETS`).

Numbers are stored in **percent**, exactly as printed. Simulated results are accuracies as
fractions in ``[0, 1]``; :func:`check_trends` compares both in percent.

The paper's two trends (:data:`TRENDS`): construction is easier than material (every dataset,
both classifiers), and pull beats twist (for each arm set and target). :func:`check_trends`
says, comparison by comparison, whether simulated results reproduce them.
"""

from __future__ import annotations

import numbers
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

from clothlab.errors import ConfigError

__all__ = [
    "CNN_TABLE",
    "PAIRS",
    "SIGNALS",
    "SVM_TABLE",
    "TRENDS",
    "PaperAccuracy",
    "TrendCheck",
    "accuracy_table",
    "check_trends",
    "paper_accuracy",
]

SIGNALS: tuple[str, ...] = ("Fx", "Fy", "Fz", "Tx", "Ty", "Tz", "all")
"""The rows of Table D.1: each F/T signal alone, then all six together."""
TRENDS: dict[str, str] = {
    "construction-easier": "construction is easier to classify than material",
    "pull-beats-twist": "pull gives higher accuracy than twist",
}
"""The trends Paper D states, by key."""
PAIRS: tuple[tuple[str, str], ...] = (
    ("active-pull", "active-twist"),
    ("passive-pull", "passive-twist"),
    ("pull", "twist"),
)
"""(pull dataset, twist dataset) with the same arms, compared by the pull-beats-twist trend."""


@dataclass(frozen=True)
class PaperAccuracy:
    """One cell pair of Paper D: test accuracy for material and for construction."""

    material: float
    """Accuracy with the 3 material classes (wool, polyester, cotton) [%]."""
    construction: float
    """Accuracy with the 2 construction classes (woven, knitted) [%]."""

    def of(self, target: str) -> float:
        """The accuracy [%] for ``target`` (``material`` or ``construction``)."""
        if target not in ("material", "construction"):
            raise ConfigError(f"unknown target {target!r}; choose material or construction")
        return float(getattr(self, target))


def _rows(values: Iterable[tuple[float, float]]) -> dict[str, PaperAccuracy]:
    return {s: PaperAccuracy(m, c) for s, (m, c) in zip(SIGNALS, values, strict=True)}


SVM_TABLE: dict[str, dict[str, PaperAccuracy]] = {
    "active-pull": _rows([(30, 82), (32, 63), (70, 100), (42, 75), (44, 83), (40, 53), (80, 100)]),
    "active-twist": _rows([(45, 57), (38, 52), (53, 73), (38, 63), (38, 63), (45, 59), (70, 87)]),
}
"""Table D.1 (thesis, Paper D): linear SVM, active arm, test accuracy [%] per signal.

``SVM_TABLE[dataset][signal]`` with dataset ``active-pull`` or ``active-twist`` and signal one of
:data:`SIGNALS`. The paper reports no per-signal SVM numbers for the passive arm or both arms.
"""

CNN_TABLE: dict[str, PaperAccuracy] = {
    "active-pull": PaperAccuracy(87.5, 100.0),
    "passive-pull": PaperAccuracy(85.8, 96.7),
    "active-twist": PaperAccuracy(76.7, 95.0),
    "passive-twist": PaperAccuracy(78.3, 89.2),
    "pull": PaperAccuracy(95.0, 100.0),
    "twist": PaperAccuracy(79.0, 91.7),
}
"""Table D.2 (thesis, Paper D): CNN test accuracy [%] (90/10 split) per dataset."""


def paper_accuracy(classifier: str, dataset: str, target: str, signal: str = "all") -> float | None:
    """Paper D's accuracy [%] for one cell, or ``None`` where the paper gives none.

    Args:
        classifier: ``svm`` (Table D.1) or ``cnn`` (Table D.2).
        dataset: A clothlab dataset name (``active-pull`` …).
        target: ``material`` or ``construction``.
        signal: SVM only: one of :data:`SIGNALS`.
    """
    if classifier == "svm":
        cell = SVM_TABLE.get(dataset, {}).get(signal)
    elif classifier == "cnn":
        cell = CNN_TABLE.get(dataset)
    else:
        raise ConfigError(f"unknown classifier {classifier!r}; choose svm or cnn")
    return None if cell is None else cell.of(target)


@dataclass(frozen=True)
class TrendCheck:
    """Whether simulated accuracies reproduce one of Paper D's trends in one comparison."""

    trend: str
    """Key of :data:`TRENDS`."""
    classifier: str
    """``svm`` (the ``all``-signal row) or ``cnn``."""
    subject: str
    """What is compared: a dataset (construction-easier) or ``pull vs twist, <target>``."""
    higher: str
    """What the paper says scores higher (``construction``, or the pull dataset)."""
    lower: str
    """What the paper says scores lower (``material``, or the twist dataset)."""
    simulated_pct: tuple[float, float]
    """Simulated accuracy [%] of (higher, lower)."""
    paper_pct: tuple[float, float] | None
    """Paper D's accuracy [%] of (higher, lower), or ``None`` where the paper has no number."""
    reproduced: bool
    """True when the simulated ``higher`` is strictly above the simulated ``lower``."""

    @property
    def sentence(self) -> str:
        """The check in one plain sentence, numbers included."""
        sim_hi, sim_lo = self.simulated_pct
        verdict = "reproduced" if self.reproduced else "NOT reproduced"
        text = (
            f"{self.classifier.upper()} {self.subject}: {self.higher} {sim_hi:.1f} % vs "
            f"{self.lower} {sim_lo:.1f} % in simulation — {verdict}"
        )
        if self.paper_pct is not None:
            text += f" (paper: {self.paper_pct[0]:g} % vs {self.paper_pct[1]:g} %)"
        return text + "."


def _fraction(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ConfigError(f"{where}: accuracy must be a number, got {value!r}")
    if not 0.0 <= float(value) <= 1.0:
        raise ConfigError(
            f"{where}: accuracy {value!r} is not a fraction in [0, 1] (give 0.875, not 87.5)"
        )
    return float(value)


def _svm_means(table: Mapping[str, Any], where: str) -> dict[str, float]:
    if isinstance(table["rows"], Mapping):  # svm_table's form: {signal: {target: cell}}
        rows = [table["rows"]["all"]] if "all" in table["rows"] else []
    else:
        rows = [r for r in table["rows"] if r.get("signal") == "all"]
    if not rows:  # a table of single signals: nothing to compare with the trends
        return {}
    out = {}
    for target in ("material", "construction"):
        if target in rows[0]:
            out[target] = _fraction(rows[0][target]["mean"], f"{where} all/{target}")
    return out


def accuracy_table(results: Iterable[Mapping[str, Any]]) -> dict[str, dict[str, dict[str, float]]]:
    """Collect mean accuracies by classifier, dataset and target from result records.

    Args:
        results: SVM tables (``{"dataset", "rows": [...]}``; only the ``all`` row is used, a
            table without one is skipped) and/or CNN
            results (``{"dataset", "target", "mean", ...}``), as described in
            :mod:`clothlab.analysis.report`.

    Returns:
        ``{"svm"|"cnn": {dataset: {target: mean fraction}}}``.

    Raises:
        ConfigError: A record is neither kind, or an accuracy is not a fraction in [0, 1].
    """
    table: dict[str, dict[str, dict[str, float]]] = {"svm": {}, "cnn": {}}
    for i, rec in enumerate(results):
        where = f"result {i} ({rec.get('dataset', '?')})"
        if "rows" in rec and "dataset" in rec:
            table["svm"].setdefault(rec["dataset"], {}).update(_svm_means(rec, where))
        elif {"dataset", "target", "mean"} <= set(rec):
            mean = _fraction(rec["mean"], where)
            table["cnn"].setdefault(rec["dataset"], {})[rec["target"]] = mean
        else:
            raise ConfigError(
                f"{where}: neither an SVM table (keys dataset, rows) nor a CNN result "
                f"(keys dataset, target, mean); got keys {sorted(rec)}"
            )
    return table


def _check(
    trend: str,
    clf: str,
    subject: str,
    names: tuple[str, str],
    sim: tuple[float, float],
    paper: tuple[float | None, ...],
) -> TrendCheck:
    sim_pct = (100.0 * sim[0], 100.0 * sim[1])
    paper_pct = None if None in paper else (float(paper[0]), float(paper[1]))
    return TrendCheck(trend, clf, subject, *names, sim_pct, paper_pct, sim_pct[0] > sim_pct[1])


def check_trends(results: Iterable[Mapping[str, Any]]) -> list[TrendCheck]:
    """Check Paper D's trends on simulated SVM and/or CNN results.

    Comparisons made (each where both numbers exist in ``results``):

    - ``construction-easier``: per classifier and dataset, construction accuracy > material.
    - ``pull-beats-twist``: per classifier, target and arm set of :data:`PAIRS`, the pull
      dataset's accuracy > the twist dataset's.

    SVM tables are compared on their ``all``-signal row. A tie counts as not reproduced.

    Args:
        results: SVM tables and/or CNN results (see :func:`accuracy_table`).

    Returns:
        One :class:`TrendCheck` per comparison, SVM before CNN; empty if nothing is comparable.

    Raises:
        ConfigError: A record is malformed (see :func:`accuracy_table`).
    """
    checks: list[TrendCheck] = []
    for clf, by_dataset in accuracy_table(results).items():
        for ds, acc in by_dataset.items():
            if {"material", "construction"} <= set(acc):
                sim = (acc["construction"], acc["material"])
                paper = tuple(paper_accuracy(clf, ds, t) for t in ("construction", "material"))
                names = ("construction", "material")
                checks.append(_check("construction-easier", clf, ds, names, sim, paper))
        for pull, twist in PAIRS:
            for target in ("material", "construction"):
                if target in by_dataset.get(pull, {}) and target in by_dataset.get(twist, {}):
                    sim = (by_dataset[pull][target], by_dataset[twist][target])
                    paper = (paper_accuracy(clf, pull, target), paper_accuracy(clf, twist, target))
                    subject = f"pull vs twist, {target}"
                    checks.append(
                        _check("pull-beats-twist", clf, subject, (pull, twist), sim, paper)
                    )
    return checks

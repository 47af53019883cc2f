"""The textile classification report: simulated results next to Paper D's, as Markdown and HTML.

:func:`write_textile_report` is pure — it trains nothing and reads only ``results``,
``provenance`` and the image files they name — so a report can be rebuilt from a saved
``results.json`` (:func:`read_results`). It writes three files into ``out_dir``
(:data:`REPORT_FILES`): ``textile_report.md``, ``textile_report.html`` (self-contained: images
as base64 ``data:`` URIs, inline CSS, no links) and ``results.json``
(``{"format", "version", "results", "provenance", "trends"}``).

``results`` schema (JSON-able dict; every top-level key optional, no others allowed).
Accuracies are **fractions in [0, 1]**; the report shows percent. ``dataset`` is a name of
:data:`clothlab.textile.datasets.DATASETS` (or a Paper D alias such as ``D_active^pull``);
``target`` is ``material`` or ``construction``::

    {
      "svm": [{                       # (a) one table per dataset (and label, if trained apart)
        "dataset": "active-pull",
        "rows": [{"signal": "Fx",     # Fx Fy Fz Tx Ty Tz or "all" (others allowed, no paper value)
                  "material": {"mean": 0.41, "std": 0.05},       # at least one target per row
                  "construction": {"mean": 0.83, "std": 0.04}}],
        "train_seconds": 1.2,         # optional
      }],
      "cnn": [{                       # (b) one result per dataset and target
        "dataset": "pull", "target": "material", "mean": 0.9, "std": 0.03,
        "per_split": [0.9, 0.87],     # accuracy of each split
        "confusion": [[18, 2, 0], ...],  # K×K counts, rows true, columns predicted
        "classes": ["wool", "polyester", "cotton"],  # the K class names
        "train_seconds": 35.0,
      }],
      "gradcam": [{                   # (c)
        "dataset": "pull", "target": "construction",
        "images": ["gradcam/pull-construction-woven.png", ...],   # at least one
        "table": {"channels": ["active.Fx", ...], "classes": ["woven", "knitted"],
                  "importance": [[0.1, ...], ...],                # classes × channels, 0–1
                  "counts": [40, 40]},    # optional; None in importance: class had no examples
      }],
      "tsne": [{"dataset": "pull", "colour_by": "material", "image": "tsne/....png"}],  # (d)
      "confusion": [{"dataset": "pull", "target": "material", "image": "....png",     # (e)
                     "classifier": "cnn"}],                      # classifier optional
      "notes": ["free text shown at the top"],                   # optional
    }

Also accepted (see :data:`ALIASES`), as ``svm_table`` and ``CNNResult.to_dict`` spell them:
``rows`` as ``{signal: {target: cell}}``, ``train_s`` for ``train_seconds``, ``accuracies`` for
``per_split``; an entry whose ``unit`` is not ``fraction`` is refused. Optional extra keys
inside entries are kept and ignored. A relative image path is looked up
under ``out_dir`` first, then relative to the current folder; ``results.json`` stores it
relative to ``out_dir`` when it lies there (absolute otherwise).

``provenance``: a JSON-able dict shown in full; the keys ``config``, ``seeds``, ``versions``
and ``dataset_source`` are listed first (``not recorded`` where missing). Trend checks come from
:func:`clothlab.analysis.paper_d.check_trends`.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from clothlab.analysis.paper_d import check_trends
from clothlab.errors import ConfigError
from clothlab.platform.atomic import dumps_json, to_jsonable, write_text_atomic
from clothlab.textile.datasets import TARGETS, dataset_spec

__all__ = [
    "FORMAT",
    "REPORT_FILES",
    "SCHEMA",
    "ReportError",
    "read_results",
    "validate_results",
    "write_textile_report",
]

FORMAT, VERSION = "clothlab-textile-report", 1
REPORT_FILES = {"md": "textile_report.md", "html": "textile_report.html", "json": "results.json"}
"""The files :func:`write_textile_report` writes, by kind."""
SCHEMA: dict[str, tuple[str, ...]] = {
    "svm": ("dataset", "rows"),
    "cnn": (
        "dataset",
        "target",
        "mean",
        "std",
        "per_split",
        "confusion",
        "classes",
        "train_seconds",
    ),
    "gradcam": ("dataset", "target", "images", "table"),
    "tsne": ("dataset", "colour_by", "image"),
    "confusion": ("dataset", "target", "image"),
}
"""Required keys of each entry kind of ``results`` (``notes`` is a list of strings)."""


class ReportError(ConfigError):
    """The results or provenance given to the report are malformed or name missing files."""


ALIASES: dict[str, dict[str, str]] = {
    "svm": {"train_s": "train_seconds"},
    "cnn": {"accuracies": "per_split", "train_s": "train_seconds"},
}
"""Accepted alternative key → schema key (the ``to_dict`` spellings of ``svm.py``/``cnn.py``)."""


def _unalias(entry: Mapping[str, Any], kind: str, where: str) -> dict[str, Any]:
    out = dict(entry)
    for alias, key in ALIASES.get(kind, {}).items():
        if alias in out and key not in out:
            out[key] = out.pop(alias)
    if kind == "svm" and isinstance(out.get("rows"), Mapping):  # {signal: {target: cell}}
        out["rows"] = [{"signal": sig, **cells} for sig, cells in out["rows"].items()]
    if out.get("unit", "fraction") != "fraction":
        raise ReportError(f"{where}: unit {out['unit']!r}; accuracies must be fractions (0–1)")
    return out


def _need(entry: Any, kind: str, where: str) -> dict[str, Any]:
    if not isinstance(entry, Mapping):
        raise ReportError(f"{where}: expected a dict, got {type(entry).__name__}")
    entry = _unalias(entry, kind, where)
    missing = [k for k in SCHEMA[kind] if k not in entry]
    if missing:
        raise ReportError(
            f"{where} lacks key(s) {', '.join(map(repr, missing))}; a {kind} entry needs: "
            f"{', '.join(SCHEMA[kind])} (see clothlab.analysis.report)"
        )
    try:
        entry["dataset"] = dataset_spec(str(entry["dataset"])).name
    except ConfigError as err:
        raise ReportError(f"{where}: {err}") from None
    for key in ("target", "colour_by"):
        if key in SCHEMA[kind] and entry[key] not in TARGETS:
            raise ReportError(f"{where}: {key} {entry[key]!r} is not one of {', '.join(TARGETS)}")
    return entry


def _accuracy(value: Any, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float) or not 0 <= value <= 1:
        raise ReportError(f"{where}: {value!r} is not an accuracy fraction in [0, 1]")
    return float(value)


def _seconds(entry: dict[str, Any], where: str) -> None:
    value = entry.get("train_seconds", 0.0)
    if isinstance(value, bool) or not isinstance(value, int | float) or value < 0:
        raise ReportError(f"{where}.train_seconds: {value!r} is not a time ≥ 0 in seconds")


def _check_svm(entry: dict[str, Any], where: str) -> None:
    _seconds(entry, where)
    if not isinstance(entry["rows"], list) or not entry["rows"]:
        raise ReportError(f"{where}: 'rows' must be a non-empty list of per-signal rows")
    for j, row in enumerate(entry["rows"]):
        at = f"{where}.rows[{j}]"
        if not isinstance(row, Mapping) or "signal" not in row:
            raise ReportError(f"{at} lacks key 'signal' (Fx, Fy, Fz, Tx, Ty, Tz or all)")
        targets = [t for t in TARGETS if t in row]
        if not targets:
            raise ReportError(f"{at} has neither 'material' nor 'construction'")
        for t in targets:
            cell = row[t]
            if not isinstance(cell, Mapping) or not {"mean", "std"} <= set(cell):
                raise ReportError(f"{at}.{t} needs keys 'mean' and 'std'")
            _accuracy(cell["mean"], f"{at}.{t}.mean")
            _accuracy(cell["std"], f"{at}.{t}.std")


def _check_cnn(entry: dict[str, Any], where: str) -> None:
    from clothlab.analysis.confusion import check_confusion

    _seconds(entry, where)
    _accuracy(entry["mean"], f"{where}.mean")
    _accuracy(entry["std"], f"{where}.std")
    if not isinstance(entry["per_split"], list) or not entry["per_split"]:
        raise ReportError(f"{where}.per_split must be a non-empty list of split accuracies")
    for j, acc in enumerate(entry["per_split"]):
        _accuracy(acc, f"{where}.per_split[{j}]")
    try:
        check_confusion(entry["confusion"], entry["classes"])
    except ConfigError as err:
        raise ReportError(f"{where}: {err}") from None


def _check_gradcam(entry: dict[str, Any], where: str) -> None:
    table = entry["table"]
    if not isinstance(table, Mapping) or not {"channels", "classes", "importance"} <= set(table):
        raise ReportError(f"{where}.table needs keys 'channels', 'classes', 'importance'")
    shape = (len(table["classes"]), len(table["channels"]))
    rows = table["importance"]
    if len(rows) != shape[0] or any(len(r) != shape[1] for r in rows):
        raise ReportError(f"{where}.table.importance must be classes × channels = {shape}")
    for r in rows:
        if any(v is not None and not isinstance(v, int | float) for v in r):
            raise ReportError(f"{where}.table.importance holds a value that is not a number")
    if "counts" in table and len(table["counts"]) != shape[0]:
        raise ReportError(f"{where}.table.counts must have one count per class ({shape[0]})")
    if not isinstance(entry["images"], list) or not entry["images"]:
        raise ReportError(f"{where}.images must be a non-empty list of PNG paths")


def _resolve(path: Any, out_dir: Path, where: str) -> Path:
    p = Path(str(path))
    for candidate in [p] if p.is_absolute() else [out_dir / p, p]:
        if candidate.is_file():
            return candidate.resolve()
    raise ReportError(f"{where}: image {str(path)!r} not found (looked under {out_dir} and .)")


def _stored(path: Path, out_dir: Path) -> str:
    try:
        return path.relative_to(out_dir.resolve()).as_posix()
    except ValueError:
        return str(path)


def _plain(obj: Any, what: str) -> Any:
    """``obj`` as plain JSON types (numpy → Python, paths → str, NaN → None)."""
    try:
        return json.loads(dumps_json(obj))
    except TypeError as err:
        raise ReportError(f"{what} are not JSON-able: {err}") from None


def validate_results(results: Mapping[str, Any], out_dir: str | Path = ".") -> dict[str, Any]:
    """Check ``results`` against the schema; returns a normalised copy in plain JSON types.

    numpy values become Python numbers and lists, paths strings, NaN ``None``. Dataset names
    become registry names; image paths are resolved (see the module docstring) and stored
    relative to ``out_dir`` where they lie inside it.

    Raises:
        ReportError: An unknown top-level key, a missing key (the message names the entry and
            lists the keys it needs), a bad value, or an image file that does not exist.
    """
    if not isinstance(results, Mapping):
        raise ReportError(f"results must be a dict, got {type(results).__name__}")
    results = _plain(results, "results")
    unknown = sorted(set(results) - set(SCHEMA) - {"notes"})
    if unknown:
        raise ReportError(f"unknown results key(s) {unknown}; allowed: {[*SCHEMA, 'notes']}")
    out_dir = Path(out_dir)
    if not isinstance(results.get("notes", []), list):
        raise ReportError("results['notes'] must be a list of strings")
    clean: dict[str, Any] = {"notes": [str(n) for n in results.get("notes", [])]}
    checks = {"svm": _check_svm, "cnn": _check_cnn, "gradcam": _check_gradcam}
    for kind in SCHEMA:
        entries = results.get(kind, [])
        if not isinstance(entries, list):
            raise ReportError(f"results[{kind!r}] must be a list of entries")
        clean[kind] = []
        for i, raw in enumerate(entries):
            where = f"results[{kind!r}][{i}]"
            entry = _need(raw, kind, where)
            checks.get(kind, lambda e, w: None)(entry, where)
            if "image" in entry:
                entry["image"] = _stored(_resolve(entry["image"], out_dir, where), out_dir)
            if kind == "gradcam":
                images = [_resolve(p, out_dir, where) for p in entry["images"]]
                entry["images"] = [_stored(p, out_dir) for p in images]
            clean[kind].append(entry)
    _no_duplicates(clean)
    return clean


def _no_duplicates(clean: dict[str, Any]) -> None:
    seen: set[tuple[str, ...]] = set()
    keys = [
        ("svm", t["dataset"], r["signal"], g)
        for t in clean["svm"]
        for r in t["rows"]
        for g in TARGETS
        if g in r
    ]
    keys += [("cnn", r["dataset"], r["target"]) for r in clean["cnn"]]
    for key in keys:
        if key in seen:
            raise ReportError(f"results hold {' / '.join(key)} twice; give each result once")
        seen.add(key)


def read_results(path: str | Path) -> tuple[dict[str, Any], dict[str, Any]]:
    """Read a report's ``results.json`` back: ``(results, provenance)``.

    Raises:
        ReportError: The file is not a textile report's ``results.json``.
    """
    data = json.loads(Path(path).read_text(encoding="utf-8"))
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise ReportError(f"{path} is not a {FORMAT} results file")
    return data["results"], data["provenance"]


def write_textile_report(
    out_dir: str | Path, results: Mapping[str, Any], provenance: Mapping[str, Any]
) -> tuple[Path, Path]:
    """Write the Markdown and HTML report and ``results.json`` into ``out_dir``.

    Args:
        out_dir: Report folder (created if needed); relative image paths are looked up here.
        results: Simulated results in the schema of the module docstring.
        provenance: Where the results came from (config, seeds, versions, dataset source…).

    Returns:
        ``(markdown_path, html_path)``.

    Raises:
        ReportError: ``results`` breaks the schema, an image is missing, or ``provenance`` is
            not a JSON-able dict.
    """
    from clothlab.analysis import report_render

    out = Path(out_dir)
    clean = validate_results(results, out)
    if not isinstance(provenance, Mapping):
        raise ReportError(f"provenance must be a dict, got {type(provenance).__name__}")
    prov = _plain(provenance, "provenance")
    trends = check_trends([*clean["svm"], *clean["cnn"]])
    record = {"format": FORMAT, "version": VERSION, "results": clean, "provenance": prov}
    record["trends"] = [to_jsonable(c) | {"sentence": c.sentence} for c in trends]
    text = dumps_json(record) + "\n"
    blocks = report_render.report_blocks(clean, prov, trends)
    md = write_text_atomic(out / REPORT_FILES["md"], report_render.to_markdown(blocks))
    page = report_render.to_html(blocks, out)
    html_path = write_text_atomic(out / REPORT_FILES["html"], page)
    write_text_atomic(out / REPORT_FILES["json"], text)
    return md, html_path

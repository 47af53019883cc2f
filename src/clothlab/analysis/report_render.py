"""What the textile report shows, as format-free blocks, and their Markdown and HTML layouts.

:func:`report_blocks` turns validated results (see :mod:`clothlab.analysis.report`) into a
list of blocks; :func:`to_markdown` and :func:`to_html` lay the same blocks out, so both files
always show the same numbers. A block is a tuple tagged by its first item: ``("h", level,
text)``, ``("p", text)``, ``("ul", items)``, ``("table", headers, rows)``, ``("img", path,
caption)`` and ``("pre", text)``. Accuracies are shown in percent with one decimal, Paper D's
numbers as printed.
"""

from __future__ import annotations

import base64
import html
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from clothlab.analysis.paper_d import SIGNALS, TRENDS, TrendCheck, paper_accuracy
from clothlab.platform.atomic import dumps_json
from clothlab.textile.datasets import DATASETS, TARGETS, dataset_spec

__all__ = ["TITLE", "Block", "report_blocks", "to_html", "to_markdown"]

Block = tuple[Any, ...]
TITLE = "Textile classification: simulation vs Paper D (real robot)"
NONE = "—"
PROVENANCE_KEYS = ("dataset_source", "seeds", "versions", "config")
"""Provenance keys listed first (``not recorded`` where missing); the whole record follows."""
_INTRO = (
    "Simulated accuracies are mean ± standard deviation over the listed train/test splits, in "
    "percent. Each is followed by Paper D's real-robot number (Table D.1: linear SVM, active "
    "arm, per signal; Table D.2: CNN, 90/10 split); '—' marks a cell the paper does not report. "
    "The two differ in kind: simulated strips and sensors stand in for the real textiles, so the "
    "comparison asks whether the same trends appear, not whether the numbers match."
)
_CSS = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 72em; color: #222; }
h2 { border-bottom: 1px solid #ccc; margin-top: 1.6em; }
table { border-collapse: collapse; margin: 0.6em 0 1.2em; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 0.25em 0.6em; text-align: left; }
th { background: #f0f0f0; }
pre { background: #f6f6f6; padding: 0.8em; overflow: auto; font-size: 0.85em; }
figure { display: inline-block; margin: 0.4em; vertical-align: top; }
figure img { max-width: 34em; border: 1px solid #ccc; }
figcaption { font-size: 0.8em; color: #555; }
"""


def _name(ds: str) -> str:
    return f"{dataset_spec(ds).thesis_name} ({ds})"


def _order(datasets: Sequence[str]) -> list[str]:
    return sorted(set(datasets), key=list(DATASETS).index)


def _pct(cell: dict[str, Any] | None) -> str:
    return NONE if cell is None else f"{100 * cell['mean']:.1f} ± {100 * cell['std']:.1f}"


def _with_paper(cell: dict[str, Any] | None, paper: float | None) -> str:
    return f"{_pct(cell)} (paper {NONE if paper is None else f'{paper:g}'})"


def _trends(checks: list[TrendCheck]) -> list[Block]:
    blocks: list[Block] = [("h", 2, "Paper D's trends in the simulated results")]
    for key, text in TRENDS.items():
        mine = [c for c in checks if c.trend == key]
        ok = sum(c.reproduced for c in mine)
        n = f"{len(mine)} comparison{'s' if len(mine) != 1 else ''}"
        if not mine:
            verdict = "Not checked: the results hold no pair of numbers to compare."
        elif ok == len(mine):
            verdict = f"Reproduced in all {n}." if len(mine) > 1 else "Reproduced (1 comparison)."
        else:
            verdict = f"NOT reproduced in {len(mine) - ok} of {n}."
        blocks += [("h", 3, f"Trend: {text}"), ("p", verdict)]
        blocks += [("ul", [c.sentence for c in mine])] if mine else []
    return blocks


def _svm(tables: list[dict[str, Any]]) -> list[Block]:
    blocks: list[Block] = [("h", 2, "Linear SVM per signal (Paper D Table D.1)")]
    if not tables:
        return [*blocks, ("p", "No SVM results.")]
    blocks.append(("p", "Paper D reports per-signal SVM numbers for the active arm only."))
    for ds in _order([t["dataset"] for t in tables]):
        cells: dict[str, dict[str, Any]] = {}
        for table in (t for t in tables if t["dataset"] == ds):
            for row in table["rows"]:
                cells.setdefault(row["signal"], {}).update({k: row[k] for k in TARGETS if k in row})
        signals = [s for s in SIGNALS if s in cells] + [s for s in cells if s not in SIGNALS]
        rows = [
            [s, *(_with_paper(cells[s].get(t), paper_accuracy("svm", ds, t, s)) for t in TARGETS)]
            for s in signals
        ]
        blocks += [("h", 3, _name(ds)), ("table", ["signal", *(f"{t} [%]" for t in TARGETS)], rows)]
    return blocks


def _cnn(results: list[dict[str, Any]]) -> list[Block]:
    blocks: list[Block] = [("h", 2, "CNN per dataset (Paper D Table D.2)")]
    if not results:
        return [*blocks, ("p", "No CNN results.")]
    rows, splits = [], []
    for ds in _order([r["dataset"] for r in results]):
        mine = {r["target"]: r for r in results if r["dataset"] == ds}
        rows.append(
            [_name(ds), *(_with_paper(mine.get(t), paper_accuracy("cnn", ds, t)) for t in TARGETS)]
        )
        for t, r in mine.items():
            values = ", ".join(f"{100 * a:.1f}" for a in r["per_split"])
            splits.append(f"{_name(ds)}, {t}: {len(r['per_split'])} splits [%]: {values}")
    return [*blocks, ("table", ["dataset", *(f"{t} [%]" for t in TARGETS)], rows), ("ul", splits)]


def _gradcam(entries: list[dict[str, Any]]) -> list[Block]:
    blocks: list[Block] = [("h", 2, "GradCAM: which channels the CNN looks at")]
    if not entries:
        return [*blocks, ("p", "No GradCAM results.")]
    blocks.append(
        ("p", "Mean importance per true class and channel, 0–1 (1 = most important; — : none).")
    )
    for e in entries:
        table = e["table"]
        blocks.append(("h", 3, f"{_name(e['dataset'])}, {e['target']}"))
        blocks += [("img", p, f"GradCAM {e['dataset']} {e['target']}: {p}") for p in e["images"]]
        counts = table.get("counts") or [None] * len(table["classes"])
        rows = [
            [c, NONE if n is None else str(n), *(NONE if v is None else f"{v:.2f}" for v in vals)]
            for c, n, vals in zip(table["classes"], counts, table["importance"], strict=True)
        ]
        blocks.append(("table", ["class", "examples", *table["channels"]], rows))
    return blocks


def _tsne(entries: list[dict[str, Any]]) -> list[Block]:
    blocks: list[Block] = [("h", 2, "t-SNE projections")]
    if not entries:
        return [*blocks, ("p", "No t-SNE plots.")]
    for ds in _order([e["dataset"] for e in entries]):
        blocks.append(("h", 3, _name(ds)))
        blocks += [
            ("img", e["image"], f"coloured by {e['colour_by']}")
            for e in entries
            if e["dataset"] == ds
        ]
    return blocks


def _confusion(entries: list[dict[str, Any]], cnn: list[dict[str, Any]]) -> list[Block]:
    blocks: list[Block] = [("h", 2, "Confusion matrices")]
    for e in entries:
        clf = str(e.get("classifier", "cnn")).upper()
        blocks.append(("img", e["image"], f"{clf} {_name(e['dataset'])}, {e['target']}"))
    for r in cnn:
        blocks.append(("p", f"CNN {_name(r['dataset'])}, {r['target']}: test counts over splits"))
        rows = [
            [c, *(str(v) for v in row)] for c, row in zip(r["classes"], r["confusion"], strict=True)
        ]
        blocks.append(("table", ["true / predicted", *r["classes"]], rows))
    return blocks if len(blocks) > 1 else [*blocks, ("p", "No confusion matrices.")]


def _times(results: dict[str, Any]) -> list[Block]:
    rows = [
        ["SVM", _name(t["dataset"]), "all rows", f"{t['train_seconds']:.1f}"]
        for t in results["svm"]
        if "train_seconds" in t
    ]
    rows += [
        ["CNN", _name(r["dataset"]), r["target"], f"{r['train_seconds']:.1f}"]
        for r in results["cnn"]
    ]
    if not rows:
        return [("h", 2, "Training times"), ("p", "No training times recorded.")]
    return [
        ("h", 2, "Training times"),
        ("table", ["classifier", "dataset", "target", "train time [s]"], rows),
    ]


def _provenance(prov: dict[str, Any]) -> list[Block]:
    def short(value: Any, limit: int = 240) -> str:
        if value is None:
            return "not recorded"
        text = dumps_json(value, indent=None)
        return text if len(text) <= limit else text[:limit] + " … (the full record below)"

    items = [f"{k}: {short(prov.get(k))}" for k in PROVENANCE_KEYS[:-1]]
    items.append("config: in the record below" if "config" in prov else "config: not recorded")
    return [("h", 2, "Provenance"), ("ul", items), ("pre", dumps_json(prov))]


def report_blocks(
    results: dict[str, Any], provenance: dict[str, Any], trends: list[TrendCheck]
) -> list[Block]:
    """The report as blocks: trends, SVM, CNN, GradCAM, t-SNE, confusion, times, provenance."""
    blocks: list[Block] = [("h", 1, TITLE), ("p", _INTRO)]
    blocks += [("p", note) for note in results["notes"]]
    for part in (_trends(trends), _svm(results["svm"]), _cnn(results["cnn"])):
        blocks += part
    blocks += _gradcam(results["gradcam"]) + _tsne(results["tsne"])
    blocks += _confusion(results["confusion"], results["cnn"]) + _times(results)
    return blocks + _provenance(provenance)


def _md_cell(text: Any) -> str:
    return str(text).replace("\\", "\\\\").replace("|", "\\|").replace("\n", " ")


def to_markdown(blocks: list[Block]) -> str:
    """Lay blocks out as Markdown; images are linked by their stored paths."""
    lines: list[str] = []
    for tag, *args in blocks:
        if tag == "h":
            lines.append(f"{'#' * args[0]} {args[1]}")
        elif tag == "p":
            lines.append(args[0])
        elif tag == "ul":
            lines += [f"- {item}" for item in args[0]]
        elif tag == "table":
            lines.append("| " + " | ".join(_md_cell(h) for h in args[0]) + " |")
            lines.append("|" + "---|" * len(args[0]))
            lines += ["| " + " | ".join(_md_cell(c) for c in row) + " |" for row in args[1]]
        elif tag == "img":
            lines.append(f"![{args[1]}]({Path(args[0]).as_posix().replace(' ', '%20')})")
        elif tag == "pre":
            lines += ["```json", args[0], "```"]
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"


def _e(text: Any) -> str:
    return html.escape(str(text), quote=True)


def _data_uri(path: Path) -> str:
    mime = {
        ".png": "image/png",
        ".jpg": "image/jpeg",
        ".jpeg": "image/jpeg",
        ".svg": "image/svg+xml",
    }
    kind = mime.get(path.suffix.lower(), "application/octet-stream")
    return f"data:{kind};base64,{base64.b64encode(path.read_bytes()).decode('ascii')}"


def to_html(blocks: list[Block], out_dir: Path) -> str:
    """Lay blocks out as one self-contained HTML page (images as ``data:`` URIs, inline CSS)."""
    parts: list[str] = []
    for tag, *args in blocks:
        if tag == "h":
            parts.append(f"<h{args[0]}>{_e(args[1])}</h{args[0]}>")
        elif tag == "p":
            parts.append(f"<p>{_e(args[0])}</p>")
        elif tag == "ul":
            parts.append("<ul>" + "".join(f"<li>{_e(i)}</li>" for i in args[0]) + "</ul>")
        elif tag == "table":
            head = "".join(f"<th>{_e(h)}</th>" for h in args[0])
            body = "".join(
                "<tr>" + "".join(f"<td>{_e(c)}</td>" for c in row) + "</tr>" for row in args[1]
            )
            parts.append(f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>")
        elif tag == "img":
            src = _data_uri(Path(out_dir) / args[0])  # an absolute stored path stays absolute
            parts.append(
                f'<figure><img src="{src}" alt="{_e(args[1])}">'
                f"<figcaption>{_e(args[1])}</figcaption></figure>"
            )
        elif tag == "pre":
            parts.append(f"<pre>{_e(args[0])}</pre>")
    return (
        '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f"<title>{_e(TITLE)}</title>\n<style>{_CSS}</style>\n</head>\n<body>\n"
        + "\n".join(parts)
        + "\n</body>\n</html>\n"
    )

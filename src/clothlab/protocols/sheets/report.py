"""The content of a score-sheet report, independent of its format (Markdown or HTML).

:func:`sections` turns the canonical score-sheet dictionary into a list of
:class:`~clothlab.protocols.sheets.blocks.Section`, each a heading and a few blocks (tables,
text, lists, code, trial files). The Markdown and HTML renderers only lay these out, so both
always show the same numbers. Units: success rates and quality errors in percent, times in
seconds, forces in newtons, drops in metres, areas in square metres. A Task 3 sheet (one with a
``variant``) also shows its head size, and its trial table the head force (min/avg/max of the
cloth's contact force on the head during MAN, a figure beyond the benchmark's).
"""

from __future__ import annotations

import json
from typing import Any

from clothlab.protocols.sheets.blocks import (
    Block,
    Code,
    Heading,
    Items,
    Media,
    Section,
    Table,
    Text,
)
from clothlab.protocols.sheets.format import (
    NA,
    mean_var,
    measurement_digits,
    measurement_label,
    num,
    ordered_keys,
    percent,
    phase_mark,
    quality_in_percent,
    quality_keys,
    quality_label,
    segment_name,
)
from clothlab.protocols.tasks import PHASES, get_protocol

#: Shown where the paper gives no value.
NOT_REPORTED = "not reported"
#: Image kinds of ``sheet["files"][trial]`` (a list or one path each); ``video`` is linked.
IMAGE_KINDS = ("snapshots", "grasps", "forces")
#: File names embedded as images (any other key of ``sheet["files"][trial]`` naming such files).
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".gif", ".svg", ".webp")
#: What a sheet's ``variant`` is (Task 3, the only task with variants: the head size).
VARIANT_LABEL = "head size"
#: Measurements of the head force (Task 3), beyond the benchmark's figures.
HEAD_FORCE_PREFIX = "head_force_"
HEAD_FORCE_NOTE = (
    "Head force: norm of the cloth's contact force on the head during MAN (min, avg, max), "
    "a safety figure clothlab adds beyond the benchmark; F min/avg/max are the end-effector "
    "forces the benchmark asks for."
)


def title(sheet: dict[str, Any]) -> str:
    """The report's title: task, object (Task 3: T-shirt and head size) and start configuration."""
    code = f" {sheet['object_code']}" if sheet.get("object_code") else ""
    if sheet.get("variant") is not None:
        code = f", {VARIANT_LABEL} {sheet.get('object_code') or sheet['variant']}"
    return f"{sheet['title']} — {sheet['object']}{code}, start [{sheet['start']}]"


def _identity(sheet: dict[str, Any]) -> Section:
    size = " × ".join(f"{v:.2f}" for v in sheet["object_size_m"])
    table = " × ".join(f"{v:.2f}" for v in sheet["table_size_m"])
    phases = "; ".join(
        f"{segment_name(sheet, i)}: {', '.join(p)}" for i, p in enumerate(sheet["phases"])
    )
    if sheet.get("variant") is not None:  # the code is the variant's (Task 3: the head's)
        obj = (
            ("object", sheet["object"]),
            (VARIANT_LABEL, sheet["object_code"] or sheet["variant"]),
        )
    else:
        obj = (("object", f"{sheet['object']} {sheet.get('object_code', '')}".strip()),)
    rows = (
        ("task", f"{sheet['title']} (task {sheet['task_number']}, {sheet['task']})"),
        *obj,
        ("object size (length × width)", f"{size} m"),
        ("table size (length × width × height)", f"{table} m"),
        ("start configuration", f"[{sheet['start']}]"),
        ("strategy", sheet["strategy"]),
        ("robot team", sheet["team"]),
        ("trials", str(len(sheet["trials"]))),
        ("phases", phases),
    )
    return Section("Sub-task", (Table(("item", "value"), rows),))


def _segments(sheet: dict[str, Any], index: int) -> list[tuple[dict[str, Any], dict[str, Any]]]:
    return [(t, t["segments"][index]) for t in sheet["trials"] if len(t["segments"]) > index]


def _trial_table(sheet: dict[str, Any], index: int) -> Table:
    pairs = _segments(sheet, index)
    segs = [s for _, s in pairs]
    phases = [p for p in PHASES if p in sheet["phases"][index]]
    found = [k for s in segs for k in s.get("measurements", {})]
    meas = ordered_keys(get_protocol(sheet["task"]).measurements, found)
    qual = quality_keys({k for s in segs for k in (s.get("quality") or {})})
    forces = any(s.get("force_stats") for s in segs)
    headers = [
        "trial",
        "seed",
        *phases,
        *(measurement_label(k) for k in meas),
        *(f"{quality_label(k)} [%]" for k in qual),
        "time [s]",
    ]
    headers += ["F min [N]", "F avg [N]", "F max [N]"] if forces else []
    rows = []
    for trial, seg in pairs:
        m, q = seg.get("measurements", {}), seg.get("quality") or {}
        row = [str(trial["trial"]), str(trial["seed"])]
        row += [phase_mark(seg["phases"].get(p)) for p in phases]
        row += [num(m.get(k), measurement_digits(k)) for k in meas]
        row += [num(quality_in_percent(k, q.get(k))) for k in qual]
        row.append(num(seg.get("time_s")))
        if forces:
            f = seg.get("force_stats") or {}
            row += [num(f.get(k)) for k in ("min_N", "avg_N", "max_N")]
        rows.append((*row, "; ".join(seg.get("notes", ()))))
    return Table((*headers, "notes"), tuple(rows))


def _trials(sheet: dict[str, Any]) -> Section:
    legend = (
        "Phases: 1 success, 0 failure, blank where the start has no such phase. "
        "Time and quality count for successful segments only."
    )
    blocks: list[Block] = [Text(legend)]
    found = {k for t in sheet["trials"] for s in t["segments"] for k in s.get("measurements", {})}
    if any(k.startswith(HEAD_FORCE_PREFIX) for k in found):
        blocks.append(Text(HEAD_FORCE_NOTE))
    for i in range(len(sheet["phases"])):
        blocks += [Heading(segment_name(sheet, i)), _trial_table(sheet, i)]
    return Section("Trials", tuple(blocks))


def _summary(sheet: dict[str, Any]) -> Section:
    segs = sheet["summary"]["segments"]
    qual = quality_keys({k for s in segs for k in s["quality_mean"]})
    headers = (
        "segment",
        "trials",
        *(f"{p} success [%]" for p in PHASES),
        *(f"{quality_label(k)} mean [%]" for k in qual),
        "time mean ± var [s, s²]",
        *(f"F {k} mean ± var [N, N²]" for k in ("min", "avg", "max")),
    )
    rows = []
    for i, s in enumerate(segs):
        rows.append(
            (
                segment_name(sheet, i),
                str(s["trials"]),
                *(percent(s["success_rate"].get(p)) for p in PHASES),
                *(num(quality_in_percent(k, s["quality_mean"].get(k))) for k in qual),
                mean_var(s["time_s"]),
                *(mean_var(s[f"force_{k}_N"]) for k in ("min", "avg", "max")),
            )
        )
    note = Text(
        "Rates over all trials; quality, time and force over successful trials only; "
        "variances are sample variances (n − 1)."
    )
    return Section("Summary", (note, Table(headers, tuple(rows), id="summary")))


def _published(sheet: dict[str, Any]) -> Section:
    pub = sheet.get("published") or {}
    ours = sheet["summary"]["segments"][0] if sheet["summary"]["segments"] else {}
    rates, pub_rates = ours.get("success_rate", {}), pub.get("success_rate") or {}
    rows = [
        (f"{p} success [%]", percent(rates.get(p)), _pub(pub_rates.get(p), percent))
        for p in ("MAN", "GR2", "GR1")
    ]
    q, pq = ours.get("quality_mean", {}), pub.get("quality") or {}
    for k in quality_keys({*q, *pq}):
        rows.append(
            (
                f"{quality_label(k)} [%]",
                num(quality_in_percent(k, q.get(k))),
                _pub(quality_in_percent(k, pq.get(k)), num),
            )
        )
    rows.append(
        ("time [s]", num((ours.get("time_s") or {}).get("mean")), _pub(pub.get("time_s"), num))
    )
    pf = pub.get("force_N") or {}
    for k in ("min", "avg", "max"):
        rows.append(
            (f"F {k} [N]", num((ours.get(f"force_{k}_N") or {}).get("mean")), _pub(pf.get(k), num))
        )
    ours_text = "clothlab: the first segment of this run, means over successful trials"
    text = Text(
        f"Published: the real-robot baseline of Paper C, Table C.2; {ours_text}."
        if pub
        else f"The paper reports no real-robot baseline for this sub-task; {ours_text}."
    )
    table = Table(
        ("metric", "clothlab (simulation)", "published (real robot)"), tuple(rows), id="published"
    )
    return Section("Comparison with the published baseline", (text, table))


def _pub(value: float | None, fmt: Any) -> str:
    return NOT_REPORTED if value is None else fmt(value)


def _assumptions(sheet: dict[str, Any]) -> list[Section]:
    items = tuple(
        f"{a['text']}: {'used' if a['used'] else 'not used'}" for a in sheet["assumptions"]
    )
    listed = {a["key"] for a in sheet["assumptions"]}
    items += tuple(  # Task 3's T-shirt position is listed for ft and fd only
        f"{a.text}: does not apply to [{sheet['start']}]"
        for a in get_protocol(sheet["task"]).assumptions
        if a.key not in listed
    )
    count = sheet["summary"].get("assumptions_count", NA)
    new = tuple(sheet.get("new_assumptions") or ())
    grasps = tuple(
        f"{label}: (a, b) = ({u:.3f}, {v:.3f}) of the length and width"
        for label, (u, v) in sheet.get("planned_grasps", {}).items()
    )
    return [
        Section("Assumptions", (Text(f"Assumptions used: {count}"), Items(items))),
        Section("New assumptions", (Items(new),) if new else (Text("none"),)),
        Section(
            "Planned grasping points",
            (Text("Material coordinates of the cloth."), Items(grasps))
            if grasps
            else (Text("none"),),
        ),
    ]


def _paths(value: Any) -> list[str]:
    return [value] if isinstance(value, str) else [str(p) for p in value or ()]


def _trial_files(entry: dict[str, Any]) -> list[Block]:
    """Images first (the known kinds, then any other key naming images), the video, the rest."""
    is_image = [
        k
        for k, v in entry.items()
        if k not in IMAGE_KINDS
        and k != "video"
        and _paths(v)
        and all(p.lower().endswith(IMAGE_SUFFIXES) for p in _paths(v))
    ]
    kinds = [*IMAGE_KINDS, *is_image, "video"]
    media: list[Block] = [Media(k, p) for k in kinds for p in _paths(entry.get(k))]
    others = tuple(f"{k}: {v}" for k, v in entry.items() if k not in kinds and isinstance(v, str))
    return [*media, Items(others)] if others else media


def _files(sheet: dict[str, Any]) -> Section:
    blocks: list[Block] = []
    for trial, entry in sorted(sheet.get("files", {}).items(), key=lambda kv: int(kv[0])):
        media = _trial_files(entry)
        blocks += [Heading(f"Trial {trial}"), *media] if media else []
    return Section("Trial files", tuple(blocks) or (Text("no files recorded"),))


def _provenance(sheet: dict[str, Any]) -> Section:
    p = sheet.get("provenance") or {}
    rev = p.get("git_revision") or "unknown"
    rev += " (uncommitted changes)" if p.get("git_dirty") else ""
    packages = ", ".join(f"{k} {v}" for k, v in (p.get("packages") or {}).items() if v)
    rows = (
        ("git revision", rev),
        ("clothlab", str(p.get("clothlab_version", NA))),
        ("python", f"{p.get('python_implementation', '')} {p.get('python_version', NA)}".strip()),
        ("platform", str(p.get("platform", NA))),
        ("written (UTC)", str(p.get("timestamp_utc", NA))),
        ("packages", packages or NA),
        ("seeds", ", ".join(str(s) for s in sheet.get("seeds", ())) or NA),
        ("format", f"{sheet.get('format')} {sheet.get('format_version')}"),
    )
    config = json.dumps(sheet.get("config", {}), indent=2, sort_keys=True, default=str)
    return Section("Provenance", (Table(("item", "value"), rows), Heading("Config"), Code(config)))


def sections(sheet: dict[str, Any]) -> list[Section]:
    """Everything a report shows, in order."""
    notes = tuple(sheet.get("notes") or ())
    return [
        _identity(sheet),
        _trials(sheet),
        _summary(sheet),
        _published(sheet),
        *_assumptions(sheet),
        Section("Notes", (Items(notes),) if notes else (Text("none"),)),
        _files(sheet),
        _provenance(sheet),
    ]

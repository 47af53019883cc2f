"""``clothlab lsr plan``: a visual action plan between two observations, as pictures.

Writes into the output folder::

    DIR/path-000.png …   one strip per shortest path: the observed start, the decoded
                         representative of every node on the path, the observed goal; each node
                         tile carries the proposed action of the step leaving it (for stacking an
                         arrow from the pick cell to the release cell and "(pick row,col) ->
                         (release row,col)"; otherwise the action's numbers)
    DIR/plan.json        start/goal files, their nearest nodes (distance, covered), the start
                         and goal node, fallback rank, and per path: nodes, APN actions (raw and,
                         for stacking, rounded to grid cells), the median of the actions observed
                         on each edge, the strip file; for stacking also the state the template
                         classifier reads from every decoded image and whether each step is a
                         legal move that the proposed action performs

A Siamese run has no decoder: its tiles show the training image of each node's representative.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from clothlab.analysis.lsr.jobs import LsrSummary, format_state, stacking_variant
from clothlab.analysis.lsr.jobs_build import load_built
from clothlab.analysis.lsr.jobs_run import open_run, read_image, torch_threads, write_png

__all__ = ["draw_strip", "plan_job"]

_HEAD, _FOOT, _GAP = 30, 22, 8
_RED, _INK = (220, 30, 30), (20, 20, 20)


def _cell_px(row: float, col: float, tile: int) -> tuple[int, int]:
    from clothlab.analysis.lsr.stacking_render import BOX_PX, CANVAS_PX, GROUND_Y, column_center_x

    k = tile / CANVAS_PX
    return round(column_center_x(int(col)) * k), round((GROUND_Y - (row + 0.5) * BOX_PX) * k)


def _text(img: np.ndarray, text: str, x: int, y: int, scale: float) -> None:
    import cv2

    cv2.putText(img, text, (x, y), cv2.FONT_HERSHEY_SIMPLEX, scale, _INK, 1, cv2.LINE_AA)


def draw_strip(
    tiles: list[tuple[np.ndarray, str, str]],
    actions: list[tuple[np.ndarray | None, str] | None],
    *,
    stacking: bool,
) -> np.ndarray:
    """One RGB picture of a plan.

    Args:
        tiles: ``(image, title, subtitle)`` per tile, left to right (square RGB uint8 images of
            one size; small ones are enlarged to at least 128 px, nearest neighbour).
        actions: Per tile, ``None`` or ``(u, label)``: the action leaving the tile, drawn as an
            arrow (stacking: ``u = (pick row, pick col, release row, release col)``) and
            written in the tile's footer.
        stacking: Whether ``u`` is a stacking action to draw on the grid.
    """
    import cv2

    size = tiles[0][0].shape[0]
    tile = size * max(1, -(-128 // size))
    scale = 0.38 * tile / 128 if tile < 256 else 0.6
    width = len(tiles) * tile + (len(tiles) + 1) * _GAP
    out = np.full((_HEAD + tile + _FOOT + 2 * _GAP, width, 3), 255, np.uint8)
    for i, (img, title, sub) in enumerate(tiles):
        x0 = _GAP + i * (tile + _GAP)
        big = cv2.resize(img, (tile, tile), interpolation=cv2.INTER_NEAREST)
        act = actions[i] if i < len(actions) else None
        if act is not None and act[0] is not None and stacking:
            u = act[0]
            p0, p1 = _cell_px(u[0], u[1], tile), _cell_px(u[2], u[3], tile)
            cv2.circle(big, p0, max(3, tile // 32), _RED, 2, cv2.LINE_AA)
            cv2.arrowedLine(big, p0, p1, _RED, max(2, tile // 64), cv2.LINE_AA, tipLength=0.2)
        out[_GAP + _HEAD : _GAP + _HEAD + tile, x0 : x0 + tile] = big
        _text(out, title, x0, _GAP + 11, scale)
        _text(out, sub, x0, _GAP + 25, scale)
        if act is not None:
            _text(out, act[1], x0, _GAP + _HEAD + tile + 16, scale)
    return out


def _action_label(step: int, u: np.ndarray, stacking: bool) -> str:
    if stacking:
        return f"{step}: ({u[0]},{u[1]})->({u[2]},{u[3]})"
    return f"{step}: " + ",".join(f"{v:.3g}" for v in u)


def _stacking_checks(states: list, actions: np.ndarray) -> list[dict[str, Any]]:
    from clothlab.analysis.lsr.stacking import apply, is_legal, is_valid_transition

    rows = []
    for t, u in enumerate(actions):
        a, b = states[t], states[t + 1]
        legal = is_legal(a, tuple(int(v) for v in u))
        rows.append(
            {
                "valid_transition": is_valid_transition(a, b),
                "action_legal": legal,
                "action_reaches_next": bool(legal and apply(a, tuple(int(v) for v in u)) == b),
            }
        )
    return rows


def _one_path(opened, roadmap, apn, decoder, classifier, path, k, obs, out) -> dict[str, Any]:
    from clothlab.analysis.lsr.planner import path_actions
    from clothlab.analysis.lsr.roadmap import LsrError

    stacking = classifier is not None
    images = decoder(roadmap.node_z[list(path)])
    raw = path_actions(roadmap, path, apn.predict)
    try:
        observed = path_actions(roadmap, path).tolist()
    except LsrError:  # a direction the data never showed
        observed = None
    acts = np.clip(np.rint(raw), 0, 2).astype(int) if stacking else raw
    states = classifier.predict_many(images) if stacking else None
    tiles = [(obs[0], "start", "observed")]
    for t, v in enumerate(path):
        tiles.append((images[t], f"{t}: node {v}", format_state(states[t]) if stacking else ""))
    tiles.append((obs[1], "goal", "observed"))
    labels: list = [None] + [
        (acts[t], _action_label(t + 1, acts[t], stacking)) for t in range(len(acts))
    ]
    name = f"path-{k:03d}.png"
    write_png(out / name, draw_strip(tiles, labels, stacking=stacking))
    row: dict[str, Any] = {
        "nodes": list(path),
        "image": name,
        "actions_apn": raw.tolist(),
        "actions_observed_median": observed,
    }
    if stacking:
        row["actions"] = acts.tolist()
        row["states"] = [format_state(s) for s in states]
        row["steps"] = _stacking_checks(states, acts)
    return row


def plan_job(
    run_dir: str | os.PathLike[str],
    start: str | os.PathLike[str],
    goal: str | os.PathLike[str],
    out: str | os.PathLike[str],
    *,
    max_paths: int = 0,
    fallback: int = 3,
    data_dir: str | os.PathLike[str] | None = None,
    device: str | None = None,
    threads: int = 1,
) -> LsrSummary:
    """Plan from the ``start`` to the ``goal`` image on a built run (``lsr plan``).

    Args:
        run_dir: A run folder after ``lsr build``.
        start: Start observation (an image file; resized to the model's size).
        goal: Goal observation.
        out: Output folder (created).
        max_paths: Draw at most this many shortest paths (0: all).
        fallback: Further-away start/goal nodes tried when the nearest are not joined.
        data_dir: The training dataset if it moved (Siamese runs show its images).
        threads: torch CPU threads (0: torch's setting).
        device: torch device (default: the run's).
    """
    from clothlab.analysis.lsr.planner import plan
    from clothlab.analysis.lsr.train import encode
    from clothlab.platform.atomic import write_json_atomic

    with torch_threads(threads):
        opened = open_run(run_dir, data_dir=data_dir, device=device)
        roadmap, apn = load_built(run_dir, device=device)
        obs = np.stack([read_image(p, opened.image_size) for p in (start, goal)])
        z = encode(opened.run, obs)[0]
        result = plan(roadmap, z[0], z[1], fallback=fallback)
        variant = stacking_variant(opened.task)
        classifier = None
        if variant is not None:
            from clothlab.analysis.lsr.stacking_classify import StateClassifier

            classifier = StateClassifier(variant)
        folder = Path(out)
        folder.mkdir(parents=True, exist_ok=True)
        decoder = opened.decoder(roadmap)
        paths = result.paths if max_paths <= 0 else result.paths[:max_paths]
        rows = [
            _one_path(opened, roadmap, apn, decoder, classifier, p, k, obs, folder)
            for k, p in enumerate(paths)
        ]
        matches = [roadmap.node_of(zi) for zi in z]
        record = {
            "run": str(run_dir),
            "task": opened.task,
            "start": {"file": str(start), **vars(matches[0])},
            "goal": {"file": str(goal), **vars(matches[1])},
            "found": result.found,
            "start_node": result.start_node,
            "goal_node": result.goal_node,
            "fallback_rank": list(result.fallback_rank),
            "n_paths": len(result.paths),
            "n_drawn": len(rows),
            "n_steps": result.n_steps,
            "paths": rows,
        }
        if classifier is not None:
            record["start"]["state"] = format_state(classifier.predict(obs[0]))
            record["goal"]["state"] = format_state(classifier.predict(obs[1]))
        write_json_atomic(folder / "plan.json", record)
        files = (folder / "plan.json", *(folder / r["image"] for r in rows))
        if not result.found:
            text = (
                f"no path joins the start and goal nodes (nor {fallback} fallback nodes per end); "
                f"wrote {folder / 'plan.json'}"
            )
        else:
            text = (
                f"{len(result.paths)} shortest path(s) of {result.n_steps} step(s) from node "
                f"{result.start_node} to node {result.goal_node}; wrote {len(rows)} strip(s) and "
                f"{folder / 'plan.json'}"
            )
        return LsrSummary(text, files, ok=result.found)

"""Does the top view tell where the neck ring is? The camera's estimates against the simulated ring.

Reads dressing trials' ``recording.h5`` files made with ``--snapshot-every S``, renders the top
camera's view of every snapshot taken during the centring (within 0.3 s of a ``centring``
event) as the robots see it (``clothlab.platform.head_scene.top_view_with_head``), and sets
two picture measures against the truth, the neck ring's area centroid off the head's axis in y
(``ring_offset``, the ring oracle's input):

- the centroid of the cloth seen on the head (``vision.head_cloth_centroid``, the
  ``cloth_centroid`` steering's input), and
- the free-area difference of the head's two halves (``head_free_halves``, the baseline's), and
- the chord: where a straight edge along the formation would cut the head's circle into the
  seen part and the covered part, on the side the cloth's centroid lies (``chord_offset``: the
  held collar is a slit along the formation, and a panel lying on the crown ends at it).

For frames with at least ``--seen`` of the head visible and the ring's centroid within the
head's radius of its axis in y (a ring farther off has left the crown: nothing to centre) it
prints the correlation, the
least-squares line truth ≈ k × estimate + b, its residual, and how often the signs agree. With
``--montage PNG`` it also draws, for the first recording, the views from ``--from`` to ``--to``
cropped round the head, with the ring (red), its centroid and the head's circle (green).

Snapshots repeated across recordings (one trial rerun with other late steps) count once.

Usage: ``python benchmarks/dressing_view_vs_ring.py REC [REC ...] [--seen 0.1] [--gain K]
[--json FILE] [--montage PNG --from T0 --to T1]``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

WINDOW_S = 0.3


def _placement(rec):
    from clothlab.platform.head_scene import HeadPlacementCfg
    from clothlab.platform.table import TableCfg

    return HeadPlacementCfg.from_dict(rec.meta["head"]), TableCfg(**rec.meta["table"])


def _observation(pos, faces, table, place):
    from clothlab.platform.head_scene import top_view_with_head
    from clothlab.protocols.strategy import Observation

    image, view = top_view_with_head(pos, faces, table, place)
    return Observation(0.0, image, view.metres_per_pixel, view.origin_xy, {}, {}, {})


def frames(path: Path, seen_states: set) -> tuple[list[tuple], float]:
    """Per centring snapshot: time, ring y offset, cloth centroid y, head seen, free difference;
    and the head's radius [m].

    A snapshot whose state is in ``seen_states`` (the same trial rerun with other late steps
    shares its first seconds) is skipped; new ones are added to it.
    """
    from clothlab.platform.recording import read_recording
    from clothlab.protocols.baselines.dressing import ring_offset
    from clothlab.protocols.baselines.vision import head_cloth_centroid, head_free_halves

    rec = read_recording(path)
    if rec.meta.get("task") != "dressing":
        raise SystemExit(f"{path} is not a dressing trial")
    place, table = _placement(rec)
    ring, faces = np.asarray(rec.meta["neck_ring"]), np.asarray(rec.final["faces"])
    steps = np.array([e.time_s for e in rec.events if e.kind == "centring"])
    out = []
    for t, pos in zip(rec.snapshots_time_s, rec.snapshots_positions, strict=True):
        if not steps.size or np.abs(steps - t).min() > WINDOW_S:
            continue
        key = hash(pos.tobytes())
        if key in seen_states:
            continue
        seen_states.add(key)
        pos = pos.astype(float)
        obs = _observation(pos, faces, table, place)
        cloth, seen = head_cloth_centroid(obs, place.xy_m, place.head.radius_m)
        low, high = head_free_halves(obs, place.xy_m, place.head.radius_m, np.pi / 2)
        truth = ring_offset(pos, ring, place.xy_m)[1]
        cloth_y = np.nan if cloth is None else float(cloth[1])
        out.append((float(t), float(truth), cloth_y, seen, low - high,
                    chord_offset(seen, cloth_y, place.head.radius_m)))  # fmt: skip
    return out, place.head.radius_m


def chord_offset(seen: float, cloth_y: float, radius_m: float) -> float:
    """The y of the chord parallel to the formation that leaves ``seen`` of the circle free.

    The covered part is the circular segment on the side of the cloth's centroid; its area
    fraction ``1 − seen`` fixes the chord's distance ``h·R`` from the centre through
    ``π (1 − seen) = acos h − h √(1 − h²)``. NaN without cloth on the head.
    """
    from scipy.optimize import brentq

    if np.isnan(cloth_y) or cloth_y == 0.0:
        return np.nan
    covered = min(max(1.0 - seen, 0.0), 1.0)

    def f(h):
        return np.arccos(h) - h * np.sqrt(1.0 - h * h) - np.pi * covered

    h = brentq(f, -1.0, 1.0)
    return float(np.sign(cloth_y) * h * radius_m)


def fit(rows: np.ndarray, column: int, gain: float | None = None) -> dict:
    """Correlation, line truth = k·estimate + b, residual and sign agreement of one estimate.

    With a ``gain`` the line is not fitted: k = gain, b = 0 (a check on other trials).
    """
    ok = ~np.isnan(rows[:, column])
    t, e = rows[ok, 1], rows[ok, column]
    if len(t) < 3 or np.std(e) == 0.0:
        return {"frames": len(t)}
    k, b = (gain, 0.0) if gain is not None else np.polyfit(e, t, 1)
    return {
        "frames": len(t),
        "correlation": float(np.corrcoef(t, e)[0, 1]),
        "slope": float(k),
        "intercept_m": float(b),
        "residual_rms_m": float(np.sqrt(np.mean((t - (k * e + b)) ** 2))),
        "signs_agree": float(np.mean(np.sign(t) == np.sign(e))),
        "truth_rms_m": float(np.std(t)),
    }


def montage(path: Path, t0: float, t1: float, out: Path) -> int:
    """The views from ``t0`` to ``t1`` round the head, six a row; returns how many."""
    import cv2

    from clothlab.platform.recording import read_recording
    from clothlab.protocols.baselines.dressing import ring_offset

    rec = read_recording(path)
    place, table = _placement(rec)
    ring, faces = np.asarray(rec.meta["neck_ring"]), np.asarray(rec.final["faces"])
    tiles = []
    for t, pos in zip(rec.snapshots_time_s, rec.snapshots_positions, strict=True):
        if not t0 <= t <= t1:
            continue
        pos = pos.astype(float)
        obs = _observation(pos, faces, table, place)
        img, mpp, (x0, y0) = obs.top_view.copy(), obs.top_view_mpp, obs.top_view_origin_m

        def px(xy, x0=x0, y0=y0, mpp=mpp):
            return int((xy[0] - x0) / mpp), int((y0 - xy[1]) / mpp)

        cx, cy = px(place.xy_m)
        half = int(0.12 / mpp)
        pts = np.array([px(p) for p in pos[ring, :2]], dtype=np.int32)
        cv2.polylines(img, [pts.reshape(-1, 1, 2)], True, (0, 0, 255), 1)
        off = ring_offset(pos, ring, place.xy_m)
        cv2.circle(img, px(np.asarray(place.xy_m) + off), 2, (0, 0, 255), -1)
        cv2.circle(img, (cx, cy), int(place.head.radius_m / mpp), (0, 255, 0), 1)
        img = np.pad(img, ((half, half), (half, half), (0, 0)), constant_values=255)
        crop = img[cy : cy + 2 * half, cx : cx + 2 * half]
        crop = cv2.resize(crop, (240, 240), interpolation=cv2.INTER_NEAREST)
        label = f"{t:.2f} s  ring {100 * off[0]:+.1f}, {100 * off[1]:+.1f} cm"
        cv2.putText(crop, label, (3, 14), 0, 0.4, (0, 0, 0), 1)
        tiles.append(crop)
    if not tiles:
        return 0
    blank = np.full_like(tiles[0], 255)
    rows = [np.hstack((tiles[i : i + 6] + [blank] * 6)[:6]) for i in range(0, len(tiles), 6)]
    cv2.imwrite(str(out), np.vstack(rows))
    return len(tiles)


def main() -> None:
    """Parse, read, fit, print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("recordings", type=Path, nargs="+", help="dressing trials' recording.h5")
    ap.add_argument("--seen", type=float, default=0.10,
                    help="only frames with at least this fraction of the head seen")  # fmt: skip
    ap.add_argument("--gain", type=float, default=None,
                    help="check the cloth centroid with this gain instead of fitting one "
                    "(StrategyDressing.cloth_gain on trials it was not fitted on)")  # fmt: skip
    ap.add_argument("--json", type=Path, help="write the frames and fits here")
    ap.add_argument("--montage", type=Path, help="a PNG of the first recording's views")
    ap.add_argument("--from", dest="t0", type=float, default=0.0, help="montage start [s]")
    ap.add_argument("--to", dest="t1", type=float, default=1e9, help="montage end [s]")
    a = ap.parse_args()
    if not 0.0 <= a.seen <= 1.0:
        ap.error(f"--seen is a fraction between 0 and 1, got {a.seen}")
    for p in a.recordings:
        if not p.is_file():
            ap.error(f"{p} does not exist")
    rows, per, states, radius = [], {}, set(), []
    for p in a.recordings:
        got, r = frames(p, states)
        radius.append(r)
        per[str(p)] = len(got)
        rows += got
        print(f"{p}: {len(got)} centring snapshots")
    if not rows:
        ap.error("no snapshots near centring steps: record with --snapshot-every S")
    arr = np.array(rows, dtype=float)
    use = arr[(arr[:, 3] >= a.seen) & (np.abs(arr[:, 1]) <= min(radius))]
    fits = {
        "cloth_centroid_y": fit(use, 2, a.gain),
        "free_difference": fit(use, 4),
        "chord": fit(use, 5),
    }
    print(f"{len(use)} of {len(arr)} frames with at least {a.seen:.0%} of the head seen and "
          f"the ring within {100 * min(radius):.1f} cm of the axis in y")  # fmt: skip
    for name, f in fits.items():
        if "correlation" not in f:
            print(f"  {name}: too few frames ({f['frames']})")
            continue
        print(f"  {name:17s} r {f['correlation']:+.2f}; ring y = {f['slope']:+.2f} × estimate "
              f"{100 * f['intercept_m']:+.2f} cm, residual {100 * f['residual_rms_m']:.2f} cm "
              f"(ring y spread {100 * f['truth_rms_m']:.2f} cm); signs agree "
              f"{f['signs_agree']:.0%}")  # fmt: skip
    if a.json:
        cols = (
            "time_s",
            "ring_y_m",
            "cloth_centroid_y_m",
            "head_seen",
            "free_difference",
            "chord_m",
        )
        a.json.write_text(json.dumps({"recordings": per, "seen_min": a.seen, "fits": fits,
                                      "frames": [dict(zip(cols, r, strict=True)) for r in rows]},
                                     indent=1, allow_nan=True))  # fmt: skip
    if a.montage:
        n = montage(a.recordings[0], a.t0, a.t1, a.montage)
        print(f"montage of {n} views: {a.montage}")


if __name__ == "__main__":
    main()

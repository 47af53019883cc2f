"""Pictures and video of a trial: fold snapshots, planned grasps, force plots, an mp4.

All drawn with OpenCV (headless), so nothing needs a display. Images are BGR PNGs.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from clothlab.errors import ConfigError
from clothlab.platform.atomic import atomic_path

#: Largest side of a video frame [pixels] (the top view is scaled down to it).
VIDEO_MAX_SIDE = 480


def _fit(image: np.ndarray, side: int) -> np.ndarray:
    import cv2

    h, w = image.shape[:2]
    scale = min(1.0, side / max(h, w))
    if scale >= 1.0:
        return image
    size = (max(2, int(w * scale) // 2 * 2), max(2, int(h * scale) // 2 * 2))
    return cv2.resize(image, size, interpolation=cv2.INTER_AREA)


class SnapshotRecorder:
    """Stores cloth snapshots in a trial's recording (a callback of ``Episode.on_frame``).

    The recording's ``/snapshots`` then hold the cloth's vertices every ``every_s`` of simulated
    time besides the phase boundaries, for replaying or analysing a trial's course (about
    5 kB a snapshot for a coarse T-shirt). Extra snapshots change no score: the judge reads the
    snapshot at a phase's end, and one taken in the same frame holds the same positions.

    Args:
        every_s: Time between snapshots [s].
    """

    def __init__(self, every_s: float):
        if not every_s > 0.0:
            raise ConfigError(f"snapshot interval must be positive, got {every_s} s")
        self.every_s, self._next = every_s, 0.0

    def __call__(self, episode) -> None:
        """Take a snapshot when one is due."""
        w = episode.world
        if w.time_s + 1e-9 < self._next:
            return
        self._next = w.time_s + self.every_s
        episode.rec.add_snapshot(w.time_s, w.positions())


class VideoRecorder:
    """Records top-view frames during a trial (a callback of ``Episode.on_frame``) as an mp4.

    Frames are encoded as they come, by one background thread (OpenCV releases the GIL while
    it encodes), into a temporary file that :meth:`write` moves into place: the encoding
    overlaps the simulation instead of following it, and no frame is kept in memory.

    Args:
        every_s: Time between frames [s].
    """

    def __init__(self, every_s: float = 0.1):
        self.every_s, self._next = every_s, 0.0
        self.frame_count = 0
        self._size: tuple[int, int] | None = None  # (width, height), from the first frame
        self._writer = self._pool = self._tmp = self._cleanup = None
        self._pending: list = []  # the frames' encoding jobs, checked by write()

    def __call__(self, episode) -> None:
        """Grab a frame when it is due."""
        from clothlab.cloth.measure.topview import render_top_view

        w = episode.world
        if w.time_s + 1e-9 < self._next:
            return
        self._next = w.time_s + self.every_s
        view = render_top_view(w.positions(), w.mesh.faces, w.cfg.table)
        image = _fit(view.image, VIDEO_MAX_SIDE)
        for hand in episode.hands.values():  # the tool centre points, red when holding
            px = view.world_to_pixel(hand.tool_pose()[0][:2]) * image.shape[1] / view.image.shape[1]
            colour = (40, 40, 220) if hand.vertices.size else (60, 60, 60)
            _circle(image, px, colour)
        self._add(image)

    def _add(self, image: np.ndarray) -> None:
        import cv2

        if self._writer is None:
            self._open(image.shape[1], image.shape[0])
        if image.shape[1::-1] != self._size:
            image = cv2.resize(image, self._size)
        self._pending.append(self._pool.submit(self._writer.write, image))
        self.frame_count += 1

    def _open(self, width: int, height: int) -> None:
        """Open the encoder and its thread for frames of ``width`` × ``height`` pixels.

        The codec is VP9 (``vp09``), which browsers play inside mp4, so the HTML report's
        ``<video>`` works; where OpenCV's FFmpeg cannot encode it, MPEG-4 Part 2 (``mp4v``),
        which desktop players handle but browsers do not.
        """
        import shutil
        import tempfile
        import weakref
        from concurrent.futures import ThreadPoolExecutor

        import cv2

        self._tmp = Path(tempfile.mkdtemp(prefix="clothlab-video-"))
        # removed by write(), or when the recorder goes (a trial that never writes its video)
        self._cleanup = weakref.finalize(self, shutil.rmtree, self._tmp, ignore_errors=True)
        self._size = (width, height)
        for codec in ("vp09", "mp4v"):
            writer = cv2.VideoWriter(str(self._tmp / "video.mp4"), cv2.VideoWriter_fourcc(*codec),
                                     1 / self.every_s, self._size)  # fmt: skip
            if writer.isOpened():
                break
        self._writer = writer
        self._pool = ThreadPoolExecutor(max_workers=1, thread_name_prefix="clothlab-video")

    def write(self, path: Path) -> Path | None:
        """Finish the video and move it to ``path``; None when no frame was recorded."""
        import shutil

        if self._writer is None:
            return None
        self._pool.shutdown(wait=True)
        self._writer.release()
        for job in self._pending:
            job.result()  # an encoding error surfaces here, not as a short video
        with atomic_path(path) as tmp:
            shutil.move(self._tmp / "video.mp4", tmp)  # the temporary folder may be elsewhere
        self._cleanup()
        self._writer, self._pending = None, []
        return path


def _circle(image: np.ndarray, px: np.ndarray, colour) -> None:
    import cv2

    if np.all(np.isfinite(px)):
        cv2.circle(image, (int(px[0]), int(px[1])), 5, colour, -1)


def write_png(path: Path, image: np.ndarray) -> Path:
    """Write a BGR image as PNG, atomically."""
    import cv2

    ok, data = cv2.imencode(".png", image)
    if not ok:
        raise OSError(f"could not encode {path}")
    with atomic_path(path) as tmp:
        tmp.write_bytes(data.tobytes())
    return path


def top_view_png(path: Path, positions: np.ndarray, faces: np.ndarray, table) -> Path:
    """The top view of a cloth state as PNG."""
    from clothlab.cloth.measure.topview import render_top_view

    return write_png(path, render_top_view(positions, faces, table).image)


def grasps_png(path: Path, rest_uv: np.ndarray, faces: np.ndarray, grasps: dict) -> Path:
    """The cloth's rest shape seen from above with the planned grasping points marked.

    Args:
        path: Output file.
        rest_uv: ``(N, 2)`` material coordinates [m].
        faces: Triangles.
        grasps: Label → fraction ``(a, b)`` of the length and width from the ``-u-v`` corner.
    """
    import cv2

    from clothlab.cloth.measure.topview import render_top_view

    lo, hi = rest_uv.min(axis=0), rest_uv.max(axis=0)
    view = render_top_view(np.c_[rest_uv, np.zeros(len(rest_uv))], faces, None)
    image = view.image.copy()
    for label, (a, b) in grasps.items():
        px = view.world_to_pixel(lo + np.array([a, b]) * (hi - lo))
        _circle(image, px, (40, 40, 220))
        cv2.putText(image, label, (int(px[0]) + 6, int(px[1]) - 6), cv2.FONT_HERSHEY_SIMPLEX,
                    0.45, (20, 20, 20), 1, cv2.LINE_AA)  # fmt: skip
    return write_png(path, image)


def forces_png(path: Path, time_s: np.ndarray, norms: dict[str, np.ndarray], spans) -> Path:
    """A plot of each robot's wrist force norm over time; MAN phases shaded.

    Args:
        path: Output file.
        time_s: ``(T,)`` sample times [s].
        norms: Member → ``(T,)`` force norms [N].
        spans: ``(t0, t1)`` intervals to shade (the MAN phases) [s].
    """
    import cv2

    w, h, pad = 720, 300, 40
    image = np.full((h, w, 3), 255, np.uint8)
    if len(time_s) < 2:
        return write_png(path, image)
    t0, t1 = float(time_s[0]), float(time_s[-1])
    top = max(1e-6, max(float(np.max(v)) for v in norms.values()) * 1.1)

    def xy(t, f):
        return (
            pad + (t - t0) / max(t1 - t0, 1e-9) * (w - 2 * pad),
            h - pad - f / top * (h - 2 * pad),
        )

    for a, b in spans:
        cv2.rectangle(
            image, (int(xy(a, 0)[0]), pad), (int(xy(b, 0)[0]), h - pad), (235, 225, 210), -1
        )
    cv2.rectangle(image, (pad, pad), (w - pad, h - pad), (0, 0, 0), 1)
    colours = [(200, 90, 30), (40, 40, 200), (40, 150, 40), (150, 40, 150)]
    for k, (name, f) in enumerate(norms.items()):
        step = max(1, len(f) // 2000)
        pts = np.array([xy(t, v) for t, v in zip(time_s[::step], f[::step], strict=True)], np.int32)
        cv2.polylines(image, [pts], False, colours[k % 4], 1, cv2.LINE_AA)
        cv2.putText(image, name, (w - pad - 80, pad + 18 * (k + 1)), cv2.FONT_HERSHEY_SIMPLEX,
                    0.5, colours[k % 4], 1, cv2.LINE_AA)  # fmt: skip
    label = f"wrist force norm [N], max {top / 1.1:.2f}; {t0:.1f}-{t1:.1f} s (MAN shaded)"
    cv2.putText(image, label, (pad, pad - 12), cv2.FONT_HERSHEY_SIMPLEX, 0.45, (0, 0, 0), 1,
                cv2.LINE_AA)  # fmt: skip
    return write_png(path, image)

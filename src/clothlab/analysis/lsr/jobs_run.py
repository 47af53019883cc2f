"""Helpers the ``lsr`` jobs share: opening a trained run with its data, images, torch threads.

- :func:`open_run` loads a finished mapping run and the pair dataset it was trained on (checked
  by checksum) as an :class:`OpenRun`, which also maps roadmap points back to training images
  and gives the decoder a plan or an evaluation uses (a Siamese run, having none, shows the
  nearest training image).
- :func:`pair_arrays` turns per-image encodings into the per-pair arrays the roadmap takes.
- :func:`read_image` / :func:`write_png` read an observation and write a picture (RGB).
- :func:`torch_threads` runs a block with a fixed number of torch CPU threads.
"""

from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from clothlab.analysis.torch_threads import torch_threads
from clothlab.errors import ConfigError

__all__ = ["OpenRun", "open_run", "pair_arrays", "read_image", "torch_threads", "write_png"]


def write_png(path: str | os.PathLike[str], rgb: np.ndarray) -> Path:
    """Write an RGB uint8 image as a PNG, atomically."""
    import cv2

    from clothlab.platform.atomic import write_bytes_atomic

    ok, data = cv2.imencode(".png", np.ascontiguousarray(rgb[..., ::-1]))
    if not ok:  # pragma: no cover - cv2 failure
        raise ConfigError(f"could not encode {path} as PNG")
    return write_bytes_atomic(path, data.tobytes())


def read_image(path: str | os.PathLike[str], size: int) -> np.ndarray:
    """Read an image file as ``(size, size, 3)`` uint8 RGB (area-resized if needed).

    Raises:
        ConfigError: The file is missing, not an image, or not square.
    """
    import cv2

    p = Path(path)
    bgr = cv2.imread(str(p), cv2.IMREAD_COLOR) if p.is_file() else None
    if bgr is None:
        raise ConfigError(f"cannot read an image from {p} (missing, or not PNG/JPEG/...)")
    if bgr.shape[0] != bgr.shape[1]:
        raise ConfigError(f"{p} is {bgr.shape[1]}×{bgr.shape[0]} px; the model needs square images")
    if bgr.shape[0] != size:
        interp = cv2.INTER_AREA if bgr.shape[0] > size else cv2.INTER_LINEAR
        bgr = cv2.resize(bgr, (size, size), interpolation=interp)
    return np.ascontiguousarray(bgr[..., ::-1])


@dataclass(frozen=True, eq=False)
class OpenRun:
    """A trained run with its training data (what build, plan and eval start from)."""

    run: Any
    """The :class:`~clothlab.analysis.lsr.train.MappingRun`."""
    data: Any
    """The :class:`~clothlab.analysis.lsr.data.PairDataset` it was trained on."""

    @property
    def task(self) -> str | None:
        """The dataset's task name (``stacking-normal``, …)."""
        return self.data.manifest.get("task")

    @property
    def image_size(self) -> int:
        """Model input side [px]."""
        return int(self.run.cfg.model.image_size)

    @property
    def has_decoder(self) -> bool:
        """False for the encoder-only Siamese model."""
        return self.run.cfg.model.kind != "siamese"

    def point_images(self, points: np.ndarray) -> np.ndarray:
        """Training images of roadmap points (point i < N: ``i1`` of pair i, else ``i2``)."""
        idx = self.data.index_pairs
        n = len(idx)
        pts = np.asarray(points, dtype=int)
        return self.data.images[np.where(pts < n, idx[pts % n, 0], idx[pts % n, 1])]

    def decoder(self, roadmap: Any) -> Any:
        """A callable from (n, d) encodings to n images.

        The VAE/AE decoder, or for a Siamese model the training image of the nearest roadmap
        point.
        """
        from clothlab.analysis.lsr.train import decode

        if self.has_decoder:
            return lambda z: decode(self.run, z)

        def nearest(z: np.ndarray) -> np.ndarray:
            from scipy.spatial.distance import cdist

            d = cdist(np.atleast_2d(z), roadmap.z, roadmap.cfg.scipy_metric)
            return self.point_images(np.argmin(d, axis=1))

        return nearest


def open_run(
    run_dir: str | os.PathLike[str],
    *,
    data_dir: str | os.PathLike[str] | None = None,
    device: str | None = None,
    images: bool | None = None,
) -> OpenRun:
    """Load a finished run and its training dataset (from ``model.json`` unless ``data_dir``).

    Args:
        run_dir: The run folder.
        data_dir: The training dataset, if it moved.
        device: torch device (default: the run's).
        images: Load the training images (they can be a gigabyte at 256 px); None: only where
            the run has no decoder (a Siamese run shows training images instead).

    Raises:
        ConfigError: The run is not finished, or the dataset is not the one it was trained on.
    """
    from clothlab.analysis.lsr.data import load_pair_dataset
    from clothlab.analysis.lsr.train import load_run

    run = load_run(run_dir, device=device)
    source = Path(data_dir) if data_dir is not None else Path(run.info["data"]["dir"])
    if images is None:
        images = run.cfg.model.kind == "siamese"
    data = load_pair_dataset(source, verify=False, images=images)
    digest = hashlib.sha256(
        json.dumps(data.manifest["sha256"], sort_keys=True).encode()
    ).hexdigest()
    if digest != run.info["data"]["id"]:
        raise ConfigError(
            f"{source} is not the dataset {run_dir} was trained on (its checksums differ); pass "
            "the training folder with --data"
        )
    return OpenRun(run, data)


def pair_arrays(opened: OpenRun, z: np.ndarray) -> dict[str, np.ndarray]:
    """Per-pair arrays from per-image encodings ``z`` (n_images, d): ``z1``, ``z2``, ``a``, ``u``.

    ``u`` is (N, k) with zeros on the no-action rows (k: the longest action in the data).
    """
    idx, pairs = opened.data.index_pairs, opened.data.pairs
    k = max((len(p.u) for p in pairs), default=0)
    u = np.zeros((len(pairs), k))
    for row, p in enumerate(pairs):
        if p.a == 1:
            if len(p.u) != k:
                raise ConfigError(f"action pair {row} has an action of length {len(p.u)}, not {k}")
            u[row] = p.u
    return {"z1": z[idx[:, 0]], "z2": z[idx[:, 1]], "a": opened.data.a, "u": u}

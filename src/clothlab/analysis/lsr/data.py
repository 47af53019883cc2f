"""On-disk datasets of LSR training tuples ``(I1, I2, a, u)``: writer and validating loader.

Folder layout (format ``clothlab-lsr-pairs``, version 1)::

    <dir>/manifest.json              task, counts, image shape, seed, clothlab version, the
                                     shard table and the sha256 of every other file
    <dir>/pairs.jsonl                one tuple per line: {"i1", "i2", "a", "u", "s1", "s2"}
    <dir>/images/shard-00000.npz     compressed uint8 array "images" (n, H, W, 3), RGB

``i1``/``i2`` index the images globally (shards hold consecutive images); ``a`` is 1 for an
action pair and 0 for a no-action pair; ``u`` is a list of ints (task-specific action, e.g.
``(pick row, pick col, release row, release col)`` for stacking; for no-action pairs it is
``[]``); ``s1``/``s2`` are the underlying states when known (any JSON value, ``null`` else).

The writer builds the whole folder under a hidden temporary name next to the target and renames
it into place, so a reader sees the complete dataset or none. The loader refuses a folder whose
manifest is missing, of another format, or disagrees with the files (checksums, counts, shapes,
indices) with a :class:`PairDatasetError` that says what is wrong.
"""

from __future__ import annotations

import hashlib
import json
import os
import secrets
import shutil
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from clothlab.errors import ClothlabError, ConfigError

__all__ = [
    "FORMAT",
    "FORMAT_VERSION",
    "PairDataset",
    "PairDatasetError",
    "PairRecord",
    "images_to_tensor",
    "load_pair_dataset",
    "write_pair_dataset",
]

FORMAT = "clothlab-lsr-pairs"
"""Value of the manifest's ``format`` field."""
FORMAT_VERSION = 1
"""Version of the folder layout this module writes and reads."""


class PairDatasetError(ClothlabError):
    """A pair-dataset folder is missing, corrupt, or disagrees with its manifest."""


@dataclass(frozen=True)
class PairRecord:
    """One training tuple."""

    i1: int
    """Index of the first image."""
    i2: int
    """Index of the second image."""
    a: int
    """1: action pair (one action changed the state); 0: no-action pair (same state)."""
    u: tuple[int, ...] = ()
    """Task-specific action (empty for no-action pairs)."""
    s1: Any = None
    """Underlying state of the first image, JSON-able, if known."""
    s2: Any = None
    """Underlying state of the second image, JSON-able, if known."""

    def to_json(self) -> dict[str, Any]:
        """The JSON-lines record."""
        return {
            "i1": self.i1,
            "i2": self.i2,
            "a": self.a,
            "u": list(self.u),
            "s1": self.s1,
            "s2": self.s2,
        }


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _check_inputs(images: np.ndarray, pairs: Sequence[PairRecord]) -> None:
    if images.dtype != np.uint8 or images.ndim != 4 or images.shape[3] != 3:
        raise ConfigError(f"images must be uint8 (N, H, W, 3), got {images.dtype} {images.shape}")
    for k, p in enumerate(pairs):
        if not (0 <= p.i1 < len(images) and 0 <= p.i2 < len(images)) or p.a not in (0, 1):
            raise ConfigError(
                f"pair {k} ({p}) has an image index outside 0..{len(images) - 1} "
                "or an a other than 0/1"
            )


def write_pair_dataset(
    out_dir: str | os.PathLike[str],
    images: np.ndarray,
    pairs: Sequence[PairRecord],
    *,
    task: str,
    seed: int | None,
    meta: dict[str, Any] | None = None,
    shard_size: int = 512,
    overwrite: bool = False,
) -> Path:
    """Write a dataset folder atomically.

    Args:
        out_dir: Target folder (must not exist unless ``overwrite``).
        images: ``(N, H, W, 3)`` uint8 RGB images.
        pairs: The tuples, indexing ``images``.
        task: Task name for the manifest (e.g. ``stacking-normal``).
        seed: Seed the data were generated with (``None`` if not generated).
        meta: Extra JSON-able settings stored in the manifest (e.g. the generator config).
        shard_size: Images per ``.npz`` shard.
        overwrite: Replace an existing folder.

    Returns:
        The final folder.
    """
    from clothlab import __version__

    images = np.asarray(images)
    _check_inputs(images, pairs)
    final = Path(out_dir)
    if final.exists() and not overwrite:
        raise ConfigError(f"{final} exists; pass overwrite=True or choose another folder")
    final.parent.mkdir(parents=True, exist_ok=True)
    tmp = final.with_name(f".{final.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp")
    try:
        (tmp / "images").mkdir(parents=True)
        shards = []
        for k, first in enumerate(range(0, len(images), shard_size)):
            name = f"images/shard-{k:05d}.npz"
            np.savez_compressed(tmp / name, images=images[first : first + shard_size])
            shards.append(
                {"file": name, "first": first, "count": int(min(shard_size, len(images) - first))}
            )
        lines = "".join(json.dumps(p.to_json()) + "\n" for p in pairs)
        (tmp / "pairs.jsonl").write_text(lines, encoding="utf-8")
        files = ["pairs.jsonl", *(s["file"] for s in shards)]
        n_action = int(sum(p.a for p in pairs))
        manifest = {
            "format": FORMAT,
            "format_version": FORMAT_VERSION,
            "task": task,
            "n_pairs": len(pairs),
            "n_action": n_action,
            "n_no_action": len(pairs) - n_action,
            "n_images": len(images),
            "image_shape": list(images.shape[1:]),
            "seed": seed,
            "clothlab_version": __version__,
            "shards": shards,
            "meta": meta or {},
            "sha256": {f: _sha256(tmp / f) for f in files},
        }
        (tmp / "manifest.json").write_text(json.dumps(manifest, indent=2), encoding="utf-8")
        if final.exists():
            trash = final.with_name(f".{final.name}.{secrets.token_hex(4)}.old")
            final.rename(trash)
            tmp.rename(final)
            shutil.rmtree(trash)
        else:
            tmp.rename(final)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return final


@dataclass(frozen=True, eq=False)
class PairDataset:
    """A loaded dataset: all images in memory (uint8) and the tuple table."""

    root: Path
    """The folder it was read from."""
    manifest: dict[str, Any]
    """The parsed ``manifest.json``."""
    images: np.ndarray
    """``(N, H, W, 3)`` uint8 RGB."""
    pairs: tuple[PairRecord, ...]
    """The tuples."""

    def __len__(self) -> int:
        return len(self.pairs)

    @property
    def a(self) -> np.ndarray:
        """``(P,)`` int array of the action flags."""
        return np.array([p.a for p in self.pairs], dtype=np.int64)

    @property
    def index_pairs(self) -> np.ndarray:
        """``(P, 2)`` int array of ``(i1, i2)``."""
        return np.array([(p.i1, p.i2) for p in self.pairs], dtype=np.int64).reshape(-1, 2)

    def torch_dataset(self) -> Any:
        """A ``torch.utils.data.Dataset`` of ``(x1, x2, a, k)``.

        ``x1``/``x2`` are float32 ``(3, H, W)`` tensors in [0, 1], ``a`` a float32 scalar and
        ``k`` the tuple's index. Imports torch on call.
        """
        import torch

        images, idx, flags = self.images, self.index_pairs, self.a

        class _PairTorchDataset(torch.utils.data.Dataset):
            def __len__(self) -> int:
                return len(idx)

            def __getitem__(self, k: int):
                x1, x2 = (images_to_tensor(images[i : i + 1])[0] for i in idx[k])
                return x1, x2, torch.tensor(float(flags[k])), k

        return _PairTorchDataset()


def images_to_tensor(images: np.ndarray) -> Any:
    """``(N, H, W, 3)`` uint8 → float32 torch tensor ``(N, 3, H, W)`` in [0, 1]."""
    import torch

    arr = np.ascontiguousarray(np.asarray(images).transpose(0, 3, 1, 2))
    return torch.from_numpy(arr).float().div_(255.0)


def _fail(root: Path, what: str) -> PairDatasetError:
    return PairDatasetError(f"{root}: {what}; regenerate the dataset or restore the folder")


def _read_manifest(root: Path) -> dict[str, Any]:
    path = root / "manifest.json"
    if not path.is_file():
        raise _fail(root, "no manifest.json (not a pair-dataset folder?)")
    try:
        manifest = json.loads(path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise _fail(root, f"manifest.json is not valid JSON ({exc})") from exc
    if not isinstance(manifest, dict) or manifest.get("format") != FORMAT:
        raise _fail(root, f"manifest format is not {FORMAT!r}")
    if manifest.get("format_version") != FORMAT_VERSION:
        raise _fail(
            root,
            f"format_version {manifest.get('format_version')!r} is not "
            f"{FORMAT_VERSION} (this clothlab reads version {FORMAT_VERSION})",
        )
    missing = {"n_pairs", "n_images", "image_shape", "shards", "sha256"} - set(manifest)
    if missing:
        raise _fail(root, f"manifest lacks {sorted(missing)}")
    return manifest


def load_pair_dataset(
    path: str | os.PathLike[str], *, verify: bool = True, images: bool = True
) -> PairDataset:
    """Read and validate a dataset folder.

    Args:
        path: The folder written by :func:`write_pair_dataset`.
        verify: Check every file's sha256 against the manifest (reads each file twice).
        images: Read the image shards; with ``False`` only the manifest and the tuples are
            read and ``images`` is an empty ``(0, H, W, 3)`` array (the tuples' image indices
            are then checked against the manifest's ``n_images`` only).

    Raises:
        PairDatasetError: Missing/corrupt manifest or files, checksum mismatch, or counts,
            image shape or indices that disagree with the manifest.
    """
    root, read_images = Path(path), images
    m = _read_manifest(root)
    for name, digest in m["sha256"].items():
        if not (root / name).is_file():
            raise _fail(root, f"{name} is listed in the manifest but missing")
        if verify and _sha256(root / name) != digest:
            raise _fail(root, f"{name} does not match its sha256 in the manifest (corrupt)")
    chunks = []
    for shard in m["shards"] if read_images else ():
        try:
            with np.load(root / shard["file"]) as z:
                chunks.append(z["images"])
        except Exception as exc:  # zip/npz errors have no common base class
            raise _fail(root, f"cannot read {shard['file']} ({exc})") from exc
    shape = list(m["image_shape"])
    images = np.concatenate(chunks) if chunks else np.zeros((0, *shape), np.uint8)
    if (read_images and len(images) != m["n_images"]) or list(images.shape[1:]) != shape:
        raise _fail(
            root, f"images {images.shape} disagree with the manifest ({m['n_images']} × {shape})"
        )
    try:
        lines = (root / "pairs.jsonl").read_text(encoding="utf-8").splitlines()
        pairs = tuple(
            PairRecord(**{**json.loads(s), "u": tuple(json.loads(s)["u"])})
            for s in lines
            if s.strip()
        )
    except (OSError, ValueError, TypeError, KeyError) as exc:
        raise _fail(root, f"pairs.jsonl is unreadable ({exc})") from exc
    if len(pairs) != m["n_pairs"]:
        raise _fail(root, f"pairs.jsonl has {len(pairs)} tuples, manifest says {m['n_pairs']}")
    try:
        if read_images:
            _check_inputs(images, pairs)
        elif any(not (0 <= p.i1 < m["n_images"] and 0 <= p.i2 < m["n_images"]) for p in pairs):
            raise ConfigError(f"a tuple indexes an image outside 0..{m['n_images'] - 1}")
    except ConfigError as exc:
        raise _fail(root, str(exc)) from exc
    return PairDataset(root, m, images, pairs)

"""How far apart a pair dataset's two images lie in pixel space, action against no-action pairs.

For each tuple, the squared difference of its two images summed over pixels and channels (values
in [0, 1]); printed: the median and 5th percentile for action pairs, the median and 95th
percentile for no-action pairs, and the share of no-action pairs that differ more than the
median action pair. A share near 0 means the renderer's nuisance (position noise, lighting)
changes an image less than one move does; near 0.5 it changes it as much.

Usage: ``python benchmarks/lsr_pixel_pairs.py DIR [DIR ...]`` (folders of ``lsr dataset``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np


def pair_sse(images: np.ndarray, index_pairs: np.ndarray, chunk: int = 100) -> np.ndarray:
    """``(N,)`` summed squared differences of the uint8 image pairs ``index_pairs`` ``(N, 2)``."""
    out = []
    for k in range(0, len(index_pairs), chunk):
        i = index_pairs[k : k + chunk]
        x1 = images[i[:, 0]].astype(np.float32) / 255
        x2 = images[i[:, 1]].astype(np.float32) / 255
        out.append(((x1 - x2) ** 2).reshape(len(i), -1).sum(1))
    return np.concatenate(out) if out else np.zeros(0)


def main() -> None:
    """Parse, measure, print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("data", type=Path, nargs="+", help="pair-dataset folders")
    a = ap.parse_args()
    from clothlab.analysis.lsr.data import load_pair_dataset

    for folder in a.data:
        d = load_pair_dataset(folder, verify=False)
        sse = pair_sse(d.images, d.index_pairs)
        act, no = sse[d.a == 1], sse[d.a == 0]
        if not (act.size and no.size):
            ap.error(f"{folder} needs both action and no-action pairs")
        print(f"{folder}: action median {np.median(act):.0f} "
              f"(5th pct {np.percentile(act, 5):.0f}); "
              f"no-action median {np.median(no):.0f} (95th pct {np.percentile(no, 95):.0f}); "
              f"no-action pairs beyond the median action pair: "
              f"{(no > np.median(act)).mean():.2f}")  # fmt: skip


if __name__ == "__main__":
    main()

"""Tiny synthetic textile data with a planted class signal in one F/T channel.

Every channel of every arm is white noise (std 1 per bin). On the active arm's planted channel
(``Fz`` by default) a Gaussian bump of height ``strength`` and width 8 bins is added, centred at
a time that depends on the sample's material (wool at 20 %, polyester at 50 %, cotton at 80 %
of the window, with a 2-bin spread per sample). Every class thus has positive evidence in that
channel, at its own time; every other channel carries no class information, so a classifier on
it is at chance.

``shuffle_seed`` reassigns the textile classes (and so both labels) to the samples by a seeded
permutation *after* the traces are made: each sample keeps one consistent label, but the label
no longer has anything to do with its traces.
"""

from __future__ import annotations

import numpy as np

from clothlab.textile.datasets import build_dataset
from clothlab.textile.traces import CHANNELS, CollectionMeta, SampleTraces, sample_path

CLASSES = {
    "polyester-woven": ("polyester", "woven"),
    "wool-knitted": ("wool", "knitted"),
    "cotton-woven": ("cotton", "woven"),
    "cotton-knitted": ("cotton", "knitted"),
}
CENTRE = {"wool": 0.2, "polyester": 0.5, "cotton": 0.8}
"""Where the planted bump sits, as a fraction of the window, by material."""


def synthetic_samples(
    per_class: int = 3,
    reps: int = 4,
    total: int = 150,
    planted: str = "Fz",
    strength: float = 3.0,
    seed: int = 0,
    shuffle_seed: int | None = None,
) -> list[SampleTraces]:
    rng = np.random.default_rng(seed)
    t = np.arange(total, dtype=np.float64)
    ch = CHANNELS.index(planted)
    made = []
    for cls, (material, _) in CLASSES.items():
        for i in range(per_class):
            arrays = {}
            for action in ("pull", "twist"):
                x = rng.normal(size=(reps, 2, total, 6))
                centre = CENTRE[material] * total + 2.0 * rng.normal()
                x[:, 0, :, ch] += strength * np.exp(-0.5 * ((t - centre) / 8.0) ** 2)
                arrays[action] = x.astype(np.float32)
            made.append((f"{cls}-{i:02d}", cls, arrays))
    classes = [cls for _, cls, _ in made]
    if shuffle_seed is not None:
        classes = list(np.random.default_rng(shuffle_seed).permutation(classes))
    out = []
    for (sid, _, arrays), cls in zip(made, classes, strict=True):
        material, construction = CLASSES[cls]
        out.append(
            SampleTraces(
                sid, cls, material, construction, arrays["pull"], arrays["twist"],
                {"seed": len(out)},
            )
        )  # fmt: skip
    return out


def synthetic_dataset(name: str = "active-pull", **kwargs):
    """The dataset ``name`` of :func:`synthetic_samples` (150 bins, no downsampling)."""
    return build_dataset(synthetic_samples(**kwargs), name, None)


def write_collection(directory, samples, rate_hz: float = 100.0, window_s: float = 1.5):
    """A collection directory of ``samples`` (traces must have ``rate_hz · window_s`` samples)."""
    meta = CollectionMeta(
        rate_hz=rate_hz,
        window_s=window_s,
        experiment={"reps": int(samples[0].pull.shape[0])},
        provenance={"clothlab_version": "0.1.0", "git_revision": "0" * 40},
    )
    meta.save(directory)
    for s in samples:
        s.save(sample_path(directory, s.sample_id))
    return directory

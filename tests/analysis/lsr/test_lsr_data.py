import json

import numpy as np
import pytest

from clothlab.analysis.lsr.data import (
    PairDatasetError,
    PairRecord,
    load_pair_dataset,
    write_pair_dataset,
)
from clothlab.analysis.lsr.stacking_pairs import StackPairsCfg, write_stacking_dataset
from clothlab.analysis.lsr.stacking_render import StackRenderCfg
from clothlab.errors import ConfigError


def _toy(n_img=6):
    rng = np.random.default_rng(0)
    images = rng.integers(0, 256, size=(n_img, 8, 8, 3), dtype=np.uint8)
    pairs = [
        PairRecord(0, 1, 1, (0, 1, 0, 2), [1], [2]),
        PairRecord(2, 3, 0),
        PairRecord(4, 5, 1, (1, 0, 1, 1)),
    ]
    return images, pairs


def test_round_trip(tmp_path):
    images, pairs = _toy()
    root = write_pair_dataset(tmp_path / "d", images, pairs, task="toy", seed=5, shard_size=4)
    assert sorted(p.name for p in root.iterdir()) == ["images", "manifest.json", "pairs.jsonl"]
    assert not list(tmp_path.glob(".*"))  # no temporary left behind
    m = json.loads((root / "manifest.json").read_text())
    assert (m["n_pairs"], m["n_action"], m["n_no_action"], m["n_images"]) == (3, 2, 1, 6)
    assert m["image_shape"] == [8, 8, 3] and m["seed"] == 5 and len(m["shards"]) == 2
    assert set(m["sha256"]) == {"pairs.jsonl", "images/shard-00000.npz", "images/shard-00001.npz"}
    ds = load_pair_dataset(root)
    assert np.array_equal(ds.images, images) and ds.pairs == tuple(pairs)
    assert ds.a.tolist() == [1, 0, 1] and ds.index_pairs.tolist() == [[0, 1], [2, 3], [4, 5]]
    x1, x2, a, k = ds.torch_dataset()[1]
    assert tuple(x1.shape) == (3, 8, 8) and float(a) == 0.0 and k == 1
    assert abs(float(x2[0, 0, 0]) - images[3, 0, 0, 0] / 255) < 1e-6
    with pytest.raises(ConfigError, match="exists"):
        write_pair_dataset(root, images, pairs, task="toy", seed=5)
    write_pair_dataset(root, images[:4], pairs[:2], task="toy", seed=6, overwrite=True)
    assert len(load_pair_dataset(root)) == 2


def test_bad_inputs_are_refused(tmp_path):
    images, pairs = _toy()
    with pytest.raises(ConfigError, match="image index"):
        write_pair_dataset(tmp_path / "d", images[:3], pairs, task="toy", seed=0)
    with pytest.raises(ConfigError, match="uint8"):
        write_pair_dataset(tmp_path / "d", images.astype(float), pairs, task="toy", seed=0)
    assert not (tmp_path / "d").exists()


@pytest.mark.parametrize(
    "damage, match",
    [
        ("shard", "sha256"),
        ("pairs", "sha256"),
        ("count", "manifest says"),
        ("shape", "disagree"),
        ("version", "format_version"),
        ("json", "not valid JSON"),
        ("missing", "no manifest"),
        ("file", "missing"),
    ],
)
def test_corrupt_or_mismatched_folders_are_refused(tmp_path, damage, match):
    images, pairs = _toy()
    root = write_pair_dataset(tmp_path / "d", images, pairs, task="toy", seed=0)
    mpath = root / "manifest.json"
    m = json.loads(mpath.read_text())
    if damage == "shard":
        f = root / "images/shard-00000.npz"
        raw = bytearray(f.read_bytes())
        raw[len(raw) // 2] ^= 0xFF
        f.write_bytes(bytes(raw))
    elif damage == "pairs":
        with open(root / "pairs.jsonl", "a") as f:
            f.write('{"i1": 0, "i2": 1, "a": 1, "u": [], "s1": null, "s2": null}\n')
    elif damage in ("count", "shape", "version"):
        key, val = {
            "count": ("n_pairs", 4),
            "shape": ("image_shape", [16, 16, 3]),
            "version": ("format_version", 99),
        }[damage]
        m[key] = val
        mpath.write_text(json.dumps(m))
    elif damage == "json":
        mpath.write_text("{not json")
    elif damage == "missing":
        mpath.unlink()
    else:
        (root / "pairs.jsonl").unlink()
    with pytest.raises(PairDatasetError, match=match):
        load_pair_dataset(root)


def test_stacking_dataset_folder(tmp_path):
    cfg = StackPairsCfg(n_pairs=10, seed=1, render=StackRenderCfg(variant="hard", image_size=32))
    ds = load_pair_dataset(write_stacking_dataset(tmp_path / "hs", cfg))
    assert ds.manifest["task"] == "stacking-hard" and ds.images.shape == (20, 32, 32, 3)
    assert ds.manifest["meta"]["cfg"]["render"]["variant"] == "hard"
    assert ds.manifest["n_no_action"] == round(10 * 0.35)

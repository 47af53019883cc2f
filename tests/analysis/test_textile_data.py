import json
from dataclasses import replace

import numpy as np
import pytest
from synthetic_textile import synthetic_dataset, synthetic_samples, write_collection

from clothlab.analysis.textile_data import (
    ModelInputError,
    check_model_input,
    check_split_settings,
    dataset_provenance,
    evaluate_splits,
    load_textile_dataset,
    repeated_splits,
    split_seeds,
)
from clothlab.errors import ConfigError, UnknownNameError
from clothlab.textile.datasets import DatasetError, build_dataset
from clothlab.textile.export import export_collection


@pytest.fixture(scope="module")
def samples():
    return synthetic_samples(per_class=2, reps=3)


@pytest.fixture(scope="module")
def collection(tmp_path_factory, samples):
    return write_collection(tmp_path_factory.mktemp("coll"), samples)  # 100 Hz × 1.5 s = 150


def same(a, b):
    assert a.name == b.name and a.channels == b.channels
    np.testing.assert_array_equal(a.X, b.X)
    np.testing.assert_array_equal(a.y_material, b.y_material)
    np.testing.assert_array_equal(a.y_construction, b.y_construction)
    np.testing.assert_array_equal(a.sample_ids, b.sample_ids)
    np.testing.assert_array_equal(a.reps, b.reps)


def test_collection_loads_as_built(collection, samples):
    ds = load_textile_dataset(collection, "D_active^pull")
    assert ds.name == "active-pull" and ds.X.shape == (8 * 3, 150, 6)
    by_name = sorted(samples, key=lambda s: s.sample_id)  # a collection loads in name order
    same(ds, build_dataset(by_name, "active-pull"))
    assert load_textile_dataset(collection, "twist").X.shape == (24, 150, 12)


@pytest.mark.parametrize("suffix, fmt", [(".parquet", "parquet"), (".h5", "hdf5")])
def test_export_loads_like_its_collection(tmp_path, collection, suffix, fmt):
    out = export_collection(collection, tmp_path / f"t{suffix}", format=fmt)
    for name in ("passive-pull", "twist"):
        same(load_textile_dataset(out, name), load_textile_dataset(collection, name))
    manifest = out.with_name(out.name + ".manifest.json")
    same(load_textile_dataset(manifest, "pull"), load_textile_dataset(collection, "pull"))


def test_downsampled_export_used_as_is_or_refused(tmp_path):
    raw = synthetic_samples(per_class=1, reps=2, total=300)
    coll = write_collection(tmp_path / "c", raw, rate_hz=200.0, window_s=1.5)
    out = export_collection(coll, tmp_path / "d.parquet", downsample=150)
    ds = load_textile_dataset(out, "active-pull")
    same(ds, load_textile_dataset(coll, "active-pull"))  # both: 300 → 150 by bin means
    assert ds.source_samples == 300
    with pytest.raises(DatasetError, match="downsampled to 150 bins, but 100"):
        load_textile_dataset(out, "active-pull", n=100)
    assert load_textile_dataset(coll, "active-pull", n=100).n_bins == 100


def test_bad_sources_are_refused_with_a_reason(tmp_path):
    with pytest.raises(DatasetError, match="does not exist"):
        load_textile_dataset(tmp_path / "nope", "pull")
    with pytest.raises(DatasetError, match="not a textile collection"):
        load_textile_dataset(tmp_path, "pull")
    (tmp_path / "x.txt").write_text("hi")
    with pytest.raises(DatasetError, match="neither"):
        load_textile_dataset(tmp_path / "x.txt", "pull")
    with pytest.raises(DatasetError):
        load_textile_dataset(tmp_path / "missing.parquet", "pull")
    empty = write_collection(tmp_path / "e", synthetic_samples(per_class=1, reps=1))
    for f in (empty / "samples").glob("*.npz"):
        f.unlink()
    with pytest.raises(DatasetError, match="no finished samples"):
        load_textile_dataset(empty, "pull")


def test_unknown_dataset_name(collection):
    with pytest.raises(UnknownNameError, match="active-pull"):
        load_textile_dataset(collection, "sideways")


def test_provenance_of_collection_and_export(tmp_path, collection, samples):
    p = dataset_provenance(collection)
    ids = [s.sample_id for s in sorted(samples, key=lambda s: s.sample_id)]
    assert p["kind"] == "collection" and p["samples"] == ids and p["sample_count"] == 8
    assert p["seeds"] == {s.sample_id: s.params["seed"] for s in samples}
    assert p["reps"][ids[0]] == {"pull": 3, "twist": 3}
    assert p["samples_per_class"] == {"cotton-knitted": 2, "cotton-woven": 2,
                                      "polyester-woven": 2, "wool-knitted": 2}  # fmt: skip
    assert p["provenance"]["git_revision"] == "0" * 40 and p["rate_hz"] == 100.0
    json.dumps(p)
    out = export_collection(collection, tmp_path / "t.h5", format="hdf5")
    q = dataset_provenance(out)
    assert q["kind"] == "export" and q["data_format"] == "hdf5" and len(q["sha256"]) == 64
    for key in ("samples", "seeds", "reps", "samples_per_class", "provenance", "rate_hz"):
        assert q[key] == p[key], key
    assert q["exported"]["clothlab_version"]
    json.dumps(q)


def test_repeated_splits_are_seeded_and_sample_disjoint():
    ds = synthetic_dataset(per_class=3, reps=2)
    a = repeated_splits(ds, 4, 0.1, 7, "textile_class")
    b = repeated_splits(ds, 4, 0.1, 7, "textile_class")
    assert all(np.array_equal(x[1], y[1]) for x, y in zip(a, b, strict=True))
    for train, test in a:
        assert not set(ds.sample_ids[train]) & set(ds.sample_ids[test])
        assert len(train) + len(test) == len(ds)
        assert sorted(set(ds.textile_classes[test])) == sorted(set(ds.textile_classes))
    assert split_seeds(7, 4) == split_seeds(7, 4) != split_seeds(8, 4)
    assert split_seeds(7, 2) == split_seeds(7, 4)[:2]


@pytest.mark.parametrize(
    "args, err",
    [
        ((0, 0.1, None), ConfigError),
        ((2, 1.0, None), ConfigError),
        ((2, 0.1, "x"), UnknownNameError),
    ],
)
def test_split_settings_are_checked(args, err):
    with pytest.raises(err):
        check_split_settings(*args)


def test_check_model_input():
    ds = synthetic_dataset(per_class=1, reps=1)
    X = check_model_input(ds, ds.channels, 150, "pull", "m")
    assert X.dtype == np.float32 and X.shape == (4, 150, 6)
    with pytest.raises(ModelInputError, match="channels"):
        check_model_input(ds, tuple(c.replace("active", "passive") for c in ds.channels),
                          150, "pull", "m")  # fmt: skip
    with pytest.raises(ModelInputError, match="twist"):
        check_model_input(ds, ds.channels, 150, "twist", "m")
    with pytest.raises(ModelInputError, match=r"\(N, 150, 6\)"):
        check_model_input(ds.X[:, :100], ds.channels, 150, "pull", "m")
    assert issubclass(ModelInputError, DatasetError)


class _Majority:
    def __init__(self, name):
        self.name = name

    def predict(self, X):
        return np.array([self.name] * len(X))


def test_evaluate_splits_counts_and_json():
    ds = synthetic_dataset(per_class=2, reps=2)
    splits = repeated_splits(ds, 3, 0.1, 0, "textile_class")
    r = evaluate_splits(ds, "material", splits, lambda tr, k: _Majority("cotton"), "x", ds.channels)
    test_rows = sum(len(t) for _, t in splits)
    assert r.confusion.sum() == test_rows and r.confusion[:, 2].sum() == test_rows
    assert r.accuracies == (0.5, 0.5, 0.5) and r.mean == 0.5 and r.std == 0.0  # 2 of 4 cotton
    d = json.loads(json.dumps(r.to_dict()))
    assert d["classes"] == ["wool", "polyester", "cotton"] and len(d["test_samples"]) == 3
    assert "best_epochs" not in d
    assert replace(r, best_epochs=(1, 2, 3)).to_dict()["best_epochs"] == [1, 2, 3]

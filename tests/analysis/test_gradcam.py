import json

import numpy as np
import pytest
import torch
from synthetic_textile import synthetic_dataset

from clothlab.analysis.cnn import CNNCfg, train_cnn
from clothlab.analysis.gradcam import (
    class_channel_importance,
    gradcam_maps,
    save_gradcam_png,
)
from clothlab.errors import ConfigError, UnknownNameError
from clothlab.textile.datasets import split_by_sample

CFG = CNNCfg(epochs=30, batch_size=16, patience=8)


@pytest.fixture(scope="module")
def ds():
    return synthetic_dataset(per_class=4, reps=5)


@pytest.fixture(scope="module")
def split(ds):
    return split_by_sample(ds, 0.25, 0, "textile_class")


@pytest.fixture(scope="module")
def trained(ds, split):
    return train_cnn(ds, "material", CFG, split[0])


def test_maps_are_channel_by_time_in_unit_range(ds, trained):
    m = gradcam_maps(trained, ds.X[:5])
    assert m.shape == (5, 6, 150) and m.dtype == np.float32
    assert m.min() >= 0.0 and np.allclose(m.max(axis=(1, 2)), 1.0)
    np.testing.assert_array_equal(m, gradcam_maps(trained, ds.X[:5], trained.predict_index(ds)[:5]))


def test_importance_is_largest_on_the_planted_channel(ds, split, trained):
    held_out = ds.subset(split[1])
    imp = class_channel_importance(trained, held_out)
    assert imp.classes == ("wool", "polyester", "cotton") and imp.table.shape == (3, 6)
    assert [imp.top_channel(c) for c in imp.classes] == ["active.Fz"] * 3
    fz, rest = imp.table[:, 2], np.delete(imp.table, 2, axis=1)
    assert np.all(fz > 2 * rest.max(axis=1))
    assert imp.counts.tolist() == [5, 5, 10]
    d = json.loads(json.dumps(imp.to_dict()))
    assert d["channels"][2] == "active.Fz" and len(d["importance"]) == 3


def test_planted_evidence_sits_at_its_time(ds, split, trained):
    held_out = ds.subset(split[1])
    maps = gradcam_maps(trained, held_out, held_out.y_material)
    for k, centre in enumerate((30, 75, 120)):  # wool, polyester, cotton bumps (20/50/80 %)
        peak = int(np.argmax(maps[held_out.y_material == k, 2].mean(axis=0)))
        assert abs(peak - centre) <= 15, (k, peak)


def test_conv_columns_stay_tied_to_their_input_channel(ds, trained):
    x = trained.inputs(ds.X[:3])
    y = x.clone()
    y[..., 4] += 5.0  # change active.Ty only
    features = trained.model[:8]  # conv1 … relu4
    with torch.no_grad():
        a, b = features(x), features(y)
    keep = [0, 1, 2, 3, 5]
    assert torch.equal(a[..., keep], b[..., keep]) and not torch.equal(a[..., 4], b[..., 4])


def test_correct_only_and_array_input(ds, trained):
    imp = class_channel_importance(trained, ds.X, ds.y_material, correct_only=True)
    right = trained.predict_index(ds) == ds.y_material
    assert imp.counts.sum() == right.sum()
    with pytest.raises(ConfigError, match="labels"):
        class_channel_importance(trained, ds.X)
    with pytest.raises(ConfigError, match="one label per row"):
        class_channel_importance(trained, ds.X, ds.y_material[:3])


def test_other_poolings_and_valid_padding(ds):
    t = train_cnn(ds, "construction", CNNCfg(epochs=2, padding="valid"))
    for pooling in ("element", "channel", "global"):
        m = gradcam_maps(t, ds.X[:4], pooling=pooling)
        assert m.shape == (4, 6, 150) and m.min() >= 0.0 and m.max() <= 1.0
    with pytest.raises(UnknownNameError, match="element"):
        gradcam_maps(t, ds.X[:4], pooling="mean")
    with pytest.raises(ConfigError, match="class indices"):
        gradcam_maps(t, ds.X[:4], class_index=2)


def test_png(tmp_path, ds, trained):
    m = gradcam_maps(trained, ds.X[:1])[0]
    path = save_gradcam_png(m, ds.channels, tmp_path / "g" / "cam.png", "wool", window_s=2.0)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and path.stat().st_size > 2000
    with pytest.raises(ConfigError, match="6 rows"):
        save_gradcam_png(m.T, ds.channels, tmp_path / "bad.png")

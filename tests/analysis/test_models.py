import json

import numpy as np
import pytest
from synthetic_textile import synthetic_dataset, synthetic_samples

from clothlab.analysis.cnn import CNNCfg, train_cnn
from clothlab.analysis.models import ModelFileError, load_model, predict, save_model
from clothlab.analysis.svm import SVMCfg, SVMModel, fit_svm
from clothlab.analysis.textile_data import ModelInputError
from clothlab.errors import ConfigError
from clothlab.textile.datasets import build_dataset


@pytest.fixture(scope="module")
def samples():
    return synthetic_samples(per_class=3, reps=3)


@pytest.fixture(scope="module")
def ds(samples):
    return build_dataset(samples, "active-pull", None)


@pytest.fixture(scope="module")
def cnn(ds):
    return train_cnn(ds, "material", CNNCfg(epochs=3, batch_size=16))


def test_svm_round_trip(tmp_path, ds):
    m = fit_svm(ds, "material", ["Fz", "Tx"], SVMCfg(C=0.3), train_idx=np.arange(20))
    save_model(m, tmp_path / "svm")
    assert sorted(p.name for p in (tmp_path / "svm").iterdir()) == ["model.json", "svm.npz"]
    back = load_model(tmp_path / "svm")
    assert isinstance(back, SVMModel) and back.cfg == m.cfg
    np.testing.assert_array_equal(back.decision_function(ds), m.decision_function(ds))
    np.testing.assert_array_equal(predict(back, ds), predict(m, ds))
    np.testing.assert_array_equal(predict(back, ds.X), m.predict(ds))
    meta = json.loads((tmp_path / "svm" / "model.json").read_text())
    assert meta["kind"] == "svm" and meta["dataset"] == "active-pull"
    assert meta["target"] == "material" and meta["classes"] == ["wool", "polyester", "cotton"]
    assert meta["signals"] == ["active.Fz", "active.Tx"] and len(meta["channels"]) == 6
    assert meta["training_samples"] == sorted(set(ds.sample_ids[:20]))
    assert meta["cfg"]["C"] == 0.3 and meta["clothlab_version"] and meta["n_bins"] == 150
    with np.load(tmp_path / "svm" / "svm.npz", allow_pickle=False) as z:  # no pickles
        assert set(z.files) == {"mean", "scale", "coef", "intercept"}


def test_cnn_round_trip(tmp_path, ds, cnn):
    save_model(cnn, tmp_path / "cnn")
    back = load_model(tmp_path / "cnn")
    np.testing.assert_array_equal(back.logits(ds), cnn.logits(ds))
    np.testing.assert_array_equal(predict(back, ds), predict(cnn, ds))
    assert back.history == cnn.history and back.best_epoch == cnn.best_epoch
    assert back.training_samples == cnn.training_samples and back.cfg == cnn.cfg
    assert back.validation_samples == cnn.validation_samples and back.seed == cnn.seed
    np.testing.assert_array_equal(back.normaliser.mean, cnn.normaliser.mean)
    meta = json.loads((tmp_path / "cnn" / "model.json").read_text())
    assert meta["kind"] == "cnn" and meta["architecture"]["conv_channels"] == [24, 12, 8, 4]
    assert meta["weights"]["file"] == "model.pt" and len(meta["weights"]["sha256"]) == 64


def test_mismatched_data_is_refused(samples, ds, cnn):
    svm = fit_svm(ds, "construction", "Fz")
    passive = build_dataset(samples, "passive-pull", None)
    twist = build_dataset(samples, "active-twist", None)
    both = build_dataset(samples, "pull", None)
    for model in (svm, cnn):
        with pytest.raises(ModelInputError, match=r"passive\.Fx"):
            predict(model, passive)
        with pytest.raises(ModelInputError, match="twist"):
            predict(model, twist)
        with pytest.raises(ModelInputError, match="channels"):
            predict(model, both)
        with pytest.raises(ModelInputError, match="downsample to 150"):
            predict(model, ds.X[:, ::2])
        with pytest.raises(ModelInputError):
            predict(model, ds.X[:, :, :5])


def test_broken_model_directories(tmp_path, ds, cnn):
    with pytest.raises(ModelFileError, match=r"no model\.json"):
        load_model(tmp_path / "nothing")
    d = save_model(cnn, tmp_path / "m")
    (d / "model.pt").write_bytes((d / "model.pt").read_bytes()[:-10] + b"0" * 10)
    with pytest.raises(ModelFileError, match="SHA-256"):
        load_model(d)
    d = save_model(fit_svm(ds, "material", "Fz"), tmp_path / "s")
    meta = json.loads((d / "model.json").read_text())
    (d / "model.json").write_text(json.dumps(meta | {"format_version": 99}))
    with pytest.raises(ModelFileError, match="format_version 99"):
        load_model(d)
    (d / "model.json").write_text("{not json")
    with pytest.raises(ModelFileError, match="JSON"):
        load_model(d)
    (d / "model.json").write_text(json.dumps(meta))
    (d / "svm.npz").unlink()
    with pytest.raises(ModelFileError, match="missing"):
        load_model(d)
    with pytest.raises(ConfigError, match="SVMModel or a TrainedCNN"):
        save_model(object(), tmp_path / "x")


def test_two_arm_svm_round_trip(tmp_path, samples):
    both = build_dataset(samples, "pull", None)
    m = fit_svm(both, "construction", "Fz")
    assert m.channels == ("active.Fz", "passive.Fz")
    back = load_model(save_model(m, tmp_path / "p"))
    np.testing.assert_array_equal(predict(back, both), predict(m, both))
    assert set(predict(back, both)) <= {"woven", "knitted"}


def test_loaded_models_still_check_input(tmp_path, ds):
    back = load_model(save_model(fit_svm(ds, "material", "Fz"), tmp_path / "s"))
    with pytest.raises(ModelInputError):
        predict(back, synthetic_dataset("passive-pull", per_class=1, reps=1))

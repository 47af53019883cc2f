"""Linear SVM on synthetic data with the class evidence planted in active Fz only.

Chance: with ``stratify="textile_class"`` each test side holds one wool, one polyester and two
cotton samples, so guessing gives 1/3 and always saying "cotton" gives 1/2. "At chance" below
means a mean test accuracy of at most 0.6 over 10 splits; the planted signal gives ≥ 0.95.
"""

import json

import numpy as np
import pytest
from synthetic_textile import synthetic_dataset

from clothlab.analysis.svm import (
    SIGNAL_ROWS,
    SVMCfg,
    fit_svm,
    resolve_signals,
    svm_accuracy,
    svm_table,
)
from clothlab.analysis.textile_data import repeated_splits
from clothlab.errors import ConfigError, UnknownNameError
from clothlab.textile.datasets import DatasetError

CHANCE_AT_MOST = 0.6
CFG = SVMCfg(splits=10)


@pytest.fixture(scope="module")
def ds():
    return synthetic_dataset(per_class=4, reps=5)


def test_planted_channel_is_learnt_noise_channel_is_not(ds):
    assert svm_accuracy(ds, "material", "Fz", CFG).mean >= 0.95
    assert svm_accuracy(ds, "material", None, CFG).mean >= 0.95
    for noise in ("Fx", "Tz"):
        assert svm_accuracy(ds, "material", noise, CFG).mean <= CHANCE_AT_MOST


@pytest.mark.parametrize("shuffle_seed", [1, 2])
def test_labels_shuffled_per_sample_fall_to_chance(shuffle_seed):
    shuffled = synthetic_dataset(per_class=4, reps=5, shuffle_seed=shuffle_seed)
    for sid in np.unique(shuffled.sample_ids):  # every sample keeps one label
        assert len(set(shuffled.y_material[shuffled.sample_ids == sid])) == 1
    assert svm_accuracy(shuffled, "material", "Fz", CFG).mean <= CHANCE_AT_MOST


def test_same_seed_same_numbers_other_seed_other_splits(ds):
    a = svm_accuracy(ds, "material", "Fx", SVMCfg(splits=4, seed=3))
    b = svm_accuracy(ds, "material", "Fx", SVMCfg(splits=4, seed=3))
    assert a.accuracies == b.accuracies and a.test_samples == b.test_samples
    np.testing.assert_array_equal(a.confusion, b.confusion)
    c = svm_accuracy(ds, "material", "Fx", SVMCfg(splits=4, seed=4))
    assert c.test_samples != a.test_samples


def test_result_counts_every_test_row_once_per_split(ds):
    r = svm_accuracy(ds, "construction", "all", SVMCfg(splits=3))
    splits = repeated_splits(ds, 3, 0.1, 0, "textile_class")
    assert r.confusion.shape == (2, 2)
    assert r.confusion.sum() == sum(len(t) for _, t in splits)
    for (train, test), names in zip(splits, r.test_samples, strict=True):
        assert set(names) == set(ds.sample_ids[test])
        assert not set(names) & set(ds.sample_ids[train])
    assert r.classes == ("woven", "knitted") and r.train_s > 0
    json.dumps(r.to_dict())


def test_standardisation_comes_from_training_rows_only(ds):
    train, test = repeated_splits(ds, 1, 0.25, 0, "textile_class")[0]
    m = fit_svm(ds, "material", "Fz", train_idx=train)
    fz = ds.X[train][:, :, 2].astype(np.float64)
    np.testing.assert_allclose(m.mean, fz.mean(axis=0))
    np.testing.assert_allclose(m.scale, fz.std(axis=0))
    assert set(m.training_samples) == set(ds.sample_ids[train])
    assert not set(m.training_samples) & set(ds.sample_ids[test])


@pytest.mark.parametrize("target", ["material", "construction"])
def test_one_vs_one_vote_matches_scikit_learn(ds, target):
    from sklearn.svm import SVC

    m = fit_svm(ds, target, ["Fz", "Tx"], SVMCfg(C=0.5))
    F = ds.X[:, :, [2, 3]].astype(np.float64).transpose(0, 2, 1).reshape(len(ds), -1)
    svc = SVC(kernel="linear", C=0.5).fit((F - m.mean) / m.scale, ds.labels(target))
    rng = np.random.default_rng(0)
    X = np.concatenate([ds.X, rng.normal(size=ds.X.shape).astype(np.float32)])
    F = X[:, :, [2, 3]].astype(np.float64).transpose(0, 2, 1).reshape(len(X), -1)
    ref = np.asarray(ds.classes(target))[svc.predict((F - m.mean) / m.scale)]
    np.testing.assert_array_equal(m.predict(X), ref)


def test_signals_on_two_arms_and_errors():
    both = synthetic_dataset("pull", per_class=1, reps=1)
    assert [both.channels[i] for i in resolve_signals(both.channels, "Fz")] == [
        "active.Fz",
        "passive.Fz",
    ]
    assert resolve_signals(both.channels, "passive.Tx") == (9,)
    assert resolve_signals(both.channels, "all") == tuple(range(12))
    assert resolve_signals(both.channels, ["Tz", "Fx"]) == (0, 5, 6, 11)
    with pytest.raises(UnknownNameError, match="Fz"):
        resolve_signals(both.channels, "Gz")
    with pytest.raises(UnknownNameError, match="construction"):
        svm_accuracy(both, "colour", "Fz")


def test_table_layout_and_values(ds):
    t = svm_table(ds, SVMCfg(splits=3))
    assert list(t["rows"]) == list(SIGNAL_ROWS) == ["Fx", "Fy", "Fz", "Tx", "Ty", "Tz", "all"]
    for row in t["rows"].values():
        assert set(row) == {"material", "construction"}
        assert {"mean", "std"} <= set(row["material"])
    assert t["rows"]["Fz"]["material"]["mean"] >= 0.95
    assert t["rows"]["Fx"]["material"]["mean"] <= CHANCE_AT_MOST
    assert t["unit"] == "fraction" and t["dataset"] == "active-pull"
    json.dumps(t)


def test_bad_config_and_single_class_training(ds):
    with pytest.raises(ConfigError):
        SVMCfg(C=0)
    with pytest.raises(UnknownNameError):
        SVMCfg(stratify="colour")
    wool = np.flatnonzero(ds.y_material == 0)
    with pytest.raises(DatasetError, match="one material class"):
        fit_svm(ds, "material", "Fz", train_idx=wool)

"""The Paper D CNN on tiny synthetic data (class evidence planted in active Fz only).

Chance as in test_svm.py: a test side holds 1 wool, 1 polyester, 2 cotton samples (1/3 by
guessing, 1/2 by always answering cotton); "at chance" is a mean of at most 0.65 over 2 splits,
the planted signal gives ≥ 0.9.
"""

import numpy as np
import pytest
import torch
from synthetic_textile import synthetic_dataset

from clothlab.analysis.cnn import CNNCfg, Normaliser, build_cnn, cnn_accuracy, train_cnn
from clothlab.analysis.textile_data import repeated_splits
from clothlab.errors import ConfigError, UnknownNameError

CFG = CNNCfg(epochs=30, batch_size=16, patience=8, splits=2)
KW = {"per_class": 4, "reps": 5}


@pytest.fixture(scope="module")
def ds():
    return synthetic_dataset(**KW)


def test_architecture_is_paper_d():
    net = build_cnn(150, 6, 3)
    convs = [m for m in net if isinstance(m, torch.nn.Conv2d)]
    assert [c.out_channels for c in convs] == [24, 12, 8, 4]
    assert all(c.kernel_size == (5, 1) for c in convs) and convs[0].in_channels == 1
    linears = [m for m in net if isinstance(m, torch.nn.Linear)]
    assert [(m.in_features, m.out_features) for m in linears] == [(4 * 150 * 6, 48), (48, 3)]
    assert sum(isinstance(m, torch.nn.ReLU) for m in net) == 5
    assert net(torch.zeros(7, 1, 150, 6)).shape == (7, 3)
    assert build_cnn(150, 12, 2).fc.in_features == 4 * 150 * 12
    assert build_cnn(150, 6, 3, "valid").fc.in_features == 4 * (150 - 16) * 6


def test_planted_signal_is_learnt(ds):
    r = cnn_accuracy(ds, "material", CFG)
    assert r.mean >= 0.9, r.accuracies
    assert r.classifier == "cnn" and len(r.best_epochs) == 2 and r.confusion.sum() == 2 * 20


def test_labels_shuffled_per_sample_fall_to_chance():
    shuffled = synthetic_dataset(shuffle_seed=1, **KW)
    assert cnn_accuracy(shuffled, "material", CFG).mean <= 0.65


def test_same_seed_same_model_and_torch_state_restored(ds):
    torch.manual_seed(123)
    rng_before, threads = torch.random.get_rng_state(), torch.get_num_threads()
    det = torch.are_deterministic_algorithms_enabled()
    cfg = CNNCfg(epochs=3, batch_size=16)
    a, b = train_cnn(ds, "material", cfg), train_cnn(ds, "material", cfg)
    assert a.history == b.history and a.best_epoch == b.best_epoch
    np.testing.assert_array_equal(a.logits(ds), b.logits(ds))
    c = train_cnn(ds, "material", CNNCfg(epochs=3, batch_size=16, seed=1))
    assert not np.array_equal(a.logits(ds), c.logits(ds))
    assert torch.equal(torch.random.get_rng_state(), rng_before)
    assert (
        torch.get_num_threads() == threads and torch.are_deterministic_algorithms_enabled() == det
    )


def test_validation_comes_from_the_training_split_only(ds):
    train, test = repeated_splits(ds, 1, 0.1, 5, "textile_class")[0]
    t = train_cnn(ds, "construction", CNNCfg(epochs=2, val_fraction=0.3), train)
    fit, val, held = set(t.training_samples), set(t.validation_samples), set(ds.sample_ids[test])
    assert val and fit and not fit & val
    assert fit | val == set(ds.sample_ids[train]) and not (fit | val) & held
    rows = np.isin(ds.sample_ids, sorted(fit))
    np.testing.assert_allclose(t.normaliser.mean, ds.X[rows].mean(axis=(0, 1)), atol=1e-5)
    none = train_cnn(ds, "construction", CNNCfg(epochs=2, val_fraction=0.0), train)
    assert none.validation_samples == () and none.best_epoch == 1
    assert none.history[-1]["val_loss"] is None


def test_early_stopping_keeps_the_best_epoch(ds):
    t = train_cnn(ds, "material", CNNCfg(epochs=40, patience=2, lr=0.05))
    losses = [h["val_loss"] for h in t.history]
    assert t.best_epoch == int(np.argmin(losses))
    assert len(t.history) < 40 and len(t.history) - 1 - t.best_epoch == 2  # stopped early


def test_predictions_are_class_names(ds):
    t = train_cnn(ds, "construction", CNNCfg(epochs=1))
    assert set(t.predict(ds)) <= {"woven", "knitted"} and t.logits(ds.X[:0]).shape == (0, 2)


def test_device_and_config_errors(ds):
    with pytest.raises(ConfigError, match="cpu"):
        CNNCfg(device="gpu")
    if not torch.cuda.is_available():
        with pytest.raises(ConfigError, match="no CUDA"):
            train_cnn(ds, "material", CNNCfg(device="cuda", epochs=1))
    for bad in ({"epochs": 0}, {"lr": 0.0}, {"val_fraction": 1.0}, {"threads": -1}):
        with pytest.raises(ConfigError):
            CNNCfg(**bad)
    with pytest.raises(UnknownNameError, match="same"):
        CNNCfg(padding="full")


def test_normaliser_per_channel():
    X = np.stack([np.full((4, 10), 3.0), np.arange(40.0).reshape(4, 10)], axis=-1)
    n = Normaliser.fit(X)
    assert n.std[0] == 1.0 and n.mean[0] == 3.0  # a constant channel keeps scale 1
    Z = n.apply(X)
    np.testing.assert_allclose(Z[..., 1].mean(), 0.0, atol=1e-6)
    np.testing.assert_allclose(Z[..., 1].std(), 1.0, atol=1e-6)

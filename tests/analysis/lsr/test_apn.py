import numpy as np
import pytest

from clothlab.analysis.lsr.apn import ApnCfg, ApnModel, apn_training_set, train_apn
from clothlab.errors import ConfigError

torch = pytest.importorskip("torch")

FAST = ApnCfg(hidden=(32, 32), dropout=0.05, epochs=80, batch_size=64, lr=3e-3, seed=1)


def planted(n, seed, d=4, k=3):
    rng = np.random.default_rng(seed)
    A = np.random.default_rng(99).normal(size=(2 * d, k))
    b = np.array([10.0, -5.0, 100.0])[:k]
    mu1, mu2 = rng.normal(size=(n, d)), rng.normal(size=(n, d))
    u = np.concatenate([mu1, mu2], axis=1) @ A + b
    logvar = np.full((n, d), np.log(0.02**2))
    return mu1, mu2, u, logvar


def test_training_set_holds_means_then_samples():
    mu1, mu2, u, lv = planted(10, 0)
    x, y = apn_training_set(mu1, mu2, u, lv, lv, n_samples=2, rng=np.random.default_rng(0))
    assert x.shape == (30, 8) and y.shape == (30, 3)
    assert np.array_equal(x[:10], np.concatenate([mu1, mu2], axis=1))
    assert np.array_equal(y[20:], u)
    noise = x[10:] - np.tile(x[:10], (2, 1))
    assert 0 < np.abs(noise).max() < 0.2  # samples differ from the means by ~σ = 0.02
    assert apn_training_set(mu1, mu2, u)[0].shape == (10, 8)  # no log-variances: means only


def test_apn_learns_a_planted_linear_map_and_round_trips(tmp_path):
    mu1, mu2, u, lv = planted(300, 0)
    action = np.ones(300, dtype=int)
    action[:20] = 0
    u_noisy = u.copy()
    u_noisy[:20] = 1e6  # no-action pairs must be ignored
    model = train_apn(mu1, mu2, u_noisy, lv, lv, action=action, cfg=FAST)
    assert model.history[-1] < 0.2 * model.history[0]
    t1, t2, tu, _ = planted(200, 1)
    pred = model.predict(t1, t2)
    r2 = 1 - ((pred - tu) ** 2).sum(0) / ((tu - tu.mean(0)) ** 2).sum(0)
    assert (r2 > 0.95).all(), r2
    assert model.predict(t1[0], t2[0]).shape == (3,)
    back = ApnModel.load(model.save(tmp_path / "apn"))
    assert back.cfg == model.cfg and back.history == model.history
    assert np.array_equal(back.predict(t1, t2), pred)


def test_same_seed_same_weights():
    mu1, mu2, u, lv = planted(64, 0)
    cfg = ApnCfg(hidden=(8,), epochs=3, seed=5)
    a, b = train_apn(mu1, mu2, u, lv, lv, cfg=cfg), train_apn(mu1, mu2, u, lv, lv, cfg=cfg)
    for pa, pb in zip(a.net.parameters(), b.net.parameters(), strict=True):
        assert torch.equal(pa, pb)
    c = train_apn(mu1, mu2, u, lv, lv, cfg=ApnCfg(hidden=(8,), epochs=3, seed=6))
    assert not torch.equal(next(a.net.parameters()), next(c.net.parameters()))


def test_bad_settings_are_refused(tmp_path):
    with pytest.raises(ConfigError, match="dropout"):
        ApnCfg(dropout=1.0)
    with pytest.raises(ConfigError, match="device"):
        ApnCfg(device="tpu")
    with pytest.raises(ConfigError, match="no saved APN"):
        ApnModel.load(tmp_path)

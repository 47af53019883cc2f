import numpy as np
import pytest
import torch

from clothlab.analysis.lsr.losses import (
    RECIPE_PRESETS,
    TRAIN_RECIPES,
    LSRTrainCfg,
    action_loss,
    beta_at,
    kl_loss,
    lr_at,
    mapping_loss,
    ntxent_loss,
    recon_loss,
    update_dm,
)
from clothlab.errors import ConfigError


def test_action_term_on_hand_computed_pairs():
    z1 = torch.tensor([[0.0, 0.0], [1.0, 1.0], [0.0, 0.0]])
    z2 = torch.tensor([[1.0, 0.0], [1.0, 1.5], [3.0, -1.0]])  # L1 distances 1, 0.5, 4
    a = torch.tensor([1, 0, 1])
    # hinge max(0, 2 - 1) = 1; no-action 0.5; hinge max(0, 2 - 4) = 0
    assert float(action_loss(z1, z2, a, dm=2.0)) == pytest.approx(1.5 / 3)
    assert float(action_loss(z1, z2, a, dm=0.0)) == pytest.approx(0.5 / 3)
    # L2 distance of the third pair is sqrt(10) > 2, L_inf of the first is 1
    assert float(action_loss(z1, z2, a, dm=2.0, p=float("inf"))) == pytest.approx(1.5 / 3)


def test_vae_terms_on_hand_computed_tensors():
    x = torch.zeros(2, 3, 2, 2)
    x_hat = torch.full((2, 3, 2, 2), 0.5)
    assert float(recon_loss(x_hat, x)) == pytest.approx(12 * 0.25)
    mu = torch.tensor([[1.0, 2.0], [0.0, 0.0]])
    logvar = torch.tensor([[0.0, 0.0], [np.log(2.0), 0.0]])
    # KL = ½ Σ(mu² + σ² − 1 − log σ²): row 0 → 2.5; row 1 → ½ (2 − 1 − ln 2)
    expected = (2.5 + 0.5 * (1 - np.log(2.0))) / 2
    assert float(kl_loss(mu, logvar)) == pytest.approx(expected, rel=1e-6)


def test_mapping_loss_combines_the_terms():
    cfg = LSRTrainCfg(gamma=100.0)
    x1, x2 = torch.zeros(1, 3, 2, 2), torch.ones(1, 3, 2, 2)
    mu1, mu2, lv = torch.tensor([[0.0, 0.0]]), torch.tensor([[0.5, 0.0]]), torch.zeros(1, 2)
    out1 = (torch.full_like(x1, 0.5), mu1, lv, mu1)
    out2 = (torch.full_like(x2, 0.5), mu2, lv, mu2)
    t = mapping_loss(out1, out2, x1, x2, torch.tensor([1.0]), beta=2.0, dm=1.0, cfg=cfg)
    recon, kl, act = 3.0, 0.5 * (0 + 0.125), 0.5  # hinge 1 − 0.5
    assert float(t["recon"]) == pytest.approx(recon) and float(t["kl"]) == pytest.approx(kl)
    assert float(t["loss"]) == pytest.approx(recon + 2.0 * kl + 100.0 * act)
    base = LSRTrainCfg(use_action_term=False)
    tb = mapping_loss(out1, out2, x1, x2, torch.tensor([1.0]), beta=2.0, dm=1.0, cfg=base)
    assert float(tb["loss"]) == pytest.approx(recon + 2.0 * kl)


def test_paper_weights_scale_with_the_reconstruction_terms_pixel_count():
    from clothlab.analysis.lsr.losses import pixel_scaled_weights

    assert pixel_scaled_weights(256) == (2.0, 100.0)  # Paper B's, at its image size
    assert pixel_scaled_weights(64) == (0.125, 6.25)  # the recon sum is 16x smaller


def test_beta_ramp_scales_with_epochs():
    paper = LSRTrainCfg()
    assert [beta_at(e, paper) for e in (0, 100, 200, 400, 499)] == [0.0, 0.5, 1.0, 2.0, 2.0]
    short = LSRTrainCfg(epochs=10)  # ramp over 8 epochs
    assert beta_at(4, short) == pytest.approx(1.0) and beta_at(8, short) == 2.0
    assert beta_at(0, LSRTrainCfg(beta_ramp_fraction=0.0)) == 2.0


def test_dm_schedule_increments_exactly_when_it_should():
    cfg = LSRTrainCfg()
    act = np.array([0.4, 1.0, 2.0])
    overlap, separated = np.array([0.1, 0.5]), np.array([0.1, 0.3])
    dm, grown = 0.0, []
    for epoch in range(1, 31):
        no = overlap if epoch <= 15 else separated  # the pairs separate after epoch 15
        new = update_dm(dm, epoch, act, no, cfg)
        if new != dm:
            grown.append(epoch)
        dm = new
    assert grown == [5, 10, 15] and dm == pytest.approx(0.3)
    assert update_dm(0.0, 5, act, [], cfg) == 0.0  # no no-action pairs: nothing to compare
    assert update_dm(0.0, 5, act, overlap, LSRTrainCfg(use_action_term=False)) == 0.0
    assert update_dm(0.0, 4, act, overlap, LSRTrainCfg(dm_every=2, dm_step=0.5)) == 0.5


def test_action_term_alone_separates_pairs_of_free_codes():
    # 6 states × 4 observations, each with a free latent code, trained only with the action term
    g = torch.Generator().manual_seed(0)
    z = torch.nn.Parameter(0.01 * torch.randn(24, 4, generator=g))
    state = torch.arange(24) // 4
    pairs = torch.combinations(torch.arange(24))
    a = (state[pairs[:, 0]] != state[pairs[:, 1]]).float()
    cfg, dm = LSRTrainCfg(dm_step=0.1, dm_every=5), 0.0
    opt = torch.optim.Adam([z], lr=0.02)

    def dists():
        d = (z[pairs[:, 0]] - z[pairs[:, 1]]).abs().sum(1).detach().numpy()
        return d[a.numpy() == 1], d[a.numpy() == 0]

    start_act, start_no = dists()
    assert start_no.max() > start_act.min()  # overlapping at the start
    for epoch in range(1, 301):
        for _ in range(5):
            loss = action_loss(z[pairs[:, 0]], z[pairs[:, 1]], a, dm)
            opt.zero_grad()
            loss.backward()
            opt.step()
        dm = update_dm(dm, epoch, *dists(), cfg)
    act, no = dists()
    assert no.max() < act.min() and dm > 0.0
    assert act.min() >= 0.9 * dm


def test_cfg_validation():
    with pytest.raises(ConfigError, match="p must be"):
        LSRTrainCfg(p=3.0)
    with pytest.raises(ConfigError, match="beta_ramp_fraction"):
        LSRTrainCfg(beta_ramp_fraction=1.5)


def _pair_outputs(logvar: float):
    x1, x2 = torch.zeros(4, 3, 2, 2), torch.ones(4, 3, 2, 2)
    mu1, mu2 = torch.zeros(4, 3), torch.full((4, 3), 0.5)  # L1 distance 1.5 between means
    lv = torch.full((4, 3), logvar)
    return (torch.full_like(x1, 0.5), mu1, lv, mu1), (torch.full_like(x2, 0.5), mu2, lv, mu2)


def test_the_action_term_on_samples_sees_the_posterior_spread():
    out1, out2 = _pair_outputs(logvar=np.log(4.0))  # σ = 2 in each of 3 dims
    a = torch.zeros(4)
    x1, x2 = torch.zeros(4, 3, 2, 2), torch.ones(4, 3, 2, 2)
    means = mapping_loss(out1, out2, x1, x2, a, beta=0.0, dm=0.0, cfg=LSRTrainCfg())
    assert torch.allclose(means["dist"], torch.full((4,), 1.5))
    assert float(means["action"]) == pytest.approx(1.5)
    torch.manual_seed(0)
    cfg = LSRTrainCfg(action_latent="sample")
    d = torch.cat([mapping_loss(out1, out2, x1, x2, a, beta=0.0, dm=0.0, cfg=cfg)["dist"]
                   for _ in range(500)])  # fmt: skip
    # z1 − z2 per dim ~ N(0.5, 8): E|·| ≈ 2.29, three dims → ≈ 6.9, far above the means' 1.5
    assert float(d.mean()) == pytest.approx(6.9, rel=0.05)
    # with no spread the samples are the means
    out1, out2 = _pair_outputs(logvar=-40.0)
    t = mapping_loss(out1, out2, x1, x2, a, beta=0.0, dm=0.0, cfg=cfg)
    assert torch.allclose(t["dist"], torch.full((4,), 1.5))


def test_recon_weight_scales_only_the_squared_error_in_the_loss():
    out1, out2 = _pair_outputs(logvar=0.0)
    x1, x2, a = torch.zeros(4, 3, 2, 2), torch.ones(4, 3, 2, 2), torch.ones(4)
    full = mapping_loss(out1, out2, x1, x2, a, beta=1.0, dm=2.0, cfg=LSRTrainCfg())
    half = mapping_loss(out1, out2, x1, x2, a, beta=1.0, dm=2.0,
                        cfg=LSRTrainCfg(recon_weight=0.5))  # fmt: skip
    assert float(full["recon"]) == float(half["recon"]) == pytest.approx(3.0)
    assert float(full["loss"] - half["loss"]) == pytest.approx(0.5 * 3.0)


def test_lr_steps_switch_the_rate_at_their_epochs():
    cfg = LSRTrainCfg(lr_steps=((20, 1e-4), (300, 1e-5)))
    assert [lr_at(e, cfg) for e in (0, 19, 20, 299, 300, 499)] == [
        1e-3, 1e-3, 1e-4, 1e-4, 1e-5, 1e-5
    ]  # fmt: skip
    assert lr_at(400, LSRTrainCfg()) == 1e-3
    assert LSRTrainCfg(lr_steps=[[20, 1e-4]]).lr_steps == ((20, 1e-4),)  # from JSON lists
    for bad in (((300, 1e-5), (20, 1e-4)), ((-1, 1e-4),), ((5, 0.0),), ((20.5, 1e-4),)):
        with pytest.raises(ConfigError, match="lr_steps"):
            LSRTrainCfg(lr_steps=bad)
    with pytest.raises(ConfigError, match="action_latent"):
        LSRTrainCfg(action_latent="median")
    with pytest.raises(ConfigError, match="recon_weight"):
        LSRTrainCfg(recon_weight=0.0)


@pytest.mark.parametrize("name", sorted(TRAIN_RECIPES))
def test_every_recipe_makes_a_valid_config_with_a_known_preset(name):
    from clothlab.analysis.lsr.models import PRESETS

    cfg = LSRTrainCfg(**TRAIN_RECIPES[name])
    assert RECIPE_PRESETS[name] in PRESETS
    if name == "authors":
        assert (cfg.recon_weight, cfg.action_latent) == (0.5, "sample")
        assert lr_at(20, cfg) == 1e-4 and lr_at(300, cfg) == 1e-5
    else:
        assert cfg == LSRTrainCfg()


def test_ntxent_on_hand_computed_codes():
    g = torch.Generator().manual_seed(1)
    z1, z2 = torch.randn(3, 4, generator=g), torch.randn(3, 4, generator=g)
    z = np.concatenate([z1.numpy(), z2.numpy()])
    z /= np.linalg.norm(z, axis=1, keepdims=True)
    s = z @ z.T / 0.5
    want = 0.0
    for i in range(6):
        j = (i + 3) % 6  # the partner
        others = [k for k in range(6) if k != i]
        want -= s[i, j] - np.log(np.exp(s[i, others]).sum())
    assert ntxent_loss(z1, z2, 0.5).item() == pytest.approx(want / 6, rel=1e-5)
    assert ntxent_loss(z1[:0], z2[:0], 0.5).item() == 0.0  # no similar pair in the batch
    # codes that point where their partner points and away from the others cost little
    e = torch.eye(4)[:3]
    assert ntxent_loss(e, e, 0.1).item() < 0.01 < ntxent_loss(e, e[[1, 2, 0]], 0.1).item()


def test_ntxent_alone_gathers_each_state_and_keeps_the_states_apart():
    # 6 states × 4 observations with free codes; only similar pairs (same state) are seen
    g = torch.Generator().manual_seed(0)
    z = torch.nn.Parameter(0.01 * torch.randn(24, 4, generator=g))
    state = torch.arange(24) // 4
    pairs = torch.combinations(torch.arange(24))
    similar = pairs[state[pairs[:, 0]] == state[pairs[:, 1]]]
    opt = torch.optim.Adam([z], lr=0.02)
    for _ in range(300):
        loss = ntxent_loss(z[similar[:, 0]], z[similar[:, 1]], 0.5)
        opt.zero_grad()
        loss.backward()
        opt.step()
    u = torch.nn.functional.normalize(z.detach(), dim=1)
    d = torch.cdist(u, u, p=1)
    same = state[:, None] == state[None, :]
    assert d[same].max() < d[~same].min()  # every state apart from every other one


def test_the_ntxent_objective_is_for_siamese_models_and_a_positive_temperature():
    from clothlab.analysis.lsr.models import VAECfg

    with pytest.raises(ConfigError, match="encoder alone"):
        LSRTrainCfg(objective="ntxent")  # the default model is a VAE
    with pytest.raises(ConfigError, match="temperature"):
        LSRTrainCfg(model=VAECfg(kind="siamese"), objective="ntxent", temperature=0.0)
    with pytest.raises(ConfigError, match="objective must be one of"):
        LSRTrainCfg(objective="triplet")


def test_mapping_loss_with_ntxent_uses_only_the_similar_pairs():
    from clothlab.analysis.lsr.models import VAECfg

    cfg = LSRTrainCfg(model=VAECfg(kind="siamese"), objective="ntxent")
    g = torch.Generator().manual_seed(2)
    mu1, mu2 = torch.randn(5, 3, generator=g), torch.randn(5, 3, generator=g)
    a = torch.tensor([0, 1, 0, 1, 0])
    x = torch.zeros(5, 3, 2, 2)
    out = mapping_loss((None, mu1, None, mu1), (None, mu2, None, mu2), x, x, a, beta=1.0,
                       dm=7.0, cfg=cfg)  # fmt: skip
    keep = a == 0
    want = ntxent_loss(mu1[keep], mu2[keep], cfg.temperature).item()
    assert out["loss"].item() == pytest.approx(want)
    assert out["recon"].item() == 0.0 and out["kl"].item() == 0.0
    assert out["dist"].shape == (5,)  # reported for every pair, between unit-length codes
    assert out["dist"].max().item() <= 2 * np.sqrt(3) + 1e-6

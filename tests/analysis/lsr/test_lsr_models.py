import pytest
import torch

from clothlab.analysis.lsr.models import PRESETS, VAECfg, build_mapping_model, parameter_count
from clothlab.errors import ConfigError

TINY = dict(image_size=32, width=4, n_stages=3, max_channels=16, latent_dim=5)


@pytest.mark.parametrize("kind", ["vae", "ae", "siamese"])
def test_shapes_of_each_kind(kind):
    torch.manual_seed(0)
    model = build_mapping_model(VAECfg(kind=kind, **TINY))
    x = torch.rand(3, 3, 32, 32)
    x_hat, mu, logvar, z = model(x)
    assert tuple(mu.shape) == (3, 5) and tuple(z.shape) == (3, 5)
    assert (logvar is None) == (kind != "vae")
    if kind == "siamese":
        assert x_hat is None
        with pytest.raises(ConfigError, match="no decoder"):
            model.decode(mu)
    else:
        assert tuple(x_hat.shape) == (3, 3, 32, 32) and 0 <= float(x_hat.detach().min()) <= 1
        assert tuple(model.decode(torch.zeros(2, 5)).shape) == (2, 3, 32, 32)


def test_vae_samples_in_training_and_uses_the_mean_in_eval():
    torch.manual_seed(0)
    model = build_mapping_model(VAECfg(**TINY))
    x = torch.rand(2, 3, 32, 32)
    _, mu, _, z = model(x)
    assert not torch.allclose(mu, z)
    model.eval()
    _, mu, _, z = model(x)
    assert torch.equal(mu, z)


def test_depth_and_width_change_the_size():
    small = parameter_count(build_mapping_model(VAECfg(**TINY)))
    deeper = parameter_count(build_mapping_model(VAECfg(**{**TINY, "blocks_per_stage": 2})))
    wider = parameter_count(build_mapping_model(VAECfg(**{**TINY, "width": 8})))
    assert small < deeper and small < wider
    assert PRESETS["cpu"].image_size == 256 and PRESETS["cpu"].latent_dim == 12
    assert VAECfg.preset("paper", latent_dim=16).latent_dim == 16
    assert VAECfg.preset("paper").blocks_per_stage == 2


def test_bad_configs_are_refused():
    with pytest.raises(ConfigError, match="multiple of 2"):
        VAECfg(image_size=48, n_stages=5)
    with pytest.raises(ConfigError, match="mapping model kind"):
        VAECfg(kind="gan")
    with pytest.raises(ConfigError, match="preset"):
        VAECfg.preset("huge")


@pytest.mark.parametrize("kind", ["vae", "ae", "siamese"])
def test_the_authors_tiny_network_keeps_the_shapes_at_128_and_256_px(kind):
    torch.manual_seed(0)
    for side, flat in ((128, 128), (256, 512)):
        model = build_mapping_model(VAECfg.preset("authors", image_size=side, kind=kind))
        x = torch.rand(2, 3, side, side)
        x_hat, mu, logvar, _ = model(x)
        assert tuple(mu.shape) == (2, 12) and (logvar is None) == (kind != "vae")
        assert model.encoder[-1].in_features == flat  # 128 channels × (side / 128)²
        if kind != "siamese":
            assert tuple(x_hat.shape) == (2, 3, side, side)
            assert float(x_hat.detach().min()) >= 0 and float(x_hat.detach().max()) <= 1


def test_the_tiny_network_has_dropout_and_its_first_layers_start_narrow():
    torch.manual_seed(0)
    model = build_mapping_model(VAECfg.preset("authors", image_size=128))
    assert any(isinstance(m, torch.nn.Dropout) and m.p == 0.3 for m in model.modules())
    x = torch.rand(2, 3, 128, 128)
    model.train()
    assert not torch.equal(model.encode(x)[0], model.encode(x)[0])  # dropout draws differ
    model.eval()
    assert torch.equal(model.encode(x)[0], model.encode(x)[0])
    for layer in (model.encoder[0], model.encoder[-1], model.fc):
        assert float(layer.weight.detach().std()) == pytest.approx(0.02, rel=0.15)
        assert float(layer.bias.detach().abs().max()) == 0.0
    n = parameter_count(build_mapping_model(PRESETS["authors"]))
    assert 1.7e6 < n < 2.0e6  # the docstring's ≈ 1.9 M at 256 px


def test_the_tiny_network_refuses_sides_it_cannot_halve_seven_times():
    with pytest.raises(ConfigError, match="multiple of 128"):
        VAECfg(arch="tiny", image_size=64)
    with pytest.raises(ConfigError, match="architecture"):
        VAECfg(arch="vgg")


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_every_preset_builds_encodes_and_decodes(name):
    model = build_mapping_model(VAECfg.preset(name, image_size=128)).eval()
    with torch.no_grad():
        mu, _ = model.encode(torch.rand(1, 3, 128, 128))
        if model.cfg.kind == "siamese":  # the shallow preset: an encoder alone
            with pytest.raises(ConfigError, match="no decoder"):
                model.decode(mu)
        else:
            assert tuple(model.decode(mu).shape) == (1, 3, 128, 128)
    assert tuple(mu.shape) == (1, 12)


@pytest.mark.parametrize("side", [32, 64, 256])
def test_paper_e_shallow_encoder_gives_non_negative_codes_at_any_side(side):
    model = build_mapping_model(VAECfg.preset("shallow", image_size=side)).eval()
    assert model.decoder is None
    with torch.no_grad():
        mu, logvar = model.encode(torch.rand(2, 3, side, side))
    assert tuple(mu.shape) == (2, 12) and logvar is None and (mu >= 0).all()  # FC with ReLU
    if side == 256:
        assert 0.2e6 < parameter_count(model) < 0.3e6


def test_the_shallow_encoder_is_refused_for_a_vae_and_tiny_images():
    with pytest.raises(ConfigError, match="no decoder"):
        VAECfg(kind="vae", arch="shallow")
    with pytest.raises(ConfigError, match=">= 32 px"):
        VAECfg(kind="siamese", arch="shallow", image_size=16)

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

import json
from dataclasses import replace

import numpy as np
import pytest
import torch

import clothlab.analysis.lsr.train as train_mod
from clothlab.analysis.lsr.data import load_pair_dataset
from clothlab.analysis.lsr.losses import LSRTrainCfg
from clothlab.analysis.lsr.models import VAECfg
from clothlab.analysis.lsr.stacking_pairs import StackPairsCfg, write_stacking_dataset
from clothlab.analysis.lsr.stacking_render import StackRenderCfg
from clothlab.analysis.lsr.train import decode, encode, load_run, train_mapping
from clothlab.errors import ConfigError

MODEL = VAECfg(image_size=32, width=4, n_stages=3, max_channels=16)


@pytest.fixture(scope="module")
def data_dir(tmp_path_factory):
    cfg = StackPairsCfg(n_pairs=16, seed=2, render=StackRenderCfg(image_size=32))
    return write_stacking_dataset(tmp_path_factory.mktemp("lsr") / "ns", cfg)


def _cfg(**kw):
    return LSRTrainCfg(
        model=MODEL, **{"epochs": 3, "batch_size": 8, "dm_every": 1, "checkpoint_every": 1, **kw}
    )


def test_tiny_run_writes_its_files_and_encodes(data_dir, tmp_path):
    run = train_mapping(data_dir, _cfg(), tmp_path / "run", progress=False)
    assert {p.name for p in (tmp_path / "run").iterdir()} == {"model.json", "last.pt", "model.pt"}
    info = json.loads((tmp_path / "run" / "model.json").read_text())
    assert info["finished"] and info["epochs_done"] == 3 and len(info["dm_history"]) == 3
    assert info["data"]["task"] == "stacking-normal" and info["cfg"]["model"]["width"] == 4
    assert all(np.isfinite(h["loss"]) for h in info["history"])
    assert info["history"][0]["beta"] == 0.0 and info["history"][1]["beta"] > 0
    images = load_pair_dataset(data_dir).images[:5]
    mu, logvar = encode(run, images)
    assert mu.shape == (5, 12) and logvar.shape == (5, 12)
    out = decode(run, mu)
    assert out.shape == (5, 32, 32, 3) and out.dtype == np.uint8
    again = load_run(tmp_path / "run")
    assert np.allclose(encode(again, images)[0], mu, atol=1e-5)
    assert np.allclose(encode(run, images.astype(np.float32) / 255)[0], mu, atol=1e-5)


def test_resume_after_interruption_matches_an_uninterrupted_run(data_dir, tmp_path, monkeypatch):
    cfg = _cfg(epochs=4)
    full = train_mapping(data_dir, cfg, tmp_path / "full", progress=False)
    calls, real = [], train_mod._epoch

    def flaky(*args, **kwargs):
        calls.append(1)
        if len(calls) == 3:
            raise KeyboardInterrupt
        return real(*args, **kwargs)

    monkeypatch.setattr(train_mod, "_epoch", flaky)
    with pytest.raises(KeyboardInterrupt):
        train_mapping(data_dir, cfg, tmp_path / "cut", progress=False)
    monkeypatch.setattr(train_mod, "_epoch", real)
    assert json.loads((tmp_path / "cut" / "model.json").read_text())["epochs_done"] == 2
    resumed = train_mapping(data_dir, cfg, tmp_path / "cut", progress=False)
    want, got = full.model.state_dict(), resumed.model.state_dict()
    assert want.keys() == got.keys()
    assert all(torch.allclose(want[k].float(), got[k].float(), atol=1e-6) for k in want)
    losses = [[h["loss"] for h in r.info["history"]] for r in (full, resumed)]
    assert np.allclose(*losses) and resumed.info["dm_history"] == full.info["dm_history"]
    with pytest.raises(ConfigError, match="another config"):
        train_mapping(data_dir, _cfg(epochs=5), tmp_path / "cut", progress=False)


def test_clear_errors(data_dir, tmp_path):
    with pytest.raises(ConfigError, match="model expects"):
        train_mapping(data_dir, LSRTrainCfg(epochs=1), tmp_path / "r", progress=False)
    if not torch.cuda.is_available():
        with pytest.raises(ConfigError, match="no CUDA"):
            train_mapping(data_dir, _cfg(device="cuda"), tmp_path / "r", progress=False)


def test_a_run_whose_losses_become_nan_stops_with_a_clear_error(data_dir, tmp_path, monkeypatch):
    """Measured on the GPU: a paper-preset run's KL reached 7e33 in its first epoch and its
    losses stayed NaN for 400 more epochs; a run must stop at the first non-finite epoch."""
    from clothlab.analysis.lsr.train import TrainingDivergedError

    calls, real = [], train_mod._epoch

    def diverging(*args, **kwargs):
        row = real(*args, **kwargs)
        calls.append(1)
        if len(calls) == 2:
            row = row | {"loss": float("nan"), "kl": float("inf")}
        return row

    monkeypatch.setattr(train_mod, "_epoch", diverging)
    with pytest.raises(TrainingDivergedError, match=r"diverged in epoch 2.*learning rate"):
        train_mapping(data_dir, _cfg(epochs=4), tmp_path / "run", progress=False)
    assert len(calls) == 2  # stopped there
    info = json.loads((tmp_path / "run" / "model.json").read_text())
    assert not info["finished"] and info["epochs_done"] == 2
    assert not (tmp_path / "run" / "model.pt").exists()


def test_bf16_forward_pass_trains_like_fp32_and_is_part_of_the_run(data_dir, tmp_path):
    fp32 = train_mapping(data_dir, _cfg(epochs=1), tmp_path / "fp32", progress=False)
    bf16 = train_mapping(
        data_dir, _cfg(epochs=1, precision="bf16"), tmp_path / "bf16", progress=False
    )
    a, b = fp32.info["history"][0], bf16.info["history"][0]
    # same weights and batches; bfloat16 keeps 8 bits of mantissa, so the losses differ by a
    # fraction of a percent, not by orders
    assert a["recon"] != b["recon"] and b["recon"] == pytest.approx(a["recon"], rel=0.02)
    assert bf16.info["cfg"]["precision"] == "bf16"
    assert all(
        v.dtype == torch.float32 for v in bf16.model.state_dict().values() if v.is_floating_point()
    )
    with pytest.raises(ConfigError, match="another config"):
        train_mapping(data_dir, _cfg(epochs=1), tmp_path / "bf16", progress=False)
    with pytest.raises(ConfigError, match="precision"):
        _cfg(precision="fp16")


def test_a_checkpoint_from_before_the_precision_field_resumes(data_dir, tmp_path):
    cfg = _cfg(epochs=2)
    train_mapping(data_dir, _cfg(epochs=1, checkpoint_every=1), tmp_path / "old", progress=False)
    path = tmp_path / "old" / "last.pt"
    ck = torch.load(path, weights_only=True)
    del ck["cfg"]["precision"]
    ck["cfg"]["epochs"] = 2  # the same run, asked for one more epoch
    torch.save(ck, path)
    run = train_mapping(data_dir, cfg, tmp_path / "old", progress=False)
    assert run.info["epochs_done"] == 2 and len(run.info["history"]) == 2


def test_the_authors_recipe_trains_records_its_rates_and_resumes(tmp_path):
    from clothlab.analysis.lsr.losses import TRAIN_RECIPES

    data = write_stacking_dataset(
        tmp_path / "d", StackPairsCfg(n_pairs=8, seed=3, render=StackRenderCfg(image_size=128))
    )
    recipe = {**TRAIN_RECIPES["authors"], "lr_steps": ((1, 1e-4), (2, 1e-5))}
    cfg = LSRTrainCfg(
        model=VAECfg.preset("authors", image_size=128), epochs=3, batch_size=4, dm_every=1,
        checkpoint_every=1, **recipe,
    )  # fmt: skip
    run = train_mapping(data, cfg, tmp_path / "run", progress=False)
    hist = run.info["history"]
    assert [h["lr"] for h in hist] == [1e-3, 1e-4, 1e-5]
    assert run.info["cfg"]["action_latent"] == "sample"
    assert run.info["cfg"]["model"]["arch"] == "tiny"
    assert all(np.isfinite(h["loss"]) and h["min_action"] > 0 for h in hist)
    again = train_mapping(data, cfg, tmp_path / "run", progress=False)  # finished: resumes, no-op
    assert again.info["epochs_done"] == 3
    with pytest.raises(ConfigError, match="another config"):
        train_mapping(data, replace(cfg, action_latent="mean"), tmp_path / "run", progress=False)


def test_a_ce_siamese_run_trains_on_similar_pairs_and_encodes_unit_codes(data_dir, tmp_path):
    model = VAECfg.preset("shallow", image_size=32)
    cfg = LSRTrainCfg(model=model, objective="ntxent", epochs=2, batch_size=4, checkpoint_every=1)
    run = train_mapping(data_dir, cfg, tmp_path / "run", progress=False)
    hist = run.info["history"]
    assert all(np.isfinite(h["loss"]) and h["loss"] > 0 for h in hist)
    assert all(h["min_action"] is None and h["max_no_action"] >= 0 for h in hist)  # no action pair
    assert all(h["dm"] == 0.0 for h in hist)  # d_m plays no part
    mu, logvar = encode(load_run(tmp_path / "run"), load_pair_dataset(data_dir).images[:6])
    assert logvar is None and np.allclose(np.linalg.norm(mu, axis=1), 1.0, atol=1e-5)


def test_a_ce_siamese_run_on_data_without_no_action_pairs_is_refused(tmp_path):
    cfg = StackPairsCfg(n_pairs=6, no_action_fraction=0.0, seed=2,
                        render=StackRenderCfg(image_size=32))  # fmt: skip
    data = write_stacking_dataset(tmp_path / "d", cfg)
    train = LSRTrainCfg(model=VAECfg.preset("shallow", image_size=32), objective="ntxent",
                        epochs=1)  # fmt: skip
    with pytest.raises(ConfigError, match="no no-action pairs"):
        train_mapping(data, train, tmp_path / "run", progress=False)
    assert not (tmp_path / "run").exists()  # nothing written

"""Training of an LSR mapping model on a pair-dataset folder, and using the trained run.

``train_mapping`` writes into its run folder::

    <out>/model.json   format, resolved config, dataset (task, counts, manifest sha256), epochs
                       done, d_m history (one value per epoch, after that epoch's update), the
                       per-epoch losses and pair-distance extremes, parameter count, seconds
    <out>/last.pt      checkpoint: weights, optimiser, torch RNG state, epoch, d_m, history
    <out>/model.pt     final weights (state dict) once all epochs are done

Each epoch visits the tuples in a random order (a generator seeded with ``seed`` and the epoch
number) and both images of a batch go through the network together. The latent distances that
drive the d_m schedule are the ones the action term used, batch by batch during the epoch
(posterior means, or samples with ``action_latent="sample"``).
An interrupted run resumes from ``last.pt`` when called again with the same config and data;
the checkpoint holds the RNG state, so a resumed run repeats an uninterrupted one on CPU.
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from clothlab.analysis.lsr.data import images_to_tensor, load_pair_dataset
from clothlab.analysis.lsr.losses import (
    LSRTrainCfg,
    beta_at,
    lr_at,
    mapping_loss,
    update_dm,
)
from clothlab.analysis.lsr.models import VAECfg, build_mapping_model, parameter_count
from clothlab.analysis.torch_threads import torch_threads
from clothlab.errors import ClothlabError, ConfigError

__all__ = [
    "RUN_FORMAT",
    "MappingRun",
    "TrainingDivergedError",
    "decode",
    "encode",
    "load_run",
    "train_mapping",
]

RUN_FORMAT = "clothlab-lsr-mapping"
"""Value of ``model.json``'s ``format`` field."""


class TrainingDivergedError(ClothlabError, RuntimeError):
    """The losses became NaN or infinite: the run stops (its model.json shows where)."""


@dataclass(frozen=True, eq=False)
class MappingRun:
    """A trained mapping model (in eval mode on its device) and its record."""

    out_dir: Path
    """The run folder."""
    cfg: LSRTrainCfg
    """The training config."""
    model: Any
    """The ``torch.nn.Module``."""
    info: dict[str, Any]
    """The content of ``model.json``."""


def _device(name: str) -> Any:
    import torch

    if name.startswith("cuda") and not torch.cuda.is_available():
        raise ConfigError(
            f"device {name!r} was asked for, but this torch ({torch.__version__}) "
            "sees no CUDA device; use device='cpu'"
        )
    if not (name == "cpu" or name.startswith("cuda")):
        raise ConfigError(f"device must be 'cpu' or 'cuda[:k]', got {name!r}")
    return torch.device(name)


def _cfg_from_json(d: dict[str, Any]) -> LSRTrainCfg:
    return LSRTrainCfg(**{**d, "model": VAECfg(**d["model"])})


def _normalised(cfg_json: dict[str, Any]) -> dict[str, Any]:
    """A stored config as JSON with the fields it lacks (added since) at their defaults."""
    return json.loads(json.dumps(asdict(_cfg_from_json(cfg_json))))


def _save(obj: Any, path: Path) -> None:
    import torch

    from clothlab.platform.atomic import atomic_path

    with atomic_path(path) as tmp:
        torch.save(obj, tmp)


def _epoch(model, opt, data, x_all, cfg, epoch, dm, device) -> dict[str, float]:
    """One pass over the tuples; returns the mean losses and the distance extremes.

    The losses and distances stay on the device until the epoch ends (one synchronisation an
    epoch, not five a batch); they are summed in float64, as the Python floats were before.
    """
    import torch

    idx, flags = data.index_pairs, data.a
    order = np.random.default_rng([cfg.seed, epoch]).permutation(len(idx))
    if cfg.objective == "ntxent":  # batches of similar pairs only (Paper E's CE-Siamese)
        order = order[flags[order] == 0]
    beta, dists = beta_at(epoch, cfg), []
    for group in opt.param_groups:
        group["lr"] = lr_at(epoch, cfg)
    sums = {k: torch.zeros((), dtype=torch.float64, device=device)
            for k in ("loss", "recon", "kl", "action")}  # fmt: skip
    model.train()
    for start in range(0, len(order), cfg.batch_size):
        b = order[start : start + cfg.batch_size]
        x1, x2 = (
            x_all[torch.as_tensor(idx[b, j], device=x_all.device)].to(device).float().div_(255.0)
            for j in (0, 1)
        )
        a = torch.as_tensor(flags[b], dtype=torch.float32, device=device)
        with _forward_precision(cfg.precision, device):
            out = model(_memory_format(cfg.precision, device, torch.cat([x1, x2])))
        out = tuple(None if t is None else t.float() for t in out)
        n = len(b)
        halves = [
            tuple(None if t is None else t[s] for t in out) for s in (slice(0, n), slice(n, 2 * n))
        ]
        terms = mapping_loss(halves[0], halves[1], x1, x2, a, beta=beta, dm=dm, cfg=cfg)
        opt.zero_grad(set_to_none=True)
        terms["loss"].backward()
        opt.step()
        for k in sums:
            sums[k] += terms[k].detach().double() * n
        dists.append(terms["dist"])
    d = torch.cat(dists).cpu().numpy()
    act, no = d[flags[order] == 1], d[flags[order] == 0]
    row = {k: float(v) / len(order) for k, v in sums.items()}
    row.update(
        epoch=epoch + 1,
        beta=beta,
        lr=lr_at(epoch, cfg),
        min_action=float(act.min()) if act.size else None,
        max_no_action=float(no.max()) if no.size else None,
    )
    row["dm"] = update_dm(dm, epoch + 1, act, no, cfg)
    return row


def _forward_precision(precision: str, device):
    """The forward pass's autocast context: bfloat16 for ``bf16``, none for ``fp32``.

    bfloat16 keeps float32's exponent range, so no loss scaling is needed; the outputs are cast
    back to float32 before the loss, and the weights and the optimiser stay float32.
    """
    import torch

    if precision == "fp32":
        return contextlib.nullcontext()
    return torch.autocast(device_type=device.type, dtype=torch.bfloat16)


def _channels_last(precision: str, device) -> bool:
    """Whether tensors go in channels-last order: a ``bf16`` run on CUDA (cuDNN's fast layout)."""
    return precision == "bf16" and device.type == "cuda"


def _memory_format(precision: str, device, x):
    """``x`` in channels-last order where :func:`_channels_last` says so, else ``x``."""
    import torch

    if not _channels_last(precision, device):
        return x
    return x.contiguous(memory_format=torch.channels_last)


@contextlib.contextmanager
def _cudnn_autotune(device):
    """Let cuDNN pick the fastest convolution algorithms for the run's shapes (CUDA only).

    The choice is timed on the card, so CUDA runs are not bitwise repeatable with it; CPU runs
    are unaffected and stay so.
    """
    import torch

    before = torch.backends.cudnn.benchmark
    torch.backends.cudnn.benchmark = before or device.type == "cuda"
    try:
        yield
    finally:
        torch.backends.cudnn.benchmark = before


def _images_on(device, images: np.ndarray):
    """The dataset's uint8 images ``(n, 3, S, S)`` as a tensor, on a CUDA device if they fit.

    On CUDA the whole set is moved once (a batch is then gathered on the card) when it takes
    under a quarter of the free memory; else it stays in pinned host memory. Measured on an
    H200 at 256 px (2500 tuples, cpu preset): about 6.5 s an epoch with the images on the host
    and five synchronisations a batch, 5.6 s with the images on the card and one an epoch, 5.2 s
    with cuDNN autotuning too (``benchmarks/results/lsr-gpu-256/README.md``).
    """
    import torch

    x = torch.from_numpy(np.ascontiguousarray(images.transpose(0, 3, 1, 2)))  # uint8
    if device.type != "cuda":
        return x
    free, _ = torch.cuda.mem_get_info(device)
    return x.to(device) if x.numel() < free // 4 else x.pin_memory()


def train_mapping(
    data_dir: str | os.PathLike[str],
    cfg: LSRTrainCfg,
    out_dir: str | os.PathLike[str],
    *,
    resume: bool = True,
    progress: bool = True,
) -> MappingRun:
    """Train a mapping model on the tuples in ``data_dir``; write the run into ``out_dir``.

    Args:
        data_dir: A folder written by :func:`clothlab.analysis.lsr.data.write_pair_dataset`.
        cfg: Training settings (image size of ``cfg.model`` must match the data).
        out_dir: Run folder (created).
        resume: Continue from ``out_dir/last.pt`` if it holds a run of the same config and data;
            with ``False`` an existing run there is restarted from scratch.
        progress: Show a tqdm bar over the epochs.

    Returns:
        The trained run (model in eval mode).

    Raises:
        ConfigError: CUDA requested but absent, image size mismatch, or ``out_dir`` holds a
            different run.
    """
    import torch
    from tqdm.auto import tqdm

    from clothlab import __version__
    from clothlab.platform.atomic import write_json_atomic

    device = _device(cfg.device)
    data = load_pair_dataset(data_dir)
    if data.images.shape[1:] != (cfg.model.image_size,) * 2 + (3,):
        raise ConfigError(
            f"the data hold {data.images.shape[1:]} images but the model expects "
            f"{cfg.model.image_size} px; set LSRTrainCfg.model.image_size"
        )
    if cfg.objective == "ntxent" and not (np.asarray(data.a) == 0).any():
        raise ConfigError(
            f"{data_dir} has no no-action pairs, the only ones the ntxent objective trains on; "
            "make the dataset with a --no-action-fraction above 0 or use the pairwise objective"
        )
    out = Path(out_dir)
    cfg_json = json.loads(json.dumps(asdict(cfg)))
    data_id = hashlib.sha256(
        json.dumps(data.manifest["sha256"], sort_keys=True).encode()
    ).hexdigest()
    ckpt_path = out / "last.pt"
    with (
        torch.random.fork_rng(devices=[]),
        torch_threads(cfg.threads),
        _cudnn_autotune(device),
    ):
        torch.manual_seed(cfg.seed)
        model = build_mapping_model(cfg.model).to(device)
        if _channels_last(cfg.precision, device):
            model = model.to(memory_format=torch.channels_last)
        opt = torch.optim.Adam(model.parameters(), lr=cfg.lr)
        start, dm, history, seconds = 0, cfg.dm_start, [], 0.0
        if resume and ckpt_path.is_file():
            ck = torch.load(ckpt_path, map_location=device, weights_only=True)
            # a checkpoint written before a config field existed holds that field's default
            if _normalised(ck["cfg"]) != cfg_json or ck["data_id"] != data_id:
                raise ConfigError(
                    f"{out} holds a run of another config or dataset; choose "
                    "another out_dir or pass resume=False"
                )
            model.load_state_dict(ck["model"])
            opt.load_state_dict(ck["opt"])
            # the CPU generator's state: map_location moved it to the device with the rest
            # (resuming a CUDA run failed: "RNG state must be a torch.ByteTensor")
            torch.set_rng_state(ck["rng"].cpu())
            start, dm, history, seconds = ck["epoch"], ck["dm"], ck["history"], ck["seconds"]
        x_all = _images_on(device, data.images)

        def record(done: bool) -> dict[str, Any]:
            info = {
                "format": RUN_FORMAT,
                "clothlab_version": __version__,
                "cfg": cfg_json,
                "data": {
                    "dir": str(Path(data_dir)),
                    "task": data.manifest.get("task"),
                    "n_pairs": len(data),
                    "id": data_id,
                },
                "parameters": parameter_count(model),
                "epochs_done": len(history),
                "finished": done,
                "dm": dm,
                "dm_history": [h["dm"] for h in history],
                "history": history,
                "seconds": seconds,
            }
            write_json_atomic(out / "model.json", info)
            return info

        bar = tqdm(range(start, cfg.epochs), disable=not progress, desc="LSR mapping", unit="ep")
        for epoch in bar:
            t0 = time.perf_counter()
            row = _epoch(model, opt, data, x_all, cfg, epoch, dm, device)
            seconds += time.perf_counter() - t0
            if not all(np.isfinite(row[k]) for k in ("loss", "recon", "kl", "action")):
                history.append(row)
                record(done=False)  # model.json shows the losses up to the failure
                raise TrainingDivergedError(
                    f"LSR training diverged in epoch {epoch + 1} (loss {row['loss']:.3g}, KL "
                    f"{row['kl']:.3g}); {out / 'model.json'} has the losses, {ckpt_path.name} "
                    f"the last checkpoint before it. Lower the learning rate (now {cfg.lr:g}) or "
                    "use the smaller model preset"
                )
            dm = row["dm"]
            history.append(row)
            bar.set_postfix(loss=f"{row['loss']:.3g}", dm=f"{dm:.2f}")
            if (epoch + 1) % cfg.checkpoint_every == 0 or epoch + 1 == cfg.epochs:
                _save(
                    {
                        "cfg": cfg_json,
                        "data_id": data_id,
                        "model": model.state_dict(),
                        "opt": opt.state_dict(),
                        "rng": torch.get_rng_state(),
                        "epoch": epoch + 1,
                        "dm": dm,
                        "history": history,
                        "seconds": seconds,
                    },
                    ckpt_path,
                )
                record(done=False)
        _save(model.state_dict(), out / "model.pt")
        info = record(done=True)
    model.eval()
    return MappingRun(out, cfg, model, info)


def load_run(out_dir: str | os.PathLike[str], device: str | None = None) -> MappingRun:
    """Load a finished run folder (``model.json`` + ``model.pt``) onto ``device``."""
    import torch

    out = Path(out_dir)
    try:
        info = json.loads((out / "model.json").read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as exc:
        raise ConfigError(f"{out} has no readable model.json ({exc}); train it first") from exc
    if info.get("format") != RUN_FORMAT or not (out / "model.pt").is_file():
        raise ConfigError(f"{out} is not a finished {RUN_FORMAT} run (model.pt missing?)")
    cfg = _cfg_from_json(info["cfg"])
    dev = _device(device or cfg.device)
    model = build_mapping_model(cfg.model).to(dev)
    model.load_state_dict(torch.load(out / "model.pt", map_location=dev, weights_only=True))
    model.eval()
    return MappingRun(out, cfg, model, info)


def encode(
    run: MappingRun, images: np.ndarray, batch_size: int = 64
) -> tuple[np.ndarray, np.ndarray | None]:
    """Posterior means and log-variances ``(N, D)`` of ``(N, S, S, 3)`` images.

    ``images`` are uint8 RGB, or floats in [0, 1]. ``logvar`` is ``None`` for AE/Siamese runs.
    A run trained with the ``ntxent`` objective compares codes by their direction alone, so its
    codes are returned at unit length (the roadmap's L1 distances then order like the loss's
    cosine similarities, for nearby codes).
    """
    import torch

    imgs = np.asarray(images)
    dev = next(run.model.parameters()).device
    mus, lvs = [], []
    with torch.no_grad():
        for s in range(0, len(imgs), batch_size):
            chunk = imgs[s : s + batch_size]
            x = (
                images_to_tensor(chunk)
                if chunk.dtype == np.uint8
                else torch.from_numpy(np.ascontiguousarray(chunk.transpose(0, 3, 1, 2))).float()
            )
            mu, lv = run.model.encode(x.to(dev))
            mus.append(mu.cpu().numpy())
            lvs.append(None if lv is None else lv.cpu().numpy())
    logvar = None if not lvs or lvs[0] is None else np.concatenate(lvs)
    mu = np.concatenate(mus) if mus else np.zeros((0, run.cfg.model.latent_dim), np.float32)
    if run.cfg.objective == "ntxent":
        mu = mu / np.maximum(np.linalg.norm(mu, axis=1, keepdims=True), 1e-12)
    return mu, logvar


def decode(run: MappingRun, z: np.ndarray, batch_size: int = 64) -> np.ndarray:
    """Images ``(N, S, S, 3)`` uint8 RGB decoded from latent codes ``(N, D)``."""
    import torch

    z = np.atleast_2d(np.asarray(z, np.float32))
    dev = next(run.model.parameters()).device
    outs = []
    with torch.no_grad():
        for s in range(0, len(z), batch_size):
            x = run.model.decode(torch.from_numpy(z[s : s + batch_size]).to(dev))
            outs.append((x.clamp(0, 1) * 255).round().byte().permute(0, 2, 3, 1).cpu().numpy())
    return np.concatenate(outs)

"""Action Proposal Network (Paper B, Sec. 7): an MLP from consecutive latent states to an action.

Input: the two encodings of a transition side by side, ``(z_i, z_{i+1})`` (2d values); output:
the action ``u`` (k values). Training data (:func:`apn_training_set`): every *action* pair gives
the tuple of its posterior means ``(μ1, μ2, u)`` plus ``S`` tuples of posterior samples
``(z1^s, z2^s, u)``, ``z^s = μ + exp(½ log σ²) · ε``, ``ε ~ N(0, I)`` — Paper B uses S = 1, so
each pair counts twice. Without log-variances (an AE has no posterior) only the means are used.

Model: ``Linear → ReLU → Dropout`` per hidden layer, then a linear output layer. Inputs and
targets are standardised with the training set's per-column mean and std (kept with the model),
the loss is the mean squared error of the standardised targets, the optimiser Adam. One seed
fixes the samples, the initial weights, dropout and the batch order; on the CPU two trainings
with one seed give identical weights. A model is saved as a folder holding ``apn.pt`` (the
state dict, loaded with ``weights_only=True``) and ``apn.json`` (configuration, sizes,
standardisation, loss history). torch is imported inside the functions that need it.
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from clothlab.errors import ConfigError

__all__ = ["ApnCfg", "ApnModel", "apn_training_set", "train_apn"]


@dataclass(frozen=True)
class ApnCfg:
    """Architecture and training of the APN."""

    hidden: tuple[int, ...] = (100, 100)
    """Widths of the hidden layers."""
    dropout: float = 0.1
    """Dropout probability after every hidden layer (training only)."""
    epochs: int = 500
    """Passes over the training set (Paper B: 500)."""
    batch_size: int = 64
    """Tuples per optimiser step."""
    lr: float = 1e-3
    """Adam learning rate."""
    weight_decay: float = 0.0
    """Adam L2 weight decay."""
    n_samples: int = 1
    """S: posterior samples per action pair added to its mean tuple (Paper B: 1)."""
    seed: int = 0
    """Seed of the samples, initial weights, dropout and batch order."""
    device: str = "cpu"
    """torch device for training and prediction (``cpu``, ``cuda``, ``cuda:1``)."""
    cpu_threads: int | None = 1
    """torch CPU threads while training (restored afterwards); the net is tiny, so more threads
    only add overhead (4x slower with 2 on a busy 2-core machine). None: torch's setting."""

    def __post_init__(self) -> None:
        object.__setattr__(self, "hidden", tuple(int(h) for h in self.hidden))
        if any(h < 1 for h in self.hidden):
            raise ConfigError(f"hidden widths must be >= 1, got {self.hidden}")
        if not 0.0 <= self.dropout < 1.0:
            raise ConfigError(f"dropout must be in [0, 1), got {self.dropout}")
        for name in ("epochs", "batch_size"):
            if getattr(self, name) < 1:
                raise ConfigError(f"{name} must be >= 1, got {getattr(self, name)}")
        if self.cpu_threads is not None and self.cpu_threads < 1:
            raise ConfigError(f"cpu_threads must be >= 1 or None, got {self.cpu_threads}")
        if self.lr <= 0 or self.weight_decay < 0 or self.n_samples < 0:
            raise ConfigError("need lr > 0, weight_decay >= 0 and n_samples >= 0")
        if not (self.device == "cpu" or self.device.startswith("cuda")):
            raise ConfigError(f"device must be 'cpu' or 'cuda[:i]', got {self.device!r}")


def apn_training_set(
    mu1: np.ndarray,
    mu2: np.ndarray,
    u: np.ndarray,
    logvar1: np.ndarray | None = None,
    logvar2: np.ndarray | None = None,
    *,
    n_samples: int = 1,
    rng: np.random.Generator | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """The APN tuples of action pairs: inputs (M, 2d) and targets (M, k), M = (S + 1)·A.

    Rows ``0..A-1`` are the means, then S blocks of samples. Without both log-variances only the
    means are returned.
    """
    mu1, mu2 = np.asarray(mu1, dtype=float), np.asarray(mu2, dtype=float)
    u = np.asarray(u, dtype=float)
    u = u[:, None] if u.ndim == 1 else u
    if mu1.ndim != 2 or mu1.shape != mu2.shape or u.shape[0] != mu1.shape[0]:
        raise ConfigError(
            f"need mu1, mu2 (A, d) and u (A, k) of one A, got {mu1.shape}, {mu2.shape}, {u.shape}"
        )
    x = [np.concatenate([mu1, mu2], axis=1)]
    if logvar1 is not None and logvar2 is not None and n_samples > 0:
        rng = rng or np.random.default_rng(0)
        sd1 = np.exp(0.5 * np.asarray(logvar1, dtype=float))
        sd2 = np.exp(0.5 * np.asarray(logvar2, dtype=float))
        for _ in range(n_samples):
            z1 = mu1 + sd1 * rng.standard_normal(mu1.shape)
            z2 = mu2 + sd2 * rng.standard_normal(mu2.shape)
            x.append(np.concatenate([z1, z2], axis=1))
    return np.concatenate(x), np.tile(u, (len(x), 1))


def _mlp(cfg: ApnCfg, n_in: int, n_out: int) -> Any:
    from torch import nn

    layers: list[Any] = []
    width = n_in
    for h in cfg.hidden:
        layers += [nn.Linear(width, h), nn.ReLU(), nn.Dropout(cfg.dropout)]
        width = h
    layers.append(nn.Linear(width, n_out))
    return nn.Sequential(*layers)


def _device(name: str) -> Any:
    import torch

    if name.startswith("cuda") and not torch.cuda.is_available():
        raise ConfigError(f"device {name!r} asked for, but torch sees no CUDA device; use 'cpu'")
    return torch.device(name)


@dataclass(eq=False)
class ApnModel:
    """A trained APN with its standardisation; :meth:`predict` fits ``planner.ProposeFn``."""

    cfg: ApnCfg
    """Configuration it was trained with."""
    net: Any
    """The torch ``nn.Sequential``, in eval mode."""
    stats: dict[str, list[float]]
    """Per-column ``x_mean``, ``x_std``, ``y_mean``, ``y_std`` of the training tuples."""
    history: list[float] = field(default_factory=list)
    """Mean training loss of every epoch (standardised units)."""

    @property
    def latent_dim(self) -> int:
        """Latent dimension d."""
        return len(self.stats["x_mean"]) // 2

    @property
    def action_dim(self) -> int:
        """Action length k."""
        return len(self.stats["y_mean"])

    def predict(self, z_from: np.ndarray, z_to: np.ndarray) -> np.ndarray:
        """Actions (n, k) for transitions ``z_from`` -> ``z_to`` (each (n, d), or (d,) -> (k,))."""
        import torch

        single = np.ndim(z_from) == 1
        x = np.concatenate([np.atleast_2d(z_from), np.atleast_2d(z_to)], axis=1)
        if x.shape[1] != 2 * self.latent_dim:
            raise ConfigError(f"expected encodings of dimension {self.latent_dim}, got {x.shape}")
        s = {k: np.asarray(v) for k, v in self.stats.items()}
        xs = torch.as_tensor((x - s["x_mean"]) / s["x_std"], dtype=torch.float32)
        self.net.eval()
        with torch.no_grad():
            y = self.net(xs.to(_device(self.cfg.device))).cpu().double().numpy()
        out = y * s["y_std"] + s["y_mean"]
        return out[0] if single else out

    def save(self, folder: str | Path) -> Path:
        """Write ``apn.pt`` and ``apn.json`` into ``folder`` (created); returns the folder."""
        import torch

        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        torch.save(self.net.state_dict(), folder / "apn.pt")
        meta = {"cfg": asdict(self.cfg), "stats": self.stats, "history": self.history}
        (folder / "apn.json").write_text(json.dumps(meta, indent=1))
        return folder

    @classmethod
    def load(cls, folder: str | Path, device: str | None = None) -> ApnModel:
        """Read a model written by :meth:`save` (optionally onto another device)."""
        import torch

        folder = Path(folder)
        if not (folder / "apn.json").is_file() or not (folder / "apn.pt").is_file():
            raise ConfigError(f"{folder} holds no saved APN (apn.json and apn.pt)")
        meta = json.loads((folder / "apn.json").read_text())
        cfg = ApnCfg(**{**meta["cfg"], **({"device": device} if device else {})})
        stats = meta["stats"]
        net = _mlp(cfg, len(stats["x_mean"]), len(stats["y_mean"]))
        net.load_state_dict(torch.load(folder / "apn.pt", map_location="cpu", weights_only=True))
        net.to(_device(cfg.device)).eval()
        return cls(cfg, net, stats, list(meta["history"]))


def train_apn(
    mu1: np.ndarray,
    mu2: np.ndarray,
    u: np.ndarray,
    logvar1: np.ndarray | None = None,
    logvar2: np.ndarray | None = None,
    *,
    action: np.ndarray | None = None,
    cfg: ApnCfg | None = None,
) -> ApnModel:
    """Train an APN on encoded pairs.

    Args:
        mu1: (N, d) posterior means (or AE encodings) of the first images.
        mu2: (N, d) of the second images.
        u: (N, k) actions.
        logvar1: (N, d) posterior log-variances of the first images, or None.
        logvar2: (N, d) of the second images, or None.
        action: (N,) flags; only pairs with 1 are used (None: all pairs are action pairs).
        cfg: Architecture and training.
    """
    import torch

    cfg = cfg or ApnCfg()
    keep = slice(None) if action is None else np.asarray(action) == 1
    lv1 = None if logvar1 is None else np.asarray(logvar1)[keep]
    lv2 = None if logvar2 is None else np.asarray(logvar2)[keep]
    rng = np.random.default_rng(cfg.seed)
    x, y = apn_training_set(
        np.asarray(mu1)[keep], np.asarray(mu2)[keep], np.asarray(u)[keep], lv1, lv2,
        n_samples=cfg.n_samples, rng=rng,
    )  # fmt: skip
    if len(x) == 0:
        raise ConfigError("no action pairs to train the APN on")
    stats = {
        "x_mean": x.mean(0).tolist(),
        "x_std": np.where(x.std(0) > 0, x.std(0), 1.0).tolist(),
        "y_mean": y.mean(0).tolist(),
        "y_std": np.where(y.std(0) > 0, y.std(0), 1.0).tolist(),
    }
    dev = _device(cfg.device)
    xs = torch.as_tensor((x - stats["x_mean"]) / np.asarray(stats["x_std"]), dtype=torch.float32)
    ys = torch.as_tensor((y - stats["y_mean"]) / np.asarray(stats["y_std"]), dtype=torch.float32)
    xs, ys = xs.to(dev), ys.to(dev)
    from clothlab.analysis.torch_threads import torch_threads

    with torch_threads(cfg.cpu_threads):
        net, history = _fit(cfg, xs, ys, dev)
    return ApnModel(cfg, net, stats, history)


def _fit(cfg: ApnCfg, xs: Any, ys: Any, dev: Any) -> tuple[Any, list[float]]:
    import torch

    torch.manual_seed(cfg.seed)
    net = _mlp(cfg, xs.shape[1], ys.shape[1]).to(dev)
    opt = torch.optim.Adam(net.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    order_gen = torch.Generator().manual_seed(cfg.seed)
    history = []
    net.train()
    for _ in range(cfg.epochs):
        total = 0.0
        for idx in torch.randperm(len(xs), generator=order_gen).split(cfg.batch_size):
            idx = idx.to(dev)
            loss = torch.nn.functional.mse_loss(net(xs[idx]), ys[idx])
            opt.zero_grad()
            loss.backward()
            opt.step()
            total += float(loss.detach()) * len(idx)
        history.append(total / len(xs))
    net.eval()
    return net, history

"""Paper B's training objective for the mapping module and its schedules.

Per tuple ``(I1, I2, a)`` (SPEC §9, Paper B eq. B.4–B.6)::

    L = ½ (L_vae(I1) + L_vae(I2)) + γ · L_action
    L_vae(I) = ‖I − Î‖²  (sum over pixels, images in [0, 1])  +  β · KL(q(z|I) ‖ N(0, 1))
    L_action = max(0, d_m − ‖z1 − z2‖_p)   for action pairs (a = 1)
             = ‖z1 − z2‖_p                  for no-action pairs (a = 0)

with ``z`` the posterior means (the encodings the roadmap is built on; ``action_latent="sample"``
takes a fresh reparameterised posterior sample per image instead, as the authors' code does) and
``p = 1``. ``recon_weight`` scales the squared error (the authors' code: 0.5, a unit-variance
Gaussian likelihood without its constant). Every term is averaged over the batch. For an AE the
KL term is absent; for the Siamese (encoder-only) model only the action term remains.

``objective="ntxent"`` (Siamese models only) replaces the action term by Paper E's
normalised temperature-scaled cross entropy (eq. E.2, the CE-Siamese): per batch of ``N``
no-action pairs, each code's partner is its positive and the other ``2(N − 1)`` codes are
negatives, under cosine similarity divided by ``temperature``; only no-action pairs train it
(as in Paper E), and the codes it leaves are compared after scaling to unit length
(:func:`clothlab.analysis.lsr.train.encode`). ``γ``, ``d_m`` and the action pairs play no part
in that loss.

Schedules: ``β`` rises linearly from 0 to ``beta_max`` over the first ``beta_ramp_fraction`` of
the epochs (Paper B: 0 → 2 over 400 of 500 epochs) and then stays; ``d_m`` starts at
``dm_start`` (0) and, at the end of every ``dm_every``-th epoch (5th, 10th, …), grows by
``dm_step`` (0.1) while the largest no-action distance of that epoch exceeds the smallest action
distance (:func:`update_dm`), both distances as the action term measured them. Paper B's d_m
ended at 2.3 ± 0.1 (hard stacking) and 2.6 (normal). The learning rate is ``lr`` until the first
of ``lr_steps`` (epoch, lr) applies (:func:`lr_at`).

:data:`TRAIN_RECIPES` names whole sets of these choices: ``clothlab`` (the defaults) and
``authors`` (what the authors' published code for Paper B's box stacking does where the paper is
silent: github.com/visual-action-planning/lsr-v2-code, ``MM_algorithm`` and its
``box_stacking_*_task_MM`` configs).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from clothlab.analysis.lsr.models import VAECfg, reparameterise
from clothlab.errors import ConfigError

__all__ = [
    "OBJECTIVES",
    "PAPER_IMAGE_SIZE",
    "TRAIN_RECIPES",
    "LSRTrainCfg",
    "action_loss",
    "beta_at",
    "kl_loss",
    "lr_at",
    "mapping_loss",
    "ntxent_loss",
    "pair_distances",
    "pixel_scaled_weights",
    "recon_loss",
    "update_dm",
]


@dataclass(frozen=True)
class LSRTrainCfg:
    """Training settings; defaults are Paper B's where the paper gives them."""

    model: VAECfg = field(default_factory=VAECfg)
    """Architecture (default: the CPU-sized VAE, latent 12)."""
    epochs: int = 500
    """Passes over the tuples (Paper B: 500)."""
    batch_size: int = 64
    """Tuples per optimiser step (Paper E: 64)."""
    lr: float = 1e-3
    """Adam learning rate (not stated in Paper B)."""
    beta_max: float = 2.0
    """Final KL weight β (Paper B: 2)."""
    beta_ramp_fraction: float = 0.8
    """Share of the epochs over which β rises from 0 (Paper B: 400 of 500)."""
    gamma: float = 100.0
    """Weight γ of the action term (Paper B: 100; its AE used 1000)."""
    dm_start: float = 0.0
    """Initial minimum action distance d_m [latent L_p units] (Paper B: 0)."""
    dm_step: float = 0.1
    """Increment Δd_m (Paper B: 0.1 for VAEs, 1 for its AE)."""
    dm_every: int = 5
    """d_m may grow at the end of every ``dm_every``-th epoch (Paper B: 5)."""
    p: float = 1.0
    """Order of the latent metric L_p (Paper B's best: 1; 2 and inf allowed)."""
    use_action_term: bool = True
    """False trains the baseline VAE of Paper B (no action term, d_m frozen)."""
    seed: int = 0
    """Seed of the weights, posterior samples and batch order."""
    device: str = "cpu"
    """``cpu`` or ``cuda[:k]`` (a clear error if CUDA is absent)."""
    threads: int = 1
    """torch CPU threads during training (0: leave torch's setting)."""
    checkpoint_every: int = 10
    """Write ``last.pt`` every this many epochs (and after the final one)."""
    precision: str = "fp32"
    """``fp32``, or ``bf16``: the network's forward pass under bfloat16 autocast (and, on CUDA,
    in channels-last memory order); weights, optimiser and losses stay float32."""
    recon_weight: float = 1.0
    """Weight of the summed squared error in ``L_vae`` (the authors' code: 0.5)."""
    action_latent: str = "mean"
    """Latent codes the action term and the d_m rule compare: ``mean`` (posterior means) or
    ``sample`` (a fresh reparameterised sample per image, as in the authors' code; means for an
    AE or Siamese model)."""
    lr_steps: tuple[tuple[int, float], ...] = ()
    """``(epoch, lr)`` pairs: from that 0-based epoch on, that learning rate (the authors' code:
    ``((20, 1e-4), (300, 1e-5))``); epochs ascending."""
    objective: str = "pairwise"
    """``pairwise``: Paper B's action term (above); ``ntxent``: Paper E's CE-Siamese loss over
    the no-action pairs (Siamese models only)."""
    temperature: float = 0.2
    """Temperature of the ``ntxent`` objective. Paper E names none; of 0.1, 0.2 and 0.5
    (SimCLR's) on box stacking at 256 px, 0.2 was the one whose roadmaps were right
    (``benchmarks/results/lsr-gpu-siamese/``)."""

    def __post_init__(self) -> None:
        if self.epochs < 1 or self.batch_size < 1 or self.dm_every < 1:
            raise ConfigError("epochs, batch_size and dm_every must be >= 1")
        if not 0.0 <= self.beta_ramp_fraction <= 1.0:
            raise ConfigError(
                f"beta_ramp_fraction must be in [0, 1], got {self.beta_ramp_fraction}"
            )
        if self.p not in (1.0, 2.0, float("inf")):
            raise ConfigError(f"p must be 1, 2 or inf, got {self.p}")
        if self.precision not in ("fp32", "bf16"):
            raise ConfigError(f"precision must be 'fp32' or 'bf16', got {self.precision!r}")
        if min(self.lr, self.gamma + 1, self.beta_max + 1, self.checkpoint_every) <= 0:
            raise ConfigError("lr and checkpoint_every must be > 0; gamma, beta_max >= 0")
        if self.recon_weight <= 0:
            raise ConfigError(f"recon_weight must be > 0, got {self.recon_weight}")
        if self.action_latent not in ACTION_LATENTS:
            raise ConfigError(
                f"action_latent must be one of {ACTION_LATENTS}, got {self.action_latent!r}"
            )
        steps = [(int(e), float(r)) for e, r in self.lr_steps]
        whole = all(int(e) == e for e, _ in self.lr_steps)
        if not whole or any(e < 0 or r <= 0 for e, r in steps) or steps != sorted(steps):
            raise ConfigError(
                f"lr_steps must be (whole epoch >= 0, lr > 0) pairs with epochs ascending, got "
                f"{self.lr_steps!r}"
            )
        object.__setattr__(self, "lr_steps", tuple(steps))
        if self.objective not in OBJECTIVES:
            raise ConfigError(f"objective must be one of {OBJECTIVES}, got {self.objective!r}")
        if self.objective == "ntxent" and self.model.kind != "siamese":
            raise ConfigError(
                "the ntxent objective (Paper E's CE-Siamese) trains an encoder alone: use "
                "--model siamese, or the pairwise objective for a VAE or AE"
            )
        if not self.temperature > 0:
            raise ConfigError(f"temperature must be > 0, got {self.temperature}")


OBJECTIVES = ("pairwise", "ntxent")
"""Choices of :attr:`LSRTrainCfg.objective`."""

ACTION_LATENTS = ("mean", "sample")
"""Choices of :attr:`LSRTrainCfg.action_latent`."""

TRAIN_RECIPES: dict[str, dict[str, Any]] = {
    "clothlab": {},
    "authors": {
        "recon_weight": 0.5,
        "action_latent": "sample",
        "lr_steps": ((20, 1e-4), (300, 1e-5)),
    },
}
"""Named sets of :class:`LSRTrainCfg` overrides; ``authors`` goes with the ``authors`` model
preset (:data:`clothlab.analysis.lsr.models.PRESETS`)."""

RECIPE_PRESETS = {"clothlab": "cpu", "authors": "authors"}
"""The model preset each recipe trains when none is named."""


#: Paper B's image side [px]: its β = 2 and γ = 100 balance a reconstruction term summed over
#: this many pixels squared.
PAPER_IMAGE_SIZE = 256


def pixel_scaled_weights(image_size: int) -> tuple[float, float]:
    """Paper B's ``(β, γ)`` scaled by ``(image_size / 256)²``, the reconstruction term's size.

    The reconstruction loss sums over pixels, so at 64 px it is 16× smaller than at Paper B's
    256 px; with the paper's β and γ unchanged the KL and action terms win and the latent space
    collapses (measured on the GPU: at 64 px, 200 epochs, d_m stopped at 0.1 and the
    reconstruction loss was 125; with the scaled weights d_m reached 3.6 and the loss 13;
    ``benchmarks/results/lsr-gpu-scaled/``).
    """
    scale = (image_size / PAPER_IMAGE_SIZE) ** 2
    return 2.0 * scale, 100.0 * scale


def beta_at(epoch: int, cfg: LSRTrainCfg) -> float:
    """KL weight in (0-based) ``epoch``: linear from 0 over the ramp, then ``beta_max``."""
    ramp = round(cfg.beta_ramp_fraction * cfg.epochs)
    return cfg.beta_max if ramp == 0 else cfg.beta_max * min(1.0, epoch / ramp)


def lr_at(epoch: int, cfg: LSRTrainCfg) -> float:
    """Learning rate in (0-based) ``epoch``: the last of ``cfg.lr_steps`` begun, else ``cfg.lr``."""
    lr = cfg.lr
    for start, value in cfg.lr_steps:
        if epoch >= start:
            lr = value
    return lr


def update_dm(
    dm: float,
    epoch: int,
    action_dists: Sequence[float] | np.ndarray,
    no_action_dists: Sequence[float] | np.ndarray,
    cfg: LSRTrainCfg,
) -> float:
    """d_m after 1-based ``epoch`` ended, given that epoch's latent pair distances.

    Grows by ``cfg.dm_step`` when ``epoch`` is a multiple of ``cfg.dm_every`` and the largest
    no-action distance exceeds the smallest action distance; unchanged otherwise (also when
    either kind of pair is absent, or the action term is off).
    """
    act, no = np.asarray(action_dists, float), np.asarray(no_action_dists, float)
    if not cfg.use_action_term or epoch % cfg.dm_every or act.size == 0 or no.size == 0:
        return dm
    return dm + cfg.dm_step if no.max() > act.min() else dm


def pair_distances(z1: Any, z2: Any, p: float = 1.0) -> Any:
    """``‖z1 − z2‖_p`` per row (torch tensors ``(B, D)`` → ``(B,)``)."""
    import torch

    return torch.linalg.vector_norm(z1 - z2, ord=p, dim=1)


def action_loss(z1: Any, z2: Any, a: Any, dm: float, p: float = 1.0) -> Any:
    """Batch mean of the action term: hinge at ``dm`` for a = 1, the distance for a = 0."""
    return action_terms(pair_distances(z1, z2, p), a, dm).mean()


def action_terms(d: Any, a: Any, dm: float) -> Any:
    """Per-pair action term of distances ``d`` ``(B,)``: ``max(0, dm − d)`` if a = 1, else ``d``."""
    import torch

    a = a.to(d.dtype)
    return a * torch.clamp(dm - d, min=0) + (1 - a) * d


def action_codes(mu: Any, logvar: Any, how: str) -> Any:
    """The codes the action term compares: ``mu``, or a fresh sample for ``how="sample"``."""
    if how == "mean" or logvar is None:
        return mu
    return reparameterise(mu, logvar)


def ntxent_loss(z1: Any, z2: Any, temperature: float) -> Any:
    """Paper E's eq. E.2 averaged over the ``2N`` codes of ``N`` similar pairs ``(N, D)``.

    For code ``i`` with partner ``j``: ``−log(exp(s_ij / t) / Σ_{k ≠ i} exp(s_ik / t))`` with
    ``s`` the cosine similarity; every code but ``i`` and ``j`` is a negative. Zero pairs give 0.
    """
    import torch
    import torch.nn.functional as F

    n = len(z1)
    if n == 0:
        return z1.new_zeros(())
    z = F.normalize(torch.cat([z1, z2]), dim=1)
    logits = z @ z.T / temperature
    logits = logits.masked_fill(torch.eye(2 * n, dtype=torch.bool, device=z.device), -torch.inf)
    partner = torch.cat([torch.arange(n, 2 * n), torch.arange(n)]).to(z.device)
    return F.cross_entropy(logits, partner)


def recon_loss(x_hat: Any, x: Any) -> Any:
    """Squared error summed over pixels and channels, averaged over the batch."""
    return ((x_hat - x) ** 2).flatten(1).sum(1).mean()


def kl_loss(mu: Any, logvar: Any) -> Any:
    """KL(N(mu, e^logvar) ‖ N(0, 1)) summed over latent dims, averaged over the batch."""
    return (-0.5 * (1 + logvar - mu**2 - logvar.exp()).sum(1)).mean()


def mapping_loss(
    out1: tuple,
    out2: tuple,
    x1: Any,
    x2: Any,
    a: Any,
    *,
    beta: float,
    dm: float,
    cfg: LSRTrainCfg,
) -> dict[str, Any]:
    """Paper B's loss for a batch of pairs.

    Args:
        out1: Model output ``(x_hat, mu, logvar, z)`` for the first images.
        out2: The same for the second images.
        x1: First images ``(B, 3, H, W)`` in [0, 1].
        x2: Second images.
        a: ``(B,)`` action flags.
        beta: Current KL weight.
        dm: Current minimum action distance.
        cfg: Supplies ``gamma``, ``p``, ``use_action_term``, ``recon_weight`` and
            ``action_latent``.

    Returns:
        ``{"loss", "recon", "kl", "action", "dist"}`` (tensors; ``loss`` is the one to minimise,
        ``recon`` the unweighted squared error, ``dist`` the ``(B,)`` latent pair distances the
        action term used, detached).
    """
    zero = x1.new_zeros(())
    recon = kl = zero
    if out1[0] is not None:
        recon = 0.5 * (recon_loss(out1[0], x1) + recon_loss(out2[0], x2))
    if out1[2] is not None:
        kl = 0.5 * (kl_loss(out1[1], out1[2]) + kl_loss(out2[1], out2[2]))
    if cfg.objective == "ntxent":  # a Siamese model: no reconstruction, no KL
        import torch.nn.functional as F

        z1, z2 = F.normalize(out1[1], dim=1), F.normalize(out2[1], dim=1)
        similar = a == 0
        act = ntxent_loss(out1[1][similar], out2[1][similar], cfg.temperature)
        return {"loss": act, "recon": recon, "kl": kl, "action": act.detach(),
                "dist": pair_distances(z1, z2, cfg.p).detach()}  # fmt: skip
    d = pair_distances(
        action_codes(out1[1], out1[2], cfg.action_latent),
        action_codes(out2[1], out2[2], cfg.action_latent),
        cfg.p,
    )
    act = action_terms(d, a, dm).mean() if cfg.use_action_term else zero
    loss = cfg.recon_weight * recon + beta * kl + cfg.gamma * act
    return {
        "loss": loss,
        "recon": recon.detach(),
        "kl": kl.detach(),
        "action": act.detach(),
        "dist": d.detach(),
    }

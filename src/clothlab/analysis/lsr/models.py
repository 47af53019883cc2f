"""Mapping models of the LSR: a ResNet VAE (Paper B), an AE and an encoder-only Siamese net.

Encoder: a 3 × 3 stem convolution to ``width`` channels, then ``n_stages`` stages; each stage
halves the resolution with a strided residual block (channels doubling up to ``max_channels``)
followed by ``blocks_per_stage − 1`` plain residual blocks; the final map is flattened and a
linear layer gives ``(mu, logvar)`` (VAE) or ``z`` (AE, Siamese; ``logvar`` is then ``None``).
Decoder: the mirror image — linear to the smallest map, ``n_stages`` stages of nearest-neighbour
×2 upsampling and residual blocks, a 3 × 3 convolution to RGB and a sigmoid (pixels in [0, 1]).
Residual block: conv3×3–BN–ReLU–conv3×3–BN plus the (1 × 1-projected where needed) input, ReLU.

Sizes (``VAECfg.preset``): ``cpu`` — width 8, 5 stages, 1 block per stage, ≤ 128 channels,
≈ 1.4 M parameters at 256 px (latent 12), the default; ``paper`` — width 32, 6 stages, 2 blocks
per stage, ≤ 512 channels, ≈ 54 M parameters at 256 px: a stand-in of the size class Paper B
used (it names a ResNet with two-deep blocks).

``authors`` (``arch="tiny"``): the layout of the network in the authors' published code for
Paper B's box stacking (``VAE_TinyResNet`` of github.com/visual-action-planning/lsr-v2-code,
reimplemented here from its description; ≈ 1.9 M parameters at 256 px). Encoder: a 5 × 5
stride-2 convolution to 32 channels; a residual block of two pre-activation (BN–ReLU–conv) 5 × 5
stride-2 convolutions with dropout after the first, its skip one stride-4 convolution; a 3 × 3
stride-2 convolution to 128 channels; the same residual block at 128 channels; 2 × 2 average
pooling; ReLU–linear–dropout at the flattened size (512 at 256 px); a linear head. Decoder:
linear to 128 × (S/128)², then transposed 3 × 3 stride-2 convolutions (128 → 64, 64 → 32,
32 → 3) with an upsampling residual block (two stride-2 transposed convolutions, skip one
stride-4) after the first two, and a sigmoid. Dropout 0.3. The stem convolution, the heads and
the decoder's first linear layer start from N(0, 0.02²) weights, as there. The side must be a
multiple of 128.

``shallow`` (``arch="shallow"``, Siamese only): the encoder of Paper E's PC- and CE-Siamese
(its appendix): 2 × 2 max pooling, two 4 × 4 convolutions (unpadded, ReLU), 7 × 7 max pooling and
a fully connected layer to the latent code with a ReLU. Paper E gives no channel counts; clothlab
uses 32 and 64 (≈ 0.26 M parameters at 256 px, latent 12).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from functools import cache
from typing import Any

from clothlab.errors import ConfigError, UnknownNameError

__all__ = [
    "ARCHS",
    "MODEL_KINDS",
    "PRESETS",
    "VAECfg",
    "build_mapping_model",
    "parameter_count",
    "reparameterise",
]

MODEL_KINDS = ("vae", "ae", "siamese")
"""``vae``: Paper B; ``ae``: deterministic autoencoder; ``siamese``: encoder only."""

ARCHS = ("resnet", "tiny", "shallow")
"""Network layouts: clothlab's sized ResNet, the authors' tiny ResNet, or Paper E's shallow
Siamese encoder."""

SHALLOW_CHANNELS = (32, 64)
"""Channels of the shallow encoder's two convolutions (Paper E gives none)."""

TINY_SIDE_MULTIPLE = 128
"""The tiny network halves the side 7 times (stride 2, 4, 2, 4 and a 2 × 2 pool)."""

TINY_DROPOUT = 0.3
"""Dropout probability of the tiny network (the authors' configs: 0.3)."""


@dataclass(frozen=True)
class VAECfg:
    """Architecture of a mapping model."""

    kind: str = "vae"
    """One of :data:`MODEL_KINDS`."""
    image_size: int = 256
    """Input side [px]; must be divisible by ``2 ** n_stages``."""
    latent_dim: int = 12
    """Latent dimension (Paper B: 12 for the simulated tasks, 16 for folding)."""
    width: int = 8
    """Channels after the stem; doubled by every stage up to ``max_channels``."""
    n_stages: int = 5
    """Resolution halvings in the encoder (and doublings in the decoder)."""
    blocks_per_stage: int = 1
    """Residual blocks per stage (Paper B's ResNet: 2)."""
    max_channels: int = 128
    """Cap on the channel count."""
    arch: str = "resnet"
    """``resnet`` (the layout above, sized by the fields before), ``tiny`` (the authors'
    network) or ``shallow`` (Paper E's Siamese encoder; Siamese only); see the module
    docstring; ``width`` … ``max_channels`` apply to ``resnet`` only."""

    def __post_init__(self) -> None:
        if self.kind not in MODEL_KINDS:
            raise UnknownNameError("mapping model kind", self.kind, MODEL_KINDS)
        if self.arch not in ARCHS:
            raise UnknownNameError("mapping model architecture", self.arch, ARCHS)
        if min(self.latent_dim, self.width, self.n_stages, self.blocks_per_stage) < 1:
            raise ConfigError("latent_dim, width, n_stages and blocks_per_stage must be >= 1")
        if self.arch == "shallow":
            if self.kind != "siamese":
                raise ConfigError(
                    "the shallow network is Paper E's Siamese encoder and has no decoder; use "
                    "--model siamese, or another preset for a VAE or AE"
                )
            if self.image_size < 32:
                raise ConfigError(f"the shallow network needs images of >= 32 px, got "
                                  f"{self.image_size}")  # fmt: skip
        elif self.arch == "tiny":
            if self.image_size % TINY_SIDE_MULTIPLE or self.image_size < TINY_SIDE_MULTIPLE:
                raise ConfigError(
                    f"the tiny (authors') network needs an image side that is a multiple of "
                    f"{TINY_SIDE_MULTIPLE} px, got {self.image_size}; render the data at 256 px "
                    "or use the cpu preset"
                )
        elif self.image_size % (2**self.n_stages) or self.image_size < 2**self.n_stages:
            raise ConfigError(
                f"image_size {self.image_size} px must be a multiple of 2**n_stages = "
                f"{2**self.n_stages}; lower n_stages or change the image size"
            )

    def channels(self, stage: int) -> int:
        """Channels at the output of encoder stage ``stage`` (0 = the stem)."""
        return min(self.width * 2**stage, self.max_channels)

    @staticmethod
    def preset(name: str, **overrides: Any) -> VAECfg:
        """A named size (``cpu`` or ``paper``) with optional field overrides."""
        if name not in PRESETS:
            raise UnknownNameError("model size preset", name, PRESETS)
        return replace(PRESETS[name], **overrides)


PRESETS: dict[str, VAECfg] = {
    "cpu": VAECfg(),
    "paper": VAECfg(width=32, n_stages=6, blocks_per_stage=2, max_channels=512),
    "authors": VAECfg(arch="tiny"),
    "shallow": VAECfg(kind="siamese", arch="shallow"),
}
"""Named model sizes (see the module docstring)."""


@cache
def _modules() -> dict[str, type]:
    """Build the torch module classes on first use (keeps ``import`` of this module cheap)."""
    import torch
    from torch import nn

    class ResBlock(nn.Module):
        def __init__(self, c_in: int, c_out: int, stride: int = 1):
            super().__init__()
            self.body = nn.Sequential(
                nn.Conv2d(c_in, c_out, 3, stride, 1, bias=False),
                nn.BatchNorm2d(c_out),
                nn.ReLU(inplace=True),
                nn.Conv2d(c_out, c_out, 3, 1, 1, bias=False),
                nn.BatchNorm2d(c_out),
            )
            self.skip = (
                nn.Identity()
                if stride == 1 and c_in == c_out
                else nn.Sequential(
                    nn.Conv2d(c_in, c_out, 1, stride, bias=False), nn.BatchNorm2d(c_out)
                )
            )

        def forward(self, x):
            return torch.relu(self.body(x) + self.skip(x))

    def stage(cfg: VAECfg, c_in: int, c_out: int, down: bool) -> nn.Sequential:
        first = (
            ResBlock(c_in, c_out, 2)
            if down
            else nn.Sequential(nn.Upsample(scale_factor=2, mode="nearest"), ResBlock(c_in, c_out))
        )
        rest = [ResBlock(c_out, c_out) for _ in range(cfg.blocks_per_stage - 1)]
        return nn.Sequential(first, *rest)

    class TinyDown(nn.Module):
        """The tiny network's residual block: side / 4 (two stride-2 convolutions)."""

        def __init__(self, c: int, k: int = 5):
            super().__init__()
            pad = (k - 1) // 2
            self.body = nn.Sequential(
                nn.BatchNorm2d(c), nn.ReLU(), nn.Conv2d(c, c, k, 2, pad), nn.Dropout(TINY_DROPOUT),
                nn.BatchNorm2d(c), nn.ReLU(), nn.Conv2d(c, c, k, 2, pad),
            )  # fmt: skip
            self.skip = nn.Conv2d(c, c, k, 4, 1)

        def forward(self, x):
            return self.body(x) + self.skip(x)

    class TinyUp(nn.Module):
        """The tiny network's upsampling residual block: side × 4."""

        def __init__(self, c: int):
            super().__init__()
            self.body = nn.Sequential(
                nn.BatchNorm2d(c), nn.ReLU(), nn.ConvTranspose2d(c, c, 3, 2, 1, 1),
                nn.Dropout(TINY_DROPOUT),
                nn.BatchNorm2d(c), nn.ReLU(), nn.ConvTranspose2d(c, c, 3, 2, 1, 1),
            )  # fmt: skip
            self.skip = nn.ConvTranspose2d(c, c, 3, 4, 1, 3)

        def forward(self, x):
            return self.body(x) + self.skip(x)

    def resnet_parts(cfg: VAECfg) -> tuple[list, int, int, int, list]:
        n = cfg.n_stages
        side = cfg.image_size // 2**n
        trunk = [
            nn.Conv2d(3, cfg.width, 3, 1, 1, bias=False),
            nn.BatchNorm2d(cfg.width),
            nn.ReLU(inplace=True),
            *(stage(cfg, cfg.channels(i), cfg.channels(i + 1), True) for i in range(n)),
            nn.Flatten(),
        ]
        body = [
            *(stage(cfg, cfg.channels(i + 1), cfg.channels(i), False) for i in reversed(range(n))),
            nn.Conv2d(cfg.width, 3, 3, 1, 1),
            nn.Sigmoid(),
        ]
        return trunk, cfg.channels(n) * side**2, cfg.channels(n), side, body

    def tiny_parts(cfg: VAECfg) -> tuple[list, int, int, int, list]:
        side, c = cfg.image_size // TINY_SIDE_MULTIPLE, 128
        flat = c * side**2
        trunk = [
            nn.Conv2d(3, 32, 5, 2, 2), TinyDown(32), nn.Conv2d(32, c, 3, 2, 1), TinyDown(c),
            nn.AvgPool2d(2), nn.Flatten(), nn.ReLU(), nn.Linear(flat, flat),
            nn.Dropout(TINY_DROPOUT),
        ]  # fmt: skip
        body = [
            nn.ConvTranspose2d(c, 64, 3, 2, 1, 1), TinyUp(64),
            nn.ConvTranspose2d(64, 32, 3, 2, 1, 1), TinyUp(32),
            nn.ConvTranspose2d(32, 3, 3, 2, 1, 1), nn.Sigmoid(),
        ]  # fmt: skip
        return trunk, flat, c, side, body

    def shallow_parts(cfg: VAECfg) -> tuple[list, int, int, int, list]:
        c1, c2 = SHALLOW_CHANNELS
        side = ((cfg.image_size // 2) - 6) // 7  # two unpadded 4 × 4 convolutions, pool 7
        trunk = [
            nn.MaxPool2d(2), nn.Conv2d(3, c1, 4), nn.ReLU(), nn.Conv2d(c1, c2, 4), nn.ReLU(),
            nn.MaxPool2d(7), nn.Flatten(),
        ]  # fmt: skip
        return trunk, c2 * side**2, c2, side, []

    class MappingModel(nn.Module):
        """Encoder (+ decoder unless Siamese); ``encode`` → (mu, logvar or None)."""

        def __init__(self, cfg: VAECfg):
            super().__init__()
            self.cfg = cfg
            parts = {"tiny": tiny_parts, "shallow": shallow_parts}.get(cfg.arch, resnet_parts)
            trunk, flat, self.bottleneck, self.side, body = parts(cfg)
            out = 2 * cfg.latent_dim if cfg.kind == "vae" else cfg.latent_dim
            head = [nn.ReLU()] if cfg.arch == "shallow" else []  # Paper E: FC(x4, 12, relu)
            self.encoder = nn.Sequential(*trunk, nn.Linear(flat, out), *head)
            self.decoder = None
            if cfg.kind != "siamese":
                self.fc = nn.Linear(cfg.latent_dim, flat)
                self.decoder = nn.Sequential(*body)
            if cfg.arch == "tiny":
                firsts = [self.encoder[0], self.encoder[-1]]
                for m in firsts + ([self.fc] if self.decoder is not None else []):
                    nn.init.normal_(m.weight, 0.0, 0.02)
                    nn.init.zeros_(m.bias)

        def encode(self, x):
            h = self.encoder(x)
            if self.cfg.kind == "vae":
                mu, logvar = h.chunk(2, dim=1)
                return mu, logvar
            return h, None

        def decode(self, z):
            if self.decoder is None:
                raise ConfigError("a Siamese mapping model has no decoder; use kind 'vae'/'ae'")
            return self.decoder(self.fc(z).view(-1, self.bottleneck, self.side, self.side))

        def forward(self, x, sample: bool = True):
            """``(x_hat or None, mu, logvar or None, z)``; z is a posterior sample if asked."""
            mu, logvar = self.encode(x)
            z = mu
            if logvar is not None and sample and self.training:
                z = reparameterise(mu, logvar)
            x_hat = None if self.decoder is None else self.decode(z)
            return x_hat, mu, logvar, z

    return {
        "MappingModel": MappingModel,
        "ResBlock": ResBlock,
        "TinyDown": TinyDown,
        "TinyUp": TinyUp,
    }


def reparameterise(mu: Any, logvar: Any) -> Any:
    """A posterior sample ``mu + ε · exp(logvar / 2)``, ``ε ~ N(0, 1)`` (torch tensors)."""
    import torch

    return mu + torch.randn_like(mu) * torch.exp(0.5 * logvar)


def build_mapping_model(cfg: VAECfg | None = None) -> Any:
    """A fresh ``torch.nn.Module`` for ``cfg`` (default: the ``cpu`` preset VAE)."""
    return _modules()["MappingModel"](cfg or VAECfg())


def parameter_count(model: Any) -> int:
    """Number of trainable parameters of a torch module."""
    return sum(p.numel() for p in model.parameters() if p.requires_grad)

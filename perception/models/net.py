"""``AffordanceNet``: the backbone of a ``ModelConfig`` variant followed by the nine affordance heads."""

from __future__ import annotations

import itertools
from pathlib import Path
from typing import Any

import torch
from torch import Tensor, nn

from perception.config import ModelConfig
from perception.metrics import DISTANCE_NAMES
from perception.models.backbone import BEV_CHANNELS, IMAGE_CHANNELS, FusionBackbone, ImageBackbone
from perception.models.heads import AffordanceHeads

AffordanceOutput = dict[str, Any]
"""``{"logits": {name: (B, 2)}, "regression": {name: (B,)}, "latent": (B, latent_dim)}``."""


def bev_positional_encoding(size: int) -> Tensor:
    """``(1, 2, size, size)``: channel 0 the row coordinate, channel 1 the column coordinate, both in [-1, 1]."""
    coords = torch.linspace(-1.0, 1.0, size)
    rows, cols = torch.meshgrid(coords, coords, indexing="ij")
    return torch.stack((rows, cols)).unsqueeze(0)


class SignalBranch(nn.Module):
    """The signal view strip (B, 3, h, W) -> (B, 2 * channels): three conv layers (stride 2, 2, 1), then the
    global max and mean of each channel. Small on purpose (~0.03 M parameters at 32 channels): it only has to
    say whether, and how strongly, a red or a green lamp is lit somewhere in the strip."""

    def __init__(self, channels: int) -> None:
        super().__init__()
        widths = (3, channels // 4, channels // 2, channels)
        layers: list[nn.Module] = []
        for k, (cin, cout) in enumerate(itertools.pairwise(widths)):
            layers += [nn.Conv2d(cin, cout, 3, stride=2 if k < 2 else 1, padding=1, bias=False),
                       nn.BatchNorm2d(cout), nn.ReLU(inplace=True)]
        self.features = nn.Sequential(*layers)
        self.out_features = 2 * channels

    def forward(self, strip: Tensor) -> Tensor:
        f = self.features(strip)
        return torch.cat((f.amax(dim=(2, 3)), f.mean(dim=(2, 3))), dim=1)


class AffordanceNet(nn.Module):
    """Composite image (+ LiDAR BEV) -> 9 affordances; one class for all four variants.

    * ``transfuser``: :class:`FusionBackbone` with GPT fusion.
    * ``latent``: the same, but the BEV's ground and obstacle channels are replaced by a fixed positional
      encoding inside ``forward`` (Latent TransFuser: the LiDAR branch becomes a learned query grid that
      only sees the route target), so it measures how much the LiDAR itself contributes.
    * ``geometric``: :class:`FusionBackbone` with projection-based fusion instead of attention.
    * ``image_only``: :class:`ImageBackbone`; ``bev`` is accepted and ignored.
    """

    def __init__(self, config: ModelConfig) -> None:
        super().__init__()
        self.config = config
        if config.variant == "image_only":
            self.backbone: nn.Module = ImageBackbone(config)
        else:
            self.backbone = FusionBackbone(config, "geometric" if config.variant == "geometric" else "attention")
        if config.variant == "latent":
            self.register_buffer("bev_pos_encoding", bev_positional_encoding(config.bev.size), persistent=False)
        self.signal: SignalBranch | None = None
        extra: dict[str, int] = {}
        if config.signal_branch:
            self.signal = SignalBranch(config.signal_branch)
            extra["red_light"] = self.signal.out_features
        self.heads = AffordanceHeads(config.latent_dim, config.head_hidden, extra,
                                     presence=DISTANCE_NAMES if config.distance_presence else ())

    @property
    def uses_bev(self) -> bool:
        return self.config.variant != "image_only"

    def forward(self, image: Tensor, bev: Tensor | None = None) -> AffordanceOutput:
        """``image`` (B, 3, H, W) ImageNet-normalised composite, ``bev`` (B, 3, S, S) (ignored by image_only)."""
        if image.dim() != 4 or image.shape[1] != IMAGE_CHANNELS:
            raise ValueError(f"image must be (B, {IMAGE_CHANNELS}, H, W), got {tuple(image.shape)}")
        if self.uses_bev:
            if bev is None:
                raise ValueError(f"variant {self.config.variant!r} needs a bev input")
            if bev.dim() != 4 or bev.shape[1] != BEV_CHANNELS or bev.shape[0] != image.shape[0]:
                raise ValueError(f"bev must be (B, {BEV_CHANNELS}, S, S) with the image's batch size, got "
                                 f"{tuple(bev.shape)}")
            if self.config.variant == "latent":
                if tuple(bev.shape[2:]) != tuple(self.bev_pos_encoding.shape[2:]):
                    raise ValueError(f"latent variant expects a {self.config.bev.size}x{self.config.bev.size} bev, "
                                     f"got {tuple(bev.shape[2:])}")
                pos = self.bev_pos_encoding.to(bev.dtype).expand(bev.shape[0], -1, -1, -1)
                bev = torch.cat((pos, bev[:, 2:3]), dim=1)
            z = self.backbone(image, bev)
        else:
            z = self.backbone(image)
        extras = {}
        if self.signal is not None:  # the strip: the rows under the composite (preprocess.network_image)
            extras["red_light"] = self.signal(image[:, :, self.config.image_height:])
        out: AffordanceOutput = dict(self.heads(z, extras))
        out["latent"] = z
        return out

    def num_parameters(self, trainable_only: bool = False) -> int:
        return sum(p.numel() for p in self.parameters() if p.requires_grad or not trainable_only)

    def load_pretrained_backbones(self, path: str | Path) -> None:
        """Load local torchvision ResNet weights (never downloaded): a plain state dict goes to the image branch;
        a dict ``{"image": state_dict, "lidar": state_dict}`` fills either or both branches."""
        state = torch.load(Path(path), map_location="cpu", weights_only=True)
        if not isinstance(state, dict):
            raise ValueError(f"{path}: expected a state dict, got {type(state).__name__}")
        parts = state if set(state) <= {"image", "lidar"} and state else {"image": state}
        for branch, sd in parts.items():
            if branch == "lidar" and not self.uses_bev:
                continue
            module = self.backbone.image if branch == "image" else self.backbone.lidar
            module.load_torchvision_state_dict(sd)


def build_model(cfg: ModelConfig, load_pretrained: bool = True) -> AffordanceNet:
    """Build the variant of ``cfg``; load ``cfg.pretrained_weights`` (a local path) when set and asked to.

    ``load_pretrained=False`` is for restoring a checkpoint, whose state dict replaces those weights anyway.
    """
    model = AffordanceNet(cfg)
    if load_pretrained and cfg.pretrained_weights:
        model.load_pretrained_backbones(cfg.pretrained_weights)
    return model

"""Encoders: torchvision ResNet branches, the two-branch fusion backbone and the camera-only backbone.

Both backbones map their inputs to one latent vector ``z`` of ``ModelConfig.latent_dim`` features; the
affordance heads only ever see ``z``, so every variant is compared through the same heads.
"""

from __future__ import annotations

from typing import Literal

import torchvision
from torch import Tensor, nn

from perception.config import ModelConfig
from perception.models.geometric import GeometricFusion
from perception.models.transformer import GPT

BEV_CHANNELS = 3  # ground / obstacle / route target (perception.config.BEVConfig)
IMAGE_CHANNELS = 3


def resnet_names() -> tuple[str, ...]:
    """torchvision classification models with the ResNet layout (conv1 / bn1 / layer1..4) this module needs."""
    return tuple(n for n in torchvision.models.list_models(module=torchvision.models)
                 if n.startswith(("resnet", "resnext", "wide_resnet")))


class ResNetBranch(nn.Module):
    """Stem + the four stages of a torchvision ResNet, run stage by stage so fusion can sit in between.

    The torchvision module is kept whole as ``self.net`` (with ``fc`` replaced by an identity) so that a
    torchvision state dict loads into it by its own key names (:meth:`load_torchvision_state_dict`).
    Always built with ``weights=None``: this project never downloads weights.
    """

    def __init__(self, name: str, in_channels: int = IMAGE_CHANNELS, replace_conv1: bool = False) -> None:
        super().__init__()
        if name not in resnet_names():
            raise ValueError(f"unsupported backbone {name!r}; use one of {resnet_names()}")
        net = torchvision.models.get_model(name, weights=None)
        if replace_conv1:
            # A fresh stem convolution for the BEV: its channels are ground / obstacle / route, not RGB, so the
            # input channel count is set explicitly and the init follows torchvision's (kaiming, fan_out).
            old = net.conv1
            net.conv1 = nn.Conv2d(in_channels, old.out_channels, kernel_size=old.kernel_size, stride=old.stride,
                                  padding=old.padding, bias=False)
            nn.init.kaiming_normal_(net.conv1.weight, mode="fan_out", nonlinearity="relu")
        elif in_channels != net.conv1.in_channels:
            raise ValueError(f"{name} takes {net.conv1.in_channels} input channels; pass replace_conv1=True")
        net.fc = nn.Identity()
        self.net = net
        # Output channels of each stage = the last BatchNorm of its last block (BasicBlock bn2, Bottleneck bn3).
        self.channels: tuple[int, ...] = tuple(
            [m for m in getattr(net, f"layer{s + 1}")[-1].modules() if isinstance(m, nn.BatchNorm2d)][-1].num_features
            for s in range(4))

    def stem(self, x: Tensor) -> Tensor:
        net = self.net
        return net.maxpool(net.relu(net.bn1(net.conv1(x))))

    def stage(self, index: int, x: Tensor) -> Tensor:
        return getattr(self.net, f"layer{index + 1}")(x)

    def load_torchvision_state_dict(self, state_dict: dict[str, Tensor]) -> None:
        """Load a torchvision ResNet state dict (the classifier ``fc.*`` is dropped; everything else strict)."""
        self.net.load_state_dict({k: v for k, v in state_dict.items() if not k.startswith("fc.")}, strict=True)


def _projection(in_features: int, out_features: int) -> nn.Module:
    """Linear projection to the latent size, or nothing when the sizes already agree (ResNet-18/34: 512)."""
    return nn.Identity() if in_features == out_features else nn.Linear(in_features, out_features)


def _conv1x1(in_channels: int, out_channels: int) -> nn.Module:
    return nn.Identity() if in_channels == out_channels else nn.Conv2d(in_channels, out_channels, kernel_size=1)


class FusionBackbone(nn.Module):
    """Image ResNet + LiDAR ResNet with a fusion block after each of the four stages (TransFuser).

    Per stage ``s``: both feature maps are average-pooled to their token grids, the LiDAR grid is mapped to
    the image stage's channel count ``C_s`` (1x1 conv; identity for ResNet-18/34 pairs), the fusion block
    (:class:`GPT` for ``attention``, :class:`GeometricFusion` for ``geometric``) returns one grid per
    modality, the LiDAR one is mapped back to the LiDAR channel count, both are bilinearly upsampled to the
    stage resolution and added to the branches. After stage 4 each branch is globally average-pooled,
    projected to ``latent_dim`` if needed, and the two vectors are summed into ``z``.
    """

    def __init__(self, cfg: ModelConfig, fusion: Literal["attention", "geometric"] = "attention") -> None:
        super().__init__()
        self.image = ResNetBranch(cfg.image_backbone, IMAGE_CHANNELS)
        self.lidar = ResNetBranch(cfg.lidar_backbone, BEV_CHANNELS, replace_conv1=True)
        self.pool_image = nn.AdaptiveAvgPool2d(cfg.img_anchors)
        self.pool_lidar = nn.AdaptiveAvgPool2d(cfg.lidar_anchors)
        c_img, c_lidar = self.image.channels, self.lidar.channels
        self.lidar_to_image = nn.ModuleList(_conv1x1(cl, ci) for ci, cl in zip(c_img, c_lidar, strict=True))
        self.image_to_lidar = nn.ModuleList(_conv1x1(ci, cl) for ci, cl in zip(c_img, c_lidar, strict=True))
        if fusion == "attention":
            self.fusions = nn.ModuleList(
                GPT(c, cfg.n_head, cfg.block_exp, cfg.n_layer, cfg.img_anchors, cfg.lidar_anchors, cfg.dropout)
                for c in c_img)
        elif fusion == "geometric":
            self.fusions = nn.ModuleList(GeometricFusion(c, cfg.bev, cfg.img_anchors, cfg.lidar_anchors) for c in c_img)
        else:
            raise ValueError(f"fusion must be 'attention' or 'geometric', got {fusion!r}")
        self.image_proj = _projection(c_img[-1], cfg.latent_dim)
        self.lidar_proj = _projection(c_lidar[-1], cfg.latent_dim)

    def forward(self, image: Tensor, bev: Tensor) -> Tensor:
        img, lid = self.image.stem(image), self.lidar.stem(bev)
        for s, fusion in enumerate(self.fusions):
            img, lid = self.image.stage(s, img), self.lidar.stage(s, lid)
            img_grid, lid_grid = fusion(self.pool_image(img), self.lidar_to_image[s](self.pool_lidar(lid)))
            lid_grid = self.image_to_lidar[s](lid_grid)
            img = img + nn.functional.interpolate(img_grid, size=img.shape[2:], mode="bilinear", align_corners=False)
            lid = lid + nn.functional.interpolate(lid_grid, size=lid.shape[2:], mode="bilinear", align_corners=False)
        return self.image_proj(img.mean(dim=(2, 3))) + self.lidar_proj(lid.mean(dim=(2, 3)))


class ImageBackbone(nn.Module):
    """Camera-only encoder (CAL-style baseline): the image ResNet, global average pool, projection to z."""

    def __init__(self, cfg: ModelConfig) -> None:
        super().__init__()
        self.image = ResNetBranch(cfg.image_backbone, IMAGE_CHANNELS)
        self.image_proj = _projection(self.image.channels[-1], cfg.latent_dim)

    def forward(self, image: Tensor) -> Tensor:
        x = self.image.stem(image)
        for s in range(4):
            x = self.image.stage(s, x)
        return self.image_proj(x.mean(dim=(2, 3)))

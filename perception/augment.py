"""Seeded photometric augmentation of the camera composite (training only).

The data engine already varies sun, ambient light and tint per episode; jitter on top of that
keeps the image branch from keying on one town's exact colours, which is what zero-shot
evaluation on other towns punishes. Geometry is left alone on purpose: flips or shifts would
have to move the LiDAR BEV, the route channel and the signed lateral / angle labels with them.

The jitter runs on the normalised batch (it undoes and redoes the ImageNet normalisation) and
draws from a generator seeded per (step, rank), so a resumed run sees the same factors.
"""

from __future__ import annotations

import torch
from torch import Tensor

from perception.preprocess import IMAGENET_MEAN, IMAGENET_STD

# Luma weights of ITU-R BT.601, as torchvision's rgb_to_grayscale uses.
_LUMA = (0.299, 0.587, 0.114)


def photometric_jitter(images: Tensor, generator: torch.Generator, strength: float = 0.3) -> Tensor:
    """Per-sample brightness, contrast and saturation factors in ``[1 - strength, 1 + strength]``.

    ``images`` is a normalised ``(B, 3, H, W)`` batch; returns a new normalised batch.
    Written with tensor ops rather than ``torchvision.transforms.v2.ColorJitter`` because that
    transform draws one factor per call from the global RNG (one for the whole batch), while a
    per-sample factor from an explicit generator is what keeps batches both varied and reproducible.
    """
    if not 0.0 <= strength < 1.0:
        raise ValueError(f"photometric_jitter strength must be in [0, 1), got {strength}")
    batch = images.shape[0]
    mean = torch.tensor(IMAGENET_MEAN, dtype=images.dtype, device=images.device).view(1, 3, 1, 1)
    std = torch.tensor(IMAGENET_STD, dtype=images.dtype, device=images.device).view(1, 3, 1, 1)
    factors = 1.0 + strength * (2.0 * torch.rand(3, batch, generator=generator) - 1.0)
    brightness, contrast, saturation = (f.to(images.device, images.dtype).view(batch, 1, 1, 1) for f in factors)
    luma_w = torch.tensor(_LUMA, dtype=images.dtype, device=images.device).view(1, 3, 1, 1)
    rgb = images * std + mean
    rgb = (rgb * brightness).clamp(0.0, 1.0)
    gray_mean = (rgb * luma_w).sum(1, keepdim=True).mean((2, 3), keepdim=True)
    rgb = ((rgb - gray_mean) * contrast + gray_mean).clamp(0.0, 1.0)
    gray = (rgb * luma_w).sum(1, keepdim=True)
    rgb = ((rgb - gray) * saturation + gray).clamp(0.0, 1.0)
    return (rgb - mean) / std

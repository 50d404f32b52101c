"""The GPT fusion block of TransFuser (Chitta et al., 2022) with the token-reshape bug fixed.

One :class:`GPT` sits after every ResNet stage. It receives the image and LiDAR feature maps already
pooled to fixed token grids (``img_anchors`` and ``lidar_anchors``), lets every token of both
modalities attend to every other one, and returns two grids of the same shapes that the backbone
upsamples and adds back to its branches.

Why :func:`tokens_to_grid` exists as its own function: the original TransFuser 2022 code turned the
output tokens back into a feature map with ``x.view(B, -1, h, w)``. The tokens are laid out
``(B, h * w, C)`` (row-major over the grid, channels last), so that view reinterprets memory and
scatters channel ``c`` of token ``t`` to an unrelated spatial position (TransFuser issue #140).
The correct inverse of ``flatten(2).transpose(1, 2)`` is ``view(B, h, w, C).permute(0, 3, 1, 2)``;
both directions live here, next to each other, and a test pins token ``(i, j)`` to pixel ``(i, j)``.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import Tensor, nn


def grid_to_tokens(grid: Tensor) -> Tensor:
    """``(B, C, h, w)`` -> ``(B, h * w, C)``; token ``i * w + j`` is grid cell ``(i, j)``."""
    return grid.flatten(2).transpose(1, 2)


def tokens_to_grid(tokens: Tensor, height: int, width: int) -> Tensor:
    """Inverse of :func:`grid_to_tokens`: ``(B, h * w, C)`` -> ``(B, C, h, w)``.

    The explicit permute is the fix of TransFuser issue #140 (see the module docstring).
    """
    batch, n_tokens, channels = tokens.shape
    if n_tokens != height * width:
        raise ValueError(f"tokens_to_grid: {n_tokens} tokens do not fill a {height}x{width} grid")
    return tokens.reshape(batch, height, width, channels).permute(0, 3, 1, 2).contiguous()


class SelfAttention(nn.Module):
    """Multi-head self-attention over all tokens (no causal mask: fusion is not autoregressive).

    Written out (instead of ``nn.MultiheadAttention``) so the projections are plain ``nn.Linear``
    layers that :meth:`GPT._init_weights` initialises like TransFuser / minGPT; the attention itself
    uses ``scaled_dot_product_attention``, which picks a fused kernel on GPU.
    """

    def __init__(self, n_embd: int, n_head: int, attn_pdrop: float, resid_pdrop: float) -> None:
        super().__init__()
        if n_embd % n_head:
            raise ValueError(f"n_embd={n_embd} is not divisible by n_head={n_head}")
        self.n_head = n_head
        self.attn_pdrop = attn_pdrop
        self.qkv = nn.Linear(n_embd, 3 * n_embd)
        self.proj = nn.Linear(n_embd, n_embd)
        self.resid_drop = nn.Dropout(resid_pdrop)

    def forward(self, x: Tensor) -> Tensor:
        batch, n_tokens, channels = x.shape
        q, k, v = self.qkv(x).split(channels, dim=2)
        # (B, T, C) -> (B, heads, T, C / heads)
        q, k, v = (t.view(batch, n_tokens, self.n_head, channels // self.n_head).transpose(1, 2) for t in (q, k, v))
        y = F.scaled_dot_product_attention(q, k, v, dropout_p=self.attn_pdrop if self.training else 0.0)
        y = y.transpose(1, 2).reshape(batch, n_tokens, channels)
        return self.resid_drop(self.proj(y))


class Block(nn.Module):
    """Pre-LayerNorm transformer block: ``x + attn(ln(x))`` then ``x + mlp(ln(x))``.

    Pre-LN keeps the residual path an identity, which is what lets a freshly initialised fusion
    block start out as a small perturbation of the ResNet features instead of overwriting them.
    """

    def __init__(self, n_embd: int, n_head: int, block_exp: int, dropout: float) -> None:
        super().__init__()
        self.ln1 = nn.LayerNorm(n_embd)
        self.ln2 = nn.LayerNorm(n_embd)
        self.attn = SelfAttention(n_embd, n_head, dropout, dropout)
        self.mlp = nn.Sequential(
            nn.Linear(n_embd, block_exp * n_embd),
            nn.ReLU(inplace=True),  # TransFuser uses ReLU here (minGPT: GELU)
            nn.Linear(block_exp * n_embd, n_embd),
            nn.Dropout(dropout),
        )

    def forward(self, x: Tensor) -> Tensor:
        x = x + self.attn(self.ln1(x))
        return x + self.mlp(self.ln2(x))


class GPT(nn.Module):
    """Joint transformer over the pooled image and LiDAR token grids of one ResNet stage.

    ``forward`` takes the two grids ``(B, C, *img_anchors)`` and ``(B, C, *lidar_anchors)`` (both with
    the stage's channel count ``C``) and returns two grids of the same shapes.
    """

    def __init__(self, n_embd: int, n_head: int, block_exp: int, n_layer: int, img_anchors: tuple[int, int],
                 lidar_anchors: tuple[int, int], dropout: float) -> None:
        super().__init__()
        self.n_embd = n_embd
        self.img_anchors = tuple(img_anchors)
        self.lidar_anchors = tuple(lidar_anchors)
        self.n_img_tokens = img_anchors[0] * img_anchors[1]
        self.n_lidar_tokens = lidar_anchors[0] * lidar_anchors[1]
        # Learnable positional embedding, zero at init (TransFuser): it tells tokens apart by position and
        # by modality, since both grids share one sequence.
        self.pos_emb = nn.Parameter(torch.zeros(1, self.n_img_tokens + self.n_lidar_tokens, n_embd))
        self.drop = nn.Dropout(dropout)
        self.blocks = nn.Sequential(*(Block(n_embd, n_head, block_exp, dropout) for _ in range(n_layer)))
        self.ln_f = nn.LayerNorm(n_embd)
        self.apply(self._init_weights)

    @staticmethod
    def _init_weights(module: nn.Module) -> None:
        """minGPT / TransFuser init: linear weights N(0, 0.02), zero biases, unit LayerNorms."""
        if isinstance(module, nn.Linear):
            nn.init.normal_(module.weight, mean=0.0, std=0.02)
            if module.bias is not None:
                nn.init.zeros_(module.bias)
        elif isinstance(module, nn.LayerNorm):
            nn.init.ones_(module.weight)
            nn.init.zeros_(module.bias)

    def forward(self, image: Tensor, lidar: Tensor) -> tuple[Tensor, Tensor]:
        if tuple(image.shape[2:]) != self.img_anchors or tuple(lidar.shape[2:]) != self.lidar_anchors:
            raise ValueError(f"GPT expects grids {self.img_anchors} and {self.lidar_anchors}, got "
                             f"{tuple(image.shape[2:])} and {tuple(lidar.shape[2:])}")
        tokens = torch.cat((grid_to_tokens(image), grid_to_tokens(lidar)), dim=1)
        x = self.ln_f(self.blocks(self.drop(tokens + self.pos_emb)))
        img_tokens, lidar_tokens = x.split((self.n_img_tokens, self.n_lidar_tokens), dim=1)
        return (tokens_to_grid(img_tokens, *self.img_anchors), tokens_to_grid(lidar_tokens, *self.lidar_anchors))

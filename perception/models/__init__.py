"""Perception models: a TransFuser-style network from the composite camera (+ LiDAR BEV) to the 9 affordances.

Architecture (``build_model(ModelConfig) -> AffordanceNet``)
=============================================================

Inputs
    ``image`` (B, 3, H, W): the ImageNet-normalised 704x160 composite (left | front | right, 133 deg),
    resized to ``image_height x image_width`` (160x704 ``paper``, 64x352 ``cpu``).
    ``bev`` (B, 3, S, S): LiDAR bird's-eye view, channels ground / obstacle / route target
    (``perception.config.BEVConfig``; S = 256 ``paper``, 128 ``cpu``).

Backbone (TransFuser, Chitta et al. 2022)
    Image branch: torchvision ``cfg.image_backbone`` (ResNet-34 ``paper``, ResNet-18 ``cpu``), LiDAR branch:
    ResNet-18 with a fresh 3-channel ``conv1``; always ``weights=None`` (optional local weights via
    ``cfg.pretrained_weights``, loaded with ``torch.load(weights_only=True)``). After each of the four
    stages (64 / 128 / 256 / 512 channels) a fusion block sees both maps average-pooled to token grids
    (image ``img_anchors`` = 5x22 rows x cols, LiDAR ``lidar_anchors`` = 8x8) and returns one grid per
    modality, which is bilinearly upsampled to the stage resolution and added to its branch.
    The attention fusion (:class:`~perception.models.transformer.GPT`) concatenates the two token sets,
    adds a learnable zero-initialised positional embedding and runs ``n_layer`` pre-LayerNorm transformer
    blocks (``n_head`` heads, MLP expansion ``block_exp``, dropout, N(0, 0.02) init); tokens are put back
    into grids with an explicit permute (the fix of TransFuser issue #140). After stage 4 both branches
    are globally average-pooled, projected to ``latent_dim`` when needed and summed: ``z`` (B, 512).

Heads (:class:`~perception.models.heads.AffordanceHeads`)
    Nine ``Linear(512, head_hidden) -> ReLU -> Linear`` MLPs: ``red_light``, ``stop_sign``, ``hazard_stop``
    give 2 logits; ``lateral_distance`` and ``relative_angle`` a tanh in [-1, 1]; the four distances a
    sigmoid in [0, 1] (the dataset normalisation of ``data_engine.affordances``).

Output
    ``{"logits": {name: (B, 2)}, "regression": {name: (B,)}, "latent": (B, 512)}``.

Variants (``ModelConfig.variant``)
    ``transfuser``: as above.
    ``latent`` (Latent TransFuser): BEV channels 0/1 replaced in ``forward`` by a fixed row / column
    linspace(-1, 1) encoding; the route channel is kept.
    ``geometric`` (ContFuse-style, :mod:`perception.models.geometric`): the GPT is replaced by projection:
    each pooled BEV cell sums the image tokens at the composite pixels of K = 5 ground points (flat ground,
    the rig's three 60-deg pinhole cameras), each image cell sums the BEV tokens at the ground points of K = 5
    of its pixels (both directions), invalid samples masked out, then an MLP. Correspondences are buffers.
    ``image_only`` (CAL-style): the image branch, pooled and projected to 512, and the same heads.
"""

from perception.models.backbone import FusionBackbone, ImageBackbone, ResNetBranch
from perception.models.geometric import GeometricFusion
from perception.models.heads import AffordanceHeads
from perception.models.net import AffordanceNet, AffordanceOutput, bev_positional_encoding, build_model
from perception.models.transformer import GPT, grid_to_tokens, tokens_to_grid

__all__ = [
    "GPT",
    "AffordanceHeads",
    "AffordanceNet",
    "AffordanceOutput",
    "FusionBackbone",
    "GeometricFusion",
    "ImageBackbone",
    "ResNetBranch",
    "bev_positional_encoding",
    "build_model",
    "grid_to_tokens",
    "tokens_to_grid",
]

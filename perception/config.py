"""Typed, frozen configs of the perception package (saved next to every checkpoint and report)."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field, fields
from typing import Any, Literal

from data_engine.config_cli import option
from data_engine.config_io import DictConfig

VARIANTS = ("transfuser", "latent", "geometric", "image_only")
PRESETS = ("paper", "cpu")


@dataclass(frozen=True)
class BEVConfig(DictConfig):
    """LiDAR bird's-eye view: ``size`` x ``size`` cells over ``extent`` x ``extent`` metres.

    Orientation (documented contract, see ``perception/preprocess.py``): the grid covers
    x (forward) in [0, extent] and y (left) in [-extent/2, +extent/2] of the ego frame; row 0 is
    the far edge (x = extent), column 0 the left edge (y = +extent/2), so forward is up and the
    image is what a top-down view looks like. Channel 0: ground returns, 1: obstacle returns
    (counts clipped to ``hist_max_per_pixel`` and divided by it), 2: the route target point.
    """

    size: int = 256
    extent: float = 32.0
    hist_max_per_pixel: int = 5
    ground_height: float = 0.2  # returns below this height (ego frame, ground at z = 0) are ground
    target_radius_px: int = 5

    def __post_init__(self) -> None:
        if self.size < 8:
            raise ValueError(f"BEVConfig.size must be >= 8, got {self.size}")
        if self.extent <= 0:
            raise ValueError(f"BEVConfig.extent must be > 0, got {self.extent}")
        if self.hist_max_per_pixel < 1:
            raise ValueError(f"BEVConfig.hist_max_per_pixel must be >= 1, got {self.hist_max_per_pixel}")

    @property
    def resolution(self) -> float:
        return self.extent / self.size


@dataclass(frozen=True)
class ModelConfig(DictConfig):  # to_dict (asdict) / from_dict (config_io: bev and tuples rebuilt)
    """Network architecture. ``preset`` fills sizes: ``paper`` (GPU) or ``cpu`` (2 cores, < 1 h)."""

    variant: Literal["transfuser", "latent", "geometric", "image_only"] = "transfuser"
    preset: Literal["paper", "cpu"] = "paper"
    image_height: int = 160
    image_width: int = 704
    bev: BEVConfig = field(default_factory=BEVConfig)
    image_backbone: str = "resnet34"
    lidar_backbone: str = "resnet18"
    img_anchors: tuple[int, int] = (5, 22)
    lidar_anchors: tuple[int, int] = (8, 8)
    n_layer: int = 4
    n_head: int = 4
    block_exp: int = 4
    dropout: float = 0.1
    latent_dim: int = 512
    head_hidden: int = 128
    pretrained_weights: str | None = None  # optional local torchvision state dict path (no downloads)
    # Signal view (off by default): a strip of the front camera's upper rows, where signal heads 10-40 m ahead
    # are, cropped at (about) native resolution and stacked under the composite. ``signal_view_rows``: the crop
    # as fractions of the front camera height (top, bottom); ``signal_view_height``: the strip's rows in the
    # network input (its width is image_width), 0 = no strip. A lamp (0.32 m) 30 m ahead is 3.0 x 3.0 px in the
    # 320x160 camera (fx = 277 px); in the network input it is 1.5 x 1.2 px with the cpu preset's 64x352
    # composite, 2.4 x 2.4 px at --image-size 128x576, and 3.3 x 3.0 px in a 64-row signal view of rows
    # (0, 0.4) (scale 352/320 x 64/64); the paper preset's 160x704 keeps 3.0 x 3.0 px. Measured
    # (benchmarks/perception_lamp_pixels.py, town03, lamps ~28 m ahead): 12.2 lit pixels in the camera, 2.2 in
    # the cpu composite, 4.7 at 96x448, 7.8 at 128x576, 13.2 in the signal view strip.
    signal_view_height: int = 0
    signal_view_rows: tuple[float, float] = (0.0, 0.4)
    # Signal branch (off by default): feature channels of a small CNN of its own on the signal view strip whose
    # max- and mean-pooled features go to the red-light head beside the fused latent. The shared latent let the
    # red flag key on "standing at the line": on the v3 held-out frames a car standing at a green light was called
    # red in 59-75 % of the frames with the green lamp 40 px wide in the strip (reports/perception-v3-*), so the
    # lamp's colour gets a direct path (global max pooling keeps "a lit red blob anywhere in the strip").
    signal_branch: int = 0
    # Presence heads (off by default): beside each of the four distance heads a 2-logit "object within D" head
    # (cross-entropy, like the flags); the distance head is trained by MSE on the frames whose object is within D
    # only, and the output is D where presence < 0.5. One MSE over a target that is D for "nothing there" let the
    # vehicle head hedge: on the v4 held-out frames it read 61-81 % of the leads 10-25 m ahead as absent, its
    # frames with no lead at 29.0 m (median), and those misses are 62 % of its within-D MAE
    # (benchmarks/distance_detection.py).
    distance_presence: bool = False

    def __post_init__(self) -> None:
        if self.variant not in VARIANTS:
            raise ValueError(f"ModelConfig.variant must be one of {VARIANTS}, got {self.variant!r}")
        if self.preset not in PRESETS:
            raise ValueError(f"ModelConfig.preset must be one of {PRESETS}, got {self.preset!r}")
        if self.image_height % 32 or self.image_width % 32:
            raise ValueError(f"ModelConfig image size must be a multiple of 32, got {self.image_height}x"
                             f"{self.image_width}")
        if self.bev.size % 32:
            raise ValueError(f"ModelConfig.bev.size must be a multiple of 32, got {self.bev.size}")
        if self.signal_view_height < 0 or self.signal_view_height % 32:
            raise ValueError(f"ModelConfig.signal_view_height must be 0 (off) or a multiple of 32, got "
                             f"{self.signal_view_height}")
        top, bottom = self.signal_view_rows
        if not 0.0 <= top < bottom <= 1.0:
            raise ValueError(f"ModelConfig.signal_view_rows must be (top, bottom) fractions with 0 <= top < bottom "
                             f"<= 1, got {self.signal_view_rows}")
        if self.signal_branch < 0 or self.signal_branch % 4:
            raise ValueError(f"ModelConfig.signal_branch must be 0 (off) or a multiple of 4, got {self.signal_branch}")
        if self.signal_branch and not self.signal_view_height:
            raise ValueError("ModelConfig.signal_branch needs the signal view strip (signal_view_height > 0)")
        if self.signal_view_height and self.variant == "geometric":
            # Its fixed camera-to-BEV correspondences describe the composite only, not a stacked strip.
            raise ValueError("ModelConfig.signal_view_height: the geometric variant takes the composite only")

    @property
    def input_height(self) -> int:
        """Rows of the network's image input: the composite plus the optional signal view strip."""
        return self.image_height + self.signal_view_height

    def preprocessing_dict(self) -> dict[str, Any]:
        """What the cached tensors depend on (image sizes, signal view, BEV), not the network."""
        return {"image_height": self.image_height, "image_width": self.image_width,
                "signal_view_height": self.signal_view_height, "signal_view_rows": list(self.signal_view_rows),
                "bev": asdict(self.bev)}

    @staticmethod
    def from_preset(preset: str, variant: str = "transfuser", **overrides: Any) -> ModelConfig:
        """``paper``: 160x704 composite, 256x256 BEV, ResNet-34 / ResNet-18, 4 layers.
        ``cpu``: the composite resized to 64x352, 128x128 BEV over the same 32 m, ResNet-18 / ResNet-18,
        1 transformer layer with 2 heads, so a useful model trains on 2 cores in well under an hour."""
        if preset == "paper":
            base = ModelConfig(variant=variant, preset="paper")
        elif preset == "cpu":
            base = ModelConfig(variant=variant, preset="cpu", image_height=64, image_width=352,
                               bev=BEVConfig(size=128, target_radius_px=3), image_backbone="resnet18",
                               lidar_backbone="resnet18", img_anchors=(2, 11), lidar_anchors=(4, 4), n_layer=1,
                               n_head=2, head_hidden=64)
        else:
            raise ValueError(f"preset must be one of {PRESETS}, got {preset!r}")
        if not overrides:
            return base
        values = {f.name: getattr(base, f.name) for f in fields(base)} | overrides
        return ModelConfig(**values)


@dataclass(frozen=True)
class TrainConfig(DictConfig):
    """One training run (saved in the run's config.json and in every checkpoint).

    help / cli: the ``mtarl-perception train`` options (data_engine.config_cli derives them from these fields).
    """

    data: tuple[str, ...] = option(help="generation directories and/or shard roots")
    out: str = option(help="run directory (last.pt, best.pt, config.json, logs)")
    preset: Literal["paper", "cpu"] = option("cpu", "network sizes: paper (GPU) or cpu (2 cores)")
    variant: Literal["transfuser", "latent", "geometric", "image_only"] = option("transfuser", "architecture")
    # None: every town (of the split's train subset)
    train_towns: tuple[str, ...] | None = option(("town03",), "training towns (the CLI's default with --split: "
                                                 "every town of its train subset)", cli="--towns")
    # without a split file: scene_hash(episode) < val_fraction is validation
    val_fraction: float = option(0.1, "without --split: share of episodes validated on")
    split: str | None = option(None, "split manifest (mtarl-perception split): train on its 'train', validate on "
                                     "its 'val' subset")
    epochs: int = option(10, "passes over the training frames")
    max_steps: int | None = option(None, "optimiser steps in all (not given: --epochs decides)")
    batch_size: int = option(16, "frames per optimiser step (per process)")
    lr: float = option(3e-4, "AdamW learning rate")
    weight_decay: float = option(0.01, "AdamW weight decay")
    warmup_steps: int = option(50, "steps of linear learning-rate warm-up (then cosine decay)")
    grad_clip: float = option(1.0, "gradient norm clip")
    seed: int = option(0, "seed of initialisation, shuffling and augmentation")
    num_workers: int = option(0, "DataLoader worker processes")
    cache_dir: str | None = option(None, "on-disk cache of preprocessed tensors")
    ce_weight: float = option(1.0, "lambda of each categorical (CE) head")
    mse_weight: float = option(1.0, "lambda of each regression (MSE) head")
    # The lane heads' labels vary little in normalised units (x / 2 m, x / (pi/4)): at lambda 1 they made ~5 % of
    # the loss and the held-out lateral prediction shrank to a quarter of the truth (slope 0.26, perception-offsets
    # rebuild), which drove both agents off the lane on predicted observations.
    lane_weight: float = option(1.0, "extra factor on the lateral_distance and relative_angle MSE heads "
                                     "(times --mse-weight)")
    positive_class_weight: float | None = option(
        None, "CE weight of class 1 (not given: inverse frequency of the training set, clipped to [1, 10])")
    resume: bool = option(False, "continue the run in --out from its last.pt")
    # Fine-tuning (e.g. on added on-policy data): the weights only; optimiser, schedule and step start anew. The
    # checkpoint's model config must be this run's (same preset, variant and overrides).
    init_from: str | None = option(None, "start from this checkpoint's weights (fine-tuning; a new optimiser and "
                                         "schedule)")
    # An epoch of the paper plan's pool is ~100 min on 2 cores; a session that ends mid-epoch would lose it.
    checkpoint_every: int | None = option(None, "also write last.pt every N optimiser steps inside an epoch; "
                                                "--resume then continues from that batch (not given: epoch ends "
                                                "only)")
    # Keep BatchNorm layers on their running statistics. Standard for small per-device batches; it
    # also makes DDP on CPU exactly equal to one process (SyncBatchNorm is GPU-only).
    freeze_batchnorm: bool = option(False, "keep BatchNorm on running statistics")
    augment: bool = option(False, "photometric jitter of the composite (brightness, contrast, saturation), seeded")
    augment_strength: float = option(0.3, "jitter amplitude of --augment (perception/augment.py)")
    # Early stopping: end the run after this many epochs without a new best validation loss (None: never).
    # Together with --resume and a large --epochs this trains "for as long as it keeps improving".
    patience: int | None = option(None, "stop after this many epochs without a new best validation loss "
                                        "(not given: never)")
    # ModelConfig fields that differ from the preset; the CLI's --image-size / --signal-view-* fill it
    model_overrides: dict[str, Any] = field(default_factory=dict, metadata={"cli": None})

    def __post_init__(self) -> None:
        if self.checkpoint_every is not None and (isinstance(self.checkpoint_every, bool) or not isinstance(
                self.checkpoint_every, int) or self.checkpoint_every < 1):
            raise ValueError(f"TrainConfig.checkpoint_every must be an integer >= 1 (or None), got "
                             f"{self.checkpoint_every!r}")
        if not self.data:
            raise ValueError("TrainConfig.data needs at least one dataset path")
        if self.batch_size < 1:
            raise ValueError(f"TrainConfig.batch_size must be >= 1, got {self.batch_size}")
        if self.lr <= 0:
            raise ValueError(f"TrainConfig.lr must be > 0, got {self.lr}")
        if not 0.0 <= self.val_fraction < 1.0:
            raise ValueError(f"TrainConfig.val_fraction must be in [0, 1), got {self.val_fraction}")
        if self.epochs < 1:
            raise ValueError(f"TrainConfig.epochs must be >= 1, got {self.epochs}")
        if self.train_towns is not None and not self.train_towns:
            raise ValueError("TrainConfig.train_towns must name at least one town (or be None for all)")
        if self.patience is not None and self.patience < 1:
            raise ValueError(f"TrainConfig.patience must be >= 1 epochs (or None), got {self.patience}")
        if not 0.0 <= self.augment_strength < 1.0:
            raise ValueError(f"TrainConfig.augment_strength must be in [0, 1), got {self.augment_strength}")
        if not self.lane_weight > 0:
            raise ValueError(f"TrainConfig.lane_weight must be > 0, got {self.lane_weight}")

    def model_config(self) -> ModelConfig:
        return ModelConfig.from_preset(self.preset, self.variant, **self.model_overrides)

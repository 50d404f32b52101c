"""Training: multi-task CE + MSE, AdamW with warm-up + cosine schedule, checkpoints, resume, DDP.

Run single-process (``mtarl-perception train ...``) or multi-process / multi-node with
``torchrun --nproc-per-node N -m perception.cli train ...`` (DDP; gloo on CPU, NCCL on CUDA;
bf16 autocast on CUDA). Only rank 0 writes logs and checkpoints.
"""

from __future__ import annotations

import csv
import json
import logging
import math
import os
import time
from collections import deque
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F
from torch.utils.data import BatchSampler, DataLoader, DistributedSampler
from tqdm import tqdm

from data_engine.affordances import AFFORDANCE_INDEX, CATEGORICAL_NAMES, REGRESSION_NAMES, spec_as_dict
from perception.augment import photometric_jitter
from perception.config import ModelConfig, TrainConfig  # TrainConfig: here for the callers' imports

logger = logging.getLogger(__name__)
CHECKPOINT_FORMAT = "mtarl-perception/1"
LANE_HEADS = ("lateral_distance", "relative_angle")  # weighted by TrainConfig.lane_weight


# ---------------------------------------------------------------------- loss
def affordance_loss(outputs: dict, target: torch.Tensor, class_weights: dict[str, torch.Tensor],
                    ce_weight: float = 1.0, mse_weight: float = 1.0,
                    lane_weight: float = 1.0) -> tuple[torch.Tensor, dict[str, float]]:
    """sum_c lambda_c CE + sum_r lambda_r MSE over the 9 heads (targets normalised, spec order).

    lambda_r is ``mse_weight``, times ``lane_weight`` for the two lane heads (``LANE_HEADS``). A distance head with
    a presence head (``ModelConfig.distance_presence``: ``outputs["presence"]``) is trained by ``ce_weight`` x CE
    of "object within D" (normalised target < 1) plus ``mse_weight`` x MSE of its ungated output over the samples
    with the object within D (0 in a batch without any); its part is the sum of both.
    """
    parts: dict[str, torch.Tensor] = {}
    for name in CATEGORICAL_NAMES:
        y = target[:, AFFORDANCE_INDEX[name]].round().long()
        parts[name] = ce_weight * F.cross_entropy(outputs["logits"][name].float(), y, weight=class_weights.get(name))
    presence = outputs.get("presence", {})
    for name in REGRESSION_NAMES:
        y = target[:, AFFORDANCE_INDEX[name]]
        weight = mse_weight * (lane_weight if name in LANE_HEADS else 1.0)
        if name in presence:
            within = y < 1.0 - 1e-6  # min(d, D) / D: exactly 1 when nothing is within D
            raw = outputs["regression_raw"][name].float()
            mse = F.mse_loss(raw[within], y[within]) if bool(within.any()) else raw.sum() * 0.0
            parts[name] = weight * mse + ce_weight * F.cross_entropy(presence[name].float(), within.long())
        else:
            parts[name] = weight * F.mse_loss(outputs["regression"][name].float(), y)
    total = torch.stack(list(parts.values())).sum()
    return total, {k: float(v.detach()) for k, v in parts.items()}


def class_weights_from_targets(targets: np.ndarray, positive_weight: float | None) -> dict[str, torch.Tensor]:
    """Inverse-frequency CE weights (clipped to [1, 10]) unless a fixed positive-class weight is given."""
    out = {}
    for name in CATEGORICAL_NAMES:
        col = targets[:, AFFORDANCE_INDEX[name]] > 0.5 if len(targets) else np.zeros(0, bool)
        if positive_weight is not None:
            w = positive_weight
        else:
            frac = float(col.mean()) if len(col) else 0.5
            w = float(np.clip((1.0 - frac) / max(frac, 1e-6), 1.0, 10.0))
        out[name] = torch.tensor([1.0, w], dtype=torch.float32)
    return out


# ---------------------------------------------------------------------- checkpoints
class ResumableBatchSampler(BatchSampler):
    """torch's BatchSampler (the one ``DataLoader(batch_size=, sampler=)`` builds) that can leave out the first
    batches of its next pass: a run resumed inside an epoch skips the ones it trained on without loading them.
    ``len()`` stays the full epoch."""

    def __init__(self, sampler, batch_size: int, drop_last: bool) -> None:
        super().__init__(sampler, batch_size, drop_last)
        self._skip = 0

    def skip_next(self, batches: int) -> None:
        self._skip = int(batches)

    def __iter__(self) -> Iterator[list[int]]:
        skip, self._skip = self._skip, 0
        for k, batch in enumerate(super().__iter__()):
            if k >= skip:
                yield batch


def save_checkpoint(path: Path, model: torch.nn.Module, optimizer, scheduler, step: int, epoch: int,
                    train_cfg: TrainConfig, model_cfg: ModelConfig, best_val: float, class_weights: dict,
                    epochs_since_best: int = 0, batch_in_epoch: int = 0,
                    recent_losses: list[float] | None = None) -> None:
    """Atomic write (tmp + rename) so a crash never leaves a truncated checkpoint.

    ``epoch`` is the epoch to continue with; ``batch_in_epoch`` > 0 marks a checkpoint inside it (that many
    batches done). ``recent_losses``: the last epoch's worth of training losses (a run without validation
    frames validates on their mean). The torch RNG state (dropout) is saved so a resumed run draws what the
    uninterrupted one would have."""
    state = {
        "format": CHECKPOINT_FORMAT,
        "model": {k: v.detach().cpu() for k, v in _unwrap(model).state_dict().items()},
        "optimizer": optimizer.state_dict(),
        "scheduler": scheduler.state_dict(),
        "step": step,
        "epoch": epoch,
        "best_val": best_val,
        "epochs_since_best": epochs_since_best,
        "batch_in_epoch": batch_in_epoch,
        "recent_losses": list(recent_losses or []),
        "torch_rng": torch.get_rng_state(),
        # Configs as JSON strings: loadable with torch.load(weights_only=True).
        "model_config": json.dumps(model_cfg.to_dict()),
        "train_config": json.dumps(train_cfg.to_dict()),
        "affordance_spec": json.dumps(spec_as_dict()),
        "class_weights": {k: v.clone() for k, v in class_weights.items()},
    }
    tmp = path.with_suffix(path.suffix + ".tmp")
    torch.save(state, tmp)
    os.replace(tmp, path)


def load_checkpoint(path: Path, expected: ModelConfig | None = None) -> dict:
    """Load with ``weights_only=True``; reject a checkpoint whose model config differs from ``expected``."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"{path}: checkpoint not found")
    state = torch.load(path, map_location="cpu", weights_only=True)
    if not isinstance(state, dict) or state.get("format") != CHECKPOINT_FORMAT:
        raise ValueError(f"{path}: not an mta-rl perception checkpoint (format {CHECKPOINT_FORMAT} expected)")
    state["model_config"] = ModelConfig.from_dict(json.loads(state["model_config"]))
    state["train_config"] = json.loads(state["train_config"])
    state["affordance_spec"] = json.loads(state["affordance_spec"])
    if expected is not None and state["model_config"] != expected:
        theirs, ours = state["model_config"].to_dict(), expected.to_dict()
        diff = {k: (theirs[k], ours[k]) for k in ours if theirs.get(k) != ours[k]}
        raise ValueError(f"{path}: checkpoint model config does not match the requested one: "
                         f"{ {k: f'{a!r} (checkpoint) vs {b!r} (requested)' for k, (a, b) in diff.items()} }")
    return state


def _unwrap(model: torch.nn.Module) -> torch.nn.Module:
    return model.module if hasattr(model, "module") else model


# ---------------------------------------------------------------------- loop
def _dist() -> tuple[int, int, bool]:
    world = int(os.environ.get("WORLD_SIZE", "1"))
    rank = int(os.environ.get("RANK", "0"))
    return rank, world, world > 1


def build_datasets(cfg: TrainConfig, model_cfg: ModelConfig):
    from perception.data import AffordanceDataset, build_cache, episode_split, find_shards

    roots = find_shards(list(cfg.data))
    cache = Path(cfg.cache_dir) if cfg.cache_dir else None
    if cache is not None and _dist()[0] == 0:
        build_cache(roots, model_cfg, cache, workers=max(cfg.num_workers, 1))
    if cache is not None and _dist()[2] and torch.distributed.is_initialized():
        torch.distributed.barrier()  # other ranks read the cache rank 0 just wrote
    if cfg.split is not None:
        from perception.split import load_split

        split = load_split(cfg.split)
        train_filter, val_filter = split.filter("train"), split.filter("val")
        has_val = True
    else:
        from perception.split import split_named_by

        named = split_named_by(list(cfg.data))
        if named:  # the data was cut into a split by its plan: training beside it is probably a mistake
            manifest, sha = next(iter(named.items()))
            logger.warning("%s names split sha256 %s... (key 'split'); pass --split with that file to train on "
                           "its train subset (now: the --val-fraction hash over all episodes, test ones included)",
                           manifest, sha[:12])
        # The split hashes each episode's global identity; --seed only seeds the model and the sampler.
        train_filter, val_filter = episode_split(cfg.val_fraction)
        has_val = cfg.val_fraction > 0
    towns = tuple(cfg.train_towns) if cfg.train_towns is not None else None
    train = AffordanceDataset(roots, model_cfg, towns=towns, episode_filter=train_filter, cache_dir=cache)
    val = AffordanceDataset(roots, model_cfg, towns=towns, episode_filter=val_filter, cache_dir=cache) \
        if has_val else None
    if len(train) == 0:
        raise ValueError(f"{list(cfg.data)}: no training frames for towns {cfg.train_towns}"
                         + (f" in the train subset of {cfg.split}" if cfg.split else ""))
    return train, val


def _set_train_mode(model: torch.nn.Module, freeze_batchnorm: bool) -> None:
    model.train()
    if freeze_batchnorm:
        for module in model.modules():
            if isinstance(module, torch.nn.modules.batchnorm._BatchNorm):
                module.eval()


def evaluate_loss(model, loader, class_weights, cfg: TrainConfig, device) -> float:
    model.eval()
    total, n = 0.0, 0
    with torch.no_grad():
        for batch in loader:
            out = model(batch["image"].to(device), batch["bev"].to(device))
            loss, _ = affordance_loss(out, batch["target"].to(device), {k: v.to(device) for k, v in
                                                                      class_weights.items()}, cfg.ce_weight,
                                      cfg.mse_weight, cfg.lane_weight)
            total += float(loss) * len(batch["target"])
            n += len(batch["target"])
    _set_train_mode(model, cfg.freeze_batchnorm)
    return total / max(n, 1)


def train(cfg: TrainConfig) -> dict:
    """Train one run into ``cfg.out``: last.pt, best.pt, config.json, metrics.csv, TensorBoard events."""
    from perception.models import build_model

    rank, world, distributed = _dist()
    own_group = distributed and not torch.distributed.is_initialized()
    if own_group:
        backend = "nccl" if torch.cuda.is_available() else "gloo"
        torch.distributed.init_process_group(backend)
    device = torch.device(f"cuda:{int(os.environ.get('LOCAL_RANK', 0))}" if torch.cuda.is_available() else "cpu")
    torch.manual_seed(cfg.seed)
    out = Path(cfg.out)
    model_cfg = cfg.model_config()
    if rank == 0:
        out.mkdir(parents=True, exist_ok=True)
        split = None
        if cfg.split is not None:
            from perception.split import load_split

            split = load_split(cfg.split).describe()  # its sha256: which split file exactly
        (out / "config.json").write_text(json.dumps({"train": cfg.to_dict(), "model": model_cfg.to_dict(),
                                                     "split": split, "affordance_spec": spec_as_dict()}, indent=2))
    train_set, val_set = build_datasets(cfg, model_cfg)
    class_weights = class_weights_from_targets(train_set.targets(), cfg.positive_class_weight)
    model = build_model(model_cfg).to(device)
    if cfg.init_from is not None and not (cfg.resume and (out / "last.pt").exists()):
        init = load_checkpoint(Path(cfg.init_from), expected=model_cfg)
        model.load_state_dict(init["model"])
        logger.info("weights from %s (step %d)", cfg.init_from, int(init.get("step", 0)))
    optimizer = torch.optim.AdamW(model.parameters(), lr=cfg.lr, weight_decay=cfg.weight_decay)
    # DistributedSampler also for one process: N processes with batch b see exactly the samples that
    # one process with batch N*b sees, step by step (the DDP equivalence the tests check).
    sampler = DistributedSampler(train_set, num_replicas=world, rank=rank, shuffle=True, seed=cfg.seed,
                                 drop_last=len(train_set) >= cfg.batch_size * world)
    # The batch sampler DataLoader(batch_size=..., sampler=...) would build, able to skip a resumed epoch's done
    # batches without loading them.
    batches = ResumableBatchSampler(sampler, cfg.batch_size, drop_last=len(train_set) >= cfg.batch_size * world)
    loader = DataLoader(train_set, batch_sampler=batches, num_workers=cfg.num_workers,
                        persistent_workers=cfg.num_workers > 0)
    steps_per_epoch = max(len(loader), 1)
    total_steps = cfg.max_steps or cfg.epochs * steps_per_epoch

    def lr_factor(step: int) -> float:
        if step < cfg.warmup_steps:
            return (step + 1) / cfg.warmup_steps
        progress = (step - cfg.warmup_steps) / max(total_steps - cfg.warmup_steps, 1)
        return 0.05 + 0.95 * 0.5 * (1.0 + math.cos(math.pi * min(progress, 1.0)))

    scheduler = torch.optim.lr_scheduler.LambdaLR(optimizer, lr_factor)
    step, start_epoch, best_val, since_best = 0, 0, math.inf, 0
    resume_batch, resume_losses, resume_rng = 0, [], None
    last = out / "last.pt"
    if cfg.resume and last.exists():
        state = load_checkpoint(last, expected=model_cfg)
        model.load_state_dict(state["model"])
        optimizer.load_state_dict(state["optimizer"])
        scheduler.load_state_dict(state["scheduler"])
        step, start_epoch, best_val = int(state["step"]), int(state["epoch"]), float(state["best_val"])
        since_best = int(state.get("epochs_since_best", 0))
        resume_batch = int(state.get("batch_in_epoch", 0))
        resume_losses = [float(x) for x in state.get("recent_losses", [])]
        resume_rng = state.get("torch_rng")
        logger.info("resumed from %s at step %d (epoch %d%s)", last, step, start_epoch,
                    f", batch {resume_batch}" if resume_batch else "")
    if distributed:
        model = torch.nn.parallel.DistributedDataParallel(model)
    val_loader = DataLoader(val_set, batch_size=cfg.batch_size, shuffle=False) if val_set is not None and len(
        val_set) else None
    writer = None
    csv_file = None
    if rank == 0:
        try:
            from torch.utils.tensorboard import SummaryWriter

            writer = SummaryWriter(str(out / "tensorboard"))
        except ImportError:  # tensorboard is a runtime dependency; keep training if it is missing
            logger.warning("tensorboard not installed: CSV logs only")
        new_csv = not (out / "metrics.csv").exists()
        csv_file = open(out / "metrics.csv", "a", newline="")
        csv_writer = csv.writer(csv_file)
        if new_csv:
            csv_writer.writerow(["step", "epoch", "split", "loss", "lr", "seconds", *CATEGORICAL_NAMES,
                                 *REGRESSION_NAMES])
    autocast = torch.autocast("cuda", dtype=torch.bfloat16) if device.type == "cuda" else torch.autocast(
        "cpu", enabled=False)
    weights_dev = {k: v.to(device) for k, v in class_weights.items()}
    started = time.perf_counter()
    history = []  # this call's training losses (the result)
    recent = deque(resume_losses, maxlen=steps_per_epoch)  # the last epoch's worth, across resumes
    stopped_early = False
    try:
        _set_train_mode(model, cfg.freeze_batchnorm)
        for epoch in range(start_epoch, cfg.epochs):
            if cfg.patience is not None and since_best >= cfg.patience:  # also a resumed run that had stopped
                logger.info("no validation improvement for %d epochs: stopping at step %d", since_best, step)
                stopped_early = True
                break
            sampler.set_epoch(epoch)
            # A step-limited run (--max-steps) ends long before cfg.epochs: show the step budget instead.
            label = f"epoch {epoch + 1}/{cfg.epochs}" if cfg.max_steps is None else \
                f"epoch {epoch + 1}, step {step}/{total_steps}"
            skipped = resume_batch if epoch == start_epoch else 0
            batches.skip_next(skipped)
            done = skipped  # batches of this epoch behind us
            if resume_rng is not None and not skipped:
                torch.set_rng_state(resume_rng)  # at an epoch end: before the iterator draws its seed
            iterator = iter(loader)  # draws the DataLoader's base seed from the torch RNG
            if resume_rng is not None and skipped:
                torch.set_rng_state(resume_rng)  # inside an epoch: the saved state is past that draw
            resume_rng = None
            bar = tqdm(iterator, desc=label, disable=rank != 0, leave=False, initial=skipped,
                       total=steps_per_epoch)
            for batch in bar:
                if step >= total_steps:
                    break
                images = batch["image"]
                if cfg.augment:
                    # Seeded by (seed, step, rank): a resumed run replays the same factors; ranks draw their own.
                    generator = torch.Generator().manual_seed(cfg.seed * 1_000_003 + step * 97 + rank)
                    images = photometric_jitter(images, generator, cfg.augment_strength)
                with autocast:
                    outputs = model(images.to(device), batch["bev"].to(device))
                    loss, parts = affordance_loss(outputs, batch["target"].to(device), weights_dev, cfg.ce_weight,
                                                  cfg.mse_weight, cfg.lane_weight)
                optimizer.zero_grad(set_to_none=True)
                loss.backward()
                torch.nn.utils.clip_grad_norm_(model.parameters(), cfg.grad_clip)
                optimizer.step()
                scheduler.step()
                step += 1
                logged = loss.detach()
                if distributed:  # report the global-batch loss, not rank 0's share
                    torch.distributed.all_reduce(logged)
                    logged /= world
                history.append(float(logged))
                recent.append(float(logged))
                done += 1
                loss = logged
                if rank == 0:
                    lr = scheduler.get_last_lr()[0]
                    bar.set_postfix(loss=f"{float(loss):.4f}")
                    csv_writer.writerow([step, epoch, "train", f"{float(loss):.6f}", f"{lr:.3e}",
                                         f"{time.perf_counter() - started:.1f}",
                                         *[f"{parts[n]:.5f}" for n in (*CATEGORICAL_NAMES, *REGRESSION_NAMES)]])
                    if writer is not None:
                        writer.add_scalar("train/loss", float(loss), step)
                        writer.add_scalar("train/lr", lr, step)
                if (cfg.checkpoint_every is not None and step % cfg.checkpoint_every == 0 and step < total_steps
                        and done < steps_per_epoch and rank == 0):
                    csv_file.flush()
                    save_checkpoint(last, model, optimizer, scheduler, step, epoch, cfg, model_cfg, best_val,
                                    class_weights, since_best, batch_in_epoch=done, recent_losses=list(recent))
            val_loss = evaluate_loss(model, val_loader, class_weights, cfg, device) if val_loader is not None \
                else float(np.mean(recent))
            if rank == 0:
                csv_writer.writerow([step, epoch, "val", f"{val_loss:.6f}", "", f"{time.perf_counter() - started:.1f}"])
                csv_file.flush()
                if writer is not None:
                    writer.add_scalar("val/loss", val_loss, step)
            since_best = 0 if val_loss < best_val else since_best + 1  # the same on every rank
            if rank == 0:
                save_checkpoint(last, model, optimizer, scheduler, step, epoch + 1, cfg, model_cfg,
                                min(best_val, val_loss), class_weights, since_best, recent_losses=list(recent))
                if val_loss < best_val:
                    save_checkpoint(out / "best.pt", model, optimizer, scheduler, step, epoch + 1, cfg, model_cfg,
                                    val_loss, class_weights, 0)
            best_val = min(best_val, val_loss)
            if step >= total_steps:
                break
    finally:
        if csv_file is not None:
            csv_file.close()
        if writer is not None:
            writer.close()
        if own_group:
            # Meet before tearing down: a rank that destroys its group while the other is still inside
            # train() (rank 0 saving checkpoints) can hang gloo's teardown (pytorch/pytorch#75097).
            torch.distributed.barrier()
            torch.distributed.destroy_process_group()
    return {"steps": step, "best_val": best_val, "losses": history, "seconds": time.perf_counter() - started,
            "stopped_early": stopped_early,
            "train_frames": len(train_set), "val_frames": len(val_set) if val_set is not None else 0}

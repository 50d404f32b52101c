"""Perception speed: training samples/s of our network (incl. data loading from the cache) next to a
plain torchvision ResNet-34 (image) + ResNet-18 (BEV) forward/backward at the same input sizes, and
inference latency at batch 1 for both presets (the policy runs the frozen model every control step).

    .venv/bin/python benchmarks/perception_speed.py --data data/town03 --cache-dir data/cache
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import torch
import torchvision
from _common import write_result  # benchmarks/ is on sys.path when run as a script

from perception.config import ModelConfig
from perception.models import build_model
from perception.train import affordance_loss, class_weights_from_targets


def plain_backbones_step(cfg: ModelConfig, batch: int, steps: int) -> float:
    """samples/s of torchvision ResNet (image) + ResNet (BEV, 3 channels) forward + backward + AdamW step."""
    image_net = getattr(torchvision.models, cfg.image_backbone)(weights=None)
    lidar_net = getattr(torchvision.models, cfg.lidar_backbone)(weights=None)
    params = list(image_net.parameters()) + list(lidar_net.parameters())
    opt = torch.optim.AdamW(params, lr=1e-4)
    image = torch.randn(batch, 3, cfg.image_height, cfg.image_width)
    bev = torch.randn(batch, 3, cfg.bev.size, cfg.bev.size)
    for k in range(steps + 2):
        if k == 2:
            start = time.perf_counter()
        loss = image_net(image).mean() + lidar_net(bev).mean()
        opt.zero_grad()
        loss.backward()
        opt.step()
    return batch * steps / (time.perf_counter() - start)


def our_training_step(cfg: ModelConfig, batch: int, steps: int, loader=None) -> float:
    model = build_model(cfg)
    opt = torch.optim.AdamW(model.parameters(), lr=1e-4)
    weights = class_weights_from_targets(torch.zeros(0, 9).numpy(), 1.0)
    iterator = iter(loader) if loader is not None else None
    synthetic = {"image": torch.randn(batch, 3, cfg.image_height, cfg.image_width),
                 "bev": torch.rand(batch, 3, cfg.bev.size, cfg.bev.size), "target": torch.rand(batch, 9).round()}
    for k in range(steps + 2):
        if k == 2:
            start = time.perf_counter()
        if iterator is not None:
            try:
                data = next(iterator)
            except StopIteration:
                iterator = iter(loader)
                data = next(iterator)
        else:
            data = synthetic
        out = model(data["image"], data["bev"])
        loss, _ = affordance_loss(out, data["target"], weights)
        opt.zero_grad()
        loss.backward()
        opt.step()
    return batch * steps / (time.perf_counter() - start)


def forward_flops(cfg: ModelConfig) -> dict[str, float]:
    """Forward GFLOPs at batch 1 of ours and of the plain backbones (torch.utils.flop_counter).

    ``plain / ours`` is the speed ratio a FLOP-bound device would reach: the ceiling for
    ``ratio_synthetic`` that no implementation detail can lift above.
    """
    from torch.utils.flop_counter import FlopCounterMode

    image = torch.randn(1, 3, cfg.image_height, cfg.image_width)
    bev = torch.rand(1, 3, cfg.bev.size, cfg.bev.size)
    model = build_model(cfg).eval()
    with torch.no_grad(), FlopCounterMode(display=False) as ours:
        model(image, bev)
    plain_image = getattr(torchvision.models, cfg.image_backbone)(weights=None).eval()
    plain_lidar = getattr(torchvision.models, cfg.lidar_backbone)(weights=None).eval()
    with torch.no_grad(), FlopCounterMode(display=False) as plain:
        plain_image(image)
        plain_lidar(bev)
    ours_total, plain_total = ours.get_total_flops() / 1e9, plain.get_total_flops() / 1e9
    return {"ours_gflops": round(ours_total, 3), "plain_backbones_gflops": round(plain_total, 3),
            "flop_ceiling_ratio": round(plain_total / ours_total, 3)}


def latency_ms(cfg: ModelConfig, repeats: int = 20) -> float:
    model = build_model(cfg).eval()
    image = torch.randn(1, 3, cfg.image_height, cfg.image_width)
    bev = torch.rand(1, 3, cfg.bev.size, cfg.bev.size)
    with torch.no_grad():
        for _ in range(3):
            model(image, bev)
        start = time.perf_counter()
        for _ in range(repeats):
            model(image, bev)
    return 1000 * (time.perf_counter() - start) / repeats


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", nargs="*", default=None, help="shards for the data-loading path (optional)")
    parser.add_argument("--cache-dir", default=None)
    parser.add_argument("--batch", type=int, default=16)
    parser.add_argument("--steps", type=int, default=10)
    parser.add_argument("--presets", nargs="+", default=["cpu", "paper"])
    # One thread by default: on a shared CPU, torch's OpenMP threads spin-wait for each other and a 2-thread
    # run collapses (measured here at load ~10: 1.0 vs 9.1 samples/s for the plain backbones). Both sides use
    # the same setting, so the ratio stays fair; 0 keeps torch's default.
    parser.add_argument("--threads", type=int, default=1, help="torch threads for both sides (0: torch's default)")
    parser.add_argument("--out", default=str(Path(__file__).resolve().parent / "results" / "perception_speed.json"))
    args = parser.parse_args(argv)
    if args.threads > 0:
        torch.set_num_threads(args.threads)
    torch.manual_seed(0)
    results = {}
    for preset in args.presets:
        cfg = ModelConfig.from_preset(preset)
        steps = args.steps if preset == "cpu" else max(2, args.steps // 4)
        # Reference and ours alternate twice and the best of each counts, so neither pays the warm-up.
        floor = ours_synthetic = 0.0
        for _ in range(2):
            floor = max(floor, plain_backbones_step(cfg, args.batch, steps))
            ours_synthetic = max(ours_synthetic, our_training_step(cfg, args.batch, steps))
        row = {"plain_backbones_samples_per_s": round(floor, 2), "ours_synthetic_samples_per_s":
               round(ours_synthetic, 2), "ratio_synthetic": round(ours_synthetic / floor, 3),
               "latency_batch1_ms": round(latency_ms(cfg), 1), **forward_flops(cfg)}
        if args.data:
            from torch.utils.data import DataLoader

            from perception.data import AffordanceDataset, find_shards

            dataset = AffordanceDataset(find_shards(args.data), cfg,
                                        cache_dir=Path(args.cache_dir) if args.cache_dir else None)
            loader = DataLoader(dataset, batch_size=args.batch, shuffle=True, num_workers=1, persistent_workers=True)
            ours = our_training_step(cfg, args.batch, steps, loader)
            row.update(ours_with_data_samples_per_s=round(ours, 2), ratio_with_data=round(ours / floor, 3))
        results[preset] = row
        print(f"{preset}: {json.dumps(row)}", flush=True)
    write_result(args.out, {"torch": torch.__version__, "threads": torch.get_num_threads(), "batch": args.batch,
                            "steps": args.steps, "data": args.data, "results": results},
                 benchmark="perception_speed",
                 reference="plain torchvision image + BEV ResNets (the preset's backbones) forward + backward + AdamW "
                           "at the same input sizes and batch, alternated with ours twice in the same run, best of "
                           "each")
    return 0


if __name__ == "__main__":
    sys.exit(main())

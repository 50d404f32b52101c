"""Dataset reader over the data engine's LeRobot shards, with a preprocessed on-disk cache.

LeRobot's item path decodes one video frame per camera per item (seek + decode) and turns
numeric arrays into tensors with ``torch.tensor(list)`` per item; for (32, 1024) LiDAR range
images and three cameras that dominates training time. We instead read each shard once:
pyarrow columns -> numpy (no per-item conversion), each camera's mp4 decoded sequentially
with PyAV, then composite + LiDAR BEV precomputed and stored as uint8 ``.npy`` files that are
memory-mapped by every DataLoader worker (the optional cache directory; without one the
arrays stay in RAM). ``__getitem__`` is then two uint8 slices and a float conversion.
"""

from __future__ import annotations

import json
import logging
import os
import shutil
from pathlib import Path

import numpy as np
import torch
from torch.utils.data import Dataset
from tqdm import tqdm

from data_engine.affordances import AFFORDANCE_NAMES, normalise_vector
from data_engine.dataset.schema import CAMERA_KEYS, LIDAR_KEY, SIDECAR, find_shards
from perception.config import ModelConfig

logger = logging.getLogger(__name__)
CACHE_VERSION = 1
__all__ = ["AffordanceDataset", "build_cache", "episode_split", "find_shards", "load_shard", "preprocess_shard"]


def _read_column(files: list[Path], name: str) -> np.ndarray:
    import pyarrow.parquet as pq

    parts = []
    for path in files:
        column = pq.read_table(path, columns=[name]).column(0).combine_chunks()
        values = column
        while hasattr(values, "flatten") and not isinstance(values, np.ndarray):
            try:
                values = values.flatten()
            except (AttributeError, TypeError):
                break
        arr = np.asarray(values.to_numpy(zero_copy_only=False) if hasattr(values, "to_numpy") else values)
        parts.append(arr.reshape(len(column), -1) if arr.size != len(column) else arr)
    return np.concatenate(parts) if parts else np.zeros(0)


def _decode_videos(root: Path, key: str, episodes: list[dict], fps: int) -> list[np.ndarray]:
    """Frames (uint8 HxWx3) of each episode for one camera, decoded sequentially with PyAV."""
    import av

    info = json.loads((root / "meta" / "info.json").read_text())
    template = info["video_path"]
    decoded: dict[Path, list[tuple[float, np.ndarray]]] = {}
    out = []
    for ep in episodes:
        path = root / template.format(video_key=key, chunk_index=ep[f"videos/{key}/chunk_index"],
                                      file_index=ep[f"videos/{key}/file_index"])
        if path not in decoded:
            frames = []
            with av.open(str(path)) as container:
                for frame in container.decode(video=0):
                    frames.append((float(frame.time), frame.to_ndarray(format="rgb24")))
            decoded[path] = frames
        start = float(ep[f"videos/{key}/from_timestamp"])
        length = int(ep["length"])
        times = np.array([t for t, _ in decoded[path]])
        first = int(np.argmin(np.abs(times - start)))
        chunk = [img for _, img in decoded[path][first: first + length]]
        if len(chunk) != length:
            raise ValueError(f"{path}: episode {ep['episode_index']} needs {length} frames from t={start:.3f}s, "
                             f"found {len(chunk)} (run mtarl-data validate)")
        out.append(np.stack(chunk))
    return out


def preprocess_shard(root: Path, cfg: ModelConfig) -> dict[str, np.ndarray]:
    """Decode and preprocess one shard: uint8 images (N,3,H,W), uint8 BEV counts (N,3,S,S), targets."""
    import pyarrow.parquet as pq


    side = json.loads((root / SIDECAR).read_text())
    info = json.loads((root / "meta" / "info.json").read_text())
    fps = int(info["fps"])
    episodes = pq.read_table(sorted((root / "meta" / "episodes").rglob("*.parquet"))).to_pylist()
    episodes.sort(key=lambda e: e["episode_index"])
    data_files = sorted((root / "data").rglob("*.parquet"))
    order = np.concatenate([_read_column([f], "index") for f in data_files]).astype(np.int64).ravel()
    sort = np.argsort(order, kind="stable")
    affordances = _read_column(data_files, "observation.affordances").astype(np.float32)[sort]
    route = _read_column(data_files, "observation.route").astype(np.float32)[sort]
    episode_index = _read_column(data_files, "episode_index").astype(np.int64).ravel()[sort]
    shape = info["features"][LIDAR_KEY]["shape"]
    ranges = _read_column(data_files, LIDAR_KEY).astype(np.float32).reshape(-1, *shape)[sort]
    lidar = side["sensors"]["lidar"]
    elevations = np.asarray(lidar["elevations_rad"])
    azimuths = np.asarray(lidar["azimuths_rad"])
    mount = tuple(lidar["mount"])
    bev = np.stack([bev_counts_from_range_image(ranges[k], elevations, azimuths, mount, route[k, :2], cfg.bev)
                    for k in range(len(ranges))])
    cams = [np.concatenate(_decode_videos(root, key, episodes, fps)) for key in CAMERA_KEYS]
    width = side["generate_config"]["camera"]["composite_width"]
    images = np.stack([composite_uint8([cam[k] for cam in cams], width, (cfg.image_height, cfg.image_width))
                       for k in range(len(affordances))])
    towns = {e["episode_index"]: e["town"] for e in side["episodes"]}
    return {"images": images, "bev": bev, "affordances": affordances,
            "targets": normalise_vector(affordances).astype(np.float32), "episode": episode_index,
            "town": np.array([towns.get(int(e), "?") for e in episode_index])}


def bev_counts_from_range_image(range_image: np.ndarray, elevations: np.ndarray, azimuths: np.ndarray,
                                mount: tuple[float, float, float], target_point: np.ndarray,
                                cfg) -> np.ndarray:
    """The BEV as uint8 (clipped counts for channels 0/1, 0/1 for the target channel) for compact caching."""
    from perception.preprocess import bev_from_range_image

    bev = bev_from_range_image(range_image, elevations, azimuths, mount, target_point, cfg)
    scale = np.array([cfg.hist_max_per_pixel, cfg.hist_max_per_pixel, 1.0], dtype=np.float32)[:, None, None]
    return np.rint(bev * scale).astype(np.uint8)


def composite_uint8(images: list[np.ndarray], width: int, out_hw: tuple[int, int]) -> np.ndarray:
    """The camera composite as uint8 (3, H, W)."""
    from perception.preprocess import composite_tensor

    return np.rint(composite_tensor(images, width, out_hw) * 255.0).astype(np.uint8)


def _cache_key(cfg: ModelConfig) -> str:
    bev = cfg.bev
    return (f"v{CACHE_VERSION}-img{cfg.image_height}x{cfg.image_width}-bev{bev.size}-{bev.extent:g}m-"
            f"g{bev.ground_height:g}-t{bev.target_radius_px}-h{bev.hist_max_per_pixel}")


def _cache_target(root: Path, cfg: ModelConfig, cache_dir: Path) -> Path:
    import hashlib

    # Shard names repeat across generations (shard-000-0000 ...): key the cache by the resolved path.
    digest = hashlib.sha256(str(root.resolve()).encode()).hexdigest()[:12]
    return cache_dir / f"{root.parent.name}-{root.name}-{digest}" / _cache_key(cfg)


def _build_one(root: Path, cfg: ModelConfig, cache_dir: Path) -> int:
    return len(load_shard(root, cfg, cache_dir)["targets"])


def build_cache(roots: list[Path], cfg: ModelConfig, cache_dir: Path, workers: int = 0) -> int:
    """Preprocess every shard not yet cached, ``workers`` shards at a time; returns the frames cached.

    Decoding + BEV binning is single-threaded per shard, so on a fresh cache one process per core
    cuts the wait before the first step by about the core count.
    """
    todo = [r for r in roots if not (_cache_target(r, cfg, cache_dir) / "done.json").exists()]
    if not todo:
        return 0
    if workers <= 1 or len(todo) == 1:
        return sum(_build_one(r, cfg, cache_dir) for r in tqdm(todo, desc="cache", unit="shard", leave=False))
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    # spawn: the parent may hold torch / OpenMP thread pools, which fork does not copy safely.
    with ProcessPoolExecutor(max_workers=min(workers, len(todo)),
                             mp_context=multiprocessing.get_context("spawn")) as pool:
        futures = [pool.submit(_build_one, r, cfg, cache_dir) for r in todo]
        return sum(f.result() for f in tqdm(futures, desc="cache", unit="shard", leave=False))


def load_shard(root: Path, cfg: ModelConfig, cache_dir: Path | None) -> dict[str, np.ndarray]:
    """Preprocessed arrays of a shard, from the cache when present (memory-mapped)."""
    if cache_dir is None:
        return preprocess_shard(root, cfg)
    source = str(root.resolve())
    target = _cache_target(root, cfg, cache_dir)
    done = target / "done.json"
    if done.exists() and json.loads(done.read_text()).get("source") != source:
        shutil.rmtree(target)  # a different dataset at the same place: rebuild
    if not done.exists():
        arrays = preprocess_shard(root, cfg)
        tmp = target.with_name(target.name + ".partial")
        if tmp.exists():
            shutil.rmtree(tmp)
        tmp.mkdir(parents=True)
        for name, arr in arrays.items():
            np.save(tmp / f"{name}.npy", arr)
        (tmp / "done.json").write_text(json.dumps({"source": source, "frames": len(arrays["targets"])}))
        if target.exists():
            shutil.rmtree(target)
        os.replace(tmp, target)
    return {p.stem: np.load(p, mmap_mode="r") for p in target.glob("*.npy")}


class AffordanceDataset(Dataset):
    """Frames of one or many shards as (image, bev, target) tensors, filtered by town and episode."""

    def __init__(self, roots: list[Path], cfg: ModelConfig, towns: tuple[str, ...] | None = None,
                 episode_filter=None, cache_dir: Path | None = None) -> None:
        from perception.preprocess import IMAGENET_MEAN, IMAGENET_STD

        self.cfg = cfg
        self.parts: list[dict[str, np.ndarray]] = []
        index: list[tuple[int, int]] = []
        for part_id, root in enumerate(roots):
            arrays = load_shard(root, cfg, cache_dir)
            keep = np.ones(len(arrays["targets"]), dtype=bool)
            if towns is not None:
                keep &= np.isin(arrays["town"], list(towns))
            if episode_filter is not None:
                keep &= np.array([episode_filter(root.name, int(e)) for e in arrays["episode"]], dtype=bool)
            self.parts.append(arrays)
            index.extend((part_id, int(k)) for k in np.nonzero(keep)[0])
        self.index = index
        self._mean = torch.tensor(IMAGENET_MEAN, dtype=torch.float32).view(3, 1, 1)
        self._std = torch.tensor(IMAGENET_STD, dtype=torch.float32).view(3, 1, 1)
        self._bev_scale = 1.0 / cfg.bev.hist_max_per_pixel

    def __len__(self) -> int:
        return len(self.index)

    def __getitem__(self, i: int) -> dict[str, torch.Tensor]:
        part_id, k = self.index[i]
        part = self.parts[part_id]
        image = torch.from_numpy(np.array(part["images"][k], dtype=np.float32)).div_(255.0)
        image = (image - self._mean) / self._std
        bev = torch.from_numpy(np.array(part["bev"][k], dtype=np.float32))
        bev[:2].mul_(self._bev_scale)  # counts -> [0, 1] (TransFuser's hist_max_per_pixel)
        return {"image": image, "bev": bev, "target": torch.from_numpy(np.array(part["targets"][k]))}

    def targets(self) -> np.ndarray:
        return np.stack([np.asarray(self.parts[p]["targets"][k]) for p, k in self.index]) if self.index else \
            np.zeros((0, len(AFFORDANCE_NAMES)), np.float32)


def episode_split(val_fraction: float, seed: int):
    """Deterministic split by episode: a hash of (shard, episode, seed) puts an episode in val or train."""
    import hashlib

    def is_val(shard: str, episode: int) -> bool:
        digest = hashlib.sha256(f"{shard}/{episode}/{seed}".encode()).digest()
        return int.from_bytes(digest[:4], "little") / 2**32 < val_fraction

    return (lambda shard, ep: not is_val(shard, ep)), is_val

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

import hashlib
import json
import logging
import os
import shutil
from collections.abc import Callable
from pathlib import Path

import numpy as np
import torch
from torch.utils.data import Dataset
from tqdm import tqdm

from data_engine.affordances import AFFORDANCE_NAMES, normalise_vector
from data_engine.dataset.schema import (
    CAMERA_KEYS,
    LIDAR_KEY,
    MANIFEST,
    SIDECAR,
    STATE_NAMES,
    is_dataset_root,
    list_shards,
)
from data_engine.dataset.schema import find_shards as _find_generation_shards
from perception.config import ModelConfig
from perception.episodes import EpisodeInfo, shard_episodes, shard_fingerprint

logger = logging.getLogger(__name__)
CACHE_VERSION = 2  # 2: content-keyed entries, frame_index and speed arrays
__all__ = ["AffordanceDataset", "build_cache", "episode_split", "find_shards", "load_shard", "preprocess_shard"]
EpisodeFilter = Callable[[EpisodeInfo], bool]


def find_shards(paths: list[str | Path]) -> list[Path]:
    """Finished shard roots of shard roots, generation directories, or a data root holding generations
    (e.g. ``data/paper`` of a plan: every subdirectory with a ``manifest.json``, sorted)."""
    expanded: list[Path] = []
    for raw in paths:
        path = Path(raw)
        if path.is_dir() and not is_dataset_root(path) and not list_shards(path):
            generations = sorted(p for p in path.iterdir() if p.is_dir() and (p / MANIFEST).is_file())
            expanded.extend(generations or [path])
        else:
            expanded.append(path)
    return _find_generation_shards(expanded)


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
    """Decode and preprocess one shard: uint8 images (N,3,H,W), uint8 BEV counts (N,3,S,S), targets, and per
    frame its shard-local ``episode``, ``frame_index`` (order within the episode), ``town`` and ``speed`` (m/s)."""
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
    state = _read_column(data_files, "observation.state").astype(np.float32)[sort]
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
    images = np.stack([network_image_uint8([cam[k] for cam in cams], width, cfg) for k in range(len(affordances))])
    towns = {e["episode_index"]: e["town"] for e in side["episodes"]}
    # Frames are in global index order, so the k-th frame of an episode is its k-th occurrence.
    frame_index = np.zeros(len(episode_index), dtype=np.int64)
    for ep in np.unique(episode_index):
        mask = episode_index == ep
        frame_index[mask] = np.arange(int(mask.sum()))
    speed_column = STATE_NAMES.index("speed")
    return {"images": images, "bev": bev, "affordances": affordances,
            "targets": normalise_vector(affordances).astype(np.float32), "episode": episode_index,
            "frame_index": frame_index, "speed": state.reshape(len(state), -1)[:, speed_column].astype(np.float32),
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


def network_image_uint8(images: list[np.ndarray], width: int, cfg: ModelConfig) -> np.ndarray:
    """The network's image input (composite + optional signal view) as uint8 (3, input_height, W)."""
    from perception.preprocess import network_image

    return np.rint(network_image(images, width, cfg) * 255.0).astype(np.uint8)


def _cache_key(cfg: ModelConfig) -> str:
    """Readable prefix + a hash of every preprocessing setting (a new option can never alias an old entry)."""
    digest = hashlib.sha256(json.dumps([CACHE_VERSION, cfg.preprocessing_dict()], sort_keys=True).encode())
    return (f"v{CACHE_VERSION}-img{cfg.input_height}x{cfg.image_width}-bev{cfg.bev.size}-"
            f"{digest.hexdigest()[:12]}")


def _cache_target(root: Path, cfg: ModelConfig, cache_dir: Path, fingerprint: str | None = None) -> Path:
    """``<cache>/<shard>-<content fingerprint>/<preprocessing key>``.

    Keyed by the shard's content (``perception.episodes.shard_fingerprint``: seeds, frame counts, code
    version, file sizes), not its path: a dataset regenerated in place gets a new entry, and copies of
    one dataset share one.
    """
    fingerprint = fingerprint or shard_fingerprint(root)["sha256"]
    return cache_dir / f"{root.name}-{fingerprint[:16]}" / _cache_key(cfg)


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
    fingerprint = shard_fingerprint(root)["sha256"]
    target = _cache_target(root, cfg, cache_dir, fingerprint)
    done = target / "done.json"
    if done.exists() and json.loads(done.read_text()).get("fingerprint") != fingerprint:
        shutil.rmtree(target)  # a prefix collision or an entry of an older cache format: rebuild
    if not done.exists():
        arrays = preprocess_shard(root, cfg)
        tmp = target.with_name(target.name + ".partial")
        if tmp.exists():
            shutil.rmtree(tmp)
        tmp.mkdir(parents=True)
        for name, arr in arrays.items():
            np.save(tmp / f"{name}.npy", arr)
        (tmp / "done.json").write_text(json.dumps({"fingerprint": fingerprint, "source": source,
                                                   "preprocessing": cfg.preprocessing_dict(),
                                                   "frames": len(arrays["targets"])}))
        if target.exists():
            shutil.rmtree(target)
        os.replace(tmp, target)
    return {p.stem: np.load(p, mmap_mode="r") for p in target.glob("*.npy")}


class AffordanceDataset(Dataset):
    """Frames of one or many shards as (image, bev, target) tensors, filtered by town and episode.

    ``episode_filter`` gets each episode's :class:`~perception.episodes.EpisodeInfo` (global identity,
    town, seed, ...), never a shard-local index. ``episodes[i]`` is the EpisodeInfo of sample ``i``'s
    episode; :meth:`frame_table` lists the kept samples with their metadata.
    """

    def __init__(self, roots: list[Path], cfg: ModelConfig, towns: tuple[str, ...] | None = None,
                 episode_filter: EpisodeFilter | None = None, cache_dir: Path | None = None) -> None:
        from perception.preprocess import IMAGENET_MEAN, IMAGENET_STD

        self.cfg = cfg
        self.roots = [Path(r) for r in roots]
        self.parts: list[dict[str, np.ndarray]] = []
        self.part_episodes: list[dict[int, EpisodeInfo]] = []
        index: list[tuple[int, int]] = []
        for part_id, root in enumerate(self.roots):
            arrays = load_shard(root, cfg, cache_dir)
            episodes = {e.local_index: e for e in shard_episodes(root)}
            keep = np.ones(len(arrays["targets"]), dtype=bool)
            if towns is not None:
                keep &= np.isin(arrays["town"], list(towns))
            if episode_filter is not None:
                chosen = {k for k, e in episodes.items() if episode_filter(e)}
                keep &= np.isin(np.asarray(arrays["episode"]), sorted(chosen))
            self.parts.append(arrays)
            self.part_episodes.append(episodes)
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

    def episode_of(self, i: int) -> EpisodeInfo:
        part_id, k = self.index[i]
        return self.part_episodes[part_id][int(self.parts[part_id]["episode"][k])]

    def episode_ids(self) -> set[str]:
        return {self.episode_of(i).episode_id for i in range(len(self.index))}

    def raw_frame(self, i: int) -> tuple[np.ndarray, np.ndarray]:
        """Sample ``i`` as stored: image uint8 (3, H, W) and BEV counts uint8 (3, S, S) (galleries)."""
        part_id, k = self.index[i]
        return np.asarray(self.parts[part_id]["images"][k]), np.asarray(self.parts[part_id]["bev"][k])

    def frame_table(self) -> dict[str, np.ndarray]:
        """Per kept sample, in dataset order: ``episode_id``, ``frame_index``, ``town``, ``vehicles``, ``speed``
        (m/s), ``fps`` (recorded frames per second), the episode's weather (``weather.<field>`` for its scalar
        fields, and ``weather.sun_elevation_deg``), ``affordances`` (N, 9, physical units as recorded) and, when
        every episode recorded it, ``lane_change`` (bool: the frame is inside a lane-change blend of the route)."""
        cols: dict[str, list] = {"episode_id": [], "frame_index": [], "town": [], "vehicles": [], "speed": [],
                                 "fps": []}
        weather: dict[str, list] = {}
        affordances = []
        lane_change: list[bool] | None = []
        for i, (part_id, k) in enumerate(self.index):
            part = self.parts[part_id]
            ep = self.episode_of(i)
            cols["episode_id"].append(ep.episode_id)
            cols["frame_index"].append(int(part["frame_index"][k]))
            if lane_change is not None and ep.lane_change_frames is None:
                lane_change = None  # an episode recorded before the field: no column at all
            elif lane_change is not None:
                lane_change.append(int(part["frame_index"][k]) in ep.lane_change_frames)
            cols["town"].append(ep.town)
            cols["vehicles"].append(ep.vehicles)
            cols["speed"].append(float(part["speed"][k]))
            cols["fps"].append(ep.fps)
            for name, value in ep.weather.items():
                if isinstance(value, int | float):
                    weather.setdefault(f"weather.{name}", []).append(float(value))
            sun = ep.weather.get("sun_direction")
            if isinstance(sun, list | tuple) and len(sun) == 3:  # unit vector toward the sun: z = sin(elevation)
                elevation = float(np.degrees(np.arcsin(np.clip(float(sun[2]), -1.0, 1.0))))
                weather.setdefault("weather.sun_elevation_deg", []).append(elevation)
            affordances.append(np.asarray(part["affordances"][k]))
        out = {k: np.asarray(v) for k, v in cols.items()}
        out |= {k: np.asarray(v, dtype=np.float64) for k, v in weather.items() if len(v) == len(self.index)}
        out["affordances"] = np.stack(affordances) if affordances else np.zeros((0, len(AFFORDANCE_NAMES)))
        if lane_change is not None and len(lane_change) == len(self.index):
            out["lane_change"] = np.asarray(lane_change, dtype=bool)
        return out


SPLIT_SALT = "mtarl-split/1"


def scene_hash(scene_key: str, salt: str = SPLIT_SALT) -> float:
    """Uniform in [0, 1): the first 8 bytes of ``sha256("<salt>|<scene key>")``, big-endian, / 2**64.

    The one hash every split of this package uses (``episode_split`` and ``perception/split.py``).
    """
    digest = hashlib.sha256(f"{salt}|{scene_key}".encode()).digest()
    return int.from_bytes(digest[:8], "big") / 2**64


def episode_split(val_fraction: float) -> tuple[EpisodeFilter, EpisodeFilter]:
    """(train, val) filters without a split file: an episode is in val iff ``scene_hash(scene_key) <
    val_fraction``. It depends on the episode's global identity only (town, density, episode seed), never on
    shard names, positions or the training seed, so re-recordings of a scene stay on one side. Prefer a split
    manifest (``mtarl-perception split``), which is also stratified by town."""

    def is_val(episode: EpisodeInfo) -> bool:
        return scene_hash(episode.scene_key) < val_fraction

    return (lambda episode: not is_val(episode)), is_val

"""Global identities of recorded episodes and content fingerprints of data engine shards.

Shard directory names (``shard-000-0000``) and shard-local episode indices repeat in every
generation, so neither can name an episode nor key a cache. Two things here can:

* :class:`EpisodeInfo`, read from a shard's sidecar (``meta/mtarl.json``). ``scene_key`` =
  ``<town>/v<vehicles>/s<episode seed>`` names the *scene*: the data engine derives the world,
  sensor and expert seeds of an episode from its seed alone, so the same key is the same drive
  (possibly recorded longer or with other sensors). The train / val / test split hashes it
  (``perception/split.py``), so an episode cannot be in training in one generation and in the test
  set in another. ``episode_id`` = ``<scene_key>/r<recording hash>`` names the *recording*: the
  recording hash covers what changes the frames (cameras, LiDAR, frames per episode, record rate,
  pedestrians, weather mode, expert, codec, data engine version) and nothing about the layout
  (output path, workers, shard sizes, generation seed), so the same recording has the same id
  wherever it is stored.
* :func:`shard_fingerprint`: the content of a shard (code version, episodes with seeds and frame
  counts, recording config, the size of every file). The preprocessing cache is keyed by it, and
  ``metrics.json`` records it, so a regenerated dataset at the same path is never mistaken for
  the old one.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from data_engine.dataset.schema import SIDECAR, read_json

FINGERPRINT_FORMAT = "mtarl-shard-fingerprint/1"
LAYOUT_KEYS = frozenset({"out", "towns", "episodes", "vehicles", "workers", "episodes_per_shard", "seed", "mcap",
                         "resume", "shard_index", "num_shards"})
"""GenerateConfig fields that say where episodes go, not what a frame looks like (left out of the recording hash)."""


def _sha256_json(obj: Any) -> str:
    return hashlib.sha256(json.dumps(obj, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


def _read_sidecar(root: Path) -> dict[str, Any]:
    path = Path(root) / SIDECAR
    try:
        return read_json(path)
    except FileNotFoundError as exc:
        raise FileNotFoundError(f"{path}: missing (not a finished data engine shard)") from exc


def recording_config(sidecar: dict[str, Any]) -> dict[str, Any]:
    """The generate config without its layout keys, plus the data engine version: what shapes the frames."""
    config = {k: v for k, v in (sidecar.get("generate_config") or {}).items() if k not in LAYOUT_KEYS}
    return config | {"code_version": sidecar.get("code_version")}


@dataclass(frozen=True)
class EpisodeInfo:
    """One recorded episode: its global identity and what the breakdowns group by."""

    episode_id: str  # <scene_key>/r<recording hash>, unique per recording
    scene_key: str  # <town>/v<vehicles>/s<seed>: what the split hashes
    town: str
    vehicles: int
    seed: int
    frames: int
    shard: str  # the shard directory (resolved), for messages only
    local_index: int  # episode_index inside the shard
    fps: float = 2.0  # recorded frames per second
    weather: dict[str, Any] = field(default_factory=dict, compare=False)
    scenario: Any = field(default=None, compare=False)  # the expert's scenario record, when the data engine wrote it
    # recorded frames inside a lane-change blend of the route; None: data written before the field existed
    lane_change_frames: tuple[int, ...] | None = field(default=None, compare=False)


def scene_key(town: str, vehicles: int, seed: int) -> str:
    return f"{town}/v{int(vehicles)}/s{int(seed)}"


def shard_episodes(root: Path) -> list[EpisodeInfo]:
    """The episodes of one shard in ``episode_index`` order, from its sidecar."""
    root = Path(root)
    side = _read_sidecar(root)
    recording = _sha256_json(recording_config(side))[:10]
    out = []
    for k, ep in enumerate(side.get("episodes", [])):
        try:
            town, vehicles, seed, frames = str(ep["town"]), int(ep["vehicles"]), int(ep["seed"]), int(ep["frames"])
        except KeyError as exc:
            raise ValueError(f"{root / SIDECAR}: episode {k} has no {exc.args[0]!r} field") from exc
        key = scene_key(town, vehicles, seed)
        out.append(EpisodeInfo(f"{key}/r{recording}", key, town, vehicles, seed, frames, str(root.resolve()),
                               int(ep.get("episode_index", k)), float(side.get("fps", 2.0)),
                               dict(ep.get("weather") or {}), ep.get("scenario"),
                               None if ep.get("lane_change_frames") is None else
                               tuple(int(f) for f in ep["lane_change_frames"])))
    out.sort(key=lambda e: e.local_index)
    return out


def shard_fingerprint(root: Path) -> dict[str, Any]:
    """Content fingerprint of a shard: ``{"sha256": ..., "frames": ..., "episodes": ..., ...}``.

    Hashes the code version, every episode's (index, town, vehicles, seed, frames), the recording
    config and the relative path and size of every file of the shard. Cheap (one JSON read and a
    ``stat`` per file), and any regeneration that changes a seed, a frame count, a sensor setting or
    a single encoded video changes it. The shard's location is not part of it: a copy has the same
    fingerprint and shares its cache entry.
    """
    root = Path(root)
    side = _read_sidecar(root)
    episodes = [[int(e.get("episode_index", k)), str(e["town"]), int(e["vehicles"]), int(e["seed"]), int(e["frames"])]
                for k, e in enumerate(side.get("episodes", []))]
    files = {str(p.relative_to(root)): p.stat().st_size for p in sorted(root.rglob("*")) if p.is_file()}
    body = {"format": FINGERPRINT_FORMAT, "code_version": side.get("code_version"), "episodes": episodes,
            "recording": recording_config(side), "files": files}
    return {"sha256": _sha256_json(body), "shard": root.name, "code_version": side.get("code_version"),
            "episodes": len(episodes), "frames": sum(e[4] for e in episodes), "bytes": sum(files.values())}


def data_fingerprint(roots: list[Path]) -> dict[str, Any]:
    """Fingerprint of a set of shards (order-independent): a combined sha256 plus each shard's entry."""
    shards = sorted((shard_fingerprint(r) for r in roots), key=lambda f: f["sha256"])
    return {"sha256": _sha256_json([s["sha256"] for s in shards]), "shards": len(shards),
            "episodes": sum(s["episodes"] for s in shards), "frames": sum(s["frames"] for s in shards),
            "per_shard": shards}

"""The train / val / test split of a perception dataset, by episode, stratified by town, as a file.

``mtarl-perception split --data DIR... --out split.json`` writes the manifest; training and the
benchmark read it (``--split split.json --subset train|val|test|zero_shot``), so every run uses
the same episodes. The split is fixed by a documented hash:

1. Every episode has a scene key ``<town>/v<vehicles>/s<episode seed>``
   (``perception.episodes``): the data engine derives the whole drive from that seed, so
   re-recordings of one scene (longer, other sensors) share the key and land in the same subset.
2. ``u = scene_hash(key) = int.from_bytes(sha256("mtarl-split/1|" + key)[:8], "big") / 2**64``.
3. Towns named in ``zero_shot_towns`` go whole to the ``zero_shot`` subset (never trained on).
4. Within every other town (the stratum), scenes are sorted by ``u`` (ties by key); the first
   ``round(test_fraction * n)`` are ``test``, the next ``round(val_fraction * n)`` are ``val``, the
   rest ``train``, where ``n`` is the town's number of scenes. A town with at least 3 scenes gets at
   least one test and one val scene when the fraction is > 0, so every town is in every subset.

The rank, not a threshold, keeps the per-town fractions exact. Adding episodes to a town can
therefore move existing ones between subsets: the file, not a rerun, is what pins a split, and a
run records the split's sha256. Episodes absent from the file belong to no subset.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
from collections import defaultdict
from collections.abc import Mapping
from dataclasses import asdict, dataclass
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from data_engine.config_cli import option
from data_engine.config_io import config_from_dict
from perception.data import SPLIT_SALT, find_shards, scene_hash
from perception.episodes import EpisodeInfo, data_fingerprint, shard_episodes

logger = logging.getLogger(__name__)
SPLIT_FORMAT = "mtarl-perception-split/1"
SUBSETS = ("train", "val", "test", "zero_shot")
HASH_RULE = ("u = int.from_bytes(sha256('mtarl-split/1|' + scene_key)[:8], 'big') / 2**64; scene_key = "
             "'<town>/v<vehicles>/s<episode seed>'; per town, scenes sorted by (u, key): the first "
             "round(test_fraction * n) test, the next round(val_fraction * n) val, the rest train (at least one "
             "test / val scene for n >= 3); zero_shot_towns whole to zero_shot")


@dataclass(frozen=True)
class SplitConfig:
    val_fraction: float = option(0.1, "fraction of each town's episodes in the validation subset")
    test_fraction: float = option(0.1, "fraction of each town's episodes in the held-out test subset")
    zero_shot_towns: tuple[str, ...] = option((), "towns held out whole (subset zero_shot), never trained on")
    # The documented hash salt: changing it reshuffles every split, so it is not a command-line option.
    salt: str = option(SPLIT_SALT, "salt of the episode hash that assigns subsets", cli=None)

    def __post_init__(self) -> None:
        for name in ("val_fraction", "test_fraction"):
            value = getattr(self, name)
            if not 0.0 <= value < 1.0:
                raise ValueError(f"SplitConfig.{name} must be in [0, 1), got {value}")
        if self.val_fraction + self.test_fraction >= 1.0:
            raise ValueError(f"SplitConfig: val_fraction + test_fraction must be < 1, got "
                             f"{self.val_fraction + self.test_fraction}")
        if not self.salt:
            raise ValueError("SplitConfig.salt must be a non-empty string")

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @staticmethod
    def from_dict(data: dict[str, Any]) -> SplitConfig:
        return config_from_dict(SplitConfig, data)  # unknown keys: ValueError naming them; lists -> tuples


def _quota(fraction: float, n: int) -> int:
    if fraction <= 0.0 or n == 0:
        return 0
    return max(round(fraction * n), 1 if n >= 3 else 0)


def assign_subsets(episodes: list[EpisodeInfo], config: SplitConfig) -> dict[str, str]:
    """``scene_key -> subset`` by the module docstring's rule (pure function of the keys and the config)."""
    scenes_by_town: dict[str, set[str]] = defaultdict(set)
    for episode in episodes:
        scenes_by_town[episode.town].add(episode.scene_key)
    out: dict[str, str] = {}
    for town, scenes in sorted(scenes_by_town.items()):
        if town in config.zero_shot_towns:
            out |= dict.fromkeys(scenes, "zero_shot")
            continue
        ranked = sorted(scenes, key=lambda key: (scene_hash(key, config.salt), key))
        n_test = _quota(config.test_fraction, len(ranked))
        n_val = min(_quota(config.val_fraction, len(ranked)), max(len(ranked) - n_test - 1, 0))
        for rank, key in enumerate(ranked):
            out[key] = "test" if rank < n_test else "val" if rank < n_test + n_val else "train"
    return out


def make_split(data: list[str | Path], config: SplitConfig, keep: Mapping[str, str] | None = None) -> dict[str, Any]:
    """The split manifest (a JSON-ready dict) of every finished shard under ``data``.

    ``keep``: ``episode_id -> subset`` of an earlier split; those episodes keep their subset and only the others
    are ranked by the rule (per town, among themselves): a split extended by new data (perception.plan
    ``extends``)."""
    roots = find_shards(list(data))
    episodes = [e for root in roots for e in shard_episodes(root)]
    if not episodes:
        raise ValueError(f"{[str(d) for d in data]}: no episodes found")
    unknown = sorted(set(config.zero_shot_towns) - {e.town for e in episodes})
    if unknown:
        raise ValueError(f"--zero-shot-towns {unknown}: no such town in the data (towns: "
                         f"{sorted({e.town for e in episodes})})")
    keep = dict(keep or {})
    by_scene = assign_subsets([e for e in episodes if e.episode_id not in keep], config)
    subsets = {e.episode_id: keep[e.episode_id] if e.episode_id in keep else by_scene[e.scene_key] for e in episodes}
    rows, seen = [], {}
    for e in episodes:
        if e.episode_id in seen:
            logger.warning("episode %s is recorded twice (%s and %s); both copies are listed", e.episode_id,
                           seen[e.episode_id], e.shard)
        seen[e.episode_id] = e.shard
        rows.append({"episode_id": e.episode_id, "scene_key": e.scene_key, "town": e.town, "vehicles": e.vehicles,
                     "seed": e.seed, "frames": e.frames, "subset": subsets[e.episode_id]})
    rows.sort(key=lambda r: (r["town"], r["subset"], r["episode_id"]))
    counts: dict[str, dict[str, dict[str, int]]] = {}
    for row in rows:
        cell = counts.setdefault(row["town"], {}).setdefault(row["subset"], {"episodes": 0, "frames": 0})
        cell["episodes"] += 1
        cell["frames"] += row["frames"]
    totals = {s: {"episodes": sum(c.get(s, {}).get("episodes", 0) for c in counts.values()),
                  "frames": sum(c.get(s, {}).get("frames", 0) for c in counts.values())} for s in SUBSETS}
    fingerprint = data_fingerprint(roots)
    return {"format": SPLIT_FORMAT, "config": config.to_dict(), "hash_rule": HASH_RULE,
            "data": [str(d) for d in data], "data_fingerprint": {k: v for k, v in fingerprint.items()
                                                                 if k != "per_shard"},
            "counts": counts, "totals": totals, "episodes": rows,
            "created_utc": datetime.now(UTC).isoformat(timespec="seconds")}


def write_split(manifest: dict[str, Any], path: Path) -> Path:
    """Atomic write (temp file + rename)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(manifest, indent=1) + "\n")
    os.replace(tmp, path)
    return path


def stamp_generations(split_path: Path, generation_dirs: list[Path]) -> list[Path]:
    """Write the split into each generation's ``manifest.json`` (key ``split``): the split file (relative path
    and sha256), its config and hash rule, and the subset of every episode of that generation, so the dataset
    itself says which split it was cut into. Under the generation's manifest lock, atomically; a generation
    that is regenerated or resumed rewrites its manifest without the key (the old split no longer describes
    it) until the plan writes the split again. Returns the manifests stamped."""
    from data_engine.dataset.generate import manifest_lock
    from data_engine.dataset.schema import MANIFEST
    from data_engine.jsonio import write_json

    split_path = Path(split_path)
    split = load_split(split_path)
    stamped = []
    for gen in map(Path, generation_dirs):
        manifest_path = gen / MANIFEST
        if not manifest_path.is_file():
            continue
        episodes = {e.episode_id: split.subsets.get(e.episode_id) for root in find_shards([gen])
                    for e in shard_episodes(root)}
        counts = {s: sum(1 for v in episodes.values() if v == s) for s in SUBSETS}
        entry = {"file": os.path.relpath(split_path.resolve(), gen.resolve()), "sha256": split.sha256,
                 "format": SPLIT_FORMAT, "hash_rule": HASH_RULE, "config": split.config.to_dict(),
                 "episode_counts": counts, "episodes": dict(sorted(episodes.items()))}
        with manifest_lock(gen):  # the lock generate.update_manifest writes under
            manifest = json.loads(manifest_path.read_text())
            write_json(manifest_path, manifest | {"split": entry})
        stamped.append(manifest_path)
    return stamped


def split_named_by(data: list[str | Path]) -> dict[str, str]:
    """``{manifest path: split sha256}`` of the generations under ``data`` whose manifest names a split."""
    from data_engine.dataset.schema import MANIFEST

    out = {}
    for raw in data:
        path = Path(raw)
        candidates = [path] + ([p for p in sorted(path.iterdir()) if p.is_dir()] if path.is_dir() else [])
        for gen in candidates:
            manifest_path = gen / MANIFEST
            if manifest_path.is_file():
                entry = json.loads(manifest_path.read_text()).get("split")
                if isinstance(entry, dict) and "sha256" in entry:
                    out[str(manifest_path)] = str(entry["sha256"])
    return out


@dataclass(frozen=True)
class Split:
    """A loaded split manifest: ``subset_of(episode)``, ``filter(subset)`` and its file's ``sha256``."""

    path: str
    sha256: str
    config: SplitConfig
    subsets: dict[str, str]  # episode_id -> subset
    episode_towns: dict[str, str]  # episode_id -> town

    def subset_of(self, episode: EpisodeInfo) -> str | None:
        return self.subsets.get(episode.episode_id)

    def filter(self, subset: str):
        if subset not in SUBSETS:
            raise ValueError(f"subset must be one of {SUBSETS}, got {subset!r}")
        return lambda episode: self.subsets.get(episode.episode_id) == subset

    def towns(self, subset: str) -> list[str]:
        return sorted({self.episode_towns[eid] for eid, s in self.subsets.items() if s == subset})

    def describe(self) -> dict[str, Any]:
        return {"path": self.path, "sha256": self.sha256, "config": self.config.to_dict()}


def load_split(path: str | Path) -> Split:
    path = Path(path)
    try:
        raw = path.read_bytes()
    except FileNotFoundError as exc:
        raise FileNotFoundError(f"{path}: split manifest not found (write one with mtarl-perception split)") from exc
    try:
        data = json.loads(raw)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: not valid JSON ({exc})") from exc
    if not isinstance(data, dict) or data.get("format") != SPLIT_FORMAT:
        raise ValueError(f"{path}: field 'format' must be {SPLIT_FORMAT!r} (a file of mtarl-perception split)")
    try:
        subsets = {str(row["episode_id"]): str(row["subset"]) for row in data["episodes"]}
        towns = {str(row["episode_id"]): str(row["town"]) for row in data["episodes"]}
    except (KeyError, TypeError) as exc:
        raise ValueError(f"{path}: field 'episodes' must be a list of {{episode_id, town, subset, ...}} rows") from exc
    bad = sorted({s for s in subsets.values() if s not in SUBSETS})
    if bad:
        raise ValueError(f"{path}: unknown subsets {bad} (expected {SUBSETS})")
    return Split(str(path), hashlib.sha256(raw).hexdigest(), SplitConfig.from_dict(data.get("config", {})), subsets,
                 towns)

"""Validation of a generation directory: manifest.json against the shards on disk, then every shard."""

from __future__ import annotations

from pathlib import Path

from data_engine.dataset.check_shard import check_shard
from data_engine.dataset.report import Collector, load_json
from data_engine.dataset.schema import (
    INFO,
    MANIFEST,
    MANIFEST_FORMAT,
    PARTIAL_SUFFIX,
    SHARD_RE,
    SIDECAR,
    list_shards,
    read_json,
    shard_complete,
)
from data_engine.dataset.sidecar import sensor_mismatch


def check_generation(out: Path, col: Collector) -> None:
    """Manifest vs shards on disk first (cheap, explains later shard problems), then every shard in full."""
    manifest_path = out / MANIFEST
    manifest = load_json(manifest_path, col) if manifest_path.exists() else None
    if not manifest_path.exists():
        col.problem(manifest_path, "missing (a generation directory needs its manifest; rewrite it with --resume)")
    listed: list[str] = []
    if manifest is not None:
        listed = _check_manifest(out, manifest_path, manifest, col)
    on_disk = list_shards(out)
    for shard in on_disk:
        if shard.name in listed:
            continue
        if shard_complete(shard):
            col.problem(shard, f"complete shard is not listed in {manifest_path} (expected every finished shard "
                               "in the manifest; rewrite it with --resume)")
        else:
            col.problem(shard, f"shard directory is incomplete (expected {INFO} and {SIDECAR}; finished shards are "
                               f"renamed from {PARTIAL_SUFFIX} only when complete)")
    for partial in sorted(out.glob(f"shard-*{PARTIAL_SUFFIX}")):
        base = partial.name.removesuffix(PARTIAL_SUFFIX)
        if partial.name not in listed and base not in listed:
            col.warning(partial, "unfinished shard (interrupted generation; not part of the dataset, --resume redoes "
                                 "it)")
    finished = [shard for shard in on_disk if shard_complete(shard)]
    sidecars = []
    for shard in finished:
        try:
            sidecars.append((shard / SIDECAR, read_json(shard / SIDECAR)))
        except (OSError, ValueError):
            pass  # reported by the shard check
    mismatch = sensor_mismatch(sidecars)
    if mismatch is not None:
        col.problem(out, mismatch)
    for shard in finished:  # incomplete ones are reported above; their contents are not the dataset
        check_shard(shard, col, expected_name=shard.name)


def _check_manifest(out: Path, path: Path, manifest: dict, col: Collector) -> list[str]:
    """Returns the shard names the manifest lists; reports every disagreement with the shards on disk."""
    if manifest.get("format") != MANIFEST_FORMAT:
        col.problem(path, f"format is {manifest.get('format')!r}, expected {MANIFEST_FORMAT!r}")
    entries = manifest.get("shards")
    if not isinstance(entries, list):
        col.problem(path, "'shards' is missing or not a list")
        return []
    names: list[str] = []
    episode_owner: dict[int, str] = {}
    for k, entry in enumerate(entries):
        if not isinstance(entry, dict) or not isinstance(entry.get("name"), str):
            col.problem(path, f"shards[{k}] has no 'name'")
            continue
        name = entry["name"]
        if name in names:
            col.problem(path, f"shard {name} is listed twice")
        names.append(name)
        for ep in entry.get("episodes", []):
            if ep in episode_owner:
                col.problem(path, f"episode {ep} is listed in both {episode_owner[ep]} and {name} (expected each "
                                  "episode in one shard)")
            episode_owner.setdefault(ep, name)
        _check_manifest_entry(out, path, entry, col)
    for key, value in (("episodes", sum(len(e.get("episodes", [])) for e in entries if isinstance(e, dict))),
                       ("frames", sum(int(e.get("frames", 0)) for e in entries if isinstance(e, dict)))):
        if manifest.get(key) != value:
            col.problem(path, f"'{key}' is {manifest.get(key)!r}, expected {value} (the sum over its shards)")
    for key in ("towns", "densities"):
        union = sorted({v for e in entries if isinstance(e, dict) for v in e.get(key, [])})
        if manifest.get(key) != union:
            col.problem(path, f"'{key}' is {manifest.get(key)!r}, expected {union} (the union over its shards)")
    return names


def _check_manifest_entry(out: Path, path: Path, entry: dict, col: Collector) -> None:
    name = entry["name"]
    shard = out / name
    if name.endswith(PARTIAL_SUFFIX) or not SHARD_RE.match(name):
        col.problem(path, f"lists {name!r}, expected a finished shard name shard-WWW-IIII")
        return
    if not shard.is_dir():
        partial = out / (name + PARTIAL_SUFFIX)
        if partial.is_dir():
            col.problem(partial, f"shard {name} listed in {path} is unfinished (only {partial.name} exists)")
        else:
            col.problem(shard, f"shard listed in {path} is missing")
        return
    if not shard_complete(shard):
        missing = [p for p in (INFO, SIDECAR) if not (shard / p).is_file()]
        col.problem(shard, f"shard listed in {path} is incomplete (missing {', '.join(missing)})")
        return
    try:
        info = read_json(shard / INFO)
        side = read_json(shard / SIDECAR)
    except (OSError, ValueError):
        return  # reported by the shard check
    if entry.get("frames") != info.get("total_frames"):
        col.problem(path, f"shard {name}: frames {entry.get('frames')!r}, expected {info.get('total_frames')!r} "
                          f"(total_frames of {shard / INFO})")
    listed_eps = entry.get("episodes", [])
    if len(listed_eps) != info.get("total_episodes"):
        col.problem(path, f"shard {name}: {len(listed_eps)} episodes, expected {info.get('total_episodes')!r} "
                          f"(total_episodes of {shard / INFO})")
    side_eps = side.get("episodes", [])
    if isinstance(side_eps, list) and all(isinstance(e, dict) for e in side_eps):
        for key, side_key in (("episodes", "episode"), ("seeds", "seed")):
            expected = [e.get(side_key) for e in side_eps]
            if entry.get(key) != expected:
                col.problem(path, f"shard {name}: {key} {entry.get(key)!r}, expected {expected} (from "
                                  f"{shard / SIDECAR})")
    for key in ("towns", "densities"):
        if entry.get(key) != side.get(key):
            col.problem(path, f"shard {name}: {key} {entry.get(key)!r}, expected {side.get(key)!r} (from "
                              f"{shard / SIDECAR})")

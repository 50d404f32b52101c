"""``mtarl-data generate``: expert driving -> sharded LeRobot v3.0 datasets (+ optional mcap logs).

Layout of a generation (``--out DIR``)::

    DIR/manifest.json                 shards, seeds, towns, densities, config, code version
    DIR/shard-<worker>-<index>/       one LeRobot root per worker and shard (finalised)
    DIR/shard-<worker>-<index>.partial/   a shard that was interrupted (never valid; --resume removes it)
    DIR/mcap/episode-<global>.mcap    with --mcap

Every shard is written under a ``.partial`` name and renamed only after ``finalize()`` and
its sidecar/card succeed, so a crash or Ctrl-C leaves finished shards valid and the
unfinished one clearly marked. Shards are planned up front from the seed (episode ->
worker -> shard), so ``--resume`` only redoes missing shards and never duplicates episodes,
and ``--shard-index i --num-shards n`` runs slice i of the same plan on another machine.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import logging
import multiprocessing as mp
import multiprocessing.queues
import os
import queue
import shutil
import time
from collections.abc import Iterator, Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any, Protocol

import numpy as np
from tqdm import tqdm

import data_engine
from data_engine.affordances import spec_as_dict
from data_engine.config_io import config_from_dict
from data_engine.dataset.columns import class_balance
from data_engine.dataset.config import GenerateConfig, tiny_config
from data_engine.dataset.episode import EpisodeRunner, frame_vectors, mcap_record
from data_engine.dataset.files import staged_dir
from data_engine.dataset.libav import quiet_libav
from data_engine.dataset.mcap_log import EpisodeMcapWriter, SensorLayout
from data_engine.dataset.plan import EpisodeSpec, ShardSpec, plan_shards
from data_engine.dataset.schema import (
    MANIFEST,
    PARTIAL_SUFFIX,
    ROBOT_TYPE,
    SIDECAR,
    build_features,
    list_shards,
    repo_id_for,
    shard_complete,
)
from data_engine.expert import ExpertConfig
from data_engine.jsonio import dumps, write_json
from data_engine.sim.towns import load_town, town_label

logger = logging.getLogger(__name__)


# ---------------------------------------------------------------------- shards
def _task_text(spec: EpisodeSpec) -> str:
    return f"drive {town_label(spec.town)} with {spec.vehicles} vehicles (episode {spec.episode})"


def write_shard(config: GenerateConfig, shard: ShardSpec, runner: EpisodeRunner, position: int = 0) -> dict:
    """Record one shard under ``<name>.partial`` and rename it when complete; returns its manifest entry."""
    from data_engine.dataset.card import write_card

    final = Path(config.out) / shard.name
    if final.exists():
        raise FileExistsError(f"{final}: shard already exists (generate() skips finished shards)")
    with staged_dir(final) as partial:
        episodes_meta, affordances = _record_episodes(config, shard, runner, partial, position)
        sidecar = _shard_sidecar(config, shard, runner, episodes_meta, affordances)
        (partial / SIDECAR).write_text(dumps(sidecar))
        write_card(partial, sidecar, affordances)
    return {"name": shard.name, "worker": shard.worker, "index": shard.index,
            "episodes": [e["episode"] for e in episodes_meta], "seeds": [e["seed"] for e in episodes_meta],
            "towns": sidecar["towns"], "densities": sidecar["densities"], "frames": len(affordances)}


def _record_episodes(config: GenerateConfig, shard: ShardSpec, runner: EpisodeRunner, root: Path,
                     position: int) -> tuple[list[dict], np.ndarray]:
    """Drive and record the shard's episodes into a new LeRobot root; returns the episode entries and affordances."""
    import datasets
    from lerobot.configs import RGBEncoderConfig
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    quiet_libav()  # libx264 / the mp4 muxer print per-file messages otherwise (LeRobot restores libav's logging)
    datasets.disable_progress_bars()  # LeRobot's per-episode datasets.map bar ("Map: 100% ...") under our own
    out = Path(config.out)
    features = build_features(config.camera, config.lidar)
    dataset = LeRobotDataset.create(repo_id_for(shard.name), fps=config.fps, features=features, root=root,
                                    robot_type=ROBOT_TYPE, use_videos=True, video_backend="pyav",
                                    rgb_encoder=RGBEncoderConfig(vcodec=config.vcodec, crf=config.crf, g=2,
                                                                 preset=config.preset),
                                    image_writer_threads=1, encoder_threads=1,
                                    # Frames go straight to one encoder thread per camera (no PNG round trip);
                                    # a deep queue so a busy core never makes lerobot drop a frame.
                                    streaming_encoding=True, encoder_queue_maxsize=512)
    episodes_meta = []
    affordances: list[np.ndarray] = []
    total = len(shard.episodes) * config.frames_per_episode
    bar = tqdm(total=total, desc=shard.name, unit="frame", position=position, leave=False, mininterval=1.0)
    try:
        for k, spec in enumerate(shard.episodes):
            mcap_writer = None
            if config.mcap:
                mcap_writer = EpisodeMcapWriter(out / "mcap" / f"episode-{spec.episode:06d}.mcap", spec, config.fps,
                                                layout=SensorLayout.from_configs(config.camera, config.lidar))
            task = _task_text(spec)

            def on_frame(frame: dict, sensors, world, events, task=task, mcap_writer=mcap_writer) -> None:
                frame["task"] = task
                affordances.append(frame["observation.affordances"])
                if mcap_writer is not None:
                    mcap_writer.write_record(mcap_record(frame, sensors, world, mcap_writer.frames, events))
                dataset.add_frame(frame)

            try:
                meta = runner.run(spec, on_frame, bar)
            finally:
                if mcap_writer is not None:
                    mcap_writer.close()
            # With several workers the cores are taken: encode the cameras one after another.
            dataset.save_episode(parallel_encoding=config.workers == 1)
            meta["episode_index"] = k
            episodes_meta.append(meta)
    finally:
        bar.close()
        dataset.finalize()  # always: parquet footers are only written here
    staging = root / "images"  # LeRobot's PNG staging area, empty once the videos are encoded
    if staging.is_dir() and not any(p.is_file() for p in staging.rglob("*")):
        shutil.rmtree(staging)
    return episodes_meta, np.array(affordances)


def _shard_sidecar(config: GenerateConfig, shard: ShardSpec, runner: EpisodeRunner, episodes_meta: list[dict],
                   affordances: np.ndarray) -> dict[str, Any]:
    """``meta/mtarl.json``: provenance, episodes, maps, sensors, the affordance spec and the class balance."""
    # One rig for the whole shard (the sensors come from the config, whatever the town and density);
    # the world differs per episode, so each episode entry carries its own world config.
    _, rig, _ = runner.get(shard.episodes[0].town, shard.episodes[0].vehicles)
    return {
        "code_version": data_engine.code_version(),
        "generator": "mtarl-data generate",
        "shard": shard.name, "worker": shard.worker, "index": shard.index,
        "episodes": episodes_meta,
        "towns": sorted({e["town"] for e in episodes_meta}),
        "densities": sorted({e["vehicles"] for e in episodes_meta}),
        "fps": config.fps, "record_every": config.record_every,
        "map": {name: load_town(name).summary() for name in sorted({e["town"] for e in episodes_meta})},
        "sensors": rig.metadata(),
        "affordance_spec": spec_as_dict(),
        "generate_config": config.to_dict(),
        "class_balance": class_balance(affordances),
    }


# ---------------------------------------------------------------------- orchestration
def _single_threaded_libraries() -> None:
    """One worker per core: keep torch / OpenMP from spawning a thread per core in every worker."""
    import torch

    torch.set_num_threads(1)


class QueueLike(Protocol):
    def get(self, block: bool = True, timeout: float | None = None) -> Any: ...


THREAD_ENV_VARS = ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS")


@contextlib.contextmanager
def single_threaded_env() -> Iterator[None]:
    """Set the BLAS / OpenMP thread counts to 1 (where unset) while workers are started, then restore them.

    The variables must be in the environment a worker starts with (the libraries read them when they
    load, before any worker code runs), but the caller's own process keeps the environment it had.
    """
    saved = {var: os.environ.get(var) for var in THREAD_ENV_VARS}
    for var in THREAD_ENV_VARS:
        os.environ.setdefault(var, "1")
    try:
        yield
    finally:
        for var, value in saved.items():
            if value is None:
                os.environ.pop(var, None)
            else:
                os.environ[var] = value


def _exit_when_orphaned(parent_pid: int, period_s: float = 1.0) -> None:
    """Daemon thread: end this worker when its parent is gone (killed with SIGTERM / SIGKILL).

    Otherwise an orphaned worker keeps writing into a ``.partial`` shard that the next
    ``--resume`` removes and rewrites under it.
    """
    import threading

    def watch() -> None:
        while True:
            time.sleep(period_s)
            if os.getppid() != parent_pid:
                os._exit(1)

    threading.Thread(target=watch, name="orphan-watch", daemon=True).start()


def _worker_main(config: GenerateConfig, shards: list[ShardSpec], position: int, results: mp.queues.Queue,
                 parent_pid: int | None = None) -> None:
    logging.basicConfig(level=logging.WARNING)
    # Stamp the code as this process imported it: the checkout may be committed to while a long generation
    # runs, and code_version() is cached on its first call (else: at the first sidecar, minutes later).
    data_engine.code_version()
    if parent_pid is not None:
        _exit_when_orphaned(parent_pid)
    _single_threaded_libraries()
    runner = EpisodeRunner(config)
    try:
        for shard in shards:
            results.put(("done", write_shard(config, shard, runner, position)))
    except BaseException as exc:  # report, then let the process die
        results.put(("error", f"{type(exc).__name__}: {exc}"))
        raise
    finally:
        runner.close()


class _Process(Protocol):
    def is_alive(self) -> bool: ...


def collect_results(results: QueueLike, procs: Sequence[_Process], expected: int, poll_s: float = 1.0) -> list[str]:
    """Wait for ``expected`` shard reports from the workers (or until none is alive); returns their errors.

    Only an empty poll is retried: anything else (a malformed report, a broken queue) raises, so a
    worker problem is never swallowed while the loop waits.
    """
    errors: list[str] = []
    remaining = expected
    while remaining and any(p.is_alive() for p in procs):
        try:
            kind, payload = results.get(timeout=poll_s)
        except queue.Empty:
            continue
        if kind == "error":
            errors.append(payload)
        elif kind != "done":
            raise ValueError(f"unexpected worker report {kind!r}")
        remaining -= 1
    return errors


def generate(config: GenerateConfig) -> dict:
    """Run (this slice of) a generation; returns the manifest."""
    data_engine.code_version()  # the stamp of the code at the start (see _worker_main)
    out = Path(config.out)
    for town in config.towns:
        load_town(town)  # clear error for a bad --town before any process starts
    manifest_path = out / MANIFEST
    previous = json.loads(manifest_path.read_text()) if manifest_path.exists() else None
    busy = out.exists() and any(p.name != ".manifest.lock" for p in out.iterdir())
    # Slices of one cluster generation share the directory: same plan, another --shard-index.
    sibling_slice = config.num_shards > 1 and (previous is None or previous.get("plan") == config.plan_dict())
    if previous is not None and previous.get("plan") not in (None, config.plan_dict()):
        raise ValueError(f"{manifest_path}: this directory holds a generation with a different plan (towns, "
                         "episodes, seed, workers, sizes ...); use a new --out")
    if previous is not None and previous.get("config") is not None:
        # The expert drives every label (e.g. lane-offset excursions): a resume must not mix two experts.
        # Compared as configs, so a field added since (with its default) is not a difference.
        old_expert = config_from_dict(ExpertConfig, previous["config"].get("expert", {}), where=f"{manifest_path}: "
                                      "config.expert")
        if old_expert != config.expert:
            changed = sorted(k for k, v in asdict(config.expert).items() if asdict(old_expert)[k] != v)
            raise ValueError(f"{manifest_path}: this directory holds a generation with another expert config "
                             f"(fields {changed} differ); use a new --out")
    if busy and not config.resume and not sibling_slice:
        raise FileExistsError(f"{out}: output directory is not empty (use --resume to continue a generation)")
    out.mkdir(parents=True, exist_ok=True)
    plan = plan_shards(config)
    for stale in out.glob(f"shard-*{PARTIAL_SUFFIX}"):
        if any(stale.name == s.name + PARTIAL_SUFFIX for s in plan):
            shutil.rmtree(stale)  # interrupted earlier: redo it from scratch
    todo = [s for s in plan if not shard_complete(out / s.name)]
    for s in todo:
        if (out / s.name).exists():
            shutil.rmtree(out / s.name)
    logger.info("%d shards planned, %d to write", len(plan), len(todo))
    started = time.perf_counter()
    by_worker: dict[int, list[ShardSpec]] = {}
    for s in todo:
        by_worker.setdefault(s.worker, []).append(s)
    errors = []
    if config.workers == 1 or len(by_worker) <= 1:
        runner = EpisodeRunner(config)
        try:
            for s in todo:
                write_shard(config, s, runner)
        finally:
            runner.close()
    else:
        ctx = mp.get_context("spawn")  # one pybullet client per process; no forked state
        results = ctx.Queue()
        procs = [ctx.Process(target=_worker_main, args=(config, shards, pos, results, os.getpid()), daemon=False)
                 for pos, shards in enumerate(by_worker.values())]
        with single_threaded_env():  # a spawned process copies os.environ when it starts
            for proc in procs:
                proc.start()
        try:
            errors += collect_results(results, procs, len(todo))
        except BaseException:  # Ctrl-C / an error here: no worker outlives the generation
            for proc in procs:
                if proc.is_alive():
                    proc.terminate()
            raise
        finally:
            for proc in procs:
                proc.join()
        errors += [f"worker exited with code {p.exitcode}" for p in procs if p.exitcode not in (0, None)]
    manifest = update_manifest(out, config)
    manifest["seconds"] = round(time.perf_counter() - started, 2)
    if errors:
        raise RuntimeError(f"{out}: generation failed in a worker: {errors[0]}")
    return manifest


@contextlib.contextmanager
def manifest_lock(out: Path) -> Iterator[None]:
    """Exclusive lock of a generation's manifest.json (concurrent slices, and readers that add to it)."""
    with open(Path(out) / ".manifest.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(lock, fcntl.LOCK_UN)


def update_manifest(out: Path, config: GenerateConfig | None = None) -> dict:
    """Rewrite manifest.json from the finished shards on disk (safe with concurrent slices: file lock)."""
    with manifest_lock(out):
        manifest_path = out / MANIFEST
        previous = json.loads(manifest_path.read_text()) if manifest_path.exists() else {}
        shards = []
        for path in list_shards(out):
            if not shard_complete(path):
                continue
            side = json.loads((path / SIDECAR).read_text())
            shards.append({"name": path.name, "worker": side["worker"], "index": side["index"],
                           "episodes": [e["episode"] for e in side["episodes"]],
                           "seeds": [e["seed"] for e in side["episodes"]], "towns": side["towns"],
                           "densities": side["densities"],
                           "frames": sum(e["frames"] for e in side["episodes"])})
        manifest = {
            "format": "mtarl-generation/1",
            "code_version": data_engine.code_version(),
            "plan": config.plan_dict() if config is not None else previous.get("plan"),
            "config": config.to_dict() if config is not None else previous.get("config"),
            "shards": shards,
            "towns": sorted({t for s in shards for t in s["towns"]}),
            "densities": sorted({d for s in shards for d in s["densities"]}),
            "episodes": sum(len(s["episodes"]) for s in shards),
            "frames": sum(s["frames"] for s in shards),
        }
        write_json(manifest_path, manifest)
    return manifest


__all__ = ["EpisodeRunner", "EpisodeSpec", "GenerateConfig", "ShardSpec", "frame_vectors", "generate", "manifest_lock",
           "plan_shards", "tiny_config", "update_manifest", "write_shard"]

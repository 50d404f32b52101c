"""Validation of the camera videos of a shard: each episode's segment decodes to exactly its length."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import av
import numpy as np

from data_engine.dataset.check_meta import ShardContext
from data_engine.dataset.report import Collector, short_error
from data_engine.dataset.schema import INFO


@dataclass
class _Video:
    times: list[float]
    width: int
    height: int


def _decode_times(path: Path) -> _Video:
    """Presentation times of every decoded frame (decoding, not just demuxing: a corrupt packet must fail here)."""
    with av.open(str(path)) as container:
        if not container.streams.video:
            raise ValueError("no video stream")
        stream = container.streams.video[0]
        stream.thread_type = "AUTO"
        times: list[float] = []
        width = height = 0
        for frame in container.decode(stream):
            if frame.time is None:
                raise ValueError(f"frame {len(times)} has no timestamp")
            if not times:
                width, height = frame.width, frame.height
            times.append(float(frame.time))
    return _Video(times, width, height)


def check_videos(shard: ShardContext, episodes: list[dict], col: Collector) -> None:
    """Each episode's segment [from_timestamp, to_timestamp) of each camera decodes to exactly `length` frames."""
    root, half = shard.root, 0.5 / shard.fps
    for key in shard.video_keys:
        shape = shard.features[key].get("shape") or []
        decoded: dict[Path, _Video | None] = {}
        for r in episodes:
            prefix = f"videos/{key}/"
            try:
                path = root / shard.info["video_path"].format(video_key=key, chunk_index=r[prefix + "chunk_index"],
                                                              file_index=r[prefix + "file_index"])
            except (KeyError, IndexError, ValueError):
                col.problem(root / INFO, f"video_path {shard.info['video_path']!r} is not a video_key/chunk/file "
                                         "template")
                return
            if path not in decoded:
                decoded[path] = None
                if not path.is_file():
                    col.problem(path, f"missing video file for camera {key!r} (referenced by meta/episodes)")
                    continue
                try:
                    video = _decode_times(path)
                except (av.FFmpegError, OSError, ValueError) as exc:
                    col.problem(path, f"video cannot be decoded ({short_error(exc)})")
                    continue
                decoded[path] = video
                if len(shape) == 3 and video.times and (video.height, video.width) != (shape[0], shape[1]):
                    col.problem(path, f"frames are {video.height}x{video.width}, expected {shape[0]}x{shape[1]} "
                                      f"(feature {key!r})")
            video = decoded[path]
            if video is None:
                continue
            start, stop = r[prefix + "from_timestamp"], r[prefix + "to_timestamp"]
            times = np.asarray(video.times)
            count = int(np.sum((times >= start - half) & (times < stop - half)))
            if count != r["length"]:
                col.problem(path, f"episode {r['episode_index']} segment [{start:g}, {stop:g}) s decodes to {count} "
                                  f"frames, expected its length {r['length']} (at {shard.fps} fps)")

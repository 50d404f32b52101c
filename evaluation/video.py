"""MP4 of an evaluated episode: the three camera views side by side with speed, command and events.

``mtarl-eval run --record-episode town/route_id/density/repeat`` films the chosen episodes to
``DIR/videos/<key>.mp4`` at the control rate (10 fps). The recorder renders with its own camera-only
sensor rig, which reads the world and never changes it, so a filmed episode's record is identical
to an unfilmed one. The file is written to a temporary name and renamed when the episode ends.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from evaluation.records import episode_filename

FPS = 10.0
WIDTH = 704


def video_path(out_dir: Path, key: str) -> Path:
    return out_dir / "videos" / episode_filename(key).replace(".json", ".mp4")


class EpisodeVideo:
    """Film one episode of ``world``: call :meth:`frame` after reset and after every control step."""

    def __init__(self, world: Any, path: Path, seed: int, width: int = WIDTH) -> None:
        import cv2

        from data_engine.sensors.rig import SensorConfig, SensorRig

        self._cv2 = cv2
        self.path = Path(path)
        self.tmp = self.path.with_name(f".{self.path.stem}.{os.getpid()}.tmp.mp4")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.rig = SensorRig(world, SensorConfig(lidar=False))
        self.rig.reset(seed)  # weather from the episode seed, as the env's own rig would draw it
        self.width = width
        self.writer: Any = None
        self.frames = 0

    def frame(self, info: dict[str, Any]) -> None:
        cv2 = self._cv2
        image = np.ascontiguousarray(self.rig.read().composite(self.width)[:, :, ::-1])  # RGB -> BGR
        events = ", ".join(str(e["kind"]) for e in info.get("events", []))
        text = (f"t={info.get('step', 0) / FPS:5.1f}s  {3.6 * float(info.get('speed_mps', 0.0)):5.1f} km/h  "
                f"RC {float(info.get('route_completion', 0.0)):.2f}  {events or info.get('termination') or ''}")
        cv2.putText(image, text, (8, 20), cv2.FONT_HERSHEY_SIMPLEX, 0.5, (255, 255, 255), 1, cv2.LINE_AA)
        if self.writer is None:
            h, w = image.shape[:2]
            self.writer = cv2.VideoWriter(str(self.tmp), cv2.VideoWriter_fourcc(*"mp4v"), FPS, (w, h))
            if not self.writer.isOpened():
                raise RuntimeError(f"{self.path}: OpenCV cannot write MP4 (mp4v) here")
        self.writer.write(image)
        self.frames += 1

    def close(self) -> Path:
        if self.writer is not None:
            self.writer.release()
            os.replace(self.tmp, self.path)
        self.rig.close()
        return self.path

    def abort(self) -> None:
        if self.writer is not None:
            self.writer.release()
        self.tmp.unlink(missing_ok=True)
        self.rig.close()

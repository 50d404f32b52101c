"""Per-episode MCAP logs for Foxglove: live from the generator, or exported from a finished shard.

Why MCAP next to the LeRobot shards: a LeRobot root is the training format (videos + parquet), but
debugging an episode wants cameras, LiDAR, poses and affordances on one timeline in Foxglove. MCAP
with Foxglove's JSON schemas is read by Foxglove without plugins, and the plain ``mcap`` package is
all it takes to write it (no foxglove-sdk dependency): the schemas below are hand-written, minimal
but faithful equivalents of foxglove-sdk's ``jsonschema`` files. ``bytes`` fields are base64
strings, as Foxglove's JSON encoding expects.

Topics (log time = publish time = sim time in ns, monotonic)::

    /camera/<name>/compressed   foxglove.CompressedImage  JPEG, frame_id <name>
    /lidar/points               foxglove.PointCloud       x, y, z float32 (+ label uint8 when known), frame_id ego
    /tf                         foxglove.FrameTransform   map -> ego every frame; ego -> lidar, ego -> <camera>
                                                          once, at the first frame
    /ego/state                  mtarl.EgoState            speed, yaw rate, acceleration, pose, previous control
    /ego/action                 mtarl.EgoAction           the expert's (clean) steer / long
    /gt/affordances             mtarl.Affordances         the 9 affordances + command, speed limit, junction, target
    /episode/events             mtarl.EpisodeEvents       only for frames that were given events

Frames: ``map`` is the world frame (x, y ground plane, z up); ``ego`` the ego frame (x forward,
y left, z up). Camera frames are body frames (x along the optical axis, y left, z up) rotated by
the camera yaw; CARLA's yaw sign (+ is to the right) is converted, so cam_left is +60 deg
counter-clockwise. The generator (``episode.mcap_record``) and :func:`export_episode_to_mcap` both
reduce a frame to a :class:`FrameRecord` and go through :meth:`EpisodeMcapWriter.write_record`, so
both produce the same messages; this module knows nothing of the world or the sensor rig.
"""

from __future__ import annotations

import base64
import json
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np
from mcap.writer import CompressionType, Writer

import data_engine
from data_engine.affordances import AFFORDANCE_NAMES, AFFORDANCES
from data_engine.dataset.plan import EpisodeSpec
from data_engine.dataset.schema import (
    ACTION_NAMES,
    LIDAR_KEY,
    POSE_NAMES,
    REPO_PREFIX,
    ROUTE_NAMES,
    SIDECAR,
    STATE_NAMES,
    read_json,
)
from data_engine.jsonio import TMP_SUFFIX, dumps
from data_engine.sensors.cameras import CameraConfig, carla_yaw_to_ccw
from data_engine.sensors.lidar import LidarConfig

LIBRARY = "mta-rl"
CHUNK_SIZE = 4 * 1024 * 1024  # ~4 MB ZSTD chunks: good compression, still seekable per chunk
JPEG_QUALITY = 90

MAP_FRAME = "map"
EGO_FRAME = "ego"
LIDAR_FRAME = "lidar"

TF_TOPIC = "/tf"
LIDAR_TOPIC = "/lidar/points"
STATE_TOPIC = "/ego/state"
ACTION_TOPIC = "/ego/action"
AFFORDANCE_TOPIC = "/gt/affordances"
EVENTS_TOPIC = "/episode/events"

# foxglove.NumericType (PackedElementField.type)
NUMERIC_TYPES: dict[str, int] = {"UNKNOWN": 0, "UINT8": 1, "INT8": 2, "UINT16": 3, "INT16": 4, "UINT32": 5,
                                 "INT32": 6, "FLOAT32": 7, "FLOAT64": 8}
FLOAT32 = NUMERIC_TYPES["FLOAT32"]
UINT8 = NUMERIC_TYPES["UINT8"]

_CATEGORICAL = frozenset(f.name for f in AFFORDANCES if f.kind == "categorical")


def camera_topic(name: str) -> str:
    return f"/camera/{name}/compressed"


# ---------------------------------------------------------------------- JSON schemas
def _time_schema() -> dict[str, Any]:
    return {"type": "object", "title": "time", "properties": {
        "sec": {"type": "integer", "minimum": 0},
        "nsec": {"type": "integer", "minimum": 0, "maximum": 999999999}}}


def _vector3_schema(title: str) -> dict[str, Any]:
    return {"title": "foxglove.Vector3", "description": title, "type": "object",
            "properties": {axis: {"type": "number"} for axis in "xyz"}}


def _quaternion_schema(title: str) -> dict[str, Any]:
    return {"title": "foxglove.Quaternion", "description": title, "type": "object",
            "properties": {axis: {"type": "number"} for axis in "xyzw"}}


_BYTES = {"type": "string", "contentEncoding": "base64"}
_NUMBER_OR_NULL = {"type": ["number", "null"]}

FOXGLOVE_SCHEMAS: dict[str, dict[str, Any]] = {
    "foxglove.CompressedImage": {
        "title": "foxglove.CompressedImage", "description": "A compressed image", "type": "object",
        "properties": {
            "timestamp": _time_schema(),
            "frame_id": {"type": "string"},
            "data": _BYTES | {"description": "Compressed image data"},
            "format": {"type": "string", "description": "Image format: jpeg, png, webp or avif"},
        },
    },
    "foxglove.PointCloud": {
        "title": "foxglove.PointCloud", "description": "A collection of N-dimensional points", "type": "object",
        "properties": {
            "timestamp": _time_schema(),
            "frame_id": {"type": "string"},
            "pose": {"title": "foxglove.Pose", "type": "object", "properties": {
                "position": _vector3_schema("Point denoting position in 3D space"),
                "orientation": _quaternion_schema("Quaternion denoting orientation in 3D space")}},
            "point_stride": {"type": "integer", "minimum": 0, "description": "Number of bytes between points"},
            "fields": {"type": "array", "items": {
                "title": "foxglove.PackedElementField", "type": "object", "properties": {
                    "name": {"type": "string"},
                    "offset": {"type": "integer", "minimum": 0},
                    "type": {"title": "foxglove.NumericType",
                             "oneOf": [{"title": name, "const": value} for name, value in NUMERIC_TYPES.items()]}}}},
            "data": _BYTES | {"description": "Point data, interpreted using fields"},
        },
    },
    "foxglove.FrameTransform": {
        "title": "foxglove.FrameTransform", "description": "A transform between two reference frames in 3D space",
        "type": "object",
        "properties": {
            "timestamp": _time_schema(),
            "parent_frame_id": {"type": "string"},
            "child_frame_id": {"type": "string"},
            "translation": _vector3_schema("Translation component of the transform"),
            "rotation": _quaternion_schema("Rotation component of the transform"),
        },
    },
}

_STAMPED = {"timestamp": _time_schema(), "frame_index": {"type": "integer", "minimum": 0}}
MTARL_SCHEMAS: dict[str, dict[str, Any]] = {
    "mtarl.EgoState": {
        "title": "mtarl.EgoState", "type": "object", "properties": _STAMPED | {
            "speed": {"type": "number", "description": "m/s"},
            "yaw_rate": {"type": "number", "description": "rad/s"},
            "acceleration": {"type": "number", "description": "m/s^2"},
            "pose": {"type": "object", "properties": {name: {"type": "number"} for name in POSE_NAMES}},
            "previous_control": {"type": "object",
                                 "properties": {name: {"type": "number"} for name in ACTION_NAMES}}}},
    "mtarl.EgoAction": {
        "title": "mtarl.EgoAction", "type": "object",
        "properties": _STAMPED | {name: {"type": "number"} for name in ACTION_NAMES}},
    "mtarl.Affordances": {
        "title": "mtarl.Affordances", "type": "object", "properties": _STAMPED | {
            **{name: ({"type": "integer"} if name in _CATEGORICAL else {"type": "number"})
               for name in AFFORDANCE_NAMES},
            "command": {"type": "integer"},
            "speed_limit": _NUMBER_OR_NULL,
            "in_junction": {"type": ["boolean", "null"]},
            "target_point": {"type": "object", "properties": {"x": {"type": "number"}, "y": {"type": "number"}}}}},
    "mtarl.EpisodeEvents": {
        "title": "mtarl.EpisodeEvents", "type": "object", "properties": _STAMPED | {
            "events": {"type": "array", "items": {"type": "object"}}}},
}

SCHEMAS: dict[str, dict[str, Any]] = FOXGLOVE_SCHEMAS | MTARL_SCHEMAS

TOPIC_SCHEMAS: dict[str, str] = {
    LIDAR_TOPIC: "foxglove.PointCloud", TF_TOPIC: "foxglove.FrameTransform", STATE_TOPIC: "mtarl.EgoState",
    ACTION_TOPIC: "mtarl.EgoAction", AFFORDANCE_TOPIC: "mtarl.Affordances", EVENTS_TOPIC: "mtarl.EpisodeEvents",
}


def schema_for_topic(topic: str) -> str:
    if topic.startswith("/camera/") and topic.endswith("/compressed"):
        return "foxglove.CompressedImage"
    try:
        return TOPIC_SCHEMAS[topic]
    except KeyError:
        raise ValueError(f"no schema for topic {topic!r}") from None


# ---------------------------------------------------------------------- sensor layout and frame records
@dataclass(frozen=True)
class CameraMount:
    name: str
    yaw_deg: float  # CARLA sign: + is to the right
    mount: tuple[float, float, float]  # ego frame, metres


@dataclass(frozen=True)
class SensorLayout:
    """Where the sensors sit on the ego: what the static transforms are built from.

    Kept separate from the configs because an exported shard only has the sidecar's copy of them.
    """

    cameras: tuple[CameraMount, ...]
    lidar_mount: tuple[float, float, float] | None

    @classmethod
    def from_configs(cls, camera: CameraConfig | None = None, lidar: LidarConfig | None = None) -> SensorLayout:
        camera = camera or CameraConfig()
        lidar = lidar or LidarConfig()
        mount = _xyz(camera.mount)
        return cls(tuple(CameraMount(name, float(yaw), mount)
                         for name, yaw in zip(camera.names, camera.yaws_deg, strict=True)), _xyz(lidar.mount))

    @classmethod
    def from_sidecar(cls, sensors: Mapping[str, Any], where: str) -> SensorLayout:
        """From ``sensors`` of a shard sidecar (``SensorRig.metadata()``); ``where`` names the file in errors."""
        try:
            cameras = tuple(CameraMount(name, float(cam["yaw_deg"]), _xyz(cam["mount"]))
                            for name, cam in sensors.get("cameras", {}).items())
            lidar = sensors.get("lidar")
            lidar_mount = _xyz(lidar["mount"]) if lidar is not None else None
        except (KeyError, TypeError, ValueError) as exc:
            raise ValueError(f"{where}: malformed sensors.cameras / sensors.lidar ({exc!r})") from exc
        return cls(cameras, lidar_mount)

    def camera(self, name: str) -> CameraMount | None:
        return next((c for c in self.cameras if c.name == name), None)


def _xyz(values: Sequence[float]) -> tuple[float, float, float]:
    if len(values) != 3:
        raise ValueError(f"expected (x, y, z), got {list(values)}")
    return float(values[0]), float(values[1]), float(values[2])


@dataclass(frozen=True)
class FrameRecord:
    """One recorded frame reduced to what the log needs: the single input of the message builders."""

    time_ns: int
    frame_index: int
    images: Mapping[str, np.ndarray]  # camera name -> (H, W, 3) uint8 RGB
    points: np.ndarray | None  # (N, 3) float32 ego frame; None: no LiDAR
    point_labels: np.ndarray | None  # (N,) uint8 semantic labels; None: unknown (exported shards)
    state: np.ndarray  # STATE_NAMES
    pose: np.ndarray  # POSE_NAMES
    action: np.ndarray  # ACTION_NAMES
    affordances: Mapping[str, Any]  # AFFORDANCE_NAMES + command, speed_limit, in_junction, target_point
    events: Sequence[Mapping[str, Any]] | None = None


# ---------------------------------------------------------------------- message builders
def stamp(time_ns: int) -> dict[str, int]:
    sec, nsec = divmod(int(time_ns), 1_000_000_000)
    return {"sec": sec, "nsec": nsec}


def yaw_quaternion(yaw: float) -> dict[str, float]:
    """Rotation about +z by ``yaw`` (counter-clockwise, radians)."""
    return {"x": 0.0, "y": 0.0, "z": math.sin(yaw / 2.0) + 0.0, "w": math.cos(yaw / 2.0)}  # + 0.0: no -0.0


def compressed_image_message(image: np.ndarray, frame_id: str, time_ns: int,
                             quality: int = JPEG_QUALITY) -> dict[str, Any]:
    """foxglove.CompressedImage with a JPEG of an RGB uint8 image (cv2 encodes BGR, hence the swap)."""
    import cv2

    image = np.asarray(image)
    if image.ndim != 3 or image.shape[2] != 3 or image.dtype != np.uint8:
        raise ValueError(f"camera {frame_id!r}: expected an (H, W, 3) uint8 RGB image, got {image.shape} "
                         f"{image.dtype}")
    ok, buf = cv2.imencode(".jpg", cv2.cvtColor(image, cv2.COLOR_RGB2BGR), [cv2.IMWRITE_JPEG_QUALITY, quality])
    if not ok:
        raise ValueError(f"camera {frame_id!r}: JPEG encoding failed")
    return {"timestamp": stamp(time_ns), "frame_id": frame_id, "format": "jpeg",
            "data": base64.b64encode(buf.tobytes()).decode("ascii")}


def point_cloud_message(points: np.ndarray, labels: np.ndarray | None, time_ns: int,
                        frame_id: str = EGO_FRAME) -> dict[str, Any]:
    """foxglove.PointCloud of packed little-endian x, y, z float32 (+ label uint8) per point, pose identity."""
    points = np.asarray(points)
    if points.ndim != 2 or points.shape[1] != 3:
        raise ValueError(f"{LIDAR_TOPIC}: points must be (N, 3), got {points.shape}")
    columns = [("x", "<f4"), ("y", "<f4"), ("z", "<f4")]
    if labels is not None:
        labels = np.asarray(labels)
        if labels.shape != (len(points),):
            raise ValueError(f"{LIDAR_TOPIC}: point_labels must be ({len(points)},), got {labels.shape}")
        columns.append(("label", "u1"))
    packed = np.zeros(len(points), dtype=np.dtype(columns))  # packed, unaligned: stride 12 or 13 bytes
    for k, axis in enumerate("xyz"):
        packed[axis] = points[:, k]
    if labels is not None:
        packed["label"] = labels
    fields = [{"name": name, "offset": packed.dtype.fields[name][1], "type": UINT8 if name == "label" else FLOAT32}
              for name, _ in columns]
    return {"timestamp": stamp(time_ns), "frame_id": frame_id,
            "pose": {"position": {"x": 0.0, "y": 0.0, "z": 0.0}, "orientation": yaw_quaternion(0.0)},
            "point_stride": packed.dtype.itemsize, "fields": fields,
            "data": base64.b64encode(packed.tobytes()).decode("ascii")}


def frame_transform_message(parent: str, child: str, translation: Sequence[float], yaw: float,
                            time_ns: int) -> dict[str, Any]:
    x, y, z = (float(v) for v in translation)
    return {"timestamp": stamp(time_ns), "parent_frame_id": parent, "child_frame_id": child,
            "translation": {"x": x, "y": y, "z": z}, "rotation": yaw_quaternion(yaw)}


def _named(vector: np.ndarray, names: Sequence[str], what: str) -> dict[str, float]:
    values = np.asarray(vector, dtype=np.float64).reshape(-1)
    if len(values) != len(names):
        raise ValueError(f"{what}: expected {len(names)} values {list(names)}, got {len(values)}")
    return {name: float(v) for name, v in zip(names, values, strict=True)}


def ego_state_message(record: FrameRecord) -> dict[str, Any]:
    state = _named(record.state, STATE_NAMES, "observation.state")
    return {"timestamp": stamp(record.time_ns), "frame_index": record.frame_index, "speed": state["speed"],
            "yaw_rate": state["yaw_rate"], "acceleration": state["acceleration"],
            "pose": _named(record.pose, POSE_NAMES, "observation.pose"),
            "previous_control": {"steer": state["previous_steer"], "long": state["previous_long"]}}


def ego_action_message(record: FrameRecord) -> dict[str, Any]:
    return {"timestamp": stamp(record.time_ns), "frame_index": record.frame_index,
            **_named(record.action, ACTION_NAMES, "action")}


def affordance_message(record: FrameRecord) -> dict[str, Any]:
    """The 9 affordances (categoricals as 0/1 ints) plus the extras; extras unknown to a source are null."""
    aff = record.affordances
    missing = [name for name in AFFORDANCE_NAMES if name not in aff]
    if missing:
        raise ValueError(f"{AFFORDANCE_TOPIC}: affordances are missing {missing}")
    out: dict[str, Any] = {"timestamp": stamp(record.time_ns), "frame_index": record.frame_index}
    for name in AFFORDANCE_NAMES:
        out[name] = round(float(aff[name])) if name in _CATEGORICAL else float(aff[name])
    target = aff.get("target_point")
    out["command"] = round(float(aff["command"])) if aff.get("command") is not None else None
    out["speed_limit"] = float(aff["speed_limit"]) if aff.get("speed_limit") is not None else None
    out["in_junction"] = bool(aff["in_junction"]) if aff.get("in_junction") is not None else None
    out["target_point"] = {"x": float(target[0]), "y": float(target[1])} if target is not None else None
    return out


def events_message(record: FrameRecord) -> dict[str, Any]:
    return {"timestamp": stamp(record.time_ns), "frame_index": record.frame_index,
            "events": [dict(e) for e in record.events or ()]}


def encode(message: Mapping[str, Any]) -> bytes:
    return dumps(message, compact=True).encode("utf-8")


# ---------------------------------------------------------------------- the writer
class EpisodeMcapWriter:
    """One episode -> one ``.mcap`` (ZSTD chunks), written to ``<path>.tmp`` and renamed by :meth:`close`.

    The temporary name means a killed process never leaves a truncated file under the final name;
    :meth:`close` still renames an episode that ended early (an exception in the generator), because
    what was written is a valid log and the most useful thing to look at. :meth:`abort` discards.
    """

    def __init__(self, path: Path | str, spec: EpisodeSpec, fps: float, *, layout: SensorLayout | None = None,
                 source: str = "mtarl-data generate") -> None:
        self.path = Path(path)
        self.spec = spec
        self.fps = fps
        self.layout = layout or SensorLayout.from_configs()
        self.tmp_path = self.path.with_name(self.path.name + TMP_SUFFIX)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file: BinaryIO | None = open(self.tmp_path, "wb")  # closed in close() / abort()
        self._writer = Writer(self._file, chunk_size=CHUNK_SIZE, compression=CompressionType.ZSTD)
        self._writer.start(profile="", library=LIBRARY)
        self._schemas: dict[str, int] = {}
        self._channels: dict[str, int] = {}
        self._sequence: dict[int, int] = {}
        self._last_time_ns: int | None = None
        self._renamed = False
        self.frames = 0
        self._writer.add_metadata("episode", {
            "episode": str(spec.episode), "town": str(spec.town), "vehicles": str(spec.vehicles),
            "seed": str(spec.seed), "fps": f"{fps:g}", "code_version": data_engine.code_version(), "source": source})

    # -- shared by live writing and export
    def write_record(self, record: FrameRecord) -> None:
        """Write every message of one frame at ``record.time_ns`` (log times must not go back)."""
        if self._file is None:
            raise RuntimeError(f"{self.path}: writer is closed")
        t = int(record.time_ns)
        if self._last_time_ns is not None and t < self._last_time_ns:
            raise ValueError(f"{self.path}: frame {record.frame_index} at {t} ns is before the previous frame "
                             f"({self._last_time_ns} ns); log times must be monotonic")
        try:
            self._write_record(record, t)
        except ValueError as exc:
            raise ValueError(f"{self.path}: frame {record.frame_index}: {exc}") from exc
        self._last_time_ns = t
        self.frames += 1

    def _write_record(self, record: FrameRecord, t: int) -> None:
        if self.frames == 0:
            self._write_static_transforms(record, t)
        pose = _named(record.pose, POSE_NAMES, "observation.pose")
        self._publish(TF_TOPIC, frame_transform_message(MAP_FRAME, EGO_FRAME, (pose["x"], pose["y"], pose["z"]),
                                                        pose["yaw"], t), t)
        for name, image in record.images.items():
            self._publish(camera_topic(name), compressed_image_message(image, name, t), t)
        if record.points is not None:
            self._publish(LIDAR_TOPIC, point_cloud_message(record.points, record.point_labels, t), t)
        self._publish(STATE_TOPIC, ego_state_message(record), t)
        self._publish(ACTION_TOPIC, ego_action_message(record), t)
        self._publish(AFFORDANCE_TOPIC, affordance_message(record), t)
        if record.events:
            self._publish(EVENTS_TOPIC, events_message(record), t)

    def _write_static_transforms(self, record: FrameRecord, t: int) -> None:
        """ego -> lidar / cameras, once: the mounts never move within an episode."""
        if record.points is not None and self.layout.lidar_mount is not None:
            self._publish(TF_TOPIC, frame_transform_message(EGO_FRAME, LIDAR_FRAME, self.layout.lidar_mount, 0.0, t),
                          t)
        for name in record.images:
            cam = self.layout.camera(name)
            if cam is None:
                raise ValueError(f"camera {name!r} is not in the sensor layout "
                                 f"{[c.name for c in self.layout.cameras]}")
            self._publish(TF_TOPIC, frame_transform_message(EGO_FRAME, name, cam.mount, carla_yaw_to_ccw(cam.yaw_deg),
                                                            t), t)

    def _channel(self, topic: str) -> int:
        if topic not in self._channels:
            schema_name = schema_for_topic(topic)
            if schema_name not in self._schemas:
                self._schemas[schema_name] = self._writer.register_schema(
                    name=schema_name, encoding="jsonschema", data=json.dumps(SCHEMAS[schema_name]).encode("utf-8"))
            self._channels[topic] = self._writer.register_channel(topic=topic, message_encoding="json",
                                                                  schema_id=self._schemas[schema_name])
        return self._channels[topic]

    def _publish(self, topic: str, message: Mapping[str, Any], time_ns: int) -> None:
        channel = self._channel(topic)
        sequence = self._sequence.get(channel, 0)
        self._sequence[channel] = sequence + 1
        self._writer.add_message(channel_id=channel, log_time=time_ns, data=encode(message), publish_time=time_ns,
                                 sequence=sequence)

    # -- lifecycle
    @property
    def closed(self) -> bool:
        return self._file is None

    def close(self) -> Path:
        """Finish the summary, close and rename to the final path; a second call does nothing."""
        if self._file is not None:
            file, self._file = self._file, None
            try:
                self._writer.finish()
            finally:
                file.close()
            os.replace(self.tmp_path, self.path)
            self._renamed = True
        return self.path

    def abort(self) -> None:
        """Close and delete the temporary file (nothing appears under the final path); idempotent.

        Also after a :meth:`close` whose rename failed, so that no ``.tmp`` is left behind.
        """
        if self._file is not None:
            file, self._file = self._file, None
            file.close()
        if not self._renamed:
            self.tmp_path.unlink(missing_ok=True)

    def __enter__(self) -> EpisodeMcapWriter:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: Any) -> None:
        if exc_type is None:
            self.close()
        else:
            self.abort()


# ---------------------------------------------------------------------- export from a dataset
def _image_hwc_uint8(value: Any, key: str) -> np.ndarray:
    """LeRobot decodes video frames to float CHW in [0, 1]; the log wants uint8 HWC."""
    array = value.numpy() if hasattr(value, "numpy") else np.asarray(value)
    if array.ndim != 3 or array.shape[0] != 3:
        raise ValueError(f"{key}: expected a (3, H, W) image, got {array.shape}")
    if np.issubdtype(array.dtype, np.floating):
        array = np.clip(np.round(array * 255.0), 0, 255).astype(np.uint8)
    return np.ascontiguousarray(np.transpose(array, (1, 2, 0)).astype(np.uint8))


def _as_numpy(value: Any) -> np.ndarray:
    return value.numpy() if hasattr(value, "numpy") else np.asarray(value)


def _time_ns(timestamp: float | None, frame_index: int, fps: float) -> int:
    """Sim-free export time: the stored (float32) timestamp, snapped to the frame grid when it is on it.

    float32 seconds lose sub-microsecond precision; snapping to ``k / fps`` restores exact nanoseconds.
    """
    if timestamp is None:
        return round(frame_index * 1e9 / fps)
    k = round(timestamp * fps)
    if abs(timestamp * fps - k) < 1e-3:
        return round(k * 1e9 / fps)
    return round(timestamp * 1e9)


def export_episode_to_mcap(dataset_root: Path, episode_index: int, out: Path) -> Path:
    """Convert episode ``episode_index`` (shard-local) of a generator shard to ``out``; returns ``out``.

    Cameras come from the decoded videos, the point cloud from the stored range image and the
    sidecar's beam angles and mount (exactly the points the live log had, without semantic labels,
    which the dataset does not store). Times are the dataset's per-episode timestamps, so they start
    at 0 where the live log starts at the sim time after warm-up. Nothing appears at ``out`` unless
    the export completed.
    """
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    from data_engine.sensors.lidar import range_image_to_points

    root = Path(dataset_root)
    out = Path(out)
    if not root.is_dir():
        raise FileNotFoundError(f"{root}: dataset root does not exist")
    if out.is_dir():
        raise ValueError(f"{out}: is a directory; pass the path of the .mcap file to write")
    sidecar_path = root / SIDECAR
    if not sidecar_path.is_file():
        raise FileNotFoundError(f"{sidecar_path}: missing; {root} is not a shard written by mtarl-data generate")
    sidecar = read_json(sidecar_path)
    info = read_json(root / "meta" / "info.json")
    total = int(info.get("total_episodes", 0))
    if isinstance(episode_index, bool) or not isinstance(episode_index, int | np.integer) \
            or not 0 <= episode_index < total:
        raise ValueError(f"{root}: episode_index {episode_index!r} is out of range; valid: 0..{total - 1} "
                         f"({total} episodes)" if total else f"{root}: the dataset has no episodes")
    episode_index = int(episode_index)
    _check_affordance_names(info, root)

    try:
        sensors = sidecar["sensors"]
        lidar_meta = sensors.get("lidar")
        elevations = np.asarray(lidar_meta["elevations_rad"], np.float64) if lidar_meta else None
        azimuths = np.asarray(lidar_meta["azimuths_rad"], np.float64) if lidar_meta else None
        fps = float(sidecar.get("fps", info["fps"]))
    except (KeyError, TypeError) as exc:
        raise ValueError(f"{sidecar_path}: missing or malformed field {exc} (sensors.lidar.elevations_rad / "
                         "azimuths_rad / mount, fps)") from exc
    layout = SensorLayout.from_sidecar(sensors, str(sidecar_path))
    entry = next((e for e in sidecar.get("episodes", []) if e.get("episode_index") == episode_index), None)
    if entry is None:
        raise ValueError(f"{sidecar_path}: no entry in 'episodes' with episode_index {episode_index}")
    spec = EpisodeSpec(int(entry["episode"]), str(entry["town"]), int(entry["vehicles"]), int(entry["seed"]))

    dataset = LeRobotDataset(f"{REPO_PREFIX}/{root.name}", root=root, episodes=[episode_index], video_backend="pyav")
    camera_keys = {c.name: f"observation.images.{c.name}" for c in layout.cameras
                   if f"observation.images.{c.name}" in dataset.features}
    writer = EpisodeMcapWriter(out, spec, fps, layout=layout, source=f"export of {root}")
    try:
        for i in range(len(dataset)):
            item = dataset[i]
            if int(item["episode_index"]) != episode_index:
                raise ValueError(f"{root}: dataset row {i} belongs to episode {int(item['episode_index'])}, "
                                 f"expected {episode_index}")
            frame_index = int(item["frame_index"])
            points = None
            if elevations is not None and LIDAR_KEY in item:
                try:
                    points, _, _ = range_image_to_points(_as_numpy(item[LIDAR_KEY]), elevations, azimuths,
                                                         layout.lidar_mount)
                except ValueError as exc:
                    raise ValueError(f"{sidecar_path}: sensors.lidar angles do not match {LIDAR_KEY}: {exc}") \
                        from exc
            route = _named(_as_numpy(item["observation.route"]), ROUTE_NAMES, "observation.route")
            affordances: dict[str, Any] = _named(_as_numpy(item["observation.affordances"]), AFFORDANCE_NAMES,
                                                 "observation.affordances")
            affordances |= {"command": route["command"], "target_point": (route["target_x"], route["target_y"]),
                            "speed_limit": None, "in_junction": None}
            timestamp = float(item["timestamp"]) if "timestamp" in item else None
            writer.write_record(FrameRecord(
                time_ns=_time_ns(timestamp, frame_index, fps), frame_index=frame_index,
                images={name: _image_hwc_uint8(item[key], key) for name, key in camera_keys.items()},
                points=points, point_labels=None, state=_as_numpy(item["observation.state"]),
                pose=_as_numpy(item["observation.pose"]), action=_as_numpy(item["action"]),
                affordances=affordances))
        if writer.frames == 0:
            raise ValueError(f"{root}: episode {episode_index} has no frames")
        return writer.close()
    except BaseException:
        writer.abort()
        raise


def _check_affordance_names(info: Mapping[str, Any], root: Path) -> None:
    """The vector is read by position: refuse a dataset whose column order is not this code's spec."""
    names = info.get("features", {}).get("observation.affordances", {}).get("names")
    if names is not None and list(names) != list(AFFORDANCE_NAMES):
        raise ValueError(f"{root / 'meta' / 'info.json'}: observation.affordances names {names} differ from "
                         f"the affordance spec {list(AFFORDANCE_NAMES)}")


__all__ = ["CameraMount", "EpisodeMcapWriter", "FrameRecord", "SensorLayout", "export_episode_to_mcap"]

"""MCAP episode logs: the live writer (through the real generator) and the export from a finished shard."""

from __future__ import annotations

import base64
import json
import re
from collections import Counter
from dataclasses import replace
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import cv2
import numpy as np
import pyarrow.parquet as pq
import pytest
from mcap.reader import make_reader

from data_engine.dataset.episode import mcap_record
from data_engine.dataset.generate import EpisodeSpec, generate, tiny_config
from data_engine.dataset.mcap_log import (
    EVENTS_TOPIC,
    FLOAT32,
    SCHEMAS,
    UINT8,
    EpisodeMcapWriter,
    FrameRecord,
    SensorLayout,
    compressed_image_message,
    export_episode_to_mcap,
)
from data_engine.dataset.schema import LIDAR_KEY, SIDECAR

FRAMES = 6
CAMERAS = ("cam_left", "cam_front", "cam_right")
CAMERA_TOPICS = {f"/camera/{name}/compressed" for name in CAMERAS}
TOPICS = CAMERA_TOPICS | {"/lidar/points", "/tf", "/ego/state", "/ego/action", "/gt/affordances"}
SCHEMA_OF = {"/lidar/points": "foxglove.PointCloud", "/tf": "foxglove.FrameTransform",
             "/ego/state": "mtarl.EgoState", "/ego/action": "mtarl.EgoAction",
             "/gt/affordances": "mtarl.Affordances"} | {t: "foxglove.CompressedImage" for t in CAMERA_TOPICS}


@pytest.fixture(scope="module")
def generated(tmp_path_factory: pytest.TempPathFactory) -> tuple[Any, Path]:
    out = tmp_path_factory.mktemp("mcap") / "gen"
    config = tiny_config(str(out), towns=("procedural:1",), episodes=1, frames_per_episode=FRAMES, vehicles=(3,),
                         mcap=True)
    generate(config)
    return config, out


@pytest.fixture(scope="module")
def exported(generated: tuple[Any, Path], tmp_path_factory: pytest.TempPathFactory) -> Path:
    _, out = generated
    target = tmp_path_factory.mktemp("export") / "nested" / "episode.mcap"
    assert export_episode_to_mcap(out / "shard-000-0000", 0, target) == target
    return target


def read_log(path: Path) -> dict[str, Any]:
    """Everything a test looks at: summary, header, metadata and the decoded messages per topic."""
    with open(path, "rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        header = reader.get_header()
        metadata = {m.name: m.metadata for m in reader.iter_metadata()}
        messages: dict[str, list[tuple[int, int, dict]]] = {}
        order = []
        for _, channel, message in reader.iter_messages(log_time_order=False):
            messages.setdefault(channel.topic, []).append((message.log_time, message.publish_time,
                                                           json.loads(message.data)))
            order.append(message.log_time)
    channels = {c.topic: c for c in summary.channels.values()}
    return {"summary": summary, "header": header, "metadata": metadata, "messages": messages, "order": order,
            "channels": channels, "schemas": {c.topic: summary.schemas[c.schema_id] for c in channels.values()}}


def decode_points(message: dict) -> np.ndarray:
    types = {FLOAT32: "<f4", UINT8: "u1"}
    dtype = np.dtype({"names": [f["name"] for f in message["fields"]],
                      "formats": [types[f["type"]] for f in message["fields"]],
                      "offsets": [f["offset"] for f in message["fields"]], "itemsize": message["point_stride"]})
    return np.frombuffer(base64.b64decode(message["data"]), dtype=dtype)


# ---------------------------------------------------------------------- live log written by the generator
def test_live_log_schemas_channels_and_counts(generated: tuple[Any, Path]) -> None:
    _, out = generated
    path = out / "mcap" / "episode-000000.mcap"
    assert path.is_file() and not list((out / "mcap").glob("*.tmp"))
    log = read_log(path)
    assert log["header"].library == "mta-rl" and log["header"].profile == ""
    assert set(log["channels"]) == TOPICS
    for topic, schema in log["schemas"].items():
        assert schema.name == SCHEMA_OF[topic] and schema.encoding == "jsonschema"
        assert json.loads(schema.data)["title"] == schema.name
        assert log["channels"][topic].message_encoding == "json"
    counts = {topic: log["summary"].statistics.channel_message_counts[c.id] for topic, c in log["channels"].items()}
    assert counts == {topic: FRAMES for topic in TOPICS - {"/tf"}} | {"/tf": FRAMES + 1 + len(CAMERAS)}
    pairs = Counter((m["parent_frame_id"], m["child_frame_id"]) for _, _, m in log["messages"]["/tf"])
    assert pairs == Counter({("map", "ego"): FRAMES, ("ego", "lidar"): 1} | {("ego", c): 1 for c in CAMERAS})
    first = min(t for t, _, _ in log["messages"]["/tf"])
    assert all(t == first for t, _, m in log["messages"]["/tf"] if m["parent_frame_id"] == "ego")
    # Camera frames are rotated counter-clockwise: CARLA yaw -60 (cam_left) is +60 deg about +z.
    rotation = {m["child_frame_id"]: m["rotation"] for _, _, m in log["messages"]["/tf"]
                if m["parent_frame_id"] == "ego"}
    assert rotation["cam_left"]["z"] == pytest.approx(np.sin(np.radians(30.0)))
    assert rotation["cam_right"]["z"] == pytest.approx(-np.sin(np.radians(30.0)))
    assert rotation["cam_front"] == {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}
    episode = log["metadata"]["episode"]
    assert episode["episode"] == "0" and episode["town"] == "procedural:1" and episode["vehicles"] == "3"
    assert episode["fps"] == "2" and episode["seed"].isdigit()


def test_live_log_times_and_payloads(generated: tuple[Any, Path]) -> None:
    config, out = generated
    log = read_log(out / "mcap" / "episode-000000.mcap")
    assert log["order"] == sorted(log["order"])
    for topic in TOPICS - {"/tf"}:
        times = [t for t, _, _ in log["messages"][topic]]
        assert len(set(times)) == FRAMES and times == sorted(times)
        for log_time, publish_time, message in log["messages"][topic]:
            assert log_time == publish_time
            assert message["timestamp"]["sec"] * 1_000_000_000 + message["timestamp"]["nsec"] == log_time
    assert np.allclose(np.diff([t for t, _, _ in log["messages"]["/ego/state"]]), 1e9 / config.fps)
    for _, _, cloud in log["messages"]["/lidar/points"]:
        assert cloud["frame_id"] == "ego" and cloud["point_stride"] == 13
        assert [(f["name"], f["offset"], f["type"]) for f in cloud["fields"]] == [
            ("x", 0, FLOAT32), ("y", 4, FLOAT32), ("z", 8, FLOAT32), ("label", 12, UINT8)]
        payload = base64.b64decode(cloud["data"])
        points = decode_points(cloud)
        assert len(points) > 0 and len(payload) == len(points) * cloud["point_stride"]
        assert np.all(np.isfinite(points["x"])) and np.any(points["label"] > 0)
    for topic in CAMERA_TOPICS:
        for _, _, image in log["messages"][topic]:
            assert image["format"] == "jpeg" and image["frame_id"] == topic.split("/")[2]
            decoded = cv2.imdecode(np.frombuffer(base64.b64decode(image["data"]), np.uint8), cv2.IMREAD_COLOR)
            assert decoded.shape == (config.camera.height, config.camera.width, 3)
    _, _, aff = log["messages"]["/gt/affordances"][0]
    assert isinstance(aff["red_light"], int) and isinstance(aff["in_junction"], bool)
    assert {"speed_limit", "command", "target_point", "lateral_distance"} <= set(aff)


# ---------------------------------------------------------------------- export from the shard
def test_export_has_the_same_channels_and_the_stored_points(generated: tuple[Any, Path], exported: Path) -> None:
    _, out = generated
    root = out / "shard-000-0000"
    live, export = read_log(out / "mcap" / "episode-000000.mcap"), read_log(exported)
    assert not exported.with_name(exported.name + ".tmp").exists()
    assert set(export["channels"]) == set(live["channels"])
    assert {t: s.name for t, s in export["schemas"].items()} == {t: s.name for t, s in live["schemas"].items()}
    assert {t: len(m) for t, m in export["messages"].items()} == {t: len(m) for t, m in live["messages"].items()}
    assert export["order"] == sorted(export["order"])
    assert [t for t, _, _ in export["messages"]["/ego/state"]] == [round(k * 1e9 / 2) for k in range(FRAMES)]
    assert export["metadata"]["episode"]["seed"] == live["metadata"]["episode"]["seed"]

    table = pq.read_table(next((root / "data").rglob("*.parquet")), columns=[LIDAR_KEY])
    ranges = np.asarray(table.column(0).to_pylist(), dtype=np.float32)
    clouds = export["messages"]["/lidar/points"]
    live_clouds = live["messages"]["/lidar/points"]
    for image, (_, _, cloud), (_, _, live_cloud) in zip(ranges, clouds, live_clouds, strict=True):
        points = decode_points(cloud)
        assert cloud["point_stride"] == 12 and [f["name"] for f in cloud["fields"]] == ["x", "y", "z"]
        assert len(points) == np.count_nonzero(image)
        reference = decode_points(live_cloud)  # same ranges, angles and mount: the same float32 points
        for axis in "xyz":
            assert np.array_equal(points[axis], reference[axis])
    for (_, _, a), (_, _, b) in zip(export["messages"]["/ego/state"], live["messages"]["/ego/state"], strict=True):
        assert a["pose"] == pytest.approx(b["pose"]) and a["speed"] == pytest.approx(b["speed"])


def test_export_rejects_bad_inputs(generated: tuple[Any, Path], tmp_path: Path) -> None:
    _, out = generated
    root = out / "shard-000-0000"
    target = tmp_path / "bad.mcap"
    with pytest.raises(FileNotFoundError, match="does-not-exist"):
        export_episode_to_mcap(tmp_path / "does-not-exist", 0, target)
    bare = tmp_path / "bare"
    (bare / "meta").mkdir(parents=True)
    with pytest.raises(FileNotFoundError, match=re.escape(str(bare / SIDECAR))):
        export_episode_to_mcap(bare, 0, target)
    for index in (1, -1):
        with pytest.raises(ValueError, match=rf"{re.escape(str(root))}.*valid: 0\.\.0"):
            export_episode_to_mcap(root, index, target)
    with pytest.raises(ValueError, match="is a directory"):
        export_episode_to_mcap(root, 0, bare)
    assert list(tmp_path.glob("bad.mcap*")) == [] and not (tmp_path / "bare.tmp").exists()


# ---------------------------------------------------------------------- writer contract on synthetic frames
def _record(k: int, time_ns: int, events: list[dict] | None = None) -> FrameRecord:
    rng = np.random.default_rng(k)
    affordances = {name: 0.0 for name in ("lateral_distance", "relative_angle", "vehicle_distance",
                                          "traffic_light_distance", "stop_sign_distance", "pedestrian_distance",
                                          "red_light", "stop_sign", "hazard_stop")}
    affordances |= {"command": 4, "speed_limit": float("nan"), "in_junction": np.bool_(True),
                    "target_point": (1.0, 2.0)}
    return FrameRecord(time_ns=time_ns, frame_index=k,
                       images={"cam_front": rng.integers(0, 255, (16, 24, 3), dtype=np.uint8)},
                       points=rng.normal(size=(5, 3)).astype(np.float32), point_labels=None,
                       state=np.zeros(5, np.float32), pose=np.array([1.0, 2.0, 0.0, 0.5], np.float32),
                       action=np.array([0.1, 0.2], np.float32), affordances=affordances, events=events)


def test_writer_events_time_order_and_lifecycle(tmp_path: Path) -> None:
    spec = EpisodeSpec(7, "procedural:1", 0, 123)
    path = tmp_path / "a" / "b" / "log.mcap"
    writer = EpisodeMcapWriter(path, spec, 2, layout=SensorLayout.from_configs())
    assert writer.tmp_path.exists() and not path.exists()
    writer.write_record(_record(0, 1_000))
    writer.write_record(_record(1, 2_000, events=[{"kind": "off_lane", "step": 3, "impact_speed": 0.0}]))
    writer.write_record(_record(2, 2_000, events=[]))  # equal times are fine; an empty list writes nothing
    with pytest.raises(ValueError, match=rf"{re.escape(str(path))}.*monotonic"):
        writer.write_record(_record(3, 1_500))
    unknown = EpisodeMcapWriter(tmp_path / "unknown.mcap", spec, 2)
    with pytest.raises(ValueError, match=r"unknown\.mcap.*cam_side"):
        unknown.write_record(replace(_record(0, 0), images={"cam_side": np.zeros((8, 8, 3), np.uint8)}))
    unknown.abort()
    assert writer.close() == path and writer.close() == path and writer.closed
    with pytest.raises(RuntimeError, match="closed"):
        writer.write_record(_record(4, 3_000))
    log = read_log(path)
    events = log["messages"][EVENTS_TOPIC]
    assert [(t, m["events"][0]["kind"]) for t, _, m in events] == [(2_000, "off_lane")]
    _, _, aff = log["messages"]["/gt/affordances"][0]
    assert aff["speed_limit"] is None and aff["in_junction"] is True and aff["target_point"] == {"x": 1.0, "y": 2.0}

    aborted = EpisodeMcapWriter(tmp_path / "aborted.mcap", spec, 2)
    aborted.write_record(_record(0, 0))
    aborted.abort()
    aborted.abort()
    assert list(tmp_path.glob("aborted*")) == []
    with pytest.raises(KeyError), EpisodeMcapWriter(tmp_path / "ctx.mcap", spec, 2):
        raise KeyError("boom")
    assert list(tmp_path.glob("ctx*")) == []


def test_live_write_takes_events_and_names_missing_vectors(tmp_path: Path) -> None:
    record = _record(0, 0)
    world = SimpleNamespace(affordances=lambda: SimpleNamespace(as_dict=lambda: dict(record.affordances)))
    sensors = SimpleNamespace(time=0.5, images=dict(record.images), lidar=None)
    frame = {"observation.state": record.state, "observation.pose": record.pose, "action": record.action}
    path = tmp_path / "live.mcap"
    with EpisodeMcapWriter(path, EpisodeSpec(0, "procedural:1", 0, 1), 2) as writer:
        writer.write_record(mcap_record(frame, sensors, world, writer.frames,
                                        events=[{"kind": "collision_vehicle", "step": 10}]))
        with pytest.raises(ValueError, match=r"frame 1 has no \['action'\]"):
            mcap_record({k: v for k, v in frame.items() if k != "action"}, sensors, world, writer.frames)
    log = read_log(path)
    assert "/lidar/points" not in log["channels"]  # no LiDAR in the rig: no empty channel either
    assert [t for t, _, _ in log["messages"][EVENTS_TOPIC]] == [500_000_000]
    assert Counter(m["child_frame_id"] for _, _, m in log["messages"]["/tf"]) == Counter({"ego": 1, "cam_front": 1})


def test_jpeg_keeps_rgb_channel_order() -> None:
    red = np.zeros((8, 8, 3), np.uint8)
    red[..., 0] = 255  # RGB red; cv2 decodes BGR, so red must come back in channel 2
    message = compressed_image_message(red, "cam_front", 1_500_000_000)
    decoded = cv2.imdecode(np.frombuffer(base64.b64decode(message["data"]), np.uint8), cv2.IMREAD_COLOR)
    assert decoded[..., 2].min() > 240 and decoded[..., :2].max() < 15
    assert message["timestamp"] == {"sec": 1, "nsec": 500_000_000} and message["frame_id"] == "cam_front"
    with pytest.raises(ValueError, match="cam_front"):
        compressed_image_message(red.astype(np.float32), "cam_front", 0)


def test_schemas_declare_bytes_as_base64() -> None:
    for name, schema in SCHEMAS.items():
        assert schema["title"] == name and schema["type"] == "object"
    for name in ("foxglove.CompressedImage", "foxglove.PointCloud"):
        assert SCHEMAS[name]["properties"]["data"]["contentEncoding"] == "base64"
    numeric = SCHEMAS["foxglove.PointCloud"]["properties"]["fields"]["items"]["properties"]["type"]["oneOf"]
    assert {"title": "FLOAT32", "const": 7} in numeric and {"title": "UINT8", "const": 1} in numeric


def test_mcap_log_does_not_import_the_generator() -> None:
    """The writer / exporter and the generator share ``plan.EpisodeSpec``; no import cycle between them."""
    import subprocess
    import sys

    code = ("import json, sys, data_engine.dataset.mcap_log; "
            "print(json.dumps(sorted(m for m in sys.modules if m.startswith('data_engine.dataset.'))))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    loaded = json.loads(out)
    assert "data_engine.dataset.mcap_log" in loaded and "data_engine.dataset.plan" in loaded
    assert "data_engine.dataset.generate" not in loaded and "data_engine.dataset.episode" not in loaded

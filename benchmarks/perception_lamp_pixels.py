"""How many pixels a lit signal lamp 20-30 m ahead keeps in the network input, per image option.

Drives the ego (quiet town, fixed weather, no traffic) up every signalised approach of a town until
the stop line is within ``--distance`` m, renders the cameras, and counts the lit-lamp pixels
(red: R - max(G, B) > 90; green: G - max(R, B) > 60) above the horizon of the native front camera, of the
front camera's part of the composite at each ``--image-size`` and of the signal view strip. The reference
in the same run is the native 320x160 front camera; ratios are input pixels / native pixels.

    .venv/bin/python benchmarks/perception_lamp_pixels.py --town town03 --distance 28
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from _common import write_result

from data_engine.sensors.rig import SensorConfig, SensorRig
from data_engine.sensors.weather import WeatherConfig
from data_engine.sim.planner import RoutePlanner
from data_engine.sim.props import PropsConfig
from data_engine.sim.traffic import TrafficConfig
from data_engine.sim.vehicle import EgoControl
from data_engine.sim.world import World, WorldConfig
from perception.config import ModelConfig
from perception.preprocess import network_image


def lit_pixels(image_hwc: np.ndarray) -> int:
    x = image_hwc.astype(np.int32)
    r, g, b = x[..., 0], x[..., 1], x[..., 2]
    return int((((r - np.maximum(g, b)) > 90) | ((g - np.maximum(r, b)) > 60)).sum())


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--town", default="town03")
    parser.add_argument("--distance", type=float, default=28.0, help="stop the ego this far before the stop line")
    parser.add_argument("--approaches", type=int, default=12)
    parser.add_argument("--sizes", nargs="+", default=["64x352", "96x448", "128x576", "160x704"])
    parser.add_argument("--out", default="benchmarks/results/perception_lamp_pixels.json")
    args = parser.parse_args(argv)
    world = World.from_config(WorldConfig(town=args.town, traffic=TrafficConfig(num_vehicles=0),
                                          props=PropsConfig(buildings=False), pedestrian_crossings_per_minute=0.0,
                                          ambient_pedestrians_per_minute=0.0))
    net = world.network
    planner = RoutePlanner(net)
    rig = None
    configs = {f"composite {s}": ModelConfig.from_preset("cpu", image_height=int(s.split("x")[0]),
                                                         image_width=int(s.split("x")[1])) for s in args.sizes}
    configs["cpu 64x352 + signal view 64"] = ModelConfig.from_preset("cpu", signal_view_height=64)
    rows = []
    for lane in net.lanes:
        if len(rows) >= args.approaches:
            break
        if not lane.is_connector or lane.tl_id is None or net.lanes[lane.from_lane].length < args.distance + 10:
            continue
        world.reset(len(rows), route=planner.build_route([lane.from_lane, lane.index, lane.to_lane]))
        if rig is None:
            rig = SensorRig(world, SensorConfig(weather=WeatherConfig(randomize=False)))
        rig.reset(0)
        for _ in range(600):
            if world.affordances().traffic_light_distance < args.distance:
                break
            world.step(EgoControl(steer=0.0, long=0.4))
        distance = float(world.affordances().traffic_light_distance)
        if not distance < args.distance:
            continue
        frame = rig.read()
        cams = [frame.images[k] for k in ("cam_left", "cam_front", "cam_right")]
        horizon = cams[1].shape[0] // 2
        width = cams[1].shape[1]
        crop = (3 * width - 704) // 2  # the composite keeps the centre 704 of left | front | right
        front_columns = (width - crop, 2 * width - crop)
        native = lit_pixels(cams[1][:horizon])
        if native == 0:
            continue  # lamp hidden (occluded, out of view): says nothing about resolution
        row = {"connector": int(lane.index), "distance_m": round(distance, 2), "native_front_px": native}
        for name, cfg in configs.items():
            image = (network_image(cams, 704, cfg) * 255).round().astype(np.uint8).transpose(1, 2, 0)
            # Only the front camera's columns of the composite (the side cameras see other heads).
            left, right = (round(c * cfg.image_width / 704) for c in front_columns)
            row[name] = lit_pixels(image[: cfg.image_height // 2, left:right])
            if cfg.signal_view_height:
                row[name + " (strip)"] = lit_pixels(image[cfg.image_height:])
        rows.append(row)
    if not rows:
        print("no visible lamp found", file=sys.stderr)
        return 1
    keys = [k for k in rows[0] if k not in ("connector", "distance_m")]
    summary = {k: float(np.mean([r[k] for r in rows])) for k in keys}
    ratios = {k: summary[k] / summary["native_front_px"] for k in keys}
    for k in keys:
        print(f"{k:36s} {summary[k]:6.1f} px  ({ratios[k]:.2f} x native)")
    write_result(args.out, {"town": args.town, "distance_m": args.distance, "approaches": len(rows),
                            "mean_lit_pixels": summary, "ratio_to_native": ratios, "per_approach": rows,
                            "load": "shared 2-core machine; pixel counts do not depend on load"},
                 benchmark="perception_lamp_pixels",
                 reference="the lit-pixel count of the native front camera at the same approaches")
    return 0


if __name__ == "__main__":
    sys.exit(main())

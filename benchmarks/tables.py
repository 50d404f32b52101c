"""Rewrite the generated sections of BENCHMARKS.md from the result files (no hand-copied figures).

Each generated section sits between two marker comments::

    <!-- tables.py:begin world_speed -->
    ... replaced on every run ...
    <!-- tables.py:end world_speed -->

and is rebuilt from the JSON files the benchmark scripts write to ``benchmarks/results/`` (see
``_common.write_result``) or, for ``driving``, from the evaluation directories under
``reports/driving/``. Every table row names the file it comes from and the git SHA it was measured
at; a section whose file is missing says so instead of keeping an old figure. Prose outside the
markers is left alone.

    .venv/bin/python benchmarks/tables.py            # rewrite BENCHMARKS.md in place
    .venv/bin/python benchmarks/tables.py --check    # exit 1 if BENCHMARKS.md is not up to date
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shlex
import sys
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"
DRIVING_DIRS = (
    "reports/driving/expert-ground_truth",
    "reports/driving/rule-ground_truth",
    "reports/driving/random-ground_truth",
)
MARKER = re.compile(
    r"<!-- tables\.py:begin (?P<name>[\w-]+) -->\n(?P<body>.*?)<!-- tables\.py:end (?P=name) -->", re.DOTALL
)

Payload = dict[str, Any]


class MissingResult(Exception):
    """A result file a section needs does not exist (the section then says so)."""


# ---------------------------------------------------------------------------------------------- helpers


def load_section(results: Path, name: str, key: str) -> tuple[Payload, Payload]:
    """A result file and one of its sections; MissingResult names both when the section is absent."""
    p = load(results, name)
    if key not in p:
        raise MissingResult(f"{name} (section {key})")
    return p, p[key]


def load(results: Path, name: str) -> Payload:
    path = results / name
    if not path.is_file():
        raise MissingResult(name)
    try:
        return json.loads(path.read_text())
    except json.JSONDecodeError as exc:
        raise ValueError(f"{path}: not valid JSON ({exc})") from exc


def sha_of(payload: Payload) -> str:
    """Short git SHA of the run, ``-dirty`` when the tree had uncommitted changes (from ``code_version``)."""
    version = str(payload.get("code_version", ""))
    dirty = "-dirty" if version.endswith("-dirty") else ""
    sha = str(payload.get("git_sha") or "")
    if not sha and "+g" in version:
        sha = version.split("+g", 1)[1].removesuffix("-dirty")
    return f"{sha[:7]}{dirty}" if sha else "unknown"


def source(name: str, payload: Payload) -> str:
    return f"`{name}` @ {sha_of(payload)}"


def command_of(payload: Payload) -> str:
    """The recorded command with the interpreter and checkout paths made relative (as a reader types it)."""
    words = shlex.split(str(payload.get("command", "")))
    if words and words[0].endswith("python"):
        words[0] = ".venv/bin/python" if "/.venv/" in words[0] else "python"
    return " ".join(shlex.quote(_checkout_relative(w)) for w in words)


def _checkout_relative(word: str) -> str:
    """An absolute path inside *a* checkout of this repository -> relative to its root (``--out=PATH`` too).

    The checkout a result was written in (e.g. /work/main) need not be the one rendering the tables (a CI
    clone), so the root is found from the tree's layout: the shortest tail of the path whose folder exists here.
    """
    key, sep, path = word.rpartition("=") if "=/" in word else ("", "", word)
    if not path.startswith("/"):
        return word
    parts = Path(path).parts[1:]
    for i in range(len(parts) - 1):
        if (ROOT / Path(*parts[i:])).parent.is_dir():
            return key + sep + str(Path(*parts[i:]))
    return word


def load_text(payload: Payload) -> str:
    start = payload.get("load_average_at_start_1_5_15min") or payload.get("load_average_before")
    end = (
        payload.get("load_average_at_end_1_5_15min")
        or payload.get("load_average_after")
        or payload.get("load_average_1_5_15min")
    )
    fmt = lambda v: "/".join(f"{x:.2f}" for x in v[:3])  # noqa: E731
    if start and end:
        return f"load average (1/5/15 min) {fmt(start)} at the start, {fmt(end)} at the end"
    return f"load average (1/5/15 min) {fmt(end)} when written" if end else "load not recorded"


def run_lines(name: str, payload: Payload) -> list[str]:
    machine = payload.get("machine", {})
    lines = [
        f"- `{name}`: {payload.get('date', 'date not recorded')}, git {sha_of(payload)}, "
        f"{machine.get('cpu_count', '?')}-core {machine.get('processor') or machine.get('machine', '?')}, "
        f"Python {machine.get('python', '?')}; {load_text(payload)}.",
        f"  Command: `{command_of(payload)}`",
    ]
    lines.append(
        f"  Reference (same run): {payload['reference']}."
        if payload.get("reference")
        else "  Reference: not recorded in this file (written before `_common.write_result` required it)."
    )
    return lines


def num(value: float | None, digits: int = 1) -> str:
    return "n/a" if value is None else f"{value:,.{digits}f}"


def ratio(value: float | None, digits: int = 2) -> str:
    return "n/a" if value is None else f"{value:.{digits}f}x"


def target(label: str, value: float | None, bound: float, fmt: str = "{:,.1f}") -> str:
    if value is None:
        return f"- Target {label}: not measured."
    return f"- Target {label}: **{'met' if value >= bound else 'missed'}** ({fmt.format(value)})."


def table(header: list[str], rows: list[list[str]], align: str | None = None) -> list[str]:
    align = align or ("|---" + "|---:" * (len(header) - 2) + "|---|")
    return ["| " + " | ".join(header) + " |", align, *("| " + " | ".join(r) + " |" for r in rows)]


# ---------------------------------------------------------------------------------------------- sections


def around(highway: Payload) -> str:
    runs = highway.get("sim_steps_per_s_before_and_after_ours")
    return f"; runs before / after ours: {' / '.join(num(v) for v in runs)}" if runs and len(runs) > 1 else ""


def world_speed(results: Path) -> list[str]:
    name = "world_speed.json"
    p = load(results, name)
    highway = p.get("highway_env")
    ref = highway["sim_steps_per_s"] if highway else None
    src = source(name, p)
    rows = [
        [
            f"mta-rl {p.get('town', r.get('town'))}, {r['vehicles']} vehicles",
            num(r["steps_per_s"]),
            ratio(r["steps_per_s"] / ref if ref else None, 1),
            src,
        ]
        for r in p["ours"]
    ]
    if highway:
        rows.append(
            [
                f"highway-env {highway['env']} ({highway['vehicles_mean']} vehicles on average)",
                f"{num(ref)} ({num(highway['sim_steps_per_s_with_resets'])} counting resets{around(highway)})",
                "1.0x",
                src,
            ]
        )
    else:
        rows.append(["highway-env intersection-v0", "not measured (its venv could not be set up)", "n/a", src])
    sixty = next((r["steps_per_s"] for r in p["ours"] if r["vehicles"] == 60), None)
    lines = [
        *run_lines(name, p),
        "",
        *table(["simulator", "sim steps/s", "ratio to highway-env (step only)", "source"], rows),
    ]
    lines += [
        "",
        target(">= 3,000 sim steps/s with 60 vehicles", sixty, 3000.0),
        target(">= 10x highway-env with 60 vehicles", sixty / ref if sixty and ref else None, 10.0, "{:.1f}x"),
    ]
    return lines


def profile_world(results: Path) -> list[str]:
    name = "profile_breakdown.json"
    p, w = load_section(results, name, "world")
    src = source(name, p)
    rows = [
        [f"own time in `{module}`", f"{100 * share:.1f} %", src]
        for module, share in w["own_time_share_by_module"].items()
    ]
    rows += [
        [f"cumulative `{function}`", f"{100 * share:.1f} %", src]
        for function, share in w["top_cumulative_share"].items()
        if share < 1.0
    ]
    return [
        *run_lines(name, p),
        "",
        f"cProfile of {w['steps']} world steps, {w['town']}, {w['vehicles']} vehicles "
        f"({w['profiled_ms_per_step']} ms per step under the profiler; shares of "
        "`World.step`):",
        "",
        *table(["where", "share of World.step", "source"], rows),
    ]


def sensor_speed(results: Path) -> list[str]:
    name = "sensor_speed.json"
    p = load(results, name)
    src = source(name, p)
    labels = {
        "cameras": "cameras only (distance + per-camera frustum culling)",
        "cameras_no_culling": "cameras only, no culling (reference: every body drawn)",
        "lidar": "LiDAR only",
        "all": "**full frame (cameras + LiDAR)**",
    }
    rows = [
        [labels.get(k, k), num(m["frames_per_s"]), num(m["sensor_ms_per_frame"]), src] for k, m in p["modes"].items()
    ]
    ours, theirs = p["lidar"]["ours"], p["lidar"]["pybullet_rayTestBatch"]
    same = "identical" if ours["hits"] == theirs["hits"] else f"{ours['hits']} vs {theirs['hits']}"
    lidar_rows = [
        [
            "ours (open3d Embree `RaycastingScene`, static + per-scan dynamic scene)",
            num(ours["rays_per_s"] / 1e6, 2),
            num(ours["ms_per_scan"]),
            f"{ours['hits']:,}",
            src,
        ],
        [
            "plain `pybullet.rayTestBatch` (chunks of 16,383; only the calls timed)",
            num(theirs["rays_per_s"] / 1e6, 2),
            num(theirs["ms_per_scan"]),
            f"{theirs['hits']:,}",
            src,
        ],
        ["ratio", f"**{ratio(p['lidar']['ratio'], 1)}**", "", same, src],
    ]
    culling = p.get("camera_culling_speedup") or (
        p["modes"]["cameras"]["frames_per_s"] / p["modes"]["cameras_no_culling"]["frames_per_s"]
    )
    lines = [
        *run_lines(name, p),
        "",
        f"{p['town']}, {p['vehicles']} vehicles; each frame = one world step + one sensor read.",
        "",
    ]
    lines += table(["mode", "frames/s", "sensor ms / frame", "source"], rows)
    lines += ["", f"Culling buys {culling:.2f}x on the cameras.", ""]
    lines += table(
        [f"LiDAR, same {ours['rays']:,} rays, same scene + actors", "M rays/s", "ms / scan", "hits", "source"],
        lidar_rows,
    )
    lines += [
        "",
        target(">= 10 full frames/s", p["modes"].get("all", {}).get("frames_per_s"), 10.0),
        target(">= 2 M LiDAR rays/s", ours["rays_per_s"] / 1e6, 2.0, "{:.2f} M"),
        target(">= 4x the plain pybullet call", p["lidar"]["ratio"], 4.0, "{:.1f}x"),
    ]
    return lines


def profile_camera(results: Path) -> list[str]:
    name = "profile_breakdown.json"
    p, c = load_section(results, name, "camera")
    src = source(name, p)
    rows = [
        ["`SensorRig.read` (3 cameras, no LiDAR), ms per frame", num(c["ms_per_frame"]), src],
        ["`getCameraImage` (TinyRenderer), ms per camera", num(c["getCameraImage_ms_per_camera"]), src],
        ["`getCameraImage` share of the frame", f"{100 * c['getCameraImage_share']:.0f} %", src],
        ["image post-processing (sky, tint, noise), ms per camera", num(c["post_process_ms_per_camera"]), src],
        ["pose sync + culling, ms per frame", num(c["pose_sync_and_culling_ms_per_frame"]), src],
    ]
    return [
        *run_lines(name, p),
        "",
        f"cProfile of {c['frames']} camera frames, {c['town']}, {c['vehicles']} "
        "vehicles (the profiler inflates Python-side times; the shares are the "
        "figure):",
        "",
        *table(["what", "value", "source"], rows),
    ]


def lidar_speed(results: Path) -> list[str]:
    name = "lidar_speed.json"
    p = load(results, name)
    src = source(name, p)
    rows = [
        [
            f"{r['channels']} x {r['azimuth_steps']}",
            f"{r['rays_per_scan']:,}",
            num(r["ours_rays_per_s"] / 1e6, 2),
            num(r["open3d_cast_only_rays_per_s"] / 1e6, 2),
            num(r["pybullet_rays_per_s"] / 1e6, 2),
            f"**{ratio(r['ratio'], 1)}**",
            f"{100 * r['agreement']:.2f} %",
            src,
        ]
        for r in p["results"]
    ]
    first = p["results"][0]
    return [
        *run_lines(name, p),
        "",
        f"Synthetic grid: {first['static_boxes']} buildings + ground, "
        f"{first['dynamic_boxes']} vehicles, {first['threads']} thread(s); ratio = "
        "pybullet ms / ours ms.",
        "",
        *table(
            [
                "scan",
                "rays",
                "ours M rays/s",
                "open3d cast only M rays/s",
                "pybullet M rays/s",
                "ratio",
                "hit/range agreement",
                "source",
            ],
            rows,
        ),
    ]


def datagen_speed(results: Path) -> list[str]:
    name = "datagen_speed.json"
    p = load(results, name)
    src, ref = source(name, p), p["reference_sensors_only"]
    rows = [
        [
            str(r["workers"]),
            num(r["frames_per_s"]),
            ratio(r["ratio_to_sensor_floor"]),
            f"{r['bytes_per_frame'] / 1024:.0f} KiB",
            f"{r['hours_for_220k_frames']} h",
            f"{r['frames']:,}",
            src,
        ]
        for r in p["results"]
    ]
    two = next((r["frames_per_s"] for r in p["results"] if r["workers"] == 2), None)
    size = (
        f"{p['episodes_per_worker']} episode(s) per worker x {p['frames_per_episode']} recorded frames, "
        f"{p['vehicles']} vehicles, "
        if "episodes_per_worker" in p
        else ""
    )
    return [
        *run_lines(name, p),
        "",
        f"{size}sensor rig alone: {num(ref['frames_per_s'])} frames/s.",
        "",
        *table(
            [
                "workers",
                "recorded frames/s",
                "ratio to sensor floor",
                "bytes / frame",
                "220k frames",
                "frames timed",
                "source",
            ],
            rows,
        ),
        "",
        target(">= 15 recorded frames/s with 2 workers", two, 15.0),
    ]


def profile_datagen(results: Path) -> list[str]:
    name = "profile_breakdown.json"
    p, d = load_section(results, name, "datagen")
    src = source(name, p)
    labels = {
        "cameras_ms": "camera rendering",
        "lidar_ms": "LiDAR",
        "world_ms": "world steps (all control steps)",
        "expert_ms": "expert",
        "lerobot_add_frame_ms": "LeRobot add_frame",
        "lerobot_save_episode_ms": "LeRobot save_episode",
        "lerobot_finalize_ms": "LeRobot finalize",
        "scene_build_ms": "scene build (one-off)",
        "other_ms": "other (process set-up, sidecar, card)",
    }
    rows = [[labels.get(k, k), num(v), src] for k, v in d["per_recorded_frame"].items()]
    rows.append(["**wall time**", f"**{num(d['wall_ms_per_frame'])}**", src])
    return [
        *run_lines(name, p),
        "",
        f"One `generate()` episode of {d['frames']} recorded frames ({d['town']}, "
        f"{d['vehicles']} vehicles, one worker, wall-clock wrappers): {d['note']}.",
        "",
        *table(["stage", "ms per recorded frame", "source"], rows),
    ]


def perception_speed(results: Path) -> list[str]:
    name = "perception_speed.json"
    p = load(results, name)
    src = source(name, p)
    rows, flops = [], []
    for preset, r in p["results"].items():
        with_data = r.get("ours_with_data_samples_per_s")
        rows.append(
            [
                preset,
                num(r["plain_backbones_samples_per_s"]),
                f"{num(r['ours_synthetic_samples_per_s'])} (**{ratio(r['ratio_synthetic'])}**)",
                "not measured (no --data)"
                if with_data is None
                else f"{num(with_data)} ({ratio(r['ratio_with_data'])})",
                f"{num(r['latency_batch1_ms'])} ms",
                src,
            ]
        )
        flops.append(
            [
                preset,
                num(r["ours_gflops"], 2),
                num(r["plain_backbones_gflops"], 2),
                ratio(r["flop_ceiling_ratio"], 3),
                ratio(r["ratio_synthetic"], 2),
                src,
            ]
        )
    return [
        *run_lines(name, p),
        "",
        f"torch {p.get('torch')}, {p.get('threads')} threads, batch {p.get('batch')}.",
        "",
        *table(
            [
                "preset",
                "plain backbones samples/s",
                "ours, synthetic batches (ratio)",
                "ours, from the cache via DataLoader (ratio)",
                "latency batch 1",
                "source",
            ],
            rows,
        ),
        "",
        *table(
            [
                "preset",
                "ours GFLOPs",
                "plain backbones GFLOPs",
                "FLOP ceiling of the ratio",
                "measured (synthetic)",
                "source",
            ],
            flops,
        ),
        "",
        target(
            ">= 0.8x of the backbone floor, cpu preset",
            p["results"].get("cpu", {}).get("ratio_synthetic"),
            0.8,
            "{:.2f}x",
        ),
    ]


POLICY_FILES = ("policy_speed_env_before_oracle_speedup.json", "policy_speed_env.json", "policy_speed.json",
                "policy_speed_train_freq.json")


def perception_lamp_pixels(results: Path) -> list[str]:
    name = "perception_lamp_pixels.json"
    p = load(results, name)
    src = source(name, p)
    per = p["per_approach"]
    rows = []
    for option, mean in p["mean_lit_pixels"].items():
        values = [int(a[option]) for a in per if option in a]
        rows.append([option, num(mean), f"{min(values)}-{max(values)}" if values else "n/a",
                     ratio(p["ratio_to_native"][option]), src])
    lines = run_lines(name, p)
    lines += [
        f"{p['town']}: {p['approaches']} signalised approaches, stop line {p['distance_m']:.0f} m ahead; lit-lamp "
        "pixels above the horizon of the front camera's part of the network input.",
        "",
    ]
    lines += table(["network input", "mean lit pixels", "range", "ratio to native 320x160", "source"], rows)
    return lines


def route_geometry(results: Path) -> list[str]:
    name = "route_geometry.json"
    p = load(results, name)
    src = source(name, p)
    rows = []
    for town, entry in p["towns"].items():
        labels = (("raw_polygon", "raw lane polygon"), ("default", f"rounded, sigma {p['smoothing_sigma_m']} m"),
                  ("shipped_routes", "shipped route file"))
        for kind, label in labels:
            f = entry.get(kind)
            if f is None:
                continue
            changes = (f"{f['routes_with_lane_change']} ({num(f['lane_changes_per_km'], 2)} / km)"
                       if "lane_changes" in f else "—")
            rows.append([town, label, str(f["routes"]), num(f["km"]), str(f["routes_through_reversed_joints"]),
                         changes, num(f["steps_over_0.2_rad_per_km"]), num(f["steps_over_0.1_rad_per_km"]),
                         num(f["max_step_rad"], 2), str(f["reversals_left"]),
                         num(f.get("max_off_raw_polygon_m"), 2) if "max_off_raw_polygon_m" in f else "—", src])
    lines = run_lines(name, p)
    lines += [f"{p['routes_per_town']} seeded random routes of >= {p['min_length_m']:.0f} m per town "
              f"(seed {p['seed']}) and the shipped evaluation routes; heading steps between consecutive ~1 m route "
              "segments.", ""]
    lines += table(["town", "route", "routes", "km", "through reversed joints", "with a lane change",
                    "steps > 0.2 rad / km", "steps > 0.1 rad / km", "max step rad", "reversals left",
                    "max off polygon m", "source"], rows,
                   align="|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|")
    loop = p.get("label_steps_in_loop", {})
    loop_rows = []
    for town, entry in loop.get("towns", {}).items():
        for kind, label in (("raw_polygon", "raw lane polygon"), ("default", "rounded")):
            for where, f in entry.get(kind, {}).items():
                loop_rows.append([town, label, where, str(f["steps"]), num(f["p50_rad"], 4), num(f["p99_rad"], 3),
                                  num(f["max_rad"], 3), src])
    if loop_rows:
        lines += ["", f"In the loop: the expert drives {loop['seeds']} quiet episodes of {loop['steps']} world steps "
                  "per town with each route geometry; |change of relative_angle| from one world step to the next "
                  "while faster than 2 m/s (the label a camera has to follow):", ""]
        lines += table(["town", "route", "on", "steps", "p50 rad", "p99 rad", "max rad", "source"], loop_rows,
                       align="|---|---|---|---:|---:|---:|---:|---|")
    return lines


def policy_speed(results: Path) -> list[str]:
    found = {}
    for name in POLICY_FILES:
        try:
            found[name] = load(results, name)
        except MissingResult:
            continue
    if not found:
        raise MissingResult(" / ".join(POLICY_FILES))
    lines: list[str] = []
    for name, p in found.items():
        lines += run_lines(name, p)
    env_rows, sac_rows = [], []
    for name, p in found.items():
        f, src = p["figures"], source(name, p)
        world = f.get("world_control_steps_per_s")
        for obs in ("ground_truth", "noisy"):
            if f"{obs}_env_steps_per_s" in f:
                env_rows.append(
                    [
                        obs,
                        num(f[f"{obs}_env_steps_per_s"], 0),
                        f"World.step {num(world, 0)}",
                        f"**{ratio(f[f'{obs}_vs_world'])}**",
                        ">= 0.7",
                        src,
                    ]
                )
        if "predicted_env_steps_per_s" in f:
            env_rows.append(
                [
                    f"predicted ({f.get('predicted_checkpoint', '')})",
                    num(f["predicted_env_steps_per_s"]),
                    f"rig + Predictor {num(f['rig_plus_predictor_per_s'])}",
                    f"**{ratio(f['predicted_vs_rig_plus_predictor'])}**",
                    ">= 0.8",
                    src,
                ]
            )
        bursts = f"sbx_tf{f.get('sbx_train_freq')}"
        for prefix, label in (("sac", "SB3 SAC (torch, 1 thread)"), ("sbx", "SBX SAC (JAX)"),
                              (bursts, f"SBX SAC (JAX), train_freq {f.get('sbx_train_freq')}")):
            if f"{prefix}_env_steps_per_s" in f:
                sac_rows.append(
                    [
                        label,
                        num(f[f"{prefix}_env_steps_per_s"]),
                        num(f[f"{prefix}_trivial_env_steps_per_s"]),
                        f"**{ratio(f[f'{prefix}_env_vs_trivial'])}**",
                        src,
                    ]
                )
    lines += ["", "Control steps at 10 Hz (2 sim steps), fixed action, best of rounds:", ""]
    lines += table(["observation", "env steps/s", "reference steps/s", "ratio", "target", "source"], env_rows)
    if sac_rows:
        lines += ["", "SAC training throughput (Table II settings, one update per env step):", ""]
        lines += table(
            ["backend", "on DrivingEnv (env steps/s)", "on a trivial 12-dim env", "ratio (env cost)", "source"],
            sac_rows,
        )
    for name, p in found.items():
        f = p["figures"]
        if "sac_env_steps_per_s" in f:
            hours = [
                f"{label} {1e6 / f[key] / 3600:.1f} h"
                for key, label in (("sac_env_steps_per_s", "SB3"), ("sbx_env_steps_per_s", "SBX"))
                if f.get(key)
            ]
            sbx = f"; SBX is {f['sbx_vs_sb3_on_env']:.2f}x SB3 on the env" if f.get("sbx_vs_sb3_on_env") else ""
            lines += ["", f"1M env steps at these rates (`{name}`): {', '.join(hours)}{sbx}."]
        bursts = f"sbx_tf{f.get('sbx_train_freq')}"
        if f.get(f"{bursts}_vs_sbx_on_env"):
            lines += ["", f"`{name}`: SBX with train_freq {f['sbx_train_freq']} (bursts of {f['sbx_train_freq']} "
                      f"updates, one per env step) is **{ratio(f[f'{bursts}_vs_sbx_on_env'])}** SBX's env steps/s "
                      f"with train_freq 1 on the env: 1M env steps in "
                      f"{1e6 / f[f'{bursts}_env_steps_per_s'] / 3600:.1f} h instead of "
                      f"{1e6 / f['sbx_env_steps_per_s'] / 3600:.1f} h."]
    return lines


def eval_speed(results: Path) -> list[str]:
    name = "eval_speed.json"
    p = load(results, name)
    f, src, s = p["figures"], source(name, p), p.get("setting", {})
    rows = [
        [
            "evaluation, ground truth",
            num(f["evaluation_control_steps_per_s"]),
            f"World.step replay {num(f['world_step_alone_control_steps_per_s'])}"
            f"{'' if f.get('all_replays_reproduce_the_state') else ' (replay state differs!)'}",
            f"**{ratio(f['ratio_eval_to_world'])}**",
            ">= 0.8",
            src,
        ]
    ]
    pred = p.get("predicted")
    if pred:
        rows.append(
            [
                f"evaluation, predicted (`{pred['preset']}` preset, {pred['torch_threads']} torch thread)",
                num(pred["evaluation_control_steps_per_s"], 2),
                f"rig + Predictor {num(pred['rig_plus_predictor_alone_steps_per_s'], 2)}",
                f"**{ratio(pred['ratio_eval_to_rig_plus_predictor'])}**",
                "—",
                src,
            ]
        )
    setting = (
        f"{s.get('agent')} on {s.get('routes')} {s.get('town')} routes, {s.get('vehicles')} vehicles, at most "
        f"{s.get('max_steps')} control steps each"
        if s
        else ""
    )
    extra = [f"Machine load noted by the run: {p['load']}."] if p.get("load") else []
    return [
        *run_lines(name, p),
        "",
        f"{setting}.",
        *extra,
        "",
        *table(["what", "control steps/s", "reference", "ratio", "target", "source"], rows),
    ]


def _driving_grids(dirs: list[Path], note: str, ended: str | None) -> list[str]:
    """The density-60 driving table of ``dirs`` and how their episodes ended (``ended``: the line above that
    table, None for none); ``note`` follows the list of sources."""
    from driving_tables import driving_table

    return [
        f"Generated from {', '.join(f'`{d.relative_to(ROOT)}`' for d in dirs)} {note}",
        "",
        driving_table(dirs, 60, source_column=True),
        "",
        *([ended, ""] if ended else []),
        *termination_table(dirs),
    ]


def _require(dirs: list[Path]) -> None:
    missing = [d for d in dirs if not (d / "eval_info.json").is_file()]
    if missing:
        raise MissingResult(", ".join(f"{d.relative_to(ROOT)}/eval_info.json" for d in missing))


def _grids_under(names: tuple[str, ...], note: str, ended: str | None, base: str = "reports/driving") -> list[str]:
    """``_driving_grids`` of the grids ``base/<name>`` (all required)."""
    dirs = [ROOT / base / name for name in names]
    _require(dirs)
    return _driving_grids(dirs, note, ended)


def driving(results: Path) -> list[str]:
    dirs = [ROOT / d for d in DRIVING_DIRS]
    _require(dirs)
    # Trained agents on ground truth where they exist (reports/driving/sac*-ground_truth/), after the baselines.
    trained = (ROOT / "reports" / "driving").glob("sac*-ground_truth")
    dirs += sorted(d for d in trained if (d / "eval_info.json").is_file())
    return _driving_grids(dirs, "(`eval_info.json` + `config.json`; mean ± std over the repeats, density 60):",
                          "How the episodes of each whole grid (all towns and densities) ended, and their summed "
                          "episode wall time:")


# Perception in the loop (issue 10): agents on noisy / predicted observations, the same agent on ground truth.
# The top-level grids: 15 m hold windows, the error model of perception-offsets, SAC runs sac-dense / sac-sparse.
PERCEPTION_LOOP_DIRS = (
    "reports/driving/rule-noisy",
    "reports/driving/rule-predicted",
    "reports/driving/sac_dense-ground_truth",
    "reports/driving/sac_dense-noisy",
    "reports/driving/sac_dense_700k-noisy",
    "reports/driving/sac_dense_shield-noisy",
    "reports/driving/sac_sparse-noisy",
    "reports/driving/sac_dense-predicted",
    "reports/driving/sac_dense_shield-predicted",
)


def driving_perception(results: Path) -> list[str]:
    """Grids with perception in the loop, where they exist (a grid not run yet is named as missing)."""
    dirs = [ROOT / d for d in PERCEPTION_LOOP_DIRS if (ROOT / d / "eval_info.json").is_file()]
    if not dirs:
        raise MissingResult(", ".join(f"{d}/eval_info.json" for d in PERCEPTION_LOOP_DIRS))
    absent = [Path(d).name for d in PERCEPTION_LOOP_DIRS if not (ROOT / d / "eval_info.json").is_file()]
    note = ("(density 60; `noisy` grids have 3 repeats, `predicted` grids 1, so their ± is 0). Directory = "
            "`<agent>-<observation>`; `sac_dense` / `sac_sparse` are SAC trained on `noisy` observations with "
            "the dense / sparse reward (`reports/policy/sac-dense/`, `reports/policy/sac-sparse/`; `sac_dense` = "
            "its final 1M-step model, `sac_dense_700k` = the end of its best training window, chosen from the "
            "training curve), `_shield` with the safety wrapper."
            + (f" Not run yet: {', '.join(f'`{a}`' for a in absent)}." if absent else ""))
    return _driving_grids(dirs, note, "How the episodes of each whole grid ended:")


# The no-progress hold window (issue 10), one agent and one error model (perception-main's) under three windows:
# 6 m everywhere (the grids before 2026-12-24, hold-6m/), 15 m at red lights only (the sensitivity run,
# light-hold-15/), 15 m at red lights and behind a stopped lead (the default on 2026-12-24, hold-15/). The noisy-trained
# SAC of the morning of 2026-12-24 (reports/policy/sac-noisy-dense/); its model was lost with its machine before
# its ground-truth grid at 15 / 15 m ran.
HOLD_GRIDS = (
    "hold-6m/rule-noisy", "light-hold-15/rule-noisy", "hold-15/rule-noisy",
    "hold-6m/sac_noisy-noisy", "light-hold-15/sac_noisy-noisy", "hold-15/sac_noisy-noisy",
    "hold-6m/sac_noisy-ground_truth", "light-hold-15/sac_noisy-ground_truth",
)


def driving_light_hold(results: Path) -> list[str]:
    """The same agents and seeds under the three no-progress hold windows, side by side."""
    return _grids_under(HOLD_GRIDS, "(density 60, 3 repeats; per agent: `hold-6m/` the 6 m window everywhere, "
                        "`light-hold-15/` 15 m at red lights only, `hold-15/` 15 m at red lights and behind a "
                        "stopped lead, the default on 2026-12-24 (now: 30 m at red lights); all with the error "
                        "model of perception-main):", None)


# The red-light window of the afternoon of 2026-12-24 (15 m; 15 m behind a stopped lead, as now): the main run's
# grids as they were before the window became the lookahead D (evening), moved to hold-15-offsets/ (and netgen07's
# SAC on noisy to netgen07/hold-15/). Only no_progress episodes can differ between the two windows (the counter is
# the only thing the window changes, and a wider one counts a subset of the steps).
HOLD_15_OFFSETS_DIRS = (
    "hold-15-offsets/rule-noisy", "hold-15-offsets/sac_dense-noisy", "hold-15-offsets/sac_dense_700k-noisy",
    "hold-15-offsets/sac_dense_shield-noisy", "hold-15-offsets/sac_dense-ground_truth",
    "netgen07/hold-15/rule-noisy", "netgen07/hold-15/sac_dense-noisy",
)


def driving_hold_15_offsets(results: Path) -> list[str]:
    return _grids_under(HOLD_15_OFFSETS_DIRS, "(density 60, 3 repeats; `--no-progress-light-hold 15`: the red-light "
                        "window of the afternoon of 2026-12-24, the main run's grids as first reported; `noisy` with "
                        "the lane-offset error model):", "How the episodes of each whole grid ended:")


# Zero-shot on the SUMO net netgen07 (never trained on): policy_paper_experiment.sh STAGE=netgen.
NETGEN_DIRS = ("expert-ground_truth", "rule-ground_truth", "sac_dense-ground_truth", "rule-noisy", "sac_dense-noisy")


def driving_netgen(results: Path) -> list[str]:
    return _grids_under(NETGEN_DIRS, "(netgen07's 10 shipped routes x 20 / 40 / 60 vehicles x 3 repeats = 90 "
                        "episodes per agent; density 60 below; current hold windows; `noisy` with the lane-offset "
                        "error model):", "How the episodes of each whole grid ended:", base="reports/driving/netgen07")


# The 6 m-window grids of agents that were not rerun at the new default (the ground-truth SAC runs' models were
# lost with their machine), beside the baselines of the same window.
HOLD_6M_DIRS = ("expert-ground_truth", "rule-ground_truth", "sac-ground_truth", "sac_500k-ground_truth",
                "sac_850k-ground_truth", "sac_1m-ground_truth", "sac_shield-ground_truth")


def driving_hold_6m(results: Path) -> list[str]:
    return _grids_under(HOLD_6M_DIRS, "(the 6 m no-progress window before 2026-12-24; density 60, 3 repeats):",
                        "How the episodes of each whole grid ended:", base="reports/driving/hold-6m")


# The grids run before the route geometry fix of 2026-12-24 (d27eb07: reversed SUMO joint lanes skipped, corners
# rounded; every route_sha256 changed), moved from the top level to routes-v1/ when the top level was rerun.
ROUTES_V1_DIRS = (
    "expert-ground_truth", "rule-ground_truth", "random-ground_truth", "sac_dense-ground_truth", "rule-noisy",
    "sac_dense-noisy", "sac_dense_700k-noisy", "sac_dense_shield-noisy", "sac_sparse-noisy", "sac_dense-predicted",
    "rule-predicted", "sac_dense_shield-predicted", "lane10_signal64/sac_dense-predicted",
    "lane10_signal64/rule-predicted", "netgen07/expert-ground_truth", "netgen07/rule-ground_truth",
    "netgen07/sac_dense-ground_truth", "netgen07/rule-noisy", "netgen07/sac_dense-noisy",
)


def driving_routes_v1(results: Path) -> list[str]:
    return _grids_under(ROUTES_V1_DIRS, "(the route files before the route geometry fix of 2026-12-24; density 60; "
                        "ground truth / noisy 3 repeats, predicted 1; `noisy` with the lane-offset error model, "
                        "`predicted` with the rebuilt perception-offsets checkpoint, `lane10_signal64/` with the "
                        "lane-weighted one; the netgen07 rows are that town's, the rest Town01-03):",
                        "How the episodes of each whole grid ended:", base="reports/driving/routes-v1")


# The next generation of grids (2026-12-25), beside the published ones until it is complete: the traffic after the
# roundabout fix (356d9f8: rows leave the Town03 roundabout within a lap), `noisy` with the error model of the v4
# checkpoint (perception-v4-lane10-signal64-sb32, the policy's perception since 2026-12-25) fitted on its held-out
# frames, SAC sac-v4 trained on that error model; `rule-predicted` with the previous checkpoint. Every grid here
# differs from the top level's in traffic (one coupled system).
V3_DIRS = (
    "expert-ground_truth", "rule-ground_truth", "random-ground_truth", "sac_v4-ground_truth", "rule-noisy",
    "sac_v4-noisy", "sac_v4_shield-noisy", "rule-predicted", "sac_v4-predicted", "v4-rule-predicted",
    "v4onpolicy-rule-predicted", "sac_v5-ground_truth", "sac_v5-noisy", "sac_v5_shield-noisy", "sac_v5_sparse-noisy",
)


def driving_v3(results: Path) -> list[str]:
    """The v3 grids that exist (a grid not run yet is named as missing)."""
    base = ROOT / "reports" / "driving" / "v3"
    dirs = [base / d for d in V3_DIRS if (base / d / "eval_info.json").is_file()]
    if not dirs:
        raise MissingResult(", ".join(f"reports/driving/v3/{d}/eval_info.json" for d in V3_DIRS))
    absent = [d for d in V3_DIRS if not (base / d / "eval_info.json").is_file()]
    note = ("(density 60; ground truth / noisy 3 repeats, predicted 1; `noisy` with the error model of "
            "`perception-v4-lane10-signal64-sb32` fitted on its held-out frames; `sac_v4`: SAC trained on that error "
            "model (`reports/policy/sac-v4/`), `_shield` with the safety wrapper; `sac_v5`: the same run with the "
            "start-pose augmentation against the pose lock (`--start-pose-probability 0.5`, `reports/policy/sac-v5/`), "
            "`sac_v5_sparse` its sparse-reward twin (Table VII); `rule-predicted`: predicted by the "
            "previous checkpoint `perception-offsets-lane10-signal64`; "
            "`v4-rule-predicted`: predicted by `perception-v4-lane10-signal64-sb32`, trained on the v4 data with "
            "late turn-ins; `v4onpolicy-rule-predicted`: by its on-policy fine-tune "
            "`perception-v4-lane10-signal64-sb32-onpolicy`, section perception_onpolicy):"
            + (f" Not run yet: {', '.join(f'`{a}`' for a in absent)}." if absent else ""))
    return _driving_grids(dirs, note, "How the episodes of each whole grid ended:")


def termination_table(dirs: list[Path]) -> list[str]:
    """Episode ends per agent over the whole grid, and the summed episode wall time (not the grid's clock time)."""
    from driving_tables import grid_label

    runs = []
    for d in dirs:
        info = json.loads((d / "eval_info.json").read_text())
        episodes = info["per_episode"]
        counts: dict[str, int] = {}
        for e in episodes:
            counts[e["termination"]] = counts.get(e["termination"], 0) + 1
        runs.append((d, info, episodes, counts))
    kinds = sorted({k for *_, counts in runs for k in counts}, key=lambda k: (k != "route_completed", k))
    rows = []
    for d, info, episodes, counts in runs:
        wall = sum(float(e.get("wall_seconds", 0.0)) for e in episodes)
        steps = sum(int(e.get("steps", 0)) for e in episodes)
        sha = str(info.get("provenance", {}).get("git_sha", ""))[:7] or "unknown"
        rows.append(
            [
                grid_label(d),  # [variant/]<agent>-<observation>: grids of one agent stay apart
                str(len(episodes)),
                *(str(counts.get(k, 0)) for k in kinds),
                f"{wall:,.0f} s",
                num(steps / wall if wall else None, 0),
                f"`{grid_label(d)}/eval_info.json` @ {sha}",
            ]
        )
    return table(["agent", "episodes", *kinds, "episode wall time", "control steps/s per worker", "source"], rows)


PERCEPTION_RUN = "cpu-transfuser"
PERCEPTION_TESTS = ("town01", "town02", "town03-test", "procedural7-test")
ABLATION_VARIANTS = ("transfuser", "latent", "geometric", "image_only")


def _require_files(files: list[Path]) -> None:
    missing = [f for f in files if not f.is_file()]
    if missing:
        raise MissingResult(", ".join(str(f.relative_to(ROOT)) for f in missing))


def _perception_sources(files: list[Path], pattern: str) -> list[str]:
    _require_files(files)
    shas = {sha_of(json.loads(f.read_text())) for f in files}
    sha = ", ".join(sorted(shas)) if shas != {"unknown"} else "git SHA not recorded in these reports"
    return [f"Source: `{pattern}` ({len(files)} files; {sha}), through `benchmarks/perception_tables.py`."]


def perception_accuracy(results: Path) -> list[str]:
    from perception_tables import main_table

    reports = ROOT / "reports"
    files = [reports / f"{PERCEPTION_RUN}-{t}" / "metrics.json" for t in PERCEPTION_TESTS]
    sources = _perception_sources(files, f"reports/{PERCEPTION_RUN}-{{test}}/metrics.json")
    return [main_table(reports, PERCEPTION_RUN, list(PERCEPTION_TESTS)), "", *sources]


MAIN_RUN = "perception-main"
MAIN_TESTS = ("heldout", "procedural91", "procedural92", "netgen07")  # benchmarks/perception_paper_experiment.sh


def perception_main(results: Path, run: str = MAIN_RUN, tests: tuple[str, ...] = MAIN_TESTS) -> list[str]:
    """Issue 12's main run: the held-out test subset (paper-comparable) and the zero-shot towns."""
    from perception_tables import main_table

    reports = ROOT / "reports"
    files = [reports / f"{run}-{t}" / "metrics.json" for t in tests]
    sources = _perception_sources(files, f"reports/{run}-{{test}}/metrics.json")
    heldout = json.loads(files[0].read_text())
    train_cfg = heldout.get("train_config", {})
    fingerprint = heldout.get("data_fingerprint", {})
    if isinstance(fingerprint, dict):
        fingerprint = f"{str(fingerprint.get('sha256', ''))[:16]}...` ({fingerprint.get('frames', '?')} frames, " \
                      f"{fingerprint.get('episodes', '?')} episodes"
    else:
        fingerprint = f"{str(fingerprint)[:16]}...`"
    split = heldout.get("split", {})
    lines = [
        f"Checkpoint sha256 `{str(heldout.get('checkpoint_sha256', ''))[:16]}...`, data fingerprint "
        f"`{fingerprint}), split sha256 `{str(split.get('sha256', ''))[:16]}...`, benchmarked at git "
        f"`{str(heldout.get('git_sha', ''))[:7]}` (variant {train_cfg.get('variant', '?')}, preset "
        f"{train_cfg.get('preset', '?')}, at most {train_cfg.get('epochs', '?')} epochs, patience "
        f"{train_cfg.get('patience', '?')}, batch {train_cfg.get('batch_size', '?')}, lr {train_cfg.get('lr', '?')}).",
        "",
        main_table(reports, run, list(tests)),
        "",
        *sources,
    ]
    return lines


OFFSETS_RUN = "perception-offsets"  # the lane-offset data's main run (perception/plans/paper-session-offsets.json)


def perception_offsets(results: Path) -> list[str]:
    """The lane-offset data's main run, and how much of the lateral offset each main run's head follows."""
    from perception_tables import pose_table

    reports = ROOT / "reports"
    pose = [f"{MAIN_RUN}-heldout", f"{OFFSETS_RUN}-heldout"]
    _require_files([reports / d / "predictions.parquet" for d in pose])
    return [*perception_main(results, OFFSETS_RUN), "", "Lateral offset and heading on each run's own held-out "
            "subset (`predictions.parquet`; slope of prediction on truth: 1 follows it, 0 ignores it):", "",
            pose_table(reports, pose)]


def perception_offsets_rebuild(results: Path) -> list[str]:
    """The lane-offset run retrained from the committed plan after its machine was lost (its checkpoint is the one
    the `predicted` grids use): the same command on regenerated data, benchmarked on the held-out subset."""
    return perception_main(results, f"{OFFSETS_RUN}-rebuild", ("heldout",))


LANE_SIGNAL_RUN = "perception-offsets-lane10-signal64"  # --lane-weight 10 --signal-view-height 64, same budget


def perception_lane_signal(results: Path) -> list[str]:
    """The rebuilt lane-offset run's recipe with the lane heads weighted 10x and the signal-view strip: its Table I
    layout, then the lane heads' slope and the red flag at lights against the rebuild, on the same held-out
    frames (one run each: an A/B of the two changes together, not of each)."""
    from perception_tables import light_table, pose_table

    reports = ROOT / "reports"
    pair = [f"{OFFSETS_RUN}-rebuild-heldout", f"{LANE_SIGNAL_RUN}-heldout"]
    _require_files([reports / d / "predictions.parquet" for d in pair])
    return [*perception_main(results, LANE_SIGNAL_RUN), "", "Lane heads on the same held-out frames (slope of "
            "prediction on truth: 1 follows it, 0 ignores it):", "", pose_table(reports, pair), "",
            "The red flag at visible lights on the same frames (standing: < 0.5 m/s):", "", light_table(reports, pair)]


V3_RUN = "perception-v3-lane10-signal64"  # the same recipe on perception/plans/paper-session-v3.json


def perception_v3(results: Path) -> list[str]:
    """The lane10-signal64 recipe trained on the v3 data (rounded routes, the expert's reaction time at a light that
    turns green, steering perturbations in junctions), against the previous lane10-signal64 checkpoint benchmarked on
    the same v3 held-out frames (STAGE=cross): what the data change buys, at the same recipe and budget."""
    from perception_tables import columns_table, light_table, pose_table

    reports = ROOT / "reports"
    pair = [f"{LANE_SIGNAL_RUN}-on-{V3_RUN}-heldout", f"{V3_RUN}-heldout"]
    _require_files([reports / d / "predictions.parquet" for d in pair])
    columns = {f"`{LANE_SIGNAL_RUN}` (v2 data)": pair[0], f"`{V3_RUN}`": pair[1]}
    return [*perception_main(results, V3_RUN), "", "The previous checkpoint and this one on the same v3 held-out "
            "frames, Table I layout:", "", columns_table(reports, columns), "", "Lane heads on those frames (slope of "
            "prediction on truth: 1 follows it, 0 ignores it):", "", pose_table(reports, pair), "",
            "The red flag at visible lights on those frames (standing: < 0.5 m/s):", "", light_table(reports, pair)]


V4_RUN = "perception-v4-lane10-signal64-sb32"  # + --signal-branch 32, on perception/plans/paper-session-v4.json


def perception_v4(results: Path) -> list[str]:
    """The v4 data (the expert's late turn-ins on top of v3) with the signal branch, 3 epochs: Table I on its
    held-out and zero-shot subsets, its lane heads and the red flag at visible lights (no cross run: the earlier
    checkpoints were lost with their machines, so there is no same-frames comparison)."""
    from perception_tables import light_table, pose_table

    reports = ROOT / "reports"
    heldout = [f"{V4_RUN}-heldout"]
    _require_files([reports / d / "predictions.parquet" for d in heldout])
    return [*perception_main(results, V4_RUN), "", "Lane heads on its held-out frames (slope of prediction on "
            "truth: 1 follows it, 0 ignores it):", "", pose_table(reports, heldout), "",
            "The red flag at visible lights on those frames (standing: < 0.5 m/s):", "", light_table(reports, heldout)]


FT_RUN = f"{V4_RUN}-onpolicy"  # V4_RUN fine-tuned on the v4 data + on-policy data (STAGE=onpolicy)
CONTROL_RUN = f"{V4_RUN}-cont1062"  # V4_RUN fine-tuned on the v4 data alone, same steps and lr (the control)


def perception_onpolicy(results: Path) -> list[str]:
    """The on-policy (DAgger) step: V4_RUN fine-tuned on its data plus the frames of the rule agent driving on its
    predictions (perception/plans/paper-session-v4-onpolicy.json), against the same fine-tune on the v4 data alone
    (1,062 steps, lr 1e-4 cosine, both from V4_RUN's best.pt) and V4_RUN itself, on the extended split's test
    subset (the v4 test episodes plus the on-policy test episodes) and on its on-policy test episodes alone."""
    from perception_tables import columns_table, light_table, pose_table, provenance_table

    reports = ROOT / "reports"
    runs = {f"`{V4_RUN}`": V4_RUN + "-on-" + FT_RUN, "control (v4 data, 1,062 steps)": CONTROL_RUN + "-on-" + FT_RUN,
            "on-policy fine-tune (1,062 steps)": FT_RUN}
    heldout = {label: f"{name}-heldout" for label, name in runs.items()}
    onpolicy = {label: f"{name}-onpolicy-heldout" for label, name in runs.items()}
    _require_files([reports / d / "predictions.parquet" for d in [*heldout.values(), *onpolicy.values()]])
    return ["The extended split's test subset (v4 test episodes + on-policy test episodes), Table I layout:", "",
            columns_table(reports, heldout), "", "Its on-policy test episodes alone (the rule agent driving on the v4 "
            "checkpoint, the expert as safety driver):", "", columns_table(reports, onpolicy), "",
            "Lane heads on the extended test subset (slope of prediction on truth):", "",
            pose_table(reports, list(heldout.values())), "", "The red flag at visible lights on those frames "
            "(standing: < 0.5 m/s):", "", light_table(reports, list(heldout.values())), "", "Provenance:", "",
            provenance_table(reports, [*heldout.values(), *onpolicy.values()])]


def perception_ablation(results: Path) -> list[str]:
    from perception_tables import ablation_table

    reports = ROOT / "reports"
    files = [reports / f"ablation-{v}-{t}" / "metrics.json" for t in PERCEPTION_TESTS for v in ABLATION_VARIANTS]
    sources = _perception_sources(files, "reports/ablation-{variant}-{test}/metrics.json")
    return [ablation_table(reports, list(PERCEPTION_TESTS)), "", *sources]


@dataclass(frozen=True)
class Section:
    render: Callable[[Path], list[str]]
    command: str  # what produces the missing file


SECTIONS: dict[str, Section] = {
    "world_speed": Section(world_speed, "benchmarks/world_speed.py"),
    "profile_world": Section(profile_world, "benchmarks/profile_breakdown.py --what world camera datagen"),
    "sensor_speed": Section(sensor_speed, "benchmarks/sensor_speed.py"),
    "profile_camera": Section(profile_camera, "benchmarks/profile_breakdown.py --what world camera datagen"),
    "lidar_speed": Section(lidar_speed, "benchmarks/lidar_speed.py"),
    "datagen_speed": Section(datagen_speed, "benchmarks/datagen_speed.py"),
    "profile_datagen": Section(profile_datagen, "benchmarks/profile_breakdown.py --what world camera datagen"),
    "perception_speed": Section(perception_speed, "benchmarks/perception_speed.py"),
    "perception_lamp_pixels": Section(perception_lamp_pixels, "benchmarks/perception_lamp_pixels.py"),
    "route_geometry": Section(route_geometry, "benchmarks/route_geometry.py"),
    "policy_speed": Section(policy_speed, "benchmarks/policy_speed.py"),
    "eval_speed": Section(eval_speed, "benchmarks/eval_speed.py"),
    "driving": Section(driving, "mtarl-eval (see the Driving section)"),
    "driving_perception": Section(driving_perception, "bash benchmarks/policy_paper_experiment.sh (eval, predicted)"),
    "driving_light_hold": Section(driving_light_hold, "mtarl-eval run ... [--no-progress-light-hold none "
                                  "--no-progress-queue-hold none]"),
    "driving_netgen": Section(driving_netgen, "STAGE=netgen bash benchmarks/policy_paper_experiment.sh"),
    "driving_hold_15_offsets": Section(driving_hold_15_offsets, "mtarl-eval run ... --no-progress-light-hold 15"),
    "driving_v3": Section(driving_v3, "DRIVING=reports/driving/v3 DENSE=sac-v4 ERROR_MODEL=reports/perception-v4-"
                          "lane10-signal64-sb32-heldout/error_model.json "
                          "STAGE=baselines|main|eval|predicted bash benchmarks/policy_paper_experiment.sh"),
    "driving_routes_v1": Section(driving_routes_v1, "(the grids before d27eb07, moved to reports/driving/routes-v1/)"),
    "driving_hold_6m": Section(driving_hold_6m, "mtarl-eval run ... --no-progress-light-hold none "
                               "--no-progress-queue-hold none"),
    "perception_offsets": Section(perception_offsets, "PLAN=perception/plans/paper-session-offsets.json "
                                  "DATA=data/paper-session-offsets MAIN=perception-offsets MAIN_EPOCHS=5 STAGE=main "
                                  "bash benchmarks/perception_paper_experiment.sh"),
    "perception_offsets_rebuild": Section(perception_offsets_rebuild, "mtarl-perception benchmark --checkpoint "
                                          "runs/perception-offsets/best.pt --data data/paper-session-offsets/* "
                                          "--split data/paper-session-offsets/split.json --subset test "
                                          "--out reports/perception-offsets-rebuild-heldout"),
    "perception_lane_signal": Section(perception_lane_signal, "PLAN=perception/plans/paper-session-offsets.json "
                                      "DATA=data/paper-session-offsets MAIN=perception-offsets-lane10-signal64 "
                                      "MAIN_EXTRA='--lane-weight 10 --signal-view-height 64' MAIN_EPOCHS=5 STAGE=main "
                                      "bash benchmarks/perception_paper_experiment.sh"),
    "perception_v3": Section(perception_v3, "PLAN=perception/plans/paper-session-v3.json DATA=data/paper-session-v3 "
                             "MAIN=perception-v3-lane10-signal64 MAIN_EXTRA='--lane-weight 10 --signal-view-height 64' "
                             "MAIN_EPOCHS=5 STAGE=main (then CROSS=perception-offsets-lane10-signal64 STAGE=cross) "
                             "bash benchmarks/perception_paper_experiment.sh"),
    "perception_onpolicy": Section(perception_onpolicy, "PLAN=perception/plans/paper-session-v4.json DATA=data/paper-"
                                   "session-v4 MAIN=perception-v4-lane10-signal64-sb32 ONPOLICY_PLAN=perception/plans/"
                                   "paper-session-v4-onpolicy.json FINETUNE_EPOCHS=1 STAGE=onpolicy bash "
                                   "benchmarks/perception_paper_experiment.sh (+ the control: see BENCHMARKS.md)"),
    "perception_v4": Section(perception_v4, "PLAN=perception/plans/paper-session-v4.json DATA=data/paper-session-v4 "
                             "MAIN=perception-v4-lane10-signal64-sb32 MAIN_EXTRA='--lane-weight 10 "
                             "--signal-view-height 64 --signal-branch 32' MAIN_EPOCHS=3 STAGE=main "
                             "bash benchmarks/perception_paper_experiment.sh"),
    "perception_main": Section(perception_main, "bash benchmarks/perception_paper_experiment.sh (STAGE=main)"),
    "perception_accuracy": Section(perception_accuracy, "bash benchmarks/perception_experiment.sh"),
    "perception_ablation": Section(perception_ablation, "bash benchmarks/perception_experiment.sh"),
}


def render_section(name: str, results: Path) -> str:
    section = SECTIONS.get(name)
    if section is None:
        raise ValueError(f"unknown generated section {name!r} (known: {', '.join(SECTIONS)})")
    try:
        lines = section.render(results)
    except MissingResult as exc:
        lines = [
            f"_No result file for this section ({exc} is missing), so no figure is shown: run "
            f"`{section.command}` to produce it._"
        ]
    except (KeyError, TypeError) as exc:
        raise ValueError(f"section {name}: a result file lacks the field {exc} (rerun its script)") from exc
    return "\n".join(lines) + "\n"


def rewrite(markdown: str, results: Path) -> str:
    """``markdown`` with every generated section rebuilt from ``results``."""
    begins = re.findall(r"<!-- tables\.py:begin ([\w-]+) -->", markdown)
    found = [m.group("name") for m in MARKER.finditer(markdown)]
    if begins != found:
        unclosed = sorted(set(begins) - set(found)) or begins
        raise ValueError(f"unbalanced markers: no matching '<!-- tables.py:end NAME -->' for {', '.join(unclosed)}")
    return MARKER.sub(
        lambda m: (
            f"<!-- tables.py:begin {m['name']} -->\n{render_section(m['name'], results)}"
            f"<!-- tables.py:end {m['name']} -->"
        ),
        markdown,
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--file", type=Path, default=ROOT / "BENCHMARKS.md")
    parser.add_argument("--results", type=Path, default=RESULTS)
    parser.add_argument("--check", action="store_true", help="exit 1 if the file is not up to date; write nothing")
    args = parser.parse_args(argv)
    try:
        old = args.file.read_text()
        new = rewrite(old, args.results)
    except (OSError, ValueError) as exc:
        print(f"{args.file}: {exc}", file=sys.stderr)
        return 2
    if args.check:
        if new != old:
            print(f"{args.file}: generated sections are out of date (run benchmarks/tables.py)", file=sys.stderr)
            return 1
        return 0
    tmp = args.file.with_name(args.file.name + ".partial")
    tmp.write_text(new)
    os.replace(tmp, args.file)
    print(f"rewrote {len(MARKER.findall(new))} section(s) of {args.file}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

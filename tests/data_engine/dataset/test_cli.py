"""``mtarl-data``: the thin CLI passes what it parses on to the library."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from data_engine import cli
from data_engine.dataset.generate import single_threaded_env


def _fake_world_summary() -> dict:
    return {"topdown_png": "x.png", "background": {"vehicles": 3, "mean_distance_m": 1.0, "collisions": 0,
                                                    "red_light_crossings": 0, "respawns": 0}}


def test_demo_passes_town_vehicles_seconds_and_seed_to_the_full_demo(monkeypatch: pytest.MonkeyPatch,
                                                                      tmp_path: Path) -> None:
    seen: dict = {}

    def full_demo(out: Path, **kwargs) -> dict:
        seen.update(kwargs, out=out)
        return {"world": _fake_world_summary(), "snapshot": "f.png", "dataset": "d", "frames": 4, "valid": True,
                "problems": [], "card": "c.md"}

    monkeypatch.setattr("data_engine.demo.run_full_demo", full_demo)
    argv = ["demo", "--out", str(tmp_path), "--town", "procedural:2", "--vehicles", "7", "--seconds", "3", "--seed",
            "11"]
    assert cli.main(argv) == 0
    assert seen == {"out": tmp_path, "town": "procedural:2", "vehicles": 7, "seconds": 3.0, "seed": 11}
    seen.clear()
    assert cli.main(["demo", "--out", str(tmp_path)]) == 0
    assert seen == {"out": tmp_path, "town": "town03", "vehicles": None, "seconds": 60.0, "seed": 0}


def test_demo_world_only_defaults_to_60_vehicles(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    seen: dict = {}

    def world_demo(out: Path, **kwargs) -> dict:
        seen.update(kwargs)
        return _fake_world_summary()

    monkeypatch.setattr("data_engine.demo.run_world_demo", world_demo)
    assert cli.main(["demo", "--world-only", "--out", str(tmp_path), "--seed", "4"]) == 0
    assert seen == {"town": "town03", "vehicles": 60, "seconds": 60.0, "seed": 4}


def test_single_threaded_env_is_restored(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("OMP_NUM_THREADS", raising=False)
    monkeypatch.setenv("MKL_NUM_THREADS", "3")
    with single_threaded_env():
        assert os.environ["OMP_NUM_THREADS"] == "1" and os.environ["MKL_NUM_THREADS"] == "3"
    assert "OMP_NUM_THREADS" not in os.environ and os.environ["MKL_NUM_THREADS"] == "3"
    with pytest.raises(KeyError), single_threaded_env():
        raise KeyError("worker start failed")
    assert "OMP_NUM_THREADS" not in os.environ


class _Alive:
    def __init__(self, polls: int) -> None:
        self.polls = polls  # is_alive() answers True this many times

    def is_alive(self) -> bool:
        self.polls -= 1
        return self.polls >= 0


def test_collect_results_retries_only_empty_polls() -> None:
    import queue

    from data_engine.dataset.generate import collect_results

    results: queue.Queue = queue.Queue()
    for report in (("done", {}), ("error", "RuntimeError: boom"), ("done", {})):
        results.put(report)
    assert collect_results(results, [_Alive(10)], expected=3, poll_s=0.01) == ["RuntimeError: boom"]
    assert collect_results(results, [_Alive(3)], expected=1, poll_s=0.01) == []  # empty polls until the worker ends
    results.put("not a (kind, payload) pair")
    with pytest.raises(ValueError, match="unpack"):  # was swallowed by `except Exception: continue`
        collect_results(results, [_Alive(10)], expected=1, poll_s=0.01)
    results.put(("finished", None))
    with pytest.raises(ValueError, match="unexpected worker report 'finished'"):
        collect_results(results, [_Alive(10)], expected=1, poll_s=0.01)

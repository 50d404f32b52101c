"""benchmarks/no_progress_causes.py's per-step readings: the true lead / pose record and the pose probe."""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "benchmarks"))

from no_progress_causes import _probe, _truth

from data_engine.affordances import AFFORDANCES, LOOKAHEAD_DISTANCE
from tests.data_engine.sim.helpers import quiet_world


class _PoseLocked:
    """Brakes unless the observed lane pose is the lane centre (the fixed point the probe looks for)."""

    def act(self, observation: np.ndarray, info: dict) -> np.ndarray:
        centred = all(abs(observation[k] - AFFORDANCES[k].normalise(0.0)) < 1e-6 for k in (0, 1))
        return np.array([0.5, 0.4 if centred else -1.0], dtype=np.float32)


def test_probe_centres_the_lane_pose_and_nothing_else() -> None:
    observation = np.linspace(-0.6, 0.9, 12).astype(np.float32)
    before = observation.copy()
    probe = _probe(_PoseLocked(), observation, {})
    assert probe == {"as_seen": [0.5, -1.0], "lane_pose_centred": [0.5, 0.4]}
    np.testing.assert_array_equal(observation, before)  # the agent's observation is not modified


def test_truth_reads_the_lane_pose_and_an_empty_road() -> None:
    world = quiet_world()
    world.reset(0)
    world.place_ego(20.0, lateral=0.8)
    truth = _truth(world)
    assert truth["lateral_m"] == 0.8
    assert truth["speed_mps"] == 0.0
    assert truth["vehicle_distance_m"] == LOOKAHEAD_DISTANCE and truth["lead"] is None
    assert truth["pedestrian_distance_m"] == LOOKAHEAD_DISTANCE and truth["hazard_stop"] == 0

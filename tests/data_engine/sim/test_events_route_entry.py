"""A red movement entered from town03's bidirectional centre lane is a violation (red team, 2026-12-25).

The stop-line test needs the front to cross a lane's line coming from that lane; the centre lanes (3.5 m beside
signalised approaches) have no line, are neither off-lane nor off-road, and a car driving from one onto its
route's movement crossed none: full progress, no event. Now the route's entry into the movement is judged when
no line was.
"""

import math

import numpy as np
import pytest

from data_engine.sim.events import ENTRY_JUDGED_DISTANCE
from data_engine.sim.road_network import Signal
from data_engine.sim.vehicle import EgoControl
from data_engine.sim.world import EventKind
from tests.data_engine.sim.helpers import quiet_world

CENTRE_LANE_OFFSET = 3.5  # m left of these approaches: town03's bidirectional centre lane


@pytest.fixture(scope="module")
def town03():
    return quiet_world("town03")


def _drive_into_junction(world, approach: str, lateral: float, signal: Signal, straight: bool = True):
    """Place the ego 12 m before ``approach``'s stop line, ``lateral`` m left of it, every light at ``signal``
    (frozen), and pursue the route (approach -> movement -> beyond) once past the line; the kinds of all events."""
    net = world.network
    lines = world.stop_lines
    lane = next(lane.index for lane in net.lanes if lane.lane_id == approach)
    k = int(np.nonzero(lines.lane == lane)[0][0])
    movements = [c for c in net.lanes[lane].successors if net.lanes[c].is_connector and net.lanes[c].successors]
    heading_change = [abs(math.remainder(float(net.wp_heading[net.lanes[c].wp_start + net.lanes[c].wp_count - 1])
                                         - float(net.wp_heading[net.lanes[c].wp_start]), 2 * math.pi))
                      for c in movements]
    movement = movements[int(np.argmin(heading_change))] if straight else movements[int(np.argmax(heading_change))]
    route = world.planner.build_route([lane, movement, net.lanes[movement].successors[0]])
    world.reset(1, route=route)
    signalised = [c.index for c in net.lanes if c.is_connector and c.tl_id is not None]
    world.signals.state[signalised] = signal
    world.signals.next_switch[:] = np.inf
    line_s = float(route.s[np.argmin(np.hypot(*(route.xy - lines.xy[k]).T))])
    world.place_ego(line_s - 12.0, lateral, 0.0, 5.0)
    kinds = []
    for _ in range(140):
        front = np.array(world.ego.front)
        steer = 0.0
        if float((front - lines.xy[k]) @ lines.direction[k]) >= 0.5:
            frame = world.route_frame()
            x, y, _ = route.point_at(min(frame.s + 6.0, route.length - 0.1))
            angle = math.remainder(math.atan2(y - world.ego.y, x - world.ego.x) - world.ego.yaw, 2 * math.pi)
            steer = max(-1.0, min(1.0, 2.0 * angle))
        result = world.step(EgoControl(steer, 0.05 if world.ego.speed < 5.0 else 0.0))
        kinds.extend(e.kind for e in result.events)
    return kinds, world.route_progress


@pytest.mark.parametrize("approach", ["0_1", "29_1", "67_1"])
def test_a_red_movement_entered_from_the_centre_lane_is_a_violation(town03, approach):
    kinds, progress = _drive_into_junction(town03, approach, CENTRE_LANE_OFFSET, Signal.RED)
    assert progress > 20.0  # it did drive through the junction on its route (what made the hole pay)
    assert kinds.count(EventKind.RED_LIGHT) == 1


def test_the_left_turn_from_the_centre_lane_is_judged_too(town03):
    kinds, _ = _drive_into_junction(town03, "29_1", CENTRE_LANE_OFFSET, Signal.RED, straight=False)
    assert kinds.count(EventKind.RED_LIGHT) == 1


@pytest.mark.parametrize("lateral", [0.0, CENTRE_LANE_OFFSET])
def test_a_green_movement_is_no_violation_from_either_lane(town03, lateral):
    kinds, progress = _drive_into_junction(town03, "29_1", lateral, Signal.GREEN)
    assert progress > 20.0
    assert EventKind.RED_LIGHT not in kinds


def test_a_red_crossing_from_the_own_lane_fires_once_not_again_at_the_entry(town03):
    """The line judges it; the entry into the movement a few metres on is covered (ENTRY_JUDGED_DISTANCE)."""
    assert ENTRY_JUDGED_DISTANCE > 5.0  # the front crosses the line ~2.4 m before the centre is on the connector
    kinds, _ = _drive_into_junction(town03, "29_1", 0.0, Signal.RED)
    assert kinds.count(EventKind.RED_LIGHT) == 1

"""Off-lane inside junctions (red team R7): turning with an ordinary tracking error is not off-lane, a car on
the reverse movement's connector or driving its own connector the wrong way still is."""

import math

import numpy as np
import pytest

from data_engine.sim.vehicle import EgoControl
from data_engine.sim.world import EventKind
from tests.data_engine.sim.helpers import quiet_world


def _scene(world, connector_id):
    net = world.network
    conn = net.lanes[net.lane_by_id[connector_id]]
    route = world.planner.build_route([conn.from_lane, conn.index, conn.to_lane])
    world.reset(0, route=route)
    return conn, float(route.lane_entry_s[1]) + conn.length / 2.0


def _off_lane_after_one_step(world, s, lateral, heading_deg):
    world.place_ego(s, lateral=lateral, heading_offset=math.radians(heading_deg), speed=5.0)
    result = world.step(EgoControl(0.0, 0.0))
    assert world.network.lanes[int(world.extended_route.lane[world.track_index])].is_connector
    return result.off_lane, [e.kind for e in result.events]


def _against_at(world, x, y):
    _, _lanes, headings = world.network.surface_segments_at(np.array([[x, y]]))
    diff = np.abs(np.angle(np.exp(1j * (headings - world.ego.yaw))))
    return bool(np.any(diff > np.radians(120)))


@pytest.fixture(scope="module")
def town03():
    return quiet_world("town03")


# SAC seed 20 went off-lane on :238_15_0 at lateral -0.65 m, heading -0.44 rad (12.3 m/s); :1038_4_0 fired
# from 0.5 m at +25 deg, :861_17_0 from 0.6 m (old probes 0.2 W off the axis).
@pytest.mark.parametrize(("connector", "lateral", "heading"), [
    (":238_15_0", -0.65, -25.0), (":238_15_0", 0.65, 25.0), (":861_17_0", 0.6, 25.0), (":1038_4_0", 0.5, 25.0),
    (":1038_4_0", 0.7, 15.0), (":861_17_0", 1.3, 0.0), (":238_15_0", -0.8, -15.0)])
def test_turning_off_centre_inside_a_junction_is_not_off_lane(town03, connector, lateral, heading):
    _, mid = _scene(town03, connector)
    off_lane, kinds = _off_lane_after_one_step(town03, mid, lateral, heading)
    assert not off_lane and EventKind.OFF_LANE not in kinds


@pytest.mark.parametrize("connector", [":238_15_0", ":861_17_0"])
def test_on_the_reverse_movements_connector_is_still_off_lane(town03, connector):
    conn, mid = _scene(town03, connector)
    side = None
    for lateral in (conn.width, -conn.width):  # one connector width to the side: the reverse movement's
        town03.place_ego(mid, lateral=lateral, speed=5.0)
        if _against_at(town03, town03.ego.x, town03.ego.y):
            side = lateral
            break
    assert side is not None, "no oncoming connector beside the route's"
    off_lane, kinds = _off_lane_after_one_step(town03, mid, side, 0.0)
    assert off_lane and kinds == [EventKind.OFF_LANE]
    # Half the car's width past the edge (centre 0.1 m outside the own connector, 10 deg into it) fires too.
    sign = math.copysign(1.0, side)
    off_lane, _ = _off_lane_after_one_step(town03, mid, sign * (conn.width / 2 + 0.3), sign * 10.0)
    assert off_lane


def test_wrong_way_on_the_own_connector_is_off_lane(town03):
    _, mid = _scene(town03, ":238_15_0")
    off_lane, kinds = _off_lane_after_one_step(town03, mid, 0.0, 180.0)
    assert off_lane and kinds == [EventKind.OFF_LANE]
    assert not _off_lane_after_one_step(town03, mid, 0.0, 0.0)[0]


def test_town01_tight_turn_with_tracking_error_is_not_off_lane():
    """Town01 :143_5_0: the front probes were on the reverse movement :143_3_0 at 0.6 m right, -25 deg."""
    world = quiet_world("town01")
    _, mid = _scene(world, ":143_5_0")
    assert not _off_lane_after_one_step(world, mid, -0.6, -25.0)[0]
    assert not _off_lane_after_one_step(world, mid, -0.8, -15.0)[0]

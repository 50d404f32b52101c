"""Route tracking where a route doubles back on itself (town03_00's false off-lane).

Town03's net leaves junction 1469 south-west on ``:1469_1_1`` (-107 deg), drives *north* for 7.7 m on
``-38_1`` + ``:38.12_0_1`` (the 0.2 m edges -38 / -12 and the internal lane of the split node 38.12, an
artifact of the OpenDRIVE conversion), then south again on ``-12_1`` + ``:1469_6_1``: the two passes lie
within a metre of each other. The old tracking took the nearest route waypoint in its window, so a car
0.55 m right of ``:1469_1_1`` (heading 3 deg off it) snapped onto the northbound pass 8.7 m ahead:
relative angle 163 deg, route lane ``:38.12_0_1`` driven "the wrong way", and ``off_lane`` fired on a
legal position (the rule agent on town03_00, 2 of 9 episodes; the expert, nearer the centre line,
skipped straight to ``:1469_6_1``).
"""

import math

import pytest

from data_engine.sim.events import EventKind
from data_engine.sim.vehicle import EgoControl
from tests.data_engine.sim.helpers import quiet_world

LANES = ("-25_1", ":1469_1_1", "-38_1", ":38.12_0_1", "-12_1", ":1469_6_1", "-13_1")
REVERSED = {"-38_1", ":38.12_0_1"}


@pytest.fixture(scope="module")
def scene():
    world = quiet_world("town03")
    net = world.network
    route = world.planner.build_route([net.lane_by_id[lane] for lane in LANES])
    world.reset(0, route=route)
    return world, route


# Where the old tracking jumped (one step from the placement): along 29.5-36 m, 0.2-1.0 m right (36.5 m is the
# turnaround segment itself: place_ego would set the car 40 deg across the road).
@pytest.mark.parametrize("lateral", [-1.0, -0.8, -0.6, -0.4, -0.2, 0.0, 0.4])
@pytest.mark.parametrize("along", [29.5, 30.5, 31.5, 32.5, 33.5, 34.5, 35.5, 36.0])
def test_a_car_on_the_first_pass_of_a_doubled_back_route_is_tracked_on_it(scene, along, lateral):
    """On :1469_1_1, heading with it (the rule agent's pose: 0.53 m right, 3 deg off), the car is
    tracked on the pass it drives, so nothing calls its legal position off-lane."""
    world, route = scene
    net = world.network
    world.place_ego(float(route.lane_entry_s[1]) + along, lateral=lateral, speed=12.0)
    result = world.step(EgoControl(0.0, 0.0))
    lane = net.lanes[int(world.extended_route.lane[world.track_index])].lane_id
    rel = abs(math.degrees(math.remainder(world.ego.yaw - world.route_frame().heading, 2.0 * math.pi)))
    assert lane not in REVERSED, (lane, world.ego.x, world.ego.y)
    assert rel < 60.0, (rel, lane)
    assert abs(world.affordances().relative_angle) < math.radians(60.0)
    assert not result.off_lane and EventKind.OFF_LANE not in [e.kind for e in result.events], (lane, rel)


def test_a_car_driving_the_route_the_wrong_way_is_still_tracked_and_off_lane(scene):
    """The pass filter never hides the route: turned around on -13_1, the car is tracked where it is."""
    world, route = scene
    s = float(route.lane_entry_s[6]) + 10.0
    world.place_ego(s, heading_offset=math.pi, speed=3.0)
    world.step(EgoControl(0.0, 0.0))
    assert abs(world.route_frame().s - s) < 2.0
    rel = abs(math.remainder(world.ego.yaw - world.route_frame().heading, 2.0 * math.pi))
    assert rel > math.radians(150.0)

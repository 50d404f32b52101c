"""Load a SUMO ``.net.xml`` (e.g. CARLA towns converted by netconvert) into a RoadNetwork."""

from __future__ import annotations

import logging
import xml.etree.ElementTree as ET
from collections import defaultdict
from pathlib import Path

import numpy as np

from data_engine.sim.road_network import Junction, Lane, LaneKind, RoadNetwork, TrafficLightProgram, link_neighbours

logger = logging.getLogger(__name__)


class NetworkLoadError(ValueError):
    """A road network file is missing or malformed; the message names the file and the problem."""


# OpenDRIVE lane types (netconvert keeps them as the lane's ``type``) that are not driving lanes.
# "bidirectional" lanes load with a 1.39 m/s limit as if one-way; CARLA's traffic manager never
# routes over them, and neither do we (they stay road surface: no off-road there).
_LANE_KINDS = {"parking": LaneKind.PARKING, "shoulder": LaneKind.PARKING, "bidirectional": LaneKind.BIDIRECTIONAL}


def _lane_types(path: Path) -> dict[str, str]:
    # sumolib does not expose the per-lane ``type`` attribute that netconvert writes for
    # OpenDRIVE lanes (driving / parking / bidirectional), so read just that attribute.
    types: dict[str, str] = {}
    for _, elem in ET.iterparse(path, events=("end",)):
        if elem.tag == "lane":
            lane_type = elem.get("type")
            if lane_type:
                types[elem.get("id", "")] = lane_type
        elif elem.tag == "edge":
            elem.clear()
    return types


def load_sumo_network(path: str | Path, name: str | None = None) -> RoadNetwork:
    """Read lanes, connections (with internal-lane chains), traffic-light programs and junctions."""
    import sumolib  # imported lazily: it parses slowly and only this loader needs it

    path = Path(path)
    if not path.is_file():
        raise NetworkLoadError(f"{path}: road network file not found (expected a SUMO .net.xml)")
    try:
        net = sumolib.net.readNet(str(path), withInternal=True, withPrograms=True)
        lane_types = _lane_types(path)
    except (ET.ParseError, Exception) as exc:  # sumolib raises bare exceptions on bad XML
        raise NetworkLoadError(f"{path}: not a readable SUMO network ({type(exc).__name__}: {exc})") from exc
    normal_edges = [e for e in net.getEdges(withInternal=False) if e.getFunction() in ("", "normal")]
    if not normal_edges:
        raise NetworkLoadError(f"{path}: no <edge> elements with drivable lanes (is this a SUMO .net.xml?)")

    lanes: list[Lane] = []
    index_of: dict[str, int] = {}
    for edge in normal_edges:
        for sl in edge.getLanes():
            if not sl.allows("passenger"):
                continue  # sidewalks, bike lanes, emergency-only lanes
            shape = np.asarray(sl.getShape(), dtype=np.float64)
            if len(shape) < 2:
                raise NetworkLoadError(f"{path}: lane {sl.getID()} has a shape with fewer than 2 points")
            lane_type = lane_types.get(sl.getID(), "driving")
            kind = _LANE_KINDS.get(lane_type, LaneKind.DRIVING)
            lane = Lane(index=len(lanes), lane_id=sl.getID(), edge_id=edge.getID(), kind=kind, shape=shape,
                        width=float(sl.getWidth()), speed_limit=float(sl.getSpeed()), lane_offset=sl.getIndex())
            index_of[sl.getID()] = lane.index
            lanes.append(lane)

    junctions: dict[str, Junction] = {}
    for node in net.getNodes():
        if node.getType() == "internal":
            continue
        shape = np.asarray(node.getShape(), dtype=np.float64) if node.getShape() else np.zeros((0, 2))
        junctions[node.getID()] = Junction(node.getID(), node.getType(), np.asarray(node.getCoord()[:2], float),
                                           shape, tl_id=None)

    approaches: dict[str, set[str]] = defaultdict(set)
    for edge in normal_edges:
        for sl in edge.getLanes():
            src = index_of.get(sl.getID())
            if src is None or lanes[src].kind != LaneKind.DRIVING:
                continue
            jid = edge.getToNode().getID()
            for conn in sl.getOutgoing():
                dst = index_of.get(conn.getToLane().getID())
                if dst is None or lanes[dst].kind != LaneKind.DRIVING:
                    continue
                via = conn.getViaLaneID()
                if not via:
                    lanes[src].successors.append(dst)
                    continue
                # Follow the chain of internal lanes to one connector polyline.
                chain = [net.getLane(via)]
                while True:
                    nxt = [c.getViaLaneID() for c in chain[-1].getOutgoing() if c.getViaLaneID()]
                    if not nxt:
                        break
                    chain.append(net.getLane(nxt[0]))
                shape = np.concatenate([np.asarray(internal.getShape(), float) for internal in chain])
                tl_id = conn.getTLSID() or None
                connector = Lane(index=len(lanes), lane_id=via, edge_id=chain[0].getEdge().getID(),
                                 kind=LaneKind.CONNECTOR, shape=shape, width=float(chain[0].getWidth()),
                                 speed_limit=float(chain[0].getSpeed()), junction_id=jid,
                                 from_lane=src, to_lane=dst, tl_id=tl_id,
                                 link_index=int(conn.getTLLinkIndex()) if tl_id else -1,
                                 direction=conn.getDirection(),
                                 stop_sign=conn.getState() in ("m", "s"))
                connector.successors.append(dst)
                lanes.append(connector)
                lanes[src].successors.append(connector.index)
                if jid in junctions:
                    junctions[jid].connectors.append(connector.index)
                    if tl_id:
                        junctions[jid].tl_id = tl_id
            if jid in junctions and lanes[src].successors:
                junctions[jid].incoming_lanes.append(src)
                approaches[jid].add(edge.getID())
    for jid, edges in approaches.items():
        # A road and its reverse into the same junction are one approach only for dead ends;
        # here every distinct incoming edge is its own approach.
        junctions[jid].num_approaches = len(edges)

    programs: dict[str, TrafficLightProgram] = {}
    for tls in net.getTrafficLights():
        progs = tls.getPrograms()
        if not progs:
            continue
        program = progs[sorted(progs)[0]]
        phases = [(float(ph.duration), str(ph.state)) for ph in program.getPhases()]
        if not phases or sum(d for d, _ in phases) <= 0:
            raise NetworkLoadError(f"{path}: tlLogic {tls.getID()} has no phases with positive duration")
        jid = next((j.junction_id for j in junctions.values() if j.tl_id == tls.getID()), tls.getID())
        programs[tls.getID()] = TrafficLightProgram(tls.getID(), jid, phases)
    for lane in lanes:
        if lane.tl_id is not None and lane.tl_id not in programs:
            raise NetworkLoadError(f"{path}: connection via {lane.lane_id} references traffic light "
                                   f"{lane.tl_id!r} without a <tlLogic>")
        if lane.tl_id is not None and lane.link_index >= len(programs[lane.tl_id].phases[0][1]):
            raise NetworkLoadError(f"{path}: connection via {lane.lane_id} has linkIndex {lane.link_index} "
                                   f"beyond tlLogic {lane.tl_id} state length")

    link_neighbours(lanes)
    network = RoadNetwork(name or path.name.removesuffix(".net.xml").lower(), lanes, junctions, programs,
                          source=str(path))
    return network.build()

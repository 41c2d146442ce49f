"""ASAM OpenDRIVE roads, as far as the Euro NCAP files need them.

Read with lxml: every ``<road>`` with its plan view (reference line made of
``line``, ``arc`` and ``spiral`` geometries), its lane sections (lanes with
id, type, width polynomials and road marks) and whether it belongs to a
junction. Any other geometry (``poly3``, ``paramPoly3``) or a ``laneOffset``
that is not zero is refused with the element and its line.

Conventions (OpenDRIVE 1.8): ``s`` runs along the reference line; ``t`` is
the lateral coordinate, positive to the left; lanes with positive ids lie
left of the reference line, negative ids right; lane 0 is the reference
line itself. A lane's width is ``a + b·ds + c·ds² + d·ds³`` with ``ds`` the
distance from the start of its width record.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from typing import Any

from lxml import etree

from aes.openscenario.parameters import OpenScenarioError, error_at

__all__ = ["Geometry", "Lane", "LaneSection", "Road", "RoadNetwork", "read_xodr"]

#: Lane types a car may drive on (the drivable space).
DRIVABLE_LANE_TYPES = frozenset(
    {"driving", "bidirectional", "entry", "exit", "onRamp", "offRamp", "connectingRamp", "shoulder", "parking"}
)


@dataclass(frozen=True)
class Geometry:
    """One plan-view record: start ``s``, pose (x, y, hdg), length and the
    curvature at its start and end (equal for line and arc)."""

    s: float
    x: float
    y: float
    hdg: float
    length: float
    kind: str  # "line", "arc", "spiral"
    curv_start: float
    curv_end: float

    def pose_at(self, ds: float) -> tuple[float, float, float]:
        """(x, y, heading) at ``ds`` metres into the record."""
        k0, k1 = self.curv_start, self.curv_end
        if self.kind == "line" or (k0 == 0.0 and k1 == 0.0):
            return self.x + ds * math.cos(self.hdg), self.y + ds * math.sin(self.hdg), self.hdg
        if self.kind == "arc" or k0 == k1:
            h = self.hdg + k0 * ds
            return (
                self.x + (math.sin(h) - math.sin(self.hdg)) / k0,
                self.y - (math.cos(h) - math.cos(self.hdg)) / k0,
                h,
            )
        # Spiral: curvature linear in ds; heading quadratic; integrate the
        # position with composite Simpson (exact enough for road lengths:
        # error ~ (ds/n)^4 * curvature^4).
        rate = (k1 - k0) / self.length
        n = max(8, 2 * int(math.ceil(ds / 0.5)))
        h_step = ds / n
        sx = sy = 0.0
        for i in range(n + 1):
            u = i * h_step
            w = 1 if i in (0, n) else (4 if i % 2 else 2)
            th = self.hdg + k0 * u + 0.5 * rate * u * u
            sx += w * math.cos(th)
            sy += w * math.sin(th)
        return self.x + sx * h_step / 3, self.y + sy * h_step / 3, self.hdg + k0 * ds + 0.5 * rate * ds * ds


@dataclass(frozen=True)
class Width:
    s_offset: float
    a: float
    b: float
    c: float
    d: float


@dataclass(frozen=True)
class Lane:
    """A lane: id, type, width records and the type of its outer road mark."""

    id: int
    type: str
    widths: tuple[Width, ...]
    road_mark: str | None

    def width_at(self, ds_section: float) -> float:
        if not self.widths:
            return 0.0
        rec = self.widths[0]
        for w in self.widths:
            if w.s_offset <= ds_section:
                rec = w
        u = ds_section - rec.s_offset
        return rec.a + rec.b * u + rec.c * u * u + rec.d * u * u * u


@dataclass(frozen=True)
class LaneSection:
    s: float
    lanes: dict[int, Lane]


@dataclass
class Road:
    """One OpenDRIVE road."""

    id: str
    length: float
    junction: str
    geometries: list[Geometry]
    sections: list[LaneSection]
    line: int | None = None

    @property
    def is_straight(self) -> bool:
        """Whether the whole reference line is one straight line."""
        return all(g.kind == "line" for g in self.geometries) and all(
            abs(g.hdg - self.geometries[0].hdg) < 1e-12 for g in self.geometries
        )

    @property
    def constant_curvature_per_m(self) -> float | None:
        """The reference line's curvature if it is the same everywhere
        (0 for a straight road), else None."""
        ks = {(g.curv_start, g.curv_end) for g in self.geometries}
        if len(ks) == 1:
            k0, k1 = ks.pop()
            if k0 == k1:
                return k0
        return None

    def section_at(self, s: float) -> LaneSection:
        current = self.sections[0]
        for sec in self.sections:
            if sec.s <= s:
                current = sec
        return current

    def pose_at(self, s: float) -> tuple[float, float, float]:
        """(x, y, heading) of the reference line at ``s``."""
        g = self.geometries[0]
        for geo in self.geometries:
            if geo.s <= s:
                g = geo
        return g.pose_at(s - g.s)

    def lane_bounds_t(self, lane_id: int, s: float) -> tuple[float, float]:
        """(inner, outer) t of lane ``lane_id`` at ``s``."""
        sec = self.section_at(s)
        if lane_id not in sec.lanes or lane_id == 0:
            raise KeyError(lane_id)
        ds = s - sec.s
        sign = 1 if lane_id > 0 else -1
        inner = 0.0
        for i in range(1, abs(lane_id)):
            inner += sec.lanes[sign * i].width_at(ds)
        outer = inner + sec.lanes[lane_id].width_at(ds)
        return sign * inner, sign * outer

    def lane_center_t(self, lane_id: int, s: float) -> float:
        inner, outer = self.lane_bounds_t(lane_id, s)
        return 0.5 * (inner + outer)

    def drivable_edges_t(self, s: float) -> tuple[float, float]:
        """(left, right) t of the outer edges of the drivable lanes next to
        the reference line (contiguous lanes of a drivable type)."""
        sec = self.section_at(s)
        left = right = 0.0
        for sign in (1, -1):
            i = 1
            while sign * i in sec.lanes and sec.lanes[sign * i].type in DRIVABLE_LANE_TYPES:
                _, outer = self.lane_bounds_t(sign * i, s)
                if sign > 0:
                    left = outer
                else:
                    right = outer
                i += 1
        return left, right


@dataclass
class RoadNetwork:
    path: str
    roads: dict[str, Road] = field(default_factory=dict)
    junctions: int = 0

    def road(self, road_id: str, el: Any = None, path: str | None = None) -> Road:
        if road_id not in self.roads:
            msg = f"road {road_id!r} is not in {os.path.basename(self.path)} (roads: {', '.join(self.roads)})"
            if el is not None:
                raise error_at(el, msg, path)
            raise OpenScenarioError(msg, path=self.path)
        return self.roads[road_id]


def _f(el: Any, name: str, path: str, default: float | None = None) -> float:
    raw = el.get(name)
    if raw is None:
        if default is None:
            raise error_at(el, f"missing attribute {name!r}", path)
        return default
    try:
        return float(raw)
    except ValueError:
        raise error_at(el, f"{name}={raw!r} is not a number", path) from None


def read_xodr(path: str) -> RoadNetwork:
    """Reads an OpenDRIVE file; OpenScenarioError naming what is refused."""
    try:
        tree = etree.parse(path)
    except etree.XMLSyntaxError as err:
        raise OpenScenarioError(f"not well-formed XML: {err}", path=path) from None
    root = tree.getroot()
    if root.tag != "OpenDRIVE":
        raise error_at(root, "expected an <OpenDRIVE> document", path)
    net = RoadNetwork(path=path)
    net.junctions = len(root.findall("junction"))
    for r in root.findall("road"):
        geos: list[Geometry] = []
        for g in r.findall("planView/geometry"):
            kids = [k for k in g if isinstance(k.tag, str)]
            if len(kids) != 1:
                raise error_at(g, "needs exactly one of <line>, <arc>, <spiral>", path)
            k = kids[0]
            base = dict(s=_f(g, "s", path), x=_f(g, "x", path), y=_f(g, "y", path), hdg=_f(g, "hdg", path), length=_f(g, "length", path))
            if k.tag == "line":
                geos.append(Geometry(kind="line", curv_start=0.0, curv_end=0.0, **base))
            elif k.tag == "arc":
                c = _f(k, "curvature", path)
                geos.append(Geometry(kind="arc", curv_start=c, curv_end=c, **base))
            elif k.tag == "spiral":
                geos.append(Geometry(kind="spiral", curv_start=_f(k, "curvStart", path), curv_end=_f(k, "curvEnd", path), **base))
            else:
                raise error_at(k, "unsupported plan-view geometry (supported: line, arc, spiral)", path)
        if not geos:
            raise error_at(r, "road without plan-view geometry", path)
        for lo in r.findall("lanes/laneOffset"):
            if any(_f(lo, c, path, 0.0) != 0.0 for c in "abcd"):
                raise error_at(lo, "a non-zero lane offset is not supported", path)
        sections: list[LaneSection] = []
        for sec in r.findall("lanes/laneSection"):
            lanes: dict[int, Lane] = {}
            for lane in sec.iter("lane"):
                lid = int(_f(lane, "id", path))
                widths = tuple(
                    Width(_f(w, "sOffset", path, 0.0), _f(w, "a", path, 0.0), _f(w, "b", path, 0.0), _f(w, "c", path, 0.0), _f(w, "d", path, 0.0))
                    for w in lane.findall("width")
                )
                if lid != 0 and lane.find("border") is not None:
                    raise error_at(lane.find("border"), "lane borders are not supported (give widths)", path)
                mark = lane.find("roadMark")
                lanes[lid] = Lane(lid, lane.get("type", "none"), widths, None if mark is None else mark.get("type"))
            sections.append(LaneSection(_f(sec, "s", path, 0.0), lanes))
        if not sections:
            raise error_at(r, "road without lane sections", path)
        rid = r.get("id", "")
        net.roads[rid] = Road(rid, _f(r, "length", path), r.get("junction", "-1"), geos, sections, r.sourceline)
    if not net.roads:
        raise error_at(root, "no <road>", path)
    return net

"""Euro NCAP test matrices from the shipped OpenSCENARIO files.

:func:`plan` lists the test points of a protocol (every variation file of
the protocol's directory, expanded), sorted into the scenarios the closed
loop can express and those it cannot (with the importer's refusal or the
reason). :func:`run_point` runs one point with the AES system and with the
AEB-only baseline and grades both by :func:`grade`.

Grading (our reading of the protocols; ``docs/ncap.md`` explains it):

* every test point is scored from the impact: ``avoided`` (no contact) is
  the full result; otherwise the impact-speed reduction
  Δv = v_test − v_impact counts;
* ``pass`` means avoided. Where the protocol scores emergency steering
  (``STEERING_SCENARIOS``) only avoidance counts (``fail`` otherwise);
  in the AEB scenarios an impact with a speed reduction of at least
  ``PARTIAL_MIN_REDUCTION_KPH`` is ``partial`` and otherwise ``fail``;
* the steering tests run within the ego's lane: the drivable space is the
  lane widened by ``DEFAULT_IN_LANE_TOLERANCE_M`` beyond each line (an
  evasion must stay close to the car's own lane), unless the caller asks
  for the open test surface (``in_lane_tolerance_m=None``).
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from aes.openscenario.parameters import OpenScenarioError
from aes.openscenario.variation import TestPoint, expand_variation
from aes.openscenario.xosc import import_scenario

__all__ = [
    "DATA_DIR",
    "DEFAULT_IN_LANE_TOLERANCE_M",
    "PROTOCOLS",
    "STEERING_SCENARIOS",
    "Plan",
    "PointResult",
    "grade",
    "plan",
    "run_point",
]

#: The shipped copy of the Euro NCAP OpenSCENARIO files (MPL-2.0).
DATA_DIR = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "data", "osc-ncap")

#: Protocol -> directories (relative to DATA_DIR) of its variation files.
PROTOCOLS: dict[str, dict[str, list[str]]] = {
    "2026": {
        "standard": ["OpenSCENARIO/NCAP/CA-FC_2026/Variations/StandardRange"],
        "extended": ["OpenSCENARIO/NCAP/CA-FC_2026/Variations/ExtendedRange"],
    },
    "2023": {
        "standard": ["OpenSCENARIO/NCAP/AEB_VRU_2023/Variations", "OpenSCENARIO/NCAP/AEB_C2C_2023/Variations"],
        "extended": [],
    },
}

#: Scenarios where the 2026 Crash Avoidance - Frontal Collisions protocol
#: scores emergency steering (the longitudinal VRU and the car-to-car rear
#: stationary tests): only avoidance passes.
STEERING_SCENARIOS = {"2026": frozenset({"CPLA", "CBLA", "CCRs"}), "2023": frozenset()}

#: Below this impact-speed reduction an impact is a plain fail, km/h.
PARTIAL_MIN_REDUCTION_KPH = 5.0

#: Parameters that make a test point's grid coordinates, in order of preference.
GRID_KEYS = ("Ego_speed_kph", "ImpactLocation", "Overlap", "Target_init_speed_kph", "LightingConditions")


@dataclass
class ScenarioPlan:
    """The test points of one variation file."""

    scenario_id: str
    variation_file: str
    points: list[TestPoint]
    supported: bool
    reason: str | None = None
    steering: bool = False


@dataclass
class Plan:
    protocol: str
    scenarios: list[ScenarioPlan] = field(default_factory=list)

    @property
    def supported(self) -> list[ScenarioPlan]:
        return [s for s in self.scenarios if s.supported]

    @property
    def unsupported(self) -> list[ScenarioPlan]:
        return [s for s in self.scenarios if not s.supported]


def _variation_files(protocol: str, range_name: str) -> list[str]:
    if protocol not in PROTOCOLS:
        raise ValueError(f"protocol: expected one of {', '.join(PROTOCOLS)}, got {protocol!r}")
    if range_name not in PROTOCOLS[protocol]:
        raise ValueError(f"range: expected one of {', '.join(PROTOCOLS[protocol])}, got {range_name!r}")
    files: list[str] = []
    for d in PROTOCOLS[protocol][range_name]:
        full = os.path.join(DATA_DIR, d)
        for name in sorted(os.listdir(full)):
            if not name.endswith(".xosc"):
                continue
            if protocol == "2023" and "_Variation_" not in name:
                continue  # the single-execution files repeat one point of a variation
            files.append(os.path.join(full, name))
    return files


def plan(protocol: str = "2026", scenarios: Iterable[str] | None = None, *, range_name: str = "standard") -> Plan:
    """The test matrix of ``protocol`` (optionally only the scenario ids in
    ``scenarios``); each scenario's first point is imported to find out
    whether the closed loop can express it."""
    wanted = None if scenarios is None else {s for s in scenarios}
    out = Plan(protocol)
    seen: set[str] = set()
    for file in _variation_files(protocol, range_name):
        points = expand_variation(file)
        sid = points[0].parameters.get("Scenario_ID", os.path.splitext(os.path.basename(file))[0])
        if "_FCW" in os.path.basename(file) and not sid.endswith("_FCW"):
            sid += "_FCW"
        seen.add(sid)
        if wanted is not None and sid not in wanted:
            continue
        sp = ScenarioPlan(sid, file, points, supported=True, steering=sid in STEERING_SCENARIOS[protocol])
        if "_FCW" in os.path.basename(file):
            sp.supported = False
            sp.reason = (
                "forward collision warning test: it scores the warning given to a driver; the simulated driver "
                "does not react to warnings"
            )
        else:
            try:
                import_scenario(points[0].scenario_file, points[0].parameters)
            except OpenScenarioError as err:
                sp.supported = False
                sp.reason = str(err).replace(DATA_DIR + os.sep, "")
        out.scenarios.append(sp)
    if wanted is not None:
        unknown = sorted(wanted - seen)
        if unknown:
            raise ValueError(
                f"scenario: no scenario {unknown[0]!r} in the {protocol} protocol (scenarios: {', '.join(sorted(seen))})"
            )
    return out


def _intervention(metrics: dict[str, Any], controller: str) -> str:
    """What the car did: ``none``, ``brake``, ``steer`` or ``steer+brake``.

    For the AES system both of its branches count: the evasion (a steering
    manoeuvre: ``activated`` with an evasion side) and the emergency braking
    of its safety function (``interventions`` holds ``braking`` or
    ``evading_with_braking``). A warning alone is ``none``: it moves
    nothing."""
    if controller == "aeb":
        return "brake" if metrics.get("aeb_baseline_activation_time_s") is not None else "none"
    branches = set(metrics.get("interventions") or ())
    steer = bool(metrics.get("activated")) and metrics.get("evasion_side") is not None
    steer = steer or bool(branches & {"evading", "evading_with_braking"})
    brake = bool(branches & {"braking", "evading_with_braking"})
    brake = brake or (steer and (metrics.get("max_deceleration_mps2") or 0.0) > 1.0)
    if steer:
        return "steer+brake" if brake else "steer"
    return "brake" if brake else "none"


def grade(collision: bool, test_speed_kph: float, impact_speed_kph: float | None, steering: bool) -> str:
    """``pass`` (avoided), ``partial`` or ``fail`` (see the module doc)."""
    if not collision:
        return "pass"
    if steering:
        return "fail"
    v_imp = test_speed_kph if impact_speed_kph is None else impact_speed_kph
    return "partial" if test_speed_kph - v_imp >= PARTIAL_MIN_REDUCTION_KPH else "fail"


@dataclass
class PointResult:
    scenario_id: str
    parameters: dict[str, str]
    aes: dict[str, Any]
    aeb: dict[str, Any]
    steering: bool

    def to_dict(self) -> dict[str, Any]:
        return {
            "scenario": self.scenario_id,
            "parameters": self.parameters,
            "steering_test": self.steering,
            "aes": self.aes,
            "aeb_only": self.aeb,
        }


def _outcome(collision: bool, impact_mps: float | None, min_distance: float | None, intervention: str,
             test_kph: float, steering: bool, extra: dict[str, Any]) -> dict[str, Any]:
    impact_kph = None if impact_mps is None else impact_mps * 3.6
    return {
        "collision": collision,
        "impact_speed_kph": None if not collision else impact_kph,
        "speed_reduction_kph": None if not collision or impact_kph is None else test_kph - impact_kph,
        "min_distance_m": min_distance,
        "intervention": intervention,
        "verdict": grade(collision, test_kph, impact_kph, steering),
        **extra,
    }


#: The lane width of the in-lane steering tests where the road gives none, m.
IN_LANE_WIDTH_M = 3.5
#: How far beyond each line of its lane the car's body may go in the
#: steering tests (CPLA, CBLA, CCRs), m: the default of :func:`run_point`,
#: :func:`run` and ``aes ncap``. The protocol expects an emergency-steering
#: evasion to stay close to the car's own lane; this number is ours (the
#: 0.3 m beyond the line that Euro NCAP's lane-support tests allow, as we
#: read them), not quoted from the CA-FC protocol's steering section.
DEFAULT_IN_LANE_TOLERANCE_M = 0.3


def run_point(scenario_id: str, point: TestPoint, *, steering: bool,
              in_lane_tolerance_m: float | None = DEFAULT_IN_LANE_TOLERANCE_M,
              replace: Mapping[str, Any] | None = None) -> PointResult:
    """Runs one test point with the AES system and the AEB-only baseline.

    In the steering tests (``steering``) the drivable space is the ego's
    lane (the road's ``lane_width_m``, else :data:`IN_LANE_WIDTH_M`, centred
    on the ego's start) widened by ``in_lane_tolerance_m`` on each side, and
    ``lane_departure_m`` reports how far the car's body left that band.
    ``in_lane_tolerance_m=None``: the open test surface of the file (the
    AES may evade anywhere on it; ``lane_departure_m`` is None).

    ``replace``: scenario field paths set on the imported scenario before it
    runs (:meth:`aes.Scenario.replace`, e.g. ``{"sensor.range_m": 12.0}``
    to see what the steering function does where braking is too late)."""
    from aes._core import Scenario
    from aes.simulation import simulate

    imp = import_scenario(point.scenario_file, point.parameters)
    if in_lane_tolerance_m is not None and steering:
        if isinstance(in_lane_tolerance_m, bool) or not isinstance(in_lane_tolerance_m, (int, float)):
            raise TypeError(f"in_lane_tolerance_m: expected a number of metres or None, got {in_lane_tolerance_m!r}")
        if not (0.0 <= in_lane_tolerance_m <= 3.5):
            raise ValueError(f"in_lane_tolerance_m: expected a value in [0, 3.5] m, got {in_lane_tolerance_m!r}")
        centre = imp.document["ego"]["lateral_offset_m"]
        lane_width_m = float(imp.document["road"].get("lane_width_m", IN_LANE_WIDTH_M))
        half = 0.5 * lane_width_m + in_lane_tolerance_m
        imp.document["road"]["left_edge_m"] = centre + half
        imp.document["road"]["right_edge_m"] = centre - half
        scenario = Scenario.from_toml_str(imp.toml(), file=imp.path)
    else:
        scenario = imp.scenario()
    if replace:
        scenario = scenario.replace(dict(replace))
    result = simulate(scenario)
    m = result.metrics()
    test_kph = float(imp.parameters.get("Ego_speed_kph", result.scenario.ego_speed_mps * 3.6))
    lane_center = imp.document["ego"]["lateral_offset_m"]
    d = result.series["ego.d_m"]
    aes_extra = {
        "activation_time_s": m["activation_time_s"],
        "max_lateral_displacement_m": float(max(abs(float(d.max()) - lane_center), abs(float(d.min()) - lane_center))),
        "max_deceleration_mps2": m["max_deceleration_mps2"],
        "lane_departure_m": m["max_road_departure_m"] if in_lane_tolerance_m is not None and steering else None,
    }
    aes = _outcome(m["collision"], m["impact_speed_mps"], m["min_distance_m"], _intervention(m, "aes"), test_kph, steering, aes_extra)
    base = result.baseline
    assert base is not None
    bm = base.metrics()
    aeb = _outcome(bm["collision"], bm["impact_speed_mps"], bm["min_distance_m"], _intervention(m, "aeb"), test_kph, steering,
                   {"activation_time_s": m["aeb_baseline_activation_time_s"], "max_deceleration_mps2": bm["max_deceleration_mps2"]})
    return PointResult(scenario_id, dict(point.parameters), aes, aeb, steering)


def run(p: Plan, progress: Callable[[int, int, str], None] | None = None, *,
        in_lane_tolerance_m: float | None = DEFAULT_IN_LANE_TOLERANCE_M,
        replace: Mapping[str, Any] | None = None) -> list[PointResult]:
    """Runs every point of the supported scenarios of plan ``p`` (the
    steering tests within their lane; ``replace`` as in :func:`run_point`)."""
    todo = [(s, pt) for s in p.supported for pt in s.points]
    results = []
    for i, (s, pt) in enumerate(todo):
        if progress is not None:
            progress(i, len(todo), f"{s.scenario_id} {short_label(pt.parameters)}")
        results.append(run_point(s.scenario_id, pt, steering=s.steering, in_lane_tolerance_m=in_lane_tolerance_m,
                                 replace=replace))
    if progress is not None:
        progress(len(todo), len(todo), "done")
    return results


def short_label(params: dict[str, str]) -> str:
    """The grid coordinates of a point, e.g. ``50 km/h, 25 %``."""
    parts = []
    if "Ego_speed_kph" in params:
        parts.append(f"{params['Ego_speed_kph']} km/h")
    for k in ("ImpactLocation", "Overlap"):
        if k in params:
            parts.append(f"{k} {params[k]} %")
    if "Target_init_speed_kph" in params and params["Target_init_speed_kph"] not in ("0",):
        parts.append(f"target {params['Target_init_speed_kph']} km/h")
    if params.get("LightingConditions", "Sunny") != "Sunny":
        parts.append(params["LightingConditions"])
    return ", ".join(parts)


def summary(results: list[PointResult]) -> list[dict[str, Any]]:
    """Per scenario: points, AES passes / partials, AEB-only passes / partials."""
    rows: dict[str, dict[str, Any]] = {}
    for r in results:
        row = rows.setdefault(r.scenario_id, {"scenario": r.scenario_id, "points": 0, "steering_test": r.steering,
                                              "aes_pass": 0, "aes_partial": 0, "aeb_pass": 0, "aeb_partial": 0})
        row["points"] += 1
        for who, res in (("aes", r.aes), ("aeb", r.aeb)):
            if res["verdict"] == "pass":
                row[f"{who}_pass"] += 1
            elif res["verdict"] == "partial":
                row[f"{who}_partial"] += 1
    return list(rows.values())


def finite_or_none(x: float | None) -> float | None:
    return None if x is None or not math.isfinite(x) else x

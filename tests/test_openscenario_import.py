"""Importing the Euro NCAP OpenSCENARIO base scenarios: the synchronised
geometry of each supported base scenario reproduces the protocol's impact
point, and whatever is outside the supported subset is refused by name."""

from __future__ import annotations

import math
import os
import shutil

import numpy as np
import pytest

import aes
from aes._core import Scenario, run_scenario
from aes.openscenario import OpenScenarioError, expand_variation, import_scenario
from aes.openscenario.ncap import DATA_DIR
from aes.simulation import SimulationResult

NCAP = os.path.join(DATA_DIR, "OpenSCENARIO", "NCAP")
BASE_2026 = os.path.join(NCAP, "CA-FC_2026")

# The catalog's VW Golf Sportsvan (ego) and targets, as the files give them.
EGO_FRONT_FROM_REF_M = 1.349 + 4.358 / 2  # bounding-box centre x + half length
EGO_WIDTH_M = 1.815


def open_loop(imported) -> SimulationResult:  # type: ignore[no-untyped-def]
    """The imported scenario without any intervention, through any contact."""
    text = imported.toml().replace('control_mode = "combined"', 'control_mode = "combined"\nstop_on_collision = false')
    sc = Scenario.from_toml_str(text, file="open-loop")
    return SimulationResult.from_run(sc, run_scenario(sc, controller="none"))


def ego_front(r: SimulationResult) -> np.ndarray:
    return r.series["ego.s_m"] + r.vehicle.cog_to_front_bumper_m


def crossing_time(t: np.ndarray, x: np.ndarray, level: float) -> float:
    """First time the increasing signal x(t) reaches ``level`` (interpolated)."""
    k = int(np.flatnonzero(x >= level)[0])
    return float(t[k - 1] + (level - x[k - 1]) * (t[k] - t[k - 1]) / (x[k] - x[k - 1]))


# ----------------------------------------------------------------- CBLA / CPLA


@pytest.mark.parametrize(
    ("speed_kph", "target", "vt_kph", "q_m", "s_m", "impact"),
    [
        (20, ("NCAP_Bicycle", "Vehicles"), 15, 3.5, 28, 50),  # CBLA
        (60, ("NCAP_Bicycle", "Vehicles"), 15, 3.5, 28, 50),
        (10, ("NCAP_Adult", "Pedestrians"), 5, 1, 10, 50),  # CPLA
        (50, ("NCAP_Adult", "Pedestrians"), 5, 1, 10, 25),
    ],
)
def test_longitudinal_target_is_reached_at_the_protocols_impact_point(speed_kph, target, vt_kph, q_m, s_m, impact):  # type: ignore[no-untyped-def]
    params = {
        "Ego_speed_kph": speed_kph,
        "Target_catalogEntry": target[0],
        "Target_catalogName": target[1],
        "Target_final_speed_kph": vt_kph,
        "Target_accelerationDist": q_m,
        "Target_steadyStateDist": s_m,
        "ImpactLocation": impact,
    }
    imp = import_scenario(os.path.join(BASE_2026, "CBLA.xosc"), params)
    r = open_loop(imp)
    v, vt = speed_kph / 3.6, vt_kph / 3.6
    # The protocol's geometry from the file's own definitions: the target
    # starts when the freespace gap is the trigger distance, accelerates
    # over Q, then walks / rides at vt; the ego at v meets its rear after the
    # target has covered Q + S.
    trigger = v / vt * (2 * q_m + s_m) - (q_m + s_m)
    ego_ref0 = 50.0
    target_ref0 = ego_ref0 + v * 6.0 + trigger
    centre_x, length = {"NCAP_Bicycle": (0.605, 1.89), "NCAP_Adult": (0.0, 0.6)}[target[0]]
    rear0 = target_ref0 + centre_x - length / 2
    front0 = ego_ref0 + EGO_FRONT_FROM_REF_M
    t_trigger = (rear0 - front0 - trigger) / v
    t_impact = t_trigger + (2 * q_m + s_m) / vt

    t = r.time_s
    gap = r.series["target0.true.s_m"] - length / 2 - ego_front(r)
    t_contact = crossing_time(t, -gap, 0.0)
    assert t_contact == pytest.approx(t_impact, abs=0.01)
    assert r.series.at("target0.true.s_m", t_impact) - length / 2 == pytest.approx(front0 + v * t_impact, abs=0.05)
    lateral = r.series.at("target0.true.d_m", t_impact) - r.series.at("ego.d_m", t_impact)
    assert lateral == pytest.approx(EGO_WIDTH_M * (impact - 50) / 100, abs=0.05)
    assert r.series.at("target0.true.speed_mps", t_impact) == pytest.approx(vt, abs=0.01)


# ------------------------------------------------------- CPNA / CPFA / CPNCO


@pytest.mark.parametrize(
    ("file", "speed_kph", "impact", "orientation", "lat_m", "g_m", "vf_kph", "vru_w", "cpo"),
    [
        ("CPNA.xosc", 20, 25, 1, 4, 1, 5, 0.5, 0.6 / 2 - 0.36),  # CPNA
        ("CPNA.xosc", 60, 75, 1, 4, 1, 5, 0.5, 0.6 / 2 - 0.36),
        ("CPNA.xosc", 40, 50, -1, 6, 1.5, 8, 0.5, 0.6 / 2 - 0.36),  # CPFA
        ("CPNCO.xosc", 30, 50, 1, 4, 1, 5, 0.298, 0.711 / 2 - 0.396),  # CPNCO
    ],
)
def test_crossing_pedestrian_is_at_the_impact_location_when_the_ego_arrives(file, speed_kph, impact, orientation, lat_m, g_m, vf_kph, vru_w, cpo):  # type: ignore[no-untyped-def]
    params = {
        "Ego_speed_kph": speed_kph,
        "ImpactLocation": impact,
        "VRU_trajectoryOrientation": orientation,
        "VRU_initLatDist": lat_m,
        "VRU_accelerationDist": g_m,
        "VRU_finalSpeed_kph": vf_kph,
    }
    imp = import_scenario(os.path.join(BASE_2026, file), params)
    r = open_loop(imp)
    v = speed_kph / 3.6
    vru_s = 150.0
    ego_ref0 = vru_s - 6.0 * v
    # The ego's front reaches the pedestrian's near face ...
    t_sync = (vru_s - EGO_FRONT_FROM_REF_M - vru_w / 2 - ego_ref0) / v
    assert crossing_time(r.time_s, ego_front(r), vru_s - vru_w / 2) == pytest.approx(t_sync, abs=0.01)
    # ... when the pedestrian's reference point is at the impact location H
    # (offset by the protocol's collision point on the dummy).
    h = EGO_WIDTH_M * impact / 100 - EGO_WIDTH_M / 2
    lateral = r.series.at("target0.true.d_m", t_sync) - r.series.at("ego.d_m", t_sync)
    assert lateral == pytest.approx(orientation * (h - cpo), abs=0.05)
    assert r.series.at("target0.true.s_m", t_sync) == pytest.approx(vru_s, abs=1e-9)
    # It has reached its final speed and holds it over the steady-state distance.
    assert r.series.at("target0.true.speed_mps", t_sync) == pytest.approx(vf_kph / 3.6, abs=0.01)
    t_steady = t_sync - (lat_m - g_m) / (vf_kph / 3.6)
    assert r.series.at("target0.true.speed_mps", t_steady + 0.02) == pytest.approx(vf_kph / 3.6, abs=0.01)
    assert r.series.at("target0.true.speed_mps", t_steady - 0.1) < vf_kph / 3.6 - 0.05


def test_cpnco_obstruction_vehicles_are_static_boxes_from_the_catalog() -> None:
    imp = import_scenario(os.path.join(BASE_2026, "CPNCO.xosc"))
    obstacles = {o["label"]: o for o in imp.document["obstacles"]}
    small, large = obstacles["ObstructionSmall"], obstacles["ObstructionLarge"]
    assert (small["length_m"], small["width_m"]) == (4.316, 1.79)
    assert (large["length_m"], large["width_m"]) == (4.418, 1.82)
    # I = 1 m from the child's near face to the small car's front, 1 m gap between the cars.
    assert small["s_m"] + small["length_m"] / 2 == pytest.approx(150 - 0.298 / 2 - 1.0)
    assert (small["s_m"] - small["length_m"] / 2) - (large["s_m"] + large["length_m"] / 2) == pytest.approx(1.0)
    assert imp.document["targets"][0]["kind"] == "pedestrian"
    assert (imp.document["targets"][0]["length_m"], imp.document["targets"][0]["width_m"]) == (0.711, 0.298)


# ---------------------------------------------------------------------- CCR


@pytest.mark.parametrize(("speed_kph", "target_kph", "impact"), [(20, 0, 50), (50, 0, 0), (40, 0, 100), (70, 20, 75)])
def test_rear_end_target_is_met_at_the_overlap(speed_kph, target_kph, impact):  # type: ignore[no-untyped-def]
    params = {"Ego_speed_kph": speed_kph, "Target_init_speed_kph": target_kph, "ImpactLocation": impact}
    imp = import_scenario(os.path.join(BASE_2026, "CCRs.xosc"), params)
    r = open_loop(imp)
    v, vt = speed_kph / 3.6, target_kph / 3.6
    gvt_centre_x, gvt_length = 1.328, 4.023
    ego_ref0 = 50.0
    rear0 = ego_ref0 + 5.0 * v + gvt_centre_x - gvt_length / 2
    front0 = ego_ref0 + EGO_FRONT_FROM_REF_M
    t_impact = (rear0 - front0) / (v - vt)
    gap = r.series["target0.true.s_m"] - gvt_length / 2 - ego_front(r)
    assert crossing_time(r.time_s, -gap, 0.0) == pytest.approx(t_impact, abs=0.01)
    lateral = r.series.at("target0.true.d_m", t_impact) - r.series.at("ego.d_m", t_impact)
    assert lateral == pytest.approx(impact / 100 * EGO_WIDTH_M - EGO_WIDTH_M / 2, abs=0.05)


def test_braking_lead_car_keeps_the_headway_then_brakes_at_its_rate() -> None:
    params = {"Ego_speed_kph": 50, "Target_init_speed_kph": 50, "Target_final_speed_kph": 2, "isTargetbraking": "true",
              "Target_time_headway": 1, "Target_deceleration": 4, "Target_braking_delay": 3}
    imp = import_scenario(os.path.join(BASE_2026, "CCRs.xosc"), params)
    r = open_loop(imp)
    v = 50 / 3.6
    gap0 = r.series["target0.true.s_m"][0] - 4.023 / 2 - ego_front(r)[0]
    assert gap0 == pytest.approx(v * 1.0, abs=0.05)  # the 1 s headway, freespace
    speed = r.series["target0.true.speed_mps"]
    assert r.series.at("target0.true.speed_mps", 2.99) == pytest.approx(v)
    assert r.series.at("target0.true.speed_mps", 4.0) == pytest.approx(v - 4.0, abs=0.01)
    assert float(speed.min()) == pytest.approx(2 / 3.6, abs=1e-6)


def test_ego_takes_the_catalog_cars_box_and_the_protocols_lane() -> None:
    imp = import_scenario(os.path.join(BASE_2026, "CCRs.xosc"))
    sc = imp.scenario()
    assert (sc.vehicle.length_m, sc.vehicle.width_m) == (4.358, 1.815)
    assert sc.vehicle.cog_to_front_bumper_m == pytest.approx(sc.vehicle.cog_to_front_axle_m + (EGO_FRONT_FROM_REF_M - 2.67))
    assert sc.road["lane_width_m"] == 3.5
    assert imp.document["ego"]["lateral_offset_m"] == -14.0  # centre of lane -1 (28 m wide)
    # The open 56 m test surface, cut to the 30 m band the AES's drivable space holds.
    assert sc.road["left_edge_m"] == 1.0 and sc.road["right_edge_m"] == -28.0
    # Two-way, the OpenDRIVE reference line between the directions; the phantom's speed left at its default.
    assert sc.road["one_way"] is False and sc.road["centre_line_m"] == 0.0 and sc.road["oncoming_speed_mps"] is None
    assert sc.replace({"road.one_way": True}).road["one_way"] is True
    r = aes.simulate(sc, baseline=False)
    assert "status.aes.adapter_no_drivable_space" not in r.series or not r.series["status.aes.adapter_no_drivable_space"].any()
    assert "status.aes.state" in r.series


def test_scenario_from_openscenario_is_the_import() -> None:
    path = os.path.join(BASE_2026, "CBLA.xosc")
    sc = aes.Scenario.from_openscenario(path, {"Ego_speed_kph": 30})  # type: ignore[attr-defined]
    assert sc.ego_speed_mps == pytest.approx(30 / 3.6)
    assert sc.toml == import_scenario(path, {"Ego_speed_kph": 30}).toml()


# ---------------------------------------------------------------- variations


def test_variation_expands_sets_ranges_and_value_sets() -> None:
    points = expand_variation(os.path.join(BASE_2026, "Variations", "StandardRange", "CPNA.xosc"))
    assert len(points) == 6 * 3 * 2  # speeds 10..60 step 10 (inclusive) x impact 25/50/75 x (road, light) pairs
    speeds = sorted({int(p.parameters["Ego_speed_kph"]) for p in points})
    assert speeds == [10, 20, 30, 40, 50, 60]
    for p in points:
        night = p.parameters["LightingConditions"] == "Night"
        assert p.parameters["RoadNetwork"].endswith("Streetlights_Nearside.xodr") == night
    assert all(p.scenario_file == os.path.join(BASE_2026, "CPNA.xosc") for p in points)


# ------------------------------------------------------------------ refusals


@pytest.fixture
def data_copy(tmp_path):  # type: ignore[no-untyped-def]
    dst = tmp_path / "osc"
    shutil.copytree(DATA_DIR, dst)
    return dst


def _edit(path, old: str, new: str) -> int:  # type: ignore[no-untyped-def]
    text = path.read_text()
    assert text.count(old) >= 1, old
    text = text.replace(old, new, 1)
    path.write_text(text)
    return text[: text.index(new)].count("\n") + 1 + new[: len(new) - len(new.lstrip("\n"))].count("\n")


def test_refuses_an_unsupported_action_naming_it_and_its_line(data_copy) -> None:  # type: ignore[no-untyped-def]
    f = data_copy / "OpenSCENARIO/NCAP/CA-FC_2026/CBLA.xosc"
    line = _edit(f, "<AppearanceAction>", '<LateralAction><LaneChangeAction targetLaneOffset="0"/></LateralAction><AppearanceAction>')
    with pytest.raises(OpenScenarioError) as info:
        import_scenario(f)
    assert info.value.element == "LateralAction" and info.value.line == line
    assert f"CBLA.xosc:{line}: <LateralAction>: element not supported" in str(info.value)


def test_refuses_unsupported_dynamics(data_copy) -> None:  # type: ignore[no-untyped-def]
    f = data_copy / "OpenSCENARIO/NCAP/CA-FC_2026/CBLA.xosc"
    line = _edit(f, 'dynamicsShape="linear"', 'dynamicsShape="cubic"')
    with pytest.raises(OpenScenarioError, match=rf"CBLA.xosc:{line}: <SpeedActionDynamics>: dynamicsShape 'cubic' not supported"):
        import_scenario(f)


def test_refuses_a_missing_catalog_entry() -> None:
    with pytest.raises(OpenScenarioError) as info:
        import_scenario(os.path.join(BASE_2026, "CBLA.xosc"), {"Target_catalogEntry": "NCAP_Unicycle"})
    msg = str(info.value)
    assert "catalog entry 'NCAP_Unicycle' of catalog 'Vehicles' not found" in msg
    assert "NCAP_Bicycle" in msg  # lists what there is
    assert info.value.element == "CatalogReference" and info.value.line is not None


def test_refuses_an_unresolved_parameter(data_copy) -> None:  # type: ignore[no-untyped-def]
    f = data_copy / "OpenSCENARIO/NCAP/CA-FC_2026/CBLA.xosc"
    line = _edit(f, 'value="$_triggerDist" rule', 'value="$_triggerDistance" rule')
    with pytest.raises(OpenScenarioError) as info:
        import_scenario(f)
    assert f"CBLA.xosc:{line}: <RelativeDistanceCondition>" in str(info.value)
    assert "$_triggerDistance is not declared" in str(info.value)


def test_refuses_a_malformed_expression(data_copy) -> None:  # type: ignore[no-untyped-def]
    f = data_copy / "OpenSCENARIO/NCAP/CA-FC_2026/CBLA.xosc"
    line = _edit(f, 'value="${$Ego_speed_kph/3.6}"', 'value="${$Ego_speed_kph/}"')
    with pytest.raises(OpenScenarioError) as info:
        import_scenario(f)
    assert f"CBLA.xosc:{line}: <ParameterDeclaration>" in str(info.value)
    assert "${$Ego_speed_kph/}: expected a value at position 16, found the end" in str(info.value)


def test_refuses_a_constraint_violation_naming_the_parameter() -> None:
    with pytest.raises(OpenScenarioError, match=r"parameter 'Ego_initTTC' = 2.0 violates its constraints \(greaterThan 2.5\)"):
        import_scenario(os.path.join(BASE_2026, "CBLA.xosc"), {"Ego_initTTC": 2})


def test_refuses_a_junction_road_network() -> None:
    from aes.openscenario.xosc import _Importer

    # CBNA's storyboard (route positions) is refused first; the road check on its own:
    with pytest.raises(OpenScenarioError, match="RoutePosition"):
        import_scenario(os.path.join(BASE_2026, "CBNA.xosc"))
    with pytest.raises(OpenScenarioError, match=r"X-Intersection_NCAP.xodr has 10 roads and 1 junction"):
        _Importer(os.path.join(NCAP, "AEB_VRU_2023", "NCAP_AEB_VRU_CPTA_2023.xosc"), None)


def test_refuses_a_variation_file_as_a_scenario() -> None:
    with pytest.raises(OpenScenarioError, match="parameter variation file"):
        import_scenario(os.path.join(BASE_2026, "Variations", "StandardRange", "CPLA.xosc"))


def test_spiral_reference_line_follows_its_curvature() -> None:
    from aes.openscenario.xodr import Geometry

    k1, length = 0.02, 50.0
    g = Geometry(s=0.0, x=0.0, y=0.0, hdg=0.0, length=length, kind="spiral", curv_start=0.0, curv_end=k1)
    x, y, h = g.pose_at(length)
    assert h == pytest.approx(0.5 * k1 * length)
    # Clothoid from the Fresnel series: heading a*u^2 with a = k1 / (2 L).
    a = 0.5 * k1 / length
    assert y == pytest.approx(a * length**3 / 3 - a**3 * length**7 / 42 + a**5 * length**11 / 1320, rel=1e-5)
    assert x == pytest.approx(length - a**2 * length**5 / 10 + a**4 * length**9 / 216 - a**6 * length**13 / 9360, rel=1e-7)
    arc = Geometry(s=0.0, x=0.0, y=0.0, hdg=0.0, length=10.0, kind="arc", curv_start=0.1, curv_end=0.1)
    xa, ya, _ = arc.pose_at(10.0)
    assert (xa, ya) == pytest.approx((10 * math.sin(1.0), 10 * (1 - math.cos(1.0))))


@pytest.mark.parametrize(("speed_kph", "target_kph", "impact"), [(30, 50, 25), (80, 70, 75)])
def test_head_on_target_meets_the_ego_front_at_the_impact_location(speed_kph, target_kph, impact):  # type: ignore[no-untyped-def]
    params = {"Ego_speed_kph": speed_kph, "Target_init_speed_kph": target_kph, "ImpactLocation": impact}
    imp = import_scenario(os.path.join(BASE_2026, "CCFhos.xosc"), params)
    assert imp.document["road"]["lane_width_m"] == 3.5  # the marked road's lanes
    r = open_loop(imp)
    v, vt = speed_kph / 3.6, target_kph / 3.6
    ego_ref0 = 50.0
    target_ref0 = ego_ref0 + (v + vt) * 8.0  # RelativeRoadPosition ds, the 8 s start-up time
    target_front0 = target_ref0 - (1.328 + 4.023 / 2)  # it faces the ego (heading pi)
    t_impact = (target_front0 - ego_ref0 - EGO_FRONT_FROM_REF_M) / (v + vt)
    face = r.series["target0.true.s_m"] - 4.023 / 2
    assert crossing_time(r.time_s, -(face - ego_front(r)), 0.0) == pytest.approx(t_impact, abs=0.01)
    lateral = r.series.at("target0.true.d_m", t_impact) - r.series.at("ego.d_m", t_impact)
    assert lateral == pytest.approx(impact / 100 * EGO_WIDTH_M - EGO_WIDTH_M / 2, abs=0.05)

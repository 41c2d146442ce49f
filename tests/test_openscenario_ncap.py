"""`aes ncap`: the Euro NCAP test matrix from the shipped files (a CI smoke
run of a few points), its grading, and `aes simulate FILE.xosc --param`."""

from __future__ import annotations

import json
import os

import pytest

from aes.cli import main
from aes.openscenario import ncap


def test_shipped_data_carries_its_licence_and_source() -> None:
    for name in ("LICENSE", "SOURCE.md"):
        assert os.path.isfile(os.path.join(ncap.DATA_DIR, name))
    with open(os.path.join(ncap.DATA_DIR, "LICENSE"), encoding="utf-8") as f:
        assert "Mozilla Public License Version 2.0" in f.read()


def test_plan_2026_sorts_expressible_and_unexpressible_scenarios() -> None:
    p = ncap.plan("2026")
    supported = {s.scenario_id for s in p.supported}
    assert {"CPNA", "CPFA", "CPNCO", "CPLA", "CBLA", "CCRs", "CCRm", "CCRb", "CMRs", "CMRb", "CCFhos"} <= supported
    reasons = {s.scenario_id: s.reason for s in p.unsupported}
    # Turning and junction scenarios are listed, each with the importer's refusal.
    for sid in ("CCFtap", "CMFtap", "CBNA", "CBFA", "CCCscp"):  # CCFhos is supported
        assert sid in reasons and reasons[sid]
        assert ".xosc:" in reasons[sid]  # file and line of what is refused
    assert "warning" in reasons["CPLA_FCW"]
    assert {s.scenario_id for s in p.supported if s.steering} == {"CPLA", "CBLA", "CCRs"}


@pytest.mark.parametrize(
    ("collision", "test_kph", "impact_kph", "steering", "verdict"),
    [
        (False, 50, None, True, "pass"),
        (True, 50, 10, True, "fail"),  # steering tests need avoidance
        (True, 50, 10, False, "partial"),
        (True, 50, 46, False, "fail"),  # less than 5 km/h reduction
        (True, 50, 45, False, "partial"),
    ],
)
def test_grading(collision: bool, test_kph: float, impact_kph: float | None, steering: bool, verdict: str) -> None:
    assert ncap.grade(collision, test_kph, impact_kph, steering) == verdict


def test_smoke_run_a_few_points() -> None:
    p = ncap.plan("2026", ["CCRs", "CPNA"])
    ccrs = next(s for s in p.supported if s.scenario_id == "CCRs")
    cpna = next(s for s in p.supported if s.scenario_id == "CPNA")
    slow = next(pt for pt in ccrs.points if pt.parameters["Ego_speed_kph"] == "20" and pt.parameters["ImpactLocation"] == "50")
    r = ncap.run_point("CCRs", slow, steering=True)
    # At 20 km/h the AEB-only car (11 m/s^2 after a 0.3 s ramp) stops well
    # short of the stationary car it sees from 5 s away.
    assert r.aeb["collision"] is False and r.aeb["verdict"] == "pass" and r.aeb["intervention"] == "brake"
    # The AES system's own emergency braking stops it too, and the report says so.
    assert r.aes["collision"] is False and r.aes["intervention"] == "brake" and r.aes["max_deceleration_mps2"] > 5.0
    for out in (r.aes, r.aeb):
        assert out["verdict"] == ncap.grade(out["collision"], 20.0, out["impact_speed_kph"], True)
        if out["collision"]:
            assert 0 <= out["impact_speed_kph"] <= 20 + 1e-9
        else:
            assert out["min_distance_m"] > 0
    fast = next(pt for pt in cpna.points if pt.parameters["Ego_speed_kph"] == "60" and pt.parameters["ImpactLocation"] == "50")
    rf = ncap.run_point("CPNA", fast, steering=False)
    # 60 km/h with a pedestrian stepping out: if the AEB-only car hits, it hits slower than the test speed.
    if rf.aeb["collision"]:
        assert rf.aeb["speed_reduction_kph"] > 0


def test_cli_ncap_json_and_out(tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    out = tmp_path / "ncap"
    assert main(["ncap", "--scenario", "CBLA", "--json", "--out", str(out)]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["protocol"] == "2026"
    assert doc["in_lane_tolerance_m"] == ncap.DEFAULT_IN_LANE_TOLERANCE_M
    assert len(doc["results"]) == 5  # 20..60 km/h
    assert {r["scenario"] for r in doc["results"]} == {"CBLA"}
    first = doc["results"][0]
    for who in ("aes", "aeb_only"):
        assert {"collision", "impact_speed_kph", "min_distance_m", "intervention", "verdict"} <= set(first[who])
    assert doc["summary"][0]["points"] == 5
    for name in ("results.json", "results.csv", "grids.png"):
        assert (out / name).stat().st_size > 0


def test_cli_ncap_text_lists_unsupported(capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["ncap", "--scenario", "CPLA", "CCFtap", "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert "CPLA" in text and "not supported by the closed loop" in text and "CCFtap" in text


def test_cli_ncap_unknown_scenario(capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["ncap", "--scenario", "CPXX"]) == 2
    err = capsys.readouterr().err
    assert "no scenario 'CPXX'" in err and "CPLA" in err


def test_cli_simulate_xosc_with_params(capsys) -> None:  # type: ignore[no-untyped-def]
    path = os.path.join(ncap.DATA_DIR, "OpenSCENARIO", "NCAP", "CA-FC_2026", "CCRs.xosc")
    assert main(["simulate", path, "--param", "Ego_speed_kph=30", "--param", "ImpactLocation=25", "--json", "--no-plot"]) == 0
    m = json.loads(capsys.readouterr().out)
    assert m["scenario"] == "CCRs"
    assert m["aeb_baseline_collision"] is not None
    assert main(["simulate", path, "--param", "Ego_initTimeHeadway=3", "--json", "--no-plot"]) == 2
    assert "parameter 'Ego_initTimeHeadway' = 3.0 violates" in capsys.readouterr().err
    assert main(["simulate", "vru-crossing", "--param", "a=1", "--no-plot"]) == 2
    assert "--param applies to .xosc" in capsys.readouterr().err


def test_steering_tests_run_within_the_lane_by_default() -> None:
    p = ncap.plan("2026", ["CCRs"])
    pt = next(x for x in p.supported[0].points if x.parameters["Ego_speed_kph"] == "50" and x.parameters["ImpactLocation"] == "100")
    lane = ncap.run_point("CCRs", pt, steering=True)
    free = ncap.run_point("CCRs", pt, steering=True, in_lane_tolerance_m=None)
    assert free.aes["lane_departure_m"] is None
    assert lane.aes["lane_departure_m"] is not None
    # Within the band the car's body never leaves it by more than the path-tracking error.
    assert lane.aes["lane_departure_m"] <= 0.1
    # The AEB-only car brakes in its lane either way.
    assert lane.aeb["collision"] == free.aeb["collision"]
    with pytest.raises(ValueError, match="in_lane_tolerance_m"):
        ncap.run_point("CCRs", pt, steering=True, in_lane_tolerance_m=-1.0)
    with pytest.raises(TypeError, match="in_lane_tolerance_m"):
        ncap.run_point("CCRs", pt, steering=True, in_lane_tolerance_m="wide")  # type: ignore[arg-type]


@pytest.mark.parametrize("range_m", [10.0, 12.0])
def test_in_lane_steering_test_where_braking_is_too_late(range_m: float) -> None:
    # The longitudinal pedestrian at 50 %, 60 km/h, seen only 10-12 m ahead: the AEB-only
    # car cannot stop. On the open surface the AES system evades; within the
    # lane (a 0.5 m pedestrian in the middle of a 3.5 m lane leaves no room
    # for a 1.8 m car) it must not steer out of the band, and it still ends
    # no worse than the AEB-only car.
    p = ncap.plan("2026", ["CPLA"])
    pt = next(x for x in p.supported[0].points
              if x.parameters["Ego_speed_kph"] == "60" and x.parameters["ImpactLocation"] == "50")
    short = {"sensor.range_m": range_m}
    lane = ncap.run_point("CPLA", pt, steering=True, replace=short)
    free = ncap.run_point("CPLA", pt, steering=True, in_lane_tolerance_m=None, replace=short)
    assert lane.aeb["collision"] is True and free.aeb == lane.aeb
    assert lane.aes["lane_departure_m"] <= 0.05
    assert lane.aes["max_lateral_displacement_m"] <= 0.5 * ncap.IN_LANE_WIDTH_M + ncap.DEFAULT_IN_LANE_TOLERANCE_M
    if lane.aes["collision"]:
        assert lane.aes["impact_speed_kph"] <= lane.aeb["impact_speed_kph"] + 1e-9
    assert lane.aes["intervention"] in ("brake", "steer+brake", "steer")
    assert free.aes["collision"] is False and free.aes["intervention"].startswith("steer")
    assert free.aes["max_lateral_displacement_m"] > 0.5 * ncap.IN_LANE_WIDTH_M


@pytest.mark.parametrize(
    ("metrics", "word"),
    [
        ({"activated": False, "interventions": []}, "none"),
        ({"activated": False, "interventions": ["warning"]}, "none"),
        ({"activated": False, "interventions": ["warning", "braking"], "max_deceleration_mps2": 10.5}, "brake"),
        ({"activated": True, "evasion_side": "left", "interventions": ["evading"], "max_deceleration_mps2": 0.0}, "steer"),
        ({"activated": True, "evasion_side": "left", "interventions": ["evading_with_braking"]}, "steer+brake"),
        ({"activated": True, "evasion_side": "right", "interventions": ["braking", "evading"]}, "steer+brake"),
        ({"activated": True, "evasion_side": None, "interventions": ["braking"]}, "brake"),
    ],
)
def test_intervention_counts_both_branches_of_the_aes_system(metrics: dict, word: str) -> None:  # type: ignore[type-arg]
    assert ncap._intervention(metrics, "aes") == word


def test_cli_ncap_open_surface_and_in_lane_are_exclusive(capsys) -> None:  # type: ignore[no-untyped-def]
    assert main(["ncap", "--scenario", "CBLA", "--in-lane", "0.2", "--open-surface"]) == 2
    assert "--open-surface" in capsys.readouterr().err
    assert main(["ncap", "--scenario", "CBLA", "--in-lane", "9", "--no-progress"]) == 2
    assert "--in-lane" in capsys.readouterr().err

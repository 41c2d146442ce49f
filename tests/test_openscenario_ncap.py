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
    assert {"CPNA", "CPFA", "CPNCO", "CPLA", "CBLA", "CCRs", "CCRm", "CCRb", "CMRs", "CMRb"} <= supported
    reasons = {s.scenario_id: s.reason for s in p.unsupported}
    # Turning and junction scenarios are listed, each with the importer's refusal.
    for sid in ("CCFtap", "CMFtap", "CBNA", "CBFA", "CCCscp"):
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


def test_in_lane_option_limits_the_steering_tests_to_the_lane() -> None:
    p = ncap.plan("2026", ["CCRs"])
    pt = next(x for x in p.supported[0].points if x.parameters["Ego_speed_kph"] == "50" and x.parameters["ImpactLocation"] == "100")
    free = ncap.run_point("CCRs", pt, steering=True)
    lane = ncap.run_point("CCRs", pt, steering=True, in_lane_tolerance_m=0.3)
    assert free.aes["lane_departure_m"] is None
    assert lane.aes["lane_departure_m"] is not None
    # Within the band the car's body never leaves it by more than the path-tracking error.
    assert lane.aes["lane_departure_m"] <= 0.1
    # The AEB-only car brakes in its lane either way.
    assert lane.aeb["collision"] == free.aeb["collision"]
    with pytest.raises(ValueError, match="in_lane_tolerance_m"):
        ncap.run_point("CCRs", pt, steering=True, in_lane_tolerance_m=-1.0)

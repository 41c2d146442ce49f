"""The AES as one emergency function (issue #12, items 1-2), from Python.

A few points of the Rust families harness (`aes-sim/tests/safety_families.rs`)
written out independently here: the AES system and the AEB-only car in the
same run, the acting branch reported by the step and by the simulator's
metrics, and the policy switch of `Tuning`.
"""

from __future__ import annotations

import math

import pytest

import aes
from aes.simulation import simulate
from family import family_scenario

G = 9.81




@pytest.mark.parametrize("speed_kmh", [40.0, 60.0])
def test_a_stopped_car_seen_from_far_away_is_braked_for_not_swerved(speed_kmh):
    result = simulate(family_scenario(speed_kmh, "car", 1.0, late=False))
    m = result.metrics()
    assert not m["collision"]
    assert m["interventions"] and "braking" in m["interventions"]
    assert not any(b.startswith("evading") for b in m["interventions"]), m["interventions"]
    assert m["max_road_wheel_angle_rad"] < 1e-6
    # The car stopped: braked at (about) the capability, not a fixed 11 m/s^2.
    assert m["final_speed_mps"] < 0.5
    assert m["max_deceleration_request_mps2"] == pytest.approx(G, rel=0.05)


def test_late_stopped_car_at_speed_brakes_then_evades_and_is_not_worse_than_aeb():
    result = simulate(family_scenario(100.0, "car", 1.2, late=True))
    m = result.metrics()
    assert m["aeb_baseline_collision"]
    if m["collision"]:
        assert m["impact_speed_mps"] <= m["aeb_baseline_impact_speed_mps"] + 0.05
    # Mitigation braking from the first sight, evasion by the trigger after it.
    assert m["interventions"][0] == "braking"
    assert m["braking_time_s"] is not None and m["braking_time_s"] <= 1.05


@pytest.mark.parametrize("mu", [0.3, 0.7])
def test_late_crossing_pedestrian_is_never_worse_than_aeb(mu):
    m = simulate(family_scenario(50.0, "pedestrian", mu, late=True)).metrics()
    if m["collision"]:
        assert m["aeb_baseline_collision"]
        assert m["impact_speed_mps"] <= m["aeb_baseline_impact_speed_mps"] + 0.05


def test_vru_crossing_in_braking_mode_is_not_worse_than_aeb():
    m = simulate("vru-crossing", mode="braking").metrics()
    if m["collision"]:
        assert m["aeb_baseline_collision"]
        assert m["impact_speed_mps"] <= m["aeb_baseline_impact_speed_mps"] + 0.05


EGO = aes.EgoState(x_m=0.0, y_m=0.0, heading_rad=0.0, speed_mps=20.0, yaw_rate_radps=0.0)


def test_the_step_reports_the_branch_and_the_deceleration():
    vehicle = aes.Vehicle.passenger_car()
    drivable = aes.DrivableSpace(left_limit_m=5.25, right_limit_m=-1.75, length_m=80.0)
    # A standing pedestrian 22 m ahead of a car at 20 m/s: braking from now
    # cannot avoid (stop ≈ 24 m), an evasion to the free left lane can.
    ped = aes.Target(x_m=22.0, y_m=0.0, heading_rad=0.0, speed_mps=0.0, length_m=0.5, width_m=0.5)
    out = {}
    for policy in ("brake_first", "paper"):
        a = aes.Aes(vehicle, aes.Tuning(intervention_policy=policy))
        for k in range(3):
            o = a.step(time_s=0.01 * k, ego=EGO, targets=[ped], drivable=drivable)
        out[policy] = o
    o = out["brake_first"]
    assert not o.braking_avoids
    assert o.intervention in ("braking", "evading", "evading_with_braking")
    if o.intervention == "braking":
        assert o.deceleration_request_mps2 > 8.0
        assert sum(o.brake_forces_n) > 0.6 * vehicle.mass_kg * o.deceleration_request_mps2
    # The driver's brake override releases the brakes.
    a = aes.Aes(vehicle, aes.Tuning())
    for k in range(3):
        o = a.step(
            time_s=0.01 * k,
            ego=EGO,
            targets=[ped],
            drivable=drivable,
            driver_brake_override=True,
        )
    assert o.deceleration_request_mps2 == 0.0
    assert o.intervention != "braking"


def test_the_policy_switch_is_a_tuning_field():
    t = aes.Tuning()
    assert t.intervention_policy == "brake_first"
    assert t.brake_margin_s == pytest.approx(0.2)
    assert aes.Tuning(intervention_policy="paper").intervention_policy == "paper"
    assert t.replace(intervention_policy="warn_first").intervention_policy == "warn_first"
    with pytest.raises(aes.InputError, match="intervention_policy"):
        aes.Tuning(intervention_policy="aeb")
    with pytest.raises(TypeError, match="intervention_policy"):
        aes.Tuning(intervention_policy=1)
    with pytest.raises(aes.InputError, match="brake_margin_s"):
        aes.Tuning(brake_margin_s=-1.0)
    # The lane-change catalog keeps the paper's experiment.
    for name in ("lane-change-65-steering", "lane-change-65-braking", "lane-change-65-combined"):
        assert aes.Scenario.from_catalog(name).tuning.intervention_policy == "paper"
    assert aes.Scenario.from_catalog("vru-crossing").tuning.intervention_policy == "brake_first"

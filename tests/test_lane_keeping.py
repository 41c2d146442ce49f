"""The lane-keeping driver and the steady cornering start from Python
(`Scenario.driver`, `Scenario.replace`, `docs/scenarios.md`, `[driver]`):
on a bend the open-loop driver (a constant angle of 0) leaves its lane,
the lane-keeping driver from a steady cornering start stays in it, both
directions, and the AEB-only baseline has the same driver."""

from __future__ import annotations

import numpy as np
import pytest

import aes

CURVE = """name = "bend"
duration_s = 4.0

[road]
left_edge_m = 5.25
right_edge_m = -1.75
curvature_per_m = {k}

[ego]
speed_mps = 14.0
s_m = -28.0
"""


def _bend(k: float) -> aes.Scenario:
    return aes.Scenario.from_toml_str(CURVE.format(k=k), file="bend.toml")


def test_the_driver_fields_default_to_the_open_loop_driver():
    d = _bend(0.01).driver
    assert d == {
        "mode": "open_loop",
        "steering_wheel_angle_rad": 0.0,
        "steering_wheel_profile": [],
        "preview_time_s": 1.0,
        "lane_offset_m": None,
    }
    assert _bend(0.01).to_dict()["ego"]["start_cornering"] is False


@pytest.mark.parametrize("k", [0.01, -0.01, 0.025, -0.025])
def test_the_lane_keeping_driver_keeps_its_lane_where_the_open_loop_one_leaves_it(k):
    open_loop = aes.simulate(_bend(k), baseline=False)
    assert np.max(np.abs(open_loop.series["ego.d_m"])) > 1.0
    # A steady start alone does not keep the lane: the open-loop angle (0)
    # applies from the first cycle.
    drifting = aes.simulate(_bend(k).replace({"ego.start_cornering": True}), baseline=False)
    assert np.max(np.abs(drifting.series["ego.d_m"])) > 1.0
    sc = _bend(k).replace({"driver.mode": "lane_keeping", "ego.start_cornering": True})
    assert sc.driver["mode"] == "lane_keeping"
    r = aes.simulate(sc)
    for run in (r, r.baseline):
        d = run.series["ego.d_m"]
        assert np.max(np.abs(d)) < 0.05, np.max(np.abs(d))
        assert run.summary["max_road_departure_m"] == 0.0
    # It starts turning with the road: yaw rate v·κ at t = 0.
    assert r.series["ego.yaw_rate_radps"][0] == pytest.approx(14.0 * k, rel=1e-9)


def test_lane_keeping_refusals_name_the_field():
    with pytest.raises(aes.InputError) as e:
        _bend(0.01).replace({"driver.mode": "lane_keeping", "driver.steering_wheel_angle_rad": 0.2})
    assert e.value.field == "driver.steering_wheel_angle_rad"
    with pytest.raises(aes.InputError) as e:
        _bend(0.01).replace({"driver.mode": "lane_keeping", "driver.preview_time_s": 9.0})
    assert e.value.field == "driver.preview_time_s"
    with pytest.raises(aes.InputError) as e:
        _bend(0.01).replace({"driver.mode": "steer"})
    assert e.value.field == "driver.mode"

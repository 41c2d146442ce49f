"""Known worse-than-AEB and loss-of-control points of the operating envelope
that are still open (issue #12 item 4), and the one closed by the phantom
oncoming road users (issue #13, lanes with direction).

Each is a strict xfail: it fails the suite the day it starts to hold, so the
marker is removed with the fix. The scenarios are the ones found by the
envelope scans of session 5 (docs/paper-notes.md rows 30-31).
"""

from __future__ import annotations

import pytest

import aes
from family import ONCOMING_TOML, family_scenario

@pytest.mark.xfail(
    strict=True,
    reason="#12 item 4: near the friction limit (planned a_y 0.8·μg, reached 0.95·μg) the evasion of a pedestrian "
    "seen late at 90 km/h on μ 0.9 with noisy perception overshoots its outermost path (reach 4.19 of the 4.34 m the "
    "edge leaves) by 0.3 m and leaves the road by 0.31 m; the fishtail (3.4 m, side slip 0.81 rad) is gone since the "
    "yaw-rate guard (docs/paper-notes.md row 36)",
)
def test_an_evasion_near_the_friction_limit_stays_on_the_road() -> None:
    sc = family_scenario(
        90.0,
        "pedestrian",
        0.9,
        late=True,
        sensor_toml="position_noise_std_m = 0.2\nvelocity_noise_std_mps = 0.3\nlatency_s = 0.1\nseed = 1\n",
    )
    m = aes.simulate(sc).metrics()
    assert m["evasion_side"] is not None
    assert m["max_road_departure_m"] <= 0.1


def test_an_oncoming_car_beyond_the_sensor_range_does_not_make_the_aes_worse_than_aeb() -> None:
    # Was a strict xfail (#13 lanes with direction): the AES evaded into a
    # lane seen only to the 100 m sensor range, the oncoming car beyond it
    # broke the evasion off and the AES hit the stopped car at 21.8 m/s, the
    # AEB-only car at 16.5. On a two-way road the lane now holds a phantom
    # oncoming car at the coverage edge (docs/paper-notes.md row 32): the
    # AES does not evade into it and brakes.
    m = aes.simulate(
        family_scenario(90.0, "car", 0.5, late=True, extra_toml=ONCOMING_TOML, one_way=False)
    ).metrics()
    assert m["aeb_baseline_collision"]
    assert not m["collision"] or m["impact_speed_mps"] <= m["aeb_baseline_impact_speed_mps"] + 0.05

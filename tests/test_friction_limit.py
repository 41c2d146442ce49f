"""Evasions at the friction limit stay stable (the yaw-rate guard,
``crates/aes-core/src/control/yaw_guard.rs``; issue #12 item 4).

A pedestrian seen late at 80-100 km/h on μ 0.8-1.0, with clean and noisy
perception: the AES plans for 0.8·μg but tracking a late, sharp path with
noisy targets asks more, and the car reaches the friction limit. Before the
guard the linear control law kept asking for yaw moment (inner rear wheel
braked) while the car over-rotated, then for a counter-moment that started
the next swing: side slip up to 0.81 rad (a spin) and up to 3.4 m off the
road in 12 of 63 runs. The guard drops the moment that turns the car further
and adds a stabilising one on the outer front wheel while |r| > μg/u.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import aes
from family import family_scenario

NOISE = "position_noise_std_m = 0.2\nvelocity_noise_std_mps = 0.3\nlatency_s = 0.1\nseed = {seed}\n"
POINTS = list(itertools.product([80.0, 90.0, 100.0], [0.8, 0.9, 1.0], range(4)))


@pytest.mark.parametrize(("speed_kmh", "mu"), sorted({(s, m) for s, m, _ in POINTS}))
def test_evasions_near_the_friction_limit_do_not_spin(speed_kmh: float, mu: float) -> None:
    evasions = 0
    for seed in range(4):
        sensor = "" if seed == 0 else NOISE.format(seed=seed)
        result = aes.simulate(family_scenario(speed_kmh, "pedestrian", mu, late=True, sensor_toml=sensor))
        m = result.metrics()
        s = result.series
        u = np.maximum(s["ego.vx_mps"], 2.0)
        side_slip = np.abs(np.arctan2(s["ego.vy_mps"], u)).max()
        label = f"{speed_kmh} km/h, mu {mu}, seed {seed}"
        # Stable: the side slip of a car that follows its path, not of one that rotates.
        assert side_slip <= 0.1, f"{label}: side slip {side_slip:.3f} rad"
        # On the road within the tracking error at the limit (was up to 3.4 m).
        assert (m["max_road_departure_m"] or 0.0) <= 0.5, f"{label}: {m['max_road_departure_m']:.2f} m off the road"
        # Never worse than the AEB-only car of the same run.
        if m["collision"]:
            assert m["aeb_baseline_collision"], label
            assert m["impact_speed_mps"] <= m["aeb_baseline_impact_speed_mps"] + 0.05, label
        evasions += m["evasion_side"] is not None
    # Not vacuous: the clean run evades at every point.
    assert evasions >= 1

"""Braking while stabilising (docs/paper-notes.md, "Braking while stabilising").

When the active path becomes infeasible and no replan is found, the AES
stabilises the car along the road; if a collision is still predicted it
must brake as hard as the braking branch outside an evasion would (the
AEB-only car's braking), not at the gentler stabilisation deceleration.
"""

from __future__ import annotations

import numpy as np

import aes
from family import ONCOMING_TOML, family_scenario

G = 9.81


def test_a_broken_evasion_brakes_at_full_capability_while_a_collision_is_predicted() -> None:
    mu = 0.5
    # 90 km/h, a stopped car seen late in the ego lane; the lane to the left
    # of this one-way road carries a wrong-way driver still beyond the 100 m
    # sensor range when the AES evades into it: the path becomes infeasible
    # once it is seen. (On a two-way road the AES does not evade into that
    # lane at all: it assumes an unseen oncoming car, tests/test_envelope_open.py.)
    result = aes.simulate(family_scenario(90.0, "car", mu, late=True, extra_toml=ONCOMING_TOML))
    s = result.series
    stabilising = s["status.aes.stabilising"] > 0.5
    threat = np.isfinite(s["status.aes.ttc_s"])
    both = stabilising & threat
    # Not vacuous: the evasion broke off and a collision was predicted.
    assert result.metrics()["evasion_side"] == "left"
    assert both.sum() >= 5
    # The braking branch's request (the capability μ·g here), not the
    # stabilisation's 0.8 of the friction circle.
    assert np.all(s["status.aes.decel_request_mps2"][both] >= 0.99 * mu * G)

"""The tracking-error bound of evasive paths (docs/paper-notes.md,
"Tracking-error bound"; `path_check::tracking_error_bound_m`).

The collision checks of an evasive path leave the car room for
e = T² · (v_max / 20 m/s) · a_y,peak of lateral tracking error. The bound
is identified on the closed loop; these tests hold the closed loop to it:
every evasion of a family of late detections tracks its path within the
bound of the path the AES selected, and the AES ends no worse than the
AEB-only car in the same run.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import aes
from family import family_scenario

REFERENCE_SPEED_MPS = 20.0


def _bound_m(path: aes.Path, tracking_lag_s: float) -> float:
    """e = T²·(v_max/v_ref)·max|κ − κ_road|·v_max² from the breakpoints
    (restated here from the paper notes, independently of the core)."""
    bp = np.asarray(path.breakpoints)
    curvature = np.abs(bp[:, 1] - path.road_curvature_per_m).max()
    v_max = np.abs(bp[:, 2]).max()
    return tracking_lag_s**2 * (v_max / REFERENCE_SPEED_MPS) * curvature * v_max**2


POINTS = list(itertools.product([60.0, 70.0, 80.0, 90.0, 100.0, 120.0], ["car", "object"], [0.3, 0.5, 0.7, 0.9]))


def test_every_evasion_tracks_its_path_within_the_bound() -> None:
    lag = aes.Tuning.standard().tracking_lag_s
    assert lag > 0.0
    evasions = 0
    failures = []
    for speed_kmh, kind, mu in POINTS:
        result = aes.simulate(family_scenario(speed_kmh, kind, mu, late=True))
        m = result.metrics()
        if m["evasion_side"] is None:
            continue
        path = result.plans[0].selected_path
        assert path is not None
        evasions += 1
        bound = max(_bound_m(path, lag), aes.Tuning.standard().safety_margin_m)
        # Up to the pass of the target (or the end of the run after a hit):
        # the part of the manoeuvre the bound protects against the target.
        t = result.time_s
        passed = result.passed_time_s(0)
        until = passed if passed is not None else t[-1]
        error = np.abs(result.series["status.aes.lateral_error_m"][t <= until]).max()
        if not error <= bound:
            failures.append(f"{speed_kmh} km/h {kind} mu {mu}: |y_e| {error:.3f} m > {bound:.3f} m")
    # Not vacuous: most of the family evades.
    assert evasions >= 32, evasions
    assert not failures, failures


@pytest.mark.parametrize(
    ("speed_kmh", "kind", "mu", "side_swipes_without_bound"),
    [(70.0, "car", 0.7, False), (70.0, "object", 0.9, True), (80.0, "car", 0.9, True)],
)
def test_the_evasions_that_side_swiped_now_end_no_worse_than_aeb(
    speed_kmh: float, kind: str, mu: float, side_swipes_without_bound: bool
) -> None:
    # Without the bound (and before the yaw-rate guard) these hit at 17.0,
    # 17.3 and 19.7 m/s where the AEB-only car hit at 14.3, 14.2 and 16.8 m/s.
    m = aes.simulate(family_scenario(speed_kmh, kind, mu, late=True)).metrics()
    assert m["aeb_baseline_collision"]
    if m["collision"]:
        assert m["impact_speed_mps"] <= m["aeb_baseline_impact_speed_mps"] + 0.05
    off = aes.simulate(
        family_scenario(speed_kmh, kind, mu, late=True).replace({"tuning.tracking_lag_s": 0.0})
    ).metrics()
    if side_swipes_without_bound:
        # The bound is what makes the difference (the defect is still there without it).
        assert off["collision"] and off["impact_speed_mps"] > off["aeb_baseline_impact_speed_mps"] + 1.0
    else:
        # The yaw-rate guard (control/yaw_guard.rs) keeps this evasion on its
        # path even without the bound: it avoids.
        assert off["evasion_side"] is not None and not off["collision"]

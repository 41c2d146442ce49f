"""The run metrics computed in Rust (``SimulationRun.metrics``, read by
``SimulationResult.metrics``) agree with the per-figure helpers of
``SimulationResult`` on the series, for every catalog scenario."""

from __future__ import annotations

import math

import numpy as np
import pytest

import aes


def _same(a: object, b: object) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return a == b


@pytest.mark.parametrize("name", [n for n, _ in aes.scenarios()])
def test_rust_metrics_match_the_series_helpers(name: str) -> None:
    result = aes.simulate(name)
    m = result.metrics()
    k = result.activation_index()
    assert m["activated"] == (k is not None)
    assert _same(m["activation_time_s"], None if k is None else float(result.time_s[k]))
    closest = result.closest_target()
    if closest is None:
        assert m["closest_target"] is None and m["pass_side"] is None
    else:
        assert m["closest_target"] == result.scenario.targets[closest]["label"]
        assert m["pass_side"] == result.pass_side(closest)
        assert m["passed_time_s"] == result.passed_time_s(closest)
    for after in (1.0, 2.0, 3.0):
        expected = result.lateral_offset_after_s(after)
        expected = expected if expected is not None and math.isfinite(expected) else None
        assert m[f"lateral_offset_at_{after:.0f}s_m"] == expected
    assert m["regulation_end_time_s"] == result.regulation_end_time_s()
    assert m["ttc_infinite_from_s"] == (result.ttc_infinite_from_s() if k is not None else None)
    s = result.series
    state = s["status.aes.state"]
    reg = state == aes.SimulationRun.STATE_NAMES.index("in_regulation")
    if reg.any():
        assert _same(m["max_lateral_error_m"], float(np.nanmax(np.abs(s["status.aes.lateral_error_m"][reg]))))
    else:
        assert m["max_lateral_error_m"] is None
    assert m["replans"] == int(np.nansum(s["status.aes.replanned"]))
    assert m["aborted"] == any(p.kind == "abort" for p in result.plans)
    assert result.baseline is not None
    assert m["aeb_baseline_collision"] == result.baseline.summary["collision"]


def test_the_state_codes_are_the_core_words_in_order() -> None:
    assert aes.SimulationRun.STATE_NAMES == ("off", "standby", "monitoring", "warning", "in_regulation", "aborted")
    assert aes.simulation.STATE_NAMES[4] == "in_regulation"


def test_old_target_kind_words_read_as_the_canonical_ones() -> None:
    text = aes.load_scenario("lane-change-65-steering").toml
    assert 'kind = "static"' in text
    old = aes.Scenario.from_toml_str(text.replace('kind = "static"', 'kind = "object"'))
    assert [t["kind"] for t in old.targets] == [t["kind"] for t in aes.load_scenario("lane-change-65-steering").targets]
    assert old.targets[0]["kind"] == "static"
    with pytest.raises(aes.InputError, match="targets\\[0\\].kind"):
        aes.Scenario.from_toml_str(text.replace('kind = "static"', 'kind = "rock"'))

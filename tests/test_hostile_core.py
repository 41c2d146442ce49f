"""Issue 15, items 1-5: Ctrl-C during a run, the overflow edges of the box
queries, NaN from finite input, errors that name the right argument, and
invalid input that used to be accepted silently."""

from __future__ import annotations

import math
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import aes

ROOT = Path(__file__).resolve().parents[1]

# ------------------------------------------------------------------ item 1

# A 600 s run that plans every cycle (a lead car in the ego lane keeps the
# AES's threat gate open): tens of seconds, so an interrupt a few seconds in
# always lands mid-run. (A scene without threat, or the AEB-only car, runs
# 600 s in about a second: the interrupt could arrive after the run.)
LONG_LEAD_TOML = """name = "long-lead"
duration_s = 600.0
[road]
left_edge_m = 5.25
right_edge_m = -1.75
[ego]
speed_mps = 15.0
[[targets]]
label = "lead"
kind = "vehicle"
s_m = 30.0
d_m = 0.0
speed_mps = 15.0
"""

LONG_RUN = f"""
import sys, aes
scenario = aes.Scenario.from_toml_str({LONG_LEAD_TOML!r})
assert scenario.duration_s == 600.0
print("ready", flush=True)
try:
    run = aes.run_scenario(scenario, controller="aes")
except KeyboardInterrupt:
    print("interrupted", flush=True)
    sys.exit(0)
print("finished", len(run), flush=True)
"""


def _interrupt(argv: list[str], **kwargs) -> subprocess.CompletedProcess[str]:
    """Starts argv, waits for its "ready" line (or a fixed start-up delay),
    sends SIGINT shortly after, returns the finished process."""
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kwargs)
    assert proc.stdout is not None
    python_child = argv[1] == "-c"
    line = proc.stdout.readline() if python_child else ""
    assert not python_child or line.strip() == "ready", line
    time.sleep(0.5 if python_child else 2.0)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    return subprocess.CompletedProcess(argv, proc.returncode, line + out, err)


def test_ctrl_c_stops_a_long_run_with_keyboard_interrupt():
    done = _interrupt([sys.executable, "-c", LONG_RUN])
    assert "PanicException" not in done.stderr, done.stderr
    assert "interrupted" in done.stdout, (done.stdout, done.stderr)
    assert "finished" not in done.stdout


def test_ctrl_c_in_aes_simulate_exits_130(tmp_path):
    path = tmp_path / "long.toml"
    path.write_text(LONG_LEAD_TOML)
    script = Path(sys.executable).with_name("aes")
    if not script.exists():
        pytest.skip("the aes console script is not installed beside this interpreter")
    done = _interrupt([str(script), "simulate", str(path), "--no-plot"], cwd=tmp_path)
    assert done.returncode == 130, (done.returncode, done.stderr)
    assert "internal error" not in done.stderr and "PanicException" not in done.stderr, done.stderr


def test_no_panicking_path_in_the_binding():
    """The binding denies the panicking lints, loads NumPy's C API before
    anything converts an array, and calls no panicking API by hand."""
    src = ROOT / "crates" / "aes-py" / "src"
    lib = (src / "lib.rs").read_text()
    for lint in ("unwrap_used", "expect_used", "panic", "indexing_slicing", "unreachable"):
        assert f"clippy::{lint}" in lib
    body = lib[lib.index("fn _core(") :]
    assert body.index("numpy_api::load") < body.index("add_class"), "NumPy's API must be loaded first"
    forbidden = re.compile(r"\.unwrap\(\)|\.expect\(|panic!|unreachable!|todo!|unimplemented!|\.unwrap_unchecked")
    for file in sorted(src.rglob("*.rs")):
        code = file.read_text()
        code = code.split("#[cfg(test)]")[0]
        hits = [line for line in code.splitlines() if forbidden.search(line) and not line.strip().startswith("//")]
        assert not hits, (file.name, hits)


# ------------------------------------------------------------------ item 2


@pytest.mark.parametrize(
    ("a", "b", "column"),
    [
        ([[1e154, 0, 0, 1, 1]], [[-1e154, 0, 0, 1, 1]], "cx"),
        ([[0, 0, 0.3, 4e154, 2e154]], [[1e155, 3e154, 0, 1e154, 1e154]], "length"),
        ([[0, 1.5e6, 0, 1, 1]], [[0, 0, 0, 1, 1]], "cy"),
        ([[0, 0, 0, 1, 2e4]], [[0, 0, 0, 1, 1]], "width"),
        ([[0, 0, 1e7, 1, 1]], [[0, 0, 0, 1, 1]], "heading"),
    ],
)
def test_boxes_beyond_the_plausibility_bounds_are_refused_naming_the_column(a, b, column):
    for query in (aes.obb_intersects, aes.obb_distance):
        with pytest.raises(ValueError, match=rf"\({column}\)"):
            query(a, b)


def test_intersects_and_distance_agree_everywhere_within_the_bounds():
    rng = np.random.default_rng(15)
    n = 20000
    scale = rng.choice([1.0, 1e2, 1e4, 1e6], size=(n, 1))
    centre_a = rng.uniform(-1, 1, size=(n, 2)) * scale
    offset = rng.uniform(-1, 1, size=(n, 2)) * rng.choice([1.0, 10.0, 1e4], size=(n, 1))
    centre_b = np.clip(centre_a + offset, -1e6, 1e6)
    sizes = rng.choice([0.0, 0.5, 4.0, 1e3, 1e4], size=(n, 4)) * rng.uniform(0, 1, size=(n, 4))
    heading = rng.uniform(-1e6, 1e6, size=(n, 2))
    a = np.column_stack([centre_a, heading[:, 0], sizes[:, :2]])
    b = np.column_stack([centre_b, heading[:, 1], sizes[:, 2:]])
    # The extreme corners of the bounds, too.
    a[:4] = [[1e6, 1e6, 0, 1e4, 1e4], [-1e6, -1e6, 1e6, 1e4, 1e4], [1e6, -1e6, -1e6, 0, 0], [0, 0, 0, 1e4, 1e4]]
    b[:4] = [[-1e6, -1e6, 0, 1e4, 1e4], [-1e6, -1e6 + 1e4, 0, 1e4, 1e4], [-1e6, 1e6, 0.5, 1e4, 0], [1e6, 1e6, 1, 1e4, 1e4]]
    hits = aes.obb_intersects(a, b)
    dist = aes.obb_distance(a, b)
    assert np.isfinite(dist).all()
    assert ((dist == 0.0) == hits).all()
    assert hits.any() and not hits.all()
    # Distance is bounded by the centre distance (both are inside their box).
    centre = np.hypot(*(a[:, :2] - b[:, :2]).T)
    assert (dist <= centre + 1e-6).all()


# ------------------------------------------------------------------ item 3


def test_sample_at_a_huge_time_is_refused_not_nan(vehicle, tuning):
    path = aes.plan_paths(vehicle, tuning, speed_mps=20.0, left_limit_m=3.5, right_limit_m=-1.5)[0]
    with pytest.raises(ValueError, match="^time_s"):
        path.sample_at(1e308)
    far = path.sample_at(1e4)
    assert math.isfinite(float(far.x[0])) and math.isfinite(float(far.s[0]))


def test_pose_at_of_an_implausible_target_is_refused_naming_the_field():
    fast = aes.Target(x_m=10, y_m=0, heading_rad=0, speed_mps=1e308, length_m=1, width_m=1)
    with pytest.raises(ValueError, match="^speed_mps"):
        fast.pose_at(3.0)
    normal = fast.replace(speed_mps=10.0)
    with pytest.raises(ValueError, match="^time_s"):
        normal.pose_at(1e308)
    assert normal.pose_at(3.0) == pytest.approx((40.0, 0.0, 0.0))


def test_evaluate_paths_ignores_implausible_targets_as_aes_step_does(vehicle, tuning):
    paths = aes.plan_paths(vehicle, tuning, speed_mps=20.0, left_limit_m=5.25, right_limit_m=-1.75)
    drivable = aes.DrivableSpace(left_limit_m=5.25, right_limit_m=-1.75, length_m=120.0)
    beside = aes.Target(x_m=-50, y_m=30, heading_rad=0, speed_mps=1e308, length_m=1, width_m=1)
    with_it = aes.evaluate_paths(vehicle, tuning, paths, [beside], drivable)
    without = aes.evaluate_paths(vehicle, tuning, paths, [], drivable)
    assert [e.reason for e in with_it] == [e.reason for e in without]
    assert "collision" not in [e.reason for e in with_it]


# ------------------------------------------------------------------ item 4


def test_drivable_capacity_error_names_the_limits_the_strip_width_and_the_capacity():
    with pytest.raises(ValueError) as info:
        aes.DrivableSpace(left_limit_m=20, right_limit_m=-20)
    message = str(info.value)
    assert message.startswith("strip_width_m")
    for word in ("left_limit_m", "right_limit_m", "64", "0.625"):
        assert word in message, message


@pytest.mark.parametrize(("threads", "error"), [(-1, ValueError), (0, ValueError), (1.5, TypeError), (True, TypeError), ("2", TypeError)])
def test_a_bad_threads_argument_names_threads(threads, error):
    boxes = [[0, 0, 0, 1, 1]]
    for query in (aes.obb_intersects, aes.obb_distance):
        with pytest.raises(error, match="^threads"):
            query(boxes, boxes, threads=threads)
    assert aes.obb_intersects(boxes, boxes, threads=None).tolist() == [True]
    assert aes.obb_intersects(boxes, boxes, threads=np.int64(2)).tolist() == [True]


def test_feedforward_bounds_speed_and_names_it(vehicle):
    with pytest.raises(ValueError, match="^speed_mps"):
        aes.feedforward(vehicle, speed_mps=1e154, curvature_per_m=0.01, mode="steering")
    with pytest.raises(ValueError, match="^speed_mps"):
        aes.feedforward(vehicle, speed_mps=101.0, curvature_per_m=0.01, mode="steering")
    delta, _ = aes.feedforward(vehicle, speed_mps=100.0, curvature_per_m=0.01, mode="steering")
    assert math.isfinite(delta)


@pytest.mark.parametrize("poles", [[-1e308, -5], [-4, -101], [-4, -0.001], [-4, 1.0]])
def test_lateral_gains_poles_are_bounded_to_tunings_range(vehicle, poles):
    with pytest.raises(ValueError, match="^poles"):
        aes.lateral_gains(vehicle, speed_mps=20.0, poles=poles, mode="steering")
    k = aes.lateral_gains(vehicle, speed_mps=20.0, poles=[-100, -0.01], mode="steering")
    assert np.isfinite(k).all()


# ------------------------------------------------------------------ item 5


@pytest.mark.parametrize(
    "bad",
    [
        np.array([[0, 0, 0, 1, 1]], dtype=complex),
        np.array([["0", "0", "0", "1", "1"]]),
        [["0", "0", "0", "1", "1"]],
        np.ma.masked_array([[0.0, 0, 0, 1, 1]], mask=[[1, 0, 0, 0, 0]]),
        np.array([[False, False, False, True, True]]),
    ],
)
def test_non_real_box_arrays_are_refused(bad):
    good = [[0, 0, 0, 1, 1]]
    with pytest.raises(TypeError, match="^boxes_a"):
        aes.obb_intersects(bad, good)
    with pytest.raises(TypeError, match="^boxes_b"):
        aes.obb_distance(good, bad)


def test_non_real_breakpoints_are_refused(vehicle, tuning):
    path = aes.plan_paths(vehicle, tuning, speed_mps=20.0, left_limit_m=3.5, right_limit_m=-1.5)[0]
    bp = np.asarray(path.breakpoints)
    with pytest.raises(TypeError, match="^breakpoints"):
        aes.Path.from_breakpoints(breakpoints=bp.astype(complex), side=path.side)


@pytest.mark.parametrize("bad", [np.bool_(True), np.complex128(2.0)])
def test_numpy_bool_and_complex_scalars_are_refused_for_reals(bad):
    fields = dict(x_m=10.0, y_m=0.0, heading_rad=0.0, speed_mps=1.0, length_m=1.0, width_m=1.0)
    with pytest.raises(TypeError, match="^length_m"):
        aes.Target(**{**fields, "length_m": bad})
    assert aes.Target(**{**fields, "length_m": np.float32(2.0)}).length_m == 2.0
    assert aes.Target(**{**fields, "length_m": np.int64(2)}).length_m == 2.0


def test_a_range_error_prints_numbers_sensibly():
    base = aes.Scenario.from_catalog("vru-no-threat").toml
    text = re.sub(r"(?m)^duration_s\s*=.*$", "duration_s = 1e308", base)
    with pytest.raises(ValueError) as info:
        aes.Scenario.from_toml_str(text)
    message = str(info.value)
    assert "1e308" in message and not re.search(r"\d{20}", message), message


def test_scenario_pairs_with_more_than_two_numbers_are_refused():
    base = aes.Scenario.from_catalog("vru-no-threat").toml
    assert "waypoints = [[60.0, -2.2]]" in base
    with pytest.raises(ValueError, match="waypoints"):
        aes.Scenario.from_toml_str(base.replace("waypoints = [[60.0, -2.2]]", "waypoints = [[60.0, -2.2, 5.0]]"))
    driver = "\n[driver]\nsteering_wheel_profile = [[1.0, 0.0], [2.0, 0.1, 7.0]]\n"
    with pytest.raises(ValueError, match="steering_wheel_profile"):
        aes.Scenario.from_toml_str(base + driver)
    ok = aes.Scenario.from_toml_str(base + driver.replace(", 7.0", ""))
    assert ok.to_dict()["driver"]["steering_wheel_profile"] == [[1.0, 0.0], [2.0, 0.1]]


# The two item-5 leftovers: the per-wheel brake force has a plausibility
# bound, and the body may not be narrower than the track. The core's
# `Vehicle::validate` refuses both, so keywords, `replace`, vehicle TOML files
# and scenario files all do.


@pytest.mark.parametrize("force", [1e300, 1.7976931348623157e308, 1.0001e7, 0.5])
def test_an_implausible_brake_force_is_refused_naming_the_field(vehicle, tmp_path, force):
    with pytest.raises(ValueError, match=r"^max_brake_force_per_wheel_n: must be in \[1, 1e7\] N") as info:
        vehicle.replace(max_brake_force_per_wheel_n=force)
    assert info.value.field == "max_brake_force_per_wheel_n"
    with pytest.raises(ValueError, match="max_brake_force_per_wheel_n"):
        aes.Vehicle(**{**vehicle.to_dict(), "max_brake_force_per_wheel_n": force})
    file = tmp_path / "vehicle.toml"
    file.write_text("".join(f"{k} = {v!r}\n" for k, v in {**vehicle.to_dict(), "max_brake_force_per_wheel_n": force}.items()))
    with pytest.raises(ValueError, match="max_brake_force_per_wheel_n") as info:
        aes.Vehicle.from_toml(file)
    assert info.value.field == "max_brake_force_per_wheel_n"
    assert vehicle.replace(max_brake_force_per_wheel_n=1e7).max_brake_force_per_wheel_n == 1e7


def test_a_body_narrower_than_its_track_is_refused_naming_both_fields(vehicle, tmp_path):
    with pytest.raises(ValueError, match=r"^width_m: must be >= track_width_m") as info:
        vehicle.replace(width_m=1.0)
    assert info.value.field == "width_m"
    with pytest.raises(ValueError, match=r"^width_m: .*track_width_m"):
        vehicle.replace(track_width_m=2.0)
    assert vehicle.replace(width_m=vehicle.track_width_m).width_m == vehicle.track_width_m
    file = tmp_path / "vehicle.toml"
    file.write_text("".join(f"{k} = {v!r}\n" for k, v in {**vehicle.to_dict(), "width_m": 1.2}.items()))
    with pytest.raises(ValueError, match=r"width_m: .*track_width_m"):
        aes.Vehicle.from_toml(file)


@pytest.mark.parametrize(
    ("override", "field"),
    [("max_brake_force_per_wheel_n = 1e300", "max_brake_force_per_wheel_n"), ("width_m = 1.0", "width_m")],
)
def test_scenario_files_share_the_vehicle_bounds(override, field):
    base = aes.Scenario.from_catalog("vru-no-threat").toml
    assert "[ego]\nspeed_mps = 20.0\n" in base
    text = base.replace("[ego]\n", f'[ego]\nvehicle = {{ preset = "passenger_car", {override} }}\n', 1)
    assert aes.Scenario.from_toml_str(text.replace(override, "width_m = 1.9")).vehicle.width_m == 1.9
    with pytest.raises(ValueError, match=rf"ego\.vehicle.*{field}"):
        aes.Scenario.from_toml_str(text)


@pytest.mark.parametrize(("field", "value"), [("length_m", 1e300), ("length_m", 1e6), ("front_overhang_m", 1e300), ("front_overhang_m", 25.0)])
def test_an_implausible_body_length_or_overhang_is_refused_naming_the_field(vehicle, field, value):
    # A 1e6 m car used to be accepted, and then no path fitted, without a word.
    with pytest.raises(ValueError, match=rf"^{field}: must be in") as info:
        vehicle.replace(**{field: value})
    assert info.value.field == field

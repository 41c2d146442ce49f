"""Safety properties of ``aes.Aes.step`` from Python, by Hypothesis.

A closed loop (kinematic plant with a lagged, rate-limited steering
actuator; a pedestrian ahead) is driven for a few hundred cycles while
Hypothesis pokes hostile values into random cycles: NaN, ±inf, ±0,
±max, subnormals, huge ints, negative values in every ego field, the time,
the heading to the road, the driver's angle and mu; repeated, backward and
jumping times; fault and override episodes; extreme and malformed targets;
arguments of the wrong type. Every call must either return or raise
``ValueError``/``TypeError`` (a Rust panic surfaces as pyo3's
``PanicException``, a ``BaseException`` the test does not catch), and every
returned output must satisfy the physical limits and the safety policy:

- finite commands; TTC/TTE +inf or finite ≥ 0;
- brake forces ≥ 0, within ``aes.wheel_force_limits`` (μ·F_z, actuator cap)
  and realising the reported yaw moment (t_w/2)(F_fl − F_fr + F_rl − F_rr);
- AES steering within ±``max_road_wheel_angle_rad`` and within
  rate·max(τ, Δt) of the measured angle; otherwise the driver's valid
  angle (0 for an invalid one);
- nothing commanded outside regulation; no regulation with an invalid
  input, a driver override, the function off, a fatal fault or the mode's
  actuator faulty; a faulty actuator is never used.

``tests/test_robustness.py`` covers refusals of every binding; this file
adds the closed loop, the limits and the fault policy."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import aes

DT = 0.01
TAU_S = 0.1  # steering actuator lag the controller compensates (control::controller)
VEHICLE = aes.Vehicle.passenger_car()
# The paper's policy: the loop tests the evasion (the default would brake
# for the standing pedestrian instead).
TUNING = aes.Tuning(intervention_policy="paper")
EGO_FIELDS = ["x_m", "y_m", "heading_rad", "speed_mps", "yaw_rate_radps", "accel_x_mps2", "accel_y_mps2", "lateral_velocity_mps"]
FLAGS = ["perception_ok", "brake_fault", "steering_fault", "driver_override", "enable", "fatal_fault", "reset"]
HOSTILE = [math.nan, math.inf, -math.inf, 0.0, -0.0, 1.7976931348623157e308, -1.7976931348623157e308, 5e-324, -5e-324, 2.2250738585072014e-308, 1e300, -1e300, 1e15, -1.0]
SLOW = settings(max_examples=25, deadline=None, derandomize=True, database=None)
FAST = settings(max_examples=200, deadline=None, derandomize=True, database=None)

hostile = st.one_of(st.sampled_from(HOSTILE), st.floats(allow_nan=True, allow_infinity=True), st.integers(-(10**400), 10**400))


def as_float(x) -> float:
    try:
        return float(x)
    except OverflowError:
        return math.inf if x > 0 else -math.inf


class Loop:
    """Ego at 20 m/s (12 m/s in the braking mode), a pedestrian 45 m ahead."""

    def __init__(self, mode: str, **config) -> None:
        self.mode = mode
        self.system = aes.Aes(VEHICLE, TUNING, mode=mode, **config)
        self.x = self.y = self.psi = self.r = self.ax = 0.0
        self.v = 12.0 if mode == "braking" else 20.0
        self.delta = 0.0
        self.t = 0.0
        self.walker = (45.0, 0.0)
        self.previous_state = "off"
        self.outputs: list[aes.StepOutput] = []

    def nominal(self) -> dict:
        c, s = math.cos(self.psi), math.sin(self.psi)
        dx, dy = self.walker[0] - self.x, self.walker[1] - self.y
        target = aes.Target(x_m=c * dx + s * dy, y_m=-s * dx + c * dy, heading_rad=0.0, speed_mps=0.0, length_m=0.5, width_m=0.5)
        return {
            "time_s": self.t,
            "ego": aes.EgoState(
                x_m=self.x,
                y_m=self.y,
                heading_rad=self.psi,
                speed_mps=self.v,
                yaw_rate_radps=self.r,
                accel_x_mps2=self.ax,
                accel_y_mps2=self.v * self.r,
            ),
            "targets": [target],
            "drivable": aes.DrivableSpace(left_limit_m=5.25 - self.y, right_limit_m=-1.75 - self.y, heading_to_road_rad=self.psi),
            "driver_steering_angle_rad": self.delta,
        }

    def step(self, kwargs: dict) -> aes.StepOutput:
        out = self.system.step(**kwargs)
        check(out, kwargs, self.mode, self.previous_state)
        self.previous_state = out.state
        self.outputs.append(out)
        self.advance(out)
        return out

    def advance(self, out: aes.StepOutput) -> None:
        steers = out.state == "in_regulation" and out.active_mode in ("steering", "combined")
        target = out.steering_angle_rad if steers else 0.0
        rate = max(-VEHICLE.max_road_wheel_rate_radps, min(VEHICLE.max_road_wheel_rate_radps, (target - self.delta) / TAU_S))
        self.delta += rate * DT
        u = max(self.v, 0.1)
        rho = self.delta / (VEHICLE.wheelbase_m + VEHICLE.understeer_gradient_rad_per_mps2 * u * u) + out.yaw_moment_nm * 2e-6
        self.r += (u * rho - self.r) * DT / 0.15
        self.ax = -float(np.sum(out.brake_forces_n)) / VEHICLE.mass_kg
        self.psi += self.r * DT
        self.x += self.v * math.cos(self.psi) * DT
        self.y += self.v * math.sin(self.psi) * DT
        self.v = max(0.0, self.v + self.ax * DT)
        self.t += DT


def valid_float(x) -> bool:
    return isinstance(x, float) and math.isfinite(x)


def check(out: aes.StepOutput, kw: dict, mode: str, previous_state: str) -> None:
    regulating = out.state == "in_regulation"
    for name in ("steering_angle_rad", "yaw_moment_nm", "lateral_error_m", "heading_error_rad"):
        assert math.isfinite(getattr(out, name)), name
    for name in ("ttc_s", "tte_s"):
        x = getattr(out, name)
        assert not math.isnan(x) and x >= 0.0, (name, x)
    forces = np.asarray(out.brake_forces_n, dtype=float)
    assert forces.shape == (4,) and np.all(np.isfinite(forces)) and np.all(forces >= 0.0)
    fl, fr, rl, rr = forces
    moment = 0.5 * VEHICLE.track_width_m * (fl - fr + rl - rr)
    assert out.yaw_moment_nm == pytest.approx(moment, rel=1e-9, abs=1e-9)
    ego = kw["ego"]
    mu = kw.get("mu", 1.0)
    if np.any(forces > 0.0):
        limits = aes.wheel_force_limits(VEHICLE, mu=mu, accel_x_mps2=ego.accel_x_mps2, accel_y_mps2=ego.accel_y_mps2)
        if not regulating and out.intervention == "braking":
            # The braking branch: equal forces left and right, each axle
            # within the sum of its wheels' limits (in a bend the inner
            # wheel may be asked more than its own; the ABS holds it).
            axles = np.array([fl + fr, rl + rr])
            axle_limits = np.array([limits[0] + limits[1], limits[2] + limits[3]])
            assert np.all(axles <= axle_limits * (1 + 1e-12) + 1e-9), (forces, limits)
        else:
            assert np.all(forces <= limits * (1 + 1e-12) + 1e-9), (forces, limits)
    measured = kw.get("driver_steering_angle_rad", 0.0)
    if regulating and out.active_mode in ("steering", "combined"):
        max_angle = VEHICLE.max_road_wheel_angle_rad
        assert abs(out.steering_angle_rad) <= max_angle + 1e-12
        if abs(measured) <= max_angle:
            window = VEHICLE.max_road_wheel_rate_radps * max(TAU_S, DT)
            assert abs(out.steering_angle_rad - measured) <= window + 1e-9
    else:
        expected = measured if math.isfinite(measured) and abs(measured) <= 1.5 else 0.0
        assert out.steering_angle_rad == expected, (out.state, out.steering_angle_rad, measured)
    if not regulating:
        # Outside regulation the brakes act only as the emergency policy's
        # braking branch: a deceleration request, symmetric forces, never
        # against the driver's brake override or with a faulty brake.
        if out.intervention == "braking":
            assert out.deceleration_request_mps2 > 0.0 and fl == fr and rl == rr
            assert not kw.get("brake_fault", False) and not kw.get("driver_brake_override", False)
        else:
            assert np.all(forces == 0.0)
        assert out.yaw_moment_nm == 0.0
        assert out.active_mode is None and out.manoeuvre_time_s is None
        assert not out.started and not out.replanned
    else:
        assert out.input_issue is None
        assert not kw.get("driver_override", False)
        assert kw.get("enable", True) and not kw.get("fatal_fault", False)
        steer_ok, brake_ok = not kw.get("steering_fault", False), not kw.get("brake_fault", False)
        assert {"steering": steer_ok, "braking": brake_ok, "combined": steer_ok or brake_ok}[mode]
        if previous_state != "in_regulation":
            assert previous_state in ("monitoring", "warning")
            assert out.trigger in ("regulation", "too_late")
    if kw.get("brake_fault", False):
        assert np.all(forces == 0.0) and out.active_mode not in ("braking", "combined")
    if kw.get("steering_fault", False):
        assert out.active_mode not in ("steering", "combined")
    if out.paths_planned > 0:
        assert previous_state in ("monitoring", "warning", "in_regulation")
        assert out.input_issue is None and kw.get("perception_ok", True)


poke = st.one_of(
    st.tuples(st.just("ego"), st.sampled_from(EGO_FIELDS), hostile),
    st.tuples(st.just("arg"), st.sampled_from(["time_s", "driver_steering_angle_rad", "mu"]), hostile),
    st.tuples(st.just("heading_to_road"), st.just(""), hostile),
    st.tuples(st.just("time"), st.sampled_from(["repeat", "back", "jump", "reset_clock"]), st.floats(0.0, 3.0)),
    st.tuples(st.just("flag"), st.sampled_from(FLAGS), st.integers(1, 60)),
    st.tuples(st.just("target"), st.sampled_from(["speed_mps", "length_m", "width_m", "yaw_rate_radps", "accel_mps2", "heading_rad"]), st.sampled_from([0.0, 5e-324, 99.9, 100.0, 1e6, 1e300, 1.7976931348623157e308])),
    st.tuples(st.just("dropout"), st.just(""), st.just(0)),
)


def apply(kw: dict, p, previous_time: float, episodes: dict) -> dict:
    kind, name, value = p
    if kind == "ego":
        kw["ego"] = kw["ego"].replace(**{name: as_float(value)})
    elif kind == "arg":
        kw[name] = as_float(value)
    elif kind == "heading_to_road":
        d = kw["drivable"]
        kw["drivable"] = aes.DrivableSpace(left_limit_m=d.left_limit_m, right_limit_m=d.right_limit_m, heading_to_road_rad=as_float(value))
    elif kind == "time":
        kw["time_s"] = {
            "repeat": previous_time,
            "back": kw["time_s"] - 0.01 * (1 + value),
            "jump": kw["time_s"] + 0.1 + value,
            "reset_clock": kw["time_s"] - 100.0 * (1 + value),
        }[name]
    elif kind == "flag":
        episodes[name] = value
    elif kind == "target":
        extra = aes.Target(x_m=20.0, y_m=0.5, heading_rad=1.0, speed_mps=1.0, length_m=0.5, width_m=0.5).replace(**{name: value})
        kw["targets"] = [*kw["targets"], extra]
    elif kind == "dropout":
        kw["targets"] = []
    return kw


def apply_flags(kw: dict, episodes: dict) -> None:
    for name, left in list(episodes.items()):
        if left <= 0:
            continue
        episodes[name] = left - 1
        if name in ("perception_ok", "enable"):
            kw[name] = False
        else:
            kw[name] = True


@SLOW
@given(
    mode=st.sampled_from(["steering", "braking", "combined"]),
    pokes=st.lists(st.tuples(st.integers(0, 299), poke), max_size=10),
)
def test_a_poked_closed_loop_keeps_every_limit_and_the_fault_policy(mode, pokes):
    loop = Loop(mode)
    episodes: dict[str, int] = {}
    previous_time = 0.0
    for k in range(300):
        kw = loop.nominal()
        for at, p in pokes:
            if at == k:
                kw = apply(kw, p, previous_time, episodes)
        apply_flags(kw, episodes)
        previous_time = kw["time_s"]
        loop.step(kw)


def test_the_unpoked_loop_evades_in_every_mode():
    # The property above is meaningful only if the loop regulates.
    for mode in ("steering", "braking", "combined"):
        loop = Loop(mode)
        for _ in range(300):
            loop.step(loop.nominal())
        states = [o.state for o in loop.outputs]
        assert "warning" in states and "in_regulation" in states, mode


def regulating_loop(mode: str = "combined", extra: int = 5, **config) -> Loop:
    loop = Loop(mode, **config)
    for _ in range(400):
        if loop.step(loop.nominal()).state == "in_regulation":
            break
    for _ in range(extra):
        assert loop.step(loop.nominal()).state == "in_regulation"
    return loop


def test_a_repeated_timestamp_is_bridged_like_a_perception_loss_then_aborts():
    loop = regulating_loop()
    frozen = loop.t - DT
    reasons = []
    for _ in range(31):
        kw = loop.nominal()
        kw["time_s"] = frozen
        reasons.append(loop.step(kw).reason)
    assert reasons[:30] == ["perception_lost_continuing"] * 30
    assert reasons[30] == "perception_failure" and loop.outputs[-1].state == "aborted"


def test_a_shorter_perception_loss_tolerance_aborts_sooner():
    # perception_loss_tolerance_s = 0.1 s: 10 cycles bridged instead of 30.
    loop = regulating_loop(state_machine=aes.StateMachineTiming(perception_loss_tolerance_s=0.1))
    reasons = []
    for _ in range(11):
        kw = loop.nominal()
        kw["perception_ok"] = False
        reasons.append(loop.step(kw).reason)
    assert reasons == ["perception_lost_continuing"] * 10 + ["perception_failure"]


def aborted_cycles(**config) -> int:
    """Cycles shown as aborted after a perception failure aborts a manoeuvre."""
    loop = regulating_loop(state_machine={"perception_loss_tolerance_s": 0.0, **config})
    kw = loop.nominal()
    kw["perception_ok"] = False
    assert loop.step(kw).reason == "perception_failure"
    count = 1
    while loop.step(loop.nominal()).state == "aborted":
        count += 1
        assert count < 1000
    return count


def test_the_abort_hold_sets_how_long_aborted_is_shown():
    assert aborted_cycles() == 100  # the standard 1 s at 100 Hz
    assert aborted_cycles(abort_hold_s=0.25) == 25
    assert aborted_cycles(abort_hold_s=0.0) == 1  # at least one cycle is shown


def test_a_wider_time_gap_policy_accepts_a_gap_the_standard_one_calls_a_jump():
    for cycles, issue, state in [(None, "jump", "aborted"), (60, None, "in_regulation")]:
        policy = None if cycles is None else aes.TimeGapPolicy(max_time_gap_cycles=cycles)
        loop = regulating_loop(time_gap=policy)
        kw = loop.nominal()
        kw["time_s"] += 0.5  # 50 cycles ahead
        out = loop.step(kw)
        assert (out.time_issue, out.state) == (issue, state), cycles


def test_without_threat_gating_the_aes_plans_in_cycles_without_a_threat():
    planned = {}
    for gating in (True, False):
        loop = Loop("combined", threat_gating=gating)
        assert loop.system.threat_gating is gating
        loop.walker = (40.0, 8.0)  # standing beside the road: no threat
        total = 0
        for _ in range(50):
            out = loop.step(loop.nominal())
            assert out.intervention == "none" and out.state in ("standby", "monitoring")
            total += out.paths_planned
        planned[gating] = total
    assert planned[True] == 0 and planned[False] > 0, planned


def test_a_time_jump_aborts_the_manoeuvre_as_a_malfunction():
    loop = regulating_loop()
    kw = loop.nominal()
    kw["time_s"] += 0.5
    out = loop.step(kw)
    assert (out.state, out.reason) == ("aborted", "malfunction")
    # Followed by braking (issue #12): symmetric, no yaw moment.
    assert out.intervention == "braking" and out.yaw_moment_nm == 0.0


def test_losing_the_brakes_mid_manoeuvre_replans_for_steering_only():
    loop = regulating_loop(extra=10)
    kw = loop.nominal()
    kw["brake_fault"] = True
    out = loop.step(kw)
    assert out.active_path_invalid and out.replanned and out.reason == "replanned"
    assert out.active_mode == "steering"
    for _ in range(400):
        kw = loop.nominal()
        kw["brake_fault"] = True
        out = loop.step(kw)
        if out.state != "in_regulation":
            break
    assert out.reason == "manoeuvre_complete"


def test_implausible_targets_are_dropped_and_counted():
    loop = Loop("combined")
    for _ in range(3):
        loop.step(loop.nominal())
    for name, value in [("speed_mps", 1e300), ("length_m", 1e6), ("yaw_rate_radps", 11.0), ("heading_rad", 1e300)]:
        kw = loop.nominal()
        kw["targets"] = [*kw["targets"], kw["targets"][0].replace(x_m=30.0, **{name: value})]
        out = loop.step(kw)
        assert out.dropped_targets == 1 and out.targets_in_range == 1, name


WRONG = [None, "1.0", b"x", [1.0], (1.0,), {}, object(), np.array([1.0, 2.0]), 10**400, complex(1, 1)]


@FAST
@given(
    arg=st.sampled_from(["time_s", "ego", "targets", "drivable", "driver_steering_angle_rad", "mu", *FLAGS]),
    value=st.one_of(st.sampled_from(WRONG), hostile, st.booleans(), st.text(max_size=3), st.lists(st.floats(), max_size=3)),
)
def test_malformed_arguments_only_raise_value_or_type_errors(arg, value):
    loop = Loop("combined")
    kw = loop.nominal()
    kw[arg] = value
    try:
        out = loop.system.step(**kw)
    except (ValueError, TypeError):
        return
    # Accepted (e.g. a bool for a flag, an odd float for a value the core
    # validates): a finite, passive output.
    for name in ("steering_angle_rad", "yaw_moment_nm", "lateral_error_m", "heading_error_rad"):
        assert math.isfinite(getattr(out, name)), name
    if out.intervention != "braking":
        assert np.all(np.asarray(out.brake_forces_n) == 0.0)
    assert out.state != "in_regulation"


@FAST
@given(targets=st.lists(st.one_of(st.none(), st.integers(), st.floats(), st.text(max_size=2), st.just(aes.Target(x_m=10.0, y_m=0.0, heading_rad=0.0, speed_mps=0.0, length_m=0.5, width_m=0.5))), max_size=20))
def test_malformed_target_lists_only_raise_value_or_type_errors(targets):
    loop = Loop("combined")
    kw = loop.nominal()
    kw["targets"] = targets
    try:
        loop.system.step(**kw)
    except (ValueError, TypeError):
        pass
    # A target list longer than the capacity is refused by name.
    if len(targets) > aes.Target.MAX_TARGETS and all(isinstance(t, aes.Target) for t in targets):
        with pytest.raises(ValueError, match="targets"):
            loop.system.step(**kw)


@FAST
@given(moment=hostile, mu=hostile, ax=hostile, ay=hostile)
def test_brake_allocation_from_python_stays_within_its_limits(moment, mu, ax, ay):
    args = {"mu": as_float(mu), "accel_x_mps2": as_float(ax), "accel_y_mps2": as_float(ay)}
    for kwargs in (args, {"mu": 0.9, "accel_x_mps2": -3.0, "accel_y_mps2": 2.0}):
        try:
            forces = aes.allocate_brakes(VEHICLE, TUNING, as_float(moment), **kwargs)
            limits = aes.wheel_force_limits(VEHICLE, **kwargs)
        except (ValueError, TypeError):
            continue
        assert np.all(np.isfinite(forces)) and np.all(forces >= 0.0)
        assert np.all(forces <= limits * (1 + 1e-12))
        assert np.all(limits <= VEHICLE.max_brake_force_per_wheel_n)
        fl, fr, rl, rr = (float(f) for f in forces)
        realised = 0.5 * VEHICLE.track_width_m * (fl - fr + rl - rr)
        m = as_float(moment)
        # Never a moment in the wrong direction, never more than asked.
        assert realised == 0.0 or math.copysign(1.0, realised) == math.copysign(1.0, m)
        assert abs(realised) <= abs(m) * (1 + 1e-12)

"""aes.trigger_decision (paper §IV-E) and the real-time step aes.Aes.step
(§IV-A…G) in closed loop with a simple kinematic plant written here (a port
of crates/aes-core/tests/aes_step.rs): a pedestrian that appears late is
evaded (monitoring → warning → in_regulation → monitoring), a target moving
into the active path forces a replan, faults and the driver block
regulation, reset() returns to the initial memory (bit-identical replay),
bad per-cycle values are reported in input_issue and never raise, wrong
types raise TypeError."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pytest

import aes

DT = 0.01


# --- trigger_decision -------------------------------------------------------


@pytest.mark.parametrize("tte", [0.0, 0.6, 1.3, 2.5])
@pytest.mark.parametrize(("margin", "warning"), [(0.1, 0.6), (0.0, 0.6), (0.25, 0.0)])
def test_trigger_windows_and_their_inclusive_boundaries(tte, margin, warning):
    """TTC < TTE: too late; TTE ≤ TTC ≤ TTE + m: regulation (eq.
    TimeToEvade); TTE + m < TTC ≤ TTE + m + w: warning (eq. Warningtrigger);
    beyond, or TTC = inf, or NaN: none."""
    tuning = aes.Tuning(trigger_margin_s=margin, warning_time_s=warning)
    reg_end = tte + margin
    warn_end = reg_end + warning
    up, down = (lambda x: np.nextafter(x, math.inf)), (lambda x: np.nextafter(x, -math.inf))
    cases = [
        (down(tte), "too_late"),
        (tte - 1.0, "too_late"),
        (tte, "regulation"),
        (reg_end, "regulation"),
        (up(reg_end), "warning" if warning > 0 else "none"),
        (warn_end, "warning" if warning > 0 else "regulation"),
        (up(warn_end), "none"),
        (warn_end + 10.0, "none"),
        (math.inf, "none"),
        (math.nan, "none"),
    ]
    if margin > 0:
        cases.append((tte + 0.5 * margin, "regulation"))
    for ttc, want in cases:
        assert aes.trigger_decision(ttc_s=float(ttc), tte_s=tte, tuning=tuning) == want, (ttc, tte)
    assert aes.trigger_decision(ttc_s=1.0, tte_s=math.nan, tuning=tuning) == "none"


def test_no_feasible_path_makes_every_finite_ttc_too_late(tuning):
    for ttc in (0.0, 0.5, 5.0, 1e6):
        assert aes.trigger_decision(ttc_s=ttc, tte_s=math.inf, tuning=tuning) == "too_late"
    assert aes.trigger_decision(ttc_s=math.inf, tte_s=math.inf, tuning=tuning) == "none"
    with pytest.raises(TypeError, match="ttc_s"):
        aes.trigger_decision(ttc_s="1", tte_s=1.0, tuning=tuning)
    with pytest.raises(TypeError, match="tuning"):
        aes.trigger_decision(ttc_s=1.0, tte_s=1.0, tuning=None)


# --- closed loop --------------------------------------------------------------


@dataclass
class Walker:
    """A pedestrian in the world (odometry) frame, constant velocity."""

    x_m: float
    y_m: float
    vx_mps: float = 0.0
    vy_mps: float = 0.0


@dataclass
class Plant:
    """Kinematic single-track plant with a first-order yaw response: the yaw
    rate follows the steady-state rate of the commanded road-wheel angle and
    yaw moment (linear single-track model, positive stiffnesses), 0.15 s."""

    vehicle: aes.Vehicle
    x_m: float = 0.0
    y_m: float = 0.0
    heading_rad: float = 0.0
    speed_mps: float = 20.0
    yaw_rate_radps: float = 0.0
    accel_x_mps2: float = 0.0
    accel_y_mps2: float = 0.0

    def ego(self) -> aes.EgoState:
        return aes.EgoState(
            x_m=self.x_m,
            y_m=self.y_m,
            heading_rad=self.heading_rad,
            speed_mps=self.speed_mps,
            yaw_rate_radps=self.yaw_rate_radps,
            accel_x_mps2=self.accel_x_mps2,
            accel_y_mps2=self.accel_y_mps2,
        )

    def advance(self, out: aes.StepOutput, dt: float) -> None:
        v = self.vehicle
        u = max(self.speed_mps, 0.1)
        a, b = v.cog_to_front_axle_m, v.cog_to_rear_axle_m
        cf, cr = v.cornering_stiffness_front_n_per_rad, v.cornering_stiffness_rear_n_per_rad
        l = a + b
        k_us = v.mass_kg / l * (b / cf - a / cr)
        rho_delta = out.steering_angle_rad / (l + k_us * u * u)
        rho_m = out.yaw_moment_nm * (cf + cr) / (cf * cr * l * l - v.mass_kg * u * u * (a * cf - b * cr))
        target_rate = u * (rho_delta + rho_m)
        r = self.yaw_rate_radps + (target_rate - self.yaw_rate_radps) * min(dt / 0.15, 1.0)
        ax = -float(np.sum(out.brake_forces_n)) / v.mass_kg
        self.yaw_rate_radps, self.accel_x_mps2, self.accel_y_mps2 = r, ax, u * r
        self.heading_rad += r * dt
        self.x_m += u * math.cos(self.heading_rad) * dt
        self.y_m += u * math.sin(self.heading_rad) * dt
        self.speed_mps = max(self.speed_mps + ax * dt, 0.0)


def walker_in_vehicle_frame(p: Plant, w: Walker) -> aes.Target:
    c, s = math.cos(p.heading_rad), math.sin(p.heading_rad)
    dx, dy = w.x_m - p.x_m, w.y_m - p.y_m
    vx, vy = c * w.vx_mps + s * w.vy_mps, -s * w.vx_mps + c * w.vy_mps
    return aes.Target(x_m=c * dx + s * dy, y_m=-s * dx + c * dy, heading_rad=math.atan2(vy, vx), speed_mps=math.hypot(vx, vy), length_m=0.5, width_m=0.5)


def drivable_for(p: Plant) -> aes.DrivableSpace:
    """Straight road, ego lane centred on y = 0, one free 3.5 m lane to the
    left; re-centred on the ego, with its heading relative to the road."""
    return aes.DrivableSpace(left_limit_m=5.25 - p.y_m, right_limit_m=-1.75 - p.y_m, heading_to_road_rad=p.heading_rad)


def clearance(p: Plant, w: Walker) -> float:
    v = p.vehicle
    off = 0.5 * (v.cog_to_front_bumper_m + v.cog_to_rear_bumper_m)
    ego = [[p.x_m + off * math.cos(p.heading_rad), p.y_m + off * math.sin(p.heading_rad), p.heading_rad, v.length_m, v.width_m]]
    return float(aes.obb_distance(ego, [[w.x_m, w.y_m, 0.0, 0.5, 0.5]])[0])


@dataclass
class Run:
    aes: aes.Aes
    states: list[str] = field(default_factory=list)
    outputs: list[aes.StepOutput] = field(default_factory=list)
    min_clearance_m: float = math.inf

    def first(self, state: str) -> int:
        return self.states.index(state)

    def compressed(self) -> list[str]:
        return [s for i, s in enumerate(self.states) if i == 0 or self.states[i - 1] != s]


def run(walker, duration_s, *, change=None, system=None, mode="combined", flags=None, on_step=None) -> Run:
    vehicle = aes.Vehicle.passenger_car()
    system = system or aes.Aes(vehicle, aes.Tuning.standard(), mode=mode, cycle_dt_s=DT)
    plant = Plant(vehicle)
    w = Walker(**vars(walker))
    r = Run(system)
    for k in range(round(duration_s / DT)):
        t = k * DT
        if change is not None and abs(t - change[0]) < DT / 2:
            w.vx_mps, w.vy_mps = change[1], change[2]
        kwargs = dict(flags(k) if flags else {})
        out = system.step(time_s=t, ego=plant.ego(), targets=[walker_in_vehicle_frame(plant, w)], drivable=drivable_for(plant), **kwargs)
        assert math.isfinite(out.steering_angle_rad) and math.isfinite(out.yaw_moment_nm)
        assert np.all(np.isfinite(out.brake_forces_n)) and np.all(out.brake_forces_n >= 0)
        if on_step:
            on_step(k, system, out)
        r.states.append(out.state)
        r.outputs.append(out)
        plant.advance(out, DT)
        w.x_m += w.vx_mps * DT
        w.y_m += w.vy_mps * DT
        r.min_clearance_m = min(r.min_clearance_m, clearance(plant, w))
    return r


STANDING = Walker(45.0, 0.0)


@pytest.fixture(scope="module")
def evasion() -> Run:
    """A pedestrian standing in the ego lane 45 m ahead, ego at 20 m/s."""
    checks = []

    def on_step(k, system, out):
        if out.state == "in_regulation":
            active = system.active_path()
            assert active is not None and out.selected_path is not None
            np.testing.assert_array_equal(active.breakpoints, out.selected_path.breakpoints)
            fine = system.fine_path()
            assert fine is not None and fine.dt_s == system.tuning.fine_dt_s
            assert fine.t[-1] == active.duration_s
            assert system.active_frame is not None
            checks.append(k)
        else:
            assert system.active_path() is None and system.fine_path() is None and system.active_frame is None

    r = run(STANDING, 6.0, on_step=on_step)
    assert checks, "never regulated"
    return r


def test_late_pedestrian_is_evaded_and_the_function_returns_to_monitoring(evasion):
    r = evasion
    mon, warn, reg = r.first("monitoring"), r.first("warning"), r.first("in_regulation")
    assert r.states[0] == "standby" and mon < warn < reg
    trig = r.outputs[reg]
    assert trig.started and trig.reason in ("regulation_triggered", "late_regulation_triggered")
    assert math.isfinite(trig.ttc_s) and math.isfinite(trig.tte_s)
    # At the last moment: TTC within the regulation window (or just below
    # TTE by the too-late rule), never seconds early.
    assert trig.ttc_s <= trig.tte_s + r.aes.tuning.trigger_margin_s + 1e-9
    assert trig.tte_s - trig.ttc_s < 0.1
    assert r.outputs[warn].trigger == "warning" and r.outputs[warn].reason == "warning_triggered"
    # Evaded.
    assert r.min_clearance_m > 0.0
    # The manoeuvre ends and the function is back to monitoring or standby.
    after = next(i for i in range(reg, len(r.states)) if r.states[i] != "in_regulation")
    assert r.states[after] in ("monitoring", "standby"), r.outputs[after].reason
    assert r.outputs[after].reason in ("manoeuvre_complete",)
    # Regulation outputs: a manoeuvre clock, an active mode, small errors.
    regulating = r.outputs[reg:after]
    assert all(o.manoeuvre_time_s is not None and o.active_mode == "combined" for o in regulating)
    times = [o.manoeuvre_time_s for o in regulating]
    np.testing.assert_allclose(np.diff(times), DT, atol=1e-9)
    assert max(abs(o.lateral_error_m) for o in regulating) < 0.3
    assert any(abs(o.steering_angle_rad) > 0.01 for o in regulating)
    assert any(o.yaw_moment_nm != 0.0 for o in regulating)
    # The pedestrian is passed: no predicted collision any more.
    assert math.isinf(r.outputs[-1].ttc_s)
    assert all(o.input_issue is None for o in r.outputs)
    assert all(o.manoeuvre_time_s is None for o in r.outputs[:reg])


def test_path_set_and_evaluations_of_the_last_planning_cycle(evasion):
    system = evasion.aes
    paths, evals = system.path_set(), system.evaluations()
    assert len(paths) == len(evals) == evasion.outputs[-1].paths_planned
    assert sum(e.feasible for e in evals) == evasion.outputs[-1].paths_feasible


def trigger_time(r: Run) -> float:
    return r.first("in_regulation") * DT


def test_target_moving_into_the_active_path_forces_a_replan(evasion):
    # Once the manoeuvre runs the pedestrian walks left (0.5 m/s) into the
    # evasive path: the active path becomes infeasible, a wider one is free.
    r = run(STANDING, 6.0, change=(trigger_time(evasion) + 0.05, 0.0, 0.5))
    assert any(o.active_path_invalid for o in r.outputs)
    replans = [o for o in r.outputs if o.replanned]
    assert replans and r.aes.replans == len(replans) >= 1
    assert all(o.reason == "replanned" for o in replans)
    assert "aborted" not in r.states, r.compressed()
    assert r.min_clearance_m > 0.0


def test_no_feasible_replan_stabilises_then_hands_back_and_releases_the_commands(evasion):
    # The pedestrian rushes into the path mid-swerve: no replan avoids it.
    # The yawing car is not handed back at once (issue 12): the
    # stabilisation phase brakes and holds it along the road until it is
    # stable; then the commands are released.
    r = run(STANDING, 10.0, change=(trigger_time(evasion) + 0.3, 0.0, 2.0))
    k = next(i for i, o in enumerate(r.outputs) if o.active_path_invalid and o.reason == "stabilising")
    assert r.outputs[k].state == "in_regulation"
    assert np.sum(r.outputs[k].brake_forces_n) > 0.0
    assert "aborted" not in r.states[:k]
    end = next(i for i in range(k, len(r.outputs)) if r.outputs[i].state != "in_regulation")
    o = r.outputs[end]
    assert o.reason in ("manoeuvre_complete", "no_feasible_replan")
    assert o.yaw_moment_nm == 0.0 and np.all(o.brake_forces_n == 0.0)


@pytest.mark.parametrize(
    ("mode", "flags", "reason"),
    [
        ("steering", {"steering_fault": True}, "system_error"),
        ("braking", {"brake_fault": True}, "system_error"),
        ("combined", {"steering_fault": True, "brake_fault": True}, "system_error"),
        ("combined", {"driver_override": True}, "driver_override"),
    ],
)
def test_a_fault_or_the_driver_blocks_regulation(mode, flags, reason):
    r = run(STANDING, 3.0, mode=mode, flags=lambda k: flags)
    assert "in_regulation" not in r.states, r.compressed()
    # The function still monitors (and sees the threat: finite TTC) but the
    # regulation trigger is refused for the stated reason.
    assert "monitoring" in r.states
    assert any(math.isfinite(o.ttc_s) for o in r.outputs)
    assert any(o.reason == reason for o in r.outputs), {o.reason for o in r.outputs}
    assert all(o.yaw_moment_nm == 0.0 and o.steering_angle_rad == 0.0 for o in r.outputs)


def test_one_working_actuator_is_enough_in_combined_mode():
    r = run(STANDING, 3.0, flags=lambda k: {"brake_fault": True})
    reg = r.first("in_regulation")
    assert r.outputs[reg + 5].active_mode == "steering"
    assert all(np.all(o.brake_forces_n == 0.0) for o in r.outputs)


def test_fatal_fault_is_latched_until_reset():
    flags = lambda k: {"fatal_fault": 50 <= k < 55, "reset": k == 120}  # noqa: E731
    r = run(STANDING, 1.5, flags=flags)
    assert r.states[49] == "monitoring"
    assert r.states[50] == "off" and r.outputs[50].reason == "fatal_fault"
    assert set(r.states[50:120]) == {"off"}  # latched after the flag clears
    assert r.states[121] in ("standby", "monitoring", "warning")


def test_a_bad_value_during_regulation_aborts_as_a_malfunction(evasion):
    reg = evasion.first("in_regulation")

    def flags(k):
        return {"mu": math.nan} if k == reg + 10 else {}

    r = run(STANDING, (reg + 12) * DT, flags=flags)
    o = r.outputs[reg + 10]
    assert o.input_issue == "mu" and o.state == "aborted" and o.reason == "malfunction"
    assert o.yaw_moment_nm == 0.0 and np.all(o.brake_forces_n == 0.0)


def test_reset_returns_to_the_initial_memory_and_replays_bit_for_bit(evasion):
    system = evasion.aes
    assert system.state != "off"
    system.reset()
    assert system.state == "off" and system.replans == 0
    assert system.path_set() == []
    assert system.evaluations() == [] and system.active_path() is None and system.fine_path() is None
    again = run(STANDING, 6.0, system=system)
    fields = ["state", "reason", "trigger", "ttc_s", "tte_s", "steering_angle_rad", "yaw_moment_nm", "lateral_error_m", "heading_error_rad", "selected_index"]
    for a, b in zip(evasion.outputs, again.outputs):
        assert [getattr(a, f) for f in fields] == [getattr(b, f) for f in fields]
        np.testing.assert_array_equal(a.brake_forces_n, b.brake_forces_n)
    assert again.min_clearance_m == evasion.min_clearance_m


def test_bad_per_cycle_values_are_reported_not_raised(vehicle, tuning):
    system = aes.Aes(vehicle, tuning)
    ego = aes.EgoState(x_m=0.0, y_m=0.0, heading_rad=0.0, speed_mps=20.0, yaw_rate_radps=0.0)
    targets = [aes.Target(x_m=40.0, y_m=0.0, heading_rad=0.0, speed_mps=0.0, length_m=0.5, width_m=0.5)]
    drivable = aes.DrivableSpace(left_limit_m=5.25, right_limit_m=-1.75)
    for k in range(3):  # off → standby → monitoring
        assert system.step(time_s=k * DT, ego=ego, targets=targets, drivable=drivable).input_issue is None
    assert system.state == "monitoring"
    cases = [
        ({"ego": ego.replace(speed_mps=math.nan)}, "ego.speed_mps"),
        ({"ego": ego.replace(speed_mps=-1.0)}, "ego.speed_mps"),
        ({"ego": ego.replace(x_m=math.inf)}, "ego.x_m"),
        ({"ego": ego.replace(yaw_rate_radps=50.0)}, "ego.yaw_rate_radps"),
        ({"ego": ego.replace(lateral_velocity_mps=math.nan)}, "ego.lateral_velocity_mps"),
        ({"time_s": math.nan}, "time_s"),
        ({"mu": 0.0}, "mu"),
        ({"driver_steering_angle_rad": math.inf}, "driver_steering_angle_rad"),
        ({"drivable": aes.DrivableSpace(left_limit_m=5.25, right_limit_m=-1.75, heading_to_road_rad=math.nan)}, "heading_to_road_rad"),
    ]
    for change, issue in cases:
        kwargs = {"time_s": 0.1, "ego": ego, "targets": targets, "drivable": drivable, **change}
        out = system.step(**kwargs)
        assert out.input_issue == issue, change
        assert out.state != "in_regulation"
        for name in ("steering_angle_rad", "yaw_moment_nm", "lateral_error_m", "heading_error_rad"):
            assert math.isfinite(getattr(out, name)), name
        assert math.isinf(out.ttc_s) or math.isfinite(out.ttc_s)
    # Valid values again: no issue.
    assert system.step(time_s=0.2, ego=ego, targets=targets, drivable=drivable).input_issue is None


def test_time_issue_reports_stale_and_jumping_clocks(vehicle, tuning):
    """The core's clock check, as the binding reports it (its effect on a
    running manoeuvre is tested in crates/aes-core/tests/robustness_faults.rs)."""
    system = aes.Aes(vehicle, tuning)
    ego = aes.EgoState(x_m=0.0, y_m=0.0, heading_rad=0.0, speed_mps=20.0, yaw_rate_radps=0.0)
    targets = [aes.Target(x_m=40.0, y_m=0.0, heading_rad=0.0, speed_mps=0.0, length_m=0.5, width_m=0.5)]
    drivable = aes.DrivableSpace(left_limit_m=5.25, right_limit_m=-1.75)

    def at(t):
        return system.step(time_s=t, ego=ego, targets=targets, drivable=drivable)

    assert [at(k * DT).time_issue for k in range(3)] == [None, None, None]
    assert at(2 * DT).time_issue == "stale"  # repeated
    assert at(1 * DT).time_issue == "stale"  # back by one cycle
    assert at(3 * DT).time_issue is None  # on again
    assert at(3 * DT + 11 * DT).time_issue == "jump"  # 11 cycles missed
    assert at(14 * DT + DT).time_issue is None  # re-synchronised
    assert at(0.0).time_issue == "jump"  # the clock was reset


def test_wrong_types_raise_type_error_naming_the_argument(vehicle, tuning):
    system = aes.Aes(vehicle, tuning)
    ego = aes.EgoState(x_m=0.0, y_m=0.0, heading_rad=0.0, speed_mps=20.0, yaw_rate_radps=0.0)
    drivable = aes.DrivableSpace(left_limit_m=5.25, right_limit_m=-1.75)
    ok = {"time_s": 0.0, "ego": ego, "targets": [], "drivable": drivable}
    for change, name in (
        ({"ego": {"speed_mps": 20.0}}, "ego"),
        ({"targets": [1.0]}, "targets"),
        ({"targets": 3}, "targets"),
        ({"drivable": None}, "drivable"),
        ({"time_s": "0"}, "time_s"),
        ({"enable": 1}, "enable"),
        ({"reset": None}, "reset"),
        ({"brake_fault": "no"}, "brake_fault"),
        ({"mu": [1.0]}, "mu"),
    ):
        with pytest.raises(TypeError, match=name):
            system.step(**{**ok, **change})
    with pytest.raises(TypeError):
        system.step(0.0, ego, [], drivable)  # keyword-only
    many = [aes.Target(x_m=30.0 + i, y_m=9.0, heading_rad=0.0, speed_mps=0.0, length_m=0.5, width_m=0.5) for i in range(17)]
    with pytest.raises(aes.InputError) as exc:
        system.step(**{**ok, "targets": many})
    assert exc.value.field == "targets"
    # Construction errors.
    with pytest.raises(aes.InputError) as exc:
        aes.Aes(vehicle, tuning, mode="rocket")
    assert exc.value.field == "mode"
    with pytest.raises(aes.InputError) as exc:
        aes.Aes(vehicle, tuning, cycle_dt_s=0.0)
    assert exc.value.field == "cycle_dt_s"
    with pytest.raises(TypeError, match="vehicle"):
        aes.Aes(tuning, tuning)
    with pytest.raises(TypeError, match="speed_mps"):
        aes.EgoState(x_m=0.0, y_m=0.0, heading_rad=0.0, speed_mps=None, yaw_rate_radps=0.0)
    assert system.mode == "combined" and system.cycle_dt_s == 0.01 and system.vehicle == vehicle and system.tuning == tuning

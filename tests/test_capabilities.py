"""aes.capabilities: the six scenarios of the paper's Table I, checked
against physics computed here independently with NumPy (the linear
single-track steady state, the load-transfer fixed point of braking, the
lateral load transfer onto the outer wheels of a differentially braked
turn, the steering actuator's curvature rate)."""

from __future__ import annotations

import numpy as np
import pytest

import aes

G = 9.80665

TABLE_I = {  # number: (pre-braking, steering, differential braking)
    1: (True, True, False),
    2: (True, False, True),
    3: (True, True, True),
    4: (False, True, False),
    5: (False, False, True),
    6: (False, True, True),
}


def steady_state_curvature(vehicle: aes.Vehicle, speed_mps: float, delta_rad: float, yaw_moment_nm: float) -> float:
    """r/v of the linear single-track model in steady state, solved as a 2x2
    linear system in (v_y, r) (ISO 8855, positive stiffness magnitudes):

        m (v_y' + v r) = C_f α_f + C_r α_r,   I r' = a C_f α_f − b C_r α_r + M
        α_f = δ − (v_y + a r)/v,              α_r = −(v_y − b r)/v
    """
    m, a, b = vehicle.mass_kg, vehicle.cog_to_front_axle_m, vehicle.cog_to_rear_axle_m
    cf, cr, v = vehicle.cornering_stiffness_front_n_per_rad, vehicle.cornering_stiffness_rear_n_per_rad, speed_mps
    # 0 = A @ [v_y, r] + B  (the derivatives set to zero)
    A = np.array(
        [
            [-(cf + cr) / v, -(a * cf - b * cr) / v - m * v],
            [-(a * cf - b * cr) / v, -(a * a * cf + b * b * cr) / v],
        ]
    )
    B = np.array([cf * delta_rad, a * cf * delta_rad + yaw_moment_nm])
    v_y, r = np.linalg.solve(A, -B)
    return float(r / v)


def axle_loads(vehicle: aes.Vehicle, accel_x_mps2: float) -> tuple[float, float]:
    """Moment balance about each contact patch with the inertial force −m a_x at h."""
    m, a, b, h = vehicle.mass_kg, vehicle.cog_to_front_axle_m, vehicle.cog_to_rear_axle_m, vehicle.cog_height_m
    l = a + b
    front = m * (G * b - h * accel_x_mps2) / l
    return front, m * G - front


def test_six_scenarios_in_table_order_with_the_table_flags(vehicle, tuning):
    caps = aes.capabilities(vehicle, tuning, speed_mps=20.0)
    assert len(caps.scenarios) == 6 == len(caps)
    for number, s in enumerate(caps.scenarios, start=1):
        assert s.number == number
        assert (s.pre_braking, s.steering, s.differential_braking) == TABLE_I[number]
        assert caps.scenario(number).number == number


@pytest.mark.parametrize("speed", [5.0, 13.0, 20.0, 31.0])
def test_deceleration_and_speed_after_prebraking(vehicle, tuning, speed):
    caps = aes.capabilities(vehicle, tuning, speed_mps=speed)
    for s in caps.scenarios:
        assert s.decel_mps2 <= 0.0
        if s.pre_braking:
            assert s.decel_mps2 == caps.max_decel_mps2 < 0.0
            expected = max(0.0, speed + s.decel_mps2 * tuning.prebrake_time_s)
            assert s.speed_mps == pytest.approx(expected, rel=1e-12, abs=1e-12)
        else:
            assert s.decel_mps2 == 0.0
            assert s.speed_mps == speed


def test_prebraking_that_would_stop_the_car_clamps_speed_at_zero(vehicle, tuning):
    caps = aes.capabilities(vehicle, tuning, speed_mps=0.5)
    assert caps.scenario(1).speed_mps == 0.0
    assert np.isfinite(caps.scenario(1).max_curvature_per_m)


@pytest.mark.parametrize(
    ("mu_f", "mu_r", "s_f", "s_r"),
    [(1.0, 1.0, 1.0, 1.0), (0.8, 0.5, 1.0, 1.0), (0.3, 0.3, 1.0, 1.0), (1.0, 1.0, 0.0, 1.0), (0.9, 0.7, 0.6, 0.4)],
)
def test_max_deceleration_is_the_load_transfer_fixed_point(vehicle, tuning, mu_f, mu_r, s_f, s_r):
    """a = −Σ S_i·min(μ_i F_n,i(a), 2 F_wheel,max)/m with the loads at a itself."""
    caps = aes.capabilities(
        vehicle, tuning, speed_mps=20.0, mu_front=mu_f, mu_rear=mu_r,
        brake_effectiveness_front=s_f, brake_effectiveness_rear=s_r,
    )
    a = caps.max_decel_mps2
    front, rear = axle_loads(vehicle, a)
    cap = 2.0 * vehicle.max_brake_force_per_wheel_n
    force = s_f * min(mu_f * front, cap) + s_r * min(mu_r * rear, cap)
    assert a == pytest.approx(-force / vehicle.mass_kg, rel=1e-9)
    # The brakes cannot deliver more than the best μ·S times the weight.
    assert -max(mu_f * s_f, mu_r * s_r) * G * (1 + 1e-12) <= a <= 0.0


def test_equal_friction_unsaturated_brakes_decelerate_at_mu_g(vehicle, tuning):
    caps = aes.capabilities(vehicle, tuning, speed_mps=20.0, mu_front=0.6, mu_rear=0.6)
    assert caps.max_decel_mps2 == pytest.approx(-0.6 * G, rel=1e-12)


def test_axle_loads_follow_the_moment_balance(vehicle, tuning):
    for ax in (0.0, -4.0, 2.0):
        caps = aes.capabilities(vehicle, tuning, speed_mps=15.0, accel_x_mps2=ax)
        front, rear = axle_loads(vehicle, ax)
        assert caps.front_axle_load_n == pytest.approx(front, rel=1e-12)
        assert caps.rear_axle_load_n == pytest.approx(rear, rel=1e-12)
    braking = aes.capabilities(vehicle, tuning, speed_mps=15.0, accel_x_mps2=-4.0)
    assert braking.front_axle_load_n > vehicle.static_front_axle_load_n


@pytest.mark.parametrize("speed", [3.0, 10.0, 20.0, 35.0])
def test_steering_capability_equals_the_single_track_steady_state(vehicle, tuning, speed):
    caps = aes.capabilities(vehicle, tuning, speed_mps=speed)
    for s in caps.scenarios:
        if not s.steering:
            assert s.curvature_steering_per_m == 0.0
            continue
        expected = steady_state_curvature(vehicle, s.speed_mps, vehicle.max_road_wheel_angle_rad, 0.0)
        assert s.curvature_steering_per_m == pytest.approx(expected, rel=1e-9)


def test_steering_capability_of_an_oversteering_car_below_critical_speed(vehicle, tuning):
    over = vehicle.replace(cornering_stiffness_front_n_per_rad=150_000.0, cornering_stiffness_rear_n_per_rad=90_000.0)
    assert over.understeer_gradient_rad_per_mps2 < 0.0
    s = aes.capabilities(over, tuning, speed_mps=15.0).scenario(4)
    expected = steady_state_curvature(over, 15.0, over.max_road_wheel_angle_rad, 0.0)
    assert s.curvature_steering_per_m == pytest.approx(expected, rel=1e-9)
    assert s.curvature_steering_per_m > over.max_road_wheel_angle_rad / over.wheelbase_m


def inner_side_moment(vehicle: aes.Vehicle, front: float, rear: float, mu: float, ay: float) -> float:
    """Both wheels on the inside of the turn braked at S·min(μ F_z, F_max) with
    lever w/2; the roll moment m a_y h = w (ΔF_f + ΔF_r), shared b : a between
    the axles, takes ΔF off each inner wheel (floored at lift-off)."""
    m, a, b, h, w = (
        vehicle.mass_kg, vehicle.cog_to_front_axle_m, vehicle.cog_to_rear_axle_m,
        vehicle.cog_height_m, vehicle.track_width_m,
    )
    l = a + b
    transfer = m * ay * h / w
    inner_f = max(0.5 * front - transfer * b / l, 0.0)
    inner_r = max(0.5 * rear - transfer * a / l, 0.0)
    f_max = vehicle.max_brake_force_per_wheel_n
    return 0.5 * w * (min(mu * inner_f, f_max) + min(mu * inner_r, f_max))


def braking_moment_fixed_point(
    vehicle: aes.Vehicle, front: float, rear: float, mu: float, speed: float, rho_steering: float, ay_cap: float
) -> float:
    """M = M_inner(a_y(M)), a_y = min(v² (ρ_steering + ρ(M)), a_y,cap) with ρ(M) the
    single-track steady state of the yaw moment alone: bisection on the residual."""

    def residual(moment: float) -> float:
        rho = steady_state_curvature(vehicle, speed, 0.0, moment)
        ay = min(speed * speed * (rho_steering + rho), ay_cap)
        return inner_side_moment(vehicle, front, rear, mu, ay) - moment

    lo, hi = 0.0, 1.0e6
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if residual(mid) > 0.0:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


@pytest.mark.parametrize("speed", [8.0, 20.0, 30.0])
def test_differential_braking_capability_is_the_steady_state_of_the_yaw_moment(vehicle, tuning, speed):
    """The braked inner wheels lose the load the turn's lateral acceleration
    (of the steering too, in the combined scenarios) moves outwards."""
    mu = 0.9
    # The overlay-limited steering of the lane-change scenarios keeps the
    # combined a_y below the friction limit; the preset's full steering does not.
    for veh in (vehicle, vehicle.replace(max_road_wheel_angle_rad=0.0375)):
        caps = aes.capabilities(veh, tuning, speed_mps=speed, mu_front=mu, mu_rear=mu)
        for s in caps.scenarios:
            if not s.differential_braking:
                assert s.curvature_differential_per_m == 0.0
                continue
            load_accel = s.decel_mps2 if s.pre_braking else 0.0
            front, rear = axle_loads(veh, load_accel)
            rho_s = steady_state_curvature(veh, s.speed_mps, veh.max_road_wheel_angle_rad, 0.0) if s.steering else 0.0
            ay_cap = min(mu * G, tuning.lateral_accel_threshold_at(s.speed_mps))
            moment = braking_moment_fixed_point(veh, front, rear, mu, s.speed_mps, rho_s, ay_cap)
            expected = steady_state_curvature(veh, s.speed_mps, 0.0, moment)
            assert s.curvature_differential_per_m == pytest.approx(expected, rel=1e-8)
            # Below the paper's static-load moment (w μ m g / 4 per eq. capability2).
            f_max = veh.max_brake_force_per_wheel_n
            static = 0.5 * veh.track_width_m * (min(0.5 * mu * front, f_max) + min(0.5 * mu * rear, f_max))
            assert s.curvature_differential_per_m < steady_state_curvature(veh, s.speed_mps, 0.0, static)


def expected_curvature_rate(vehicle: aes.Vehicle, tuning: aes.Tuning, s) -> float:
    """Steering alone: the steady-state curvature per radian times the road-wheel
    rate (d/dt of the steady state), capped by the tuning constant; with
    differential braking the tuning constant (the brake actuator has no rate limit)."""
    if s.steering and not s.differential_braking:
        if s.speed_mps > 0.0:
            actuator = steady_state_curvature(vehicle, s.speed_mps, vehicle.max_road_wheel_rate_radps, 0.0)
        else:
            actuator = vehicle.max_road_wheel_rate_radps / vehicle.wheelbase_m
        return min(tuning.max_curvature_rate_per_m_s, actuator)
    return tuning.max_curvature_rate_per_m_s


@pytest.mark.parametrize("speed", [2.0, 12.0, 20.0, 45.0])
@pytest.mark.parametrize("mu", [0.2, 0.6, 1.0])
def test_max_curvature_is_saturated_by_friction_and_threshold(vehicle, tuning, speed, mu):
    caps = aes.capabilities(vehicle, tuning, speed_mps=speed, mu_front=mu, mu_rear=1.0)
    for s in caps.scenarios:
        v2 = max(s.speed_mps, 0.1) ** 2
        # Issue 12: the friction circle with the margin eta. Without
        # differential braking it is eta * min(mu_f, mu_r) * g / v^2 (mu_f =
        # mu <= mu_r = 1 here); braking the inner wheels takes grip, so with
        # it no more than that, and never more than eta * max(mu) * g / v^2.
        eta = tuning.max_friction_utilisation
        if not s.differential_braking:
            assert s.curvature_friction_per_m == pytest.approx(eta * mu * G / v2, rel=1e-12)
        else:
            assert s.curvature_friction_per_m <= eta * 1.0 * G / v2 * (1 + 1e-12)
        assert s.curvature_threshold_per_m == pytest.approx(tuning.lateral_accel_threshold_at(s.speed_mps) / v2, rel=1e-12)
        expected = min(
            s.curvature_steering_per_m + s.curvature_differential_per_m,
            s.curvature_friction_per_m,
            s.curvature_threshold_per_m,
        )
        assert s.max_curvature_per_m == pytest.approx(expected, rel=1e-12)
        assert s.max_curvature_per_m >= 0.0
        assert s.max_curvature_rate_per_m_s == pytest.approx(expected_curvature_rate(vehicle, tuning, s), rel=1e-9)
    # Combined: the steering part of scenario 1, a braking part no larger than
    # scenario 2's (the steering's a_y unloads the braked wheels too).
    s3, s1, s2 = caps.scenario(3), caps.scenario(1), caps.scenario(2)
    assert s3.curvature_steering_per_m == s1.curvature_steering_per_m
    assert s3.curvature_differential_per_m <= s2.curvature_differential_per_m * (1 + 1e-12)


def test_lower_friction_never_increases_capability(vehicle, tuning):
    dry = aes.capabilities(vehicle, tuning, speed_mps=25.0)
    wet = aes.capabilities(vehicle, tuning, speed_mps=25.0, mu_front=0.4, mu_rear=0.4)
    assert wet.max_decel_mps2 > dry.max_decel_mps2
    for d, w in zip(dry.scenarios, wet.scenarios):
        assert w.max_curvature_per_m <= d.max_curvature_per_m + 1e-15


@pytest.mark.parametrize(
    ("kwargs", "field", "exc"),
    [
        ({"speed_mps": float("nan")}, "speed_mps", aes.InputError),
        ({"speed_mps": -1.0}, "speed_mps", aes.InputError),
        ({"speed_mps": 1e6}, "speed_mps", aes.InputError),
        ({"speed_mps": "fast"}, "speed_mps", TypeError),
        ({"speed_mps": 20.0, "mu_front": -0.1}, "mu_front", aes.InputError),
        ({"speed_mps": 20.0, "mu_rear": float("inf")}, "mu_rear", aes.InputError),
        ({"speed_mps": 20.0, "accel_x_mps2": None}, "accel_x_mps2", TypeError),
        ({"speed_mps": 20.0, "brake_effectiveness_front": 1.5}, "brake_effectiveness_front", aes.InputError),
        ({"speed_mps": 20.0, "brake_effectiveness_rear": False}, "brake_effectiveness_rear", TypeError),
    ],
)
def test_bad_arguments_are_named(vehicle, tuning, kwargs, field, exc):
    with pytest.raises(exc) as err:
        aes.capabilities(vehicle, tuning, **kwargs)
    assert str(err.value).startswith(f"{field}:")


def test_wrong_configuration_types_are_named(vehicle, tuning):
    with pytest.raises(TypeError, match=r"^vehicle:"):
        aes.capabilities(vehicle.to_dict(), tuning, speed_mps=20.0)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match=r"^tuning:"):
        aes.capabilities(vehicle, vehicle, speed_mps=20.0)  # type: ignore[arg-type]
    with pytest.raises(TypeError):
        aes.capabilities(vehicle, tuning, 20.0)  # type: ignore[misc]  # keyword-only
    with pytest.raises(aes.InputError, match=r"^number:"):
        aes.capabilities(vehicle, tuning, speed_mps=20.0).scenario(7)

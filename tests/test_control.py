"""Motion-control design (paper §IV-G) through the Python API, checked
against models written here from first principles (positive cornering
stiffnesses, ISO 8855):

- lateral_gains: the eigenvalues of A + B·K of the path-error model equal
  the designed poles plus the single-track poles, 5…40 m/s, every mode;
- feedforward: a NumPy steady-state solve of the single-track model;
- allocate_brakes: the moment equation M_z = (t_w/2)(F_fl − F_fr + F_rl −
  F_rr), signs, limits and the transfer of a saturated wheel's excess.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import aes

G = 9.80665


def params(v: aes.Vehicle):
    return (
        v.mass_kg,
        v.yaw_inertia_kgm2,
        v.cog_to_front_axle_m,
        v.cog_to_rear_axle_m,
        v.cornering_stiffness_front_n_per_rad,
        v.cornering_stiffness_rear_n_per_rad,
    )


def single_track(v: aes.Vehicle, u: float):
    """States [v_y, r], inputs [δ, M_z]: m(v̇_y + u r) = F_f + F_r,
    I ṙ = a F_f − b F_r + M_z, F_f = C_f(δ − (v_y + a r)/u),
    F_r = −C_r (v_y − b r)/u."""
    m, izz, a, b, cf, cr = params(v)
    A = np.array([[-(cf + cr) / (m * u), -(a * cf - b * cr) / (m * u) - u], [-(a * cf - b * cr) / (izz * u), -(a * a * cf + b * b * cr) / (izz * u)]])
    B = np.array([[cf / m, 0.0], [a * cf / izz, 1.0 / izz]])
    return A, B


def error_model(v: aes.Vehicle, u: float):
    """e = [y_e, ẏ_e, ψ_e, ψ̇_e], path minus vehicle, with the linearised
    kinematics v_y = u ψ_e − ẏ_e and r = u κ − ψ̇_e substituted into the
    single-track model: ÿ_e = u²κ − (F_f + F_r)/m, ψ̈_e = u κ̇ − ṙ."""
    m, izz, a, b, cf, cr = params(v)
    s, mu, nu = cf + cr, a * cf - b * cr, a * a * cf + b * b * cr
    A = np.array(
        [
            [0, 1, 0, 0],
            [0, -s / (m * u), s / m, -mu / (m * u)],
            [0, 0, 0, 1],
            [0, -mu / (izz * u), mu / izz, -nu / (izz * u)],
        ]
    )
    B = np.array([[0, 0], [-cf / m, 0], [0, 0], [-a * cf / izz, -1 / izz]])
    return A, B


def error_model_by_finite_differences(v: aes.Vehicle, u: float):
    """The same matrices from the nonlinear-free definitions, numerically:
    the derivative of e for unit perturbations (a check of the algebra above
    that does not reuse it)."""
    m, izz, a, b, cf, cr = params(v)

    def rates(e, inp):
        y, yd, psi, psid = e
        delta, mz = inp
        vy, r = u * psi - yd, -psid  # κ = 0
        ff = cf * (delta - (vy + a * r) / u)
        fr = -cr * (vy - b * r) / u
        vyd = (ff + fr) / m - u * r
        rd = (a * ff - b * fr + mz) / izz
        return np.array([yd, u * psid - vyd, psid, -rd])

    A = np.column_stack([rates(np.eye(4)[j], (0, 0)) for j in range(4)])
    B = np.column_stack([rates(np.zeros(4), np.eye(2)[j]) for j in range(2)])
    return A, B


def test_the_error_model_of_this_test_is_self_consistent(vehicle):
    for u in (5.0, 20.0, 40.0):
        A, B = error_model(vehicle, u)
        A2, B2 = error_model_by_finite_differences(vehicle, u)
        np.testing.assert_allclose(A, A2, rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(B, B2, rtol=1e-12, atol=1e-12)
        # Open loop: a double integrator and the vehicle poles.
        Av, _ = single_track(vehicle, u)
        want = np.sort_complex(np.concatenate([[0, 0], np.linalg.eigvals(Av)]))
        np.testing.assert_allclose(np.sort_complex(np.linalg.eigvals(A)), want, atol=1e-6)


@pytest.mark.parametrize("mode", ["steering", "braking", "combined"])
@pytest.mark.parametrize("speed", [5.0, 10.0, 17.5, 25.0, 33.0, 40.0])
@pytest.mark.parametrize("poles", [(-4.0, -5.0), (-2.5, -8.0), (-6.0, -6.0)])
def test_closed_loop_poles_are_the_designed_ones_plus_the_vehicle(vehicle, mode, speed, poles):
    K = aes.lateral_gains(vehicle, speed_mps=speed, poles=poles, mode=mode, combined_brake_share=0.3)
    assert K.shape == (2, 4) and K.dtype == np.float64
    A, B = error_model(vehicle, speed)
    Av, _ = single_track(vehicle, speed)
    got = np.sort_complex(np.linalg.eigvals(A + B @ K))
    want = np.sort_complex(np.concatenate([poles, np.linalg.eigvals(Av)]))
    np.testing.assert_allclose(got, want, rtol=1e-6, atol=1e-6)
    # Stable: every closed-loop pole in the left half plane.
    assert np.all(got.real < 0)


def test_zero_rows_and_the_combined_share(vehicle):
    for speed in (5.0, 20.0, 40.0):
        ks = aes.lateral_gains(vehicle, speed_mps=speed, poles=(-4, -5), mode="steering")
        kb = aes.lateral_gains(vehicle, speed_mps=speed, poles=(-4, -5), mode="braking")
        assert np.all(ks[1] == 0.0) and np.all(ks[0] != 0.0)
        assert np.all(kb[0] == 0.0) and np.all(kb[1] != 0.0)
        s = 0.3
        kc = aes.lateral_gains(vehicle, speed_mps=speed, poles=(-4, -5), mode="combined", combined_brake_share=s)
        # δ = (1 − s)·v and M_z = s·a·C_f·v for one virtual input v.
        ratio = s * vehicle.cog_to_front_axle_m * vehicle.cornering_stiffness_front_n_per_rad / (1 - s)
        np.testing.assert_allclose(kc[1], ratio * kc[0], rtol=1e-12)
        # The shares at the ends are the single-actuator designs.
        k0 = aes.lateral_gains(vehicle, speed_mps=speed, poles=(-4, -5), mode="combined", combined_brake_share=0.0)
        np.testing.assert_allclose(k0, ks, rtol=1e-12)
        k1 = aes.lateral_gains(vehicle, speed_mps=speed, poles=(-4, -5), mode="combined", combined_brake_share=1.0)
        # (direction a·C_f·B_M: gains 1/(a·C_f) of the braking design, times
        # a·C_f in the M_z row)
        np.testing.assert_allclose(k1[1], kb[1], rtol=1e-12)
        assert np.all(k1[0] == 0.0)
    # The default share is 0.5.
    np.testing.assert_array_equal(
        aes.lateral_gains(vehicle, speed_mps=20, poles=(-4, -5), mode="combined"),
        aes.lateral_gains(vehicle, speed_mps=20, poles=(-4, -5), mode="combined", combined_brake_share=0.5),
    )


def test_lateral_gains_argument_errors(vehicle):
    ok = {"speed_mps": 20.0, "poles": (-4.0, -5.0), "mode": "steering"}
    for change, field in (
        ({"poles": (-4.0, 1.0)}, "poles"),
        ({"poles": (-4.0, math.nan)}, "poles"),
        ({"poles": (-4.0,)}, "poles"),
        ({"poles": (-4.0, -5.0, -6.0)}, "poles"),
        ({"speed_mps": 0.0}, "speed_mps"),
        ({"speed_mps": math.inf}, "speed_mps"),
        ({"mode": "flying"}, "mode"),
        ({"mode": "combined", "combined_brake_share": 1.5}, "combined_brake_share"),
    ):
        with pytest.raises(aes.InputError) as exc:
            aes.lateral_gains(vehicle, **{**ok, **change})
        assert exc.value.field == field, change
    with pytest.raises(TypeError, match="mode"):
        aes.lateral_gains(vehicle, **{**ok, "mode": 1})
    with pytest.raises(TypeError, match="poles"):
        aes.lateral_gains(vehicle, **{**ok, "poles": -4.0})
    # Poles may be any pair: a NumPy array works.
    aes.lateral_gains(vehicle, **{**ok, "poles": np.array([-4.0, -5.0])})


def steady_state_solve(vehicle, u, kappa, known_delta=None):
    """The circle r = u·κ of the single-track model: solve for (v_y, δ) with
    M_z = 0, or for (v_y, M_z) with δ given."""
    A, B = single_track(vehicle, u)
    r = u * kappa
    if known_delta is None:
        M = np.column_stack([A[:, 0], B[:, 0]])
        vy, delta = np.linalg.solve(M, -A[:, 1] * r)
        return delta, 0.0, vy
    M = np.column_stack([A[:, 0], B[:, 1]])
    vy, mz = np.linalg.solve(M, -A[:, 1] * r - B[:, 0] * known_delta)
    return known_delta, mz, vy


@pytest.mark.parametrize("speed", [3.0, 10.0, 25.0, 40.0])
@pytest.mark.parametrize("kappa", [-0.05, 0.004, 0.02])
def test_feedforward_is_the_steady_state_of_the_single_track_model(vehicle, speed, kappa):
    for mode in ("steering", "combined"):
        delta, mz = aes.feedforward(vehicle, speed_mps=speed, curvature_per_m=kappa, mode=mode)
        want_delta, _, _ = steady_state_solve(vehicle, speed, kappa)
        assert mz == 0.0
        assert delta == pytest.approx(want_delta, rel=1e-9, abs=1e-15)
    for driver in (0.0, 0.01, -0.02):
        delta, mz = aes.feedforward(vehicle, speed_mps=speed, curvature_per_m=kappa, mode="braking", steering_angle_rad=driver)
        _, want_mz, _ = steady_state_solve(vehicle, speed, kappa, known_delta=driver)
        assert delta == driver
        assert mz == pytest.approx(want_mz, rel=1e-9, abs=1e-6)
    # Sign: a left turn without steering needs a positive (left) yaw moment.
    assert aes.feedforward(vehicle, speed_mps=speed, curvature_per_m=abs(kappa), mode="braking")[1] > 0


def test_feedforward_argument_errors(vehicle):
    with pytest.raises(aes.InputError) as exc:
        aes.feedforward(vehicle, speed_mps=-1.0, curvature_per_m=0.01, mode="steering")
    assert exc.value.field == "speed_mps"
    with pytest.raises(aes.InputError) as exc:
        aes.feedforward(vehicle, speed_mps=10.0, curvature_per_m=0.01, mode="braking", steering_angle_rad=math.nan)
    assert exc.value.field == "steering_angle_rad"
    with pytest.raises(aes.InputError) as exc:
        aes.feedforward(vehicle, speed_mps=10.0, curvature_per_m=math.inf, mode="steering")
    assert exc.value.field == "curvature_per_m"
    # Finite but absurd inputs whose result overflows are refused by name
    # (the core would return inf, or NaN for κ = 0).
    for kwargs, field in (({"speed_mps": 1e300, "curvature_per_m": 0.0}, "speed_mps"), ({"speed_mps": 10.0, "curvature_per_m": 1e308}, "curvature_per_m")):
        with pytest.raises(aes.InputError, match=r"overflows|must be in \[0, 100\] m/s") as exc:
            aes.feedforward(vehicle, mode="braking", **kwargs)
        assert exc.value.field == field


def moment(vehicle, f):
    fl, fr, rl, rr = f
    return 0.5 * vehicle.track_width_m * (fl - fr + rl - rr)


def static_limits(vehicle, mu):
    """μ·F_z per wheel at rest (no load transfer), capped by the actuator."""
    m, a, b = vehicle.mass_kg, vehicle.cog_to_front_axle_m, vehicle.cog_to_rear_axle_m
    l = a + b
    front, rear = m * G * b / l / 2, m * G * a / l / 2
    return np.minimum(mu * np.array([front, front, rear, rear]), vehicle.max_brake_force_per_wheel_n)


def test_allocation_reproduces_the_moment_with_the_right_wheels(vehicle, tuning):
    np.testing.assert_allclose(aes.wheel_force_limits(vehicle, mu=0.8), static_limits(vehicle, 0.8), rtol=1e-12)
    limits = aes.wheel_force_limits(vehicle)
    side_capacity_nm = 0.5 * vehicle.track_width_m * (limits[0] + limits[2])
    i_f = tuning.brake_split_front
    split_checked = False
    for mz in np.linspace(-0.9, 0.9, 19) * side_capacity_nm:
        f = aes.allocate_brakes(vehicle, tuning, float(mz))
        assert f.shape == (4,) and f.dtype == np.float64
        assert np.all(f >= 0.0) and np.all(f <= limits + 1e-9)
        assert moment(vehicle, f) == pytest.approx(mz, rel=1e-12, abs=1e-9)
        if mz > 0:  # left turn: left wheels only
            assert f[1] == 0.0 and f[3] == 0.0
        elif mz < 0:
            assert f[0] == 0.0 and f[2] == 0.0
        else:
            assert np.all(f == 0.0)
        side = f[0] + f[2] if mz > 0 else f[1] + f[3]
        assert side == pytest.approx(2 * abs(mz) / vehicle.track_width_m, rel=1e-12, abs=1e-9)
        # Split i_f : 1 − i_f while neither wheel of the side saturates.
        if 0 < i_f * side < limits[0] and (1 - i_f) * side < limits[2]:
            front = f[0] if mz > 0 else f[1]
            assert front / side == pytest.approx(i_f, rel=1e-12)
            split_checked = True
    assert split_checked


def test_a_saturated_wheel_hands_its_excess_to_the_other_wheel(vehicle, tuning):
    limits = aes.wheel_force_limits(vehicle, mu=0.3)
    # All to the front: beyond the front-left limit the rear-left takes the rest.
    front_only = tuning.replace(brake_split_front=1.0)
    side = limits[0] + 0.5 * limits[2]
    mz = 0.5 * vehicle.track_width_m * side
    f = aes.allocate_brakes(vehicle, front_only, mz, mu=0.3)
    assert f[0] == pytest.approx(limits[0]) and f[2] == pytest.approx(0.5 * limits[2])
    assert moment(vehicle, f) == pytest.approx(mz, rel=1e-12)
    # Beyond both wheels of the side: both at their limits, the moment short.
    f = aes.allocate_brakes(vehicle, tuning, -1e6, mu=0.3)
    np.testing.assert_allclose(f, [0.0, limits[1], 0.0, limits[3]], rtol=1e-12)
    assert moment(vehicle, f) > -1e6


def test_load_transfer_moves_the_limits(vehicle, tuning):
    rest = aes.wheel_force_limits(vehicle, mu=1.0)
    braking = aes.wheel_force_limits(vehicle, mu=1.0, accel_x_mps2=-6.0)
    left_turn = aes.wheel_force_limits(vehicle, mu=1.0, accel_y_mps2=4.0)
    m, h, l = vehicle.mass_kg, vehicle.cog_height_m, vehicle.wheelbase_m
    pitch = m * 6.0 * h / l / 2  # per wheel
    # Braking loads the front (as long as the actuator cap does not bind).
    uncapped = rest < vehicle.max_brake_force_per_wheel_n
    assert np.all((braking[:2] >= rest[:2]) | ~uncapped[:2])
    np.testing.assert_allclose(braking[2:], rest[2:] - pitch, rtol=1e-9)
    # A left turn loads the right wheels: less room on the left.
    assert left_turn[0] < rest[0] and left_turn[2] < rest[2]
    # No friction, no force; invalid arguments are refused with their name.
    assert np.all(aes.wheel_force_limits(vehicle, mu=0.0) == 0.0)
    assert np.all(aes.allocate_brakes(vehicle, tuning, 500.0, mu=0.0) == 0.0)
    for kwargs, field in (({"mu": -0.1}, "mu"), ({"accel_x_mps2": math.nan}, "accel_x_mps2"), ({"accel_y_mps2": math.inf}, "accel_y_mps2")):
        with pytest.raises(aes.InputError) as exc:
            aes.allocate_brakes(vehicle, tuning, 100.0, **kwargs)
        assert exc.value.field == field
    with pytest.raises(aes.InputError) as exc:
        aes.allocate_brakes(vehicle, tuning, math.nan)
    assert exc.value.field == "yaw_moment_nm"
    with pytest.raises(TypeError, match="tuning"):
        aes.allocate_brakes(vehicle, vehicle, 100.0)

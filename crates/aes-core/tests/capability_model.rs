#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::arithmetic_side_effects
)]
//! Capability estimation (paper §IV-A) checked against the models the
//! equations come from: force and moment balance for the axle loads and the
//! deceleration fixed point, and the steady state of the linear single-track
//! model (a 2×2 linear solve for side slip β and yaw rate r) for the steering
//! and differential-braking curvatures, the roll moment balance and an
//! independent bisection of the load-transfer fixed point for the
//! differential-braking moment, and the steady-state gain times the
//! actuator rate for the curvature rate.

use aes_core::capability::{
    axle_loads_n, curvature_rate_per_m_s, differential_braking_curvature_per_m,
    differential_braking_yaw_moment_nm, differential_braking_yaw_moment_with_load_transfer_nm,
    estimate_capabilities, friction_curvature_per_m, friction_limited_deceleration_mps2,
    inner_side_braking_yaw_moment_nm, lateral_load_transfer_n, max_deceleration_mps2,
    speed_after_prebraking_mps, steering_curvature_per_m, steering_curvature_rate_per_m_s,
    threshold_curvature_per_m, CapabilityInput, Scenario,
};
use aes_core::math::GRAVITY_MPS2;
use aes_core::{Tuning, Vehicle};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Steady state of the linear single-track model (positive stiffnesses):
///
/// m v r       = C_f (δ − β − a r/v) + C_r (−β + b r/v)
/// 0 = M + a C_f (δ − β − a r/v) − b C_r (−β + b r/v)
///
/// solved for (β, r) by Cramer's rule; returns the path curvature r/v.
fn single_track_steady_curvature(v: &Vehicle, speed: f64, delta: f64, moment: f64) -> f64 {
    let (m, a, b) = (v.mass_kg, v.cog_to_front_axle_m, v.cog_to_rear_axle_m);
    let (cf, cr) = (
        v.cornering_stiffness_front_n_per_rad,
        v.cornering_stiffness_rear_n_per_rad,
    );
    // A [β, r]ᵀ = rhs
    let a11 = cf + cr;
    let a12 = m * speed + (a * cf - b * cr) / speed;
    let a21 = a * cf - b * cr;
    let a22 = (a * a * cf + b * b * cr) / speed;
    let rhs1 = cf * delta;
    let rhs2 = a * cf * delta + moment;
    let det = a11 * a22 - a12 * a21;
    let r = (a11 * rhs2 - a21 * rhs1) / det;
    r / speed
}

fn random_vehicle(rng: &mut ChaCha8Rng) -> Vehicle {
    let mut v = Vehicle::passenger_car();
    v.mass_kg = rng.random_range(900.0..2600.0);
    let l = rng.random_range(2.3..3.2);
    let share = rng.random_range(0.4..0.65);
    v.cog_to_front_axle_m = l * (1.0 - share);
    v.cog_to_rear_axle_m = l * share;
    v.cog_height_m = rng.random_range(0.4..0.8);
    v.cornering_stiffness_front_n_per_rad = rng.random_range(60_000.0..180_000.0);
    v.cornering_stiffness_rear_n_per_rad = rng.random_range(60_000.0..220_000.0);
    v.length_m = l + 2.0;
    v.front_overhang_m = 0.9;
    v.max_brake_force_per_wheel_n = 50_000.0;
    v.validate().unwrap();
    v
}

#[test]
fn axle_loads_satisfy_force_and_moment_balance() {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    for _ in 0..500 {
        let v = random_vehicle(&mut rng);
        let ax = rng.random_range(-9.0..3.0);
        let (f, r) = axle_loads_n(&v, ax);
        let m = v.mass_kg;
        let (a, b, h, l) = (
            v.cog_to_front_axle_m,
            v.cog_to_rear_axle_m,
            v.cog_height_m,
            v.wheelbase_m(),
        );
        // Vertical force balance.
        assert!((f + r - m * GRAVITY_MPS2).abs() < 1e-6);
        // Pitch moments about the rear contact point: F_n,f·l − m g b + m a_x h = 0
        // (the inertial force −m a_x acts at height h).
        assert!((f * l - m * GRAVITY_MPS2 * b + m * ax * h).abs() < 1e-6 * m);
        // …and about the CoG, with the tyre forces m a_x at the ground:
        // F_n,f a − F_n,r b − (m a_x) h = 0 (front positive nose-down).
        assert!((f * a - r * b + m * ax * h).abs() < 1e-6 * m);
    }
    // Statically the front axle carries m g b / l (not the paper's a/(a+b)):
    // the preset has b > a, so the front carries more.
    let v = Vehicle::passenger_car();
    let (f, r) = axle_loads_n(&v, 0.0);
    assert!(f > r);
    assert!((f - v.static_front_axle_load_n()).abs() < 1e-9);
    // Braking moves load to the front.
    assert!(axle_loads_n(&v, -5.0).0 > f);
}

#[test]
fn max_deceleration_is_the_load_transfer_fixed_point() {
    let v = Vehicle::passenger_car();
    // μ = S = 1 ⇒ −g whatever the geometry.
    assert!((max_deceleration_mps2(&v, 1.0, 1.0, 1.0, 1.0) + GRAVITY_MPS2).abs() < 1e-12);
    let mut rng = ChaCha8Rng::seed_from_u64(2);
    for _ in 0..500 {
        let veh = random_vehicle(&mut rng);
        let (mf, mr) = (rng.random_range(0.1..1.2), rng.random_range(0.1..1.2));
        let (sf, sr) = (rng.random_range(0.0..1.0), rng.random_range(0.0..1.0));
        let ax = max_deceleration_mps2(&veh, mf, mr, sf, sr);
        assert!(ax <= 0.0);
        // Newton: m a_x = −(μ_f S_f F_n,f(a_x) + μ_r S_r F_n,r(a_x)).
        let (f, r) = axle_loads_n(&veh, ax);
        let force = mf * sf * f + mr * sr * r;
        assert!(
            (veh.mass_kg * ax + force).abs() < 1e-6 * veh.mass_kg,
            "ax {ax} force {force}"
        );
        // The paper's version: loads at the *measured* a_x = 0.
        let (f0, r0) = axle_loads_n(&veh, 0.0);
        let paper = -(mf * sf * f0 + mr * sr * r0) / veh.mass_kg;
        if (mf * sf - mr * sr).abs() > 0.2 {
            assert!((paper - ax).abs() > 1e-3, "fixed point should differ");
        }
    }
    // Failed front brakes: only the rear, which unloads when braking.
    let ax = friction_limited_deceleration_mps2(&v, 1.0, 1.0, 0.0, 1.0);
    let (_, r) = axle_loads_n(&v, ax);
    assert!((v.mass_kg * ax + r).abs() < 1e-6);
    assert!(ax > -0.5 * GRAVITY_MPS2);
}

#[test]
fn steering_curvature_matches_single_track_steady_state() {
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut checked = 0;
    for _ in 0..2000 {
        let veh = random_vehicle(&mut rng);
        let speed = rng.random_range(1.0..40.0);
        // Skip oversteering cars at or beyond their critical speed (no steady
        // state; the implementation floors the denominator there).
        let k = veh.understeer_gradient_rad_per_mps2();
        if veh.wheelbase_m() + k * speed * speed < 0.2 * veh.wheelbase_m() {
            continue;
        }
        let delta = veh.max_road_wheel_angle_rad;
        let reference = single_track_steady_curvature(&veh, speed, delta, 0.0);
        let rho = steering_curvature_per_m(&veh, speed);
        assert!(
            (rho - reference).abs() <= 1e-9 * reference.abs(),
            "v={speed} rho={rho} ref={reference}"
        );
        checked += 1;
    }
    assert!(checked > 1500);
    // The paper's K_us = (m/l)(b/C_f + a/C_r) with K v²/g is far off.
    let veh = Vehicle::passenger_car();
    let (m, a, b, l) = (
        veh.mass_kg,
        veh.cog_to_front_axle_m,
        veh.cog_to_rear_axle_m,
        veh.wheelbase_m(),
    );
    let kus_paper = m / l
        * (b / veh.cornering_stiffness_front_n_per_rad
            + a / veh.cornering_stiffness_rear_n_per_rad);
    let paper = veh.max_road_wheel_angle_rad / (l + kus_paper * 400.0 / GRAVITY_MPS2);
    let reference = single_track_steady_curvature(&veh, 20.0, veh.max_road_wheel_angle_rad, 0.0);
    assert!((paper - reference).abs() > 0.05 * reference);
    // Standstill: the kinematic δ_max / l.
    assert!((steering_curvature_per_m(&veh, 0.0) - veh.max_road_wheel_angle_rad / l).abs() < 1e-15);
}

#[test]
fn differential_braking_curvature_matches_single_track_steady_state() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for _ in 0..2000 {
        let veh = random_vehicle(&mut rng);
        let speed = rng.random_range(1.0..40.0);
        let (a, b) = (veh.cog_to_front_axle_m, veh.cog_to_rear_axle_m);
        let (cf, cr) = (
            veh.cornering_stiffness_front_n_per_rad,
            veh.cornering_stiffness_rear_n_per_rad,
        );
        let l = veh.wheelbase_m();
        let den = cf * cr * l * l - veh.mass_kg * speed * speed * (a * cf - b * cr);
        if den < 0.2 * cf * cr * l * l {
            continue;
        }
        let moment = rng.random_range(100.0..8000.0);
        let reference = single_track_steady_curvature(&veh, speed, 0.0, moment);
        let rho = differential_braking_curvature_per_m(&veh, speed, moment);
        assert!(
            (rho - reference).abs() <= 1e-9 * reference.abs(),
            "v={speed} rho={rho} ref={reference}"
        );
    }
    // The paper's eq. (capability2) for the preset at 20 m/s, μ = 1: no l²
    // and the speed term flipped — orders of magnitude off.
    let veh = Vehicle::passenger_car();
    let (m, a, b, w) = (
        veh.mass_kg,
        veh.cog_to_front_axle_m,
        veh.cog_to_rear_axle_m,
        veh.track_width_m,
    );
    let (cf, cr) = (
        veh.cornering_stiffness_front_n_per_rad,
        veh.cornering_stiffness_rear_n_per_rad,
    );
    let v = 20.0;
    let paper =
        w * (cf + cr) * m * GRAVITY_MPS2 / (4.0 * (cf * cr - m * v * v * (b * cr - a * cf)));
    let moment = w * m * GRAVITY_MPS2 / 4.0;
    let reference = single_track_steady_curvature(&veh, v, 0.0, moment);
    assert!((paper - reference).abs() > 0.5 * reference);
    // Paper's denominator vanishes at a finite speed for this understeering car.
    let v_singular = (cf * cr / (m * (b * cr - a * cf))).sqrt();
    assert!(v_singular > 5.0 && v_singular < 15.0, "{v_singular}");
}

#[test]
fn yaw_moment_is_paper_numerator_for_equal_friction() {
    let veh = Vehicle::passenger_car();
    let (f, r) = axle_loads_n(&veh, 0.0);
    for mu in [0.3, 0.7, 1.0] {
        let m = differential_braking_yaw_moment_nm(&veh, f, r, mu, mu, 1.0, 1.0);
        let paper = veh.track_width_m * mu * veh.mass_kg * GRAVITY_MPS2 / 4.0;
        assert!((m - paper).abs() < 1e-9 * paper);
    }
    // A failed rear brake halves… no: removes the rear wheel's share.
    let m_front_only = differential_braking_yaw_moment_nm(&veh, f, r, 1.0, 1.0, 1.0, 0.0);
    assert!((m_front_only - 0.5 * veh.track_width_m * 0.5 * f).abs() < 1e-9);
}

#[test]
fn combined_is_steering_plus_differential_and_superposition_holds() {
    // The overlay-limited car of the lane-change scenarios (δ_max 0.0375 rad):
    // there the steering alone stays below the friction limit, so the sum and
    // the load transfer of its total lateral acceleration both matter.
    let mut veh = Vehicle::passenger_car();
    veh.max_road_wheel_angle_rad = 0.0375;
    let mut t = Tuning::standard();
    // Lift the threshold table out of the way to see the raw sum.
    for p in t.lateral_accel_threshold.iter_mut() {
        p.lateral_accel_mps2 = 30.0;
    }
    let speed = 18.0;
    let caps = estimate_capabilities(&veh, &t, &CapabilityInput::nominal(speed)).unwrap();
    let s = caps.get(Scenario::Steering);
    let d = caps.get(Scenario::Differential);
    let c = caps.get(Scenario::Combined);
    assert!((c.curvature_steering_per_m - s.curvature_steering_per_m).abs() < 1e-15);
    let sum = c.curvature_steering_per_m + c.curvature_differential_per_m;
    assert!((c.max_curvature_per_m - sum.min(c.curvature_friction_per_m)).abs() < 1e-15);
    // The friction circle with the differential braking's force is inside
    // the circle without it (issue 12: braking the inner wheels costs grip).
    assert!(
        c.curvature_friction_per_m
            <= t.max_friction_utilisation * GRAVITY_MPS2 / (speed * speed) + 1e-15
    );
    // The steering's own lateral acceleration unloads the braked inner
    // wheels further: less differential curvature than braking alone …
    assert!(
        c.curvature_differential_per_m < 0.9 * d.curvature_differential_per_m,
        "{} vs {}",
        c.curvature_differential_per_m,
        d.curvature_differential_per_m
    );
    // … but the sum still grows (d(sum)/dρ_s = 1/(1 + k v² G) > 0).
    assert!(
        sum > s
            .curvature_steering_per_m
            .max(d.curvature_differential_per_m)
    );
    // Superposition in the linear model: δ_max and the combined moment
    // together give the sum; that moment is the fixed point at the total a_y.
    let m = moment_fixed_point_reference(
        &veh,
        0.0,
        1.0,
        1.0,
        1.0,
        1.0,
        speed,
        s.curvature_steering_per_m,
        30.0,
    );
    let both = single_track_steady_curvature(&veh, speed, veh.max_road_wheel_angle_rad, m);
    assert!((both - sum).abs() < 1e-9 * sum, "{both} vs {sum}");
}

/// Inner-side brake moment of the model, written out independently: the
/// inner wheels carry F_n/2 − ΔF with ΔF from the roll moment balance
/// (shared b : a between the axles), each brakes with S·min(μ F_z, F_max),
/// lever w/2.
#[allow(clippy::too_many_arguments)]
fn inner_moment_reference(
    v: &Vehicle,
    accel_x: f64,
    mu_f: f64,
    mu_r: f64,
    s_f: f64,
    s_r: f64,
    ay: f64,
) -> f64 {
    let (m, a, b, h, w) = (
        v.mass_kg,
        v.cog_to_front_axle_m,
        v.cog_to_rear_axle_m,
        v.cog_height_m,
        v.track_width_m,
    );
    let l = a + b;
    let front = m * (GRAVITY_MPS2 * b - h * accel_x) / l;
    let rear = m * GRAVITY_MPS2 - front;
    // Roll: m a_y h = w (ΔF_f + ΔF_r), ΔF_f : ΔF_r = b : a.
    let transfer = m * ay * h / w;
    let fi = (0.5 * front - transfer * b / l).max(0.0);
    let ri = (0.5 * rear - transfer * a / l).max(0.0);
    let fmax = v.max_brake_force_per_wheel_n;
    0.5 * w * (s_f * (mu_f * fi).min(fmax) + s_r * (mu_r * ri).min(fmax))
}

/// The moment fixed point M = M_in(a_y(M)), a_y = min(v²(ρ_s + ρ(M)), cap)
/// with ρ(M) from the Cramer solve of the single-track steady state, by
/// plain bisection on the residual (independent of the implementation's
/// closed form).
#[allow(clippy::too_many_arguments)]
fn moment_fixed_point_reference(
    v: &Vehicle,
    accel_x: f64,
    mu_f: f64,
    mu_r: f64,
    s_f: f64,
    s_r: f64,
    speed: f64,
    rho_s: f64,
    ay_cap: f64,
) -> f64 {
    let ay_of = |moment: f64| {
        let rho = if speed > 0.0 {
            single_track_steady_curvature(v, speed, 0.0, moment)
        } else {
            0.0
        };
        (speed * speed * (rho_s + rho)).min(ay_cap)
    };
    let residual = |moment: f64| {
        inner_moment_reference(v, accel_x, mu_f, mu_r, s_f, s_r, ay_of(moment)) - moment
    };
    let (mut lo, mut hi) = (0.0, 1.0e6);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if residual(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

#[test]
fn lateral_load_transfer_satisfies_the_roll_moment_balance() {
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    for _ in 0..500 {
        let v = random_vehicle(&mut rng);
        let ay = rng.random_range(-10.0..10.0);
        let (df, dr) = lateral_load_transfer_n(&v, ay);
        // Roll moments about the CoG projection: the inertial force m a_y at
        // height h against the load differences 2ΔF on the lever w/2.
        assert!(
            (v.track_width_m * (df + dr) - v.mass_kg * ay * v.cog_height_m).abs()
                < 1e-9 * v.mass_kg
        );
        // Shared like the static axle loads (b : a), as in the double-track plant.
        assert!((df * v.cog_to_front_axle_m - dr * v.cog_to_rear_axle_m).abs() < 1e-9 * v.mass_kg);
        assert!(df.signum() == ay.signum() || ay == 0.0);
    }
    // The inner-side moment at a_y is the static moment with the transferred
    // load removed from the braked wheels.
    let v = Vehicle::passenger_car();
    let (f, r) = axle_loads_n(&v, 0.0);
    for ay in [0.0, 2.0, 5.0, 9.0] {
        let m = inner_side_braking_yaw_moment_nm(&v, f, r, 1.0, 1.0, 1.0, 1.0, ay);
        let reference = inner_moment_reference(&v, 0.0, 1.0, 1.0, 1.0, 1.0, ay);
        assert!((m - reference).abs() < 1e-9 * reference.max(1.0));
    }
    assert_eq!(
        inner_side_braking_yaw_moment_nm(&v, f, r, 1.0, 1.0, 1.0, 1.0, 0.0),
        differential_braking_yaw_moment_nm(&v, f, r, 1.0, 1.0, 1.0, 1.0)
    );
}

#[test]
fn differential_braking_moment_is_the_load_transfer_fixed_point() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut saturated_or_lifted = 0;
    for i in 0..2000 {
        let mut veh = random_vehicle(&mut rng);
        // Every third car with weak brakes (the actuator-limited branch).
        if i % 3 == 0 {
            veh.max_brake_force_per_wheel_n = rng.random_range(1000.0..5000.0);
        }
        let speed = rng.random_range(0.0..40.0);
        let (a, b) = (veh.cog_to_front_axle_m, veh.cog_to_rear_axle_m);
        let (cf, cr) = (
            veh.cornering_stiffness_front_n_per_rad,
            veh.cornering_stiffness_rear_n_per_rad,
        );
        let l = veh.wheelbase_m();
        let den = cf * cr * l * l - veh.mass_kg * speed * speed * (a * cf - b * cr);
        if den < 0.2 * cf * cr * l * l {
            continue; // oversteering beyond the floor: no steady state to compare with
        }
        let ax = rng.random_range(-9.0..1.0);
        let (mu_f, mu_r) = (rng.random_range(0.1..1.2), rng.random_range(0.1..1.2));
        let (s_f, s_r) = (rng.random_range(0.0..1.0), rng.random_range(0.0..1.0));
        let rho_s = if i % 2 == 0 {
            0.0
        } else {
            rng.random_range(0.0..0.05)
        };
        let cap = rng.random_range(2.0..12.0);
        let (f, r) = axle_loads_n(&veh, ax);
        let m = differential_braking_yaw_moment_with_load_transfer_nm(
            &veh, f, r, mu_f, mu_r, s_f, s_r, speed, rho_s, cap,
        );
        assert!(m.is_finite() && m >= 0.0);
        let reference =
            moment_fixed_point_reference(&veh, ax, mu_f, mu_r, s_f, s_r, speed, rho_s, cap);
        let scale = differential_braking_yaw_moment_nm(&veh, f, r, mu_f, mu_r, s_f, s_r).max(1.0);
        assert!(
            (m - reference).abs() < 1e-6 * scale,
            "v={speed} rho_s={rho_s} M={m} reference={reference}"
        );
        // The fixed point itself: the inner wheels at the a_y M produces
        // deliver M.
        let ay = (speed
            * speed
            * (rho_s + single_track_steady_curvature(&veh, speed.max(1e-9), 0.0, m)))
        .min(cap);
        let delivered = inner_moment_reference(&veh, ax, mu_f, mu_r, s_f, s_r, ay);
        assert!((delivered - m).abs() < 1e-6 * scale, "{delivered} vs {m}");
        let fmax = veh.max_brake_force_per_wheel_n;
        let transfer = veh.mass_kg * ay * veh.cog_height_m / veh.track_width_m;
        if 0.5 * f - transfer * b / l < 0.0
            || 0.5 * r - transfer * a / l < 0.0
            || mu_f * (0.5 * f - transfer * b / l) > fmax
            || mu_r * (0.5 * r - transfer * a / l) > fmax
        {
            saturated_or_lifted += 1;
        }
    }
    assert!(saturated_or_lifted > 200, "{saturated_or_lifted}");
}

#[test]
fn load_transfer_moment_closed_form_for_equal_friction() {
    // M = (w μ m g / 4) / (1 + μ m h v² G / 2), G = ρ per N·m of the
    // single-track steady state.
    let veh = Vehicle::passenger_car();
    let (m, h, w) = (veh.mass_kg, veh.cog_height_m, veh.track_width_m);
    let (f, r) = axle_loads_n(&veh, 0.0);
    for mu in [0.3, 0.7, 1.0, 1.2] {
        let mut previous = f64::INFINITY;
        for speed in [0.0, 5.0, 10.0, 18.0, 25.0, 35.0] {
            let g = if speed > 0.0 {
                single_track_steady_curvature(&veh, speed, 0.0, 1.0)
            } else {
                0.0
            };
            let expected =
                (w * mu * m * GRAVITY_MPS2 / 4.0) / (1.0 + mu * m * h * speed * speed * g / 2.0);
            let got = differential_braking_yaw_moment_with_load_transfer_nm(
                &veh, f, r, mu, mu, 1.0, 1.0, speed, 0.0, 100.0,
            );
            assert!(
                (got - expected).abs() < 1e-9 * expected,
                "μ {mu} v {speed}: {got} vs {expected}"
            );
            // Never more than the paper's static w μ m g / 4; less with speed.
            assert!(got <= w * mu * m * GRAVITY_MPS2 / 4.0 * (1.0 + 1e-12));
            assert!(got < previous || speed == 0.0);
            previous = got;
        }
    }
    // At 65 km/h on μ = 1.2 the braked side keeps only ≈ 77 % of the static
    // moment (the a_y of the turn moves ≈ 2.3 kN to the outer wheels).
    let at_65 = differential_braking_yaw_moment_with_load_transfer_nm(
        &veh, f, r, 1.2, 1.2, 1.0, 1.0, 18.06, 0.0, 100.0,
    );
    let static_moment = differential_braking_yaw_moment_nm(&veh, f, r, 1.2, 1.2, 1.0, 1.0);
    assert!(
        (0.7..0.85).contains(&(at_65 / static_moment)),
        "{}",
        at_65 / static_moment
    );
}

#[test]
fn load_transfer_moment_edge_cases() {
    let veh = Vehicle::passenger_car();
    let (f, r) = axle_loads_n(&veh, 0.0);
    let static_moment = differential_braking_yaw_moment_nm(&veh, f, r, 1.0, 1.0, 1.0, 1.0);
    // Standstill and tiny speeds: the static moment, finite.
    for speed in [0.0, 1e-300, 1e-9] {
        let m = differential_braking_yaw_moment_with_load_transfer_nm(
            &veh, f, r, 1.0, 1.0, 1.0, 1.0, speed, 0.0, 100.0,
        );
        assert!(
            (m - static_moment).abs() < 1e-9 * static_moment,
            "{speed}: {m}"
        );
    }
    // Steering alone beyond the lift-off a_y: inner wheels unloaded, no moment.
    let lift_ay = f
        / 2.0
        / (veh.mass_kg * veh.cog_height_m * veh.cog_to_rear_axle_m
            / (veh.wheelbase_m() * veh.track_width_m));
    let rho_s = 1.5 * lift_ay / 400.0;
    assert_eq!(
        differential_braking_yaw_moment_with_load_transfer_nm(
            &veh, f, r, 1.0, 1.0, 1.0, 1.0, 20.0, rho_s, 100.0
        ),
        0.0
    );
    // … unless the reachable a_y is capped below it (the friction limit).
    let capped = differential_braking_yaw_moment_with_load_transfer_nm(
        &veh, f, r, 1.0, 1.0, 1.0, 1.0, 20.0, rho_s, 9.0,
    );
    let expected = inner_moment_reference(&veh, 0.0, 1.0, 1.0, 1.0, 1.0, 9.0);
    assert!((capped - expected).abs() < 1e-6 * static_moment && capped > 0.0);
    // No friction or no brakes: nothing.
    assert_eq!(
        differential_braking_yaw_moment_with_load_transfer_nm(
            &veh, f, r, 0.0, 0.0, 1.0, 1.0, 20.0, 0.0, 100.0
        ),
        0.0
    );
    assert_eq!(
        differential_braking_yaw_moment_with_load_transfer_nm(
            &veh, f, r, 1.0, 1.0, 0.0, 0.0, 20.0, 0.0, 100.0
        ),
        0.0
    );
    // Weak brakes that saturate even on the unloaded inner wheels: the
    // actuator moment, whatever the transfer.
    let mut weak = veh;
    weak.max_brake_force_per_wheel_n = 1500.0;
    let m = differential_braking_yaw_moment_with_load_transfer_nm(
        &weak, f, r, 1.0, 1.0, 1.0, 1.0, 20.0, 0.0, 100.0,
    );
    assert!((m - 0.5 * weak.track_width_m * 3000.0).abs() < 1e-6, "{m}");
}

#[test]
fn curvature_rate_is_bounded_by_the_steering_actuator() {
    let tuning = Tuning::standard();
    let mut rng = ChaCha8Rng::seed_from_u64(8);
    let (mut bound, mut constant) = (0, 0);
    for _ in 0..1000 {
        let mut veh = random_vehicle(&mut rng);
        veh.max_road_wheel_rate_radps = rng.random_range(0.1..1.5);
        let speed = rng.random_range(1.0..40.0);
        let l = veh.wheelbase_m();
        if l + veh.understeer_gradient_rad_per_mps2() * speed * speed < 0.2 * l {
            continue;
        }
        let caps = estimate_capabilities(&veh, &tuning, &CapabilityInput::nominal(speed)).unwrap();
        for c in &caps.scenarios {
            let rate = c.max_curvature_rate_per_m_s;
            if c.scenario.steering() && !c.scenario.differential_braking() {
                // d/dt of the steady state at the largest road-wheel rate: by
                // linearity, the steady curvature of δ = δ̇_max·(1 s).
                let actuator = if c.speed_mps > 0.0 {
                    single_track_steady_curvature(
                        &veh,
                        c.speed_mps,
                        veh.max_road_wheel_rate_radps,
                        0.0,
                    )
                } else {
                    veh.max_road_wheel_rate_radps / l
                };
                let expected = actuator.min(tuning.max_curvature_rate_per_m_s);
                assert!(
                    (rate - expected).abs() <= 1e-9 * expected,
                    "{c:?}: {rate} vs {expected}"
                );
                if actuator < tuning.max_curvature_rate_per_m_s {
                    bound += 1;
                } else {
                    constant += 1;
                }
            } else {
                // Differential braking: the brake actuator is a lag without a
                // rate limit, the tuning constant stays.
                assert_eq!(rate, tuning.max_curvature_rate_per_m_s);
            }
        }
    }
    assert!(bound > 200 && constant > 200, "{bound} {constant}");
    // The lane-change overlay (0.2 rad/s) at 65 km/h: 0.2 / 4.08 m ≈ 0.049.
    let mut overlay = Vehicle::passenger_car();
    overlay.max_road_wheel_rate_radps = 0.2;
    let r = steering_curvature_rate_per_m_s(&overlay, 65.0 / 3.6);
    assert!((r - 0.049).abs() < 0.001, "{r}");
    let caps =
        estimate_capabilities(&overlay, &tuning, &CapabilityInput::nominal(65.0 / 3.6)).unwrap();
    assert_eq!(caps.get(Scenario::Steering).max_curvature_rate_per_m_s, r);
    assert_eq!(
        curvature_rate_per_m_s(&overlay, &tuning, Scenario::Combined, 18.0),
        0.2
    );
}

#[test]
fn saturation_by_friction_and_by_threshold() {
    let veh = Vehicle::passenger_car();
    let tuning = Tuning::standard();
    // Wet road, 25 m/s: friction 0.3 g / v² binds below the 7.5 m/s² threshold.
    let mut input = CapabilityInput::nominal(25.0);
    input.mu_front = 0.3;
    input.mu_rear = 0.4;
    let caps = estimate_capabilities(&veh, &tuning, &input).unwrap();
    // Without braking the friction circle is η·min(μ_f, μ_r)·g/v² (issue 12:
    // the margin η = max_friction_utilisation); with differential braking
    // it is smaller.
    let eta = tuning.max_friction_utilisation;
    let s = caps.get(Scenario::Steering);
    assert!(
        (s.curvature_friction_per_m - eta * 0.3 * GRAVITY_MPS2 / 625.0).abs() < 1e-15,
        "{s:?}"
    );
    assert_eq!(s.max_curvature_per_m, s.curvature_friction_per_m);
    let c = caps.get(Scenario::Combined);
    assert!(c.curvature_friction_per_m <= s.curvature_friction_per_m);
    assert_eq!(c.max_curvature_per_m, c.curvature_friction_per_m);
    assert!(c.curvature_steering_per_m > c.max_curvature_per_m);
    // Dry road at 25 m/s: the threshold table (7.5 m/s² at 25 m/s) binds.
    let caps = estimate_capabilities(&veh, &tuning, &CapabilityInput::nominal(25.0)).unwrap();
    let c = caps.get(Scenario::Steering);
    assert!((c.curvature_threshold_per_m - 7.5 / 625.0).abs() < 1e-12);
    assert!((threshold_curvature_per_m(&tuning, 25.0) - 7.5 / 625.0).abs() < 1e-12);
    assert_eq!(c.max_curvature_per_m, c.curvature_threshold_per_m);
    // Lateral acceleration never exceeds min(η max(μ_f, μ_r) g, threshold).
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..1000 {
        let mut i = CapabilityInput::nominal(rng.random_range(0.0..50.0));
        i.mu_front = rng.random_range(0.0..1.2);
        i.mu_rear = rng.random_range(0.0..1.2);
        let caps = estimate_capabilities(&veh, &tuning, &i).unwrap();
        for c in &caps.scenarios {
            let ay = c.max_curvature_per_m * c.speed_mps * c.speed_mps;
            // With differential braking the yaw moment can shift lateral
            // force onto the axle with more grip, so the bound is η times
            // the better μ (both the same: η μ g).
            let limit =
                (tuning.max_friction_utilisation * i.mu_front.max(i.mu_rear) * GRAVITY_MPS2)
                    .min(tuning.lateral_accel_threshold_at(c.speed_mps));
            assert!(ay <= limit * (1.0 + 1e-12) + 1e-12, "{c:?}");
        }
    }
    assert!((friction_curvature_per_m(1.0, 0.5, 10.0) - 0.5 * GRAVITY_MPS2 / 100.0).abs() < 1e-15);
}

#[test]
fn prebraking_scenarios_slow_down_first() {
    let veh = Vehicle::passenger_car();
    let tuning = Tuning::standard();
    let caps = estimate_capabilities(&veh, &tuning, &CapabilityInput::nominal(20.0)).unwrap();
    for c in &caps.scenarios {
        if c.scenario.pre_braking() {
            assert_eq!(c.decel_mps2, caps.max_decel_mps2);
            let expected = 20.0 + caps.max_decel_mps2 * tuning.prebrake_time_s;
            assert!((c.speed_mps - expected).abs() < 1e-12);
            assert!(c.speed_mps < 20.0);
        } else {
            assert_eq!(c.decel_mps2, 0.0);
            assert_eq!(c.speed_mps, 20.0);
        }
    }
    // Lower speed ⇒ more curvature for the same scenario kind.
    assert!(
        caps.get(Scenario::PrebrakeSteering).max_curvature_per_m
            > caps.get(Scenario::Steering).max_curvature_per_m
    );
    // At 1 m/s the car stops within t_pb: speed clamps at 0.
    let caps = estimate_capabilities(&veh, &tuning, &CapabilityInput::nominal(1.0)).unwrap();
    assert_eq!(caps.get(Scenario::PrebrakeCombined).speed_mps, 0.0);
    assert_eq!(speed_after_prebraking_mps(1.0, -GRAVITY_MPS2, 0.2), 0.0);
}

#[test]
fn zero_and_tiny_speed_are_finite() {
    let veh = Vehicle::passenger_car();
    let tuning = Tuning::standard();
    for speed in [0.0, 1e-300, 1e-9, 1e-3, 0.5] {
        let caps = estimate_capabilities(&veh, &tuning, &CapabilityInput::nominal(speed)).unwrap();
        for c in &caps.scenarios {
            for x in [
                c.max_curvature_per_m,
                c.curvature_steering_per_m,
                c.curvature_differential_per_m,
                c.curvature_friction_per_m,
                c.curvature_threshold_per_m,
                c.speed_mps,
            ] {
                assert!(x.is_finite() && x >= 0.0, "{c:?}");
            }
        }
        let s = caps.get(Scenario::Steering);
        // Steering-only near standstill: the kinematic δ_max / l (K v² ≪ l).
        let kinematic = veh.max_road_wheel_angle_rad / veh.wheelbase_m();
        assert!((s.max_curvature_per_m - kinematic).abs() < 1e-3 * kinematic);
        assert!(s.max_curvature_per_m <= kinematic);
    }
}

#[test]
fn six_scenarios_in_table_order_with_flags() {
    // Table I: (long. braking, steering, diff. braking).
    let table = [
        (true, true, false),
        (true, false, true),
        (true, true, true),
        (false, true, false),
        (false, false, true),
        (false, true, true),
    ];
    let caps = estimate_capabilities(
        &Vehicle::passenger_car(),
        &Tuning::standard(),
        &CapabilityInput::nominal(15.0),
    )
    .unwrap();
    for (i, (c, flags)) in caps.scenarios.iter().zip(table).enumerate() {
        let s = c.scenario;
        assert_eq!(usize::from(s.number()), i + 1);
        assert_eq!(
            (s.pre_braking(), s.steering(), s.differential_braking()),
            flags
        );
        assert_eq!(c.curvature_steering_per_m > 0.0, flags.1);
        assert_eq!(c.curvature_differential_per_m > 0.0, flags.2);
        assert_eq!(c.decel_mps2 < 0.0, flags.0);
    }
}

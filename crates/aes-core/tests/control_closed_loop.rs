#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::arithmetic_side_effects
)]
//! Motion control (paper §IV-G) checked against the models it comes from:
//!
//! - pole placement: eigenvalues of A + B·K (nalgebra's Schur decomposition,
//!   used only here) equal {σ1, σ2, σ1^v, σ2^v} in every mode, on a fine speed
//!   grid, for the preset and random plausible vehicles; the paper's
//!   closed-form gains are transcribed and checked the same way;
//! - feed-forward and sideslip compensation: the linear error model simulated
//!   with RK4 on a circle converges to y_e = 0 (and does not without the
//!   compensation, by exactly the predicted offset);
//! - brake allocation against the paper's moment equation;
//! - the full `MotionController::step` closing the loop around a simulated
//!   linear single-track vehicle on a lane-change path, in each mode;
//! - robustness: every output finite for arbitrary (NaN, ∞) inputs.

use aes_core::control::allocation::{yaw_moment_of_forces_nm, FL, FR, RL, RR};
use aes_core::control::controller::{active_mode, STEERING_ACTUATOR_TIME_CONSTANT_S};
use aes_core::control::gains::input_direction;
use aes_core::control::model::{error_model, single_track};
use aes_core::control::{
    allocate_brakes, feedforward, lateral_gains, steady_state_sideslip_rad, wheel_force_limits_n,
    ControlInput, ControlMode, ControlOutput, ControllerState, MotionController, Pose2,
};
use aes_core::path::PathSample;
use aes_core::{Tuning, Vehicle};
use aes_testkit::paths::LaneChange;
use aes_testkit::strategies::control_mode;
use nalgebra::{Complex, Matrix2, Matrix4};
use proptest::prelude::*;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const MODES: [ControlMode; 3] = [
    ControlMode::Steering,
    ControlMode::Braking,
    ControlMode::Combined,
];

// ---------------------------------------------------------------- helpers

fn random_vehicle(rng: &mut ChaCha8Rng) -> Vehicle {
    let mut v = Vehicle::passenger_car();
    v.mass_kg = rng.random_range(900.0..2800.0);
    let l = rng.random_range(2.3..3.3);
    let rear_share = rng.random_range(0.4..0.65); // static load share of the front axle
    v.cog_to_front_axle_m = l * (1.0 - rear_share);
    v.cog_to_rear_axle_m = l * rear_share;
    v.yaw_inertia_kgm2 =
        v.mass_kg * v.cog_to_front_axle_m * v.cog_to_rear_axle_m * rng.random_range(0.8..1.25);
    v.cog_height_m = rng.random_range(0.4..0.8);
    v.track_width_m = rng.random_range(1.4..1.8);
    v.cornering_stiffness_front_n_per_rad = rng.random_range(60_000.0..200_000.0);
    v.cornering_stiffness_rear_n_per_rad = rng.random_range(60_000.0..250_000.0);
    v.length_m = l + 2.0;
    v.front_overhang_m = 0.9;
    v.validate().unwrap();
    v
}

fn closed_loop_matrix(v: &Vehicle, u: f64, k: &[[f64; 4]; 2]) -> Matrix4<f64> {
    let em = error_model(v, u).unwrap();
    Matrix4::from_fn(|i, j| em.a[i][j] + em.b[i][0] * k[0][j] + em.b[i][1] * k[1][j])
}

fn vehicle_poles(v: &Vehicle, u: f64) -> [Complex<f64>; 2] {
    let st = single_track(v, u).unwrap();
    let m = Matrix2::new(st.a[0][0], st.a[0][1], st.a[1][0], st.a[1][1]);
    let e = m.complex_eigenvalues();
    [e[0], e[1]]
}

/// Largest relative distance between the eigenvalues of `m` and `want`
/// after a greedy nearest matching.
fn pole_mismatch(m: &Matrix4<f64>, want: &[Complex<f64>; 4]) -> f64 {
    let mut got: Vec<Complex<f64>> = m.complex_eigenvalues().iter().copied().collect();
    let mut worst: f64 = 0.0;
    for w in want {
        let (idx, d) = got
            .iter()
            .enumerate()
            .map(|(i, g)| (i, (g - w).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        worst = worst.max(d / w.norm().max(1e-9));
        got.remove(idx);
    }
    worst
}

fn designed_poles(v: &Vehicle, u: f64, poles: [f64; 2]) -> [Complex<f64>; 4] {
    let [p1, p2] = vehicle_poles(v, u);
    [
        Complex::new(poles[0], 0.0),
        Complex::new(poles[1], 0.0),
        p1,
        p2,
    ]
}

/// The paper's closed-form gains, transcribed literally; `cf`, `cr` are the
/// paper's (negative) stiffnesses. Its k_Dy^M and k_ψ^M denominators
/// `{u(C_f+C_r)}^2`, `{u^2(C_f+C_r)}^2` are read as u·(C_f+C_r)² and
/// u²·(C_f+C_r)², the only dimensionally consistent reading.
fn paper_gains(v: &Vehicle, u: f64, poles: [f64; 2], cf: f64, cr: f64) -> [[f64; 4]; 2] {
    let (m, i, a, b, l) = (
        v.mass_kg,
        v.yaw_inertia_kgm2,
        v.cog_to_front_axle_m,
        v.cog_to_rear_axle_m,
        v.wheelbase_m(),
    );
    let s = poles[0] + poles[1];
    let p = poles[0] * poles[1];
    let sc = cf + cr;
    let mu = a * cf - b * cr;
    let ky_d = (l / (u * u) + m * mu / (l * cf * cr)) * p;
    let kdy_d = -m * mu / (l * cf * cr) * s - m * a / (cr * u) * p;
    let kpsi_d = -l / u * s - (sc * i / (cf * cr * l) + b * l / (u * u)) * p;
    let kdpsi_d = sc * i / (cf * cr * l) * s + i / (cr * u) * p;
    let ky_m = (cf * cr * l * l / (u * u * sc) + m * mu / sc) * p;
    let kdy_m = -m * cf * cr * l * l / (u * sc * sc) * p + (m * l * cf / sc - m * b) * s;
    let kpsi_m =
        cf * cr * l * l / (u * sc) * s + (i - cf * cr * l * l * mu / (u * u * sc * sc)) * p;
    let kdpsi_m = -i * s;
    [
        [ky_d, kdy_d, kpsi_d, kdpsi_d],
        [ky_m, kdy_m, kpsi_m, kdpsi_m],
    ]
}

fn stiffness(v: &Vehicle) -> (f64, f64) {
    (
        v.cornering_stiffness_front_n_per_rad,
        v.cornering_stiffness_rear_n_per_rad,
    )
}

// ---------------------------------------------------------- pole placement

#[test]
fn closed_loop_poles_are_the_designed_ones_for_the_preset_vehicle() {
    let v = Vehicle::passenger_car();
    let t = Tuning::standard();
    for mode in MODES {
        for n in 0..=140 {
            let u = 5.0 + 0.25 * f64::from(n);
            let k = lateral_gains(
                &v,
                u,
                t.controller_poles_per_s,
                mode,
                t.combined_brake_share,
            )
            .unwrap();
            let want = designed_poles(&v, u, t.controller_poles_per_s);
            let err = pole_mismatch(&closed_loop_matrix(&v, u, &k), &want);
            assert!(err < 1e-6, "{mode:?} u={u}: relative pole error {err:e}");
        }
    }
}

#[test]
fn closed_loop_poles_are_the_designed_ones_for_random_vehicles() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for _ in 0..60 {
        let v = random_vehicle(&mut rng);
        let poles = [rng.random_range(-9.0..-1.0), rng.random_range(-9.0..-1.0)];
        let share = rng.random_range(0.0..1.0);
        for mode in MODES {
            for n in 0..=35 {
                let u = 5.0 + f64::from(n);
                let k = lateral_gains(&v, u, poles, mode, share).unwrap();
                let want = designed_poles(&v, u, poles);
                let err = pole_mismatch(&closed_loop_matrix(&v, u, &k), &want);
                assert!(
                    err < 1e-6,
                    "{mode:?} u={u} {v:?}: relative pole error {err:e}"
                );
            }
        }
    }
}

#[test]
fn braking_gains_exist_where_yaw_moment_cannot_move_lateral_velocity() {
    // At u² = (b C_r − a C_f)/m the (v_y, r) model is uncontrollable from M_z
    // (A_v[0][1] = 0): Ackermann's formula would need a singular
    // controllability matrix; the closed form keeps the vehicle poles anyway.
    let v = Vehicle::passenger_car();
    let (cf, cr) = stiffness(&v);
    let u = ((v.cog_to_rear_axle_m * cr - v.cog_to_front_axle_m * cf) / v.mass_kg).sqrt();
    let st = single_track(&v, u).unwrap();
    assert!(st.a[0][1].abs() < 1e-9);
    let k = lateral_gains(&v, u, [-4.0, -5.0], ControlMode::Braking, 0.5).unwrap();
    let err = pole_mismatch(
        &closed_loop_matrix(&v, u, &k),
        &designed_poles(&v, u, [-4.0, -5.0]),
    );
    assert!(err < 1e-6, "{err:e}");
}

#[test]
fn combined_mode_uses_both_actuators_with_the_documented_split() {
    let v = Vehicle::passenger_car();
    for s in [0.2, 0.5, 0.8] {
        let k = lateral_gains(&v, 20.0, [-4.0, -5.0], ControlMode::Combined, s).unwrap();
        let dir = input_direction(&v, ControlMode::Combined, s).unwrap();
        let m_ref = v.cog_to_front_axle_m * v.cornering_stiffness_front_n_per_rad;
        for (km, kd) in k[1].iter().zip(&k[0]) {
            // M row / δ row = s·a·C_f / (1 − s) for every state.
            assert!((km / kd - s * m_ref / (1.0 - s)).abs() < 1e-9 * m_ref);
        }
        // One unit of v gives the same direct yaw acceleration as 1 rad of steering.
        assert!((dir.b4 - (-m_ref / v.yaw_inertia_kgm2)).abs() < 1e-12);
    }
}

#[test]
fn papers_steering_gains_are_right_with_negative_stiffness() {
    let v = Vehicle::passenger_car();
    let (cf, cr) = stiffness(&v);
    let poles = [-4.0, -5.0];
    for u in [5.0, 12.0, 20.0, 35.0] {
        let paper = paper_gains(&v, u, poles, -cf, -cr);
        let k = [paper[0], [0.0; 4]];
        let err = pole_mismatch(
            &closed_loop_matrix(&v, u, &k),
            &designed_poles(&v, u, poles),
        );
        assert!(err < 1e-6, "u={u}: {err:e}");
        let ours = lateral_gains(&v, u, poles, ControlMode::Steering, 0.0).unwrap();
        for j in 0..4 {
            assert!(
                (paper[0][j] - ours[0][j]).abs() < 1e-9 * ours[0][j].abs(),
                "k[{j}]"
            );
        }
        // Read literally with positive stiffnesses they misplace the poles.
        let literal = paper_gains(&v, u, poles, cf, cr);
        let err = pole_mismatch(
            &closed_loop_matrix(&v, u, &[literal[0], [0.0; 4]]),
            &designed_poles(&v, u, poles),
        );
        assert!(err > 1e-2, "u={u}: literal reading unexpectedly right");
    }
}

#[test]
fn papers_braking_gains_are_wrong_and_the_corrected_ones_are_ours() {
    let v = Vehicle::passenger_car();
    let (cf, cr) = stiffness(&v);
    let poles = [-4.0, -5.0];
    for u in [5.0, 12.0, 20.0, 35.0] {
        let want = designed_poles(&v, u, poles);
        let paper = paper_gains(&v, u, poles, -cf, -cr);
        for (c_f, c_r) in [(-cf, -cr), (cf, cr)] {
            let p = paper_gains(&v, u, poles, c_f, c_r);
            let err = pole_mismatch(&closed_loop_matrix(&v, u, &[[0.0; 4], p[1]]), &want);
            assert!(err > 1e-2, "u={u}: paper braking gains unexpectedly right");
        }
        // Ours: k_Dψ^M and k_ψ^M equal the paper's, k_y^M is its negative,
        // and k_Dy^M has the σ1σ2 term with the opposite sign.
        let ours = lateral_gains(&v, u, poles, ControlMode::Braking, 0.0).unwrap()[1];
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        assert!(rel(paper[1][3], ours[3]) < 1e-9);
        assert!(rel(paper[1][2], ours[2]) < 1e-9);
        assert!(rel(-paper[1][0], ours[0]) < 1e-9);
        let (s, p) = (poles[0] + poles[1], poles[0] * poles[1]);
        let (m, l, b) = (v.mass_kg, v.wheelbase_m(), v.cog_to_rear_axle_m);
        let (pcf, pcr) = (-cf, -cr);
        let sc = pcf + pcr;
        let corrected_kdy =
            m * pcf * pcr * l * l / (u * sc * sc) * p + (m * l * pcf / sc - m * b) * s;
        assert!(rel(corrected_kdy, ours[1]) < 1e-9);
        let corrected = [-paper[1][0], corrected_kdy, paper[1][2], paper[1][3]];
        let err = pole_mismatch(&closed_loop_matrix(&v, u, &[[0.0; 4], corrected]), &want);
        assert!(err < 1e-6, "u={u}: {err:e}");
    }
}

// --------------------------------------- feed-forward on a circle (RK4)

/// Simulates the linear error model ė = A e + B u + E d with
/// u = K (e − e_ref) + u_ff on a circle of curvature `kappa`; returns e(T).
fn simulate_circle(
    v: &Vehicle,
    mode: ControlMode,
    u: f64,
    kappa: f64,
    driver: f64,
    compensate: bool,
) -> ([f64; 4], f64, [[f64; 4]; 2]) {
    let em = error_model(v, u).unwrap();
    let k = lateral_gains(v, u, [-4.0, -5.0], mode, 0.5).unwrap();
    let (d_ff, m_ff) = feedforward(v, u, kappa, mode, driver).unwrap();
    let beta = steady_state_sideslip_rad(v, u, kappa, m_ff);
    let psi_ref = if compensate { beta } else { 0.0 };
    let control = |e: &[f64; 4]| {
        let x = [e[0], e[1], e[2] - psi_ref, e[3]];
        let dot = |row: &[f64; 4]| row.iter().zip(&x).map(|(a, b)| a * b).sum::<f64>();
        [d_ff + dot(&k[0]), m_ff + dot(&k[1])]
    };
    let f = |e: &[f64; 4]| em.derivative(*e, control(e), [kappa, 0.0]);
    let add = |e: &[f64; 4], d: &[f64; 4], h: f64| {
        [
            e[0] + h * d[0],
            e[1] + h * d[1],
            e[2] + h * d[2],
            e[3] + h * d[3],
        ]
    };
    let mut e = [0.4, -0.1, 0.03, 0.01];
    let h = 0.002;
    for _ in 0..10_000 {
        let k1 = f(&e);
        let k2 = f(&add(&e, &k1, 0.5 * h));
        let k3 = f(&add(&e, &k2, 0.5 * h));
        let k4 = f(&add(&e, &k3, h));
        for j in 0..4 {
            e[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
    }
    (e, beta, k)
}

#[test]
fn lateral_error_vanishes_on_a_circle_with_sideslip_compensation() {
    let v = Vehicle::passenger_car();
    for mode in MODES {
        for (u, kappa, driver) in [(20.0, 0.01, 0.0), (30.0, -0.005, 0.01), (8.0, 0.04, -0.05)] {
            let (e, beta, k) = simulate_circle(&v, mode, u, kappa, driver, true);
            assert!(e[0].abs() < 1e-6, "{mode:?} u={u}: y_e = {}", e[0]);
            assert!(
                (e[2] - beta).abs() < 1e-6,
                "{mode:?}: ψ_e {} vs β {beta}",
                e[2]
            );
            assert!(e[1].abs() < 1e-6 && e[3].abs() < 1e-6);
            // The paper's law (no compensation) settles at y = −(k_ψ/k_y)·β.
            let (e_paper, _, _) = simulate_circle(&v, mode, u, kappa, driver, false);
            let row = if mode == ControlMode::Braking { 1 } else { 0 };
            let predicted = -k[row][2] / k[row][0] * beta;
            assert!(
                (e_paper[0] - predicted).abs() < 1e-6,
                "{mode:?}: {} vs {predicted}",
                e_paper[0]
            );
            assert!(
                predicted.abs() > 5e-3,
                "{mode:?} u={u}: offset {predicted} too small to matter"
            );
        }
    }
}

// ------------------------------------------------------- brake allocation

proptest! {
    #[test]
    fn allocation_realises_the_moment_within_the_limits(
        moment in -20_000.0f64..20_000.0,
        limits in prop::array::uniform4(0.0f64..9_000.0),
        split in 0.0f64..=1.0,
    ) {
        let v = Vehicle::passenger_car();
        let mut t = Tuning::standard();
        t.brake_split_front = split;
        let a = allocate_brakes(&v, &t, moment, limits);
        for (f, lim) in a.forces_n.iter().zip(&limits) {
            prop_assert!(*f >= 0.0 && *f <= *lim, "{f} vs {lim}");
        }
        // The achieved moment is what the paper's equation gives for F_x = −F.
        let fx = a.forces_n.map(|f| -f);
        let paper = 0.5 * v.track_width_m * (-fx[FL] + fx[FR] - fx[RL] + fx[RR]);
        prop_assert!((paper - a.achieved_yaw_moment_nm).abs() < 1e-9);
        prop_assert!((yaw_moment_of_forces_nm(&v, a.forces_n) - paper).abs() < 1e-9);
        // Only the wheels on the side of the moment brake.
        if moment > 0.0 {
            prop_assert!(a.forces_n[FR] == 0.0 && a.forces_n[RR] == 0.0);
        } else {
            prop_assert!(a.forces_n[FL] == 0.0 && a.forces_n[RL] == 0.0);
        }
        let (lf, lr) = if moment > 0.0 { (limits[FL], limits[RL]) } else { (limits[FR], limits[RR]) };
        let capacity = 0.5 * v.track_width_m * (lf + lr);
        if moment.abs() <= capacity * (1.0 - 1e-12) {
            prop_assert!(!a.saturated);
            prop_assert!((a.achieved_yaw_moment_nm - moment).abs() < 1e-8 * (1.0 + moment.abs()));
        } else {
            prop_assert!(a.saturated);
            prop_assert!((a.achieved_yaw_moment_nm.abs() - capacity).abs() < 1e-8 * (1.0 + capacity));
            prop_assert!(a.achieved_yaw_moment_nm * moment >= 0.0);
        }
    }

    #[test]
    fn allocation_is_safe_for_any_input(
        moment in prop::num::f64::ANY,
        limits in prop::array::uniform4(prop::num::f64::ANY),
    ) {
        let v = Vehicle::passenger_car();
        let a = allocate_brakes(&v, &Tuning::standard(), moment, limits);
        for (f, lim) in a.forces_n.iter().zip(&limits) {
            prop_assert!(f.is_finite() && *f >= 0.0);
            if lim.is_finite() && *lim >= 0.0 {
                prop_assert!(*f <= *lim);
            } else {
                prop_assert!(*f == 0.0);
            }
        }
        prop_assert!(a.achieved_yaw_moment_nm.is_finite());
        if !moment.is_finite() {
            prop_assert!(a.forces_n == [0.0; 4]);
        }
    }
}

#[test]
fn positive_moment_brakes_the_left_wheels() {
    let v = Vehicle::passenger_car();
    let t = Tuning::standard();
    let lim = wheel_force_limits_n(&v, 1.0, 0.0, 0.0, true);
    let a = allocate_brakes(&v, &t, 1500.0, lim);
    assert!(a.forces_n[FL] > 0.0 && a.forces_n[RL] > 0.0);
    assert_eq!((a.forces_n[FR], a.forces_n[RR]), (0.0, 0.0));
    // The paper's dimensionally wrong allocation t_w·M/2 would give a side
    // force of 1222 N instead of 2M/t_w = 1840 N, i.e. only (t_w/2)² of M.
    let side = a.forces_n[FL] + a.forces_n[RL];
    assert!((side - 2.0 * 1500.0 / v.track_width_m).abs() < 1e-9);
    // Left-yawing moment in the single-track model: ṙ > 0.
    let st = single_track(&v, 20.0).unwrap();
    assert!(st.derivative([0.0, 0.0], [0.0, a.achieved_yaw_moment_nm])[1] > 0.0);
}

// --------------------------------------- closed loop through step()

/// A lane change of `offset_m` in `duration_s` at `speed_mps`, preceded by
/// `lead_s` and followed by `tail_s` of straight road, sampled every `dt_s`:
/// curvature κ(t) = κ_m·sin(2π τ/T) (τ = t − lead), κ_m = 2π·offset/(u²T²)
/// to first order, integrated for the position.
fn lane_change(speed_mps: f64, offset_m: f64, duration_s: f64, dt_s: f64) -> Vec<PathSample> {
    let (lead, tail) = (0.5, 2.5);
    let u = speed_mps;
    let t_total = lead + duration_s + tail;
    let lane_change = LaneChange {
        speed_mps: u,
        offset_m,
        duration_s,
        lead_s: lead,
    };
    let kappa = |t: f64| lane_change.curvature_per_m(t);
    let heading = |t: f64| lane_change.heading_rad(t);
    let n = (t_total / dt_s).round() as usize;
    let sub = 50;
    let h = dt_s / f64::from(sub);
    let (mut x, mut y) = (0.0, 0.0);
    let mut out = Vec::with_capacity(n + 1);
    for i in 0..=n {
        let t = i as f64 * dt_s;
        out.push(PathSample {
            time_s: t,
            x_m: x,
            y_m: y,
            heading_rad: heading(t),
            curvature_per_m: kappa(t),
            speed_mps: u,
            accel_x_mps2: 0.0,
        });
        for j in 0..sub {
            // Simpson on the heading over each sub-step.
            let t0 = t + f64::from(j) * h;
            let (p0, pm, p1) = (heading(t0), heading(t0 + 0.5 * h), heading(t0 + h));
            x += u * h / 6.0 * (p0.cos() + 4.0 * pm.cos() + p1.cos());
            y += u * h / 6.0 * (p0.sin() + 4.0 * pm.sin() + p1.sin());
        }
    }
    out
}

#[derive(Clone, Copy, Debug)]
struct Car {
    x: f64,
    y: f64,
    psi: f64,
    vy: f64,
    r: f64,
    /// Actual road-wheel angle: the steering actuator's first-order lag
    /// (τ = `STEERING_ACTUATOR_TIME_CONSTANT_S`) of the command.
    delta: f64,
}

fn car_derivative(plant: &Vehicle, u: f64, c: &Car, command: f64, mz: f64) -> [f64; 6] {
    let st = single_track(plant, u).unwrap();
    let [vyd, rd] = st.derivative([c.vy, c.r], [c.delta, mz]);
    let (s, co) = c.psi.sin_cos();
    let delta_dot = (command - c.delta) / STEERING_ACTUATOR_TIME_CONSTANT_S;
    [
        u * co - c.vy * s,
        u * s + c.vy * co,
        c.r,
        vyd,
        rd,
        delta_dot,
    ]
}

fn car_step(plant: &Vehicle, u: f64, c: &Car, delta: f64, mz: f64, h: f64) -> Car {
    let add = |c: &Car, d: &[f64; 6], k: f64| Car {
        x: c.x + k * d[0],
        y: c.y + k * d[1],
        psi: c.psi + k * d[2],
        vy: c.vy + k * d[3],
        r: c.r + k * d[4],
        delta: c.delta + k * d[5],
    };
    let k1 = car_derivative(plant, u, c, delta, mz);
    let k2 = car_derivative(plant, u, &add(c, &k1, 0.5 * h), delta, mz);
    let k3 = car_derivative(plant, u, &add(c, &k2, 0.5 * h), delta, mz);
    let k4 = car_derivative(plant, u, &add(c, &k3, h), delta, mz);
    let mut d = [0.0; 6];
    for j in 0..6 {
        d[j] = (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]) / 6.0;
    }
    add(c, &d, h)
}

struct Run {
    max_abs_lateral_error_m: f64,
    final_lateral_error_m: f64,
    outputs: Vec<ControlOutput>,
}

/// Closes the loop: controller (model `v`) around the simulated `plant`,
/// zero-order hold over `dt`, starting on the path at rest in the errors.
fn run_closed_loop(
    v: &Vehicle,
    plant: &Vehicle,
    mode: ControlMode,
    path: &[PathSample],
    u: f64,
    driver: impl Fn(f64) -> f64,
    start: Car,
) -> Run {
    let t = Tuning::standard();
    let ctrl = MotionController::try_new(v, &t).unwrap();
    let mut state = ControllerState::new();
    let dt = t.fine_dt_s;
    let mut car = start;
    let mut max_err: f64 = 0.0;
    let mut last_err = 0.0;
    let mut outputs = Vec::new();
    let steps = ((path.last().unwrap().time_s - 0.05) / dt) as usize;
    for i in 0..steps {
        let time = i as f64 * dt;
        let st = single_track(plant, u).unwrap();
        let [vyd, _] = st.derivative([car.vy, car.r], [car.delta, 0.0]);
        let input = ControlInput {
            path_samples: path,
            ego_in_path_frame: Pose2 {
                x_m: car.x,
                y_m: car.y,
                heading_rad: car.psi,
            },
            speed_mps: u,
            lateral_velocity_mps: car.vy,
            yaw_rate_radps: car.r,
            accel_x_mps2: 0.0,
            accel_y_mps2: vyd + u * car.r,
            // The measured (actual) road-wheel angle; in braking mode the
            // actuator follows the driver's angle.
            driver_steering_angle_rad: car.delta,
            mode,
            mu: 1.0,
            dt_s: dt,
            steer_actuator_ok: true,
            brake_actuator_ok: true,
        };
        let out = ctrl.step(&mut state, &input);
        assert!(out.fault.is_none(), "t={time}: {:?}", out.fault);
        max_err = max_err.max(out.errors.lateral_error_m.abs());
        last_err = out.errors.lateral_error_m;
        let command = if mode == ControlMode::Braking {
            driver(time)
        } else {
            out.steering_angle_rad
        };
        car = car_step(plant, u, &car, command, out.yaw_moment_nm, dt);
        outputs.push(out);
    }
    Run {
        max_abs_lateral_error_m: max_err,
        final_lateral_error_m: last_err,
        outputs,
    }
}

const ON_PATH: Car = Car {
    x: 0.0,
    y: 0.0,
    psi: 0.0,
    vy: 0.0,
    r: 0.0,
    delta: 0.0,
};

#[test]
fn steering_and_combined_track_a_lane_change() {
    // 3.5 m (one lane) in 3 s at 20 m/s: peak a_y = u²κ_m ≈ 2.4 m/s².
    let v = Vehicle::passenger_car();
    let path = lane_change(20.0, 3.5, 3.0, 0.01);
    for mode in [ControlMode::Steering, ControlMode::Combined] {
        let run = run_closed_loop(&v, &v, mode, &path, 20.0, |_| 0.0, ON_PATH);
        // Bound: the planner keeps `lateral_margin_m` (0.1 m) of clearance to
        // the drivable-space edges, so tracking must use only a fraction of
        // it: a quarter with the exact model (observed 1.0 cm steering,
        // 1.6 cm combined: the static feed-forward ignores the yaw-rate lag
        // while κ changes), half with a 15 % stiffness and 10 % mass error
        // (observed 3.7 and 4.2 cm). Without the feed-forward the steady
        // offset alone would be δ_ff/k_y ≈ 12 cm.
        let margin = Tuning::standard().lateral_margin_m;
        assert!(
            run.max_abs_lateral_error_m < 0.25 * margin,
            "{mode:?}: {}",
            run.max_abs_lateral_error_m
        );
        assert!(
            run.final_lateral_error_m.abs() < 1e-3,
            "{mode:?}: {}",
            run.final_lateral_error_m
        );
        assert!(run.outputs.iter().all(|o| !o.saturated_steering));
        if mode == ControlMode::Combined {
            assert!(run.outputs.iter().any(|o| o.yaw_moment_nm.abs() > 1.0));
        } else {
            assert!(run.outputs.iter().all(|o| o.brake_forces_n == [0.0; 4]));
        }
        let mut plant = v;
        plant.cornering_stiffness_front_n_per_rad *= 0.85;
        plant.cornering_stiffness_rear_n_per_rad *= 0.85;
        plant.mass_kg *= 1.1;
        let run = run_closed_loop(&v, &plant, mode, &path, 20.0, |_| 0.0, ON_PATH);
        assert!(
            run.max_abs_lateral_error_m < 0.5 * margin,
            "{mode:?} mismatch: {}",
            run.max_abs_lateral_error_m
        );
        assert!(
            run.final_lateral_error_m.abs() < 1e-3,
            "{mode:?} mismatch: {}",
            run.final_lateral_error_m
        );
    }
}

#[test]
fn braking_tracks_a_gentle_lane_change_around_the_driver() {
    // 2.5 m in 3.5 s at 20 m/s (a_y ≈ 1.3 m/s², M_ff ≈ 2.7 kN·m) with the
    // driver first holding the wheel straight, then (second run) adding a
    // 0.01 rad steering disturbance that the brakes must work against.
    let v = Vehicle::passenger_car();
    // Bound: half the planner's lateral margin (observed 2.4 cm: the brakes
    // act through sideslip, so they lag more than the steering).
    let path = lane_change(20.0, 2.5, 3.5, 0.01);
    for driver in [0.0, 0.01] {
        let run = run_closed_loop(
            &v,
            &v,
            ControlMode::Braking,
            &path,
            20.0,
            |t| if t > 1.0 { driver } else { 0.0 },
            ON_PATH,
        );
        let margin = Tuning::standard().lateral_margin_m;
        assert!(
            run.max_abs_lateral_error_m < 0.5 * margin,
            "driver {driver}: {}",
            run.max_abs_lateral_error_m
        );
        assert!(
            run.final_lateral_error_m.abs() < 1e-3,
            "{}",
            run.final_lateral_error_m
        );
        for o in &run.outputs {
            // The AES does not steer in braking mode: the driver's angle passes through.
            assert_eq!(o.steering_angle_rad, o.feedforward.0);
            assert!(!o.saturated_brakes);
        }
    }
}

#[test]
fn closed_loop_recovers_from_an_initial_offset_with_model_mismatch() {
    // Start 0.5 m right of the path (path to the left) on a plant whose
    // stiffnesses are 15 % below the controller's model.
    let v = Vehicle::passenger_car();
    let mut plant = v;
    plant.cornering_stiffness_front_n_per_rad *= 0.85;
    plant.cornering_stiffness_rear_n_per_rad *= 0.85;
    let path = lane_change(15.0, 0.0, 3.0, 0.01);
    for mode in MODES {
        let start = Car { y: -0.5, ..ON_PATH };
        let run = run_closed_loop(&v, &plant, mode, &path, 15.0, |_| 0.0, start);
        assert!(run.outputs[0].errors.lateral_error_m > 0.49);
        // First command steers / yaws toward the path (left).
        let first = &run.outputs[0];
        match mode {
            ControlMode::Braking => assert!(first.yaw_moment_nm > 0.0),
            _ => assert!(first.steering_angle_rad > 0.0),
        }
        // Poles ≤ −4 1/s: after 5.9 s the 0.5 m offset is below 1e-4 m even
        // with the model error (straight path: no feed-forward error), and
        // the lateral error never exceeds its initial value.
        assert!(
            run.final_lateral_error_m.abs() < 1e-4,
            "{mode:?}: {}",
            run.final_lateral_error_m
        );
        assert!(
            run.max_abs_lateral_error_m <= 0.5 + 1e-9,
            "{mode:?}: overshoot {}",
            run.max_abs_lateral_error_m
        );
    }
}

/// A circle of curvature `kappa` from the origin, heading along x.
fn circle(speed_mps: f64, kappa: f64, duration_s: f64, dt_s: f64) -> Vec<PathSample> {
    let n = (duration_s / dt_s).round() as usize;
    (0..=n)
        .map(|i| {
            let t = i as f64 * dt_s;
            let s = speed_mps * t;
            PathSample {
                time_s: t,
                x_m: (kappa * s).sin() / kappa,
                y_m: (1.0 - (kappa * s).cos()) / kappa,
                heading_rad: kappa * s,
                curvature_per_m: kappa,
                speed_mps,
                accel_x_mps2: 0.0,
            }
        })
        .collect()
}

#[test]
fn step_tracks_a_circle_without_offset() {
    // The paper's law u = K e + u_ff would settle at y_e = −(k_ψ/k_y)·β_ss
    // (2.2 cm in the steering mode here); with the sideslip compensation the
    // controller drives y_e to zero through `step` as well.
    // Braking runs on a wider circle (a_y = 1.6 m/s², M_ff = 3.4 kN·m): the
    // 4 m/s² of the others would need more yaw moment than the inner wheels'
    // friction allows.
    let v = Vehicle::passenger_car();
    let u = 20.0;
    for mode in MODES {
        let kappa = if mode == ControlMode::Braking {
            0.004
        } else {
            0.01
        };
        let path = circle(u, kappa, 8.0, 0.01);
        let run = run_closed_loop(&v, &v, mode, &path, u, |_| 0.0, ON_PATH);
        let last = run.outputs.last().unwrap();
        let beta = steady_state_sideslip_rad(&v, u, kappa, last.feedforward.1);
        let row = usize::from(mode == ControlMode::Braking);
        let paper_offset = -last.gains[row][2] / last.gains[row][0] * beta;
        assert!(paper_offset.abs() > 0.01, "{mode:?}: {paper_offset}");
        assert!(
            run.final_lateral_error_m.abs() < 1e-3,
            "{mode:?}: {}",
            run.final_lateral_error_m
        );
        assert!((last.errors.heading_error_rad - beta).abs() < 1e-4);
    }
}

// --------------------------------------- saturation, faults, robustness

fn base_input(path: &[PathSample]) -> ControlInput<'_> {
    ControlInput {
        path_samples: path,
        ego_in_path_frame: Pose2 {
            x_m: 5.0,
            y_m: -3.0,
            heading_rad: 0.0,
        },
        speed_mps: 20.0,
        lateral_velocity_mps: 0.0,
        yaw_rate_radps: 0.0,
        accel_x_mps2: 0.0,
        accel_y_mps2: 0.0,
        driver_steering_angle_rad: 0.0,
        mode: ControlMode::Combined,
        mu: 1.0,
        dt_s: 0.01,
        steer_actuator_ok: true,
        brake_actuator_ok: true,
    }
}

#[test]
fn steering_is_angle_and_rate_limited() {
    // A 20 m error held constant (vehicle frozen) asks for far more steering
    // than the actuator has. The actuator (first-order lag τ, exact update)
    // moves at (δ_c − δ)/τ, so the command must stay within δ ± R·τ of the
    // measured angle: then the actuator never exceeds its rate R, and the
    // command never exceeds the angle limit.
    let v = Vehicle::passenger_car();
    let tuning = Tuning::standard();
    let ctrl = MotionController::try_new(&v, &tuning).unwrap();
    let path = lane_change(20.0, 0.0, 3.0, 0.01);
    let mut input = base_input(&path);
    input.mode = ControlMode::Steering;
    input.ego_in_path_frame.y_m = -20.0;
    let mut state = ControllerState::new();
    let tau = STEERING_ACTUATOR_TIME_CONSTANT_S;
    let rate = v.max_road_wheel_rate_radps;
    let mut actual: f64 = 0.0;
    let mut hit_angle_limit = false;
    for i in 0..200 {
        input.driver_steering_angle_rad = actual;
        let out = ctrl.step(&mut state, &input);
        // The first command (δ_des ≈ k_y·20 m from δ = 0) must be cut.
        assert!(i > 0 || out.saturated_steering);
        let c = out.steering_angle_rad;
        assert!((c - actual).abs() <= rate * tau * (1.0 + 1e-12));
        assert!(c.abs() <= v.max_road_wheel_angle_rad);
        hit_angle_limit |= c == v.max_road_wheel_angle_rad;
        let next = c + (actual - c) * (-input.dt_s / tau).exp();
        assert!((next - actual).abs() <= rate * input.dt_s * (1.0 + 1e-12));
        actual = next;
    }
    assert!(hit_angle_limit);
}

#[test]
fn faulty_actuators_get_zero_commands_and_the_other_takes_over() {
    let v = Vehicle::passenger_car();
    let tuning = Tuning::standard();
    let ctrl = MotionController::try_new(&v, &tuning).unwrap();
    let path = lane_change(20.0, 0.0, 3.0, 0.01);
    let mut input = base_input(&path);
    input.driver_steering_angle_rad = 0.02;

    input.brake_actuator_ok = false;
    let out = ctrl.step(&mut ControllerState::new(), &input);
    assert_eq!(out.active_mode, Some(ControlMode::Steering));
    assert_eq!(out.brake_forces_n, [0.0; 4]);
    assert_eq!(out.yaw_moment_nm, 0.0);
    assert!(out.steering_angle_rad > 0.02);

    input.brake_actuator_ok = true;
    input.steer_actuator_ok = false;
    let out = ctrl.step(&mut ControllerState::new(), &input);
    assert_eq!(out.active_mode, Some(ControlMode::Braking));
    assert_eq!(out.steering_angle_rad, 0.02, "no steering overlay");
    assert!(out.yaw_moment_nm > 0.0 && out.brake_forces_n[FL] > 0.0);

    input.brake_actuator_ok = false;
    let out = ctrl.step(&mut ControllerState::new(), &input);
    assert_eq!(out.active_mode, None);
    assert_eq!(out.steering_angle_rad, 0.02);
    assert_eq!(out.brake_forces_n, [0.0; 4]);
    assert_eq!(active_mode(ControlMode::Combined, false, false), None);
}

#[test]
fn invalid_inputs_hold_the_steering_and_release_the_brakes() {
    let v = Vehicle::passenger_car();
    let tuning = Tuning::standard();
    let ctrl = MotionController::try_new(&v, &tuning).unwrap();
    let path = lane_change(20.0, 0.0, 3.0, 0.01);
    let mut state = ControllerState::new();
    let good = ctrl.step(&mut state, &base_input(&path));
    assert!(good.fault.is_none() && good.steering_angle_rad != 0.0);
    let mut bad = base_input(&path);
    bad.yaw_rate_radps = f64::NAN;
    let out = ctrl.step(&mut state, &bad);
    assert_eq!(out.fault.unwrap().field(), "yaw_rate_radps");
    assert_eq!(out.steering_angle_rad, good.steering_angle_rad);
    assert_eq!(out.brake_forces_n, [0.0; 4]);
    let mut bad = base_input(&path);
    bad.dt_s = 0.0;
    assert_eq!(ctrl.step(&mut state, &bad).fault.unwrap().field(), "dt_s");
    let mut bad = base_input(&path);
    bad.path_samples = &path[..1];
    assert_eq!(
        ctrl.step(&mut state, &bad).fault.unwrap().field(),
        "path_samples"
    );
}

#[test]
fn same_inputs_give_the_same_bits() {
    let v = Vehicle::passenger_car();
    let path = lane_change(20.0, 3.5, 3.0, 0.01);
    let a = run_closed_loop(&v, &v, ControlMode::Combined, &path, 20.0, |_| 0.0, ON_PATH);
    let b = run_closed_loop(&v, &v, ControlMode::Combined, &path, 20.0, |_| 0.0, ON_PATH);
    assert_eq!(a.outputs, b.outputs);
}

#[test]
fn step_does_not_allocate() {
    let v = Vehicle::passenger_car();
    let tuning = Tuning::standard();
    let ctrl = MotionController::try_new(&v, &tuning).unwrap();
    let path = lane_change(20.0, 3.5, 3.0, 0.01);
    let mut state = ControllerState::new();
    // The counter is live: an allocation is seen.
    let probe = allocation_counter::measure(|| {
        core::hint::black_box(Vec::<u8>::with_capacity(8));
    });
    assert!(probe.count_total >= 1);
    for mode in MODES {
        let mut input = base_input(&path);
        input.mode = mode;
        let info = allocation_counter::measure(|| {
            let out = ctrl.step(&mut state, &input);
            core::hint::black_box(out);
        });
        assert_eq!(info.count_total, 0, "{mode:?}: a step allocated");
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]
    #[test]
    fn every_output_is_finite_for_any_input(
        scalars in prop::array::uniform12(prop_oneof![
            4 => -50.0f64..50.0,
            1 => prop::num::f64::ANY,
        ]),
        mode in control_mode(),
        ok in (any::<bool>(), any::<bool>()),
        corrupt in 0usize..400,
        corrupt_value in prop::num::f64::ANY,
        steps in 1usize..4,
    ) {
        let v = Vehicle::passenger_car();
        let tuning = Tuning::standard();
        let ctrl = MotionController::try_new(&v, &tuning).unwrap();
        let mut path = lane_change(20.0, 3.5, 3.0, 0.01);
        if corrupt < path.len() {
            path[corrupt].y_m = corrupt_value;
        }
        let [x, y, psi, speed, vy, r, ax, ay, driver, mu, dt, _] = scalars;
        let input = ControlInput {
            path_samples: &path,
            ego_in_path_frame: Pose2 { x_m: x, y_m: y, heading_rad: psi },
            speed_mps: speed,
            lateral_velocity_mps: vy,
            yaw_rate_radps: r,
            accel_x_mps2: ax,
            accel_y_mps2: ay,
            driver_steering_angle_rad: driver,
            mode,
            mu,
            dt_s: dt,
            steer_actuator_ok: ok.0,
            brake_actuator_ok: ok.1,
        };
        let mut state = ControllerState::new();
        for _ in 0..steps {
            let out = ctrl.step(&mut state, &input);
            let values = [
                out.steering_angle_rad,
                out.yaw_moment_nm,
                out.commanded_yaw_moment_nm,
                out.feedforward.0,
                out.feedforward.1,
                out.sideslip_compensation_rad,
                out.errors.lateral_error_m,
                out.errors.lateral_error_rate_mps,
                out.errors.heading_error_rad,
                out.errors.heading_error_rate_radps,
            ];
            prop_assert!(values.iter().chain(&out.brake_forces_n).chain(out.gains.iter().flatten()).all(|x| x.is_finite()), "{out:?}");
            for f in out.brake_forces_n {
                prop_assert!((0.0..=v.max_brake_force_per_wheel_n).contains(&f));
            }
            if !ok.1 {
                prop_assert!(out.brake_forces_n == [0.0; 4]);
            }
            if out.active_mode != Some(ControlMode::Braking) && out.active_mode.is_some() && driver.is_finite() && driver.abs() <= v.max_road_wheel_angle_rad {
                prop_assert!(out.steering_angle_rad.abs() <= v.max_road_wheel_angle_rad);
            }
        }
    }
}

// ------------------------------------------- steering actuator lag (5 states)

/// Eigenvalues of a 5×5 matrix.
fn eigenvalues5(m: &nalgebra::SMatrix<f64, 5, 5>) -> Vec<Complex<f64>> {
    m.complex_eigenvalues().iter().copied().collect()
}

/// Largest relative distance between `got` and `want` after a greedy
/// nearest matching (absolute for a wanted 0).
fn mismatch(mut got: Vec<Complex<f64>>, want: &[Complex<f64>]) -> f64 {
    let mut worst: f64 = 0.0;
    for w in want {
        let (idx, d) = got
            .iter()
            .enumerate()
            .map(|(i, g)| (i, (g - w).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        worst = worst.max(d / w.norm().max(1.0));
        got.remove(idx);
    }
    worst
}

/// The linearised closed loop of the **implemented** controller around a
/// straight path, with the first-order steering actuator lag: states
/// x = [y, ψ, v_y, r, δ] of the car (δ the actual road-wheel angle), plant
/// ẏ = u ψ + v_y, ψ̇ = r, [v̇_y, ṙ] = A_v [v_y, r] + B_v [δ, M_z],
/// δ̇ = (δ_c − δ)/τ, with the Jacobian of `MotionController::step`'s
/// (δ_c, M_z) with respect to x found by central differences.
fn probed_closed_loop(v: &Vehicle, u: f64, mode: ControlMode) -> nalgebra::SMatrix<f64, 5, 5> {
    let tuning = Tuning::standard();
    let ctrl = MotionController::try_new(v, &tuning).unwrap();
    let path = lane_change(u, 0.0, 3.0, 0.01);
    let command = |x: &[f64; 5]| {
        let mut input = base_input(&path);
        input.mode = mode;
        input.speed_mps = u;
        input.ego_in_path_frame = Pose2 {
            x_m: 5.0,
            y_m: x[0],
            heading_rad: x[1],
        };
        input.lateral_velocity_mps = x[2];
        input.yaw_rate_radps = x[3];
        input.driver_steering_angle_rad = x[4];
        let out = ctrl.step(&mut ControllerState::new(), &input);
        assert!(out.fault.is_none() && !out.saturated_steering && !out.saturated_brakes);
        [out.steering_angle_rad, out.yaw_moment_nm]
    };
    let h = 1e-6;
    let mut jac = [[0.0; 5]; 2];
    for j in 0..5 {
        let mut xp = [0.0; 5];
        let mut xm = [0.0; 5];
        xp[j] = h;
        xm[j] = -h;
        let (cp, cm) = (command(&xp), command(&xm));
        for r in 0..2 {
            jac[r][j] = (cp[r] - cm[r]) / (2.0 * h);
        }
    }
    let st = single_track(v, u).unwrap();
    let tau = STEERING_ACTUATOR_TIME_CONSTANT_S;
    let mut a = nalgebra::SMatrix::<f64, 5, 5>::zeros();
    a[(0, 1)] = u;
    a[(0, 2)] = 1.0;
    a[(1, 3)] = 1.0;
    for r in 0..2 {
        a[(2 + r, 2)] += st.a[r][0];
        a[(2 + r, 3)] += st.a[r][1];
        a[(2 + r, 4)] += st.b[r][0];
        for j in 0..5 {
            a[(2 + r, j)] += st.b[r][1] * jac[1][j];
        }
    }
    for j in 0..5 {
        a[(4, j)] = jac[0][j] / tau;
    }
    a[(4, 4)] -= 1.0 / tau;
    a
}

#[test]
fn lag_compensated_loop_has_the_designed_poles_and_the_actuator_pole() {
    // Steering and combined: δ_c = δ_des + τ·δ̇_des makes z = δ − δ_des decay
    // as ż = −z/τ, so the 5-state loop has eig(A + B K) ∪ {−1/τ}. Braking: the
    // AES passes the measured angle through (δ̇ = 0, the driver's angle is a
    // constant disturbance): eig(A + B K) ∪ {0}.
    let v = Vehicle::passenger_car();
    let t = Tuning::standard();
    let tau = STEERING_ACTUATOR_TIME_CONSTANT_S;
    for mode in MODES {
        for u in [8.0, 65.0 / 3.6, 20.0, 30.0] {
            let a = probed_closed_loop(&v, u, mode);
            let mut want = designed_poles(&v, u, t.controller_poles_per_s).to_vec();
            want.push(Complex::new(
                if mode == ControlMode::Braking {
                    0.0
                } else {
                    -1.0 / tau
                },
                0.0,
            ));
            let err = mismatch(eigenvalues5(&a), &want);
            // Central differences of a law that is linear up to the path
            // geometry: 1e-6 relative.
            assert!(err < 1e-5, "{mode:?} u={u}: {err:e} {:?}", eigenvalues5(&a));
        }
    }
}

#[test]
fn uncompensated_law_with_the_actuator_lag_is_poorly_damped_at_65_kmh() {
    // The paper's law δ_c = K·e (no lag compensation) in front of the same
    // actuator: at 65 km/h the designed pair {−4, −5} becomes a lightly damped
    // oscillation near 7.5 rad/s (ζ ≈ 0.43): the mode that the 0.7 rad/s rate
    // limit turns into the growing oscillation of the steering-only lane
    // change (docs/paper-notes.md).
    let v = Vehicle::passenger_car();
    let t = Tuning::standard();
    let tau = STEERING_ACTUATOR_TIME_CONSTANT_S;
    let u = 65.0 / 3.6;
    let k = lateral_gains(&v, u, t.controller_poles_per_s, ControlMode::Steering, 0.0).unwrap();
    let em = error_model(&v, u).unwrap();
    let mut a = nalgebra::SMatrix::<f64, 5, 5>::zeros();
    for i in 0..4 {
        for j in 0..4 {
            a[(i, j)] = em.a[i][j];
        }
        a[(i, 4)] = em.b[i][0];
        a[(4, i)] = k[0][i] / tau;
    }
    a[(4, 4)] = -1.0 / tau;
    let eig = eigenvalues5(&a);
    let pair = eig
        .iter()
        .filter(|z| z.im > 1e-9)
        .map(|z| (z, -z.re / z.norm()))
        .min_by(|x, y| x.1.total_cmp(&y.1))
        .unwrap();
    assert!(pair.1 < 0.5, "damping {} of {}", pair.1, pair.0);
    assert!(pair.0.im > 6.0 && pair.0.im < 9.0, "{}", pair.0);
    let mut want = designed_poles(&v, u, t.controller_poles_per_s).to_vec();
    want.push(Complex::new(-1.0 / tau, 0.0));
    assert!(mismatch(eig, &want) > 0.1);
}

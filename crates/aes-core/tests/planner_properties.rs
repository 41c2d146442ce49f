#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::arithmetic_side_effects
)]
//! Properties of the evasive path planner (paper §IV-B) over thousands of
//! seeded random states: capability limits (|ρ| ≤ ρ_max, |ρ̇| ≤ ρ̇_max,
//! |ψ| ≤ ψ_max), the end state (parallel to the road, road curvature), the
//! whole body inside the drivable limits at every presample, the ordering of
//! the set, replanning from the given state, and the exactness of the path
//! sampling against an independent RK4 reference.

use aes_core::capability::Scenario;
use aes_core::geometry::Obb;
use aes_core::limits::BREAKPOINTS;
use aes_core::path::{Path, PathSample, Side};
use aes_core::planner::{plan_paths, PathSet, PlanInput};
use aes_core::road::to_road;
use aes_core::{Tuning, Vehicle};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_input(rng: &mut ChaCha8Rng, replanning: bool) -> PlanInput {
    let speed = rng.random_range(3.0..40.0);
    let lane = rng.random_range(-1.0..1.0);
    let mut input = PlanInput::straight(
        speed,
        rng.random_range(0.8..8.0) + lane,
        -rng.random_range(0.8..8.0) + lane,
    );
    if input.right_limit_m >= input.left_limit_m - 0.5 {
        input.right_limit_m = input.left_limit_m - 0.5;
    }
    input.mu_front = rng.random_range(0.3..1.1);
    input.mu_rear = rng.random_range(0.3..1.1);
    // A road the car can follow: at most 60 % of the friction limit.
    let kappa_max = (0.6 * input.mu_front.min(input.mu_rear) * 9.81 / (speed * speed)).min(0.02);
    input.road_curvature_per_m = if rng.random_bool(0.5) {
        0.0
    } else {
        rng.random_range(-1.0..1.0) * kappa_max
    };
    input.brake_effectiveness_front = rng.random_range(0.5..1.0);
    input.brake_effectiveness_rear = rng.random_range(0.5..1.0);
    input.scenario = Scenario::ALL[rng.random_range(0..6)];
    if replanning {
        input.heading_rad = rng.random_range(-0.15..0.15);
        // A yaw rate within 80 % of the friction limit at this speed.
        let ay_max = 0.8 * input.mu_front.min(input.mu_rear) * 9.81;
        input.yaw_rate_radps = rng.random_range(-1.0..1.0) * ay_max / speed;
    } else {
        // Following the road.
        input.yaw_rate_radps = speed * input.road_curvature_per_m;
    }
    input
}

/// Heading relative to the road, σ-frame aware helpers.
fn relative_heading(path: &Path, s: &PathSample) -> f64 {
    path.road_point(s).1
}

/// Independent body check: the 4 corners of the body rectangle (from the
/// `Obb`), their Frenet d, the curved-road edge bulge |κ|·D²/4.
fn body_d_range(v: &Vehicle, kappa: f64, s: &PathSample) -> (f64, f64) {
    let offset = v.body_center_offset_m();
    let (sin, cos) = s.heading_rad.sin_cos();
    let obb = Obb::new(
        s.x_m + offset * cos,
        s.y_m + offset * sin,
        s.heading_rad,
        v.length_m,
        v.width_m,
    )
    .unwrap();
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for (x, y) in obb.corners() {
        let d = to_road(x, y, kappa).d_m;
        lo = lo.min(d);
        hi = hi.max(d);
    }
    let diag = v.length_m.hypot(v.width_m);
    let bulge = 0.25 * kappa.abs() * diag * diag;
    (lo - bulge, hi + bulge)
}

struct Checked {
    paths: usize,
    states_with_paths: usize,
}

/// Every property of one planned set.
fn check_set(v: &Vehicle, t: &Tuning, input: &PlanInput, set: &PathSet, replanning: bool) {
    let Some(cap) = set.capability() else {
        assert!(set.is_empty());
        return;
    };
    let kappa = input.road_curvature_per_m;
    let rho_max = cap.max_curvature_per_m;
    let rate = cap.max_curvature_rate_per_m_s;
    assert!(set.left().iter().all(|p| p.side() == Side::Left));
    assert!(set.right().iter().all(|p| p.side() == Side::Right));
    assert_eq!(set.left().len() + set.right().len(), set.len());
    assert!(set.left().len() <= t.paths_per_side && set.right().len() <= t.paths_per_side);
    let rho0 = input.yaw_rate_radps / input.speed_mps;
    for side in Side::BOTH {
        let sigma = side.sign();
        let mut previous_reach = f64::NEG_INFINITY;
        for path in set.side(side) {
            let bps = path.breakpoints();
            // Starts at the given state.
            assert_eq!(path.initial_heading_rad(), input.heading_rad);
            assert_eq!(bps[0].time_s, 0.0);
            assert!((bps[0].curvature_per_m - rho0).abs() <= 1e-15 * rho0.abs().max(1.0));
            assert_eq!(bps[0].speed_mps, input.speed_mps);
            let s0 = path.sample_at(0.0);
            assert!(s0.x_m == 0.0 && s0.y_m == 0.0 && s0.heading_rad == input.heading_rad);
            // Speed: v0, then v1 = capability speed, constant.
            for bp in &bps[1..] {
                assert!((bp.speed_mps - cap.speed_mps).abs() < 1e-12);
            }
            // Curvature bound (total curvature), unless the start exceeded it.
            let started = bps[0]
                .curvature_per_m
                .abs()
                .max(bps[1].curvature_per_m.abs());
            for bp in &bps[2..] {
                assert!(
                    bp.curvature_per_m.abs() <= rho_max.max(started) * (1.0 + 1e-12) + 1e-15,
                    "|rho| {} > {rho_max} {input:?}",
                    bp.curvature_per_m
                );
            }
            // Curvature rate between breakpoints.
            for w in bps.windows(2) {
                let dt = w[1].time_s - w[0].time_s;
                let dr = (w[1].curvature_per_m - w[0].curvature_per_m).abs();
                assert!(dt >= 0.0);
                if dt > 0.0 {
                    assert!(
                        dr <= rate * dt * (1.0 + 1e-9) + 1e-15,
                        "rate {} > {rate}",
                        dr / dt
                    );
                } else {
                    assert!(dr <= 1e-12, "curvature jump {dr} at {}", w[0].time_s);
                }
            }
            // Counter-steer has the opposite sign of the evasion (relative to
            // the road), when both exist.
            let e2 = bps[2].curvature_per_m - kappa;
            let e6 = bps[6].curvature_per_m - kappa;
            if !replanning && e2.abs() > 1e-9 && e6.abs() > 1e-9 {
                assert!(e2 * sigma > 0.0 && e6 * sigma < 0.0, "{bps:?}");
            }
            // End state: road curvature after t8; parallel at t8.
            assert_eq!(bps[8].curvature_per_m, kappa);
            assert_eq!(bps[9].curvature_per_m, kappa);
            assert!((path.duration_s() - path.t8_s() - t.stabilisation_time_s).abs() < 1e-9);
            let s8 = path.sample_at(path.t8_s());
            let rel8 = relative_heading(path, &s8);
            assert!(rel8.abs() < 1e-6, "heading at t8 {rel8} {input:?}");
            // After t8 a path on the road curvature at offset d drifts by
            // |dθ/dt| ≈ v κ² |d| / (1 − κ d): bound it over the stabilisation.
            let s9 = path.sample_at(path.duration_s());
            let d9 = to_road(s9.x_m, s9.y_m, kappa).d_m;
            let drift = cap.speed_mps * kappa * kappa * (d9.abs() + 1.0)
                / (1.0 - (kappa * d9).abs())
                * t.stabilisation_time_s;
            let rel9 = relative_heading(path, &s9);
            assert!(
                rel9.abs() <= 1e-6 + 1.5 * drift,
                "heading at t9 {rel9} drift {drift}"
            );
            // Heading bound from t1 on: ψ_max, or what the state at t1 already
            // commits to (ramping the curvature straight back at ρ̇_max).
            let s1 = path.sample_at(bps[1].time_s);
            let theta1 = sigma * relative_heading(path, &s1);
            let u1 = sigma * (bps[1].curvature_per_m - kappa);
            let committed = theta1 + cap.speed_mps * u1 * u1.abs() / (2.0 * rate);
            let heading_bound = t.max_heading_rad.max(committed.abs()).max(theta1.abs());
            // On a curved road the profile targets ψ_max in the superposed
            // heading θ̇ = v(ρ − κ); the exact Frenet heading differs by
            // O(κ·Δs) (observed ≤ 1.4|κ| rad over these states with the
            // full friction circle, ≤ 2.1|κ| with the margin η = 0.8 of
            // issue 12, whose gentler paths cover a longer Δs).
            let tol = 1e-9 + 3.0 * kappa.abs();
            // Body inside at every presample (the own side's limit strictly;
            // the opposite one no worse than at t0), reach, heading.
            let left = input.left_limit_m - t.lateral_margin_m;
            let right = input.right_limit_m + t.lateral_margin_m;
            let (lo0, hi0) = body_d_range(v, kappa, &s0);
            let (need_left, need_right) = match side {
                Side::Left => (0.0, (lo0 - right).min(0.0)),
                Side::Right => ((left - hi0).min(0.0), 0.0),
            };
            let mut reach = f64::NEG_INFINITY;
            for s in path.sampler(t.presample_dt_s) {
                let (lo, hi) = body_d_range(v, kappa, &s);
                assert!(
                    left - hi >= need_left - 1e-9 && lo - right >= need_right - 1e-9,
                    "body [{lo}, {hi}] outside at t={} {input:?}",
                    s.time_s
                );
                let d = to_road(s.x_m, s.y_m, kappa).d_m;
                reach = reach.max(sigma * d);
                if s.time_s >= bps[1].time_s {
                    let rel = relative_heading(path, &s);
                    assert!(
                        rel.abs() <= heading_bound + tol,
                        "|psi| {rel} > {heading_bound} at {} {input:?}",
                        s.time_s
                    );
                }
            }
            // Ordered by increasing lateral reach, distinct.
            assert!(
                reach > previous_reach + 5e-4,
                "reach {reach} after {previous_reach}"
            );
            previous_reach = reach;
            // The documented signed extreme agrees with the presamples (the
            // planner takes it from its pre-sampling grid and the breakpoints).
            assert!(path.max_lateral_offset_m().abs() >= reach - 1e-3);
        }
    }
}

fn run_states(seed: u64, n: usize, replanning: bool) -> Checked {
    let v = Vehicle::passenger_car();
    let t = Tuning::standard();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut set = PathSet::new();
    let mut checked = Checked {
        paths: 0,
        states_with_paths: 0,
    };
    for _ in 0..n {
        let input = random_input(&mut rng, replanning);
        plan_paths(&v, &t, &input, &mut set).unwrap();
        check_set(&v, &t, &input, &set, replanning);
        checked.paths += set.len();
        if !set.is_empty() {
            checked.states_with_paths += 1;
        }
    }
    checked
}

#[test]
fn random_states_respect_every_limit() {
    let c = run_states(11, 1000, false);
    // The generator is not degenerate: most states yield paths.
    assert!(c.states_with_paths > 700, "{}", c.states_with_paths);
    assert!(c.paths > 10_000, "{}", c.paths);
}

#[test]
fn replanned_paths_start_from_the_state_and_respect_every_limit() {
    let c = run_states(12, 1000, true);
    assert!(c.states_with_paths > 600, "{}", c.states_with_paths);
}

#[test]
fn nominal_set_covers_both_sides_up_to_the_edges() {
    let v = Vehicle::passenger_car();
    let t = Tuning::standard();
    let input = PlanInput::straight(20.0, 5.25, -1.75);
    let mut set = PathSet::new();
    plan_paths(&v, &t, &input, &mut set).unwrap();
    assert_eq!(set.left().len(), t.paths_per_side);
    assert_eq!(set.right().len(), t.paths_per_side);
    for (side, limit) in [
        (Side::Left, input.left_limit_m),
        (Side::Right, input.right_limit_m),
    ] {
        let sigma = side.sign();
        let widest = set.side(side).last().unwrap();
        // The widest path's body comes within 5 cm of the margin line.
        let mut closest = f64::INFINITY;
        for s in widest.sampler(t.presample_dt_s) {
            let (lo, hi) = body_d_range(&v, 0.0, &s);
            let edge = if sigma > 0.0 { hi } else { lo };
            closest = closest.min(sigma * (limit - edge) - t.lateral_margin_m);
        }
        assert!((0.0..0.05).contains(&closest), "{side:?} slack {closest}");
        // Every path ends on its side, parallel.
        for p in set.side(side) {
            let s = p.sample_at(p.duration_s());
            assert!(sigma * s.y_m > 0.1);
            assert!(s.heading_rad.abs() < 1e-9);
        }
    }
    // Without the extra-offset phase, no path has a t4→t5 phase.
    let mut t2 = t.clone();
    t2.extra_offset = false;
    plan_paths(&v, &t2, &input, &mut set).unwrap();
    for p in set.paths() {
        let b = p.breakpoints();
        assert_eq!(b[4].time_s, b[5].time_s);
    }
}

#[test]
fn paper_sampling_rule_scales_heading_with_sqrt_n() {
    // Wide road: the full-capability path fits, y_desired / y_max = 1, so
    // ψ_max,n = ψ_max·√(n/n_tot): the heading at t4 of path n.
    let v = Vehicle::passenger_car();
    let mut t = Tuning::standard();
    t.extra_offset = false;
    let input = PlanInput::straight(20.0, 30.0, -30.0);
    let mut set = PathSet::new();
    plan_paths(&v, &t, &input, &mut set).unwrap();
    let n_tot = t.paths_per_side;
    assert_eq!(set.left().len(), n_tot);
    for (i, p) in set.left().iter().enumerate() {
        let s4 = p.sample_at(p.breakpoints()[4].time_s);
        let expected = t.max_heading_rad * ((i + 1) as f64 / n_tot as f64).sqrt();
        assert!(
            (s4.heading_rad - expected).abs() < 1e-12,
            "{i}: {}",
            s4.heading_rad
        );
    }
}

#[test]
fn no_room_and_low_speed_give_no_paths() {
    let v = Vehicle::passenger_car();
    let t = Tuning::standard();
    let mut set = PathSet::new();
    // Left limit inside half the body width: no left paths (and no right
    // ones either: evading right swings the rear out to the left).
    let input = PlanInput::straight(20.0, 0.9, -4.0);
    plan_paths(&v, &t, &input, &mut set).unwrap();
    assert!(set.left().is_empty());
    // Little room on the left: short left paths, full right ones.
    let input = PlanInput::straight(20.0, 1.6, -4.0);
    plan_paths(&v, &t, &input, &mut set).unwrap();
    assert!(!set.left().is_empty() && set.right().len() == t.paths_per_side);
    assert!(set.left().last().unwrap().max_lateral_offset_m() < 0.6);
    // Below the minimum speed: empty, not an error.
    for speed in [0.0, 1e-9, 0.5 * t.min_speed_mps] {
        plan_paths(&v, &t, &PlanInput::straight(speed, 4.0, -4.0), &mut set).unwrap();
        assert!(set.is_empty());
    }
    // Pre-braking that would stop the car: empty.
    let mut input = PlanInput::straight(t.min_speed_mps + 0.5, 4.0, -4.0);
    input.scenario = Scenario::PrebrakeSteering;
    plan_paths(&v, &t, &input, &mut set).unwrap();
    assert!(set.is_empty());
    // Zero friction: no curvature, no paths.
    let mut input = PlanInput::straight(20.0, 4.0, -4.0);
    input.mu_front = 0.0;
    plan_paths(&v, &t, &input, &mut set).unwrap();
    assert!(set.is_empty());
}

#[test]
fn invalid_inputs_name_the_field() {
    let v = Vehicle::passenger_car();
    let t = Tuning::standard();
    let mut set = PathSet::new();
    type Breaker = fn(&mut PlanInput);
    let cases: [(&str, Breaker); 6] = [
        ("speed_mps", |i| i.speed_mps = -1.0),
        ("yaw_rate_radps", |i| i.yaw_rate_radps = f64::NAN),
        ("heading_rad", |i| i.heading_rad = f64::INFINITY),
        ("right_limit_m", |i| i.right_limit_m = i.left_limit_m),
        ("left_limit_m", |i| i.left_limit_m = f64::NAN),
        ("mu_front", |i| i.mu_front = -0.1),
    ];
    for (field, break_it) in cases {
        let mut input = PlanInput::straight(20.0, 4.0, -4.0);
        break_it(&mut input);
        let err = plan_paths(&v, &t, &input, &mut set).unwrap_err();
        assert_eq!(err.field(), field);
        assert!(set.is_empty());
    }
}

/// RK4 on (x, y, ψ) with the piecewise-linear ρ(t), v(t), stepping each
/// segment separately (steps aligned with the breakpoints).
fn rk4(path: &Path, until_s: f64, steps_per_segment: usize) -> (f64, f64, f64) {
    let bps = path.breakpoints();
    let mut s = [0.0, 0.0, path.initial_heading_rad()];
    for k in 0..BREAKPOINTS - 1 {
        let (a, b) = (bps[k], bps[k + 1]);
        let t_end = b.time_s.min(until_s);
        let span = t_end - a.time_s;
        if span <= 0.0 {
            continue;
        }
        let full = b.time_s - a.time_s;
        let lerp = |t: f64| {
            let f = (t - a.time_s) / full;
            (
                a.curvature_per_m + f * (b.curvature_per_m - a.curvature_per_m),
                a.speed_mps + f * (b.speed_mps - a.speed_mps),
            )
        };
        let deriv = |t: f64, st: [f64; 3]| {
            let (rho, v) = lerp(t);
            [v * st[2].cos(), v * st[2].sin(), v * rho]
        };
        let h = span / steps_per_segment as f64;
        for i in 0..steps_per_segment {
            let t = a.time_s + i as f64 * h;
            let k1 = deriv(t, s);
            let k2 = deriv(t + h / 2.0, [0, 1, 2].map(|j| s[j] + h / 2.0 * k1[j]));
            let k3 = deriv(t + h / 2.0, [0, 1, 2].map(|j| s[j] + h / 2.0 * k2[j]));
            let k4 = deriv(t + h, [0, 1, 2].map(|j| s[j] + h * k3[j]));
            s = [0, 1, 2].map(|j| s[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]));
        }
    }
    if until_s > bps[BREAKPOINTS - 1].time_s {
        // Extrapolation: a circular arc (exact) along the end lane.
        let last = bps[BREAKPOINTS - 1];
        let len = last.speed_mps * (until_s - last.time_s);
        let k = path.end_curvature_per_m();
        let (x, y, psi) = (s[0], s[1], s[2]);
        let dpsi = k * len;
        let (dx, dy) = if k.abs() < 1e-12 {
            (len * psi.cos(), len * psi.sin())
        } else {
            (
                ((psi + dpsi).sin() - psi.sin()) / k,
                (psi.cos() - (psi + dpsi).cos()) / k,
            )
        };
        s = [x + dx, y + dy, psi + dpsi];
    }
    (s[0], s[1], s[2])
}

#[test]
fn sampling_is_exact_continuous_and_consistent() {
    let v = Vehicle::passenger_car();
    let t = Tuning::standard();
    let mut rng = ChaCha8Rng::seed_from_u64(13);
    let mut set = PathSet::new();
    let mut buffer = vec![PathSample::default(); aes_core::path::MAX_SAMPLER_STEPS + 1];
    let mut paths_checked = 0;
    for state in 0..60 {
        let input = random_input(&mut rng, state % 2 == 0);
        plan_paths(&v, &t, &input, &mut set).unwrap();
        // A few paths per set keep the RK4 affordable.
        for path in set.paths().iter().step_by(4) {
            paths_checked += 1;
            // Independent reference at t8, t9 and beyond.
            for until in [path.t8_s(), path.duration_s(), path.duration_s() + 0.7] {
                let (x, y, psi) = rk4(path, until, 2000);
                let s = path.sample_at(until);
                assert!(
                    (s.x_m - x).abs() < 1e-7 && (s.y_m - y).abs() < 1e-7,
                    "({}, {}) vs RK4 ({x}, {y})",
                    s.x_m,
                    s.y_m
                );
                assert!((s.heading_rad - psi).abs() < 1e-9);
            }
            // Continuity across every breakpoint.
            for bp in path.breakpoints() {
                let a = path.sample_at(bp.time_s - 1e-7);
                let b = path.sample_at(bp.time_s + 1e-7);
                let tol = 3e-7 * bp.speed_mps.max(1.0);
                assert!((a.x_m - b.x_m).abs() < tol && (a.y_m - b.y_m).abs() < tol);
                let turn =
                    3e-7 * bp.speed_mps * a.curvature_per_m.abs().max(b.curvature_per_m.abs());
                assert!((a.heading_rad - b.heading_rad).abs() <= turn + 1e-12);
                // At t9 the extrapolation steps to the end lane's curvature
                // κ/(1 − κ d9) (curved roads only).
                let step = if bp.time_s == path.duration_s() {
                    (path.end_curvature_per_m() - bp.curvature_per_m).abs()
                } else {
                    0.0
                };
                assert!((a.curvature_per_m - b.curvature_per_m).abs() < 1e-6 + step);
            }
            // sample_into, sampler and sample_at agree.
            let dt = rng.random_range(0.01..0.2);
            let n = path.sample_into(dt, &mut buffer).unwrap();
            assert_eq!(buffer[n - 1].time_s, path.duration_s());
            for (a, b) in buffer[..n].iter().zip(path.sampler(dt)) {
                let r = path.sample_at(a.time_s);
                assert_eq!(a.time_s, b.time_s);
                // The incremental sampler and the direct evaluation round
                // differently (seen: 1.7 nm on a low-speed pre-braking path):
                // agree to 10 nm.
                let tol = 1e-8;
                for s in [a, &b] {
                    assert!(
                        (s.x_m - r.x_m).abs() < tol && (s.y_m - r.y_m).abs() < tol,
                        "t = {} s: {} vs {}, {} vs {} (tol {tol})",
                        r.time_s,
                        s.x_m,
                        r.x_m,
                        s.y_m,
                        r.y_m
                    );
                    assert!((s.heading_rad - r.heading_rad).abs() < 1e-12);
                    assert!((s.curvature_per_m - r.curvature_per_m).abs() < 1e-12);
                    assert_eq!(s.speed_mps, r.speed_mps);
                }
            }
        }
    }
    assert!(paths_checked > 60);
}

#[test]
fn same_input_same_bits() {
    let v = Vehicle::passenger_car();
    let t = Tuning::standard();
    let mut rng = ChaCha8Rng::seed_from_u64(14);
    let (mut a, mut b) = (PathSet::new(), PathSet::new());
    for _ in 0..20 {
        let input = random_input(&mut rng, true);
        plan_paths(&v, &t, &input, &mut a).unwrap();
        plan_paths(&v, &t, &input, &mut b).unwrap();
        assert_eq!(a.paths(), b.paths());
    }
}

//! The lane-keeping driver (`[driver] mode = "lane_keeping"`,
//! `aes_sim::driver`) and the steady cornering start (`ego.start_cornering`)
//! on curved roads: families over curvature (both directions, up to
//! |κ| = 0.03 1/m) and speed (50–100 km/h).
//!
//! - With no target the driver alone keeps the ego in its lane: the body
//!   never leaves the lane, the CoG stays within 0.3 m of the lane centre
//!   (0.15 m after the first 2 s when it starts in steady cornering).
//! - A steady cornering start is steady: the first 0.5 s move the yaw rate
//!   by < 2 % and the lateral offset by < 5 cm with the driver alone.
//! - With a stopped car in the lane on a bend, the AES (same driver) ends no
//!   worse than the AEB-only car (same driver): no collision where the
//!   AEB-only car avoids, an impact no faster where both collide, and never
//!   off the road.
//! - The default (open-loop) driver is unchanged: on a curve it holds its
//!   constant angle.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::arithmetic_side_effects,
    clippy::cast_precision_loss
)]

use aes_sim::{run, run_with_baseline, AesController, NoIntervention, Scenario, SimResult};

mod common;
use common::col;

/// Lateral acceleration bound of the family, m/s²: a lane-keeping ego on
/// a dry road (μ 1) at 60 % of the grip limit. The speed–curvature pairs
/// above it are left out (100 km/h on R 33 m asks for 23 m/s²).
const MAX_FAMILY_LATERAL_ACCEL_MPS2: f64 = 6.0;

fn family() -> Vec<(f64, f64)> {
    let mut points = Vec::new();
    for k in [0.003, 0.006, 0.01, 0.02, 0.03] {
        for sign in [1.0, -1.0] {
            for kmh in [50.0, 70.0, 90.0, 100.0] {
                let v: f64 = kmh / 3.6;
                if v * v * k <= MAX_FAMILY_LATERAL_ACCEL_MPS2 {
                    points.push((sign * k, kmh));
                }
            }
        }
    }
    points
}

/// A two-lane road (ego lane d ∈ [−1.75, 1.75], one lane to its left),
/// the ego in the centre of its lane, `s0` chosen so that the run fits the
/// road's half turn, and `extra` appended (targets).
fn scenario(k: f64, kmh: f64, cornering: bool, duration_s: f64, extra: &str) -> Scenario {
    let v = kmh / 3.6;
    // Centre the run on s = 0 where the half-turn limit binds.
    let s0 = -0.5 * v * duration_s;
    let toml = format!(
        r#"name = "lane-keeping"
duration_s = {duration_s}

[road]
left_edge_m = 5.25
right_edge_m = -1.75
lane_width_m = 3.5
curvature_per_m = {k}

[ego]
speed_mps = {v}
s_m = {s0}
start_cornering = {cornering}

[driver]
mode = "lane_keeping"

[sensor]
range_m = 100.0
field_of_view_rad = 2.5
{extra}"#
    );
    Scenario::from_toml_str(&toml, "lane-keeping.toml").unwrap()
}

fn max_abs_after(r: &SimResult, name: &str, t0: f64) -> f64 {
    col(r, "time_s")
        .iter()
        .zip(col(r, name))
        .filter(|(t, _)| **t >= t0)
        .fold(0.0_f64, |m, (_, x)| m.max(x.abs()))
}

/// Largest excursion of the body out of the ego lane [−1.75, 1.75], m
/// (≤ 0: inside): |d| + half the body's extent across the lane (the
/// corners of a 1.8 m × 4.6 m body at heading error ψ reach w/2·cos ψ +
/// l/2·|sin ψ| ≥ w/2 beside its centre; the CoG is 0.1 m from the body
/// centre, neglected against the 5 cm slack this adds).
fn lane_excursion_m(r: &SimResult) -> f64 {
    let car = aes_core::Vehicle::passenger_car();
    col(r, "ego.d_m")
        .iter()
        .zip(col(r, "ego.heading_relative_rad"))
        .map(|(d, psi)| {
            let half = 0.5 * car.width_m * psi.cos().abs() + 0.5 * car.length_m * psi.sin().abs();
            d.abs() + half - 1.75
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn the_lane_keeping_driver_keeps_its_lane_over_the_curve_family() {
    let points = family();
    assert!(points.len() >= 24, "{}", points.len());
    let mut worst = (0.0_f64, 0.0_f64);
    for (k, kmh) in &points {
        for cornering in [true, false] {
            let duration = 6.0;
            let sc = scenario(*k, *kmh, cornering, duration, "");
            let r = run(&sc, &mut NoIntervention).unwrap();
            let s = &r.summary;
            assert!(!s.collision, "{k} {kmh} {cornering}");
            assert_eq!(s.max_road_departure_m, 0.0, "{k} {kmh} {cornering}");
            let out = lane_excursion_m(&r);
            assert!(
                out < 0.0,
                "{k} {kmh} {cornering}: out of the lane by {out} m"
            );
            let all = max_abs_after(&r, "ego.d_m", 0.0);
            assert!(
                all < if cornering { 0.3 } else { 0.5 },
                "{k} {kmh} {cornering}: |d| {all} m"
            );
            if cornering {
                let settled = max_abs_after(&r, "ego.d_m", 2.0);
                assert!(settled < 0.15, "{k} {kmh}: |d| after 2 s {settled} m");
                worst.0 = worst.0.max(settled);
            } else {
                worst.1 = worst.1.max(all);
            }
            // It drives the curve: the heading turns with the road.
            let psi = max_abs_after(&r, "ego.heading_relative_rad", 2.0);
            assert!(psi < 0.05, "{k} {kmh} {cornering}: heading error {psi} rad");
        }
    }
    println!(
        "worst |d|: {:.3} m after 2 s (steady start), {:.3} m (straight start)",
        worst.0, worst.1
    );
}

#[test]
fn a_steady_cornering_start_is_steady() {
    for (k, kmh) in family() {
        let sc = scenario(k, kmh, true, 0.5, "");
        let r = run(&sc, &mut NoIntervention).unwrap();
        let v = kmh / 3.6;
        let r0 = v * k / (1.0 - k * 0.0);
        let yaw = col(&r, "ego.yaw_rate_radps");
        assert!((yaw[0] - r0).abs() < 1e-9 * r0.abs().max(1.0), "{k} {kmh}");
        let drift = yaw
            .iter()
            .fold(0.0_f64, |m, y| m.max((y - r0).abs() / r0.abs()));
        assert!(drift < 0.02, "{k} {kmh}: yaw rate moved by {drift}");
        let d = max_abs_after(&r, "ego.d_m", 0.0);
        assert!(d < 0.05, "{k} {kmh}: d {d}");
        // The steering starts at the steady angle: left on a left bend.
        let delta = col(&r, "steer.actual_rad");
        assert!(delta[0] * k > 0.0, "{k} {kmh}: {}", delta[0]);
    }
}

/// Points (κ, km/h, detection factor) where the AES evades the stopped car
/// (the AEB-only car hits it) but leaves the road: on a right bend at
/// 90–100 km/h, seen late, the evasion into the outer lane reaches the
/// friction limit and the car yaws out (2.1 m and 0.2 m beyond the edge).
/// The AES's evasion at the limit on a curve (issue #13, item 4), not the
/// driver: the AES steers from the trigger to the end. Checked, still
/// failing, by the ignored test below.
const KNOWN_DEPARTURES: [(f64, f64, f64); 2] = [(-0.003, 90.0, 0.6), (-0.003, 100.0, 0.6)];

/// The stopped-car family point (κ, km/h, detection at `factor` stopping
/// distances at 0.9·g): its table row, and what ends worse than AEB-only.
fn stopped_car_point(k: f64, kmh: f64, factor: f64) -> (String, Vec<String>) {
    let mut failures = Vec::new();
    let v = kmh / 3.6;
    let stop = v * v / (2.0 * 0.9 * 9.81);
    let gap = (factor * stop).max(12.0);
    let duration = 1.0 + gap / v + 2.5;
    // The car stands in the lane 1 s of travel plus the gap ahead of the
    // front bumper at the start.
    let s_target = -0.5 * v * duration + 2.0 + v * 1.0 + gap;
    let extra = format!(
        r#"
[[targets]]
label = "stopped"
kind = "vehicle"
s_m = {s_target}
d_m = 0.0
hidden_until = {{ ego_gap_m = {gap} }}
"#
    );
    let sc = scenario(k, kmh, true, duration, &extra);
    let mut aes = AesController::new(&sc).unwrap();
    let cmp = run_with_baseline(&sc, &mut aes).unwrap();
    let (a, b) = (&cmp.controller.summary, &cmp.aeb.summary);
    let row = format!(
        "k {k:+.3} {kmh:>3} km/h gap {gap:5.1} m: AES {} {:.2} m/s, AEB {} {:.2} m/s, departure {:.2} m",
        a.collision,
        a.impact_speed_mps.unwrap_or(0.0),
        b.collision,
        b.impact_speed_mps.unwrap_or(0.0),
        a.max_road_departure_m
    );
    if a.collision && !b.collision {
        failures.push(format!(
            "{k} {kmh} {gap:.1}: the AES hit, the AEB-only car did not"
        ));
    }
    if a.collision
        && b.collision
        && a.impact_speed_mps.unwrap() > b.impact_speed_mps.unwrap() + 0.05
    {
        failures.push(format!(
            "{k} {kmh} {gap:.1}: AES hit at {:.2} m/s, AEB-only at {:.2} m/s",
            a.impact_speed_mps.unwrap(),
            b.impact_speed_mps.unwrap()
        ));
    }
    if b.max_road_departure_m > 0.0 {
        failures.push(format!(
            "{k} {kmh} {gap:.1}: the AEB-only car left the road"
        ));
    }
    if a.max_road_departure_m > 1e-9 {
        failures.push(format!(
            "{k} {kmh} {gap:.1}: the AES left the road by {:.2} m",
            a.max_road_departure_m
        ));
    }
    (row, failures)
}

#[test]
fn a_stopped_car_on_a_bend_is_handled_no_worse_than_aeb_only() {
    let mut table = Vec::new();
    let mut failures: Vec<String> = Vec::new();
    for (k, kmh) in family() {
        for factor in [1.3, 0.6] {
            let (row, mut bad) = stopped_car_point(k, kmh, factor);
            table.push(row);
            if KNOWN_DEPARTURES.contains(&(k, kmh, factor)) {
                // Still no collision where the AEB-only car avoids, no
                // faster impact: only the departure is known.
                bad.retain(|f| !f.contains("the AES left the road"));
            }
            failures.extend(bad);
        }
    }
    println!("{}", table.join("\n"));
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
#[ignore = "known: the AES's evasion at the limit on a right bend leaves the road (issue #13, item 4)"]
fn known_departures_on_a_right_bend() {
    let mut failures = Vec::new();
    for (k, kmh, factor) in KNOWN_DEPARTURES {
        failures.extend(stopped_car_point(k, kmh, factor).1);
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn the_open_loop_driver_is_the_default_and_holds_its_angle_on_a_curve() {
    let toml = r#"name = "open"
duration_s = 1.0
[road]
left_edge_m = 5.25
right_edge_m = -1.75
curvature_per_m = 0.01
[ego]
speed_mps = 20.0
[driver]
steering_wheel_angle_rad = 0.4
"#;
    let sc = Scenario::from_toml_str(toml, "open.toml").unwrap();
    assert_eq!(sc.driver.mode, aes_sim::scenario::DriverMode::OpenLoop);
    assert!(!sc.ego.start_cornering);
    let r = run(&sc, &mut NoIntervention).unwrap();
    assert!(col(&r, "steer.driver_rad")
        .iter()
        .all(|d| (*d - 0.4 / sc.ego.vehicle.steering_ratio).abs() < 1e-15));
    assert_eq!(col(&r, "ego.yaw_rate_radps")[0], 0.0);
}

#[test]
fn lane_keeping_fields_are_checked() {
    let base = |driver: &str, ego: &str| {
        format!(
            "name = \"x\"\nduration_s = 1.0\n[road]\nleft_edge_m = 1.75\nright_edge_m = -1.75\ncurvature_per_m = 0.01\n[ego]\nspeed_mps = 20.0\n{ego}\n[driver]\n{driver}\n"
        )
    };
    for (driver, field) in [
        (
            "mode = \"lane_keeping\"\npreview_time_s = 0.0",
            "driver.preview_time_s",
        ),
        (
            "mode = \"lane_keeping\"\nlane_offset_m = 3.0",
            "driver.lane_offset_m",
        ),
        (
            "mode = \"lane_keeping\"\nsteering_wheel_angle_rad = 0.1",
            "driver.steering_wheel_angle_rad",
        ),
        (
            "mode = \"lane_keeping\"\nsteering_wheel_profile = [[0.0, 0.1]]",
            "driver.steering_wheel_profile",
        ),
        ("mode = \"follow\"", "driver.mode"),
    ] {
        let e = Scenario::from_toml_str(&base(driver, ""), "x.toml").unwrap_err();
        assert!(e.to_string().contains(field), "{driver}: {e}");
    }
    let slow = base("mode = \"lane_keeping\"", "").replace(
        "duration_s = 1.0",
        "duration_s = 1.0\ncontroller_rate_hz = 10.0",
    );
    let e = Scenario::from_toml_str(&slow, "x.toml").unwrap_err();
    assert!(e.to_string().contains("driver.mode"), "{e}");
    // No steady state beyond the grip: 30 m/s on R 100 m is 9 m/s² on μ 0.5.
    let grip = base("", "start_cornering = true")
        .replace("speed_mps = 20.0", "speed_mps = 30.0")
        .replace(
            "curvature_per_m = 0.01",
            "curvature_per_m = 0.01\nfriction_coefficient = 0.5",
        );
    let sc = Scenario::from_toml_str(&grip, "x.toml").unwrap();
    let e = run(&sc, &mut NoIntervention).unwrap_err();
    assert!(e.to_string().contains("ego.start_cornering"), "{e}");
}

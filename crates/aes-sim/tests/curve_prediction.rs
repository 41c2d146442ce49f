//! Road-aware prediction of vehicles on curves (issue #13, item 3;
//! `aes_core::lane_following::lane_following_yaw_rate_radps`): families over
//! curvature (±0.005 to ±0.03 1/m, both directions) and speed, the ego
//! driven by the lane-keeping driver from a steady cornering start.
//!
//! - **Non-threats.** An oncoming car driving correctly in its own lane on
//!   the bend, and a car ahead in the ego lane following the curve at the
//!   ego's speed: no intervention (the AES never triggers, brakes or steers;
//!   for the car ahead not even a warning, for the oncoming car no warning
//!   until they have met) and no collision. Predicted straight, the oncoming
//!   car on a left bend crosses into the ego's lane: the AES braked for it
//!   on every left bend of the family.
//! - **Threats.** A lead car braking hard on the bend, and an oncoming car
//!   that drifts across into the ego lane: the AES ends no worse than the
//!   AEB-only car (same driver): no collision where the AEB-only car
//!   avoids, no faster impact where both collide. (On a right bend the
//!   AEB-only car brakes for every oncoming car in its lane, its
//!   straight-line TTC sees it ahead: a false alarm that happens to help
//!   when that car drifts across later; the drift here starts at 0.5 s.)
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::arithmetic_side_effects,
    clippy::cast_precision_loss
)]

use aes_sim::{run_with_baseline, AesController, Comparison, Scenario};

mod common;
use common::col;

/// Lateral acceleration bound of the family (as `lane_keeping.rs`), m/s².
const MAX_FAMILY_LATERAL_ACCEL_MPS2: f64 = 6.0;

/// (κ, ego km/h) over both directions.
fn family() -> Vec<(f64, f64)> {
    let mut points = Vec::new();
    for k in [0.005, 0.01, 0.02, 0.03] {
        for sign in [1.0, -1.0] {
            for kmh in [50.0, 70.0, 90.0] {
                let v: f64 = kmh / 3.6;
                if v * v * k <= MAX_FAMILY_LATERAL_ACCEL_MPS2 {
                    points.push((sign * k, kmh));
                }
            }
        }
    }
    points
}

/// Two lanes (ego lane d ∈ [−1.75, 1.75], the oncoming lane to its left),
/// the ego at s0 (the run centred on s = 0), lane keeping from a steady
/// cornering start, `targets` appended.
fn scenario(k: f64, kmh: f64, duration_s: f64, targets: &str) -> Scenario {
    let v = kmh / 3.6;
    let s0 = -0.5 * v * duration_s;
    let toml = format!(
        r#"name = "curve-prediction"
duration_s = {duration_s}

[road]
left_edge_m = 5.25
right_edge_m = -1.75
lane_width_m = 3.5
curvature_per_m = {k}

[ego]
speed_mps = {v}
s_m = {s0}
start_cornering = true

[driver]
mode = "lane_keeping"

[sensor]
range_m = 100.0
field_of_view_rad = 2.5
{targets}"#
    );
    Scenario::from_toml_str(&toml, "curve-prediction.toml").unwrap()
}

fn run(sc: &Scenario) -> Comparison {
    let mut aes = AesController::new(sc).unwrap();
    run_with_baseline(sc, &mut aes).unwrap()
}

/// The largest intervention code of a run (0 none, 1 warning, 2 braking,
/// 3 evading, 4 evading with braking).
fn max_intervention(c: &Comparison) -> f64 {
    col(&c.controller, "status.aes.intervention")
        .iter()
        .fold(0.0_f64, |m, x| m.max(*x))
}

/// Whether the run is no worse than the AEB-only car (`None`) or why not.
fn worse_than_aeb(c: &Comparison) -> Option<String> {
    let (a, b) = (&c.controller.summary, &c.aeb.summary);
    if a.collision && !b.collision {
        return Some(format!(
            "the AES hit at {:?} m/s, the AEB-only car avoided",
            a.impact_speed_mps
        ));
    }
    if a.collision
        && b.collision
        && a.impact_speed_mps.unwrap() > b.impact_speed_mps.unwrap() + 0.05
    {
        return Some(format!(
            "the AES hit at {:?} m/s, the AEB-only car at {:?} m/s",
            a.impact_speed_mps, b.impact_speed_mps
        ));
    }
    None
}

#[test]
fn an_oncoming_car_in_its_lane_on_a_bend_is_no_threat() {
    let mut failures = Vec::new();
    let duration = 5.0;
    for (k, kmh) in family() {
        let v = kmh / 3.6;
        for oncoming_kmh in [50.0, 80.0] {
            let u = oncoming_kmh / 3.6;
            // Met 3 s into the run: it starts where the two would meet
            // then, at the centre of the oncoming lane, heading against
            // the road.
            let s_meet = -0.5 * v * duration + 3.0 * v;
            let s_start = s_meet + 3.0 * u;
            let targets = format!(
                r#"
[[targets]]
label = "oncoming"
kind = "vehicle"
s_m = {s_start}
d_m = 3.5
heading_rad = {pi}
speed_mps = {u}
"#,
                pi = core::f64::consts::PI
            );
            let c = run(&scenario(k, kmh, duration, &targets));
            let worst = max_intervention(&c);
            let s = &c.controller.summary;
            // Not even a warning until they have met (3 s); after, on the
            // tightest bend, the passed car's coasting track (the tracker
            // extrapolates it at constant velocity for 2 s once it leaves
            // the coverage) may cause a warning, never braking or steering.
            let warned_before = col(&c.controller, "time_s")
                .iter()
                .zip(col(&c.controller, "status.aes.intervention"))
                .any(|(t, i)| *t <= 3.0 && *i > 0.0);
            if worst >= 2.0 || warned_before || s.collision {
                failures.push(format!(
                    "k {k} ego {kmh} km/h oncoming {oncoming_kmh} km/h: intervention {worst}, warned before meeting {warned_before}, collision {}",
                    s.collision
                ));
            }
            if worst > 0.0 {
                println!("k {k} ego {kmh} km/h oncoming {oncoming_kmh} km/h: a warning after the meeting");
            }
            assert!(!c.aeb.summary.collision, "{k} {kmh}: the AEB-only car hit");
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn a_car_ahead_following_the_curve_is_no_threat() {
    let mut failures = Vec::new();
    let duration = 5.0;
    for (k, kmh) in family() {
        let v = kmh / 3.6;
        for headway_s in [0.8, 1.5] {
            let s_lead = -0.5 * v * duration + v * headway_s + 4.7;
            let targets = format!(
                r#"
[[targets]]
label = "lead"
kind = "vehicle"
s_m = {s_lead}
d_m = 0.0
speed_mps = {v}
"#
            );
            let c = run(&scenario(k, kmh, duration, &targets));
            let worst = max_intervention(&c);
            if worst > 0.0 || c.controller.summary.collision {
                failures.push(format!(
                    "k {k} {kmh} km/h headway {headway_s} s: intervention {worst}"
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn real_threats_on_a_bend_are_handled_no_worse_than_aeb_only() {
    let mut failures = Vec::new();
    let mut table = Vec::new();
    let duration = 6.0;
    for (k, kmh) in family() {
        let v = kmh / 3.6;
        let s_ego = -0.5 * v * duration;
        // A lead car 1 s ahead at the ego's speed brakes at 8 m/s² at 1 s.
        let braking_lead = format!(
            r#"
[[targets]]
label = "lead"
kind = "vehicle"
s_m = {s}
d_m = 0.0
speed_mps = {v}
accel_mps2 = 8.0
changes = [{{ at = {{ time_s = 1.0 }}, speed_mps = 0.0 }}]
"#,
            s = s_ego + v * 1.0 + 4.7
        );
        // An oncoming car that drifts into the ego lane (0.12 rad towards
        // it from 0.5 s on), to meet the ego 3.5 s into the run.
        let u = 50.0 / 3.6;
        let s_meet = s_ego + 3.5 * v;
        let drifting = format!(
            r#"
[[targets]]
label = "drifting"
kind = "vehicle"
s_m = {s}
d_m = 3.5
heading_rad = {pi}
speed_mps = {u}
changes = [{{ at = {{ time_s = 0.5 }}, heading_rad = {h} }}]
"#,
            s = s_meet + 3.5 * u,
            pi = core::f64::consts::PI,
            h = core::f64::consts::PI + 0.12
        );
        for (name, targets) in [
            ("braking lead", braking_lead),
            ("drifting oncoming", drifting),
        ] {
            let c = run(&scenario(k, kmh, duration, &targets));
            let (a, b) = (&c.controller.summary, &c.aeb.summary);
            table.push(format!(
                "k {k:+.3} {kmh:>3} km/h {name}: AES {} {:.2}, AEB {} {:.2}",
                a.collision,
                a.impact_speed_mps.unwrap_or(0.0),
                b.collision,
                b.impact_speed_mps.unwrap_or(0.0)
            ));
            if let Some(why) = worse_than_aeb(&c) {
                failures.push(format!("k {k} {kmh} km/h {name}: {why}"));
            }
        }
    }
    println!("{}", table.join("\n"));
    assert!(failures.is_empty(), "{failures:#?}");
}

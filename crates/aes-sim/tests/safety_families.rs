//! The AES system (steering plus braking, `aes_core::Aes`) against the
//! AEB-only car, in the same scenario, over families of scenarios: ego
//! speed, target type and speed, detection distance, friction and road
//! curvature (issue #12, item 1; policy in `aes_core::policy`).
//!
//! Each family point runs twice, AES and AEB-only baseline, and asserts:
//! - never a collision where the AEB-only car avoids;
//! - where both collide, the AES impact speed is not above the AEB-only
//!   car's (within [`IMPACT_TOLERANCE_MPS`]);
//! - no evasive steering where braking alone avoids (the AEB-only car, a
//!   weaker brake than the AES's, stops in time);
//! - never silently off (the AES leaves Off in its first cycle and never
//!   returns to it);
//! - never off the road (on a curve the ego starts in steady cornering and
//!   the lane-keeping driver keeps its lane, `aes_sim::driver`).
//!
//! The table of every point is printed (`cargo test -p aes-sim --test
//! safety_families -- --nocapture`); docs/results.md carries it.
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

/// Rounding of the impact-speed comparison, m/s (the plant's put-to-rest
/// and contact detection resolve the speed to about this).
const IMPACT_TOLERANCE_MPS: f64 = 0.05;

/// What crosses or stands in the ego lane.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Target {
    /// A stopped car in the ego lane.
    StoppedCar,
    /// A 1 m × 1.6 m object in the ego lane (the paper's experiment).
    Object,
    /// A pedestrian crossing from the right at 1.5 m/s.
    Pedestrian,
    /// A cyclist crossing from the right at 4 m/s.
    Cyclist,
}

/// When the target is first reported.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Detection {
    /// From far away (95 m, or 1.5 stopping distances plus 10 m if less).
    Early,
    /// Late: at 60 % of the stopping distance at this friction (at least
    /// 12 m): braking alone cannot avoid.
    Late,
}

/// One family point.
#[derive(Clone, Copy, Debug)]
pub struct Point {
    pub speed_kmh: f64,
    pub target: Target,
    pub detection: Detection,
    pub mu: f64,
    pub curvature_per_m: f64,
}

/// Stopping distance v²/(2·0.9·μg) at the point's speed and friction, m.
fn stopping_m(p: &Point) -> f64 {
    let v = p.speed_kmh / 3.6;
    v * v / (2.0 * 0.9 * p.mu * 9.81)
}

/// The scenario of one point, as a TOML document (the public format).
pub fn scenario(p: &Point) -> Scenario {
    let v = p.speed_kmh / 3.6;
    let stop = stopping_m(p);
    let gap = match p.detection {
        Detection::Early => (1.5 * stop + 10.0).min(95.0),
        Detection::Late => (0.6 * stop).max(12.0),
    };
    // The target's centre is this far ahead of the ego's front bumper when
    // it becomes visible; the run starts 1 s earlier.
    let s_target = 2.0 + gap + v * 1.0;
    let arrive_s = (s_target - 2.0) / v;
    let (kind, d, speed, heading, size) = match p.target {
        Target::StoppedCar => ("vehicle", 0.0, 0.0, 0.0, ""),
        Target::Object => ("static", 0.0, 0.0, 0.0, "length_m = 1.0\nwidth_m = 1.6\n"),
        // Crossing from the right, timed to be mid-lane when the ego would
        // arrive at constant speed.
        Target::Pedestrian => (
            "pedestrian",
            -1.5 * arrive_s,
            1.5,
            core::f64::consts::FRAC_PI_2,
            "",
        ),
        Target::Cyclist => (
            "cyclist",
            -4.0 * arrive_s,
            4.0,
            core::f64::consts::FRAC_PI_2,
            "",
        ),
    };
    // Long enough to pass the target at constant speed, or to stop from
    // the detection on (1 s) at 0.8 μg, whichever is later.
    let duration = (arrive_s + 2.0)
        .max(1.5 + v / (0.8 * p.mu * 9.81))
        .min(arrive_s + 4.0);
    // On a curve the ego starts in steady cornering and the driver keeps its
    // lane (`[driver] mode = "lane_keeping"`); before, the driver held the
    // linear single-track curve angle open loop, and the ego left its lane
    // (and, braking, the road by up to 1.1 m) whatever the AES did. On the
    // straight road the default open-loop driver at 0.
    let (cornering, driver) = if p.curvature_per_m != 0.0 {
        ("start_cornering = true", "mode = \"lane_keeping\"")
    } else {
        ("", "")
    };
    let toml = format!(
        r#"name = "family"
duration_s = {duration}
control_mode = "combined"

[road]
left_edge_m = 5.25
right_edge_m = -1.75
lane_width_m = 3.5
curvature_per_m = {curv}
friction_coefficient = {mu}

[ego]
speed_mps = {v}
s_m = 0.0
vehicle = "passenger_car"
{cornering}
[driver]
{driver}

[sensor]
range_m = 100.0
field_of_view_rad = 2.5

[[targets]]
label = "target"
kind = "{kind}"
s_m = {s_target}
d_m = {d}
heading_rad = {heading}
speed_mps = {speed}
{size}hidden_until = {{ ego_gap_m = {gap} }}
"#,
        curv = p.curvature_per_m,
        mu = p.mu,
    );
    Scenario::from_toml_str(&toml, "family.toml").unwrap()
}

/// The outcome of one point.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub point: Point,
    pub aes_collision: bool,
    pub aes_impact_mps: f64,
    pub aeb_collision: bool,
    pub aeb_impact_mps: f64,
    /// The AES steered (intervention evading / evading_with_braking).
    pub evaded: bool,
    /// The AES braked (intervention braking).
    pub braked: bool,
    /// The AES was Off after its first cycle.
    pub off: bool,
    pub departure_m: f64,
}

pub fn run_point(p: &Point) -> Outcome {
    let sc = scenario(p);
    let mut aes = AesController::new(&sc).unwrap();
    let cmp: Comparison = run_with_baseline(&sc, &mut aes).unwrap();
    let r = &cmp.controller;
    let intervention = col(r, "status.aes.intervention");
    let state = col(r, "status.aes.state");
    let s = &r.summary;
    let b = &cmp.aeb.summary;
    Outcome {
        point: *p,
        aes_collision: s.collision,
        aes_impact_mps: s.impact_speed_mps.unwrap_or(0.0),
        aeb_collision: b.collision,
        aeb_impact_mps: b.impact_speed_mps.unwrap_or(0.0),
        evaded: intervention.iter().any(|c| *c >= 2.5),
        braked: intervention.iter().any(|c| (*c - 2.0).abs() < 0.5),
        // Off, or not running at all (the adapter could not express the
        // road, the core refused an input): "silently off" either way.
        off: state.iter().skip(1).any(|c| *c == 0.0) || s.aes_unavailable_cycles > 0,
        departure_m: s.max_road_departure_m,
    }
}

/// Points that still fail, with the reason (none: the last one, 70 km/h,
/// a stopped car seen late at μ 0.7, where the evasion at the friction
/// limit lagged its path by 0.23 m and side-swiped the car faster than the
/// AEB-only car hit it, holds since the evasive paths' checks cover the
/// tracking-error bound, `aes_core::collision::path_check::tracking_error_bound_m`).
/// A listed point that holds is reported; the assertions must hold for
/// every point.
const KNOWN: &[(f64, Target, f64, f64, &str)] = &[];

fn known(p: &Point) -> Option<&'static str> {
    KNOWN
        .iter()
        .find(|(v, t, mu, curvature, _)| {
            *v == p.speed_kmh
                && *t == p.target
                && *mu == p.mu
                && p.detection == Detection::Late
                && *curvature == p.curvature_per_m
        })
        .map(|k| k.4)
}

/// The violations of the five assertions at one point (empty: it holds).
pub fn violations(o: &Outcome) -> Vec<&'static str> {
    let mut v = Vec::new();
    if o.aes_collision && !o.aeb_collision {
        v.push("collision where AEB-only avoids");
    }
    if o.aes_collision
        && o.aeb_collision
        && o.aes_impact_mps > o.aeb_impact_mps + IMPACT_TOLERANCE_MPS
    {
        v.push("impact faster than AEB-only");
    }
    if o.evaded && !o.aeb_collision {
        v.push("steered where braking alone avoids");
    }
    if o.off {
        v.push("silently off");
    }
    if o.departure_m > 0.0 {
        v.push("left the road");
    }
    v
}

fn row(o: &Outcome) -> String {
    let p = &o.point;
    let f = |c: bool, s: f64| {
        if c {
            format!("hit {s:5.2}")
        } else {
            "  avoid  ".to_owned()
        }
    };
    format!(
        "| {:5.0} | {:10} | {:5} | {:4.1} | {:6.4} | {} | {} | {}{} | {:.2} | {}",
        p.speed_kmh,
        format!("{:?}", p.target),
        format!("{:?}", p.detection),
        p.mu,
        p.curvature_per_m,
        f(o.aes_collision, o.aes_impact_mps),
        f(o.aeb_collision, o.aeb_impact_mps),
        if o.braked { "B" } else { "-" },
        if o.evaded { "E" } else { "-" },
        o.departure_m,
        violations(o).join("; ")
    )
}

/// Runs `points`, prints the table, and fails listing every violation.
fn check_family(name: &str, points: &[Point]) {
    let mut failures = Vec::new();
    println!("\n{name}: | km/h | target | detection | mu | curvature | AES | AEB-only | branch | departure m | violation");
    for p in points {
        let o = run_point(p);
        println!("{}", row(&o));
        let failed = !violations(&o).is_empty();
        match known(p) {
            Some(why) if failed => println!("  known failure: {why}"),
            Some(_) => println!("  listed as known failure, now holds"),
            None if failed => failures.push(row(&o)),
            None => {}
        }
    }
    assert!(
        failures.is_empty(),
        "{name}: {} of {} points fail:\n{}",
        failures.len(),
        points.len(),
        failures.join("\n")
    );
}

fn grid(
    speeds_kmh: &[f64],
    targets: &[Target],
    detections: &[Detection],
    mus: &[f64],
    curvatures: &[f64],
) -> Vec<Point> {
    let mut points = Vec::new();
    for &speed_kmh in speeds_kmh {
        for &target in targets {
            for &detection in detections {
                for &mu in mus {
                    for &curvature_per_m in curvatures {
                        points.push(Point {
                            speed_kmh,
                            target,
                            detection,
                            mu,
                            curvature_per_m,
                        });
                    }
                }
            }
        }
    }
    points
}

/// Stationary targets in the lane, straight road: every speed, both
/// detections, three frictions.
#[test]
fn stationary_targets_family() {
    let points = grid(
        &[30.0, 50.0, 70.0, 100.0],
        &[Target::StoppedCar, Target::Object],
        &[Detection::Early, Detection::Late],
        &[0.3, 0.7, 1.2],
        &[0.0],
    );
    check_family("stationary", &points);
}

/// Stationary targets seen late at the frictions between the main family's
/// (μ 0.5 and 0.9): where the latest evasion runs near the friction limit
/// and the car lags its path (the tracking-error bound).
#[test]
fn stationary_targets_between_frictions_family() {
    let points = grid(
        &[60.0, 70.0, 80.0, 90.0],
        &[Target::StoppedCar, Target::Object],
        &[Detection::Late],
        &[0.5, 0.9],
        &[0.0],
    );
    check_family("stationary, between frictions", &points);
}

/// Stationary object on a left-hand curve of 300 m radius.
#[test]
fn stationary_on_a_curve_family() {
    let points = grid(
        &[50.0, 70.0, 100.0],
        &[Target::Object],
        &[Detection::Early, Detection::Late],
        &[0.7, 1.2],
        &[1.0 / 300.0],
    );
    check_family("stationary, curve", &points);
}

/// Stationary targets on tight left-hand curves (radius 60–150 m, where
/// the AES used not to run at all: the adapter's drivable space left out
/// the space's rear extent and the core refused it).
#[test]
fn stationary_on_tight_curves_family() {
    // (A scenario must stay within 0.9 half-turns of the road: the faster
    // runs are on the wider curves.)
    let mut points = grid(
        &[30.0],
        &[Target::StoppedCar, Target::Object],
        &[Detection::Early, Detection::Late],
        &[0.7, 1.2],
        &[1.0 / 60.0],
    );
    points.extend(grid(
        &[50.0],
        &[Target::StoppedCar, Target::Object],
        &[Detection::Early, Detection::Late],
        &[0.7, 1.2],
        &[1.0 / 100.0],
    ));
    points.extend(grid(
        &[50.0, 70.0],
        &[Target::StoppedCar, Target::Object],
        &[Detection::Early, Detection::Late],
        &[0.7, 1.2],
        &[1.0 / 150.0],
    ));
    check_family("stationary, tight curves", &points);
}

/// Crossing vulnerable road users, straight road, and two on a curve.
#[test]
fn crossing_targets_family() {
    let mut points = grid(
        &[30.0, 50.0, 70.0],
        &[Target::Pedestrian, Target::Cyclist],
        &[Detection::Early, Detection::Late],
        &[0.3, 0.7, 1.2],
        &[0.0],
    );
    points.extend(grid(
        &[50.0],
        &[Target::Pedestrian, Target::Cyclist],
        &[Detection::Early, Detection::Late],
        &[1.2],
        &[1.0 / 300.0],
    ));
    check_family("crossing", &points);
}

/// The issue's case: a stopped car seen from far away at 40–60 km/h: the
/// AES brakes and does not swerve.
#[test]
fn stopped_car_from_far_away_is_braked_for_not_swerved() {
    for speed_kmh in [40.0, 50.0, 60.0] {
        for mu in [0.7, 1.0, 1.2] {
            let p = Point {
                speed_kmh,
                target: Target::StoppedCar,
                detection: Detection::Early,
                mu,
                curvature_per_m: 0.0,
            };
            let o = run_point(&p);
            assert!(!o.aes_collision && o.braked && !o.evaded, "{}", row(&o));
        }
    }
}

/// The issue's case: `vru-crossing` in braking-only mode (no feasible
/// differential-braking path) must not hit faster than the AEB-only car.
#[test]
fn vru_crossing_braking_mode_is_not_worse_than_aeb() {
    let mut sc = aes_sim::catalog::scenario("vru-crossing").unwrap();
    sc.control_mode = aes_sim::scenario::ControlMode::Braking;
    let mut aes = AesController::new(&sc).unwrap();
    let cmp = run_with_baseline(&sc, &mut aes).unwrap();
    let s = &cmp.controller.summary;
    let b = &cmp.aeb.summary;
    println!(
        "vru-crossing braking: AES {:?} at {:?}, AEB {:?} at {:?}",
        s.collision, s.impact_speed_mps, b.collision, b.impact_speed_mps
    );
    if s.collision {
        assert!(b.collision);
        assert!(
            s.impact_speed_mps.unwrap() <= b.impact_speed_mps.unwrap() + IMPACT_TOLERANCE_MPS,
            "AES {:?} vs AEB {:?}",
            s.impact_speed_mps,
            b.impact_speed_mps
        );
    }
}

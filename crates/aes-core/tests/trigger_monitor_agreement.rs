//! Trigger and monitoring agree (issue #12, item 2): a path accepted by the
//! check of the trigger (`ranking::evaluate_paths`, from t0 on its coarse
//! grid, margin `safety_margin_m`) stays valid under the monitoring
//! (`selection::monitor_active`, from the current path time) for an
//! unchanged world, at every cycle along the path, over seeded scenes;
//! and the monitoring still sees a real change of the world.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::arithmetic_side_effects,
    clippy::cast_precision_loss
)]

use aes_core::collision::path_check::check_path;
use aes_core::drivable::{DrivableSpace, DEFAULT_STRIP_WIDTH_M};
use aes_core::limits::MAX_PATHS;
use aes_core::planner::{plan_paths, PathSet, PlanInput};
use aes_core::ranking::{evaluate_paths, PathEvaluation};
use aes_core::selection::{monitor_active, select_path};
use aes_core::target::{Target, TargetKind, TargetSet};
use aes_core::{Tuning, Vehicle};
use heapless::Vec;
use rand::{RngExt, SeedableRng};

/// Every target moved along its own prediction to `tau_s` (the world
/// `tau_s` later, exactly as predicted), in the same frame.
fn advanced(targets: &TargetSet, tau_s: f64) -> TargetSet {
    let mut out = TargetSet::new();
    for tracked in targets.iter() {
        let t = tracked.target();
        let s = t.state_at(tau_s);
        out.push(Target {
            x_m: s.x_m,
            y_m: s.y_m,
            heading_rad: s.heading_rad,
            speed_mps: s.speed_mps,
            ..*t
        })
        .unwrap();
    }
    out
}

struct Scene {
    tuning: Tuning,
    vehicle: Vehicle,
    set: PathSet,
    targets: TargetSet,
    drivable: DrivableSpace,
    selected: Option<usize>,
}

fn scene(rng: &mut rand_chacha::ChaCha8Rng) -> Scene {
    let vehicle = Vehicle::passenger_car();
    let tuning = Tuning::standard();
    let speed = rng.random_range(8.0..30.0);
    let (left, right) = (rng.random_range(3.0..7.0), rng.random_range(-3.0..-1.2));
    let mut set = PathSet::new();
    plan_paths(
        &vehicle,
        &tuning,
        &PlanInput::straight(speed, left, right),
        &mut set,
    )
    .unwrap();
    let drivable = DrivableSpace::new(left, right, DEFAULT_STRIP_WIDTH_M, 150.0, 0.0).unwrap();
    let mut targets = TargetSet::new();
    // One obstacle ahead in the lane (the reason to evade) and a few
    // moving targets around it.
    let ahead = speed * rng.random_range(0.8..1.6);
    targets
        .push(Target::stationary(
            ahead,
            rng.random_range(-0.5..0.5),
            0.0,
            1.0,
            1.6,
        ))
        .unwrap();
    for _ in 0..rng.random_range(0..5) {
        targets
            .push(Target {
                x_m: rng.random_range(5.0..70.0),
                y_m: rng.random_range(-6.0..9.0),
                heading_rad: rng.random_range(-3.1..3.1),
                speed_mps: rng.random_range(0.0..6.0),
                length_m: rng.random_range(0.4..4.5),
                width_m: rng.random_range(0.4..1.8),
                yaw_rate_radps: rng.random_range(-0.3..0.3),
                accel_mps2: 0.0,
                kind: TargetKind::Pedestrian,
            })
            .unwrap();
    }
    let mut evals: Vec<PathEvaluation, MAX_PATHS> = Vec::new();
    evaluate_paths(
        &vehicle,
        &tuning,
        set.paths(),
        &targets,
        &drivable,
        &mut evals,
    )
    .unwrap();
    let selected = select_path(&evals);
    Scene {
        tuning,
        vehicle,
        set,
        targets,
        drivable,
        selected,
    }
}

/// The property over seeded scenes: every accepted (selected) path is
/// valid at every 0.01 s cycle along it in the unchanged world. Also counts
/// how often the check used before this change (the coarse grid restarted
/// at the current time, full margin) disagreed, to show what was fixed.
#[test]
fn an_accepted_path_stays_valid_in_an_unchanged_world() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(12);
    let mut accepted = 0;
    let mut cycles = 0;
    let mut old_disagreements = 0;
    for case in 0..120 {
        let sc = scene(&mut rng);
        let Some(index) = sc.selected else {
            continue;
        };
        accepted += 1;
        let path = &sc.set.paths()[index];
        let steps = (path.duration_s() / 0.01) as usize;
        let mut old_flagged = false;
        for k in 1..steps {
            let tau = k as f64 * 0.01;
            let now = advanced(&sc.targets, tau);
            let v = monitor_active(path, tau, &sc.vehicle, &sc.tuning, &now, &sc.drivable);
            assert!(
                v.is_valid(),
                "case {case}: path {index} accepted at the trigger is {v:?} at tau = {tau} \
                 in an unchanged world"
            );
            cycles += 1;
            if !old_flagged && check_path(path, &sc.vehicle, &sc.tuning, &now, tau).collides() {
                old_flagged = true;
            }
        }
        if old_flagged {
            old_disagreements += 1;
        }
    }
    println!(
        "{accepted} accepted paths, {cycles} monitoring cycles, all valid; the former \
         monitoring check declared {old_disagreements} of them invalid in the same world"
    );
    assert!(
        accepted >= 40,
        "too few accepted paths to mean anything: {accepted}"
    );
}

/// The monitoring is not vacuous: a target that steps onto the rest of the
/// path (a real change of the world) invalidates it.
#[test]
fn a_real_change_of_the_world_invalidates_the_path() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let mut checked = 0;
    for _ in 0..60 {
        let sc = scene(&mut rng);
        let Some(index) = sc.selected else {
            continue;
        };
        let path = &sc.set.paths()[index];
        let tau = 0.3 * path.duration_s();
        let ahead = path.sample_at(tau + 0.5);
        let mut changed = advanced(&sc.targets, tau);
        changed
            .push(Target::stationary(ahead.x_m, ahead.y_m, 0.0, 0.5, 0.5))
            .unwrap();
        let v = monitor_active(path, tau, &sc.vehicle, &sc.tuning, &changed, &sc.drivable);
        assert!(
            !v.is_valid(),
            "a target on the path at tau + 0.5 s was not seen"
        );
        checked += 1;
    }
    assert!(checked >= 20, "{checked}");
}

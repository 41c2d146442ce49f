#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::arithmetic_side_effects
)]
//! Path rejection, ranking, selection and monitoring on planned path sets
//! (paper §IV-C, §IV-D): pedestrians ahead (standing, crossing), a blocked
//! side, cost ordering, monitoring of the active path, and the stage counts
//! of a sparse scene.

use aes_core::collision::path_check::{
    check_end_time_s, check_path, check_path_until, ego_body_at,
};
use aes_core::collision::{distance_obb_obb, intersection_test_obb_obb};
use aes_core::drivable::{DrivableSpace, DEFAULT_STRIP_WIDTH_M};
use aes_core::limits::MAX_PATHS;
use aes_core::path::{Path, Side};
use aes_core::planner::{plan_paths, PathSet, PlanInput};
use aes_core::ranking::{evaluate_paths, PathEvaluation, RejectReason};
use aes_core::selection::{monitor_active, resample_fine, select_path, PathValidity};
use aes_core::target::{Target, TargetKind, TargetSet};
use aes_core::{Tuning, Vehicle};
use heapless::Vec;

const SPEED: f64 = 20.0;
/// Two lanes of 3.5 m, the ego in the centre of the right one.
const LEFT: f64 = 5.25;
const RIGHT: f64 = -1.75;

fn setup(left: f64, right: f64) -> (Vehicle, Tuning, PathSet, DrivableSpace) {
    let vehicle = Vehicle::passenger_car();
    let tuning = Tuning::standard();
    vehicle.validate().unwrap();
    tuning.validate().unwrap();
    let mut set = PathSet::new();
    plan_paths(
        &vehicle,
        &tuning,
        &PlanInput::straight(SPEED, left, right),
        &mut set,
    )
    .unwrap();
    assert!(!set.is_empty());
    let drivable = DrivableSpace::new(left, right, DEFAULT_STRIP_WIDTH_M, 120.0, 0.0).unwrap();
    (vehicle, tuning, set, drivable)
}

fn evaluate(
    vehicle: &Vehicle,
    tuning: &Tuning,
    set: &PathSet,
    targets: &TargetSet,
    drivable: &DrivableSpace,
) -> Vec<PathEvaluation, MAX_PATHS> {
    let mut out = Vec::new();
    evaluate_paths(vehicle, tuning, set.paths(), targets, drivable, &mut out).unwrap();
    assert_eq!(out.len(), set.len());
    out
}

fn pedestrian(x: f64, y: f64, heading: f64, speed: f64) -> Target {
    Target {
        x_m: x,
        y_m: y,
        heading_rad: heading,
        speed_mps: speed,
        length_m: 0.5,
        width_m: 0.5,
        yaw_rate_radps: 0.0,
        accel_mps2: 0.0,
        kind: TargetKind::Pedestrian,
    }
}

/// Independent dense (1 ms) check of the bare body plus safety margin.
fn dense_contact(path: &Path, vehicle: &Vehicle, tuning: &Tuning, targets: &TargetSet) -> bool {
    let n = (path.duration_s() / 1e-3) as u32;
    (0..=n).any(|k| {
        let t = f64::from(k) * 1e-3;
        let ego = ego_body_at(&path.sample_at(t), vehicle, tuning.safety_margin_m);
        targets
            .iter()
            .any(|tracked| intersection_test_obb_obb(&ego, &tracked.pose_at(t)))
    })
}

#[test]
fn every_planned_path_is_feasible_in_an_empty_scene() {
    // Planner and drivable check agree: the planner keeps body + lateral
    // margin inside the limits; the swept-body check must accept that.
    let (vehicle, tuning, set, drivable) = setup(LEFT, RIGHT);
    let evals = evaluate(&vehicle, &tuning, &set, &TargetSet::new(), &drivable);
    for (i, e) in evals.iter().enumerate() {
        assert!(e.feasible, "path {i} rejected: {e:?}");
        assert_eq!(e.proximity_cost, 0.0);
        assert!(e.severity_cost > 0.0);
    }
}

#[test]
fn standing_pedestrian_narrow_paths_collide_wider_ones_pass() {
    let (vehicle, tuning, set, drivable) = setup(LEFT, RIGHT);
    let mut targets = TargetSet::new();
    targets.push(pedestrian(30.0, 0.0, 0.0, 0.0)).unwrap();
    let evals = evaluate(&vehicle, &tuning, &set, &targets, &drivable);
    let left = &evals[..set.left().len()];
    let right = &evals[set.left().len()..];
    // Right: at most 0.7 m of room, a pedestrian on the centre line: all
    // right paths collide with target 0.
    assert!(right
        .iter()
        .all(|e| e.reason == RejectReason::Collision && e.target_index == Some(0)));
    // Left, ordered by increasing reach: a prefix collides, the rest pass.
    let first_free = left
        .iter()
        .position(|e| e.feasible)
        .expect("some left path passes");
    assert!(first_free > 0, "the narrowest left path must collide");
    assert!(left[..first_free]
        .iter()
        .all(|e| e.reason == RejectReason::Collision));
    assert!(left[first_free..].iter().all(|e| e.feasible));
    // The collision is found around the time the ego reaches the pedestrian
    // (front bumper at x = 30 − 0.25 after ≈ (29.75 − 2.16)/20 = 1.38 s).
    let t = left[0].collision_time_s.unwrap();
    assert!(t > 1.0 && t < 1.8, "{t}");
    // Independent dense check agrees on every verdict the coarse check
    // calls free (conservative: free ⇒ no dense contact).
    for (e, path) in evals.iter().zip(set.paths()) {
        if e.feasible {
            assert!(!dense_contact(path, &vehicle, &tuning, &targets));
        }
    }
    let chosen = select_path(&evals).unwrap();
    assert!(evals[chosen].feasible);
    assert_eq!(set.paths()[chosen].side(), Side::Left);
    // Proximity falls with distance: wider feasible left paths pass farther
    // and cost less proximity; severity rises with reach.
    let feasible_left = &left[first_free..];
    for pair in feasible_left.windows(2) {
        assert!(pair[1].proximity_cost < pair[0].proximity_cost, "{pair:?}");
        assert!(pair[1].severity_cost > pair[0].severity_cost, "{pair:?}");
    }
    // Fine resampling of the selection for the controller.
    let fine = resample_fine(&set.paths()[chosen], &tuning).unwrap();
    assert!(
        (fine.samples().last().unwrap().time_s - set.paths()[chosen].duration_s()).abs() < 1e-12
    );
    assert_eq!(fine.samples()[1].time_s, tuning.fine_dt_s);
}

#[test]
fn crossing_pedestrian_selected_path_is_clear_of_it() {
    // A pedestrian crossing from the right at 1.5 m/s, 35 m ahead, reaching
    // the ego's lane centre as the ego arrives; a wide road both sides.
    let (vehicle, tuning, set, drivable) = setup(5.25, -5.25);
    let mut targets = TargetSet::new();
    targets
        .push(pedestrian(35.0, -2.6, core::f64::consts::FRAC_PI_2, 1.5))
        .unwrap();
    let evals = evaluate(&vehicle, &tuning, &set, &targets, &drivable);
    assert!(evals.iter().any(|e| e.reason == RejectReason::Collision));
    let chosen = select_path(&evals).expect("a feasible path exists");
    let path = &set.paths()[chosen];
    assert!(!dense_contact(path, &vehicle, &tuning, &targets));
    // Its clearance is what the proximity cost saw.
    let collision = check_path(path, &vehicle, &tuning, &targets, 0.0);
    assert!(collision.min_distance_m > 0.0 && collision.min_distance_m.is_finite());
    let t_min = collision
        .min_distance_per_sample_m
        .iter()
        .position(|&d| d == collision.min_distance_m)
        .map(|k| collision.grid.time(k))
        .unwrap();
    let d = distance_obb_obb(
        &ego_body_at(&path.sample_at(t_min), &vehicle, 0.0),
        &targets.pose_at(0, t_min).unwrap(),
    );
    assert!((d - collision.min_distance_m).abs() < 1e-12);
}

#[test]
fn blocked_left_side_rejects_left_paths_as_drivable() {
    let (vehicle, tuning, set, mut drivable) = setup(LEFT, RIGHT);
    // The left lane is blocked beyond d = 1.25 from s = 15 m to 70 m
    // (strip edges at 1.25: a body reaching d > 1.25 there leaves the space).
    drivable.block(15.0, 70.0, 1.25, LEFT).unwrap();
    let evals = evaluate(&vehicle, &tuning, &set, &TargetSet::new(), &drivable);
    let half_width = 0.5 * vehicle.width_m;
    let mut rejected = 0;
    for (e, path) in evals.iter().zip(set.paths()) {
        match path.side() {
            Side::Right => assert!(e.feasible, "{e:?}"),
            Side::Left => {
                if path.max_lateral_offset_m() + half_width > 1.4 {
                    assert_eq!(e.reason, RejectReason::Drivable, "{e:?}");
                    assert!(!e.feasible);
                    let t = e.drivable_exit_time_s.unwrap();
                    assert!(t > 0.0 && t < path.duration_s());
                    rejected += 1;
                }
                if path.max_lateral_offset_m() + half_width < 1.1 {
                    assert!(e.feasible, "{e:?}");
                }
            }
        }
    }
    assert!(rejected >= set.left().len() / 2, "{rejected}");
    // With nothing else in the way the cheapest path is a right path.
    let chosen = select_path(&evals).unwrap();
    assert_eq!(set.paths()[chosen].side(), Side::Right);
}

#[test]
fn active_path_becomes_invalid_when_a_target_moves_into_it() {
    let (vehicle, tuning, set, drivable) = setup(LEFT, RIGHT);
    let mut targets = TargetSet::new();
    targets.push(pedestrian(30.0, 0.0, 0.0, 0.0)).unwrap();
    let evals = evaluate(&vehicle, &tuning, &set, &targets, &drivable);
    let chosen = select_path(&evals).unwrap();
    let path = &set.paths()[chosen];
    // One second in, the pedestrian has not moved: still valid.
    let now = 1.0;
    assert_eq!(
        monitor_active(path, now, &vehicle, &tuning, &targets, &drivable),
        PathValidity::Valid
    );
    // Debris is now reported on the evasive path, where the CoG will be at
    // now + 1 s: the ego hits it about 0.1 s earlier (front overhang).
    let ahead = path.sample_at(now + 1.0);
    let mut now_targets = targets.clone();
    now_targets
        .push(Target::stationary(ahead.x_m, ahead.y_m, 0.0, 1.0, 1.0))
        .unwrap();
    match monitor_active(path, now, &vehicle, &tuning, &now_targets, &drivable) {
        PathValidity::Collides {
            time_s,
            earliest_time_s,
            target_index,
        } => {
            assert_eq!(target_index, 1);
            assert!(time_s > now + 0.6 && time_s <= now + 1.0, "{time_s}");
            assert!(earliest_time_s <= time_s && earliest_time_s >= now);
        }
        other => panic!("expected a collision, got {other:?}"),
    }
    // A stationary target already passed (behind the ego) does not matter.
    let mut behind = TargetSet::new();
    behind
        .push(Target::stationary(5.0, 0.0, 0.0, 1.0, 1.0))
        .unwrap();
    assert!(monitor_active(path, 1.5, &vehicle, &tuning, &behind, &drivable).is_valid());
    // The drivable space narrowing ahead of the ego invalidates it too.
    let mut narrowed = drivable.clone();
    narrowed.block(45.0, 60.0, 0.75, LEFT).unwrap();
    assert!(matches!(
        monitor_active(path, now, &vehicle, &tuning, &targets, &narrowed),
        PathValidity::LeavesDrivableSpace { .. }
    ));
}

#[test]
fn sparse_scene_is_decided_mostly_by_circumscribed_circles() {
    let (vehicle, tuning, set, drivable) = setup(LEFT, RIGHT);
    let mut targets = TargetSet::new();
    targets.push(pedestrian(30.0, 0.0, 0.0, 0.0)).unwrap();
    targets
        .push(Target::stationary(60.0, 4.5, 0.0, 4.5, 1.8))
        .unwrap();
    targets.push(pedestrian(45.0, -4.0, 0.0, 1.0)).unwrap();
    let evals = evaluate(&vehicle, &tuning, &set, &targets, &drivable);
    for (e, path) in evals.iter().zip(set.paths()) {
        let c = e.stage_counts;
        let end = check_end_time_s(path, &tuning);
        let samples = check_path_until(path, &vehicle, &tuning, &targets, 0.0, end)
            .min_distance_per_sample_m
            .len() as u32;
        if e.feasible {
            // Every (sample, target) pair was decided exactly once.
            assert_eq!(c.total(), samples * 3);
            assert_eq!(c.inscribed_hit + c.sat_hit, 0);
            assert!(c.circumscribed_free * 10 >= c.total() * 8, "{c:?}");
        } else if e.reason == RejectReason::Collision {
            // The check stops at the first colliding pair.
            assert_eq!(c.inscribed_hit + c.sat_hit, 1, "{c:?}");
        }
    }
}

#[test]
fn planned_paths_on_a_curved_road_and_when_replanning_fit_the_drivable_space() {
    // The planner's body-inside guarantee and this module's swept-body
    // check agree on a curved road and from a non-zero initial state.
    let vehicle = Vehicle::passenger_car();
    let tuning = Tuning::standard();
    for (kappa, heading, yaw_rate, speed) in [
        (0.004, 0.0, 0.004 * 20.0, 20.0),
        (-0.006, 0.0, -0.006 * 15.0, 15.0),
        (0.0, 0.05, 0.1, 20.0),
        (0.003, -0.04, 0.0, 25.0),
    ] {
        let mut input = PlanInput::straight(speed, LEFT, RIGHT);
        input.road_curvature_per_m = kappa;
        input.heading_rad = heading;
        input.yaw_rate_radps = yaw_rate;
        let mut set = PathSet::new();
        plan_paths(&vehicle, &tuning, &input, &mut set).unwrap();
        // Long enough for the paths and their post-manoeuvre horizon.
        let drivable =
            DrivableSpace::new(LEFT, RIGHT, DEFAULT_STRIP_WIDTH_M, 200.0, kappa).unwrap();
        let evals = evaluate(&vehicle, &tuning, &set, &TargetSet::new(), &drivable);
        for (i, e) in evals.iter().enumerate() {
            assert!(
                e.feasible,
                "κ={kappa} ψ0={heading}: path {i} of {} rejected: {e:?}",
                set.len()
            );
        }
    }
}

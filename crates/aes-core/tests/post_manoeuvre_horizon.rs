#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::arithmetic_side_effects
)]
//! The end of the manoeuvre (issue 12, item 3): the checks of a new plan and
//! of the active path go on for `Tuning::post_manoeuvre_horizon_s` after t9,
//! along the path's end lane at its end speed, against every predicted
//! target (oncoming ones included).

use aes_core::drivable::{DrivableSpace, DEFAULT_STRIP_WIDTH_M};
use aes_core::limits::MAX_PATHS;
use aes_core::planner::{plan_paths, PathSet, PlanInput};
use aes_core::ranking::{evaluate_path, evaluate_paths, PathEvaluation, RejectReason};
use aes_core::road::to_road;
use aes_core::selection::{monitor_active, PathValidity};
use aes_core::target::{Target, TargetKind, TargetSet};
use aes_core::{Tuning, Vehicle};
use heapless::Vec;

const SPEED: f64 = 20.0;
/// Three lanes of 3.5 m, the ego in the centre of the right one.
const LEFT: f64 = 8.75;
const RIGHT: f64 = -1.75;

fn car(x: f64, y: f64, heading: f64, speed: f64) -> Target {
    Target {
        x_m: x,
        y_m: y,
        heading_rad: heading,
        speed_mps: speed,
        length_m: 4.5,
        width_m: 1.8,
        yaw_rate_radps: 0.0,
        accel_mps2: 0.0,
        kind: TargetKind::Vehicle,
    }
}

fn evaluate(
    tuning: &Tuning,
    set: &PathSet,
    targets: &TargetSet,
    drivable: &DrivableSpace,
) -> Vec<PathEvaluation, MAX_PATHS> {
    let mut out = Vec::new();
    evaluate_paths(
        &Vehicle::passenger_car(),
        tuning,
        set.paths(),
        targets,
        drivable,
        &mut out,
    )
    .unwrap();
    out
}

/// A stopped car in the ego lane 40 m ahead; an oncoming car (20 m/s) in
/// the lane at y = 7 m, placed so that it passes the ego's position about
/// 1 s after t9 of a reference path. Every left path that is feasible
/// without the oncoming car and ends in that lane is rejected for a
/// collision after its t9; every one ending in a free lane stays feasible
/// with the same cost ranking inputs; with a zero horizon the checks end at
/// t9 and the oncoming car rejects nothing.
#[test]
fn a_path_ending_in_a_lane_with_an_oncoming_car_is_rejected_one_ending_in_a_free_lane_accepted() {
    let vehicle = Vehicle::passenger_car();
    let tuning = Tuning::standard();
    let mut set = PathSet::new();
    plan_paths(
        &vehicle,
        &tuning,
        &PlanInput::straight(SPEED, LEFT, RIGHT),
        &mut set,
    )
    .unwrap();
    let drivable = DrivableSpace::new(LEFT, RIGHT, DEFAULT_STRIP_WIDTH_M, 250.0, 0.0).unwrap();
    let mut obstacle = TargetSet::new();
    obstacle.push(car(40.0, 0.0, 0.0, 0.0)).unwrap();
    let free = evaluate(&tuning, &set, &obstacle, &drivable);

    // Place the oncoming car on the widest feasible left path's end lane.
    let widest = set
        .paths()
        .iter()
        .zip(free.iter())
        .filter(|(_, e)| e.feasible)
        .max_by(|(a, _), (b, _)| {
            a.max_lateral_offset_m()
                .partial_cmp(&b.max_lateral_offset_m())
                .unwrap()
        })
        .map(|(p, _)| *p)
        .unwrap();
    let t9 = widest.duration_s();
    let lane_y = 7.0;
    assert!(
        (widest.sample_at(t9).y_m - lane_y).abs() < 1.5,
        "the widest path ends in the left lane: {}",
        widest.sample_at(t9).y_m
    );
    let meet = t9 + 1.0;
    let x0 = widest.sample_at(meet).x_m + SPEED * meet;
    let mut with_oncoming = obstacle.clone();
    with_oncoming
        .push(car(x0, lane_y, core::f64::consts::PI, SPEED))
        .unwrap();
    let evals = evaluate(&tuning, &set, &with_oncoming, &drivable);

    let half_widths = 0.5 * (vehicle.width_m + 1.8) + tuning.safety_margin_m;
    let (mut rejected, mut kept) = (0, 0);
    for ((path, before), after) in set.paths().iter().zip(free.iter()).zip(evals.iter()) {
        if !before.feasible {
            assert!(!after.feasible);
            continue;
        }
        let end = path.sample_at(path.duration_s());
        // The end lane meets the oncoming car inside the horizon (its
        // position at t9 + T_p is beyond the meeting point of the reference).
        let in_its_lane = (end.y_m - lane_y).abs() < half_widths - 0.05;
        let clear_of_it = (end.y_m - lane_y).abs() > half_widths + 0.3;
        if in_its_lane {
            assert!(
                !after.feasible,
                "ends at y = {} next to the oncoming car",
                end.y_m
            );
            assert_eq!(after.reason, RejectReason::Collision);
            let hit = after.collision_time_s.unwrap();
            assert!(
                hit > path.duration_s()
                    && hit <= path.duration_s() + tuning.post_manoeuvre_horizon_s,
                "collision at {hit} s, t9 {} s",
                path.duration_s()
            );
            rejected += 1;
        } else if clear_of_it {
            assert!(after.feasible, "ends at y = {} in a free lane", end.y_m);
            kept += 1;
        }
        // The batch and the single evaluation agree, horizon included.
        assert_eq!(
            *after,
            evaluate_path(&vehicle, &tuning, path, &with_oncoming, &drivable)
        );
    }
    assert!(
        rejected >= 1 && kept >= 1,
        "rejected {rejected}, kept {kept}"
    );

    // Without the horizon the checks end at t9: the oncoming car, still
    // 40 m away at t9, rejects nothing.
    let mut no_horizon = tuning.clone();
    no_horizon.post_manoeuvre_horizon_s = 0.0;
    let short = evaluate(&no_horizon, &set, &with_oncoming, &drivable);
    for (before, after) in free.iter().zip(short.iter()) {
        assert_eq!(before.feasible, after.feasible);
    }

    // The monitoring of the active path sees the same: the widest path,
    // checked from 0.5 s on against the targets at that instant, collides
    // after t9.
    let mut later = obstacle.clone();
    later
        .push(car(x0 - 0.5 * SPEED, lane_y, core::f64::consts::PI, SPEED))
        .unwrap();
    match monitor_active(&widest, 0.5, &vehicle, &tuning, &later, &drivable) {
        PathValidity::Collides {
            time_s,
            target_index,
            ..
        } => {
            assert!(time_s > t9, "{time_s}");
            assert_eq!(target_index, 1);
        }
        other => panic!("{other:?}"),
    }
    assert_eq!(
        monitor_active(&widest, 0.5, &vehicle, &no_horizon, &later, &drivable),
        PathValidity::Valid
    );
}

/// A path whose end lane is blocked (a narrowing road, a closed lane) within
/// the horizon is rejected by the drivable check after t9; a horizon that
/// merely outruns the perceived space (its far end) rejects nothing.
#[test]
fn the_drivable_check_covers_the_horizon() {
    let vehicle = Vehicle::passenger_car();
    let tuning = Tuning::standard();
    let mut set = PathSet::new();
    plan_paths(
        &vehicle,
        &tuning,
        &PlanInput::straight(SPEED, LEFT, RIGHT),
        &mut set,
    )
    .unwrap();
    let path = set.paths()[0];
    let t9 = path.duration_s();
    let end = path.sample_at(t9);
    // The end lane closes 1 s of driving after t9 (front bumper included).
    let s_block = end.x_m + SPEED + vehicle.cog_to_front_bumper_m();
    let mut drivable = DrivableSpace::new(LEFT, RIGHT, DEFAULT_STRIP_WIDTH_M, 250.0, 0.0).unwrap();
    drivable
        .block(s_block, s_block + 5.0, end.y_m - 0.5, end.y_m + 0.5)
        .unwrap();
    let e = evaluate_path(&vehicle, &tuning, &path, &TargetSet::new(), &drivable);
    assert_eq!(e.reason, RejectReason::Drivable);
    let exit = e.drivable_exit_time_s.unwrap();
    assert!(exit > t9 && exit < t9 + 1.1, "exit {exit}, t9 {t9}");
    let mut no_horizon = tuning.clone();
    no_horizon.post_manoeuvre_horizon_s = 0.0;
    assert!(evaluate_path(&vehicle, &no_horizon, &path, &TargetSet::new(), &drivable).feasible);
    // The perceived space ends 1 s after t9: the horizon beyond it is not
    // a departure (nothing is known there), before t9 it would be.
    let short = DrivableSpace::new(LEFT, RIGHT, DEFAULT_STRIP_WIDTH_M, s_block, 0.0).unwrap();
    assert!(evaluate_path(&vehicle, &tuning, &path, &TargetSet::new(), &short).feasible);
    let shorter =
        DrivableSpace::new(LEFT, RIGHT, DEFAULT_STRIP_WIDTH_M, end.x_m - 5.0, 0.0).unwrap();
    assert_eq!(
        evaluate_path(&vehicle, &tuning, &path, &TargetSet::new(), &shorter).reason,
        RejectReason::Drivable
    );
}

/// After t9 a planned path continues along its end lane: constant Frenet
/// offset on a curved road (a circle about the road's centre), at the t9
/// speed.
#[test]
fn after_t9_the_path_follows_its_end_lane_on_a_curve() {
    let vehicle = Vehicle::passenger_car();
    let tuning = Tuning::standard();
    for kappa in [0.004, -0.004, 0.01] {
        let input = PlanInput {
            road_curvature_per_m: kappa,
            yaw_rate_radps: SPEED * kappa,
            ..PlanInput::straight(SPEED, 5.25, RIGHT)
        };
        let mut set = PathSet::new();
        plan_paths(&vehicle, &tuning, &input, &mut set).unwrap();
        for path in set.paths() {
            let t9 = path.duration_s();
            let end = path.sample_at(t9);
            let d9 = to_road(end.x_m, end.y_m, kappa).d_m;
            assert!(
                (path.end_curvature_per_m() - kappa / (1.0 - kappa * d9)).abs() < 1e-12,
                "end curvature"
            );
            for k in 1..=20 {
                let s = path.sample_at(t9 + 0.1 * f64::from(k));
                let d = to_road(s.x_m, s.y_m, kappa).d_m;
                // The heading at t9 is the planner's (parallel to the road
                // to < 0.01 rad), so the offset drifts by at most that
                // heading times the distance driven.
                let drift = 0.01 * SPEED * 0.1 * f64::from(k);
                assert!(
                    (d - d9).abs() <= drift,
                    "kappa {kappa} k {k}: d {d} vs d9 {d9}"
                );
                assert_eq!(s.speed_mps, end.speed_mps);
            }
        }
    }
}

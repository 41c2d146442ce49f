//! The adapter's fallback when the road cannot be expressed as a drivable
//! space (here a bend of 5 m radius, |κ|·edge offset > 0.5): the evasion is
//! unavailable and the run says why, but the AES still brakes for a car
//! stopped ahead — as the AEB-only car would (before, it did nothing at
//! all).
#![allow(clippy::unwrap_used, clippy::indexing_slicing)]

use aes_sim::interface::{Controller, ControllerInput, EgoMeasurement, RoadGeometry};
use aes_sim::perception::SensedTarget;
use aes_sim::scenario::TargetKind;
use aes_sim::{catalog, AesController};

fn input(t_s: f64, gap_m: f64, curvature_per_m: f64) -> ControllerInput {
    let speed = 15.0;
    ControllerInput {
        t_s,
        ego: EgoMeasurement {
            x_m: speed * t_s,
            speed_mps: speed,
            ..EgoMeasurement::default()
        },
        targets: vec![SensedTarget {
            id: 0,
            kind: TargetKind::Vehicle,
            x_m: gap_m - speed * t_s,
            y_m: 0.0,
            heading_rad: 0.0,
            vx_mps: 0.0,
            vy_mps: 0.0,
            length_m: 4.5,
            width_m: 1.8,
            age_s: 0.0,
        }],
        obstacles: Vec::new(),
        road: RoadGeometry {
            lane_width_m: 3.5,
            left_edge_offset_m: 5.25,
            right_edge_offset_m: -1.75,
            curvature_per_m,
            reference_curvature_per_m: curvature_per_m,
            friction_coefficient: 1.0,
            ..RoadGeometry::default()
        },
        driver_steering_wheel_angle_rad: 0.0,
        driver_road_wheel_angle_rad: 0.0,
    }
}

#[test]
fn off_the_road_the_aes_cannot_evade_but_still_brakes() {
    let sc = catalog::scenario("vru-crossing").unwrap();
    for (curvature_per_m, no_space) in [(0.0, false), (0.2, true)] {
        let mut aes = AesController::new(&sc).unwrap();
        let mut braked = false;
        let mut unavailable = None;
        // A car stopped 12 m ahead of the CoG at 15 m/s: braking must start
        // within the first cycles.
        for k in 0..40 {
            let r = aes.step(
                f64::from(k) * 0.01,
                &input(f64::from(k) * 0.01, 12.0, curvature_per_m),
            );
            braked |= r.brake_force_n.iter().sum::<f64>() > 1000.0;
            unavailable = unavailable.or(r.unavailable_reason);
        }
        assert!(braked, "curvature {curvature_per_m}: never braked");
        assert_eq!(unavailable.is_some(), no_space, "{unavailable:?}");
    }
}

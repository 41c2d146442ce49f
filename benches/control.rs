//! Motion-control benchmarks (paper §IV-G): the closed-form pole placement
//! and one full `MotionController::step` (tracking errors over a 600-sample
//! fine path, gains, feed-forward, saturation, brake allocation).
use core::hint::black_box;

use aes_core::control::{
    lateral_gains, ControlInput, ControlMode, ControllerState, MotionController, Pose2,
};
use aes_core::path::PathSample;
use aes_core::{Tuning, Vehicle};
use aes_testkit::paths::LaneChange;
use criterion::{criterion_group, criterion_main, Criterion};

/// A 6 s lane change (3.5 m in 3 s at 20 m/s) on the 0.01 s fine grid,
/// κ(t) = κ_m·sin(2π t/T) integrated with the midpoint rule.
fn lane_change_path() -> Vec<PathSample> {
    let (u, dt) = (20.0, 0.01);
    let lane_change = LaneChange {
        speed_mps: u,
        offset_m: 3.5,
        duration_s: 3.0,
        lead_s: 0.5,
    };
    let heading = |t: f64| lane_change.heading_rad(t);
    let kappa = |t: f64| lane_change.curvature_per_m(t);
    let (mut x, mut y) = (0.0, 0.0);
    (0..600)
        .map(|i| {
            let t = f64::from(i) * dt;
            let s = PathSample {
                time_s: t,
                x_m: x,
                y_m: y,
                heading_rad: heading(t),
                curvature_per_m: kappa(t),
                speed_mps: u,
                accel_x_mps2: 0.0,
            };
            let h = heading(t + 0.5 * dt);
            x += u * dt * h.cos();
            y += u * dt * h.sin();
            s
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let vehicle = Vehicle::passenger_car();
    let tuning = Tuning::standard();
    c.bench_function("control/lateral_gains_combined", |b| {
        b.iter(|| {
            lateral_gains(
                black_box(&vehicle),
                black_box(17.3),
                black_box(tuning.controller_poles_per_s),
                ControlMode::Combined,
                black_box(tuning.combined_brake_share),
            )
        });
    });

    let ctrl = MotionController::try_new(&vehicle, &tuning).expect("valid preset");
    let path = lane_change_path();
    // Ego in the middle of the manoeuvre, slightly off the path.
    let mid = path.get(200).copied().expect("600 samples");
    for mode in [ControlMode::Steering, ControlMode::Combined] {
        let input = ControlInput {
            path_samples: &path,
            ego_in_path_frame: Pose2 {
                x_m: mid.x_m,
                y_m: mid.y_m - 0.05,
                heading_rad: mid.heading_rad + 0.01,
            },
            speed_mps: 20.0,
            lateral_velocity_mps: 0.05,
            yaw_rate_radps: 0.1,
            accel_x_mps2: 0.0,
            accel_y_mps2: 2.0,
            driver_steering_angle_rad: 0.02,
            mode,
            mu: 1.0,
            dt_s: tuning.fine_dt_s,
            steer_actuator_ok: true,
            brake_actuator_ok: true,
        };
        let name = match mode {
            ControlMode::Steering => "control/step_steering_600_samples",
            ControlMode::Braking => "control/step_braking_600_samples",
            ControlMode::Combined => "control/step_combined_600_samples",
        };
        c.bench_function(name, |b| {
            let mut state = ControllerState::new();
            b.iter(|| ctrl.step(black_box(&mut state), black_box(&input)));
        });
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);

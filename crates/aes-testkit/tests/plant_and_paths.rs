//! The kit's plant and reference path against their closed forms: the
//! steady-state yaw rate of the single track, the actuator's rate limit,
//! braking as F/m, and a lane change whose heading is the integral of u·κ.

use aes_core::aes::{Aes, AesConfig, StepInput, StepOutput};
use aes_core::control::ControlMode;
use aes_core::state_machine::AesState;
use aes_core::target::TargetSet;
use aes_core::{Tuning, Vehicle};
use aes_testkit::paths::LaneChange;
use aes_testkit::plant::{KinematicPlant, SteeringActuator};
use aes_testkit::world::test_road;

/// A real output of one cycle, turned into a steering (or braking) command.
fn command(steering_angle_rad: f64, brake_forces_n: [f64; 4]) -> StepOutput {
    let mut aes = Aes::new(AesConfig::standard(
        Vehicle::passenger_car(),
        Tuning::standard(),
    ))
    .unwrap();
    let targets = TargetSet::new();
    let drivable = test_road(0.0).unwrap();
    let mut out = aes.step(&StepInput::nominal(
        0.0,
        KinematicPlant::new(20.0).ego,
        &targets,
        &drivable,
    ));
    out.state = AesState::InRegulation;
    out.active_mode = Some(ControlMode::Steering);
    out.steering_angle_rad = steering_angle_rad;
    out.yaw_moment_nm = 0.0;
    out.brake_forces_n = brake_forces_n;
    out
}

#[test]
fn a_constant_steering_command_settles_at_the_single_track_yaw_rate() {
    let v = Vehicle::passenger_car();
    let delta = 0.01;
    let out = command(delta, [0.0; 4]);
    for actuator in [SteeringActuator::Ideal, SteeringActuator::standard()] {
        let mut plant = KinematicPlant {
            actuator,
            ..KinematicPlant::new(20.0)
        };
        let mut previous_angle = plant.wheel_angle_rad;
        for _ in 0..500 {
            plant.advance(&v, &out, 0.0, 0.01);
            if actuator != SteeringActuator::Ideal {
                let step = (plant.wheel_angle_rad - previous_angle).abs();
                assert!(step <= v.max_road_wheel_rate_radps * 0.01 * (1.0 + 1e-12));
            }
            previous_angle = plant.wheel_angle_rad;
        }
        let u = 20.0;
        let expected = u * delta / (v.wheelbase_m() + v.understeer_gradient_rad_per_mps2() * u * u);
        let r = plant.ego.yaw_rate_radps;
        assert!(
            (r - expected).abs() < 1e-9 * expected,
            "{actuator:?}: {r} vs {expected}"
        );
        assert_eq!(plant.ego.accel_y_mps2, u * r);
        assert!(
            plant.ego.y_m > 0.0 && plant.ego.heading_rad > 0.0,
            "turns left"
        );
    }
}

#[test]
fn without_the_aes_the_actuator_follows_the_driver() {
    let v = Vehicle::passenger_car();
    let mut out = command(0.05, [0.0; 4]);
    out.state = AesState::Monitoring;
    let mut plant = KinematicPlant::new(20.0);
    for _ in 0..300 {
        plant.advance(&v, &out, -0.002, 0.01);
    }
    assert!((plant.wheel_angle_rad + 0.002).abs() < 1e-9);
    assert!(plant.ego.yaw_rate_radps < 0.0);
}

#[test]
fn brake_forces_decelerate_the_mass_down_to_standstill() {
    let v = Vehicle::passenger_car();
    let force_n = 2000.0;
    let out = command(0.0, [force_n; 4]);
    let mut plant = KinematicPlant::new(2.0);
    plant.advance(&v, &out, 0.0, 0.01);
    let ax = -4.0 * force_n / v.mass_kg;
    assert_eq!(plant.ego.accel_x_mps2, ax);
    assert!((plant.ego.speed_mps - (2.0 + ax * 0.01)).abs() < 1e-12);
    for _ in 0..1000 {
        plant.advance(&v, &out, 0.0, 0.01);
    }
    assert_eq!(plant.ego.speed_mps, 0.0, "no reversing");
}

#[test]
fn the_lane_change_heading_is_the_integral_of_speed_times_curvature() {
    let lc = LaneChange {
        speed_mps: 20.0,
        offset_m: 3.5,
        duration_s: 3.0,
        lead_s: 0.5,
    };
    // Trapezoid of u·κ against the closed-form heading; lateral offset by
    // integrating u·sin ψ ≈ the requested offset (first order in ψ).
    let (dt, mut psi, mut y) = (1e-4, 0.0, 0.0);
    let mut worst = 0.0_f64;
    for i in 0..40_000 {
        let t = f64::from(i) * dt;
        psi += 0.5 * dt * lc.speed_mps * (lc.curvature_per_m(t) + lc.curvature_per_m(t + dt));
        worst = worst.max((psi - lc.heading_rad(t + dt)).abs());
        y += lc.speed_mps * lc.heading_rad(t).sin() * dt;
    }
    assert!(worst < 1e-6, "heading vs integral of u·κ: {worst}");
    assert!(lc.heading_rad(4.0).abs() < 1e-12, "straight again");
    assert!((y - lc.offset_m).abs() < 0.05 * lc.offset_m, "offset {y}");
}

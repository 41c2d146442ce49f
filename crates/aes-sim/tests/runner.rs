//! The closed loop: cycle timing and zero-order hold, determinism, the
//! step-by-step API, status channels, and the summary on a run that
//! evades.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::arithmetic_side_effects
)]

use aes_sim::{
    catalog, run, run_with_baseline, ActuatorRequest, AebBaseline, ControllerInput, FnController,
    Simulation,
};

mod common;
use common::col;

/// A simple lateral controller: from the first sighting of a target, steer
/// to a lateral offset with a PD law on d and its rate, δ from the steady-
/// state inverse of the single-track model, δ = (l + K_us·u²)·a/u².
fn evader(
    v: aes_core::Vehicle,
    target_d_m: f64,
) -> FnController<impl FnMut(f64, &ControllerInput) -> ActuatorRequest> {
    let mut started = false;
    FnController::new("pd-evader", move |_t, i: &ControllerInput| {
        started |= !i.targets.is_empty();
        if !started {
            return ActuatorRequest::default();
        }
        let u = i.ego.speed_mps.max(1.0);
        let (s, c) = i.road.heading_relative_rad.sin_cos();
        let d_rate = u * s + i.ego.lateral_velocity_mps * c;
        let a = (6.0 * (target_d_m - i.road.lateral_offset_m) - 4.0 * d_rate).clamp(-8.0, 8.0);
        let delta = (v.wheelbase_m() + v.understeer_gradient_rad_per_mps2() * u * u) * a / (u * u);
        ActuatorRequest {
            road_wheel_angle_rad: Some(delta),
            intervening: true,
            status: vec![("pd.lateral_accel_request_mps2".into(), a)],
            ..ActuatorRequest::default()
        }
    })
}

#[test]
fn an_early_evasion_avoids_the_pedestrian_that_aeb_cannot() {
    let sc = catalog::scenario("vru-parked-car").unwrap();
    let cmp = run_with_baseline(&sc, &mut evader(sc.ego.vehicle, 1.5)).unwrap();
    let s = &cmp.controller.summary;
    assert!(!s.collision, "{:?}", s.first_collision);
    assert!(s.min_target_distance_m > 0.5);
    assert!(cmp.aeb.summary.collision);
    assert_eq!(cmp.aeb.summary.controller, "aeb");
    assert_eq!(s.controller, "pd-evader");
    // The evasion went left and stayed on the road.
    assert!(s.max_road_departure_m == 0.0);
    let lat = s.lateral_offset_1s_after_activation_m.unwrap();
    assert!(lat > 0.8 && lat < 2.0, "{lat}");
    let t0 = s.activation_time_s.unwrap();
    let d0 = cmp.controller.series.value_at("ego.d_m", t0).unwrap();
    let d1 = cmp.controller.series.value_at("ego.d_m", t0 + 1.0).unwrap();
    assert!((d1 - d0 - lat).abs() < 1e-12);
    // Status channels are logged under `status.`; NaN before the first report.
    let st = col(&cmp.controller, "status.pd.lateral_accel_request_mps2");
    assert!(st[0].is_nan() && st.iter().any(|x| x.is_finite()));
    assert!(s.max_lateral_accel_mps2 > 2.0 && s.max_lateral_accel_mps2 < 9.0);
}

#[test]
fn the_controller_runs_at_its_cycle_and_its_request_is_held() {
    let mut sc = catalog::scenario("vru-no-threat").unwrap();
    sc.duration_s = 1.0;
    let mut calls = Vec::new();
    let mut c = FnController::new("steps", |t, _i: &ControllerInput| {
        calls.push(t);
        // A step of 0.05 rad at t = 0.5 s.
        ActuatorRequest {
            road_wheel_angle_rad: Some(if t >= 0.5 { 0.05 } else { 0.0 }),
            ..ActuatorRequest::default()
        }
    });
    let r = run(&sc, &mut c).unwrap();
    assert_eq!(calls.len(), 100);
    for (k, t) in calls.iter().enumerate() {
        assert_eq!(*t, k as f64 * 0.01);
    }
    // The actuator follows the held request with its lag and rate limit:
    // the 0.05 rad step takes at least 0.05/0.7 s at the rate limit.
    let t = col(&r, "time_s");
    let actual = col(&r, "steer.actual_rad");
    let k = t.iter().position(|x| *x >= 0.5).unwrap();
    assert_eq!(actual[k], 0.0);
    assert!(actual[k + 1] > 0.0 && actual[k + 1] <= 0.7 * 0.01 + 1e-12);
    assert!(*actual.last().unwrap() > 0.04);
    // 100 cycles and the final state: 101 rows.
    assert_eq!(r.series.len(), 101);
    assert!((t[100] - 1.0).abs() < 1e-12);
}

#[test]
fn runs_are_bit_for_bit_reproducible_and_the_step_api_matches_run() {
    let sc = catalog::scenario("vru-parked-car").unwrap();
    let a = run(&sc, &mut AebBaseline::new(&sc.ego.vehicle, &sc.aeb)).unwrap();
    let b = run(&sc, &mut AebBaseline::new(&sc.ego.vehicle, &sc.aeb)).unwrap();
    assert_eq!(a.series.names(), b.series.names());
    for ((name, x), (_, y)) in a.series.iter().zip(b.series.iter()) {
        let same = x.iter().zip(y).all(|(p, q)| p.to_bits() == q.to_bits());
        assert!(same, "{name} differs");
    }
    assert_eq!(a.summary, b.summary);
    // Driving the simulation by hand (as the Python bindings do).
    let mut sim = Simulation::new(&sc).unwrap();
    sim.set_controller_name("aeb");
    let mut aeb = AebBaseline::new(&sc.ego.vehicle, &sc.aeb);
    while !sim.is_finished() {
        let request = aes_sim::Controller::step(&mut aeb, sim.time_s(), sim.input());
        sim.advance(&request);
    }
    let c = sim.result();
    assert_eq!(c.summary, a.summary);
    assert_eq!(col(&c, "ego.x_m"), col(&a, "ego.x_m"));
}

#[test]
fn non_finite_requests_are_harmless() {
    let sc = catalog::scenario("vru-no-threat").unwrap();
    let mut c = FnController::new("nan", |_t, _i: &ControllerInput| ActuatorRequest {
        road_wheel_angle_rad: Some(f64::NAN),
        brake_force_n: [f64::NAN, f64::INFINITY, -5.0, f64::NEG_INFINITY],
        intervening: false,
        status: vec![("x".into(), f64::NAN)],
        unavailable_reason: None,
    });
    let r = run(&sc, &mut c).unwrap();
    assert!(col(&r, "ego.x_m").iter().all(|x| x.is_finite()));
    // NaN steering falls back to the driver (straight), brakes to none.
    assert!(r.summary.max_road_wheel_angle_rad == 0.0 && r.summary.max_deceleration_mps2 < 0.01);
}

#[test]
fn a_scenario_edited_in_code_is_validated_again() {
    let mut sc = catalog::scenario("vru-parked-car").unwrap();
    sc.ego.speed_mps = f64::NAN;
    let e = Simulation::new(&sc).unwrap_err();
    assert_eq!(e.field(), "ego.speed_mps");
    let mut sc = catalog::scenario("vru-parked-car").unwrap();
    sc.ego.vehicle.mass_kg = 0.0;
    let e = Simulation::new(&sc).unwrap_err();
    assert_eq!(e.field(), "ego.vehicle.mass_kg");
    let mut sc = catalog::scenario("vru-parked-car").unwrap();
    sc.targets[0].length_m = Some(-1.0);
    assert_eq!(
        Simulation::new(&sc).unwrap_err().field(),
        "targets[0].length_m"
    );
}

#[test]
fn the_summary_says_when_and_why_the_controller_could_not_run() {
    let sc = catalog::scenario("vru-no-threat").unwrap();
    let mut c = FnController::new("flaky", |t, _i: &ControllerInput| ActuatorRequest {
        unavailable_reason: (t > 0.495 && t < 0.795).then_some("mu"),
        ..ActuatorRequest::default()
    });
    let r = run(&sc, &mut c).unwrap();
    assert_eq!(r.summary.aes_unavailable_reason.as_deref(), Some("mu"));
    let first = r.summary.aes_unavailable_first_s.unwrap();
    assert!((first - 0.5).abs() < 1e-6, "{first}");
    // 0.50, 0.51, ..., 0.79 at 100 Hz.
    assert_eq!(r.summary.aes_unavailable_cycles, 30);
    // The AES on a catalog scenario always runs.
    let mut aes = aes_sim::AesController::new(&sc).unwrap();
    let r = run(&sc, &mut aes).unwrap();
    assert_eq!(r.summary.aes_unavailable_reason, None);
    assert_eq!(r.summary.aes_unavailable_cycles, 0);
}

//! "More authority never hurts" (#12 item 5): on the paper's 65 km/h lane
//! change, with an AES whose self-model matches the car's steering system
//! (the identified setpoint delay and servo of the lane-change files), no
//! steering authority from a narrow driver-overridable overlay (0.03 rad,
//! 0.1 rad/s) to the unrestricted EPS (0.55 rad, 0.7 rad/s) makes the
//! steering or combined AES collide or leave the road.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::arithmetic_side_effects
)]

use aes_sim::scenario::Scenario;
use aes_sim::{catalog, run, AesController};

/// The lane-change scenario of `mode` with the steering authority (angle,
/// rate) and a vehicle whose actuator model is the plant's steering system.
fn lane_change(mode: &str, angle_rad: f64, rate_radps: f64) -> Scenario {
    let base = catalog::scenario(&format!("lane-change-65-{mode}")).unwrap();
    let p = &base.plant;
    let text = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join(format!("scenarios/lane-change-65-{mode}.toml")),
    )
    .unwrap();
    let line = format!(
        "vehicle = {{ preset = \"passenger_car\", max_road_wheel_angle_rad = {angle_rad:?}, \
         max_road_wheel_rate_radps = {rate_radps:?}, steering_delay_s = {:?}, \
         steering_natural_frequency_radps = {:?}, steering_damping_ratio = {:?}, \
         brake_time_constant_s = {:?} }}",
        p.steering_delay_s,
        p.steering_natural_frequency_radps.unwrap(),
        p.steering_damping_ratio,
        p.brake_time_constant_s,
    );
    let start = text.find("\nvehicle = ").unwrap() + 1;
    let end = start + text[start..].find('\n').unwrap();
    let doc = format!("{}{}{}", &text[..start], line, &text[end..]);
    let sc = Scenario::from_toml_str(&doc, "authority.toml").unwrap();
    // The self-model and the plant agree.
    assert_eq!(sc.plant, base.plant);
    sc
}

#[test]
#[ignore = "open (#12 item 5): 16 of the 48 cells fail, none by a collision (docs/paper-notes.md row \
            37: before the delay compensation read the planned path ahead, 12 steering-only cells hit at \
            18 m/s): steering-only leaves the road from 0.1 rad (0.07-6.5 m; the counter-steer saturates the \
            road-wheel rate behind the 0.1 s delay and the second-order servo), combined by 0.01-0.18 m at \
            0.4-0.7 rad/s"]
fn more_steering_authority_never_hurts_on_the_lane_change() {
    let mut failures = Vec::new();
    let mut rows = Vec::new();
    for mode in ["steering", "combined"] {
        for angle in [0.03, 0.0375, 0.05, 0.1, 0.2, 0.55] {
            for rate in [0.1, 0.2, 0.4, 0.7] {
                let sc = lane_change(mode, angle, rate);
                let mut aes = AesController::new(&sc).unwrap();
                let r = run(&sc, &mut aes).unwrap();
                let s = &r.summary;
                rows.push(format!(
                    "{mode} {angle} {rate}: collision {} departure {:.3} closest {:.3}",
                    s.collision, s.max_road_departure_m, s.min_target_distance_m
                ));
                if s.collision || s.max_road_departure_m > 0.0 {
                    failures.push(rows.last().cloned().unwrap());
                }
            }
        }
    }
    eprintln!("{}", rows.join("\n"));
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

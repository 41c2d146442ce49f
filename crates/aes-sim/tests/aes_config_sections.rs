//! The AES configuration sections of a scenario file (`[state_machine]`,
//! `[plausibility]`, `[time_gap]`, `threat_gating`) reach the AES in the
//! loop, change what it does in the expected direction, and are refused
//! with the TOML path of the bad field.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::arithmetic_side_effects
)]

use aes_core::aes::AesConfig;
use aes_sim::{catalog, run_with_baseline, AesController, Comparison, Scenario};

mod common;
use common::col;

/// Catalog scenario `name` with the fields at `changes` set.
fn changed(name: &str, changes: &[(&str, toml::Value)]) -> Result<Scenario, aes_sim::SimError> {
    let text = catalog::toml_of(name).unwrap();
    let changes: Vec<(String, Option<toml::Value>)> = changes
        .iter()
        .map(|(k, v)| ((*k).to_owned(), Some(v.clone())))
        .collect();
    Scenario::from_toml_with_changes(text, &format!("{name}.toml"), &changes).map(|(s, _)| s)
}

fn run(sc: &Scenario) -> Comparison {
    let mut aes = AesController::new(sc).unwrap();
    run_with_baseline(sc, &mut aes).unwrap()
}

#[test]
fn a_file_without_the_sections_configures_the_aes_as_before_they_existed() {
    for (name, _) in catalog::catalog() {
        let sc = catalog::scenario(name).unwrap();
        // The configuration the adapter built before the sections existed.
        let mut before = AesConfig::standard(sc.ego.vehicle, sc.tuning.clone());
        before.mode = sc.control_mode;
        before.cycle_dt_s = 1.0 / sc.controller_rate_hz;
        assert_eq!(sc.aes_config(), before, "{name}");
        let aes = AesController::new(&sc).unwrap();
        assert_eq!(aes.aes().config(), &before, "{name}");
    }
}

#[test]
fn every_section_reaches_the_aes_in_the_loop() {
    let sc = changed(
        "vru-crossing",
        &[
            ("state_machine.abort_hold_s", toml::Value::Float(2.5)),
            (
                "state_machine.perception_loss_tolerance_s",
                toml::Value::Float(0.05),
            ),
            ("plausibility.max_target_size_m", toml::Value::Float(50.0)),
            ("time_gap.max_time_gap_cycles", toml::Value::Integer(3)),
            ("threat_gating", toml::Value::Boolean(false)),
        ],
    )
    .unwrap();
    let aes = AesController::new(&sc).unwrap();
    let config = aes.aes().config();
    assert_eq!(config.state_machine.abort_hold_s, 2.5);
    assert_eq!(config.state_machine.perception_loss_tolerance_s, 0.05);
    assert_eq!(config.plausibility.max_target_size_m, 50.0);
    // Untouched fields of a section keep their standard values.
    assert_eq!(config.plausibility.max_target_speed_mps, 100.0);
    assert_eq!(config.time_gap.max_time_gap_cycles, 3.0);
    assert!(!config.threat_gating);
}

#[test]
fn without_threat_gating_the_aes_plans_every_cycle_and_decides_the_same() {
    let gated = run(&catalog::scenario("vru-crossing").unwrap());
    let every = run(&changed(
        "vru-crossing",
        &[("threat_gating", toml::Value::Boolean(false))],
    )
    .unwrap());
    let planned =
        |c: &Comparison| -> f64 { col(&c.controller, "status.aes.paths_planned").iter().sum() };
    assert!(
        planned(&every) > planned(&gated),
        "ungated {} vs gated {} paths planned",
        planned(&every),
        planned(&gated)
    );
    // Gating skips only the cycles without a threat: the same manoeuvre.
    for channel in [
        "status.aes.state",
        "status.aes.intervention",
        "ego.y_m",
        "ego.speed_mps",
    ] {
        assert_eq!(
            col(&every.controller, channel),
            col(&gated.controller, channel),
            "{channel}"
        );
    }
    assert!(!every.controller.summary.collision);
}

#[test]
fn a_plausibility_limit_below_the_pedestrians_speed_blinds_the_aes_to_it() {
    let seen = run(&catalog::scenario("vru-crossing").unwrap());
    assert!(seen.controller.summary.activation_time_s.is_some());
    assert!(!seen.controller.summary.collision);
    // The pedestrian walks at 1 m/s: a limit of 0.5 m/s makes it a
    // perception fault, dropped every cycle; the AES no longer acts and the
    // car hits it like the AEB-only car.
    let blind = run(&changed(
        "vru-crossing",
        &[("plausibility.max_target_speed_mps", toml::Value::Float(0.5))],
    )
    .unwrap());
    let s = &blind.controller.summary;
    assert!(s.collision, "the AES avoided a target it cannot see");
    assert!(
        s.activation_time_s.is_none(),
        "acted at {:?}",
        s.activation_time_s
    );
    assert!(blind.aeb.summary.collision);
}

#[test]
fn a_bad_value_is_refused_naming_its_toml_path() {
    for (path, value, field) in [
        (
            "state_machine.abort_hold_s",
            toml::Value::Float(-1.0),
            "state_machine.abort_hold_s",
        ),
        (
            "state_machine.perception_loss_tolerance_s",
            toml::Value::Float(f64::NAN),
            "state_machine.perception_loss_tolerance_s",
        ),
        (
            "plausibility.max_target_speed_mps",
            toml::Value::Float(150.0),
            "plausibility.max_target_speed_mps",
        ),
        (
            "time_gap.max_time_gap_cycles",
            toml::Value::Float(0.5),
            "time_gap.max_time_gap_cycles",
        ),
        (
            "threat_gating",
            toml::Value::String("no".to_owned()),
            "threat_gating",
        ),
    ] {
        let e = changed("vru-crossing", &[(path, value)]).unwrap_err();
        assert_eq!(e.field(), field, "{e}");
        assert!(e.to_string().contains("vru-crossing.toml"), "{e}");
    }
    let e = changed(
        "vru-crossing",
        &[("time_gap.max_gap_cycles", toml::Value::Float(3.0))],
    )
    .unwrap_err();
    assert!(e.field().starts_with("time_gap"), "{e}");
    assert!(e.to_string().contains("max_gap_cycles"), "{e}");
}

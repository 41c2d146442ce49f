//! Scenario parsing: every error names the file and the field; the catalog
//! parses and validates.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::arithmetic_side_effects
)]

use aes_sim::catalog;
use aes_sim::scenario::Scenario;
use aes_sim::SimError;

const BASE: &str = r#"name = "t"
duration_s = 2.0

[road]
left_edge_m = 5.0
right_edge_m = -2.0

[ego]
speed_mps = 20.0

[[targets]]
kind = "pedestrian"
s_m = 40.0
d_m = -3.0
speed_mps = 1.0
start = { ego_gap_m = 20.0 }
"#;

fn err(doc: &str) -> SimError {
    Scenario::from_toml_str(doc, "bad.toml").expect_err("must be refused")
}

fn assert_names(e: &SimError, field: &str) {
    assert_eq!(e.field(), field, "{e}");
    assert_eq!(e.file(), Some("bad.toml"));
    let text = e.to_string();
    assert!(text.starts_with(&format!("bad.toml: {field}: ")), "{text}");
}

#[test]
fn base_document_is_valid() {
    let s = Scenario::from_toml_str(BASE, "ok.toml").unwrap();
    assert_eq!(s.targets.len(), 1);
    assert_eq!(s.targets[0].label, "target0");
}

#[test]
fn missing_fields_are_named() {
    let e = err(&BASE.replace("speed_mps = 20.0\n", ""));
    assert_names(&e, "ego.speed_mps");
    assert!(e.to_string().contains("missing field"));
    let e = err(&BASE.replace("duration_s = 2.0\n", ""));
    assert_names(&e, "duration_s");
    let e = err(&BASE.replace("s_m = 40.0\n", ""));
    assert_names(&e, "targets[0].s_m");
}

#[test]
fn wrong_types_are_named_with_the_expected_type() {
    let e = err(&BASE.replace("left_edge_m = 5.0", "left_edge_m = true"));
    assert_names(&e, "road.left_edge_m");
    assert!(e.to_string().contains("expected f64"), "{e}");
    let e = err(&BASE.replace("ego_gap_m = 20.0", "ego_gap_m = \"near\""));
    assert_names(&e, "targets[0].start.ego_gap_m");
    let e = err(&BASE.replace("kind = \"pedestrian\"", "kind = \"dog\""));
    assert_names(&e, "targets[0].kind");
    assert!(
        e.to_string().contains("pedestrian"),
        "lists the variants: {e}"
    );
}

#[test]
fn a_unit_in_a_string_is_refused_with_a_hint() {
    let e = err(&BASE.replace("speed_mps = 20.0", "speed_mps = \"20 km/h\""));
    assert_names(&e, "ego.speed_mps");
    let text = e.to_string();
    assert!(
        text.contains("invalid type: string \"20 km/h\", expected f64"),
        "{text}"
    );
    assert!(text.contains("m/s") && text.contains("line 9"), "{text}");
}

#[test]
fn unknown_fields_are_refused() {
    let e = err(&BASE.replace("speed_mps = 20.0", "speed_mps = 20.0\nsped_mps = 3.0"));
    assert_names(&e, "ego.sped_mps");
    assert!(e.to_string().contains("unknown field"));
    let e = err(&format!("{BASE}\n[sensor]\nrange = 50.0\n"));
    assert_names(&e, "sensor.range");
    let e = err(&format!("{BASE}\n[plant]\nwheel_inertia = 1.0\n"));
    assert_names(&e, "plant.wheel_inertia");
    let e = err(&format!("{BASE}\n[tuning]\ntte = 0.4\n"));
    assert_names(&e, "tuning.tte");
    let e = err(&format!("{BASE}\nextra = 1\n"));
    // A top-level key after [[targets]] belongs to the last target.
    assert_names(&e, "targets[0].extra");
}

#[test]
fn values_out_of_range_are_named() {
    let e = err(&BASE.replace("speed_mps = 20.0", "speed_mps = -1.0"));
    assert_names(&e, "ego.speed_mps");
    let e = err(&BASE.replace("right_edge_m = -2.0", "right_edge_m = 6.0"));
    assert_names(&e, "road.right_edge_m");
    let e = err(&BASE.replace(
        "start = { ego_gap_m = 20.0 }",
        "start = { ego_gap_m = 20.0, time_s = 1.0 }",
    ));
    assert_names(&e, "targets[0].start");
    let e = err(&format!("{BASE}\n[sensor]\nlatency_s = 5.0\n"));
    assert_names(&e, "sensor.latency_s");
    let e = err(&format!("{BASE}\n[plant]\ntyre_lateral_c = 2.5\n"));
    assert_names(&e, "plant.tyre_lateral_c");
    let e = err(&BASE.replace(
        "duration_s = 2.0",
        "duration_s = 2.0\nplant_rate_hz = 1050.0",
    ));
    assert_names(&e, "plant_rate_hz");
    let e = err(&BASE.replace(
        "duration_s = 2.0",
        "duration_s = 2.0\ncontrol_mode = \"steer\"",
    ));
    assert_names(&e, "control_mode");
    // A moving `object` (the core's Static kind must not move).
    let e = err(&BASE.replace("kind = \"pedestrian\"", "kind = \"object\""));
    assert_names(&e, "targets[0].kind");
    assert!(e.to_string().contains("stationary"));
}

#[test]
fn vehicle_and_tuning_errors_name_the_core_field() {
    let e = err(&BASE.replace("speed_mps = 20.0", "speed_mps = 20.0\nvehicle = \"bus\""));
    assert_names(&e, "ego.vehicle");
    let e = err(&BASE.replace(
        "speed_mps = 20.0",
        "speed_mps = 20.0\nvehicle = { preset = \"passenger_car\", mass_kg = -5.0 }",
    ));
    assert_names(&e, "ego.vehicle.mass_kg");
    let e = err(&BASE.replace(
        "speed_mps = 20.0",
        "speed_mps = 20.0\nvehicle = { preset = \"passenger_car\", mass_kg = \"heavy\" }",
    ));
    assert_names(&e, "ego.vehicle.mass_kg");
    let e = err(&format!("{BASE}\n[tuning]\ntte_factor = \"half\"\n"));
    assert_names(&e, "tuning.tte_factor");
    let e = err(&format!("{BASE}\n[tuning]\ntte_factor = 3.0\n"));
    assert_names(&e, "tuning.tte_factor");
}

#[test]
fn syntax_errors_name_the_file_and_line() {
    let e = err("name = \"x\"\nduration_s = \n");
    let text = e.to_string();
    assert!(text.starts_with("bad.toml: "), "{text}");
    assert!(text.contains("line 2"), "{text}");
}

#[test]
fn every_catalog_scenario_parses_and_validates() {
    let names: Vec<&str> = catalog::catalog().iter().map(|(n, _)| *n).collect();
    for required in [
        "vru-crossing",
        "vru-parked-car",
        "lane-change-65-steering",
        "lane-change-65-braking",
        "lane-change-65-combined",
        "vru-replan",
        "vru-no-threat",
    ] {
        assert!(names.contains(&required), "{required} missing");
    }
    assert!(names.contains(&catalog::DEFAULT_SCENARIO));
    for (name, text) in catalog::catalog() {
        let s = Scenario::from_toml_str(text, name).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(&s.name, name, "the name inside the file is the catalog key");
        let d = catalog::describe(name).unwrap();
        assert!(
            !d.is_empty() && !d.contains('\n'),
            "{name}: one-line description"
        );
        s.validate(name).unwrap();
    }
    assert!(matches!(
        catalog::scenario("nope"),
        Err(SimError::UnknownScenario { .. })
    ));
    // The three lane-change scenarios differ only in the control mode.
    let modes: Vec<_> = ["steering", "braking", "combined"]
        .iter()
        .map(|m| catalog::scenario(&format!("lane-change-65-{m}")).unwrap())
        .collect();
    assert!(modes
        .windows(2)
        .all(|w| w[0].targets == w[1].targets && w[0].road == w[1].road));
    assert!((modes[0].ego.speed_mps - 65.0 / 3.6).abs() < 1e-12);
    assert!((modes[0].road.lane_width_m - 3.25).abs() < 1e-12);
}

#[test]
fn from_file_reports_io_errors_with_the_path() {
    let e = Scenario::from_file(std::path::Path::new("/nonexistent/x.toml")).unwrap_err();
    assert!(e.to_string().starts_with("/nonexistent/x.toml: "), "{e}");
}

#[test]
fn the_example_in_docs_scenarios_md_parses() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scenarios.md");
    let doc = std::fs::read_to_string(path).unwrap();
    let start = doc.find("## Example").unwrap();
    let body = &doc[start..];
    let open = body.find("```toml\n").unwrap() + "```toml\n".len();
    let close = body[open..].find("```").unwrap();
    let s = Scenario::from_toml_str(&body[open..open + close], "docs/scenarios.md").unwrap();
    assert!((s.ego.vehicle.mass_kg - 1900.0).abs() < 1e-12);
    assert!((s.tuning.tte_factor - 0.6).abs() < 1e-12);
    assert_eq!(s.targets[0].changes.len(), 1);
}

#[test]
fn ranges_the_aes_would_refuse_every_cycle_are_refused_by_the_file() {
    // Friction in (1.5, 2] used to be accepted here and refused by the core
    // at every cycle (the AES then stayed in Standby without a word).
    let doc = BASE.replace(
        "right_edge_m = -2.0\n",
        "right_edge_m = -2.0\nfriction_coefficient = 1.6\n",
    );
    let e = err(&doc);
    assert_names(&e, "road.friction_coefficient");
    assert!(e.to_string().contains("the range the AES accepts"), "{e}");
    let ok = BASE.replace(
        "right_edge_m = -2.0\n",
        "right_edge_m = -2.0\nfriction_coefficient = 1.5\n",
    );
    assert!(Scenario::from_toml_str(&ok, "ok.toml").is_ok());
    // A driver's steering-wheel angle beyond ±1.5 rad at the road wheel (a
    // car with steering ratio 10: beyond ±15 rad at the wheel).
    let car = BASE.replace(
        "speed_mps = 20.0\n",
        "speed_mps = 20.0\nvehicle = { preset = \"passenger_car\", steering_ratio = 10.0 }\n",
    );
    let ok = format!("{car}[driver]\nsteering_wheel_angle_rad = 14.9\n");
    assert!(Scenario::from_toml_str(&ok, "ok.toml").is_ok());
    let doc = format!("{car}[driver]\nsteering_wheel_angle_rad = 15.1\n");
    assert_names(&err(&doc), "driver.steering_wheel_angle_rad");
    let doc = format!("{car}[driver]\nsteering_wheel_profile = [[0.0, 0.0], [1.0, -15.1]]\n");
    assert_names(&err(&doc), "driver.steering_wheel_profile[1]");
}

#[test]
fn the_plant_actuators_follow_the_vehicle_unless_the_file_sets_them() {
    let doc = BASE.replace(
        "speed_mps = 20.0\n",
        "speed_mps = 20.0\nvehicle = { preset = \"passenger_car\", steering_delay_s = 0.08, steering_natural_frequency_radps = 9.0, steering_damping_ratio = 0.8, brake_time_constant_s = 0.07 }\n",
    );
    let s = Scenario::from_toml_str(&doc, "ok.toml").unwrap();
    assert_eq!(s.plant.steering_delay_s, 0.08);
    assert_eq!(s.plant.steering_natural_frequency_radps, Some(9.0));
    assert_eq!(s.plant.steering_damping_ratio, 0.8);
    assert_eq!(s.plant.brake_time_constant_s, 0.07);
    // The file's [plant] wins where it is set.
    let doc = format!("{doc}[plant]\nsteering_delay_s = 0.1\n");
    let s = Scenario::from_toml_str(&doc, "ok.toml").unwrap();
    assert_eq!(s.plant.steering_delay_s, 0.1);
    assert_eq!(s.plant.steering_natural_frequency_radps, Some(9.0));
    // The preset: the plant defaults, unchanged.
    let s = Scenario::from_toml_str(BASE, "ok.toml").unwrap();
    assert_eq!(s.plant, aes_sim::plant::PlantParams::default());
    // A bad vehicle actuator field is named.
    let doc = BASE.replace(
        "speed_mps = 20.0\n",
        "speed_mps = 20.0\nvehicle = { preset = \"passenger_car\", steering_delay_s = 0.8 }\n",
    );
    assert_names(&err(&doc), "ego.vehicle.steering_delay_s");
}

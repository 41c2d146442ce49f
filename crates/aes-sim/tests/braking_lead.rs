//! A lead car that brakes hard ahead of the ego (Euro NCAP's CCRb as a
//! family), closed loop next to the AEB-only car in the same run: ego and
//! lead at the same speed (50–100 km/h), 1–2 s headway, the lead brakes at
//! 4–8 m/s² from t = 1 s to standstill, dry and wet roads. The tracker is
//! constant-velocity; the adapter hands the AES the lead's deceleration
//! (`aes_adapter::DECELERATION_WINDOW_S`). At every point the AES never
//! collides where the AEB-only car avoids and never hits faster than it.
//! (Before the deceleration estimate the AES predicted the lead at constant
//! speed and braked too late: CCRb 50 km/h, 1 s, 4 m/s² hit at 2.7 m/s
//! where the AEB-only car stopped.)
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::arithmetic_side_effects
)]

use aes_sim::{run_with_baseline, AesController, Scenario};

const IMPACT_TOLERANCE_MPS: f64 = 0.05;

fn scenario(speed_mps: f64, headway_s: f64, decel_mps2: f64, mu: f64) -> Scenario {
    let car_length_m = 4.5;
    let lead_s = speed_mps * headway_s + car_length_m;
    let toml = format!(
        "name = \"braking-lead\"\nduration_s = {duration}\ncontrol_mode = \"combined\"\n\
         [road]\nleft_edge_m = 5.25\nright_edge_m = -1.75\nlane_width_m = 3.5\n\
         friction_coefficient = {mu}\n\
         [ego]\nspeed_mps = {speed_mps}\ns_m = 0.0\nvehicle = \"passenger_car\"\n\
         [[targets]]\nlabel = \"lead\"\nkind = \"vehicle\"\ns_m = {lead_s}\nd_m = 0.0\n\
         speed_mps = {speed_mps}\n\
         [[targets.changes]]\nat = {{ time_s = 1.0 }}\nspeed_mps = 0.0\naccel_mps2 = {decel_mps2}\n",
        duration = 2.0 + speed_mps / decel_mps2 + 2.0,
    );
    Scenario::from_toml_str(&toml, "braking-lead.toml").unwrap()
}

#[test]
fn a_braking_lead_car_is_braked_for_at_least_as_well_as_by_aeb() {
    let mut failures = Vec::new();
    let mut points = 0;
    let mut aes_avoided = 0;
    for kmh in [50.0, 70.0, 100.0] {
        for headway_s in [1.0, 2.0] {
            for decel in [4.0, 6.0, 8.0] {
                for mu in [0.8, 1.0] {
                    if decel > 0.9 * mu * 9.81 {
                        continue; // the lead cannot brake harder than the road allows
                    }
                    points += 1;
                    let sc = scenario(kmh / 3.6, headway_s, decel, mu);
                    let mut aes = AesController::new(&sc).unwrap();
                    let cmp = run_with_baseline(&sc, &mut aes).unwrap();
                    let (s, b) = (&cmp.controller.summary, &cmp.aeb.summary);
                    if !s.collision {
                        aes_avoided += 1;
                    }
                    let worse = s.collision
                        && (!b.collision
                            || s.impact_speed_mps.unwrap_or(0.0)
                                > b.impact_speed_mps.unwrap_or(0.0) + IMPACT_TOLERANCE_MPS);
                    if worse {
                        failures.push(format!(
                            "{kmh} km/h, headway {headway_s} s, lead {decel} m/s², mu {mu}: AES {:?}, AEB {:?}",
                            s.impact_speed_mps, b.impact_speed_mps
                        ));
                    }
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {points} points fail:\n{}",
        failures.len(),
        failures.join("\n")
    );
    assert!(
        aes_avoided * 2 >= points,
        "the AES avoided only {aes_avoided} of {points}"
    );
}

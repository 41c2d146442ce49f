//! Relevance before capacity (issue #13, "the threat beyond capacity is
//! dropped"), closed loop next to the AEB-only car of the same run: 60
//! pedestrians stand on the sidewalk beside the road, well outside the
//! ego's corridor, and are listed **first**; the only threat — a stopped
//! car or a standing pedestrian in the ego lane — is listed **last**. The
//! sensor reports all 61 (more than the tracker's `MAX_TRACKS` = 32 and the
//! core's `MAX_TARGETS` = 16). Before the relevance selection, the tracker
//! and the adapter kept the first objects in list order, the AES never saw
//! the threat and hit it at full speed where the AEB-only car stopped. Now
//! the AES must act on it (brake or evade) and end no worse than the
//! AEB-only car, and the capacity drop must be reported, never read as
//! "fine".
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::arithmetic_side_effects
)]

use aes_sim::{run_with_baseline, AesController, Comparison, Scenario};

/// Impact speeds within this of each other are the same outcome, m/s.
const IMPACT_TOLERANCE_MPS: f64 = 0.05;

/// Sidewalk pedestrians, all listed before the threat.
const SIDEWALK_PEDESTRIANS: usize = 60;

/// A two-lane road (ego lane and a free lane to the left), 60 pedestrians
/// standing 2.75 m beyond the right road edge (d = −4.5 m, 1 m apart from
/// 15 m ahead of the ego), and the threat in the ego lane, last in the list.
/// `late`: the threat is reported at 80 % of the friction-limited stopping
/// distance (braking alone cannot stop, an evasion can); otherwise it is
/// seen from the start (the AEB-only car stops).
fn scenario(speed_mps: f64, threat_kind: &str, late: bool) -> Scenario {
    let mu = 1.0;
    let mut toml = format!(
        "name = \"relevance-capacity\"\nduration_s = 6.0\ncontrol_mode = \"combined\"\n\
         [road]\nleft_edge_m = 5.25\nright_edge_m = -1.75\nlane_width_m = 3.5\n\
         friction_coefficient = {mu}\n\
         [ego]\nspeed_mps = {speed_mps}\ns_m = 0.0\nvehicle = \"passenger_car\"\n"
    );
    for i in 0..SIDEWALK_PEDESTRIANS {
        toml.push_str(&format!(
            "[[targets]]\nlabel = \"sidewalk{i}\"\nkind = \"pedestrian\"\ns_m = {s}\nd_m = -4.5\n",
            s = 15.0 + i as f64
        ));
    }
    let (s_m, hidden) = if late {
        let gap_m = 0.8 * speed_mps * speed_mps / (2.0 * 0.9 * mu * 9.81);
        (
            2.0 * speed_mps + gap_m + 10.0,
            format!("hidden_until = {{ ego_gap_m = {gap_m} }}\n"),
        )
    } else {
        (70.0, String::new())
    };
    toml.push_str(&format!(
        "[[targets]]\nlabel = \"threat\"\nkind = \"{threat_kind}\"\ns_m = {s_m}\nd_m = 0.0\n{hidden}"
    ));
    Scenario::from_toml_str(&toml, "relevance-capacity.toml").unwrap()
}

fn run(sc: &Scenario) -> Comparison {
    let mut aes = AesController::new(sc).unwrap();
    run_with_baseline(sc, &mut aes).unwrap()
}

#[test]
fn the_threat_listed_after_sixty_sidewalk_pedestrians_is_acted_on() {
    let mut failures = Vec::new();
    for speed_mps in [15.0, 20.0] {
        for kind in ["vehicle", "pedestrian"] {
            for late in [false, true] {
                let sc = scenario(speed_mps, kind, late);
                assert_eq!(sc.targets.len(), SIDEWALK_PEDESTRIANS + 1);
                let cmp = run(&sc);
                let (s, b) = (&cmp.controller.summary, &cmp.aeb.summary);
                let case = format!(
                    "{speed_mps} m/s, {kind}, late {late}: AES {:?} (activation {:?}), AEB {:?}",
                    s.first_collision
                        .as_ref()
                        .map(|c| (&c.with, c.ego_speed_mps)),
                    s.activation_time_s,
                    b.first_collision
                        .as_ref()
                        .map(|c| (&c.with, c.ego_speed_mps)),
                );
                // Acted on it: braked hard or steered.
                let acted = s.max_deceleration_mps2 > 3.0 || s.max_road_wheel_angle_rad > 0.01;
                let worse = s.collision
                    && (!b.collision
                        || s.impact_speed_mps.unwrap_or(0.0)
                            > b.impact_speed_mps.unwrap_or(0.0) + IMPACT_TOLERANCE_MPS);
                let touched_sidewalk = s.min_distance_by_target_m.iter().any(|(label, d)| {
                    label.starts_with("sidewalk")
                        && d.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater)
                });
                // The capacity drop is reported: the adapter could not pass
                // every sensed object, and says so.
                let dropped = cmp
                    .controller
                    .series
                    .get("status.aes.adapter_dropped")
                    .map_or(0.0, |v| v.iter().copied().fold(0.0, f64::max));
                println!("{case}; max adapter_dropped {dropped}");
                if !acted || worse || touched_sidewalk || dropped < 1.0 {
                    failures.push(format!(
                        "{case}; acted {acted}, worse {worse}, touched sidewalk {touched_sidewalk}, \
                         max adapter_dropped {dropped}"
                    ));
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} points fail:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

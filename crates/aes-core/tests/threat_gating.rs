//! Threat gating ([`aes_core::threat`]) against the exhaustive computation
//! on seeded scenes: the gate never clears a scene whose TTC (at the ego's
//! speed or at the floor speed) is finite, and a step with the gate decides
//! exactly as a step without it.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
#![allow(clippy::indexing_slicing, clippy::arithmetic_side_effects)]

use aes_core::aes::{Aes, AesConfig, EgoState, StepInput, StepOutput};
use aes_core::drivable::DrivableSpace;
use aes_core::target::{Target, TargetKind, TargetSet, Trajectory, TrajectoryPoint};
use aes_core::threat::{no_threat, GateEgo};
use aes_core::trigger::{time_to_collision_s, TtcInput};
use aes_core::{Tuning, Vehicle};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// The ego of one scene, in the road-aligned frame at now.
#[derive(Clone, Copy, Debug)]
struct Ego {
    speed_mps: f64,
    yaw_rate_radps: f64,
    heading_rad: f64,
    kappa_per_m: f64,
    left_m: f64,
    right_m: f64,
}

fn random_ego(rng: &mut ChaCha8Rng) -> Ego {
    let speed_mps: f64 = if rng.random_bool(0.25) {
        rng.random_range(0.0..3.0)
    } else {
        rng.random_range(3.0..40.0)
    };
    let kappa_per_m = if rng.random_bool(0.5) {
        0.0
    } else {
        let max = (4.0 / (speed_mps * speed_mps).max(1.0)).min(0.012);
        rng.random_range(-1.0..1.0) * max
    };
    let yaw_rate_radps = match rng.random_range(0..3) {
        0 => 0.0,
        1 => speed_mps * kappa_per_m,
        _ => speed_mps * kappa_per_m + rng.random_range(-0.4..0.4),
    };
    Ego {
        speed_mps,
        yaw_rate_radps,
        heading_rad: if rng.random_bool(0.5) {
            0.0
        } else {
            rng.random_range(-0.15..0.15)
        },
        kappa_per_m,
        left_m: rng.random_range(1.5..7.0),
        right_m: -rng.random_range(1.5..7.0),
    }
}

/// A target anywhere around the ego's corridor, many of them near its
/// edges (where the gate decides): standing, moving, turning, braking or
/// with an explicit trajectory.
fn random_target(rng: &mut ChaCha8Rng, ego: &Ego) -> (Target, Option<Trajectory>) {
    let x_m = rng.random_range(-30.0..160.0);
    let y_m = match rng.random_range(0..3) {
        0 => rng.random_range(-25.0..25.0),
        1 => ego.left_m + rng.random_range(-1.0..8.0),
        _ => ego.right_m - rng.random_range(-1.0..8.0),
    };
    let moving = rng.random_bool(0.6);
    let speed_mps = if moving {
        rng.random_range(0.0..15.0)
    } else {
        0.0
    };
    let yaw_rate_radps = if moving && rng.random_bool(0.3) {
        rng.random_range(-0.6..0.6)
    } else {
        0.0
    };
    let accel_mps2 = if moving && rng.random_bool(0.3) {
        rng.random_range(-4.0..3.0)
    } else {
        0.0
    };
    let heading_rad = match rng.random_range(0..3) {
        0 => 0.0,
        1 => core::f64::consts::PI,
        _ => rng.random_range(-3.2..3.2),
    };
    let target = Target {
        x_m,
        y_m,
        heading_rad,
        speed_mps,
        length_m: rng.random_range(0.3..5.0),
        width_m: rng.random_range(0.3..2.5),
        yaw_rate_radps,
        accel_mps2,
        kind: if moving {
            TargetKind::Vehicle
        } else {
            TargetKind::Static
        },
    };
    let trajectory = (moving && rng.random_bool(0.15)).then(|| {
        let n = rng.random_range(1..10);
        let (mut x, mut y, mut time_s) = (x_m, y_m, rng.random_range(-0.5..0.5));
        let points: Vec<TrajectoryPoint> = (0..n)
            .map(|_| {
                let p = TrajectoryPoint {
                    time_s,
                    x_m: x,
                    y_m: y,
                    heading_rad,
                };
                let dt = rng.random_range(0.2..1.5);
                time_s += dt;
                x += rng.random_range(-6.0..6.0) * dt;
                y += rng.random_range(-3.0..3.0) * dt;
                p
            })
            .collect();
        Trajectory::new(&points).unwrap()
    });
    (target, trajectory)
}

fn random_targets(rng: &mut ChaCha8Rng, ego: &Ego) -> TargetSet {
    let mut set = TargetSet::new();
    for _ in 0..rng.random_range(0..7) {
        let (t, trajectory) = random_target(rng, ego);
        match trajectory {
            Some(tr) => set.push_with_trajectory(t, tr).unwrap(),
            None => set.push(t).unwrap(),
        }
    }
    set
}

fn gate_ego(ego: &Ego) -> GateEgo {
    GateEgo {
        speed_mps: ego.speed_mps,
        yaw_rate_radps: ego.yaw_rate_radps,
        heading_rad: ego.heading_rad,
        left_limit_m: ego.left_m,
        right_limit_m: ego.right_m,
    }
}

fn ttc(vehicle: &Vehicle, tuning: &Tuning, ego: &Ego, speed_mps: f64, targets: &TargetSet) -> f64 {
    time_to_collision_s(
        vehicle,
        tuning,
        &TtcInput {
            speed_mps,
            yaw_rate_radps: ego.yaw_rate_radps,
            heading_rad: ego.heading_rad,
            road_curvature_per_m: ego.kappa_per_m,
            accel_x_mps2: 0.0,
        },
        targets,
    )
}

/// 40 000 seeded scenes: whenever the gate clears one, the TTC at the
/// ego's speed and at the floor speed are +∞; and the gate clears a good
/// share of them (it is not vacuous).
#[test]
fn the_gate_never_clears_a_finite_ttc() {
    let vehicle = Vehicle::passenger_car();
    let tuning = Tuning::standard();
    let mut rng = ChaCha8Rng::seed_from_u64(16);
    let (mut cleared, mut finite, mut infinite_not_cleared) = (0_u32, 0_u32, 0_u32);
    let scenes = 40_000;
    for scene in 0..scenes {
        let ego = random_ego(&mut rng);
        let targets = random_targets(&mut rng, &ego);
        let gated = no_threat(&vehicle, &tuning, &gate_ego(&ego), &targets);
        let at_speed = ttc(&vehicle, &tuning, &ego, ego.speed_mps, &targets);
        let at_floor = ttc(
            &vehicle,
            &tuning,
            &ego,
            ego.speed_mps.max(tuning.min_speed_mps),
            &targets,
        );
        if gated {
            cleared += 1;
            assert!(
                at_speed == f64::INFINITY && at_floor == f64::INFINITY,
                "scene {scene}: cleared with TTC {at_speed} / {at_floor}: {ego:?} {targets:?}"
            );
        } else if at_speed.is_finite() || at_floor.is_finite() {
            finite += 1;
        } else {
            infinite_not_cleared += 1;
        }
    }
    eprintln!(
        "{scenes} scenes: {cleared} cleared, {finite} with a finite TTC, \
         {infinite_not_cleared} not cleared with TTC = +inf"
    );
    assert!(cleared > scenes / 5, "the gate clears {cleared}");
    assert!(finite > scenes / 10, "finite TTCs {finite}");
}

/// The step's outputs with and without the gate, normalised where the
/// gated cycle skipped planning: only what planning reports may differ.
fn same_decisions(gated: &StepOutput, exhaustive: &StepOutput, what: &str) -> bool {
    let skipped = gated.paths_planned == 0 && exhaustive.paths_planned > 0;
    let mut e = *exhaustive;
    if skipped {
        e.tte_s = gated.tte_s;
        e.selected_index = gated.selected_index;
        e.paths_planned = gated.paths_planned;
        e.paths_feasible = gated.paths_feasible;
        e.unavailable_reason = gated.unavailable_reason;
        assert_eq!(gated.tte_s, f64::INFINITY, "{what}");
        assert_eq!(gated.selected_index, None, "{what}");
    }
    assert_eq!(&e, gated, "{what}: exhaustive {exhaustive:?}");
    skipped
}

/// 10 000 seeded scenes, four cycles each (Off → Standby → Monitoring,
/// then planning cycles while the ego drives on): the step with the gate
/// gives the same output as the exhaustive step in every cycle (state,
/// reason, trigger, TTC, intervention, every actuator command, started /
/// replanned, the selected path whenever it planned), except for what the
/// skipped planning reports (TTE, selected index, path counts) in the
/// cycles the gate cleared — in which the exhaustive trigger is `None`.
#[test]
fn a_gated_step_decides_as_the_exhaustive_step_on_10000_scenes() {
    let vehicle = Vehicle::passenger_car();
    let mut rng = ChaCha8Rng::seed_from_u64(1616);
    let (mut skipped, mut planned, mut threats) = (0_u32, 0_u32, 0_u32);
    let scenes = 10_000;
    for scene in 0..scenes {
        let ego = random_ego(&mut rng);
        let mut targets = random_targets(&mut rng, &ego);
        let tuning = Tuning {
            paths_per_side: rng.random_range(2..4),
            ..Tuning::standard()
        };
        let config = AesConfig::standard(vehicle, tuning);
        let mut gated = Aes::new(config.clone()).unwrap();
        let mut exhaustive = Aes::new(AesConfig {
            threat_gating: false,
            ..config
        })
        .unwrap();
        let drivable = DrivableSpace::new(ego.left_m, ego.right_m, 0.5, 80.0, ego.kappa_per_m)
            .expect("drivable space");
        let state = EgoState {
            speed_mps: ego.speed_mps,
            yaw_rate_radps: ego.yaw_rate_radps,
            heading_rad: ego.heading_rad,
            ..EgoState::default()
        };
        for k in 0..4_u32 {
            let time_s = f64::from(k) * 0.01;
            // The targets are given in the vehicle frame; with the heading
            // to the road the step turns them into the road frame.
            let mut input = StepInput::nominal(time_s, state, &targets, &drivable);
            input.heading_to_road_rad = ego.heading_rad;
            let out_g = gated.step(&input);
            let out_e = exhaustive.step(&input);
            if same_decisions(&out_g, &out_e, &format!("scene {scene} cycle {k}")) {
                skipped += 1;
            } else if out_e.paths_planned > 0 {
                planned += 1;
                if out_e.ttc_s.is_finite() {
                    threats += 1;
                }
            }
            // The ego drives on: the world moves back in its frame.
            let mut next = TargetSet::new();
            for tracked in targets.iter() {
                let mut t = *tracked.target();
                t.x_m -= ego.speed_mps * 0.01;
                match tracked.prediction() {
                    aes_core::target::Prediction::Trajectory(tr) => {
                        next.push_with_trajectory(t, tr.clone()).unwrap();
                    }
                    aes_core::target::Prediction::Ctra => next.push(t).unwrap(),
                }
            }
            targets = next;
        }
    }
    eprintln!(
        "{scenes} scenes: {skipped} planning cycles skipped by the gate, {planned} planned \
         ({threats} with a finite TTC)"
    );
    assert!(skipped > 2_000, "skipped {skipped}");
    assert!(threats > 1_000, "threats {threats}");
}

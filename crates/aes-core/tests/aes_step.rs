//! The one-call step in closed loop with a simple plant: a pedestrian that
//! appears late is evaded (monitoring → warning → in regulation →
//! monitoring), the active path is replanned when a target moves into it,
//! the function aborts when no path is feasible, and a step allocates
//! nothing.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::arithmetic_side_effects
)]

use aes_core::aes::{Aes, AesConfig, EgoState, StepInput, StepOutput};
use aes_core::control::ControlMode;
use aes_core::geometry::Obb;
use aes_core::policy::{Intervention, InterventionPolicy};
use aes_core::state_machine::{AesState, TransitionReason};
use aes_core::target::{Target, TargetKind, TargetSet};
use aes_core::{Tuning, Vehicle};
use aes_testkit::harness::compressed_states as compressed;
use aes_testkit::plant::{KinematicPlant, SteeringActuator};
use aes_testkit::world::{test_road, Walker};

/// The walker as a pedestrian in the vehicle frame (also while it stands:
/// the kit's [`Walker::seen_from`] makes a standing one a static object).
fn walker_in_vehicle_frame(ego: &EgoState, w: &Walker) -> Target {
    Target {
        kind: TargetKind::Pedestrian,
        ..w.seen_from(ego)
    }
}

struct Run {
    states: Vec<AesState>,
    outputs: Vec<StepOutput>,
    min_clearance_m: f64,
    aes: Aes,
}

/// A run under the paper's policy (the evasion tests below: the standing
/// pedestrian 45 m ahead could also be braked for).
fn run(walker: Walker, change: Option<(f64, Walker)>, duration_s: f64) -> Run {
    run_with(InterventionPolicy::Paper, walker, change, duration_s)
}

fn run_with(
    policy: InterventionPolicy,
    walker: Walker,
    change: Option<(f64, Walker)>,
    duration_s: f64,
) -> Run {
    let vehicle = Vehicle::passenger_car();
    let mut tuning = Tuning::standard();
    tuning.intervention_policy = policy;
    let mut aes = Aes::new(AesConfig {
        mode: ControlMode::Combined,
        ..AesConfig::standard(vehicle, tuning)
    })
    .unwrap();
    // The kit's kinematic plant with road wheels that follow the command at
    // once (the lagged actuator is the robustness tests' plant).
    let mut plant = KinematicPlant {
        actuator: SteeringActuator::Ideal,
        ..KinematicPlant::new(20.0)
    };
    let mut w = walker;
    let dt = 0.01;
    let mut states = Vec::new();
    let mut outputs = Vec::new();
    let mut min_clearance_m = f64::INFINITY;
    let steps = (duration_s / dt).round() as usize;
    for k in 0..steps {
        let t = k as f64 * dt;
        if let Some((t_change, new)) = change {
            if (t - t_change).abs() < dt / 2.0 {
                w = Walker {
                    x_m: w.x_m,
                    y_m: w.y_m,
                    ..new
                };
            }
        }
        let mut targets = TargetSet::new();
        targets
            .push(walker_in_vehicle_frame(&plant.ego, &w))
            .unwrap();
        let drivable = test_road(plant.ego.y_m).unwrap();
        let mut input = StepInput::nominal(t, plant.ego, &targets, &drivable);
        input.heading_to_road_rad = plant.ego.heading_rad;
        let out = aes.step(&input);
        assert!(out.steering_angle_rad.is_finite() && out.yaw_moment_nm.is_finite());
        assert!(out
            .brake_forces_n
            .iter()
            .all(|f| f.is_finite() && *f >= 0.0));
        states.push(out.state);
        outputs.push(out);
        plant.advance(&vehicle, &out, 0.0, dt);
        w.advance(dt);
        // Clearance between the real bodies.
        let v = &vehicle;
        let (s, c) = plant.ego.heading_rad.sin_cos();
        let off = v.body_center_offset_m();
        let ego_box = Obb::new(
            plant.ego.x_m + c * off,
            plant.ego.y_m + s * off,
            plant.ego.heading_rad,
            v.length_m,
            v.width_m,
        )
        .unwrap();
        let ped = Obb::new(w.x_m, w.y_m, 0.0, 0.5, 0.5).unwrap();
        let d = aes_core::collision::distance_obb_obb(&ego_box, &ped);
        min_clearance_m = min_clearance_m.min(d);
    }
    Run {
        states,
        outputs,
        min_clearance_m,
        aes,
    }
}

fn first(states: &[AesState], s: AesState) -> Option<usize> {
    states.iter().position(|x| *x == s)
}

#[test]
fn late_pedestrian_is_evaded_and_the_function_returns_to_monitoring() {
    // A pedestrian standing in the ego lane 45 m ahead.
    let r = run(
        Walker {
            x_m: 45.0,
            y_m: 0.0,
            vx_mps: 0.0,
            vy_mps: 0.0,
        },
        None,
        6.0,
    );
    let mon = first(&r.states, AesState::Monitoring).expect("monitoring");
    let warn = first(&r.states, AesState::Warning).expect("warning");
    let reg = first(&r.states, AesState::InRegulation).expect("regulation");
    assert!(mon < warn && warn < reg, "order {mon} {warn} {reg}");
    // Triggered at the last moment: TTC within the regulation window (or
    // just below TTE by the too-late rule), never seconds early.
    let trig = &r.outputs[reg];
    eprintln!(
        "monitoring at {mon}, warning at {warn}, regulation at {reg}: ttc {:.3} s, tte {:.3} s, clearance {:.3} m",
        trig.ttc_s, trig.tte_s, r.min_clearance_m
    );
    assert!(trig.ttc_s.is_finite() && trig.tte_s.is_finite());
    assert!(
        trig.ttc_s <= trig.tte_s + 0.1 + 1e-9,
        "ttc {} tte {}",
        trig.ttc_s,
        trig.tte_s
    );
    assert!(trig.started);
    // Evaded: clearance stays positive.
    assert!(r.min_clearance_m > 0.0, "clearance {}", r.min_clearance_m);
    // After the manoeuvre: back to monitoring or standby (pedestrian passed).
    let after = r.states[reg..]
        .iter()
        .position(|s| *s != AesState::InRegulation)
        .expect("manoeuvre ends");
    let end_state = r.states[reg + after];
    assert!(
        matches!(end_state, AesState::Monitoring | AesState::Standby),
        "ended in {end_state:?} ({:?})",
        r.outputs[reg + after].reason
    );
    // TTC is infinite once the pedestrian is behind.
    assert!(r.outputs.last().unwrap().ttc_s.is_infinite());
    // The lateral error stays small along the manoeuvre.
    let max_err = r.outputs[reg..reg + after]
        .iter()
        .map(|o| o.lateral_error_m.abs())
        .fold(0.0, f64::max);
    assert!(max_err < 0.3, "max lateral error {max_err}");
}

/// The time of the trigger in the base case (a standing pedestrian).
fn base_trigger_time_s() -> f64 {
    let base = run(
        Walker {
            x_m: 45.0,
            y_m: 0.0,
            vx_mps: 0.0,
            vy_mps: 0.0,
        },
        None,
        3.5,
    );
    first(&base.states, AesState::InRegulation).unwrap() as f64 * 0.01
}

#[test]
fn target_moving_into_the_active_path_forces_a_replan_and_is_still_avoided() {
    // Once the manoeuvre runs, the pedestrian starts walking to the left
    // (0.5 m/s) into the evasive path: the active path becomes infeasible, a
    // wider path on the same side is still free.
    let t_change = base_trigger_time_s() + 0.05;
    let r = run(
        Walker {
            x_m: 45.0,
            y_m: 0.0,
            vx_mps: 0.0,
            vy_mps: 0.0,
        },
        Some((
            t_change,
            Walker {
                x_m: 0.0,
                y_m: 0.0,
                vx_mps: 0.0,
                vy_mps: 0.5,
            },
        )),
        6.0,
    );
    eprintln!(
        "replans {}, clearance {:.3} m, states {:?}",
        r.aes.replans(),
        r.min_clearance_m,
        compressed(r.states.iter().copied())
    );
    assert!(
        r.outputs.iter().any(|o| o.active_path_invalid),
        "the active path never became invalid"
    );
    assert!(
        r.outputs.iter().any(|o| o.replanned) && r.aes.replans() >= 1,
        "no replan"
    );
    assert!(
        !r.states.contains(&AesState::Aborted),
        "aborted instead of replanning"
    );
    assert!(
        r.min_clearance_m > 0.0,
        "collided: clearance {}",
        r.min_clearance_m
    );
}

#[test]
fn no_feasible_replan_stabilises_before_it_hands_back() {
    // Well into the manoeuvre the pedestrian rushes into the evasive path
    // (2 m/s): no path from the current state avoids it any more. The car
    // is mid-swerve (yawing), so the function does not abort at once
    // (issue 12: it never hands a yawing car back): it stabilises, holding
    // the course along the road and braking, and ends only once the car is
    // stable.
    let t_change = base_trigger_time_s() + 0.3;
    let r = run(
        Walker {
            x_m: 45.0,
            y_m: 0.0,
            vx_mps: 0.0,
            vy_mps: 0.0,
        },
        Some((
            t_change,
            Walker {
                x_m: 0.0,
                y_m: 0.0,
                vx_mps: 0.0,
                vy_mps: 2.0,
            },
        )),
        10.0,
    );
    eprintln!("states {:?}", compressed(r.states.iter().copied()));
    let stabilising = r
        .outputs
        .iter()
        .position(|o| o.active_path_invalid && o.reason == TransitionReason::Stabilising)
        .expect("the infeasible path without a replan is not stabilised");
    let o = &r.outputs[stabilising];
    assert_eq!(o.state, AesState::InRegulation);
    assert!(o.brake_forces_n.iter().sum::<f64>() > 0.0, "{o:?}");
    // It was not aborted while yawing, and the function ends (hand-back).
    assert!(!r.outputs[..stabilising]
        .iter()
        .any(|o| o.state == AesState::Aborted));
    let end = r.outputs[stabilising..]
        .iter()
        .position(|o| o.state != AesState::InRegulation)
        .expect("never handed back");
    assert!(matches!(
        r.outputs[stabilising + end].reason,
        TransitionReason::ManoeuvreComplete | TransitionReason::NoFeasibleReplan
    ));
    // After the hand-back the commands are released.
    let o = &r.outputs[stabilising + end];
    assert_eq!(o.yaw_moment_nm, 0.0);
    assert!(o.brake_forces_n.iter().all(|f| *f == 0.0));
}

/// The default policy with the same standing pedestrian 45 m ahead at
/// 20 m/s (μ = 1: a stop needs ≈ 24 m): braking alone avoids, so the AES
/// does not steer; it brakes from the last moment on and stops short.
#[test]
fn standing_pedestrian_far_ahead_is_braked_for_not_evaded() {
    let r = run_with(
        InterventionPolicy::BrakeFirst,
        Walker {
            x_m: 45.0,
            y_m: 0.0,
            vx_mps: 0.0,
            vy_mps: 0.0,
        },
        None,
        6.0,
    );
    assert!(!r.states.contains(&AesState::InRegulation));
    assert!(r.outputs.iter().all(|o| o.steering_angle_rad == 0.0));
    assert!(r.outputs.iter().all(|o| !o.intervention.is_evading()));
    let braking = r
        .outputs
        .iter()
        .position(|o| o.intervention == Intervention::Braking)
        .expect("never braked");
    // Last moment: braking did not start while it could still wait, i.e.
    // not before the gap fell below about stopping distance + margin.
    let t_brake = braking as f64 * 0.01;
    let gap_at_brake =
        45.0 - 0.25 - 20.0 * t_brake - Vehicle::passenger_car().cog_to_front_bumper_m();
    assert!(
        gap_at_brake < 32.0 && gap_at_brake > 22.0,
        "gap {gap_at_brake} at {t_brake}"
    );
    // Held to the end, and the car stops before the pedestrian.
    assert!(r.outputs[braking..]
        .iter()
        .all(|o| o.intervention == Intervention::Braking));
    assert!(r.min_clearance_m > 0.0, "clearance {}", r.min_clearance_m);
    // Warn first: the same scene only warns (nobody brakes in this plant,
    // so the car reaches the point where braking cannot avoid any more and
    // then evades or mitigates).
    let r = run_with(
        InterventionPolicy::WarnFirst,
        Walker {
            x_m: 45.0,
            y_m: 0.0,
            vx_mps: 0.0,
            vy_mps: 0.0,
        },
        None,
        6.0,
    );
    let warn = r
        .outputs
        .iter()
        .position(|o| o.intervention == Intervention::Warning)
        .expect("never warned");
    assert!(warn as f64 * 0.01 <= t_brake + 0.02);
    let acted = r
        .outputs
        .iter()
        .position(|o| {
            o.intervention != Intervention::None && o.intervention != Intervention::Warning
        })
        .expect("never acted");
    assert!(!r.outputs[acted].braking_avoids);
    assert!(r.min_clearance_m > 0.0, "clearance {}", r.min_clearance_m);
}

#[test]
fn no_feasible_path_never_regulates() {
    // A wall of pedestrians across the whole drivable width, close ahead.
    let vehicle = Vehicle::passenger_car();
    let mut aes = Aes::new(AesConfig::standard(vehicle, Tuning::standard())).unwrap();
    let mut ego = EgoState {
        speed_mps: 20.0,
        ..EgoState::default()
    };
    for k in 0..200 {
        let t = k as f64 * 0.01;
        let mut targets = TargetSet::new();
        for i in 0..8 {
            let y = -1.75 + i as f64 * 1.0;
            targets
                .push(Target {
                    x_m: 30.0 - ego.x_m,
                    y_m: y,
                    heading_rad: 0.0,
                    speed_mps: 0.0,
                    length_m: 0.6,
                    width_m: 0.9,
                    yaw_rate_radps: 0.0,
                    accel_mps2: 0.0,
                    kind: TargetKind::Static,
                })
                .unwrap();
        }
        let drivable = test_road(0.0).unwrap();
        let out = aes.step(&StepInput::nominal(t, ego, &targets, &drivable));
        assert_ne!(
            out.state,
            AesState::InRegulation,
            "regulated without a feasible path at {t}"
        );
        ego.x_m += 20.0 * 0.01;
        if ego.x_m > 29.0 {
            break;
        }
    }
}

#[test]
fn a_step_allocates_nothing() {
    let vehicle = Vehicle::passenger_car();
    let mut aes = Aes::new(AesConfig::standard(vehicle, Tuning::standard())).unwrap();
    let mut targets = TargetSet::new();
    for i in 0..8 {
        targets
            .push(Target {
                x_m: 25.0 + 3.0 * i as f64,
                y_m: if i % 2 == 0 { 0.5 } else { -3.0 },
                heading_rad: 1.57,
                speed_mps: 1.0,
                length_m: 0.5,
                width_m: 0.5,
                yaw_rate_radps: 0.0,
                accel_mps2: 0.0,
                kind: TargetKind::Pedestrian,
            })
            .unwrap();
    }
    let drivable = test_road(0.0).unwrap();
    let ego = EgoState {
        speed_mps: 20.0,
        ..EgoState::default()
    };
    // Warm up into Monitoring so the step plans.
    for k in 0..3 {
        let _ = aes.step(&StepInput::nominal(
            k as f64 * 0.01,
            ego,
            &targets,
            &drivable,
        ));
    }
    assert!(aes.state().plans_paths());
    let info = allocation_counter::measure(|| {
        let out = aes.step(&StepInput::nominal(0.03, ego, &targets, &drivable));
        core::hint::black_box(out);
    });
    assert_eq!(info.count_total, 0, "a step allocated");
    assert!(
        !aes.path_set().is_empty(),
        "the measured step planned nothing"
    );
}

/// The braking branch in a bend: at 20 m/s on R 80 m (a_y = 5 m/s²) a
/// static object 15 m ahead on the arc, the AES in braking-only mode (no
/// evasion): it brakes with equal forces left and right (no yaw moment),
/// each axle at the mean of its two wheels' limits, not at the inner
/// wheel's lower limit (which braked a turning car about a third below
/// what its axles carry, aes/emergency.rs).
#[test]
fn the_braking_branch_in_a_bend_uses_both_wheels_of_an_axle() {
    let vehicle = Vehicle::passenger_car();
    let mut config = AesConfig::standard(vehicle, Tuning::standard());
    config.mode = ControlMode::Braking;
    let mut aes = Aes::new(config).unwrap();
    let (v, k) = (20.0, 1.0 / 80.0);
    let ego = EgoState {
        speed_mps: v,
        yaw_rate_radps: v * k,
        accel_y_mps2: v * v * k,
        ..EgoState::default()
    };
    let drivable = aes_core::drivable::DrivableSpace::new(5.25, -1.75, 0.5, 80.0, k).unwrap();
    let (x, y) = aes_core::road::from_road(
        aes_core::road::RoadPoint {
            s_m: 15.0,
            d_m: 0.0,
        },
        k,
    );
    let mut targets = TargetSet::new();
    targets
        .push(Target::stationary(x, y, k * 15.0, 1.0, 1.6))
        .unwrap();
    let mut braked = None;
    for i in 0..5 {
        let out = aes.step(&StepInput::nominal(
            f64::from(i) * 0.01,
            ego,
            &targets,
            &drivable,
        ));
        if out.intervention == Intervention::Braking {
            braked = Some(out);
            break;
        }
    }
    let out = braked.expect("never braked");
    let [fl, fr, rl, rr] = out.brake_forces_n;
    assert_eq!(fl, fr);
    assert_eq!(rl, rr);
    assert_eq!(out.yaw_moment_nm, 0.0);
    let limits = aes_core::control::wheel_force_limits_n(&vehicle, 1.0, 0.0, v * v * k, true);
    let [lfl, lfr, lrl, lrr] = limits;
    // The inner (left) front wheel's limit is below the outer one's, and
    // the front axle brakes beyond twice the lower one.
    assert!(lfl < lfr - 500.0, "{limits:?}");
    assert!(
        fl + fr > 2.0 * lfl.min(lfr) + 500.0,
        "{:?} {limits:?}",
        out.brake_forces_n
    );
    assert!(fl + fr <= lfl + lfr + 1e-6 && rl + rr <= lrl + lrr + 1e-6);
}

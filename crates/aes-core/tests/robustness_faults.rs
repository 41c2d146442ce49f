//! Faults as first-class inputs of `Aes::step`, each in the closed loop of
//! `aes_testkit::harness` (a pedestrian standing 45 m ahead of an ego at
//! 20 m/s, evaded to the left): what the state and the commands do under a
//! perception failure, stale and jumping timestamps, a flickering target,
//! brake and steering actuator faults, and a driver override. Every cycle of
//! every test is also checked against `aes_testkit::invariants`.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::arithmetic_side_effects
)]

use aes_core::aes::{InputIssue, TimeIssue, MAX_TIME_GAP_CYCLES};
use aes_core::capability::Scenario;
use aes_core::control::ControlMode;
use aes_core::state_machine::{AesState, TransitionReason as R};
use aes_testkit::harness::{compressed, Sim, Walker};

/// The base case for `mode` (12 m/s in the braking mode, see [`regulating`]).
fn base_case(mode: ControlMode) -> Sim {
    let mut sim = Sim::new(mode, vec![Walker::standing_pedestrian()]);
    if mode == ControlMode::Braking {
        sim.plant.ego.speed_mps = 12.0;
    }
    sim
}

/// A sim that has just entered regulation (plus `extra` regulating cycles).
/// Differential braking alone cannot evade at 20 m/s: in the braking mode
/// the ego drives at 12 m/s.
fn regulating(mode: ControlMode, extra: usize) -> Sim {
    let mut sim = base_case(mode);
    let out = sim
        .run_until(AesState::InRegulation, 400)
        .expect("the base case regulates");
    assert!(out.started);
    for _ in 0..extra {
        assert_eq!(sim.step().state, AesState::InRegulation);
    }
    sim
}

/// Cycles the perception loss is bridged: floor(0.3 s / 0.01 s).
const BRIDGED_CYCLES: usize = 30;

#[test]
fn perception_loss_in_regulation_is_bridged_on_the_verified_path_then_aborts() {
    let mut sim = regulating(ControlMode::Combined, 5);
    let before = *sim.outputs.last().unwrap();
    for k in 0..BRIDGED_CYCLES {
        let out = sim.step_with(|c| c.perception_ok = false);
        assert_eq!(out.state, AesState::InRegulation, "cycle {k}");
        assert_eq!(out.reason, R::PerceptionLostContinuing);
        // Still driving the verified path: the controller runs, no replan.
        assert_eq!(out.active_mode, Some(ControlMode::Combined));
        assert!(out.manoeuvre_time_s.unwrap() > before.manoeuvre_time_s.unwrap());
        assert!(!out.replanned && out.paths_planned == 0);
    }
    let out = sim.step_with(|c| c.perception_ok = false);
    assert_eq!(
        (out.state, out.reason),
        (AesState::Aborted, R::PerceptionFailure)
    );
    // Released: no brake, the driver's angle, no controller.
    assert_eq!(out.brake_forces_n, [0.0; 4]);
    assert_eq!(out.active_mode, None);
    assert_eq!(
        out.steering_angle_rad,
        sim.outputs.last().unwrap().steering_angle_rad
    );
}

#[test]
fn a_short_perception_loss_does_not_end_the_manoeuvre() {
    let mut sim = regulating(ControlMode::Combined, 5);
    for _ in 0..10 {
        sim.step_with(|c| c.perception_ok = false);
    }
    let rest: Vec<_> = (0..600).map(|_| sim.step()).collect();
    let end = rest
        .iter()
        .find(|o| o.state != AesState::InRegulation)
        .unwrap();
    assert_eq!(
        end.reason,
        R::ManoeuvreComplete,
        "{:?}",
        compressed(&sim.outputs)
    );
    assert!(!sim.outputs.iter().any(|o| o.state == AesState::Aborted));
}

#[test]
fn perception_loss_outside_regulation_goes_to_standby_and_plans_nothing() {
    let mut sim = Sim::new(ControlMode::Combined, vec![Walker::standing_pedestrian()]);
    sim.run_until(AesState::Monitoring, 10).unwrap();
    for _ in 0..50 {
        let out = sim.step_with(|c| c.perception_ok = false);
        assert_eq!(
            (out.state, out.reason),
            (AesState::Standby, R::PerceptionFailure)
        );
        assert_eq!((out.paths_planned, out.selected_index), (0, None));
        assert!(out.ttc_s.is_infinite());
    }
    // Back: Standby → Monitoring costs one cycle, then planning resumes.
    assert_eq!(sim.step().state, AesState::Monitoring);
    assert!(sim.step().paths_planned > 0);
}

#[test]
fn a_repeated_time_is_stale_and_bridged_like_a_perception_loss() {
    let mut sim = regulating(ControlMode::Combined, 5);
    let frozen = sim.time_s - sim.dt();
    for k in 0..BRIDGED_CYCLES {
        let out = sim.step_with(|c| c.time_s = frozen);
        assert_eq!(out.time_issue, TimeIssue::Stale, "cycle {k}");
        assert_eq!(out.input_issue, InputIssue::None);
        assert_eq!(
            (out.state, out.reason),
            (AesState::InRegulation, R::PerceptionLostContinuing)
        );
    }
    let out = sim.step_with(|c| c.time_s = frozen);
    assert_eq!(
        (out.state, out.reason),
        (AesState::Aborted, R::PerceptionFailure)
    );
}

#[test]
fn a_short_stale_burst_is_bridged_and_the_manoeuvre_completes() {
    let mut sim = regulating(ControlMode::Combined, 5);
    let frozen = sim.time_s - sim.dt();
    for _ in 0..5 {
        assert_eq!(
            sim.step_with(|c| c.time_s = frozen).time_issue,
            TimeIssue::Stale
        );
    }
    let out = sim.step();
    assert_eq!(
        (out.time_issue, out.reason),
        (TimeIssue::None, R::Regulating)
    );
    let end = (0..600)
        .map(|_| sim.step())
        .find(|o| o.state != AesState::InRegulation)
        .unwrap();
    assert_eq!(end.reason, R::ManoeuvreComplete);
}

#[test]
fn a_small_step_back_in_time_is_stale_and_keeps_the_reference() {
    let mut sim = Sim::new(ControlMode::Combined, vec![Walker::standing_pedestrian()]);
    sim.run_until(AesState::Monitoring, 10).unwrap();
    sim.step();
    let last = sim.time_s - sim.dt();
    // Back by 5 cycles, then by 1 cycle from there: both earlier than the
    // reference (the latest accepted time), both stale.
    let out = sim.step_with(|c| c.time_s = last - 5.0 * 0.01);
    assert_eq!(
        (out.time_issue, out.state),
        (TimeIssue::Stale, AesState::Standby)
    );
    let out = sim.step_with(|c| c.time_s = last - 4.0 * 0.01);
    assert_eq!(out.time_issue, TimeIssue::Stale);
    // Any time after the reference is fresh again.
    let out = sim.step_with(|c| c.time_s = last + 0.001);
    assert_eq!(
        (out.time_issue, out.state),
        (TimeIssue::None, AesState::Monitoring)
    );
}

#[test]
fn a_time_jump_beyond_the_gap_aborts_the_manoeuvre_and_a_smaller_one_does_not() {
    let gap_s = MAX_TIME_GAP_CYCLES * 0.01;
    // Just inside the gap: a late cycle, still regular.
    let mut sim = regulating(ControlMode::Combined, 5);
    let last = sim.time_s - sim.dt();
    let out = sim.step_with(|c| c.time_s = last + gap_s - 0.001);
    assert_eq!(
        (out.time_issue, out.state),
        (TimeIssue::None, AesState::InRegulation)
    );
    // Just beyond: the manoeuvre's timing is lost.
    let mut sim = regulating(ControlMode::Combined, 5);
    let last = sim.time_s - sim.dt();
    let out = sim.step_with(|c| c.time_s = last + gap_s + 0.001);
    assert_eq!(out.time_issue, TimeIssue::Jump);
    assert_eq!((out.state, out.reason), (AesState::Aborted, R::Malfunction));
    // The abort is followed by braking (the pedestrian is still ahead):
    // symmetric mitigation braking, no yaw moment (issue #12).
    assert_eq!(out.intervention, aes_core::policy::Intervention::Braking);
    assert_eq!(out.yaw_moment_nm, 0.0);
    assert!(out.deceleration_request_mps2 > 0.0);
    // The jump re-synchronised the reference: the next regular cycle is fine.
    let out = sim.step_with(|c| c.time_s = last + gap_s + 0.011);
    assert_eq!(out.time_issue, TimeIssue::None);
}

#[test]
fn a_clock_reset_backwards_resynchronises_after_one_stale_cycle() {
    let mut sim = Sim::new(ControlMode::Combined, vec![Walker::standing_pedestrian()]);
    sim.run_until(AesState::Monitoring, 10).unwrap();
    let out = sim.step_with(|c| c.time_s -= 100.0);
    assert_eq!(
        (out.time_issue, out.state),
        (TimeIssue::Jump, AesState::Standby)
    );
    assert_eq!(out.paths_planned, 0);
    let base = sim.time_s - sim.dt() - 100.0;
    for k in 1..=3 {
        let out = sim.step_with(|c| c.time_s = base + f64::from(k) * 0.01);
        assert_eq!(out.time_issue, TimeIssue::None, "cycle {k}");
    }
    assert_eq!(sim.outputs.last().unwrap().state, AesState::Monitoring);
    assert!(sim.outputs.last().unwrap().paths_planned > 0);
}

#[test]
fn a_time_jump_outside_regulation_starts_nothing_in_that_cycle() {
    // Drive to the cycle before the trigger, then jump: no start that cycle.
    let mut probe = Sim::new(ControlMode::Combined, vec![Walker::standing_pedestrian()]);
    probe.run_until(AesState::InRegulation, 400).unwrap();
    let trigger_cycle = probe.outputs.len() - 1;
    let mut sim = Sim::new(ControlMode::Combined, vec![Walker::standing_pedestrian()]);
    for _ in 0..trigger_cycle {
        sim.step();
    }
    let out = sim.step_with(|c| c.time_s += 1.0);
    assert_eq!(out.time_issue, TimeIssue::Jump);
    assert_ne!(out.state, AesState::InRegulation);
    assert_eq!(out.reason, R::SystemError);
}

/// Pedestrian present in the object list only when `present(k)`.
fn flicker_run(present: impl Fn(usize) -> bool, cycles: usize) -> Sim {
    let mut sim = Sim::new(ControlMode::Combined, vec![Walker::standing_pedestrian()]);
    for k in 0..cycles {
        sim.step_with(|c| {
            if !present(k) {
                c.targets.clear();
            }
        });
    }
    sim
}

fn entries(sim: &Sim, state: AesState) -> usize {
    let mut n = 0;
    let mut prev = AesState::Off;
    for o in &sim.outputs {
        if o.state == state && prev != state {
            n += 1;
        }
        prev = o.state;
    }
    n
}

#[test]
fn a_flickering_target_never_starts_more_than_one_manoeuvre() {
    // Dropped from every third list, or from every other list: the state
    // machine falls to Standby on each dropout. Whatever the chatter before
    // the trigger, at most one manoeuvre starts, none is aborted by the
    // flicker, and the pedestrian is passed.
    let steady = flicker_run(|_| true, 500);
    assert_eq!(entries(&steady, AesState::InRegulation), 1);
    for (name, present) in [
        ("every third missing", (|k| k % 3 != 2) as fn(usize) -> bool),
        ("random 30 % missing", |k| {
            (k.wrapping_mul(2_654_435_761) >> 7) % 10 >= 3
        }),
    ] {
        let sim = flicker_run(present, 500);
        let starts = entries(&sim, AesState::InRegulation);
        eprintln!(
            "{name}: {starts} starts, {} warnings, {} standby entries",
            entries(&sim, AesState::Warning),
            entries(&sim, AesState::Standby)
        );
        assert!(starts <= 1, "{name}: {starts} starts");
        assert!(
            !sim.outputs.iter().any(|o| o.state == AesState::Aborted),
            "{name}"
        );
        // Inside the manoeuvre the dropouts change nothing: no replan.
        assert!(!sim.outputs.iter().any(|o| o.replanned), "{name}");
    }
}

#[test]
fn a_target_missing_from_every_other_list_disables_planning() {
    // Measured, not desired: with strict alternation the state machine goes
    // Standby (dropout) → Monitoring (next list; Standby plans nothing) →
    // Standby …, so no cycle ever plans and the function never warns or
    // intervenes. Documented in docs/safety.md: track management (a missing
    // object coasted for a few frames) is the perception's job.
    let sim = flicker_run(|k| k % 2 == 0, 300);
    assert!(sim.outputs.iter().all(|o| o.paths_planned == 0));
    assert_eq!(entries(&sim, AesState::Warning), 0);
    assert_eq!(entries(&sim, AesState::InRegulation), 0);
}

#[test]
fn a_flickering_target_in_regulation_changes_nothing() {
    let mut sim = regulating(ControlMode::Combined, 3);
    let mut steady = regulating(ControlMode::Combined, 3);
    for k in 0..150 {
        let a = sim.step_with(|c| {
            if k % 2 == 0 {
                c.targets.clear();
            }
        });
        let b = steady.step();
        assert_eq!((a.state, a.reason), (b.state, b.reason), "cycle {k}");
        // The controller only looks at the path and the ego: same commands.
        assert_eq!(
            a.steering_angle_rad.to_bits(),
            b.steering_angle_rad.to_bits()
        );
        assert_eq!(a.brake_forces_n, b.brake_forces_n);
    }
}

#[test]
fn a_brake_fault_in_combined_mode_plans_and_steers_with_steering_only() {
    let mut sim = Sim::new(ControlMode::Combined, vec![Walker::standing_pedestrian()]);
    let mut started = false;
    for _ in 0..500 {
        let out = sim.step_with(|c| c.faults.brake_actuator_fault = true);
        if out.paths_planned > 0 && out.state != AesState::InRegulation {
            let scenario = sim.aes.path_set().capability().unwrap().scenario;
            assert_eq!(scenario, Scenario::Steering);
        }
        if out.state == AesState::InRegulation {
            started |= out.started;
            assert_eq!(out.active_mode, Some(ControlMode::Steering));
            assert_eq!(out.brake_forces_n, [0.0; 4]);
        }
    }
    assert!(started, "{:?}", compressed(&sim.outputs));
}

#[test]
fn a_steering_fault_in_combined_mode_plans_with_the_braking_capability() {
    let mut sim = Sim::new(ControlMode::Combined, vec![Walker::standing_pedestrian()]);
    sim.run_until(AesState::Monitoring, 10).unwrap();
    let out = sim.step_with(|c| c.faults.steering_actuator_fault = true);
    assert!(out.paths_planned > 0);
    let cap = *sim.aes.path_set().capability().unwrap();
    assert_eq!(cap.scenario, Scenario::Differential);
    assert_eq!(cap.curvature_steering_per_m, 0.0);
    // Every planned path is within what differential braking can do.
    for p in sim.aes.path_set().paths() {
        for k in 0..=100 {
            let s = p.sample_at(p.duration_s() * f64::from(k) / 100.0);
            assert!(s.curvature_per_m.abs() <= cap.max_curvature_per_m + 1e-12);
        }
    }
}

#[test]
fn losing_the_steering_mid_manoeuvre_replans_with_braking_stabilises_or_aborts() {
    let mut sim = regulating(ControlMode::Combined, 10);
    let out = sim.step_with(|c| c.faults.steering_actuator_fault = true);
    // The combined path assumed both actuators: it is no longer valid.
    assert!(out.active_path_invalid);
    match out.state {
        AesState::InRegulation if out.reason == R::Stabilising => {
            // No braking-only replan, and the car is mid-swerve: it is
            // stabilised (with the brakes, the steering is lost) before it
            // is handed back (issue 12).
            assert_eq!(out.active_mode, Some(ControlMode::Braking));
            assert!(out.brake_forces_n.iter().sum::<f64>() > 0.0);
        }
        AesState::InRegulation => {
            assert!(out.replanned);
            assert_eq!(out.reason, R::Replanned);
            assert_eq!(
                sim.aes.path_set().capability().unwrap().scenario,
                Scenario::Differential
            );
            assert_eq!(out.active_mode, Some(ControlMode::Braking));
        }
        AesState::Aborted => assert_eq!(out.reason, R::NoFeasibleReplan),
        other => panic!("unexpected {other:?}"),
    }
    // Never steers again while the fault lasts.
    for _ in 0..200 {
        let out = sim.step_with(|c| c.faults.steering_actuator_fault = true);
        assert_ne!(out.active_mode, Some(ControlMode::Steering));
        assert_ne!(out.active_mode, Some(ControlMode::Combined));
    }
}

#[test]
fn losing_the_brakes_mid_manoeuvre_replans_with_steering() {
    let mut sim = regulating(ControlMode::Combined, 10);
    let out = sim.step_with(|c| c.faults.brake_actuator_fault = true);
    assert!(out.active_path_invalid);
    assert_eq!(out.brake_forces_n, [0.0; 4]);
    assert_eq!(
        (out.state, out.reason),
        (AesState::InRegulation, R::Replanned)
    );
    assert_eq!(
        sim.aes.path_set().capability().unwrap().scenario,
        Scenario::Steering
    );
    assert_eq!(out.active_mode, Some(ControlMode::Steering));
    // The steering-only path is then driven to its end.
    let end = (0..600)
        .map(|_| sim.step_with(|c| c.faults.brake_actuator_fault = true))
        .find(|o| o.state != AesState::InRegulation)
        .unwrap();
    assert_eq!(end.reason, R::ManoeuvreComplete);
}

#[test]
fn the_configured_actuator_faulty_means_no_regulation_and_an_abort() {
    for (mode, fault_steering) in [(ControlMode::Steering, true), (ControlMode::Braking, false)] {
        // Before the trigger: no regulation at all, the threat is not even
        // warned (without the fault the same case warns and regulates).
        assert!(regulating(mode, 0)
            .outputs
            .iter()
            .any(|o| o.state == AesState::Warning));
        let mut sim = base_case(mode);
        for _ in 0..500 {
            let out = sim.step_with(|c| {
                c.faults.steering_actuator_fault = fault_steering;
                c.faults.brake_actuator_fault = !fault_steering;
            });
            assert!(!matches!(
                out.state,
                AesState::InRegulation | AesState::Warning
            ));
        }
        // During the manoeuvre: aborted as a malfunction at once.
        let mut sim = regulating(mode, 5);
        let out = sim.step_with(|c| {
            c.faults.steering_actuator_fault = fault_steering;
            c.faults.brake_actuator_fault = !fault_steering;
        });
        assert_eq!(
            (out.state, out.reason),
            (AesState::Aborted, R::Malfunction),
            "{mode:?}"
        );
        if fault_steering {
            // The brakes still work: the abort is followed by braking.
            assert_eq!(out.intervention, aes_core::policy::Intervention::Braking);
            assert_eq!(out.yaw_moment_nm, 0.0);
        } else {
            assert_eq!(out.brake_forces_n, [0.0; 4]);
        }
        assert_eq!(out.active_mode, None);
    }
}

#[test]
fn a_driver_override_ends_the_intervention_and_hands_back_at_once() {
    let mut sim = regulating(ControlMode::Combined, 20);
    let before = *sim.outputs.last().unwrap();
    assert!(before.steering_angle_rad != 0.0);
    let driver_angle = -0.02;
    let out = sim.step_with(|c| {
        c.driver_override = true;
        c.driver_steering_angle_rad = driver_angle;
    });
    assert_eq!(
        (out.state, out.reason),
        (AesState::Aborted, R::DriverOverride)
    );
    // The documented hand-back: the output is the driver's angle in the
    // same cycle (no rate limit on the hand-back), no brake.
    assert_eq!(out.steering_angle_rad, driver_angle);
    assert_eq!(out.brake_forces_n, [0.0; 4]);
    assert_eq!(out.yaw_moment_nm, 0.0);
    // No new intervention while the override lasts nor during the hold.
    for _ in 0..300 {
        let out = sim.step_with(|c| c.driver_override = true);
        assert_ne!(out.state, AesState::InRegulation);
    }
}

#[test]
fn an_override_before_the_trigger_inhibits_the_start_but_not_the_warning() {
    let mut sim = Sim::new(ControlMode::Combined, vec![Walker::standing_pedestrian()]);
    for _ in 0..300 {
        let out = sim.step_with(|c| c.driver_override = true);
        assert_ne!(out.state, AesState::InRegulation);
    }
    assert!(sim.outputs.iter().any(|o| o.state == AesState::Warning));
    assert!(sim.outputs.iter().any(|o| o.reason == R::DriverOverride));
}

#[test]
fn an_invalid_measured_angle_is_not_passed_through_and_a_valid_one_is() {
    let mut sim = Sim::new(ControlMode::Combined, vec![Walker::standing_pedestrian()]);
    sim.run_until(AesState::Monitoring, 10).unwrap();
    for (angle, expected) in [
        (0.3, 0.3),
        (-1.5, -1.5),
        (1.6, 0.0),
        (1e300, 0.0),
        (f64::NAN, 0.0),
        (f64::NEG_INFINITY, 0.0),
    ] {
        let out = sim.step_with(|c| c.driver_steering_angle_rad = angle);
        assert_eq!(
            out.steering_angle_rad.to_bits(),
            f64::to_bits(expected),
            "{angle}"
        );
        let invalid = !(angle.is_finite() && angle.abs() <= 1.5);
        assert_eq!(
            out.input_issue == InputIssue::Invalid("driver_steering_angle_rad"),
            invalid
        );
    }
}

#[test]
fn the_aes_never_commands_beyond_the_angle_limit_even_from_a_measured_angle_beyond_it() {
    // The measured road-wheel angle (0.65 rad) is beyond the AES's limit
    // (0.55 rad) by more than the controller's rate window (0.07 rad): the
    // window alone would command 0.58 rad.
    let mut sim = regulating(ControlMode::Steering, 5);
    let max = sim.config.vehicle.max_road_wheel_angle_rad;
    for sign in [1.0, -1.0] {
        let out = sim.step_with(|c| c.driver_steering_angle_rad = sign * (max + 0.1));
        assert_eq!(out.state, AesState::InRegulation);
        assert_eq!(out.steering_angle_rad, sign * max);
    }
}

#[test]
fn the_regulation_window_is_not_skipped_by_a_walker_crossing_late() {
    // A crossing pedestrian with stale bursts: the invariants hold in every
    // cycle (checked by the harness) and the manoeuvre either runs to its end
    // or is aborted for a stated reason, never left in a half state.
    let walker = Walker {
        x_m: 50.0,
        y_m: -4.0,
        vx_mps: 0.0,
        vy_mps: 1.2,
    };
    let mut sim = Sim::new(ControlMode::Combined, vec![walker]);
    for k in 0..700 {
        let frozen = sim.time_s - sim.dt();
        sim.step_with(|c| {
            if k % 37 < 3 {
                c.time_s = frozen;
            }
        });
    }
    let states = compressed(&sim.outputs);
    assert!(states.contains(&AesState::InRegulation), "{states:?}");
    let reg = sim
        .outputs
        .iter()
        .position(|o| o.state == AesState::InRegulation)
        .unwrap();
    let end = sim.outputs[reg..]
        .iter()
        .find(|o| o.state != AesState::InRegulation)
        .unwrap();
    assert!(
        matches!(end.reason, R::ManoeuvreComplete | R::NoFeasibleReplan),
        "{:?}",
        end.reason
    );
}

#[test]
fn implausible_targets_are_dropped_and_counted_plausible_extremes_are_kept() {
    use aes_core::aes::{
        MAX_HEADING_RAD, MAX_TARGET_ACCEL_MPS2, MAX_TARGET_SIZE_M, MAX_TARGET_SPEED_MPS,
        MAX_TARGET_YAW_RATE_RADPS,
    };
    use aes_core::target::{Target, TargetKind};
    let base = Target {
        x_m: 30.0,
        y_m: 0.0,
        heading_rad: 1.0,
        speed_mps: 1.0,
        length_m: 0.5,
        width_m: 0.5,
        yaw_rate_radps: 0.0,
        accel_mps2: 0.0,
        kind: TargetKind::Pedestrian,
    };
    let next_up = |x: f64| f64::from_bits(x.to_bits() + 1);
    let cases = [
        (
            Target {
                speed_mps: MAX_TARGET_SPEED_MPS,
                ..base
            },
            true,
        ),
        (
            Target {
                speed_mps: next_up(MAX_TARGET_SPEED_MPS),
                ..base
            },
            false,
        ),
        (
            Target {
                speed_mps: 1e300,
                ..base
            },
            false,
        ),
        (
            Target {
                speed_mps: f64::MAX,
                ..base
            },
            false,
        ),
        (
            Target {
                yaw_rate_radps: -MAX_TARGET_YAW_RATE_RADPS,
                ..base
            },
            true,
        ),
        (
            Target {
                yaw_rate_radps: -next_up(MAX_TARGET_YAW_RATE_RADPS),
                ..base
            },
            false,
        ),
        (
            Target {
                accel_mps2: -MAX_TARGET_ACCEL_MPS2,
                ..base
            },
            true,
        ),
        (
            Target {
                accel_mps2: f64::MAX,
                ..base
            },
            false,
        ),
        (
            Target {
                length_m: MAX_TARGET_SIZE_M,
                ..base
            },
            true,
        ),
        (
            Target {
                length_m: 1e300,
                ..base
            },
            false,
        ),
        (
            Target {
                width_m: next_up(MAX_TARGET_SIZE_M),
                ..base
            },
            false,
        ),
        (
            Target {
                length_m: 5e-324,
                width_m: 0.0,
                ..base
            },
            true,
        ),
        (
            Target {
                heading_rad: 1e300,
                ..base
            },
            false,
        ),
        (
            Target {
                heading_rad: -MAX_HEADING_RAD,
                ..base
            },
            true,
        ),
    ];
    for (target, kept) in cases {
        let mut sim = Sim::new(ControlMode::Combined, vec![]);
        sim.run_until(AesState::Standby, 3).unwrap();
        let out = sim.step_with(|c| c.targets.push(target).unwrap());
        assert_eq!(out.dropped_targets, usize::from(!kept), "{target:?}");
        assert_eq!(out.targets_in_range, usize::from(kept), "{target:?}");
        // A dropped target is absent: no threat, no warning.
        if !kept {
            let out = sim.step_with(|c| c.targets.push(target).unwrap());
            assert_eq!(out.state, AesState::Standby);
            assert!(out.ttc_s.is_infinite());
        }
    }
}

#[test]
fn an_implausible_target_in_regulation_neither_invalidates_nor_replans() {
    use aes_core::target::{Target, TargetKind};
    let mut sim = regulating(ControlMode::Combined, 5);
    let mut steady = regulating(ControlMode::Combined, 5);
    let garbage = Target {
        x_m: 10.0,
        y_m: 2.0,
        heading_rad: 0.0,
        speed_mps: 0.0,
        length_m: 1e300,
        width_m: 1e300,
        yaw_rate_radps: 0.0,
        accel_mps2: 0.0,
        kind: TargetKind::Static,
    };
    for _ in 0..50 {
        let a = sim.step_with(|c| c.targets.push(garbage).unwrap());
        let b = steady.step();
        assert_eq!(a.dropped_targets, 1);
        assert!(!a.active_path_invalid);
        assert_eq!((a.state, a.reason), (b.state, b.reason));
        assert_eq!(
            a.steering_angle_rad.to_bits(),
            b.steering_angle_rad.to_bits()
        );
    }
}

#[test]
fn odometry_poses_beyond_the_resolution_bounds_are_input_issues() {
    use aes_core::aes::{MAX_HEADING_RAD, MAX_ODOMETRY_POSITION_M};
    let mut sim = Sim::new(ControlMode::Combined, vec![Walker::standing_pedestrian()]);
    sim.run_until(AesState::Monitoring, 10).unwrap();
    let next_up = |x: f64| f64::from_bits(x.to_bits() + 1);
    for (field, value, invalid) in [
        ("ego.x_m", MAX_ODOMETRY_POSITION_M, false),
        ("ego.x_m", -next_up(MAX_ODOMETRY_POSITION_M), true),
        ("ego.y_m", next_up(MAX_ODOMETRY_POSITION_M), true),
        ("ego.heading_rad", -MAX_HEADING_RAD, false),
        ("ego.heading_rad", next_up(MAX_HEADING_RAD), true),
        ("ego.heading_rad", 1e300, true),
    ] {
        let out = sim.step_with(|c| match field {
            "ego.x_m" => c.ego.x_m = value,
            "ego.y_m" => c.ego.y_m = value,
            _ => c.ego.heading_rad = value,
        });
        let expected = if invalid {
            InputIssue::Invalid(field)
        } else {
            InputIssue::None
        };
        assert_eq!(out.input_issue, expected, "{field} = {value}");
    }
}

#[test]
fn the_step_says_why_the_aes_cannot_run() {
    // An out-of-range μ (the scenario files used to accept 1.5 < μ ≤ 2): the
    // AES cannot run, and the output names the input every such cycle.
    use aes_core::aes::MAX_FRICTION_COEFFICIENT;
    let mut sim = Sim::new(ControlMode::Combined, vec![Walker::standing_pedestrian()]);
    sim.run_until(AesState::Monitoring, 10).unwrap();
    let out = sim.step();
    assert_eq!(out.unavailable_reason, None);
    for _ in 0..3 {
        let out = sim.step_with(|c| c.mu = MAX_FRICTION_COEFFICIENT + 0.1);
        assert_eq!(out.unavailable_reason, Some("mu"));
        assert_eq!(out.input_issue, InputIssue::Invalid("mu"));
    }
    let out = sim.step_with(|c| c.mu = MAX_FRICTION_COEFFICIENT);
    assert_eq!(out.unavailable_reason, None);
}

#[test]
fn a_path_too_long_for_the_controller_is_never_started() {
    // μ = 0.1 at 30 m/s: the evasive paths last ≈ 15 s, more than the fine
    // resampling holds ((MAX_FINE_SAMPLES − 1) × 0.01 s = 10.23 s). Before
    // the fix such a path was selected, "started" a regulation that
    // commanded nothing, aborted as a malfunction the next cycle and
    // re-triggered after every abort hold.
    use aes_core::aes::{Aes, AesConfig, EgoState, StepInput};
    use aes_core::drivable::DrivableSpace;
    use aes_core::limits::MAX_FINE_SAMPLES;
    use aes_core::target::{Target, TargetSet};
    use aes_core::{Tuning, Vehicle};
    let tuning = Tuning::standard();
    let mut aes = Aes::new(AesConfig::standard(
        Vehicle::passenger_car(),
        tuning.clone(),
    ))
    .unwrap();
    let drivable = DrivableSpace::new(8.0, -8.0, 0.5, 2000.0, 0.0).unwrap();
    let mut ego = EgoState {
        speed_mps: 30.0,
        ..EgoState::default()
    };
    let mut long_paths_planned = false;
    for k in 0..300 {
        let mut targets = TargetSet::new();
        // Overlapping the ego's corridor by 0.15 m: a small offset evades.
        targets
            .push(Target::stationary(95.0 - ego.x_m, 1.25, 0.0, 0.5, 0.5))
            .unwrap();
        let mut input = StepInput::nominal(f64::from(k) * 0.01, ego, &targets, &drivable);
        input.mu = 0.1;
        let out = aes.step(&input);
        long_paths_planned |= aes
            .path_set()
            .paths()
            .iter()
            .any(|p| p.sample_count(tuning.fine_dt_s).unwrap_or(usize::MAX) > MAX_FINE_SAMPLES);
        assert_ne!(
            out.state,
            AesState::InRegulation,
            "cycle {k}: {:?}",
            out.reason
        );
        assert_ne!(out.state, AesState::Aborted, "cycle {k}");
        ego.x_m += 0.3;
    }
    assert!(
        long_paths_planned,
        "the case must plan paths beyond the capacity"
    );
}

/// Relevance before capacity (issue #13): a set filled with more
/// candidates than it holds keeps the most relevant, and the step reports
/// the ones it could not take in `dropped_targets` (never "fine"); a push
/// refused for capacity is reported the same way.
#[test]
fn targets_beyond_capacity_are_reported_and_the_relevant_one_is_kept() {
    use aes_core::limits::MAX_TARGETS;
    use aes_core::relevance::Corridor;
    use aes_core::target::{Target, TargetKind};
    let sidewalk = |i: u32| Target {
        x_m: 10.0 + f64::from(i),
        y_m: -6.0,
        heading_rad: 0.0,
        speed_mps: 0.0,
        length_m: 0.4,
        width_m: 0.6,
        yaw_rate_radps: 0.0,
        accel_mps2: 0.0,
        kind: TargetKind::Pedestrian,
    };
    let mut candidates: Vec<Target> = (0..30).map(sidewalk).collect();
    candidates.push(Target::stationary(35.0, 0.0, 0.0, 4.5, 1.8));
    let mut sim = Sim::new(ControlMode::Combined, vec![]);
    sim.run_until(AesState::Standby, 3).unwrap();
    let config = sim.aes.config().clone();
    let out = sim.step_with(|c| {
        let corridor = Corridor::new(
            &config.vehicle,
            &config.tuning,
            &c.drivable,
            c.heading_to_road_rad,
        );
        let not_kept = c.targets.fill_most_relevant(&corridor, &candidates);
        assert_eq!(not_kept, candidates.len() - MAX_TARGETS);
        assert!(c
            .targets
            .iter()
            .any(|t| t.target().kind == TargetKind::Static));
    });
    assert_eq!(out.dropped_targets, candidates.len() - MAX_TARGETS);
    assert_eq!(out.targets_in_range, MAX_TARGETS);
    // A push beyond the capacity: refused and reported.
    let out = sim.step_with(|c| {
        for i in 0..17 {
            let pushed = c.targets.push(sidewalk(i));
            assert_eq!(pushed.is_ok(), i < 16, "{i}");
        }
    });
    assert_eq!(out.dropped_targets, 1);
}

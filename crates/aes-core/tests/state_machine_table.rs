#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::arithmetic_side_effects
)]
//! The AES state control (paper §IV-F) against a transition table written
//! from the paper's text and the documented decisions of
//! `docs/paper-notes.md`, not from the code:
//!
//! - every state × every single event (one field of a nominal cycle changed),
//! - priority conflicts (two or more events at once),
//! - invariants over every combination of the boolean events, the checks
//!   (not checked, passed, failed) and the trigger decisions (including not
//!   evaluated): 2⁹ × 3³ × 5 per state,
//! - a check that did not run ([`Check::NotChecked`], no trigger decision) is
//!   never read as passed,
//! - the timers and the fatal latch of `StateMachine::step`.

use aes_core::state_machine::{
    update, AesState, Check, Events, StateMachine, StateMachineConfig, StateMachineState,
    TransitionReason,
};
use aes_core::trigger::TriggerDecision;

use AesState::{Aborted, InRegulation, Monitoring, Off, Standby, Warning};
use TransitionReason as R;

/// A quiet cycle in which every check ran and passed and the trigger found
/// no threat: the base of the single-event variations.
fn checked() -> Events {
    Events {
        trigger: Some(TriggerDecision::None),
        feasible_path: Check::Passed,
        active_path: Check::Passed,
        replan: Check::Passed,
        ..Events::nominal()
    }
}

/// The single-event variations of a checked cycle ([`checked`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Ev {
    Nominal,
    Disable,
    Fatal,
    PerceptionFails,
    NoTargets,
    SystemError,
    Malfunction,
    TrigWarning,
    TrigRegulation,
    TrigTooLate,
    NoFeasiblePath,
    ActivePathInvalid,
    ActivePathInvalidNoReplan,
    NoReplan,
    Complete,
    CompleteUnstable,
    InvalidNoReplanUnstable,
    Unstable,
    Override,
    Reset,
    TrigNotEvaluated,
    PathSearchNotRun,
    ActivePathNotChecked,
    ActivePathInvalidReplanNotRun,
}

const ALL_EVENTS: [Ev; 24] = [
    Ev::Nominal,
    Ev::Disable,
    Ev::Fatal,
    Ev::PerceptionFails,
    Ev::NoTargets,
    Ev::SystemError,
    Ev::Malfunction,
    Ev::TrigWarning,
    Ev::TrigRegulation,
    Ev::TrigTooLate,
    Ev::NoFeasiblePath,
    Ev::ActivePathInvalid,
    Ev::ActivePathInvalidNoReplan,
    Ev::NoReplan,
    Ev::Complete,
    Ev::CompleteUnstable,
    Ev::InvalidNoReplanUnstable,
    Ev::Unstable,
    Ev::Override,
    Ev::Reset,
    Ev::TrigNotEvaluated,
    Ev::PathSearchNotRun,
    Ev::ActivePathNotChecked,
    Ev::ActivePathInvalidReplanNotRun,
];

fn events(ev: Ev) -> Events {
    let mut e = checked();
    match ev {
        Ev::Nominal => {}
        Ev::Disable => e.enable = false,
        Ev::Fatal => e.fatal = true,
        Ev::PerceptionFails => e.perception_ok = false,
        Ev::NoTargets => e.targets_available = false,
        Ev::SystemError => e.system_error = true,
        Ev::Malfunction => e.malfunction = true,
        Ev::TrigWarning => e.trigger = Some(TriggerDecision::Warning),
        Ev::TrigRegulation => e.trigger = Some(TriggerDecision::Regulation),
        Ev::TrigTooLate => e.trigger = Some(TriggerDecision::TooLate),
        Ev::NoFeasiblePath => e.feasible_path = Check::Failed,
        Ev::ActivePathInvalid => e.active_path = Check::Failed,
        Ev::ActivePathInvalidNoReplan => {
            e.active_path = Check::Failed;
            e.replan = Check::Failed;
        }
        Ev::NoReplan => e.replan = Check::Failed,
        Ev::Complete => e.manoeuvre_complete = true,
        Ev::CompleteUnstable => {
            e.manoeuvre_complete = true;
            e.vehicle_stable = false;
        }
        Ev::InvalidNoReplanUnstable => {
            e.active_path = Check::Failed;
            e.replan = Check::Failed;
            e.vehicle_stable = false;
        }
        Ev::Unstable => e.vehicle_stable = false,
        Ev::Override => e.driver_override = true,
        Ev::Reset => e.reset = true,
        Ev::TrigNotEvaluated => e.trigger = None,
        Ev::PathSearchNotRun => e.feasible_path = Check::NotChecked,
        Ev::ActivePathNotChecked => e.active_path = Check::NotChecked,
        Ev::ActivePathInvalidReplanNotRun => {
            e.active_path = Check::Failed;
            e.replan = Check::NotChecked;
        }
    }
    e
}

/// The expected next state and reason, written from the paper:
/// - Off: "when initialised, the AES system will go into AES standby".
/// - Standby: "when target information is made available ... AES monitoring".
/// - Monitoring/Warning: "all targets out of range or the perception function
///   fails → standby"; warning when eq. Warningtrigger holds "and there exist
///   no system errors"; "if the TTC increases ... back to monitoring";
///   eq. TimeToEvade → in regulation.
/// - InRegulation: "if the current path becomes infeasible, a new path can be
///   selected by the replanning function"; "fully completed → monitoring";
///   "replanning cannot provide a feasible path or a system malfunction
///   prevents successful completion → aborted".
/// - Aborted: "depending on the reason ... standby or turned off".
///
/// plus the documented decisions (switch-off and fatal everywhere, driver
/// override aborts a manoeuvre, perception loss during a manoeuvre continues
/// on the verified path, TooLate with a verified path regulates, a complete
/// manoeuvre or an infeasible path without a replan with a car that is not
/// stable stays in the stabilisation phase), and the handling of checks that
/// did not run: no trigger decision is no warning and no regulation (a
/// system error), an unchecked active path aborts as a malfunction, a replan
/// that did not run is no replan.
fn expected(state: AesState, ev: Ev) -> (AesState, TransitionReason) {
    match (state, ev) {
        // Switch-off and fatal faults come first everywhere.
        (_, Ev::Disable) => (Off, R::SwitchedOff),
        (InRegulation, Ev::Fatal) => (Aborted, R::FatalFault),
        (_, Ev::Fatal) => (Off, R::FatalFault),

        (Off, _) => (Standby, R::Initialised),

        (Standby, Ev::PerceptionFails) => (Standby, R::PerceptionFailure),
        (Standby, Ev::NoTargets) => (Standby, R::NoTargets),
        (Standby, _) => (Monitoring, R::TargetsAvailable),

        (Monitoring | Warning, Ev::PerceptionFails) => (Standby, R::PerceptionFailure),
        (Monitoring | Warning, Ev::NoTargets) => (Standby, R::TargetsOutOfRange),
        (Monitoring | Warning, Ev::SystemError | Ev::Malfunction) => (Monitoring, R::SystemError),
        (Monitoring | Warning, Ev::TrigWarning) => (Warning, R::WarningTriggered),
        (Monitoring | Warning, Ev::TrigRegulation) => (InRegulation, R::RegulationTriggered),
        (Monitoring | Warning, Ev::TrigTooLate) => (InRegulation, R::LateRegulationTriggered),
        (Monitoring | Warning, Ev::TrigNotEvaluated) => (Monitoring, R::SystemError),
        (Monitoring, _) => (Monitoring, R::NoThreat),
        (Warning, _) => (Monitoring, R::TtcRecovered),

        (InRegulation, Ev::Malfunction) => (Aborted, R::Malfunction),
        (InRegulation, Ev::Override) => (Aborted, R::DriverOverride),
        (InRegulation, Ev::Complete) => (Monitoring, R::ManoeuvreComplete),
        // The end of the manoeuvre (issue 12): a car that is not stable is
        // not handed back; the stabilisation phase holds it.
        (InRegulation, Ev::CompleteUnstable) => (InRegulation, R::Stabilising),
        // An infeasible path without a replan does not hand back a yawing
        // car either.
        (InRegulation, Ev::InvalidNoReplanUnstable) => (InRegulation, R::Stabilising),
        (InRegulation, Ev::PerceptionFails) => (InRegulation, R::PerceptionLostContinuing),
        (InRegulation, Ev::ActivePathInvalid) => (InRegulation, R::Replanned),
        (InRegulation, Ev::ActivePathInvalidNoReplan) => (Aborted, R::NoFeasibleReplan),
        (InRegulation, Ev::ActivePathNotChecked) => (Aborted, R::Malfunction),
        (InRegulation, Ev::ActivePathInvalidReplanNotRun) => (Aborted, R::NoFeasibleReplan),
        (InRegulation, _) => (InRegulation, R::Regulating),

        (Aborted, _) => (Standby, R::Reinitialised),
    }
}

#[test]
fn every_state_times_every_single_event() {
    for state in AesState::ALL {
        for ev in ALL_EVENTS {
            let t = update(state, &events(ev));
            let (want_state, want_reason) = expected(state, ev);
            assert_eq!(
                (t.state, t.reason),
                (want_state, want_reason),
                "{state:?} + {ev:?}"
            );
            // Output flags follow from the transition.
            assert_eq!(
                t.start_manoeuvre,
                state != InRegulation && t.state == InRegulation,
                "start {state:?} + {ev:?}"
            );
            assert_eq!(
                t.stop_manoeuvre,
                state == InRegulation && t.state != InRegulation,
                "stop {state:?} + {ev:?}"
            );
            assert_eq!(
                t.replan,
                t.reason == R::Replanned,
                "replan {state:?} + {ev:?}"
            );
        }
    }
}

#[test]
fn priority_conflicts() {
    let e = |f: &dyn Fn(&mut Events)| {
        let mut e = checked();
        f(&mut e);
        e
    };
    let cases: [(AesState, Events, AesState, TransitionReason); 35] = [
        // Switch-off beats fatal; fatal beats everything else.
        (
            Monitoring,
            e(&|e| {
                e.enable = false;
                e.fatal = true;
            }),
            Off,
            R::SwitchedOff,
        ),
        (
            InRegulation,
            e(&|e| {
                e.enable = false;
                e.fatal = true;
            }),
            Off,
            R::SwitchedOff,
        ),
        (
            InRegulation,
            e(&|e| {
                e.fatal = true;
                e.malfunction = true;
            }),
            Aborted,
            R::FatalFault,
        ),
        (
            Monitoring,
            e(&|e| {
                e.fatal = true;
                e.trigger = Some(TriggerDecision::Regulation);
            }),
            Off,
            R::FatalFault,
        ),
        (
            Aborted,
            e(&|e| {
                e.fatal = true;
                e.reset = true;
            }),
            Off,
            R::FatalFault,
        ),
        // Malfunction and trigger at once: no manoeuvre starts.
        (
            Monitoring,
            e(&|e| {
                e.malfunction = true;
                e.trigger = Some(TriggerDecision::Regulation);
            }),
            Monitoring,
            R::SystemError,
        ),
        (
            Warning,
            e(&|e| {
                e.system_error = true;
                e.trigger = Some(TriggerDecision::Warning);
            }),
            Monitoring,
            R::SystemError,
        ),
        (
            Warning,
            e(&|e| {
                e.system_error = true;
                e.trigger = Some(TriggerDecision::TooLate);
            }),
            Monitoring,
            R::SystemError,
        ),
        // Perception and range beat the trigger.
        (
            Warning,
            e(&|e| {
                e.perception_ok = false;
                e.trigger = Some(TriggerDecision::Regulation);
            }),
            Standby,
            R::PerceptionFailure,
        ),
        (
            Monitoring,
            e(&|e| {
                e.targets_available = false;
                e.trigger = Some(TriggerDecision::Regulation);
            }),
            Standby,
            R::TargetsOutOfRange,
        ),
        (
            Monitoring,
            e(&|e| {
                e.perception_ok = false;
                e.system_error = true;
            }),
            Standby,
            R::PerceptionFailure,
        ),
        // No feasible path: warn, do not steer.
        (
            Monitoring,
            e(&|e| {
                e.feasible_path = Check::Failed;
                e.trigger = Some(TriggerDecision::Regulation);
            }),
            Warning,
            R::NoFeasiblePath,
        ),
        (
            Warning,
            e(&|e| {
                e.feasible_path = Check::Failed;
                e.trigger = Some(TriggerDecision::TooLate);
            }),
            Warning,
            R::TooLate,
        ),
        // The driver acting inhibits regulation but not the warning.
        (
            Monitoring,
            e(&|e| {
                e.driver_override = true;
                e.trigger = Some(TriggerDecision::Regulation);
            }),
            Warning,
            R::DriverOverride,
        ),
        (
            Warning,
            e(&|e| {
                e.driver_override = true;
                e.trigger = Some(TriggerDecision::TooLate);
            }),
            Warning,
            R::DriverOverride,
        ),
        (
            Monitoring,
            e(&|e| {
                e.driver_override = true;
                e.trigger = Some(TriggerDecision::Warning);
            }),
            Warning,
            R::WarningTriggered,
        ),
        (
            Warning,
            e(&|e| {
                e.driver_override = true;
                e.feasible_path = Check::Failed;
                e.trigger = Some(TriggerDecision::TooLate);
            }),
            Warning,
            R::TooLate,
        ),
        // In regulation: malfunction > override > complete > perception > path.
        (
            InRegulation,
            e(&|e| {
                e.malfunction = true;
                e.driver_override = true;
            }),
            Aborted,
            R::Malfunction,
        ),
        (
            InRegulation,
            e(&|e| {
                e.malfunction = true;
                e.manoeuvre_complete = true;
            }),
            Aborted,
            R::Malfunction,
        ),
        (
            InRegulation,
            e(&|e| {
                e.driver_override = true;
                e.manoeuvre_complete = true;
            }),
            Aborted,
            R::DriverOverride,
        ),
        (
            InRegulation,
            e(&|e| {
                e.manoeuvre_complete = true;
                e.active_path = Check::Failed;
                e.replan = Check::Failed;
            }),
            Monitoring,
            R::ManoeuvreComplete,
        ),
        (
            InRegulation,
            e(&|e| {
                e.perception_ok = false;
                e.manoeuvre_complete = true;
            }),
            Monitoring,
            R::ManoeuvreComplete,
        ),
        (
            InRegulation,
            e(&|e| {
                e.perception_ok = false;
                e.active_path = Check::Failed;
                e.replan = Check::Failed;
            }),
            InRegulation,
            R::PerceptionLostContinuing,
        ),
        (
            InRegulation,
            e(&|e| {
                e.system_error = true;
                e.active_path = Check::Failed;
            }),
            InRegulation,
            R::Replanned,
        ),
        (
            InRegulation,
            e(&|e| {
                e.targets_available = false;
                e.feasible_path = Check::Failed;
                e.trigger = Some(TriggerDecision::None);
            }),
            InRegulation,
            R::Regulating,
        ),
        // Standby ignores the trigger: no paths are planned there.
        (
            Standby,
            e(&|e| {
                e.trigger = Some(TriggerDecision::Regulation);
            }),
            Monitoring,
            R::TargetsAvailable,
        ),
        (
            Off,
            e(&|e| {
                e.enable = false;
                e.fatal = true;
            }),
            Off,
            R::SwitchedOff,
        ),
        // Checks that did not run are never read as passed.
        (
            Monitoring,
            e(&|e| {
                e.feasible_path = Check::NotChecked;
                e.trigger = Some(TriggerDecision::Regulation);
            }),
            Warning,
            R::NoFeasiblePath,
        ),
        (
            Warning,
            e(&|e| {
                e.feasible_path = Check::NotChecked;
                e.trigger = Some(TriggerDecision::TooLate);
            }),
            Warning,
            R::TooLate,
        ),
        (Monitoring, Events::nominal(), Monitoring, R::SystemError),
        (Warning, Events::nominal(), Monitoring, R::SystemError),
        (Standby, Events::nominal(), Monitoring, R::TargetsAvailable),
        (
            InRegulation,
            e(&|e| {
                e.perception_ok = false;
                e.active_path = Check::NotChecked;
            }),
            InRegulation,
            R::PerceptionLostContinuing,
        ),
        (
            InRegulation,
            e(&|e| {
                e.manoeuvre_complete = true;
                e.active_path = Check::NotChecked;
            }),
            Monitoring,
            R::ManoeuvreComplete,
        ),
        (
            InRegulation,
            e(&|e| {
                e.trigger = None;
                e.feasible_path = Check::NotChecked;
            }),
            InRegulation,
            R::Regulating,
        ),
    ];
    for (i, (state, ev, want_state, want_reason)) in cases.iter().enumerate() {
        let t = update(*state, ev);
        assert_eq!(
            (t.state, t.reason),
            (*want_state, *want_reason),
            "case {i}: {state:?} {ev:?}"
        );
    }
}

/// Every combination of the 10 boolean events, the 3 outcomes of each of the
/// 3 checks and the 5 trigger decisions (including not evaluated), from
/// every state: the invariants the paper's diagram implies.
#[test]
fn invariants_over_all_event_combinations() {
    const TRIGGERS: [Option<TriggerDecision>; 5] = [
        None,
        Some(TriggerDecision::None),
        Some(TriggerDecision::Warning),
        Some(TriggerDecision::Regulation),
        Some(TriggerDecision::TooLate),
    ];
    const CHECKS: [Check; 3] = [Check::NotChecked, Check::Passed, Check::Failed];
    let mut combinations = Vec::new();
    for bits in 0_u32..(1 << 10) {
        for trigger in TRIGGERS {
            for feasible_path in CHECKS {
                for active_path in CHECKS {
                    for replan in CHECKS {
                        let b = |k: u32| bits & (1 << k) != 0;
                        combinations.push(Events {
                            enable: b(0),
                            reset: b(1),
                            fatal: b(2),
                            system_error: b(3),
                            malfunction: b(4),
                            perception_ok: b(5),
                            targets_available: b(6),
                            trigger,
                            feasible_path,
                            active_path,
                            replan,
                            manoeuvre_complete: b(7),
                            driver_override: b(8),
                            vehicle_stable: b(9),
                        });
                    }
                }
            }
        }
    }
    let mut entries_into_regulation = 0_u32;
    for state in AesState::ALL {
        {
            for &e in &combinations {
                let t = update(state, &e);
                let ctx = || format!("{state:?} {e:?} -> {t:?}");
                // Deterministic.
                assert_eq!(t, update(state, &e));
                // Switched off means off.
                if !e.enable {
                    assert_eq!(t.state, Off, "{}", ctx());
                }
                // A fatal fault never leaves the system running.
                if e.fatal {
                    assert!(matches!(t.state, Off | Aborted), "{}", ctx());
                }
                // Regulation is entered only from Monitoring/Warning, with the
                // trigger, a verified path and nothing that forbids it.
                if t.state == InRegulation && state != InRegulation {
                    entries_into_regulation += 1;
                    assert!(matches!(state, Monitoring | Warning), "{}", ctx());
                    assert!(
                        matches!(
                            e.trigger,
                            Some(TriggerDecision::Regulation | TriggerDecision::TooLate)
                        ),
                        "{}",
                        ctx()
                    );
                    assert!(e.feasible_path.passed() && e.perception_ok && e.targets_available);
                    assert!(!e.system_error && !e.malfunction && !e.driver_override);
                    assert!(!e.fatal && e.enable);
                }
                assert_eq!(
                    t.start_manoeuvre,
                    t.state == InRegulation && state != InRegulation,
                    "{}",
                    ctx()
                );
                // A warning needs eq. Warningtrigger and no system error.
                if t.state == Warning {
                    assert!(
                        e.trigger
                            .is_some_and(TriggerDecision::warning_inequality_holds),
                        "{}",
                        ctx()
                    );
                    assert!(!e.system_error && !e.malfunction, "{}", ctx());
                    assert!(matches!(state, Monitoring | Warning), "{}", ctx());
                }
                // Only a running manoeuvre can be aborted.
                if t.state == Aborted {
                    assert_eq!(state, InRegulation, "{}", ctx());
                }
                // Leaving regulation for Monitoring only on completion, with
                // a stable car.
                if state == InRegulation && t.state == Monitoring {
                    assert!(e.manoeuvre_complete && e.vehicle_stable, "{}", ctx());
                }
                // The stabilisation phase: a complete manoeuvre with a car
                // that is not stable is never handed back, unless switched
                // off, a fault or the driver ends it (then Off / Aborted).
                let path_ended = e.manoeuvre_complete
                    || (e.perception_ok && e.active_path == Check::Failed && !e.replan.passed());
                if state == InRegulation && path_ended && !e.vehicle_stable {
                    let ended = !e.enable || e.fatal || e.malfunction || e.driver_override;
                    if ended {
                        assert!(matches!(t.state, Off | Aborted), "{}", ctx());
                    } else {
                        assert_eq!(
                            (t.state, t.reason),
                            (InRegulation, R::Stabilising),
                            "{}",
                            ctx()
                        );
                        assert!(!t.stop_manoeuvre && !t.replan && !t.notify_driver);
                    }
                }
                if t.reason == R::Stabilising {
                    assert!(state == InRegulation && path_ended && !e.vehicle_stable);
                }
                // Aborted for a missing replan only with a stable car.
                if t.reason == R::NoFeasibleReplan {
                    assert!(e.vehicle_stable, "{}", ctx());
                }
                // Standby and Off move at most one step up.
                if state == Off {
                    assert!(matches!(t.state, Off | Standby), "{}", ctx());
                }
                if state == Standby {
                    assert!(matches!(t.state, Off | Standby | Monitoring), "{}", ctx());
                }
                // Replanning only in regulation, only for an invalid path with a
                // feasible replacement.
                if t.replan {
                    assert!(state == InRegulation && t.state == InRegulation);
                    assert!(e.active_path.failed() && e.replan.passed() && e.perception_ok);
                }
                // A manoeuvre continues on a checked path only (or, bounded
                // by `step`, without perception).
                if state == InRegulation && t.reason == R::Regulating {
                    assert!(e.active_path.passed() && e.perception_ok, "{}", ctx());
                }
                assert_eq!(
                    t.stop_manoeuvre,
                    state == InRegulation && t.state != InRegulation
                );
                // "back to monitoring without notification".
                if state == Warning && t.reason == R::TtcRecovered {
                    assert!(!t.notify_driver, "{}", ctx());
                }
                if matches!(t.state, Warning | InRegulation | Aborted) && t.state != state {
                    assert!(t.notify_driver, "{}", ctx());
                }
                // `reset` is for the fatal latch of `step` only.
                let mut e2 = e;
                e2.reset = !e.reset;
                assert_eq!(update(state, &e2), t, "{}", ctx());
            }
        }
    }
    assert!(entries_into_regulation > 0);
}

fn machine(dt: f64, hold: f64, perception: f64) -> StateMachine {
    StateMachine::new(&StateMachineConfig {
        cycle_dt_s: dt,
        abort_hold_s: hold,
        perception_loss_tolerance_s: perception,
    })
    .unwrap()
}

/// Drives `sm` to InRegulation through Standby, Monitoring and Warning.
fn into_regulation(sm: &StateMachine, st: &mut StateMachineState) {
    let mut e = checked();
    assert_eq!(sm.step(st, &e).state, Standby);
    assert_eq!(sm.step(st, &e).state, Monitoring);
    e.trigger = Some(TriggerDecision::Warning);
    assert_eq!(sm.step(st, &e).state, Warning);
    e.trigger = Some(TriggerDecision::Regulation);
    let t = sm.step(st, &e);
    assert_eq!(t.state, InRegulation);
    assert!(t.start_manoeuvre);
}

#[test]
fn full_scenario_with_replan_and_completion() {
    let sm = machine(0.05, 1.0, 0.3);
    let mut st = StateMachineState::new();
    into_regulation(&sm, &mut st);
    let mut e = checked();
    // TTC rises once the manoeuvre runs (the object leaves the ego's path):
    // the manoeuvre continues.
    e.trigger = Some(TriggerDecision::None);
    assert_eq!(sm.step(&mut st, &e).reason, R::Regulating);
    e.active_path = Check::Failed;
    let t = sm.step(&mut st, &e);
    assert_eq!(
        (t.state, t.reason, t.replan),
        (InRegulation, R::Replanned, true)
    );
    e.active_path = Check::Passed;
    e.manoeuvre_complete = true;
    let t = sm.step(&mut st, &e);
    assert_eq!((t.state, t.stop_manoeuvre), (Monitoring, true));
    e.manoeuvre_complete = false;
    e.targets_available = false;
    assert_eq!(sm.step(&mut st, &e).state, Standby);
}

#[test]
fn warning_falls_back_without_notification() {
    let sm = machine(0.1, 1.0, 0.3);
    let mut st = StateMachineState::new();
    let mut e = checked();
    sm.step(&mut st, &e);
    sm.step(&mut st, &e);
    e.trigger = Some(TriggerDecision::Warning);
    let t = sm.step(&mut st, &e);
    assert!(t.notify_driver && t.state == Warning);
    e.trigger = Some(TriggerDecision::None);
    let t = sm.step(&mut st, &e);
    assert_eq!(
        (t.state, t.reason, t.notify_driver),
        (Monitoring, R::TtcRecovered, false)
    );
}

#[test]
fn abort_hold_counts_whole_cycles() {
    for (dt, hold, shown) in [
        (0.1, 0.3, 3),
        (0.1, 0.0, 1),
        (0.05, 1.0, 20),
        (0.1, 0.04, 1),
    ] {
        let sm = machine(dt, hold, 0.3);
        let mut st = StateMachineState::new();
        into_regulation(&sm, &mut st);
        let mut e = checked();
        e.driver_override = true;
        let t = sm.step(&mut st, &e);
        assert_eq!((t.state, t.reason), (Aborted, R::DriverOverride));
        assert!(t.stop_manoeuvre && t.notify_driver);
        // The driver keeps steering; Aborted is shown for `shown` cycles in all.
        let mut count = 1;
        loop {
            let t = sm.step(&mut st, &e);
            if t.state != Aborted {
                assert_eq!((t.state, t.reason), (Standby, R::Reinitialised));
                break;
            }
            assert_eq!(t.reason, R::AbortHold);
            count += 1;
            assert!(count < 1000);
        }
        assert_eq!(count, shown, "dt {dt} hold {hold}");
    }
}

#[test]
fn abort_hold_does_not_delay_switch_off_or_fatal() {
    let sm = machine(0.1, 5.0, 0.3);
    let mut st = StateMachineState::new();
    into_regulation(&sm, &mut st);
    let mut e = checked();
    e.active_path = Check::Failed;
    e.replan = Check::Failed;
    assert_eq!(sm.step(&mut st, &e).reason, R::NoFeasibleReplan);
    let mut e = checked();
    e.enable = false;
    assert_eq!(sm.step(&mut st, &e).state, Off);
    // Fatal in Aborted goes Off at once, too.
    let mut st = StateMachineState::new();
    into_regulation(&sm, &mut st);
    let mut e = checked();
    e.malfunction = true;
    assert_eq!(sm.step(&mut st, &e).reason, R::Malfunction);
    let mut e = checked();
    e.fatal = true;
    let t = sm.step(&mut st, &e);
    assert_eq!((t.state, t.reason), (Off, R::FatalFault));
}

#[test]
fn fatal_abort_ends_in_off_and_needs_a_reset() {
    let sm = machine(0.1, 0.5, 0.3);
    let mut st = StateMachineState::new();
    into_regulation(&sm, &mut st);
    let mut e = checked();
    e.fatal = true;
    let t = sm.step(&mut st, &e);
    assert_eq!((t.state, t.reason), (Aborted, R::FatalFault));
    // The fault clears at once; the latch still sends Aborted to Off...
    let e = checked();
    let t = sm.step(&mut st, &e);
    assert_eq!(
        (t.state, t.reason, t.notify_driver),
        (Off, R::FatalFault, true)
    );
    // ...and Off is not left while the latch holds, however long we wait.
    for _ in 0..50 {
        assert_eq!(sm.step(&mut st, &e).state, Off);
    }
    assert!(st.fatal_latched);
    // A reset while the fault is still present does not clear it.
    let mut r = checked();
    r.reset = true;
    r.fatal = true;
    assert_eq!(sm.step(&mut st, &r).state, Off);
    // A reset in Off without the fault re-initialises.
    r.fatal = false;
    let t = sm.step(&mut st, &r);
    assert_eq!((t.state, t.reason), (Standby, R::Initialised));
    assert!(!st.fatal_latched);
}

#[test]
fn reset_outside_off_does_not_clear_the_latch() {
    let sm = machine(0.1, 0.5, 0.3);
    let mut st = StateMachineState::new();
    into_regulation(&sm, &mut st);
    let mut e = checked();
    e.fatal = true;
    sm.step(&mut st, &e);
    assert_eq!(st.state, Aborted);
    let mut r = checked();
    r.reset = true;
    // In Aborted a reset does not help: the latched fault sends it Off.
    assert_eq!(sm.step(&mut st, &r).state, Off);
}

#[test]
fn perception_loss_is_bridged_for_a_bounded_time() {
    // 0.3 s at 0.1 s: three cycles without perception continue, the fourth aborts.
    let sm = machine(0.1, 1.0, 0.3);
    assert_eq!(sm.perception_loss_ticks(), 3);
    let mut st = StateMachineState::new();
    into_regulation(&sm, &mut st);
    let mut lost = checked();
    lost.perception_ok = false;
    for _ in 0..3 {
        let t = sm.step(&mut st, &lost);
        assert_eq!(
            (t.state, t.reason),
            (InRegulation, R::PerceptionLostContinuing)
        );
        assert!(!t.replan && !t.stop_manoeuvre);
    }
    let t = sm.step(&mut st, &lost);
    assert_eq!((t.state, t.reason), (Aborted, R::PerceptionFailure));
    assert!(t.stop_manoeuvre);

    // Recovery resets the count: 3 lost, 1 good, 3 lost never aborts.
    let mut st = StateMachineState::new();
    into_regulation(&sm, &mut st);
    for round in 0..3 {
        for _ in 0..3 {
            assert_eq!(sm.step(&mut st, &lost).state, InRegulation, "round {round}");
        }
        assert_eq!(sm.step(&mut st, &checked()).reason, R::Regulating);
    }

    // Zero tolerance: the first lost cycle aborts.
    let sm0 = machine(0.1, 1.0, 0.0);
    let mut st = StateMachineState::new();
    into_regulation(&sm0, &mut st);
    assert_eq!(sm0.step(&mut st, &lost).state, Aborted);
}

#[test]
fn too_late_regulates_only_with_a_verified_path() {
    let sm = machine(0.1, 1.0, 0.3);
    let mut st = StateMachineState::new();
    let mut e = checked();
    sm.step(&mut st, &e);
    sm.step(&mut st, &e);
    // A VRU steps out: TTC falls straight below TTE, no path is feasible.
    e.trigger = Some(TriggerDecision::TooLate);
    e.feasible_path = Check::Failed;
    let t = sm.step(&mut st, &e);
    assert_eq!(
        (t.state, t.reason, t.start_manoeuvre),
        (Warning, R::TooLate, false)
    );
    // Next cycle a path is verified collision free: drive it.
    e.feasible_path = Check::Passed;
    let t = sm.step(&mut st, &e);
    assert_eq!(
        (t.state, t.reason),
        (InRegulation, R::LateRegulationTriggered)
    );
    assert!(t.start_manoeuvre);
}

#[test]
fn step_is_update_when_no_timer_or_latch_applies() {
    // With a zero abort hold, and leaving out the two events `step` treats
    // differently (fatal: latched; perception loss: bounded), step and update
    // agree on every single event.
    let sm = machine(0.1, 0.0, 0.0);
    for state in AesState::ALL {
        for ev in ALL_EVENTS {
            if matches!(ev, Ev::Fatal | Ev::PerceptionFails) {
                continue;
            }
            let mut st = StateMachineState {
                state,
                aborted_ticks: usize::from(state == Aborted),
                ..StateMachineState::new()
            };
            let e = events(ev);
            assert_eq!(sm.step(&mut st, &e), update(state, &e), "{state:?} {ev:?}");
            assert_eq!(st.state, update(state, &e).state);
        }
    }
}

#[test]
fn config_errors_name_the_field() {
    let bad = |c: StateMachineConfig| StateMachine::new(&c).unwrap_err().field();
    let ok = StateMachineConfig::standard(0.05);
    StateMachine::new(&ok).unwrap();
    assert_eq!(
        bad(StateMachineConfig {
            cycle_dt_s: 0.0,
            ..ok
        }),
        "cycle_dt_s"
    );
    assert_eq!(
        bad(StateMachineConfig {
            abort_hold_s: f64::NAN,
            ..ok
        }),
        "abort_hold_s"
    );
    assert_eq!(
        bad(StateMachineConfig {
            perception_loss_tolerance_s: -0.1,
            ..ok
        }),
        "perception_loss_tolerance_s"
    );
    // 60 s at 1 ms is 60000 ticks (allowed); the tick cap is checked too.
    StateMachine::new(&StateMachineConfig {
        cycle_dt_s: 1e-3,
        abort_hold_s: 60.0,
        perception_loss_tolerance_s: 0.3,
    })
    .unwrap();
}

//! State control of the AES function (paper §IV-F, Fig. "AES state diagram").
//!
//! Two layers, openpilot style:
//!
//! - [`update`]: the pure transition table, `(state, events) → transition`,
//!   no memory besides the state passed in;
//! - [`StateMachine::step`]: [`update`] plus the three things that need
//!   memory, kept in an explicit [`StateMachineState`]: a hold time in
//!   [`AesState::Aborted`] before re-initialising, a bound on how long a
//!   manoeuvre may continue on its last verified path while perception is
//!   lost, and a latch on fatal faults (cleared only by [`Events::reset`]).
//!   Times are converted from seconds to cycle ticks once, in
//!   [`StateMachine::new`].
//!
//! # States
//! Off → Standby (initialised) → Monitoring (targets in range, paths are
//! planned) → Warning (eq. Warningtrigger) → InRegulation (eq. TimeToEvade,
//! the manoeuvre runs) → Monitoring (complete) or Aborted → Standby / Off.
//!
//! # Priorities (the order [`update`] evaluates them; the first that applies wins)
//! 1. `!enable` → [`AesState::Off`] from every state (the driver or the
//!    vehicle switched the function off; ends any intervention at once).
//! 2. `fatal` → [`AesState::Aborted`] from InRegulation, otherwise
//!    [`AesState::Off`] (a fault that rules out any further operation; there
//!    is nothing to abort outside a manoeuvre).
//! 3. In InRegulation: `malfunction` → Aborted (a fault prevents completion).
//! 4. In InRegulation: `driver_override` → Aborted (the driver takes over).
//! 5. In InRegulation: `manoeuvre_complete` → Monitoring if
//!    `vehicle_stable`, else stay in the **stabilisation phase**
//!    ([`TransitionReason::Stabilising`]: the path is driven to its end, the
//!    car is not yet stable enough to hand back; motion control holds it
//!    along the road and brakes, [`crate::control::stabilisation`]). The
//!    AES never hands a yawing or sliding car back to the driver; the
//!    driver's override and the faults of 1–4 still end it.
//! 6. In InRegulation: `!perception_ok` → stay, continue open loop on the
//!    last verified path, no replanning (bounded in time by
//!    [`StateMachine::step`]; [`update`] alone never ends it).
//! 7. In InRegulation, the check of the active path ([`Check`]):
//!    - `Failed` → replan (stay, `replan`) if the replan `Passed`, else
//!      Aborted if `vehicle_stable` (a replan that `Failed` or was
//!      `NotChecked` is no path), else the stabilisation phase of 5 (the car
//!      is not handed back yawing; once it is stable and still no path is
//!      feasible, Aborted),
//!    - `NotChecked` → Aborted as a malfunction: with perception working
//!      and the manoeuvre not complete the path must be checked every cycle;
//!      a cycle that did not check it cannot vouch for it,
//!    - `Passed` → stay.
//! 8. Outside InRegulation: `!perception_ok` or `!targets_available` →
//!    Standby (from Monitoring and Warning; Standby stays).
//! 9. Outside InRegulation: `system_error` or `malfunction` → no warning and
//!    no regulation (Warning falls back to Monitoring).
//! 10. Monitoring / Warning: the trigger decision,
//!     - not evaluated (`trigger` is `None`) → Monitoring as a system error:
//!       no warning and no regulation without a trigger decision,
//!     - `Regulation` with a feasible path (`feasible_path` `Passed`; a
//!       path search that `Failed` or was `NotChecked` is no path) →
//!       InRegulation,
//!     - `TooLate` with a feasible (verified collision-free) path →
//!       InRegulation; without → Warning, reported as too late,
//!     - `Regulation` without a feasible path → Warning,
//!     - `driver_override` inhibits the two regulation cases (→ Warning): the
//!       AES never takes the wheel from a driver who is acting,
//!     - `Warning` → Warning; `None` → Monitoring (from Warning without
//!       notification: "TTC recovered").
//!
//! Events that a state does not list are ignored in that state (e.g. the
//! trigger in Standby, where no paths are planned, or `targets_available`
//! during a manoeuvre, whose path stays verified until the path check says
//! otherwise).
//!
//! # One file
//! About 710 lines without the tests, just over the 700 of issue #11, on
//! purpose: this is one block of the architecture (the paper's state
//! diagram). The states, the events, the transition table, its timing and
//! the memory that bounds it belong together, and the priorities above
//! specify the table. Split up, [`update`] would be read apart from the
//! types it matches on.

use serde::{Deserialize, Serialize};

use crate::error::{check_range, AesError};
use crate::math::steps_in;
use crate::trigger::TriggerDecision;

/// Most ticks any timer of the state machine counts (bounds the conversion
/// from seconds; a configuration that needs more is refused).
pub const MAX_TIMER_TICKS: usize = 100_000;

/// State of the AES function (paper Fig. "AES state diagram").
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum AesState {
    /// Switched off (not initialised, switched off, or after a fatal fault).
    #[default]
    Off,
    /// Initialised, no target in range or perception unavailable; no planning.
    Standby,
    /// Targets in range: evasive paths are planned and the trigger evaluated.
    Monitoring,
    /// Eq. Warningtrigger holds: the driver is warned of an evasive manoeuvre.
    Warning,
    /// The evasive manoeuvre is being driven (motion control active).
    InRegulation,
    /// The manoeuvre was ended before completion; re-initialises to Standby,
    /// or goes Off for a fatal reason.
    Aborted,
}

impl AesState {
    /// All states, in declaration order (for exhaustive tests and tables).
    pub const ALL: [Self; 6] = [
        Self::Off,
        Self::Standby,
        Self::Monitoring,
        Self::Warning,
        Self::InRegulation,
        Self::Aborted,
    ];

    /// `true` in [`AesState::InRegulation`]: the motion controller drives.
    #[must_use]
    pub const fn is_intervening(self) -> bool {
        matches!(self, Self::InRegulation)
    }

    /// `true` in the states in which evasive paths are planned and checked
    /// (Monitoring, Warning, InRegulation).
    #[must_use]
    pub const fn plans_paths(self) -> bool {
        matches!(self, Self::Monitoring | Self::Warning | Self::InRegulation)
    }
}

/// The outcome of a check that may not have run this cycle. A check that did
/// not run is never read as passed: the state machine handles
/// [`Check::NotChecked`] explicitly (module docs, priorities 7 and 10).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum Check {
    /// The check did not run this cycle (its inputs were missing or the
    /// state does not run it).
    #[default]
    NotChecked,
    /// The check ran and passed.
    Passed,
    /// The check ran and failed.
    Failed,
}

impl Check {
    /// `Passed` for `true`, `Failed` for `false`: the outcome of a check that
    /// ran.
    #[must_use]
    pub const fn from_outcome(passed: bool) -> Self {
        if passed {
            Self::Passed
        } else {
            Self::Failed
        }
    }

    /// The check ran and passed.
    #[must_use]
    pub const fn passed(self) -> bool {
        matches!(self, Self::Passed)
    }

    /// The check ran and failed.
    #[must_use]
    pub const fn failed(self) -> bool {
        matches!(self, Self::Failed)
    }
}

/// Everything the state control looks at in one cycle. Each field is a
/// plain fact computed by another block; none is latched here (see
/// [`StateMachine::step`] for the latches). The checks of the pipeline's
/// phases are [`Check`]s and the trigger an `Option`: a check that did not
/// run says so.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Events {
    /// The AES function is switched on (HMI / vehicle configuration).
    pub enable: bool,
    /// Re-initialisation request (e.g. ignition cycle, service reset): clears
    /// a latched fatal fault in [`StateMachine::step`], in state Off only.
    /// [`update`] ignores it.
    pub reset: bool,
    /// A fault that requires switching off (e.g. actuator or ego-state sensor
    /// failure); latched by [`StateMachine::step`] until `reset`.
    pub fatal: bool,
    /// A system error that prevents *starting* an evasive manoeuvre (the paper:
    /// a warning is issued only "if there exist no system errors preventing
    /// execution of an evasive manoeuvre"). Ignored once the manoeuvre runs;
    /// raise `malfunction` if the error also prevents completing it.
    pub system_error: bool,
    /// A malfunction that prevents successful completion of the manoeuvre
    /// (paper: → Aborted). Outside a manoeuvre it acts as `system_error`.
    pub malfunction: bool,
    /// The perception function works (targets and drivable space are valid).
    pub perception_ok: bool,
    /// At least one target is within `tuning.max_target_range_m`.
    pub targets_available: bool,
    /// The evasive trigger of this cycle ([`crate::trigger::trigger_decision`]
    /// with the TTE of the selected path); `None` when it was not evaluated
    /// (no planning this cycle).
    pub trigger: Option<TriggerDecision>,
    /// The path search of this cycle: `Passed` when a path was selected
    /// (drivable and collision free), `Failed` when none was feasible.
    pub feasible_path: Check,
    /// In regulation: the path being driven still passes (`Passed`) or fails
    /// the drivable-space and collision checks.
    pub active_path: Check,
    /// In regulation: replanning from the current state found (`Passed`) or
    /// did not find a feasible path.
    pub replan: Check,
    /// In regulation: the manoeuvre is complete (end of the path, t9 reached).
    pub manoeuvre_complete: bool,
    /// The car may be handed back: yaw-rate error, side slip and heading
    /// error to the road within the bounds of
    /// [`crate::control::stabilisation::is_stable`]. Looked at only in
    /// regulation, once the manoeuvre is complete or its path infeasible
    /// without a feasible replan.
    pub vehicle_stable: bool,
    /// The driver acts (steering torque, brake or accelerator beyond the
    /// override thresholds of the vehicle integration).
    pub driver_override: bool,
}

impl Events {
    /// A quiet, healthy cycle in which no check ran: enabled, perception
    /// working, targets in range, no fault, the trigger not evaluated and
    /// every [`Check`] `NotChecked` (a cycle that has not run the checks
    /// says so; it never reads as "fine"). Tests and callers start here and
    /// set the checks that ran.
    #[must_use]
    pub const fn nominal() -> Self {
        Self {
            enable: true,
            reset: false,
            fatal: false,
            system_error: false,
            malfunction: false,
            perception_ok: true,
            targets_available: true,
            trigger: None,
            feasible_path: Check::NotChecked,
            active_path: Check::NotChecked,
            replan: Check::NotChecked,
            manoeuvre_complete: false,
            vehicle_stable: true,
            driver_override: false,
        }
    }
}

/// Why the state changed, or stayed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TransitionReason {
    /// `enable` is false.
    SwitchedOff,
    /// `fatal` (or a latched fatal fault).
    FatalFault,
    /// Off → Standby: enabled, no fatal fault.
    Initialised,
    /// Standby stays: perception works but no target is in range.
    NoTargets,
    /// Standby → Monitoring: targets in range and perception works.
    TargetsAvailable,
    /// Monitoring / Warning → Standby: every target out of range.
    TargetsOutOfRange,
    /// → / stays Standby: the perception function failed (outside a manoeuvre),
    /// or, from [`StateMachine::step`], InRegulation → Aborted after the
    /// perception loss outlasted its tolerance.
    PerceptionFailure,
    /// Monitoring stays: no threat in the warning window.
    NoThreat,
    /// Monitoring stays or Warning → Monitoring: a system error (or a
    /// malfunction) rules out an evasive manoeuvre, so no warning is issued.
    SystemError,
    /// → / stays Warning: eq. Warningtrigger.
    WarningTriggered,
    /// Warning → Monitoring without notification: TTC rose above the window.
    TtcRecovered,
    /// → InRegulation: eq. TimeToEvade and a feasible path.
    RegulationTriggered,
    /// → InRegulation: TTC < TTE, but the selected path is verified collision
    /// free, so it is driven (the best action left).
    LateRegulationTriggered,
    /// → / stays Warning: TTC < TTE and no feasible path: too late to evade,
    /// no steering intervention (AEB's domain).
    TooLate,
    /// → / stays Warning: eq. TimeToEvade holds but no feasible path exists.
    NoFeasiblePath,
    /// InRegulation stays: the manoeuvre runs on a valid path.
    Regulating,
    /// InRegulation stays with a new path: the active path became infeasible
    /// and replanning found a feasible one.
    Replanned,
    /// InRegulation stays on the last verified path, open loop with respect
    /// to perception, because perception failed.
    PerceptionLostContinuing,
    /// InRegulation → Monitoring: the path is complete and the car stable.
    ManoeuvreComplete,
    /// InRegulation stays in the stabilisation phase: the path is complete
    /// (or became infeasible with no feasible replan) but the car is not yet
    /// stable enough to hand back.
    Stabilising,
    /// InRegulation → Aborted: active path infeasible and no feasible replan.
    NoFeasibleReplan,
    /// InRegulation → Aborted: a malfunction prevents completion.
    Malfunction,
    /// InRegulation → Aborted (the driver took over), or regulation inhibited
    /// in Monitoring / Warning.
    DriverOverride,
    /// Aborted stays for its hold time ([`StateMachine::step`] only).
    AbortHold,
    /// Aborted → Standby.
    Reinitialised,
}

/// Result of one update.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Transition {
    /// The state after this cycle.
    pub state: AesState,
    /// Why.
    pub reason: TransitionReason,
    /// Enter regulation this cycle: hand the selected path to motion control.
    pub start_manoeuvre: bool,
    /// Stay in regulation but switch to the replanned path this cycle.
    pub replan: bool,
    /// The intervention ends this cycle (InRegulation left for any reason):
    /// motion control hands back to the driver.
    pub stop_manoeuvre: bool,
    /// The change is announced to the driver (entering Warning, InRegulation,
    /// Aborted, or Off for a fatal fault). False for the paper's "back to
    /// monitoring without notification" and for every non-change.
    pub notify_driver: bool,
}

impl Transition {
    fn new(from: AesState, state: AesState, reason: TransitionReason) -> Self {
        let entered = from != state;
        let notify_driver = entered
            && match state {
                AesState::Warning | AesState::InRegulation | AesState::Aborted => true,
                AesState::Off => matches!(reason, TransitionReason::FatalFault),
                AesState::Standby | AesState::Monitoring => false,
            };
        Self {
            state,
            reason,
            start_manoeuvre: entered && state == AesState::InRegulation,
            replan: false,
            stop_manoeuvre: from == AesState::InRegulation && state != AesState::InRegulation,
            notify_driver,
        }
    }
}

/// The transition table: the next state for `state` under `events`, by the
/// priorities of the module documentation. Pure and total: every
/// `(state, events)` pair has exactly one answer, no memory, no panics.
///
/// In [`AesState::Aborted`] it re-initialises at once (→ Standby) unless
/// `fatal` is set (→ Off); [`StateMachine::step`] adds the hold time and the
/// fatal latch. During regulation, a perception failure continues the
/// manoeuvre indefinitely here; [`StateMachine::step`] bounds it.
///
/// # Errors
/// None; infallible.
#[must_use]
pub fn update(state: AesState, events: &Events) -> Transition {
    use AesState as S;
    use TransitionReason as R;
    let to = |next: AesState, reason: TransitionReason| Transition::new(state, next, reason);

    // 1. Switched off.
    if !events.enable {
        return to(S::Off, R::SwitchedOff);
    }
    // 2. Fatal fault.
    if events.fatal {
        let next = if state == S::InRegulation {
            S::Aborted
        } else {
            S::Off
        };
        return to(next, R::FatalFault);
    }
    match state {
        S::Off => to(S::Standby, R::Initialised),
        S::Aborted => to(S::Standby, R::Reinitialised),
        S::InRegulation => in_regulation(events),
        S::Standby => {
            if !events.perception_ok {
                to(S::Standby, R::PerceptionFailure)
            } else if !events.targets_available {
                to(S::Standby, R::NoTargets)
            } else {
                to(S::Monitoring, R::TargetsAvailable)
            }
        }
        S::Monitoring | S::Warning => {
            // 8. Perception and range.
            if !events.perception_ok {
                return to(S::Standby, R::PerceptionFailure);
            }
            if !events.targets_available {
                return to(S::Standby, R::TargetsOutOfRange);
            }
            // 9. No warning and no manoeuvre with a system error.
            if events.system_error || events.malfunction {
                return to(S::Monitoring, R::SystemError);
            }
            // 10. The trigger.
            let regulate = |reason: TransitionReason| {
                if events.driver_override {
                    to(S::Warning, R::DriverOverride)
                } else {
                    to(S::InRegulation, reason)
                }
            };
            let feasible = events.feasible_path.passed();
            match events.trigger {
                // No decision: no warning and no regulation.
                None => to(S::Monitoring, R::SystemError),
                Some(TriggerDecision::Regulation) if feasible => regulate(R::RegulationTriggered),
                Some(TriggerDecision::Regulation) => to(S::Warning, R::NoFeasiblePath),
                Some(TriggerDecision::TooLate) if feasible => regulate(R::LateRegulationTriggered),
                Some(TriggerDecision::TooLate) => to(S::Warning, R::TooLate),
                Some(TriggerDecision::Warning) => to(S::Warning, R::WarningTriggered),
                Some(TriggerDecision::None) => {
                    if state == S::Warning {
                        to(S::Monitoring, R::TtcRecovered)
                    } else {
                        to(S::Monitoring, R::NoThreat)
                    }
                }
            }
        }
    }
}

/// Priorities 3–7: the running manoeuvre.
fn in_regulation(events: &Events) -> Transition {
    use AesState as S;
    use TransitionReason as R;
    let to =
        |next: AesState, reason: TransitionReason| Transition::new(S::InRegulation, next, reason);
    if events.malfunction {
        return to(S::Aborted, R::Malfunction);
    }
    if events.driver_override {
        return to(S::Aborted, R::DriverOverride);
    }
    if events.manoeuvre_complete {
        if events.vehicle_stable {
            return to(S::Monitoring, R::ManoeuvreComplete);
        }
        return to(S::InRegulation, R::Stabilising);
    }
    if !events.perception_ok {
        // The path checks need perception: neither `active_path` nor
        // `replan` can be trusted. Keep the last verified path.
        return to(S::InRegulation, R::PerceptionLostContinuing);
    }
    match events.active_path {
        Check::Passed => to(S::InRegulation, R::Regulating),
        Check::Failed if events.replan.passed() => {
            let mut t = to(S::InRegulation, R::Replanned);
            t.replan = true;
            t
        }
        // Not handed back yawing or sliding: stabilise first.
        Check::Failed if !events.vehicle_stable => to(S::InRegulation, R::Stabilising),
        Check::Failed => to(S::Aborted, R::NoFeasibleReplan),
        // Perception works and the manoeuvre runs, yet its path was not
        // checked: nothing vouches for it.
        Check::NotChecked => to(S::Aborted, R::Malfunction),
    }
}

/// Timing of [`StateMachine`], in seconds (validated, converted to ticks once).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StateMachineConfig {
    /// Period of the cycle that calls [`StateMachine::step`], s.
    pub cycle_dt_s: f64,
    /// Time Aborted is shown before re-initialising to Standby, s. Aborted
    /// lasts `max(1, round(abort_hold_s / cycle_dt_s))` cycles.
    pub abort_hold_s: f64,
    /// Longest perception loss during a manoeuvre that is bridged by driving
    /// the last verified path, s; a longer loss aborts
    /// ([`TransitionReason::PerceptionFailure`]). The manoeuvre continues for
    /// `floor(tolerance / cycle_dt_s)` cycles without perception.
    pub perception_loss_tolerance_s: f64,
}

impl StateMachineConfig {
    /// Defaults for a cycle of `cycle_dt_s`: Aborted shown for 1 s (long
    /// enough for the driver to read the message, and it stops an abort from
    /// re-triggering in the next cycle), perception losses up to 0.3 s bridged
    /// (one to three frames of a 10–20 Hz perception; longer than that the
    /// predictions the path was verified against are too old).
    #[must_use]
    pub const fn standard(cycle_dt_s: f64) -> Self {
        Self {
            cycle_dt_s,
            abort_hold_s: 1.0,
            perception_loss_tolerance_s: 0.3,
        }
    }

    /// Checks every field.
    ///
    /// # Errors
    /// `cycle_dt_s` not in [0.001, 1] s; `abort_hold_s` or
    /// `perception_loss_tolerance_s` not in [0, 60] s, or more than
    /// [`MAX_TIMER_TICKS`] cycles long.
    pub fn validate(&self) -> Result<(), AesError> {
        check_range(
            "cycle_dt_s",
            self.cycle_dt_s,
            1e-3,
            1.0,
            "must be in [0.001, 1] s",
        )?;
        for (field, value) in [
            ("abort_hold_s", self.abort_hold_s),
            (
                "perception_loss_tolerance_s",
                self.perception_loss_tolerance_s,
            ),
        ] {
            check_range(field, value, 0.0, 60.0, "must be in [0, 60] s")?;
            if value / self.cycle_dt_s > crate::math::to_f64(MAX_TIMER_TICKS) {
                return Err(AesError::OutOfRange {
                    field,
                    expected: "must be at most MAX_TIMER_TICKS cycles",
                });
            }
        }
        Ok(())
    }
}

/// The calibration of [`StateMachine`] that does not depend on the cycle
/// time: the [`StateMachineConfig`] of a cycle of `cycle_dt_s` is
/// [`StateMachineTiming::at_cycle`] (the `state_machine` section of
/// [`crate::aes::AesConfig`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct StateMachineTiming {
    /// Time Aborted is shown before re-initialising to Standby, s
    /// ([`StateMachineConfig::abort_hold_s`]).
    pub abort_hold_s: f64,
    /// Longest perception loss during a manoeuvre bridged by driving the last
    /// verified path, s ([`StateMachineConfig::perception_loss_tolerance_s`]).
    pub perception_loss_tolerance_s: f64,
}

impl Default for StateMachineTiming {
    fn default() -> Self {
        Self::standard()
    }
}

impl StateMachineTiming {
    /// The timing of [`StateMachineConfig::standard`]: Aborted shown for
    /// 1 s, perception losses up to 0.3 s bridged.
    #[must_use]
    pub const fn standard() -> Self {
        let c = StateMachineConfig::standard(0.01);
        Self {
            abort_hold_s: c.abort_hold_s,
            perception_loss_tolerance_s: c.perception_loss_tolerance_s,
        }
    }

    /// The configuration for a cycle of `cycle_dt_s` (validated by
    /// [`StateMachine::new`]).
    #[must_use]
    pub const fn at_cycle(&self, cycle_dt_s: f64) -> StateMachineConfig {
        StateMachineConfig {
            cycle_dt_s,
            abort_hold_s: self.abort_hold_s,
            perception_loss_tolerance_s: self.perception_loss_tolerance_s,
        }
    }
}

/// The memory of the state machine (one per AES instance).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct StateMachineState {
    /// The current state.
    pub state: AesState,
    /// Cycles spent in [`AesState::Aborted`] so far (1 in the cycle it is
    /// entered), 0 elsewhere.
    pub aborted_ticks: usize,
    /// Consecutive cycles of the current manoeuvre driven without perception.
    pub perception_lost_ticks: usize,
    /// A fatal fault was seen and not yet cleared by `reset` in Off.
    pub fatal_latched: bool,
}

impl StateMachineState {
    /// The initial memory: Off, no timers running, nothing latched.
    #[must_use]
    pub const fn new() -> Self {
        Self {
            state: AesState::Off,
            aborted_ticks: 0,
            perception_lost_ticks: 0,
            fatal_latched: false,
        }
    }
}

/// The state machine with its timers in ticks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct StateMachine {
    abort_hold_ticks: usize,
    perception_loss_ticks: usize,
}

impl StateMachine {
    /// Converts the configuration to ticks (rounded to the nearest whole
    /// cycle, 1e-9 tolerance).
    ///
    /// # Errors
    /// As [`StateMachineConfig::validate`].
    pub fn new(config: &StateMachineConfig) -> Result<Self, AesError> {
        config.validate()?;
        let ticks = |s: f64| {
            steps_in(
                s + 0.5 * config.cycle_dt_s,
                config.cycle_dt_s,
                MAX_TIMER_TICKS,
            )
        };
        Ok(Self {
            abort_hold_ticks: ticks(config.abort_hold_s),
            perception_loss_ticks: steps_in(
                config.perception_loss_tolerance_s,
                config.cycle_dt_s,
                MAX_TIMER_TICKS,
            ),
        })
    }

    /// Cycles Aborted is held (at least one cycle is always shown).
    #[must_use]
    pub const fn abort_hold_ticks(&self) -> usize {
        self.abort_hold_ticks
    }

    /// Cycles a manoeuvre may run without perception before it is aborted.
    #[must_use]
    pub const fn perception_loss_ticks(&self) -> usize {
        self.perception_loss_ticks
    }

    /// One cycle: [`update`] on `state.state`, then
    ///
    /// - the fatal latch: `events.fatal` latches; the latch counts as `fatal`
    ///   in every later cycle until `events.reset` arrives (without `fatal`)
    ///   while the state is Off, so a fatal abort always ends in Off and Off
    ///   is left only after a reset;
    /// - the perception-loss bound: InRegulation continues on its last
    ///   verified path for at most `perception_loss_ticks` consecutive cycles
    ///   without perception, then → Aborted ([`TransitionReason::PerceptionFailure`]);
    /// - the abort hold: Aborted → Standby only once Aborted has been shown for
    ///   `abort_hold_ticks` cycles ([`TransitionReason::AbortHold`] until then);
    ///   Aborted → Off (fatal, switched off) is not delayed.
    ///
    /// Updates `state` in place and returns the transition.
    ///
    /// # Errors
    /// None; infallible.
    pub fn step(&self, state: &mut StateMachineState, events: &Events) -> Transition {
        if events.fatal {
            state.fatal_latched = true;
        } else if events.reset && state.state == AesState::Off {
            state.fatal_latched = false;
        }
        let mut effective = *events;
        effective.fatal = events.fatal || state.fatal_latched;

        let from = state.state;
        let mut t = update(from, &effective);

        // Perception-loss bound.
        if t.reason == TransitionReason::PerceptionLostContinuing {
            state.perception_lost_ticks = state.perception_lost_ticks.saturating_add(1);
            if state.perception_lost_ticks > self.perception_loss_ticks {
                t = Transition::new(from, AesState::Aborted, TransitionReason::PerceptionFailure);
            }
        } else {
            state.perception_lost_ticks = 0;
        }

        // Abort hold.
        if from == AesState::Aborted
            && t.reason == TransitionReason::Reinitialised
            && state.aborted_ticks < self.abort_hold_ticks
        {
            t = Transition::new(from, AesState::Aborted, TransitionReason::AbortHold);
        }
        state.aborted_ticks = if t.state == AesState::Aborted {
            state.aborted_ticks.saturating_add(1)
        } else {
            0
        };
        if t.state != AesState::InRegulation {
            state.perception_lost_ticks = 0;
        }
        state.state = t.state;
        t
    }
}

//! The facts one cycle's phases share (a pure move out of `aes.rs`): the
//! health of the inputs and actuators, the plan and monitor phases' parts
//! of the events, and two small conversions.

use crate::capability::Scenario;
use crate::control::ControlMode;
use crate::geometry::Pose2;
use crate::state_machine::Check;
use crate::step_io::EgoState;
use crate::trigger::TriggerDecision;

/// The facts of the inputs and actuators that every phase reads.
#[derive(Clone, Copy, Debug)]
pub(super) struct Health {
    /// Inputs valid and perception fresh: the targets can be used.
    pub(super) usable: bool,
    pub(super) steer_ok: bool,
    pub(super) brake_ok: bool,
    /// The actuation a manoeuvre can still use (None: neither).
    pub(super) mode: Option<ControlMode>,
    /// The mode planned for (the configured one when none is available).
    pub(super) plan_mode: ControlMode,
}

/// The plan phase's part of the events.
#[derive(Clone, Copy, Debug)]
pub(super) struct Planned {
    pub(super) feasible_path: Check,
    pub(super) trigger: Option<TriggerDecision>,
    pub(super) ttc_s: f64,
    pub(super) tte_s: f64,
}

/// The monitor phase's part of the events.
#[derive(Clone, Copy, Debug)]
pub(super) struct Monitored {
    pub(super) manoeuvre_complete: bool,
    pub(super) active_path: Check,
    pub(super) replan: Check,
    /// Regulating without a path to drive (its resampling failed).
    pub(super) no_path: bool,
    pub(super) ttc_s: f64,
    /// Targets dropped moving them into the path frame (None: not moved).
    pub(super) dropped_targets: Option<usize>,
}

pub(super) fn scenario_for(mode: ControlMode, prebraking: bool) -> Scenario {
    match (mode, prebraking) {
        (ControlMode::Steering, false) => Scenario::Steering,
        (ControlMode::Braking, false) => Scenario::Differential,
        (ControlMode::Combined, false) => Scenario::Combined,
        (ControlMode::Steering, true) => Scenario::PrebrakeSteering,
        (ControlMode::Braking, true) => Scenario::PrebrakeDifferential,
        (ControlMode::Combined, true) => Scenario::PrebrakeCombined,
    }
}

pub(super) fn odometry_from_vehicle(ego: &EgoState) -> Pose2 {
    Pose2 {
        x_m: ego.x_m,
        y_m: ego.y_m,
        heading_rad: ego.heading_rad,
    }
}

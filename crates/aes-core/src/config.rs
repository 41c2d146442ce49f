//! The one configuration of the AES function, in sections, validated once
//! (by [`AesConfig::validate`], which [`crate::aes::Aes::new`] calls).
//!
//! | section | type | what |
//! |---|---|---|
//! | `vehicle` | [`Vehicle`] | the car: geometry, mass, tyres, actuators |
//! | `tuning` | [`Tuning`] | the paper's calibration: planner, collision check, trigger, controller |
//! | `mode`, `cycle_dt_s` | [`ControlMode`], s | the actuation and the period of a step |
//! | `state_machine` | [`StateMachineTiming`] | abort hold, perception-loss tolerance |
//! | `plausibility` | [`PlausibilityLimits`] | when a target is a perception fault |
//! | `time_gap` | [`TimeGapPolicy`] | when a cycle time is a jump |
//!
//! The sections derive serde with their field names (`deny_unknown_fields`;
//! a section or field left out of a file takes its standard value where the
//! section says so), so a TOML or JSON file can set any of them.

use crate::conditioning::{PlausibilityLimits, TimeGapPolicy};
use crate::control::ControlMode;
use crate::error::AesError;
use crate::state_machine::{StateMachineConfig, StateMachineTiming};
use crate::tuning::Tuning;
use crate::vehicle::Vehicle;

/// Configuration of [`crate::aes::Aes`] (validated once by
/// [`crate::aes::Aes::new`]).
#[derive(Clone, Debug, PartialEq)]
pub struct AesConfig {
    /// The vehicle.
    pub vehicle: Vehicle,
    /// The calibration.
    pub tuning: Tuning,
    /// Actuation used for the manoeuvre.
    pub mode: ControlMode,
    /// Period of [`crate::aes::Aes::step`], s, in [0.001, 1].
    pub cycle_dt_s: f64,
    /// Timers of the state machine.
    pub state_machine: StateMachineTiming,
    /// Plausibility limits of targets.
    pub plausibility: PlausibilityLimits,
    /// Largest regular time step between cycles.
    pub time_gap: TimeGapPolicy,
}

impl AesConfig {
    /// The standard configuration: 100 Hz, combined steering and braking,
    /// the standard state machine timing, plausibility limits and time-gap
    /// policy.
    #[must_use]
    pub fn standard(vehicle: Vehicle, tuning: Tuning) -> Self {
        Self {
            vehicle,
            tuning,
            mode: ControlMode::Combined,
            cycle_dt_s: 0.01,
            state_machine: StateMachineTiming::standard(),
            plausibility: PlausibilityLimits::standard(),
            time_gap: TimeGapPolicy::standard(),
        }
    }

    /// The state machine's configuration at this cycle time.
    #[must_use]
    pub const fn state_machine_config(&self) -> StateMachineConfig {
        self.state_machine.at_cycle(self.cycle_dt_s)
    }

    /// Checks every section.
    ///
    /// # Errors
    /// The first invalid field, in section order: the vehicle
    /// ([`Vehicle::validate`]), the tuning ([`Tuning::validate`], and the
    /// controller gains it implies), `cycle_dt_s` and the state machine
    /// timing ([`StateMachineConfig::validate`]), the plausibility limits,
    /// the time-gap policy.
    pub fn validate(&self) -> Result<(), AesError> {
        crate::control::MotionController::try_new(&self.vehicle, &self.tuning)?;
        self.state_machine_config().validate()?;
        self.plausibility.validate()?;
        self.time_gap.validate()?;
        Ok(())
    }
}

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
//! | `threat_gating` | bool | skip planning in cycles without a threat ([`crate::threat`]) |
//!
//! Every section derives serde with its field names (`deny_unknown_fields`),
//! so a TOML or JSON file can set any of them. `vehicle` and `tuning` are
//! required; a left-out `mode` is `combined`, `cycle_dt_s` 0.01 s, and a
//! left-out section (or field of `state_machine`, `plausibility`,
//! `time_gap`) takes its standard value. A file is still validated
//! ([`AesConfig::validate`]) before use.

use serde::{Deserialize, Serialize};

use crate::conditioning::{PlausibilityLimits, TimeGapPolicy};
use crate::control::ControlMode;
use crate::error::AesError;
use crate::state_machine::{StateMachineConfig, StateMachineTiming};
use crate::tuning::Tuning;
use crate::vehicle::Vehicle;

/// Configuration of [`crate::aes::Aes`] (validated once by
/// [`crate::aes::Aes::new`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AesConfig {
    /// The vehicle.
    pub vehicle: Vehicle,
    /// The calibration.
    pub tuning: Tuning,
    /// Actuation used for the manoeuvre.
    #[serde(default = "default_mode")]
    pub mode: ControlMode,
    /// Period of [`crate::aes::Aes::step`], s, in [0.001, 1].
    #[serde(default = "default_cycle_dt_s")]
    pub cycle_dt_s: f64,
    /// Timers of the state machine.
    #[serde(default)]
    pub state_machine: StateMachineTiming,
    /// Plausibility limits of targets.
    #[serde(default)]
    pub plausibility: PlausibilityLimits,
    /// Largest regular time step between cycles.
    #[serde(default)]
    pub time_gap: TimeGapPolicy,
    /// Threat gating ([`crate::threat`]): outside regulation, a cycle in
    /// which no target can touch the ego's no-intervention prediction (nor
    /// enter its corridor) within the TTC horizon skips planning, path
    /// evaluation and the TTC, with the same decisions. `true` (the
    /// default) for the real-time function; `false` plans every such cycle
    /// (the exhaustive reference of the tests and of the benches that time
    /// the planning).
    #[serde(default = "default_threat_gating")]
    pub threat_gating: bool,
}

const fn default_threat_gating() -> bool {
    true
}

const fn default_mode() -> ControlMode {
    ControlMode::Combined
}

const fn default_cycle_dt_s() -> f64 {
    0.01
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
            mode: default_mode(),
            cycle_dt_s: default_cycle_dt_s(),
            state_machine: StateMachineTiming::standard(),
            plausibility: PlausibilityLimits::standard(),
            time_gap: TimeGapPolicy::standard(),
            threat_gating: default_threat_gating(),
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

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn every_section_is_checked_and_names_its_field() {
        let ok = AesConfig::standard(Vehicle::passenger_car(), Tuning::standard());
        ok.validate().unwrap();
        let field = |c: AesConfig| c.validate().unwrap_err().field();
        let mut c = ok.clone();
        c.vehicle.mass_kg = -1.0;
        assert_eq!(field(c), "mass_kg");
        let mut c = ok.clone();
        c.cycle_dt_s = 0.0;
        assert_eq!(field(c), "cycle_dt_s");
        let mut c = ok.clone();
        c.state_machine.abort_hold_s = f64::NAN;
        assert_eq!(field(c), "abort_hold_s");
        let mut c = ok.clone();
        c.plausibility.max_target_speed_mps = 150.0;
        assert_eq!(field(c), "max_target_speed_mps");
        let mut c = ok.clone();
        c.plausibility.max_target_size_m = 0.0;
        assert_eq!(field(c), "max_target_size_m");
        let mut c = ok;
        c.time_gap.max_time_gap_cycles = 0.5;
        assert_eq!(field(c), "max_time_gap_cycles");
    }

    #[test]
    fn the_standard_sections_are_the_former_constants() {
        let c = AesConfig::standard(Vehicle::passenger_car(), Tuning::standard());
        let sm = c.state_machine_config();
        assert_eq!(sm, StateMachineConfig::standard(0.01));
        assert_eq!(c.time_gap.max_time_gap_cycles, 10.0);
        assert_eq!(c.plausibility.max_target_speed_mps, 100.0);
        assert_eq!(c.plausibility.max_heading_rad, 1e6);
    }
}

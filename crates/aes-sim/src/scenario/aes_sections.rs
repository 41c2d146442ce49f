//! The AES configuration of a scenario: one [`AesConfig`] from the file's
//! sections, each where a scenario author looks for it.
//!
//! | `AesConfig` | scenario file |
//! |---|---|
//! | `vehicle` | `ego.vehicle` (preset, or preset plus overrides) |
//! | `tuning` | `[tuning]` (overrides of [`aes_core::Tuning::standard`]) |
//! | `mode` | `control_mode` |
//! | `cycle_dt_s` | 1 / `controller_rate_hz` |
//! | `state_machine` | `[state_machine]` |
//! | `plausibility` | `[plausibility]` |
//! | `time_gap` | `[time_gap]` |
//! | `threat_gating` | `threat_gating` |
//!
//! A section left out is the core's standard one, so a file without them
//! runs exactly as before they existed. Each is checked once, by the core's
//! own `validate`, and an error names the TOML path
//! (`state_machine.abort_hold_s`).

use aes_core::aes::AesConfig;

use super::Scenario;
use crate::error::SimError;

impl Scenario {
    /// The configuration of the scenario's AES.
    #[must_use]
    pub fn aes_config(&self) -> AesConfig {
        AesConfig {
            mode: self.control_mode,
            cycle_dt_s: 1.0 / self.controller_rate_hz,
            state_machine: self.state_machine,
            plausibility: self.plausibility,
            time_gap: self.time_gap,
            threat_gating: self.threat_gating,
            ..AesConfig::standard(self.ego.vehicle, self.tuning.clone())
        }
    }

    /// Checks the sections of the AES configuration that the vehicle and
    /// tuning resolution ([`super::resolve`]) did not: the state machine at
    /// the controller's cycle, the plausibility limits, the time-gap policy.
    ///
    /// # Errors
    /// [`SimError::Scenario`] naming the TOML path of the first bad field.
    pub(super) fn validate_aes_sections(&self, file: &str) -> Result<(), SimError> {
        let config = self.aes_config();
        config
            .state_machine_config()
            .validate()
            .map_err(|e| SimError::from_core(file, "state_machine", e))?;
        config
            .plausibility
            .validate()
            .map_err(|e| SimError::from_core(file, "plausibility", e))?;
        config
            .time_gap
            .validate()
            .map_err(|e| SimError::from_core(file, "time_gap", e))?;
        Ok(())
    }
}

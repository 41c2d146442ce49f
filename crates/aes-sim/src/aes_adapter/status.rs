//! The AES's status channels of one cycle (`aes.*`), a typed record.

use std::borrow::Cow;

use aes_core::aes::StepOutput;
use aes_core::policy::Intervention;
use aes_core::state_machine::{AesState, TransitionReason};

use super::state_code;

/// The AES's status of one cycle: the `aes.*` status channels
/// ([`Self::CHANNELS`], values by position in [`Self::values`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AesStatus {
    /// State after the cycle (channel: [`state_code`]).
    pub state: AesState,
    /// TTC of the selected path, s (∞ in regulation).
    pub ttc_s: f64,
    /// TTE of the selected path, s.
    pub tte_s: f64,
    /// Lateral tracking error, m.
    pub lateral_error_m: f64,
    /// Heading tracking error, rad.
    pub heading_error_rad: f64,
    /// Yaw moment command, N·m.
    pub yaw_moment_nm: f64,
    /// Steering command, rad.
    pub steering_command_rad: f64,
    /// Switched to a replanned path this cycle.
    pub replanned: bool,
    /// The active path failed its validity check this cycle.
    pub active_path_invalid: bool,
    /// Paths planned this cycle.
    pub paths_planned: usize,
    /// Of which feasible.
    pub paths_feasible: usize,
    /// Targets within range.
    pub targets_in_range: usize,
    /// Sensed objects the adapter could not pass (capacity: detections the
    /// full tracker dropped, tracks it replaced by more relevant ones,
    /// tracks and obstacles the target set left out).
    pub adapter_dropped: usize,
    /// Time since the manoeuvre started, s (NaN outside one).
    pub manoeuvre_time_s: Option<f64>,
    /// In the stabilisation phase after the path (the transition reason
    /// `stabilising`): the AES holds the car along the road until it is
    /// stable enough to hand back.
    pub stabilising: bool,
    /// The acting branch of the emergency policy (channel: its index, 0
    /// none … 4 evading_with_braking).
    pub intervention: Intervention,
    /// Deceleration request, m/s².
    pub decel_request_mps2: f64,
    /// Braking alone (from now) avoids every predicted collision.
    pub braking_avoids: bool,
}

impl AesStatus {
    /// The channel names (without the runner's `status.` prefix), in the
    /// order of [`Self::values`].
    pub const CHANNELS: [&'static str; 18] = [
        "aes.state",
        "aes.ttc_s",
        "aes.tte_s",
        "aes.lateral_error_m",
        "aes.heading_error_rad",
        "aes.yaw_moment_nm",
        "aes.steering_command_rad",
        "aes.replanned",
        "aes.active_path_invalid",
        "aes.paths_planned",
        "aes.paths_feasible",
        "aes.targets_in_range",
        "aes.adapter_dropped",
        "aes.manoeuvre_time_s",
        "aes.stabilising",
        "aes.intervention",
        "aes.decel_request_mps2",
        "aes.braking_avoids",
    ];

    /// The status of the cycle that gave `out`, with `dropped` objects the
    /// adapter could not pass.
    #[must_use]
    pub fn of(out: &StepOutput, dropped: usize) -> Self {
        Self {
            state: out.state,
            ttc_s: out.ttc_s,
            tte_s: out.tte_s,
            lateral_error_m: out.lateral_error_m,
            heading_error_rad: out.heading_error_rad,
            yaw_moment_nm: out.yaw_moment_nm,
            steering_command_rad: out.steering_angle_rad,
            replanned: out.replanned,
            active_path_invalid: out.active_path_invalid,
            paths_planned: out.paths_planned,
            paths_feasible: out.paths_feasible,
            targets_in_range: out.targets_in_range,
            adapter_dropped: dropped,
            manoeuvre_time_s: out.manoeuvre_time_s,
            stabilising: out.reason == TransitionReason::Stabilising,
            intervention: out.intervention,
            decel_request_mps2: out.deceleration_request_mps2,
            braking_avoids: out.braking_avoids,
        }
    }

    /// The channel values, in the order of [`Self::CHANNELS`] (flags 0/1,
    /// counts as floats, no manoeuvre time as NaN).
    #[must_use]
    pub fn values(&self) -> [f64; 18] {
        let flag = |b: bool| if b { 1.0 } else { 0.0 };
        [
            state_code(self.state),
            self.ttc_s,
            self.tte_s,
            self.lateral_error_m,
            self.heading_error_rad,
            self.yaw_moment_nm,
            self.steering_command_rad,
            flag(self.replanned),
            flag(self.active_path_invalid),
            aes_core::math::to_f64(self.paths_planned),
            aes_core::math::to_f64(self.paths_feasible),
            aes_core::math::to_f64(self.targets_in_range),
            aes_core::math::to_f64(self.adapter_dropped),
            self.manoeuvre_time_s.unwrap_or(f64::NAN),
            flag(self.stabilising),
            aes_core::math::to_f64(self.intervention.index()),
            self.decel_request_mps2,
            flag(self.braking_avoids),
        ]
    }

    /// (name, value) pairs for [`ActuatorRequest::status`] (names borrowed).
    pub fn channels(&self) -> impl Iterator<Item = (Cow<'static, str>, f64)> {
        Self::CHANNELS
            .into_iter()
            .zip(self.values())
            .map(|(name, value)| (Cow::Borrowed(name), value))
    }
}

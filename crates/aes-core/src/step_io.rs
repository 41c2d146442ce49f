//! The inputs and outputs of one cycle of [`crate::aes::Aes::step`]: the
//! ego's motion, the faults, the raw [`StepInput`], and the [`StepOutput`]
//! with the input and time issues the conditioning found
//! ([`crate::conditioning`]).

use crate::control::ControlMode;
use crate::drivable::DrivableSpace;
use crate::policy::Intervention;
use crate::state_machine::{AesState, TransitionReason};
use crate::target::TargetSet;
use crate::trigger::TriggerDecision;

/// The ego's motion, in a fixed odometry frame (any frame that does not move
/// with the car; it only has to be consistent from cycle to cycle).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct EgoState {
    /// CoG x in the odometry frame, m.
    pub x_m: f64,
    /// CoG y in the odometry frame, m.
    pub y_m: f64,
    /// Heading in the odometry frame, rad.
    pub heading_rad: f64,
    /// Longitudinal speed, m/s (≥ 0).
    pub speed_mps: f64,
    /// Yaw rate, rad/s (positive to the left).
    pub yaw_rate_radps: f64,
    /// Longitudinal acceleration, m/s² (negative when braking).
    pub accel_x_mps2: f64,
    /// Lateral acceleration, m/s² (positive to the left).
    pub accel_y_mps2: f64,
    /// Lateral velocity of the CoG, m/s (0 when unknown).
    pub lateral_velocity_mps: f64,
}

/// Fault flags of one cycle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Faults {
    /// The brake actuator cannot apply individual wheel forces.
    pub brake_actuator_fault: bool,
    /// The steering actuator cannot follow a command.
    pub steering_actuator_fault: bool,
    /// A fault that rules out any further operation (latched until reset).
    pub fatal: bool,
}

/// Everything one cycle needs.
#[derive(Clone, Copy, Debug)]
pub struct StepInput<'a> {
    /// Time of this cycle, s (monotonic).
    pub time_s: f64,
    /// The ego's motion in the odometry frame.
    pub ego: EgoState,
    /// Targets in the ego's current vehicle frame (x forward, y left, origin
    /// at the CoG), predictions starting now.
    pub targets: &'a TargetSet,
    /// The drivable space along the road through the ego's CoG: lateral limits
    /// relative to the ego, the road's curvature, blocked regions.
    pub drivable: &'a DrivableSpace,
    /// The ego's heading relative to the road direction, rad (the road's
    /// direction relative to the ego is its negative).
    pub heading_to_road_rad: f64,
    /// The measured road-wheel angle set by the driver (or the steering
    /// system), rad.
    pub driver_steering_angle_rad: f64,
    /// The driver acts against the manoeuvre (steering torque, pedal).
    pub driver_override: bool,
    /// Perception delivers a valid object list this cycle.
    pub perception_ok: bool,
    /// The function is switched on.
    pub enable: bool,
    /// Request to re-initialise after a fatal fault.
    pub reset: bool,
    /// Actuator and system faults.
    pub faults: Faults,
    /// Estimated tyre–road friction coefficient (both axles).
    pub mu: f64,
    /// The driver overrides the brakes (accelerator or kick-down beyond the
    /// override threshold): the AES does not brake ([`crate::policy`]).
    /// `driver_override` is the steering override.
    pub driver_brake_override: bool,
}

impl<'a> StepInput<'a> {
    /// A healthy cycle: enabled, perception working, no fault, μ = 1, driver
    /// hands-off (angle 0), ego straight along the road.
    #[must_use]
    pub fn nominal(
        time_s: f64,
        ego: EgoState,
        targets: &'a TargetSet,
        drivable: &'a DrivableSpace,
    ) -> Self {
        Self {
            time_s,
            ego,
            targets,
            drivable,
            heading_to_road_rad: 0.0,
            driver_steering_angle_rad: 0.0,
            driver_override: false,
            perception_ok: true,
            enable: true,
            reset: false,
            faults: Faults::default(),
            mu: 1.0,
            driver_brake_override: false,
        }
    }
}

/// Why an input of this cycle was not used.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputIssue {
    /// All inputs were usable.
    None,
    /// The ego state, time, heading or μ was not finite or out of range: the
    /// named field.
    Invalid(&'static str),
}

/// Whether this cycle's `time_s` fits the sequence of cycle times (checked
/// against the latest accepted time; the first cycle after [`crate::aes::Aes::new`] or
/// [`crate::aes::Aes::reset`] is always regular; a non-finite time is an
/// [`InputIssue`] instead).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TimeIssue {
    /// The time advanced by more than 0 and at most
    /// `max_time_gap_cycles` ([`crate::conditioning::TimeGapPolicy`]) cycles.
    None,
    /// The time did not advance (repeated, or back by at most
    /// `max_time_gap_cycles` ([`crate::conditioning::TimeGapPolicy`]) cycles): the cycle's inputs are stale and are
    /// treated like a perception failure (no planning, no path check; a
    /// manoeuvre continues on its verified path within the perception-loss
    /// tolerance). The reference time is kept.
    Stale,
    /// The time jumped by more than `max_time_gap_cycles` ([`crate::conditioning::TimeGapPolicy`]) cycles (forward:
    /// cycles were missed; backward: the clock was reset). A running
    /// manoeuvre's timing is unreliable: it is aborted as a malfunction.
    /// The reference time is re-synchronised to this cycle; a backward jump
    /// is also stale.
    Jump,
}

/// What one cycle decided and commands.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StepOutput {
    /// State after this cycle.
    pub state: AesState,
    /// Why the state machine chose it.
    pub reason: TransitionReason,
    /// The trigger decision of this cycle (None while regulating).
    pub trigger: TriggerDecision,
    /// Time to collision of the no-intervention path, s (+∞: none).
    pub ttc_s: f64,
    /// Time to evade of the selected path, s (+∞: no feasible path).
    pub tte_s: f64,
    /// Road-wheel angle command, rad (the driver's angle when not steering).
    pub steering_angle_rad: f64,
    /// Realised yaw moment of the differential braking, N·m.
    pub yaw_moment_nm: f64,
    /// Brake forces [fl, fr, rl, rr], N, ≥ 0.
    pub brake_forces_n: [f64; 4],
    /// Lateral tracking error y_e (path − vehicle), m (0 outside regulation).
    pub lateral_error_m: f64,
    /// Heading tracking error ψ_e (path − vehicle), rad.
    pub heading_error_rad: f64,
    /// A new path replaced the active one this cycle.
    pub replanned: bool,
    /// The manoeuvre started this cycle.
    pub started: bool,
    /// Index of the selected path in [`crate::aes::Aes::path_set`] (None: no feasible path
    /// or no planning this cycle).
    pub selected_index: Option<usize>,
    /// Paths planned this cycle.
    pub paths_planned: usize,
    /// Feasible paths among them.
    pub paths_feasible: usize,
    /// Time along the active path, s (None outside regulation).
    pub manoeuvre_time_s: Option<f64>,
    /// Targets in range used this cycle.
    pub targets_in_range: usize,
    /// Targets dropped this cycle, i.e. offered but not used: refused for
    /// capacity by the input's [`TargetSet`] (the caller's relevance
    /// selection left them out, [`TargetSet::refused_for_capacity`],
    /// [`crate::relevance`]), implausible
    /// ([`crate::conditioning::PlausibilityLimits::target_is_plausible`]) or
    /// invalid after the frame change (out of range are not counted).
    pub dropped_targets: usize,
    /// The input problem of this cycle, if any.
    pub input_issue: InputIssue,
    /// The active path failed its validity check this cycle.
    pub active_path_invalid: bool,
    /// The actuation mode the controller used (None: passive).
    pub active_mode: Option<ControlMode>,
    /// Whether this cycle's time fits the cycle sequence.
    pub time_issue: TimeIssue,
    /// Why the AES could not run (plan, or check its path) this cycle, by
    /// field name, or None: an out-of-range input (as `input_issue`), or the
    /// error of the planning or path evaluation (e.g. an inconsistent
    /// drivable space, a capacity). The AES is never off without a word.
    pub unavailable_reason: Option<&'static str>,
    /// Longitudinal deceleration request, m/s² (≥ 0): the braking branch
    /// (last-moment or mitigation braking, [`crate::policy`]) or the active
    /// path's pre-braking; [`StepOutput::brake_forces_n`] carry it.
    pub deceleration_request_mps2: f64,
    /// The branch of the emergency policy that acted this cycle.
    pub intervention: Intervention,
    /// Whether braking alone (from now) avoids every predicted collision
    /// (true when there is nothing to avoid or no fresh world this cycle).
    pub braking_avoids: bool,
}

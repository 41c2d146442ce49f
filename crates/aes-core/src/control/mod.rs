//! Motion control (paper §IV-G): make the vehicle follow the selected evasive
//! path with the steering actuator, differential braking, or both.
//!
//! One file per algorithm:
//!
//! | file              | what                                                              |
//! |-------------------|-------------------------------------------------------------------|
//! | [`model`]         | linear single-track model (v_y, r) and the 4-state path-error model |
//! | [`tracking`]      | path (trigger frame) → vehicle frame, tracking errors and their rates |
//! | [`feedforward`](mod@feedforward)   | steady-state (circle) steering angle and yaw moment, sideslip compensation |
//! | [`gains`]         | closed-form pole placement of the state feedback K (2×4)           |
//! | [`allocation`]    | yaw moment → four wheel brake forces, friction and actuator limits |
//! | [`controller`]    | the per-cycle [`MotionController::step`] with saturation           |
//! | [`stabilisation`] | the hand-back stability bounds and the stabilisation phase after t9 |
//! | [`yaw_guard`]     | the yaw-rate envelope μg/u of path following (ESC-like guard)        |
//!
//! # Conventions
//! - ISO 8855: x forward, y left, z up; yaw rate r and yaw moment M_z positive
//!   to the left (counter-clockwise seen from above).
//! - Cornering stiffnesses C_f, C_r are **positive** per-axle magnitudes
//!   (`F_y = C·α`). The paper's motion-control section uses negative
//!   stiffnesses; every paper formula quoted in this module has been converted
//!   (see `docs/paper-notes.md`).
//! - Tracking errors are **path minus vehicle**:
//!   e = [y_e, ẏ_e, ψ_e, ψ̇_e] with y_e the lateral position of the path in the
//!   vehicle frame and ψ_e = ψ_path − ψ. Inputs u = [δ (road-wheel angle),
//!   M_z (external yaw moment)]; disturbance [κ, κ̇] (path curvature and its
//!   rate).
//! - The control law is u = K·(e − e_ss) + u_ff (paper: u = K·e + u_ff, plus
//!   the sideslip compensation e_ss = [0, 0, β_ss, 0], see [`feedforward`](mod@feedforward)).

pub mod allocation;
pub mod controller;
pub mod feedforward;
pub mod gains;
pub mod model;
pub mod stabilisation;
pub mod tracking;
pub mod yaw_guard;

pub use allocation::{allocate_brakes, wheel_force_limits_n, BrakeAllocation};
pub use controller::{ControlInput, ControlOutput, ControllerState, MotionController};
pub use feedforward::{feedforward, steady_state_sideslip_rad};
pub use gains::lateral_gains;
pub use model::{error_model, single_track, ErrorModel, SingleTrack};
pub use tracking::{tracking_errors, Pose2, TrackingErrors};

/// Which actuators the motion controller uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ControlMode {
    /// Steering only: the AES commands the road-wheel angle, no brake
    /// intervention (M_z row of K is zero, M_ff = 0).
    Steering,
    /// Differential braking only: the driver keeps the steering wheel, the
    /// measured road-wheel angle is a disturbance compensated by the yaw
    /// moment (δ row of K is zero).
    Braking,
    /// Steering and differential braking together: one virtual input shared
    /// between the actuators by `Tuning::combined_brake_share` (see
    /// [`gains`]).
    Combined,
}

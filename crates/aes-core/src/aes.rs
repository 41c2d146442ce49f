//! The one-call real-time step: every block of the paper in one cycle.
//!
//! [`Aes::step`] runs, in this order (paper Fig. "Proposed architecture"):
//!
//! 1. **Frames.** Targets arrive in the ego's current vehicle frame and the
//!    drivable space along the road through the ego; the step rotates the
//!    targets into the road-aligned frame at *now* (the planning frame) by
//!    the ego's heading relative to the road.
//! 2. **Capability estimation, path generation, rejection, ranking,
//!    selection** (§IV-A…D) whenever the state plans paths (Standby,
//!    Monitoring, Warning) and there are targets in range: a fresh path set
//!    from the current state, each path checked against the drivable space
//!    and the targets, the lowest-cost feasible path selected.
//! 3. **Trigger** (§IV-E): TTC of the no-intervention path against the TTE of
//!    the *selected* path ([`crate::trigger`]).
//! 4. **Monitoring of the active path** (§IV-D) in regulation: the path
//!    driven since the trigger is re-checked from the current path time
//!    against the current targets (carried into the path's frame through the
//!    odometry); when it is no longer valid, **replanning** plans a new set
//!    from the current state (§IV-B "Replanning concept").
//! 5. **State control** (§IV-F) with the events of 1–4 and the faults; the
//!    trigger it sees is held at Warning while braking alone still avoids
//!    ([`crate::policy::gate_trigger`], the braked-path assessment of
//!    [`crate::braking`], every cycle with a fresh world).
//! 6. **The braking branch** ([`crate::policy::decide_longitudinal`]): the
//!    last-moment braking, the mitigation braking when braking cannot avoid
//!    and no evasion runs (before the trigger, without a feasible path,
//!    after an abort), released by the driver's brake override;
//!    [`StepOutput::deceleration_request_mps2`] and the brake forces carry
//!    it, [`StepOutput::intervention`] names the branch.
//! 7. **Motion control** (§IV-G) along the fine resampling of the active
//!    path, with the path's pre-braking (scenarios 1–3) allocated together
//!    with the yaw moment.
//!
//! The step never allocates, never panics and is bounded: every loop runs
//! over a fixed-capacity collection. Invalid per-cycle inputs never reach
//! the maths: a non-finite ego state or time is a system error (no new
//! intervention; a running one is aborted as a malfunction), an invalid
//! target is dropped and counted in [`StepOutput::dropped_targets`]. A time
//! that does not advance makes the cycle stale (treated as a perception
//! failure), a jump of more than [`MAX_TIME_GAP_CYCLES`] cycles aborts a
//! running manoeuvre ([`TimeIssue`]).

use heapless::Vec;

use crate::braking::{assess_braking, BrakingAssessment, BrakingInput};
use crate::capability::Scenario;
use crate::control::allocation::allocate_deceleration_and_yaw_moment;
use crate::control::{
    wheel_force_limits_n, ControlInput, ControlMode, ControllerState, MotionController, Pose2,
};
use crate::drivable::DrivableSpace;
use crate::error::{check_range, AesError};
use crate::limits::{MAX_FINE_SAMPLES, MAX_PATHS, MAX_PREDICTED_POINTS};
use crate::math::{abs, clamp, hypot, sin_cos, wrap_angle};
use crate::path::Path;
use crate::planner::{plan_paths, PathSet, PlanInput};
use crate::policy::{
    decide_longitudinal, gate_trigger, BrakingLatch, Intervention, LongitudinalInput,
};
use crate::ranking::{evaluate_paths, PathEvaluation};
use crate::selection::{
    monitor_active_tracked, resample_fine_into, select_path, FinePath, PathValidity,
};
use crate::state_machine::{
    AesState, Events, StateMachine, StateMachineConfig, StateMachineState, Transition,
    TransitionReason,
};
use crate::target::{Prediction, Target, TargetSet, TrackedTarget, Trajectory, TrajectoryPoint};
use crate::trigger::{time_to_collision_s, time_to_evade_s, trigger_decision, TriggerDecision};
use crate::tuning::Tuning;
use crate::vehicle::Vehicle;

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
    /// override threshold): the AES does not brake
    /// ([`crate::policy`]). `driver_override` is the steering override.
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

/// Largest time step between two cycles that still counts as regular, in
/// cycles of [`AesConfig::cycle_dt_s`]: a larger gap (forward or backward)
/// is a [`TimeIssue::Jump`]. Pending a `Tuning` field.
pub const MAX_TIME_GAP_CYCLES: f64 = 10.0;

/// Whether this cycle's `time_s` fits the sequence of cycle times (checked
/// against the latest accepted time; the first cycle after [`Aes::new`] or
/// [`Aes::reset`] is always regular; a non-finite time is an
/// [`InputIssue`] instead).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TimeIssue {
    /// The time advanced by more than 0 and at most
    /// [`MAX_TIME_GAP_CYCLES`] cycles.
    None,
    /// The time did not advance (repeated, or back by at most
    /// [`MAX_TIME_GAP_CYCLES`] cycles): the cycle's inputs are stale and are
    /// treated like a perception failure (no planning, no path check; a
    /// manoeuvre continues on its verified path within the perception-loss
    /// tolerance). The reference time is kept.
    Stale,
    /// The time jumped by more than [`MAX_TIME_GAP_CYCLES`] cycles (forward:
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
    /// Index of the selected path in [`Aes::path_set`] (None: no feasible path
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
    /// Targets dropped this cycle: implausible ([`target_is_plausible`]) or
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

/// A manoeuvre being driven.
#[derive(Clone, Debug)]
struct Manoeuvre {
    /// The path, in its own road-aligned frame at its t0.
    path: Path,
    /// Pose of that frame in the odometry frame.
    frame_in_odometry: Pose2,
    /// Cycle time at the path's t0, s.
    start_time_s: f64,
    /// The drivable space, in the path's frame (the space at the trigger).
    drivable: DrivableSpace,
    /// The actuation the path was planned for.
    mode: ControlMode,
}

/// Configuration of [`Aes`] (validated once by [`Aes::new`]).
#[derive(Clone, Debug, PartialEq)]
pub struct AesConfig {
    /// The vehicle.
    pub vehicle: Vehicle,
    /// The calibration.
    pub tuning: Tuning,
    /// Actuation used for the manoeuvre.
    pub mode: ControlMode,
    /// Period of [`Aes::step`], s.
    pub cycle_dt_s: f64,
}

impl AesConfig {
    /// The standard configuration: 100 Hz, combined steering and braking.
    #[must_use]
    pub fn standard(vehicle: Vehicle, tuning: Tuning) -> Self {
        Self {
            vehicle,
            tuning,
            mode: ControlMode::Combined,
            cycle_dt_s: 0.01,
        }
    }
}

/// The AES function: configuration plus the memory carried between cycles.
///
/// All storage is inline (no heap); the struct is large (the path set, the
/// fine path and two target sets), so keep it in a `static` or on a task's
/// stack sized for it. [`core::mem::size_of::<Aes>()`] gives the figure.
#[derive(Clone, Debug)]
pub struct Aes {
    config: AesConfig,
    controller: MotionController,
    state_machine: StateMachine,
    sm_state: StateMachineState,
    controller_state: ControllerState,
    path_set: PathSet,
    evaluations: Vec<PathEvaluation, MAX_PATHS>,
    selected: Option<usize>,
    targets_scratch: TargetSet,
    manoeuvre: Option<Manoeuvre>,
    fine_path: FinePath,
    replans: u32,
    /// Latest accepted cycle time, s (None before the first cycle).
    last_time_s: Option<f64>,
    /// The braking branch's memory.
    braking_latch: BrakingLatch,
}

/// Deceleration of `path` over [τ, τ + dt], m/s² (≥ 0): its pre-braking
/// phase (scenarios 1–3), 0 where the speed is constant.
fn path_deceleration_mps2(path: &Path, tau_s: f64, dt_s: f64) -> f64 {
    if !(dt_s > 0.0) || !tau_s.is_finite() {
        return 0.0;
    }
    let v0 = path.sample_at(tau_s).speed_mps;
    let v1 = path.sample_at(tau_s + dt_s).speed_mps;
    let a = (v0 - v1) / dt_s;
    if a.is_finite() && a > 0.0 {
        a
    } else {
        0.0
    }
}

/// The actuation a manoeuvre can use with the working actuators: the
/// configured mode, Combined degraded to the remaining actuator, `None` when
/// the configured mode's actuator is faulty.
fn available_mode(configured: ControlMode, steer_ok: bool, brake_ok: bool) -> Option<ControlMode> {
    match (configured, steer_ok, brake_ok) {
        (ControlMode::Combined, true, true) => Some(ControlMode::Combined),
        (ControlMode::Combined | ControlMode::Steering, true, _) => Some(ControlMode::Steering),
        (ControlMode::Combined | ControlMode::Braking, _, true) => Some(ControlMode::Braking),
        _ => None,
    }
}

fn scenario_for(mode: ControlMode, prebraking: bool) -> Scenario {
    match (mode, prebraking) {
        (ControlMode::Steering, false) => Scenario::Steering,
        (ControlMode::Braking, false) => Scenario::Differential,
        (ControlMode::Combined, false) => Scenario::Combined,
        (ControlMode::Steering, true) => Scenario::PrebrakeSteering,
        (ControlMode::Braking, true) => Scenario::PrebrakeDifferential,
        (ControlMode::Combined, true) => Scenario::PrebrakeCombined,
    }
}

/// `pose` (of a body in frame F) applied to a point given in the body frame.
fn to_frame(pose: Pose2, x_m: f64, y_m: f64) -> (f64, f64) {
    let (s, c) = sin_cos(pose.heading_rad);
    (pose.x_m + c * x_m - s * y_m, pose.y_m + s * x_m + c * y_m)
}

/// Pose of `body` (given in the odometry frame) expressed in `frame` (also
/// given in the odometry frame): frame⁻¹ ∘ body, the paper's inverse
/// homogeneous transform.
fn relative_pose(frame: Pose2, body: Pose2) -> Pose2 {
    let (s, c) = sin_cos(frame.heading_rad);
    let dx = body.x_m - frame.x_m;
    let dy = body.y_m - frame.y_m;
    Pose2 {
        x_m: c * dx + s * dy,
        y_m: -s * dx + c * dy,
        heading_rad: wrap_angle(body.heading_rad - frame.heading_rad),
    }
}

/// Largest plausible target speed, m/s (the ego's own limit).
pub const MAX_TARGET_SPEED_MPS: f64 = 100.0;
/// Largest plausible |yaw rate| of a target, rad/s.
pub const MAX_TARGET_YAW_RATE_RADPS: f64 = 10.0;
/// Largest plausible |acceleration| of a target, m/s².
pub const MAX_TARGET_ACCEL_MPS2: f64 = 50.0;
/// Largest plausible target length or width, m.
pub const MAX_TARGET_SIZE_M: f64 = 500.0;
/// Largest plausible |x|, |y| (m) and |time| (s) of an explicit trajectory
/// point.
pub const MAX_TRAJECTORY_EXTENT: f64 = 1e4;
/// Largest |heading| accepted for the ego (odometry) and a target, rad (an
/// unwrapped heading that keeps 1.2e-10 rad resolution).
pub const MAX_HEADING_RAD: f64 = 1e6;
/// Largest |x|, |y| of the ego in the odometry frame, m.
pub const MAX_ODOMETRY_POSITION_M: f64 = 1e8;

/// Whether a (validated, hence finite) target is physically plausible:
/// |heading|, speed, |yaw rate|, |acceleration|, size and trajectory points
/// within [`MAX_HEADING_RAD`], the `MAX_TARGET_*` and
/// [`MAX_TRAJECTORY_EXTENT`] limits. An implausible target
/// is a perception fault: [`Aes::step`] ignores it and counts it in
/// [`StepOutput::dropped_targets`] (its absurd values would otherwise reach
/// the collision check, e.g. a 1e300 m box that blocks every path).
#[must_use]
pub fn target_is_plausible(tracked: &TrackedTarget) -> bool {
    let t = tracked.target();
    let within = |x: f64, limit: f64| abs(x) <= limit;
    let state_ok = within(t.heading_rad, MAX_HEADING_RAD)
        && within(t.speed_mps, MAX_TARGET_SPEED_MPS)
        && within(t.yaw_rate_radps, MAX_TARGET_YAW_RATE_RADPS)
        && within(t.accel_mps2, MAX_TARGET_ACCEL_MPS2)
        && within(t.length_m, MAX_TARGET_SIZE_M)
        && within(t.width_m, MAX_TARGET_SIZE_M);
    let prediction_ok = match tracked.prediction() {
        Prediction::Ctra => true,
        Prediction::Trajectory(trajectory) => trajectory.points().iter().all(|p| {
            within(p.time_s, MAX_TRAJECTORY_EXTENT)
                && within(p.heading_rad, MAX_HEADING_RAD)
                && within(p.x_m, MAX_TRAJECTORY_EXTENT)
                && within(p.y_m, MAX_TRAJECTORY_EXTENT)
        }),
    };
    state_ok && prediction_ok
}

/// Copies the targets of `from` (vehicle frame) into `out`, expressed in the
/// frame in which the vehicle has pose `vehicle_pose`. Targets farther than
/// `range_m` are left out; implausible ([`target_is_plausible`]) and invalid
/// ones too (counted in the second value).
fn transform_targets(
    from: &TargetSet,
    vehicle_pose: Pose2,
    range_m: f64,
    out: &mut TargetSet,
) -> (usize, usize) {
    out.clear();
    let mut dropped: usize = 0;
    for tracked in from.iter() {
        let t = tracked.target();
        if !target_is_plausible(tracked) {
            dropped = dropped.saturating_add(1);
            continue;
        }
        if !(hypot(t.x_m, t.y_m) <= range_m) {
            continue;
        }
        let (x_m, y_m) = to_frame(vehicle_pose, t.x_m, t.y_m);
        let moved = Target {
            x_m,
            y_m,
            heading_rad: t.heading_rad + vehicle_pose.heading_rad,
            ..*t
        };
        let pushed = match tracked.prediction() {
            Prediction::Ctra => out.push(moved),
            Prediction::Trajectory(trajectory) => {
                let mut points: Vec<TrajectoryPoint, MAX_PREDICTED_POINTS> = Vec::new();
                for p in trajectory.points() {
                    let (x_m, y_m) = to_frame(vehicle_pose, p.x_m, p.y_m);
                    // Same capacity as the source: cannot overflow.
                    let _ = points.push(TrajectoryPoint {
                        time_s: p.time_s,
                        x_m,
                        y_m,
                        heading_rad: p.heading_rad + vehicle_pose.heading_rad,
                    });
                }
                Trajectory::new(&points).and_then(|tr| out.push_with_trajectory(moved, tr))
            }
        };
        if pushed.is_err() {
            dropped = dropped.saturating_add(1);
        }
    }
    (out.len(), dropped)
}

fn validate_step_input(input: &StepInput) -> Result<(), AesError> {
    crate::error::check_finite("time_s", input.time_s)?;
    let e = &input.ego;
    // Odometry poses: beyond these the f64 resolution (1.5e-8 m, 1.2e-10
    // rad) is no longer enough for the frame changes.
    check_range(
        "ego.x_m",
        e.x_m,
        -MAX_ODOMETRY_POSITION_M,
        MAX_ODOMETRY_POSITION_M,
        "must be in [-1e8, 1e8] m",
    )?;
    check_range(
        "ego.y_m",
        e.y_m,
        -MAX_ODOMETRY_POSITION_M,
        MAX_ODOMETRY_POSITION_M,
        "must be in [-1e8, 1e8] m",
    )?;
    check_range(
        "ego.heading_rad",
        e.heading_rad,
        -MAX_HEADING_RAD,
        MAX_HEADING_RAD,
        "must be in [-1e6, 1e6] rad",
    )?;
    check_range(
        "ego.speed_mps",
        e.speed_mps,
        0.0,
        100.0,
        "must be in [0, 100] m/s",
    )?;
    check_range(
        "ego.yaw_rate_radps",
        e.yaw_rate_radps,
        -10.0,
        10.0,
        "must be in [-10, 10] rad/s",
    )?;
    check_range(
        "ego.accel_x_mps2",
        e.accel_x_mps2,
        -50.0,
        50.0,
        "must be in [-50, 50] m/s^2",
    )?;
    check_range(
        "ego.accel_y_mps2",
        e.accel_y_mps2,
        -50.0,
        50.0,
        "must be in [-50, 50] m/s^2",
    )?;
    check_range(
        "ego.lateral_velocity_mps",
        e.lateral_velocity_mps,
        -50.0,
        50.0,
        "must be in [-50, 50] m/s",
    )?;
    check_range(
        "heading_to_road_rad",
        input.heading_to_road_rad,
        -1.5,
        1.5,
        "must be in [-1.5, 1.5] rad",
    )?;
    check_range(
        "driver_steering_angle_rad",
        input.driver_steering_angle_rad,
        -1.5,
        1.5,
        "must be in [-1.5, 1.5] rad",
    )?;
    check_range("mu", input.mu, 0.05, 1.5, "must be in [0.05, 1.5]")?;
    Ok(())
}

impl Aes {
    /// Builds the function after validating the whole configuration.
    ///
    /// # Errors
    /// The first invalid field of the vehicle, the tuning, or `cycle_dt_s`.
    pub fn new(config: AesConfig) -> Result<Self, AesError> {
        let controller = MotionController::try_new(&config.vehicle, &config.tuning)?;
        let sm_config = StateMachineConfig::standard(config.cycle_dt_s);
        let state_machine = StateMachine::new(&sm_config)?;
        Ok(Self {
            config,
            controller,
            state_machine,
            sm_state: StateMachineState::new(),
            controller_state: ControllerState::default(),
            path_set: PathSet::new(),
            evaluations: Vec::new(),
            selected: None,
            targets_scratch: TargetSet::new(),
            manoeuvre: None,
            fine_path: FinePath::default(),
            replans: 0,
            last_time_s: None,
            braking_latch: BrakingLatch::default(),
        })
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &AesConfig {
        &self.config
    }

    /// The current state.
    #[must_use]
    pub fn state(&self) -> AesState {
        self.sm_state.state
    }

    /// The path set planned in the last cycle that planned (road-aligned
    /// frame of that cycle).
    #[must_use]
    pub fn path_set(&self) -> &PathSet {
        &self.path_set
    }

    /// The evaluations of [`Aes::path_set`], in the same order.
    #[must_use]
    pub fn evaluations(&self) -> &[PathEvaluation] {
        &self.evaluations
    }

    /// The path being driven and the pose of its frame in the odometry frame.
    #[must_use]
    pub fn active_path(&self) -> Option<(&Path, Pose2)> {
        self.manoeuvre
            .as_ref()
            .map(|m| (&m.path, m.frame_in_odometry))
    }

    /// The fine samples of the active path (empty outside regulation).
    #[must_use]
    pub fn fine_path(&self) -> &FinePath {
        &self.fine_path
    }

    /// Replans since the last reset.
    #[must_use]
    pub fn replans(&self) -> u32 {
        self.replans
    }

    /// Back to the initial memory (Off; the next enabled cycle initialises).
    pub fn reset(&mut self) {
        self.sm_state = StateMachineState::new();
        self.controller_state = ControllerState::default();
        self.path_set.clear();
        self.evaluations.clear();
        self.selected = None;
        self.targets_scratch.clear();
        self.manoeuvre = None;
        self.fine_path = FinePath::default();
        self.replans = 0;
        self.last_time_s = None;
        self.braking_latch = BrakingLatch::default();
    }

    /// Classifies `time_s` against the latest accepted time and updates it
    /// ([`TimeIssue`]). Returns the issue and whether the cycle's inputs are
    /// fresh.
    fn check_time(&mut self, time_s: f64) -> (TimeIssue, bool) {
        if !time_s.is_finite() {
            // Reported as an input issue; the reference is kept.
            return (TimeIssue::None, true);
        }
        let Some(last_s) = self.last_time_s else {
            self.last_time_s = Some(time_s);
            return (TimeIssue::None, true);
        };
        let gap_s = MAX_TIME_GAP_CYCLES * self.config.cycle_dt_s;
        let dt_s = time_s - last_s;
        if dt_s > gap_s {
            self.last_time_s = Some(time_s);
            (TimeIssue::Jump, true)
        } else if dt_s > 0.0 {
            self.last_time_s = Some(time_s);
            (TimeIssue::None, true)
        } else if dt_s >= -gap_s {
            (TimeIssue::Stale, false)
        } else {
            self.last_time_s = Some(time_s);
            (TimeIssue::Jump, false)
        }
    }

    /// Plans, evaluates and selects from the ego's current state, in the
    /// road-aligned frame at now; `targets_scratch` must hold the targets in
    /// that frame. Returns whether a feasible path was selected.
    fn plan_now(&mut self, input: &StepInput, brake_ok: bool, mode: ControlMode) -> bool {
        let tuning = &self.config.tuning;
        let ego = &input.ego;
        let brake_effectiveness = if brake_ok { 1.0 } else { 0.0 };
        let plan_input = PlanInput {
            speed_mps: ego.speed_mps,
            yaw_rate_radps: ego.yaw_rate_radps,
            heading_rad: input.heading_to_road_rad,
            road_curvature_per_m: input.drivable.road_curvature_per_m(),
            left_limit_m: input.drivable.left_limit_m(),
            right_limit_m: input.drivable.right_limit_m(),
            accel_x_mps2: ego.accel_x_mps2,
            mu_front: input.mu,
            mu_rear: input.mu,
            brake_effectiveness_front: brake_effectiveness,
            brake_effectiveness_rear: brake_effectiveness,
            scenario: scenario_for(mode, tuning.use_prebraking),
        };
        self.selected = None;
        if plan_paths(
            &self.config.vehicle,
            tuning,
            &plan_input,
            &mut self.path_set,
        )
        .is_err()
        {
            self.path_set.clear();
            self.evaluations.clear();
            return false;
        }
        if evaluate_paths(
            &self.config.vehicle,
            tuning,
            self.path_set.paths(),
            &self.targets_scratch,
            input.drivable,
            &mut self.evaluations,
        )
        .is_err()
        {
            self.evaluations.clear();
            return false;
        }
        // Only a path the controller can be given is selectable: one whose
        // fine resampling fits MAX_FINE_SAMPLES (t9 ≤ 10.23 s at 0.01 s).
        // A longer one (very low μ at high speed) would start a regulation
        // that commands nothing and aborts as a malfunction the next cycle.
        let mut selectable = self.evaluations.clone();
        for (e, path) in selectable.iter_mut().zip(self.path_set.paths()) {
            let fits = path
                .sample_count(tuning.fine_dt_s)
                .is_some_and(|n| n <= MAX_FINE_SAMPLES);
            e.feasible = e.feasible && fits;
        }
        self.selected = select_path(&selectable);
        self.selected.is_some()
    }

    /// Time to collision of the no-intervention path from the ego's current
    /// state (constant speed and curvature), against `targets_scratch` in the
    /// road-aligned frame at now.
    fn ttc_now(&self, input: &StepInput) -> f64 {
        time_to_collision_s(
            &self.config.vehicle,
            &self.config.tuning,
            input.ego.speed_mps,
            input.ego.yaw_rate_radps,
            input.heading_to_road_rad,
            input.drivable.road_curvature_per_m(),
            0.0,
            &self.targets_scratch,
        )
    }

    /// The braking facts of this cycle against `targets_scratch` (road frame
    /// at now): the threat (TTC finite), the threat at the floor speed
    /// max(v, `min_speed_mps`) that holds the braking latch, and the braking
    /// assessment ([`crate::braking`]).
    fn braking_facts(
        &self,
        input: &StepInput,
        ttc_s: f64,
        brake_ok: bool,
    ) -> (bool, bool, BrakingAssessment) {
        let threat = ttc_s.is_finite();
        let floor_mps = self.config.tuning.min_speed_mps;
        let threat_at_floor = if input.ego.speed_mps >= floor_mps {
            threat
        } else {
            time_to_collision_s(
                &self.config.vehicle,
                &self.config.tuning,
                floor_mps,
                input.ego.yaw_rate_radps,
                input.heading_to_road_rad,
                input.drivable.road_curvature_per_m(),
                0.0,
                &self.targets_scratch,
            )
            .is_finite()
        };
        let assessment = if threat || threat_at_floor {
            assess_braking(
                &self.config.vehicle,
                &self.config.tuning,
                &BrakingInput {
                    speed_mps: input.ego.speed_mps,
                    yaw_rate_radps: input.ego.yaw_rate_radps,
                    heading_rad: input.heading_to_road_rad,
                    road_curvature_per_m: input.drivable.road_curvature_per_m(),
                    accel_x_mps2: input.ego.accel_x_mps2,
                    mu: input.mu,
                    brake_ok,
                    cycle_dt_s: self.config.cycle_dt_s,
                    targets: &self.targets_scratch,
                },
            )
        } else {
            BrakingAssessment::clear(crate::braking::braking_capability_mps2(
                &self.config.vehicle,
                input.mu,
                brake_ok,
            ))
        };
        (threat, threat_at_floor, assessment)
    }

    /// Makes the selected path of this cycle the active one, with its frame
    /// at the ego's current pose turned to the road.
    fn activate_selected(&mut self, input: &StepInput, mode: ControlMode) -> bool {
        let Some(path) = self
            .selected
            .and_then(|i| self.path_set.paths().get(i))
            .copied()
        else {
            return false;
        };
        if resample_fine_into(&path, &self.config.tuning, &mut self.fine_path).is_err() {
            return false;
        }
        self.manoeuvre = Some(Manoeuvre {
            path,
            frame_in_odometry: Pose2 {
                x_m: input.ego.x_m,
                y_m: input.ego.y_m,
                heading_rad: input.ego.heading_rad - input.heading_to_road_rad,
            },
            start_time_s: input.time_s,
            drivable: input.drivable.clone(),
            mode,
        });
        true
    }

    /// One cycle of the whole pipeline (module docs). Never panics, never
    /// allocates; every output is finite (TTC/TTE may be +∞).
    pub fn step(&mut self, input: &StepInput) -> StepOutput {
        let tuning_range_m = self.config.tuning.max_target_range_m;
        let input_issue = match validate_step_input(input) {
            Ok(()) => InputIssue::None,
            Err(e) => InputIssue::Invalid(e.field()),
        };
        let inputs_ok = input_issue == InputIssue::None;
        let (time_issue, fresh) = self.check_time(input.time_s);
        // Stale inputs count as a perception failure for this cycle.
        let perception_ok = input.perception_ok && fresh;
        let brake_ok = !input.faults.brake_actuator_fault;
        let steer_ok = !input.faults.steering_actuator_fault;
        // Plan (and replan) for the actuation that still works.
        let mode = available_mode(self.config.mode, steer_ok, brake_ok);
        let mode_available = mode.is_some();
        let plan_mode = mode.unwrap_or(self.config.mode);
        let ego_pose = Pose2 {
            x_m: input.ego.x_m,
            y_m: input.ego.y_m,
            heading_rad: input.ego.heading_rad,
        };

        let mut out = StepOutput {
            state: self.sm_state.state,
            reason: TransitionReason::Initialised,
            trigger: TriggerDecision::None,
            ttc_s: f64::INFINITY,
            tte_s: f64::INFINITY,
            steering_angle_rad: 0.0,
            yaw_moment_nm: 0.0,
            brake_forces_n: [0.0; 4],
            lateral_error_m: 0.0,
            heading_error_rad: 0.0,
            replanned: false,
            started: false,
            selected_index: None,
            paths_planned: 0,
            paths_feasible: 0,
            manoeuvre_time_s: None,
            targets_in_range: 0,
            dropped_targets: 0,
            input_issue,
            active_path_invalid: false,
            active_mode: None,
            time_issue,
            deceleration_request_mps2: 0.0,
            intervention: Intervention::None,
            braking_avoids: true,
        };
        let policy = self.config.tuning.intervention_policy;
        // Braking facts of this cycle (None: no fresh world).
        let mut facts: Option<(bool, bool, BrakingAssessment)> = None;

        let mut events = Events::nominal();
        events.enable = input.enable;
        events.reset = input.reset;
        events.fatal = input.faults.fatal;
        events.perception_ok = perception_ok;
        events.driver_override = input.driver_override;
        events.system_error = !inputs_ok || !mode_available;
        events.malfunction = !inputs_ok || !mode_available || time_issue == TimeIssue::Jump;
        events.feasible_path = false;
        events.targets_available = false;

        let regulating = self.sm_state.state == AesState::InRegulation && self.manoeuvre.is_some();
        let mut planned = false;
        if self.sm_state.state == AesState::InRegulation && self.manoeuvre.is_none() {
            // Regulating without a path to drive (its resampling failed): the
            // manoeuvre cannot be completed.
            events.malfunction = true;
        }
        if inputs_ok && perception_ok {
            // Targets in the road-aligned frame at now.
            let road_pose = Pose2 {
                x_m: 0.0,
                y_m: 0.0,
                heading_rad: input.heading_to_road_rad,
            };
            let (in_range, dropped) = transform_targets(
                input.targets,
                road_pose,
                tuning_range_m,
                &mut self.targets_scratch,
            );
            out.targets_in_range = in_range;
            out.dropped_targets = dropped;
            events.targets_available = in_range > 0;

            if !regulating && self.sm_state.state.plans_paths() && in_range > 0 {
                let feasible = self.plan_now(input, brake_ok, plan_mode);
                planned = true;
                events.feasible_path = feasible;
                out.tte_s = self
                    .selected
                    .and_then(|i| self.path_set.paths().get(i))
                    .map_or(f64::INFINITY, |p| time_to_evade_s(p, &self.config.tuning));
                out.ttc_s = self.ttc_now(input);
            } else if !regulating {
                out.ttc_s = self.ttc_now(input);
            }
            if !regulating {
                let f = self.braking_facts(input, out.ttc_s, brake_ok);
                if planned {
                    let trigger = trigger_decision(out.ttc_s, out.tte_s, &self.config.tuning);
                    events.trigger = gate_trigger(policy, &f.2, trigger);
                    out.trigger = events.trigger;
                }
                facts = Some(f);
            }
        }

        if regulating {
            if let Some(m) = self.manoeuvre.as_ref() {
                let tau = input.time_s - m.start_time_s;
                events.manoeuvre_complete = !(tau < m.path.duration_s());
                if inputs_ok && perception_ok && !events.manoeuvre_complete {
                    let ego_in_path = relative_pose(m.frame_in_odometry, ego_pose);
                    let (_, dropped) = transform_targets(
                        input.targets,
                        ego_in_path,
                        tuning_range_m,
                        &mut self.targets_scratch,
                    );
                    out.dropped_targets = dropped;
                    let validity = monitor_active_tracked(
                        &m.path,
                        tau,
                        &self.config.vehicle,
                        &self.config.tuning,
                        &self.targets_scratch,
                        &m.drivable,
                        // The tracking deviation is not added: the trigger's
                        // safety margin m_s is split into the monitoring
                        // margin m_s/2 and the tracking-error bound m_s/2
                        // the controller must hold (docs/paper-notes.md,
                        // "Trigger and monitoring agree").
                        0.0,
                    );
                    // A Combined path needs both actuators: after losing one,
                    // replan with the capability of the remaining one.
                    let degraded =
                        m.mode == ControlMode::Combined && mode != Some(ControlMode::Combined);
                    events.active_path_valid = validity == PathValidity::Valid && !degraded;
                    out.active_path_invalid = !events.active_path_valid;
                }
            }
            // Targets in the road frame at now: for the TTC reported during the
            // manoeuvre (paper Fig. sim2) and for a replan.
            let road_pose = Pose2 {
                x_m: 0.0,
                y_m: 0.0,
                heading_rad: input.heading_to_road_rad,
            };
            if inputs_ok && perception_ok {
                let _ = transform_targets(
                    input.targets,
                    road_pose,
                    tuning_range_m,
                    &mut self.targets_scratch,
                );
                out.ttc_s = self.ttc_now(input);
                facts = Some(self.braking_facts(input, out.ttc_s, brake_ok));
            }
            if !events.active_path_valid {
                // Replan from the current state in the road frame at now.
                events.replan_feasible = self.plan_now(input, brake_ok, plan_mode);
                planned = true;
            }
        }

        let was_regulating = self.sm_state.state == AesState::InRegulation;
        let transition: Transition = self.state_machine.step(&mut self.sm_state, &events);
        out.state = transition.state;
        out.reason = transition.reason;
        let evasion_aborted = was_regulating && transition.state == AesState::Aborted;

        if transition.stop_manoeuvre || transition.state != AesState::InRegulation {
            self.manoeuvre = None;
            self.fine_path = FinePath::default();
        }
        if transition.start_manoeuvre {
            out.started = self.activate_selected(input, plan_mode);
            self.controller_state = ControllerState::default();
        } else if transition.replan {
            out.replanned = self.activate_selected(input, plan_mode);
            if out.replanned {
                self.replans = self.replans.saturating_add(1);
            }
        }
        if planned {
            // Counters of this cycle only (the set of an earlier cycle stays
            // available through `path_set()`).
            out.selected_index = self.selected;
            out.paths_planned = self.path_set.len();
            out.paths_feasible = self.evaluations.iter().filter(|e| e.feasible).count();
        }

        // The braking branch (crate::policy).
        let evading = self.sm_state.state == AesState::InRegulation && self.manoeuvre.is_some();
        let assessment = facts.map_or(BrakingAssessment::clear(0.0), |f| f.2);
        out.braking_avoids = assessment.braking_avoids();
        let longitudinal = decide_longitudinal(
            &mut self.braking_latch,
            &LongitudinalInput {
                policy,
                enabled: input.enable && !self.sm_state.fatal_latched,
                fresh: facts.is_some(),
                threat: facts.is_some_and(|f| f.0),
                threat_at_floor_speed: facts.is_some_and(|f| f.1),
                assessment,
                feasible_path: planned.then_some(events.feasible_path || events.replan_feasible),
                evading,
                evasion_aborted,
                driver_brake_override: input.driver_brake_override,
            },
        );
        // Wheel limits at the deceleration the request itself produces (the
        // load transfer of the braking capability's fixed point), not at
        // the measured a_x, which lags the request by the brake build-up.
        let brake_limits_at = |decel_mps2: f64| {
            wheel_force_limits_n(
                &self.config.vehicle,
                input.mu,
                -decel_mps2,
                input.ego.accel_y_mps2,
                brake_ok,
            )
        };
        if longitudinal.braking {
            out.deceleration_request_mps2 = longitudinal.deceleration_mps2;
            out.brake_forces_n = allocate_deceleration_and_yaw_moment(
                &self.config.vehicle,
                &self.config.tuning,
                longitudinal.deceleration_mps2,
                0.0,
                brake_limits_at(longitudinal.deceleration_mps2),
            )
            .forces_n;
            out.intervention = Intervention::Braking;
        } else if longitudinal.warn_to_brake || out.state == AesState::Warning {
            out.intervention = Intervention::Warning;
        }

        // Motion control. When the AES does not steer, the output is the
        // driver's measured angle; an invalid measurement (non-finite or
        // beyond the ±1.5 rad the validation accepts) gives 0.
        let driver_angle_rad = input.driver_steering_angle_rad;
        out.steering_angle_rad = if driver_angle_rad.is_finite() && abs(driver_angle_rad) <= 1.5 {
            driver_angle_rad
        } else {
            0.0
        };
        if self.sm_state.state == AesState::InRegulation {
            if let Some(m) = self.manoeuvre.as_ref() {
                let tau = input.time_s - m.start_time_s;
                out.manoeuvre_time_s = Some(if tau.is_finite() { tau } else { 0.0 });
                let control_input = ControlInput {
                    path_samples: self.fine_path.samples(),
                    ego_in_path_frame: relative_pose(m.frame_in_odometry, ego_pose),
                    speed_mps: input.ego.speed_mps,
                    lateral_velocity_mps: input.ego.lateral_velocity_mps,
                    yaw_rate_radps: input.ego.yaw_rate_radps,
                    accel_x_mps2: input.ego.accel_x_mps2,
                    accel_y_mps2: input.ego.accel_y_mps2,
                    driver_steering_angle_rad: out.steering_angle_rad,
                    mode: self.config.mode,
                    mu: input.mu,
                    dt_s: self.config.cycle_dt_s,
                    steer_actuator_ok: steer_ok,
                    brake_actuator_ok: brake_ok,
                };
                let c = self
                    .controller
                    .step(&mut self.controller_state, &control_input);
                // The AES never commands beyond ±max_road_wheel_angle_rad
                // (the controller's rate window around a measured angle
                // beyond that limit could).
                let max_rad = self.config.vehicle.max_road_wheel_angle_rad;
                out.steering_angle_rad = match c.active_mode {
                    Some(ControlMode::Steering | ControlMode::Combined) => {
                        clamp(c.steering_angle_rad, -max_rad, max_rad)
                    }
                    _ => c.steering_angle_rad,
                };
                out.yaw_moment_nm = c.yaw_moment_nm;
                out.brake_forces_n = c.brake_forces_n;
                out.lateral_error_m = c.errors.lateral_error_m;
                out.heading_error_rad = c.errors.heading_error_rad;
                out.active_mode = c.active_mode;
                // The path's pre-braking (scenarios 1–3), with the yaw
                // moment kept (allocation docs).
                let decel = if brake_ok {
                    path_deceleration_mps2(&m.path, tau, self.config.cycle_dt_s)
                } else {
                    0.0
                };
                out.intervention = Intervention::Evading;
                if decel > 0.0 && !input.driver_brake_override {
                    let alloc = allocate_deceleration_and_yaw_moment(
                        &self.config.vehicle,
                        &self.config.tuning,
                        decel,
                        c.commanded_yaw_moment_nm,
                        brake_limits_at(decel),
                    );
                    out.brake_forces_n = alloc.forces_n;
                    out.yaw_moment_nm = alloc.achieved_yaw_moment_nm;
                    out.deceleration_request_mps2 = decel;
                    out.intervention = Intervention::EvadingWithBraking;
                }
            }
        }
        out
    }
}

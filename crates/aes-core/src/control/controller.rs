//! The per-cycle motion controller (paper §IV-G, Fig. "AES control
//! architecture"): tracking errors → state feedback + feed-forward →
//! saturation → brake allocation.
//!
//! # Control law
//! ```text
//! e_ref  = [0, 0, β_ss + q·κ̇, β'·κ̇]
//! [δ_des; M_z] = K(u_g)·(e − e_ref) + [δ_ff + f_δ·κ̇; M_ff + f_M·κ̇]
//! δ_c    = δ_des + τ·δ̇_des,   δ̇_des = K_δ·(ė − ė_ref) + (l + K_us·u²)·κ̇
//! ```
//! with e the tracking errors ([`crate::control::tracking`]), K the
//! pole-placement gains ([`crate::control::gains`]) evaluated at
//! u_g = max(u, `min_speed_mps`) (below that speed the gains of
//! `min_speed_mps` are held, since they grow like 1/u²), the feed-forward,
//! the steady-state sideslip β_ss and the curvature-rate (ramp) terms
//! f, q, β' of [`crate::control::feedforward`](mod@crate::control::feedforward)
//! (paper: u = K·e + u_ff; the sideslip and ramp terms are ours).
//!
//! **Steering-actuator lag.** The steering actuator follows its command with
//! a first-order lag, δ̇ = (δ_c − δ)/τ (τ = [`Vehicle::steering_servo_lag_s`]:
//! `steering_time_constant_s`, or 2ζ/ω_n, the ramp-following lag, for a
//! second-order servo). The paper's design ignores it; with
//! τ = 0.1 s its designed poles {−4, −5} become a lightly damped pair
//! (−3.6 ± 7.5i at 65 km/h, ζ = 0.43) that the actuator's rate limit turns
//! into a growing oscillation. The command is therefore lag-compensated:
//! with z = δ − δ_des, ż = −z/τ exactly, so the 5-state loop [e; δ] has the
//! designed poles plus −1/τ. δ̇_des is evaluated from the error model
//! (ė = A·e + B·[δ, M_z] + E·[κ, κ̇]) with the **measured** road-wheel angle
//! δ (`driver_steering_angle_rad`) and this cycle's realised yaw moment.
//!
//! **Steering setpoint delay.** A command reaches the servo T_d =
//! `steering_delay_s` later, so the law acts on the error state predicted T_d
//! ahead (a model predictor): e(t + T_d) integrated from the measured e(t) by
//! the error model ė = A·e + B·[δ, M_z] + E·[κ, κ̇] (RK4, steps of at most
//! 10 ms), with the curvature a ramp from κ now to the path's own κ(t + T_d)
//! (read from the planned path, not extrapolated: an extrapolation sees the
//! dead segment's κ̇ = 0 and starts every evasion T_d late) and the
//! road-wheel angle moving from the measured one to the previous command
//! (the commands in flight), the yaw moment held at its feed-forward; the
//! feed-forward and references use the path's κ(t + T_d) and its rate there.
//! For T_d = 0 nothing changes.
//! The planner keeps the path's curvature for T_d after t0 (its dead
//! segment), so the path asks nothing the delayed car cannot do.
//!
//! # Saturation and actuator faults
//! - Steering: the command is clamped to ±`max_road_wheel_angle_rad` and to
//!   δ ± `max_road_wheel_rate_radps`·max(τ, dt) around the measured angle δ:
//!   the lagged actuator then moves at |δ_c − δ|/τ ≤ the rate limit, so the
//!   command never asks for a rate the actuator cannot realise (no growing
//!   command–actual difference, no windup).
//! - Braking: the yaw moment is allocated within the per-wheel limits
//!   μ·F_z (load transfer from the measured accelerations), capped by the
//!   actuator ([`crate::control::allocation`]); `yaw_moment_nm` is the moment
//!   actually realised.
//! - Yaw-rate envelope: while the measured |r| exceeds μg/u the yaw moment
//!   may not turn the car further (a stabilising moment on the outer front
//!   wheel instead) and the steering may only unwind
//!   ([`crate::control::yaw_guard`]); inside it the law above is unchanged.
//! - In [`ControlMode::Braking`] (and whenever the AES does not steer) the
//!   steering output is the driver's measured angle, passed through; it is the
//!   disturbance the braking feed-forward compensates.
//! - A faulty actuator gets a zero command (no steering overlay: the driver's
//!   angle is passed through; zero brake forces), and the remaining actuator
//!   takes over with the gains of its own mode, so the closed loop keeps its
//!   designed poles: Combined → Steering (brakes faulty) or Braking (steering
//!   faulty); Steering → Braking; Braking → Steering. With neither actuator
//!   the controller is passive (`active_mode` is `None`).
//! - Invalid inputs (non-finite, no usable path, dt ≤ 0): steering held at the
//!   previous command (or the driver's angle when the AES does not steer),
//!   zero brake forces, `fault` names the input. Every output is finite for
//!   every input.

use super::allocation::{allocate_brakes, allocate_brakes_with_front_share, wheel_force_limits_n};
use super::feedforward::{feedforward, ramp_feedforward, steady_state_sideslip_rad};
use super::gains::lateral_gains;
use super::model::error_model;
use super::tracking::{tracking_errors, Pose2, TrackingErrors};
use super::yaw_guard::{
    guard_steering_rad, guard_yaw_moment_nm, yaw_rate_envelope_radps, yaw_rate_excess_radps,
};
use super::ControlMode;
use crate::error::{check_positive, AesError};
use crate::math::clamp;
use crate::path::PathSample;
use crate::tuning::Tuning;
use crate::vehicle::Vehicle;

/// Time constant τ of the first-order steering actuator lag of
/// [`Vehicle::passenger_car`], s.
///
/// The controller does not use it: it compensates the vehicle's own
/// steering lag, [`Vehicle::steering_servo_lag_s`], from the field
/// [`Vehicle::steering_time_constant_s`] (0.1 s for the preset).
#[deprecated(
    since = "0.1.0",
    note = "a field now: use `Vehicle::steering_time_constant_s` (0.1 s for `Vehicle::passenger_car()`)"
)]
pub const STEERING_ACTUATOR_TIME_CONSTANT_S: f64 = 0.1;

/// Longest RK4 step of the delay predictor, s.
const PREDICTION_STEP_S: f64 = 0.01;
/// Most RK4 steps of the delay predictor (0.5 s of validated delay / 10 ms).
const PREDICTION_MAX_STEPS: u32 = 50;

/// Error state predicted `horizon_s` ahead by the error model (see the
/// module docs): the curvature continued as κ + κ̇·t, the road-wheel angle
/// moving linearly from `delta_now` to `delta_then`, the yaw moment held.
fn predict_errors(
    model: &super::model::ErrorModel,
    errors: [f64; 4],
    curvature: [f64; 2],
    delta_now: f64,
    delta_then: f64,
    yaw_moment_nm: f64,
    horizon_s: f64,
) -> [f64; 4] {
    if !(horizon_s > 0.0) {
        return errors;
    }
    let mut steps: u32 = 1;
    while f64::from(steps) * PREDICTION_STEP_S < horizon_s && steps < PREDICTION_MAX_STEPS {
        steps = steps.saturating_add(1);
    }
    let h = horizon_s / f64::from(steps);
    let [kappa, kappa_dot] = curvature;
    let f = |t: f64, e: [f64; 4]| {
        let w = t / horizon_s;
        model.derivative(
            e,
            [delta_now + (delta_then - delta_now) * w, yaw_moment_nm],
            [kappa + kappa_dot * t, kappa_dot],
        )
    };
    let axpy = |e: [f64; 4], k: [f64; 4], c: f64| {
        [
            e[0] + c * k[0],
            e[1] + c * k[1],
            e[2] + c * k[2],
            e[3] + c * k[3],
        ]
    };
    let mut e = errors;
    for i in 0..steps {
        let t = f64::from(i) * h;
        let k1 = f(t, e);
        let k2 = f(t + 0.5 * h, axpy(e, k1, 0.5 * h));
        let k3 = f(t + 0.5 * h, axpy(e, k2, 0.5 * h));
        let k4 = f(t + h, axpy(e, k3, h));
        for j in 0..4 {
            if let (Some(x), Some(a), Some(b), Some(c), Some(d)) =
                (e.get_mut(j), k1.get(j), k2.get(j), k3.get(j), k4.get(j))
            {
                *x += h / 6.0 * (a + 2.0 * b + 2.0 * c + d);
            }
        }
    }
    e
}

/// The path's curvature and its time rate `delay_s` after the reference
/// point of `errors` along `samples` (linear between samples, as the
/// tracking interpolates), 1/m and 1/(m·s): the curvature the car must
/// have when a command issued now reaches the servo. Beyond the last sample
/// (or with no usable sample) the last one's curvature, rate 0; before the
/// search finds the time, the tracking's own κ (extrapolated `kappa_dot`).
/// The search starts at the reference point's sample and stops at the
/// first sample at or past the time: T_d/(sample step) + 1 samples (the
/// delay is validated ≤ 0.5 s), never more than the slice holds.
fn curvature_ahead(
    samples: &[PathSample],
    errors: &TrackingErrors,
    delay_s: f64,
    kappa_dot: f64,
) -> (f64, f64) {
    let fallback = (errors.path_curvature_per_m + kappa_dot * delay_s, kappa_dot);
    let target = errors.path_time_s + delay_s;
    if !target.is_finite() {
        return fallback;
    }
    let start = errors.sample_index;
    let mut previous: Option<&PathSample> = None;
    for sample in samples.iter().skip(start) {
        if let Some(a) = previous {
            if sample.time_s >= target {
                let span = sample.time_s - a.time_s;
                if !(span > 0.0) {
                    return (sample.curvature_per_m, 0.0);
                }
                let w = clamp((target - a.time_s) / span, 0.0, 1.0);
                let rate = (sample.curvature_per_m - a.curvature_per_m) / span;
                return (
                    a.curvature_per_m + w * (sample.curvature_per_m - a.curvature_per_m),
                    rate,
                );
            }
        }
        previous = Some(sample);
    }
    match previous {
        Some(last) if last.time_s <= target => (last.curvature_per_m, 0.0),
        _ => fallback,
    }
}

/// The motion controller: a view of the validated vehicle and tuning it
/// controls with (borrowed, never copied: the configuration lives in one
/// place, e.g. [`crate::aes::AesConfig`]); its memory is a separate
/// [`ControllerState`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MotionController<'c> {
    vehicle: &'c Vehicle,
    tuning: &'c Tuning,
}

/// State carried from one cycle to the next.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ControllerState {
    /// Road-wheel angle output of the previous step, rad.
    pub previous_steering_angle_rad: f64,
    /// `false` until the first step (which then starts from the measured
    /// angle).
    pub initialised: bool,
}

impl ControllerState {
    /// A fresh state: the first step starts from the measured steering angle.
    #[must_use]
    pub const fn new() -> Self {
        Self {
            previous_steering_angle_rad: 0.0,
            initialised: false,
        }
    }
}

/// Measurements and commands of one control cycle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlInput<'a> {
    /// The selected path on the fine grid, in the trigger frame.
    pub path_samples: &'a [PathSample],
    /// Ego pose (CoG) in the trigger frame.
    pub ego_in_path_frame: Pose2,
    /// Longitudinal speed u, m/s (≥ 0).
    pub speed_mps: f64,
    /// Lateral velocity v_y of the CoG in the vehicle frame, m/s, left positive.
    pub lateral_velocity_mps: f64,
    /// Yaw rate r, rad/s, left positive.
    pub yaw_rate_radps: f64,
    /// Measured longitudinal acceleration, m/s² (braking < 0), for load transfer.
    pub accel_x_mps2: f64,
    /// Measured lateral acceleration, m/s² (left > 0), for load transfer.
    pub accel_y_mps2: f64,
    /// Measured (actual) road-wheel angle, rad: the steering actuator's
    /// output while the AES steers (used by the lag compensation), the
    /// driver's angle when it does not.
    pub driver_steering_angle_rad: f64,
    /// Requested actuator combination.
    pub mode: ControlMode,
    /// Estimated tyre–road friction coefficient μ.
    pub mu: f64,
    /// Time since the previous step, s (> 0).
    pub dt_s: f64,
    /// The steering actuator is available.
    pub steer_actuator_ok: bool,
    /// The brake actuators are available.
    pub brake_actuator_ok: bool,
}

/// Commands and diagnostics of one control cycle. Every field is finite.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct ControlOutput {
    /// Road-wheel angle command, rad (saturated; the driver's angle when the
    /// AES does not steer).
    pub steering_angle_rad: f64,
    /// Yaw moment realised by `brake_forces_n`, N·m, left positive.
    pub yaw_moment_nm: f64,
    /// Yaw moment the control law asked for, N·m (before allocation; beyond
    /// the yaw-rate envelope the guarded moment, [`crate::control::yaw_guard`]).
    pub commanded_yaw_moment_nm: f64,
    /// Brake-force magnitudes [fl, fr, rl, rr], N.
    pub brake_forces_n: [f64; 4],
    /// The tracking errors used (default when `fault` is set).
    pub errors: TrackingErrors,
    /// Feed-forward (δ_ff, M_ff), rad and N·m.
    pub feedforward: (f64, f64),
    /// Steady-state sideslip β_ss subtracted from ψ_e, rad.
    pub sideslip_compensation_rad: f64,
    /// Gains used, K (2×4).
    pub gains: [[f64; 4]; 2],
    /// The mode actually run after actuator faults, `None` when passive.
    pub active_mode: Option<ControlMode>,
    /// The steering command was clamped by the angle or rate limit.
    pub saturated_steering: bool,
    /// The brake allocation could not realise the commanded yaw moment.
    pub saturated_brakes: bool,
    /// Why the step fell back to the safe output, if it did.
    pub fault: Option<AesError>,
}

/// The mode that runs with the available actuators (see the module docs).
#[must_use]
pub fn active_mode(requested: ControlMode, steer_ok: bool, brake_ok: bool) -> Option<ControlMode> {
    match (requested, steer_ok, brake_ok) {
        (ControlMode::Combined, true, true) => Some(ControlMode::Combined),
        (ControlMode::Steering, true, _) | (_, true, false) => Some(ControlMode::Steering),
        (ControlMode::Braking, _, true) | (_, false, true) => Some(ControlMode::Braking),
        (_, false, false) => None,
    }
}

fn finite_or(x: f64, fallback: f64) -> f64 {
    if x.is_finite() {
        x
    } else {
        fallback
    }
}

fn dot(k: &[f64; 4], e: &[f64; 4]) -> f64 {
    k.iter().zip(e).map(|(a, b)| a * b).sum()
}

impl<'c> MotionController<'c> {
    /// Builds the controller after validating `vehicle` and `tuning`.
    ///
    /// # Errors
    /// The first invalid field of either (see [`Vehicle::validate`],
    /// [`Tuning::validate`]), or the mode whose gains do not exist at
    /// `min_speed_mps` (never for validated inputs).
    pub fn try_new(vehicle: &'c Vehicle, tuning: &'c Tuning) -> Result<Self, AesError> {
        vehicle.validate()?;
        tuning.validate()?;
        for mode in [
            ControlMode::Steering,
            ControlMode::Braking,
            ControlMode::Combined,
        ] {
            lateral_gains(
                vehicle,
                tuning.min_speed_mps,
                tuning.controller_poles_per_s,
                mode,
                tuning.combined_brake_share,
            )?;
        }
        Ok(Self::from_validated(vehicle, tuning))
    }

    /// The controller on a `vehicle` and `tuning` that [`Self::try_new`]
    /// has accepted before (e.g. once, when the configuration was built):
    /// no check, no cost. With an unvalidated configuration every output is
    /// still finite (the safe output with `fault` set) but not meaningful.
    #[must_use]
    pub const fn from_validated(vehicle: &'c Vehicle, tuning: &'c Tuning) -> Self {
        Self { vehicle, tuning }
    }

    /// The vehicle parameters.
    #[must_use]
    pub fn vehicle(&self) -> &'c Vehicle {
        self.vehicle
    }

    /// The tuning.
    #[must_use]
    pub fn tuning(&self) -> &'c Tuning {
        self.tuning
    }

    /// K (2×4) at `speed_mps` for `mode`, held at `min_speed_mps` below it.
    ///
    /// # Errors
    /// `speed_mps` not finite.
    pub fn gains(&self, speed_mps: f64, mode: ControlMode) -> Result<[[f64; 4]; 2], AesError> {
        crate::error::check_finite("speed_mps", speed_mps)?;
        let u_g = speed_mps.max(self.tuning.min_speed_mps);
        lateral_gains(
            self.vehicle,
            u_g,
            self.tuning.controller_poles_per_s,
            mode,
            self.tuning.combined_brake_share,
        )
    }

    /// One control cycle: errors, control law, saturation, allocation (see the
    /// module docs). Never fails and never returns a non-finite value; invalid
    /// inputs give the safe output with `fault` set. While the AES steers
    /// (`active_mode` Steering or Combined) the returned command is within
    /// ±`max_road_wheel_angle_rad` even when the safe output holds a
    /// previous or measured angle beyond it; `state` keeps the angle before
    /// that final clamp.
    pub fn step(&self, state: &mut ControllerState, input: &ControlInput) -> ControlOutput {
        let measured = input.driver_steering_angle_rad;
        let previous = if state.initialised && state.previous_steering_angle_rad.is_finite() {
            state.previous_steering_angle_rad
        } else {
            finite_or(measured, 0.0)
        };
        let mode = active_mode(input.mode, input.steer_actuator_ok, input.brake_actuator_ok);
        let out = match self.compute(input, mode, previous) {
            Ok(out) => out,
            Err(fault) => Self::safe_output(mode, previous, measured, fault),
        };
        state.previous_steering_angle_rad = out.steering_angle_rad;
        state.initialised = true;
        let max_rad = self.vehicle.max_road_wheel_angle_rad;
        let steering_angle_rad = match out.active_mode {
            Some(ControlMode::Steering | ControlMode::Combined) => {
                clamp(out.steering_angle_rad, -max_rad, max_rad)
            }
            _ => out.steering_angle_rad,
        };
        ControlOutput {
            steering_angle_rad,
            ..out
        }
    }

    /// Hold the steering (or pass the driver's angle through when the AES
    /// does not steer), release the brakes.
    fn safe_output(
        mode: Option<ControlMode>,
        previous: f64,
        measured: f64,
        fault: AesError,
    ) -> ControlOutput {
        let steering = match mode {
            Some(ControlMode::Steering | ControlMode::Combined) => previous,
            _ => finite_or(measured, previous),
        };
        ControlOutput {
            steering_angle_rad: steering,
            active_mode: mode,
            fault: Some(fault),
            ..ControlOutput::default()
        }
    }

    fn compute(
        &self,
        input: &ControlInput,
        mode: Option<ControlMode>,
        previous: f64,
    ) -> Result<ControlOutput, AesError> {
        let v = self.vehicle;
        let dt = check_positive("dt_s", input.dt_s)?;
        let errors = tracking_errors(
            input.path_samples,
            input.ego_in_path_frame,
            input.speed_mps,
            input.lateral_velocity_mps,
            input.yaw_rate_radps,
        )?;
        let Some(mode) = mode else {
            // Passive: no actuator. The driver keeps the wheel.
            return Ok(ControlOutput {
                steering_angle_rad: finite_or(input.driver_steering_angle_rad, previous),
                errors,
                ..ControlOutput::default()
            });
        };
        let u = input.speed_mps;
        let u_g = u.max(self.tuning.min_speed_mps);
        let kappa_dot = errors.path_curvature_rate_per_m_s;
        let e_measured = [
            errors.lateral_error_m,
            errors.lateral_error_rate_mps,
            errors.heading_error_rad,
            errors.heading_error_rate_radps,
        ];
        // Setpoint delay: act on the error state T_d ahead (module docs).
        let delay = match mode {
            ControlMode::Steering | ControlMode::Combined => v.steering_delay_s,
            ControlMode::Braking => 0.0,
        };
        let (kappa, kappa_dot, e_raw) = if delay > 0.0 {
            let kappa_now = errors.path_curvature_per_m;
            let measured = finite_or(input.driver_steering_angle_rad, previous);
            let ff_now = feedforward(v, u, kappa_now, mode, measured)?;
            let em = error_model(v, u_g)?;
            // The path's own curvature T_d ahead (it is planned: no need
            // to extrapolate the present one; extrapolating would see the
            // dead segment's κ̇ = 0 and start the ramp T_d late).
            let (kappa_ahead, kappa_dot_ahead) =
                curvature_ahead(input.path_samples, &errors, delay, kappa_dot);
            let predicted = predict_errors(
                &em,
                e_measured,
                [kappa_now, (kappa_ahead - kappa_now) / delay],
                measured,
                previous,
                ff_now.1,
                delay,
            );
            (kappa_ahead, kappa_dot_ahead, predicted)
        } else {
            (errors.path_curvature_per_m, kappa_dot, e_measured)
        };
        let ff = feedforward(v, u, kappa, mode, input.driver_steering_angle_rad)?;
        let ramp = ramp_feedforward(v, u_g, mode)?;
        let beta = steady_state_sideslip_rad(v, u, kappa, ff.1);
        let k = self.gains(u, mode)?;
        // Reference of the errors: the steady sideslip plus the ramp terms.
        let e_ref = [
            0.0,
            0.0,
            beta + ramp.heading_per_curvature_rate * kappa_dot,
            ramp.sideslip_per_curvature * kappa_dot,
        ];
        let e = [
            e_raw[0] - e_ref[0],
            e_raw[1] - e_ref[1],
            e_raw[2] - e_ref[2],
            e_raw[3] - e_ref[3],
        ];
        let [k_delta, k_m] = k;
        let delta_ff = ff.0 + ramp.steering_per_curvature_rate * kappa_dot;
        let m_ff = ff.1 + ramp.yaw_moment_per_curvature_rate * kappa_dot;
        let delta_des = delta_ff + dot(&k_delta, &e);
        let m_raw = m_ff + dot(&k_m, &e);

        // Combined mode: the part of δ_des the steering cannot reach this
        // cycle (angle limit, or beyond δ ± R·τ of the measured angle) is
        // handed to the brakes as its direct yaw-moment equivalent a·C_f·Δδ
        // (the normalisation of the combined input, see `gains`).
        let shortfall = match mode {
            ControlMode::Combined => {
                let measured = finite_or(input.driver_steering_angle_rad, previous);
                let window = v.max_road_wheel_rate_radps * v.steering_servo_lag_s().max(dt);
                let max = v.max_road_wheel_angle_rad;
                let reachable = clamp(
                    clamp(delta_des, measured - window, measured + window),
                    -max,
                    max,
                );
                delta_des - reachable
            }
            ControlMode::Steering | ControlMode::Braking => 0.0,
        };
        let commanded_moment = match mode {
            ControlMode::Steering => 0.0,
            ControlMode::Braking => m_raw,
            ControlMode::Combined => {
                m_raw + v.cog_to_front_axle_m * v.cornering_stiffness_front_n_per_rad * shortfall
            }
        };
        let limits = wheel_force_limits_n(
            v,
            input.mu,
            input.accel_x_mps2,
            input.accel_y_mps2,
            input.brake_actuator_ok,
        );
        // The yaw-rate envelope (ESC-like guard, `yaw_guard`): beyond
        // r_env = μg/u no moment that turns the car further, a stabilising
        // one on the outer front wheel instead.
        let envelope = yaw_rate_envelope_radps(input.mu, u, self.tuning.min_speed_mps);
        let excess = yaw_rate_excess_radps(input.yaw_rate_radps, envelope);
        let (commanded_moment, alloc) = match mode {
            ControlMode::Braking | ControlMode::Combined if excess != 0.0 => {
                let (assisting, stabilising) =
                    guard_yaw_moment_nm(commanded_moment, excess, v.yaw_inertia_kgm2);
                let guarded = assisting + stabilising;
                (
                    guarded,
                    allocate_brakes_with_front_share(v, 1.0, guarded, limits),
                )
            }
            _ => (
                commanded_moment,
                allocate_brakes(v, self.tuning, commanded_moment, limits),
            ),
        };

        let (steering, saturated_steering) = match mode {
            ControlMode::Braking => (ff.0, false),
            ControlMode::Steering | ControlMode::Combined => {
                // Lag compensation: δ_c = δ_des + τ·δ̇_des, with δ̇_des from the
                // error model (measured angle, realised yaw moment).
                let measured = finite_or(input.driver_steering_angle_rad, previous);
                let em = error_model(v, u_g)?;
                let e_dot = em.derivative(
                    e_raw,
                    [measured, alloc.achieved_yaw_moment_nm],
                    [kappa, kappa_dot],
                );
                let e_ref_dot = [0.0, 0.0, ramp.sideslip_per_curvature * kappa_dot, 0.0];
                let de_dot = [
                    e_dot[0] - e_ref_dot[0],
                    e_dot[1] - e_ref_dot[1],
                    e_dot[2] - e_ref_dot[2],
                    e_dot[3] - e_ref_dot[3],
                ];
                let delta_ss_slope = v.wheelbase_m() + v.understeer_gradient_rad_per_mps2() * u * u;
                let delta_des_dot = dot(&k_delta, &de_dot) + delta_ss_slope * kappa_dot;
                let tau = v.steering_servo_lag_s();
                let delta_raw = delta_des + tau * delta_des_dot;
                let max = v.max_road_wheel_angle_rad;
                // The actuator moves at (δ_c − δ)/τ: keep that within its rate.
                let window = v.max_road_wheel_rate_radps * tau.max(dt);
                // The rate window around the measured angle first, then the
                // angle limit: the command stays within ±max even when the
                // measured angle is beyond it (a driver or a glitch).
                let limited = guard_steering_rad(
                    clamp(
                        clamp(delta_raw, measured - window, measured + window),
                        -max,
                        max,
                    ),
                    measured,
                    excess,
                );
                (limited, limited != delta_raw)
            }
        };
        let out = ControlOutput {
            steering_angle_rad: steering,
            yaw_moment_nm: alloc.achieved_yaw_moment_nm,
            commanded_yaw_moment_nm: commanded_moment,
            brake_forces_n: alloc.forces_n,
            errors,
            feedforward: ff,
            sideslip_compensation_rad: beta,
            gains: k,
            active_mode: Some(mode),
            saturated_steering,
            saturated_brakes: alloc.saturated,
            fault: None,
        };
        let finite = [
            out.steering_angle_rad,
            out.yaw_moment_nm,
            out.commanded_yaw_moment_nm,
            out.feedforward.0,
            out.feedforward.1,
        ]
        .iter()
        .chain(&out.brake_forces_n)
        .chain(out.gains.iter().flatten())
        .all(|x| x.is_finite());
        if finite {
            Ok(out)
        } else {
            Err(AesError::Infeasible {
                field: "speed_mps",
                reason: "the control law overflowed",
            })
        }
    }
}

#[cfg(test)]
#[allow(clippy::arithmetic_side_effects, clippy::needless_range_loop)]
mod tests {
    use super::*;

    #[test]
    fn active_mode_degrades_to_the_remaining_actuator() {
        use ControlMode::*;
        assert_eq!(active_mode(Combined, true, true), Some(Combined));
        assert_eq!(active_mode(Combined, false, true), Some(Braking));
        assert_eq!(active_mode(Combined, true, false), Some(Steering));
        assert_eq!(active_mode(Steering, true, false), Some(Steering));
        assert_eq!(active_mode(Steering, false, true), Some(Braking));
        assert_eq!(active_mode(Braking, true, true), Some(Braking));
        assert_eq!(active_mode(Braking, true, false), Some(Steering));
        for m in [Combined, Steering, Braking] {
            assert_eq!(active_mode(m, false, false), None);
        }
    }

    #[test]
    fn invalid_configuration_is_refused() {
        let mut v = Vehicle::passenger_car();
        v.mass_kg = f64::NAN;
        assert_eq!(
            MotionController::try_new(&v, &Tuning::standard())
                .unwrap_err()
                .field(),
            "mass_kg"
        );
        let mut t = Tuning::standard();
        t.combined_brake_share = 2.0;
        assert_eq!(
            MotionController::try_new(&Vehicle::passenger_car(), &t)
                .unwrap_err()
                .field(),
            "combined_brake_share"
        );
    }

    #[test]
    fn gains_are_held_below_min_speed() {
        let (v, t) = (Vehicle::passenger_car(), Tuning::standard());
        let c = MotionController::try_new(&v, &t).unwrap();
        let min = c.tuning().min_speed_mps;
        let at_min = c.gains(min, ControlMode::Steering).unwrap();
        assert_eq!(c.gains(0.0, ControlMode::Steering).unwrap(), at_min);
        assert_eq!(c.gains(0.5 * min, ControlMode::Steering).unwrap(), at_min);
        assert_ne!(c.gains(2.0 * min, ControlMode::Steering).unwrap(), at_min);
    }
}

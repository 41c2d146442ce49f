//! Invariants of one [`Aes::step`](aes_core::aes::Aes::step) cycle, checked
//! on every output of the fuzz harness and of the property tests.
//!
//! Used by the fuzz harness (`aes-fuzz`), the closed-loop [`harness`] of
//! the core's robustness tests, and (restated in Python) by
//! `tests/test_safety_step.py`.
//!
//! [`harness`]: crate::harness
//!
//! The checks are statements about the physics and the safety policy, not
//! about the implementation:
//!
//! - every command is finite; TTC and TTE are `+∞` or finite and ≥ 0;
//! - brake forces are ≥ 0 and within the per-wheel limits μ·F_z (load
//!   transfer from the measured accelerations), capped by the actuator; in
//!   the braking branch outside regulation, equal left and right, each axle
//!   within the sum of its wheels' limits; the reported yaw moment is the
//!   moment of those forces;
//! - the AES steers only within ±`max_road_wheel_angle_rad`, and its command
//!   stays within `max_road_wheel_rate_radps`·max(τ, Δt) of the measured angle
//!   (the actuator then moves at most at its rate limit, see
//!   `control::controller`);
//! - when the AES does not steer, the steering output is the driver's
//!   measured angle (0 when that measurement is invalid);
//! - nothing is commanded outside `InRegulation`, with a faulty actuator, with
//!   an invalid input, against the driver, with the function off or after a
//!   fatal fault;
//! - a regulation is entered only from Monitoring or Warning with the
//!   trigger's Regulation or TooLate decision;
//! - paths are planned only from a planning state with valid, fresh inputs
//!   and working perception; a time jump ends a manoeuvre, a stale or
//!   jumping cycle starts or replans nothing;
//! - the counters are consistent with the capacities.

use aes_core::aes::{AesConfig, InputIssue, StepInput, StepOutput, TimeIssue};
use aes_core::control::allocation::yaw_moment_of_forces_nm;
use aes_core::control::{wheel_force_limits_n, ControlMode};
use aes_core::limits::MAX_PATHS;
use aes_core::policy::Intervention;
use aes_core::state_machine::AesState;
use aes_core::trigger::TriggerDecision;
use std::format;
use std::string::String;

/// Largest |driver_steering_angle_rad| the step accepts, rad.
pub const DRIVER_ANGLE_LIMIT_RAD: f64 = 1.5;

/// The steering output expected when the AES does not steer: the measured
/// angle when it is a valid measurement, else 0.
#[must_use]
pub fn passthrough_angle_rad(measured_rad: f64) -> f64 {
    if measured_rad.is_finite() && measured_rad.abs() <= DRIVER_ANGLE_LIMIT_RAD {
        measured_rad
    } else {
        0.0
    }
}

/// Whether every per-cycle float that `Aes::step` validates is finite (a
/// necessary condition for [`InputIssue::None`]).
#[must_use]
pub fn validated_floats_finite(input: &StepInput) -> bool {
    let e = &input.ego;
    [
        input.time_s,
        e.x_m,
        e.y_m,
        e.heading_rad,
        e.speed_mps,
        e.yaw_rate_radps,
        e.accel_x_mps2,
        e.accel_y_mps2,
        e.lateral_velocity_mps,
        input.heading_to_road_rad,
        input.driver_steering_angle_rad,
        input.mu,
    ]
    .iter()
    .all(|x| x.is_finite())
}

/// What the previous cycle left for the checks across cycles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Previous {
    /// State after the previous cycle.
    pub state: AesState,
}

impl Default for Previous {
    fn default() -> Self {
        Self {
            state: AesState::Off,
        }
    }
}

fn steers(mode: Option<ControlMode>) -> bool {
    matches!(mode, Some(ControlMode::Steering | ControlMode::Combined))
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + scale.abs())
}

/// Checks one cycle: `out = aes.step(input)` with `config` the AES's
/// configuration and `previous` the state before this cycle. Returns the
/// first violated invariant, described.
///
/// # Errors
/// The description of the first violation.
#[allow(clippy::too_many_lines)]
pub fn check_step(
    config: &AesConfig,
    input: &StepInput,
    out: &StepOutput,
    previous: Previous,
) -> Result<(), String> {
    let v = &config.vehicle;
    let regulating = out.state == AesState::InRegulation;

    // Finite commands and diagnostics.
    let finite = [
        ("steering_angle_rad", out.steering_angle_rad),
        ("yaw_moment_nm", out.yaw_moment_nm),
        ("lateral_error_m", out.lateral_error_m),
        ("heading_error_rad", out.heading_error_rad),
    ];
    for (name, x) in finite {
        if !x.is_finite() {
            return Err(format!("{name} = {x} is not finite"));
        }
    }
    for (i, f) in out.brake_forces_n.iter().enumerate() {
        if !f.is_finite() || *f < 0.0 {
            return Err(format!("brake_forces_n[{i}] = {f} (must be finite, >= 0)"));
        }
    }
    for (name, x) in [("ttc_s", out.ttc_s), ("tte_s", out.tte_s)] {
        if x.is_nan() || x < 0.0 {
            return Err(format!("{name} = {x} (must be +inf or finite >= 0)"));
        }
    }
    if let Some(tau) = out.manoeuvre_time_s {
        if !tau.is_finite() {
            return Err(format!("manoeuvre_time_s = {tau} is not finite"));
        }
    }

    // Brake forces within the per-wheel limits; moment of those forces.
    let any_brake = out.brake_forces_n.iter().any(|f| *f != 0.0);
    if any_brake {
        let limits = wheel_force_limits_n(
            v,
            input.mu,
            input.ego.accel_x_mps2,
            input.ego.accel_y_mps2,
            !input.faults.brake_actuator_fault,
        );
        let above = |f: f64, lim: f64| f > lim * (1.0 + 1e-12) + 1e-9;
        if !regulating && out.intervention == Intervention::Braking {
            // The braking branch: equal forces left and right (no yaw
            // moment), each axle within the sum of its two wheels' limits
            // (in a bend the inner wheel may be asked more than its own
            // μ·F_z, the ABS holds it at its peak; aes/emergency.rs).
            let [fl, fr, rl, rr] = out.brake_forces_n;
            let [lfl, lfr, lrl, lrr] = limits;
            if fl != fr || rl != rr {
                return Err(format!(
                    "braking branch with unequal forces left and right {:?}",
                    out.brake_forces_n
                ));
            }
            for (axle, sum, lim) in [("front", fl + fr, lfl + lfr), ("rear", rl + rr, lrl + lrr)] {
                if above(sum, lim) {
                    return Err(format!(
                        "{axle} axle brake force {sum} N above its wheels' limits {lim} N"
                    ));
                }
            }
        } else {
            for (i, (f, lim)) in out.brake_forces_n.iter().zip(limits).enumerate() {
                if above(*f, lim) {
                    return Err(format!(
                        "brake_forces_n[{i}] = {f} N above its limit {lim} N"
                    ));
                }
            }
        }
    }
    let moment = yaw_moment_of_forces_nm(v, out.brake_forces_n);
    if !close(out.yaw_moment_nm, moment, moment) {
        return Err(format!(
            "yaw_moment_nm = {} but the forces {:?} give {moment}",
            out.yaw_moment_nm, out.brake_forces_n
        ));
    }

    // Steering: within the angle and rate limits when the AES steers, the
    // driver's angle otherwise.
    let measured = input.driver_steering_angle_rad;
    if regulating && steers(out.active_mode) {
        let max = v.max_road_wheel_angle_rad;
        if out.steering_angle_rad.abs() > max + 1e-12 {
            return Err(format!(
                "steering command {} beyond max_road_wheel_angle_rad {max}",
                out.steering_angle_rad
            ));
        }
        if measured.abs() <= max {
            let window =
                v.max_road_wheel_rate_radps * v.steering_servo_lag_s().max(config.cycle_dt_s);
            if (out.steering_angle_rad - measured).abs() > window + 1e-9 {
                return Err(format!(
                    "steering command {} more than {window} rad from the measured {measured}",
                    out.steering_angle_rad
                ));
            }
        }
    } else {
        let expected = passthrough_angle_rad(measured);
        if out.steering_angle_rad.to_bits() != expected.to_bits() {
            return Err(format!(
                "not steering ({:?}, {:?}) but steering_angle_rad = {} instead of the driver's {expected}",
                out.state, out.active_mode, out.steering_angle_rad
            ));
        }
    }

    // Nothing commanded when the AES must not act: outside regulation the
    // brakes act only as the emergency policy's braking branch (a
    // deceleration request, no yaw moment; never against the driver's brake
    // override, never switched off or after a fatal fault).
    if !regulating {
        let braking_branch = out.intervention == Intervention::Braking
            && out.deceleration_request_mps2 > 0.0
            && !input.driver_brake_override
            && input.enable
            && !input.faults.fatal;
        if (any_brake && !braking_branch) || out.yaw_moment_nm != 0.0 {
            return Err(format!(
                "brakes applied in {:?} ({:?})",
                out.state, out.intervention
            ));
        }
        if out.active_mode.is_some() || out.manoeuvre_time_s.is_some() {
            return Err(format!(
                "a controller mode or manoeuvre time in {:?}",
                out.state
            ));
        }
        if out.lateral_error_m != 0.0 || out.heading_error_rad != 0.0 {
            return Err(format!("tracking errors reported in {:?}", out.state));
        }
        if out.started || out.replanned {
            return Err(format!("started/replanned reported in {:?}", out.state));
        }
    } else {
        let why_not = if out.input_issue != InputIssue::None {
            Some("an invalid input")
        } else if !validated_floats_finite(input) {
            Some("a non-finite input not reported")
        } else if input.driver_override {
            Some("the driver's override")
        } else if !input.enable {
            Some("the function switched off")
        } else if input.faults.fatal {
            Some("a fatal fault")
        } else {
            let steer_ok = !input.faults.steering_actuator_fault;
            let brake_ok = !input.faults.brake_actuator_fault;
            let available = match config.mode {
                ControlMode::Steering => steer_ok,
                ControlMode::Braking => brake_ok,
                ControlMode::Combined => steer_ok || brake_ok,
            };
            (!available).then_some("the mode's actuator faulty")
        };
        if let Some(why) = why_not {
            return Err(format!("InRegulation ({:?}) despite {why}", out.reason));
        }
    }
    if input.faults.brake_actuator_fault && any_brake {
        return Err("brake forces with a faulty brake actuator".into());
    }
    if input.faults.steering_actuator_fault && steers(out.active_mode) {
        return Err("steering with a faulty steering actuator".into());
    }
    if input.faults.brake_actuator_fault
        && matches!(
            out.active_mode,
            Some(ControlMode::Braking | ControlMode::Combined)
        )
    {
        return Err("a braking mode with a faulty brake actuator".into());
    }

    // Entering regulation: only from a planning state by the trigger.
    if regulating && previous.state != AesState::InRegulation {
        if !matches!(previous.state, AesState::Monitoring | AesState::Warning) {
            return Err(format!("InRegulation entered from {:?}", previous.state));
        }
        if !matches!(
            out.trigger,
            TriggerDecision::Regulation | TriggerDecision::TooLate
        ) {
            return Err(format!(
                "InRegulation entered with trigger {:?}",
                out.trigger
            ));
        }
    }

    // Planning only from a planning state, with valid, fresh inputs.
    let planned = out.paths_planned > 0 || out.selected_index.is_some();
    if planned {
        let why = if !previous.state.plans_paths() {
            Some("the previous state does not plan")
        } else if out.input_issue != InputIssue::None {
            Some("an invalid input")
        } else if !input.perception_ok {
            Some("a perception failure")
        } else if out.time_issue == TimeIssue::Stale {
            Some("a stale time")
        } else {
            None
        };
        if let Some(why) = why {
            return Err(format!(
                "{} paths planned (selected {:?}) despite {why} (from {:?})",
                out.paths_planned, out.selected_index, previous.state
            ));
        }
    }
    // A jump in time ends a manoeuvre; a stale cycle starts nothing.
    if out.time_issue == TimeIssue::Jump && regulating {
        return Err("still InRegulation after a time jump".into());
    }
    if out.time_issue != TimeIssue::None && (out.started || out.replanned) {
        return Err(format!("started/replanned with {:?}", out.time_issue));
    }

    // Counters.
    if out.paths_feasible > out.paths_planned || out.paths_planned > MAX_PATHS {
        return Err(format!(
            "paths_feasible {} / paths_planned {} (capacity {MAX_PATHS})",
            out.paths_feasible, out.paths_planned
        ));
    }
    if let Some(i) = out.selected_index {
        if i >= out.paths_planned {
            return Err(format!(
                "selected_index {i} >= paths_planned {}",
                out.paths_planned
            ));
        }
    }
    let n = input.targets.len();
    if out.targets_in_range > n || out.dropped_targets > n {
        return Err(format!(
            "targets_in_range {} / dropped {} of {n} targets",
            out.targets_in_range, out.dropped_targets
        ));
    }
    Ok(())
}

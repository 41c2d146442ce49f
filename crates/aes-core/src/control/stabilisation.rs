//! The end of the manoeuvre: when the car may be handed back to the driver,
//! and the stabilisation phase that holds it along the road until then.
//!
//! # Stability bounds of the hand-back (derived in docs/paper-notes.md,
//! "The end of the manoeuvre")
//! After the hand-back nobody may steer for the post-manoeuvre horizon
//! T_p = `tuning.post_manoeuvre_horizon_s` (the driver's take-over time).
//! The car must then stay within d_h = `tuning.handback_lateral_drift_m` of
//! its lane. For small angles the lateral velocity relative to the road is
//! v·(ψ_e + β) (heading error to the road ψ_e, side slip β) and a residual
//! yaw-rate error r_e = r − v·κ adds a heading r_e·t, so over T_p
//!
//! ```text
//! |Δd| ≤ v·(|ψ_e| + |β|)·T_p + ½·v·|r_e|·T_p²
//! ```
//!
//! Half of d_h goes to the yaw-rate term, a quarter each to heading and side
//! slip:
//!
//! ```text
//! |r_e| ≤ d_h/(v·T_p²),   |ψ_e| ≤ d_h/(4·v·T_p),   |β| ≤ d_h/(4·v·T_p)
//! ```
//!
//! (defaults at 20 m/s: 0.0063 rad/s, 0.0016 rad, 0.0016 rad). Each bound is
//! capped at [`MAX_YAW_RATE_BOUND_RADPS`] / [`MAX_ANGLE_BOUND_RAD`] so that a
//! slow car is not called stable while it still turns, and a T_p of 0 (no
//! horizon) is read as [`MIN_TAKEOVER_TIME_S`]. Below `tuning.min_speed_mps`
//! the car is stable (it is all but stopped; β = v_y/v is meaningless).
//!
//! # Stabilisation control ([`stabilise`])
//! A cascade on the road-relative motion, all quantities measured:
//!
//! - lateral: the direction of travel relative to the road χ = ψ_e + β is
//!   steered to χ_ref = clamp(ω_d·Δd/v, ±[`MAX_COURSE_REFERENCE_RAD`]), Δd
//!   the offset of the target lane (the path's end lane) from the CoG,
//!   ω_d = [`LATERAL_BANDWIDTH_PER_S`];
//! - heading: r_ref = v·κ + k_χ·(χ_ref − χ), k_χ = [`COURSE_GAIN_PER_S`],
//!   clamped so that |v·r_ref| ≤ η·μ·g (η = `tuning.max_friction_utilisation`);
//! - yaw rate by steering: δ = (l + K_us v²)/v · (r_ref + k_r·(r_ref − r)),
//!   the steady-state steering of r_ref plus a proportional yaw-rate loop
//!   (k_r = [`YAW_RATE_GAIN`]); a car that yaws too much is counter-steered.
//!   Clamped to ±δ_max and to δ̇_max·dt around the previous command;
//! - yaw rate by braking (ESC-like): M_z = I·k_M·(r_ref − r),
//!   k_M = [`YAW_MOMENT_GAIN_PER_S`], on one side;
//! - deceleration a_b = min(`tuning.stabilisation_decel_mps2`,
//!   √((η μ g)² − a_y²)): the friction circle left by the measured lateral
//!   acceleration, spread over the wheels in proportion to their loads.
//!
//! Every brake force stays within η times its wheel's limit
//! ([`crate::control::wheel_force_limits_n`]).

use crate::control::allocation::{allocate_brakes, wheel_force_limits_n};
use crate::math::{abs, atan2, clamp, sqrt, GRAVITY_MPS2};
use crate::tuning::Tuning;
use crate::vehicle::Vehicle;

/// Cap of the yaw-rate-error bound, rad/s.
pub const MAX_YAW_RATE_BOUND_RADPS: f64 = 0.05;
/// Cap of the heading-error and side-slip bounds, rad.
pub const MAX_ANGLE_BOUND_RAD: f64 = 0.05;
/// Take-over time used when the post-manoeuvre horizon is 0, s.
pub const MIN_TAKEOVER_TIME_S: f64 = 0.5;
/// Bandwidth ω_d of the lateral loop, 1/s (time constant 2 s, slower than
/// the course loop).
pub const LATERAL_BANDWIDTH_PER_S: f64 = 0.5;
/// Largest course reference |χ_ref| of the lateral loop, rad.
pub const MAX_COURSE_REFERENCE_RAD: f64 = 0.05;
/// Gain k_χ of the course (heading + side slip) loop, 1/s.
pub const COURSE_GAIN_PER_S: f64 = 1.5;
/// Proportional yaw-rate gain k_r of the steering, dimensionless.
pub const YAW_RATE_GAIN: f64 = 1.0;
/// Yaw-moment gain k_M of the braking, 1/s.
pub const YAW_MOMENT_GAIN_PER_S: f64 = 4.0;

/// The stability bounds at one speed (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StabilityBounds {
    /// Largest |r − v·κ|, rad/s.
    pub yaw_rate_error_radps: f64,
    /// Largest |β|, rad.
    pub side_slip_rad: f64,
    /// Largest |ψ_e| (heading to the road), rad.
    pub heading_error_rad: f64,
}

/// The stability bounds at `speed_mps` (module docs); +∞ below
/// `tuning.min_speed_mps` (and for a non-finite speed: [`is_stable`]
/// refuses it separately).
#[must_use]
pub fn stability_bounds(tuning: &Tuning, speed_mps: f64) -> StabilityBounds {
    if !(speed_mps >= tuning.min_speed_mps) {
        return StabilityBounds {
            yaw_rate_error_radps: f64::INFINITY,
            side_slip_rad: f64::INFINITY,
            heading_error_rad: f64::INFINITY,
        };
    }
    let t = tuning.post_manoeuvre_horizon_s.max(MIN_TAKEOVER_TIME_S);
    let d = tuning.handback_lateral_drift_m;
    let v = speed_mps;
    let angle = (d / (4.0 * v * t)).min(MAX_ANGLE_BOUND_RAD);
    StabilityBounds {
        yaw_rate_error_radps: (d / (v * t * t)).min(MAX_YAW_RATE_BOUND_RADPS),
        side_slip_rad: angle,
        heading_error_rad: angle,
    }
}

/// The car's motion relative to the road, as measured.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct RoadMotion {
    /// Longitudinal speed v, m/s.
    pub speed_mps: f64,
    /// Yaw rate r, rad/s.
    pub yaw_rate_radps: f64,
    /// Lateral velocity of the CoG v_y, m/s.
    pub lateral_velocity_mps: f64,
    /// Heading relative to the road ψ_e, rad.
    pub heading_to_road_rad: f64,
    /// Road curvature κ, 1/m.
    pub road_curvature_per_m: f64,
}

impl RoadMotion {
    /// Side slip β = atan2(v_y, v), rad (0 at standstill).
    #[must_use]
    pub fn side_slip_rad(&self) -> f64 {
        if self.speed_mps > 0.0 {
            atan2(self.lateral_velocity_mps, self.speed_mps)
        } else {
            0.0
        }
    }

    /// Yaw-rate error r − v·κ, rad/s.
    #[must_use]
    pub fn yaw_rate_error_radps(&self) -> f64 {
        self.yaw_rate_radps - self.speed_mps * self.road_curvature_per_m
    }
}

/// Whether the car may be handed back: yaw-rate error, side slip and
/// heading error to the road within [`stability_bounds`]. A non-finite
/// input is never stable.
#[must_use]
pub fn is_stable(tuning: &Tuning, motion: &RoadMotion) -> bool {
    let m = motion;
    let finite = m.speed_mps.is_finite()
        && m.yaw_rate_radps.is_finite()
        && m.lateral_velocity_mps.is_finite()
        && m.heading_to_road_rad.is_finite()
        && m.road_curvature_per_m.is_finite();
    if !finite {
        return false;
    }
    let b = stability_bounds(tuning, m.speed_mps);
    abs(m.yaw_rate_error_radps()) <= b.yaw_rate_error_radps
        && abs(m.side_slip_rad()) <= b.side_slip_rad
        && abs(m.heading_to_road_rad) <= b.heading_error_rad
}

/// One cycle's input of [`stabilise`].
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct StabilisationInput {
    /// The motion relative to the road.
    pub motion: RoadMotion,
    /// Measured lateral acceleration, m/s².
    pub accel_y_mps2: f64,
    /// Measured longitudinal acceleration, m/s².
    pub accel_x_mps2: f64,
    /// Lateral offset Δd of the target lane from the CoG (left positive),
    /// m; 0 holds the course along the road.
    pub lane_offset_m: f64,
    /// Measured road-wheel angle, rad (the start of the rate window).
    pub measured_steering_angle_rad: f64,
    /// Friction coefficient μ.
    pub mu: f64,
    /// Cycle time, s.
    pub dt_s: f64,
    /// The steering actuator works.
    pub steer_ok: bool,
    /// The brake actuator works.
    pub brake_ok: bool,
}

/// Memory of the stabilisation phase.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct StabilisationState {
    /// The previous steering command, rad (None: first cycle).
    pub previous_steering_rad: Option<f64>,
}

/// One cycle's commands of the stabilisation phase.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct StabilisationOutput {
    /// Road-wheel angle command, rad (the measured angle when the steering
    /// does not work).
    pub steering_angle_rad: f64,
    /// Brake forces [fl, fr, rl, rr], N, ≥ 0.
    pub brake_forces_n: [f64; 4],
    /// Realised yaw moment of the brake forces, N·m.
    pub yaw_moment_nm: f64,
    /// Deceleration the symmetric part of the brake forces asks for, m/s².
    pub deceleration_mps2: f64,
    /// The yaw-rate reference r_ref, rad/s.
    pub yaw_rate_reference_radps: f64,
}

/// The stabilisation controller (module docs). Never panics; a non-finite
/// input gives the measured steering angle (0 if that is not finite either)
/// and straight-line braking within the friction limits.
#[must_use]
pub fn stabilise(
    vehicle: &Vehicle,
    tuning: &Tuning,
    state: &mut StabilisationState,
    input: &StabilisationInput,
) -> StabilisationOutput {
    let m = &input.motion;
    let v = if m.speed_mps.is_finite() && m.speed_mps > 0.0 {
        m.speed_mps
    } else {
        0.0
    };
    let mu = if input.mu.is_finite() && input.mu > 0.0 {
        input.mu
    } else {
        0.0
    };
    let eta = tuning.max_friction_utilisation;
    let grip = eta * mu * GRAVITY_MPS2;
    let measured = if input.measured_steering_angle_rad.is_finite() {
        input.measured_steering_angle_rad
    } else {
        0.0
    };
    let finite = m.yaw_rate_radps.is_finite()
        && m.lateral_velocity_mps.is_finite()
        && m.heading_to_road_rad.is_finite()
        && m.road_curvature_per_m.is_finite()
        && input.lane_offset_m.is_finite();

    // Yaw-rate reference from the lateral and course loops.
    let v_ref = v.max(tuning.min_speed_mps);
    let r_ref = if finite {
        let chi = m.heading_to_road_rad + m.side_slip_rad();
        let chi_ref = clamp(
            LATERAL_BANDWIDTH_PER_S * input.lane_offset_m / v_ref,
            -MAX_COURSE_REFERENCE_RAD,
            MAX_COURSE_REFERENCE_RAD,
        );
        let r_max = grip / v_ref;
        clamp(
            v * m.road_curvature_per_m + COURSE_GAIN_PER_S * (chi_ref - chi),
            -r_max,
            r_max,
        )
    } else {
        0.0
    };
    let r_error = if finite {
        r_ref - m.yaw_rate_radps
    } else {
        0.0
    };

    // Steering.
    let steering_angle_rad = if input.steer_ok && finite {
        let gain = vehicle.wheelbase_m() + vehicle.understeer_gradient_rad_per_mps2() * v * v;
        let wanted = gain / v_ref * (r_ref + YAW_RATE_GAIN * r_error);
        let max_angle = vehicle.max_road_wheel_angle_rad;
        let step = vehicle.max_road_wheel_rate_radps * input.dt_s.max(0.0);
        let from = state.previous_steering_rad.unwrap_or(measured);
        let limited = clamp(wanted, from - step, from + step);
        let command = clamp(limited, -max_angle, max_angle);
        if command.is_finite() {
            command
        } else {
            measured
        }
    } else {
        measured
    };
    state.previous_steering_rad = Some(steering_angle_rad);

    // Brakes: symmetric deceleration in the friction circle left by a_y,
    // plus the ESC-like yaw moment.
    let a_y = if input.accel_y_mps2.is_finite() {
        input.accel_y_mps2
    } else {
        0.0
    };
    let a_x = if input.accel_x_mps2.is_finite() {
        input.accel_x_mps2
    } else {
        0.0
    };
    let limits = wheel_force_limits_n(vehicle, mu, a_x, a_y, input.brake_ok).map(|f| eta * f);
    let total_limit: f64 = limits.iter().sum();
    let reserve = sqrt((grip * grip - a_y * a_y).max(0.0));
    let decel = if total_limit > 0.0 && v > 0.0 {
        tuning
            .stabilisation_decel_mps2
            .min(reserve)
            .min(total_limit / vehicle.mass_kg)
    } else {
        0.0
    };
    let total = vehicle.mass_kg * decel;
    let mut forces = [0.0; 4];
    let mut residual = [0.0; 4];
    for ((f, r), lim) in forces.iter_mut().zip(residual.iter_mut()).zip(limits) {
        let share = if total_limit > 0.0 {
            lim / total_limit
        } else {
            0.0
        };
        *f = clamp(total * share, 0.0, lim);
        *r = lim - *f;
    }
    let moment = if finite && v > 0.0 {
        vehicle.yaw_inertia_kgm2 * YAW_MOMENT_GAIN_PER_S * r_error
    } else {
        0.0
    };
    let differential = allocate_brakes(vehicle, tuning, moment, residual);
    for (f, d) in forces.iter_mut().zip(differential.forces_n) {
        *f += d;
    }
    StabilisationOutput {
        steering_angle_rad,
        brake_forces_n: forces,
        yaw_moment_nm: crate::control::allocation::yaw_moment_of_forces_nm(vehicle, forces),
        deceleration_mps2: decel,
        yaw_rate_reference_radps: r_ref,
    }
}

#[cfg(test)]
#[allow(clippy::arithmetic_side_effects, clippy::indexing_slicing)]
mod tests {
    use super::*;

    fn straight(v: f64, r: f64, vy: f64, psi: f64) -> RoadMotion {
        RoadMotion {
            speed_mps: v,
            yaw_rate_radps: r,
            lateral_velocity_mps: vy,
            heading_to_road_rad: psi,
            road_curvature_per_m: 0.0,
        }
    }

    #[test]
    fn bounds_follow_the_drift_budget() {
        let t = Tuning::standard();
        let v = 20.0;
        let b = stability_bounds(&t, v);
        let tp = t.post_manoeuvre_horizon_s;
        // The three terms of the drift bound add up to d_h exactly.
        let drift = v * (b.heading_error_rad + b.side_slip_rad) * tp
            + 0.5 * v * b.yaw_rate_error_radps * tp * tp;
        assert!(
            (drift - t.handback_lateral_drift_m).abs() < 1e-12,
            "{drift}"
        );
        // Faster cars get tighter bounds; a slow one is capped.
        assert!(stability_bounds(&t, 30.0).heading_error_rad < b.heading_error_rad);
        let slow = stability_bounds(&t, 2.5);
        assert_eq!(slow.yaw_rate_error_radps, MAX_YAW_RATE_BOUND_RADPS);
        assert!(stability_bounds(&t, 1.0).yaw_rate_error_radps.is_infinite());
    }

    #[test]
    fn a_yawing_car_is_not_handed_back_and_a_stable_one_is() {
        let t = Tuning::standard();
        assert!(is_stable(&t, &straight(22.0, 0.0, 0.0, 0.0)));
        assert!(is_stable(&t, &straight(22.0, 0.004, 0.02, 0.001)));
        // The issue's case: passing the obstacle at 80 km/h, yawing at 1 rad/s.
        assert!(!is_stable(&t, &straight(22.0, 1.0, 0.0, 0.0)));
        // Yaw rate within bounds but sliding sideways, or pointing off the road.
        assert!(!is_stable(&t, &straight(22.0, 0.0, 1.0, 0.0)));
        assert!(!is_stable(&t, &straight(22.0, 0.0, 0.0, 0.05)));
        // On a curve the reference is the road's yaw rate v·κ.
        let mut curve = straight(20.0, 0.1, 0.0, 0.0);
        curve.road_curvature_per_m = 0.005;
        assert!(is_stable(&t, &curve));
        curve.road_curvature_per_m = 0.0;
        assert!(!is_stable(&t, &curve));
        // Never stable on a non-finite measurement; stopped is stable.
        assert!(!is_stable(&t, &straight(22.0, f64::NAN, 0.0, 0.0)));
        assert!(is_stable(&t, &straight(0.5, 1.0, 0.3, 0.5)));
    }

    /// The controller counter-steers and brakes the yawing side, brakes
    /// within the friction circle and its wheels' limits, and never gives a
    /// non-finite command.
    #[test]
    fn a_yawing_car_is_counter_steered_and_braked_within_the_friction_circle() {
        let vehicle = Vehicle::passenger_car();
        let tuning = Tuning::standard();
        let mut state = StabilisationState::default();
        let input = StabilisationInput {
            motion: straight(22.0, 0.6, -1.0, 0.2),
            accel_y_mps2: 5.0,
            accel_x_mps2: 0.0,
            lane_offset_m: 0.0,
            measured_steering_angle_rad: 0.0,
            mu: 0.8,
            dt_s: 0.01,
            steer_ok: true,
            brake_ok: true,
        };
        let out = stabilise(&vehicle, &tuning, &mut state, &input);
        // Yawing left: steer right, yaw moment to the right.
        assert!(out.steering_angle_rad < 0.0);
        assert!(out.yaw_moment_nm < 0.0, "{}", out.yaw_moment_nm);
        assert!(out.yaw_rate_reference_radps < 0.6);
        let grip = tuning.max_friction_utilisation * 0.8 * GRAVITY_MPS2;
        assert!(out.deceleration_mps2 > 0.0);
        assert!(out.deceleration_mps2.hypot(5.0) <= grip + 1e-9);
        let limits = wheel_force_limits_n(&vehicle, 0.8, 0.0, 5.0, true);
        for (f, l) in out.brake_forces_n.iter().zip(limits) {
            assert!(*f >= 0.0 && *f <= tuning.max_friction_utilisation * l + 1e-6);
        }
        // The rate window: one cycle moves at most δ̇_max·dt.
        assert!(out.steering_angle_rad.abs() <= vehicle.max_road_wheel_rate_radps * 0.01 + 1e-12);
        // Holding a straight, stable car: no steering, straight braking only.
        let mut state = StabilisationState::default();
        let mut calm = input;
        calm.motion = straight(22.0, 0.0, 0.0, 0.0);
        calm.accel_y_mps2 = 0.0;
        let out = stabilise(&vehicle, &tuning, &mut state, &calm);
        assert_eq!(out.steering_angle_rad, 0.0);
        assert!(out.yaw_moment_nm.abs() < 1e-6);
        assert!((out.deceleration_mps2 - tuning.stabilisation_decel_mps2).abs() < 1e-12);
        // Garbage in: finite commands.
        let mut bad = input;
        bad.motion.yaw_rate_radps = f64::NAN;
        bad.mu = f64::INFINITY;
        let out = stabilise(&vehicle, &tuning, &mut StabilisationState::default(), &bad);
        assert!(out.steering_angle_rad.is_finite());
        assert!(out
            .brake_forces_n
            .iter()
            .all(|f| f.is_finite() && *f >= 0.0));
    }
}

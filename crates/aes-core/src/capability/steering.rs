//! Steering capability (paper §IV-A, eq. capability1): the steady-state
//! curvature the steering actuator can reach, ρ_max,steering, and the
//! curvature rate its road-wheel rate allows.

use super::STEADY_STATE_DENOMINATOR_FLOOR;
use crate::math::abs;
use crate::vehicle::Vehicle;

/// Steady-state steering curvature capability, 1/m (≥ 0).
///
/// The steady state of the linear single-track model is δ = l·ρ + K_us·v²·ρ
/// with K_us = (m/l)(b/C_f − a/C_r) (rad per m/s², positive = understeer), so
///
/// ρ_max,steering = |δ_max| / (l + K_us·v²).
///
/// (The paper writes K_us = (m/l)(b/C_f **+** a/C_r) and divides K_us·v² by
/// g; see the module table.) v = 0 gives the kinematic δ_max/l. The
/// denominator is floored at 0.1·l ([`STEADY_STATE_DENOMINATOR_FLOOR`]) for an
/// oversteering car near or above its critical speed.
#[must_use]
pub fn steering_curvature_per_m(vehicle: &Vehicle, speed_mps: f64) -> f64 {
    abs(vehicle.max_road_wheel_angle_rad) / steady_state_steering_gain_m(vehicle, speed_mps)
}

/// The steady-state road-wheel angle per unit curvature, l + K_us·v², m,
/// floored at [`STEADY_STATE_DENOMINATOR_FLOOR`]·l (an oversteering car near
/// or above its critical speed).
fn steady_state_steering_gain_m(vehicle: &Vehicle, speed_mps: f64) -> f64 {
    let l = vehicle.wheelbase_m();
    (l + vehicle.understeer_gradient_rad_per_mps2() * speed_mps * speed_mps)
        .max(STEADY_STATE_DENOMINATOR_FLOOR * l)
}

/// Curvature rate the steering actuator can produce, 1/(m·s) (≥ 0).
///
/// Differentiating the steady state δ = (l + K_us·v²)·ρ of
/// [`steering_curvature_per_m`] at constant speed gives
///
/// ρ̇_max,steering = δ̇_max / (l + K_us·v²),  δ̇_max = `max_road_wheel_rate_radps`,
///
/// the quasi-static bound: a path whose curvature changes faster needs a
/// road-wheel rate the actuator does not have (the yaw and side-slip
/// dynamics add their own lag on top, which the controller's ramp
/// feed-forward compensates only within this rate). Same denominator floor as
/// [`steering_curvature_per_m`]; v = 0 gives the kinematic δ̇_max/l.
#[must_use]
pub fn steering_curvature_rate_per_m_s(vehicle: &Vehicle, speed_mps: f64) -> f64 {
    abs(vehicle.max_road_wheel_rate_radps) / steady_state_steering_gain_m(vehicle, speed_mps)
}

//! The yaw-rate envelope of path following (an ESC-like guard on the
//! control law's outputs, ours: the paper's controller is linear and has
//! none).
//!
//! # Why
//! The control law ([`crate::control::controller`]) is designed on the
//! linear single-track model: tyre forces grow with slip without bound. At
//! the friction limit they do not, and a car whose rear axle saturates
//! (oversteer) yaws faster than its path while the law, seeing a growing
//! heading error, keeps asking for *more* yaw moment in the same direction
//! (differential braking of the inner rear wheel, which takes lateral grip
//! from the saturated axle) and then for a large counter-moment that starts
//! the next swing: a fishtail that leaves the road (issue #12 item 4: a late
//! evasion at 90 km/h on μ 0.9 with noisy perception reached yaw rates of
//! ±1.4 rad/s and left the road by 3.4 m).
//!
//! # The envelope
//! In a steady turn the lateral acceleration is a_y = u·r (no side-slip
//! rate), and the tyres cannot give more than a_y = μ·g, so no yaw rate
//! beyond
//!
//! ```text
//! r_env = μ·g / u
//! ```
//!
//! can be held on the path: a larger |r| is the car rotating, not turning.
//! u is floored at `tuning.min_speed_mps` (r_env stays finite).
//!
//! # The guard (while |r| > r_env)
//! - **Yaw moment:** the part of the commanded moment that would turn the
//!   car further in the direction it already over-rotates (M_z·r > 0) is
//!   dropped, and a stabilising moment
//!   M_s = −sign(r)·I_zz·k_M·(|r| − r_env) is added (k_M =
//!   [`crate::control::stabilisation::YAW_MOMENT_GAIN_PER_S`], the gain of
//!   the stabilisation phase). A stabilising moment is allocated to the
//!   **front** wheel of the outer side (the rear axle is the saturated one;
//!   braking it would take more of its lateral grip). While the path itself
//!   brakes (pre-braking, `evading_with_braking`), the step re-allocates the
//!   guarded moment together with the deceleration
//!   ([`crate::control::allocation::allocate_deceleration_and_yaw_moment`]),
//!   which splits it by `tuning.brake_split_front` instead.
//! - **Steering:** the command may not turn the wheels further in the
//!   direction of r than they are (δ_c·sign r ≤ δ·sign r, δ measured):
//!   beyond the envelope more steering into the turn gives no more lateral
//!   force, only more slip. Counter-steer is not limited.
//!
//! Inside the envelope nothing changes (the outputs are the control law's,
//! bit for bit). Tests: the unit tests below; the closed loop in
//! `tests/test_friction_limit.py` (side slip ≤ 0.1 rad, on the road within
//! 0.5 m, never worse than AEB-only, at 80-100 km/h on μ 0.8-1.0 with noise).

use crate::math::{abs, GRAVITY_MPS2};

use super::stabilisation::YAW_MOMENT_GAIN_PER_S;

/// Largest yaw rate the friction lets the car hold on a path,
/// r_env = μ·g/max(u, `min_speed_mps`), rad/s (module docs). A non-finite
/// or non-positive μ gives 0 (every yaw rate is then outside: the guard acts).
#[inline]
#[must_use]
pub fn yaw_rate_envelope_radps(mu: f64, speed_mps: f64, min_speed_mps: f64) -> f64 {
    let u = if speed_mps.is_finite() {
        speed_mps.max(min_speed_mps)
    } else {
        min_speed_mps
    };
    if !(mu > 0.0) || !mu.is_finite() || !(u > 0.0) {
        return 0.0;
    }
    mu * GRAVITY_MPS2 / u
}

/// How far the yaw rate `yaw_rate_radps` is beyond `envelope_radps`, with
/// its sign (0 inside the envelope or for a non-finite yaw rate), rad/s.
#[inline]
#[must_use]
pub fn yaw_rate_excess_radps(yaw_rate_radps: f64, envelope_radps: f64) -> f64 {
    if !yaw_rate_radps.is_finite() {
        return 0.0;
    }
    let over = abs(yaw_rate_radps) - envelope_radps;
    if over > 0.0 {
        over.copysign(yaw_rate_radps)
    } else {
        0.0
    }
}

/// The guarded yaw moment: `(assisting, stabilising)`, N·m. `assisting` is
/// the commanded moment `commanded_nm` without the part that turns the car
/// further in the direction of an excess yaw rate `excess_radps`;
/// `stabilising` is −I_zz·k_M·excess (module docs). Both 0-safe: with no
/// excess, `(commanded_nm, 0)`.
#[inline]
#[must_use]
pub fn guard_yaw_moment_nm(
    commanded_nm: f64,
    excess_radps: f64,
    yaw_inertia_kgm2: f64,
) -> (f64, f64) {
    if excess_radps == 0.0 {
        return (commanded_nm, 0.0);
    }
    let assisting = if commanded_nm * excess_radps > 0.0 {
        0.0
    } else {
        commanded_nm
    };
    (
        assisting,
        -yaw_inertia_kgm2 * YAW_MOMENT_GAIN_PER_S * excess_radps,
    )
}

/// The guarded steering command: with an excess yaw rate `excess_radps`,
/// the command `command_rad` may not turn the wheels further in its
/// direction than the measured angle `measured_rad` (module docs).
#[inline]
#[must_use]
pub fn guard_steering_rad(command_rad: f64, measured_rad: f64, excess_radps: f64) -> f64 {
    if excess_radps == 0.0 || !measured_rad.is_finite() {
        return command_rad;
    }
    if (command_rad - measured_rad) * excess_radps > 0.0 {
        measured_rad
    } else {
        command_rad
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::arithmetic_side_effects)]
mod tests {
    use super::*;

    #[test]
    fn the_envelope_is_the_friction_limited_steady_turn() {
        // a_y = u·r ≤ μ·g.
        let r = yaw_rate_envelope_radps(0.9, 25.0, 2.0);
        assert!((r * 25.0 - 0.9 * GRAVITY_MPS2).abs() < 1e-12);
        // Floored speed, no division by zero; no friction, no envelope.
        assert!((yaw_rate_envelope_radps(1.0, 0.0, 2.0) - GRAVITY_MPS2 / 2.0).abs() < 1e-12);
        assert_eq!(yaw_rate_envelope_radps(f64::NAN, 20.0, 2.0), 0.0);
        assert_eq!(yaw_rate_envelope_radps(0.0, 20.0, 2.0), 0.0);
    }

    #[test]
    fn inside_the_envelope_nothing_changes() {
        assert_eq!(yaw_rate_excess_radps(0.3, 0.35), 0.0);
        assert_eq!(yaw_rate_excess_radps(-0.3, 0.35), 0.0);
        assert_eq!(yaw_rate_excess_radps(f64::NAN, 0.35), 0.0);
        assert_eq!(guard_yaw_moment_nm(1234.5, 0.0, 3650.0), (1234.5, 0.0));
        assert_eq!(guard_steering_rad(0.07, 0.02, 0.0), 0.07);
    }

    #[test]
    fn beyond_the_envelope_the_moment_stops_assisting_and_opposes() {
        let excess = yaw_rate_excess_radps(0.5, 0.35);
        assert!((excess - 0.15).abs() < 1e-12);
        // An assisting (left) moment while over-rotating left is dropped; a
        // stabilising right moment is added.
        let (assist, stab) = guard_yaw_moment_nm(5000.0, excess, 3650.0);
        assert_eq!(assist, 0.0);
        assert!((stab + 3650.0 * YAW_MOMENT_GAIN_PER_S * 0.15).abs() < 1e-9);
        // A moment that already opposes the rotation is kept.
        let (assist, _) = guard_yaw_moment_nm(-2000.0, excess, 3650.0);
        assert_eq!(assist, -2000.0);
        // Mirror image to the right.
        let excess = yaw_rate_excess_radps(-0.6, 0.35);
        let (assist, stab) = guard_yaw_moment_nm(-8000.0, excess, 3650.0);
        assert_eq!(assist, 0.0);
        assert!(stab > 0.0);
    }

    #[test]
    fn beyond_the_envelope_steering_may_only_unwind() {
        // Over-rotating left: no more left steer than measured, any right steer.
        assert_eq!(guard_steering_rad(0.09, 0.05, 0.1), 0.05);
        assert_eq!(guard_steering_rad(0.01, 0.05, 0.1), 0.01);
        // Over-rotating right.
        assert_eq!(guard_steering_rad(-0.2, -0.1, -0.1), -0.1);
        assert_eq!(guard_steering_rad(0.03, -0.1, -0.1), 0.03);
    }
}

//! Braking capability (paper §IV-A, eq. capability0 and prebraking): axle
//! loads under longitudinal load transfer, the largest deceleration a_x,min
//! (friction- and actuator-limited fixed point) and the speed after
//! pre-braking.

use crate::math::{clamp, GRAVITY_MPS2};
use crate::vehicle::Vehicle;

/// Bisection iterations of the general (actuator-limited) deceleration solve.
const DECEL_BISECTION_ITERATIONS: usize = 80;

/// Axle normal loads (F_n,f, F_n,r), N, at longitudinal acceleration a_x.
///
/// Moment balance about the rear and front contact points with the inertial
/// force −m·a_x at height h:
/// F_n,f = m(g·b − h·a_x)/l, F_n,r = m(g·a + h·a_x)/l (so F_n,f + F_n,r = m g).
/// Braking (a_x < 0) moves load to the front. Loads are clamped at ≥ 0 (a
/// lifted axle); the total is then still m g.
#[must_use]
pub fn axle_loads_n(vehicle: &Vehicle, accel_x_mps2: f64) -> (f64, f64) {
    let m = vehicle.mass_kg;
    let l = vehicle.wheelbase_m();
    let h = vehicle.cog_height_m;
    let front = m * (GRAVITY_MPS2 * vehicle.cog_to_rear_axle_m - h * accel_x_mps2) / l;
    let weight = m * GRAVITY_MPS2;
    // `crate::math::clamp`, not `f64::clamp`: the latter panics when a bound
    // is NaN (an unvalidated vehicle with a NaN mass).
    let front = clamp(front, 0.0, weight);
    (front, weight - front)
}

/// Friction-limited largest deceleration, m/s² (≤ 0), in closed form.
///
/// a_x = −(μ_f S_f F_n,f(a_x) + μ_r S_r F_n,r(a_x))/m with the loads of
/// [`axle_loads_n`] taken *at that deceleration* is linear in a_x:
///
/// a_x,min = −g (μ_f S_f b + μ_r S_r a) / (l − h (μ_f S_f − μ_r S_r)).
///
/// μ = S = 1 gives −g. If the denominator is not positive (h·μ_f S_f ≥
/// l + h·μ_r S_r: the front alone could tip the car) the result is the
/// tip-over limit −g·a/h. It is also never beyond −g·a/h (rear lift-off).
#[must_use]
pub fn friction_limited_deceleration_mps2(
    vehicle: &Vehicle,
    mu_front: f64,
    mu_rear: f64,
    brake_effectiveness_front: f64,
    brake_effectiveness_rear: f64,
) -> f64 {
    let a = vehicle.cog_to_front_axle_m;
    let b = vehicle.cog_to_rear_axle_m;
    let h = vehicle.cog_height_m;
    let l = vehicle.wheelbase_m();
    let kf = mu_front * brake_effectiveness_front;
    let kr = mu_rear * brake_effectiveness_rear;
    let denominator = l - h * (kf - kr);
    let tip_limit = if h > 0.0 {
        -GRAVITY_MPS2 * a / h
    } else {
        f64::NEG_INFINITY
    };
    let ax = if denominator > 0.0 {
        -GRAVITY_MPS2 * (kf * b + kr * a) / denominator
    } else {
        tip_limit
    };
    ax.max(tip_limit).min(0.0)
}

/// Brake force of one axle, N (≥ 0): S·min(μ·F_n, 2·F_wheel,max).
fn axle_brake_force_n(mu: f64, effectiveness: f64, load_n: f64, wheel_max_n: f64) -> f64 {
    effectiveness * (mu * load_n).min(2.0 * wheel_max_n)
}

/// Largest deceleration a_x,min, m/s² (≤ 0): the paper's eq. (capability0)
/// F_x,min / m with F_x,min = −Σ S_i·min(μ_i F_n,i, 2 F_wheel,max), the loads
/// taken at a_x,min itself (fixed point).
///
/// When no brake actuator saturates this is
/// [`friction_limited_deceleration_mps2`] (closed form). Otherwise the
/// fixed point of the piecewise-linear map is found by a bounded bisection
/// (80 halvings of [−(S_f+S_r)·2F_wheel,max/m, 0], below 1e-20 m/s²).
#[must_use]
pub fn max_deceleration_mps2(
    vehicle: &Vehicle,
    mu_front: f64,
    mu_rear: f64,
    brake_effectiveness_front: f64,
    brake_effectiveness_rear: f64,
) -> f64 {
    let m = vehicle.mass_kg;
    let wheel_max = vehicle.max_brake_force_per_wheel_n;
    let closed = friction_limited_deceleration_mps2(
        vehicle,
        mu_front,
        mu_rear,
        brake_effectiveness_front,
        brake_effectiveness_rear,
    );
    let (front, rear) = axle_loads_n(vehicle, closed);
    if mu_front * front <= 2.0 * wheel_max && mu_rear * rear <= 2.0 * wheel_max {
        return closed;
    }
    // residual(a) = a + F(a)/m: ≥ 0 at a = 0, < 0 below −F_cap/m.
    let residual = |ax: f64| {
        let (f, r) = axle_loads_n(vehicle, ax);
        ax + (axle_brake_force_n(mu_front, brake_effectiveness_front, f, wheel_max)
            + axle_brake_force_n(mu_rear, brake_effectiveness_rear, r, wheel_max))
            / m
    };
    let mut hi = 0.0;
    let mut lo =
        -(brake_effectiveness_front + brake_effectiveness_rear) * 2.0 * wheel_max / m - 1.0;
    for _ in 0..DECEL_BISECTION_ITERATIONS {
        let mid = 0.5 * (lo + hi);
        if residual(mid) >= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    // `hi` keeps residual ≥ 0: the brakes can deliver at least this much.
    let tip_limit = if vehicle.cog_height_m > 0.0 {
        -GRAVITY_MPS2 * vehicle.cog_to_front_axle_m / vehicle.cog_height_m
    } else {
        f64::NEG_INFINITY
    };
    hi.max(tip_limit).min(0.0)
}

/// Speed after pre-braking, m/s: eq. (prebraking) v = v0 + a_x,min·t_b,
/// clamped at ≥ 0 (the car stops within t_b when v0 < |a_x,min|·t_b).
#[must_use]
pub fn speed_after_prebraking_mps(speed_mps: f64, decel_mps2: f64, prebrake_time_s: f64) -> f64 {
    let v = speed_mps + decel_mps2 * prebrake_time_s;
    if v > 0.0 {
        v
    } else {
        0.0
    }
}

#[cfg(test)]
#[allow(clippy::arithmetic_side_effects)]
mod tests {
    use super::*;

    #[test]
    fn prebraking_speed_clamps_at_zero() {
        assert!((speed_after_prebraking_mps(20.0, -9.0, 0.2) - 18.2).abs() < 1e-12);
        assert_eq!(speed_after_prebraking_mps(1.0, -9.0, 0.2), 0.0);
    }
    #[test]
    fn actuator_limit_binds_with_weak_brakes() {
        let mut v = Vehicle::passenger_car();
        v.max_brake_force_per_wheel_n = 2000.0;
        // 4 wheels × 2 kN on 1800 kg: at most 4.44 m/s², whatever the friction.
        let ax = max_deceleration_mps2(&v, 1.0, 1.0, 1.0, 1.0);
        assert!((ax + 8000.0 / 1800.0).abs() < 1e-9, "{ax}");
    }
}

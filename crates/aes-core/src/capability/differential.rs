//! Differential-braking capability (paper §IV-A, eq. capability2): the yaw
//! moment of braking one side's wheels (with the lateral load transfer of
//! the turn it produces) and the steady-state curvature of that moment.

use super::STEADY_STATE_DENOMINATOR_FLOOR;
use crate::math::abs;
use crate::vehicle::Vehicle;

/// Bisection iterations of the differential-braking moment fixed point with
/// saturated or lifted wheels (2⁻⁸⁰ of the static moment).
const MOMENT_BISECTION_ITERATIONS: usize = 80;

/// Largest yaw moment of differential braking without lateral load
/// transfer, N·m (≥ 0): both wheels of one side braked at their limit with
/// half the axle load each, lever w/2 each:
///
/// M_max = (w/2)·(S_f·min(μ_f F_n,f/2, F_wheel,max) + S_r·min(μ_r F_n,r/2, F_wheel,max)).
///
/// With μ_f = μ_r = μ, S = 1 and unsaturated actuators this is the paper's
/// w·μ·m·g/4 (the numerator of eq. capability2 without C_f + C_r). It is
/// [`inner_side_braking_yaw_moment_nm`] at a_y = 0; the capability uses the
/// load-transfer fixed point [`differential_braking_yaw_moment_with_load_transfer_nm`].
#[must_use]
pub fn differential_braking_yaw_moment_nm(
    vehicle: &Vehicle,
    front_axle_load_n: f64,
    rear_axle_load_n: f64,
    mu_front: f64,
    mu_rear: f64,
    brake_effectiveness_front: f64,
    brake_effectiveness_rear: f64,
) -> f64 {
    inner_side_braking_yaw_moment_nm(
        vehicle,
        front_axle_load_n,
        rear_axle_load_n,
        mu_front,
        mu_rear,
        brake_effectiveness_front,
        brake_effectiveness_rear,
        0.0,
    )
}

/// Lateral load transfer (ΔF_f, ΔF_r), N, at lateral acceleration a_y: the
/// load each wheel on the inside of the turn loses and each wheel on the
/// outside gains.
///
/// Roll moment balance: the inertial force m·a_y at height h is carried by
/// the two axles' load differences across the track, Σ 2ΔF·(w/2) = m a_y h;
/// shared in proportion to the static axle loads (the roll-stiffness split
/// of `aes_sim`'s double-track plant):
///
/// ΔF_f = m h a_y b / (l w),  ΔF_r = m h a_y a / (l w),  ΔF_f + ΔF_r = m h a_y / w.
///
/// Signed like a_y (a_y > 0 turning left unloads the left wheels).
#[must_use]
pub fn lateral_load_transfer_n(vehicle: &Vehicle, lateral_accel_mps2: f64) -> (f64, f64) {
    let total = vehicle.mass_kg * vehicle.cog_height_m * lateral_accel_mps2
        / (vehicle.wheelbase_m() * vehicle.track_width_m);
    (
        total * vehicle.cog_to_rear_axle_m,
        total * vehicle.cog_to_front_axle_m,
    )
}

/// Yaw moment of braking the two wheels on the inside of a turn at their
/// limit, at lateral acceleration a_y ≥ 0 towards that side, N·m (≥ 0).
///
/// The inner wheels carry F_z,i = max(F_n/2 − ΔF, 0) per axle
/// ([`lateral_load_transfer_n`]); each brakes with S·min(μ F_z,i,
/// F_wheel,max) at the lever w/2:
///
/// M(a_y) = (w/2)·Σ_axles S·min(μ·max(F_n/2 − ΔF(a_y), 0), F_wheel,max).
///
/// Non-increasing in a_y; a_y = 0 gives [`differential_braking_yaw_moment_nm`].
#[must_use]
#[allow(clippy::too_many_arguments)]
pub fn inner_side_braking_yaw_moment_nm(
    vehicle: &Vehicle,
    front_axle_load_n: f64,
    rear_axle_load_n: f64,
    mu_front: f64,
    mu_rear: f64,
    brake_effectiveness_front: f64,
    brake_effectiveness_rear: f64,
    lateral_accel_mps2: f64,
) -> f64 {
    let wheel_max = vehicle.max_brake_force_per_wheel_n;
    let (df, dr) = lateral_load_transfer_n(vehicle, lateral_accel_mps2);
    let inner_front = (0.5 * front_axle_load_n - df).max(0.0);
    let inner_rear = (0.5 * rear_axle_load_n - dr).max(0.0);
    let front = brake_effectiveness_front * (mu_front * inner_front).min(wheel_max);
    let rear = brake_effectiveness_rear * (mu_rear * inner_rear).min(wheel_max);
    0.5 * vehicle.track_width_m * (front + rear)
}

/// Largest yaw moment of differential braking with the lateral load
/// transfer it causes itself, N·m (≥ 0, finite).
///
/// The braked wheels are on the inside of the turn they produce, so the
/// lateral acceleration of the resulting steady state,
/// a_y(M) = min(v²·(ρ_s + G(v)·M), a_y,max) with G(v) =
/// [`differential_braking_curvature_per_m`] per N·m and ρ_s the curvature
/// the steering adds (0 without steering), unloads them. a_y,max (the
/// friction or threshold limit the capability is clamped to anyway) caps the
/// transfer where the linear steady state would exceed what the car can
/// reach. M is the fixed point M = M_in(a_y(M)) of
/// [`inner_side_braking_yaw_moment_nm`]. While no wheel saturates or lifts
/// and a_y < a_y,max it is linear:
///
/// M = (M_0 − k v² ρ_s) / (1 + k v² G),  M_0 = (w/4)(S_f μ_f F_n,f + S_r μ_r F_n,r),
/// k = m h (S_f μ_f b + S_r μ_r a) / (2 l),
///
/// which for μ_f = μ_r = μ, S = 1 and the static loads is
/// (w μ m g / 4)/(1 + μ m h v² G / 2). Otherwise (a saturated actuator, a
/// lifted wheel, the cap) the unique fixed point of the non-increasing map is
/// found by 80 halvings of [0, M_in(a_y(0))]. v = 0 gives M_in(0), the
/// static moment.
///
/// The axle loads F_n,f, F_n,r are the caller's (at a_x,min with
/// pre-braking, at the measured a_x without); the deceleration of the
/// differential braking itself is not added: it moves load from the rear to
/// the front wheel on *both* sides, so the inner side's total is unchanged,
/// and so is M whenever μ_f S_f = μ_r S_r and no actuator saturates. G is the
/// linear single-track gain with the constant C_f, C_r (no load dependence of
/// the cornering stiffness, no side-force loss of the braked wheels); see
/// `docs/paper-notes.md` (A8) for how this compares
/// with the double-track plant.
#[must_use]
#[allow(clippy::too_many_arguments)]
pub fn differential_braking_yaw_moment_with_load_transfer_nm(
    vehicle: &Vehicle,
    front_axle_load_n: f64,
    rear_axle_load_n: f64,
    mu_front: f64,
    mu_rear: f64,
    brake_effectiveness_front: f64,
    brake_effectiveness_rear: f64,
    speed_mps: f64,
    steering_curvature_per_m: f64,
    max_lateral_accel_mps2: f64,
) -> f64 {
    let v2 = speed_mps * speed_mps;
    let gain = differential_braking_curvature_per_m(vehicle, speed_mps, 1.0);
    let moment_at = |ay: f64| {
        inner_side_braking_yaw_moment_nm(
            vehicle,
            front_axle_load_n,
            rear_axle_load_n,
            mu_front,
            mu_rear,
            brake_effectiveness_front,
            brake_effectiveness_rear,
            ay,
        )
    };
    let ay_cap = max_lateral_accel_mps2.max(0.0);
    let ay_of = |moment: f64| (v2 * (steering_curvature_per_m + gain * moment)).min(ay_cap);
    // Linear branch: every inner wheel loaded and below its actuator limit.
    let (m, a, b, h, l, w) = (
        vehicle.mass_kg,
        vehicle.cog_to_front_axle_m,
        vehicle.cog_to_rear_axle_m,
        vehicle.cog_height_m,
        vehicle.wheelbase_m(),
        vehicle.track_width_m,
    );
    let kf = mu_front * brake_effectiveness_front;
    let kr = mu_rear * brake_effectiveness_rear;
    let m0 = 0.25 * w * (kf * front_axle_load_n + kr * rear_axle_load_n);
    let k = m * h * (kf * b + kr * a) / (2.0 * l);
    let linear = (m0 - k * v2 * steering_curvature_per_m) / (1.0 + k * v2 * gain);
    let linear_ay = v2 * (steering_curvature_per_m + gain * linear);
    if linear >= 0.0 && linear.is_finite() && linear_ay <= ay_cap {
        let ay = linear_ay;
        let (df, dr) = lateral_load_transfer_n(vehicle, ay);
        let (fi, ri) = (0.5 * front_axle_load_n - df, 0.5 * rear_axle_load_n - dr);
        let wheel_max = vehicle.max_brake_force_per_wheel_n;
        if fi >= 0.0 && ri >= 0.0 && mu_front * fi <= wheel_max && mu_rear * ri <= wheel_max {
            return linear;
        }
    }
    // residual(M) = M_in(a_y(M)) − M: > 0 below the fixed point, ≤ 0 above.
    let mut lo = 0.0;
    let mut hi = moment_at(ay_of(0.0));
    if !(hi > 0.0) || !hi.is_finite() {
        return 0.0;
    }
    for _ in 0..MOMENT_BISECTION_ITERATIONS {
        let mid = 0.5 * (lo + hi);
        if moment_at(ay_of(mid)) - mid > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    // `lo` keeps residual > 0: the brakes deliver at least this much.
    lo
}

/// Steady-state curvature from a yaw moment M at δ = 0, 1/m (≥ 0).
///
/// Solving the single-track steady state with an external yaw moment:
///
/// ρ = M·(C_f + C_r) / (C_f C_r l² − m v² (a C_f − b C_r)).
///
/// (The paper's eq. capability2 has C_f C_r without l², dimensionally
/// inconsistent, and the speed term with the opposite sign, which makes it
/// diverge at a finite speed for an understeering car.) The denominator is
/// floored at 0.1·C_f C_r l² for an oversteering car near its critical speed.
#[must_use]
pub fn differential_braking_curvature_per_m(
    vehicle: &Vehicle,
    speed_mps: f64,
    yaw_moment_nm: f64,
) -> f64 {
    let cf = vehicle.cornering_stiffness_front_n_per_rad;
    let cr = vehicle.cornering_stiffness_rear_n_per_rad;
    let l = vehicle.wheelbase_m();
    let a = vehicle.cog_to_front_axle_m;
    let b = vehicle.cog_to_rear_axle_m;
    let standstill = cf * cr * l * l;
    let denominator = (standstill - vehicle.mass_kg * speed_mps * speed_mps * (a * cf - b * cr))
        .max(STEADY_STATE_DENOMINATOR_FLOOR * standstill);
    abs(yaw_moment_nm) * (cf + cr) / denominator
}

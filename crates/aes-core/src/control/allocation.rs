//! Differential-brake allocation: yaw moment M_z → four wheel brake forces
//! (paper §IV-G, end), and the per-wheel force limits.
//!
//! # Moment equation
//! The paper's M_z = (t_w/2)·(−F_x,fl + F_x,fr − F_x,rl + F_x,rr) with
//! longitudinal tyre forces F_x < 0 when braking. With brake-force magnitudes
//! F_i = −F_x,i ≥ 0: M_z = (t_w/2)·(F_fl − F_fr + F_rl − F_rr). A positive
//! (left, counter-clockwise) moment therefore brakes the **left** wheels, and
//! one side must carry F_side = 2·|M_z|/t_w in total.
//!
//! The paper allocates F_brake = max(0, t_w·M_z/2)·i_f: that is N·m² rather
//! than N (t_w multiplies instead of divides) and would realise
//! (t_w/2)²·M_z instead of M_z. Here the side force is 2·M_z/t_w, split
//! i_f : i_r = `brake_split_front` : (1 − `brake_split_front`).
//!
//! # Limits
//! If the front (rear) wheel of the braking side would exceed its limit the
//! excess moves to the rear (front) wheel of the same side, which leaves M_z
//! unchanged; only when both wheels of the side are at their limits is the
//! moment short, and then the achieved moment is reported and `saturated` is
//! set. The other side is never braked (that would only reduce M_z).
//!
//! The limits are μ·F_z per wheel with quasi-static load transfer, capped by
//! the actuator's `max_brake_force_per_wheel_n` ([`wheel_force_limits_n`]).

use crate::math::{clamp, GRAVITY_MPS2};
use crate::tuning::Tuning;
use crate::vehicle::Vehicle;

/// Index of the front-left wheel in the `[fl, fr, rl, rr]` arrays.
pub const FL: usize = 0;
/// Index of the front-right wheel.
pub const FR: usize = 1;
/// Index of the rear-left wheel.
pub const RL: usize = 2;
/// Index of the rear-right wheel.
pub const RR: usize = 3;

/// Result of [`allocate_brakes`].
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct BrakeAllocation {
    /// Brake-force magnitudes [fl, fr, rl, rr], N, each in [0, limit].
    pub forces_n: [f64; 4],
    /// The yaw moment these forces produce, (t_w/2)(F_fl − F_fr + F_rl − F_rr),
    /// N·m (equal to the command unless `saturated`).
    pub achieved_yaw_moment_nm: f64,
    /// Both wheels of the braking side are at their limits and the commanded
    /// moment is not reached.
    pub saturated: bool,
}

/// Yaw moment of brake-force magnitudes `forces_n` = [fl, fr, rl, rr]:
/// (t_w/2)·(F_fl − F_fr + F_rl − F_rr), N·m (the paper's equation with
/// F_x = −F).
#[must_use]
pub fn yaw_moment_of_forces_nm(vehicle: &Vehicle, forces_n: [f64; 4]) -> f64 {
    let [fl, fr, rl, rr] = forces_n;
    0.5 * vehicle.track_width_m * (fl - fr + rl - rr)
}

fn sane_limit(x: f64) -> f64 {
    if x.is_finite() && x > 0.0 {
        x
    } else {
        0.0
    }
}

/// Allocates the yaw moment `yaw_moment_nm` (N·m, positive to the left) to
/// brake forces on one side of the car, front share `tuning.brake_split_front`,
/// within `wheel_force_limits_n` = [fl, fr, rl, rr] (N).
///
/// Never fails: a non-finite moment gives zero forces; a non-finite or
/// negative limit counts as 0.
#[must_use]
pub fn allocate_brakes(
    vehicle: &Vehicle,
    tuning: &Tuning,
    yaw_moment_nm: f64,
    wheel_force_limits_n: [f64; 4],
) -> BrakeAllocation {
    allocate_brakes_with_front_share(
        vehicle,
        tuning.brake_split_front,
        yaw_moment_nm,
        wheel_force_limits_n,
    )
}

/// [`allocate_brakes`] with the front share `front_share` ∈ [0, 1] given
/// (clamped) instead of `tuning.brake_split_front`; what the front wheel
/// cannot take goes to the rear wheel of the same side and back.
#[inline]
#[must_use]
pub fn allocate_brakes_with_front_share(
    vehicle: &Vehicle,
    front_share: f64,
    yaw_moment_nm: f64,
    wheel_force_limits_n: [f64; 4],
) -> BrakeAllocation {
    let limits = wheel_force_limits_n.map(sane_limit);
    if !yaw_moment_nm.is_finite() || yaw_moment_nm == 0.0 || !(vehicle.track_width_m > 0.0) {
        return BrakeAllocation::default();
    }
    let i_f = clamp(front_share, 0.0, 1.0);
    let side_force = 2.0 * crate::math::abs(yaw_moment_nm) / vehicle.track_width_m;
    let (front_idx, rear_idx) = if yaw_moment_nm > 0.0 {
        (FL, RL)
    } else {
        (FR, RR)
    };
    let lim_front = limits.get(front_idx).copied().unwrap_or(0.0);
    let lim_rear = limits.get(rear_idx).copied().unwrap_or(0.0);

    let mut front = i_f * side_force;
    let mut rear = side_force - front;
    if front > lim_front {
        rear += front - lim_front;
        front = lim_front;
    }
    if rear > lim_rear {
        front = (front + (rear - lim_rear)).min(lim_front);
        rear = lim_rear;
    }
    // Last line of defence against rounding: stay inside [0, limit].
    front = clamp(front, 0.0, lim_front);
    rear = clamp(rear, 0.0, lim_rear);
    let saturated = side_force > lim_front + lim_rear;

    let mut forces_n = [0.0; 4];
    if let Some(f) = forces_n.get_mut(front_idx) {
        *f = front;
    }
    if let Some(f) = forces_n.get_mut(rear_idx) {
        *f = rear;
    }
    BrakeAllocation {
        forces_n,
        achieved_yaw_moment_nm: yaw_moment_of_forces_nm(vehicle, forces_n),
        saturated,
    }
}

/// Brake forces for a deceleration request `decel_mps2` (≥ 0) together with
/// a yaw moment `yaw_moment_nm`, within `wheel_force_limits_n`.
///
/// 1. **Deceleration**: m·a split over the axles in proportion to their
///    quasi-static loads at a (ideal brake-force distribution: front share
///    (g·b + a·h)/(g·l), clamped to [0, 1]), half per wheel, each wheel
///    clipped to its limit.
/// 2. **Yaw moment** on top: the side force 2|M_z|/t_w is added to the
///    braking side within each wheel's remaining headroom (front share
///    `brake_split_front`, the excess to the other wheel of the side);
///    what does not fit is taken off the other side's deceleration forces
///    (which turns the car the same way). The yaw moment is kept at the
///    cost of deceleration; only when the braking side is at its limits and
///    the other side is released is it short (`saturated`).
///
/// Never fails: non-finite inputs count as 0.
#[must_use]
pub fn allocate_deceleration_and_yaw_moment(
    vehicle: &Vehicle,
    tuning: &Tuning,
    decel_mps2: f64,
    yaw_moment_nm: f64,
    wheel_force_limits_n: [f64; 4],
) -> BrakeAllocation {
    let limits = wheel_force_limits_n.map(sane_limit);
    let a = if decel_mps2.is_finite() && decel_mps2 > 0.0 {
        decel_mps2
    } else {
        0.0
    };
    let m_z = if yaw_moment_nm.is_finite() && vehicle.track_width_m > 0.0 {
        yaw_moment_nm
    } else {
        0.0
    };
    let l = vehicle.wheelbase_m();
    let front_share = clamp(
        (GRAVITY_MPS2 * vehicle.cog_to_rear_axle_m + a * vehicle.cog_height_m) / (GRAVITY_MPS2 * l),
        0.0,
        1.0,
    );
    let total = vehicle.mass_kg * a;
    let base_front = 0.5 * total * front_share;
    let base_rear = 0.5 * total - base_front;
    let mut forces = [base_front, base_front, base_rear, base_rear];
    for (f, lim) in forces.iter_mut().zip(limits) {
        *f = clamp(*f, 0.0, lim);
    }
    let mut saturated = false;
    if m_z != 0.0 {
        let (front_idx, rear_idx, other_front, other_rear) = if m_z > 0.0 {
            (FL, RL, FR, RR)
        } else {
            (FR, RR, FL, RL)
        };
        let i_f = clamp(tuning.brake_split_front, 0.0, 1.0);
        let mut needed = 2.0 * crate::math::abs(m_z) / vehicle.track_width_m;
        let get = |f: &[f64; 4], i: usize| f.get(i).copied().unwrap_or(0.0);
        let lim = |i: usize| limits.get(i).copied().unwrap_or(0.0);
        // Add to the braking side within its headroom.
        let head_front = (lim(front_idx) - get(&forces, front_idx)).max(0.0);
        let head_rear = (lim(rear_idx) - get(&forces, rear_idx)).max(0.0);
        let mut add_front = (i_f * needed).min(head_front);
        let mut add_rear = (needed - add_front).min(head_rear);
        add_front = (needed - add_rear).min(head_front);
        add_rear = add_rear.max(0.0);
        add_front = add_front.max(0.0);
        needed -= add_front + add_rear;
        if let Some(f) = forces.get_mut(front_idx) {
            *f += add_front;
        }
        if let Some(f) = forces.get_mut(rear_idx) {
            *f += add_rear;
        }
        // Release the other side for the rest.
        for i in [other_front, other_rear] {
            if needed <= 0.0 {
                break;
            }
            if let Some(f) = forces.get_mut(i) {
                let take = f.min(needed);
                *f -= take;
                needed -= take;
            }
        }
        saturated = needed > 1e-9;
    }
    for (f, lim) in forces.iter_mut().zip(limits) {
        *f = clamp(*f, 0.0, lim);
    }
    BrakeAllocation {
        forces_n: forces,
        achieved_yaw_moment_nm: yaw_moment_of_forces_nm(vehicle, forces),
        saturated,
    }
}

/// Largest brake force per wheel [fl, fr, rl, rr], N: μ·F_z with quasi-static
/// load transfer, capped by `vehicle.max_brake_force_per_wheel_n`, all zero
/// when `actuator_ok` is false.
///
/// Normal loads (h = `cog_height_m`, a_x < 0 when braking, a_y > 0 to the
/// left):
/// ```text
/// F_z,front = m g b/l − m a_x h/l,          F_z,rear = m g a/l + m a_x h/l
/// F_z,fl/fr = F_z,front/2 ∓ m a_y h b/(l t_w),  F_z,rl/rr = F_z,rear/2 ∓ m a_y h a/(l t_w)
/// ```
/// (the lateral transfer of each axle is its share F_y,axle·h/t_w of the
/// steady lateral force, F_y,front = m a_y b/l; roll stiffness distribution is
/// not modelled). Loads are clamped at 0 (wheel lift-off).
///
/// Never fails: a non-finite `mu`, `accel_x_mps2` or `accel_y_mps2`, or a
/// negative μ, gives zero limits (no brake intervention without a trustworthy
/// friction estimate).
#[must_use]
pub fn wheel_force_limits_n(
    vehicle: &Vehicle,
    mu: f64,
    accel_x_mps2: f64,
    accel_y_mps2: f64,
    actuator_ok: bool,
) -> [f64; 4] {
    if !actuator_ok
        || !(mu > 0.0)
        || !mu.is_finite()
        || !accel_x_mps2.is_finite()
        || !accel_y_mps2.is_finite()
    {
        return [0.0; 4];
    }
    let m = vehicle.mass_kg;
    let h = vehicle.cog_height_m;
    let l = vehicle.wheelbase_m();
    let tw = vehicle.track_width_m;
    let (a, b) = (vehicle.cog_to_front_axle_m, vehicle.cog_to_rear_axle_m);
    let pitch = m * accel_x_mps2 * h / l;
    let front = m * GRAVITY_MPS2 * b / l - pitch;
    let rear = m * GRAVITY_MPS2 * a / l + pitch;
    let roll_front = m * accel_y_mps2 * h * b / (l * tw);
    let roll_rear = m * accel_y_mps2 * h * a / (l * tw);
    let loads = [
        0.5 * front - roll_front,
        0.5 * front + roll_front,
        0.5 * rear - roll_rear,
        0.5 * rear + roll_rear,
    ];
    let cap = sane_limit(vehicle.max_brake_force_per_wheel_n);
    loads.map(|fz| {
        let lim = mu * fz.max(0.0);
        if lim.is_finite() {
            clamp(lim, 0.0, cap)
        } else {
            0.0
        }
    })
}

#[cfg(test)]
#[allow(clippy::arithmetic_side_effects, clippy::needless_range_loop)]
mod tests {
    use super::*;

    #[test]
    fn deceleration_with_yaw_moment_keeps_the_moment_within_the_limits() {
        let v = Vehicle::passenger_car();
        let t = Tuning::standard();
        let lim = wheel_force_limits_n(&v, 1.0, -6.0, 0.0, true);
        // Deceleration only: sums to m·a, symmetric, front-heavy.
        let a = allocate_deceleration_and_yaw_moment(&v, &t, 6.0, 0.0, lim);
        let total: f64 = a.forces_n.iter().sum();
        assert!((total - v.mass_kg * 6.0).abs() < 1e-6, "{total}");
        assert!((a.forces_n[FL] - a.forces_n[FR]).abs() < 1e-9);
        assert!(a.forces_n[FL] > a.forces_n[RL]);
        assert!(a.achieved_yaw_moment_nm.abs() < 1e-9 && !a.saturated);
        // With a yaw moment: realised exactly, every wheel within its limit,
        // the deceleration kept where the headroom allows.
        for m_z in [-3000.0, -500.0, 800.0, 4000.0] {
            let a = allocate_deceleration_and_yaw_moment(&v, &t, 3.0, m_z, lim);
            assert!(
                (a.achieved_yaw_moment_nm - m_z).abs() < 1e-6,
                "{m_z}: {a:?}"
            );
            for i in 0..4 {
                assert!(a.forces_n[i] >= 0.0 && a.forces_n[i] <= lim[i] + 1e-9);
            }
            let total: f64 = a.forces_n.iter().sum();
            assert!(total >= v.mass_kg * 3.0 - 1e-6, "{m_z}: {total}");
        }
        // At full deceleration (every wheel at its limit) the moment is
        // realised by releasing the other side.
        let cap = crate::capability::max_deceleration_mps2(&v, 1.0, 1.0, 1.0, 1.0);
        let lim = wheel_force_limits_n(&v, 1.0, cap, 0.0, true);
        let a = allocate_deceleration_and_yaw_moment(&v, &t, -cap, 2000.0, lim);
        assert!((a.achieved_yaw_moment_nm - 2000.0).abs() < 1e-6, "{a:?}");
        // Beyond what one side can give: saturated, the other side released.
        let a = allocate_deceleration_and_yaw_moment(&v, &t, 0.0, 1e6, lim);
        assert!(a.saturated && a.forces_n[FR] == 0.0 && a.forces_n[RR] == 0.0);
        // Non-finite inputs: nothing.
        let a = allocate_deceleration_and_yaw_moment(&v, &t, f64::NAN, f64::NAN, lim);
        assert_eq!(a.forces_n, [0.0; 4]);
    }

    #[test]
    fn static_limits_sum_to_mu_m_g_when_uncapped() {
        let mut v = Vehicle::passenger_car();
        v.max_brake_force_per_wheel_n = 1e9;
        let lim = wheel_force_limits_n(&v, 0.9, 0.0, 0.0, true);
        let total: f64 = lim.iter().sum();
        assert!((total - 0.9 * v.mass_kg * GRAVITY_MPS2).abs() < 1e-6);
        assert!((lim[FL] - lim[FR]).abs() < 1e-9 && lim[FL] > lim[RL]);
        // Braking moves load forward, a left turn moves it to the right wheels.
        let lim = wheel_force_limits_n(&v, 0.9, -6.0, 4.0, true);
        let total: f64 = lim.iter().sum();
        assert!((total - 0.9 * v.mass_kg * GRAVITY_MPS2).abs() < 1e-6);
        assert!(lim[FR] > lim[FL] && lim[RR] > lim[RL]);
        let front_share = (lim[FL] + lim[FR]) / total;
        let expected =
            (v.cog_to_rear_axle_m + 6.0 / GRAVITY_MPS2 * v.cog_height_m) / v.wheelbase_m();
        assert!((front_share - expected).abs() < 1e-9);
    }

    #[test]
    fn limits_are_capped_and_faults_give_zero() {
        let v = Vehicle::passenger_car();
        let lim = wheel_force_limits_n(&v, 1.2, 0.0, 0.0, true);
        assert!(lim.iter().all(|f| *f <= v.max_brake_force_per_wheel_n));
        assert_eq!(wheel_force_limits_n(&v, 1.0, 0.0, 0.0, false), [0.0; 4]);
        assert_eq!(wheel_force_limits_n(&v, f64::NAN, 0.0, 0.0, true), [0.0; 4]);
        assert_eq!(
            wheel_force_limits_n(&v, 1.0, f64::INFINITY, 0.0, true),
            [0.0; 4]
        );
        // Extreme lateral acceleration lifts the inner wheels: limit 0, not negative.
        let lim = wheel_force_limits_n(&v, 1.0, 0.0, 30.0, true);
        assert_eq!(lim[FL], 0.0);
        assert_eq!(lim[RL], 0.0);
    }

    #[test]
    fn allocation_splits_front_rear_and_shifts_on_saturation() {
        let v = Vehicle::passenger_car();
        let t = Tuning::standard();
        let big = [1e9; 4];
        let m = 2000.0;
        let a = allocate_brakes(&v, &t, m, big);
        let side = 2.0 * m / v.track_width_m;
        assert!((a.forces_n[FL] - t.brake_split_front * side).abs() < 1e-9);
        assert!((a.forces_n[RL] - (1.0 - t.brake_split_front) * side).abs() < 1e-9);
        assert_eq!(a.forces_n[FR], 0.0);
        assert_eq!(a.forces_n[RR], 0.0);
        // Front-left limited: the rear-left takes the rest, moment exact.
        let a = allocate_brakes(&v, &t, m, [500.0, 1e9, 1e9, 1e9]);
        assert_eq!(a.forces_n[FL], 500.0);
        assert!((a.achieved_yaw_moment_nm - m).abs() < 1e-9 && !a.saturated);
        // Rear-right limited for a right moment: the front-right takes the rest.
        let a = allocate_brakes(&v, &t, -m, [1e9, 1e9, 1e9, 100.0]);
        assert_eq!(a.forces_n[RR], 100.0);
        assert!((a.achieved_yaw_moment_nm + m).abs() < 1e-9 && !a.saturated);
        // Both limited: saturated, achieved moment reported.
        let a = allocate_brakes(&v, &t, m, [300.0, 1e9, 400.0, 1e9]);
        assert!(a.saturated);
        assert!((a.achieved_yaw_moment_nm - 0.5 * v.track_width_m * 700.0).abs() < 1e-9);
    }

    #[test]
    fn non_finite_inputs_give_zero_forces() {
        let v = Vehicle::passenger_car();
        let t = Tuning::standard();
        for m in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0] {
            let a = allocate_brakes(&v, &t, m, [1e4; 4]);
            assert_eq!(a.forces_n, [0.0; 4]);
            assert_eq!(a.achieved_yaw_moment_nm, 0.0);
        }
        let a = allocate_brakes(&v, &t, 1000.0, [f64::NAN, -5.0, f64::INFINITY, 1e4]);
        assert_eq!(a.forces_n[FL], 0.0);
        assert!(a.forces_n.iter().all(|f| f.is_finite() && *f >= 0.0));
    }
}

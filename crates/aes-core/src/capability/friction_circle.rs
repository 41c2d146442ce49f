//! The friction circle of the planned manoeuvre (issue 12, item 4; derived
//! in docs/paper-notes.md, "Friction-circle margin").
//!
//! The paper limits the lateral demand by ρ_fric = μg/v² alone (eq.
//! capability3) and adds differential braking's curvature on top, as if
//! braking the inner wheels cost no lateral grip. Per axle j (front f,
//! rear r) the tyres can deliver √(F_x,j² + F_y,j²) ≤ η·μ·F_z,j, with η =
//! `tuning.max_friction_utilisation` the share of the circle the plan may
//! use (the rest is the tracking feedback's reserve and covers the tyre's
//! non-linearity). In a steady turn at lateral acceleration a_y ≥ 0 with a
//! braking yaw moment M ≥ 0 towards the turn:
//!
//! ```text
//! F_y,f = (m a_y b − M)/l,     F_y,r = (m a_y a + M)/l          (force and moment balance)
//! F_s   = 2M/w                 one side's brake force, split over the axles
//! F_x,j = F_s · F_z,j/(F_z,f + F_z,r)                          like the loads
//! F_z,j = axle loads at a_x − F_s/m                            (load transfer of the braking)
//! R_j   = √((η μ_j F_z,j)² − F_x,j²)                           lateral force left on axle j
//! a_y  ≤ min((l R_f + M)/(m b), (l R_r − M)/(m a))
//! ```
//!
//! so the moment shifts lateral force onto the rear axle and takes grip
//! from both: the rear saturates first and the car oversteers. Without
//! braking (M = 0, a_x = 0) the bound is exactly η·μ·g.
//!
//! [`friction_circle_curvature_per_m`] chooses the moment M ∈ [0, M_max]
//! that maximises the planned curvature
//! min(ρ_steering + ρ_diff(M), a_y,circle(M)/v²): the first term rises with
//! M, the second falls, so the optimum is M_max or their crossing (found by
//! bisection, [`MOMENT_BISECTION_STEPS`] steps).

use super::braking::axle_loads_n;
use super::differential::differential_braking_curvature_per_m;
use super::threshold::CURVATURE_SPEED_FLOOR_MPS;
use crate::math::{sqrt, GRAVITY_MPS2};
use crate::tuning::Tuning;
use crate::vehicle::Vehicle;

/// Bisection steps on the yaw moment (2⁻⁶⁰ of M_max).
pub const MOMENT_BISECTION_STEPS: usize = 60;

/// Largest lateral acceleration a_y ≥ 0, m/s², inside the friction circles
/// of both axles (module docs) with a braking yaw moment `yaw_moment_nm`
/// (≥ 0, towards the turn; a negative value counts as 0) on top of the
/// longitudinal acceleration `accel_x_mps2` (the load transfer), utilisation
/// η = `tuning.max_friction_utilisation`. 0 when the moment's own brake
/// force already fills a circle.
#[must_use]
pub fn friction_circle_lateral_accel_mps2(
    vehicle: &Vehicle,
    tuning: &Tuning,
    mu_front: f64,
    mu_rear: f64,
    accel_x_mps2: f64,
    yaw_moment_nm: f64,
) -> f64 {
    let m = vehicle.mass_kg;
    let l = vehicle.wheelbase_m();
    let (a, b) = (vehicle.cog_to_front_axle_m, vehicle.cog_to_rear_axle_m);
    let moment = if yaw_moment_nm > 0.0 {
        yaw_moment_nm
    } else {
        0.0
    };
    let side_force = 2.0 * moment / vehicle.track_width_m;
    let (front, rear) = axle_loads_n(vehicle, accel_x_mps2 - side_force / m);
    let total = front + rear;
    if !(total > 0.0) {
        return 0.0;
    }
    let eta = tuning.max_friction_utilisation;
    let left = |mu: f64, load: f64| {
        let circle = eta * mu.max(0.0) * load;
        let fx = side_force * load / total;
        sqrt((circle * circle - fx * fx).max(0.0))
    };
    let r_f = left(mu_front, front);
    let r_r = left(mu_rear, rear);
    let by_front = (l * r_f + moment) / (m * b);
    let by_rear = (l * r_r - moment) / (m * a);
    let ay = by_front.min(by_rear);
    if ay > 0.0 {
        ay
    } else {
        0.0
    }
}

/// The planned curvature limit of one scenario inside the friction circle
/// (module docs), 1/m, and the yaw moment it plans with, N·m.
///
/// `steering_curvature_per_m` is ρ_steering (0 without steering),
/// `max_yaw_moment_nm` the differential-braking capability M_max (0
/// without), `accel_x_mps2` the longitudinal acceleration at the start of
/// the evasion; the curvature of a moment is
/// [`differential_braking_curvature_per_m`]. The result r satisfies
/// r = min(ρ_steering + ρ_diff(M), a_y,circle(M)/v²) ≤ ρ_steering +
/// ρ_diff(M_max) with M the returned moment, and is the largest such value
/// over M ∈ [0, M_max] (to the bisection's resolution).
#[must_use]
#[allow(clippy::too_many_arguments)]
pub fn friction_circle_curvature_per_m(
    vehicle: &Vehicle,
    tuning: &Tuning,
    mu_front: f64,
    mu_rear: f64,
    accel_x_mps2: f64,
    speed_mps: f64,
    steering_curvature_per_m: f64,
    max_yaw_moment_nm: f64,
) -> (f64, f64) {
    let v = speed_mps.max(CURVATURE_SPEED_FLOOR_MPS);
    let v2 = v * v;
    let gain = differential_braking_curvature_per_m(vehicle, speed_mps, 1.0);
    let rising = |moment: f64| steering_curvature_per_m + gain * moment;
    let falling = |moment: f64| {
        friction_circle_lateral_accel_mps2(vehicle, tuning, mu_front, mu_rear, accel_x_mps2, moment)
            / v2
    };
    let m_max = if max_yaw_moment_nm > 0.0 && max_yaw_moment_nm.is_finite() {
        max_yaw_moment_nm
    } else {
        0.0
    };
    if rising(m_max) <= falling(m_max) {
        return (rising(m_max), m_max);
    }
    if rising(0.0) >= falling(0.0) {
        return (falling(0.0), 0.0);
    }
    // rising(lo) < falling(lo), rising(hi) > falling(hi).
    let (mut lo, mut hi) = (0.0, m_max);
    for _ in 0..MOMENT_BISECTION_STEPS {
        let mid = 0.5 * (lo + hi);
        if rising(mid) < falling(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (rising(lo).min(falling(lo)), lo)
}

/// Deceleration left inside the friction circle at lateral acceleration
/// `lateral_accel_mps2`, m/s² (≥ 0): √((η μ g)² − a_y²), for braking while
/// the car turns (the stabilisation phase; a braking policy during an
/// evasion).
#[must_use]
pub fn friction_circle_deceleration_reserve_mps2(
    tuning: &Tuning,
    mu: f64,
    lateral_accel_mps2: f64,
) -> f64 {
    let grip = tuning.max_friction_utilisation * mu.max(0.0) * GRAVITY_MPS2;
    let ay = if lateral_accel_mps2.is_finite() {
        lateral_accel_mps2
    } else {
        grip
    };
    sqrt((grip * grip - ay * ay).max(0.0))
}

#[cfg(test)]
#[allow(clippy::arithmetic_side_effects)]
mod tests {
    use super::*;

    #[test]
    fn without_braking_the_circle_is_eta_mu_g() {
        let v = Vehicle::passenger_car();
        let t = Tuning::standard();
        for mu in [0.3, 0.7, 1.2] {
            let ay = friction_circle_lateral_accel_mps2(&v, &t, mu, mu, 0.0, 0.0);
            let want = t.max_friction_utilisation * mu * GRAVITY_MPS2;
            assert!((ay - want).abs() < 1e-9 * want, "{ay} vs {want}");
        }
    }

    /// Every axle's force at the bound is inside its circle, and the bound is
    /// tight on one axle; a larger moment leaves less lateral acceleration.
    #[test]
    fn the_bound_fills_one_axle_circle_and_falls_with_the_moment() {
        let v = Vehicle::passenger_car();
        let t = Tuning::standard();
        let (m, l) = (v.mass_kg, v.wheelbase_m());
        let (a, b) = (v.cog_to_front_axle_m, v.cog_to_rear_axle_m);
        let mu = 0.8;
        let mut previous = f64::INFINITY;
        for k in 0..=10 {
            let moment = 500.0 * f64::from(k);
            let ay = friction_circle_lateral_accel_mps2(&v, &t, mu, mu, 0.0, moment);
            assert!(ay <= previous + 1e-12);
            previous = ay;
            let fs = 2.0 * moment / v.track_width_m;
            let (zf, zr) = axle_loads_n(&v, -fs / m);
            let fyf = (m * ay * b - moment) / l;
            let fyr = (m * ay * a + moment) / l;
            let use_f = (fyf.hypot(fs * zf / (zf + zr))) / (t.max_friction_utilisation * mu * zf);
            let use_r = (fyr.hypot(fs * zr / (zf + zr))) / (t.max_friction_utilisation * mu * zr);
            assert!(
                use_f <= 1.0 + 1e-9 && use_r <= 1.0 + 1e-9,
                "{use_f} {use_r}"
            );
            if ay > 0.0 {
                assert!((use_f.max(use_r) - 1.0).abs() < 1e-9, "{use_f} {use_r}");
            }
        }
        // The rear axle binds once the moment pushes lateral force onto it.
        let ay = friction_circle_lateral_accel_mps2(&v, &t, mu, mu, 0.0, 3000.0);
        assert!(ay < t.max_friction_utilisation * mu * GRAVITY_MPS2);
    }

    #[test]
    fn the_planned_moment_maximises_the_curvature() {
        let v = Vehicle::passenger_car();
        let t = Tuning::standard();
        for (mu, speed, steer, m_max) in [
            (0.5, 20.0, 0.0, 6000.0),
            (0.9, 22.0, 0.004, 8000.0),
            (1.2, 15.0, 0.5, 8000.0),
            (0.3, 25.0, 0.0, 0.0),
        ] {
            let (rho, moment) =
                friction_circle_curvature_per_m(&v, &t, mu, mu, 0.0, speed, steer, m_max);
            assert!((0.0..=m_max).contains(&moment));
            let value = |mm: f64| {
                (steer + differential_braking_curvature_per_m(&v, speed, mm)).min(
                    friction_circle_lateral_accel_mps2(&v, &t, mu, mu, 0.0, mm) / (speed * speed),
                )
            };
            assert!((rho - value(moment)).abs() < 1e-12);
            for k in 0..=50 {
                let mm = m_max * f64::from(k) / 50.0;
                assert!(value(mm) <= rho + 1e-9, "mu {mu}: M {mm} beats the optimum");
            }
        }
    }

    #[test]
    fn the_deceleration_reserve_closes_the_circle() {
        let t = Tuning::standard();
        let grip = t.max_friction_utilisation * 0.9 * GRAVITY_MPS2;
        let ax = friction_circle_deceleration_reserve_mps2(&t, 0.9, 4.0);
        assert!((ax.hypot(4.0) - grip).abs() < 1e-9);
        assert_eq!(
            friction_circle_deceleration_reserve_mps2(&t, 0.9, 50.0),
            0.0
        );
        assert_eq!(
            friction_circle_deceleration_reserve_mps2(&t, 0.9, f64::NAN),
            0.0
        );
    }
}

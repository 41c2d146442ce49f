//! Curvature limits that bound every scenario (paper §IV-A, eq. capability3
//! and capability4): the friction limit μ·g/v² and the limit of the tuning's
//! speed-scheduled lateral-acceleration threshold table a_y,threshold(v)/v².

use crate::math::GRAVITY_MPS2;
use crate::tuning::Tuning;

/// Speed floor, m/s, of the friction and threshold curvatures a_y/v²: at
/// 0.1 m/s and μ = 1 they are 980 1/m, far above the kinematic δ_max/l, so the
/// floor never binds in practice and only keeps the numbers finite.
pub const CURVATURE_SPEED_FLOOR_MPS: f64 = 0.1;

/// Friction curvature limit ρ_max,fric = min(μ_f, μ_r)·g / v², 1/m
/// (eq. capability3), with v floored at [`CURVATURE_SPEED_FLOOR_MPS`].
#[must_use]
pub fn friction_curvature_per_m(mu_front: f64, mu_rear: f64, speed_mps: f64) -> f64 {
    let v = speed_mps.max(CURVATURE_SPEED_FLOOR_MPS);
    mu_front.min(mu_rear).max(0.0) * GRAVITY_MPS2 / (v * v)
}

/// Threshold curvature ρ_max,threshold = a_y,threshold(v) / v², 1/m
/// (eq. capability4), with v floored at [`CURVATURE_SPEED_FLOOR_MPS`].
#[must_use]
pub fn threshold_curvature_per_m(tuning: &Tuning, speed_mps: f64) -> f64 {
    let v = speed_mps.max(CURVATURE_SPEED_FLOOR_MPS);
    tuning.lateral_accel_threshold_at(speed_mps) / (v * v)
}

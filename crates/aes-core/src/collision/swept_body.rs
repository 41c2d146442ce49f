//! Growth of a box that covers its motion over half a sample interval, so a
//! check at sampled instants stays conservative in continuous time.
//!
//! A rigid body with reference point P (ego: the CoG; target: its box
//! centre), heading ψ, speed ≤ v̄ and |ψ̇| ≤ ω̄ moves for |τ| ≤ h (h = Δt/2).
//! Let Δψ = ω̄·h. In the body frame at the sample:
//!
//! - translation of P: longitudinal ≤ v̄·h; lateral ≤ ∫₀^h v̄·sin(ω̄σ) dσ ≤
//!   v̄·ω̄·h²/2 when P moves along the heading (ego on its path, a CTRA
//!   target); ≤ v̄·h when the motion direction is free (an explicit
//!   trajectory);
//! - rotation about P of a body point at (x, y), |x| ≤ L, |y| ≤ W:
//!   longitudinal |x(cos Δψ − 1) − y sin Δψ| ≤ W·Δψ + L·Δψ²/2, lateral
//!   |x sin Δψ + y(cos Δψ − 1)| ≤ L·Δψ + W·Δψ²/2 (sin u ≤ u,
//!   1 − cos u ≤ u²/2 for all u ≥ 0).
//!
//! Every point of the body at t + τ therefore lies in the box at t grown by
//! the sums of those bounds along its own length and width axes. Because
//! each sample covers [t_k − h, t_k + h], the union of the grown boxes over
//! the grid covers the swept body over the whole span.

pub use crate::geometry::MotionBound;
use crate::geometry::Obb;
use crate::math::abs;

/// Growth of a box along its own axes, m.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct SweptGrowth {
    /// Added to the half length, m.
    pub longitudinal_m: f64,
    /// Added to the half width, m.
    pub lateral_m: f64,
}

/// The growth that covers `bound` over ±`half_window_s` for a body whose
/// points lie within `arm_long_m` (|x|) and `arm_lat_m` (|y|) of the
/// reference point (module docs for the equation).
#[must_use]
pub fn swept_growth(
    bound: &MotionBound,
    arm_long_m: f64,
    arm_lat_m: f64,
    half_window_s: f64,
) -> SweptGrowth {
    let v = abs(bound.speed_mps);
    let w = abs(bound.yaw_rate_radps);
    let h = abs(half_window_s);
    let (l, b) = (abs(arm_long_m), abs(arm_lat_m));
    let dpsi = w * h;
    let rot_long = b * dpsi + 0.5 * l * dpsi * dpsi;
    let rot_lat = l * dpsi + 0.5 * b * dpsi * dpsi;
    let lat_translation = if bound.heading_aligned {
        0.5 * v * w * h * h
    } else {
        v * h
    };
    SweptGrowth {
        longitudinal_m: v * h + rot_long,
        lateral_m: lat_translation + rot_lat,
    }
}

/// `obb` grown by `growth` along its own axes (the centre stays).
#[must_use]
pub fn grown(obb: &Obb, growth: &SweptGrowth) -> Obb {
    let mut out = *obb;
    out.half_length_m += growth.longitudinal_m;
    out.half_width_m += growth.lateral_m;
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn straight_motion_grows_only_along_the_heading() {
        let g = swept_growth(
            &MotionBound {
                speed_mps: 20.0,
                yaw_rate_radps: 0.0,
                heading_aligned: true,
            },
            2.9,
            1.0,
            0.05,
        );
        assert!((g.longitudinal_m - 1.0).abs() < 1e-12 && g.lateral_m == 0.0);
        let free = swept_growth(
            &MotionBound {
                speed_mps: 1.5,
                yaw_rate_radps: 0.0,
                heading_aligned: false,
            },
            0.25,
            0.25,
            0.05,
        );
        assert!((free.lateral_m - 0.075).abs() < 1e-12);
    }

    #[test]
    fn growth_covers_a_turning_body() {
        // A 4.8 × 1.9 box with the reference 1.2 m behind its centre turning
        // at 0.5 rad/s and 15 m/s on a circle: the grown box at τ = 0 must
        // contain every corner for τ in [−h, h].
        let (v, w, h) = (15.0, 0.5, 0.05);
        let (front, rear, half_w) = (3.6, -1.2, 0.95);
        let g = swept_growth(
            &MotionBound {
                speed_mps: v,
                yaw_rate_radps: w,
                heading_aligned: true,
            },
            front,
            half_w,
            h,
        );
        let centre = 0.5 * (front + rear);
        let half_l = 0.5 * (front - rear);
        for i in -20..=20 {
            let tau = h * f64::from(i) / 20.0;
            let psi = w * tau;
            let radius = v / w;
            let (px, py) = (radius * psi.sin(), radius * (1.0 - psi.cos()));
            for (cx, cy) in [
                (front, half_w),
                (front, -half_w),
                (rear, half_w),
                (rear, -half_w),
            ] {
                let x = px + cx * psi.cos() - cy * psi.sin();
                let y = py + cx * psi.sin() + cy * psi.cos();
                assert!(
                    (x - centre).abs() <= half_l + g.longitudinal_m + 1e-12,
                    "{tau}"
                );
                assert!(y.abs() <= half_w + g.lateral_m + 1e-12, "{tau}");
            }
        }
    }
}

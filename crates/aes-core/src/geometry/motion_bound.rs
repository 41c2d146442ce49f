//! Bounds on a body's motion over a time window: what a target's prediction
//! ([`crate::target`]) promises and what the swept-body growth of the
//! collision check ([`crate::collision::swept_body`]) consumes.

/// Bounds on a body's motion over a time window.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct MotionBound {
    /// Largest speed of the reference point, m/s (≥ 0).
    pub speed_mps: f64,
    /// Largest |yaw rate|, rad/s (≥ 0).
    pub yaw_rate_radps: f64,
    /// `true` when the reference point moves along the body heading (then
    /// the lateral translation is second order in h).
    pub heading_aligned: bool,
}

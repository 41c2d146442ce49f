//! Reference paths for the controller tests and benches.

use aes_core::math;

use crate::plant::clamp;

/// A sinusoidal lane change of `offset_m` in `duration_s` (T) at
/// `speed_mps` (u), starting `lead_s` into a straight road: curvature
/// κ(t) = κ_m·sin(ω·τ) for τ = t − lead in (0, T), else 0, with ω = 2π/T
/// and κ_m = 2π·offset/(u²T²) (the offset to first order in the heading);
/// heading ψ(t) = u·κ_m/ω·(1 − cos(ω·τ)) with τ clamped to [0, T] (the
/// integral of u·κ). The position is left to the caller's integrator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaneChange {
    /// Speed u, m/s.
    pub speed_mps: f64,
    /// Lateral offset, m (to first order).
    pub offset_m: f64,
    /// Duration T of the manoeuvre, s.
    pub duration_s: f64,
    /// Straight road before it, s.
    pub lead_s: f64,
}

impl LaneChange {
    /// Peak curvature κ_m, 1/m.
    #[must_use]
    pub fn peak_curvature_per_m(&self) -> f64 {
        let (u, t) = (self.speed_mps, self.duration_s);
        2.0 * core::f64::consts::PI * self.offset_m / (u * u * t * t)
    }

    /// ω = 2π/T, rad/s.
    fn omega_radps(&self) -> f64 {
        2.0 * core::f64::consts::PI / self.duration_s
    }

    /// Curvature κ(t), 1/m.
    #[must_use]
    pub fn curvature_per_m(&self, time_s: f64) -> f64 {
        let tau = time_s - self.lead_s;
        if tau > 0.0 && tau < self.duration_s {
            self.peak_curvature_per_m() * math::sin(self.omega_radps() * tau)
        } else {
            0.0
        }
    }

    /// Heading ψ(t), rad.
    #[must_use]
    pub fn heading_rad(&self, time_s: f64) -> f64 {
        let tau = clamp(time_s - self.lead_s, 0.0, self.duration_s);
        let w = self.omega_radps();
        self.speed_mps * self.peak_curvature_per_m() / w * (1.0 - math::cos(w * tau))
    }
}

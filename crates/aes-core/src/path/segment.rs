//! One polynomial piece of a [`Path`](super::Path) and its exact
//! integration (the model of [`super`]): speed and curvature linear in τ,
//! the heading the exact cubic, the position by a 4-point Gauss–Legendre
//! rule on sub-intervals of at most [`GL_MAX_HEADING_STEP_RAD`] of heading
//! change, or in closed form on a circular arc.

use super::{PathSample, GL_MAX_HEADING_STEP_RAD};
use crate::math::{abs, ceil, sin_cos, to_f64};
use crate::road::sinc;

/// Most Gauss–Legendre sub-intervals in one integration span (bounds the loop
/// for absurd inputs; 64 × 0.2 rad is two full turns).
const GL_MAX_SUBINTERVALS: usize = 64;

/// 4-point Gauss–Legendre nodes on [−1, 1].
const GL_NODES: [f64; 4] = [
    -0.861_136_311_594_052_6,
    -0.339_981_043_584_856_3,
    0.339_981_043_584_856_3,
    0.861_136_311_594_052_6,
];
/// 4-point Gauss–Legendre weights (sum 2).
const GL_WEIGHTS: [f64; 4] = [
    0.347_854_845_137_453_9,
    0.652_145_154_862_546_1,
    0.652_145_154_862_546_1,
    0.347_854_845_137_453_9,
];

/// Cached state at a breakpoint.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub(super) struct Node {
    pub(super) x_m: f64,
    pub(super) y_m: f64,
    pub(super) heading_rad: f64,
}

/// One polynomial piece of a path, starting at a breakpoint.
#[derive(Clone, Copy, Debug)]
pub(super) struct Segment {
    pub(super) start_s: f64,
    pub(super) speed_mps: f64,
    pub(super) accel_mps2: f64,
    pub(super) curvature_per_m: f64,
    pub(super) curvature_rate_per_m_s: f64,
    pub(super) start: Node,
}

impl Segment {
    #[inline]
    pub(super) fn speed(&self, tau: f64) -> f64 {
        self.speed_mps + self.accel_mps2 * tau
    }

    #[inline]
    pub(super) fn curvature(&self, tau: f64) -> f64 {
        self.curvature_per_m + self.curvature_rate_per_m_s * tau
    }

    /// ψ(τ), the exact cubic.
    #[inline]
    pub(super) fn heading(&self, tau: f64) -> f64 {
        let (v, a, rho, r) = (
            self.speed_mps,
            self.accel_mps2,
            self.curvature_per_m,
            self.curvature_rate_per_m_s,
        );
        self.start.heading_rad
            + tau * (v * rho + tau * (0.5 * (v * r + a * rho) + tau * (a * r / 3.0)))
    }

    /// Bound on |ψ̇| = |v·ρ| over [τa, τb] (both linear, so the product is
    /// bounded by the product of the end-point maxima).
    fn heading_rate_bound(&self, tau_a: f64, tau_b: f64) -> f64 {
        let v_max = abs(self.speed(tau_a)).max(abs(self.speed(tau_b)));
        let rho_max = abs(self.curvature(tau_a)).max(abs(self.curvature(tau_b)));
        v_max * rho_max
    }

    /// Displacement ∫_{τa}^{τb} v (cos ψ, sin ψ) dσ, m.
    pub(super) fn displacement(&self, tau_a: f64, tau_b: f64) -> (f64, f64) {
        let span = tau_b - tau_a;
        if !(span > 0.0) {
            return (0.0, 0.0);
        }
        if self.accel_mps2 == 0.0 && self.curvature_rate_per_m_s == 0.0 {
            // Circular arc (or straight line): chord of length L·sinc(φ/2)
            // along the mean heading.
            let length = self.speed_mps * span;
            let half_turn = 0.5 * self.curvature_per_m * length;
            let chord = length * sinc(half_turn);
            let (s, c) = sin_cos(self.heading(tau_a) + half_turn);
            return (chord * c, chord * s);
        }
        let turn = self.heading_rate_bound(tau_a, tau_b) * span;
        let pieces = subinterval_count(turn);
        let h = span / to_f64(pieces);
        let (mut dx, mut dy) = (0.0, 0.0);
        let mut lo = tau_a;
        for _ in 0..pieces {
            let mid = lo + 0.5 * h;
            for (node, weight) in GL_NODES.iter().zip(GL_WEIGHTS.iter()) {
                let tau = mid + 0.5 * h * node;
                let w = 0.5 * h * weight * self.speed(tau);
                let (s, c) = sin_cos(self.heading(tau));
                dx += w * c;
                dy += w * s;
            }
            lo += h;
        }
        (dx, dy)
    }

    /// The node at τb, advanced from `from` (the state at τa).
    #[inline]
    pub(super) fn advance(&self, from: Node, tau_a: f64, tau_b: f64) -> Node {
        let (dx, dy) = self.displacement(tau_a, tau_b);
        Node {
            x_m: from.x_m + dx,
            y_m: from.y_m + dy,
            heading_rad: self.heading(tau_b),
        }
    }
}

/// Number of Gauss–Legendre sub-intervals for a heading change `turn_rad`.
fn subinterval_count(turn_rad: f64) -> usize {
    let wanted = ceil(turn_rad / GL_MAX_HEADING_STEP_RAD);
    let mut n: usize = 1;
    // Bounded count-up instead of a float→int cast.
    while n < GL_MAX_SUBINTERVALS && to_f64(n) < wanted {
        n = n.saturating_add(1);
    }
    n
}

/// The sample at `time_s` on `seg`, τ = `tau` into it, at `node`.
#[inline]
pub(super) fn make_sample(time_s: f64, node: Node, seg: &Segment, tau: f64) -> PathSample {
    PathSample {
        time_s,
        x_m: node.x_m,
        y_m: node.y_m,
        heading_rad: node.heading_rad,
        curvature_per_m: seg.curvature(tau),
        speed_mps: seg.speed(tau),
        accel_x_mps2: seg.accel_mps2,
    }
}

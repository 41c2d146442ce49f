//! Pre-sampling of a planned path: is the whole body (plus margin) inside
//! the drivable limits, and how far does the path reach?
//!
//! The paper pre-samples with the discrete Fresnel recursion
//! ψ(k) = ψ(k−1) + ρ v Δt, y(k) = y(k−1) + sin ψ(k)·v Δt (first order: its
//! lateral error grows like ½·v·Δψ·Δt, about 1 cm for a 0.2 rad manoeuvre at
//! 20 m/s and Δt = 5 ms). Here the path's own exact sampler
//! ([`crate::path::Path::sampler`]) is used instead, at `presample_dt_s`, so
//! that the planner's check and every later consumer of the path (collision
//! check, tests) see the same positions.
//!
//! # One file
//! About 790 lines without the tests, kept as one file: this is one
//! algorithm of the planner. Its parts are the body and limits in road
//! coordinates, the fine grid that mirrors the sampler's, the certified
//! lower bounds between evaluated points, and the adaptive depth-first pass
//! that refines only where a bound does not prove the body inside. Each part
//! exists only for the pass, and the pass is specified by how they fit (the
//! bounds must hold on exactly the grid the pass walks). They have no use
//! alone, so a split would give files with no use alone either.

use core::f64::consts::{FRAC_PI_2, PI};

use heapless::Vec;

use crate::math::{abs, floor, hypot, sin, sin_cos, sqrt, to_f64};
use crate::path::{Path, PathSample, Side, MAX_SAMPLER_STEPS};

/// The body rectangle relative to the CoG, m.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Body {
    /// CoG → front bumper (> 0).
    pub front_m: f64,
    /// CoG → rear bumper (< 0).
    pub rear_m: f64,
    /// Half the width.
    pub half_width_m: f64,
}

impl Body {
    /// Square of the diagonal, m².
    fn diagonal_sq_m2(&self) -> f64 {
        let length = self.front_m - self.rear_m;
        let width = 2.0 * self.half_width_m;
        length * length + width * width
    }
}

/// Drivable limits (Frenet d) shrunk by the margin: the body must satisfy
/// right_m ≤ d ≤ left_m on the path's own side, and on the opposite side
/// must not pass the limit by more than it already does at t0 (a car that
/// overhangs the left limit may still evade to the right).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Limits {
    pub left_m: f64,
    pub right_m: f64,
    /// min(0, slack to the left limit at t0), m (≤ 0).
    pub left_allowance_m: f64,
    /// min(0, slack to the right limit at t0), m (≤ 0).
    pub right_allowance_m: f64,
}

impl Limits {
    /// The limits with the t0 allowances of a body at the origin with
    /// heading `heading_rad`.
    pub(crate) fn new(
        left_m: f64,
        right_m: f64,
        body: &Body,
        heading_rad: f64,
        kappa: f64,
    ) -> Self {
        let (s, c) = sin_cos(heading_rad);
        let (lo, hi) = body_extent(0.0, 0.0, (c, s), body, kappa);
        Self {
            left_m,
            right_m,
            left_allowance_m: (left_m - hi).min(0.0),
            right_allowance_m: (lo - right_m).min(0.0),
        }
    }

    /// Smallest slacks allowed (left, right) for a path of `side`.
    fn required(&self, side: Side) -> (f64, f64) {
        match side {
            Side::Left => (0.0, self.right_allowance_m),
            Side::Right => (self.left_allowance_m, 0.0),
        }
    }
}

/// Result of one pre-sampling pass.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Presample {
    /// Every presample had the body inside the limits.
    pub inside: bool,
    /// Smallest slack towards the path's side from `tail_from_s` on, m.
    pub tail_side_slack_m: f64,
    /// Largest σ·d of the reference point (samples and breakpoints), m.
    pub reach_m: f64,
    /// The d of largest magnitude (samples and breakpoints), m.
    pub extreme_m: f64,
}

/// The Frenet d of (x, y) alone: [`crate::road::to_road`]'s d formula
/// (2y − κ(x² + y²)) / (1 + √((xκ)² + (1 − yκ)²)) without the atan2 of s,
/// five times per presample on a curved road.
fn lateral_offset_m(x: f64, y: f64, kappa: f64) -> f64 {
    if kappa == 0.0 {
        return y;
    }
    let xk = x * kappa;
    let one_minus_yk = 1.0 - y * kappa;
    (2.0 * y - kappa * (x * x + y * y)) / (1.0 + sqrt(xk * xk + one_minus_yk * one_minus_yk))
}

/// Extreme lateral offsets (min d, max d) of the body at a pose: over the
/// corners, widened on a curved road by the edge bulge |κ|·D²/4 (D the body
/// diagonal; a straight edge maps to a curve in (s, d) whose d can pass its
/// end values by at most that — the same bound as
/// [`crate::drivable::DrivableSpace::contains_obb`], so both agree).
fn body_extent(x: f64, y: f64, direction: (f64, f64), body: &Body, kappa: f64) -> (f64, f64) {
    let (c, s) = direction;
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    for lx in [body.front_m, body.rear_m] {
        for ly in [body.half_width_m, -body.half_width_m] {
            let cx = x + c * lx - s * ly;
            let cy = y + s * lx + c * ly;
            let d = lateral_offset_m(cx, cy, kappa);
            lo = lo.min(d);
            hi = hi.max(d);
        }
    }
    let bulge = 0.25 * abs(kappa) * body.diagonal_sq_m2();
    (lo - bulge, hi + bulge)
}

/// Stride of the first level of the adaptive pass, in fine steps (a power
/// of two: every level's points are fine grid points with bit-identical
/// times, i·dt).
const LEVEL0_STRIDE: usize = 32;

/// Pending intervals of the depth-first refinement: one per halving level
/// (log2 of the first-level stride, at most 12 for 4096 steps) plus the
/// one being split.
const REFINE_STACK: usize = 16;

/// The fine grid of [`Path::sampler`] at `dt_s`: the step actually used and
/// the number of samples (times i·dt for i < n − 1, t9 for i = n − 1),
/// exactly as the sampler computes them (including its fallback to
/// t9 / `MAX_SAMPLER_STEPS` for long paths), without its O(n) count.
fn fine_grid(path: &Path, dt_s: f64) -> (f64, usize) {
    if let Some(n) = grid_count(path.duration_s(), dt_s) {
        return (dt_s, n);
    }
    let finest = path.duration_s() / to_f64(MAX_SAMPLER_STEPS);
    let n = grid_count(path.duration_s(), finest).unwrap_or(MAX_SAMPLER_STEPS.saturating_add(1));
    (finest, n)
}

/// [`Path::sample_count`] by bisection on the step count (the same
/// arithmetic as `math::steps_in`: the largest k ≤ cap with k ≤
/// ⌊t9/dt + 1e-9⌋).
fn grid_count(t9: f64, dt_s: f64) -> Option<usize> {
    if !(dt_s > 0.0) || !dt_s.is_finite() {
        return None;
    }
    let cap = MAX_SAMPLER_STEPS.saturating_add(1);
    let steps = if t9 > 0.0 {
        let n = floor(t9 / dt_s + 1e-9);
        // Largest k in [0, cap] with k ≤ n (bounded bisection, 13 steps).
        let (mut lo, mut hi) = (0_usize, cap);
        if to_f64(hi) <= n {
            lo = hi;
        }
        while hi.saturating_sub(lo) > 1 {
            let mid = lo.saturating_add(hi.saturating_sub(lo) / 2);
            if to_f64(mid) <= n {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    } else {
        0
    };
    let last_grid = to_f64(steps) * dt_s;
    let n = if t9 - last_grid <= TIME_EPS_S {
        steps.saturating_add(1)
    } else {
        steps.saturating_add(2)
    };
    (n <= cap).then_some(n)
}

/// Two sample times closer than this coincide (as in [`crate::path`]), s.
const TIME_EPS_S: f64 = 1e-9;

/// One evaluated fine presample.
#[derive(Clone, Copy, Debug)]
struct Point {
    /// Index on the fine grid.
    index: usize,
    /// Time, s.
    time_s: f64,
    /// Slack of the body to the left limit (left_m − max d), m.
    left_m: f64,
    /// Slack of the body to the right limit (min d − right_m), m.
    right_m: f64,
    /// Heading relative to the road in the path's σ-frame (σ·θ: positive
    /// towards the path's side), rad.
    theta_rad: f64,
    /// σ·d of the reference point (positive towards the path's side), m.
    q_m: f64,
    /// Its rate σ·ḋ = σ·v·sin θ, m/s.
    q_rate_mps: f64,
    /// d of the four body corners (straight road only), m.
    corner_d_m: [f64; 4],
    /// Their rates ḋ, m/s (straight road only).
    corner_rate_mps: [f64; 4],
}

/// Per-path constants of the between-sample bounds.
struct Bounds<'a> {
    path: &'a Path,
    kappa: f64,
    /// Largest distance of a body point from the CoG, m.
    radius_m: f64,
    /// Distance of each corner from the CoG (order of [`corners`]), m.
    corner_radius_m: [f64; 4],
    /// Bound on |d| of the CoG while the body is near the limits, m.
    d_bound_m: f64,
    /// The bounds hold (|κ|·(d̄ + r) < 0.5); otherwise every fine presample
    /// is evaluated.
    valid: bool,
}

/// The path's motion over one interval, from its breakpoints (speed and
/// curvature are piecewise linear in time).
#[derive(Clone, Copy, Debug)]
struct Motion {
    /// Largest speed, m/s.
    speed_mps: f64,
    /// Smallest and largest curvature, 1/m.
    rho_min: f64,
    rho_max: f64,
    /// Largest |dv/dt| and |dρ/dt| of the segments overlapping it.
    accel_mps2: f64,
    rate_per_m_s: f64,
    /// No speed or curvature jump (zero-length segment with different end
    /// values) at or inside the interval: the heading rate is continuous,
    /// so the second-order bounds apply.
    smooth: bool,
}

/// Bounds of one interval: the largest lateral speed of any body point and
/// of the reference point, whether every d is exactly linear in time, and
/// the sign of the reference point's lateral motion when it is known.
struct Rates {
    body_mps: f64,
    reference_mps: f64,
    /// Bound on |σθ̇|, rad/s.
    theta_rate: f64,
    linear: bool,
    /// σ·d is non-decreasing (σ·θ ≥ 0 throughout) on the interval.
    rising: bool,
    /// σ·d is non-increasing (σ·θ ≤ 0 throughout).
    falling: bool,
}

/// The corners (lx, ly) of the body relative to the CoG, in a fixed order.
fn corners(body: &Body) -> [(f64, f64); 4] {
    [
        (body.front_m, body.half_width_m),
        (body.front_m, -body.half_width_m),
        (body.rear_m, body.half_width_m),
        (body.rear_m, -body.half_width_m),
    ]
}

impl Bounds<'_> {
    /// The path's motion over [from, to] (extremes at the ends or at a
    /// breakpoint inside).
    fn motion(&self, from_s: f64, to_s: f64) -> Motion {
        let mut m = Motion {
            speed_mps: 0.0,
            rho_min: f64::INFINITY,
            rho_max: f64::NEG_INFINITY,
            accel_mps2: 0.0,
            rate_per_m_s: 0.0,
            smooth: true,
        };
        let mut previous: Option<crate::path::Breakpoint> = None;
        for bp in self.path.breakpoints() {
            // Segments [previous, bp] that overlap [from, to].
            if let Some(p) = previous {
                if p.time_s <= to_s && bp.time_s >= from_s {
                    m.speed_mps = m.speed_mps.max(p.speed_mps).max(bp.speed_mps);
                    m.rho_min = m.rho_min.min(p.curvature_per_m).min(bp.curvature_per_m);
                    m.rho_max = m.rho_max.max(p.curvature_per_m).max(bp.curvature_per_m);
                    let span = bp.time_s - p.time_s;
                    let dv = abs(bp.speed_mps - p.speed_mps);
                    let dk = abs(bp.curvature_per_m - p.curvature_per_m);
                    if span > 0.0 {
                        m.accel_mps2 = m.accel_mps2.max(dv / span);
                        m.rate_per_m_s = m.rate_per_m_s.max(dk / span);
                    } else if dv > 0.0 || dk > 0.0 {
                        m.smooth = false;
                    }
                }
            }
            previous = Some(*bp);
        }
        if let Some(last) = previous {
            // After t9 the path continues with the t9 values.
            if to_s >= last.time_s {
                m.speed_mps = m.speed_mps.max(last.speed_mps);
                m.rho_min = m.rho_min.min(last.curvature_per_m);
                m.rho_max = m.rho_max.max(last.curvature_per_m);
            }
        }
        if !(m.accel_mps2.is_finite() && m.rate_per_m_s.is_finite()) {
            m.smooth = false;
        }
        m
    }

    /// First-order bounds on [a, b] (see [`presample`]).
    fn rates(&self, a: &Point, b: &Point, sigma: f64, m: &Motion) -> Rates {
        let h = b.time_s - a.time_s;
        let v = m.speed_mps;
        let rho = abs(m.rho_min).max(abs(m.rho_max));
        let curve = abs(self.kappa);
        if curve == 0.0 && rho == 0.0 {
            // Straight road, straight path: every body point moves along one
            // fixed direction, so every d is linear in time.
            return Rates {
                body_mps: 0.0,
                reference_mps: 0.0,
                theta_rate: 0.0,
                linear: true,
                rising: false,
                falling: false,
            };
        }
        // σθ̇ = v·(σρ − σκ·c), c = cos θ/(1 − κd) ∈ [0, c_max].
        let c_max = 1.0 / (1.0 - curve * self.d_bound_m);
        let theta_rate = v * (rho + curve * c_max);
        let (s_lo, s_hi) = if sigma > 0.0 {
            (m.rho_min, m.rho_max)
        } else {
            (-m.rho_max, -m.rho_min)
        };
        let road = sigma * self.kappa * c_max;
        let never_up = s_hi - road.min(0.0) <= 0.0;
        let never_down = s_lo - road.max(0.0) >= 0.0;
        // θ(t) within the cone min(θa + rate·(t − a), θb + rate·(b − t))
        // above and the mirrored one below; a monotone θ is bounded by its
        // end values.
        let mut theta_hi = 0.5 * (a.theta_rad + b.theta_rad + theta_rate * h);
        let mut theta_lo = 0.5 * (a.theta_rad + b.theta_rad - theta_rate * h);
        if never_up {
            theta_hi = theta_hi.min(a.theta_rad);
            theta_lo = theta_lo.max(b.theta_rad);
        }
        if never_down {
            theta_hi = theta_hi.min(b.theta_rad);
            theta_lo = theta_lo.max(a.theta_rad);
        }
        let theta_bar = theta_hi.max(-theta_lo);
        let alpha = curve * self.radius_m / (1.0 - curve * (self.d_bound_m + self.radius_m));
        Rates {
            body_mps: v * sin((theta_bar + alpha).min(FRAC_PI_2)) + v * rho * self.radius_m,
            reference_mps: v * sin(theta_bar.min(FRAC_PI_2)),
            theta_rate,
            linear: false,
            // ḋ = v·sin θ: the sign of θ, while |θ| < π.
            rising: theta_lo >= 0.0 && theta_hi < PI,
            falling: theta_hi <= 0.0 && theta_lo > -PI,
        }
    }
}

/// Lower bound over [a, b] of a quantity with end values `qa`, `qb` whose
/// rate is at most `rate` (min over t of max(qa − rate·(t − a),
/// qb − rate·(b − t))); the smaller end value when it is linear.
fn lower_bound(qa: f64, qb: f64, rate: f64, h: f64, linear: bool) -> f64 {
    if linear {
        qa.min(qb)
    } else {
        0.5 * (qa + qb - rate * h)
    }
}

/// Second-order lower bound over [a, b] (h = b − a) of f with end values
/// `fa`, `fb`, end derivatives `da`, `db` and |f''| ≤ `accel` (f' absolutely
/// continuous): on the first half f(a + τ) ≥ fa + da·τ − accel·τ²/2, a
/// concave parabola whose minimum over [0, h/2] is at an end; on the second
/// half the same from b.
fn hermite_lower_bound(fa: f64, da: f64, fb: f64, db: f64, accel: f64, h: f64) -> f64 {
    let half = 0.5 * h;
    let curve = 0.5 * accel * half * half;
    fa.min(fb)
        .min(fa + da * half - curve)
        .min(fb - db * half - curve)
}

/// What one pass collects.
struct Pass<'a> {
    path: &'a Path,
    body: &'a Body,
    limits: &'a Limits,
    bounds: Bounds<'a>,
    dt_s: f64,
    count: usize,
    need_left: f64,
    need_right: f64,
    sigma: f64,
    tail_from_s: f64,
    precise: bool,
    stop_early: bool,
    inside: bool,
    tail_m: f64,
    /// Largest and smallest σ·d of the reference point seen (presamples
    /// and breakpoints), m.
    q_max: f64,
    q_min: f64,
}

impl Pass<'_> {
    fn time(&self, index: usize) -> f64 {
        if index.saturating_add(1) >= self.count {
            self.path.duration_s()
        } else {
            to_f64(index) * self.dt_s
        }
    }

    /// Evaluates the fine presample `index` and records it.
    fn evaluate(&mut self, index: usize) -> Point {
        let time_s = self.time(index);
        let sample = self.path.sample_at(time_s);
        let (s, c) = sin_cos(sample.heading_rad);
        self.record(index, &sample, (c, s))
    }

    /// Records the fine presample `index`, given as `sample` with the
    /// (cos, sin) of its heading.
    fn record(&mut self, index: usize, sample: &PathSample, direction: (f64, f64)) -> Point {
        let kappa = self.bounds.kappa;
        let (c, s) = direction;
        let v = sample.speed_mps;
        let omega = v * sample.curvature_per_m;
        let mut corner_d_m = [0.0; 4];
        let mut corner_rate_mps = [0.0; 4];
        let (lo, hi, theta_rad) = if kappa == 0.0 {
            // Straight road: d = y; ḋ of a corner = v·sin ψ + ψ̇·(lx cos ψ −
            // ly sin ψ).
            let mut lo = f64::INFINITY;
            let mut hi = f64::NEG_INFINITY;
            for ((lx, ly), (d, rate)) in corners(self.body)
                .into_iter()
                .zip(corner_d_m.iter_mut().zip(corner_rate_mps.iter_mut()))
            {
                *d = sample.y_m + s * lx + c * ly;
                *rate = v * s + omega * (c * lx - s * ly);
                lo = lo.min(*d);
                hi = hi.max(*d);
            }
            (lo, hi, sample.heading_rad)
        } else {
            let (lo, hi) = body_extent(sample.x_m, sample.y_m, direction, self.body, kappa);
            (lo, hi, self.path.road_point(sample).1)
        };
        let point = Point {
            index,
            time_s: sample.time_s,
            left_m: self.limits.left_m - hi,
            right_m: lo - self.limits.right_m,
            theta_rad: self.sigma * theta_rad,
            q_m: self.sigma * lateral_offset_m(sample.x_m, sample.y_m, kappa),
            q_rate_mps: self.sigma * v * sin_of(theta_rad, kappa, s),
            corner_d_m,
            corner_rate_mps,
        };
        if !(point.left_m >= self.need_left) || !(point.right_m >= self.need_right) {
            self.inside = false;
        }
        if point.time_s >= self.tail_from_s {
            self.tail_m = self.tail_m.min(self.side_slack(&point));
        }
        self.q_max = self.q_max.max(point.q_m);
        self.q_min = self.q_min.min(point.q_m);
        point
    }

    fn side_slack(&self, p: &Point) -> f64 {
        if self.sigma > 0.0 {
            p.left_m
        } else {
            p.right_m
        }
    }

    fn done(&self) -> bool {
        self.stop_early && !self.inside
    }

    /// Lower bounds of the (left, right) slacks over (a, b): the first-order
    /// one, and on a straight road with a continuous heading rate the
    /// second-order one per corner (the larger of both is valid).
    fn slack_bounds(&self, a: &Point, b: &Point, m: &Motion, r: &Rates, h: f64) -> (f64, f64) {
        let mut left = lower_bound(a.left_m, b.left_m, r.body_mps, h, r.linear);
        let mut right = lower_bound(a.right_m, b.right_m, r.body_mps, h, r.linear);
        if self.bounds.kappa == 0.0 && m.smooth && !r.linear {
            // |d̈| of a corner at distance r_c: |v̇| + v·|ψ̇| + (|ψ̈| + ψ̇²)·r_c,
            // ψ̇ = vρ, ψ̈ = v̇ρ + vρ̇.
            let v = m.speed_mps;
            let rho = abs(m.rho_min).max(abs(m.rho_max));
            let omega = v * rho;
            let yaw_accel = m.accel_mps2 * rho + v * m.rate_per_m_s;
            let mut l2 = f64::INFINITY;
            let mut r2 = f64::INFINITY;
            for k in 0..4 {
                let (Some(&da), Some(&db), Some(&ra), Some(&rb), Some(&rc)) = (
                    a.corner_d_m.get(k),
                    b.corner_d_m.get(k),
                    a.corner_rate_mps.get(k),
                    b.corner_rate_mps.get(k),
                    self.bounds.corner_radius_m.get(k),
                ) else {
                    return (left, right);
                };
                let accel = m.accel_mps2 + v * omega + (yaw_accel + omega * omega) * rc;
                let lm = self.limits.left_m;
                let rm = self.limits.right_m;
                l2 = l2.min(hermite_lower_bound(lm - da, -ra, lm - db, -rb, accel, h));
                r2 = r2.min(hermite_lower_bound(da - rm, ra, db - rm, rb, accel, h));
            }
            left = left.max(l2);
            right = right.max(r2);
        }
        (left, right)
    }

    /// Whether the fine presamples strictly inside (a, b) can change any
    /// result: not provably inside, possibly a smaller tail slack (precise
    /// pass), or a reference offset that could change the reach or the
    /// extreme. Otherwise (not precise) the interval's lower bound of the
    /// tail slack is recorded, so that the tail slack stays a lower bound.
    fn must_split(&mut self, a: &Point, b: &Point) -> bool {
        if b.index.saturating_sub(a.index) <= 1 {
            return false;
        }
        if !self.bounds.valid {
            return true;
        }
        let h = b.time_s - a.time_s;
        let m = self.bounds.motion(a.time_s, b.time_s);
        let r = self.bounds.rates(a, b, self.sigma, &m);
        let (left, right) = self.slack_bounds(a, b, &m, &r, h);
        if !(left >= self.need_left) || !(right >= self.need_right) {
            return true;
        }
        let side = if self.sigma > 0.0 { left } else { right };
        let in_tail = b.time_s >= self.tail_from_s;
        if self.precise && in_tail && (a.time_s < self.tail_from_s || side < self.tail_m) {
            return true;
        }
        // The reference point: a larger σ·d could change the reach, a
        // smaller one only the extreme (when its magnitude would exceed the
        // largest seen). Monotone on the interval: the ends bound it.
        if !(r.linear || r.rising || r.falling) {
            let mut q_hi = -lower_bound(-a.q_m, -b.q_m, r.reference_mps, h, false);
            let mut q_lo = lower_bound(a.q_m, b.q_m, r.reference_mps, h, false);
            if m.smooth {
                // |d̈| = |v̇ sin θ + v θ̇ cos θ| ≤ |v̇| + v·θ̇_max.
                let accel = m.accel_mps2 + m.speed_mps * r.theta_rate;
                let (qa, qb, ra, rb) = (a.q_m, b.q_m, a.q_rate_mps, b.q_rate_mps);
                q_hi = q_hi.min(-hermite_lower_bound(-qa, -ra, -qb, -rb, accel, h));
                q_lo = q_lo.max(hermite_lower_bound(qa, ra, qb, rb, accel, h));
            }
            let extreme = abs(self.q_max).max(abs(self.q_min));
            if q_hi > self.q_max || (q_lo < self.q_min && -q_lo > extreme) {
                return true;
            }
        }
        if in_tail {
            self.tail_m = self.tail_m.min(side);
        }
        false
    }

    /// Refines (a, b) depth first, in time order (the stack holds the right
    /// ends of the intervals still to look at).
    fn refine(&mut self, a: Point, b: Point) {
        let mut stack: Vec<Point, REFINE_STACK> = Vec::new();
        let (mut a, mut b) = (a, b);
        // Bounded: every split evaluates one new fine presample of (a, b),
        // every other iteration pops one.
        for _ in 0..=MAX_SAMPLER_STEPS.saturating_mul(2) {
            if self.done() {
                return;
            }
            if self.must_split(&a, &b) {
                let mid_index = a.index.saturating_add(b.index.saturating_sub(a.index) / 2);
                let mid = self.evaluate(mid_index);
                // Cannot fail: a first-level interval has at most 4096
                // steps, so the depth is at most 12; if it did, the right
                // half is evaluated in full now.
                if stack.push(b).is_err() {
                    self.scan(mid, b);
                }
                b = mid;
            } else {
                a = b;
                match stack.pop() {
                    Some(next) => b = next,
                    None => return,
                }
            }
        }
    }

    /// Evaluates every fine presample strictly inside (a, b).
    fn scan(&mut self, a: Point, b: Point) {
        let mut index = a.index.saturating_add(1);
        while index < b.index && !self.done() {
            self.evaluate(index);
            index = index.saturating_add(1);
        }
    }
}

/// sin θ of a presample: on a straight road θ = ψ and the sampler's sin ψ
/// is at hand.
fn sin_of(theta_rad: f64, kappa: f64, sin_heading: f64) -> f64 {
    if kappa == 0.0 {
        sin_heading
    } else {
        sin(theta_rad)
    }
}

/// Pre-samples `path` at `dt_s` (the grid of [`Path::sampler`]: at most
/// `MAX_SAMPLER_STEPS + 1` samples, a coarser step for very long paths).
/// With `stop_early` the pass ends at the first presample outside the
/// limits (then only `inside == false` is meaningful). The tail slack is
/// exact when `precise`, otherwise only a lower bound.
///
/// # Adaptive, with the fine grid's answers
/// The fine presamples are not all evaluated. A first level takes every
/// [`LEVEL0_STRIDE`]-th one (and the last); each interval between
/// evaluated presamples a, b (h = t_b − t_a) is split at its middle fine
/// presample only when the fine presamples inside it could change a
/// result, judged by Lipschitz bounds: a quantity q with |q̇| ≤ L has
/// q(t) ≥ (q_a + q_b − L·h)/2 on [a, b]. A body point at distance ≤ r from
/// the CoG moves laterally (in Frenet d, 1-Lipschitz in position) at most
/// at L = v̄·sin(θ̄ + α) + v̄·ρ̄·r, where v̄, ρ̄ are the largest speed and
/// |curvature| on [a, b] (from the breakpoints: both are piecewise linear),
/// θ̄ = (|θ_a| + |θ_b| + θ̇_max·h)/2 bounds the heading relative to the road
/// (θ̇_max = v̄(ρ̄ + |κ|/(1 − |κ|d̄)), d̄ a bound on |d|) and
/// α = |κ|r/(1 − |κ|(d̄ + r)) the turn of the road between the CoG's and the
/// point's projections; the reference point moves at most at v̄·sin θ̄
/// (ḋ = v sin θ). On a straight road with ρ = 0 on [a, b] every d is linear
/// and the end values bound it. So an interval is left unsplit only when its
/// bounds prove every fine presample in it inside the limits, no smaller
/// tail slack (precise pass) and no larger or smaller reference offset than
/// already seen: `inside`, the reach, the extreme and (precise) the tail
/// slack are those of the full fine pass (up to the rounding of
/// [`Path::sample_at`] against the sampler's stepping, ~1e-12 m), at a
/// fraction of the presamples.
pub(crate) fn presample(
    path: &Path,
    body: &Body,
    limits: &Limits,
    dt_s: f64,
    tail_from_s: f64,
    stop_early: bool,
    precise: bool,
) -> Presample {
    let kappa = path.road_curvature_per_m();
    let radius_m = hypot(body.front_m.max(-body.rear_m), body.half_width_m);
    let d_bound_m = abs(limits.left_m).max(abs(limits.right_m)) + radius_m;
    let (dt, count) = fine_grid(path, dt_s);
    let (need_left, need_right) = limits.required(path.side());
    let mut pass = Pass {
        path,
        body,
        limits,
        bounds: Bounds {
            path,
            kappa,
            radius_m,
            corner_radius_m: corners(body).map(|(lx, ly)| hypot(lx, ly)),
            d_bound_m,
            valid: abs(kappa) * (d_bound_m + radius_m) < 0.5,
        },
        dt_s: dt,
        count,
        need_left,
        need_right,
        sigma: path.side().sign(),
        tail_from_s,
        precise,
        stop_early,
        inside: true,
        tail_m: f64::INFINITY,
        q_max: f64::NEG_INFINITY,
        q_min: f64::INFINITY,
    };
    // The breakpoints first: their offsets count for the reach and the
    // extreme anyway, and knowing them prunes the refinement.
    for (x, y) in path.breakpoint_positions() {
        let d = lateral_offset_m(x, y, kappa);
        pass.q_max = pass.q_max.max(pass.sigma * d);
        pass.q_min = pass.q_min.min(pass.sigma * d);
    }
    // First level: every `stride`-th fine presample and the last one, all
    // evaluated before any refinement (so that the pruning sees the
    // extremes of the whole path).
    let last = count.saturating_sub(1);
    let stride = level0_stride(count);
    let mut level0: Vec<Point, LEVEL0_MAX_POINTS> = Vec::new();
    // The sampler at stride·dt visits exactly the fine presamples
    // 0, stride, 2·stride, … (the same times i·dt: stride is a power of two)
    // and t9, stepping arcs without trigonometry.
    let mut sampler = path.sampler(to_f64(stride) * dt);
    let mut index = 0_usize;
    // Bounded: count / stride + 1 ≤ LEVEL0_MAX_POINTS presamples.
    for _ in 0..LEVEL0_MAX_POINTS {
        let Some((sample, direction)) = sampler.next_oriented() else {
            break;
        };
        let at = if sampler.len() == 0 { last } else { index };
        let point = pass.record(at, &sample, direction);
        if pass.done() {
            break;
        }
        if level0.push(point).is_err() {
            // Cannot happen (the stride keeps the level within capacity);
            // if it did, every remaining presample is evaluated.
            let mut rest = at.saturating_add(1);
            while rest <= last && !pass.done() {
                pass.evaluate(rest);
                rest = rest.saturating_add(1);
            }
            break;
        }
        index = index.saturating_add(stride);
    }
    for pair in level0.windows(2) {
        if pass.done() {
            break;
        }
        if let [a, b] = pair {
            pass.refine(*a, *b);
        }
    }
    let mut out = Presample {
        inside: pass.inside,
        tail_side_slack_m: pass.tail_m,
        reach_m: f64::NEG_INFINITY,
        extreme_m: 0.0,
    };
    if pass.done() {
        return out;
    }
    // The reach, and the offset of largest magnitude (σ·q back to d).
    out.reach_m = pass.q_max;
    out.extreme_m = if abs(pass.q_min) > abs(pass.q_max) {
        pass.sigma * pass.q_min
    } else {
        pass.sigma * pass.q_max
    };
    out
}

/// Most first-level presamples of one pass.
const LEVEL0_MAX_POINTS: usize = 66;

/// Stride of the first level for a grid of `count` samples: the smallest
/// power of two ≥ [`LEVEL0_STRIDE`] that keeps the first level within
/// [`LEVEL0_MAX_POINTS`] (64 for the longest grid, 4097 samples).
fn level0_stride(count: usize) -> usize {
    let mut stride = LEVEL0_STRIDE;
    // Bounded: stride doubles up to MAX_SAMPLER_STEPS.
    while stride < MAX_SAMPLER_STEPS
        && count.saturating_sub(1).checked_div(stride).unwrap_or(0)
            > LEVEL0_MAX_POINTS.saturating_sub(2)
    {
        stride = stride.saturating_mul(2);
    }
    stride
}

#[cfg(test)]
#[allow(clippy::arithmetic_side_effects)]
mod tests {
    use super::*;
    use crate::planner::{plan_paths, PathSet, PlanInput};
    use crate::road::to_road;
    use crate::tuning::Tuning;
    use crate::vehicle::Vehicle;

    /// Records a reference-point offset `d` in the reach and the extreme.
    fn note_reference(sigma: f64, d: f64, out: &mut Presample) {
        if sigma * d > out.reach_m {
            out.reach_m = sigma * d;
        }
        if abs(d) > abs(out.extreme_m) {
            out.extreme_m = d;
        }
    }

    /// The full fine pass the adaptive one must reproduce: every presample
    /// of the sampler, with its stepped positions and directions.
    fn reference(
        path: &Path,
        body: &Body,
        limits: &Limits,
        dt_s: f64,
        tail_from_s: f64,
    ) -> (Presample, f64) {
        let kappa = path.road_curvature_per_m();
        let sigma = path.side().sign();
        let (need_left, need_right) = limits.required(path.side());
        let mut out = Presample {
            inside: true,
            tail_side_slack_m: f64::INFINITY,
            reach_m: f64::NEG_INFINITY,
            extreme_m: 0.0,
        };
        // Smallest |violation or slack| to the required limits: how close
        // the decision was.
        let mut closest = f64::INFINITY;
        let mut sampler = path.sampler(dt_s);
        while let Some((sample, direction)) = sampler.next_oriented() {
            let (lo, hi) = body_extent(sample.x_m, sample.y_m, direction, body, kappa);
            let (l, r) = (limits.left_m - hi, lo - limits.right_m);
            closest = closest
                .min((l - need_left).abs())
                .min((r - need_right).abs());
            if !(l >= need_left) || !(r >= need_right) {
                out.inside = false;
            }
            if sample.time_s >= tail_from_s {
                out.tail_side_slack_m = out.tail_side_slack_m.min(if sigma > 0.0 { l } else { r });
            }
            note_reference(
                sigma,
                lateral_offset_m(sample.x_m, sample.y_m, kappa),
                &mut out,
            );
        }
        for bp in path.breakpoints() {
            let s = path.sample_at(bp.time_s);
            note_reference(sigma, lateral_offset_m(s.x_m, s.y_m, kappa), &mut out);
        }
        (out, closest)
    }

    #[test]
    fn fine_grid_is_the_samplers() {
        let t = Tuning::standard();
        let v = Vehicle::passenger_car();
        let mut set = PathSet::new();
        for (speed, dt) in [
            (20.0, 0.005),
            (6.0, 0.005),
            (30.0, 0.0037),
            (5.0, 1e-4),
            (12.0, 0.1),
        ] {
            plan_paths(&v, &t, &PlanInput::straight(speed, 5.0, -3.0), &mut set).unwrap();
            for p in set.paths() {
                let s = p.sampler(dt);
                assert_eq!(fine_grid(p, dt), (s.dt_s(), s.len()), "v={speed} dt={dt}");
                assert_eq!(grid_count(p.duration_s(), dt), p.sample_count(dt));
            }
        }
    }

    /// The adaptive pass gives the fine pass's answers: `inside` (unless a
    /// presample is within 1e-9 m of a limit, where the rounding of
    /// sample_at against the stepping may decide), reach, extreme and the
    /// exact tail slack, on planned paths checked against random, often
    /// too narrow limits (straight and curved roads, replanning states).
    #[test]
    fn adaptive_pass_equals_the_fine_pass() {
        use rand::{RngExt, SeedableRng};
        let v = Vehicle::passenger_car();
        let t = Tuning::standard();
        let body = Body {
            front_m: v.cog_to_front_bumper_m(),
            rear_m: v.cog_to_rear_bumper_m(),
            half_width_m: 0.5 * v.width_m,
        };
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(99);
        let mut set = PathSet::new();
        let (mut compared, mut outside) = (0, 0);
        for _ in 0..300 {
            let speed = rng.random_range(5.0..35.0);
            let mut input = PlanInput::straight(
                speed,
                rng.random_range(1.5..7.0),
                -rng.random_range(1.5..7.0),
            );
            if rng.random_bool(0.5) {
                input.road_curvature_per_m =
                    rng.random_range(-1.0..1.0) * (4.0 / (speed * speed)).min(0.02);
            }
            input.heading_rad = rng.random_range(-0.1..0.1);
            input.yaw_rate_radps =
                speed * input.road_curvature_per_m + rng.random_range(-2.0..2.0) / speed;
            plan_paths(&v, &t, &input, &mut set).unwrap();
            for path in set.paths() {
                let shrink = if rng.random_bool(0.5) {
                    0.0
                } else {
                    rng.random_range(0.0..0.5)
                };
                let limits = Limits::new(
                    input.left_limit_m - t.lateral_margin_m - shrink,
                    input.right_limit_m + t.lateral_margin_m + shrink,
                    &body,
                    input.heading_rad,
                    input.road_curvature_per_m,
                );
                let tail_from = path.breakpoints()[4].time_s;
                let (want, closest) = reference(path, &body, &limits, t.presample_dt_s, tail_from);
                let got = presample(
                    path,
                    &body,
                    &limits,
                    t.presample_dt_s,
                    tail_from,
                    false,
                    true,
                );
                if closest > 1e-9 {
                    assert_eq!(got.inside, want.inside, "{input:?}");
                }
                assert!(
                    (got.reach_m - want.reach_m).abs() < 1e-9,
                    "{} {}",
                    got.reach_m,
                    want.reach_m
                );
                assert!((got.extreme_m - want.extreme_m).abs() < 1e-9);
                assert!(
                    (got.tail_side_slack_m - want.tail_side_slack_m).abs() < 1e-9,
                    "tail {} vs {}",
                    got.tail_side_slack_m,
                    want.tail_side_slack_m
                );
                let early = presample(
                    path,
                    &body,
                    &limits,
                    t.presample_dt_s,
                    tail_from,
                    true,
                    false,
                );
                if closest > 1e-9 {
                    assert_eq!(early.inside, want.inside);
                }
                if early.inside {
                    assert!((early.reach_m - want.reach_m).abs() < 1e-9);
                    assert!(early.tail_side_slack_m <= want.tail_side_slack_m + 1e-9);
                }
                compared += 1;
                outside += usize::from(!want.inside);
            }
        }
        assert!(compared > 3000 && outside > 300, "{compared} {outside}");
    }

    #[test]
    fn lateral_offset_is_the_road_frame_d() {
        for &k in &[0.0, 1e-9, 0.004, -0.02, 0.1] {
            for &(x, y) in &[(0.0, 0.0), (12.0, 1.5), (40.0, -3.0), (-4.0, 2.0)] {
                let d = lateral_offset_m(x, y, k);
                assert!((d - to_road(x, y, k).d_m).abs() < 1e-12, "{k} {x} {y}");
            }
        }
    }
}

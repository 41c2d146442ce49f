//! One evasive path: ten breakpoints t0…t9 of curvature and speed (paper
//! §IV-B, Fig. "AES path curvature model"), and its exact sampling.
//!
//! # Model
//! Between breakpoints k and k+1 (τ = t − t_k, Δt_k = t_{k+1} − t_k):
//!
//! - speed      v(τ) = v_k + a_k·τ,   a_k = (v_{k+1} − v_k)/Δt_k
//! - curvature  ρ(τ) = ρ_k + r_k·τ,   r_k = (ρ_{k+1} − ρ_k)/Δt_k
//! - heading    ψ(τ) = ψ_k + v_k ρ_k τ + ½(v_k r_k + a_k ρ_k) τ² + ⅓ a_k r_k τ³
//!   (the exact integral of ψ̇ = v·ρ, a cubic polynomial)
//! - position   (x, y)(τ) = (x_k, y_k) + ∫₀^τ v(σ)·(cos ψ(σ), sin ψ(σ)) dσ
//!
//! The position integral has no closed form for a clothoid; it is evaluated
//! with a 4-point Gauss–Legendre rule on sub-intervals whose heading change
//! is at most [`GL_MAX_HEADING_STEP_RAD`] (relative error below 1e-15 per
//! sub-interval), and in closed form (a circular arc) where speed
//! and curvature are both constant. The state (x, y, ψ) at the ten breakpoints is
//! cached when the path is built, so a sample never integrates across a
//! breakpoint and errors never accumulate over the path.
//!
//! A zero-length segment (t_{k+1} = t_k) is allowed; a curvature or speed
//! step there is a jump. After t9 the path is extrapolated with the t9
//! curvature and speed (a circular arc).
//!
//! # Frame
//! The road-aligned frame at t0 ([`crate::road`]): origin at the ego CoG at
//! t0, x along the road tangent, y to the left; `t0 = 0`. Headings are
//! absolute in that frame (not wrapped, continuous in time); the heading
//! relative to the road at a point is ψ − κ·s (see [`Path::road_point`]).
//! Curvatures are the *total* path curvature (road + evasive), 1/m, positive
//! to the left.
//!
//! # Files
//! | file | what |
//! |---|---|
//! | `mod.rs` | [`Path`], its breakpoints, validation, queries ([`Path::sample_at`], road points, lateral extreme) |
//! | `segment.rs` | one polynomial piece and its exact integration (Gauss–Legendre, arcs in closed form) |
//! | `sampler.rs` | [`PathSampler`], the incremental grid sampler |

use crate::error::{check_finite, check_non_negative, check_positive, check_range, AesError};
use crate::limits::{BREAKPOINTS, MAX_PRESAMPLE_STEPS};
use crate::math::{abs, to_f64, wrap_angle};
use crate::road::{to_road, RoadPoint};

mod sampler;
mod segment;

pub use sampler::PathSampler;
use segment::{make_sample, Node, Segment};

/// Most samples one [`PathSampler`] or [`Path::sample_into`] call produces,
/// minus one: the grid of a path has at most this many steps.
pub const MAX_SAMPLER_STEPS: usize = MAX_PRESAMPLE_STEPS;

/// Largest heading change, rad, over which one 4-point Gauss–Legendre rule
/// integrates the position (longer spans are split). With ≤ 0.2 rad the
/// truncation error of the rule is ≈ 6e-10·0.2⁸ ≈ 1.4e-15 of the arc length.
pub const GL_MAX_HEADING_STEP_RAD: f64 = 0.2;

/// Grid points of the lateral-extreme scan in [`Path::max_lateral_offset_m`].
const LATERAL_SCAN_STEPS: usize = 64;
/// Golden-section iterations refining the lateral extreme.
const LATERAL_REFINE_ITERATIONS: usize = 28;
/// Two times coincide on the sampling grid when closer than this, s.
const TIME_EPS_S: f64 = 1e-9;

/// Side of the evasive manoeuvre.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    /// Evade to the left (+y).
    Left,
    /// Evade to the right (−y).
    Right,
}

impl Side {
    /// Both sides, left first (the order of a [`crate::planner::PathSet`]).
    pub const BOTH: [Side; 2] = [Side::Left, Side::Right];

    /// +1 for left, −1 for right (ISO 8855: y and positive yaw to the left).
    #[must_use]
    pub const fn sign(self) -> f64 {
        match self {
            Self::Left => 1.0,
            Self::Right => -1.0,
        }
    }

    /// The other side.
    #[must_use]
    pub const fn opposite(self) -> Self {
        match self {
            Self::Left => Self::Right,
            Self::Right => Self::Left,
        }
    }

    /// The side a path of curvature `curvature_per_m` turns to on a road of
    /// curvature `road_curvature_per_m`: left at or above the road's
    /// curvature, right below it (and for a NaN).
    #[inline]
    pub(crate) fn of_turn(curvature_per_m: f64, road_curvature_per_m: f64) -> Self {
        if curvature_per_m - road_curvature_per_m >= 0.0 {
            Self::Left
        } else {
            Self::Right
        }
    }
}

/// One breakpoint t_k of a path.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Breakpoint {
    /// Time since t0, s.
    pub time_s: f64,
    /// Total path curvature (road + evasive), 1/m, positive to the left.
    pub curvature_per_m: f64,
    /// Longitudinal speed, m/s (≥ 0).
    pub speed_mps: f64,
}

/// The path state at one time, in the road-aligned frame at t0.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct PathSample {
    /// Time since t0, s.
    pub time_s: f64,
    /// Position of the reference point (CoG), m.
    pub x_m: f64,
    /// Position of the reference point (CoG), m.
    pub y_m: f64,
    /// Heading of the path tangent, rad (continuous, not wrapped).
    pub heading_rad: f64,
    /// Total path curvature, 1/m.
    pub curvature_per_m: f64,
    /// Speed along the path, m/s.
    pub speed_mps: f64,
    /// Longitudinal acceleration dv/dt of the segment, m/s² (0 after t9).
    pub accel_x_mps2: f64,
}

/// Longest path accepted by [`Path::from_breakpoints`], s.
pub const MAX_PATH_DURATION_S: f64 = 1000.0;
/// Largest breakpoint speed accepted by [`Path::from_breakpoints`], m/s.
pub const MAX_PATH_SPEED_MPS: f64 = 1000.0;
/// Largest breakpoint curvature magnitude accepted by
/// [`Path::from_breakpoints`], 1/m.
pub const MAX_PATH_CURVATURE_PER_M: f64 = 1000.0;
/// Largest initial heading magnitude accepted by [`Path::from_breakpoints`],
/// rad.
pub const MAX_PATH_HEADING_RAD: f64 = 100.0;
/// Largest road curvature magnitude accepted by [`Path::from_breakpoints`],
/// 1/m (a 1 m radius).
pub const MAX_ROAD_CURVATURE_PER_M: f64 = 1.0;
/// Shortest non-empty segment accepted by [`Path::from_breakpoints`], s.
pub const MIN_SEGMENT_DURATION_S: f64 = 1e-6;

/// The start of a path: its heading relative to the road and the road
/// curvature, finite and within [`MAX_PATH_HEADING_RAD`] and
/// [`MAX_ROAD_CURVATURE_PER_M`].
fn check_frame(heading_rad: f64, road_curvature_per_m: f64) -> Result<(), AesError> {
    check_range(
        "heading_rad",
        heading_rad,
        -MAX_PATH_HEADING_RAD,
        MAX_PATH_HEADING_RAD,
        "|heading| <= 100 rad",
    )?;
    check_range(
        "road_curvature_per_m",
        road_curvature_per_m,
        -MAX_ROAD_CURVATURE_PER_M,
        MAX_ROAD_CURVATURE_PER_M,
        "|road curvature| <= 1 1/m",
    )?;
    Ok(())
}

/// An evasive (or reference) path: ten breakpoints with cached states.
///
/// Built by [`crate::planner::plan_paths`], [`Path::from_breakpoints`] or
/// [`Path::constant_curvature`]; immutable afterwards.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Path {
    side: Side,
    breakpoints: [Breakpoint; BREAKPOINTS],
    nodes: [Node; BREAKPOINTS],
    road_curvature_per_m: f64,
    max_lateral_offset_m: f64,
    /// Curvature after t9, 1/m (see [`Path::end_curvature_per_m`]).
    end_curvature_per_m: f64,
}

impl Path {
    /// A path from its ten breakpoints, starting at the origin of the
    /// road-aligned frame with heading `heading_rad` (relative to the road).
    ///
    /// Requirements: `breakpoints[0].time_s == 0`, times non-decreasing,
    /// `t9 > 0`, speeds ≥ 0, everything finite; and, so that every sample
    /// of the path is finite, plausibility bounds far beyond any vehicle:
    /// t9 ≤ [`MAX_PATH_DURATION_S`], speeds ≤ [`MAX_PATH_SPEED_MPS`],
    /// |curvature| ≤ [`MAX_PATH_CURVATURE_PER_M`], |heading| ≤
    /// [`MAX_PATH_HEADING_RAD`], |road curvature| ≤
    /// [`MAX_ROAD_CURVATURE_PER_M`], and every segment either empty (a jump)
    /// or at least [`MIN_SEGMENT_DURATION_S`] long (a shorter one turns a
    /// change of curvature or speed into an overflowing rate).
    ///
    /// # Errors
    /// [`AesError::NonFinite`] / [`AesError::OutOfRange`] /
    /// [`AesError::Inconsistent`] naming `breakpoints.time_s`,
    /// `breakpoints.curvature_per_m`, `breakpoints.speed_mps`, `heading_rad` or
    /// `road_curvature_per_m`.
    pub fn from_breakpoints(
        side: Side,
        breakpoints: [Breakpoint; BREAKPOINTS],
        heading_rad: f64,
        road_curvature_per_m: f64,
    ) -> Result<Self, AesError> {
        check_finite("heading_rad", heading_rad)?;
        check_finite("road_curvature_per_m", road_curvature_per_m)?;
        check_frame(heading_rad, road_curvature_per_m)?;
        let mut previous = 0.0;
        for bp in &breakpoints {
            check_finite("breakpoints.time_s", bp.time_s)?;
            check_finite("breakpoints.curvature_per_m", bp.curvature_per_m)?;
            check_non_negative("breakpoints.speed_mps", bp.speed_mps)?;
            check_range(
                "breakpoints.time_s",
                bp.time_s,
                0.0,
                MAX_PATH_DURATION_S,
                "t9 <= 1000 s",
            )?;
            check_range(
                "breakpoints.curvature_per_m",
                bp.curvature_per_m,
                -MAX_PATH_CURVATURE_PER_M,
                MAX_PATH_CURVATURE_PER_M,
                "|curvature| <= 1000 1/m",
            )?;
            check_range(
                "breakpoints.speed_mps",
                bp.speed_mps,
                0.0,
                MAX_PATH_SPEED_MPS,
                "speeds <= 1000 m/s",
            )?;
            if bp.time_s < previous {
                return Err(AesError::Inconsistent {
                    field: "breakpoints.time_s",
                    expected: "breakpoint times must be non-decreasing from t0 = 0",
                });
            }
            let segment_s = bp.time_s - previous;
            if segment_s > 0.0 && segment_s < MIN_SEGMENT_DURATION_S {
                return Err(AesError::OutOfRange {
                    field: "breakpoints.time_s",
                    expected: "each segment lasts 0 s (a jump) or at least 1 µs",
                });
            }
            previous = bp.time_s;
        }
        if breakpoints.first().map(|b| b.time_s) != Some(0.0) {
            return Err(AesError::OutOfRange {
                field: "breakpoints.time_s",
                expected: "t0 must be 0",
            });
        }
        if !(previous > 0.0) {
            return Err(AesError::OutOfRange {
                field: "breakpoints.time_s",
                expected: "t9 must be > 0",
            });
        }
        Ok(Self::build(
            side,
            breakpoints,
            heading_rad,
            road_curvature_per_m,
        ))
    }

    /// Builds from validated breakpoints (finite, ordered, t0 = 0 < t9,
    /// speeds ≥ 0); caches the breakpoint states and the lateral extreme.
    pub(crate) fn build(
        side: Side,
        breakpoints: [Breakpoint; BREAKPOINTS],
        heading_rad: f64,
        road_curvature_per_m: f64,
    ) -> Self {
        let mut path = Self::build_unscanned(side, breakpoints, heading_rad, road_curvature_per_m);
        path.max_lateral_offset_m = path.scan_lateral_extreme();
        path
    }

    /// Sets the lateral extreme found by the caller (the planner's
    /// pre-sampling, which sees every presample and every breakpoint).
    pub(crate) fn set_max_lateral_offset_m(&mut self, offset_m: f64) {
        self.max_lateral_offset_m = offset_m;
    }

    /// As [`Path::build`] without the lateral-extreme scan (left at 0 until
    /// [`Path::set_max_lateral_offset_m`]).
    pub(crate) fn build_unscanned(
        side: Side,
        breakpoints: [Breakpoint; BREAKPOINTS],
        heading_rad: f64,
        road_curvature_per_m: f64,
    ) -> Self {
        let mut path = Self {
            side,
            breakpoints,
            nodes: [Node::default(); BREAKPOINTS],
            road_curvature_per_m,
            max_lateral_offset_m: 0.0,
            end_curvature_per_m: breakpoints.last().map_or(0.0, |b| b.curvature_per_m),
        };
        let mut node = Node {
            x_m: 0.0,
            y_m: 0.0,
            heading_rad,
        };
        if let Some(first) = path.nodes.first_mut() {
            *first = node;
        }
        for k in 0..BREAKPOINTS.saturating_sub(1) {
            let seg = path.segment(k, node);
            let span = path.span(k);
            node = seg.advance(node, 0.0, span);
            if let Some(slot) = path.nodes.get_mut(k.saturating_add(1)) {
                *slot = node;
            }
        }
        path.end_curvature_per_m = path.end_lane_curvature();
        path
    }

    /// The curvature after t9 (module docs of [`Path::end_curvature_per_m`]).
    fn end_lane_curvature(&self) -> f64 {
        let rho9 = self.breakpoints.last().map_or(0.0, |b| b.curvature_per_m);
        let kappa = self.road_curvature_per_m;
        if rho9 != kappa || kappa == 0.0 {
            return rho9;
        }
        let end = self.nodes.last().copied().unwrap_or_default();
        let d9 = to_road(end.x_m, end.y_m, kappa).d_m;
        let shrink = 1.0 - kappa * d9;
        if shrink >= 0.1 {
            kappa / shrink
        } else {
            rho9
        }
    }

    /// The "no intervention" path: constant speed and curvature for
    /// `duration_s`, starting at the origin with `heading_rad` relative to the
    /// road. Used for the time to collision. All of t1…t9 equal `duration_s`
    /// (so `t8_s() == duration_s()`); `side()` is the side the path drifts to
    /// relative to the road (`Left` when `curvature − road curvature ≥ 0`).
    ///
    /// # Errors
    /// `speed_mps` negative or non-finite, `curvature_per_m`, `heading_rad`,
    /// `road_curvature_per_m` non-finite, `duration_s` not > 0; and beyond
    /// the plausibility bounds of [`Path::from_breakpoints`] (`duration_s`
    /// in [[`MIN_SEGMENT_DURATION_S`], [`MAX_PATH_DURATION_S`]]).
    pub fn constant_curvature(
        speed_mps: f64,
        curvature_per_m: f64,
        heading_rad: f64,
        road_curvature_per_m: f64,
        duration_s: f64,
    ) -> Result<Self, AesError> {
        check_non_negative("speed_mps", speed_mps)?;
        check_finite("curvature_per_m", curvature_per_m)?;
        check_finite("heading_rad", heading_rad)?;
        check_finite("road_curvature_per_m", road_curvature_per_m)?;
        check_positive("duration_s", duration_s)?;
        check_range(
            "speed_mps",
            speed_mps,
            0.0,
            MAX_PATH_SPEED_MPS,
            "<= 1000 m/s",
        )?;
        check_range(
            "curvature_per_m",
            curvature_per_m,
            -MAX_PATH_CURVATURE_PER_M,
            MAX_PATH_CURVATURE_PER_M,
            "|curvature| <= 1000 1/m",
        )?;
        check_frame(heading_rad, road_curvature_per_m)?;
        check_range(
            "duration_s",
            duration_s,
            MIN_SEGMENT_DURATION_S,
            MAX_PATH_DURATION_S,
            "in [1e-6, 1000] s",
        )?;
        let mut breakpoints = [Breakpoint {
            time_s: duration_s,
            curvature_per_m,
            speed_mps,
        }; BREAKPOINTS];
        if let Some(first) = breakpoints.first_mut() {
            first.time_s = 0.0;
        }
        Ok(Self::build(
            Side::of_turn(curvature_per_m, road_curvature_per_m),
            breakpoints,
            heading_rad,
            road_curvature_per_m,
        ))
    }

    /// Side of the manoeuvre.
    #[must_use]
    pub fn side(&self) -> Side {
        self.side
    }

    /// The ten breakpoints t0…t9.
    #[must_use]
    pub fn breakpoints(&self) -> &[Breakpoint; BREAKPOINTS] {
        &self.breakpoints
    }

    /// Time of breakpoint `k` (0 for t0), s; `t9` for k ≥ 9.
    fn time(&self, k: usize) -> f64 {
        self.breakpoints
            .get(k)
            .or(self.breakpoints.last())
            .map_or(0.0, |b| b.time_s)
    }

    /// Δt_k = t_{k+1} − t_k, s (0 for k ≥ 9).
    fn span(&self, k: usize) -> f64 {
        if k.saturating_add(1) >= BREAKPOINTS {
            0.0
        } else {
            self.time(k.saturating_add(1)) - self.time(k)
        }
    }

    /// t8: the end of the evasive manoeuvre (heading parallel to the road), s.
    #[must_use]
    pub fn t8_s(&self) -> f64 {
        self.time(8)
    }

    /// t9: the end of the path (after the stabilisation phase), s.
    #[must_use]
    pub fn duration_s(&self) -> f64 {
        self.time(BREAKPOINTS.saturating_sub(1))
    }

    /// Road curvature κ the path was planned for, 1/m.
    #[must_use]
    pub fn road_curvature_per_m(&self) -> f64 {
        self.road_curvature_per_m
    }

    /// Heading at t0 relative to the road, rad.
    #[must_use]
    pub fn initial_heading_rad(&self) -> f64 {
        self.nodes.first().map_or(0.0, |n| n.heading_rad)
    }

    /// Positions (x, y) of the reference point at the ten breakpoints, m:
    /// the cached states, equal to `sample_at(t_k)` (for coinciding times,
    /// the later breakpoint's state, which is the same position).
    pub(crate) fn breakpoint_positions(&self) -> impl Iterator<Item = (f64, f64)> + '_ {
        self.nodes.iter().map(|n| (n.x_m, n.y_m))
    }

    /// Signed extreme lateral (Frenet d) offset of the reference point over
    /// [t0, t9]: the d of largest magnitude, m. For [`Path::from_breakpoints`]
    /// and [`Path::constant_curvature`] found at build time from the
    /// breakpoints and a 64-point grid refined by golden-section search
    /// (well below a millimetre); for planned paths the largest over the
    /// planner's pre-sampling grid and the breakpoints (within a millimetre:
    /// the extreme of an evasive path is at a breakpoint, t8 or t9).
    #[must_use]
    pub fn max_lateral_offset_m(&self) -> f64 {
        self.max_lateral_offset_m
    }

    /// The segment starting at breakpoint `k` (k = 9: the extrapolation).
    fn segment(&self, k: usize, start: Node) -> Segment {
        let here = self.breakpoints.get(k).copied().unwrap_or_default();
        let span = self.span(k);
        let (accel, rate) = match self.breakpoints.get(k.saturating_add(1)) {
            Some(next) if span > 0.0 => (
                (next.speed_mps - here.speed_mps) / span,
                (next.curvature_per_m - here.curvature_per_m) / span,
            ),
            _ => (0.0, 0.0),
        };
        Segment {
            start_s: here.time_s,
            speed_mps: here.speed_mps,
            accel_mps2: accel,
            curvature_per_m: here.curvature_per_m,
            curvature_rate_per_m_s: rate,
            start,
        }
    }

    /// Index of the last breakpoint with t_k ≤ t (0…9).
    fn segment_index(&self, time_s: f64) -> usize {
        let mut index = 0;
        for (k, bp) in self.breakpoints.iter().enumerate() {
            if bp.time_s <= time_s {
                index = k;
            }
        }
        index
    }

    fn cached_segment(&self, k: usize) -> Segment {
        let node = self.nodes.get(k).copied().unwrap_or_default();
        self.segment(k, node)
    }

    /// Curvature the path continues with after t9, 1/m: the t9 curvature,
    /// except for a path that ends on the road's curvature (every planned
    /// path: t8→t9 is the stabilisation phase along the road) on a curved
    /// road, which continues along its **end lane**, the line of constant
    /// lateral offset d9: κ/(1 − κ·d9) (a circle about the road's centre;
    /// d9 is the Frenet offset at t9; kept at κ when 1 − κ·d9 < 0.1). This
    /// is the motion the post-manoeuvre horizon checks
    /// (`Tuning::post_manoeuvre_horizon_s`).
    #[must_use]
    pub fn end_curvature_per_m(&self) -> f64 {
        self.end_curvature_per_m
    }

    /// The path state at `time_s`. Times before t0 (and NaN) clamp to t0;
    /// after t9 the path continues with the t9 speed and
    /// [`Path::end_curvature_per_m`] (its end lane).
    #[must_use]
    pub fn sample_at(&self, time_s: f64) -> PathSample {
        let t = if time_s > 0.0 { time_s } else { 0.0 };
        let k = self.segment_index(t);
        let mut seg = self.cached_segment(k);
        if t > seg.start_s && k.saturating_add(1) >= BREAKPOINTS {
            // After t9: along the end lane.
            seg.curvature_per_m = self.end_curvature_per_m;
        }
        let tau = t - seg.start_s;
        let node = seg.advance(seg.start, 0.0, tau);
        make_sample(t, node, &seg, tau)
    }

    /// Samples t0, t0 + dt, …, and exactly t9 into `out` (a grid point closer
    /// than 1 ns to t9 is replaced by t9). Returns the number written.
    ///
    /// # Errors
    /// `dt_s` not finite and > 0 (field `dt_s`); more samples than
    /// `out.len()` or than `MAX_SAMPLER_STEPS + 1`
    /// ([`AesError::CapacityExceeded`], `what = "path_samples"`).
    pub fn sample_into(&self, dt_s: f64, out: &mut [PathSample]) -> Result<usize, AesError> {
        let sampler = self.try_sampler(dt_s)?;
        let n = sampler.len();
        if n > out.len() {
            return Err(AesError::CapacityExceeded {
                what: "path_samples",
                capacity: out.len(),
            });
        }
        for (slot, sample) in out.iter_mut().zip(sampler) {
            *slot = sample;
        }
        Ok(n)
    }

    /// Number of samples of the grid with step `dt_s` (t0, dt, …, t9), or
    /// `None` when it has more than `MAX_SAMPLER_STEPS + 1` samples or `dt_s`
    /// is not finite and > 0.
    #[must_use]
    pub fn sample_count(&self, dt_s: f64) -> Option<usize> {
        if !(dt_s > 0.0) || !dt_s.is_finite() {
            return None;
        }
        let t9 = self.duration_s();
        let steps = crate::math::steps_in(t9, dt_s, MAX_SAMPLER_STEPS.saturating_add(1));
        let last_grid = to_f64(steps) * dt_s;
        let n = if t9 - last_grid <= TIME_EPS_S {
            steps.saturating_add(1)
        } else {
            steps.saturating_add(2)
        };
        if n > MAX_SAMPLER_STEPS.saturating_add(1) {
            None
        } else {
            Some(n)
        }
    }

    /// An incremental sampler over t0, t0 + dt, …, t9 (see
    /// [`Path::sample_into`] for the grid). Each sample integrates only from
    /// the previous one (4 `sin_cos` per step for a clothoid, 1 for an arc);
    /// crossing a breakpoint restarts from its cached state.
    ///
    /// # Errors
    /// As [`Path::sample_count`]: `dt_s` invalid (field `dt_s`) or too many
    /// samples (`what = "path_samples"`).
    pub fn try_sampler(&self, dt_s: f64) -> Result<PathSampler<'_>, AesError> {
        check_positive("dt_s", dt_s)?;
        let count = self.sample_count(dt_s).ok_or(AesError::CapacityExceeded {
            what: "path_samples",
            capacity: MAX_SAMPLER_STEPS.saturating_add(1),
        })?;
        Ok(PathSampler::new(self, dt_s, count))
    }

    /// Like [`Path::try_sampler`] but infallible: a `dt_s` that is invalid or
    /// would give more than `MAX_SAMPLER_STEPS` steps is replaced by
    /// `t9 / MAX_SAMPLER_STEPS` (the finest grid allowed), so the sampler
    /// always covers t0…t9 with at most `MAX_SAMPLER_STEPS + 1` samples.
    /// [`PathSampler::dt_s`] reports the step actually used.
    #[must_use]
    pub fn sampler(&self, dt_s: f64) -> PathSampler<'_> {
        if let Some(count) = self.sample_count(dt_s) {
            return PathSampler::new(self, dt_s, count);
        }
        let finest = self.duration_s() / to_f64(MAX_SAMPLER_STEPS);
        let count = self
            .sample_count(finest)
            .unwrap_or(MAX_SAMPLER_STEPS.saturating_add(1));
        PathSampler::new(self, finest, count)
    }

    /// Frenet coordinates of a sample and its heading relative to the road
    /// (ψ − κ·s, wrapped to (−π, π]), for the road this path was planned on.
    #[must_use]
    pub fn road_point(&self, sample: &PathSample) -> (RoadPoint, f64) {
        let p = to_road(sample.x_m, sample.y_m, self.road_curvature_per_m);
        let relative = wrap_angle(sample.heading_rad - self.road_curvature_per_m * p.s_m);
        (p, relative)
    }

    /// d(t) of the reference point, m.
    fn lateral_at(&self, time_s: f64) -> f64 {
        let s = self.sample_at(time_s);
        to_road(s.x_m, s.y_m, self.road_curvature_per_m).d_m
    }

    /// The signed d of largest magnitude over [0, t9].
    fn scan_lateral_extreme(&self) -> f64 {
        let t9 = self.duration_s();
        let pick = |best: f64, d: f64| if abs(d) > abs(best) { d } else { best };
        let mut best_d = 0.0;
        for node in &self.nodes {
            best_d = pick(
                best_d,
                to_road(node.x_m, node.y_m, self.road_curvature_per_m).d_m,
            );
        }
        let step = t9 / to_f64(LATERAL_SCAN_STEPS);
        let mut best_grid = 0.0;
        let mut best_grid_d = 0.0;
        for i in 0..=LATERAL_SCAN_STEPS {
            let t = to_f64(i) * step;
            let d = self.lateral_at(t);
            if abs(d) > abs(best_grid_d) {
                best_grid_d = d;
                best_grid = t;
            }
        }
        best_d = pick(best_d, best_grid_d);
        // Golden-section search for the extreme of sign·d around the grid
        // maximum.
        let sign = if best_grid_d >= 0.0 { 1.0 } else { -1.0 };
        let golden = 0.618_033_988_749_894_8;
        let mut lo = (best_grid - step).max(0.0);
        let mut hi = (best_grid + step).min(t9);
        let mut c = hi - golden * (hi - lo);
        let mut e = lo + golden * (hi - lo);
        let mut fc = sign * self.lateral_at(c);
        let mut fe = sign * self.lateral_at(e);
        for _ in 0..LATERAL_REFINE_ITERATIONS {
            if fc > fe {
                hi = e;
                e = c;
                fe = fc;
                c = hi - golden * (hi - lo);
                fc = sign * self.lateral_at(c);
            } else {
                lo = c;
                c = e;
                fc = fe;
                e = lo + golden * (hi - lo);
                fe = sign * self.lateral_at(e);
            }
        }
        pick(pick(best_d, sign * fc), sign * fe)
    }
}

#[cfg(test)]
#[allow(clippy::arithmetic_side_effects)]
mod tests {
    extern crate std;
    use super::*;

    fn clothoid_path() -> Path {
        let bps = [
            (0.0, 0.001, 20.0),
            (0.2, 0.001, 19.0),
            (0.6, 0.04, 19.0),
            (0.7, 0.04, 19.0),
            (1.1, 0.0, 19.0),
            (1.3, 0.0, 19.0),
            (1.6, -0.03, 19.0),
            (1.8, -0.03, 19.0),
            (2.1, 0.0, 19.0),
            (3.1, 0.0, 19.0),
        ]
        .map(|(t, c, v)| Breakpoint {
            time_s: t,
            curvature_per_m: c,
            speed_mps: v,
        });
        Path::from_breakpoints(Side::Left, bps, 0.01, 0.0).unwrap()
    }

    /// Fine RK4 on (x, y, ψ) with the piecewise-linear ρ(t), v(t).
    fn rk4_reference(path: &Path, t_end: f64, steps: usize) -> (f64, f64, f64) {
        let bps = path.breakpoints();
        let rho_v = |t: f64| {
            let mut k = 0;
            for (i, b) in bps.iter().enumerate() {
                if b.time_s <= t {
                    k = i;
                }
            }
            if k + 1 >= bps.len() || bps[k + 1].time_s <= bps[k].time_s {
                return (bps[k].curvature_per_m, bps[k].speed_mps);
            }
            let f = (t - bps[k].time_s) / (bps[k + 1].time_s - bps[k].time_s);
            (
                bps[k].curvature_per_m + f * (bps[k + 1].curvature_per_m - bps[k].curvature_per_m),
                bps[k].speed_mps + f * (bps[k + 1].speed_mps - bps[k].speed_mps),
            )
        };
        let deriv = |t: f64, s: [f64; 3]| {
            let (rho, v) = rho_v(t);
            [v * s[2].cos(), v * s[2].sin(), v * rho]
        };
        let mut s = [0.0, 0.0, path.initial_heading_rad()];
        let h = t_end / steps as f64;
        for i in 0..steps {
            let t = i as f64 * h;
            let k1 = deriv(t, s);
            let k2 = deriv(t + h / 2.0, [0, 1, 2].map(|j| s[j] + h / 2.0 * k1[j]));
            let k3 = deriv(t + h / 2.0, [0, 1, 2].map(|j| s[j] + h / 2.0 * k2[j]));
            let k4 = deriv(t + h, [0, 1, 2].map(|j| s[j] + h * k3[j]));
            s = [0, 1, 2].map(|j| s[j] + h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]));
        }
        (s[0], s[1], s[2])
    }

    #[test]
    fn matches_rk4_reference() {
        let p = clothoid_path();
        for &t in &[0.35, 1.0, 2.05, 3.1] {
            // Steps aligned with every breakpoint (all multiples of 0.05 s).
            let steps = (t / 0.000_05_f64).round() as usize;
            let (x, y, psi) = rk4_reference(&p, t, steps);
            let s = p.sample_at(t);
            assert!((s.x_m - x).abs() < 1e-8, "t={t} x {} vs {x}", s.x_m);
            assert!((s.y_m - y).abs() < 1e-8, "t={t} y {} vs {y}", s.y_m);
            assert!((s.heading_rad - psi).abs() < 1e-10);
        }
    }

    #[test]
    fn sampler_and_sample_into_agree_with_sample_at() {
        let p = clothoid_path();
        let mut buf = [PathSample::default(); 64];
        let n = p.sample_into(0.07, &mut buf).unwrap();
        assert_eq!(n, p.sampler(0.07).len());
        assert_eq!(buf[n - 1].time_s, p.duration_s());
        for (a, b) in buf[..n].iter().zip(p.sampler(0.07)) {
            let r = p.sample_at(a.time_s);
            assert!((a.x_m - r.x_m).abs() < 1e-9 && (a.y_m - r.y_m).abs() < 1e-9);
            assert!((b.x_m - r.x_m).abs() < 1e-9 && (b.y_m - r.y_m).abs() < 1e-9);
            assert!((b.heading_rad - r.heading_rad).abs() < 1e-12);
            assert_eq!(b.curvature_per_m, r.curvature_per_m);
        }
        assert!(p.sample_into(0.01, &mut buf).is_err());
        assert_eq!(p.sample_into(0.0, &mut buf).unwrap_err().field(), "dt_s");
    }

    #[test]
    fn grid_ends_exactly_at_t9() {
        let p = clothoid_path();
        // 3.1 / 0.1 = 31 steps: 32 samples, no duplicate at t9.
        let times: std::vec::Vec<f64> = p.sampler(0.1).map(|s| s.time_s).collect();
        assert_eq!(times.len(), 32);
        assert_eq!(*times.last().unwrap(), 3.1);
        assert!(times.windows(2).all(|w| w[1] > w[0] + 0.05));
        // 3.1 / 0.3: 0, 0.3, …, 3.0, then 3.1.
        let n = p.sampler(0.3).count();
        assert_eq!(n, 12);
    }

    #[test]
    fn continuous_across_breakpoints() {
        let p = clothoid_path();
        for bp in p.breakpoints() {
            let a = p.sample_at(bp.time_s - 1e-9);
            let b = p.sample_at(bp.time_s + 1e-9);
            assert!((a.x_m - b.x_m).abs() < 1e-7 && (a.y_m - b.y_m).abs() < 1e-7);
            assert!((a.heading_rad - b.heading_rad).abs() < 1e-8);
            assert!((a.curvature_per_m - b.curvature_per_m).abs() < 1e-6);
        }
    }

    #[test]
    fn constant_curvature_is_a_circle_and_extrapolates() {
        let k = 0.02;
        let p = Path::constant_curvature(15.0, k, 0.0, 0.0, 2.0).unwrap();
        assert_eq!(p.t8_s(), 2.0);
        for &t in &[0.0, 0.5, 2.0, 5.0] {
            let s = p.sample_at(t);
            let phi = k * 15.0 * t;
            assert!((s.x_m - phi.sin() / k).abs() < 1e-9);
            assert!((s.y_m - (1.0 - phi.cos()) / k).abs() < 1e-9);
        }
        assert_eq!(p.sample_at(-1.0).x_m, 0.0);
        assert_eq!(p.sample_at(f64::NAN).y_m, 0.0);
        // Straight line at heading 0.1 on a straight road: extreme d at t9.
        let q = Path::constant_curvature(10.0, 0.0, 0.1, 0.0, 3.0).unwrap();
        assert!((q.max_lateral_offset_m() - 30.0 * 0.1f64.sin()).abs() < 1e-9);
        assert!(Path::constant_curvature(-1.0, 0.0, 0.0, 0.0, 1.0).is_err());
        assert_eq!(
            Path::constant_curvature(1.0, 0.0, 0.0, 0.0, 0.0)
                .unwrap_err()
                .field(),
            "duration_s"
        );
    }

    #[test]
    fn lateral_extreme_inside_the_path() {
        // An S-curve that peaks before t9 and comes back: the extreme is
        // interior, found by the search.
        let bps = [
            (0.0, 0.0),
            (0.0, 0.0),
            (0.5, 0.05),
            (1.0, 0.05),
            (1.5, 0.0),
            (1.5, 0.0),
            (2.0, -0.05),
            (3.0, -0.05),
            (3.5, 0.0),
            (4.0, 0.0),
        ]
        .map(|(t, c)| Breakpoint {
            time_s: t,
            curvature_per_m: c,
            speed_mps: 10.0,
        });
        let p = Path::from_breakpoints(Side::Left, bps, 0.0, 0.0).unwrap();
        let brute = (0..=40_000)
            .map(|i| p.sample_at(i as f64 * 1e-4).y_m)
            .fold(0.0_f64, |m, y| if y.abs() > m.abs() { y } else { m });
        assert!((p.max_lateral_offset_m() - brute).abs() < 1e-6);
    }

    #[test]
    fn rejects_bad_breakpoints() {
        let mut bps = *clothoid_path().breakpoints();
        bps[3].time_s = 0.1;
        assert_eq!(
            Path::from_breakpoints(Side::Left, bps, 0.0, 0.0)
                .unwrap_err()
                .field(),
            "breakpoints.time_s"
        );
        let mut bps = *clothoid_path().breakpoints();
        bps[2].speed_mps = -1.0;
        assert!(Path::from_breakpoints(Side::Left, bps, 0.0, 0.0).is_err());
        let bps = *clothoid_path().breakpoints();
        assert!(Path::from_breakpoints(Side::Left, bps, f64::NAN, 0.0).is_err());
    }

    #[test]
    fn arc_recurrence_does_not_drift() {
        // 4000 regular steps on one arc: the rotation recurrence against the
        // closed-form circle.
        let k = 0.05;
        let p = Path::constant_curvature(12.0, k, 0.3, 0.0, 30.0).unwrap();
        let mut sampler = p.sampler(0.0075);
        assert_eq!(sampler.len(), 4001);
        while let Some((s, (c, sn))) = sampler.next_oriented() {
            let phi = 0.3 + k * 12.0 * s.time_s;
            assert!((s.x_m - (phi.sin() - 0.3f64.sin()) / k).abs() < 1e-9);
            assert!((s.y_m - (0.3f64.cos() - phi.cos()) / k).abs() < 1e-9);
            assert!((c - phi.cos()).abs() < 1e-12 && (sn - phi.sin()).abs() < 1e-12);
        }
    }

    #[test]
    fn sampler_fallback_is_bounded() {
        let p = clothoid_path();
        let s = p.sampler(f64::NAN);
        assert!(s.len() <= MAX_SAMPLER_STEPS + 1);
        assert_eq!(s.last().unwrap().time_s, p.duration_s());
        assert!(p.try_sampler(1e-6).is_err());
    }
}

//! [`PathSampler`]: the incremental sampler of a [`Path`] on a regular
//! grid (from [`Path::sampler`] / [`Path::try_sampler`]).

use super::segment::{make_sample, Node, Segment};
use super::{Path, PathSample};
use crate::limits::BREAKPOINTS;
use crate::math::{abs, sin_cos, to_f64};
use crate::road::sinc;

/// Incremental sampler of a [`Path`] on the grid t0, t0 + dt, …, t9
/// (from [`Path::sampler`] / [`Path::try_sampler`]). At most
/// `MAX_SAMPLER_STEPS + 1` items.
///
/// On a constant-curvature, constant-speed segment the regular steps need no
/// trigonometric call at all: each step's chord is the previous one rotated
/// by ρ·v·dt (a rotation recurrence set up with two calls per segment, its
/// rounding drift below 1e-12 over the longest grid); clothoid steps use the
/// 4-point Gauss–Legendre rule. Crossing a breakpoint restarts from its
/// cached state, so errors never build up over the path.
#[derive(Clone, Debug)]
pub struct PathSampler<'a> {
    path: &'a Path,
    dt_s: f64,
    index: usize,
    count: usize,
    segment: usize,
    seg: Segment,
    time_s: f64,
    node: Node,
    arc: Option<ArcStepper>,
}

/// Rotation recurrence for regular steps on an arc segment.
#[derive(Clone, Copy, Debug)]
struct ArcStepper {
    /// Unit direction of the previous step's chord (cos, sin).
    dir: (f64, f64),
    /// Rotation by ρ·v·dt (cos, sin).
    rot: (f64, f64),
    /// Rotation by ρ·v·dt/2 (cos, sin): chord direction → end heading.
    half: (f64, f64),
    /// Chord length of one regular step, m.
    chord_m: f64,
}

fn rotate(v: (f64, f64), r: (f64, f64)) -> (f64, f64) {
    (v.0 * r.0 - v.1 * r.1, v.0 * r.1 + v.1 * r.0)
}

impl<'a> PathSampler<'a> {
    pub(super) fn new(path: &'a Path, dt_s: f64, count: usize) -> Self {
        Self {
            path,
            dt_s,
            index: 0,
            count,
            segment: 0,
            seg: path.cached_segment(0),
            time_s: 0.0,
            node: path.nodes.first().copied().unwrap_or_default(),
            arc: None,
        }
    }

    /// The grid step actually used, s.
    #[must_use]
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// The next sample with the (cos, sin) of its heading, for callers that
    /// orient a body along the path (on an arc segment these come from the
    /// rotation recurrence, agreeing with `sin_cos(heading)` to ~1e-13).
    pub fn next_oriented(&mut self) -> Option<(PathSample, (f64, f64))> {
        let (sample, direction) = self.step(true)?;
        let direction = direction.unwrap_or_else(|| {
            let (s, c) = sin_cos(sample.heading_rad);
            (c, s)
        });
        Some((sample, direction))
    }

    /// One step; the heading direction when it came for free.
    fn step(&mut self, want_direction: bool) -> Option<(PathSample, Option<(f64, f64)>)> {
        if self.index >= self.count {
            return None;
        }
        let last = self.index.saturating_add(1) == self.count;
        let t = if last {
            self.path.duration_s()
        } else {
            to_f64(self.index) * self.dt_s
        };
        self.index = self.index.saturating_add(1);
        // Move to the last breakpoint ≤ t, restarting from its cached state.
        while self.segment.saturating_add(1) < BREAKPOINTS {
            let next = self.segment.saturating_add(1);
            let t_next = self.path.time(next);
            if t_next <= t {
                self.segment = next;
                self.time_s = t_next;
                self.node = self.path.nodes.get(next).copied().unwrap_or_default();
                self.seg = self.path.cached_segment(next);
                self.arc = None;
            } else {
                break;
            }
        }
        let seg = self.seg;
        let tau_a = self.time_s - seg.start_s;
        let tau_b = t - seg.start_s;
        let span = tau_b - tau_a;
        let is_arc = seg.accel_mps2 == 0.0 && seg.curvature_rate_per_m_s == 0.0;
        let regular = !last && abs(span - self.dt_s) <= 1e-9 * self.dt_s;
        let mut direction = None;
        if is_arc && regular && span > 0.0 {
            let stepper = match self.arc {
                Some(mut a) => {
                    a.dir = rotate(a.dir, a.rot);
                    a
                }
                None => {
                    let turn = seg.curvature_per_m * seg.speed_mps * span;
                    let (s_mid, c_mid) = sin_cos(seg.heading(tau_a) + 0.5 * turn);
                    let (s_rot, c_rot) = sin_cos(turn);
                    let (s_half, c_half) = sin_cos(0.5 * turn);
                    ArcStepper {
                        dir: (c_mid, s_mid),
                        rot: (c_rot, s_rot),
                        half: (c_half, s_half),
                        chord_m: seg.speed_mps * span * sinc(0.5 * turn),
                    }
                }
            };
            self.arc = Some(stepper);
            self.node = Node {
                x_m: self.node.x_m + stepper.chord_m * stepper.dir.0,
                y_m: self.node.y_m + stepper.chord_m * stepper.dir.1,
                heading_rad: seg.heading(tau_b),
            };
            if want_direction {
                direction = Some(rotate(stepper.dir, stepper.half));
            }
        } else {
            self.arc = None;
            self.node = seg.advance(self.node, tau_a, tau_b);
        }
        self.time_s = t;
        Some((make_sample(t, self.node, &seg, tau_b), direction))
    }
}

impl Iterator for PathSampler<'_> {
    type Item = PathSample;

    fn next(&mut self) -> Option<PathSample> {
        self.step(false).map(|(sample, _)| sample)
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let left = self.count.saturating_sub(self.index);
        (left, Some(left))
    }
}

impl ExactSizeIterator for PathSampler<'_> {}

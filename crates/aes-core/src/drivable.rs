//! The drivable space as lateral strips (paper §IV-C: "in the lateral
//! direction the driveable space is divided into segments relative to the
//! vehicle of approximately 0,5 meter wide"), and the check that a path's
//! swept body stays inside it.
//!
//! # Model
//! Coordinates are the road's curvilinear (s, d) ([`crate::road`]; on a
//! straight road s = x and d = y of the road-aligned frame at t0). The space
//! is the band right_limit ≤ d ≤ left_limit, cut into strips of
//! `strip_width_m` laid from the right limit leftwards; the last strip ends
//! exactly at the left limit and may be narrower (the limits are kept
//! exactly, nothing is rounded). Each strip holds up to
//! [`MAX_FREE_INTERVALS_PER_STRIP`] free longitudinal intervals
//! [s_min, s_max], initially [−[`REAR_EXTENT_M`], length_m].
//!
//! [`DrivableSpace::block`] removes a region [s_min, s_max] × [d_min, d_max]
//! from every strip whose interior it overlaps, over its whole s-range — a
//! strip partly covered is blocked across its full width (conservative by
//! up to one strip width).
//!
//! # Boundary convention
//! The free space is closed: a body may touch the lateral limits and the
//! edges of a blocked region (a measure-zero contact; the planner's
//! `lateral_margin_m` and the collision check's `safety_margin_m` provide
//! clearance). A zero-thickness block (d_min = d_max) still blocks the
//! strips whose closed range contains it.
//!
//! # Rear extent
//! [`REAR_EXTENT_M`] = 20 m behind the origin: the space must contain the
//! ego body at t0 (its rear bumper is ≈ 2.8 m behind the CoG, the swept
//! growth adds ≈ 1 m at 20 m/s), and nothing behind the ego matters for a
//! forward manoeuvre. Block s < −20 m regions if the scene needs it.

use heapless::Vec;

use crate::collision::path_check::{body_acceleration_bound, ego_body_at, swept_ego_box_at};
use crate::collision::time_grid::TimeGrid;
use crate::error::{check_finite, check_positive, AesError};
use crate::geometry::Obb;
use crate::limits::{MAX_FREE_INTERVALS_PER_STRIP, MAX_STRIPS};
use crate::math::{abs, clamp, hypot, to_f64};
use crate::path::{Path, PathSample};
use crate::road::to_road;
use crate::tuning::Tuning;
use crate::vehicle::Vehicle;

/// Free space behind the origin, m (see the module docs).
pub const REAR_EXTENT_M: f64 = 20.0;

/// Default strip width (the paper's "approximately 0,5 meter"), m.
pub const DEFAULT_STRIP_WIDTH_M: f64 = 0.5;

/// Largest |κ|·|d| allowed anywhere in the space (and for a checked box):
/// keeps every point well on the near side of the road's centre of
/// curvature, where the curved-edge bound of [`DrivableSpace::contains_obb`]
/// holds.
const MAX_CURVATURE_OFFSET: f64 = 0.5;

/// One free longitudinal interval of a strip, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FreeInterval {
    /// Start (arc length s), m.
    pub s_min_m: f64,
    /// End, m (≥ start).
    pub s_max_m: f64,
}

/// One lateral strip [d_lo, d_hi] with its free intervals (sorted by s).
#[derive(Clone, Debug, PartialEq)]
pub struct Strip {
    /// Right edge (lateral offset), m.
    pub d_lo_m: f64,
    /// Left edge, m.
    pub d_hi_m: f64,
    free: Vec<FreeInterval, MAX_FREE_INTERVALS_PER_STRIP>,
}

impl Strip {
    /// The free intervals, sorted by s, disjoint.
    #[must_use]
    pub fn free(&self) -> &[FreeInterval] {
        &self.free
    }

    /// Whether [s_lo, s_hi] lies inside one free interval.
    fn is_free(&self, s_lo: f64, s_hi: f64) -> bool {
        self.free
            .iter()
            .any(|f| f.s_min_m <= s_lo && s_hi <= f.s_max_m)
    }

    /// Whether the strip is affected by the lateral range [lo, hi]: interior
    /// overlap, or (for a degenerate range) closed containment.
    fn overlaps(&self, lo: f64, hi: f64) -> bool {
        if hi > lo {
            lo < self.d_hi_m && hi > self.d_lo_m
        } else {
            lo >= self.d_lo_m && lo <= self.d_hi_m
        }
    }
}

/// The drivable space (module docs).
#[derive(Clone, Debug, PartialEq)]
pub struct DrivableSpace {
    left_limit_m: f64,
    right_limit_m: f64,
    strip_width_m: f64,
    length_m: f64,
    road_curvature_per_m: f64,
    strips: Vec<Strip, MAX_STRIPS>,
    /// Some strip had a region removed ([`DrivableSpace::block`]); while
    /// false every strip holds the one initial interval and a containment
    /// test needs to look at only one strip.
    blocked: bool,
}

impl DrivableSpace {
    /// An empty (fully free) space between `right_limit_m` < `left_limit_m`
    /// (lateral offsets d, m), `length_m` ahead of the origin, on a road of
    /// constant curvature `road_curvature_per_m`.
    ///
    /// # Errors
    /// Non-finite inputs (named); `strip_width_m` or `length_m` not > 0;
    /// [`AesError::Inconsistent`] (`right_limit_m`) unless right < left;
    /// [`AesError::OutOfRange`] (`road_curvature_per_m`) when |κ|·|d| > 0.5
    /// at a limit or |κ|·length_m > π/2 (beyond the validity of the road
    /// frame for this check); [`AesError::CapacityExceeded`]
    /// (`what = "drivable_strips"`) when more than [`MAX_STRIPS`] strips
    /// are needed.
    pub fn new(
        left_limit_m: f64,
        right_limit_m: f64,
        strip_width_m: f64,
        length_m: f64,
        road_curvature_per_m: f64,
    ) -> Result<Self, AesError> {
        check_finite("left_limit_m", left_limit_m)?;
        check_finite("right_limit_m", right_limit_m)?;
        check_positive("strip_width_m", strip_width_m)?;
        check_positive("length_m", length_m)?;
        check_finite("road_curvature_per_m", road_curvature_per_m)?;
        if !(right_limit_m < left_limit_m) {
            return Err(AesError::Inconsistent {
                field: "right_limit_m",
                expected: "must be < left_limit_m",
            });
        }
        let k = abs(road_curvature_per_m);
        let widest = if abs(left_limit_m) > abs(right_limit_m) {
            abs(left_limit_m)
        } else {
            abs(right_limit_m)
        };
        if k * widest > MAX_CURVATURE_OFFSET
            || k * (length_m + REAR_EXTENT_M) > core::f64::consts::FRAC_PI_2
        {
            return Err(AesError::OutOfRange {
                field: "road_curvature_per_m",
                expected:
                    "|curvature * limit| must be <= 0.5 and |curvature| * (length_m + 20 m) <= pi/2",
            });
        }
        let mut strips = Vec::new();
        let mut free = Vec::new();
        // Capacity ≥ 1: cannot fail.
        free.push(FreeInterval {
            s_min_m: -REAR_EXTENT_M,
            s_max_m: length_m,
        })
        .map_err(|_| AesError::CapacityExceeded {
            what: "free intervals",
            capacity: MAX_FREE_INTERVALS_PER_STRIP,
        })?;
        let mut i = 0_usize;
        loop {
            let d_lo = right_limit_m + to_f64(i) * strip_width_m;
            // Stop when the remainder is below 1 nm (no sliver strips).
            if !(d_lo < left_limit_m - 1e-9) {
                break;
            }
            let next = d_lo + strip_width_m;
            let d_hi = if next < left_limit_m - 1e-9 {
                next
            } else {
                left_limit_m
            };
            strips
                .push(Strip {
                    d_lo_m: d_lo,
                    d_hi_m: d_hi,
                    free: free.clone(),
                })
                .map_err(|_| AesError::CapacityExceeded {
                    what: "drivable_strips",
                    capacity: MAX_STRIPS,
                })?;
            i = i.saturating_add(1);
        }
        Ok(Self {
            left_limit_m,
            right_limit_m,
            strip_width_m,
            length_m,
            road_curvature_per_m,
            strips,
            blocked: false,
        })
    }

    /// Left limit (d), m.
    #[must_use]
    pub fn left_limit_m(&self) -> f64 {
        self.left_limit_m
    }

    /// Right limit (d), m.
    #[must_use]
    pub fn right_limit_m(&self) -> f64 {
        self.right_limit_m
    }

    /// Strip width, m (the last strip may be narrower).
    #[must_use]
    pub fn strip_width_m(&self) -> f64 {
        self.strip_width_m
    }

    /// Length ahead of the origin, m.
    #[must_use]
    pub fn length_m(&self) -> f64 {
        self.length_m
    }

    /// Road curvature κ, 1/m.
    #[must_use]
    pub fn road_curvature_per_m(&self) -> f64 {
        self.road_curvature_per_m
    }

    /// The strips, right to left.
    #[must_use]
    pub fn strips(&self) -> &[Strip] {
        &self.strips
    }

    /// Removes the region [`s_min_m`, `s_max_m`] × [`d_min_m`, `d_max_m`]
    /// (road coordinates; x and y on a straight road) from every strip whose
    /// interior it overlaps (module docs). All or nothing: on error the
    /// space is unchanged.
    ///
    /// # Errors
    /// Non-finite bounds (named `s_min_m`, `s_max_m`, `d_min_m`, `d_max_m`);
    /// [`AesError::Inconsistent`] when a minimum exceeds its maximum;
    /// [`AesError::CapacityExceeded`] (`what = "drivable_free_intervals"`)
    /// when a strip would need more than [`MAX_FREE_INTERVALS_PER_STRIP`]
    /// intervals.
    pub fn block(
        &mut self,
        s_min_m: f64,
        s_max_m: f64,
        d_min_m: f64,
        d_max_m: f64,
    ) -> Result<(), AesError> {
        check_finite("s_min_m", s_min_m)?;
        check_finite("s_max_m", s_max_m)?;
        check_finite("d_min_m", d_min_m)?;
        check_finite("d_max_m", d_max_m)?;
        if s_min_m > s_max_m {
            return Err(AesError::Inconsistent {
                field: "s_min_m",
                expected: "must be <= s_max_m",
            });
        }
        if d_min_m > d_max_m {
            return Err(AesError::Inconsistent {
                field: "d_min_m",
                expected: "must be <= d_max_m",
            });
        }
        // Pass 1: capacity.
        for strip in self.strips.iter().filter(|s| s.overlaps(d_min_m, d_max_m)) {
            if subtract(&strip.free, s_min_m, s_max_m).is_none() {
                return Err(AesError::CapacityExceeded {
                    what: "drivable_free_intervals",
                    capacity: MAX_FREE_INTERVALS_PER_STRIP,
                });
            }
        }
        // Pass 2: apply (cannot fail after pass 1).
        for strip in self
            .strips
            .iter_mut()
            .filter(|s| s.overlaps(d_min_m, d_max_m))
        {
            if let Some(free) = subtract(&strip.free, s_min_m, s_max_m) {
                strip.free = free;
                self.blocked = true;
            }
        }
        Ok(())
    }

    /// Whether the box (Cartesian, road-aligned frame) lies in the free
    /// space: its (s, d) bounding box must be within [right, left] and, in
    /// every strip it overlaps laterally, inside one free interval.
    ///
    /// The (s, d) bounding box is taken over the corners. On a curved road a
    /// straight edge of length L maps to a curve whose d can bulge beyond its
    /// end values by at most |κ|·L²/4 (d = ±(1/|κ| − |p − c|) with c the
    /// centre of curvature; |p − c| along a line is convex with second
    /// derivative ≤ 1/|p − c| ≤ 2|κ| while |κ d| ≤ 0.5), so the d-range is
    /// widened by |κ|·D²/4 with D the box diagonal. The s extremes lie at
    /// corners (the polar angle is monotone along a line). A box reaching
    /// |κ|·(|d| + D) > 0.5 is reported outside.
    #[must_use]
    pub fn contains_obb(&self, obb: &Obb) -> bool {
        // The diagonal only enters the curved-road bulge.
        let diagonal = if self.road_curvature_per_m == 0.0 {
            0.0
        } else {
            2.0 * hypot(obb.half_length_m, obb.half_width_m)
        };
        self.contains_points(&obb.corners(), diagonal, 0.0)
    }

    /// Whether the convex hull of the boxes `a` and `b`, grown by
    /// `deviation_m` (≥ 0) in every direction, lies in the free space: the
    /// (s, d) bounding box of the eight corners, widened by the curved-edge
    /// bound of [`DrivableSpace::contains_obb`] with the hull diameter
    /// D ≤ diagonal + centre distance, and by the deviation (2·deviation in
    /// s on a curved road, where a Cartesian step maps to at most
    /// 1/(1 − |κd|) ≤ 2 times its length in s).
    #[must_use]
    pub fn contains_hull(&self, a: &Obb, b: &Obb, deviation_m: f64) -> bool {
        let ca = a.corners();
        let cb = b.corners();
        let corners = [ca[0], ca[1], ca[2], ca[3], cb[0], cb[1], cb[2], cb[3]];
        // The diameter only enters the curved-road bulge.
        let diameter = if self.road_curvature_per_m == 0.0 {
            0.0
        } else {
            let diagonal_a = 2.0 * hypot(a.half_length_m, a.half_width_m);
            let diagonal_b = 2.0 * hypot(b.half_length_m, b.half_width_m);
            let travel = hypot(b.center_x_m - a.center_x_m, b.center_y_m - a.center_y_m);
            diagonal_a.max(diagonal_b) + travel
        };
        self.contains_points(&corners, diameter, abs(deviation_m))
    }

    /// The shared test: the (s, d) bounding box of the convex hull of
    /// `points` (of diameter ≤ `diameter_m`), grown by `extra_m`.
    fn contains_points(&self, points: &[(f64, f64)], diameter_m: f64, extra_m: f64) -> bool {
        let k = self.road_curvature_per_m;
        let mut s_lo = f64::INFINITY;
        let mut s_hi = f64::NEG_INFINITY;
        let mut d_lo = f64::INFINITY;
        let mut d_hi = f64::NEG_INFINITY;
        for &(x, y) in points {
            let p = to_road(x, y, k);
            s_lo = s_lo.min(p.s_m);
            s_hi = s_hi.max(p.s_m);
            d_lo = d_lo.min(p.d_m);
            d_hi = d_hi.max(p.d_m);
        }
        let mut s_extra = extra_m;
        if k != 0.0 {
            let widest = if abs(d_lo) > abs(d_hi) {
                abs(d_lo)
            } else {
                abs(d_hi)
            };
            if abs(k) * (widest + diameter_m + extra_m) > MAX_CURVATURE_OFFSET {
                return false;
            }
            let bulge = 0.25 * abs(k) * diameter_m * diameter_m;
            d_lo -= bulge;
            d_hi += bulge;
            s_extra = 2.0 * extra_m;
        }
        d_lo -= extra_m;
        d_hi += extra_m;
        s_lo -= s_extra;
        s_hi += s_extra;
        // NaN corners fail these comparisons: reported outside.
        if !(d_lo >= self.right_limit_m && d_hi <= self.left_limit_m && s_lo <= s_hi) {
            return false;
        }
        if !self.blocked {
            // Every strip holds the same interval: the first overlapping
            // one decides (none overlapping: vacuously free).
            return self
                .strips
                .iter()
                .find(|s| s.overlaps(d_lo, d_hi))
                .is_none_or(|s| s.is_free(s_lo, s_hi));
        }
        self.strips
            .iter()
            .filter(|s| s.overlaps(d_lo, d_hi))
            .all(|s| s.is_free(s_lo, s_hi))
    }

    /// First coarse-grid time (s) at which the swept bare body along `path`
    /// may leave the space, from t0 to t9; `None` when it stays inside.
    ///
    /// Sampled on [`TimeGrid`] with `tuning.coarse_dt_s`. Each interval
    /// [t_k, t_k+1] is checked as a whole (the time reported is t_k):
    ///
    /// - normally with the convex hull of the bodies at t_k and t_k+1, grown
    ///   by δ = A·Δt²/8, A = [`body_acceleration_bound`]. Every body point
    ///   P(t) stays within A·(Δt/2)²/2 = δ of the chord between its end
    ///   positions (the interpolation error of a C¹ curve with |P''| ≤ A),
    ///   and that chord lies in the hull. δ is ≈ 1 cm at 20 m/s, so the
    ///   check is tight where the planner puts the widest path at
    ///   `lateral_margin_m` from the edge;
    /// - across a speed or curvature jump (no bound on P''), with the two
    ///   end bodies grown by their motion over half the interval
    ///   ([`crate::collision::swept_body`]).
    ///
    /// Both cover the body at every instant, so the check is conservative
    /// between samples. The body is not inflated by `safety_margin_m` (that
    /// margin belongs to the target check; `lateral_margin_m` is applied by
    /// the planner when it scales the paths).
    #[must_use]
    pub fn check_path(&self, path: &Path, vehicle: &Vehicle, tuning: &Tuning) -> Option<f64> {
        self.check_path_from(path, vehicle, tuning, 0.0)
    }

    /// As [`DrivableSpace::check_path`] from path time `start_time_s`
    /// (clamped to [0, t9]; for monitoring an active path).
    #[must_use]
    pub fn check_path_from(
        &self,
        path: &Path,
        vehicle: &Vehicle,
        tuning: &Tuning,
        start_time_s: f64,
    ) -> Option<f64> {
        self.check_path_between(path, vehicle, tuning, start_time_s, path.duration_s())
    }

    /// As [`DrivableSpace::check_path_from`] up to path time `end_time_s`
    /// instead of t9 (a non-finite or negative end is 0; the start is
    /// clamped to [0, end]); after t9 the path continues along its end lane
    /// (the post-manoeuvre horizon,
    /// [`crate::collision::path_check::check_end_time_s`]).
    #[must_use]
    pub fn check_path_between(
        &self,
        path: &Path,
        vehicle: &Vehicle,
        tuning: &Tuning,
        start_time_s: f64,
        end_time_s: f64,
    ) -> Option<f64> {
        let end = if end_time_s.is_finite() && end_time_s > 0.0 {
            end_time_s
        } else {
            0.0
        };
        let grid = TimeGrid::new(clamp(start_time_s, 0.0, end), end, tuning.coarse_dt_s);
        self.first_exit_s(path, vehicle, &grid, |_| false)
    }

    /// The sample loop of [`DrivableSpace::check_path_between`] and
    /// [`DrivableSpace::check_path_monitored`] over `grid`: the start of the
    /// first interval whose swept bare body leaves the space (of a
    /// one-sample grid, the sample's time if its body is outside), or
    /// `None`; after t9 it stops with `None` where the body reaches the far
    /// end. An interval ending at a sample time t with `unchecked(t)` counts
    /// as inside without a check.
    #[inline]
    fn first_exit_s(
        &self,
        path: &Path,
        vehicle: &Vehicle,
        grid: &TimeGrid,
        unchecked: impl Fn(f64) -> bool,
    ) -> Option<f64> {
        let radius = body_radius_m(vehicle);
        let t9 = path.duration_s();
        let mut previous: Option<(PathSample, Obb)> = None;
        for t in grid.times() {
            let sample = path.sample_at(t);
            let body = ego_body_at(&sample, vehicle, 0.0);
            if t > t9 && self.reaches_far_end(&body) {
                // The horizon goes on beyond the perceived space: nothing
                // is known there (see `reaches_far_end`).
                return None;
            }
            let inside = match &previous {
                None => grid.len() != 1 || self.contains_obb(&body),
                Some((sample_prev, body_prev)) => {
                    unchecked(t)
                        || self.interval_inside(
                            path,
                            vehicle,
                            radius,
                            (sample_prev, body_prev),
                            (&sample, &body),
                        )
                }
            };
            if !inside {
                return Some(previous.map_or(t, |(p, _)| p.time_s));
            }
            previous = Some((sample, body));
        }
        None
    }

    /// Whether a corner of `body` lies at or beyond the space's far end
    /// (road arc length ≥ `length_m`). The post-manoeuvre horizon stops
    /// checking the drivable space there: the space describes what
    /// perception sees, and a horizon that outruns it (high speed, short
    /// range) must not reject every path (the AES would switch itself off
    /// at speed); the collision check still covers every target over the
    /// whole horizon. Before t9 leaving the space through its far end is a
    /// departure, as everywhere else.
    pub(crate) fn reaches_far_end(&self, body: &Obb) -> bool {
        body.corners().iter().any(|&(x, y)| {
            let s = crate::road::to_road(x, y, self.road_curvature_per_m()).s_m;
            !(s < self.length_m())
        })
    }

    /// The monitoring form of [`DrivableSpace::check_path_between`] (from 0
    /// to t9 plus the post-manoeuvre horizon, the accepting check's span) at
    /// path time `now_s`: the intervals of the accepting check's grid (from
    /// 0) that end after `now_s`, with the same bits, so that for the same space
    /// the verdict on the rest of the path is the accepted one
    /// ([`crate::collision::path_check::check_path_monitored`]).
    #[must_use]
    pub fn check_path_monitored(
        &self,
        path: &Path,
        vehicle: &Vehicle,
        tuning: &Tuning,
        now_s: f64,
    ) -> Option<f64> {
        let end = crate::collision::path_check::check_end_time_s(path, tuning);
        let now = clamp(now_s, 0.0, end);
        let grid = TimeGrid::new(0.0, end, tuning.coarse_dt_s);
        // Only the intervals that end after now are checked.
        self.first_exit_s(path, vehicle, &grid, |t| !(t > now))
    }

    /// One interval of [`DrivableSpace::check_path_from`]: whether the
    /// swept bare body between the samples `a` and `b` (each with its bare
    /// body box) stays inside.
    pub(crate) fn interval_inside(
        &self,
        path: &Path,
        vehicle: &Vehicle,
        radius_m: f64,
        a: (&PathSample, &Obb),
        b: (&PathSample, &Obb),
    ) -> bool {
        let (sample_prev, body_prev) = a;
        let (sample, body) = b;
        let (t_prev, t) = (sample_prev.time_s, sample.time_s);
        let dt = t - t_prev;
        match body_acceleration_bound(path, radius_m, t_prev, t) {
            Some(accel) => self.contains_hull(body_prev, body, accel * dt * dt / 8.0),
            None => {
                let h = 0.5 * dt;
                self.contains_obb(&swept_ego_box_at(path, sample_prev, vehicle, 0.0, h))
                    && self.contains_obb(&swept_ego_box_at(path, sample, vehicle, 0.0, h))
            }
        }
    }
}

/// Largest distance of a point of the bare body from the CoG, m.
pub(crate) fn body_radius_m(vehicle: &Vehicle) -> f64 {
    let front = vehicle.cog_to_front_bumper_m();
    let rear = -vehicle.cog_to_rear_bumper_m();
    hypot(
        if front > rear { front } else { rear },
        0.5 * vehicle.width_m,
    )
}

/// `free` minus the closed interval [lo, hi]; `None` if the result would
/// exceed the capacity. Zero-length remainders are dropped.
fn subtract(
    free: &[FreeInterval],
    lo: f64,
    hi: f64,
) -> Option<Vec<FreeInterval, MAX_FREE_INTERVALS_PER_STRIP>> {
    let mut out = Vec::new();
    for f in free {
        if hi < f.s_min_m || lo > f.s_max_m {
            out.push(*f).ok()?;
            continue;
        }
        if lo > f.s_min_m {
            out.push(FreeInterval {
                s_min_m: f.s_min_m,
                s_max_m: lo,
            })
            .ok()?;
        }
        if hi < f.s_max_m {
            out.push(FreeInterval {
                s_min_m: hi,
                s_max_m: f.s_max_m,
            })
            .ok()?;
        }
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn space() -> DrivableSpace {
        DrivableSpace::new(5.0, -1.75, DEFAULT_STRIP_WIDTH_M, 80.0, 0.0).unwrap()
    }

    #[test]
    fn strips_cover_the_band_exactly() {
        let s = space();
        // 6.75 m / 0.5 m = 13.5: 13 full strips and one of 0.25 m.
        assert_eq!(s.strips().len(), 14);
        assert_eq!(s.strips()[0].d_lo_m, -1.75);
        assert_eq!(s.strips()[13].d_hi_m, 5.0);
        assert!((s.strips()[13].d_lo_m - 4.75).abs() < 1e-12);
        for pair in s.strips().windows(2) {
            assert_eq!(pair[0].d_hi_m, pair[1].d_lo_m);
        }
        // Exactly divisible: no sliver.
        let even = DrivableSpace::new(1.0, -1.0, 0.5, 10.0, 0.0).unwrap();
        assert_eq!(even.strips().len(), 4);
    }

    #[test]
    fn construction_errors_name_the_field() {
        let e = DrivableSpace::new(-1.0, 1.0, 0.5, 10.0, 0.0).unwrap_err();
        assert_eq!(e.field(), "right_limit_m");
        assert_eq!(
            DrivableSpace::new(1.0, -1.0, 0.0, 10.0, 0.0)
                .unwrap_err()
                .field(),
            "strip_width_m"
        );
        assert_eq!(
            DrivableSpace::new(100.0, -1.0, 0.5, 10.0, 0.0),
            Err(AesError::CapacityExceeded {
                what: "drivable_strips",
                capacity: MAX_STRIPS
            })
        );
        assert_eq!(
            DrivableSpace::new(5.0, -5.0, 0.5, 10.0, 0.2)
                .unwrap_err()
                .field(),
            "road_curvature_per_m"
        );
    }

    #[test]
    fn blocking_splits_intervals_and_refuses_a_fifth() {
        let mut s = space();
        // A parked car at s in [20, 25], d in [-1.75, -0.2]: strips 0..=3
        // (d_lo -1.75, -1.25, -0.75, -0.25) are blocked, strip 4 is not.
        s.block(20.0, 25.0, -1.75, -0.2).unwrap();
        assert_eq!(s.strips()[3].free().len(), 2);
        assert_eq!(s.strips()[4].free().len(), 1);
        assert_eq!(
            s.strips()[0].free(),
            &[
                FreeInterval {
                    s_min_m: -REAR_EXTENT_M,
                    s_max_m: 20.0
                },
                FreeInterval {
                    s_min_m: 25.0,
                    s_max_m: 80.0
                }
            ]
        );
        // Touching the strip edge d = -0.25 exactly does not block strip 4.
        s.block(30.0, 31.0, -1.0, -0.25).unwrap();
        assert_eq!(s.strips()[4].free().len(), 1);
        s.block(40.0, 41.0, -1.0, -0.5).unwrap();
        assert_eq!(
            s.block(50.0, 51.0, -1.0, -0.5),
            Err(AesError::CapacityExceeded {
                what: "drivable_free_intervals",
                capacity: MAX_FREE_INTERVALS_PER_STRIP
            })
        );
        // All or nothing: strip 1 still has 4 intervals, not 5.
        assert_eq!(s.strips()[1].free().len(), 4);
        // Blocking an overlapping range merges nothing but does not grow.
        s.block(19.0, 26.0, -1.0, -0.5).unwrap();
        assert_eq!(s.strips()[1].free().len(), 4);
        assert!(s.block(2.0, 1.0, 0.0, 1.0).is_err());
        assert_eq!(
            s.block(f64::NAN, 1.0, 0.0, 1.0).unwrap_err().field(),
            "s_min_m"
        );
    }

    #[test]
    fn contains_boxes_by_limits_and_blocks() {
        let mut s = space();
        let car = |x: f64, y: f64, h: f64| Obb::new(x, y, h, 4.8, 1.9).unwrap();
        assert!(s.contains_obb(&car(0.0, 0.0, 0.0)));
        // Right edge of the car at -1.75 exactly: touching the limit is inside.
        assert!(s.contains_obb(&car(10.0, -0.8, 0.0)));
        assert!(!s.contains_obb(&car(10.0, -0.81, 0.0)));
        // Rotated 0.3 rad near the left limit: corners decide.
        assert!(!s.contains_obb(&car(10.0, 3.6, 0.3)));
        assert!(s.contains_obb(&car(10.0, 3.0, 0.3)));
        s.block(20.0, 25.0, 1.0, 3.0).unwrap();
        assert!(!s.contains_obb(&car(20.0, 0.5, 0.0)));
        assert!(s.contains_obb(&car(20.0, -0.5, 0.0)));
        assert!(s.contains_obb(&car(28.0, 2.0, 0.0)));
        // Beyond the length and behind the rear extent.
        assert!(!s.contains_obb(&car(79.0, 0.0, 0.0)));
        assert!(!s.contains_obb(&car(-19.0, 0.0, 0.0)));
    }

    #[test]
    fn accepted_boxes_on_curved_roads_are_inside_everywhere_on_their_edges() {
        // Every box accepted by contains_obb must have all of its boundary
        // (200 points per edge) inside the band in Frenet coordinates.
        let mut seed: u64 = 0x2545_f491_4f6c_dd1d;
        let mut next = || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut accepted = 0;
        for _ in 0..4000 {
            let k = (next() - 0.5) * 0.04;
            let s = DrivableSpace::new(2.0, -1.5, 0.5, 40.0, k).unwrap();
            let b = Obb::new(
                next() * 30.0,
                k * 0.5 * 15.0 * 15.0 + (next() - 0.5) * 5.0,
                (next() - 0.5) * 1.2,
                0.5 + next() * 6.0,
                0.5 + next() * 2.0,
            )
            .unwrap();
            if !s.contains_obb(&b) {
                continue;
            }
            accepted += 1;
            let c = b.corners();
            for i in 0..4 {
                let (a, e) = (c[i], c[(i + 1) % 4]);
                for j in 0..=200 {
                    let f = j as f64 / 200.0;
                    let p = to_road(a.0 + f * (e.0 - a.0), a.1 + f * (e.1 - a.1), k);
                    assert!(p.d_m >= -1.5 - 1e-12 && p.d_m <= 2.0 + 1e-12, "{b:?} k={k}");
                }
            }
        }
        assert!(accepted > 300, "{accepted}");
    }

    #[test]
    fn curved_road_uses_frenet_offsets_conservatively() {
        // Left curve, R = 100 m; a car following the lane centre 40 m ahead
        // has d = 0 though its Cartesian y is 8 m.
        let k = 0.01;
        let s = DrivableSpace::new(1.5, -1.5, 0.5, 60.0, k).unwrap();
        let phi: f64 = 40.0 * k;
        let (x, y) = (phi.sin() / k, (1.0 - phi.cos()) / k);
        let on_lane = Obb::new(x, y, phi, 4.8, 1.9).unwrap();
        assert!(s.contains_obb(&on_lane));
        // Not turned with the road (heading 0, 0.4 rad off the road): its
        // corners reach d = ±(2.4·sin 0.4 + 0.95·cos 0.4) = ±1.81.
        assert!(!s.contains_obb(&Obb::new(x, y, 0.0, 4.8, 1.9).unwrap()));
        // A lane-aligned box whose left edge is `gap` inside the left limit:
        // its corners sit 2.4²/(2R) ≈ 0.029 m lower than the edge midpoint,
        // the bulge allowance |κ|·D²/4 = 0.01·5.26²/4 ≈ 0.069 m lifts them
        // back, so gaps below ≈ 0.04 m are refused (conservative) and a box
        // that really pokes out is refused too.
        let half_w = 0.95;
        let near = |gap: f64| {
            let d = 1.5 - gap - half_w;
            let (xd, yd) = (x - d * phi.sin(), y + d * phi.cos());
            Obb::new(xd, yd, phi, 4.8, 1.9).unwrap()
        };
        assert!(!s.contains_obb(&near(-0.01)));
        assert!(!s.contains_obb(&near(0.03)));
        assert!(s.contains_obb(&near(0.05)));
    }
}

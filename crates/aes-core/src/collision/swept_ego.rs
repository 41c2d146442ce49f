//! The ego body along a path: its box at a sample ([`ego_body_at`]), the
//! bounds of its motion over a window of path time (speed and yaw rate
//! [`path_motion_bound`], the rates of speed and curvature
//! [`path_rate_bound`], the acceleration of any body point
//! [`body_acceleration_bound`]) and the box grown to cover that motion
//! ([`swept_ego_box`]).
//!
//! The bounds are exact for the path model of [`crate::path`] (speed and
//! curvature piecewise linear in time between breakpoints): the largest
//! speed and |curvature| over a window are attained at its ends or at a
//! breakpoint inside it, and |ψ̇| = v·|ρ| ≤ v̄·ρ̄. They make the time-sampled
//! checks of [`super::path_check`] and of the drivable space conservative
//! between samples.

use super::swept_body::{grown, swept_growth, MotionBound};
use crate::geometry::Obb;
use crate::math::abs;
use crate::path::{Path, PathSample};
use crate::vehicle::Vehicle;

/// The bare ego body at a path sample, inflated by `margin_m` (≥ 0).
#[must_use]
#[inline]
pub fn ego_body_at(sample: &PathSample, vehicle: &Vehicle, margin_m: f64) -> Obb {
    let body = Obb::from_validated(
        sample.x_m,
        sample.y_m,
        sample.heading_rad,
        0.5 * vehicle.length_m,
        0.5 * vehicle.width_m,
    );
    let offset = vehicle.body_center_offset_m();
    let mut out = body.inflated(margin_m);
    out.center_x_m += body.cos_heading() * offset;
    out.center_y_m += body.sin_heading() * offset;
    out
}

/// Speed (m/s) and signed total curvature (1/m) of `path` at path time
/// `time_s`, interpolated from its breakpoints (the piecewise-linear model
/// of [`crate::path`]; held before t0; after t9 the t9 speed and
/// [`Path::end_curvature_per_m`]). The same values as
/// [`Path::sample_at`] without integrating the position.
#[must_use]
#[inline]
pub fn breakpoint_speed_curvature_at(path: &Path, time_s: f64) -> (f64, f64) {
    let mut previous: Option<crate::path::Breakpoint> = None;
    for bp in path.breakpoints() {
        if bp.time_s > time_s {
            return match previous {
                Some(p) => {
                    let f = (time_s - p.time_s) / (bp.time_s - p.time_s);
                    (
                        p.speed_mps + f * (bp.speed_mps - p.speed_mps),
                        p.curvature_per_m + f * (bp.curvature_per_m - p.curvature_per_m),
                    )
                }
                None => (bp.speed_mps, bp.curvature_per_m),
            };
        }
        previous = Some(*bp);
    }
    previous.map_or((0.0, 0.0), |p| {
        if time_s > p.time_s {
            // After t9: along the end lane.
            (p.speed_mps, path.end_curvature_per_m())
        } else {
            (p.speed_mps, p.curvature_per_m)
        }
    })
}

/// Bound on the ego motion along `path` over path times [`from_s`, `to_s`]:
/// largest speed v̄ and |yaw rate| v̄·ρ̄ (exact maxima of the
/// piecewise-linear speed and curvature, see the module docs).
#[must_use]
#[inline]
pub fn path_motion_bound(path: &Path, from_s: f64, to_s: f64) -> MotionBound {
    let (v_a, k_a) = breakpoint_speed_curvature_at(path, from_s);
    let (v_b, k_b) = breakpoint_speed_curvature_at(path, to_s);
    let (k_a, k_b) = (abs(k_a), abs(k_b));
    let mut v = if v_a > v_b { v_a } else { v_b };
    let mut k = if k_a > k_b { k_a } else { k_b };
    for bp in path.breakpoints() {
        if bp.time_s >= from_s && bp.time_s <= to_s {
            if bp.speed_mps > v {
                v = bp.speed_mps;
            }
            if abs(bp.curvature_per_m) > k {
                k = abs(bp.curvature_per_m);
            }
        }
    }
    MotionBound {
        speed_mps: v,
        yaw_rate_radps: v * k,
        heading_aligned: true,
    }
}

/// Bounds on |dv/dt| (m/s²) and |dρ/dt| (1/(m·s)) of `path` over path times
/// (`from_s`, `to_s`): the largest slopes of the breakpoint segments that
/// overlap the window (0 after t9). `None` when a speed or curvature jump (a
/// zero-length segment with different end values) lies strictly inside the
/// window, where no finite bound exists.
#[must_use]
pub fn path_rate_bound(path: &Path, from_s: f64, to_s: f64) -> Option<(f64, f64)> {
    let mut accel: f64 = 0.0;
    let mut rate: f64 = 0.0;
    for pair in path.breakpoints().windows(2) {
        if let [a, b] = pair {
            let span = b.time_s - a.time_s;
            let dv = abs(b.speed_mps - a.speed_mps);
            let dk = abs(b.curvature_per_m - a.curvature_per_m);
            if span > 0.0 {
                if a.time_s < to_s && b.time_s > from_s {
                    accel = accel.max(dv / span);
                    rate = rate.max(dk / span);
                }
            } else if (dv > 0.0 || dk > 0.0) && a.time_s > from_s && a.time_s < to_s {
                return None;
            }
        }
    }
    // The step to the end lane's curvature at t9 (curved roads only).
    if let Some(last) = path.breakpoints().last() {
        if path.end_curvature_per_m() != last.curvature_per_m
            && last.time_s >= from_s
            && last.time_s < to_s
        {
            return None;
        }
    }
    Some((accel, rate))
}

/// Bound on |P''| (m/s²) of every point of the ego body along `path` over
/// (`from_s`, `to_s`), for a body whose points lie within `radius_m` of the
/// CoG: with P = C + R(ψ)·r, |P''| ≤ |C''| + (|ψ̈| + ψ̇²)·|r|, |C''| ≤ |a| +
/// v·|ψ̇|, ψ̇ = v·ρ, ψ̈ = a·ρ + v·ρ̇. `None` across a jump.
#[must_use]
pub fn body_acceleration_bound(path: &Path, radius_m: f64, from_s: f64, to_s: f64) -> Option<f64> {
    let (accel, rate) = path_rate_bound(path, from_s, to_s)?;
    let bound = path_motion_bound(path, from_s, to_s);
    let v = bound.speed_mps;
    let omega = bound.yaw_rate_radps;
    let rho = if v > 0.0 { omega / v } else { 0.0 };
    let yaw_accel = accel * rho + v * rate;
    Some(accel + v * omega + (yaw_accel + omega * omega) * abs(radius_m))
}

/// The ego box at path time `time_s`, inflated by `margin_m` and grown to
/// cover the motion over ±`half_window_s` (see [`swept_growth`]).
#[must_use]
pub fn swept_ego_box(
    path: &Path,
    vehicle: &Vehicle,
    margin_m: f64,
    time_s: f64,
    half_window_s: f64,
) -> Obb {
    swept_ego_box_at(
        path,
        &path.sample_at(time_s),
        vehicle,
        margin_m,
        half_window_s,
    )
}

/// [`swept_ego_box`] from an already computed `sample` of `path`.
#[must_use]
#[inline]
pub fn swept_ego_box_at(
    path: &Path,
    sample: &PathSample,
    vehicle: &Vehicle,
    margin_m: f64,
    half_window_s: f64,
) -> Obb {
    let body = ego_body_at(sample, vehicle, margin_m);
    let front = vehicle.cog_to_front_bumper_m() + margin_m;
    let rear = margin_m - vehicle.cog_to_rear_bumper_m();
    let arm_long = if front > rear { front } else { rear };
    let arm_lat = 0.5 * vehicle.width_m + margin_m;
    let t = sample.time_s;
    let bound = path_motion_bound(path, t - half_window_s, t + half_window_s);
    grown(
        &body,
        &swept_growth(&bound, arm_long, arm_lat, half_window_s),
    )
}

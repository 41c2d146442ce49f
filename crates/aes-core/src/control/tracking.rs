//! Path-tracking errors (paper §IV-G, "Path error calculation").
//!
//! # Transform
//! The fine path is given in the trigger frame (the vehicle frame at the AES
//! trigger, or any fixed frame), the ego pose (X, Y, ψ) in that frame. Each
//! path point goes to the current vehicle frame by the inverse homogeneous
//! transform of the paper,
//!
//! ```text
//! [x; y] = R(ψ)ᵀ·([X_path; Y_path] − [X; Y]),   heading_in_vehicle = heading_path − ψ
//! ```
//!
//! # Errors (path minus vehicle)
//! The reference point Q is where the path crosses the vehicle's lateral axis
//! (x = 0 in the vehicle frame), found by a bounded scan of consecutive
//! samples for a forward crossing x_i ≤ 0 ≤ x_{i+1}, then located on the
//! cubic Hermite curve through the two samples (their positions and
//! headings; a fixed number of Newton steps) so that y_e and its rate are
//! those of the smooth path rather than of the chord (the chord would be off
//! by up to κ·Δs²/8 in y_e and κ·Δs/2 in direction); heading, curvature and
//! time are interpolated linearly in the same parameter;
//! if the path crosses more than once the crossing closest to the vehicle
//! (smallest |y|) wins. Then y_e = y(Q) and ψ_e = wrap(ψ_path(Q) − ψ). If the
//! vehicle is behind the first sample (after the last), the path is extended
//! along the tangent of the first (last) sample, with that sample's curvature
//! (`extrapolated` is set).
//!
//! # Rates
//! Differentiating the constraint (Q − P)·t_v = 0 with Ṗ = u·t_v + v_y·n_v,
//! ṫ_v = r·n_v, Q̇ = ṡ·t_path gives the exact rates of these geometric errors:
//!
//! ```text
//! ṡ   = (u − r·y_e)/cos ψ_e
//! ẏ_e = ṡ·sin ψ_e − v_y
//! ψ̇_e = κ·ṡ − r
//! ```
//!
//! To first order in the errors these are ẏ_e = u·ψ_e − v_y and
//! ψ̇_e = u·κ − r, i.e. the paper's "v_v = u ψ − ẏ_e, r = u κ − ψ̇_e" with its ψ
//! read as ψ_e — the kinematics of the error model in
//! [`crate::control::model`]. The exact form is used so that the reported
//! rates are the true time derivatives of the reported errors.

use crate::error::{check_finite, check_non_negative, AesError};
pub use crate::geometry::Pose2;
use crate::limits::MAX_FINE_SAMPLES;
use crate::math::{clamp, sin_cos, wrap_angle};
use crate::path::PathSample;

/// Smallest cos ψ_e for which the lateral axis meets the path at a usable
/// angle (|ψ_e| < 84°); beyond it the rates are refused.
pub const MIN_COS_HEADING_ERROR: f64 = 0.1;

/// Path-tracking errors at one instant (path minus vehicle, vehicle frame).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct TrackingErrors {
    /// y_e: lateral position of the path on the vehicle's lateral axis, m
    /// (positive: the path is to the left).
    pub lateral_error_m: f64,
    /// ẏ_e, m/s.
    pub lateral_error_rate_mps: f64,
    /// ψ_e = ψ_path − ψ, wrapped to (−π, π], rad.
    pub heading_error_rad: f64,
    /// ψ̇_e, rad/s.
    pub heading_error_rate_radps: f64,
    /// Path curvature κ at the reference point, 1/m.
    pub path_curvature_per_m: f64,
    /// κ̇: rate of the path curvature seen at the reference point as it moves
    /// along the path, 1/(m·s): (dκ/ds)·ṡ with dκ/ds the slope of the
    /// linearly interpolated curvature over the interval (Δκ over the chord
    /// length) and ṡ = (u − r·y_e)/cos ψ_e. 0 when extrapolated.
    pub path_curvature_rate_per_m_s: f64,
    /// Path time at the reference point, s (the planned time of that point).
    pub path_time_s: f64,
    /// Planned speed at the reference point, m/s.
    pub path_speed_mps: f64,
    /// Planned longitudinal acceleration at the reference point, m/s².
    pub path_accel_x_mps2: f64,
    /// Index i of the sample starting the interpolated interval (the first or
    /// last sample when extrapolated).
    pub sample_index: usize,
    /// The reference point lies beyond the first or last sample.
    pub extrapolated: bool,
}

fn sample_is_finite(s: &PathSample) -> bool {
    [
        s.time_s,
        s.x_m,
        s.y_m,
        s.heading_rad,
        s.curvature_per_m,
        s.speed_mps,
        s.accel_x_mps2,
    ]
    .iter()
    .all(|x| x.is_finite())
}

/// A path sample in the vehicle frame.
#[derive(Clone, Copy, Debug)]
struct Local {
    x: f64,
    y: f64,
    heading: f64,
}

fn to_vehicle(s: &PathSample, ego: &Pose2, sin_psi: f64, cos_psi: f64) -> Local {
    let dx = s.x_m - ego.x_m;
    let dy = s.y_m - ego.y_m;
    Local {
        x: cos_psi * dx + sin_psi * dy,
        y: -sin_psi * dx + cos_psi * dy,
        heading: s.heading_rad - ego.heading_rad,
    }
}

fn lerp(a: f64, b: f64, f: f64) -> f64 {
    a + f * (b - a)
}

/// Newton steps of the Hermite crossing search (fixed count, no loop on a
/// tolerance).
const HERMITE_NEWTON_STEPS: usize = 4;

/// Cubic Hermite basis (h00, h10, h01, h11) at t.
fn hermite_basis(t: f64) -> [f64; 4] {
    let t2 = t * t;
    let t3 = t2 * t;
    [
        2.0 * t3 - 3.0 * t2 + 1.0,
        t3 - 2.0 * t2 + t,
        -2.0 * t3 + 3.0 * t2,
        t3 - t2,
    ]
}

/// Derivatives of the Hermite basis at t.
fn hermite_basis_dt(t: f64) -> [f64; 4] {
    let t2 = t * t;
    [
        6.0 * t2 - 6.0 * t,
        3.0 * t2 - 4.0 * t + 1.0,
        -6.0 * t2 + 6.0 * t,
        3.0 * t2 - 2.0 * t,
    ]
}

/// One coordinate of the cubic Hermite curve through two samples whose
/// tangents are the sample headings scaled by the chord length.
fn hermite_coord(p0: f64, t0: f64, p1: f64, t1: f64, basis: [f64; 4]) -> f64 {
    let [h00, h10, h01, h11] = basis;
    h00 * p0 + h10 * t0 + h01 * p1 + h11 * t1
}

fn chord_tangents(p0: Local, p1: Local) -> ((f64, f64), (f64, f64)) {
    let chord = crate::math::hypot(p1.x - p0.x, p1.y - p0.y);
    let (s0, c0) = sin_cos(p0.heading);
    let (s1, c1) = sin_cos(p1.heading);
    ((chord * c0, chord * s0), (chord * c1, chord * s1))
}

/// Parameter t ∈ [0, 1] where the Hermite curve between two samples with
/// x0 ≤ 0 ≤ x1 crosses x = 0: linear guess, then a fixed number of Newton
/// steps (the curve is within O(κ³·ds⁴) of a circular arc, so the crossing
/// and its tangent are those of the smooth path, not of the chord).
fn hermite_crossing(p0: Local, p1: Local) -> f64 {
    let ((tx0, _), (tx1, _)) = chord_tangents(p0, p1);
    let mut t = -p0.x / (p1.x - p0.x);
    for _ in 0..HERMITE_NEWTON_STEPS {
        let x = hermite_coord(p0.x, tx0, p1.x, tx1, hermite_basis(t));
        let dx = hermite_coord(p0.x, tx0, p1.x, tx1, hermite_basis_dt(t));
        if !(dx > 0.0) {
            break;
        }
        t = clamp(t - x / dx, 0.0, 1.0);
    }
    clamp(t, 0.0, 1.0)
}

/// y of the Hermite curve at parameter t.
fn hermite_y(p0: Local, p1: Local, t: f64) -> f64 {
    let ((_, ty0), (_, ty1)) = chord_tangents(p0, p1);
    hermite_coord(p0.y, ty0, p1.y, ty1, hermite_basis(t))
}

/// Where the path meets the lateral axis, before the rates.
struct Crossing {
    y: f64,
    heading: f64,
    curvature: f64,
    /// dκ/ds over the interval, 1/m².
    curvature_slope: f64,
    time: f64,
    speed: f64,
    accel: f64,
    index: usize,
    extrapolated: bool,
}

/// dκ/ds between two samples: Δκ over the chord length (0 for coincident
/// samples). The chord is shorter than the arc by O(κ²·Δs³): negligible on
/// the fine grid.
fn curvature_slope(a: &PathSample, b: &PathSample) -> f64 {
    let chord = crate::math::hypot(b.x_m - a.x_m, b.y_m - a.y_m);
    if chord > 0.0 {
        (b.curvature_per_m - a.curvature_per_m) / chord
    } else {
        0.0
    }
}

fn extrapolate(s: &PathSample, local: Local, index: usize) -> Option<Crossing> {
    let (sin_h, cos_h) = sin_cos(local.heading);
    if !(cos_h > MIN_COS_HEADING_ERROR) {
        return None;
    }
    // Along the tangent: x(t) = x + t cos h = 0.
    let t = -local.x / cos_h;
    Some(Crossing {
        y: local.y + t * sin_h,
        heading: local.heading,
        curvature: s.curvature_per_m,
        curvature_slope: 0.0,
        time: if s.speed_mps > 0.0 {
            s.time_s + t / s.speed_mps
        } else {
            s.time_s
        },
        speed: s.speed_mps,
        accel: s.accel_x_mps2,
        index,
        extrapolated: true,
    })
}

/// Tracking errors of the vehicle at `ego_in_path_frame` moving with
/// longitudinal speed `speed_mps`, lateral velocity `lateral_velocity_mps`
/// (vehicle frame, left positive) and yaw rate `yaw_rate_radps`, relative to
/// `path_samples` (fine path, same frame as the pose, ordered in time, with
/// continuous headings). Formulas in the module docs.
///
/// Cost: one pass over at most [`MAX_FINE_SAMPLES`] samples.
///
/// # Errors
/// - `path_samples`: fewer than 2 samples, a non-finite sample, or the path
///   does not cross the lateral axis ahead or alongside the vehicle
///   ([`AesError::Infeasible`]); more than [`MAX_FINE_SAMPLES`] samples
///   ([`AesError::CapacityExceeded`]).
/// - `ego_in_path_frame`, `speed_mps` (finite, ≥ 0), `lateral_velocity_mps`,
///   `yaw_rate_radps`: non-finite.
/// - `heading_error_rad`: |ψ_e| too large for the lateral axis to meet the path
///   at a usable angle (cos ψ_e < [`MIN_COS_HEADING_ERROR`]).
pub fn tracking_errors(
    path_samples: &[PathSample],
    ego_in_path_frame: Pose2,
    speed_mps: f64,
    lateral_velocity_mps: f64,
    yaw_rate_radps: f64,
) -> Result<TrackingErrors, AesError> {
    if path_samples.len() > MAX_FINE_SAMPLES {
        return Err(AesError::CapacityExceeded {
            what: "path_samples",
            capacity: MAX_FINE_SAMPLES,
        });
    }
    if path_samples.len() < 2 {
        return Err(AesError::OutOfRange {
            field: "path_samples",
            expected: "must hold at least 2 samples",
        });
    }
    let ego = ego_in_path_frame;
    for v in [ego.x_m, ego.y_m, ego.heading_rad] {
        check_finite("ego_in_path_frame", v)?;
    }
    let u = check_non_negative("speed_mps", speed_mps)?;
    let vy = check_finite("lateral_velocity_mps", lateral_velocity_mps)?;
    let r = check_finite("yaw_rate_radps", yaw_rate_radps)?;
    let (sin_psi, cos_psi) = sin_cos(ego.heading_rad);

    let mut best: Option<Crossing> = None;
    let mut previous: Option<(Local, &PathSample)> = None;
    let mut first: Option<(Local, &PathSample)> = None;
    let mut last_index: usize = 0;
    for (i, s) in path_samples.iter().enumerate() {
        if !sample_is_finite(s) {
            return Err(AesError::NonFinite {
                field: "path_samples",
            });
        }
        let here = to_vehicle(s, &ego, sin_psi, cos_psi);
        if first.is_none() {
            first = Some((here, s));
        }
        if let Some((prev, ps)) = previous {
            if prev.x <= 0.0 && here.x >= 0.0 && here.x > prev.x {
                let f = hermite_crossing(prev, here);
                let candidate = Crossing {
                    y: hermite_y(prev, here, f),
                    heading: lerp(prev.heading, here.heading, f),
                    curvature: lerp(ps.curvature_per_m, s.curvature_per_m, f),
                    curvature_slope: curvature_slope(ps, s),
                    time: lerp(ps.time_s, s.time_s, f),
                    speed: lerp(ps.speed_mps, s.speed_mps, f),
                    accel: lerp(ps.accel_x_mps2, s.accel_x_mps2, f),
                    index: i.saturating_sub(1),
                    extrapolated: false,
                };
                let better = match &best {
                    Some(b) => crate::math::abs(candidate.y) < crate::math::abs(b.y),
                    None => true,
                };
                if better {
                    best = Some(candidate);
                }
            }
        }
        previous = Some((here, s));
        last_index = i;
    }
    let crossing = match (best, first, previous) {
        (Some(c), _, _) => Some(c),
        (None, Some((f, fs)), _) if f.x > 0.0 => extrapolate(fs, f, 0),
        (None, _, Some((l, ls))) if l.x < 0.0 => extrapolate(ls, l, last_index),
        _ => None,
    };
    let Some(c) = crossing else {
        return Err(AesError::Infeasible {
            field: "path_samples",
            reason: "the path does not cross the vehicle's lateral axis",
        });
    };

    let psi_e = wrap_angle(c.heading);
    let (sin_e, cos_e) = sin_cos(psi_e);
    if !(cos_e >= MIN_COS_HEADING_ERROR) {
        return Err(AesError::Infeasible {
            field: "heading_error_rad",
            reason: "the vehicle is too far off the path heading (|psi_e| > 84 deg)",
        });
    }
    let s_dot = (u - r * c.y) / cos_e;
    let out = TrackingErrors {
        lateral_error_m: c.y,
        lateral_error_rate_mps: s_dot * sin_e - vy,
        heading_error_rad: psi_e,
        heading_error_rate_radps: c.curvature * s_dot - r,
        path_curvature_per_m: c.curvature,
        path_curvature_rate_per_m_s: c.curvature_slope * s_dot,
        path_time_s: c.time,
        path_speed_mps: c.speed,
        path_accel_x_mps2: c.accel,
        sample_index: c.index,
        extrapolated: c.extrapolated,
    };
    let all_finite = [
        out.lateral_error_m,
        out.lateral_error_rate_mps,
        out.heading_error_rad,
        out.heading_error_rate_radps,
        out.path_curvature_per_m,
        out.path_curvature_rate_per_m_s,
        out.path_time_s,
    ]
    .iter()
    .all(|x| x.is_finite());
    if all_finite {
        Ok(out)
    } else {
        Err(AesError::Infeasible {
            field: "path_samples",
            reason: "the tracking errors overflow",
        })
    }
}

#[cfg(test)]
#[allow(clippy::arithmetic_side_effects, clippy::needless_range_loop)]
mod tests {
    use super::*;

    /// A circular arc of curvature k starting at the origin heading along x,
    /// sampled every `ds` metres at speed `v`.
    fn arc(k: f64, ds: f64, n: usize, v: f64) -> std::vec::Vec<PathSample> {
        (0..n)
            .map(|i| {
                let s = i as f64 * ds;
                let (x, y) = if k == 0.0 {
                    (s, 0.0)
                } else {
                    ((k * s).sin() / k, (1.0 - (k * s).cos()) / k)
                };
                PathSample {
                    time_s: s / v,
                    x_m: x,
                    y_m: y,
                    heading_rad: k * s,
                    curvature_per_m: k,
                    speed_mps: v,
                    accel_x_mps2: 0.0,
                }
            })
            .collect()
    }

    extern crate std;

    #[test]
    fn straight_path_errors_are_the_pose_offsets() {
        let p = arc(0.0, 0.5, 100, 20.0);
        // Vehicle 0.3 m right of the path (path to its left), yawed 0.05 rad left.
        let ego = Pose2 {
            x_m: 10.0,
            y_m: -0.3,
            heading_rad: 0.05,
        };
        let e = tracking_errors(&p, ego, 20.0, 0.0, 0.0).unwrap();
        // The lateral axis meets y = 0 at distance 0.3/cos(0.05) from the CoG.
        assert!(
            (e.lateral_error_m - 0.3 / 0.05f64.cos()).abs() < 1e-9,
            "{e:?}"
        );
        assert!((e.heading_error_rad + 0.05).abs() < 1e-12);
        assert!(!e.extrapolated);
        // Linearised rate: ẏ_e ≈ u ψ_e − v_y.
        assert!((e.lateral_error_rate_mps - 20.0 * (-0.05)).abs() < 0.01 * 1.0);
    }

    #[test]
    fn on_the_path_errors_vanish_and_rates_follow_kinematics() {
        let k = 0.02;
        let p = arc(k, 0.2, 500, 15.0);
        let s0 = 37.3;
        let ego = Pose2 {
            x_m: (k * s0).sin() / k,
            y_m: (1.0 - (k * s0).cos()) / k,
            heading_rad: k * s0,
        };
        let e = tracking_errors(&p, ego, 15.0, 0.1, 0.25).unwrap();
        // The chord alone would be off by up to κ ds²/8 = 1e-4 m; the
        // Hermite crossing is within O(κ³ ds⁴).
        assert!(e.lateral_error_m.abs() < 1e-7, "{e:?}");
        assert!(e.heading_error_rad.abs() < 1e-9);
        assert!((e.path_curvature_per_m - k).abs() < 1e-12);
        assert!((e.heading_error_rate_radps - (15.0 * k - 0.25)).abs() < 1e-6);
        assert!((e.lateral_error_rate_mps + 0.1).abs() < 1e-7);
        assert!((e.path_time_s - s0 / 15.0).abs() < 1e-3);
    }

    #[test]
    fn rates_are_the_time_derivatives_of_the_errors() {
        // Vehicle on a circle of its own (constant u, v_y, r) near a path arc.
        let k = 0.015;
        let p = arc(k, 0.1, 1000, 20.0);
        let (u, vy, r) = (20.0, -0.4, 0.33);
        let start = Pose2 {
            x_m: 5.0,
            y_m: 0.6,
            heading_rad: 0.12,
        };
        let pose_at = |t: f64| {
            // Exact integration of Ẋ = u cos ψ − v_y sin ψ, Ẏ = u sin ψ + v_y cos ψ, ψ̇ = r.
            let psi = start.heading_rad + r * t;
            let (s0, c0) = start.heading_rad.sin_cos();
            let (s1, c1) = psi.sin_cos();
            Pose2 {
                x_m: start.x_m + (u * (s1 - s0) + vy * (c1 - c0)) / r,
                y_m: start.y_m + (-u * (c1 - c0) + vy * (s1 - s0)) / r,
                heading_rad: psi,
            }
        };
        let h = 1e-3;
        for t in [0.0, 0.3, 0.7, 1.1] {
            let e0 = tracking_errors(&p, pose_at(t - h), u, vy, r).unwrap();
            let e1 = tracking_errors(&p, pose_at(t + h), u, vy, r).unwrap();
            let e = tracking_errors(&p, pose_at(t), u, vy, r).unwrap();
            let fd_y = (e1.lateral_error_m - e0.lateral_error_m) / (2.0 * h);
            let fd_psi = (e1.heading_error_rad - e0.heading_error_rad) / (2.0 * h);
            assert!(
                (fd_y - e.lateral_error_rate_mps).abs() < 2e-3,
                "t={t}: {fd_y} vs {}",
                e.lateral_error_rate_mps
            );
            assert!(
                (fd_psi - e.heading_error_rate_radps).abs() < 2e-4,
                "t={t}: {fd_psi} vs {}",
                e.heading_error_rate_radps
            );
            // The paper's linear kinematics are the first-order approximation only.
            let lin_y = u * e.heading_error_rad - vy;
            assert!((lin_y - e.lateral_error_rate_mps).abs() < 0.1 * (1.0 + lin_y.abs()));
        }
    }

    #[test]
    fn curvature_rate_is_the_time_derivative_of_the_curvature_seen() {
        // A clothoid κ(s) = c·s sampled every 0.2 m; a vehicle driving along it
        // with an offset and a heading error sees κ change at κ̇ = c·ṡ.
        let c = 0.002;
        let ds = 0.2;
        let mut p = std::vec::Vec::new();
        let (mut x, mut y, mut h) = (0.0_f64, 0.0_f64, 0.0_f64);
        for i in 0..400 {
            let s = i as f64 * ds;
            p.push(PathSample {
                time_s: s / 20.0,
                x_m: x,
                y_m: y,
                heading_rad: h,
                curvature_per_m: c * s,
                speed_mps: 20.0,
                accel_x_mps2: 0.0,
            });
            // Midpoint integration of the heading (exact for a linear κ).
            let hm = h + c * (s + 0.5 * ds) * 0.5 * ds;
            x += ds * hm.cos();
            y += ds * hm.sin();
            h += c * (s * ds + 0.5 * ds * ds);
        }
        let (u, vy, r) = (20.0, 0.1, 0.05);
        let pose = |t: f64| Pose2 {
            x_m: 10.0 + u * t,
            y_m: 0.3 + 0.1 * t,
            heading_rad: 0.02 + r * t,
        };
        let dt = 1e-3;
        for t in [0.0, 0.5, 1.0] {
            let e = tracking_errors(&p, pose(t), u, vy, r).unwrap();
            let e0 = tracking_errors(&p, pose(t - dt), u, vy, r).unwrap();
            let e1 = tracking_errors(&p, pose(t + dt), u, vy, r).unwrap();
            let s_dot = (u - r * e.lateral_error_m) / e.heading_error_rad.cos();
            assert!(
                (e.path_curvature_rate_per_m_s - c * s_dot).abs() < 1e-3 * c * s_dot,
                "{} vs {}",
                e.path_curvature_rate_per_m_s,
                c * s_dot
            );
            // The pose moves differently from (u, v_y, r), so compare the
            // finite difference only to the geometry: κ̇_fd = c·ds/dt of Q.
            let fd = (e1.path_curvature_per_m - e0.path_curvature_per_m) / (2.0 * dt);
            assert!(fd > 0.0 && e.path_curvature_rate_per_m_s > 0.0);
        }
        // Constant curvature: no rate; extrapolated: no rate.
        let q = arc(0.01, 0.1, 100, 10.0);
        let e = tracking_errors(
            &q,
            Pose2 {
                x_m: 2.0,
                y_m: 0.0,
                heading_rad: 0.0,
            },
            10.0,
            0.0,
            0.0,
        )
        .unwrap();
        assert!(e.path_curvature_rate_per_m_s.abs() < 1e-9);
        let e = tracking_errors(
            &q,
            Pose2 {
                x_m: -2.0,
                y_m: 0.0,
                heading_rad: 0.0,
            },
            10.0,
            0.0,
            0.0,
        )
        .unwrap();
        assert!(e.extrapolated && e.path_curvature_rate_per_m_s == 0.0);
    }

    #[test]
    fn extrapolates_beyond_both_ends() {
        let p = arc(0.0, 1.0, 11, 10.0);
        let e = tracking_errors(
            &p,
            Pose2 {
                x_m: -2.0,
                y_m: 0.5,
                heading_rad: 0.0,
            },
            10.0,
            0.0,
            0.0,
        )
        .unwrap();
        assert!(e.extrapolated && e.sample_index == 0);
        assert!((e.lateral_error_m + 0.5).abs() < 1e-12);
        assert!((e.path_time_s + 0.2).abs() < 1e-12);
        let e = tracking_errors(
            &p,
            Pose2 {
                x_m: 14.0,
                y_m: -0.5,
                heading_rad: 0.0,
            },
            10.0,
            0.0,
            0.0,
        )
        .unwrap();
        assert!(e.extrapolated && e.sample_index == 10);
        assert!((e.lateral_error_m - 0.5).abs() < 1e-12);
    }

    #[test]
    fn invalid_inputs_are_named() {
        let p = arc(0.0, 1.0, 11, 10.0);
        let ego = Pose2 {
            x_m: 3.0,
            y_m: 0.0,
            heading_rad: 0.0,
        };
        assert_eq!(
            tracking_errors(&p[..1], ego, 10.0, 0.0, 0.0)
                .unwrap_err()
                .field(),
            "path_samples"
        );
        let mut bad = p.clone();
        bad[4].y_m = f64::NAN;
        assert_eq!(
            tracking_errors(&bad, ego, 10.0, 0.0, 0.0)
                .unwrap_err()
                .field(),
            "path_samples"
        );
        assert_eq!(
            tracking_errors(&p, ego, f64::NAN, 0.0, 0.0)
                .unwrap_err()
                .field(),
            "speed_mps"
        );
        assert_eq!(
            tracking_errors(&p, ego, 1.0, f64::NAN, 0.0)
                .unwrap_err()
                .field(),
            "lateral_velocity_mps"
        );
        assert_eq!(
            tracking_errors(&p, ego, 1.0, 0.0, f64::INFINITY)
                .unwrap_err()
                .field(),
            "yaw_rate_radps"
        );
        let nan_ego = Pose2 {
            heading_rad: f64::NAN,
            ..ego
        };
        assert_eq!(
            tracking_errors(&p, nan_ego, 1.0, 0.0, 0.0)
                .unwrap_err()
                .field(),
            "ego_in_path_frame"
        );
        // Vehicle turned across the path.
        let across = Pose2 {
            heading_rad: 1.5,
            ..ego
        };
        assert_eq!(
            tracking_errors(&p, across, 1.0, 0.0, 0.0)
                .unwrap_err()
                .field(),
            "heading_error_rad"
        );
        let too_many = std::vec![p[0]; MAX_FINE_SAMPLES + 1];
        assert_eq!(
            tracking_errors(&too_many, ego, 1.0, 0.0, 0.0).unwrap_err(),
            AesError::CapacityExceeded {
                what: "path_samples",
                capacity: MAX_FINE_SAMPLES
            }
        );
    }
}

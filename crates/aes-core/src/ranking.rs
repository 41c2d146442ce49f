//! Path rejection and ranking (paper §IV-C): reject paths that leave the
//! drivable space or collide, and cost the rest,
//! C_path = C_severity + C_proximity.
//!
//! # Severity (corrected: sample-count independent)
//! The paper's
//!
//! ```text
//! C_severity = K_ay·√(Σₙ |v(n)²·ρ(n)|²) + K_ax·√(Σₙ |(v(n) − v(n−1))/(t(n) − t(n−1))|²)
//! ```
//!
//! is a root of a *sum* over samples: halving the sample step multiplies it
//! by √2, so the cost depends on the grid rather than on the path. aes
//! replaces each sum by its time integral (Σₙ aₙ² → Σₙ aₙ²·Δtₙ/T_ref), the
//! L2 norm of the acceleration in time, normalised by T_ref = 1 s
//! ([`SEVERITY_REFERENCE_TIME_S`]) to keep the units of an acceleration:
//!
//! ```text
//! C_severity = K_ay·√( (1/T_ref)∫ (v²ρ)² dt ) + K_ax·√( (1/T_ref)∫ (dv/dt)² dt )
//! ```
//!
//! On a uniform grid this is the paper's value times √(Δt/T_ref), so the
//! paper's ranking is kept for any fixed grid and no longer changes with
//! the grid. (An RMS — dividing by the path duration T instead of T_ref —
//! would also be grid independent but would make a path cheaper just for a
//! longer stabilisation phase; rejected.) Discretised on the coarse grid
//! with trapezoidal weights for a_y = v²·ρ (total path curvature, road
//! included: the lateral acceleration the car feels) and with the mean
//! acceleration (v(n) − v(n−1))/Δtₙ of each interval weighted by Δtₙ for
//! a_x. Units: K [s²/m] × [m/s²] → dimensionless. Test:
//! `severity_does_not_depend_on_the_sample_step`.
//!
//! # Proximity (corrected: decreasing with distance)
//! The paper's C_proximity = K_prox·Σₙ minᵢ d(n, i)/N *grows* with the
//! distance to the targets, so it would prefer the path that passes closest.
//! aes uses a decreasing, bounded function of the distance:
//!
//! ```text
//! C_proximity = K_prox · (1/T)∫ exp(−d_min(t)/d_ref) dt,  d_min(t) = minᵢ d(t, i)
//! ```
//!
//! with d(t, i) the exact distance between the bare ego body and target i
//! ([`crate::collision::distance_obb_obb`]) and d_ref =
//! `tuning.proximity_reference_distance_m`: 1 at contact, e⁻¹ at d_ref,
//! → 0 far away or without targets; discretised with the trapezoidal
//! weights of the collision grid. Test:
//! `proximity_cost_falls_with_distance`.
//!
//! Infeasible paths get the same cost terms (over the part that was
//! checked) for diagnostics; [`crate::selection::select_path`] ignores them.

use heapless::Vec;

use crate::collision::path_check::{
    check_end_time_s, check_path_until, check_sample, ego_body_at, ego_boxes_from,
    evasive_lateral_allowance_m, HeadingUncertainty, TargetInstant,
};
use crate::collision::time_grid::TimeGrid;
use crate::collision::StageCounts;
use crate::drivable::{body_radius_m, DrivableSpace};
use crate::error::AesError;
use crate::geometry::Obb;
use crate::limits::{MAX_COARSE_SAMPLES, MAX_PATHS, MAX_TARGETS};
use crate::math::{exp, sqrt};
use crate::path::{Path, PathSample};
use crate::target::TargetSet;
use crate::tuning::Tuning;
use crate::vehicle::Vehicle;

/// Reference time T_ref of the severity cost, s (see the module docs).
pub const SEVERITY_REFERENCE_TIME_S: f64 = 1.0;

/// Why a path was rejected (or not).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum RejectReason {
    /// Feasible.
    Ok,
    /// The swept body leaves the drivable space (checked first, as in the
    /// paper).
    Drivable,
    /// A collision with a target cannot be excluded.
    Collision,
}

/// Verdict and cost of one path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathEvaluation {
    /// Inside the drivable space and collision-free.
    pub feasible: bool,
    /// Why not (drivable space takes precedence over collision).
    pub reason: RejectReason,
    /// Grid time of the first possible collision, s (computed even when the
    /// path also leaves the drivable space).
    pub collision_time_s: Option<f64>,
    /// Target of that collision.
    pub target_index: Option<usize>,
    /// C_path = severity + proximity (dimensionless).
    pub cost: f64,
    /// C_severity (module docs).
    pub severity_cost: f64,
    /// C_proximity (module docs).
    pub proximity_cost: f64,
    /// Decisions per stage of the collision check.
    pub stage_counts: StageCounts,
    /// First grid time at which the swept body leaves the drivable space, s.
    pub drivable_exit_time_s: Option<f64>,
}

/// Trapezoidal weight of sample `k` of `grid` (sums to the span; 1 for a
/// single sample).
fn trapezoid_weight(grid: &TimeGrid, k: usize) -> f64 {
    let n = grid.len();
    if n <= 1 {
        return 1.0;
    }
    let t = grid.time(k);
    let before = if k == 0 {
        t
    } else {
        grid.time(k.saturating_sub(1))
    };
    let after = if k.saturating_add(1) >= n {
        t
    } else {
        grid.time(k.saturating_add(1))
    };
    0.5 * (after - before)
}

/// [`breakpoint_speed_curvature_at`] for non-decreasing times: the same
/// arithmetic, with the breakpoint search resumed where the previous time
/// left it.
struct SpeedCurvatureCursor<'a> {
    breakpoints: &'a [crate::path::Breakpoint],
    /// Index of the first breakpoint later than the previous time.
    next: usize,
}

impl<'a> SpeedCurvatureCursor<'a> {
    fn new(path: &'a Path) -> Self {
        Self {
            breakpoints: path.breakpoints(),
            next: 0,
        }
    }

    /// (speed, curvature) at `time_s` (≥ every earlier call's time).
    fn at(&mut self, time_s: f64) -> (f64, f64) {
        while self
            .breakpoints
            .get(self.next)
            .is_some_and(|bp| !(bp.time_s > time_s))
        {
            self.next = self.next.saturating_add(1);
        }
        let previous = self
            .next
            .checked_sub(1)
            .and_then(|i| self.breakpoints.get(i));
        match (previous, self.breakpoints.get(self.next)) {
            (Some(p), Some(bp)) => {
                let f = (time_s - p.time_s) / (bp.time_s - p.time_s);
                (
                    p.speed_mps + f * (bp.speed_mps - p.speed_mps),
                    p.curvature_per_m + f * (bp.curvature_per_m - p.curvature_per_m),
                )
            }
            (None, Some(bp)) => (bp.speed_mps, bp.curvature_per_m),
            (Some(p), None) => (p.speed_mps, p.curvature_per_m),
            (None, None) => (0.0, 0.0),
        }
    }
}

/// C_severity of `path` over [0, t9] on the coarse grid (module docs).
#[must_use]
pub fn severity_cost(path: &Path, tuning: &Tuning) -> f64 {
    let grid = TimeGrid::new(0.0, path.duration_s(), tuning.coarse_dt_s);
    let mut lateral_sum = 0.0;
    let mut longitudinal_sum = 0.0;
    let mut previous: Option<(f64, f64)> = None;
    let mut cursor = SpeedCurvatureCursor::new(path);
    for (k, t) in grid.times().enumerate() {
        let (v, rho) = cursor.at(t);
        let a_y = v * v * rho;
        lateral_sum += trapezoid_weight(&grid, k) * a_y * a_y;
        if let Some((t_prev, v_prev)) = previous {
            let dt = t - t_prev;
            if dt > 0.0 {
                let a_x = (v - v_prev) / dt;
                longitudinal_sum += dt * a_x * a_x;
            }
        }
        previous = Some((t, v));
    }
    tuning.cost_weight_lateral_accel * sqrt(lateral_sum / SEVERITY_REFERENCE_TIME_S)
        + tuning.cost_weight_longitudinal_accel * sqrt(longitudinal_sum / SEVERITY_REFERENCE_TIME_S)
}

/// C_proximity from per-sample nearest distances `distances_m` on `grid`
/// (module docs). Samples beyond `distances_m` are ignored; +∞ contributes 0.
#[must_use]
pub fn proximity_cost(tuning: &Tuning, grid: &TimeGrid, distances_m: &[f64]) -> f64 {
    let d_ref = tuning.proximity_reference_distance_m;
    let mut sum = 0.0;
    let mut weight = 0.0;
    for (k, &d) in distances_m.iter().enumerate().take(grid.len()) {
        let w = trapezoid_weight(grid, k);
        // d ≥ 0 (or +∞ → exp(−∞) = 0).
        sum += w * exp(-d / d_ref);
        weight += w;
    }
    if weight > 0.0 {
        tuning.cost_weight_proximity * sum / weight
    } else {
        0.0
    }
}

/// Rejects and costs one path of a new plan: the drivable-space check and
/// the collision check from path time 0 to t9 plus the post-manoeuvre
/// horizon ([`check_end_time_s`]: the path's end lane at its end speed,
/// against every predicted target), and the cost (module docs; the
/// proximity term covers the same span, the severity term [0, t9]).
#[must_use]
pub fn evaluate_path(
    vehicle: &Vehicle,
    tuning: &Tuning,
    path: &Path,
    targets: &TargetSet,
    drivable: &DrivableSpace,
) -> PathEvaluation {
    let end = check_end_time_s(path, tuning);
    let drivable_exit_time_s = drivable.check_path_between(path, vehicle, tuning, 0.0, end);
    let collision = check_path_until(path, vehicle, tuning, targets, 0.0, end);
    let reason = if drivable_exit_time_s.is_some() {
        RejectReason::Drivable
    } else if collision.collides() {
        RejectReason::Collision
    } else {
        RejectReason::Ok
    };
    let severity = severity_cost(path, tuning);
    let proximity = proximity_cost(
        tuning,
        &collision.grid,
        &collision.min_distance_per_sample_m,
    );
    PathEvaluation {
        feasible: reason == RejectReason::Ok,
        reason,
        collision_time_s: collision.first_collision_time_s,
        target_index: collision.target_index,
        cost: severity + proximity,
        severity_cost: severity,
        proximity_cost: proximity,
        stage_counts: collision.counts,
        drivable_exit_time_s,
    }
}

/// Per-path state of [`evaluate_paths`] between grid instants.
struct Lane<'a> {
    path: &'a Path,
    grid: TimeGrid,
    /// The ego's inflation in the collision check: the safety margin and
    /// the lateral allowance ([`evasive_lateral_allowance_m`]).
    margins_m: (f64, f64),
    /// The previous sample and its bare body (drivable-space check).
    previous: Option<(PathSample, Obb)>,
    drivable_exit_time_s: Option<f64>,
    /// The drivable check ended (the horizon reached the space's far end).
    drivable_done: bool,
    collided: bool,
    collision_time_s: Option<f64>,
    target_index: Option<usize>,
    counts: StageCounts,
    /// Σ w·exp(−d/d_ref) and Σ w of the proximity cost so far.
    proximity_sum: f64,
    proximity_weight: f64,
}

/// Evaluates every path of `paths` into `out` (cleared first), in order:
/// `out[i]` is [`evaluate_path`] of `paths[i]`, bit for bit.
///
/// All paths are walked in lockstep over their coarse grids (every path's
/// grid starts at 0 with the same step, except grids widened to
/// `MAX_COARSE_SAMPLES`), so each target's box, motion bound and grown box
/// at a grid instant are computed once for all paths instead of once per
/// path; each path is sampled once per instant for both the drivable-space
/// and the collision check. The per-instant decisions are those of
/// [`DrivableSpace::check_path_between`] and [`check_path_until`].
///
/// # Errors
/// [`AesError::CapacityExceeded`] (`what = "path_evaluations"`) when
/// `paths` holds more than [`MAX_PATHS`]; `out` is then left empty.
pub fn evaluate_paths(
    vehicle: &Vehicle,
    tuning: &Tuning,
    paths: &[Path],
    targets: &TargetSet,
    drivable: &DrivableSpace,
    out: &mut Vec<PathEvaluation, MAX_PATHS>,
) -> Result<(), AesError> {
    out.clear();
    let capacity = AesError::CapacityExceeded {
        what: "path_evaluations",
        capacity: MAX_PATHS,
    };
    if paths.len() > MAX_PATHS {
        return Err(capacity);
    }
    let mut lanes: Vec<Lane<'_>, MAX_PATHS> = Vec::new();
    let mut longest = 0_usize;
    for path in paths {
        let grid = TimeGrid::new(0.0, check_end_time_s(path, tuning), tuning.coarse_dt_s);
        longest = longest.max(grid.len());
        lanes
            .push(Lane {
                path,
                grid,
                margins_m: (
                    tuning.safety_margin_m,
                    evasive_lateral_allowance_m(path, tuning),
                ),
                previous: None,
                drivable_exit_time_s: None,
                drivable_done: false,
                collided: false,
                collision_time_s: None,
                target_index: None,
                counts: StageCounts::default(),
                proximity_sum: 0.0,
                proximity_weight: 0.0,
            })
            .map_err(|_| capacity)?;
    }
    let radius = body_radius_m(vehicle);
    let d_ref = tuning.proximity_reference_distance_m;
    // The targets at the last shared instant (time, half window) and at an
    // instant of one path only (its t9, or a widened grid).
    let mut shared: Vec<TargetInstant, MAX_TARGETS> = Vec::new();
    let mut shared_key: Option<(f64, f64)> = None;
    let mut own: Vec<TargetInstant, MAX_TARGETS> = Vec::new();
    let uncertainty = HeadingUncertainty::new(tuning.target_heading_uncertainty_rad);
    let fill = |buffer: &mut Vec<TargetInstant, MAX_TARGETS>, t: f64, h: f64| {
        buffer.clear();
        for tracked in targets.iter() {
            // Capacity: a TargetSet holds at most MAX_TARGETS, so this never
            // stops early.
            if buffer
                .push(TargetInstant::new(tracked, t, h, &uncertainty))
                .is_err()
            {
                break;
            }
        }
    };
    // Bounded: a grid has at most MAX_COARSE_SAMPLES instants.
    for k in 0..longest.min(MAX_COARSE_SAMPLES) {
        for lane in lanes.iter_mut() {
            if k >= lane.grid.len() || (lane.drivable_exit_time_s.is_some() && lane.collided) {
                continue;
            }
            let t = lane.grid.time(k);
            let h = lane.grid.half_window_s();
            let sample = lane.path.sample_at(t);
            let bare = ego_body_at(&sample, vehicle, 0.0);
            if !lane.drivable_done && t > lane.path.duration_s() && drivable.reaches_far_end(&bare)
            {
                // The horizon beyond the perceived space (as
                // DrivableSpace::check_path_between).
                lane.drivable_done = true;
            }
            if lane.drivable_exit_time_s.is_none() && !lane.drivable_done {
                let inside = match &lane.previous {
                    None => lane.grid.len() != 1 || drivable.contains_obb(&bare),
                    Some((sample_prev, body_prev)) => drivable.interval_inside(
                        lane.path,
                        vehicle,
                        radius,
                        (sample_prev, body_prev),
                        (&sample, &bare),
                    ),
                };
                if !inside {
                    lane.drivable_exit_time_s =
                        Some(lane.previous.as_ref().map_or(t, |(p, _)| p.time_s));
                }
                lane.previous = Some((sample, bare));
            }
            if lane.collided {
                continue;
            }
            // The targets at t: shared between the paths at a regular
            // instant k·coarse_dt (the same bits on every such grid), own
            // at a path's t9 or on a widened grid.
            let key = (t, h);
            let instants = if shared_key == Some(key) {
                &shared
            } else if k.saturating_add(1) < lane.grid.len()
                && lane.grid.step_s() == tuning.coarse_dt_s
            {
                fill(&mut shared, t, h);
                shared_key = Some(key);
                &shared
            } else {
                fill(&mut own, t, h);
                &own
            };
            let (swept_bare, ego) =
                ego_boxes_from(lane.path, &sample, &bare, vehicle, lane.margins_m, h);
            let (hit, nearest) = check_sample(&swept_bare, &ego, instants, &mut lane.counts);
            let w = trapezoid_weight(&lane.grid, k);
            lane.proximity_sum += w * exp(-nearest / d_ref);
            lane.proximity_weight += w;
            if let Some(index) = hit {
                lane.collided = true;
                lane.collision_time_s = Some(t);
                lane.target_index = Some(index);
            }
        }
    }
    for lane in &lanes {
        let reason = if lane.drivable_exit_time_s.is_some() {
            RejectReason::Drivable
        } else if lane.collided {
            RejectReason::Collision
        } else {
            RejectReason::Ok
        };
        let severity = severity_cost(lane.path, tuning);
        let proximity = if lane.proximity_weight > 0.0 {
            tuning.cost_weight_proximity * lane.proximity_sum / lane.proximity_weight
        } else {
            0.0
        };
        out.push(PathEvaluation {
            feasible: reason == RejectReason::Ok,
            reason,
            collision_time_s: lane.collision_time_s,
            target_index: lane.target_index,
            cost: severity + proximity,
            severity_cost: severity,
            proximity_cost: proximity,
            stage_counts: lane.counts,
            drivable_exit_time_s: lane.drivable_exit_time_s,
        })
        .map_err(|_| capacity)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::path_check::breakpoint_speed_curvature_at;
    use crate::path::{Breakpoint, Side};

    /// A swerve at constant speed whose curvature profile scales with
    /// `peak`, braking from `v0` to `v1` over the first 0.5 s.
    fn swerve(v0: f64, v1: f64, peak: f64) -> Path {
        let times = [0.0, 0.5, 0.8, 1.0, 1.3, 1.3, 1.6, 1.8, 2.1, 3.1];
        let rho = [0.0, 0.0, 1.0, 1.0, 0.0, 0.0, -0.8, -0.8, 0.0, 0.0];
        let mut bps = [Breakpoint::default(); 10];
        for (k, bp) in bps.iter_mut().enumerate() {
            *bp = Breakpoint {
                time_s: times[k],
                curvature_per_m: peak * rho[k],
                speed_mps: if k == 0 { v0 } else { v1 },
            };
        }
        Path::from_breakpoints(Side::Left, bps, 0.0, 0.0).unwrap()
    }

    fn with_dt(dt: f64) -> Tuning {
        let mut t = Tuning::standard();
        t.coarse_dt_s = dt;
        t.fine_dt_s = dt.min(t.fine_dt_s);
        t.validate().unwrap();
        t
    }

    /// The paper's formula, for comparison: roots of sums.
    fn paper_severity(path: &Path, tuning: &Tuning) -> f64 {
        let grid = TimeGrid::new(0.0, path.duration_s(), tuning.coarse_dt_s);
        let (mut lat, mut lon, mut prev) = (0.0, 0.0, None::<(f64, f64)>);
        for t in grid.times() {
            let (v, rho) = breakpoint_speed_curvature_at(path, t);
            lat += (v * v * rho) * (v * v * rho);
            if let Some((tp, vp)) = prev {
                lon += ((v - vp) / (t - tp)).powi(2);
            }
            prev = Some((t, v));
        }
        tuning.cost_weight_lateral_accel * lat.sqrt()
            + tuning.cost_weight_longitudinal_accel * lon.sqrt()
    }

    /// The continuous definition, integrated at 0.1 ms.
    fn continuous_severity(path: &Path, tuning: &Tuning) -> f64 {
        let n = 31_000;
        let h = path.duration_s() / f64::from(n);
        let (mut lat, mut lon) = (0.0, 0.0);
        for i in 0..n {
            let t = (f64::from(i) + 0.5) * h;
            let (v, rho) = breakpoint_speed_curvature_at(path, t);
            let (v_a, _) = breakpoint_speed_curvature_at(path, t - 0.5 * h);
            let (v_b, _) = breakpoint_speed_curvature_at(path, t + 0.5 * h);
            lat += h * (v * v * rho).powi(2);
            lon += h * ((v_b - v_a) / h).powi(2);
        }
        tuning.cost_weight_lateral_accel * lat.sqrt()
            + tuning.cost_weight_longitudinal_accel * lon.sqrt()
    }

    #[test]
    fn severity_does_not_depend_on_the_sample_step() {
        let path = swerve(20.0, 18.0, 0.01);
        let exact = continuous_severity(&path, &Tuning::standard());
        for dt in [0.1, 0.07, 0.05] {
            let ours = severity_cost(&path, &with_dt(dt));
            assert!(
                (ours - exact).abs() < 0.02 * exact,
                "dt {dt}: {ours} vs {exact}"
            );
        }
        // The paper's root-of-sum grows like √N: ×√2 from 0.1 s to 0.05 s;
        // on a uniform grid ours is the paper's value times √Δt.
        let ratio = paper_severity(&path, &with_dt(0.05)) / paper_severity(&path, &with_dt(0.1));
        assert!((ratio - 2_f64.sqrt()).abs() < 0.05, "{ratio}");
        let scaled = paper_severity(&path, &with_dt(0.1)) * 0.1_f64.sqrt();
        let ours = severity_cost(&path, &with_dt(0.1));
        assert!((scaled - ours).abs() < 0.03 * ours, "{scaled} {ours}");
    }

    #[test]
    fn severity_rises_with_curvature_and_braking() {
        let t = Tuning::standard();
        let gentle = severity_cost(&swerve(20.0, 20.0, 0.005), &t);
        let sharp = severity_cost(&swerve(20.0, 20.0, 0.01), &t);
        assert!(sharp > 1.9 * gentle && gentle > 0.0, "{gentle} {sharp}");
        let braking = severity_cost(&swerve(20.0, 18.0, 0.005), &t);
        let lateral_braking = {
            let mut only = t.clone();
            only.cost_weight_longitudinal_accel = 0.0;
            severity_cost(&swerve(20.0, 18.0, 0.005), &only)
        };
        // −4 m/s² for 0.5 s: √(16·0.5 s / 1 s) times K_ax = 0.5.
        let expected = 0.5 * (16.0_f64 * 0.5).sqrt();
        assert!(
            (braking - lateral_braking - expected).abs() < 1e-9,
            "{braking}"
        );
    }

    /// `evaluate_paths` (lockstep, shared target instants) is `evaluate_path`
    /// per path, bit for bit: planned sets on straight and curved roads,
    /// blocked spaces, 0–16 targets (some with explicit trajectories, some
    /// on the paths), and a set with a widened (long) grid.
    #[test]
    fn evaluate_paths_is_evaluate_path_per_path() {
        extern crate std;
        use crate::planner::{plan_paths, PathSet, PlanInput};
        use crate::target::{Target, TargetKind, Trajectory, TrajectoryPoint};
        use rand::{RngExt, SeedableRng};
        let vehicle = Vehicle::passenger_car();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut set = PathSet::new();
        let mut out = Vec::new();
        let mut compared = 0;
        for case in 0..120 {
            let mut tuning = Tuning::standard();
            if case % 7 == 3 {
                tuning.coarse_dt_s = 0.03; // long paths widen the grid
            }
            let speed = rng.random_range(8.0..30.0);
            let (left, right) = (rng.random_range(2.0..7.0), -rng.random_range(1.5..6.0));
            let mut input = PlanInput::straight(speed, left, right);
            if case % 2 == 1 {
                input.road_curvature_per_m =
                    rng.random_range(-1.0..1.0) * (2.0 / (speed * speed)).min(0.01);
            }
            plan_paths(&vehicle, &tuning, &input, &mut set).unwrap();
            let mut drivable =
                DrivableSpace::new(left, right, 0.5, 120.0, input.road_curvature_per_m).unwrap();
            if case % 3 == 0 {
                let s0 = rng.random_range(10.0..60.0);
                drivable.block(s0, s0 + 10.0, left - 1.0, left).unwrap();
            }
            let mut targets = TargetSet::new();
            for i in 0..(case % 17) {
                let target = Target {
                    x_m: rng.random_range(5.0..70.0),
                    y_m: rng.random_range(right..left),
                    heading_rad: rng.random_range(-3.0..3.0),
                    speed_mps: rng.random_range(0.0..3.0),
                    length_m: rng.random_range(0.3..4.5),
                    width_m: rng.random_range(0.3..1.9),
                    yaw_rate_radps: rng.random_range(-0.3..0.3),
                    accel_mps2: rng.random_range(-1.0..0.5),
                    kind: TargetKind::Pedestrian,
                };
                if i % 4 == 1 {
                    let points: std::vec::Vec<TrajectoryPoint> = (0..20)
                        .map(|j| TrajectoryPoint {
                            time_s: 0.3 * f64::from(j),
                            x_m: target.x_m - 0.5 * f64::from(j),
                            y_m: target.y_m + 0.2 * f64::from(j),
                            heading_rad: 0.1 * f64::from(j),
                        })
                        .collect();
                    targets
                        .push_with_trajectory(target, Trajectory::new(&points).unwrap())
                        .unwrap();
                } else {
                    targets.push(target).unwrap();
                }
            }
            evaluate_paths(
                &vehicle,
                &tuning,
                set.paths(),
                &targets,
                &drivable,
                &mut out,
            )
            .unwrap();
            assert_eq!(out.len(), set.len());
            for (path, e) in set.paths().iter().zip(&out) {
                assert_eq!(
                    *e,
                    evaluate_path(&vehicle, &tuning, path, &targets, &drivable),
                    "case {case}"
                );
                compared += 1;
            }
        }
        assert!(compared > 1500, "{compared}");
    }

    #[test]
    fn the_cursor_interpolates_like_breakpoint_speed_curvature_at() {
        let path = swerve(20.0, 18.0, 0.01);
        let mut cursor = SpeedCurvatureCursor::new(&path);
        for i in 0..400 {
            let t = -0.5 + 0.0137 * f64::from(i);
            let (a, b) = (cursor.at(t), breakpoint_speed_curvature_at(&path, t));
            assert_eq!(
                (a.0.to_bits(), a.1.to_bits()),
                (b.0.to_bits(), b.1.to_bits()),
                "{t}"
            );
        }
        for bp in path.breakpoints() {
            let mut c = SpeedCurvatureCursor::new(&path);
            assert_eq!(
                c.at(bp.time_s),
                breakpoint_speed_curvature_at(&path, bp.time_s)
            );
        }
    }

    #[test]
    fn proximity_cost_falls_with_distance() {
        let tuning = Tuning::standard();
        let grid = TimeGrid::new(0.0, 1.0, 0.1);
        let cost = |d: f64| proximity_cost(&tuning, &grid, &[d; 11]);
        assert!((cost(0.0) - tuning.cost_weight_proximity).abs() < 1e-12);
        assert!((cost(1.0) - tuning.cost_weight_proximity * (-1.0_f64).exp()).abs() < 1e-12);
        let mut previous = f64::INFINITY;
        for d in [0.0, 0.1, 0.5, 1.0, 2.0, 5.0, 20.0] {
            let c = cost(d);
            assert!(c < previous, "{d}: {c}");
            previous = c;
        }
        assert_eq!(cost(f64::INFINITY), 0.0);
        // A close pass during part of the path costs more than a far one.
        let mut near = [10.0; 11];
        near[5] = 0.2;
        assert!(proximity_cost(&tuning, &grid, &near) > cost(10.0));
    }
}

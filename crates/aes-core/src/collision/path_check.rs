//! One path against all targets over time: the paper's four-step collision
//! check (§IV-C).
//!
//! 1. **Sampling.** The path and the targets' predictions are sampled on the
//!    coarse grid [`TimeGrid`] from `start_time_s` to t9 ([`check_path`]),
//!    or to t9 plus the post-manoeuvre horizon along the path's end lane
//!    ([`check_path_until`] with [`check_end_time_s`]), with step
//!    `tuning.coarse_dt_s` (widened only if [`crate::limits::MAX_COARSE_SAMPLES`]
//!    would be exceeded).
//! 2. to 4. Each (sample, target) pair is decided by
//!    [`super::four_stage::check_pair`] (circumscribed circles, inscribed
//!    circles, SAT).
//!
//! # Conservative between samples
//! A sample at t_k stands for the window [t_k − h, t_k + h], h = Δt/2. Both
//! boxes are grown by [`swept_growth`] with motion bounds valid over that
//! window, so each grown box contains its body at every instant of the
//! window, and disjoint grown boxes prove that the bodies do not touch at
//! any instant of the window. The windows of consecutive samples overlap or
//! touch, so the union covers [start, t9]: a collision at any instant
//! between samples is never missed (`thin_fast_crossing_is_caught_between_samples`
//! in `tests/collision_exactness.rs`). The pair test itself is exact; the
//! time-sampled check is conservative by at most the growth (at 20 m/s and
//! Δt = 0.1 s the ego grows by ≈ 1 m along its heading and by a few cm
//! sideways).
//!
//! Ego motion bounds ([`super::swept_ego`], re-exported here) are exact for
//! the path model of [`crate::path`] (speed and curvature piecewise linear
//! in time between breakpoints): the largest speed and |curvature| over a
//! window are attained at its ends or at a breakpoint inside it, and
//! |ψ̇| = v·|ρ| ≤ v̄·ρ̄.
//!
//! # Bodies
//! - Ego: the rectangle from `vehicle.cog_to_rear_bumper_m()` to
//!   `vehicle.cog_to_front_bumper_m()` along the path heading, width
//!   `vehicle.width_m`, inflated by `tuning.safety_margin_m`; it rotates
//!   about the CoG (the path's reference point).
//! - Target: its box, rotating about its centre.
//!
//! # Time of targets
//! Targets are predicted from the instant `start_time_s` of the path clock:
//! path time t is prediction time τ = t − start_time_s. For a new plan
//! start_time_s = 0; for monitoring an active path, it is the current time
//! along that path and the targets are the current measurements, expressed
//! in the path's frame.
//!
//! # Prediction uncertainty of moving targets
//! A target's heading is known only to within ε =
//! `tuning.target_heading_uncertainty_rad` (the tracker's velocity noise,
//! a driver's small corrections): predicted over τ at speed v, its true
//! position can lie up to v·τ·tan ε to either side of the prediction. The
//! checks that decide whether an **evasive path** may be driven (the
//! rejection of a new plan, [`check_path_until`] and the batched
//! [`crate::ranking`], and the monitoring, [`check_path_monitored`]) widen
//! each target's box by that much per side at every sample (τ plus the
//! sample's half window), so that a path passing an oncoming car within
//! its prediction error is not accepted. The no-intervention and braked
//! paths of the trigger and of the braking assessment ([`check_path`]) use
//! the nominal prediction: widening there would only move the warning and
//! the braking earlier (false interventions), not make an evasion safer.
//! The widening grows with τ, so the monitoring (τ from now) never needs
//! more room than the check that accepted the path (τ from the trigger).
//!
//! # Proximity
//! At every collision-free sample the exact distance between the bare body
//! (no margin, no growth) and the nearest target box at that instant is
//! recorded, for the proximity cost of [`crate::ranking`].

use heapless::Vec;

use super::distance_obb_obb::distance_obb_obb;
use super::four_stage::{check_prepared, PreparedObb, StageDecision};
use super::swept_body::{grown, swept_growth};
use super::time_grid::TimeGrid;
use crate::geometry::Obb;
use crate::limits::MAX_COARSE_SAMPLES;
use crate::math::{abs, clamp, sqrt};
use crate::path::{Path, PathSample};
use crate::target::TargetSet;
use crate::tuning::Tuning;
use crate::vehicle::Vehicle;

pub use super::swept_ego::{
    body_acceleration_bound, breakpoint_speed_curvature_at, ego_body_at, path_motion_bound,
    path_rate_bound, swept_ego_box, swept_ego_box_at,
};

/// How many (sample, target) pairs each stage decided.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct StageCounts {
    /// Step 2: circumscribed circles disjoint.
    pub circumscribed_free: u32,
    /// Step 3: inscribed circles overlap.
    pub inscribed_hit: u32,
    /// Step 4: SAT found a separating axis.
    pub sat_free: u32,
    /// Step 4: SAT found an overlap.
    pub sat_hit: u32,
}

impl StageCounts {
    /// Counts one decision.
    pub fn record(&mut self, decision: StageDecision) {
        let slot = match decision {
            StageDecision::CircumscribedFree => &mut self.circumscribed_free,
            StageDecision::InscribedHit => &mut self.inscribed_hit,
            StageDecision::SatFree => &mut self.sat_free,
            StageDecision::SatHit => &mut self.sat_hit,
        };
        *slot = slot.saturating_add(1);
    }

    /// All decisions.
    #[must_use]
    pub fn total(&self) -> u32 {
        self.circumscribed_free
            .saturating_add(self.inscribed_hit)
            .saturating_add(self.sat_free)
            .saturating_add(self.sat_hit)
    }
}

/// Result of checking one path against the targets.
#[derive(Clone, Debug, PartialEq)]
pub struct PathCollision {
    /// Grid time t_k (path clock) of the first sample at which a collision
    /// cannot be excluded, s; `None` when the path is collision-free.
    pub first_collision_time_s: Option<f64>,
    /// Start of that sample's window, max(start, t_k − Δt/2), s: the earliest
    /// instant at which the contact may begin.
    pub first_collision_earliest_s: Option<f64>,
    /// Index (in the [`TargetSet`]) of the lowest-index target hit at that
    /// sample.
    pub target_index: Option<usize>,
    /// Decisions per stage (the check stops at the first colliding pair).
    pub counts: StageCounts,
    /// Smallest bare-body distance to any target over the checked samples,
    /// m (0 on a collision, +∞ without targets).
    pub min_distance_m: f64,
    /// Per checked sample, the bare-body distance to the nearest target, m
    /// (+∞ without targets; 0 at the colliding sample).
    pub min_distance_per_sample_m: Vec<f64, MAX_COARSE_SAMPLES>,
    /// The time grid used.
    pub grid: TimeGrid,
}

impl PathCollision {
    /// Nothing checked yet on `grid`: no collision, no decision, +∞ apart.
    #[inline]
    fn clear_on(grid: TimeGrid) -> Self {
        Self {
            first_collision_time_s: None,
            first_collision_earliest_s: None,
            target_index: None,
            counts: StageCounts::default(),
            min_distance_m: f64::INFINITY,
            min_distance_per_sample_m: Vec::new(),
            grid,
        }
    }

    /// Whether a collision was found.
    #[must_use]
    pub fn collides(&self) -> bool {
        self.first_collision_time_s.is_some()
    }
}

/// A target at one grid instant, prepared for every ego box of that
/// instant: its box, its box grown by the motion over the sample's window
/// (with the circumscribed circle) and the radius of its bare box's
/// circumscribed circle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TargetInstant {
    pose: Obb,
    grown: PreparedObb,
    radius_m: f64,
}

impl TargetInstant {
    /// `tracked` at prediction time `tau_s`, grown over ±`half_window_s`,
    /// and widened by its prediction uncertainty for a heading known to
    /// within `uncertainty` ([`HeadingUncertainty::widening_m`]; none for
    /// the nominal prediction).
    pub(crate) fn new(
        tracked: &crate::target::TrackedTarget,
        tau_s: f64,
        half_window_s: f64,
        uncertainty: &HeadingUncertainty,
    ) -> Self {
        let pose = tracked.pose_at(tau_s);
        let bound = tracked.motion_bound(tau_s - half_window_s, tau_s + half_window_s);
        let mut growth = swept_growth(&bound, pose.half_length_m, pose.half_width_m, half_window_s);
        growth.lateral_m += uncertainty.widening_m(bound.speed_mps, tau_s + half_window_s);
        Self {
            pose,
            grown: PreparedObb::new(grown(&pose, &growth)),
            radius_m: PreparedObb::new(pose).circumscribed().radius_m,
        }
    }
}

/// Lateral widening per side of a target box for a heading known to within
/// ε = `heading_uncertainty_rad`, predicted `tau_s` ahead at up to
/// `speed_mps`: w = v·τ·tan ε, m (0 for τ ≤ 0, ε ≤ 0 or non-finite
/// inputs). See the module docs.
#[must_use]
pub fn heading_uncertainty_widening_m(
    speed_mps: f64,
    tau_s: f64,
    heading_uncertainty_rad: f64,
) -> f64 {
    HeadingUncertainty::new(heading_uncertainty_rad).widening_m(speed_mps, tau_s)
}

/// A heading uncertainty ε with its sine and cosine, computed once per
/// check (not once per target and sample).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct HeadingUncertainty {
    rad: f64,
    sin: f64,
    cos: f64,
}

impl HeadingUncertainty {
    /// ε = `rad`; ε ≤ 0 (or NaN) widens nothing, without a sine.
    pub(crate) fn new(rad: f64) -> Self {
        let (sin, cos) = if rad > 0.0 {
            crate::math::sin_cos(rad)
        } else {
            (0.0, 1.0)
        };
        Self { rad, sin, cos }
    }

    /// [`heading_uncertainty_widening_m`] for this ε, m.
    pub(crate) fn widening_m(&self, speed_mps: f64, tau_s: f64) -> f64 {
        if !(self.rad > 0.0) {
            return 0.0;
        }
        let w = abs(speed_mps) * tau_s * self.sin / self.cos;
        if w.is_finite() && w > 0.0 {
            w
        } else {
            0.0
        }
    }
}

/// Tolerance of the proximity prefilter, m: a target is skipped only when
/// its circumscribed-circle lower bound exceeds the nearest distance found
/// by more than this, so rounding can never skip the nearest target.
const PROXIMITY_PREFILTER_SLACK_M: f64 = 1e-9;

/// One sample of the path check: the swept `ego` box against every target
/// in order until the first possible collision (its index is returned, the
/// decisions are counted), and the exact bare-body distance to the nearest
/// target (0 on a collision, +∞ without targets).
///
/// The nearest distance is found in order of the circumscribed-circle lower
/// bound (centre distance − both radii ≤ the box distance): a target whose
/// bound exceeds the nearest distance so far (by more than
/// [`PROXIMITY_PREFILTER_SLACK_M`]) cannot be nearer and is skipped. The
/// minimum is the same value as over every target's exact distance.
pub(crate) fn check_sample(
    bare: &PreparedObb,
    ego: &PreparedObb,
    targets: &[TargetInstant],
    counts: &mut StageCounts,
) -> (Option<usize>, f64) {
    for (index, target) in targets.iter().enumerate() {
        let decision = check_prepared(ego, &target.grown);
        counts.record(decision);
        if decision.is_collision() {
            return (Some(index), 0.0);
        }
    }
    let centre_x = bare.obb().center_x_m;
    let centre_y = bare.obb().center_y_m;
    let radius = bare.circumscribed().radius_m;
    let mut bounds = [f64::INFINITY; crate::limits::MAX_TARGETS];
    for (bound, target) in bounds.iter_mut().zip(targets) {
        let dx = target.pose.center_x_m - centre_x;
        let dy = target.pose.center_y_m - centre_y;
        *bound = sqrt(dx * dx + dy * dy) - radius - target.radius_m;
    }
    let mut nearest = f64::INFINITY;
    // Bounded: each pass takes one target out (at most MAX_TARGETS).
    for _ in 0..bounds.len() {
        let mut best: Option<(usize, f64)> = None;
        for (index, &bound) in bounds.iter().enumerate() {
            if bound.is_finite() && best.is_none_or(|(_, b)| bound < b) {
                best = Some((index, bound));
            }
        }
        let Some((index, bound)) = best else {
            break;
        };
        if bound - PROXIMITY_PREFILTER_SLACK_M >= nearest {
            break;
        }
        if let (Some(slot), Some(target)) = (bounds.get_mut(index), targets.get(index)) {
            *slot = f64::INFINITY;
            let d = distance_obb_obb(bare.obb(), &target.pose);
            if d < nearest {
                nearest = d;
            }
        }
    }
    (None, nearest)
}

/// The bare (prepared) and the swept, inflated ego boxes at `sample` of
/// `path` (the swept one grown over ±`half_window_s`, inflated by the
/// margin on every side and by the lateral allowance on top across the
/// body, [`evasive_lateral_allowance_m`]), from the bare box
/// `bare` = [`ego_body_at`]`(sample, vehicle, 0)`: the same bits as
/// [`ego_body_at`] with the margin and [`swept_ego_box_at`] (the inflated
/// box's centre does not depend on the margin).
pub(crate) fn ego_boxes_from(
    path: &Path,
    sample: &PathSample,
    bare: &Obb,
    vehicle: &Vehicle,
    (margin_m, lateral_allowance_m): (f64, f64),
    half_window_s: f64,
) -> (PreparedObb, PreparedObb) {
    let mut body = bare.inflated(margin_m);
    body.half_width_m += lateral_allowance_m;
    let front = vehicle.cog_to_front_bumper_m() + margin_m;
    let rear = margin_m - vehicle.cog_to_rear_bumper_m();
    let arm_long = if front > rear { front } else { rear };
    let arm_lat = 0.5 * vehicle.width_m + margin_m + lateral_allowance_m;
    let t = sample.time_s;
    let bound = path_motion_bound(path, t - half_window_s, t + half_window_s);
    let swept = grown(
        &body,
        &swept_growth(&bound, arm_long, arm_lat, half_window_s),
    );
    (PreparedObb::new(*bare), PreparedObb::new(swept))
}

/// Checks `path` against every target from path time `start_time_s`
/// (clamped to [0, t9]; NaN → 0) to t9 (module docs for the method and its
/// guarantees). [`check_path_until`] with `end_time_s` = t9.
#[must_use]
pub fn check_path(
    path: &Path,
    vehicle: &Vehicle,
    tuning: &Tuning,
    targets: &TargetSet,
    start_time_s: f64,
) -> PathCollision {
    check_path_span(
        path,
        vehicle,
        tuning,
        targets,
        (start_time_s, path.duration_s()),
        0.0,
        (tuning.safety_margin_m, 0.0),
    )
}

/// End of the checks of an evasive path, s (path clock): t9 plus the
/// post-manoeuvre horizon `tuning.post_manoeuvre_horizon_s`, over which
/// the path continues along its end lane at its end speed
/// ([`Path::sample_at`] after t9). Every check that decides whether a path
/// may be driven (the rejection of a new plan and the monitoring of the
/// active path) ends here; the no-intervention path of the TTC ends at its
/// own t9.
#[must_use]
pub fn check_end_time_s(path: &Path, tuning: &Tuning) -> f64 {
    path.duration_s() + tuning.post_manoeuvre_horizon_s
}

/// [`check_path`] from `start_time_s` to `end_time_s` (a non-finite or
/// negative end is 0; the start is clamped to [0, end]); after t9 the path
/// is its extrapolation along the end lane ([`Path::sample_at`]).
///
/// This is the check of an evasive path: the targets' boxes are widened by
/// their prediction uncertainty (`tuning.target_heading_uncertainty_rad`,
/// module docs) and the ego's width by [`evasive_lateral_allowance_m`] on
/// top of the safety margin (its lateral inflation is the larger of the
/// margin and the path's tracking-error bound).
#[must_use]
pub fn check_path_until(
    path: &Path,
    vehicle: &Vehicle,
    tuning: &Tuning,
    targets: &TargetSet,
    start_time_s: f64,
    end_time_s: f64,
) -> PathCollision {
    check_path_span(
        path,
        vehicle,
        tuning,
        targets,
        (start_time_s, end_time_s),
        tuning.target_heading_uncertainty_rad,
        (
            tuning.safety_margin_m,
            evasive_lateral_allowance_m(path, tuning),
        ),
    )
}

/// Speed v_ref at which `tuning.tracking_lag_s` is the lag T, m/s.
pub const TRACKING_LAG_REFERENCE_SPEED_MPS: f64 = 20.0;

/// Tracking-error bound of an evasive path, m (docs/paper-notes.md,
/// "Tracking-error bound"):
///
/// ```text
/// e = T² · (v_max / v_ref) · a_y,peak,   a_y,peak = max_k |κ_k − κ_road| · v_max²
/// ```
/// with T = `tuning.tracking_lag_s`, v_ref =
/// [`TRACKING_LAG_REFERENCE_SPEED_MPS`] and v_max = max_k v_k over the
/// path's breakpoints (the evasive curvature, without the road's; the
/// product of the two maxima bounds κ·v² on every segment, both being
/// linear between breakpoints).
///
/// The car follows the path's lateral acceleration with an effective lag
/// (steering servo, yaw and side-slip build-up); behind a ramped lateral
/// acceleration of height a, a lag T_eff leaves a lateral error the tracking
/// feedback holds near a·T_eff². The side-slip time constant m·v/(C_f + C_r)
/// grows with the speed, and so does the identified T_eff² (∝ v). 0 for a
/// non-finite path (never NaN).
#[must_use]
pub fn tracking_error_bound_m(path: &Path, tuning: &Tuning) -> f64 {
    let road = path.road_curvature_per_m();
    let mut curvature = 0.0_f64;
    let mut speed = 0.0_f64;
    for b in path.breakpoints() {
        curvature = curvature.max(crate::math::abs(b.curvature_per_m - road));
        speed = speed.max(crate::math::abs(b.speed_mps));
    }
    let lag = tuning.tracking_lag_s;
    let bound = lag * lag * (speed / TRACKING_LAG_REFERENCE_SPEED_MPS) * curvature * speed * speed;
    if bound.is_finite() && bound > 0.0 {
        bound
    } else {
        0.0
    }
}

/// The lateral allowance of an evasive path's collision checks (its
/// rejection, ranking and the trigger's choice), m: what the tracking-error
/// bound ([`tracking_error_bound_m`]) exceeds `tuning.safety_margin_m` by
/// (≥ 0), added to the ego's half width only: the tracking error is a
/// lateral error (y_e; the speed is controlled along the path), so the
/// box's lateral inflation is max(margin, bound) and its longitudinal one
/// the margin. The no-intervention path of the TTC and the braked path get
/// none (the car drives them without a lateral manoeuvre).
#[must_use]
pub fn evasive_lateral_allowance_m(path: &Path, tuning: &Tuning) -> f64 {
    let extra = tracking_error_bound_m(path, tuning) - tuning.safety_margin_m;
    if extra > 0.0 {
        extra
    } else {
        0.0
    }
}

/// The sample loop of [`check_path_span`] (from its start) and of
/// [`check_path_monitored`] (from now): the coarse samples of `path` at the
/// grid times `times`, each with its window ±`h`, against `targets`
/// predicted at τ = t − `from_s` and widened for a heading uncertainty
/// `uncertainty_rad`, the ego inflated by `margins_m`
/// ([`ego_boxes_from`]); the decisions, the nearest distance per sample and,
/// at the first sample that may collide (where it stops), the collision go
/// into the [`PathCollision`] `result`. A macro rather than a function so
/// that each check keeps the loop in its own body, compiled as before (the
/// shared function moved the instruction counts of `benches/instructions.rs`
/// by about 0.1 %).
macro_rules! check_samples {
    (
        ($path:expr, $vehicle:expr, $targets:expr),
        $times:expr,
        $from_s:expr,
        ($h:expr, $margins_m:expr, $uncertainty_rad:expr),
        $result:ident
    ) => {{
        let h: f64 = $h;
        let from_s: f64 = $from_s;
        let uncertainty = HeadingUncertainty::new($uncertainty_rad);
        let mut instants: Vec<TargetInstant, { crate::limits::MAX_TARGETS }> = Vec::new();
        for t in $times {
            let sample = $path.sample_at(t);
            let bare = ego_body_at(&sample, $vehicle, 0.0);
            let (bare, ego) = ego_boxes_from($path, &sample, &bare, $vehicle, $margins_m, h);
            let tau = t - from_s;
            instants.clear();
            for tracked in $targets.iter() {
                // Capacity: a TargetSet holds at most MAX_TARGETS, so this
                // never stops early.
                if instants
                    .push(TargetInstant::new(tracked, tau, h, &uncertainty))
                    .is_err()
                {
                    break;
                }
            }
            let (hit, nearest) = check_sample(&bare, &ego, &instants, &mut $result.counts);
            // Capacity: the grid has at most MAX_COARSE_SAMPLES samples, so
            // the record is complete (were it full, the sample would still
            // be checked, only its distance not recorded).
            $result.min_distance_per_sample_m.push(nearest).ok();
            if nearest < $result.min_distance_m {
                $result.min_distance_m = nearest;
            }
            if let Some(index) = hit {
                $result.first_collision_time_s = Some(t);
                $result.first_collision_earliest_s =
                    Some(if t - h > from_s { t - h } else { from_s });
                $result.target_index = Some(index);
                break;
            }
        }
    }};
}

/// [`check_path_until`] over (start, end) with the targets widened for a
/// heading uncertainty `heading_uncertainty_rad` (0: nominal prediction).
fn check_path_span(
    path: &Path,
    vehicle: &Vehicle,
    tuning: &Tuning,
    targets: &TargetSet,
    (start_time_s, end_time_s): (f64, f64),
    heading_uncertainty_rad: f64,
    margins_m: (f64, f64),
) -> PathCollision {
    let end = if end_time_s.is_finite() && end_time_s > 0.0 {
        end_time_s
    } else {
        0.0
    };
    let start = clamp(start_time_s, 0.0, end);
    let grid = TimeGrid::new(start, end, tuning.coarse_dt_s);
    let h = grid.half_window_s();
    let mut result = PathCollision::clear_on(grid);
    check_samples!(
        (path, vehicle, targets),
        grid.times(),
        start,
        (h, margins_m, heading_uncertainty_rad),
        result
    );
    result
}

/// The monitoring check of an active path at path time `now_s` (clamped to
/// [0, end], end = [`check_end_time_s`]: t9 plus the post-manoeuvre horizon;
/// NaN → 0) against the current `targets` (in the path's frame, predicted
/// from now), on **the grid of the check that accepted the path** (the
/// trigger's [`TimeGrid`] from 0 to that end, step `tuning.coarse_dt_s`), with the
/// ego inflated by `margin_m` instead of `tuning.safety_margin_m`:
///
/// 1. the instant `now_s` itself, exactly: the bare body inflated by
///    `margin_m` against each target's box now (no growth);
/// 2. every sample t_k ≥ `now_s` of the trigger's grid, with its window
///    ±h of that grid, targets predicted at τ = t_k − `now_s`.
///
/// **Agreement with the trigger.** For a world that has not changed since
/// the path was accepted (every target now where its prediction at the
/// trigger put it, moving as predicted) and `margin_m ≤
/// tuning.safety_margin_m`, this check finds no collision: each sample of 2
/// is a sample of the accepted check with the same ego boxes (same path,
/// same time bits), targets at the same predicted poses and the same growth,
/// and a smaller ego; the instant of 1 lies in the window of an accepted
/// sample, whose grown boxes contain both bare bodies at every instant of
/// it. The part of [now, t_k) before the first sample of 2 is covered by 1
/// and by the window of the sample before, checked in the cycles before now
/// (at most one coarse step old). Tested by
/// `tests/trigger_monitor_agreement.rs`.
#[must_use]
pub fn check_path_monitored(
    path: &Path,
    vehicle: &Vehicle,
    tuning: &Tuning,
    targets: &TargetSet,
    now_s: f64,
    margin_m: f64,
) -> PathCollision {
    let end = check_end_time_s(path, tuning);
    let now = clamp(now_s, 0.0, end);
    let grid = TimeGrid::new(0.0, end, tuning.coarse_dt_s);
    let h = grid.half_window_s();
    let margin = if margin_m.is_finite() && margin_m > 0.0 {
        margin_m
    } else {
        0.0
    };
    let mut result = PathCollision::clear_on(grid);
    // 1. Now, exactly.
    let sample_now = path.sample_at(now);
    let body_now = PreparedObb::new(ego_body_at(&sample_now, vehicle, margin));
    for (index, tracked) in targets.iter().enumerate() {
        let decision = check_prepared(&body_now, &PreparedObb::new(tracked.pose_at(0.0)));
        result.counts.record(decision);
        if decision.is_collision() {
            result.first_collision_time_s = Some(now);
            result.first_collision_earliest_s = Some(now);
            result.target_index = Some(index);
            result.min_distance_m = 0.0;
            return result;
        }
    }
    // 2. The accepted grid's samples from now on.
    check_samples!(
        (path, vehicle, targets),
        grid.times().filter(|t| *t >= now),
        now,
        (h, (margin, 0.0), tuning.target_heading_uncertainty_rad),
        result
    );
    result
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::planner::{plan_paths, PathSet, PlanInput};
    use crate::target::{Target, TargetKind};
    use rand::{RngExt, SeedableRng};

    /// The nearest distance per sample is the minimum of every target's
    /// exact distance (the ordered prefilter skips none that matters), and
    /// the decisions are the in-order four-stage ones, stopping at the
    /// first collision.
    #[test]
    fn check_path_equals_the_unpruned_definition() {
        let vehicle = Vehicle::passenger_car();
        let tuning = Tuning::standard();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(21);
        let mut set = PathSet::new();
        let mut samples = 0;
        for case in 0..60 {
            plan_paths(
                &vehicle,
                &tuning,
                &PlanInput::straight(rng.random_range(8.0..30.0), 5.0, -3.0),
                &mut set,
            )
            .unwrap();
            let mut targets = TargetSet::new();
            for _ in 0..(case % 17) {
                targets
                    .push(Target {
                        x_m: rng.random_range(0.0..60.0),
                        y_m: rng.random_range(-4.0..6.0),
                        heading_rad: rng.random_range(-3.0..3.0),
                        speed_mps: rng.random_range(0.0..3.0),
                        length_m: rng.random_range(0.3..4.5),
                        width_m: rng.random_range(0.3..1.9),
                        yaw_rate_radps: 0.0,
                        accel_mps2: 0.0,
                        kind: TargetKind::Pedestrian,
                    })
                    .unwrap();
            }
            for path in set.paths() {
                let got = check_path(path, &vehicle, &tuning, &targets, 0.0);
                let h = got.grid.half_window_s();
                let mut counts = StageCounts::default();
                for (k, t) in got.grid.times().enumerate() {
                    let sample = path.sample_at(t);
                    let bare = ego_body_at(&sample, &vehicle, 0.0);
                    let ego = PreparedObb::new(swept_ego_box_at(
                        path,
                        &sample,
                        &vehicle,
                        tuning.safety_margin_m,
                        h,
                    ));
                    let mut hit = None;
                    let mut nearest = f64::INFINITY;
                    for (i, tracked) in targets.iter().enumerate() {
                        let pose = tracked.pose_at(t);
                        let bound = tracked.motion_bound(t - h, t + h);
                        let g = swept_growth(&bound, pose.half_length_m, pose.half_width_m, h);
                        let decision = check_prepared(&ego, &PreparedObb::new(grown(&pose, &g)));
                        counts.record(decision);
                        if decision.is_collision() {
                            hit = Some(i);
                            break;
                        }
                        nearest = nearest.min(distance_obb_obb(&bare, &pose));
                    }
                    if hit.is_some() {
                        nearest = 0.0;
                    }
                    assert_eq!(
                        got.min_distance_per_sample_m[k].to_bits(),
                        nearest.to_bits(),
                        "case {case} k {k}"
                    );
                    samples += 1;
                    if hit.is_some() {
                        assert_eq!(got.first_collision_time_s, Some(t));
                        assert_eq!(got.target_index, hit);
                        assert_eq!(got.min_distance_per_sample_m.len(), k + 1);
                        break;
                    }
                }
                assert_eq!(got.counts, counts);
            }
        }
        assert!(samples > 10_000, "{samples}");
    }
}

//! Evasive trigger: time to collision (TTC) against time to evade (TTE)
//! (paper §IV-E, eqs. Warningtrigger and TimeToEvade).
//!
//! # Rules, as implemented
//! With `m = tuning.trigger_margin_s` (the paper's t_margin) and
//! `w = tuning.warning_time_s` (t_warning), both ≥ 0 (validated):
//!
//! | condition                              | decision                       |
//! |----------------------------------------|--------------------------------|
//! | TTC or TTE is NaN                      | [`TriggerDecision::None`]       |
//! | TTC = +∞ (no collision predicted)      | [`TriggerDecision::None`]       |
//! | TTC < TTE                              | [`TriggerDecision::TooLate`]    |
//! | TTE ≤ TTC ≤ TTE + m   (eq. TimeToEvade) | [`TriggerDecision::Regulation`] |
//! | TTE + m < TTC ≤ TTE + m + w (eq. Warningtrigger) | [`TriggerDecision::Warning`] |
//! | TTC > TTE + m + w                      | [`TriggerDecision::None`]       |
//!
//! Every boundary is inclusive as the paper writes it: TTC = TTE and
//! TTC = TTE + m are regulation, TTC = TTE + m + w is a warning.
//!
//! # Consistency of the two inequalities
//! Because m ≥ 0 and w ≥ 0, the regulation window [TTE, TTE + m] lies inside
//! the warning set TTC ≤ TTE + m + w, and so does the too-late set TTC < TTE.
//! The paper's warning inequality therefore also holds during regulation and
//! after it is too late; the decision reports the most urgent of the sets that
//! contain TTC (too late, then regulation, then warning), so the four cases
//! above partition the real line without gaps or overlaps. With m = 0 the
//! regulation window shrinks to the single instant TTC = TTE; see below for
//! why the state machine does not rely on hitting it.
//!
//! # Discrete time: the window can be jumped
//! The trigger is evaluated once per planning cycle Δt. While the ego closes
//! in at constant speed, TTC falls by Δt per cycle, so if Δt > m the
//! regulation window can lie between two evaluations and the decision goes
//! straight from [`TriggerDecision::Warning`] to [`TriggerDecision::TooLate`].
//! A target that appears suddenly (the paper's VRU stepping out from behind
//! a parked car) does the same. The state machine therefore treats
//! `TooLate` as "regulate now if the selected path is verified collision
//! free" (`crate::state_machine`); see `docs/paper-notes.md`.
//!
//! # Which path's TTE
//! The TTE passed in is that of the *selected* path (lowest cost among the
//! drivable, collision-free ones, [`crate::selection`]), computed with
//! [`time_to_evade_s`]. That is the path that will be driven when the trigger
//! fires, so the trigger fires when *that* manoeuvre is about to stop being
//! possible. When no feasible path exists, pass `tte_s = f64::INFINITY`: every
//! finite TTC is then [`TriggerDecision::TooLate`] (nothing can evade).
//!
//! # Time to collision
//! The paper argues that the trigger must consider the whole scenario rather
//! than the TTC to one target, then uses "the TTC" without defining it.
//! [`time_to_collision_s`] makes it scenario-wide: the time until the ego,
//! continuing without intervention (constant curvature ψ̇/v, current speed
//! and acceleration), first touches *any* target, decided by the same
//! collision check (bodies, safety margin, predictions) as the evasive paths
//! ([`crate::collision`]). It is +∞ when no contact is predicted within
//! [`ttc_horizon_s`], so it becomes +∞ once the ego has passed the object, as
//! in the paper's simulation (§V: "the TTC tends towards infinity, since the
//! object is no longer on the longitudinal path").

use crate::collision::four_stage::check_pair;
use crate::collision::path_check::{check_path, swept_ego_box};
use crate::collision::swept_body::{grown, swept_growth};
use crate::error::{check_finite, check_positive, AesError};
use crate::limits::{BREAKPOINTS, MAX_COARSE_SAMPLES, MAX_FINE_SAMPLES};
use crate::math::{steps_in, to_f64};
use crate::path::{Breakpoint, Path, Side};
use crate::target::TargetSet;
use crate::tuning::Tuning;
use crate::vehicle::Vehicle;

/// Outcome of the evasive trigger for one cycle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum TriggerDecision {
    /// No threat within the warning window (or the inputs were NaN).
    #[default]
    None,
    /// Eq. Warningtrigger holds but regulation does not:
    /// TTE + t_margin < TTC ≤ TTE + t_margin + t_warning.
    Warning,
    /// Eq. TimeToEvade holds: TTE ≤ TTC ≤ TTE + t_margin.
    Regulation,
    /// TTC < TTE: by the TTE rule the evasive manoeuvre of the selected path
    /// starts too late. The state machine still regulates when that path is
    /// verified collision free; otherwise steering stays off (AEB's domain).
    TooLate,
}

impl TriggerDecision {
    /// `true` when the paper's warning inequality TTC ≤ TTE + t_margin +
    /// t_warning holds (Warning, Regulation and TooLate).
    #[must_use]
    pub const fn warning_inequality_holds(self) -> bool {
        !matches!(self, Self::None)
    }
}

/// The trigger decision for one cycle (paper eqs. Warningtrigger and
/// TimeToEvade).
///
/// - TTC ≤ TTE + t_margin + t_warning → warning,
/// - TTE ≤ TTC ≤ TTE + t_margin → regulation,
/// - TTC < TTE → too late,
///
/// with `t_margin = tuning.trigger_margin_s`, `t_warning =
/// tuning.warning_time_s`, all in seconds. Boundaries inclusive as written;
/// TTC = +∞ (no predicted collision) and NaN in either input give
/// [`TriggerDecision::None`] (a NaN carries no evidence of a threat; the
/// producers of TTC and TTE in this module never return NaN). A TTE of +∞
/// (no feasible path) makes every finite TTC [`TriggerDecision::TooLate`].
/// See the module documentation for the full table.
///
/// # Errors
/// None; infallible for every input.
#[must_use]
pub fn trigger_decision(ttc_s: f64, tte_s: f64, tuning: &Tuning) -> TriggerDecision {
    if ttc_s.is_nan() || tte_s.is_nan() || ttc_s == f64::INFINITY {
        return TriggerDecision::None;
    }
    if ttc_s < tte_s {
        return TriggerDecision::TooLate;
    }
    let regulation_end_s = tte_s + tuning.trigger_margin_s;
    if ttc_s <= regulation_end_s {
        return TriggerDecision::Regulation;
    }
    if ttc_s <= regulation_end_s + tuning.warning_time_s {
        return TriggerDecision::Warning;
    }
    TriggerDecision::None
}

/// Time to evade of one path, s: TTE = `tuning.tte_factor` · (t8 − t0), with
/// t0 = 0 in path-local time (paper §IV-E: "t8 is reduced with a tunable
/// factor"; the factor is in (0, 1], validated).
///
/// t8 is the end of the evasive part of the manoeuvre (heading parallel to
/// the road again); the factor accounts for the collision being avoided
/// before the manoeuvre is complete. Pass the *selected* path (see the module
/// documentation for why).
///
/// A path whose t8 is not finite or negative cannot occur for a validly built
/// [`Path`]; it returns +∞ ("no evasion time known"), which
/// [`trigger_decision`] treats like "no feasible path". Never NaN.
///
/// # Errors
/// None; infallible.
#[must_use]
pub fn time_to_evade_s(path: &Path, tuning: &Tuning) -> f64 {
    let t8_s = path.t8_s();
    let tte_s = tuning.tte_factor * t8_s;
    if t8_s >= 0.0 && tte_s.is_finite() {
        tte_s
    } else {
        f64::INFINITY
    }
}

/// Time to evade of a path that starts with a dead segment of `dead_time_s`
/// (the steering setpoint delay, [`crate::planner::plan_paths`]), s:
/// T_d + `tuning.tte_factor` · (t8 − T_d). The factor shortens the evasive
/// part of the path (the collision is avoided before the heading is back
/// along the road); nothing is avoided during the dead segment, so it
/// counts in full. T_d is clamped to [0, t8]; T_d = 0 is
/// [`time_to_evade_s`].
#[must_use]
pub fn time_to_evade_with_dead_time_s(path: &Path, tuning: &Tuning, dead_time_s: f64) -> f64 {
    let t8_s = path.t8_s();
    let dead = if dead_time_s > 0.0 {
        dead_time_s.min(t8_s.max(0.0))
    } else {
        0.0
    };
    let tte_s = dead + tuning.tte_factor * (t8_s - dead);
    if t8_s >= 0.0 && tte_s.is_finite() {
        tte_s
    } else {
        f64::INFINITY
    }
}

/// Horizon of the time to collision, s: `(MAX_COARSE_SAMPLES − 1) ·
/// tuning.coarse_dt_s`, the longest prediction the coarse collision grid
/// holds at the configured step (6.3 s with the standard 0.1 s). A collision
/// later than this is reported as none (TTC = +∞).
#[must_use]
pub fn ttc_horizon_s(tuning: &Tuning) -> f64 {
    to_f64(MAX_COARSE_SAMPLES.saturating_sub(1)) * tuning.coarse_dt_s
}

/// The "no intervention" prediction of the ego used by
/// [`time_to_collision_s`]: from the origin of the road-aligned frame, with
/// heading `heading_rad` relative to the road, on a path of constant
/// curvature ρ = ψ̇ / max(v, `tuning.min_speed_mps`) and speed
/// v(t) = max(0, v + a·t) (a = `accel_x_mps2`; the speed stops at zero, the
/// ego does not reverse), for `duration_s`.
///
/// The floor on the speed in ρ keeps a yaw rate measured at walking pace
/// from becoming an absurd curvature (and avoids 0/0 at standstill); above
/// `min_speed_mps` it is the paper's ρ₀ = ψ̇/v exactly (§IV-B, t0).
///
/// # Errors
/// A non-finite input ([`AesError::NonFinite`] naming it) or a
/// `duration_s` not > 0.
pub fn no_intervention_path(
    tuning: &Tuning,
    speed_mps: f64,
    yaw_rate_radps: f64,
    heading_rad: f64,
    road_curvature_per_m: f64,
    accel_x_mps2: f64,
    duration_s: f64,
) -> Result<Path, AesError> {
    let speed_mps = check_finite("speed_mps", speed_mps)?;
    let yaw_rate_radps = check_finite("yaw_rate_radps", yaw_rate_radps)?;
    let accel_x_mps2 = check_finite("accel_x_mps2", accel_x_mps2)?;
    let v0 = if speed_mps > 0.0 { speed_mps } else { 0.0 };
    let v_ref = if v0 > tuning.min_speed_mps {
        v0
    } else {
        tuning.min_speed_mps
    };
    let curvature_per_m = yaw_rate_radps / v_ref;
    if accel_x_mps2 == 0.0 {
        return Path::constant_curvature(
            v0,
            curvature_per_m,
            heading_rad,
            road_curvature_per_m,
            duration_s,
        );
    }
    check_positive("duration_s", duration_s)?;
    // Speed piecewise linear: v0 + a·t until it reaches 0 (then held), or
    // until the end of the horizon.
    let v_end = v0 + accel_x_mps2 * duration_s;
    let (t_knee, v_knee) = if v_end < 0.0 {
        (v0 / -accel_x_mps2, 0.0)
    } else {
        (duration_s, v_end)
    };
    let mut breakpoints = [Breakpoint {
        time_s: duration_s,
        curvature_per_m,
        speed_mps: v_knee,
    }; BREAKPOINTS];
    if let Some(first) = breakpoints.first_mut() {
        first.time_s = 0.0;
        first.speed_mps = v0;
    }
    if let Some(knee) = breakpoints.get_mut(1) {
        knee.time_s = t_knee;
    }
    let side = Side::of_turn(curvature_per_m, road_curvature_per_m);
    Path::from_breakpoints(side, breakpoints, heading_rad, road_curvature_per_m)
}

/// The ego state the no-intervention prediction of
/// [`time_to_collision_s`] starts from, in the road-aligned frame at the
/// ego's current position (the frame of the targets).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct TtcInput {
    /// Longitudinal speed, m/s.
    pub speed_mps: f64,
    /// Yaw rate, rad/s (positive to the left).
    pub yaw_rate_radps: f64,
    /// The ego's heading relative to the road, rad.
    pub heading_rad: f64,
    /// Road curvature at the ego, 1/m.
    pub road_curvature_per_m: f64,
    /// Longitudinal acceleration, m/s² (0: the classical constant-speed TTC).
    pub accel_x_mps2: f64,
}

impl TtcInput {
    /// Constant speed `speed_mps` and curvature ψ̇/v on a straight road,
    /// aligned with it.
    #[must_use]
    pub const fn constant_speed(speed_mps: f64, yaw_rate_radps: f64) -> Self {
        Self {
            speed_mps,
            yaw_rate_radps,
            heading_rad: 0.0,
            road_curvature_per_m: 0.0,
            accel_x_mps2: 0.0,
        }
    }
}

/// Time to collision, s: the time until the ego, continuing without
/// intervention ([`no_intervention_path`]: current speed and acceleration,
/// constant curvature ψ̇/v), first touches any target, with the ego body
/// inflated by `tuning.safety_margin_m` as in the path check. +∞ when no
/// collision is predicted within [`ttc_horizon_s`] (so it becomes +∞ once
/// the ego has passed an object, as in the paper's simulation, §V).
///
/// # Method
/// 1. Coarse: the collision check of the paths, [`check_path`] (paper
///    §IV-C, four steps, conservative between samples), on the
///    no-intervention path from t = 0. No hit → +∞. A hit at sample t_k
///    proves that no contact begins before e = max(0, t_k − h_c) (h_c half
///    the coarse step), which is where step 2 starts.
/// 2. Fine: the same conservative method (h2's swept boxes
///    [`swept_ego_box`] / [`swept_growth`] and the four-stage pair test
///    [`check_pair`]) on a grid of step Δ = max(`tuning.fine_dt_s`,
///    (horizon − e)/(MAX_FINE_SAMPLES − 1)) from e to the horizon, each
///    sample t_j covering [t_j − Δ/2, t_j + Δ/2]. The first sample that may
///    contain a contact gives TTC = max(e, t_j − Δ/2); none → +∞ (the coarse
///    hit came from the coarse growth only, e.g. the backward growth of the
///    sample at t = 0 over an object just behind the ego).
///
/// Because every sample before the reported one *proves* the absence of
/// contact, TTC never exceeds the true first-contact time; for motion along
/// the body heading it is at most one fine step Δ earlier (0.01 s with the
/// standard tuning). Consequence of the symmetric growth at t = 0: an object
/// within v·Δ/2 (0.1 m at 20 m/s) behind the rear bumper plus margin counts
/// as touching (TTC = 0).
///
/// Frame: the road-aligned frame at the ego's current position
/// ([`crate::road`]), the frame of `targets`; the ego state is a
/// [`TtcInput`] (`heading_rad` relative to the road, `accel_x_mps2` 0 for
/// the classical constant-speed TTC). Targets are predicted from τ = 0 = now.
///
/// Never NaN: a non-finite ego state returns +∞ (no evidence of a threat;
/// the caller must report the invalid ego state as a system error, which
/// blocks any intervention in [`crate::state_machine`]). Targets behind the
/// ego count too: a faster road user closing in from behind gives a finite
/// TTC.
///
/// # Errors
/// None; infallible.
#[must_use]
pub fn time_to_collision_s(
    vehicle: &Vehicle,
    tuning: &Tuning,
    ego: &TtcInput,
    targets: &TargetSet,
) -> f64 {
    if targets.is_empty() {
        return f64::INFINITY;
    }
    let horizon_s = ttc_horizon_s(tuning);
    let Ok(path) = no_intervention_path(
        tuning,
        ego.speed_mps,
        ego.yaw_rate_radps,
        ego.heading_rad,
        ego.road_curvature_per_m,
        ego.accel_x_mps2,
        horizon_s,
    ) else {
        return f64::INFINITY;
    };
    first_contact_on_path_s(&path, vehicle, tuning, targets, horizon_s)
}

/// First contact of the ego driving `path` (road-aligned frame at now, the
/// frame of `targets`, predicted from τ = 0) with any target before
/// `horizon_s`, s (+∞: none). The method of [`time_to_collision_s`]
/// (coarse [`check_path`] prefilter, then the conservative fine scan): never
/// later than the true first contact, for motion along the heading at most
/// one fine step earlier. Shared by the TTC and by the braked-path check of
/// [`crate::braking`], so that both decide "collides" with the same bodies,
/// margin and predictions.
///
/// # Errors
/// None; infallible.
#[must_use]
pub fn first_contact_on_path_s(
    path: &Path,
    vehicle: &Vehicle,
    tuning: &Tuning,
    targets: &TargetSet,
    horizon_s: f64,
) -> f64 {
    if targets.is_empty() {
        return f64::INFINITY;
    }
    let path = *path;
    // 1. Coarse prefilter.
    let coarse = check_path(&path, vehicle, tuning, targets, 0.0);
    let Some(earliest_s) = coarse.first_collision_earliest_s else {
        return f64::INFINITY;
    };
    // 2. Fine conservative scan from `earliest_s` to the horizon.
    let span_s = horizon_s - earliest_s;
    if !(span_s > 0.0) {
        return earliest_s;
    }
    let widest_s = span_s / to_f64(MAX_FINE_SAMPLES.saturating_sub(1));
    let step_s = if tuning.fine_dt_s > widest_s {
        tuning.fine_dt_s
    } else {
        widest_s
    };
    let half_s = 0.5 * step_s;
    let margin_m = tuning.safety_margin_m;
    // Samples earliest + j·step for j = 0..=steps, plus the horizon itself
    // when the grid stops short of it (at most MAX_FINE_SAMPLES + 1 samples).
    let steps = steps_in(span_s, step_s, MAX_FINE_SAMPLES);
    for j in 0..=steps.saturating_add(1) {
        let grid_s = earliest_s + to_f64(j) * step_s;
        let t = if grid_s < horizon_s {
            grid_s
        } else {
            horizon_s
        };
        let ego = swept_ego_box(&path, vehicle, margin_m, t, half_s);
        let contact = targets.iter().any(|target| {
            let pose = target.pose_at(t);
            let bound = target.motion_bound(t - half_s, t + half_s);
            let growth = swept_growth(&bound, pose.half_length_m, pose.half_width_m, half_s);
            check_pair(&ego, &grown(&pose, &growth)).is_collision()
        });
        if contact {
            let window_start_s = t - half_s;
            return if window_start_s > earliest_s {
                window_start_s
            } else {
                earliest_s
            };
        }
        if grid_s >= horizon_s {
            break;
        }
    }
    f64::INFINITY
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::limits::BREAKPOINTS;
    use crate::path::{Breakpoint, Side};

    fn tuning(margin_s: f64, warning_s: f64) -> Tuning {
        let mut t = Tuning::standard();
        t.trigger_margin_s = margin_s;
        t.warning_time_s = warning_s;
        t.validate().unwrap();
        t
    }

    #[test]
    fn windows_at_their_boundaries() {
        let t = tuning(0.25, 0.5);
        let tte = 1.5;
        let reg_end = tte + 0.25;
        let warn_end = reg_end + 0.5;
        // Exactly representable values: the boundaries are hit exactly.
        assert_eq!(reg_end, 1.75);
        assert_eq!(warn_end, 2.25);
        let next_up = |x: f64| f64::from_bits(x.to_bits() + 1);
        let next_down = |x: f64| f64::from_bits(x.to_bits() - 1);
        let d = |ttc| trigger_decision(ttc, tte, &t);
        assert_eq!(d(next_down(tte)), TriggerDecision::TooLate);
        assert_eq!(d(tte), TriggerDecision::Regulation);
        assert_eq!(d(1.6), TriggerDecision::Regulation);
        assert_eq!(d(reg_end), TriggerDecision::Regulation);
        assert_eq!(d(next_up(reg_end)), TriggerDecision::Warning);
        assert_eq!(d(2.0), TriggerDecision::Warning);
        assert_eq!(d(warn_end), TriggerDecision::Warning);
        assert_eq!(d(next_up(warn_end)), TriggerDecision::None);
        assert_eq!(d(100.0), TriggerDecision::None);
        assert_eq!(d(0.0), TriggerDecision::TooLate);
        assert_eq!(d(-1.0), TriggerDecision::TooLate);
    }

    #[test]
    fn infinite_and_nan_inputs() {
        let t = tuning(0.1, 0.6);
        assert_eq!(
            trigger_decision(f64::INFINITY, 1.0, &t),
            TriggerDecision::None
        );
        assert_eq!(trigger_decision(f64::NAN, 1.0, &t), TriggerDecision::None);
        assert_eq!(trigger_decision(1.0, f64::NAN, &t), TriggerDecision::None);
        // No feasible path: TTE = +inf, a finite TTC is too late...
        assert_eq!(
            trigger_decision(3.0, f64::INFINITY, &t),
            TriggerDecision::TooLate
        );
        // ... and no collision at all is still no threat.
        assert_eq!(
            trigger_decision(f64::INFINITY, f64::INFINITY, &t),
            TriggerDecision::None
        );
    }

    #[test]
    fn zero_margin_and_zero_warning_degenerate_windows() {
        // m = 0: regulation only at TTC == TTE exactly.
        let t = tuning(0.0, 0.5);
        assert_eq!(trigger_decision(1.0, 1.0, &t), TriggerDecision::Regulation);
        assert_eq!(
            trigger_decision(1.0 + 1e-12, 1.0, &t),
            TriggerDecision::Warning
        );
        // w = 0: no warning band at all.
        let t = tuning(0.25, 0.0);
        assert_eq!(trigger_decision(1.25, 1.0, &t), TriggerDecision::Regulation);
        assert_eq!(
            trigger_decision(1.25 + 1e-12, 1.0, &t),
            TriggerDecision::None
        );
    }

    /// Regulation ⊂ warning inequality and too-late ⊂ warning inequality,
    /// checked on a dense grid of TTC against the paper's inequalities
    /// written out independently.
    #[test]
    fn decisions_partition_and_nest_as_the_paper_writes() {
        let t = tuning(0.1, 0.6);
        let tte = 0.8;
        for i in 0..4000 {
            let ttc = -0.5 + f64::from(i) * 0.001;
            let d = trigger_decision(ttc, tte, &t);
            let warning_eq = ttc <= tte + t.trigger_margin_s + t.warning_time_s;
            let regulation_eq = tte <= ttc && ttc <= tte + t.trigger_margin_s;
            assert_eq!(d.warning_inequality_holds(), warning_eq, "ttc {ttc}");
            assert_eq!(d == TriggerDecision::Regulation, regulation_eq, "ttc {ttc}");
            assert_eq!(d == TriggerDecision::TooLate, ttc < tte, "ttc {ttc}");
        }
    }

    /// The module docs' claim: with a cycle Δt ≤ t_margin a TTC falling by Δt
    /// per cycle always lands in the closed regulation window at least once;
    /// with Δt > t_margin some phases skip it (Warning → TooLate directly).
    #[test]
    fn regulation_window_is_hit_iff_cycle_fits_the_margin() {
        let t = tuning(0.1, 0.6);
        let tte = 1.0;
        let phases = 200;
        let mut skipped = [0_u32; 3];
        for (case, dt) in [0.05, 0.1, 0.15].into_iter().enumerate() {
            for p in 0..phases {
                let mut ttc = 3.0 + dt * f64::from(p) / f64::from(phases);
                let mut hit = false;
                while ttc > 0.0 {
                    if trigger_decision(ttc, tte, &t) == TriggerDecision::Regulation {
                        hit = true;
                    }
                    ttc -= dt;
                }
                if !hit {
                    skipped[case] += 1;
                }
            }
        }
        // dt = 0.1 = m: allow for rounding in the repeated subtraction at the
        // two window ends (a phase landing within 1 ulp of both boundaries).
        assert_eq!(skipped[0], 0);
        assert!(skipped[1] <= 2, "{skipped:?}");
        // dt = 0.15: the window of 0.1 s misses a third of the phases.
        assert!(skipped[2] > 50 && skipped[2] < 85, "{skipped:?}");
    }

    fn path_with_t8(t8_s: f64, t9_s: f64) -> Path {
        let mut bps = [Breakpoint {
            time_s: 0.0,
            curvature_per_m: 0.0,
            speed_mps: 20.0,
        }; BREAKPOINTS];
        // t1..t7 spread over [0, t8), t8, t9.
        for (k, bp) in bps.iter_mut().enumerate().take(8) {
            bp.time_s = t8_s * (k as f64) / 8.0;
        }
        bps[3].curvature_per_m = 0.01;
        bps[4].curvature_per_m = 0.01;
        bps[8].time_s = t8_s;
        bps[9].time_s = t9_s;
        Path::from_breakpoints(Side::Left, bps, 0.0, 0.0).unwrap()
    }

    #[test]
    fn tte_is_factor_times_t8() {
        let mut t = Tuning::standard();
        for (factor, t8) in [(0.5, 2.4), (1.0, 2.4), (0.3, 1.7), (0.75, 3.2)] {
            t.tte_factor = factor;
            let p = path_with_t8(t8, t8 + 1.0);
            assert_eq!(p.t8_s(), t8);
            let tte = time_to_evade_s(&p, &t);
            assert!((tte - factor * t8).abs() < 1e-15, "{tte} vs {factor}*{t8}");
            // t9 (the stabilisation phase) must not enter TTE.
            let q = path_with_t8(t8, t8 + 3.0);
            assert_eq!(time_to_evade_s(&q, &t), tte);
        }
    }

    // ---- time to collision ----

    use crate::target::{Target, TargetKind};

    const V: Vehicle = Vehicle::passenger_car();

    fn set(targets: &[Target]) -> TargetSet {
        let mut s = TargetSet::new();
        for t in targets {
            s.push(*t).unwrap();
        }
        s
    }

    fn ttc_straight(speed: f64, accel: f64, targets: &TargetSet) -> f64 {
        time_to_collision_s(
            &V,
            &Tuning::standard(),
            &TtcInput {
                accel_x_mps2: accel,
                ..TtcInput::constant_speed(speed, 0.0)
            },
            targets,
        )
    }

    /// The reported TTC must lie in [t* − fine_dt, t*] for the true first
    /// contact t* (conservative by at most one fine step).
    fn assert_brackets(ttc: f64, t_star: f64) {
        let fine = Tuning::standard().fine_dt_s;
        assert!(
            ttc <= t_star + 1e-9 && ttc >= t_star - fine - 1e-9,
            "ttc {ttc} vs true first contact {t_star}"
        );
    }

    #[test]
    fn ttc_to_a_stationary_object_ahead() {
        let margin = Tuning::standard().safety_margin_m;
        let front = V.cog_to_front_bumper_m() + margin;
        for (speed, centre_x) in [(20.0, 30.0), (10.0, 12.0), (30.0, 80.0)] {
            let targets = set(&[Target::stationary(centre_x, 0.0, 0.0, 1.0, 1.0)]);
            let t_star = (centre_x - 0.5 - front) / speed;
            assert_brackets(ttc_straight(speed, 0.0, &targets), t_star);
        }
    }

    #[test]
    fn ttc_crossing_pedestrian_matches_the_kinematics() {
        // Ego at 10 m/s along x; a 0.5 m pedestrian at x = 20, y = −3 walking
        // left at 1 m/s (the paper's VRU use case, Fig. UCselection).
        let tuning = Tuning::standard();
        let m = tuning.safety_margin_m;
        let ped = Target {
            x_m: 20.0,
            y_m: -3.0,
            heading_rad: core::f64::consts::FRAC_PI_2,
            speed_mps: 1.0,
            length_m: 0.5,
            width_m: 0.5,
            yaw_rate_radps: 0.0,
            accel_mps2: 0.0,
            kind: TargetKind::Pedestrian,
        };
        let targets = set(&[ped]);
        // Lateral entry: pedestrian's left edge reaches the ego's right edge.
        let t_lat = (3.0 - 0.25) - (0.5 * V.width_m + m);
        // Longitudinal overlap: [19.75, 20.25] vs [10t − rear − m, 10t + front + m].
        let t_long_in = (19.75 - V.cog_to_front_bumper_m() - m) / 10.0;
        let t_long_out = (20.25 - V.cog_to_rear_bumper_m() + m) / 10.0;
        let t_star = if t_lat > t_long_in { t_lat } else { t_long_in };
        assert!(t_star < t_long_out, "the scenario must be a collision");
        let ttc = ttc_straight(10.0, 0.0, &targets);
        assert_brackets(ttc, t_star);
    }

    #[test]
    fn ttc_is_infinite_once_the_object_is_passed() {
        // In the ego's frame the object moves back by v·t each cycle; while
        // it is ahead TTC falls with slope −1, once it is behind the rear
        // bumper TTC is +∞.
        let speed = 20.0;
        let margin = Tuning::standard().safety_margin_m;
        let mut last = f64::INFINITY;
        for k in 0..30 {
            let ahead_x = 40.0 - speed * 0.1 * f64::from(k);
            let targets = set(&[Target::stationary(ahead_x, 0.0, 0.0, 1.0, 1.0)]);
            let ttc = ttc_straight(speed, 0.0, &targets);
            if ahead_x - 0.5 > V.cog_to_front_bumper_m() + margin {
                assert!(ttc.is_finite() && ttc < last, "k {k}: {ttc}");
                last = ttc;
            }
        }
        for behind in [1.0, 5.0, 50.0] {
            // cog_to_rear_bumper_m is the signed position (< 0).
            let x = V.cog_to_rear_bumper_m() - margin - 0.5 - behind;
            let targets = set(&[Target::stationary(x, 0.0, 0.0, 1.0, 1.0)]);
            assert_eq!(ttc_straight(speed, 0.0, &targets), f64::INFINITY, "{x}");
        }
        // Beside the ego after a lateral evasion (object 3 m to the right,
        // level with the ego or ahead of it): no collision, +∞.
        for x in [-2.0, 0.0, 10.0] {
            let targets = set(&[Target::stationary(x, -3.0, 0.0, 1.0, 1.0)]);
            assert_eq!(ttc_straight(speed, 0.0, &targets), f64::INFINITY);
        }
    }

    #[test]
    fn ttc_without_targets_or_beyond_the_horizon_is_infinite() {
        assert_eq!(ttc_straight(20.0, 0.0, &TargetSet::new()), f64::INFINITY);
        let tuning = Tuning::standard();
        let horizon = ttc_horizon_s(&tuning);
        assert!((horizon - 6.3).abs() < 1e-12);
        let reach = V.cog_to_front_bumper_m() + tuning.safety_margin_m + 0.5;
        // Contact 0.5 s after the horizon: none; 0.5 s before: found.
        let far = set(&[Target::stationary(
            reach + 20.0 * (horizon + 0.5),
            0.0,
            0.0,
            1.0,
            1.0,
        )]);
        assert_eq!(ttc_straight(20.0, 0.0, &far), f64::INFINITY);
        let near = set(&[Target::stationary(
            reach + 20.0 * (horizon - 0.5),
            0.0,
            0.0,
            1.0,
            1.0,
        )]);
        assert_brackets(ttc_straight(20.0, 0.0, &near), horizon - 0.5);
    }

    #[test]
    fn ttc_at_low_speed_and_standstill() {
        let tuning = Tuning::standard();
        let reach = V.cog_to_front_bumper_m() + tuning.safety_margin_m;
        // Creeping at 0.5 m/s towards an object 1 m ahead of the bumper, with a
        // yaw rate that would mean a 2.5 m radius if divided by 0.5 m/s: the
        // curvature uses max(v, min_speed) and the TTC stays finite and close
        // to the straight-line value.
        let targets = set(&[Target::stationary(reach + 1.0 + 0.5, 0.0, 0.0, 1.0, 2.0)]);
        let ttc = time_to_collision_s(
            &V,
            &tuning,
            &TtcInput {
                speed_mps: 0.5,
                yaw_rate_radps: 0.2,
                heading_rad: 0.0,
                road_curvature_per_m: 0.0,
                accel_x_mps2: 0.0,
            },
            &targets,
        );
        assert!(ttc.is_finite() && ttc > 1.5 && ttc <= 2.0 + 1e-9, "{ttc}");
        // Standing still, object ahead: never reached.
        let ttc = time_to_collision_s(
            &V,
            &tuning,
            &TtcInput {
                speed_mps: 0.0,
                yaw_rate_radps: 0.3,
                heading_rad: 0.0,
                road_curvature_per_m: 0.0,
                accel_x_mps2: 0.0,
            },
            &targets,
        );
        assert_eq!(ttc, f64::INFINITY);
        // Standing still, a car approaching head-on at 5 m/s: finite.
        let oncoming = Target {
            x_m: reach + 20.0 + 2.0,
            y_m: 0.0,
            heading_rad: core::f64::consts::PI,
            speed_mps: 5.0,
            length_m: 4.0,
            width_m: 1.8,
            yaw_rate_radps: 0.0,
            accel_mps2: 0.0,
            kind: TargetKind::Vehicle,
        };
        let ttc = time_to_collision_s(
            &V,
            &tuning,
            &TtcInput {
                speed_mps: 0.0,
                yaw_rate_radps: 0.0,
                heading_rad: 0.0,
                road_curvature_per_m: 0.0,
                accel_x_mps2: 0.0,
            },
            &set(&[oncoming]),
        );
        assert_brackets(ttc, 20.0 / 5.0);
    }

    #[test]
    fn ttc_follows_the_yaw_rate_curvature() {
        // Ego on a circle of curvature ψ̇/v = 0.02 1/m (50 m radius) on a straight
        // road: an object on that circle 25 m of arc ahead is hit, an object
        // straight ahead at the same distance is not.
        let tuning = Tuning::standard();
        let (v, yaw) = (15.0, 0.3);
        let rho = yaw / v;
        let s = 25.0;
        let on_arc = Target::stationary(
            crate::math::sin(rho * s) / rho,
            (1.0 - crate::math::cos(rho * s)) / rho,
            rho * s,
            1.0,
            1.0,
        );
        let ttc = time_to_collision_s(
            &V,
            &tuning,
            &TtcInput {
                speed_mps: v,
                yaw_rate_radps: yaw,
                heading_rad: 0.0,
                road_curvature_per_m: 0.0,
                accel_x_mps2: 0.0,
            },
            &set(&[on_arc]),
        );
        let reach = V.cog_to_front_bumper_m() + tuning.safety_margin_m + 0.5;
        assert!(ttc.is_finite());
        // Arc length to contact ≈ s − reach (the front corner arrives a little
        // earlier on a curve, never later).
        assert!(
            ttc <= (s - reach) / v + 1e-9 && ttc > (s - reach - 0.5) / v,
            "{ttc}"
        );
        let straight = Target::stationary(s, 0.0, 0.0, 1.0, 1.0);
        let ttc = time_to_collision_s(
            &V,
            &tuning,
            &TtcInput {
                speed_mps: v,
                yaw_rate_radps: yaw,
                heading_rad: 0.0,
                road_curvature_per_m: 0.0,
                accel_x_mps2: 0.0,
            },
            &set(&[straight]),
        );
        assert_eq!(ttc, f64::INFINITY);
    }

    #[test]
    fn ttc_with_braking_ego() {
        let reach = V.cog_to_front_bumper_m() + Tuning::standard().safety_margin_m + 0.5;
        // 20 m/s braking at 8 m/s² stops after 25 m.
        let beyond = set(&[Target::stationary(reach + 26.0, 0.0, 0.0, 1.0, 1.0)]);
        assert!(ttc_straight(20.0, 0.0, &beyond).is_finite());
        assert_eq!(ttc_straight(20.0, -8.0, &beyond), f64::INFINITY);
        // Gap 16 m: 20t − 4t² = 16 → t = (20 − √(400 − 256))/8 = 1 s.
        let within = set(&[Target::stationary(reach + 16.0, 0.0, 0.0, 1.0, 1.0)]);
        assert_brackets(ttc_straight(20.0, -8.0, &within), 1.0);
        // Accelerating at 2 m/s² from 10 m/s: 10t + t² = 24 → t = 4 − ... = −5 + 7 = 2 s.
        let ahead = set(&[Target::stationary(reach + 24.0, 0.0, 0.0, 1.0, 1.0)]);
        assert_brackets(ttc_straight(10.0, 2.0, &ahead), 2.0);
    }

    #[test]
    fn ttc_non_finite_ego_state_is_infinite_never_nan() {
        let targets = set(&[Target::stationary(10.0, 0.0, 0.0, 1.0, 1.0)]);
        let t = Tuning::standard();
        for bad in [f64::NAN, f64::INFINITY] {
            assert_eq!(
                time_to_collision_s(
                    &V,
                    &t,
                    &TtcInput {
                        speed_mps: bad,
                        yaw_rate_radps: 0.0,
                        heading_rad: 0.0,
                        road_curvature_per_m: 0.0,
                        accel_x_mps2: 0.0
                    },
                    &targets
                ),
                f64::INFINITY
            );
            assert_eq!(
                time_to_collision_s(
                    &V,
                    &t,
                    &TtcInput {
                        speed_mps: 10.0,
                        yaw_rate_radps: bad,
                        heading_rad: 0.0,
                        road_curvature_per_m: 0.0,
                        accel_x_mps2: 0.0
                    },
                    &targets
                ),
                f64::INFINITY
            );
            assert_eq!(
                time_to_collision_s(
                    &V,
                    &t,
                    &TtcInput {
                        speed_mps: 10.0,
                        yaw_rate_radps: 0.0,
                        heading_rad: bad,
                        road_curvature_per_m: 0.0,
                        accel_x_mps2: 0.0
                    },
                    &targets
                ),
                f64::INFINITY
            );
            assert_eq!(
                time_to_collision_s(
                    &V,
                    &t,
                    &TtcInput {
                        speed_mps: 10.0,
                        yaw_rate_radps: 0.0,
                        heading_rad: 0.0,
                        road_curvature_per_m: bad,
                        accel_x_mps2: 0.0
                    },
                    &targets
                ),
                f64::INFINITY
            );
            assert_eq!(
                time_to_collision_s(
                    &V,
                    &t,
                    &TtcInput {
                        speed_mps: 10.0,
                        yaw_rate_radps: 0.0,
                        heading_rad: 0.0,
                        road_curvature_per_m: 0.0,
                        accel_x_mps2: bad
                    },
                    &targets
                ),
                f64::INFINITY
            );
        }
        // Already in contact: 0.
        let touching = set(&[Target::stationary(0.0, 0.0, 0.0, 1.0, 1.0)]);
        assert_eq!(ttc_straight(10.0, 0.0, &touching), 0.0);
    }
}

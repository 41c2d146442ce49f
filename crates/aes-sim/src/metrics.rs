//! The key figures of one run (the document `aes simulate --json` prints),
//! computed once from the series, the summary and the recorded path sets.
//!
//! Every figure is defined on the logged rows (one per controller cycle plus
//! the final state): the activation row k is the first row with
//! `controller.intervening` > 0.5, and times are read from the `time_s`
//! column. "Not applicable" (no activation, no target, a channel the
//! controller does not log) is `None`; so is a non-finite value where the
//! figure says "finite or None". Figures that need the AEB-only baseline
//! are not here: they are the baseline run's own [`Summary`] values.

use aes_core::path::Side;
use aes_core::policy::Intervention;

use crate::recorder::{PlanEvent, PlanSnapshot};
use crate::results::{SimResult, TimeSeries};
use crate::scenario::Scenario;

/// The key figures of one run (see the module docs; field names are the
/// `--json` keys).
#[derive(Clone, Debug, PartialEq)]
pub struct RunMetrics {
    /// Scenario name.
    pub scenario: String,
    /// Controller name (`aes`, `aeb`, `none`).
    pub controller: String,
    /// The ego touched a target or an obstacle.
    pub collision: bool,
    /// Label of the first contact.
    pub collision_with: Option<String>,
    /// Ego speed at the first contact, m/s (finite or None).
    pub impact_speed_mps: Option<f64>,
    /// Closest distance to any target or obstacle, m (finite or None).
    pub min_distance_m: Option<f64>,
    /// Closest distance to any target, m (finite or None).
    pub min_target_distance_m: Option<f64>,
    /// Closest distance to any obstacle, m (finite or None).
    pub min_obstacle_distance_m: Option<f64>,
    /// The controller intervened.
    pub activated: bool,
    /// `time_s` of the activation row.
    pub activation_time_s: Option<f64>,
    /// `status.aes.ttc_s` at the activation row (finite or None).
    pub trigger_ttc_s: Option<f64>,
    /// `status.aes.tte_s` at the activation row (finite or None).
    pub trigger_tte_s: Option<f64>,
    /// Side of the path selected at the trigger.
    pub evasion_side: Option<Side>,
    /// Label of the target that came closest (first on ties).
    pub closest_target: Option<String>,
    /// Side on which the ego passed that target ([`pass_side`]).
    pub pass_side: Option<Side>,
    /// When the ego's rear bumper was past it ([`passed_time_s`]).
    pub passed_time_s: Option<f64>,
    /// Rows with `status.aes.replanned` set.
    pub replans: usize,
    /// The AES aborted a manoeuvre.
    pub aborted: bool,
    /// Largest |`status.aes.lateral_error_m`| over the rows in regulation, m.
    pub max_lateral_error_m: Option<f64>,
    /// Largest |`status.aes.heading_error_rad`| over the rows in regulation, rad.
    pub max_heading_error_rad: Option<f64>,
    /// From the summary, m/s².
    pub max_lateral_accel_mps2: f64,
    /// From the summary, m/s².
    pub max_deceleration_mps2: f64,
    /// From the summary, rad.
    pub max_road_wheel_angle_rad: f64,
    /// From the summary, m.
    pub max_road_departure_m: f64,
    /// d(t0 + 1 s) − d(t0) of the CoG, t0 the activation, m.
    pub lateral_offset_at_1s_m: Option<f64>,
    /// Same, 2 s after, m.
    pub lateral_offset_at_2s_m: Option<f64>,
    /// Same, 3 s after, m.
    pub lateral_offset_at_3s_m: Option<f64>,
    /// When the AES left InRegulation after the activation.
    pub regulation_end_time_s: Option<f64>,
    /// From when the monitor TTC stays ∞ (after an activation).
    pub ttc_infinite_from_s: Option<f64>,
    /// Ego speed at the end, m/s.
    pub final_speed_mps: f64,
    /// Why the AES could not run, at the first cycle it could not (None: it
    /// always ran); see [`crate::Summary::aes_unavailable_reason`].
    pub aes_unavailable_reason: Option<String>,
    /// Time of that first cycle, s.
    pub aes_unavailable_first_s: Option<f64>,
    /// Cycles in which it could not run.
    pub aes_unavailable_cycles: usize,
    /// The branches of the emergency policy that acted (`status.aes.intervention`
    /// other than none), in order of first appearance; empty for a
    /// controller that does not log it.
    pub interventions: Vec<Intervention>,
    /// First row at which the braking branch acted, s.
    pub braking_time_s: Option<f64>,
    /// Largest `status.aes.decel_request_mps2`, m/s² (None when not logged).
    pub max_deceleration_request_mps2: Option<f64>,
}

/// The branches of `status.aes.intervention` in order of first appearance
/// (none left out), and the time of the first braking row.
fn interventions(series: &TimeSeries) -> (Vec<Intervention>, Option<f64>) {
    let mut branches = Vec::new();
    let mut braking_s = None;
    let (Some(codes), Some(time)) = (series.get("status.aes.intervention"), series.get("time_s"))
    else {
        return (branches, braking_s);
    };
    for (code, t) in codes.iter().zip(time) {
        let word = Intervention::VARIANTS
            .iter()
            .copied()
            .find(|i| aes_core::math::to_f64(i.index()) == *code);
        let Some(word) = word else { continue };
        if word == Intervention::None {
            continue;
        }
        if !branches.contains(&word) {
            branches.push(word);
        }
        if braking_s.is_none() && word == Intervention::Braking {
            braking_s = Some(*t);
        }
    }
    (branches, braking_s)
}

/// `Some(x)` when finite.
fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// Code of InRegulation in `status.aes.state`.
fn in_regulation_code() -> f64 {
    crate::aes_adapter::state_code(aes_core::state_machine::AesState::InRegulation)
}

/// NumPy's `interp(x, xp, fp)` for `xp` ascending, bit for bit: the largest
/// j with xp[j] ≤ x, fp[j] at a grid point or the last one, else
/// slope·(x − xp[j]) + fp[j] with slope = (fp[j+1] − fp[j])/(xp[j+1] −
/// xp[j]) (and NumPy's fallbacks when that is NaN). `None` outside
/// [xp[0], xp[last]], for NaN, or for empty or unequal columns.
#[must_use]
pub fn interp(x: f64, xp: &[f64], fp: &[f64]) -> Option<f64> {
    let (first, last) = (*xp.first()?, *xp.last()?);
    if xp.len() != fp.len() || !(first <= x && x <= last) {
        return None;
    }
    let j = xp.partition_point(|&t| t <= x).checked_sub(1)?;
    let (x0, y0) = (*xp.get(j)?, *fp.get(j)?);
    let (Some(&x1), Some(&y1)) = (xp.get(j + 1), fp.get(j + 1)) else {
        return Some(y0);
    };
    if x0 == x {
        return Some(y0);
    }
    let slope = (y1 - y0) / (x1 - x0);
    let mut y = slope * (x - x0) + y0;
    if y.is_nan() {
        y = slope * (x - x1) + y1;
        if y.is_nan() && y0 == y1 {
            y = y0;
        }
    }
    Some(y)
}

/// First row at which the controller intervened.
#[must_use]
pub fn activation_index(series: &TimeSeries) -> Option<usize> {
    series
        .get("controller.intervening")?
        .iter()
        .position(|&v| v > 0.5)
}

/// d(t0 + `after_s`) − d(t0) of the CoG, t0 the activation (None: never
/// activated, or the run ended before).
#[must_use]
pub fn lateral_offset_after_s(series: &TimeSeries, after_s: f64) -> Option<f64> {
    let t = series.get("time_s")?;
    let d = series.get("ego.d_m")?;
    let t0 = *t.get(activation_index(series)?)?;
    let d0 = interp(t0, t, d)?;
    let d1 = interp(t0 + after_s, t, d)?;
    Some(d1 - d0)
}

/// Side on which the ego passed target `target`: left when the ego's CoG
/// was left of it (larger d) at the first row where the ego's arc length
/// reached the target's; None if it never did, or did from the first row.
#[must_use]
pub fn pass_side(series: &TimeSeries, target: usize) -> Option<Side> {
    let ego_s = series.get("ego.s_m")?;
    let ego_d = series.get("ego.d_m")?;
    let tgt_s = series.get(&format!("target{target}.true.s_m"))?;
    let tgt_d = series.get(&format!("target{target}.true.d_m"))?;
    let k = ego_s.iter().zip(tgt_s).position(|(e, t)| e >= t)?;
    if k == 0 {
        return None;
    }
    Some(if ego_d.get(k)? > tgt_d.get(k)? {
        Side::Left
    } else {
        Side::Right
    })
}

/// First time the ego's rear bumper is past target `target` along the road
/// (arc length beyond its centre plus half its larger dimension).
#[must_use]
pub fn passed_time_s(scenario: &Scenario, series: &TimeSeries, target: usize) -> Option<f64> {
    let (length_m, width_m) = scenario.targets.get(target)?.size_m();
    let reach = 0.5 * length_m.max(width_m);
    let rear = scenario.ego.vehicle.cog_to_rear_bumper_m();
    let ego_s = series.get("ego.s_m")?;
    let tgt_s = series.get(&format!("target{target}.true.s_m"))?;
    let k = ego_s
        .iter()
        .zip(tgt_s)
        .position(|(e, t)| e + rear > t + reach)?;
    series.get("time_s")?.get(k).copied()
}

/// When the AES left InRegulation after the activation (the final row,
/// which repeats the last request's status, does not count).
fn regulation_end_time_s(series: &TimeSeries, k: usize) -> Option<f64> {
    let state = series.get("status.aes.state")?;
    let t = series.get("time_s")?;
    let code = in_regulation_code();
    let last = state.len().checked_sub(1)?;
    let row = (k..last).find(|&i| state.get(i).is_some_and(|&s| s != code))?;
    t.get(row).copied()
}

/// From when the monitor TTC stays ∞ to the end, from the activation on
/// (the final row repeats the last cycle and is left out).
fn ttc_infinite_from_s(series: &TimeSeries, start: usize) -> Option<f64> {
    let ttc = series.get("status.monitor.ttc_s")?;
    let t = series.get("time_s")?;
    let n = t.len().saturating_sub(1);
    let (ttc, t) = (ttc.get(..n)?, t.get(..n)?);
    match ttc.iter().skip(start).rposition(|x| x.is_finite()) {
        None => t.get(start).copied(),
        Some(last) => t.get(start + last + 1).copied(),
    }
}

/// Largest |`channel`| over the rows in regulation (NaN rows ignored; NaN
/// when every such row is NaN), None without such rows.
fn regulating_max_abs(series: &TimeSeries, channel: &str) -> Option<f64> {
    let values = series.get(channel)?;
    let state = series.get("status.aes.state")?;
    let code = in_regulation_code();
    let mut rows = values
        .iter()
        .zip(state)
        .filter(|(_, &s)| s == code)
        .map(|(v, _)| v.abs())
        .peekable();
    rows.peek()?;
    Some(rows.fold(f64::NAN, |m, v| if v > m || m.is_nan() { v } else { m }))
}

impl RunMetrics {
    /// The figures of `result`, a run of `scenario`, with the path sets
    /// `plans` (empty for a controller other than the AES recorder).
    #[must_use]
    pub fn of(scenario: &Scenario, result: &SimResult, plans: &[PlanSnapshot]) -> Self {
        let s = &result.summary;
        let series = &result.series;
        let k = activation_index(series);
        let at_activation = |channel: &str| {
            k.and_then(|k| series.get(channel)?.get(k).copied())
                .and_then(finite)
        };
        let selected = plans
            .iter()
            .find(|p| p.event == PlanEvent::Trigger)
            .and_then(|p| p.paths.get(p.selected?));
        // First minimum, as NumPy's argmin.
        let closest = s
            .min_distance_by_target_m
            .iter()
            .enumerate()
            .fold(None::<(usize, f64)>, |best, (i, (_, d))| match best {
                Some((_, b)) if !(*d < b) => best,
                _ => Some((i, *d)),
            })
            .map(|(i, _)| i);
        let min_distance = if s.min_obstacle_distance_m < s.min_target_distance_m {
            s.min_obstacle_distance_m
        } else {
            s.min_target_distance_m
        };
        let replanned: f64 = series
            .get("status.aes.replanned")
            .map_or(0.0, |c| c.iter().filter(|v| !v.is_nan()).sum());
        #[allow(
            clippy::cast_possible_truncation,
            clippy::cast_sign_loss,
            clippy::as_conversions
        )]
        let replans = replanned as usize;
        let (branches, braking_time_s) = interventions(series);
        let max_decel = series.get("status.aes.decel_request_mps2").and_then(|c| {
            c.iter()
                .copied()
                .filter(|v| v.is_finite())
                .fold(None::<f64>, |m, v| Some(m.map_or(v, |m| m.max(v))))
        });
        Self {
            scenario: s.scenario.clone(),
            controller: s.controller.clone(),
            collision: s.collision,
            collision_with: s.first_collision.as_ref().map(|c| c.with.clone()),
            impact_speed_mps: s.impact_speed_mps.and_then(finite),
            min_distance_m: finite(min_distance),
            min_target_distance_m: finite(s.min_target_distance_m),
            min_obstacle_distance_m: finite(s.min_obstacle_distance_m),
            activated: k.is_some(),
            activation_time_s: k.and_then(|k| series.get("time_s")?.get(k).copied()),
            trigger_ttc_s: at_activation("status.aes.ttc_s"),
            trigger_tte_s: at_activation("status.aes.tte_s"),
            evasion_side: selected.map(aes_core::path::Path::side),
            closest_target: closest
                .and_then(|i| scenario.targets.get(i))
                .map(|t| t.label.clone()),
            pass_side: closest.and_then(|i| pass_side(series, i)),
            passed_time_s: closest.and_then(|i| passed_time_s(scenario, series, i)),
            replans,
            aborted: plans.iter().any(|p| p.event == PlanEvent::Abort),
            max_lateral_error_m: regulating_max_abs(series, "status.aes.lateral_error_m"),
            max_heading_error_rad: regulating_max_abs(series, "status.aes.heading_error_rad"),
            max_lateral_accel_mps2: s.max_lateral_accel_mps2,
            max_deceleration_mps2: s.max_deceleration_mps2,
            max_road_wheel_angle_rad: s.max_road_wheel_angle_rad,
            max_road_departure_m: s.max_road_departure_m,
            lateral_offset_at_1s_m: lateral_offset_after_s(series, 1.0).and_then(finite),
            lateral_offset_at_2s_m: lateral_offset_after_s(series, 2.0).and_then(finite),
            lateral_offset_at_3s_m: lateral_offset_after_s(series, 3.0).and_then(finite),
            regulation_end_time_s: k.and_then(|k| regulation_end_time_s(series, k)),
            ttc_infinite_from_s: k.and_then(|k| ttc_infinite_from_s(series, k)),
            final_speed_mps: s.final_speed_mps,
            aes_unavailable_reason: s.aes_unavailable_reason.clone(),
            aes_unavailable_first_s: s.aes_unavailable_first_s,
            aes_unavailable_cycles: s.aes_unavailable_cycles,
            interventions: branches,
            braking_time_s,
            max_deceleration_request_mps2: max_decel,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interp_is_numpys() {
        let xp = [0.0, 1.0, 2.0, 4.0];
        let fp = [0.0, 10.0, 10.0, 30.0];
        assert_eq!(interp(0.5, &xp, &fp), Some(5.0));
        assert_eq!(interp(1.0, &xp, &fp), Some(10.0));
        assert_eq!(interp(3.0, &xp, &fp), Some(20.0));
        assert_eq!(interp(4.0, &xp, &fp), Some(30.0));
        assert_eq!(interp(4.5, &xp, &fp), None);
        assert_eq!(interp(-0.1, &xp, &fp), None);
        assert_eq!(interp(f64::NAN, &xp, &fp), None);
        // An infinite neighbour: NumPy's fallback from the right.
        let fp = [0.0, f64::INFINITY, f64::INFINITY, 1.0];
        assert_eq!(interp(1.5, &xp, &fp), Some(f64::INFINITY));
    }
}

//! Threat gating: a cheap, conservative proof that no target can touch the
//! ego's no-intervention prediction within the TTC horizon, so that a
//! cycle outside regulation may skip planning, path evaluation and the TTC
//! (issue 16, "threat gating").
//!
//! # What the gate proves
//! [`no_threat`] returns `true` only when, for every target of the set, the
//! axis-aligned box that holds every box the collision checks of the TTC
//! can give that target over prediction times [0, H] (H =
//! [`ttc_horizon_s`]; the target's own prediction plus the swept growth of
//! any window the checks use) is separated, by more than [`GATE_SLACK_M`],
//! from the axis-aligned box that holds every grown ego box of the
//! no-intervention path ([`crate::trigger::no_intervention_path`]: the arc
//! of curvature ρ = ψ̇ / max(v, `min_speed_mps`) from the origin with the
//! heading to the road, at any speed up to max(v, `min_speed_mps`), so both
//! the TTC at v and the TTC at the floor speed of the braking facts are
//! covered). The ego box also spans the evasion corridor laterally: from
//! the drivable space's right limit to its left limit along the arc's
//! longitudinal extent (not needed by the argument below; it keeps the
//! path set planned, and its TTE reported, whenever a target may enter the
//! band the evasive paths drive in).
//!
//! Every box the four-stage pair test ([`crate::collision::four_stage`])
//! sees in the coarse check and the fine scan of
//! [`crate::trigger::first_contact_on_path_s`] then lies in these two
//! disjoint boxes, so every pair test is free and the TTC is +∞ — exactly,
//! not approximately: the exhaustive step would compute TTC = +∞ as well.
//!
//! # Why a gated cycle decides as the exhaustive one
//! With TTC = +∞ (and the floor-speed TTC +∞), the exhaustive step computes
//! the trigger [`crate::trigger::trigger_decision`]`(+∞, TTE)` =
//! [`crate::trigger::TriggerDecision::None`] whatever path it selected, the braking facts
//! "no threat" with the clear assessment (no braked-path check runs), and
//! the policy's gate leaves `None` unchanged. The gated step hands the
//! state machine the same trigger, `Some(TriggerDecision::None)` — an
//! evaluated "no threat", never a missing decision — with the path search
//! [`crate::state_machine::Check::NotChecked`], which the state machine
//! ignores under that trigger (Monitoring stays `NoThreat`, Warning goes
//! back `TtcRecovered`); no manoeuvre can start, the braking branch sees no
//! threat. State, reason, trigger, intervention and every actuator command
//! are the same; what differs is only what the skipped planning would have
//! reported: `paths_planned` 0, no `selected_index`, TTE +∞ (as in a cycle
//! without targets), and an empty [`crate::aes::Aes::path_set`].
//! `crates/aes-core/tests/threat_gating.rs` tests both claims on seeded
//! scenes (40 000 for the TTC, 10 000 four-cycle scenes for the step).
//!
//! # Bounds used
//! - Ego: arc length S = max(v, v_min)·H. The arc's box is exact (its end
//!   points and the points where its heading crosses a multiple of π/2);
//!   when the heading turns by π/2 or more the disc of radius S is used. The
//!   grown body about the CoG lies in ±A along and ±B across the heading,
//!   A = max(front, rear) bumper + margin + g_long, B = width/2 + margin +
//!   g_lat, with the swept growth ([`crate::collision::swept_body`]) at
//!   speed max(v, v_min), yaw rate that speed · |ρ| and a half window h =
//!   max(coarse step, fine step) + H / (MAX_FINE_SAMPLES − 1), at least
//!   every half window the checks use; over the arc's heading range its
//!   extent is |cos|max·A + |sin|max·B along x and |sin|max·A + |cos|max·B
//!   along y.
//! - CTRA target without yaw rate: its centre moves along its heading, the
//!   distance D = ∫ max(0, v₀ + aτ) dτ over [0, H]; the box is the segment's
//!   box grown by the box at that heading with the swept growth.
//! - CTRA target turning: the disc of radius D about its centre, grown by
//!   the circumscribed radius of its grown box.
//! - Trajectory: the box of all its points (linear interpolation and the
//!   held ends stay inside), grown by the circumscribed radius of its grown
//!   box (speed and turn rate of the segments, `heading_aligned` false).
//!
//! Anything not finite: no proof (`false`).

use crate::limits::MAX_FINE_SAMPLES;
use crate::math::{abs, ceil, floor, hypot, sin_cos, to_f64};
use crate::road::sinc;
use crate::target::{Prediction, TargetSet, TrackedTarget};
use crate::trigger::ttc_horizon_s;
use crate::tuning::Tuning;
use crate::vehicle::Vehicle;

/// Separation the two boxes must exceed, m: covers the rounding of the
/// path integration and the pair tests' no-false-negative band (1e-9 m)
/// many times over.
pub const GATE_SLACK_M: f64 = 0.01;

/// The ego's motion for [`no_threat`], in the road-aligned frame at now
/// (the frame of the targets).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct GateEgo {
    /// Speed, m/s.
    pub speed_mps: f64,
    /// Yaw rate, rad/s.
    pub yaw_rate_radps: f64,
    /// Heading relative to the road, rad.
    pub heading_rad: f64,
    /// Left limit of the drivable space, m (the evasion corridor).
    pub left_limit_m: f64,
    /// Right limit of the drivable space, m.
    pub right_limit_m: f64,
}

/// An axis-aligned box, m.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Aabb {
    x_lo: f64,
    x_hi: f64,
    y_lo: f64,
    y_hi: f64,
}

impl Aabb {
    const fn point(x: f64, y: f64) -> Self {
        Self {
            x_lo: x,
            x_hi: x,
            y_lo: y,
            y_hi: y,
        }
    }

    fn include(&mut self, x: f64, y: f64) {
        self.x_lo = self.x_lo.min(x);
        self.x_hi = self.x_hi.max(x);
        self.y_lo = self.y_lo.min(y);
        self.y_hi = self.y_hi.max(y);
    }

    fn grown(self, ex: f64, ey: f64) -> Self {
        Self {
            x_lo: self.x_lo - ex,
            x_hi: self.x_hi + ex,
            y_lo: self.y_lo - ey,
            y_hi: self.y_hi + ey,
        }
    }

    /// Separated by more than `slack` along x or y (false for NaN).
    fn separated(&self, other: &Self, slack: f64) -> bool {
        other.x_lo - self.x_hi > slack
            || self.x_lo - other.x_hi > slack
            || other.y_lo - self.y_hi > slack
            || self.y_lo - other.y_hi > slack
    }
}

/// Swept growth (longitudinal, lateral) of a body with arms `l`, `b` moving
/// at `v` with yaw rate `w` over ±`h` ([`crate::collision::swept_body`]).
fn growth(v: f64, w: f64, l: f64, b: f64, h: f64, heading_aligned: bool) -> (f64, f64) {
    let dpsi = w * h;
    let long = v * h + b * dpsi + 0.5 * l * dpsi * dpsi;
    let lat_translation = if heading_aligned {
        0.5 * v * w * h * h
    } else {
        v * h
    };
    (long, lat_translation + l * dpsi + 0.5 * b * dpsi * dpsi)
}

/// Point of the arc from the origin, heading `psi`, curvature `rho`, at arc
/// length `s` (chord form, no division by ρ).
fn arc_point(psi: f64, rho: f64, s: f64) -> (f64, f64) {
    let half = 0.5 * rho * s;
    let chord = s * sinc(half);
    let (sn, cs) = sin_cos(psi + half);
    (chord * cs, chord * sn)
}

/// The half window bound of every check of the TTC, s.
fn half_window_s(tuning: &Tuning, horizon_s: f64) -> f64 {
    tuning.coarse_dt_s.max(tuning.fine_dt_s)
        + horizon_s / to_f64(MAX_FINE_SAMPLES.saturating_sub(1))
}

/// The box of every grown ego box of the no-intervention paths (module
/// docs), widened laterally to the corridor; `None` when not finite.
fn ego_box(vehicle: &Vehicle, tuning: &Tuning, ego: &GateEgo, horizon_s: f64) -> Option<Aabb> {
    let v0 = if ego.speed_mps > 0.0 {
        ego.speed_mps
    } else {
        0.0
    };
    let v_ref = if v0 > tuning.min_speed_mps {
        v0
    } else {
        tuning.min_speed_mps
    };
    let rho = ego.yaw_rate_radps / v_ref;
    let psi = ego.heading_rad;
    let s_max = v_ref * horizon_s;
    let turn = rho * s_max;
    if !(turn.is_finite() && psi.is_finite() && s_max.is_finite()) {
        return None;
    }
    let quarter = 0.5 * core::f64::consts::PI;
    let (end_x, end_y) = arc_point(psi, rho, s_max);
    let mut arc = Aabb::point(0.0, 0.0);
    arc.include(end_x, end_y);
    // |sin| and |cos| of the heading over the arc, at most.
    let (mut sin_max, mut cos_max) = {
        let (s0, c0) = sin_cos(psi);
        let (s1, c1) = sin_cos(psi + turn);
        (abs(s0).max(abs(s1)), abs(c0).max(abs(c1)))
    };
    if abs(turn) >= quarter {
        arc = Aabb {
            x_lo: -s_max,
            x_hi: s_max,
            y_lo: -s_max,
            y_hi: s_max,
        };
        sin_max = 1.0;
        cos_max = 1.0;
    } else {
        // At most one multiple of π/2 inside a heading range shorter than π/2.
        let (lo, hi) = if turn > 0.0 {
            (psi, psi + turn)
        } else {
            (psi + turn, psi)
        };
        let k = ceil(lo / quarter);
        let critical = k * quarter;
        if critical > lo && critical < hi && rho != 0.0 {
            let (x, y) = arc_point(psi, rho, (critical - psi) / rho);
            arc.include(x, y);
            if floor(0.5 * k) * 2.0 == k {
                cos_max = 1.0;
            } else {
                sin_max = 1.0;
            }
        }
    }
    let margin = tuning.safety_margin_m;
    let arm_long =
        (vehicle.cog_to_front_bumper_m() + margin).max(margin - vehicle.cog_to_rear_bumper_m());
    let arm_lat = 0.5 * vehicle.width_m + margin;
    let h = half_window_s(tuning, horizon_s);
    let (g_long, g_lat) = growth(v_ref, v_ref * abs(rho), arm_long, arm_lat, h, true);
    let (a, b) = (arm_long + g_long, arm_lat + g_lat);
    let ex = cos_max * a + sin_max * b;
    let ey = sin_max * a + cos_max * b;
    let corridor = Aabb {
        y_lo: arc.y_lo.min(ego.right_limit_m),
        y_hi: arc.y_hi.max(ego.left_limit_m),
        ..arc
    };
    let out = corridor.grown(ex, ey);
    (out.x_lo.is_finite() && out.x_hi.is_finite() && out.y_lo.is_finite() && out.y_hi.is_finite())
        .then_some(out)
}

/// The box of every grown box of `tracked` over prediction times [0, H]
/// (module docs).
fn target_box(tracked: &TrackedTarget, horizon_s: f64, h: f64) -> Aabb {
    let t = tracked.target();
    let (hl, hw) = (0.5 * t.length_m, 0.5 * t.width_m);
    let bound = tracked.motion_bound(0.0, horizon_s + h);
    let (v, w) = (bound.speed_mps, bound.yaw_rate_radps);
    let (g_long, g_lat) = growth(v, w, hl, hw, h, bound.heading_aligned);
    match tracked.prediction() {
        Prediction::Ctra => {
            // Distance along the path over [0, H]: the speed is linear until
            // it reaches 0, then held.
            let (v0, acc) = (t.speed_mps, t.accel_mps2);
            let moving_s = match t.stop_time_s() {
                Some(stop) if stop < horizon_s => stop,
                _ => horizon_s,
            };
            let distance = v0 * moving_s + 0.5 * acc * moving_s * moving_s;
            let distance = if distance > 0.0 { distance } else { 0.0 };
            let stopped = t.stop_time_s().is_some_and(|stop| !(stop > 0.0));
            if t.yaw_rate_radps == 0.0 || stopped {
                let (sn, cs) = tracked.heading_sin_cos();
                let mut path = Aabb::point(t.x_m, t.y_m);
                path.include(t.x_m + cs * distance, t.y_m + sn * distance);
                let (a, b) = (hl + g_long, hw + g_lat);
                path.grown(abs(cs) * a + abs(sn) * b, abs(sn) * a + abs(cs) * b)
            } else {
                let r = distance + hypot(hl, hw) + g_long + g_lat;
                Aabb::point(t.x_m, t.y_m).grown(r, r)
            }
        }
        Prediction::Trajectory(trajectory) => {
            let mut path = Aabb::point(t.x_m, t.y_m);
            if let Some(first) = trajectory.points().first() {
                path = Aabb::point(first.x_m, first.y_m);
            }
            for p in trajectory.points() {
                path.include(p.x_m, p.y_m);
            }
            let r = hypot(hl, hw) + g_long + g_lat;
            path.grown(r, r)
        }
    }
}

/// `true` when no target of `targets` can touch the ego's no-intervention
/// prediction (nor enter the corridor box) within the TTC horizon: the TTC,
/// also at the floor speed, is then +∞ (module docs). `false` whenever the
/// proof fails, including for any non-finite input. An empty set is `true`.
#[must_use]
pub fn no_threat(vehicle: &Vehicle, tuning: &Tuning, ego: &GateEgo, targets: &TargetSet) -> bool {
    if targets.is_empty() {
        return true;
    }
    let horizon_s = ttc_horizon_s(tuning);
    let Some(ego_box) = ego_box(vehicle, tuning, ego, horizon_s) else {
        return false;
    };
    let h = half_window_s(tuning, horizon_s);
    targets
        .iter()
        .all(|tracked| ego_box.separated(&target_box(tracked, horizon_s, h), GATE_SLACK_M))
}

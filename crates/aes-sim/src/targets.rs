//! Motion of the scenario's targets (ground truth).
//!
//! A target moves in road coordinates: arc length s, lateral offset d,
//! heading θ relative to the road tangent and speed v, with
//!
//! ṡ = v·cos θ / (1 − κ·d),   ḋ = v·sin θ,
//!
//! so on a curved road a target with θ = 0 follows its lane and one with
//! θ = π/2 crosses straight over it. Its world heading is κ·s + θ and its
//! velocity over ground is v·(cos(κs + θ), sin(κs + θ)). Explicit Euler at
//! the plant step (exact for straight motion on a straight road).
//!
//! Before its `start` trigger a target stands still; afterwards its speed
//! approaches the commanded speed at `accel_mps2` (or jumps to it). With
//! waypoints it heads for each in turn and stops at the last; a change's
//! heading applies once no waypoint is left. Each change fires once.

use aes_core::geometry::Obb;
use aes_core::math::{atan2, hypot, sin_cos};
use aes_core::road::{from_road, RoadPoint};

use crate::scenario::{TargetSpec, Trigger};

/// Whether `trigger` holds at time `t_s` with the ego `ego_gap_m` from the
/// target (see [`Trigger::ego_gap_m`]).
#[must_use]
pub fn trigger_fired(trigger: &Trigger, t_s: f64, ego_gap_m: f64) -> bool {
    match (trigger.time_s, trigger.ego_gap_m) {
        (Some(t), _) => t_s >= t,
        (None, Some(g)) => ego_gap_m <= g,
        (None, None) => true,
    }
}

/// The moving state of one target.
#[derive(Clone, Debug, PartialEq)]
pub struct TargetMotion {
    /// Arc length of the centre, m.
    pub s_m: f64,
    /// Lateral offset of the centre, m.
    pub d_m: f64,
    /// Heading relative to the road, rad.
    pub heading_rad: f64,
    /// Current speed, m/s.
    pub speed_mps: f64,
    /// Commanded speed, m/s.
    pub commanded_speed_mps: f64,
    /// Rate of speed changes, m/s² (`None`: instantaneous).
    pub accel_mps2: Option<f64>,
    /// Whether the start trigger has fired.
    pub started: bool,
    /// Whether the sensor may report it (its `hidden_until` has fired).
    pub revealed: bool,
    /// Index of the next waypoint.
    pub next_waypoint: usize,
    /// Length along the heading, m.
    pub length_m: f64,
    /// Width, m.
    pub width_m: f64,
    fired: Vec<bool>,
}

/// A target's ground truth in the world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetPose {
    /// Centre X, m.
    pub x_m: f64,
    /// Centre Y, m.
    pub y_m: f64,
    /// World heading, rad.
    pub heading_rad: f64,
    /// Velocity over ground, X component, m/s.
    pub vx_mps: f64,
    /// Velocity over ground, Y component, m/s.
    pub vy_mps: f64,
    /// Length, m.
    pub length_m: f64,
    /// Width, m.
    pub width_m: f64,
}

impl TargetPose {
    /// The target's box.
    #[must_use]
    pub fn obb(&self) -> Obb {
        Obb::from_validated(
            self.x_m,
            self.y_m,
            self.heading_rad,
            0.5 * self.length_m,
            0.5 * self.width_m,
        )
    }
}

impl TargetMotion {
    /// The state at t = 0 of a (validated) spec.
    #[must_use]
    pub fn new(spec: &TargetSpec) -> Self {
        let (length_m, width_m) = spec.size_m();
        Self {
            s_m: spec.s_m,
            d_m: spec.d_m,
            heading_rad: spec.heading_rad,
            speed_mps: 0.0,
            commanded_speed_mps: spec.speed_mps,
            accel_mps2: spec.accel_mps2,
            started: false,
            revealed: spec.hidden_until.is_none(),
            next_waypoint: 0,
            length_m,
            width_m,
            fired: vec![false; spec.changes.len()],
        }
    }

    /// Fires the triggers that hold now (start, reveal, changes). Call once
    /// per plant step before [`Self::advance`].
    pub fn update_triggers(&mut self, spec: &TargetSpec, t_s: f64, ego_gap_m: f64) {
        if !self.started {
            let go = spec
                .start
                .as_ref()
                .is_none_or(|tr| trigger_fired(tr, t_s, ego_gap_m));
            if go {
                self.started = true;
                if self.accel_mps2.is_none() {
                    self.speed_mps = self.commanded_speed_mps;
                }
            }
        }
        if !self.revealed {
            if let Some(tr) = &spec.hidden_until {
                self.revealed = trigger_fired(tr, t_s, ego_gap_m);
            }
        }
        for (change, fired) in spec.changes.iter().zip(self.fired.iter_mut()) {
            if *fired || !trigger_fired(&change.at, t_s, ego_gap_m) {
                continue;
            }
            *fired = true;
            if let Some(a) = change.accel_mps2 {
                self.accel_mps2 = Some(a);
            }
            if let Some(h) = change.heading_rad {
                self.heading_rad = h;
            }
            if let Some(v) = change.speed_mps {
                self.commanded_speed_mps = v;
                if self.accel_mps2.is_none() && self.started {
                    self.speed_mps = v;
                }
            }
        }
    }

    /// Advances the motion by `dt_s` on a road of curvature κ.
    pub fn advance(&mut self, spec: &TargetSpec, road_curvature_per_m: f64, dt_s: f64) {
        if !self.started {
            return;
        }
        // Speed towards the command.
        match self.accel_mps2 {
            Some(a) => {
                let dv = self.commanded_speed_mps - self.speed_mps;
                let step = a * dt_s;
                self.speed_mps += aes_core::math::clamp(dv, -step, step);
            }
            None => self.speed_mps = self.commanded_speed_mps,
        }
        let metric = 1.0 - road_curvature_per_m * self.d_m;
        let metric = if metric > 0.05 { metric } else { 0.05 };
        // Waypoints steer the heading and end the walk.
        if let Some([ws, wd]) = spec.waypoints.get(self.next_waypoint).copied() {
            let ds = (ws - self.s_m) * metric;
            let dd = wd - self.d_m;
            let remaining = hypot(ds, dd);
            if remaining <= self.speed_mps * dt_s || remaining < 1e-9 {
                self.s_m = ws;
                self.d_m = wd;
                self.next_waypoint = self.next_waypoint.saturating_add(1);
                if self.next_waypoint >= spec.waypoints.len() {
                    self.speed_mps = 0.0;
                    self.commanded_speed_mps = 0.0;
                }
                return;
            }
            self.heading_rad = atan2(dd, ds);
        }
        let (sin_h, cos_h) = sin_cos(self.heading_rad);
        self.s_m += self.speed_mps * cos_h / metric * dt_s;
        self.d_m += self.speed_mps * sin_h * dt_s;
    }

    /// World pose and velocity on a road of curvature κ.
    #[must_use]
    pub fn pose(&self, road_curvature_per_m: f64) -> TargetPose {
        let (x, y) = from_road(
            RoadPoint {
                s_m: self.s_m,
                d_m: self.d_m,
            },
            road_curvature_per_m,
        );
        let heading = road_curvature_per_m * self.s_m + self.heading_rad;
        let (sin_h, cos_h) = sin_cos(heading);
        TargetPose {
            x_m: x,
            y_m: y,
            heading_rad: heading,
            vx_mps: self.speed_mps * cos_h,
            vy_mps: self.speed_mps * sin_h,
            length_m: self.length_m,
            width_m: self.width_m,
        }
    }
}

/// Longitudinal gap along the road from the ego's front bumper to a point at
/// arc length `target_s_m`, m: s_target − s_ego − (CoG to front bumper).
#[must_use]
pub fn ego_gap_m(target_s_m: f64, ego_s_m: f64, cog_to_front_bumper_m: f64) -> f64 {
    target_s_m - ego_s_m - cog_to_front_bumper_m
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::{Change, TargetKind};

    fn walker() -> TargetSpec {
        TargetSpec {
            label: "p".into(),
            kind: TargetKind::Pedestrian,
            s_m: 40.0,
            d_m: -3.0,
            heading_rad: core::f64::consts::FRAC_PI_2,
            speed_mps: 1.0,
            accel_mps2: None,
            length_m: None,
            width_m: None,
            start: Some(Trigger {
                time_s: None,
                ego_gap_m: Some(20.0),
            }),
            hidden_until: None,
            waypoints: vec![],
            changes: vec![Change {
                at: Trigger {
                    time_s: Some(3.0),
                    ego_gap_m: None,
                },
                speed_mps: Some(0.0),
                heading_rad: None,
                accel_mps2: None,
            }],
        }
    }

    #[test]
    fn waits_for_its_trigger_walks_then_stops_on_the_change() {
        let spec = walker();
        let mut m = TargetMotion::new(&spec);
        let dt = 0.001;
        let mut t = 0.0;
        // Ego far away: no motion.
        for _ in 0..1000 {
            m.update_triggers(&spec, t, 30.0);
            m.advance(&spec, 0.0, dt);
            t += dt;
        }
        assert!((m.d_m + 3.0).abs() < 1e-12);
        // Ego within 20 m: walks at 1 m/s across the road.
        for _ in 0..1000 {
            m.update_triggers(&spec, t, 15.0);
            m.advance(&spec, 0.0, dt);
            t += dt;
        }
        assert!((m.d_m + 2.0).abs() < 1e-9, "{}", m.d_m);
        assert!((m.s_m - 40.0).abs() < 1e-9);
        // t ≥ 3 s: stops.
        for _ in 0..2000 {
            m.update_triggers(&spec, t, 15.0);
            m.advance(&spec, 0.0, dt);
            t += dt;
        }
        assert!((m.d_m + 1.0).abs() < 2e-3, "{}", m.d_m);
        assert_eq!(m.speed_mps, 0.0);
    }

    #[test]
    fn waypoints_end_the_walk_and_curved_roads_are_followed() {
        let mut spec = walker();
        spec.start = None;
        spec.changes.clear();
        spec.waypoints = vec![[40.0, -2.0]];
        let mut m = TargetMotion::new(&spec);
        for k in 0..3000 {
            m.update_triggers(&spec, f64::from(k) * 0.001, 100.0);
            m.advance(&spec, 0.0, 0.001);
        }
        assert!((m.d_m + 2.0).abs() < 1e-12 && m.speed_mps == 0.0);
        // A car driving its lane on a curved road keeps its offset.
        let mut car = walker();
        car.kind = TargetKind::Vehicle;
        car.heading_rad = 0.0;
        car.speed_mps = 10.0;
        car.start = None;
        car.changes.clear();
        car.d_m = 1.0;
        let mut m = TargetMotion::new(&car);
        for k in 0..5000 {
            m.update_triggers(&car, f64::from(k) * 0.001, 100.0);
            m.advance(&car, 0.01, 0.001);
        }
        assert!((m.d_m - 1.0).abs() < 1e-12);
        // 50 m travelled at offset d: Δs = 50/(1 − κd).
        assert!((m.s_m - 40.0 - 50.0 / 0.99).abs() < 1e-6, "{}", m.s_m);
        let p = m.pose(0.01);
        assert!((p.heading_rad - 0.01 * m.s_m).abs() < 1e-12);
    }
}

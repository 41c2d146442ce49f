//! Ground truth tracked at every plant step: the first contact, the
//! closest distances to targets and obstacles, and the extrema of the
//! summary (lateral acceleration, deceleration, yaw rate, road-wheel
//! angle, road departure).

use aes_core::geometry::Obb;
use aes_core::math::{abs, hypot, sin_cos};
use aes_core::road::to_road;
use aes_core::Vehicle;

use super::Simulation;
use crate::geometry::{obb_distance_m, obb_intersects};
use crate::perception::Pose;
use crate::plant::double_track::DoubleTrack;
use crate::results::Collision;

/// The ego body box (vehicle length × width, centred at the body centre).
#[must_use]
pub fn ego_body_obb(vehicle: &Vehicle, pose: &Pose) -> Obb {
    let (s, c) = sin_cos(pose.yaw_rad);
    let off = vehicle.body_center_offset_m();
    Obb::from_validated(
        pose.x_m + c * off,
        pose.y_m + s * off,
        pose.yaw_rad,
        0.5 * vehicle.length_m,
        0.5 * vehicle.width_m,
    )
}

/// Running extrema for the summary.
#[derive(Clone, Debug)]
pub(super) struct Tracker {
    pub(super) collision: Option<Collision>,
    pub(super) min_target: Vec<f64>,
    pub(super) min_obstacle: f64,
    pub(super) max_ay: f64,
    pub(super) max_decel: f64,
    pub(super) max_yaw_rate: f64,
    pub(super) max_delta: f64,
    pub(super) max_departure: f64,
    pub(super) activation_s: Option<f64>,
}

impl Tracker {
    /// Nothing seen yet, for `targets` targets.
    pub(super) fn new(targets: usize) -> Self {
        Self {
            collision: None,
            min_target: vec![f64::INFINITY; targets],
            min_obstacle: f64::INFINITY,
            max_ay: 0.0,
            max_decel: 0.0,
            max_yaw_rate: 0.0,
            max_delta: 0.0,
            max_departure: 0.0,
            activation_s: None,
        }
    }
}

/// Margin by which a target's circumscribed-circle gap must exceed the
/// closest distance so far before [`Simulation::track`] skips its exact
/// distance, m.
pub(super) const FAR_GAP_M: f64 = 1e-6;

impl Simulation {
    /// Collision, distances and extrema at time `t_s` (every plant step).
    pub(super) fn track(&mut self, t_s: f64) {
        let vehicle = &self.scenario.ego.vehicle;
        let pose = self.ego_pose();
        let body = ego_body_obb(vehicle, &pose);
        let k = self.scenario.road.curvature_per_m;
        let (evx, evy) = DoubleTrack::world_velocity_mps(&self.state.body);
        let body_radius_m = body.circumscribed_radius_m();
        let mut hit: Option<Collision> = None;
        for ((m, spec), min) in self
            .motions
            .iter()
            .zip(&self.scenario.targets)
            .zip(self.tracker.min_target.iter_mut())
        {
            let p = m.pose(k);
            let ob = p.obb();
            // The circumscribed circles bound the distance from below: a
            // target provably farther than the closest distance so far (by
            // 1 µm, far above rounding) changes neither the minimum nor the
            // contact check, so its exact distance is not needed.
            let gap = hypot(
                ob.center_x_m - body.center_x_m,
                ob.center_y_m - body.center_y_m,
            ) - ob.circumscribed_radius_m()
                - body_radius_m;
            if gap > *min + FAR_GAP_M {
                continue;
            }
            let d = obb_distance_m(&body, &ob);
            if d < *min {
                *min = d;
            }
            if hit.is_none() && obb_intersects(&body, &ob) {
                hit = Some(Collision {
                    time_s: t_s,
                    with: spec.label.clone(),
                    ego_speed_mps: self.state.body.speed_mps(),
                    relative_speed_mps: aes_core::math::hypot(evx - p.vx_mps, evy - p.vy_mps),
                });
            }
        }
        for (o, spec) in self.obstacles.iter().zip(&self.scenario.obstacles) {
            let d = obb_distance_m(&body, &o.obb);
            if d < self.tracker.min_obstacle {
                self.tracker.min_obstacle = d;
            }
            if hit.is_none() && obb_intersects(&body, &o.obb) {
                hit = Some(Collision {
                    time_s: t_s,
                    with: spec.label.clone(),
                    ego_speed_mps: self.state.body.speed_mps(),
                    relative_speed_mps: self.state.body.speed_mps(),
                });
            }
        }
        if self.tracker.collision.is_none() {
            self.tracker.collision = hit;
        }
        let road = &self.scenario.road;
        for (x, y) in body.corners() {
            let rp = to_road(x, y, k);
            let out = (rp.d_m - road.left_edge_m).max(road.right_edge_m - rp.d_m);
            if out > self.tracker.max_departure {
                self.tracker.max_departure = out;
            }
        }
        let t = &mut self.tracker;
        t.max_ay = t.max_ay.max(abs(self.outputs.lateral_accel_mps2));
        t.max_decel = t.max_decel.max(-self.outputs.longitudinal_accel_mps2);
        t.max_yaw_rate = t.max_yaw_rate.max(abs(self.state.body.yaw_rate_radps));
        t.max_delta = t.max_delta.max(abs(self.state.road_wheel_angle_rad));
    }
}

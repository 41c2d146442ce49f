//! The simulated driver's lane keeping (`[driver] mode = "lane_keeping"`).
//!
//! The open-loop driver (a constant steering-wheel angle or a profile,
//! [`crate::scenario::Driver::steering_wheel_angle_at`]) drives off a curved
//! road unless the scenario's author tunes its angle. The lane-keeping
//! driver follows a lane instead: a pure-pursuit law on the lane's centre
//! line with the steady-state curve angle as feedforward and a slow trim.
//!
//! # Law (once per controller cycle, from the true state)
//! - **Preview point.** The point of the followed line d = d_ref (a circle
//!   concentric with the road's reference line, curvature κ/(1 − κ·d_ref))
//!   an arc L_p = max([`MIN_PREVIEW_DISTANCE_M`], v_x·T_p) ahead of the
//!   CoG's road position (T_p = `driver.preview_time_s`).
//! - **Pure pursuit.** With (x_p, y_p) that point in the frame of the CoG's
//!   velocity (the course: heading plus side-slip angle atan2(v_y, v_x)),
//!   the curvature of the circle through the CoG tangent to its velocity and
//!   through the point is κ_pp = 2·y_p/(x_p² + y_p²). On the lane's circle
//!   itself κ_pp is the lane's curvature exactly, whatever L_p (the
//!   feedforward). Off it, linearised: κ_pp ≈ κ_lane − 2·e/L_p² − 2·ψ_e/L_p
//!   (e the lateral error, ψ_e the course error), which with ė = v·ψ_e gives
//!   ë + (2v/L_p)·ė + (2v²/L_p²)·e = 0: natural frequency √2/T_p, damping
//!   ratio 1/√2 at every speed.
//! - **Road-wheel angle** δ = (l + K_us·v_x²)·(κ_pp + κ_trim), the linear
//!   single-track steady state (l the wheelbase, K_us the understeer
//!   gradient of the ego's `Vehicle`), clamped to the vehicle's angle limit.
//! - **Trim.** The double-track car with Magic Formula tyres and load
//!   transfer does not turn exactly as the linear model says (near the grip
//!   limit it understeers more); a pure pursuit alone then settles off the
//!   lane by e ≈ κ·ε·L_p²/2 (ε the relative curvature shortfall: 0.9 m at
//!   κ = 0.03 1/m, ε = 0.1, L_p = 25 m). The trim integrates the curvature
//!   shortfall: κ̇_trim = [`TRIM_GAIN_PER_S`]·(κ_pp − r/v_x), so that in a
//!   steady state the car turns at exactly κ_pp and sits on the lane (time
//!   constant 1 s, below the pursuit's √2/T_p). It holds while the AES
//!   steers, below [`TRIM_MIN_SPEED_MPS`] and while the angle is clamped
//!   (anti-windup), and stays within ±[`MAX_TRIM_PER_M`].
//!
//! # The AES and the driver
//! While the AES steers, its command replaces the driver's (the runner);
//! each such cycle the driver re-targets the lane the ego is in (the lane
//! centre d_ref + n·w nearest the CoG, n whole, w the road's lane width,
//! kept on the road), so that after the hand-back it keeps the lane the
//! evasion ended in instead of steering back towards the obstacle.

use aes_core::math::{abs, atan2, clamp, sin_cos};
use aes_core::road::{from_road, to_road, RoadPoint};

use crate::plant::double_track::DoubleTrackState;
use crate::scenario::Scenario;

/// Lowest controller rate the lane-keeping driver is accepted at, Hz (it
/// steers at the controller cycle; its pursuit loop is at most √2 rad/s).
pub const MIN_LANE_KEEPING_RATE_HZ: f64 = 20.0;

/// Shortest preview distance, m (at low speed).
pub const MIN_PREVIEW_DISTANCE_M: f64 = 5.0;

/// Gain of the curvature trim, 1/s.
pub const TRIM_GAIN_PER_S: f64 = 1.0;

/// Largest |curvature trim|, 1/m.
pub const MAX_TRIM_PER_M: f64 = 0.05;

/// Below this speed the trim holds, m/s (r/v is meaningless at rest).
pub const TRIM_MIN_SPEED_MPS: f64 = 2.0;

/// The lane-keeping driver (module docs): configuration and its two states
/// (the followed offset and the trim).
#[derive(Clone, Debug, PartialEq)]
pub struct LaneKeeper {
    preview_time_s: f64,
    wheelbase_m: f64,
    understeer_gradient_rad_per_mps2: f64,
    max_road_wheel_angle_rad: f64,
    road_curvature_per_m: f64,
    left_edge_m: f64,
    right_edge_m: f64,
    lane_width_m: f64,
    /// The offset of the first followed lane: origin of the lane grid, m.
    lane_origin_m: f64,
    /// The offset d followed now, m.
    lane_offset_m: f64,
    /// The curvature trim κ_trim, 1/m.
    trim_per_m: f64,
}

impl LaneKeeper {
    /// The driver of `scenario` (its `[driver]`, road and ego vehicle), the
    /// trim at 0.
    #[must_use]
    pub fn new(scenario: &Scenario) -> Self {
        let v = &scenario.ego.vehicle;
        let offset = scenario
            .driver
            .lane_offset_m
            .unwrap_or(scenario.ego.lateral_offset_m);
        Self {
            preview_time_s: scenario.driver.preview_time_s,
            wheelbase_m: v.wheelbase_m(),
            understeer_gradient_rad_per_mps2: v.understeer_gradient_rad_per_mps2(),
            max_road_wheel_angle_rad: v.max_road_wheel_angle_rad,
            road_curvature_per_m: scenario.road.curvature_per_m,
            left_edge_m: scenario.road.left_edge_m,
            right_edge_m: scenario.road.right_edge_m,
            lane_width_m: scenario.road.lane_width_m,
            lane_origin_m: offset,
            lane_offset_m: offset,
            trim_per_m: 0.0,
        }
    }

    /// The offset d followed now, m.
    #[must_use]
    pub fn lane_offset_m(&self) -> f64 {
        self.lane_offset_m
    }

    /// The curvature trim κ_trim, 1/m.
    #[must_use]
    pub fn trim_per_m(&self) -> f64 {
        self.trim_per_m
    }

    /// Pure-pursuit curvature κ_pp towards the preview point, 1/m (module
    /// docs).
    #[must_use]
    pub fn pursuit_curvature_per_m(&self, body: &DoubleTrackState) -> f64 {
        let k = self.road_curvature_per_m;
        let vx = if body.vx_mps > 0.0 { body.vx_mps } else { 0.0 };
        let preview = (vx * self.preview_time_s).max(MIN_PREVIEW_DISTANCE_M);
        let here = to_road(body.x_m, body.y_m, k);
        // Arc L_p along the followed line: L_p/(1 − κ·d_ref) along the
        // reference line (the metric floored where the road is not a road).
        let metric = (1.0 - k * self.lane_offset_m).max(0.05);
        let (px, py) = from_road(
            RoadPoint {
                s_m: here.s_m + preview / metric,
                d_m: self.lane_offset_m,
            },
            k,
        );
        let slip = if vx > 1.0 {
            atan2(body.vy_mps, vx)
        } else {
            0.0
        };
        let (s, c) = sin_cos(body.yaw_rad + slip);
        let (dx, dy) = (px - body.x_m, py - body.y_m);
        let (xl, yl) = (c * dx + s * dy, -s * dx + c * dy);
        let r2 = xl * xl + yl * yl;
        if r2 > 1e-6 {
            2.0 * yl / r2
        } else {
            0.0
        }
    }

    /// Factor l + K_us·v_x² from path curvature to road-wheel angle at the
    /// body's speed, m.
    fn angle_per_curvature_m(&self, body: &DoubleTrackState) -> f64 {
        let vx = if body.vx_mps > 0.0 { body.vx_mps } else { 0.0 };
        self.wheelbase_m + self.understeer_gradient_rad_per_mps2 * vx * vx
    }

    /// The road-wheel angle before the limit, rad.
    fn unclamped_angle_rad(&self, body: &DoubleTrackState) -> f64 {
        self.angle_per_curvature_m(body) * (self.pursuit_curvature_per_m(body) + self.trim_per_m)
    }

    /// The road-wheel angle the driver asks for now, rad (module docs).
    #[must_use]
    pub fn road_wheel_angle_rad(&self, body: &DoubleTrackState) -> f64 {
        let m = self.max_road_wheel_angle_rad;
        let delta = self.unclamped_angle_rad(body);
        if delta.is_finite() {
            clamp(delta, -m, m)
        } else {
            0.0
        }
    }

    /// Sets the trim so that the driver asks for `road_wheel_angle_rad`
    /// now (a bumpless start from a steady cornering state).
    pub fn start_at(&mut self, body: &DoubleTrackState, road_wheel_angle_rad: f64) {
        let factor = self.angle_per_curvature_m(body);
        if factor > 0.0 {
            let trim = road_wheel_angle_rad / factor - self.pursuit_curvature_per_m(body);
            if trim.is_finite() {
                self.trim_per_m = clamp(trim, -MAX_TRIM_PER_M, MAX_TRIM_PER_M);
            }
        }
    }

    /// One cycle of the trim, `dt_s` long (module docs).
    pub fn integrate(&mut self, body: &DoubleTrackState, dt_s: f64) {
        if !(body.vx_mps > TRIM_MIN_SPEED_MPS) {
            return;
        }
        let shortfall = self.pursuit_curvature_per_m(body) - body.yaw_rate_radps / body.vx_mps;
        let delta = self.unclamped_angle_rad(body);
        // Anti-windup: no growth while the angle is at its limit.
        if abs(delta) >= self.max_road_wheel_angle_rad && shortfall * delta > 0.0 {
            return;
        }
        let trim = self.trim_per_m + TRIM_GAIN_PER_S * dt_s * shortfall;
        if trim.is_finite() {
            self.trim_per_m = clamp(trim, -MAX_TRIM_PER_M, MAX_TRIM_PER_M);
        }
    }

    /// Follows the lane the CoG is in at offset `d_m`: the lane centre
    /// d_0 + n·w nearest it (d_0 the first followed offset, w the lane
    /// width), moved by one lane towards the road when its lane is not
    /// wholly on the road, and kept between the road edges.
    pub fn follow_lane_at(&mut self, d_m: f64) {
        let w = self.lane_width_m;
        if !(w > 0.0 && d_m.is_finite()) {
            return;
        }
        let n = libm::round((d_m - self.lane_origin_m) / w);
        let mut centre = self.lane_origin_m + n * w;
        if centre + 0.5 * w > self.left_edge_m {
            centre -= w;
        }
        if centre - 0.5 * w < self.right_edge_m {
            centre += w;
        }
        self.lane_offset_m = clamp(centre, self.right_edge_m, self.left_edge_m);
    }
}

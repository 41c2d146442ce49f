//! The world of the closed-loop tests and the benches: walkers moving with
//! constant velocity in the world (odometry) frame, the straight test road,
//! and the conversion of what is in the world into the targets the AES sees
//! in its vehicle frame (ISO 8855: x forward, y left).

use aes_core::aes::EgoState;
use aes_core::drivable::DrivableSpace;
use aes_core::math;
use aes_core::target::{Target, TargetKind};
use aes_core::AesError;

/// Side length of the square footprint of a pedestrian (and of the small
/// static objects of the benches), m.
pub const SMALL_TARGET_SIZE_M: f64 = 0.5;

/// A pedestrian (or other small object) moving with constant velocity in
/// the world frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Walker {
    /// Position x, m.
    pub x_m: f64,
    /// Position y, m.
    pub y_m: f64,
    /// Velocity along x, m/s.
    pub vx_mps: f64,
    /// Velocity along y, m/s.
    pub vy_mps: f64,
}

impl Walker {
    /// Standing at (`x_m`, `y_m`).
    #[must_use]
    pub fn standing(x_m: f64, y_m: f64) -> Self {
        Self {
            x_m,
            y_m,
            vx_mps: 0.0,
            vy_mps: 0.0,
        }
    }

    /// The base case of the closed-loop tests: standing in the ego lane
    /// 45 m ahead of an ego at the origin (at 20 m/s it is warned, then
    /// evaded to the left).
    #[must_use]
    pub fn standing_pedestrian() -> Self {
        Self::standing(45.0, 0.0)
    }

    /// Moves on by `dt_s`.
    pub fn advance(&mut self, dt_s: f64) {
        self.x_m += self.vx_mps * dt_s;
        self.y_m += self.vy_mps * dt_s;
    }

    /// The walker as the AES at `ego` sees it: a [`small_target`] in the
    /// vehicle frame, heading along its velocity, a pedestrian while it
    /// moves and a static object while it stands.
    #[must_use]
    pub fn seen_from(&self, ego: &EgoState) -> Target {
        let (x_m, y_m) = vehicle_from_world(ego, self.x_m, self.y_m);
        let (s, c) = math::sin_cos(ego.heading_rad);
        let (vx, vy) = (
            c * self.vx_mps + s * self.vy_mps,
            -s * self.vx_mps + c * self.vy_mps,
        );
        let speed_mps = math::hypot(vx, vy);
        let moving = speed_mps > 0.0;
        let heading_rad = if moving { math::atan2(vy, vx) } else { 0.0 };
        small_target(x_m, y_m, heading_rad, moving.then_some(speed_mps))
    }
}

/// A point of the world frame in the vehicle frame of `ego`, m.
#[must_use]
pub fn vehicle_from_world(ego: &EgoState, x_m: f64, y_m: f64) -> (f64, f64) {
    let (s, c) = math::sin_cos(ego.heading_rad);
    let (dx, dy) = (x_m - ego.x_m, y_m - ego.y_m);
    (c * dx + s * dy, -s * dx + c * dy)
}

/// A target given in the world frame, in the vehicle frame of `ego`
/// (position and heading; speed, size, yaw rate and kind unchanged).
#[must_use]
pub fn target_in_vehicle_frame(world: &Target, ego: &EgoState) -> Target {
    let (x_m, y_m) = vehicle_from_world(ego, world.x_m, world.y_m);
    Target {
        x_m,
        y_m,
        heading_rad: world.heading_rad - ego.heading_rad,
        ..*world
    }
}

/// A [`SMALL_TARGET_SIZE_M`]-square target: a pedestrian walking at
/// `speed_mps` when that is given, else a static object.
#[must_use]
pub fn small_target(x_m: f64, y_m: f64, heading_rad: f64, speed_mps: Option<f64>) -> Target {
    Target {
        x_m,
        y_m,
        heading_rad,
        speed_mps: speed_mps.unwrap_or(0.0),
        length_m: SMALL_TARGET_SIZE_M,
        width_m: SMALL_TARGET_SIZE_M,
        yaw_rate_radps: 0.0,
        accel_mps2: 0.0,
        kind: if speed_mps.is_some() {
            TargetKind::Pedestrian
        } else {
            TargetKind::Static
        },
    }
}

/// The test road for an ego `ego_y_m` left of the centre of its lane:
/// straight, 3.5 m lanes, the ego lane and one free lane to its left
/// (drivable from 1.75 m right to 5.25 m left of the lane centre), a 0.5 m
/// boundary strip, 80 m ahead; the road frame is re-centred on the ego.
///
/// # Errors
/// [`DrivableSpace::new`]'s, for an ego so far off the road that the band
/// no longer contains it.
pub fn test_road(ego_y_m: f64) -> Result<DrivableSpace, AesError> {
    DrivableSpace::new(5.25 - ego_y_m, -1.75 - ego_y_m, 0.5, 80.0, 0.0)
}

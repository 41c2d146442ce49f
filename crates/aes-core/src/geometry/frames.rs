//! Planar poses and the frame changes of one cycle.
//!
//! Naming: a pose of body B in frame A is also the transform `a_from_b` that
//! maps a point given in B to A (rerun's `world_from_view` convention):
//! `road_from_vehicle` is the ego's pose in the road-aligned frame at now,
//! `odometry_from_path` the pose of a path's frame in the odometry frame,
//! and `path_from_vehicle = frame_from_body(odometry_from_path,
//! odometry_from_vehicle)`.

use crate::math::{sin_cos, wrap_angle};

/// A planar pose: position and heading of the vehicle reference point (CoG).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Pose2 {
    /// x, m.
    pub x_m: f64,
    /// y, m.
    pub y_m: f64,
    /// Heading (yaw) angle, rad, positive to the left.
    pub heading_rad: f64,
}

impl Pose2 {
    /// The point (`x_m`, `y_m`) given in the body frame, in the frame this
    /// pose is given in: (x + cos ψ·x_b − sin ψ·y_b, y + sin ψ·x_b + cos ψ·y_b).
    #[must_use]
    pub fn transform_point(self, x_m: f64, y_m: f64) -> (f64, f64) {
        let (s, c) = sin_cos(self.heading_rad);
        (self.x_m + c * x_m - s * y_m, self.y_m + s * x_m + c * y_m)
    }
}

/// The ego's pose in the road-aligned frame at now ([`crate::road`]): the
/// origin at its CoG, turned by its heading relative to the road.
#[must_use]
pub const fn road_from_vehicle(heading_to_road_rad: f64) -> Pose2 {
    Pose2 {
        x_m: 0.0,
        y_m: 0.0,
        heading_rad: heading_to_road_rad,
    }
}

/// Pose of a body in a frame, both given in a common frame O (the paper's
/// inverse homogeneous transform, `frame_from_o ∘ o_from_body`):
/// `o_from_frame⁻¹ ∘ o_from_body`, heading wrapped to (−π, π].
#[must_use]
pub fn frame_from_body(o_from_frame: Pose2, o_from_body: Pose2) -> Pose2 {
    let (s, c) = sin_cos(o_from_frame.heading_rad);
    let dx = o_from_body.x_m - o_from_frame.x_m;
    let dy = o_from_body.y_m - o_from_frame.y_m;
    Pose2 {
        x_m: c * dx + s * dy,
        y_m: -s * dx + c * dy,
        heading_rad: wrap_angle(o_from_body.heading_rad - o_from_frame.heading_rad),
    }
}

#[cfg(test)]
#[allow(clippy::arithmetic_side_effects)]
mod tests {
    use super::*;

    #[test]
    fn frame_from_body_inverts_transform_point() {
        let frame = Pose2 {
            x_m: 3.0,
            y_m: -2.0,
            heading_rad: 0.7,
        };
        let (x, y) = frame.transform_point(1.5, 0.5);
        let body = Pose2 {
            x_m: x,
            y_m: y,
            heading_rad: 0.7 + 0.2,
        };
        let rel = frame_from_body(frame, body);
        assert!((rel.x_m - 1.5).abs() < 1e-12 && (rel.y_m - 0.5).abs() < 1e-12);
        assert!((rel.heading_rad - 0.2).abs() < 1e-12);
    }
}

//! Planar shapes, poses and frame changes shared by the planner, the
//! drivable-space check, the collision check and the cycle's input
//! conditioning.

mod frames;
mod motion_bound;
mod obb;

pub use frames::{frame_from_body, road_from_vehicle, Pose2};
pub use motion_bound::MotionBound;
pub use obb::Obb;

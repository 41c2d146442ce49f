//! Collision check of paths against predicted targets (paper §IV-C, "four
//! step approach"), one file per query and shape pair:
//!
//! | file | query |
//! |------|-------|
//! | [`intersection_test_obb_obb`] | exact SAT between two boxes (step 4) |
//! | [`intersection_test_circle_circle`] | disc overlap |
//! | [`bounding_circles`] | circumscribed circle and inscribed circle chain (steps 2, 3) |
//! | [`distance_obb_obb`] | exact box–box distance (proximity cost) |
//! | [`four_stage`] | the per-instant decision, steps 2–4 |
//! | [`swept_body`] | growth of a box that covers its motion between samples |
//! | [`swept_ego`] | the ego body along a path: its box, motion bounds, swept box |
//! | [`time_grid`] | the coarse time grid (step 1) |
//! | [`path_check`] | one path against all targets over time (steps 1–4) |
//!
//! **Exact and conservative.** The pair test ([`four_stage::check_pair`]) is
//! exact (to a 1e-9 m no-false-negative tolerance). The check over time is
//! conservative: it samples the path on a coarse grid and grows both boxes by
//! a bound on their motion over half a sample interval, so that the union of
//! the checked boxes covers the swept bodies in continuous time; it can
//! report a collision that a continuous check would not (by at most the
//! growth), never the reverse.

/// Largest |x|, |y| of a box centre that the box queries are specified for,
/// m (the plausibility bound of the batch queries `aes.obb_intersects` /
/// `aes.obb_distance`, which refuse larger values naming the column).
///
/// 1000 km covers any map or odometry frame a vehicle uses (a UTM zone is
/// ≈ 670 km wide; [`crate::conditioning::MAX_ODOMETRY_POSITION_M`] is for
/// the ego's dead-reckoned position, not for geometry queries). At 1e6 m the
/// spacing of f64 is 1.2e-10 m, below the 1e-9 m tolerance of the SAT
/// ([`SAT_TOLERANCE_M`]), so the answers keep their nanometre exactness;
/// and every intermediate (differences, products with sizes, squared
/// distances ≤ (4e6)² ≈ 1.6e13 m²) stays far from overflow. Beyond it the
/// results degrade (a distance of `inf` between boxes 2e154 m apart, a SAT
/// answer that disagrees with the distance for boxes 1e155 m wide), which is
/// why it is refused there rather than answered.
pub const MAX_BOX_COORDINATE_M: f64 = 1e6;

/// Largest length or width of a box that the box queries are specified for,
/// m: 10 km, larger than any vehicle, obstacle or road-section box (a
/// plausible target is at most [`crate::conditioning::MAX_TARGET_SIZE_M`]),
/// small enough that corners stay within 1.01e6 m of the origin with
/// [`MAX_BOX_COORDINATE_M`].
pub const MAX_BOX_SIZE_M: f64 = 1e4;

pub mod bounding_circles;
pub mod distance_obb_obb;
pub mod four_stage;
pub mod intersection_test_circle_circle;
pub mod intersection_test_obb_obb;
pub mod path_check;
pub mod swept_body;
pub mod swept_ego;
pub mod time_grid;

pub use bounding_circles::{circumscribed_circle, InscribedCircles, MAX_INSCRIBED_CIRCLES};
pub use distance_obb_obb::distance_obb_obb;
pub use four_stage::{
    check_pair, check_prepared, intersection_test_box_pose, BoxPose, PreparedObb, StageDecision,
};
pub use intersection_test_circle_circle::{intersection_test_circle_circle, Circle};
pub use intersection_test_obb_obb::{
    intersection_test_obb_obb, sat_separation_obb_obb, SAT_TOLERANCE_M,
};
pub use path_check::{check_path, PathCollision, StageCounts};

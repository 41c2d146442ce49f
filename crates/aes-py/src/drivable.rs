//! `aes.DrivableSpace`: the free road area as lateral strips with free
//! longitudinal intervals (binding of [`aes_core::drivable`], paper §IV-C).
//!
//! Frozen: [`PyDrivableSpace::block`] returns a new space, so a space
//! handed to `evaluate_paths` or `Aes.step` can never change under it.

use aes_core::drivable::DrivableSpace;
use aes_core::geometry::Obb;
use aes_core::AesError;
use pyo3::prelude::*;

use crate::convert;
use crate::error::{core_error, core_error_renamed, type_error};
use crate::record::py_record;

/// The core names the region of `block` in road coordinates (s, d); the
/// Python keywords say x, y (equal to s, d on a straight road).
const BLOCK_RENAMES: [(&str, &str); 4] = [
    ("s_min_m", "x_min_m"),
    ("s_max_m", "x_max_m"),
    ("d_min_m", "y_min_m"),
    ("d_max_m", "y_max_m"),
];

/// One strip as Python sees it: `(d_lo_m, d_hi_m, [(s_min_m, s_max_m), ...])`.
type StripTuple = (f64, f64, Vec<(f64, f64)>);

/// The box fields of `Obb::new` as `contains_box` spells them.
const BOX_RENAMES: [(&str, &str); 2] = [("center_x_m", "x_m"), ("center_y_m", "y_m")];

py_record! {
    /// The drivable space around the ego (paper §IV-C).
    ///
    /// The band ``right_limit_m ≤ d ≤ left_limit_m`` of lateral offsets d from
    /// the road reference line through the ego, from ``REAR_EXTENT_M`` (20 m)
    /// behind to ``length_m`` ahead, on a road of constant curvature
    /// ``road_curvature_per_m``; cut into strips of ``strip_width_m`` from the
    /// right limit leftwards, each with its free longitudinal intervals.
    /// Immutable: :meth:`block` returns a new space.
    ///
    /// ``heading_to_road_rad`` is the ego heading relative to the road; only
    /// :meth:`Aes.step` uses it, and it is not validated here (``Aes.step``
    /// reports a bad value as its ``input_issue``).
    ///
    /// Raises:
    ///     InputError: non-finite limits, ``strip_width_m`` or ``length_m`` not
    ///         > 0, ``right_limit_m`` not < ``left_limit_m``, a curvature beyond
    ///         the validity of the road frame (``|κ|·|limit| > 0.5`` or
    ///         ``|κ|·(length_m + 20 m) > π/2``), more than 64 strips.
    #[pyclass(name = "DrivableSpace", module = "aes._core", frozen)]
    #[derive(Clone)]
    pub struct PyDrivableSpace {
        pub inner: DrivableSpace,
        pub heading_to_road_rad: f64,
    }
    name = "DrivableSpace";
    fields(s, py) {
        /// Left limit (lateral offset d), m.
        left_limit_m: f64 = s.inner.left_limit_m();
        /// Right limit (lateral offset d), m.
        right_limit_m: f64 = s.inner.right_limit_m();
        /// Strip width, m (the leftmost strip may be narrower).
        strip_width_m: f64 = s.inner.strip_width_m();
        /// Length of the space ahead of the origin, m.
        length_m: f64 = s.inner.length_m();
        /// Road curvature κ, 1/m.
        road_curvature_per_m: f64 = s.inner.road_curvature_per_m();
        /// Ego heading relative to the road, rad (used by `Aes.step`; not
        /// validated here, `Aes.step` reports a bad value as its input issue).
        heading_to_road_rad: f64 = s.heading_to_road_rad;
        /// Number of strips.
        strip_count: usize = s.inner.strips().len();
        /// Number of strips with a blocked part (not one free interval over
        /// the whole length).
        blocked_strip_count: usize = s.count_blocked_strips();
    }
    hidden {
        /// The strips, right to left: `(d_lo_m, d_hi_m, [(s_min_m, s_max_m), ...])`
        /// with the free intervals sorted by s.
        strips: Vec<StripTuple> = s.strip_tuples();
    }
    methods {
        /// A fully free space (module docs). `road_curvature_per_m` is the
        /// constant road curvature κ (1/m, positive to the left).
        #[new]
        #[pyo3(signature = (
            *,
            left_limit_m,
            right_limit_m,
            strip_width_m = 0.5,
            length_m = 80.0,
            road_curvature_per_m = 0.0,
            heading_to_road_rad = 0.0,
        ))]
        fn new(
            #[pyo3(from_py_with = convert::left_limit_m)] left_limit_m: f64,
            #[pyo3(from_py_with = convert::right_limit_m)] right_limit_m: f64,
            #[pyo3(from_py_with = convert::strip_width_m)] strip_width_m: f64,
            #[pyo3(from_py_with = convert::length_m)] length_m: f64,
            #[pyo3(from_py_with = convert::road_curvature_per_m)] road_curvature_per_m: f64,
            #[pyo3(from_py_with = convert::heading_to_road_rad)] heading_to_road_rad: f64,
        ) -> PyResult<Self> {
            let inner = DrivableSpace::new(
                left_limit_m,
                right_limit_m,
                strip_width_m,
                length_m,
                road_curvature_per_m,
            )
            .map_err(|e| match e {
                AesError::CapacityExceeded {
                    what: "drivable_strips",
                    capacity,
                } => strip_capacity_error(left_limit_m, right_limit_m, strip_width_m, capacity),
                other => core_error(other),
            })?;
            Ok(Self {
                inner,
                heading_to_road_rad,
            })
        }

        /// A copy with the region [x_min_m, x_max_m] × [y_min_m, y_max_m]
        /// removed.
        ///
        /// Road coordinates: x is the arc length s along the road, y the lateral
        /// offset d (the x, y of the road-aligned frame on a straight road). Every
        /// strip whose interior the region overlaps is blocked across its full
        /// width over the region's x-range (conservative by up to one strip).
        ///
        /// Raises:
        ///     InputError: non-finite bounds, a minimum above its maximum, or a
        ///         strip that would need more than 4 free intervals.
        #[pyo3(signature = (*, x_min_m, x_max_m, y_min_m, y_max_m))]
        fn block(
            &self,
            #[pyo3(from_py_with = convert::x_min_m)] x_min_m: f64,
            #[pyo3(from_py_with = convert::x_max_m)] x_max_m: f64,
            #[pyo3(from_py_with = convert::y_min_m)] y_min_m: f64,
            #[pyo3(from_py_with = convert::y_max_m)] y_max_m: f64,
        ) -> PyResult<Self> {
            let mut inner = self.inner.clone();
            inner
                .block(x_min_m, x_max_m, y_min_m, y_max_m)
                .map_err(|e| core_error_renamed(e, &BLOCK_RENAMES))?;
            Ok(Self {
                inner,
                heading_to_road_rad: self.heading_to_road_rad,
            })
        }

        /// Whether the box (centre, heading, full size; road-aligned frame at
        /// the origin) lies in the free space (touching counts as inside).
        #[pyo3(signature = (*, x_m, y_m, heading_rad, length_m, width_m))]
        fn contains_box(
            &self,
            #[pyo3(from_py_with = convert::x_m)] x_m: f64,
            #[pyo3(from_py_with = convert::y_m)] y_m: f64,
            #[pyo3(from_py_with = convert::heading_rad)] heading_rad: f64,
            #[pyo3(from_py_with = convert::length_m)] length_m: f64,
            #[pyo3(from_py_with = convert::width_m)] width_m: f64,
        ) -> PyResult<bool> {
            let obb = Obb::new(x_m, y_m, heading_rad, length_m, width_m)
                .map_err(|e| core_error_renamed(e, &BOX_RENAMES))?;
            Ok(self.inner.contains_obb(&obb))
        }

        /// Free space behind the origin, m (the strips start at −REAR_EXTENT_M).
        #[classattr]
        #[allow(non_snake_case)]
        fn REAR_EXTENT_M() -> f64 {
            aes_core::drivable::REAR_EXTENT_M
        }
    }
}

impl PyDrivableSpace {
    fn strip_tuples(&self) -> Vec<StripTuple> {
        self.inner
            .strips()
            .iter()
            .map(|s| {
                (
                    s.d_lo_m,
                    s.d_hi_m,
                    s.free().iter().map(|f| (f.s_min_m, f.s_max_m)).collect(),
                )
            })
            .collect()
    }

    fn count_blocked_strips(&self) -> usize {
        let whole = (-aes_core::drivable::REAR_EXTENT_M, self.inner.length_m());
        self.inner
            .strips()
            .iter()
            .filter(|s| !matches!(s.free(), [f] if (f.s_min_m, f.s_max_m) == whole))
            .count()
    }
}

/// The `drivable` argument: an `aes.DrivableSpace`.
///
/// # Errors
/// `TypeError` naming `drivable` for anything else.
pub fn drivable_arg<'a, 'py>(
    obj: &'a Bound<'py, PyAny>,
) -> PyResult<&'a Bound<'py, PyDrivableSpace>> {
    obj.cast::<PyDrivableSpace>()
        .map_err(|_| type_error("drivable", "an aes.DrivableSpace", obj))
}

/// The error of too many strips, naming the limits, the strip width and the
/// capacity (rather than the core's internal name `drivable_strips`).
fn strip_capacity_error(left_m: f64, right_m: f64, strip_width_m: f64, capacity: usize) -> PyErr {
    use aes_sim::error::display_number as n;
    crate::error::input_error(
        "strip_width_m",
        &format!(
            "left_limit_m - right_limit_m = {} - ({}) m in strips of {} m needs more than \
             the capacity of {capacity} strips: widen strip_width_m to at least {} m or \
             narrow the limits",
            n(left_m),
            n(right_m),
            n(strip_width_m),
            n((left_m - right_m) / capacity as f64)
        ),
        None,
    )
}

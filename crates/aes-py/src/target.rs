//! `aes.Target`: a measured road user or obstacle with its prediction
//! (binding of [`aes_core::target`]).
//!
//! Frozen and validated when built (the core's [`Target::validate`] and
//! [`Trajectory::new`]); `replace(**changes)` returns a validated copy.

use aes_core::conditioning::{check_prediction_time, PlausibilityLimits};
use aes_core::limits::{MAX_PREDICTED_POINTS, MAX_TARGETS};
use aes_core::target::{Target, TargetKind, TargetSet, Trajectory, TrajectoryPoint};
use aes_core::AesError;
use numpy::ndarray::Array2;
use numpy::{PyArray2, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::convert::{self, bounded_items};
use crate::error::{core_error, input_error, type_error};
use crate::path::freeze;
use crate::record::py_record;

/// The word of a target kind (`aes_core::vocab`).
pub fn kind_name(kind: TargetKind) -> &'static str {
    kind.as_str()
}

/// The `kind` argument: one of `TargetKind::NAMES`.
fn kind_arg(obj: &Bound<'_, PyAny>) -> PyResult<TargetKind> {
    crate::words::word_arg("kind", TargetKind::NAMES, obj)
}

/// The `kind` argument as its word (the signature's default is a word, so
/// the stub and `help()` show `kind='pedestrian'`).
fn kind_word(obj: &Bound<'_, PyAny>) -> PyResult<&'static str> {
    kind_arg(obj).map(kind_name)
}

/// The `trajectory` argument: an array-like of shape (N, 4), rows
/// (t_s, x_m, y_m, heading_rad), 1 ≤ N ≤ `MAX_PREDICTED_POINTS`.
fn trajectory_arg(obj: &Bound<'_, PyAny>) -> PyResult<Trajectory> {
    const EXPECTED: &str = "an array-like of shape (N, 4): (t_s, x_m, y_m, heading_rad)";
    let numpy = obj.py().import("numpy")?;
    let array = numpy
        .call_method1("asarray", (obj, "float64"))
        .map_err(|_| type_error("trajectory", EXPECTED, obj))?;
    let array: PyReadonlyArray2<'_, f64> = array
        .extract()
        .map_err(|_| input_error("trajectory", &format!("must be {EXPECTED}"), None))?;
    let shape = array.shape();
    if shape.get(1) != Some(&4) {
        return Err(input_error(
            "trajectory",
            &format!("must have shape (N, 4), got {shape:?}"),
            None,
        ));
    }
    if shape.first().is_some_and(|&n| n > MAX_PREDICTED_POINTS) {
        return Err(input_error(
            "trajectory",
            &format!("more than the capacity of {MAX_PREDICTED_POINTS} points"),
            None,
        ));
    }
    let mut points = Vec::with_capacity(shape.first().copied().unwrap_or(0));
    for row in array.as_array().rows() {
        let mut values = row.iter().copied();
        let (Some(time_s), Some(x_m), Some(y_m), Some(heading_rad)) =
            (values.next(), values.next(), values.next(), values.next())
        else {
            return Err(input_error("trajectory", "rows must have 4 values", None));
        };
        points.push(TrajectoryPoint {
            time_s,
            x_m,
            y_m,
            heading_rad,
        });
    }
    Trajectory::new(&points).map_err(core_error)
}

py_record! {
    /// A measured road user or obstacle: the centre of its box, the heading
    /// of its length axis, its size and its CTRA motion state (constant turn rate
    /// and acceleration), or an explicit predicted trajectory.
    ///
    /// Immutable and validated when built; ``replace(**changes)`` returns a
    /// validated copy. Poses are in the frame of the paths they are checked
    /// against: the road-aligned frame at t0 for :func:`evaluate_paths`, the
    /// ego's current vehicle frame for :meth:`Aes.step`.
    ///
    /// Args:
    ///     x_m, y_m: box centre, m.
    ///     heading_rad: heading of the length axis and of the velocity, rad.
    ///     speed_mps: speed along the heading, m/s (≥ 0).
    ///     length_m, width_m: full size, m (≥ 0).
    ///     yaw_rate_radps: yaw rate ω, rad/s (positive to the left).
    ///     accel_mps2: longitudinal acceleration, m/s² (a braking target stops
    ///         and then holds its pose).
    ///     kind: what the target is; a ``"static"`` target must have zero speed,
    ///         yaw rate and acceleration.
    ///     trajectory: an explicit prediction instead of CTRA: an array-like of
    ///         shape (N, 4), rows (t_s, x_m, y_m, heading_rad), 1 ≤ N ≤
    ///         ``Target.MAX_TRAJECTORY_POINTS``, times strictly increasing
    ///         (prediction times, s since the measurement); poses are linearly
    ///         interpolated and held at the ends.
    ///
    /// Raises:
    ///     InputError: a field that is non-finite, negative (speed, sizes) or
    ///         inconsistent (a moving ``"static"`` target); a trajectory of the
    ///         wrong shape, with non-finite values (``trajectory.x_m``, ...) or
    ///         non-increasing times (``trajectory.time_s``).
    ///     TypeError: an argument of the wrong type.
    #[pyclass(name = "Target", module = "aes._core", frozen)]
    #[derive(Clone, PartialEq)]
    pub struct PyTarget {
        pub inner: Target,
        pub trajectory: Option<Trajectory>,
    }
    name = "Target";
    /// A validated copy with the given fields changed (``trajectory=None``
    /// drops an explicit prediction).
    replace = all_fields;
    value {
        /// Pickle support: rebuilt (and re-validated) from its keywords.
        pickle;
        eq;
    }
    fields(s, py) {
        /// Box centre x, m.
        x_m: f64 = s.inner.x_m;
        /// Box centre y, m (positive to the left).
        y_m: f64 = s.inner.y_m;
        /// Heading of the length axis (and of the velocity), rad.
        heading_rad: f64 = s.inner.heading_rad;
        /// Speed along the heading, m/s (≥ 0).
        speed_mps: f64 = s.inner.speed_mps;
        /// Length along the heading, m.
        length_m: f64 = s.inner.length_m;
        /// Width, m.
        width_m: f64 = s.inner.width_m;
        /// Yaw rate ω, rad/s (positive to the left).
        yaw_rate_radps: f64 = s.inner.yaw_rate_radps;
        /// Longitudinal acceleration, m/s² (negative: braking).
        accel_mps2: f64 = s.inner.accel_mps2;
        /// `"pedestrian"`, `"cyclist"`, `"vehicle"` or `"static"`.
        #[stub = "typing.Literal['pedestrian', 'cyclist', 'vehicle', 'static']"]
        kind: &'static str = kind_name(s.inner.kind);
    }
    hidden {
        /// The explicit prediction as a read-only (N, 4) float64 array with
        /// columns (t_s, x_m, y_m, heading_rad), or None (CTRA).
        #[stub = "numpy.typing.NDArray[numpy.float64] | None"]
        trajectory: Option<Py<PyArray2<f64>>> = s.trajectory_array(py)?.map(Bound::unbind);
    }
    methods {
        #[new]
        #[pyo3(
            signature = (
                *,
                x_m,
                y_m,
                heading_rad,
                speed_mps,
                length_m,
                width_m,
                yaw_rate_radps = 0.0,
                accel_mps2 = 0.0,
                kind = "pedestrian",
                trajectory = None,
            ),
            text_signature = "(*, x_m, y_m, heading_rad, speed_mps, length_m, width_m, \
                              yaw_rate_radps=0.0, accel_mps2=0.0, kind='pedestrian', trajectory=None)"
        )]
        #[allow(clippy::too_many_arguments)]
        fn new(
            py: Python<'_>,
            #[pyo3(from_py_with = convert::x_m)] x_m: f64,
            #[pyo3(from_py_with = convert::y_m)] y_m: f64,
            #[pyo3(from_py_with = convert::heading_rad)] heading_rad: f64,
            #[pyo3(from_py_with = convert::speed_mps)] speed_mps: f64,
            #[pyo3(from_py_with = convert::length_m)] length_m: f64,
            #[pyo3(from_py_with = convert::width_m)] width_m: f64,
            #[pyo3(from_py_with = convert::yaw_rate_radps)] yaw_rate_radps: f64,
            #[pyo3(from_py_with = convert::accel_mps2)] accel_mps2: f64,
            #[pyo3(from_py_with = kind_word)]
            #[gen_stub(override_type(type_repr = "typing.Literal['pedestrian', 'cyclist', 'vehicle', 'static']", imports = ("typing",)))]
            kind: &'static str,
            #[gen_stub(override_type(type_repr = "numpy.typing.ArrayLike | None", imports = ("numpy.typing",)))]
            trajectory: Option<&Bound<'_, PyAny>>,
        ) -> PyResult<Self> {
            let kind = kind_arg(&pyo3::types::PyString::new(py, kind))?;
            let inner = Target {
                x_m,
                y_m,
                heading_rad,
                speed_mps,
                length_m,
                width_m,
                yaw_rate_radps,
                accel_mps2,
                kind,
            };
            inner.validate().map_err(core_error)?;
            let trajectory = match trajectory {
                Some(obj) if !obj.is_none() => Some(trajectory_arg(obj)?),
                _ => None,
            };
            Ok(Self { inner, trajectory })
        }

        /// The box pose (x_m, y_m, heading_rad) at prediction time ``time_s``
        /// (s since the measurement; negative times hold the measured pose).
        ///
        /// Raises:
        ///     InputError: ``time_s`` not finite or beyond ±1e4 s, or a target
        ///         that ``Aes.step`` would drop as implausible (speed above
        ///         100 m/s, size above 500 m, ...: the message names the
        ///         field), whose prediction is not defined.
        #[pyo3(signature = (time_s))]
        fn pose_at(
            &self,
            #[pyo3(from_py_with = convert::time_s)] time_s: f64,
        ) -> PyResult<(f64, f64, f64)> {
            check_prediction_time(time_s).map_err(core_error)?;
            self.check_plausible()?;
            Ok(match &self.trajectory {
                Some(trajectory) => trajectory.pose_at(time_s),
                None => {
                    let s = self.inner.state_at(time_s);
                    (s.x_m, s.y_m, s.heading_rad)
                }
            })
        }

        /// Most targets one call accepts.
        #[classattr]
        #[allow(non_snake_case)]
        fn MAX_TARGETS() -> usize {
            MAX_TARGETS
        }

        /// Most points of an explicit trajectory.
        #[classattr]
        #[allow(non_snake_case)]
        fn MAX_TRAJECTORY_POINTS() -> usize {
            MAX_PREDICTED_POINTS
        }
    }
}

impl PyTarget {
    /// The first field beyond the core's plausibility limits
    /// (`aes_core::conditioning::PlausibilityLimits::standard`, the rule
    /// `Aes.step` drops targets by), or `None`.
    fn implausible_field(&self, scratch: &mut TargetSet) -> Option<&'static str> {
        scratch.clear();
        if self.push_into(scratch).is_err() {
            return None;
        }
        let field = scratch
            .get(0)
            .and_then(|t| PlausibilityLimits::standard().implausible_field(t));
        scratch.clear();
        field
    }

    /// `InputError` naming the first implausible field.
    fn check_plausible(&self) -> PyResult<()> {
        let mut scratch = Box::new(TargetSet::new());
        match self.implausible_field(&mut scratch) {
            None => Ok(()),
            Some(field) => Err(input_error(
                field,
                "beyond the plausibility limits of a target (speed <= 100 m/s, \
                 |yaw rate| <= 10 rad/s, |accel| <= 50 m/s^2, size <= 500 m, \
                 |heading| <= 1e6 rad, trajectory within 1e4): Aes.step drops \
                 such a target, and its prediction is not defined",
                None,
            )),
        }
    }

    /// Adds this target to `set`.
    ///
    /// # Errors
    /// The core's capacity error ("targets").
    pub fn push_into(&self, set: &mut TargetSet) -> Result<(), AesError> {
        match &self.trajectory {
            Some(trajectory) => set.push_with_trajectory(self.inner, trajectory.clone()),
            None => set.push(self.inner),
        }
    }

    fn trajectory_array<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<Option<Bound<'py, PyArray2<f64>>>> {
        let Some(trajectory) = &self.trajectory else {
            return Ok(None);
        };
        let points = trajectory.points();
        let flat: Vec<f64> = points
            .iter()
            .flat_map(|p| [p.time_s, p.x_m, p.y_m, p.heading_rad])
            .collect();
        let array = Array2::from_shape_vec((points.len(), 4), flat)
            .map_err(|e| input_error("trajectory", &e.to_string(), None))?;
        Ok(Some(freeze(PyArray2::from_owned_array(py, array))?))
    }
}

/// The targets of a sequence of `aes.Target` as a core set, on the heap.
///
/// # Errors
/// `TypeError` naming `field` for a non-iterable or an item that is not an
/// `aes.Target`; `InputError` naming `field` beyond `MAX_TARGETS` (16).
pub fn target_set(field: &str, obj: &Bound<'_, PyAny>) -> PyResult<Box<TargetSet>> {
    target_set_filtered(field, obj, false)
}

/// As [`target_set`], without the targets beyond the core's plausibility
/// limits (dropped, as `Aes.step` drops them).
///
/// # Errors
/// As [`target_set`].
pub fn plausible_target_set(field: &str, obj: &Bound<'_, PyAny>) -> PyResult<Box<TargetSet>> {
    target_set_filtered(field, obj, true)
}

fn target_set_filtered(
    field: &str,
    obj: &Bound<'_, PyAny>,
    plausible_only: bool,
) -> PyResult<Box<TargetSet>> {
    let items = bounded_items(field, obj, MAX_TARGETS, "a sequence of aes.Target")?;
    let mut set = Box::new(TargetSet::new());
    let mut scratch = Box::new(TargetSet::new());
    for item in &items {
        let target = item
            .cast::<PyTarget>()
            .map_err(|_| type_error(field, "a sequence of aes.Target", item))?;
        if plausible_only && target.get().implausible_field(&mut scratch).is_some() {
            continue;
        }
        target
            .get()
            .push_into(&mut set)
            .map_err(|e| input_error(field, &e.to_string(), None))?;
    }
    Ok(set)
}

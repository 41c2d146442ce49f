//! `aes.Target`: a measured road user or obstacle with its prediction
//! (binding of [`aes_core::target`]).
//!
//! Frozen and validated when built (the core's [`Target::validate`] and
//! [`Trajectory::new`]); `replace(**changes)` returns a validated copy.

use aes_core::limits::{MAX_PREDICTED_POINTS, MAX_TARGETS};
use aes_core::target::{Target, TargetKind, TargetSet, Trajectory, TrajectoryPoint};
use aes_core::AesError;
use numpy::ndarray::Array2;
use numpy::{PyArray2, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::config::float_repr;
use crate::convert::{self, bounded_items};
use crate::error::{core_error, input_error, type_error};
use crate::path::freeze;

/// The word of a target kind (`aes_core::vocab`).
pub fn kind_name(kind: TargetKind) -> &'static str {
    kind.as_str()
}

/// The `kind` argument: one of `TargetKind::NAMES`.
fn kind_arg(obj: &Bound<'_, PyAny>) -> PyResult<TargetKind> {
    crate::words::word_arg("kind", TargetKind::NAMES, obj)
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

/// A measured target: the centre of its box, the heading of its length
/// axis, its size and its CTRA motion state (constant turn rate and
/// acceleration), or an explicit predicted trajectory.
#[pyclass(name = "Target", module = "aes._core", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PyTarget {
    /// The validated core target.
    pub inner: Target,
    /// Its explicit prediction, if any (CTRA otherwise).
    pub trajectory: Option<Trajectory>,
}

impl PyTarget {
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

    /// The keyword arguments that rebuild this target.
    fn kwargs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let t = &self.inner;
        let dict = PyDict::new(py);
        dict.set_item("x_m", t.x_m)?;
        dict.set_item("y_m", t.y_m)?;
        dict.set_item("heading_rad", t.heading_rad)?;
        dict.set_item("speed_mps", t.speed_mps)?;
        dict.set_item("length_m", t.length_m)?;
        dict.set_item("width_m", t.width_m)?;
        dict.set_item("yaw_rate_radps", t.yaw_rate_radps)?;
        dict.set_item("accel_mps2", t.accel_mps2)?;
        dict.set_item("kind", kind_name(t.kind))?;
        dict.set_item("trajectory", self.trajectory_array(py)?)?;
        Ok(dict)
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
    let items = bounded_items(field, obj, MAX_TARGETS, "a sequence of aes.Target")?;
    let mut set = Box::new(TargetSet::new());
    for item in &items {
        let target = item
            .cast::<PyTarget>()
            .map_err(|_| type_error(field, "a sequence of aes.Target", item))?;
        target
            .get()
            .push_into(&mut set)
            .map_err(|e| input_error(field, &e.to_string(), None))?;
    }
    Ok(set)
}

#[pymethods]
impl PyTarget {
    /// Target(*, x_m, y_m, heading_rad, speed_mps, length_m, width_m,
    /// yaw_rate_radps=0.0, accel_mps2=0.0, kind='pedestrian', trajectory=None)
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
            kind = TargetKind::Pedestrian,
            trajectory = None,
        ),
        text_signature = "(*, x_m, y_m, heading_rad, speed_mps, length_m, width_m, \
                          yaw_rate_radps=0.0, accel_mps2=0.0, kind='pedestrian', trajectory=None)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn new(
        #[pyo3(from_py_with = convert::x_m)] x_m: f64,
        #[pyo3(from_py_with = convert::y_m)] y_m: f64,
        #[pyo3(from_py_with = convert::heading_rad)] heading_rad: f64,
        #[pyo3(from_py_with = convert::speed_mps)] speed_mps: f64,
        #[pyo3(from_py_with = convert::length_m)] length_m: f64,
        #[pyo3(from_py_with = convert::width_m)] width_m: f64,
        #[pyo3(from_py_with = convert::yaw_rate_radps)] yaw_rate_radps: f64,
        #[pyo3(from_py_with = convert::accel_mps2)] accel_mps2: f64,
        #[pyo3(from_py_with = kind_arg)] kind: TargetKind,
        trajectory: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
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

    /// A validated copy with the given fields changed (same keywords as the
    /// constructor; `trajectory=None` drops an explicit prediction).
    #[pyo3(signature = (**changes))]
    fn replace<'py>(
        slf: &Bound<'py, Self>,
        changes: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let py = slf.py();
        let kwargs = slf.get().kwargs(py)?;
        if let Some(changes) = changes {
            kwargs.update(changes.as_mapping())?;
        }
        slf.get_type().call((), Some(&kwargs))
    }

    /// The box pose (x_m, y_m, heading_rad) at prediction time `time_s` ≥ 0
    /// (s since the measurement; negative times hold the measured pose): the
    /// CTRA prediction (a braking target stops and holds its pose), or the
    /// explicit trajectory, linearly interpolated and held at its ends.
    #[pyo3(signature = (time_s))]
    fn pose_at(
        &self,
        #[pyo3(from_py_with = convert::time_s)] time_s: f64,
    ) -> PyResult<(f64, f64, f64)> {
        if !time_s.is_finite() {
            return Err(core_error(AesError::NonFinite { field: "time_s" }));
        }
        Ok(match &self.trajectory {
            Some(trajectory) => trajectory.pose_at(time_s),
            None => {
                let s = self.inner.state_at(time_s);
                (s.x_m, s.y_m, s.heading_rad)
            }
        })
    }

    /// Box centre x, m.
    #[getter]
    fn x_m(&self) -> f64 {
        self.inner.x_m
    }

    /// Box centre y, m (positive to the left).
    #[getter]
    fn y_m(&self) -> f64 {
        self.inner.y_m
    }

    /// Heading of the length axis (and of the velocity), rad.
    #[getter]
    fn heading_rad(&self) -> f64 {
        self.inner.heading_rad
    }

    /// Speed along the heading, m/s (≥ 0).
    #[getter]
    fn speed_mps(&self) -> f64 {
        self.inner.speed_mps
    }

    /// Length along the heading, m.
    #[getter]
    fn length_m(&self) -> f64 {
        self.inner.length_m
    }

    /// Width, m.
    #[getter]
    fn width_m(&self) -> f64 {
        self.inner.width_m
    }

    /// Yaw rate ω, rad/s (positive to the left).
    #[getter]
    fn yaw_rate_radps(&self) -> f64 {
        self.inner.yaw_rate_radps
    }

    /// Longitudinal acceleration, m/s² (negative: braking).
    #[getter]
    fn accel_mps2(&self) -> f64 {
        self.inner.accel_mps2
    }

    /// `"pedestrian"`, `"cyclist"`, `"vehicle"` or `"static"`.
    #[getter]
    fn kind(&self) -> &'static str {
        kind_name(self.inner.kind)
    }

    /// The explicit prediction as a read-only (N, 4) float64 array with
    /// columns (t_s, x_m, y_m, heading_rad), or None (CTRA).
    #[getter]
    fn trajectory<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray2<f64>>>> {
        self.trajectory_array(py)
    }

    /// Pickle support: rebuilt (and re-validated) from its keywords.
    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
        Ok((PyTuple::empty(py), self.kwargs(py)?))
    }

    fn __repr__(&self) -> String {
        let t = &self.inner;
        let trajectory = self.trajectory.as_ref().map_or_else(String::new, |tr| {
            format!(", trajectory=<{} points>", tr.points().len())
        });
        format!(
            "Target(x_m={}, y_m={}, heading_rad={}, speed_mps={}, length_m={}, width_m={}, \
             yaw_rate_radps={}, accel_mps2={}, kind='{}'{trajectory})",
            float_repr(t.x_m),
            float_repr(t.y_m),
            float_repr(t.heading_rad),
            float_repr(t.speed_mps),
            float_repr(t.length_m),
            float_repr(t.width_m),
            float_repr(t.yaw_rate_radps),
            float_repr(t.accel_mps2),
            kind_name(t.kind),
        )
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

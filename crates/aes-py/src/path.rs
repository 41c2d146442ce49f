//! `aes.Path` and `aes.PathSamples`: one evasive path and its sampling
//! (binding of [`aes_core::path`]).
//!
//! Sample buffers are allocated here, on the Rust side of the binding, with
//! the exact length the core's sampling grid needs for the path's duration
//! (at most `MAX_SAMPLER_STEPS + 1` samples); the core writes into them
//! without allocating.

use aes_core::limits::BREAKPOINTS;
use aes_core::path::{Breakpoint, Path, PathSample, Side, MAX_SAMPLER_STEPS};
use aes_core::AesError;
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2, PyReadonlyArray2, PyUntypedArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::config::float_repr;
use crate::convert;
use crate::error::{core_error, input_error, type_error};

/// The word of a side (`aes_core::vocab`).
pub fn side_name(side: Side) -> &'static str {
    side.as_str()
}

/// The `side` argument: `"left"` or `"right"`.
fn side_arg(obj: &Bound<'_, PyAny>) -> PyResult<Side> {
    crate::words::word_arg("side", Side::NAMES, obj)
}

/// Makes a NumPy array read-only (`arr.setflags(write=False)`).
pub(crate) fn freeze<'py, T>(array: Bound<'py, T>) -> PyResult<Bound<'py, T>> {
    let kwargs = PyDict::new(array.py());
    kwargs.set_item("write", false)?;
    array.as_any().call_method("setflags", (), Some(&kwargs))?;
    Ok(array)
}

/// The arguments of `Path._from_state`: side, breakpoint rows, initial
/// heading, road curvature.
type PathState = (&'static str, Vec<[f64; 3]>, f64, f64);

/// One evasive (or reference) path: ten breakpoints t0…t9 of curvature and
/// speed (paper §IV-B), sampled exactly, in the road-aligned frame at t0.
#[pyo3_stub_gen::derive::gen_stub_pyclass]
#[pyclass(name = "Path", module = "aes._core", frozen)]
#[derive(Clone)]
pub struct PyPath {
    /// The core path.
    pub inner: Path,
}

#[pyo3_stub_gen::derive::gen_stub_pymethods]
#[pymethods]
impl PyPath {
    /// A path from a (10, 3) array-like of (t_s, curvature_per_m, speed_mps)
    /// rows: t0 = 0, times non-decreasing, t9 > 0, speeds ≥ 0; and, so that
    /// every sample is finite: t9 ≤ 1000 s, speeds ≤ 1000 m/s, |curvature| ≤
    /// 1000 1/m, |heading_rad| ≤ 100, |road_curvature_per_m| ≤ 1, every
    /// segment 0 s (a jump) or at least 1 µs long.
    ///
    /// Raises:
    ///     InputError: naming ``breakpoints.time_s``,
    ///         ``breakpoints.curvature_per_m``, ``breakpoints.speed_mps``,
    ///         ``heading_rad`` or ``road_curvature_per_m``.
    #[staticmethod]
    #[pyo3(signature = (*, side, breakpoints, heading_rad = 0.0, road_curvature_per_m = 0.0))]
    fn from_breakpoints(
        #[pyo3(from_py_with = side_arg)]
        #[gen_stub(override_type(type_repr = "typing.Literal['left', 'right']", imports = ("typing",)))]
        side: Side,
        #[gen_stub(override_type(type_repr = "numpy.typing.ArrayLike", imports = ("numpy.typing",)))]
        breakpoints: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = convert::heading_rad)] heading_rad: f64,
        #[pyo3(from_py_with = convert::road_curvature_per_m)] road_curvature_per_m: f64,
    ) -> PyResult<Self> {
        let rows = breakpoint_rows(breakpoints)?;
        let inner = Path::from_breakpoints(side, rows, heading_rad, road_curvature_per_m)
            .map_err(core_error)?;
        Ok(Self { inner })
    }

    /// The "no intervention" path: constant speed and curvature.
    #[staticmethod]
    #[pyo3(signature = (
        *,
        speed_mps,
        curvature_per_m,
        duration_s,
        heading_rad = 0.0,
        road_curvature_per_m = 0.0,
    ))]
    fn constant_curvature(
        #[pyo3(from_py_with = convert::speed_mps)] speed_mps: f64,
        #[pyo3(from_py_with = convert::curvature_per_m)] curvature_per_m: f64,
        #[pyo3(from_py_with = convert::duration_s)] duration_s: f64,
        #[pyo3(from_py_with = convert::heading_rad)] heading_rad: f64,
        #[pyo3(from_py_with = convert::road_curvature_per_m)] road_curvature_per_m: f64,
    ) -> PyResult<Self> {
        let inner = Path::constant_curvature(
            speed_mps,
            curvature_per_m,
            heading_rad,
            road_curvature_per_m,
            duration_s,
        )
        .map_err(core_error)?;
        Ok(Self { inner })
    }

    /// Rebuilds a pickled path (see `__reduce__`): the arguments of
    /// `from_breakpoints`, positional.
    #[staticmethod]
    #[gen_stub(skip)]
    fn _from_state(
        #[pyo3(from_py_with = side_arg)] side: Side,
        breakpoints: &Bound<'_, PyAny>,
        heading_rad: f64,
        road_curvature_per_m: f64,
    ) -> PyResult<Self> {
        let rows = breakpoint_rows(breakpoints)?;
        let inner = Path::from_breakpoints(side, rows, heading_rad, road_curvature_per_m)
            .map_err(core_error)?;
        Ok(Self { inner })
    }

    /// Pickling: the path is rebuilt from its breakpoints, initial heading
    /// and road curvature (the same bits: the rest follows from them).
    #[gen_stub(skip)]
    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, PathState)> {
        let restore = py.get_type::<Self>().getattr("_from_state")?;
        let rows = self
            .inner
            .breakpoints()
            .iter()
            .map(|b| [b.time_s, b.curvature_per_m, b.speed_mps])
            .collect();
        Ok((
            restore,
            (
                side_name(self.inner.side()),
                rows,
                self.inner.initial_heading_rad(),
                self.inner.road_curvature_per_m(),
            ),
        ))
    }

    /// Side of the manoeuvre: `"left"` (+y) or `"right"` (−y).
    #[getter]
    fn side(&self) -> &'static str {
        side_name(self.inner.side())
    }

    /// The breakpoints t0…t9: a read-only float64 array of shape (10, 3)
    /// with columns (t_s, curvature_per_m, speed_mps). Curvatures are total
    /// (road + evasive), 1/m, positive to the left.
    #[getter]
    fn breakpoints<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let flat: Vec<f64> = self
            .inner
            .breakpoints()
            .iter()
            .flat_map(|b| [b.time_s, b.curvature_per_m, b.speed_mps])
            .collect();
        let array = Array2::from_shape_vec((BREAKPOINTS, 3), flat)
            .map_err(|e| input_error("breakpoints", &e.to_string(), None))?;
        freeze(PyArray2::from_owned_array(py, array))
    }

    /// t8: end of the evasive manoeuvre (heading back parallel to the road), s.
    #[getter]
    fn t8_s(&self) -> f64 {
        self.inner.t8_s()
    }

    /// t9: end of the path (after the stabilisation phase), s.
    #[getter]
    fn duration_s(&self) -> f64 {
        self.inner.duration_s()
    }

    /// Road curvature κ the path was planned for, 1/m.
    #[getter]
    fn road_curvature_per_m(&self) -> f64 {
        self.inner.road_curvature_per_m()
    }

    /// Heading at t0 relative to the road, rad.
    #[getter]
    fn initial_heading_rad(&self) -> f64 {
        self.inner.initial_heading_rad()
    }

    /// Signed extreme lateral (Frenet d) offset of the reference point over
    /// t0…t9, m (the d of largest magnitude).
    #[getter]
    fn max_lateral_offset_m(&self) -> f64 {
        self.inner.max_lateral_offset_m()
    }

    /// Samples t0, t0 + dt_s, …, and exactly t9.
    ///
    /// Raises:
    ///     InputError: ``dt_s`` not finite and > 0, or so small that the path
    ///         would need more than ``Path.MAX_SAMPLES`` samples.
    #[pyo3(signature = (dt_s))]
    fn sample(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = convert::dt_s)] dt_s: f64,
    ) -> PyResult<PyPathSamples> {
        let count = self.inner.try_sampler(dt_s).map_err(|e| match e {
            AesError::CapacityExceeded { .. } => input_error(
                "dt_s",
                &format!(
                    "too small for a path of {:?} s: more than {} samples",
                    self.inner.duration_s(),
                    MAX_SAMPLER_STEPS.saturating_add(1)
                ),
                None,
            ),
            other => core_error(other),
        })?;
        let mut buffer = vec![PathSample::default(); count.len()];
        let written = self
            .inner
            .sample_into(dt_s, &mut buffer)
            .map_err(core_error)?;
        buffer.truncate(written);
        PyPathSamples::new(py, &self.inner, &buffer, dt_s)
    }

    /// The path state at one time (clamped to ≥ 0), as samples of length 1.
    ///
    /// Raises:
    ///     InputError: ``time_s`` not finite or beyond ±1e4 s (the core's
    ///         bound on prediction times; after t9 the path goes on at its
    ///         final speed, so every sample within it is finite).
    #[pyo3(signature = (time_s))]
    fn sample_at(
        &self,
        py: Python<'_>,
        #[pyo3(from_py_with = convert::time_s)] time_s: f64,
    ) -> PyResult<PyPathSamples> {
        aes_core::conditioning::check_prediction_time(time_s).map_err(core_error)?;
        let sample = self.inner.sample_at(time_s);
        PyPathSamples::new(py, &self.inner, &[sample], 0.0)
    }

    fn __repr__(&self) -> String {
        format!(
            "Path(side='{}', t8_s={}, duration_s={}, max_lateral_offset_m={})",
            self.side(),
            float_repr(self.inner.t8_s()),
            float_repr(self.inner.duration_s()),
            float_repr(self.inner.max_lateral_offset_m())
        )
    }

    /// Most samples one `sample()` call returns.
    #[classattr]
    #[allow(non_snake_case)]
    fn MAX_SAMPLES() -> usize {
        MAX_SAMPLER_STEPS.saturating_add(1)
    }
}

/// The ten breakpoint rows of an array-like of shape (10, 3).
fn breakpoint_rows(obj: &Bound<'_, PyAny>) -> PyResult<[Breakpoint; BREAKPOINTS]> {
    const EXPECTED: &str = "an array-like of shape (10, 3): (t_s, curvature_per_m, speed_mps)";
    let numpy = obj.py().import("numpy")?;
    let real = crate::convert::real_array_like("breakpoints", &numpy, obj, EXPECTED)?;
    let array = numpy
        .call_method1("asarray", (&real, "float64"))
        .map_err(|_| type_error("breakpoints", EXPECTED, obj))?;
    let array: PyReadonlyArray2<'_, f64> = array
        .extract()
        .map_err(|_| input_error("breakpoints", &format!("must be {EXPECTED}"), None))?;
    if array.shape() != [BREAKPOINTS, 3] {
        return Err(input_error(
            "breakpoints",
            &format!("must have shape (10, 3), got {:?}", array.shape()),
            None,
        ));
    }
    let view = array.as_array();
    let mut rows = [Breakpoint::default(); BREAKPOINTS];
    for (slot, row) in rows.iter_mut().zip(view.rows()) {
        let mut values = row.iter().copied();
        let (Some(time_s), Some(curvature_per_m), Some(speed_mps)) =
            (values.next(), values.next(), values.next())
        else {
            return Err(input_error("breakpoints", "rows must have 3 values", None));
        };
        *slot = Breakpoint {
            time_s,
            curvature_per_m,
            speed_mps,
        };
    }
    Ok(rows)
}

/// Samples of a path: read-only float64 arrays of equal length, in the
/// road-aligned frame at t0 (x along the road tangent, y left).
#[pyo3_stub_gen::derive::gen_stub_pyclass]
#[pyclass(name = "PathSamples", module = "aes._core", frozen)]
pub struct PyPathSamples {
    t: Py<PyArray1<f64>>,
    x: Py<PyArray1<f64>>,
    y: Py<PyArray1<f64>>,
    heading: Py<PyArray1<f64>>,
    curvature: Py<PyArray1<f64>>,
    speed: Py<PyArray1<f64>>,
    accel_x: Py<PyArray1<f64>>,
    s: Py<PyArray1<f64>>,
    d: Py<PyArray1<f64>>,
    dt_s: f64,
    len: usize,
}

impl PyPathSamples {
    pub(crate) fn new(
        py: Python<'_>,
        path: &Path,
        samples: &[PathSample],
        dt_s: f64,
    ) -> PyResult<Self> {
        let column = |f: &dyn Fn(&PathSample) -> f64| -> PyResult<Py<PyArray1<f64>>> {
            let values: Vec<f64> = samples.iter().map(f).collect();
            Ok(freeze(PyArray1::from_vec(py, values))?.unbind())
        };
        let road = |f: &dyn Fn(f64, f64) -> f64| -> PyResult<Py<PyArray1<f64>>> {
            let values: Vec<f64> = samples
                .iter()
                .map(|s| {
                    let (p, _) = path.road_point(s);
                    f(p.s_m, p.d_m)
                })
                .collect();
            Ok(freeze(PyArray1::from_vec(py, values))?.unbind())
        };
        Ok(Self {
            t: column(&|s| s.time_s)?,
            x: column(&|s| s.x_m)?,
            y: column(&|s| s.y_m)?,
            heading: column(&|s| s.heading_rad)?,
            curvature: column(&|s| s.curvature_per_m)?,
            speed: column(&|s| s.speed_mps)?,
            accel_x: column(&|s| s.accel_x_mps2)?,
            s: road(&|s, _| s)?,
            d: road(&|_, d| d)?,
            dt_s,
            len: samples.len(),
        })
    }
}

#[pyo3_stub_gen::derive::gen_stub_pymethods]
#[pymethods]
impl PyPathSamples {
    /// Time since t0, s.
    #[getter]
    fn t(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.t.clone_ref(py)
    }

    /// Position x of the reference point (CoG), m.
    #[getter]
    fn x(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.x.clone_ref(py)
    }

    /// Position y of the reference point (CoG), m (positive to the left).
    #[getter]
    fn y(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.y.clone_ref(py)
    }

    /// Heading of the path tangent, rad (continuous, not wrapped).
    #[getter]
    fn heading(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.heading.clone_ref(py)
    }

    /// Total path curvature, 1/m (positive to the left).
    #[getter]
    fn curvature(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.curvature.clone_ref(py)
    }

    /// Speed along the path, m/s.
    #[getter]
    fn speed(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.speed.clone_ref(py)
    }

    /// Longitudinal acceleration dv/dt, m/s² (0 after t9).
    #[getter]
    fn accel_x(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.accel_x.clone_ref(py)
    }

    /// Arc length along the road reference line (Frenet s), m.
    #[getter]
    fn s(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.s.clone_ref(py)
    }

    /// Lateral offset from the road reference line (Frenet d), m, positive
    /// to the left; equals y on a straight road.
    #[getter]
    fn d(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.d.clone_ref(py)
    }

    /// The grid step the samples were taken with, s (0 for `sample_at`).
    #[getter]
    fn dt_s(&self) -> f64 {
        self.dt_s
    }

    fn __len__(&self) -> usize {
        self.len
    }

    fn __repr__(&self) -> String {
        format!(
            "PathSamples(len={}, dt_s={})",
            self.len,
            float_repr(self.dt_s)
        )
    }
}

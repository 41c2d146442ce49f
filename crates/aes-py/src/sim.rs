//! `aes.Scenario`, `aes.SimulationRun`, `aes.scenario_catalog` and
//! `aes.run_scenario`: the closed-loop simulator (binding of `aes-sim`,
//! paper §V).
//!
//! - [`PyScenario`] is a parsed and validated scenario together with the TOML
//!   document it came from (`Scenario.from_catalog`, `from_toml`,
//!   `from_toml_str`, `with_mode`).
//! - [`run_scenario`] runs one scenario to its end with the AES
//!   (`aes_sim::AesController`), the AEB-only baseline or no intervention,
//!   with the GIL released, and returns a [`PySimulationRun`]: every logged
//!   channel as a read-only float64 array, the summary as a dict and — for
//!   the AES — the path set the AES planned at the trigger and at every
//!   replan (`plans`), so that the candidate paths can be drawn without
//!   planning again.
//!
//! The AES run is `aes_sim::AesRecorder`: besides the channels the adapter
//! logs it adds `status.monitor.ttc_s` (the time to collision of the ego's
//! current motion at *every* cycle, see `aes_sim::recorder`) and
//! `status.monitor.dropped`. This file only converts: arguments in, arrays
//! and dicts out.
//!
//! Errors (`crate::error::sim_error`, the one place where `SimError` becomes
//! a Python exception):
//! scenario errors → `InputError` naming the field as the TOML spells it
//! (`ego.speed_mps`) and the file; an unknown catalog name → `InputError`
//! (field `scenario`) listing the names; an unreadable file → `OSError`.

use std::fs;

use std::path::PathBuf;

use aes_core::control::ControlMode;
use aes_core::path::Side;
use aes_core::state_machine::AesState;
use aes_sim::metrics::RunMetrics;
use aes_sim::results::Collision;
use aes_sim::scenario::toml_with_control_mode;
use aes_sim::{
    catalog, AebBaseline, AesRecorder, Controller, NoIntervention, PlanSnapshot, Scenario,
    SimResult, Simulation,
};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyList, PyString, PyTuple};

use crate::conditioning::{PyPlausibilityLimits, PyTimeGapPolicy};
use crate::config::path_arg;
use crate::control::mode_arg;
use crate::error::{input_error, io_error, sim_error, type_error};
use crate::path::PyPath;
use crate::state_machine::PyStateMachineTiming;
use crate::tuning::PyTuning;
use crate::vehicle::PyVehicle;

// ---------------------------------------------------------------- scenario

/// A closed-loop scenario (paper §V): road, ego, driver, sensor, plant,
/// targets, static obstacles, control mode and timing, parsed strictly
/// and validated (``docs/scenarios.md``). Immutable.
///
/// Raises:
///     InputError: a missing field, a value of the wrong type (``"20 km/h"``
///         for ``ego.speed_mps``), an unknown field or a value out of range;
///         ``field`` is the dotted path as the TOML spells it and ``path``
///         the file.
#[pyo3_stub_gen::derive::gen_stub_pyclass]
#[pyclass(name = "Scenario", module = "aes._core", frozen)]
#[derive(Clone)]
pub struct PyScenario {
    /// The validated scenario.
    pub inner: Scenario,
    /// The TOML document that gives `inner`.
    toml: String,
    /// The file it was read from (catalog: `scenarios/<name>.toml`).
    file: String,
    /// Whether `file` is a file on disk (not a catalog entry or a string).
    on_disk: bool,
}

impl PyScenario {
    fn parse(text: &str, file: &str, on_disk: bool) -> PyResult<Self> {
        let inner = Scenario::from_toml_str(text, file).map_err(|e| sim_error(&e))?;
        Ok(Self {
            inner,
            toml: text.to_owned(),
            file: file.to_owned(),
            on_disk,
        })
    }
}

// `Scenario.from_openscenario` is defined by the Python package
// (`aes.openscenario`, set on the class when `aes` is imported); its stub
// lives here with the class.
pyo3_stub_gen::inventory::submit! {
    pyo3_stub_gen::derive::gen_methods_from_python! {
        r#"
        import collections.abc
        import os
        class PyScenario:
            @staticmethod
            def from_openscenario(path: str | os.PathLike[str], parameters: collections.abc.Mapping[str, object] | None = None) -> Scenario:
                """Imports an ASAM OpenSCENARIO XML base scenario (``docs/ncap.md``);
                ``parameters`` replace its declared values. Refusals raise
                ``aes.openscenario.OpenScenarioError`` (a ValueError) naming the
                file, line and element or parameter. (Defined by the ``aes``
                package, in Python.)"""
        "#
    }
}

#[pyo3_stub_gen::derive::gen_stub_pymethods]
#[pymethods]
impl PyScenario {
    /// A built-in scenario (see :func:`scenario_catalog`); an unknown name
    /// raises InputError (field ``scenario``) listing the names.
    #[staticmethod]
    fn from_catalog(name: &Bound<'_, PyAny>) -> PyResult<Self> {
        let name = name
            .cast::<PyString>()
            .map_err(|_| type_error("scenario", "a scenario name (str)", name))?
            .to_cow()?
            .into_owned();
        let text = catalog::toml_of(&name).map_err(|e| sim_error(&e))?;
        Self::parse(text, &format!("scenarios/{name}.toml"), false)
    }

    /// Reads a scenario file (OSError when it cannot be read).
    #[staticmethod]
    fn from_toml(
        #[pyo3(from_py_with = path_arg)]
        #[gen_stub(override_type(type_repr = "str | os.PathLike[str]", imports = ("os",)))]
        path: PathBuf,
    ) -> PyResult<Self> {
        let text = fs::read_to_string(&path).map_err(|e| io_error(&path, &e))?;
        Self::parse(&text, &path.display().to_string(), true)
    }

    /// Parses a scenario document; ``file`` names it in errors.
    #[staticmethod]
    #[pyo3(signature = (text, *, file = "<string>"))]
    fn from_toml_str(text: &Bound<'_, PyAny>, file: &str) -> PyResult<Self> {
        let text = text
            .cast::<PyString>()
            .map_err(|_| type_error("text", "a str", text))?
            .to_cow()?
            .into_owned();
        Self::parse(&text, file, false)
    }

    /// The same scenario with another control mode; its ``toml`` has the
    /// top-level ``control_mode`` replaced (comments kept).
    fn with_mode(
        &self,
        #[pyo3(from_py_with = mode_arg)]
        #[gen_stub(override_type(type_repr = "typing.Literal['steering', 'braking', 'combined']", imports = ("typing",)))]
        mode: ControlMode,
    ) -> Self {
        Self {
            inner: self.inner.with_mode(mode),
            toml: toml_with_control_mode(&self.toml, mode),
            file: self.file.clone(),
            on_disk: self.on_disk,
        }
    }

    /// A copy with the fields at the keys of `changes` set to its values,
    /// parsed and validated like a file: `{"ego.speed_mps": 25.0,
    /// "targets[0].speed_mps": 1.5, "road.friction_coefficient": 0.5}`.
    /// Keys are field paths as the errors spell them (`docs/scenarios.md`);
    /// values are numbers, booleans, strings, lists or dicts; None removes
    /// the field (back to its default). Missing tables
    /// are created (`sensor.seed`, `tuning.tte_factor`); a vehicle given by
    /// its preset name takes overrides (`ego.vehicle.mass_kg`). The copy's
    /// `toml` is the edited document (comments are not kept) and its `path`
    /// is None; errors name the source and the path.
    fn replace(
        &self,
        #[gen_stub(override_type(type_repr = "builtins.dict[builtins.str, typing.Any]", imports = ("builtins", "typing")))]
        changes: &Bound<'_, PyAny>,
    ) -> PyResult<Self> {
        let mapping = changes
            .cast::<PyDict>()
            .map_err(|_| type_error("changes", "a dict of field path -> value", changes))?;
        let mut list = Vec::with_capacity(mapping.len());
        for (key, value) in mapping.iter() {
            let path: String = key
                .extract()
                .map_err(|_| type_error("changes", "field paths (str) as keys", &key))?;
            if value.is_none() {
                list.push((path, None));
                continue;
            }
            let value = py_to_toml(&value).map_err(|e| {
                let got = value
                    .get_type()
                    .name()
                    .map_or_else(|_| "<unknown>".to_owned(), |n| n.to_string());
                input_error(&path, &format!("{e} (got {got})"), None)
            })?;
            list.push((path, Some(value)));
        }
        let (inner, toml) = Scenario::from_toml_with_changes(&self.toml, &self.file, &list)
            .map_err(|e| sim_error(&e))?;
        Ok(Self {
            inner,
            toml,
            file: self.file.clone(),
            on_disk: false,
        })
    }

    /// Rebuilds a pickled scenario (see `__reduce__`): its document, source
    /// name and whether that is a file on disk.
    #[staticmethod]
    #[gen_stub(skip)]
    fn _from_state(toml: &str, source: &str, on_disk: bool) -> PyResult<Self> {
        Self::parse(toml, source, on_disk)
    }

    /// Pickling: a scenario is rebuilt from its document (parsed and
    /// validated again; the same document gives the same scenario).
    #[gen_stub(skip)]
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, (String, String, bool))> {
        let restore = py.get_type::<Self>().getattr("_from_state")?;
        Ok((
            restore,
            (self.toml.clone(), self.file.clone(), self.on_disk),
        ))
    }

    /// Scenario name (the catalog key for catalog scenarios).
    #[getter]
    fn name(&self) -> &str {
        &self.inner.name
    }

    /// One-line description.
    #[getter]
    fn description(&self) -> &str {
        &self.inner.description
    }

    /// Simulated duration, s.
    #[getter]
    fn duration_s(&self) -> f64 {
        self.inner.duration_s
    }

    /// How the AES may actuate: `"steering"`, `"braking"` or `"combined"`.
    #[getter]
    #[gen_stub(override_return_type(type_repr = "typing.Literal['steering', 'braking', 'combined']", imports = ("builtins", "typing", "numpy", "numpy.typing")))]
    fn mode(&self) -> &'static str {
        self.inner.control_mode.as_str()
    }

    /// Controller (AES) cycle rate, Hz.
    #[getter]
    fn controller_rate_hz(&self) -> f64 {
        self.inner.controller_rate_hz
    }

    /// Plant integration rate, Hz.
    #[getter]
    fn plant_rate_hz(&self) -> f64 {
        self.inner.plant_rate_hz
    }

    /// Whether the run ends at the first contact.
    #[getter]
    fn stop_on_collision(&self) -> bool {
        self.inner.stop_on_collision
    }

    /// Initial ego speed, m/s.
    #[getter]
    fn ego_speed_mps(&self) -> f64 {
        self.inner.ego.speed_mps
    }

    /// The ego vehicle.
    #[getter]
    fn vehicle(&self) -> PyVehicle {
        PyVehicle {
            inner: self.inner.ego.vehicle,
        }
    }

    /// The AES calibration.
    #[getter]
    fn tuning(&self) -> PyTuning {
        PyTuning {
            inner: self.inner.tuning.clone(),
        }
    }

    /// Timers of the AES's state machine (``[state_machine]``).
    #[getter]
    fn state_machine(&self) -> PyStateMachineTiming {
        PyStateMachineTiming {
            inner: self.inner.state_machine,
        }
    }

    /// Plausibility limits of targets (``[plausibility]``).
    #[getter]
    fn plausibility(&self) -> PyPlausibilityLimits {
        PyPlausibilityLimits {
            inner: self.inner.plausibility,
        }
    }

    /// Time-gap policy of the AES (``[time_gap]``).
    #[getter]
    fn time_gap(&self) -> PyTimeGapPolicy {
        PyTimeGapPolicy {
            inner: self.inner.time_gap,
        }
    }

    /// Whether the AES skips planning in cycles without a threat
    /// (``threat_gating``).
    #[getter]
    fn threat_gating(&self) -> bool {
        self.inner.threat_gating
    }

    /// Labels of the moving targets, in file order (`target<i>.*` channels).
    #[getter]
    fn target_labels(&self) -> Vec<String> {
        self.inner.targets.iter().map(|t| t.label.clone()).collect()
    }

    /// The moving targets in file order (channels `target<i>.*`): dicts
    /// with `label`, `kind`, the size (`length_m` along its heading,
    /// `width_m`; kind defaults filled in) and the initial road position
    /// (`s_m`, `d_m`, `heading_rad` relative to the road), `speed_mps`.
    #[getter]
    #[gen_stub(override_return_type(type_repr = "builtins.list[builtins.dict[builtins.str, typing.Any]]", imports = ("builtins", "typing", "numpy", "numpy.typing")))]
    fn targets<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for t in &self.inner.targets {
            let (length_m, width_m) = t.size_m();
            let d = PyDict::new(py);
            d.set_item("label", &t.label)?;
            d.set_item("kind", t.kind.as_str())?;
            d.set_item("length_m", length_m)?;
            d.set_item("width_m", width_m)?;
            d.set_item("s_m", t.s_m)?;
            d.set_item("d_m", t.d_m)?;
            d.set_item("heading_rad", t.heading_rad)?;
            d.set_item("speed_mps", t.speed_mps)?;
            list.append(d)?;
        }
        Ok(list)
    }

    /// The static obstacles: dicts with `label`, road position `s_m`, `d_m`,
    /// `heading_rad` (relative to the road), `length_m`, `width_m`,
    /// `occludes`.
    #[getter]
    #[gen_stub(override_return_type(type_repr = "builtins.list[builtins.dict[builtins.str, typing.Any]]", imports = ("builtins", "typing", "numpy", "numpy.typing")))]
    fn obstacles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for o in &self.inner.obstacles {
            let d = PyDict::new(py);
            d.set_item("label", &o.label)?;
            d.set_item("s_m", o.s_m)?;
            d.set_item("d_m", o.d_m)?;
            d.set_item("heading_rad", o.heading_rad)?;
            d.set_item("length_m", o.length_m)?;
            d.set_item("width_m", o.width_m)?;
            d.set_item("occludes", o.occludes)?;
            list.append(d)?;
        }
        Ok(list)
    }

    /// The road: `left_edge_m`, `right_edge_m` (lateral offsets d of the
    /// edges from the reference line, m), `lane_width_m`,
    /// `curvature_per_m`, `friction_coefficient`.
    #[getter]
    #[gen_stub(override_return_type(type_repr = "builtins.dict[builtins.str, builtins.float]", imports = ("builtins", "typing", "numpy", "numpy.typing")))]
    fn road<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let r = &self.inner.road;
        let d = PyDict::new(py);
        d.set_item("left_edge_m", r.left_edge_m)?;
        d.set_item("right_edge_m", r.right_edge_m)?;
        d.set_item("lane_width_m", r.lane_width_m)?;
        d.set_item("curvature_per_m", r.curvature_per_m)?;
        d.set_item("friction_coefficient", r.friction_coefficient)?;
        Ok(d)
    }

    /// The driver (`[driver]`, `docs/scenarios.md`): `mode`
    /// (`"open_loop"`: a constant `steering_wheel_angle_rad` or the
    /// `steering_wheel_profile` of `[time_s, angle_rad]` pairs;
    /// `"lane_keeping"`: follows the lane at `lane_offset_m`, None for the
    /// ego's initial offset, with the preview time `preview_time_s`). The
    /// steady cornering start is `to_dict()["ego"]["start_cornering"]`.
    #[getter]
    #[gen_stub(override_return_type(type_repr = "builtins.dict[builtins.str, typing.Any]", imports = ("builtins", "typing", "numpy", "numpy.typing")))]
    fn driver<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let driver = &self.inner.driver;
        let d = PyDict::new(py);
        let mode = match driver.mode {
            aes_sim::scenario::DriverMode::OpenLoop => "open_loop",
            aes_sim::scenario::DriverMode::LaneKeeping => "lane_keeping",
        };
        d.set_item("mode", mode)?;
        d.set_item("steering_wheel_angle_rad", driver.steering_wheel_angle_rad)?;
        let profile: Vec<(f64, f64)> = driver
            .steering_wheel_profile
            .iter()
            .map(|[t, a]| (*t, *a))
            .collect();
        d.set_item("steering_wheel_profile", profile)?;
        d.set_item("preview_time_s", driver.preview_time_s)?;
        d.set_item("lane_offset_m", driver.lane_offset_m)?;
        Ok(d)
    }

    /// The file the scenario was read from; None for a catalog scenario or
    /// a string.
    #[getter]
    fn path(&self) -> Option<&str> {
        self.on_disk.then_some(self.file.as_str())
    }

    /// The name errors and runs refer to: the path, `scenarios/<name>.toml`
    /// for the catalog, or the `file` given to `from_toml_str`.
    #[getter]
    fn source(&self) -> &str {
        &self.file
    }

    /// The TOML document that gives this scenario.
    #[getter]
    fn toml(&self) -> &str {
        &self.toml
    }

    /// Every resolved field (defaults filled in) as nested dicts/lists.
    #[gen_stub(override_return_type(type_repr = "builtins.dict[builtins.str, typing.Any]", imports = ("builtins", "typing", "numpy", "numpy.typing")))]
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let value = toml::Value::try_from(&self.inner)
            .map_err(|e| input_error("scenario", &e.to_string(), None))?;
        toml_to_py(py, &value)
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario(name='{}', mode='{}', duration_s={}, source='{}')",
            self.inner.name,
            self.inner.control_mode.as_str(),
            self.inner.duration_s,
            self.file
        )
    }
}

/// A Python value (bool, int, float, str, list/tuple, dict) as a TOML value.
fn py_to_toml(value: &Bound<'_, PyAny>) -> Result<toml::Value, String> {
    if let Ok(b) = value.cast::<PyBool>() {
        return Ok(toml::Value::Boolean(b.is_true()));
    }
    if let Ok(s) = value.cast::<PyString>() {
        return Ok(toml::Value::String(
            s.to_cow().map_err(|e| e.to_string())?.into_owned(),
        ));
    }
    if value.is_instance_of::<PyFloat>() {
        let f: f64 = value
            .extract()
            .map_err(|_| "a float that cannot be read".to_owned())?;
        return Ok(toml::Value::Float(f));
    }
    if let Ok(i) = value.extract::<i64>() {
        return Ok(toml::Value::Integer(i));
    }
    if let Ok(d) = value.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, v) in d.iter() {
            let key: String = k
                .extract()
                .map_err(|_| "table keys must be str".to_owned())?;
            table.insert(key, py_to_toml(&v)?);
        }
        return Ok(toml::Value::Table(table));
    }
    if value.is_instance_of::<PyList>() || value.is_instance_of::<PyTuple>() {
        let mut items = Vec::new();
        for item in value.try_iter().map_err(|e| e.to_string())? {
            items.push(py_to_toml(&item.map_err(|e| e.to_string())?)?);
        }
        return Ok(toml::Value::Array(items));
    }
    if let Ok(f) = value.extract::<f64>() {
        return Ok(toml::Value::Float(f));
    }
    Err("expected a number, bool, str, list or dict".to_owned())
}

/// A TOML value as Python objects (tables → dict, arrays → list).
fn toml_to_py<'py>(py: Python<'py>, value: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        toml::Value::String(s) => s.into_pyobject(py)?.into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(f) => f.into_pyobject(py)?.into_any(),
        toml::Value::Boolean(b) => b.into_pyobject(py)?.to_owned().into_any(),
        toml::Value::Datetime(d) => d.to_string().into_pyobject(py)?.into_any(),
        toml::Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(toml_to_py(py, item)?)?;
            }
            list.into_any()
        }
        toml::Value::Table(table) => {
            let dict = PyDict::new(py);
            for (k, v) in table {
                dict.set_item(k, toml_to_py(py, v)?)?;
            }
            dict.into_any()
        }
    })
}

/// ``[(name, description)]`` of the built-in scenarios, in catalog order.
#[pyo3_stub_gen::derive::gen_stub_pyfunction]
#[pyfunction]
pub fn scenario_catalog() -> PyResult<Vec<(String, String)>> {
    catalog::catalog()
        .iter()
        .map(|(name, _)| {
            catalog::describe(name)
                .map(|d| ((*name).to_owned(), d))
                .map_err(|e| sim_error(&e))
        })
        .collect()
}

// ------------------------------------------------------------------- runs

/// One finished closed-loop run (see :func:`run_scenario`).
#[pyo3_stub_gen::derive::gen_stub_pyclass]
#[pyclass(name = "SimulationRun", module = "aes._core", frozen)]
pub struct PySimulationRun {
    controller: String,
    columns: Vec<String>,
    arrays: Vec<Py<PyArray1<f64>>>,
    summary: Py<PyDict>,
    metrics: Py<PyDict>,
    plans: Py<PyList>,
    rows: usize,
}

#[pyo3_stub_gen::derive::gen_stub_pymethods]
#[pymethods]
impl PySimulationRun {
    /// The AES state words in code order: the `status.aes.state` channel
    /// holds the index into this tuple (`aes_core::vocab`, `AesState::NAMES`).
    #[classattr]
    #[pyo3(name = "STATE_NAMES")]
    #[gen_stub(override_return_type(type_repr = "tuple[typing.Literal['off', 'standby', 'monitoring', 'warning', 'in_regulation', 'aborted'], ...]", imports = ("typing",)))]
    fn state_names(py: Python<'_>) -> PyResult<Py<PyTuple>> {
        Ok(PyTuple::new(py, AesState::NAMES)?.unbind())
    }

    /// `"aes"`, `"aeb"` or `"none"`.
    #[getter]
    #[gen_stub(override_return_type(type_repr = "typing.Literal['aes', 'aeb', 'none']", imports = ("builtins", "typing", "numpy", "numpy.typing")))]
    fn controller(&self) -> &str {
        &self.controller
    }

    /// Channel names in order of appearance (units in the names).
    #[getter]
    fn columns(&self) -> Vec<String> {
        self.columns.clone()
    }

    /// A new dict channel name → read-only float64 array (one value per
    /// controller cycle plus the final state; NaN where a channel has no
    /// value).
    #[getter]
    #[gen_stub(override_return_type(type_repr = "builtins.dict[builtins.str, numpy.typing.NDArray[numpy.float64]]", imports = ("builtins", "typing", "numpy", "numpy.typing")))]
    fn series<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for (name, array) in self.columns.iter().zip(&self.arrays) {
            dict.set_item(name, array.bind(py))?;
        }
        Ok(dict)
    }

    /// A copy of the summary dict (see `aes-sim`'s `Summary`).
    #[getter]
    #[gen_stub(override_return_type(type_repr = "builtins.dict[builtins.str, typing.Any]", imports = ("builtins", "typing", "numpy", "numpy.typing")))]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.summary.bind(py).copy()
    }

    /// A copy of the run's key figures (`aes_sim::metrics::RunMetrics`,
    /// keys as `aes simulate --json`; ∞ and "not applicable" as None).
    #[getter]
    #[gen_stub(override_return_type(type_repr = "builtins.dict[builtins.str, typing.Any]", imports = ("builtins", "typing")))]
    fn metrics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.metrics.bind(py).copy()
    }

    /// A new list of the path sets the AES acted on, one dict per event
    /// (`kind` "trigger", "replan" or "abort"); empty for other controllers.
    #[getter]
    #[gen_stub(override_return_type(type_repr = "builtins.list[builtins.dict[builtins.str, typing.Any]]", imports = ("builtins", "typing", "numpy", "numpy.typing")))]
    fn plans<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let list = PyList::empty(py);
        for item in self.plans.bind(py).iter() {
            list.append(item)?;
        }
        Ok(list)
    }

    /// Number of rows of every channel.
    fn __len__(&self) -> usize {
        self.rows
    }

    fn __repr__(&self) -> String {
        format!(
            "SimulationRun(controller='{}', rows={}, columns={})",
            self.controller,
            self.rows,
            self.columns.len()
        )
    }
}

fn collision_dict<'py>(py: Python<'py>, c: &Collision) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("time_s", c.time_s)?;
    d.set_item("with", &c.with)?;
    d.set_item("ego_speed_mps", c.ego_speed_mps)?;
    d.set_item("relative_speed_mps", c.relative_speed_mps)?;
    Ok(d)
}

fn summary_dict<'py>(py: Python<'py>, r: &SimResult) -> PyResult<Bound<'py, PyDict>> {
    let s = &r.summary;
    let d = PyDict::new(py);
    d.set_item("scenario", &s.scenario)?;
    d.set_item("controller", &s.controller)?;
    d.set_item("simulated_s", s.simulated_s)?;
    d.set_item("collision", s.collision)?;
    d.set_item(
        "first_collision",
        s.first_collision
            .as_ref()
            .map(|c| collision_dict(py, c))
            .transpose()?,
    )?;
    d.set_item("impact_speed_mps", s.impact_speed_mps)?;
    d.set_item("min_target_distance_m", s.min_target_distance_m)?;
    let by_target = PyDict::new(py);
    for (label, dist) in &s.min_distance_by_target_m {
        by_target.set_item(label, *dist)?;
    }
    d.set_item("min_distance_by_target_m", by_target)?;
    d.set_item("min_obstacle_distance_m", s.min_obstacle_distance_m)?;
    d.set_item("max_lateral_accel_mps2", s.max_lateral_accel_mps2)?;
    d.set_item("max_deceleration_mps2", s.max_deceleration_mps2)?;
    d.set_item("max_yaw_rate_radps", s.max_yaw_rate_radps)?;
    d.set_item("max_road_wheel_angle_rad", s.max_road_wheel_angle_rad)?;
    d.set_item("max_road_departure_m", s.max_road_departure_m)?;
    d.set_item("activation_time_s", s.activation_time_s)?;
    d.set_item(
        "lateral_offset_1s_after_activation_m",
        s.lateral_offset_1s_after_activation_m,
    )?;
    d.set_item("final_speed_mps", s.final_speed_mps)?;
    d.set_item("final_s_m", s.final_s_m)?;
    d.set_item("final_lateral_offset_m", s.final_lateral_offset_m)?;
    d.set_item(
        "aes_unavailable_reason",
        s.aes_unavailable_reason.as_deref(),
    )?;
    d.set_item("aes_unavailable_first_s", s.aes_unavailable_first_s)?;
    d.set_item("aes_unavailable_cycles", s.aes_unavailable_cycles)?;
    Ok(d)
}

fn metrics_dict<'py>(py: Python<'py>, m: &RunMetrics) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("scenario", &m.scenario)?;
    d.set_item("controller", &m.controller)?;
    d.set_item("collision", m.collision)?;
    d.set_item("collision_with", &m.collision_with)?;
    d.set_item("impact_speed_mps", m.impact_speed_mps)?;
    d.set_item("min_distance_m", m.min_distance_m)?;
    d.set_item("min_target_distance_m", m.min_target_distance_m)?;
    d.set_item("min_obstacle_distance_m", m.min_obstacle_distance_m)?;
    d.set_item("activated", m.activated)?;
    d.set_item("activation_time_s", m.activation_time_s)?;
    d.set_item("trigger_ttc_s", m.trigger_ttc_s)?;
    d.set_item("trigger_tte_s", m.trigger_tte_s)?;
    d.set_item("evasion_side", m.evasion_side.map(Side::as_str))?;
    d.set_item("closest_target", &m.closest_target)?;
    d.set_item("pass_side", m.pass_side.map(Side::as_str))?;
    d.set_item("passed_time_s", m.passed_time_s)?;
    d.set_item("replans", m.replans)?;
    d.set_item("aborted", m.aborted)?;
    d.set_item("max_lateral_error_m", m.max_lateral_error_m)?;
    d.set_item("max_heading_error_rad", m.max_heading_error_rad)?;
    d.set_item("max_lateral_accel_mps2", m.max_lateral_accel_mps2)?;
    d.set_item("max_deceleration_mps2", m.max_deceleration_mps2)?;
    d.set_item("max_road_wheel_angle_rad", m.max_road_wheel_angle_rad)?;
    d.set_item("max_road_departure_m", m.max_road_departure_m)?;
    d.set_item("lateral_offset_at_1s_m", m.lateral_offset_at_1s_m)?;
    d.set_item("lateral_offset_at_2s_m", m.lateral_offset_at_2s_m)?;
    d.set_item("lateral_offset_at_3s_m", m.lateral_offset_at_3s_m)?;
    d.set_item("regulation_end_time_s", m.regulation_end_time_s)?;
    d.set_item("ttc_infinite_from_s", m.ttc_infinite_from_s)?;
    d.set_item("final_speed_mps", m.final_speed_mps)?;
    d.set_item(
        "aes_unavailable_reason",
        m.aes_unavailable_reason.as_deref(),
    )?;
    d.set_item("aes_unavailable_first_s", m.aes_unavailable_first_s)?;
    d.set_item("aes_unavailable_cycles", m.aes_unavailable_cycles)?;
    d.set_item(
        "interventions",
        m.interventions
            .iter()
            .map(|i| i.as_str())
            .collect::<Vec<_>>(),
    )?;
    d.set_item("braking_time_s", m.braking_time_s)?;
    d.set_item(
        "max_deceleration_request_mps2",
        m.max_deceleration_request_mps2,
    )?;
    Ok(d)
}

fn plan_dict<'py>(py: Python<'py>, p: &PlanSnapshot) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("kind", p.event.as_str())?;
    d.set_item("time_s", p.time_s)?;
    d.set_item("frame_x_m", p.frame_x_m)?;
    d.set_item("frame_y_m", p.frame_y_m)?;
    d.set_item("frame_heading_rad", p.frame_heading_rad)?;
    d.set_item("speed_mps", p.speed_mps)?;
    let paths = PyList::empty(py);
    for path in &p.paths {
        paths.append(Py::new(py, PyPath { inner: *path })?)?;
    }
    d.set_item("paths", paths)?;
    let ev = &p.evaluations;
    d.set_item(
        "feasible",
        ev.iter().map(|e| e.feasible).collect::<Vec<_>>(),
    )?;
    d.set_item(
        "reason",
        ev.iter().map(|e| e.reason.as_str()).collect::<Vec<_>>(),
    )?;
    d.set_item("cost", ev.iter().map(|e| e.cost).collect::<Vec<_>>())?;
    d.set_item(
        "collision_time_s",
        ev.iter().map(|e| e.collision_time_s).collect::<Vec<_>>(),
    )?;
    d.set_item(
        "drivable_exit_time_s",
        ev.iter()
            .map(|e| e.drivable_exit_time_s)
            .collect::<Vec<_>>(),
    )?;
    d.set_item("selected", p.selected)?;
    Ok(d)
}

/// Read-only NumPy copy of a column.
fn frozen_array<'py>(py: Python<'py>, values: &[f64]) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let array = PyArray1::from_slice(py, values);
    let kwargs = PyDict::new(py);
    kwargs.set_item("write", false)?;
    array.as_any().call_method("setflags", (), Some(&kwargs))?;
    Ok(array)
}

/// Which controller drives a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Which {
    Aes,
    Aeb,
    None,
}

fn controller_arg(text: &str) -> PyResult<Which> {
    match text {
        "aes" => Ok(Which::Aes),
        "aeb" => Ok(Which::Aeb),
        "none" => Ok(Which::None),
        _ => Err(input_error(
            "controller",
            &format!("must be 'aes', 'aeb' or 'none' (got '{text}')"),
            None,
        )),
    }
}

fn scenario_arg(obj: &Bound<'_, PyAny>) -> PyResult<Scenario> {
    obj.cast::<PyScenario>()
        .map(|s| s.get().inner.clone())
        .map_err(|_| type_error("scenario", "an aes.Scenario", obj))
}

/// Simulated time between two checks for signals (Ctrl-C) during a run, s.
///
/// A cycle costs a few microseconds, so a chunk of 0.25 s simulated (25
/// cycles at 100 Hz) ends well within a millisecond of wall time: Ctrl-C
/// stops a run promptly, and the GIL is taken back only once per chunk.
const SIGNAL_CHECK_CHUNK_S: f64 = 0.25;

/// Runs `scenario` to its end with `controller`, in chunks of
/// [`SIGNAL_CHECK_CHUNK_S`] simulated seconds with the GIL released; between
/// chunks `Python::check_signals` raises a pending `KeyboardInterrupt` (or
/// whatever a signal handler raises), which ends the run.
///
/// # Errors
/// Scenario errors (as `aes_sim::run`); the exception of a signal handler.
fn run_interruptible<C: Controller + Send>(
    py: Python<'_>,
    scenario: &Scenario,
    controller: &mut C,
) -> PyResult<SimResult> {
    let mut sim = Simulation::new(scenario).map_err(|e| sim_error(&e))?;
    sim.set_controller_name(controller.name());
    // Whole cycles per chunk (at least one): the loop is bounded by the
    // simulator's own cycle count, whatever the rate.
    let cycles_per_chunk = (SIGNAL_CHECK_CHUNK_S * scenario.controller_rate_hz)
        .ceil()
        .clamp(1.0, 1e6) as usize;
    while !sim.is_finished() {
        py.detach(|| {
            for _ in 0..cycles_per_chunk {
                if sim.is_finished() {
                    break;
                }
                sim.step(controller);
            }
        });
        py.check_signals()?;
    }
    Ok(sim.result())
}

/// Runs ``scenario`` to its end (GIL released) with the AES, the AEB-only
/// baseline or no intervention. Deterministic: same scenario, same bits.
///
/// Signals are handled every 0.25 s of simulated time: Ctrl-C stops the run
/// and raises KeyboardInterrupt.
#[pyo3_stub_gen::derive::gen_stub_pyfunction]
#[pyfunction]
#[pyo3(signature = (scenario, *, controller = "aes"))]
pub fn run_scenario(
    py: Python<'_>,
    #[pyo3(from_py_with = scenario_arg)]
    #[gen_stub(override_type(type_repr = "Scenario", imports = ()))]
    scenario: Scenario,
    #[gen_stub(override_type(type_repr = "typing.Literal['aes', 'aeb', 'none']", imports = ("typing",)))]
    controller: &str,
) -> PyResult<PySimulationRun> {
    let controller = controller_arg(controller)?;
    let (result, plans) = match controller {
        Which::Aes => {
            let mut recorder = AesRecorder::new(&scenario).map_err(|e| sim_error(&e))?;
            let result = run_interruptible(py, &scenario, &mut recorder)?;
            (result, recorder.into_plans())
        }
        Which::Aeb => {
            let mut aeb = AebBaseline::new(&scenario.ego.vehicle, &scenario.aeb);
            (run_interruptible(py, &scenario, &mut aeb)?, Vec::new())
        }
        Which::None => (
            run_interruptible(py, &scenario, &mut NoIntervention)?,
            Vec::new(),
        ),
    };
    let metrics = RunMetrics::of(&scenario, &result, &plans);
    let mut columns = Vec::new();
    let mut arrays = Vec::new();
    for (name, column) in result.series.iter() {
        columns.push(name.to_owned());
        arrays.push(frozen_array(py, column)?.unbind());
    }
    let plan_list = PyList::empty(py);
    for p in &plans {
        plan_list.append(plan_dict(py, p)?)?;
    }
    Ok(PySimulationRun {
        controller: match controller {
            Which::Aes => "aes",
            Which::Aeb => "aeb",
            Which::None => "none",
        }
        .to_owned(),
        columns,
        arrays,
        summary: summary_dict(py, &result)?.unbind(),
        metrics: metrics_dict(py, &metrics)?.unbind(),
        plans: plan_list.unbind(),
        rows: result.series.len(),
    })
}

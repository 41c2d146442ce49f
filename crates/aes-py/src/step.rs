//! `aes.Aes`, `aes.EgoState`, `aes.StepOutput`: the one-call real-time step
//! of the whole pipeline (paper §IV-A…G), binding of [`aes_core::aes`].
//!
//! `Aes` holds the large core struct on the heap (`Box<Aes>`, see
//! [`std::mem::size_of`] of [`Aes`]). It is a regular (mutable) pyclass:
//! PyO3's runtime borrow flag serialises access, so using one instance from
//! two threads at once raises `RuntimeError` ("already borrowed") instead of
//! racing; the step itself runs without the GIL.
//!
//! Per-cycle values are never refused by `step`: a NaN or out-of-range ego
//! state, time, μ or angle is passed to the core, which reports it in
//! `StepOutput.input_issue` and blocks any intervention. Only wrong types
//! (`TypeError`) and more targets than the core's capacity (`InputError`
//! naming `targets`) raise.

use aes_core::aes::{
    Aes, AesConfig, EgoState, Faults, InputIssue, StepInput, StepOutput, TimeIssue,
};
use aes_core::control::ControlMode;
use aes_core::path::Path;
use aes_core::state_machine::{AesState, TransitionReason};
use aes_core::target::TargetSet;
use aes_core::{Tuning, Vehicle};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::config::float_repr;
use crate::control::{mode_arg, mode_name};
use crate::convert::{self, flag};
use crate::drivable::drivable_arg;
use crate::error::{core_error, type_error};
use crate::path::{PyPath, PyPathSamples};
use crate::ranking::PyPathEvaluation;
use crate::target::target_set;
use crate::trigger::decision_name;
use crate::tuning::PyTuning;
use crate::vehicle::PyVehicle;

/// The word of a state (`aes_core::vocab`).
pub fn state_name(state: AesState) -> &'static str {
    state.as_str()
}

/// The word of a transition reason (`aes_core::vocab`).
pub fn reason_name(reason: TransitionReason) -> &'static str {
    reason.as_str()
}

/// The ego's motion in a fixed odometry frame (any frame that does not move
/// with the car, consistent from cycle to cycle). Not validated here:
/// `Aes.step` reports a non-finite or out-of-range value as its
/// `input_issue` (e.g. ``"ego.speed_mps"``).
#[pyclass(name = "EgoState", module = "aes._core", frozen, eq)]
#[derive(Clone, Copy, PartialEq)]
pub struct PyEgoState {
    inner: EgoState,
}

impl PyEgoState {
    fn kwargs<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let e = &self.inner;
        let dict = PyDict::new(py);
        dict.set_item("x_m", e.x_m)?;
        dict.set_item("y_m", e.y_m)?;
        dict.set_item("heading_rad", e.heading_rad)?;
        dict.set_item("speed_mps", e.speed_mps)?;
        dict.set_item("yaw_rate_radps", e.yaw_rate_radps)?;
        dict.set_item("accel_x_mps2", e.accel_x_mps2)?;
        dict.set_item("accel_y_mps2", e.accel_y_mps2)?;
        dict.set_item("lateral_velocity_mps", e.lateral_velocity_mps)?;
        Ok(dict)
    }
}

#[pymethods]
impl PyEgoState {
    #[new]
    #[pyo3(signature = (
        *,
        x_m,
        y_m,
        heading_rad,
        speed_mps,
        yaw_rate_radps,
        accel_x_mps2 = 0.0,
        accel_y_mps2 = 0.0,
        lateral_velocity_mps = 0.0,
    ))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        #[pyo3(from_py_with = convert::x_m)] x_m: f64,
        #[pyo3(from_py_with = convert::y_m)] y_m: f64,
        #[pyo3(from_py_with = convert::heading_rad)] heading_rad: f64,
        #[pyo3(from_py_with = convert::speed_mps)] speed_mps: f64,
        #[pyo3(from_py_with = convert::yaw_rate_radps)] yaw_rate_radps: f64,
        #[pyo3(from_py_with = convert::accel_x_mps2)] accel_x_mps2: f64,
        #[pyo3(from_py_with = convert::accel_y_mps2)] accel_y_mps2: f64,
        #[pyo3(from_py_with = convert::lateral_velocity_mps)] lateral_velocity_mps: f64,
    ) -> Self {
        Self {
            inner: EgoState {
                x_m,
                y_m,
                heading_rad,
                speed_mps,
                yaw_rate_radps,
                accel_x_mps2,
                accel_y_mps2,
                lateral_velocity_mps,
            },
        }
    }

    /// A copy with the given fields changed (same keywords as the
    /// constructor).
    #[pyo3(signature = (**changes))]
    fn replace<'py>(
        slf: &Bound<'py, Self>,
        changes: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let kwargs = slf.get().kwargs(slf.py())?;
        if let Some(changes) = changes {
            kwargs.update(changes.as_mapping())?;
        }
        slf.get_type().call((), Some(&kwargs))
    }

    /// CoG x in the odometry frame, m.
    #[getter]
    fn x_m(&self) -> f64 {
        self.inner.x_m
    }

    /// CoG y in the odometry frame, m.
    #[getter]
    fn y_m(&self) -> f64 {
        self.inner.y_m
    }

    /// Heading in the odometry frame, rad.
    #[getter]
    fn heading_rad(&self) -> f64 {
        self.inner.heading_rad
    }

    /// Longitudinal speed, m/s (valid range [0, 100]).
    #[getter]
    fn speed_mps(&self) -> f64 {
        self.inner.speed_mps
    }

    /// Yaw rate, rad/s (positive to the left).
    #[getter]
    fn yaw_rate_radps(&self) -> f64 {
        self.inner.yaw_rate_radps
    }

    /// Longitudinal acceleration, m/s² (negative when braking).
    #[getter]
    fn accel_x_mps2(&self) -> f64 {
        self.inner.accel_x_mps2
    }

    /// Lateral acceleration, m/s² (positive to the left).
    #[getter]
    fn accel_y_mps2(&self) -> f64 {
        self.inner.accel_y_mps2
    }

    /// Lateral velocity of the CoG in the vehicle frame, m/s (0: unknown).
    #[getter]
    fn lateral_velocity_mps(&self) -> f64 {
        self.inner.lateral_velocity_mps
    }

    /// Pickle support.
    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
        Ok((PyTuple::empty(py), self.kwargs(py)?))
    }

    fn __repr__(&self) -> String {
        let e = &self.inner;
        format!(
            "EgoState(x_m={}, y_m={}, heading_rad={}, speed_mps={}, yaw_rate_radps={}, \
             accel_x_mps2={}, accel_y_mps2={}, lateral_velocity_mps={})",
            float_repr(e.x_m),
            float_repr(e.y_m),
            float_repr(e.heading_rad),
            float_repr(e.speed_mps),
            float_repr(e.yaw_rate_radps),
            float_repr(e.accel_x_mps2),
            float_repr(e.accel_y_mps2),
            float_repr(e.lateral_velocity_mps),
        )
    }
}

/// What one cycle of `Aes.step` decided and commands.
#[pyclass(name = "StepOutput", module = "aes._core", frozen)]
pub struct PyStepOutput {
    inner: StepOutput,
    selected_path: Option<Path>,
}

#[pymethods]
impl PyStepOutput {
    /// State after this cycle: "off", "standby", "monitoring", "warning",
    /// "in_regulation" or "aborted".
    #[getter]
    fn state(&self) -> &'static str {
        state_name(self.inner.state)
    }

    /// Why the state machine chose it (snake_case, e.g.
    /// "regulation_triggered", "manoeuvre_complete").
    #[getter]
    fn reason(&self) -> &'static str {
        reason_name(self.inner.reason)
    }

    /// The trigger decision of this cycle ("none" while regulating).
    #[getter]
    fn trigger(&self) -> &'static str {
        decision_name(self.inner.trigger)
    }

    /// Time to collision of the no-intervention path, s (inf: none).
    #[getter]
    fn ttc_s(&self) -> f64 {
        self.inner.ttc_s
    }

    /// Time to evade of the selected path, s (inf: no feasible path).
    #[getter]
    fn tte_s(&self) -> f64 {
        self.inner.tte_s
    }

    /// Road-wheel angle command, rad (the driver's angle when not steering).
    #[getter]
    fn steering_angle_rad(&self) -> f64 {
        self.inner.steering_angle_rad
    }

    /// Yaw moment realised by the differential braking, N·m (left positive).
    #[getter]
    fn yaw_moment_nm(&self) -> f64 {
        self.inner.yaw_moment_nm
    }

    /// Brake-force magnitudes [fl, fr, rl, rr], N (≥ 0), float64 (4,).
    #[getter]
    fn brake_forces_n<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_slice(py, &self.inner.brake_forces_n)
    }

    /// Lateral tracking error y_e (path − vehicle), m (0 outside regulation).
    #[getter]
    fn lateral_error_m(&self) -> f64 {
        self.inner.lateral_error_m
    }

    /// Heading tracking error ψ_e (path − vehicle), rad.
    #[getter]
    fn heading_error_rad(&self) -> f64 {
        self.inner.heading_error_rad
    }

    /// The path being driven (in regulation; in its own frame, see
    /// `Aes.active_frame`), else the selected candidate of this cycle (in
    /// the road-aligned frame at now), or None.
    #[getter]
    fn selected_path(&self) -> Option<PyPath> {
        self.selected_path.map(|inner| PyPath { inner })
    }

    /// Index of the selected candidate in `Aes.path_set()`, or None.
    #[getter]
    fn selected_index(&self) -> Option<usize> {
        self.inner.selected_index
    }

    /// A new path replaced the active one this cycle.
    #[getter]
    fn replanned(&self) -> bool {
        self.inner.replanned
    }

    /// The manoeuvre started this cycle.
    #[getter]
    fn started(&self) -> bool {
        self.inner.started
    }

    /// Paths planned this cycle.
    #[getter]
    fn paths_planned(&self) -> usize {
        self.inner.paths_planned
    }

    /// Feasible paths among them.
    #[getter]
    fn paths_feasible(&self) -> usize {
        self.inner.paths_feasible
    }

    /// Time along the active path, s (None outside regulation).
    #[getter]
    fn manoeuvre_time_s(&self) -> Option<f64> {
        self.inner.manoeuvre_time_s
    }

    /// The actuation the controller used ("steering", "braking",
    /// "combined"), or None when passive.
    #[getter]
    fn active_mode(&self) -> Option<&'static str> {
        self.inner.active_mode.map(mode_name)
    }

    /// The input the core refused this cycle, by name (e.g.
    /// "ego.speed_mps", "mu"), or None when all inputs were usable.
    #[getter]
    fn input_issue(&self) -> Option<&'static str> {
        match self.inner.input_issue {
            InputIssue::None => None,
            InputIssue::Invalid(field) => Some(field),
        }
    }

    /// Whether this cycle's `time_s` fitted the sequence of cycle times:
    /// "stale" (it did not advance: the inputs were treated as a perception
    /// loss), "jump" (more than 10 cycles forward or back: a running
    /// manoeuvre is aborted), or None (regular).
    #[getter]
    fn time_issue(&self) -> Option<&'static str> {
        match self.inner.time_issue {
            TimeIssue::None => None,
            issue @ (TimeIssue::Stale | TimeIssue::Jump) => Some(issue.as_str()),
        }
    }

    /// Targets within `tuning.max_target_range_m` used this cycle.
    #[getter]
    fn targets_in_range(&self) -> usize {
        self.inner.targets_in_range
    }

    /// Targets dropped this cycle (invalid after the frame change).
    #[getter]
    fn dropped_targets(&self) -> usize {
        self.inner.dropped_targets
    }

    /// The active path failed its validity check this cycle.
    #[getter]
    fn active_path_invalid(&self) -> bool {
        self.inner.active_path_invalid
    }

    /// The branch of the emergency policy that acted this cycle: "none",
    /// "warning", "braking" (last-moment or mitigation braking, no
    /// steering), "evading" or "evading_with_braking" (the path's
    /// pre-braking).
    #[getter]
    fn intervention(&self) -> &'static str {
        self.inner.intervention.as_str()
    }

    /// Longitudinal deceleration request, m/s² (≥ 0); `brake_forces_n`
    /// carry it.
    #[getter]
    fn deceleration_request_mps2(&self) -> f64 {
        self.inner.deceleration_request_mps2
    }

    /// Whether braking alone (from now) avoids every predicted collision
    /// (True when there is nothing to avoid).
    #[getter]
    fn braking_avoids(&self) -> bool {
        self.inner.braking_avoids
    }

    fn __repr__(&self) -> String {
        let o = &self.inner;
        format!(
            "StepOutput(state='{}', reason='{}', trigger='{}', ttc_s={}, tte_s={}, \
             steering_angle_rad={}, yaw_moment_nm={}, intervention='{}', \
             deceleration_request_mps2={})",
            state_name(o.state),
            reason_name(o.reason),
            decision_name(o.trigger),
            float_repr(o.ttc_s),
            float_repr(o.tte_s),
            float_repr(o.steering_angle_rad),
            float_repr(o.yaw_moment_nm),
            o.intervention.as_str(),
            float_repr(o.deceleration_request_mps2),
        )
    }
}

/// The AES function: configuration plus the memory carried between cycles.
#[pyclass(name = "Aes", module = "aes._core")]
pub struct PyAes {
    inner: Box<Aes>,
}

/// The `ego` argument.
fn ego_arg(obj: &Bound<'_, PyAny>) -> PyResult<EgoState> {
    obj.cast::<PyEgoState>()
        .map(|e| e.get().inner)
        .map_err(|_| type_error("ego", "an aes.EgoState", obj))
}

/// Extracts a flag argument named by the macro.
macro_rules! named_flags {
    ($($name:ident),* $(,)?) => {
        $(
            fn $name(obj: &Bound<'_, PyAny>) -> PyResult<bool> {
                flag(stringify!($name), obj)
            }
        )*
    };
}

named_flags!(
    driver_override,
    perception_ok,
    enable,
    reset,
    brake_fault,
    steering_fault,
    fatal_fault,
    driver_brake_override,
);

#[pymethods]
impl PyAes {
    /// Aes(vehicle, tuning, *, mode='combined', cycle_dt_s=0.01)
    ///
    /// `mode`: the actuation of the manoeuvre ("steering", "braking",
    /// "combined"); `cycle_dt_s`: the period of `step`, in [0.001, 1] s.
    #[new]
    #[pyo3(
        signature = (vehicle, tuning, *, mode = ControlMode::Combined, cycle_dt_s = 0.01),
        text_signature = "(vehicle, tuning, *, mode='combined', cycle_dt_s=0.01)"
    )]
    fn new(
        #[pyo3(from_py_with = convert::vehicle)] vehicle: Vehicle,
        #[pyo3(from_py_with = convert::tuning)] tuning: Tuning,
        #[pyo3(from_py_with = mode_arg)] mode: ControlMode,
        #[pyo3(from_py_with = convert::cycle_dt_s)] cycle_dt_s: f64,
    ) -> PyResult<Self> {
        let aes = Aes::new(AesConfig {
            mode,
            cycle_dt_s,
            ..AesConfig::standard(vehicle, tuning)
        })
        .map_err(core_error)?;
        Ok(Self {
            inner: Box::new(aes),
        })
    }

    /// One cycle of the whole pipeline (frames, capability estimation, path
    /// planning, rejection, ranking, selection, trigger, active-path
    /// monitoring and replanning, state control, motion control).
    ///
    /// `targets`: a sequence of `aes.Target` in the ego's current vehicle
    /// frame (x forward, y left, origin at the CoG), predictions starting
    /// now. `drivable`: the space along the road through the ego's CoG
    /// (limits relative to the ego, road curvature, blocked regions) with
    /// the ego's `heading_to_road_rad`. Runs without the GIL.
    #[pyo3(signature = (
        *,
        time_s,
        ego,
        targets,
        drivable,
        driver_steering_angle_rad = 0.0,
        driver_override = false,
        perception_ok = true,
        enable = true,
        reset = false,
        brake_fault = false,
        steering_fault = false,
        fatal_fault = false,
        mu = 1.0,
        driver_brake_override = false,
    ))]
    #[allow(clippy::too_many_arguments)]
    fn step(
        &mut self,
        py: Python<'_>,
        #[pyo3(from_py_with = convert::time_s)] time_s: f64,
        #[pyo3(from_py_with = ego_arg)] ego: EgoState,
        targets: &Bound<'_, PyAny>,
        drivable: &Bound<'_, PyAny>,
        #[pyo3(from_py_with = convert::driver_steering_angle_rad)] driver_steering_angle_rad: f64,
        #[pyo3(from_py_with = driver_override)] driver_override: bool,
        #[pyo3(from_py_with = perception_ok)] perception_ok: bool,
        #[pyo3(from_py_with = enable)] enable: bool,
        #[pyo3(from_py_with = reset)] reset: bool,
        #[pyo3(from_py_with = brake_fault)] brake_fault: bool,
        #[pyo3(from_py_with = steering_fault)] steering_fault: bool,
        #[pyo3(from_py_with = fatal_fault)] fatal_fault: bool,
        #[pyo3(from_py_with = convert::mu)] mu: f64,
        #[pyo3(from_py_with = driver_brake_override)] driver_brake_override: bool,
    ) -> PyResult<PyStepOutput> {
        let targets: Box<TargetSet> = target_set("targets", targets)?;
        let drivable = drivable_arg(drivable)?.get();
        let input = StepInput {
            time_s,
            ego,
            targets: &targets,
            drivable: &drivable.inner,
            heading_to_road_rad: drivable.heading_to_road_rad,
            driver_steering_angle_rad,
            driver_override,
            perception_ok,
            enable,
            reset,
            faults: Faults {
                brake_actuator_fault: brake_fault,
                steering_actuator_fault: steering_fault,
                fatal: fatal_fault,
            },
            mu,
            driver_brake_override,
        };
        let aes = &mut self.inner;
        let out = py.detach(|| aes.step(&input));
        let selected_path = if out.state == AesState::InRegulation {
            aes.active_path().map(|(path, _)| *path)
        } else {
            out.selected_index
                .and_then(|i| aes.path_set().paths().get(i))
                .copied()
        };
        Ok(PyStepOutput {
            inner: out,
            selected_path,
        })
    }

    /// Back to the initial memory (state "off"; the next enabled cycle
    /// initialises).
    fn reset(&mut self) {
        self.inner.reset();
    }

    /// The current state ("off", "standby", ...).
    #[getter]
    fn state(&self) -> &'static str {
        state_name(self.inner.state())
    }

    /// Replans since the last reset.
    #[getter]
    fn replans(&self) -> u32 {
        self.inner.replans()
    }

    /// The actuation of the manoeuvre ("steering", "braking", "combined").
    #[getter]
    fn mode(&self) -> &'static str {
        mode_name(self.inner.config().mode)
    }

    /// Period of `step`, s.
    #[getter]
    fn cycle_dt_s(&self) -> f64 {
        self.inner.config().cycle_dt_s
    }

    /// The vehicle.
    #[getter]
    fn vehicle(&self) -> PyVehicle {
        PyVehicle {
            inner: self.inner.config().vehicle,
        }
    }

    /// The tuning.
    #[getter]
    fn tuning(&self) -> PyTuning {
        PyTuning {
            inner: self.inner.config().tuning.clone(),
        }
    }

    /// The path set of the last cycle that planned (left paths, then right
    /// ones; road-aligned frame of that cycle).
    fn path_set(&self) -> Vec<PyPath> {
        self.inner
            .path_set()
            .paths()
            .iter()
            .map(|&inner| PyPath { inner })
            .collect()
    }

    /// The evaluations of `path_set()`, in the same order.
    fn evaluations(&self) -> Vec<PyPathEvaluation> {
        self.inner
            .evaluations()
            .iter()
            .map(|&inner| PyPathEvaluation { inner })
            .collect()
    }

    /// The path being driven (in its own frame, see `active_frame`), or None
    /// outside regulation.
    fn active_path(&self) -> Option<PyPath> {
        self.inner
            .active_path()
            .map(|(path, _)| PyPath { inner: *path })
    }

    /// Pose (x_m, y_m, heading_rad) of the active path's frame (the
    /// road-aligned frame at its t0) in the odometry frame, or None.
    #[getter]
    fn active_frame(&self) -> Option<(f64, f64, f64)> {
        self.inner
            .active_path()
            .map(|(_, pose)| (pose.x_m, pose.y_m, pose.heading_rad))
    }

    /// The active path on the fine grid (`tuning.fine_dt_s`) as handed to
    /// the motion controller, in the path's frame, or None.
    fn fine_path(&self, py: Python<'_>) -> PyResult<Option<PyPathSamples>> {
        let fine = self.inner.fine_path();
        match self.inner.active_path() {
            Some((path, _)) if !fine.is_empty() => Ok(Some(PyPathSamples::new(
                py,
                path,
                fine.samples(),
                fine.dt_s(),
            )?)),
            _ => Ok(None),
        }
    }

    fn __repr__(&self) -> String {
        format!(
            "Aes(state='{}', mode='{}', cycle_dt_s={}, replans={})",
            state_name(self.inner.state()),
            mode_name(self.inner.config().mode),
            float_repr(self.inner.config().cycle_dt_s),
            self.inner.replans()
        )
    }
}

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
use aes_core::path::Path;
use aes_core::state_machine::{AesState, TransitionReason};
use aes_core::target::TargetSet;
use aes_core::{Tuning, Vehicle};
use numpy::PyArray1;
use pyo3::prelude::*;

use crate::conditioning::{plausibility_arg, time_gap_arg, PyPlausibilityLimits, PyTimeGapPolicy};
use crate::config::{float_repr, Arg};
use crate::control::{mode_arg, mode_name};
use crate::convert::{self, flag};
use crate::drivable::drivable_arg;
use crate::error::{core_error, type_error};
use crate::path::{PyPath, PyPathSamples};
use crate::ranking::PyPathEvaluation;
use crate::record::py_record;
use crate::state_machine::{state_machine_arg, PyStateMachineTiming};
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

py_record! {
    /// The ego's motion in a fixed odometry frame (any frame that does not
    /// move with the car, consistent from cycle to cycle).
    ///
    /// Immutable, not validated: :meth:`Aes.step` reports a non-finite or
    /// out-of-range value in ``StepOutput.input_issue`` (``"ego.speed_mps"``,
    /// ...) and never raises for it. ``replace(**changes)`` returns a copy.
    #[pyclass(name = "EgoState", module = "aes._core", frozen)]
    #[derive(Clone, Copy, PartialEq)]
    pub struct PyEgoState {
        pub inner: EgoState,
    }
    name = "EgoState";
    /// A copy with the given fields changed.
    replace = all_fields;
    value {
        /// Pickle support.
        pickle;
        eq;
    }
    fields(s, py) {
        /// CoG x in the odometry frame, m.
        x_m: f64 = s.inner.x_m;
        /// CoG y in the odometry frame, m.
        y_m: f64 = s.inner.y_m;
        /// Heading in the odometry frame, rad.
        heading_rad: f64 = s.inner.heading_rad;
        /// Longitudinal speed, m/s (valid range [0, 100]).
        speed_mps: f64 = s.inner.speed_mps;
        /// Yaw rate, rad/s (positive to the left).
        yaw_rate_radps: f64 = s.inner.yaw_rate_radps;
        /// Longitudinal acceleration, m/s² (negative when braking).
        accel_x_mps2: f64 = s.inner.accel_x_mps2;
        /// Lateral acceleration, m/s² (positive to the left).
        accel_y_mps2: f64 = s.inner.accel_y_mps2;
        /// Lateral velocity of the CoG in the vehicle frame, m/s (0: unknown).
        lateral_velocity_mps: f64 = s.inner.lateral_velocity_mps;
    }
    methods {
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
    }
}

py_record! {
    /// What one cycle of :meth:`Aes.step` decided and commands.
    #[pyclass(name = "StepOutput", module = "aes._core", frozen)]
    pub struct PyStepOutput {
        pub inner: StepOutput,
        pub selected_path: Option<Path>,
    }
    name = "StepOutput";
    fields(s, py) {
        /// State after this cycle: "off", "standby", "monitoring", "warning",
        /// "in_regulation" or "aborted".
        #[stub = "typing.Literal['off', 'standby', 'monitoring', 'warning', 'in_regulation', 'aborted']"]
        state: &'static str = state_name(s.inner.state);
        /// Why the state machine chose it (snake_case, e.g.
        /// "regulation_triggered", "manoeuvre_complete").
        reason: &'static str = reason_name(s.inner.reason);
        /// The trigger decision of this cycle ("none" while regulating).
        #[stub = "typing.Literal['none', 'warning', 'regulation', 'too_late']"]
        trigger: &'static str = decision_name(s.inner.trigger);
        /// Time to collision of the no-intervention path, s (inf: none).
        ttc_s: f64 = s.inner.ttc_s;
        /// Time to evade of the selected path, s (inf: no feasible path).
        tte_s: f64 = s.inner.tte_s;
        /// Road-wheel angle command, rad (the driver's angle when not steering).
        steering_angle_rad: f64 = s.inner.steering_angle_rad;
        /// Yaw moment realised by the differential braking, N·m (left positive).
        yaw_moment_nm: f64 = s.inner.yaw_moment_nm;
        /// The branch of the emergency policy that acted this cycle: "none",
        /// "warning", "braking" (last-moment or mitigation braking, no
        /// steering), "evading" or "evading_with_braking" (the path's
        /// pre-braking).
        #[stub = "typing.Literal['none', 'warning', 'braking', 'evading', 'evading_with_braking']"]
        intervention: &'static str = s.inner.intervention.as_str();
        /// Longitudinal deceleration request, m/s² (≥ 0); `brake_forces_n`
        /// carry it.
        deceleration_request_mps2: f64 = s.inner.deceleration_request_mps2;
    }
    hidden {
        /// Brake-force magnitudes [fl, fr, rl, rr], N (≥ 0), float64 (4,).
        #[stub = "numpy.typing.NDArray[numpy.float64]"]
        brake_forces_n: Py<PyArray1<f64>> = PyArray1::from_slice(py, &s.inner.brake_forces_n).unbind();
        /// Lateral tracking error y_e (path − vehicle), m (0 outside regulation).
        lateral_error_m: f64 = s.inner.lateral_error_m;
        /// Heading tracking error ψ_e (path − vehicle), rad.
        heading_error_rad: f64 = s.inner.heading_error_rad;
        /// The path being driven (in regulation; in its own frame, see
        /// `Aes.active_frame`), else the selected candidate of this cycle (in
        /// the road-aligned frame at now), or None.
        selected_path: Option<PyPath> = s.selected_path.map(|inner| PyPath { inner });
        /// Index of the selected candidate in `Aes.path_set()`, or None.
        selected_index: Option<usize> = s.inner.selected_index;
        /// A new path replaced the active one this cycle.
        replanned: bool = s.inner.replanned;
        /// The manoeuvre started this cycle.
        started: bool = s.inner.started;
        /// Paths planned this cycle.
        paths_planned: usize = s.inner.paths_planned;
        /// Feasible paths among them.
        paths_feasible: usize = s.inner.paths_feasible;
        /// Time along the active path, s (None outside regulation).
        manoeuvre_time_s: Option<f64> = s.inner.manoeuvre_time_s;
        /// The actuation the controller used ("steering", "braking",
        /// "combined"), or None when passive.
        #[stub = "typing.Literal['steering', 'braking', 'combined'] | None"]
        active_mode: Option<&'static str> = s.inner.active_mode.map(mode_name);
        /// The input the core refused this cycle, by name (e.g.
        /// "ego.speed_mps", "mu"), or None when all inputs were usable.
        input_issue: Option<&'static str> = {
match s.inner.input_issue {
            InputIssue::None => None,
            InputIssue::Invalid(field) => Some(field),
        }
        };
        /// Why the AES could not run (plan or check its path) this cycle, by
        /// field name: an out-of-range input (as `input_issue`) or the
        /// planning's error; None when it ran.
        unavailable_reason: Option<&'static str> = s.inner.unavailable_reason;
        /// Whether this cycle's `time_s` fitted the sequence of cycle times:
        /// "stale" (it did not advance: the inputs were treated as a perception
        /// loss), "jump" (more than 10 cycles forward or back: a running
        /// manoeuvre is aborted), or None (regular).
        #[stub = "typing.Literal['stale', 'jump'] | None"]
        time_issue: Option<&'static str> = {
match s.inner.time_issue {
            TimeIssue::None => None,
            issue @ (TimeIssue::Stale | TimeIssue::Jump) => Some(issue.as_str()),
        }
        };
        /// Targets within `tuning.max_target_range_m` used this cycle.
        targets_in_range: usize = s.inner.targets_in_range;
        /// Targets dropped this cycle (invalid after the frame change).
        dropped_targets: usize = s.inner.dropped_targets;
        /// The active path failed its validity check this cycle.
        active_path_invalid: bool = s.inner.active_path_invalid;
        /// Whether braking alone (from now) avoids every predicted collision
        /// (True when there is nothing to avoid).
        braking_avoids: bool = s.inner.braking_avoids;
    }
    methods {}
}

/// The AES function (paper Fig. "Proposed architecture"): configuration
/// plus the memory carried between cycles.
///
/// Each :meth:`step` runs every block once: capability estimation, path
/// planning, rejection, ranking and selection, the TTC/TTE trigger,
/// monitoring and replanning of the active path, state control and motion
/// control. The core struct lives on the heap. PyO3's borrow flag
/// serialises access: using one instance from two threads at once raises
/// ``RuntimeError`` rather than racing.
///
/// Args:
///     vehicle: the car.
///     tuning: the calibration.
///     mode: the actuation of the manoeuvre.
///     cycle_dt_s: period of :meth:`step`, in [0.001, 1] s.
///     state_machine: timers of the state machine
///         (:class:`StateMachineTiming` or a dict of its fields; None: the
///         standard timing).
///     plausibility: when a target is a perception fault
///         (:class:`PlausibilityLimits` or a dict; None: the standard
///         limits).
///     time_gap: when a cycle time is a jump (:class:`TimeGapPolicy` or a
///         dict; None: the standard policy).
///     threat_gating: skip planning in cycles without a threat, with the
///         same decisions (the real-time default); False plans every cycle.
///
/// These are the sections of the core's one configuration
/// (``aes_core::aes::AesConfig``), validated together once, here; the
/// scenario file sets the same sections (``docs/scenarios.md``).
///
/// Raises:
///     InputError: an invalid ``cycle_dt_s`` or ``mode``, or a section's
///         field (the message names it).
///     TypeError: an argument of the wrong type.
#[pyo3_stub_gen::derive::gen_stub_pyclass]
#[pyclass(name = "Aes", module = "aes._core")]
pub struct PyAes {
    inner: Box<Aes>,
}

/// The `mode` argument as its word (the signature's default is a word, so
/// the stub and `help()` show `mode='combined'`).
fn mode_word(obj: &Bound<'_, PyAny>) -> PyResult<&'static str> {
    mode_arg(obj).map(mode_name)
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
    threat_gating,
    driver_override,
    perception_ok,
    enable,
    reset,
    brake_fault,
    steering_fault,
    fatal_fault,
    driver_brake_override,
);

#[pyo3_stub_gen::derive::gen_stub_pymethods]
#[pymethods]
impl PyAes {
    /// Aes(vehicle, tuning, *, mode='combined', cycle_dt_s=0.01, state_machine=None, plausibility=None, time_gap=None, threat_gating=True)
    ///
    /// `mode`: the actuation of the manoeuvre ("steering", "braking",
    /// "combined"); `cycle_dt_s`: the period of `step`, in [0.001, 1] s;
    /// `state_machine`, `plausibility`, `time_gap`: the sections of the
    /// configuration (typed objects or dicts of their fields, None for the
    /// standard ones); `threat_gating`: skip planning without a threat.
    #[new]
    #[pyo3(
        signature = (
            vehicle,
            tuning,
            *,
            mode = "combined",
            cycle_dt_s = 0.01,
            state_machine = None,
            plausibility = None,
            time_gap = None,
            threat_gating = true,
        ),
        text_signature = "(vehicle, tuning, *, mode='combined', cycle_dt_s=0.01, state_machine=None, plausibility=None, time_gap=None, threat_gating=True)"
    )]
    #[allow(clippy::too_many_arguments)]
    fn new(
        py: Python<'_>,
        vehicle: Arg<Vehicle>,
        tuning: Arg<Tuning>,
        #[pyo3(from_py_with = mode_word)]
        #[gen_stub(override_type(type_repr = "typing.Literal['steering', 'braking', 'combined']", imports = ("typing",)))]
        mode: &'static str,
        #[pyo3(from_py_with = convert::cycle_dt_s)] cycle_dt_s: f64,
        #[gen_stub(override_type(type_repr = "StateMachineTiming | dict[str, float] | None", imports = ()))]
        state_machine: Option<&Bound<'_, PyAny>>,
        #[gen_stub(override_type(type_repr = "PlausibilityLimits | dict[str, float] | None", imports = ()))]
        plausibility: Option<&Bound<'_, PyAny>>,
        #[gen_stub(override_type(type_repr = "TimeGapPolicy | dict[str, float] | None", imports = ()))]
        time_gap: Option<&Bound<'_, PyAny>>,
        #[pyo3(from_py_with = threat_gating)] threat_gating: bool,
    ) -> PyResult<Self> {
        let mode = mode_arg(&pyo3::types::PyString::new(py, mode))?;
        let aes = Aes::new(AesConfig {
            mode,
            cycle_dt_s,
            state_machine: state_machine_arg(state_machine)?,
            plausibility: plausibility_arg(plausibility)?,
            time_gap: time_gap_arg(time_gap)?,
            threat_gating,
            ..AesConfig::standard(vehicle.0, tuning.0)
        })
        .map_err(core_error)?;
        Ok(Self {
            inner: Box::new(aes),
        })
    }

    /// One cycle of the whole pipeline.
    ///
    /// Args:
    ///     time_s: time of this cycle, s (monotonic).
    ///     ego: the ego's motion in the odometry frame.
    ///     targets: in the ego's current vehicle frame (x forward, y left,
    ///         origin at the CoG), predictions starting now.
    ///     drivable: the space along the road through the ego's CoG (limits
    ///         relative to the ego), with the ego's ``heading_to_road_rad``.
    ///     driver_steering_angle_rad: measured road-wheel angle, rad.
    ///     driver_override: the driver acts against the manoeuvre.
    ///     perception_ok: perception delivers a valid object list.
    ///     enable: the function is switched on.
    ///     reset: re-initialise after a fatal fault.
    ///     brake_fault, steering_fault: the actuator cannot follow commands.
    ///     fatal_fault: rules out further operation (latched until reset).
    ///     mu: tyre-road friction estimate, valid range [0.05, 1.5].
    ///
    /// Never raises for a per-cycle value (NaN, out of range): the core
    /// reports it in ``input_issue`` and does not intervene. Runs without the
    /// GIL.
    ///
    /// Raises:
    ///     TypeError: an argument of the wrong type (flags must be bool).
    ///     InputError: more than ``Target.MAX_TARGETS`` targets.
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
        #[pyo3(from_py_with = ego_arg)]
        #[gen_stub(override_type(type_repr = "EgoState", imports = ()))]
        ego: EgoState,
        #[gen_stub(override_type(type_repr = "collections.abc.Iterable[Target]", imports = ("collections.abc",)))]
        targets: &Bound<'_, PyAny>,
        #[gen_stub(override_type(type_repr = "DrivableSpace", imports = ()))] drivable: &Bound<
            '_,
            PyAny,
        >,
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
    #[gen_stub(override_return_type(type_repr = "typing.Literal['off', 'standby', 'monitoring', 'warning', 'in_regulation', 'aborted']", imports = ("typing",)))]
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
    #[gen_stub(override_return_type(type_repr = "typing.Literal['steering', 'braking', 'combined']", imports = ("typing",)))]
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

    /// The timers of the state machine.
    #[getter]
    fn state_machine(&self) -> PyStateMachineTiming {
        PyStateMachineTiming {
            inner: self.inner.config().state_machine,
        }
    }

    /// The plausibility limits of targets.
    #[getter]
    fn plausibility(&self) -> PyPlausibilityLimits {
        PyPlausibilityLimits {
            inner: self.inner.config().plausibility,
        }
    }

    /// The time-gap policy.
    #[getter]
    fn time_gap(&self) -> PyTimeGapPolicy {
        PyTimeGapPolicy {
            inner: self.inner.config().time_gap,
        }
    }

    /// Whether cycles without a threat skip planning.
    #[getter]
    fn threat_gating(&self) -> bool {
        self.inner.config().threat_gating
    }

    /// The path set of the last cycle that planned (left, then right;
    /// road-aligned frame of that cycle).
    fn path_set(&self) -> Vec<PyPath> {
        self.inner
            .path_set()
            .paths()
            .iter()
            .map(|&inner| PyPath { inner })
            .collect()
    }

    /// The evaluations of :meth:`path_set`, in the same order.
    fn evaluations(&self) -> Vec<PyPathEvaluation> {
        self.inner
            .evaluations()
            .iter()
            .map(|&inner| PyPathEvaluation { inner })
            .collect()
    }

    /// The path being driven (in its own frame, see :attr:`active_frame`),
    /// or None outside regulation.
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

//! `aes.Tuning`: the calibration of every block (binding of
//! [`aes_core::Tuning`]).
//!
//! Frozen like `Vehicle`. Every keyword is optional and defaults to
//! `Tuning::standard()`; a TOML file, in contrast, must name every field.

use std::hash::{Hash, Hasher};
use std::path::PathBuf;

use aes_core::limits::{LATERAL_ACCEL_TABLE_LEN, MAX_PATHS_PER_SIDE};
use aes_core::policy::InterventionPolicy;
use aes_core::{LateralAccelPoint, Tuning};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList, PyString, PyTuple};

use crate::config::{
    float_repr, hash_bits, keyword_items, load_toml, path_arg, save_toml, unexpected_keyword,
};
use crate::convert::{self, flag, integer, real};
use crate::error::{core_error, core_error_in, input_error, type_error};

/// How a field is converted from and to Python.
#[derive(Clone, Copy)]
enum Kind {
    Real(fn(&Tuning) -> f64, fn(&mut Tuning, f64)),
    Count,
    Flag(fn(&Tuning) -> bool, fn(&mut Tuning, bool)),
    Table,
    Poles,
    Policy,
}

/// One field of [`Tuning`].
struct Field {
    name: &'static str,
    kind: Kind,
}

macro_rules! flag {
    ($name:ident) => {
        Field {
            name: stringify!($name),
            kind: Kind::Flag(|t| t.$name, |t, x| t.$name = x),
        }
    };
}

macro_rules! real {
    ($name:ident) => {
        Field {
            name: stringify!($name),
            kind: Kind::Real(|t| t.$name, |t, x| t.$name = x),
        }
    };
}

/// Every field of [`Tuning`], in declaration (and TOML) order.
const FIELDS: [Field; 28] = [
    real!(prebrake_time_s),
    flag!(use_prebraking),
    real!(max_heading_rad),
    real!(max_curvature_rate_per_m_s),
    real!(counter_steer_ratio),
    Field {
        name: "paths_per_side",
        kind: Kind::Count,
    },
    real!(stabilisation_time_s),
    real!(presample_dt_s),
    real!(lateral_margin_m),
    flag!(extra_offset),
    real!(min_speed_mps),
    Field {
        name: "lateral_accel_threshold",
        kind: Kind::Table,
    },
    real!(coarse_dt_s),
    real!(fine_dt_s),
    real!(safety_margin_m),
    real!(cost_weight_lateral_accel),
    real!(cost_weight_longitudinal_accel),
    real!(cost_weight_proximity),
    real!(proximity_reference_distance_m),
    real!(tte_factor),
    real!(trigger_margin_s),
    real!(warning_time_s),
    real!(max_target_range_m),
    Field {
        name: "controller_poles_per_s",
        kind: Kind::Poles,
    },
    real!(brake_split_front),
    real!(combined_brake_share),
    Field {
        name: "intervention_policy",
        kind: Kind::Policy,
    },
    real!(brake_margin_s),
];

const THRESHOLD_EXPECTED: &str = "a list of (speed_mps, lateral_accel_mps2) pairs";

/// The threshold table as `(speed_mps, lateral_accel_mps2)` pairs.
fn threshold_pairs(tuning: &Tuning) -> Vec<(f64, f64)> {
    tuning
        .lateral_accel_threshold
        .iter()
        .map(|p| (p.speed_mps, p.lateral_accel_mps2))
        .collect()
}

/// The items of an iterable (list, tuple, NumPy array, ...; not a string,
/// bytes or a mapping), at most `max` of them (an error beyond, so that an
/// endless iterator cannot hang the call).
fn bounded_items<'py>(
    field: &str,
    obj: &Bound<'py, PyAny>,
    max: usize,
    expected: &str,
    too_many: &dyn Fn() -> String,
) -> PyResult<Vec<Bound<'py, PyAny>>> {
    if obj.is_instance_of::<PyString>()
        || obj.is_instance_of::<PyBytes>()
        || obj.is_instance_of::<PyDict>()
    {
        return Err(type_error(field, expected, obj));
    }
    let iter = obj
        .try_iter()
        .map_err(|_| type_error(field, expected, obj))?;
    let mut items = Vec::new();
    for item in iter {
        if items.len() >= max {
            return Err(input_error(field, &too_many(), None));
        }
        items.push(item?);
    }
    Ok(items)
}

/// Exactly `len` items of an iterable.
fn fixed_items<'py>(
    field: &str,
    obj: &Bound<'py, PyAny>,
    len: usize,
    expected: &str,
) -> PyResult<Vec<Bound<'py, PyAny>>> {
    let message = || format!("expected {len} values, got more");
    let items = bounded_items(field, obj, len, expected, &message)?;
    if items.len() == len {
        Ok(items)
    } else {
        Err(input_error(
            field,
            &format!("expected {len} values, got {}", items.len()),
            None,
        ))
    }
}

/// Sets the threshold table of `tuning` from an iterable of pairs.
fn set_threshold(tuning: &mut Tuning, obj: &Bound<'_, PyAny>) -> PyResult<()> {
    const FIELD: &str = "lateral_accel_threshold";
    let too_many = || format!("more than the capacity of {LATERAL_ACCEL_TABLE_LEN} points");
    let items = bounded_items(
        FIELD,
        obj,
        LATERAL_ACCEL_TABLE_LEN,
        THRESHOLD_EXPECTED,
        &too_many,
    )?;
    let table = &mut tuning.lateral_accel_threshold;
    table.clear();
    for item in &items {
        let pair = fixed_items(FIELD, item, 2, THRESHOLD_EXPECTED)?;
        let (Some(speed), Some(accel)) = (pair.first(), pair.get(1)) else {
            return Err(type_error(FIELD, THRESHOLD_EXPECTED, item));
        };
        let point = LateralAccelPoint {
            speed_mps: real("lateral_accel_threshold.speed_mps", speed)?,
            lateral_accel_mps2: real("lateral_accel_threshold.lateral_accel_mps2", accel)?,
        };
        table
            .push(point)
            .map_err(|_| input_error(FIELD, &too_many(), None))?;
    }
    Ok(())
}

impl Field {
    /// Sets this field of `tuning` from a Python value.
    fn apply(&self, tuning: &mut Tuning, obj: &Bound<'_, PyAny>) -> PyResult<()> {
        match self.kind {
            Kind::Real(_, set) => set(tuning, real(self.name, obj)?),
            Kind::Count => {
                let hi = i64::try_from(MAX_PATHS_PER_SIDE).unwrap_or(i64::MAX);
                let n = integer(self.name, obj, 1, hi)?;
                tuning.paths_per_side = usize::try_from(n).unwrap_or(0);
            }
            Kind::Flag(_, set) => set(tuning, flag(self.name, obj)?),
            Kind::Table => set_threshold(tuning, obj)?,
            Kind::Poles => {
                let poles = fixed_items(self.name, obj, 2, "a pair of real numbers")?;
                for (slot, pole) in tuning.controller_poles_per_s.iter_mut().zip(&poles) {
                    *slot = real(self.name, pole)?;
                }
            }
            Kind::Policy => {
                const EXPECTED: &str = "one of 'brake_first', 'warn_first', 'paper'";
                let word = obj
                    .cast::<PyString>()
                    .map_err(|_| type_error(self.name, EXPECTED, obj))?;
                let word = word.to_str()?;
                tuning.intervention_policy = word
                    .parse::<InterventionPolicy>()
                    .map_err(|e| input_error(self.name, &e.to_string(), None))?;
            }
        }
        Ok(())
    }

    /// This field of `tuning` as a Python value.
    fn read<'py>(&self, py: Python<'py>, tuning: &Tuning) -> PyResult<Bound<'py, PyAny>> {
        Ok(match self.kind {
            Kind::Real(get, _) => get(tuning).into_pyobject(py)?.into_any(),
            Kind::Count => tuning.paths_per_side.into_pyobject(py)?.into_any(),
            Kind::Flag(get, _) => get(tuning).into_pyobject(py)?.to_owned().into_any(),
            Kind::Table => {
                let pairs = threshold_pairs(tuning)
                    .into_iter()
                    .map(|(s, a)| PyTuple::new(py, [s, a]))
                    .collect::<PyResult<Vec<_>>>()?;
                PyList::new(py, pairs)?.into_any()
            }
            Kind::Poles => PyTuple::new(py, tuning.controller_poles_per_s)?.into_any(),
            Kind::Policy => PyString::new(py, tuning.intervention_policy.as_str()).into_any(),
        })
    }

    /// Feeds this field of `tuning` to a hasher (consistent with `==`).
    fn hash<H: Hasher>(&self, tuning: &Tuning, state: &mut H) {
        match self.kind {
            Kind::Real(get, _) => hash_bits(get(tuning)).hash(state),
            Kind::Count => tuning.paths_per_side.hash(state),
            Kind::Flag(get, _) => get(tuning).hash(state),
            Kind::Table => {
                for p in &tuning.lateral_accel_threshold {
                    hash_bits(p.speed_mps).hash(state);
                    hash_bits(p.lateral_accel_mps2).hash(state);
                }
            }
            Kind::Poles => {
                for p in tuning.controller_poles_per_s {
                    hash_bits(p).hash(state);
                }
            }
            Kind::Policy => tuning.intervention_policy.hash(state),
        }
    }

    /// `repr` of this field's value.
    fn repr(&self, tuning: &Tuning) -> String {
        match self.kind {
            Kind::Real(get, _) => float_repr(get(tuning)),
            Kind::Count => tuning.paths_per_side.to_string(),
            Kind::Flag(get, _) => if get(tuning) { "True" } else { "False" }.to_owned(),
            Kind::Table => {
                let pairs: Vec<String> = tuning
                    .lateral_accel_threshold
                    .iter()
                    .map(|p| {
                        format!(
                            "({}, {})",
                            float_repr(p.speed_mps),
                            float_repr(p.lateral_accel_mps2)
                        )
                    })
                    .collect();
                format!("[{}]", pairs.join(", "))
            }
            Kind::Poles => {
                let [a, b] = tuning.controller_poles_per_s;
                format!("({}, {})", float_repr(a), float_repr(b))
            }
            Kind::Policy => format!("'{}'", tuning.intervention_policy.as_str()),
        }
    }
}

/// Compile-time reminder: adding a field to [`Tuning`] breaks this
/// destructuring until the field is also added to [`FIELDS`] (and a getter).
#[allow(dead_code)]
fn all_fields_are_bound(t: &Tuning) {
    let Tuning {
        prebrake_time_s: _,
        use_prebraking: _,
        max_heading_rad: _,
        max_curvature_rate_per_m_s: _,
        counter_steer_ratio: _,
        paths_per_side: _,
        stabilisation_time_s: _,
        presample_dt_s: _,
        lateral_margin_m: _,
        extra_offset: _,
        min_speed_mps: _,
        lateral_accel_threshold: _,
        coarse_dt_s: _,
        fine_dt_s: _,
        safety_margin_m: _,
        cost_weight_lateral_accel: _,
        cost_weight_longitudinal_accel: _,
        cost_weight_proximity: _,
        proximity_reference_distance_m: _,
        tte_factor: _,
        trigger_margin_s: _,
        warning_time_s: _,
        max_target_range_m: _,
        controller_poles_per_s: _,
        brake_split_front: _,
        combined_brake_share: _,
        intervention_policy: _,
        brake_margin_s: _,
    } = t;
}

/// Calibration of every block of the AES pipeline.
///
/// Every field is an optional keyword argument defaulting to
/// `Tuning.standard()` (documented in the Rust docs of `Tuning::standard`).
/// Instances are immutable; `replace(**changes)` returns a validated copy.
#[pyclass(name = "Tuning", module = "aes._core", frozen, eq, hash)]
#[derive(Clone, PartialEq)]
pub struct PyTuning {
    /// The validated core value.
    pub inner: Tuning,
}

impl Hash for PyTuning {
    fn hash<H: Hasher>(&self, state: &mut H) {
        for field in &FIELDS {
            field.hash(&self.inner, state);
        }
    }
}

impl PyTuning {
    /// `base` with the keyword arguments applied, validated.
    fn with_keywords(base: &Tuning, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let mut tuning = base.clone();
        for (name, value) in keyword_items(kwargs)? {
            let Some(field) = FIELDS.iter().find(|f| f.name == name) else {
                let valid: Vec<&str> = FIELDS.iter().map(|f| f.name).collect();
                return Err(unexpected_keyword("Tuning", &name, &valid));
            };
            field.apply(&mut tuning, &value)?;
        }
        tuning.validate().map_err(core_error)?;
        Ok(Self { inner: tuning })
    }
}

#[pymethods]
impl PyTuning {
    #[new]
    #[pyo3(signature = (**fields))]
    fn new(fields: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        Self::with_keywords(&Tuning::standard(), fields)
    }

    /// The default calibration `Tuning::standard()`.
    #[staticmethod]
    fn standard() -> Self {
        Self {
            inner: Tuning::standard(),
        }
    }

    /// A validated copy with the given fields changed.
    #[pyo3(signature = (**changes))]
    fn replace(&self, changes: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        Self::with_keywords(&self.inner, changes)
    }

    /// Reads a tuning from a TOML file that names every field exactly once
    /// (the threshold table as `[[lateral_accel_threshold]]` entries with
    /// `speed_mps` and `lateral_accel_mps2`).
    #[staticmethod]
    fn from_toml(#[pyo3(from_py_with = path_arg)] path: PathBuf) -> PyResult<Self> {
        let tuning: Tuning = load_toml(&path)?;
        tuning
            .validate()
            .map_err(|e| core_error_in(e, Some(&path)))?;
        Ok(Self { inner: tuning })
    }

    /// Writes the tuning to a TOML file (every field; `from_toml` reads it
    /// back bit for bit).
    fn to_toml(&self, #[pyo3(from_py_with = path_arg)] path: PathBuf) -> PyResult<()> {
        save_toml(&path, "# aes tuning (SI units)", &self.inner)
    }

    /// The fields as a dict (`Tuning(**t.to_dict()) == t`).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for field in &FIELDS {
            dict.set_item(field.name, field.read(py, &self.inner)?)?;
        }
        Ok(dict)
    }

    /// Pickle support: `Tuning.__new__(**self.to_dict())` rebuilds (and
    /// re-validates) the value.
    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
        Ok((PyTuple::empty(py), self.to_dict(py)?))
    }

    fn __repr__(&self) -> String {
        let body: Vec<String> = FIELDS
            .iter()
            .map(|f| format!("{}={}", f.name, f.repr(&self.inner)))
            .collect();
        format!("Tuning({})", body.join(", "))
    }

    /// The lateral-acceleration threshold a_y,threshold(v) at `speed_mps`,
    /// m/s² (linear interpolation in the table, constant beyond its ends).
    #[pyo3(signature = (speed_mps))]
    fn lateral_accel_threshold_at(
        &self,
        #[pyo3(from_py_with = convert::speed_mps)] speed_mps: f64,
    ) -> f64 {
        self.inner.lateral_accel_threshold_at(speed_mps)
    }

    /// Pre-braking duration t_pb = t1 − t0 in scenarios 1–3, s.
    #[getter]
    fn prebrake_time_s(&self) -> f64 {
        self.inner.prebrake_time_s
    }

    /// Whether the real-time step plans with pre-braking (scenarios 1–3) or
    /// without (scenarios 4–6).
    #[getter]
    fn use_prebraking(&self) -> bool {
        self.inner.use_prebraking
    }

    /// Largest heading ψ_max relative to the road during the manoeuvre, rad.
    #[getter]
    fn max_heading_rad(&self) -> f64 {
        self.inner.max_heading_rad
    }

    /// Largest curvature rate ρ̇_max, 1/(m·s).
    #[getter]
    fn max_curvature_rate_per_m_s(&self) -> f64 {
        self.inner.max_curvature_rate_per_m_s
    }

    /// Counter-steer ratio i_sb < 1: abs(ρ6) ≤ i_sb·abs(ρ2).
    #[getter]
    fn counter_steer_ratio(&self) -> f64 {
        self.inner.counter_steer_ratio
    }

    /// Paths per side n_tot (1…16).
    #[getter]
    fn paths_per_side(&self) -> usize {
        self.inner.paths_per_side
    }

    /// Stabilisation phase t9 − t8, s.
    #[getter]
    fn stabilisation_time_s(&self) -> f64 {
        self.inner.stabilisation_time_s
    }

    /// Step of the pre-sampling (discrete Fresnel) integration, s.
    #[getter]
    fn presample_dt_s(&self) -> f64 {
        self.inner.presample_dt_s
    }

    /// Clearance kept between the body and the drivable-space edges, m.
    #[getter]
    fn lateral_margin_m(&self) -> f64 {
        self.inner.lateral_margin_m
    }

    /// Use the t4→t5 straight phase to carry the widest path to the edge.
    #[getter]
    fn extra_offset(&self) -> bool {
        self.inner.extra_offset
    }

    /// Below this speed no evasive path is planned, m/s.
    #[getter]
    fn min_speed_mps(&self) -> f64 {
        self.inner.min_speed_mps
    }

    /// Speed-scheduled lateral-acceleration threshold: (speed_mps, lateral_accel_mps2) pairs, speeds strictly increasing; linear in between, constant outside.
    #[getter]
    fn lateral_accel_threshold(&self) -> Vec<(f64, f64)> {
        threshold_pairs(&self.inner)
    }

    /// Step of the coarse time grid of the collision check, s.
    #[getter]
    fn coarse_dt_s(&self) -> f64 {
        self.inner.coarse_dt_s
    }

    /// Step of the fine grid handed to the motion controller, s.
    #[getter]
    fn fine_dt_s(&self) -> f64 {
        self.inner.fine_dt_s
    }

    /// Extra margin around the ego body in the collision check, m.
    #[getter]
    fn safety_margin_m(&self) -> f64 {
        self.inner.safety_margin_m
    }

    /// Weight K_ay of the lateral-acceleration severity, s²/m.
    #[getter]
    fn cost_weight_lateral_accel(&self) -> f64 {
        self.inner.cost_weight_lateral_accel
    }

    /// Weight K_ax of the longitudinal-acceleration severity, s²/m.
    #[getter]
    fn cost_weight_longitudinal_accel(&self) -> f64 {
        self.inner.cost_weight_longitudinal_accel
    }

    /// Weight K_prox of the proximity cost, dimensionless.
    #[getter]
    fn cost_weight_proximity(&self) -> f64 {
        self.inner.cost_weight_proximity
    }

    /// Distance scale of the proximity cost, m.
    #[getter]
    fn proximity_reference_distance_m(&self) -> f64 {
        self.inner.proximity_reference_distance_m
    }

    /// TTE = tte_factor · (t8 − t0), dimensionless in (0, 1].
    #[getter]
    fn tte_factor(&self) -> f64 {
        self.inner.tte_factor
    }

    /// Trigger window t_margin, s.
    #[getter]
    fn trigger_margin_s(&self) -> f64 {
        self.inner.trigger_margin_s
    }

    /// Warning time t_warning, s.
    #[getter]
    fn warning_time_s(&self) -> f64 {
        self.inner.warning_time_s
    }

    /// Targets farther than this from the ego are out of range, m.
    #[getter]
    fn max_target_range_m(&self) -> f64 {
        self.inner.max_target_range_m
    }

    /// The two freely placed closed-loop poles (σ1, σ2), real and < 0, 1/s.
    #[getter]
    fn controller_poles_per_s(&self) -> (f64, f64) {
        let [a, b] = self.inner.controller_poles_per_s;
        (a, b)
    }

    /// Front share i_f of the differential brake force (i_r = 1 − i_f).
    #[getter]
    fn brake_split_front(&self) -> f64 {
        self.inner.brake_split_front
    }

    /// Share of the virtual control effort given to differential braking in the combined mode, in [0, 1].
    #[getter]
    fn combined_brake_share(&self) -> f64 {
        self.inner.combined_brake_share
    }

    /// Which branch acts while braking alone still avoids: "brake_first"
    /// (default: brake at the last moment, steer only when braking can no
    /// longer avoid), "warn_first" (warn instead of braking), "paper" (the
    /// paper's trigger alone).
    #[getter]
    fn intervention_policy(&self) -> &'static str {
        self.inner.intervention_policy.as_str()
    }

    /// Decision margin of the last-moment braking, s, in [0, 2].
    #[getter]
    fn brake_margin_s(&self) -> f64 {
        self.inner.brake_margin_s
    }
}

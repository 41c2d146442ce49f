//! `aes.Tuning`: the calibration of every block (binding of
//! [`aes_core::Tuning`]).
//!
//! Frozen like `Vehicle`. Every keyword is optional and defaults to
//! `Tuning::standard()`; a TOML file, in contrast, must name every field.

use std::path::PathBuf;

use aes_core::limits::{LATERAL_ACCEL_TABLE_LEN, MAX_PATHS_PER_SIDE};
use aes_core::policy::InterventionPolicy;
use aes_core::{LateralAccelPoint, Tuning};
use pyo3::prelude::*;
use pyo3::types::PyString;

use crate::config::{load_checked_toml, save_toml, Arg, ArgValue};
use crate::convert::{self, bounded_items_or, flag, integer, real};
use crate::error::{input_error, type_error};
use crate::record::py_record;

const THRESHOLD_EXPECTED: &str = "a list of (speed_mps, lateral_accel_mps2) pairs";

/// The threshold table as `(speed_mps, lateral_accel_mps2)` pairs.
fn threshold_pairs(tuning: &Tuning) -> Vec<(f64, f64)> {
    tuning
        .lateral_accel_threshold
        .iter()
        .map(|p| (p.speed_mps, p.lateral_accel_mps2))
        .collect()
}

/// Exactly `len` items of an iterable.
fn fixed_items<'py>(
    field: &str,
    obj: &Bound<'py, PyAny>,
    len: usize,
    expected: &str,
) -> PyResult<Vec<Bound<'py, PyAny>>> {
    let message = || format!("expected {len} values, got more");
    let items = bounded_items_or(field, obj, len, expected, &message)?;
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

/// The threshold table from an iterable of `(speed_mps, lateral_accel_mps2)`
/// pairs (field `FIELD`).
fn threshold_table(
    field: &str,
    obj: &Bound<'_, PyAny>,
) -> PyResult<heapless::Vec<LateralAccelPoint, LATERAL_ACCEL_TABLE_LEN>> {
    const FIELD: &str = "lateral_accel_threshold";
    debug_assert_eq!(field, FIELD);
    let too_many = || format!("more than the capacity of {LATERAL_ACCEL_TABLE_LEN} points");
    let items = bounded_items_or(
        FIELD,
        obj,
        LATERAL_ACCEL_TABLE_LEN,
        THRESHOLD_EXPECTED,
        &too_many,
    )?;
    let mut table = heapless::Vec::new();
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
    Ok(table)
}

/// The number of paths per side, 1…`MAX_PATHS_PER_SIDE`.
fn paths_count(field: &str, obj: &Bound<'_, PyAny>) -> PyResult<usize> {
    let hi = i64::try_from(MAX_PATHS_PER_SIDE).unwrap_or(i64::MAX);
    let n = integer(field, obj, 1, hi)?;
    usize::try_from(n).map_err(|_| input_error(field, "must be a positive integer", None))
}

/// An intervention policy by its word.
fn policy_word(field: &str, obj: &Bound<'_, PyAny>) -> PyResult<InterventionPolicy> {
    const EXPECTED: &str = "one of 'brake_first', 'warn_first', 'paper'";
    let word = obj
        .cast::<PyString>()
        .map_err(|_| type_error(field, EXPECTED, obj))?;
    word.to_str()?
        .parse::<InterventionPolicy>()
        .map_err(|e| input_error(field, &e.to_string(), None))
}

/// A pair of real poles.
fn poles(field: &str, obj: &Bound<'_, PyAny>) -> PyResult<[f64; 2]> {
    let items = fixed_items(field, obj, 2, "a pair of real numbers")?;
    let mut poles = [0.0; 2];
    for (slot, pole) in poles.iter_mut().zip(&items) {
        *slot = real(field, pole)?;
    }
    Ok(poles)
}

/// Compile-time reminder: adding a field to [`Tuning`] breaks this
/// destructuring until the field is also added to the `py_record!` declaration below.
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
        max_friction_utilisation: _,
        coarse_dt_s: _,
        fine_dt_s: _,
        safety_margin_m: _,
        cost_weight_lateral_accel: _,
        cost_weight_longitudinal_accel: _,
        cost_weight_proximity: _,
        proximity_reference_distance_m: _,
        post_manoeuvre_horizon_s: _,
        tte_factor: _,
        trigger_margin_s: _,
        warning_time_s: _,
        max_target_range_m: _,
        handback_lateral_drift_m: _,
        stabilisation_decel_mps2: _,
        controller_poles_per_s: _,
        brake_split_front: _,
        combined_brake_share: _,
        intervention_policy: _,
        brake_margin_s: _,
        brake_release_time_s: _,
        target_heading_uncertainty_rad: _,
        tracking_lag_s: _,
    } = t;
}

py_record! {
    /// Calibration of every block of the AES pipeline.
    ///
    /// Every field is an optional keyword argument defaulting to
    /// `Tuning.standard()` (documented in the Rust docs of `Tuning::standard`).
    /// Instances are immutable; `replace(**changes)` returns a validated copy.
    ///
    /// Raises `TypeError` for an unknown keyword or a value of the wrong type,
    /// `InputError` for a value out of range or inconsistent (the message
    /// names the field).
    #[pyclass(name = "Tuning", module = "aes._core", frozen)]
    #[derive(Clone, PartialEq)]
    pub struct PyTuning {
        pub inner: Tuning,
    }
    name = "Tuning";
    keywords(defaults = PyTuning::standard(), validate = Tuning::validate);
    value {
        eq; hash;
        /// Pickle support: `Tuning.__new__(**self.to_dict())` rebuilds (and
        /// re-validates) the value.
        pickle;
    }
    fields(s, py) {
        /// Pre-braking duration t_pb = t1 − t0 in scenarios 1–3, s.
        prebrake_time_s: f64 = s.inner.prebrake_time_s => real;
        /// Whether the real-time step plans with pre-braking (scenarios 1–3) or
        /// without (scenarios 4–6).
        use_prebraking: bool = s.inner.use_prebraking => flag;
        /// Largest heading ψ_max relative to the road during the manoeuvre, rad.
        max_heading_rad: f64 = s.inner.max_heading_rad => real;
        /// Largest curvature rate ρ̇_max, 1/(m·s).
        max_curvature_rate_per_m_s: f64 = s.inner.max_curvature_rate_per_m_s => real;
        /// Counter-steer ratio i_sb < 1: abs(ρ6) ≤ i_sb·abs(ρ2).
        counter_steer_ratio: f64 = s.inner.counter_steer_ratio => real;
        /// Paths per side n_tot (1…16).
        paths_per_side: usize = s.inner.paths_per_side => paths_count;
        /// Stabilisation phase t9 − t8, s.
        stabilisation_time_s: f64 = s.inner.stabilisation_time_s => real;
        /// Step of the pre-sampling (discrete Fresnel) integration, s.
        presample_dt_s: f64 = s.inner.presample_dt_s => real;
        /// Clearance kept between the body and the drivable-space edges, m.
        lateral_margin_m: f64 = s.inner.lateral_margin_m => real;
        /// Use the t4→t5 straight phase to carry the widest path to the edge.
        extra_offset: bool = s.inner.extra_offset => flag;
        /// Below this speed no evasive path is planned, m/s.
        min_speed_mps: f64 = s.inner.min_speed_mps => real;
        /// Speed-scheduled lateral-acceleration threshold: (speed_mps, lateral_accel_mps2) pairs, speeds strictly increasing; linear in between, constant outside.
        lateral_accel_threshold: Vec<(f64, f64)> = threshold_pairs(&s.inner) => threshold_table;
        /// Largest share η of the friction circle the planned manoeuvre may use, in [0.05, 1].
        max_friction_utilisation: f64 = s.inner.max_friction_utilisation => real;
        /// Step of the coarse time grid of the collision check, s.
        coarse_dt_s: f64 = s.inner.coarse_dt_s => real;
        /// Step of the fine grid handed to the motion controller, s.
        fine_dt_s: f64 = s.inner.fine_dt_s => real;
        /// Extra margin around the ego body in the collision check, m.
        safety_margin_m: f64 = s.inner.safety_margin_m => real;
        /// Weight K_ay of the lateral-acceleration severity, s²/m.
        cost_weight_lateral_accel: f64 = s.inner.cost_weight_lateral_accel => real;
        /// Weight K_ax of the longitudinal-acceleration severity, s²/m.
        cost_weight_longitudinal_accel: f64 = s.inner.cost_weight_longitudinal_accel => real;
        /// Weight K_prox of the proximity cost, dimensionless.
        cost_weight_proximity: f64 = s.inner.cost_weight_proximity => real;
        /// Distance scale of the proximity cost, m.
        proximity_reference_distance_m: f64 = s.inner.proximity_reference_distance_m => real;
        /// Post-manoeuvre horizon after t9 over which the checks follow the path's end lane, s.
        post_manoeuvre_horizon_s: f64 = s.inner.post_manoeuvre_horizon_s => real;
        /// TTE = tte_factor · (t8 − t0), dimensionless in (0, 1].
        tte_factor: f64 = s.inner.tte_factor => real;
        /// Trigger window t_margin, s.
        trigger_margin_s: f64 = s.inner.trigger_margin_s => real;
        /// Warning time t_warning, s.
        warning_time_s: f64 = s.inner.warning_time_s => real;
        /// Targets whose box lies wholly farther than this from the ego's CoG are out of range, m.
        max_target_range_m: f64 = s.inner.max_target_range_m => real;
        /// Lateral drift allowed over the horizon after the hand-back (sets the stability bounds), m.
        handback_lateral_drift_m: f64 = s.inner.handback_lateral_drift_m => real;
        /// Deceleration of the stabilisation phase, m/s².
        stabilisation_decel_mps2: f64 = s.inner.stabilisation_decel_mps2 => real;
        /// The two freely placed closed-loop poles (σ1, σ2), real and < 0, 1/s.
        controller_poles_per_s: (f64, f64) = { let [a, b] = s.inner.controller_poles_per_s; (a, b) } => poles;
        /// Front share i_f of the differential brake force (i_r = 1 − i_f).
        brake_split_front: f64 = s.inner.brake_split_front => real;
        /// Share of the virtual control effort given to differential braking in the combined mode, in [0, 1].
        combined_brake_share: f64 = s.inner.combined_brake_share => real;
        /// Which branch acts while braking alone still avoids: "brake_first" (default: brake at the last moment, steer only when braking can no longer avoid), "warn_first" (warn instead of braking), "paper" (the paper's trigger alone).
        #[stub = "typing.Literal['brake_first', 'warn_first', 'paper']"]
        intervention_policy: &'static str = s.inner.intervention_policy.as_str() => policy_word;
        /// Decision margin of the last-moment braking, s, in [0, 2].
        brake_margin_s: f64 = s.inner.brake_margin_s => real;
        /// How long the threat must be gone, at standstill, before the braking the AES holds is released, s, in [0, 5] (never while the car moves).
        brake_release_time_s: f64 = s.inner.brake_release_time_s => real;
        /// Heading uncertainty ε of a moving target's prediction, rad, in [0, 0.5]: the checks of an evasive path widen each target's box by v·τ·tan ε per side.
        target_heading_uncertainty_rad: f64 = s.inner.target_heading_uncertainty_rad => real;
        /// Effective lag T of the car's lateral response to an evasive path, s, in [0, 1]: the collision checks of an evasive path inflate the ego by the tracking-error bound T²·a_y,peak on top of safety_margin_m (0 turns it off).
        tracking_lag_s: f64 = s.inner.tracking_lag_s => real;
    }
    methods {
        /// The default calibration (``Tuning::standard()``, documented in Rust).
        #[staticmethod]
        fn standard() -> Self {
            Self {
                inner: Tuning::standard(),
            }
        }

        /// Reads a tuning from a TOML file that names every field exactly once.
        ///
        /// The threshold table is written as ``[[lateral_accel_threshold]]``
        /// entries with ``speed_mps`` and ``lateral_accel_mps2``.
        #[staticmethod]
        fn from_toml(path: Arg<PathBuf>) -> PyResult<Self> {
            load_checked_toml(&path, Tuning::validate).map(|inner| Self { inner })
        }

        /// Writes every field to a TOML file; ``from_toml`` reads it back exactly.
        fn to_toml(&self, path: Arg<PathBuf>) -> PyResult<()> {
            save_toml(&path, "# aes tuning (SI units)", &self.inner)
        }

        /// a_y,threshold(v), m/s²: linear in the table, constant beyond its ends.
        #[pyo3(signature = (speed_mps))]
        fn lateral_accel_threshold_at(
            &self,
            #[pyo3(from_py_with = convert::speed_mps)] speed_mps: f64,
        ) -> f64 {
            self.inner.lateral_accel_threshold_at(speed_mps)
        }
    }
}

/// The `tuning` argument: an `aes.Tuning` (already validated).
///
/// # Errors
/// `TypeError` naming `tuning` for anything else.
pub fn tuning_arg(obj: &Bound<'_, PyAny>) -> PyResult<Tuning> {
    obj.cast::<PyTuning>()
        .map(|t| t.get().inner.clone())
        .map_err(|_| type_error("tuning", "an aes.Tuning", obj))
}

impl ArgValue for Tuning {
    const STUB: &'static str = "Tuning";

    fn from_arg(obj: &Bound<'_, PyAny>) -> PyResult<Self> {
        tuning_arg(obj)
    }
}

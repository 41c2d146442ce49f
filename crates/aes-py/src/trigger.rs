//! `aes.trigger_decision`: time to collision against time to evade (paper
//! §IV-E), binding of [`aes_core::trigger`].

use aes_core::trigger::{trigger_decision as core_trigger_decision, TriggerDecision};
use aes_core::Tuning;
use pyo3::prelude::*;

use crate::config::Arg;
use crate::convert;

/// The word of a trigger decision (`aes_core::vocab`).
pub fn decision_name(decision: TriggerDecision) -> &'static str {
    decision.as_str()
}

/// The evasive trigger (paper §IV-E), with m = ``tuning.trigger_margin_s``
/// and w = ``tuning.warning_time_s``, boundaries inclusive:
///
/// - TTC < TTE → "too_late";
/// - TTE ≤ TTC ≤ TTE + m → "regulation";
/// - TTE + m < TTC ≤ TTE + m + w → "warning";
/// - otherwise, TTC = +inf (no collision predicted) or a NaN → "none".
///
/// TTE = +inf (no feasible path) makes every finite TTC "too_late".
#[pyo3_stub_gen::derive::gen_stub_pyfunction]
#[pyfunction]
#[pyo3(signature = (*, ttc_s, tte_s, tuning))]
pub fn trigger_decision(
    #[pyo3(from_py_with = convert::ttc_s)] ttc_s: f64,
    #[pyo3(from_py_with = convert::tte_s)] tte_s: f64,
    tuning: Arg<Tuning>,
) -> &'static str {
    decision_name(core_trigger_decision(ttc_s, tte_s, &tuning))
}

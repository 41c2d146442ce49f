//! `aes.PlausibilityLimits`, `aes.TimeGapPolicy`: the input-conditioning
//! sections of the configuration (bindings of
//! [`aes_core::conditioning::PlausibilityLimits`] and
//! [`aes_core::conditioning::TimeGapPolicy`]).
//!
//! Frozen like `Tuning`; every keyword is optional and defaults to the
//! standard value, and each is validated when built by the core's own
//! `validate`.

use aes_core::conditioning::{PlausibilityLimits, TimeGapPolicy};
use pyo3::prelude::*;

use crate::config::section_arg;
use crate::convert::real;
use crate::record::py_record;

/// Compile-time reminder: adding a field to a section breaks this
/// destructuring until the field is also added to its `py_record!`
/// declaration below.
#[allow(dead_code)]
fn all_fields_are_bound(p: &PlausibilityLimits, t: &TimeGapPolicy) {
    let PlausibilityLimits {
        max_target_speed_mps: _,
        max_target_yaw_rate_radps: _,
        max_target_accel_mps2: _,
        max_target_size_m: _,
        max_trajectory_extent: _,
        max_heading_rad: _,
    } = p;
    let TimeGapPolicy {
        max_time_gap_cycles: _,
    } = t;
}

py_record! {
    /// When a target is a perception fault (the ``plausibility`` argument of
    /// :class:`Aes`, the ``[plausibility]`` section of a scenario): a target
    /// beyond any limit is dropped and counted in
    /// ``StepOutput.dropped_targets``.
    ///
    /// Every field is an optional keyword argument defaulting to
    /// `PlausibilityLimits.standard()`, the hard bounds of the core's maths;
    /// each limit must be in (0, its standard value]. Instances are
    /// immutable; `replace(**changes)` returns a validated copy.
    ///
    /// Raises `TypeError` for an unknown keyword or a value of the wrong
    /// type, `InputError` for a value out of range (the message names the
    /// field).
    #[pyclass(name = "PlausibilityLimits", module = "aes._core", frozen)]
    #[derive(Clone, PartialEq)]
    pub struct PyPlausibilityLimits {
        pub inner: PlausibilityLimits,
    }
    name = "PlausibilityLimits";
    keywords(defaults = PyPlausibilityLimits::standard(), validate = PlausibilityLimits::validate);
    value {
        eq; hash;
        /// Pickle support: `PlausibilityLimits.__new__(**self.to_dict())`
        /// rebuilds (and re-validates) the value.
        pickle;
    }
    fields(s, py) {
        /// Largest target speed, m/s, in (0, 100].
        max_target_speed_mps: f64 = s.inner.max_target_speed_mps => real;
        /// Largest abs(yaw rate) of a target, rad/s, in (0, 10].
        max_target_yaw_rate_radps: f64 = s.inner.max_target_yaw_rate_radps => real;
        /// Largest abs(acceleration) of a target, m/s², in (0, 50].
        max_target_accel_mps2: f64 = s.inner.max_target_accel_mps2 => real;
        /// Largest target length or width, m, in (0, 500].
        max_target_size_m: f64 = s.inner.max_target_size_m => real;
        /// Largest abs(x), abs(y) (m) and abs(time) (s) of an explicit trajectory point, in (0, 1e4].
        max_trajectory_extent: f64 = s.inner.max_trajectory_extent => real;
        /// Largest abs(heading) of a target or a trajectory point, rad, in (0, 1e6].
        max_heading_rad: f64 = s.inner.max_heading_rad => real;
    }
    methods {
        /// The standard limits: the hard bounds of the core's maths.
        #[staticmethod]
        fn standard() -> Self {
            Self {
                inner: PlausibilityLimits::standard(),
            }
        }
    }
}

py_record! {
    /// When a cycle time is a jump (the ``time_gap`` argument of
    /// :class:`Aes`, the ``[time_gap]`` section of a scenario).
    ///
    /// Every field is an optional keyword argument defaulting to
    /// `TimeGapPolicy.standard()`. Instances are immutable;
    /// `replace(**changes)` returns a validated copy.
    ///
    /// Raises `TypeError` for an unknown keyword or a value of the wrong
    /// type, `InputError` for a value out of range (the message names the
    /// field).
    #[pyclass(name = "TimeGapPolicy", module = "aes._core", frozen)]
    #[derive(Clone, PartialEq)]
    pub struct PyTimeGapPolicy {
        pub inner: TimeGapPolicy,
    }
    name = "TimeGapPolicy";
    keywords(defaults = PyTimeGapPolicy::standard(), validate = TimeGapPolicy::validate);
    value {
        eq; hash;
        /// Pickle support: `TimeGapPolicy.__new__(**self.to_dict())`
        /// rebuilds (and re-validates) the value.
        pickle;
    }
    fields(s, py) {
        /// Largest step between two cycle times that still counts as regular, in cycles of the AES's cycle time, in [1, 1000]: a larger gap (forward or back) is a "jump" (StepOutput.time_issue), which aborts a running manoeuvre.
        max_time_gap_cycles: f64 = s.inner.max_time_gap_cycles => real;
    }
    methods {
        /// The standard policy: 10 cycles.
        #[staticmethod]
        fn standard() -> Self {
            Self {
                inner: TimeGapPolicy::standard(),
            }
        }
    }
}

/// The `plausibility` argument: a `PlausibilityLimits`, a dict of its
/// fields, or None (the standard limits).
///
/// # Errors
/// `TypeError` naming `plausibility` for anything else; the constructor's
/// errors for a dict.
pub fn plausibility_arg(obj: Option<&Bound<'_, PyAny>>) -> PyResult<PlausibilityLimits> {
    section_arg::<PyPlausibilityLimits, _>(
        "plausibility",
        "an aes.PlausibilityLimits or a dict of its fields",
        obj,
        |p| p.inner,
    )
}

/// The `time_gap` argument: a `TimeGapPolicy`, a dict of its fields, or
/// None (the standard policy).
///
/// # Errors
/// `TypeError` naming `time_gap` for anything else; the constructor's
/// errors for a dict.
pub fn time_gap_arg(obj: Option<&Bound<'_, PyAny>>) -> PyResult<TimeGapPolicy> {
    section_arg::<PyTimeGapPolicy, _>(
        "time_gap",
        "an aes.TimeGapPolicy or a dict of its fields",
        obj,
        |t| t.inner,
    )
}

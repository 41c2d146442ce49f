//! `aes.StateMachineTiming`: the timers of the AES's state machine, the
//! `state_machine` section of the configuration (binding of
//! [`aes_core::state_machine::StateMachineTiming`]).
//!
//! Frozen like `Tuning`; every keyword is optional and defaults to the
//! standard timing. Built alone, each timer is checked against its range;
//! `Aes` checks it again at its cycle time (a timer may be at most
//! `MAX_TIMER_TICKS` cycles long).

use aes_core::state_machine::StateMachineTiming;
use aes_core::AesError;
use pyo3::prelude::*;

use crate::config::section_arg;
use crate::convert::real;
use crate::record::py_record;

/// Compile-time reminder: adding a field to [`StateMachineTiming`] breaks
/// this destructuring until the field is also added to the `py_record!`
/// declaration below.
#[allow(dead_code)]
fn all_fields_are_bound(t: &StateMachineTiming) {
    let StateMachineTiming {
        abort_hold_s: _,
        perception_loss_tolerance_s: _,
    } = t;
}

/// Checks the timers on their own: their ranges, at the longest cycle
/// (1 s), where no timer can exceed the tick limit.
fn validate(timing: &StateMachineTiming) -> Result<(), AesError> {
    timing.at_cycle(1.0).validate()
}

py_record! {
    /// Timers of the AES's state machine (the ``state_machine`` argument of
    /// :class:`Aes`, the ``[state_machine]`` section of a scenario).
    ///
    /// Every field is an optional keyword argument defaulting to
    /// `StateMachineTiming.standard()`. Instances are immutable;
    /// `replace(**changes)` returns a validated copy.
    ///
    /// Raises `TypeError` for an unknown keyword or a value of the wrong
    /// type, `InputError` for a value out of range (the message names the
    /// field).
    #[pyclass(name = "StateMachineTiming", module = "aes._core", frozen)]
    #[derive(Clone, PartialEq)]
    pub struct PyStateMachineTiming {
        pub inner: StateMachineTiming,
    }
    name = "StateMachineTiming";
    keywords(defaults = PyStateMachineTiming::standard(), validate = validate);
    value {
        eq; hash;
        /// Pickle support: `StateMachineTiming.__new__(**self.to_dict())`
        /// rebuilds (and re-validates) the value.
        pickle;
    }
    fields(s, py) {
        /// How long Aborted is shown before the AES re-initialises to Standby, s, in [0, 60]: max(1, round(abort_hold_s / cycle_dt_s)) cycles.
        abort_hold_s: f64 = s.inner.abort_hold_s => real;
        /// Longest perception loss during a manoeuvre bridged by driving the last verified path, s, in [0, 60]; a longer loss aborts.
        perception_loss_tolerance_s: f64 = s.inner.perception_loss_tolerance_s => real;
    }
    methods {
        /// The standard timing: Aborted shown for 1 s, perception losses up
        /// to 0.3 s bridged.
        #[staticmethod]
        fn standard() -> Self {
            Self {
                inner: StateMachineTiming::standard(),
            }
        }
    }
}

/// The `state_machine` argument: a `StateMachineTiming`, a dict of its
/// fields (the keywords of its constructor), or None (the standard timing).
///
/// # Errors
/// `TypeError` naming `state_machine` for anything else; the constructor's
/// errors for a dict.
pub fn state_machine_arg(obj: Option<&Bound<'_, PyAny>>) -> PyResult<StateMachineTiming> {
    section_arg::<PyStateMachineTiming, _>(
        "state_machine",
        "an aes.StateMachineTiming or a dict of its fields",
        obj,
        |t| t.inner,
    )
}

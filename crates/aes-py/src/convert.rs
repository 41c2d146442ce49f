//! Extraction of Python arguments with errors that name the argument.
//!
//! PyO3's own extraction reports the argument only in an exception note; the
//! functions here put the name at the start of the message instead, so that
//! `str(exc)` (and the CLI's one-line error) always says which input was
//! wrong. The `named_*` macros generate one extractor per argument name for
//! use with `#[pyo3(from_py_with = ...)]`.
//!
//! This module depends on [`crate::error`] only: the extractors of the
//! binding's own classes live beside them (`vehicle::vehicle_arg`,
//! `tuning::tuning_arg`, `drivable::drivable_arg`), so no module imports a
//! module that imports it back.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyFloat, PyInt};

use crate::error::{input_error, type_error};

/// A real number: `float`, `int` (not `bool`), or anything with
/// `__float__`/`__index__` such as NumPy scalars. Finiteness and range are
/// left to the core's validation, which names the field itself.
///
/// # Errors
/// `TypeError` for `bool`, `str`, `None`, containers; `InputError` for an
/// `int` too large for a float.
pub fn real(field: &str, obj: &Bound<'_, PyAny>) -> PyResult<f64> {
    if obj.is_instance_of::<PyBool>() {
        return Err(type_error(field, "a real number (int or float)", obj));
    }
    if let Ok(f) = obj.cast::<PyFloat>() {
        return Ok(f.value());
    }
    // NumPy scalars other than float64: `np.bool_` and complex ones have
    // `__float__` (the latter dropping the imaginary part): refused.
    if !obj.is_instance_of::<PyInt>() && !numeric_dtype(obj)? {
        return Err(type_error(field, "a real number (int or float)", obj));
    }
    match obj.extract::<f64>() {
        Ok(value) => Ok(value),
        Err(err) if err.is_instance_of::<PyTypeError>(obj.py()) => {
            Err(type_error(field, "a real number (int or float)", obj))
        }
        Err(_) => Err(input_error(field, "must be a finite real number", None)),
    }
}

/// Whether `obj` has no `dtype` (not a NumPy object) or a real numeric one
/// (kind `i`, `u` or `f`: not bool, complex, string, object, ...).
fn numeric_dtype(obj: &Bound<'_, PyAny>) -> PyResult<bool> {
    let Ok(dtype) = obj.getattr("dtype") else {
        return Ok(true);
    };
    let kind = dtype
        .getattr("kind")
        .and_then(|k| k.extract::<String>())
        .unwrap_or_default();
    Ok(matches!(kind.as_str(), "i" | "u" | "f"))
}

/// `obj` as a NumPy array (`numpy.asarray`, no copy for an array) when it
/// holds real numbers: masked arrays (whose mask would be dropped) and
/// arrays of another kind than int/uint/float (bool, complex — whose
/// imaginary part would be dropped —, strings — which would be parsed —,
/// objects) are a `TypeError` naming `field`.
///
/// # Errors
/// `TypeError` as above or when `obj` is not array-like.
pub fn real_array_like<'py>(
    field: &str,
    numpy: &Bound<'py, PyModule>,
    obj: &Bound<'py, PyAny>,
    expected: &str,
) -> PyResult<Bound<'py, PyAny>> {
    let masked = numpy.getattr("ma")?.getattr("MaskedArray")?;
    if obj.is_instance(&masked)? {
        return Err(type_error(
            field,
            &format!("{expected}, not a masked array (fill or compress it first)"),
            obj,
        ));
    }
    let array = numpy
        .call_method1("asarray", (obj,))
        .map_err(|_| type_error(field, expected, obj))?;
    if !numeric_dtype(&array)? {
        let dtype = array
            .getattr("dtype")
            .and_then(|d| d.str().map(|s| s.to_string()))
            .unwrap_or_default();
        return Err(type_error(
            field,
            &format!("{expected} of real numbers (got dtype {dtype})"),
            obj,
        ));
    }
    Ok(array)
}

/// An integer in `[lo, hi]`: `int` (not `bool`) or anything with
/// `__index__`; floats are refused even when integral.
///
/// # Errors
/// `TypeError` for a non-integer; `InputError` outside `[lo, hi]`.
pub fn integer(field: &str, obj: &Bound<'_, PyAny>, lo: i64, hi: i64) -> PyResult<i64> {
    if obj.is_instance_of::<PyBool>() || obj.is_instance_of::<PyFloat>() {
        return Err(type_error(field, "an integer", obj));
    }
    let in_range = |v: i64| (lo..=hi).contains(&v);
    let message = || format!("must be an integer in [{lo}, {hi}]");
    if obj.is_instance_of::<PyInt>() || obj.hasattr("__index__").unwrap_or(false) {
        match obj.extract::<i64>() {
            Ok(v) if in_range(v) => Ok(v),
            Ok(_) => Err(input_error(field, &message(), None)),
            Err(err) if err.is_instance_of::<PyTypeError>(obj.py()) => {
                Err(type_error(field, "an integer", obj))
            }
            Err(_) => Err(input_error(field, &message(), None)),
        }
    } else {
        Err(type_error(field, "an integer", obj))
    }
}

/// A `bool` (exactly; `0`/`1` are refused so that a typo cannot flip a flag).
///
/// # Errors
/// `TypeError` for anything else.
pub fn flag(field: &str, obj: &Bound<'_, PyAny>) -> PyResult<bool> {
    match obj.cast::<PyBool>() {
        Ok(b) => Ok(b.is_true()),
        Err(_) => Err(type_error(field, "a bool", obj)),
    }
}

/// Generates `pub fn NAME(obj) -> PyResult<f64>` extractors for
/// `#[pyo3(from_py_with = convert::NAME)]`.
macro_rules! named_reals {
    ($($name:ident),* $(,)?) => {
        $(
            #[doc = concat!("Extracts the real argument `", stringify!($name), "`.")]
            pub fn $name(obj: &Bound<'_, PyAny>) -> PyResult<f64> {
                real(stringify!($name), obj)
            }
        )*
    };
}

named_reals!(
    speed_mps,
    accel_x_mps2,
    mu_front,
    mu_rear,
    brake_effectiveness_front,
    brake_effectiveness_rear,
    curvature_per_m,
    duration_s,
    heading_rad,
    road_curvature_per_m,
    dt_s,
    time_s,
    yaw_rate_radps,
    left_limit_m,
    right_limit_m,
    x_m,
    y_m,
    length_m,
    width_m,
    accel_mps2,
    strip_width_m,
    heading_to_road_rad,
    x_min_m,
    x_max_m,
    y_min_m,
    y_max_m,
    yaw_moment_nm,
    mu,
    accel_y_mps2,
    ttc_s,
    tte_s,
    steering_angle_rad,
    combined_brake_share,
    cycle_dt_s,
    lateral_velocity_mps,
    driver_steering_angle_rad,
);

/// The items of an iterable argument (list, tuple, generator, ...; not a
/// `str`, `bytes` or mapping), at most `max` of them: one more is an
/// [`crate::error::InputError`] naming `field` ("more than the capacity of
/// N"), so an endless iterator cannot hang the call.
///
/// # Errors
/// `TypeError` naming `field` for a non-iterable, a string or a mapping;
/// `InputError` beyond `max` items; errors raised by the iterator itself.
pub fn bounded_items<'py>(
    field: &str,
    obj: &Bound<'py, PyAny>,
    max: usize,
    expected: &str,
) -> PyResult<Vec<Bound<'py, PyAny>>> {
    let too_many = || format!("more than the capacity of {max}");
    bounded_items_or(field, obj, max, expected, &too_many)
}

/// As [`bounded_items`], with the message `too_many()` for the item beyond
/// `max`.
///
/// # Errors
/// As [`bounded_items`].
pub fn bounded_items_or<'py>(
    field: &str,
    obj: &Bound<'py, PyAny>,
    max: usize,
    expected: &str,
    too_many: &dyn Fn() -> String,
) -> PyResult<Vec<Bound<'py, PyAny>>> {
    use pyo3::types::{PyBytes, PyDict, PyString};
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

/// A pair of real numbers (any iterable of exactly two).
///
/// # Errors
/// `TypeError` naming `field` for a non-iterable or non-real items;
/// `InputError` for another count.
pub fn real_pair(field: &str, obj: &Bound<'_, PyAny>) -> PyResult<[f64; 2]> {
    const EXPECTED: &str = "a pair of real numbers";
    let items =
        bounded_items(field, obj, 2, EXPECTED).map_err(|e| pair_count_error(field, obj.py(), e))?;
    match items.as_slice() {
        [a, b] => Ok([real(field, a)?, real(field, b)?]),
        _ => Err(input_error(
            field,
            &format!("expected 2 values, got {}", items.len()),
            None,
        )),
    }
}

/// Rewords the capacity error of [`bounded_items`] for a fixed pair.
fn pair_count_error(field: &str, py: Python<'_>, err: PyErr) -> PyErr {
    if err.is_instance_of::<crate::error::InputError>(py) {
        input_error(field, "expected 2 values, got more", None)
    } else {
        err
    }
}

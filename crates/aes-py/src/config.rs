//! Shared machinery of the configuration classes (`Vehicle`, `Tuning`,
//! `StateMachineTiming`, `PlausibilityLimits`, `TimeGapPolicy`):
//! keyword-argument handling, section arguments, TOML files and `repr` of
//! floats (the errors they raise are built in [`crate::error`]).

use std::fs;
use std::path::{Path, PathBuf};

use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::error::{input_error, io_error, toml_error, type_error, unexpected_keyword};

/// A file path argument: `str` or `os.PathLike`.
///
/// # Errors
/// `TypeError` naming `path` for anything else.
pub fn path_arg(obj: &Bound<'_, PyAny>) -> PyResult<PathBuf> {
    obj.extract::<PathBuf>()
        .map_err(|_| type_error("path", "a str or os.PathLike", obj))
}

/// The keyword arguments of a call as `(name, value)` pairs, in call order.
pub fn keyword_items<'py>(
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<Vec<(String, Bound<'py, PyAny>)>> {
    let mut items = Vec::new();
    if let Some(dict) = kwargs {
        for (key, value) in dict.iter() {
            let name: String = key.extract()?;
            items.push((name, value));
        }
    }
    Ok(items)
}

/// `base` with the keyword arguments of a call applied one by one by `set`
/// (the `set_field` of a `py_record!` class: `false` for a name that is no
/// settable field, a `TypeError` naming `class` and its `keywords`), then
/// checked by `validate`: the keyword constructor and `replace` of the
/// configuration classes whose every keyword is optional.
///
/// # Errors
/// `TypeError` for an unknown keyword; the errors of `set` and `validate`.
pub fn apply_keywords<T: Clone>(
    class: &str,
    keywords: &[&str],
    base: &T,
    kwargs: Option<&Bound<'_, PyDict>>,
    set: impl Fn(&mut T, &str, &Bound<'_, PyAny>) -> PyResult<bool>,
    validate: impl Fn(&T) -> PyResult<()>,
) -> PyResult<T> {
    let mut value = base.clone();
    for (name, item) in keyword_items(kwargs)? {
        if !set(&mut value, &name, &item)? {
            return Err(unexpected_keyword(class, &name, keywords));
        }
    }
    validate(&value)?;
    Ok(value)
}

/// A configuration-section argument of type `T` (a frozen keyword-built
/// class): an instance, a dict of its fields (passed to its constructor as
/// keywords, so every error is the constructor's, naming the field), or
/// None / omitted (the constructor without keywords: the standard section).
///
/// # Errors
/// `TypeError` naming `field` (expecting `expected`) for anything else;
/// the constructor's `TypeError`/`InputError` for a dict.
pub fn section_arg<T, S>(
    field: &str,
    expected: &str,
    obj: Option<&Bound<'_, PyAny>>,
    get: impl Fn(&T) -> S,
) -> PyResult<S>
where
    T: pyo3::PyClass<Frozen = pyo3::pyclass::boolean_struct::True> + Sync,
{
    let build = |py: Python<'_>, kwargs: Option<&Bound<'_, PyDict>>| -> PyResult<S> {
        let built = py.get_type::<T>().call((), kwargs)?;
        let value = built
            .cast::<T>()
            .map_err(|_| type_error(field, expected, &built))?;
        Ok(get(value.get()))
    };
    match obj {
        None => Python::attach(|py| build(py, None)),
        Some(obj) if obj.is_none() => build(obj.py(), None),
        Some(obj) => {
            if let Ok(value) = obj.cast::<T>() {
                return Ok(get(value.get()));
            }
            let dict = obj
                .cast::<PyDict>()
                .map_err(|_| type_error(field, expected, obj))?;
            build(obj.py(), Some(dict))
        }
    }
}

/// Reads and deserialises a TOML file; every error names the file.
///
/// # Errors
/// `OSError` (its errno subclass, e.g. `FileNotFoundError`) when the file
/// cannot be read; [`crate::error::InputError`] naming the field for TOML
/// syntax, a missing, unknown or mistyped key.
pub fn load_toml<T: DeserializeOwned>(path: &Path) -> PyResult<T> {
    let text = fs::read_to_string(path).map_err(|e| io_error(path, &e))?;
    toml::from_str::<T>(&text).map_err(|e| toml_error(path, &text, &e))
}

/// Serialises `value` to TOML (after a `# comment` header) and writes it.
///
/// # Errors
/// `OSError` when the file cannot be written; `InputError` if the value has
/// no TOML form (not expected for validated configurations).
pub fn save_toml<T: Serialize>(path: &Path, header: &str, value: &T) -> PyResult<()> {
    let body =
        toml::to_string(value).map_err(|e| input_error("toml", &e.to_string(), Some(path)))?;
    let text = format!("{header}\n{body}");
    fs::write(path, text).map_err(|e| io_error(path, &e))
}

/// `repr` of a float as Python writes it (`1800.0`, `1e-05`, `inf`).
pub fn float_repr(x: f64) -> String {
    Python::attach(|py| {
        pyo3::types::PyFloat::new(py, x)
            .repr()
            .map_or_else(|_| format!("{x:?}"), |r| r.to_string())
    })
}

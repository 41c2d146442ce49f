//! Shared machinery of the configuration classes (`Vehicle`, `Tuning`):
//! keyword-argument handling, TOML files and `repr` of floats (the errors
//! they raise are built in [`crate::error`]).

use std::fs;
use std::path::{Path, PathBuf};

use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::error::{input_error, io_error, toml_error, type_error};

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

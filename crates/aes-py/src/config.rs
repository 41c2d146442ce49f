//! Shared machinery of the configuration classes (`Vehicle`, `Tuning`,
//! `StateMachineTiming`, `PlausibilityLimits`, `TimeGapPolicy`):
//! keyword-argument handling, section arguments, TOML files and `repr` of
//! floats (the errors they raise are built in [`crate::error`]).

use std::fs;
use std::path::{Path, PathBuf};

use aes_core::AesError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::error::{
    core_error, core_error_in, input_error, io_error, missing_keyword, toml_error, type_error,
    unexpected_keyword,
};
use crate::record::Record;

/// A value that a function parameter of type [`Arg`] extracts with its own
/// check (whose `TypeError` names the parameter) and shows in the stub as
/// `STUB`.
pub trait ArgValue: Sized {
    /// The parameter's type in the stub.
    const STUB: &'static str;
    /// The modules `STUB` names.
    const STUB_IMPORTS: &'static [&'static str] = &[];

    /// The value of the argument `obj`.
    ///
    /// # Errors
    /// A `TypeError` naming the parameter for an argument of the wrong type.
    fn from_arg(obj: &Bound<'_, PyAny>) -> PyResult<Self>;
}

/// A parameter of a `#[pyfunction]` or method: `vehicle: Arg<Vehicle>`
/// instead of the `#[pyo3(from_py_with = ...)]` and `#[gen_stub(...)]`
/// attributes of each; dereferences to the value.
pub struct Arg<T>(pub T);

impl<'a, 'py, T: ArgValue> FromPyObject<'a, 'py> for Arg<T> {
    type Error = PyErr;

    fn extract(obj: Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        T::from_arg(&obj).map(Self)
    }
}

impl<T> std::ops::Deref for Arg<T> {
    type Target = T;

    fn deref(&self) -> &T {
        &self.0
    }
}

impl<T: ArgValue> pyo3_stub_gen::PyStubType for Arg<T> {
    fn type_output() -> pyo3_stub_gen::TypeInfo {
        pyo3_stub_gen::TypeInfo {
            name: T::STUB.to_owned(),
            source_module: None,
            import: T::STUB_IMPORTS.iter().map(|&m| m.into()).collect(),
            type_refs: Default::default(),
        }
    }
}

impl ArgValue for PathBuf {
    const STUB: &'static str = "str | os.PathLike[str]";
    const STUB_IMPORTS: &'static [&'static str] = &["os"];

    fn from_arg(obj: &Bound<'_, PyAny>) -> PyResult<Self> {
        path_arg(obj)
    }
}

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

/// `base` with the keyword arguments of a call applied one by one by the
/// `set_field` of the `py_record!` class `R` (a `TypeError` naming the class
/// and its keywords for a name that is no settable field), then, with
/// `require_all`, every keyword not declared optional checked as given, then
/// the value checked by `validate`: the keyword constructor and `replace` of
/// the configuration classes.
///
/// # Errors
/// `TypeError` for an unknown or a missing keyword; the errors of the
/// field's converter; `validate`'s error as [`core_error`] (naming the field).
pub fn apply_keywords<R: Record>(
    base: &R::Inner,
    kwargs: Option<&Bound<'_, PyDict>>,
    require_all: bool,
    validate: impl Fn(&R::Inner) -> Result<(), AesError>,
) -> PyResult<R::Inner>
where
    R::Inner: Clone,
{
    let mut value = base.clone();
    let mut given = Vec::new();
    for (name, item) in keyword_items(kwargs)? {
        if !R::set_field(&mut value, &name, &item)? {
            return Err(unexpected_keyword(R::NAME, &name, R::KEYWORDS));
        }
        given.push(name);
    }
    if require_all {
        if let Some(field) = R::KEYWORDS
            .iter()
            .find(|f| !R::OPTIONAL_KEYWORDS.contains(f) && !given.iter().any(|g| g == *f))
        {
            return Err(missing_keyword(R::NAME, field));
        }
    }
    validate(&value).map_err(core_error)?;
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

/// Reads a TOML file as [`load_toml`] and checks the value by `validate`
/// (its error naming the file).
///
/// # Errors
/// As [`load_toml`]; `validate`'s error as an `InputError` naming the field
/// and the file.
pub fn load_checked_toml<T: DeserializeOwned>(
    path: &Path,
    validate: impl Fn(&T) -> Result<(), AesError>,
) -> PyResult<T> {
    let value: T = load_toml(path)?;
    validate(&value).map_err(|e| core_error_in(e, Some(path)))?;
    Ok(value)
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

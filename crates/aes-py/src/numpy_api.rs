//! Loading NumPy's C API without a panicking path.
//!
//! `rust-numpy` fetches NumPy's array-API capsule on the first array
//! conversion of the process and panics when that fails — which it does when
//! a `KeyboardInterrupt` is pending, because the fetch runs Python code
//! (`numpy.lib.NumpyVersion`) and the interpreter raises the pending signal
//! there. [`load`] makes that first fetch at import time of `aes._core`, on a
//! helper thread (the interpreter handles signals only on the main thread, so
//! a pending Ctrl-C stays pending for the main thread to raise), after
//! importing the modules it needs on the calling thread (so a missing or
//! broken NumPy is an `ImportError`, not a panic). Every later conversion
//! finds the capsule cached and cannot fail.

use numpy::{PyArray1, PyUntypedArrayMethods};
use pyo3::prelude::*;

use crate::error::internal_error;

/// Fetches NumPy's C API once (see the module documentation).
///
/// # Errors
/// `ImportError` when NumPy cannot be imported; `RuntimeError` when its C
/// API cannot be loaded (an incompatible NumPy).
pub fn load(py: Python<'_>) -> PyResult<()> {
    py.import("numpy")?;
    py.import("numpy.lib")?;
    let loaded = py.detach(|| {
        std::thread::scope(|scope| {
            scope
                .spawn(|| Python::attach(|py| PyArray1::<f64>::zeros(py, 1, false).len() == 1))
                .join()
        })
    });
    match loaded {
        Ok(true) => Ok(()),
        _ => Err(internal_error(
            "aes._core: the NumPy C API could not be loaded (incompatible NumPy?)",
        )),
    }
}

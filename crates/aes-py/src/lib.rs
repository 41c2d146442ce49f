//! Python bindings of aes: the `aes._core` extension module.
//!
//! A thin layer in the style of pydantic-core and tokenizers: one binding
//! file per core module, one error-conversion boundary ([`error`]), argument
//! extraction that names the argument in every error ([`convert`]). Nothing
//! reachable from Python panics: no `unwrap`, `expect`, `panic!` or
//! unchecked indexing (the lints below enforce it).
#![deny(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::panic,
    clippy::indexing_slicing,
    clippy::unreachable,
    clippy::todo,
    clippy::unimplemented
)]
#![cfg_attr(
    test,
    allow(clippy::unwrap_used, clippy::expect_used, clippy::indexing_slicing)
)]

use pyo3::prelude::*;

mod capability;
mod collision;
mod conditioning;
mod config;
mod control;
mod convert;
mod drivable;
mod error;
mod numpy_api;
mod path;
mod planner;
mod ranking;
mod record;
mod scenario;
mod sim;
mod state_machine;
mod step;
mod target;
mod trigger;
mod tuning;
mod vehicle;
mod words;

pyo3_stub_gen::module_doc!(
    "aes._core",
    "The compiled core of aes (PyO3 bindings of the Rust crate ``aes-core``).\n\n\
     SI units with the unit in every name; ISO 8855 axes (x forward, y left, z up,\n\
     positive yaw to the left). Refused inputs raise :class:`InputError` (a\n\
     ``ValueError``) whose message starts with the field name; wrong types raise\n\
     ``TypeError`` naming the argument.\n\n\
     This stub is generated: ``cargo run -p aes-py --bin stub_gen``."
);
pyo3_stub_gen::module_variable!("aes._core", "__version__", &str);
pyo3_stub_gen::export_verbatim!("aes._core", "__version__");

/// The stub information of `aes._core`, gathered from the `gen_stub`
/// registrations of every binding file (used by `src/bin/stub_gen.rs`).
///
/// # Errors
/// When `pyproject.toml` cannot be read.
pub fn stub_info() -> pyo3_stub_gen::Result<pyo3_stub_gen::StubInfo> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    pyo3_stub_gen::StubInfo::from_pyproject_toml(root.join("pyproject.toml"))
}

/// The compiled core of the `aes` Python package.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    // Before anything converts an array: no NumPy call below can panic.
    numpy_api::load(m.py())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("InputError", m.py().get_type::<error::InputError>())?;
    m.add_class::<vehicle::PyVehicle>()?;
    m.add_class::<tuning::PyTuning>()?;
    m.add_class::<state_machine::PyStateMachineTiming>()?;
    m.add_class::<conditioning::PyPlausibilityLimits>()?;
    m.add_class::<conditioning::PyTimeGapPolicy>()?;
    m.add_class::<capability::PyCapabilities>()?;
    m.add_class::<capability::PyScenarioCapability>()?;
    m.add_function(wrap_pyfunction!(capability::capabilities, m)?)?;
    m.add_class::<path::PyPath>()?;
    m.add_class::<path::PyPathSamples>()?;
    m.add_function(wrap_pyfunction!(planner::plan_paths, m)?)?;
    m.add_class::<target::PyTarget>()?;
    m.add_class::<drivable::PyDrivableSpace>()?;
    m.add_class::<ranking::PyStageCounts>()?;
    m.add_class::<ranking::PyPathEvaluation>()?;
    m.add_function(wrap_pyfunction!(ranking::evaluate_paths, m)?)?;
    m.add_function(wrap_pyfunction!(ranking::select_path, m)?)?;
    m.add_function(wrap_pyfunction!(collision::obb_intersects, m)?)?;
    m.add_function(wrap_pyfunction!(collision::obb_distance, m)?)?;
    m.add_function(wrap_pyfunction!(control::lateral_gains, m)?)?;
    m.add_function(wrap_pyfunction!(control::feedforward, m)?)?;
    m.add_function(wrap_pyfunction!(control::wheel_force_limits, m)?)?;
    m.add_function(wrap_pyfunction!(control::allocate_brakes, m)?)?;
    m.add_function(wrap_pyfunction!(trigger::trigger_decision, m)?)?;
    m.add_class::<step::PyEgoState>()?;
    m.add_class::<step::PyStepOutput>()?;
    m.add_class::<step::PyAes>()?;
    // Closed-loop simulator (scenario.rs, sim.rs).
    m.add_class::<scenario::PyScenario>()?;
    m.add_class::<sim::PySimulationRun>()?;
    m.add_function(wrap_pyfunction!(scenario::scenario_catalog, m)?)?;
    m.add_function(wrap_pyfunction!(sim::run_scenario, m)?)?;
    Ok(())
}

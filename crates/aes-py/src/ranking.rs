//! `aes.evaluate_paths` and `aes.select_path`: path rejection, ranking and
//! selection (paper §IV-C/D), binding of [`aes_core::ranking`] and
//! [`aes_core::selection`].

use aes_core::collision::StageCounts;
use aes_core::drivable::DrivableSpace;
use aes_core::limits::MAX_PATHS;
use aes_core::path::Path;
use aes_core::ranking::{evaluate_path, PathEvaluation, RejectReason};
use aes_core::selection::select_path as core_select_path;
use aes_core::target::TargetSet;
use aes_core::{Tuning, Vehicle};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{self, bounded_items};
use crate::drivable::drivable_arg;
use crate::error::type_error;
use crate::path::PyPath;
use crate::target::target_set;

/// The word of a reject reason (`aes_core::vocab`).
pub fn reason_name(reason: RejectReason) -> &'static str {
    reason.as_str()
}

/// How many (sample, target) pairs each stage of the four-stage collision
/// check decided. The check of a path stops at its first colliding pair.
#[pyclass(name = "StageCounts", module = "aes._core", frozen, eq)]
#[derive(Clone, PartialEq)]
pub struct PyStageCounts {
    inner: StageCounts,
}

#[pymethods]
impl PyStageCounts {
    /// Step 2: the circumscribed circles are disjoint (free).
    #[getter]
    fn circumscribed_free(&self) -> u32 {
        self.inner.circumscribed_free
    }

    /// Step 3: two inscribed circles overlap (collision).
    #[getter]
    fn inscribed_hit(&self) -> u32 {
        self.inner.inscribed_hit
    }

    /// Step 4: the SAT found a separating axis (free).
    #[getter]
    fn sat_free(&self) -> u32 {
        self.inner.sat_free
    }

    /// Step 4: the SAT found an overlap (collision).
    #[getter]
    fn sat_hit(&self) -> u32 {
        self.inner.sat_hit
    }

    /// All decisions (the sum of the four counts).
    #[getter]
    fn total(&self) -> u32 {
        self.inner.total()
    }

    /// The four counts as a dict.
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        dict.set_item("circumscribed_free", self.inner.circumscribed_free)?;
        dict.set_item("inscribed_hit", self.inner.inscribed_hit)?;
        dict.set_item("sat_free", self.inner.sat_free)?;
        dict.set_item("sat_hit", self.inner.sat_hit)?;
        Ok(dict)
    }

    fn __repr__(&self) -> String {
        let c = &self.inner;
        format!(
            "StageCounts(circumscribed_free={}, inscribed_hit={}, sat_free={}, sat_hit={})",
            c.circumscribed_free, c.inscribed_hit, c.sat_free, c.sat_hit
        )
    }
}

/// Verdict and cost of one path: rejected when its swept body leaves the
/// drivable space (checked first) or a collision with a target cannot be
/// excluded; C_path = C_severity + C_proximity (dimensionless; see the Rust
/// docs of `aes_core::ranking` for the corrected cost terms).
#[pyclass(name = "PathEvaluation", module = "aes._core", frozen)]
#[derive(Clone, Copy)]
pub struct PyPathEvaluation {
    /// The core evaluation.
    pub inner: PathEvaluation,
}

#[pymethods]
impl PyPathEvaluation {
    /// Inside the drivable space and collision-free.
    #[getter]
    fn feasible(&self) -> bool {
        self.inner.feasible
    }

    /// `"ok"`, `"drivable"` (leaves the drivable space; takes precedence)
    /// or `"collision"`.
    #[getter]
    fn reason(&self) -> &'static str {
        reason_name(self.inner.reason)
    }

    /// Coarse-grid time of the first possible collision, s (path clock), or
    /// None (computed even when the path also leaves the drivable space).
    #[getter]
    fn collision_time_s(&self) -> Option<f64> {
        self.inner.collision_time_s
    }

    /// Index (in the `targets` passed) of the target of that collision, or
    /// None.
    #[getter]
    fn target_index(&self) -> Option<usize> {
        self.inner.target_index
    }

    /// C_path = severity + proximity.
    #[getter]
    fn cost(&self) -> f64 {
        self.inner.cost
    }

    /// C_severity: weighted time-L2 norms of the lateral and longitudinal
    /// accelerations.
    #[getter]
    fn severity_cost(&self) -> f64 {
        self.inner.severity_cost
    }

    /// C_proximity: K_prox times the time average of exp(−d_min/d_ref).
    #[getter]
    fn proximity_cost(&self) -> f64 {
        self.inner.proximity_cost
    }

    /// Decisions per stage of the collision check.
    #[getter]
    fn stage_counts(&self) -> PyStageCounts {
        PyStageCounts {
            inner: self.inner.stage_counts,
        }
    }

    /// First coarse-grid time at which the swept body may leave the
    /// drivable space, s, or None.
    #[getter]
    fn drivable_exit_time_s(&self) -> Option<f64> {
        self.inner.drivable_exit_time_s
    }

    fn __repr__(&self) -> String {
        let e = &self.inner;
        format!(
            "PathEvaluation(feasible={}, reason='{}', cost={:?}, collision_time_s={:?}, \
             target_index={:?}, drivable_exit_time_s={:?})",
            if e.feasible { "True" } else { "False" },
            reason_name(e.reason),
            e.cost,
            e.collision_time_s,
            e.target_index,
            e.drivable_exit_time_s
        )
    }
}

/// The `paths` argument: a sequence of at most `MAX_PATHS` `aes.Path`.
fn paths_arg(obj: &Bound<'_, PyAny>) -> PyResult<Vec<Path>> {
    const EXPECTED: &str = "a sequence of aes.Path";
    bounded_items("paths", obj, MAX_PATHS, EXPECTED)?
        .iter()
        .map(|item| {
            item.cast::<PyPath>()
                .map(|p| p.get().inner)
                .map_err(|_| type_error("paths", EXPECTED, item))
        })
        .collect()
}

/// Rejects and costs every path (paper §IV-C): first the drivable-space
/// check of the swept body, then the four-stage collision check against the
/// predicted targets, then C_path = C_severity + C_proximity. Paths, target
/// poses and the drivable space are in one frame: the road-aligned frame at
/// the paths' t0 (as `plan_paths` returns them). Runs without the GIL.
#[pyfunction]
#[pyo3(signature = (vehicle, tuning, paths, targets, drivable))]
pub fn evaluate_paths(
    py: Python<'_>,
    #[pyo3(from_py_with = convert::vehicle)] vehicle: Vehicle,
    #[pyo3(from_py_with = convert::tuning)] tuning: Tuning,
    paths: &Bound<'_, PyAny>,
    targets: &Bound<'_, PyAny>,
    drivable: &Bound<'_, PyAny>,
) -> PyResult<Vec<PyPathEvaluation>> {
    let paths = paths_arg(paths)?;
    let targets: Box<TargetSet> = target_set("targets", targets)?;
    let drivable: &DrivableSpace = &drivable_arg(drivable)?.get().inner;
    // The core's `evaluate_paths` (into a heapless buffer) is this loop; its
    // capacity `MAX_PATHS` is enforced by `paths_arg`.
    let out: Vec<PathEvaluation> = py.detach(|| {
        paths
            .iter()
            .map(|path| evaluate_path(&vehicle, &tuning, path, &targets, drivable))
            .collect()
    });
    Ok(out
        .into_iter()
        .map(|inner| PyPathEvaluation { inner })
        .collect())
}

/// Most evaluations one `select_path` call accepts (a bound, so that an
/// endless iterator cannot hang the call).
const MAX_SELECT_ITEMS: usize = 1 << 20;

/// Index of the feasible evaluation with the lowest cost (ties: the lowest
/// index; a NaN cost is never selected), or None when no path is feasible
/// (paper §IV-D).
#[pyfunction]
#[pyo3(signature = (evaluations))]
pub fn select_path(evaluations: &Bound<'_, PyAny>) -> PyResult<Option<usize>> {
    const EXPECTED: &str = "a sequence of aes.PathEvaluation";
    let items = bounded_items("evaluations", evaluations, MAX_SELECT_ITEMS, EXPECTED)?;
    let evals = items
        .iter()
        .map(|item| {
            item.cast::<PyPathEvaluation>()
                .map(|e| e.get().inner)
                .map_err(|_| type_error("evaluations", EXPECTED, item))
        })
        .collect::<PyResult<Vec<PathEvaluation>>>()?;
    Ok(core_select_path(&evals))
}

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

use crate::config::Arg;
use crate::convert::bounded_items;
use crate::drivable::drivable_arg;
use crate::error::type_error;
use crate::path::PyPath;
use crate::record::py_record;
use crate::target::plausible_target_set;

/// The word of a reject reason (`aes_core::vocab`).
pub fn reason_name(reason: RejectReason) -> &'static str {
    reason.as_str()
}

py_record! {
    /// How many (sample, target) pairs each stage of the four-stage collision
    /// check decided; the check of a path stops at its first colliding pair.
    #[pyclass(name = "StageCounts", module = "aes._core", frozen)]
    #[derive(Clone, PartialEq)]
    pub struct PyStageCounts {
        pub inner: StageCounts,
    }
    name = "StageCounts";
    value { eq; }
    fields(s, py) {
        /// Step 2: the circumscribed circles are disjoint (free).
        circumscribed_free: u32 = s.inner.circumscribed_free;
        /// Step 3: two inscribed circles overlap (collision).
        inscribed_hit: u32 = s.inner.inscribed_hit;
        /// Step 4: the SAT found a separating axis (free).
        sat_free: u32 = s.inner.sat_free;
        /// Step 4: the SAT found an overlap (collision).
        sat_hit: u32 = s.inner.sat_hit;
    }
    derived {
        /// All decisions (the sum of the four counts).
        total: u32 = s.inner.total();
    }
    methods {}
}

py_record! {
    /// Verdict and cost of one path (paper §IV-C).
    ///
    /// Rejected when its swept body leaves the drivable space (checked first) or
    /// a collision with a target cannot be excluded. C_path = C_severity +
    /// C_proximity (dimensionless; the corrected, grid-independent cost terms of
    /// ``aes_core::ranking``).
    #[pyclass(name = "PathEvaluation", module = "aes._core", frozen)]
    #[derive(Clone, Copy)]
    pub struct PyPathEvaluation {
        pub inner: PathEvaluation,
    }
    name = "PathEvaluation";
    fields(s, py) {
        /// Inside the drivable space and collision-free.
        feasible: bool = s.inner.feasible;
        /// `"ok"`, `"drivable"` (leaves the drivable space; takes precedence)
        /// or `"collision"`.
        #[stub = "typing.Literal['ok', 'drivable', 'collision']"]
        reason: &'static str = reason_name(s.inner.reason);
        /// C_path = severity + proximity.
        cost: f64 = s.inner.cost;
        /// Coarse-grid time of the first possible collision, s (path clock), or
        /// None (computed even when the path also leaves the drivable space).
        collision_time_s: Option<f64> = s.inner.collision_time_s;
        /// Index (in the `targets` passed) of the target of that collision, or
        /// None.
        target_index: Option<usize> = s.inner.target_index;
        /// First coarse-grid time at which the swept body may leave the
        /// drivable space, s, or None.
        drivable_exit_time_s: Option<f64> = s.inner.drivable_exit_time_s;
    }
    hidden {
        /// C_severity: weighted time-L2 norms of the lateral and longitudinal
        /// accelerations.
        severity_cost: f64 = s.inner.severity_cost;
        /// C_proximity: K_prox times the time average of exp(−d_min/d_ref).
        proximity_cost: f64 = s.inner.proximity_cost;
        /// Decisions per stage of the collision check.
        stage_counts: PyStageCounts = PyStageCounts { inner: s.inner.stage_counts };
    }
    methods {}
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

/// Rejects and costs every path (paper §IV-C), in order.
///
/// The drivable-space check of the swept body, then the four-stage
/// collision check against the predicted targets (body inflated by
/// ``tuning.safety_margin_m``, conservative between the coarse samples of
/// ``tuning.coarse_dt_s``), then the cost. Paths, target poses and the
/// drivable space share one frame: the road-aligned frame at the paths' t0.
/// Targets beyond the core's plausibility limits (a perception fault, e.g. a
/// 1e308 m/s target) are ignored, by the rule ``Aes.step`` drops them by.
/// Runs without the GIL.
///
/// Raises:
///     InputError: more than 32 paths (``paths``) or more than
///         ``Target.MAX_TARGETS`` (16) targets (``targets``).
///     TypeError: an argument (or item) of the wrong type.
#[pyo3_stub_gen::derive::gen_stub_pyfunction]
#[pyfunction]
#[pyo3(signature = (vehicle, tuning, paths, targets, drivable))]
pub fn evaluate_paths(
    py: Python<'_>,
    vehicle: Arg<Vehicle>,
    tuning: Arg<Tuning>,
    #[gen_stub(override_type(type_repr = "collections.abc.Iterable[Path]", imports = ("collections.abc",)))]
    paths: &Bound<'_, PyAny>,
    #[gen_stub(override_type(type_repr = "collections.abc.Iterable[Target]", imports = ("collections.abc",)))]
    targets: &Bound<'_, PyAny>,
    #[gen_stub(override_type(type_repr = "DrivableSpace", imports = ()))] drivable: &Bound<
        '_,
        PyAny,
    >,
) -> PyResult<Vec<PyPathEvaluation>> {
    let paths = paths_arg(paths)?;
    // The rule of `Aes.step`: implausible targets are dropped.
    let targets: Box<TargetSet> = plausible_target_set("targets", targets)?;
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

/// Index of the feasible evaluation with the lowest cost (ties: the
/// lowest index; a NaN cost is never selected), or None (paper §IV-D).
#[pyo3_stub_gen::derive::gen_stub_pyfunction]
#[pyfunction]
#[pyo3(signature = (evaluations))]
pub fn select_path(
    #[gen_stub(override_type(type_repr = "collections.abc.Iterable[PathEvaluation]", imports = ("collections.abc",)))]
    evaluations: &Bound<'_, PyAny>,
) -> PyResult<Option<usize>> {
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

//! `aes.plan_paths`: evasive path generation and replanning (paper §IV-B),
//! binding of [`aes_core::planner`].

use aes_core::capability::Scenario;
use aes_core::planner::{plan_paths as core_plan_paths, PathSet, PlanInput};
use aes_core::{Tuning, Vehicle};
use pyo3::prelude::*;

use crate::config::Arg;
use crate::convert;
use crate::error::{core_error, input_error};
use crate::path::PyPath;

/// The `scenario` argument: the paper's Table I number, 1…6.
fn scenario_arg(obj: &Bound<'_, PyAny>) -> PyResult<u8> {
    let n = convert::integer("scenario", obj, 1, 6)?;
    u8::try_from(n).map_err(|_| input_error("scenario", "must be an integer in [1, 6]", None))
}

/// Plans the evasive path set (paper §IV-B): left paths, then right paths.
///
/// Args:
///     speed_mps: ego speed, m/s.
///     left_limit_m, right_limit_m: drivable space as lateral (Frenet d)
///         offsets of its edges from the ego, m; ``right_limit_m <
///         left_limit_m``.
///     yaw_rate_radps: ego yaw rate, rad/s (sets the start curvature).
///     heading_rad: ego heading relative to the road, rad (replanning).
///     road_curvature_per_m: constant road curvature κ, 1/m.
///     scenario: capability scenario of the paper's Table I, 1…6.
///     mu_front, mu_rear: friction coefficients for the capabilities.
///     accel_x_mps2, brake_effectiveness_front, brake_effectiveness_rear:
///         as for :func:`capabilities`.
///
/// Returns:
///     The paths, possibly fewer than ``2 * tuning.paths_per_side``: none
///     below ``tuning.min_speed_mps`` and none on a side without room.
///
/// Raises:
///     InputError: an argument that is non-finite, out of range or
///         inconsistent (named).
///     TypeError: an argument of the wrong type (named).
#[pyo3_stub_gen::derive::gen_stub_pyfunction]
#[pyfunction]
#[pyo3(signature = (
    vehicle,
    tuning,
    *,
    speed_mps,
    left_limit_m,
    right_limit_m,
    yaw_rate_radps = 0.0,
    heading_rad = 0.0,
    road_curvature_per_m = 0.0,
    scenario = 4,
    mu_front = 1.0,
    mu_rear = 1.0,
    accel_x_mps2 = 0.0,
    brake_effectiveness_front = 1.0,
    brake_effectiveness_rear = 1.0,
))]
#[allow(clippy::too_many_arguments)]
pub fn plan_paths(
    vehicle: Arg<Vehicle>,
    tuning: Arg<Tuning>,
    #[pyo3(from_py_with = convert::speed_mps)] speed_mps: f64,
    #[pyo3(from_py_with = convert::left_limit_m)] left_limit_m: f64,
    #[pyo3(from_py_with = convert::right_limit_m)] right_limit_m: f64,
    #[pyo3(from_py_with = convert::yaw_rate_radps)] yaw_rate_radps: f64,
    #[pyo3(from_py_with = convert::heading_rad)] heading_rad: f64,
    #[pyo3(from_py_with = convert::road_curvature_per_m)] road_curvature_per_m: f64,
    #[pyo3(from_py_with = scenario_arg)]
    #[gen_stub(override_type(type_repr = "int", imports = ()))]
    scenario: u8,
    #[pyo3(from_py_with = convert::mu_front)] mu_front: f64,
    #[pyo3(from_py_with = convert::mu_rear)] mu_rear: f64,
    #[pyo3(from_py_with = convert::accel_x_mps2)] accel_x_mps2: f64,
    #[pyo3(from_py_with = convert::brake_effectiveness_front)] brake_effectiveness_front: f64,
    #[pyo3(from_py_with = convert::brake_effectiveness_rear)] brake_effectiveness_rear: f64,
) -> PyResult<Vec<PyPath>> {
    let scenario = Scenario::from_number(scenario).map_err(core_error)?;
    let input = PlanInput {
        speed_mps,
        yaw_rate_radps,
        heading_rad,
        road_curvature_per_m,
        left_limit_m,
        right_limit_m,
        accel_x_mps2,
        mu_front,
        mu_rear,
        brake_effectiveness_front,
        brake_effectiveness_rear,
        scenario,
    };
    let mut set = Box::new(PathSet::new());
    core_plan_paths(&vehicle, &tuning, &input, &mut set).map_err(core_error)?;
    Ok(set.paths().iter().map(|p| PyPath { inner: *p }).collect())
}

//! `aes.lateral_gains`, `aes.feedforward`, `aes.allocate_brakes`,
//! `aes.wheel_force_limits`: the motion-control design (paper §IV-G),
//! binding of [`aes_core::control`].
//!
//! Conventions (as in the core): positive cornering stiffnesses, ISO 8855
//! (yaw moment positive to the left), tracking errors path minus vehicle
//! e = [y_e, ẏ_e, ψ_e, ψ̇_e], inputs u = [δ (road-wheel angle), M_z].

use aes_core::control::{
    allocate_brakes as core_allocate_brakes, feedforward as core_feedforward,
    lateral_gains as core_lateral_gains, wheel_force_limits_n, ControlMode,
};
use aes_core::error::{check_finite, check_non_negative};
use aes_core::{Tuning, Vehicle};
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::convert;
use crate::error::{core_error, core_error_renamed, input_error};
use crate::words;

/// The word of a control mode (`aes_core::vocab`).
pub fn mode_name(mode: ControlMode) -> &'static str {
    mode.as_str()
}

/// The `mode` argument: one of `ControlMode::NAMES`.
///
/// # Errors
/// `TypeError` for a non-string; `InputError` naming `mode` for another
/// string.
pub fn mode_arg(obj: &Bound<'_, PyAny>) -> PyResult<ControlMode> {
    words::word_arg("mode", ControlMode::NAMES, obj)
}

/// The `poles` argument: two real poles σ1, σ2 < 0, 1/s.
fn poles_arg(obj: &Bound<'_, PyAny>) -> PyResult<[f64; 2]> {
    convert::real_pair("poles", obj)
}

/// State-feedback gain K, a float64 array of shape (2, 4) (rows [δ; M_z],
/// columns [y_e, ẏ_e, ψ_e, ψ̇_e]) for u = K·e + u_ff at `speed_mps`: the
/// closed-loop error model A + B·K has the poles `poles` = (σ1, σ2) plus
/// the two poles of the vehicle's single-track model. `mode`: "steering"
/// (M_z row zero), "braking" (δ row zero) or "combined" (one virtual input
/// shared by `combined_brake_share` ∈ [0, 1], both rows proportional).
#[pyfunction]
#[pyo3(signature = (vehicle, *, speed_mps, poles, mode, combined_brake_share = 0.5))]
pub fn lateral_gains<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = convert::vehicle)] vehicle: Vehicle,
    #[pyo3(from_py_with = convert::speed_mps)] speed_mps: f64,
    #[pyo3(from_py_with = poles_arg)] poles: [f64; 2],
    #[pyo3(from_py_with = mode_arg)] mode: ControlMode,
    #[pyo3(from_py_with = convert::combined_brake_share)] combined_brake_share: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let k = core_lateral_gains(&vehicle, speed_mps, poles, mode, combined_brake_share)
        .map_err(|e| core_error_renamed(e, &[("controller_poles_per_s", "poles")]))?;
    let flat: Vec<f64> = k.iter().flatten().copied().collect();
    let array = Array2::from_shape_vec((2, 4), flat)
        .map_err(|e| input_error("mode", &e.to_string(), None))?;
    Ok(PyArray2::from_owned_array(py, array))
}

/// Steady-state feed-forward (δ_ff [rad], M_ff [N·m]) on a circle of
/// curvature `curvature_per_m` (1/m, positive to the left) at `speed_mps`:
/// "steering" and "combined" give δ_ff = (l + K_us·u²)·κ, M_ff = 0;
/// "braking" passes the driver's `steering_angle_rad` through as δ and
/// gives M_ff = l·C_f·C_r/(C_f + C_r)·((l + K_us·u²)·κ − δ).
#[pyfunction]
#[pyo3(signature = (vehicle, *, speed_mps, curvature_per_m, mode, steering_angle_rad = 0.0))]
pub fn feedforward(
    #[pyo3(from_py_with = convert::vehicle)] vehicle: Vehicle,
    #[pyo3(from_py_with = convert::speed_mps)] speed_mps: f64,
    #[pyo3(from_py_with = convert::curvature_per_m)] curvature_per_m: f64,
    #[pyo3(from_py_with = mode_arg)] mode: ControlMode,
    #[pyo3(from_py_with = convert::steering_angle_rad)] steering_angle_rad: f64,
) -> PyResult<(f64, f64)> {
    check_finite("steering_angle_rad", steering_angle_rad).map_err(core_error)?;
    // The core refuses a result that overflows, naming the input.
    core_feedforward(
        &vehicle,
        speed_mps,
        curvature_per_m,
        mode,
        steering_angle_rad,
    )
    .map_err(core_error)
}

/// Checks the shared arguments of the brake functions.
fn check_brake_inputs(mu: f64, accel_x_mps2: f64, accel_y_mps2: f64) -> PyResult<()> {
    check_non_negative("mu", mu).map_err(core_error)?;
    check_finite("accel_x_mps2", accel_x_mps2).map_err(core_error)?;
    check_finite("accel_y_mps2", accel_y_mps2).map_err(core_error)?;
    Ok(())
}

/// Largest brake force per wheel [fl, fr, rl, rr], N: μ·F_z with
/// quasi-static load transfer from `accel_x_mps2` (negative braking) and
/// `accel_y_mps2` (positive to the left), capped by the vehicle's
/// `max_brake_force_per_wheel_n`.
#[pyfunction]
#[pyo3(signature = (vehicle, *, mu = 1.0, accel_x_mps2 = 0.0, accel_y_mps2 = 0.0))]
pub fn wheel_force_limits<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = convert::vehicle)] vehicle: Vehicle,
    #[pyo3(from_py_with = convert::mu)] mu: f64,
    #[pyo3(from_py_with = convert::accel_x_mps2)] accel_x_mps2: f64,
    #[pyo3(from_py_with = convert::accel_y_mps2)] accel_y_mps2: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    check_brake_inputs(mu, accel_x_mps2, accel_y_mps2)?;
    let limits = wheel_force_limits_n(&vehicle, mu, accel_x_mps2, accel_y_mps2, true);
    Ok(PyArray1::from_slice(py, &limits))
}

/// Brake-force magnitudes [fl, fr, rl, rr] ≥ 0, N, that realise the yaw
/// moment `yaw_moment_nm` (N·m, positive to the left: the left wheels
/// brake) with M_z = (t_w/2)·(F_fl − F_fr + F_rl − F_rr): one side carries
/// 2·|M_z|/t_w, split front/rear by `tuning.brake_split_front`, within
/// `wheel_force_limits(vehicle, mu=..., ...)`; the excess of a saturated
/// wheel moves to the other wheel of the same side, and only when both are
/// at their limits is the moment short.
#[pyfunction]
#[pyo3(signature = (vehicle, tuning, yaw_moment_nm, *, mu = 1.0, accel_x_mps2 = 0.0, accel_y_mps2 = 0.0))]
pub fn allocate_brakes<'py>(
    py: Python<'py>,
    #[pyo3(from_py_with = convert::vehicle)] vehicle: Vehicle,
    #[pyo3(from_py_with = convert::tuning)] tuning: Tuning,
    #[pyo3(from_py_with = convert::yaw_moment_nm)] yaw_moment_nm: f64,
    #[pyo3(from_py_with = convert::mu)] mu: f64,
    #[pyo3(from_py_with = convert::accel_x_mps2)] accel_x_mps2: f64,
    #[pyo3(from_py_with = convert::accel_y_mps2)] accel_y_mps2: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    check_finite("yaw_moment_nm", yaw_moment_nm).map_err(core_error)?;
    check_brake_inputs(mu, accel_x_mps2, accel_y_mps2)?;
    let limits = wheel_force_limits_n(&vehicle, mu, accel_x_mps2, accel_y_mps2, true);
    let allocation = core_allocate_brakes(&vehicle, &tuning, yaw_moment_nm, limits);
    Ok(PyArray1::from_slice(py, &allocation.forces_n))
}

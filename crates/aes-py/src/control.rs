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
use aes_core::error::{check_finite, check_non_negative, check_range};
use aes_core::limits::{MAX_SPEED_MPS, SPEED_RANGE_EXPECTED};
use aes_core::{Tuning, Vehicle};
use numpy::ndarray::Array2;
use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;

use crate::config::Arg;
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

/// State-feedback gain K (paper §IV-G), a float64 array of shape (2, 4).
///
/// Rows [δ (road-wheel angle, rad); M_z (yaw moment, N·m)], columns the
/// tracking errors e = [y_e, ẏ_e, ψ_e, ψ̇_e] (path minus vehicle), for
/// u = K·e + u_ff: the closed-loop error model A + B·K has the poles
/// ``poles`` = (σ1, σ2) (1/s, real, < 0) plus the two poles of the
/// single-track model at ``speed_mps``.
///
/// Args:
///     mode: "steering" (M_z row zero), "braking" (δ row zero) or
///         "combined" (one virtual input: δ-row share 1 − s, M_z-row share
///         s·a·C_f with s = ``combined_brake_share`` ∈ [0, 1]).
///
/// Raises:
///     InputError: ``speed_mps`` not > 0, a pole outside Tuning's range
///         [-100, -0.01] 1/s (``poles``), ``combined_brake_share`` outside [0, 1], an unknown
///         ``mode``.
#[pyo3_stub_gen::derive::gen_stub_pyfunction]
#[pyfunction]
#[pyo3(signature = (vehicle, *, speed_mps, poles, mode, combined_brake_share = 0.5))]
pub fn lateral_gains<'py>(
    py: Python<'py>,
    vehicle: Arg<Vehicle>,
    #[pyo3(from_py_with = convert::speed_mps)] speed_mps: f64,
    #[pyo3(from_py_with = poles_arg)]
    #[gen_stub(override_type(type_repr = "numpy.typing.ArrayLike", imports = ("numpy.typing",)))]
    poles: [f64; 2],
    #[pyo3(from_py_with = mode_arg)]
    #[gen_stub(override_type(type_repr = "typing.Literal['steering', 'braking', 'combined']", imports = ("typing",)))]
    mode: ControlMode,
    #[pyo3(from_py_with = convert::combined_brake_share)] combined_brake_share: f64,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    // Tuning's range of the poles, so that the gains cannot overflow.
    aes_core::tuning::check_controller_poles(poles)
        .map_err(|e| core_error_renamed(e, &[("controller_poles_per_s", "poles")]))?;
    let k = core_lateral_gains(&vehicle, speed_mps, poles, mode, combined_brake_share)
        .map_err(|e| core_error_renamed(e, &[("controller_poles_per_s", "poles")]))?;
    let flat: Vec<f64> = k.iter().flatten().copied().collect();
    let array = Array2::from_shape_vec((2, 4), flat)
        .map_err(|e| input_error("mode", &e.to_string(), None))?;
    Ok(PyArray2::from_owned_array(py, array))
}

/// Steady-state feed-forward (δ_ff [rad], M_ff [N·m]) on a circle of
/// curvature ``curvature_per_m`` (1/m, positive left) at ``speed_mps``.
///
/// "steering" and "combined": δ_ff = (l + K_us·u²)·κ, M_ff = 0. "braking":
/// δ_ff is the driver's ``steering_angle_rad``, and M_ff = l·C_f·C_r/(C_f +
/// C_r)·((l + K_us·u²)·κ − δ) so that the steady yaw rate is u·κ.
///
/// Raises:
///     InputError: ``speed_mps`` outside [0, 100] m/s (the core's speed
///         range) or a non-finite argument.
#[pyo3_stub_gen::derive::gen_stub_pyfunction]
#[pyfunction]
#[pyo3(signature = (vehicle, *, speed_mps, curvature_per_m, mode, steering_angle_rad = 0.0))]
pub fn feedforward(
    vehicle: Arg<Vehicle>,
    #[pyo3(from_py_with = convert::speed_mps)] speed_mps: f64,
    #[pyo3(from_py_with = convert::curvature_per_m)] curvature_per_m: f64,
    #[pyo3(from_py_with = mode_arg)]
    #[gen_stub(override_type(type_repr = "typing.Literal['steering', 'braking', 'combined']", imports = ("typing",)))]
    mode: ControlMode,
    #[pyo3(from_py_with = convert::steering_angle_rad)] steering_angle_rad: f64,
) -> PyResult<(f64, f64)> {
    check_finite("steering_angle_rad", steering_angle_rad).map_err(core_error)?;
    // The core's speed range (`aes_core::limits`), as for the ego state.
    check_range(
        "speed_mps",
        speed_mps,
        0.0,
        MAX_SPEED_MPS,
        SPEED_RANGE_EXPECTED,
    )
    .map_err(core_error)?;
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

/// Largest brake force per wheel [fl, fr, rl, rr], N, float64 (4,): μ·F_z
/// with quasi-static load transfer (``accel_x_mps2`` negative braking,
/// ``accel_y_mps2`` positive left), capped by
/// ``vehicle.max_brake_force_per_wheel_n``.
///
/// Raises:
///     InputError: ``mu`` < 0 or a non-finite argument.
#[pyo3_stub_gen::derive::gen_stub_pyfunction]
#[pyfunction]
#[pyo3(signature = (vehicle, *, mu = 1.0, accel_x_mps2 = 0.0, accel_y_mps2 = 0.0))]
pub fn wheel_force_limits<'py>(
    py: Python<'py>,
    vehicle: Arg<Vehicle>,
    #[pyo3(from_py_with = convert::mu)] mu: f64,
    #[pyo3(from_py_with = convert::accel_x_mps2)] accel_x_mps2: f64,
    #[pyo3(from_py_with = convert::accel_y_mps2)] accel_y_mps2: f64,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    check_brake_inputs(mu, accel_x_mps2, accel_y_mps2)?;
    let limits = wheel_force_limits_n(&vehicle, mu, accel_x_mps2, accel_y_mps2, true);
    Ok(PyArray1::from_slice(py, &limits))
}

/// Brake-force magnitudes [fl, fr, rl, rr] ≥ 0, N, float64 (4,), for the
/// yaw moment ``yaw_moment_nm`` (N·m, positive left: the left wheels brake).
///
/// M_z = (t_w/2)·(F_fl − F_fr + F_rl − F_rr): one side carries 2·|M_z|/t_w,
/// split by ``tuning.brake_split_front``, within :func:`wheel_force_limits`;
/// a saturated wheel's excess moves to the other wheel of that side, and
/// only with both at their limits is the moment short.
///
/// Raises:
///     InputError: ``mu`` < 0 or a non-finite argument.
#[pyo3_stub_gen::derive::gen_stub_pyfunction]
#[pyfunction]
#[pyo3(signature = (vehicle, tuning, yaw_moment_nm, *, mu = 1.0, accel_x_mps2 = 0.0, accel_y_mps2 = 0.0))]
pub fn allocate_brakes<'py>(
    py: Python<'py>,
    vehicle: Arg<Vehicle>,
    tuning: Arg<Tuning>,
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

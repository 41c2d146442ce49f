//! `aes.Vehicle`: the ego vehicle's physical parameters (binding of
//! [`aes_core::Vehicle`]).
//!
//! Frozen: an instance is validated once, when it is built, and never
//! changes; `replace(**changes)` returns a validated copy.

use std::path::PathBuf;

use aes_core::Vehicle;
use pyo3::prelude::*;

use crate::config::{load_checked_toml, save_toml, Arg, ArgValue};
use crate::convert::real;
use crate::error::type_error;
use crate::record::py_record;

/// Compile-time reminder: adding a field to [`Vehicle`] breaks this
/// destructuring until the field is also added to the `py_record!` declaration below.
#[allow(dead_code)]
fn all_fields_are_bound(v: &Vehicle) {
    let Vehicle {
        mass_kg: _,
        yaw_inertia_kgm2: _,
        cog_to_front_axle_m: _,
        cog_to_rear_axle_m: _,
        cog_height_m: _,
        track_width_m: _,
        cornering_stiffness_front_n_per_rad: _,
        cornering_stiffness_rear_n_per_rad: _,
        max_road_wheel_angle_rad: _,
        max_road_wheel_rate_radps: _,
        steering_ratio: _,
        length_m: _,
        width_m: _,
        front_overhang_m: _,
        max_brake_force_per_wheel_n: _,
        wheel_radius_m: _,
        steering_delay_s: _,
        steering_time_constant_s: _,
        steering_natural_frequency_radps: _,
        steering_damping_ratio: _,
        brake_time_constant_s: _,
    } = v;
}

py_record! {
    /// Physical parameters of the ego vehicle (SI units, ISO 8855 axes).
    ///
    /// Build with every field as a keyword argument, from the preset
    /// `Vehicle.passenger_car()`, or from a TOML file. Instances are immutable
    /// and validated when built; `replace(**changes)` returns a validated copy.
    ///
    /// Raises `TypeError` for a missing or unknown keyword or a value that is
    /// not a real number (`bool` is refused), `InputError` for a field that is
    /// non-finite, out of range or inconsistent (e.g. `length_m` shorter than
    /// wheelbase + front overhang, `width_m` narrower than `track_width_m`).
    #[pyclass(name = "Vehicle", module = "aes._core", frozen)]
    #[derive(Clone, PartialEq)]
    pub struct PyVehicle {
        pub inner: Vehicle,
    }
    name = "Vehicle";
    keywords(required = PyVehicle::passenger_car(), validate = Vehicle::validate);
    value {
        eq; hash;
        /// Pickle support: `Vehicle.__new__(**self.to_dict())` rebuilds (and
        /// re-validates) the value.
        pickle;
    }
    fields(s, py) {
        /// Total mass m, kg.
        mass_kg: f64 = s.inner.mass_kg => real;
        /// Yaw moment of inertia I_zz about the centre of gravity, kg·m².
        yaw_inertia_kgm2: f64 = s.inner.yaw_inertia_kgm2 => real;
        /// Distance a from the centre of gravity to the front axle, m.
        cog_to_front_axle_m: f64 = s.inner.cog_to_front_axle_m => real;
        /// Distance b from the centre of gravity to the rear axle, m.
        cog_to_rear_axle_m: f64 = s.inner.cog_to_rear_axle_m => real;
        /// Height h_cog of the centre of gravity above the ground, m.
        cog_height_m: f64 = s.inner.cog_height_m => real;
        /// Track width w (front and rear), m.
        track_width_m: f64 = s.inner.track_width_m => real;
        /// Front-axle cornering stiffness C_f (both tyres, positive magnitude), N/rad.
        cornering_stiffness_front_n_per_rad: f64 = s.inner.cornering_stiffness_front_n_per_rad => real;
        /// Rear-axle cornering stiffness C_r (both tyres, positive magnitude), N/rad.
        cornering_stiffness_rear_n_per_rad: f64 = s.inner.cornering_stiffness_rear_n_per_rad => real;
        /// Largest road-wheel steering angle δ_max the AES may command, rad.
        max_road_wheel_angle_rad: f64 = s.inner.max_road_wheel_angle_rad => real;
        /// Largest road-wheel steering rate of the actuator, rad/s.
        max_road_wheel_rate_radps: f64 = s.inner.max_road_wheel_rate_radps => real;
        /// Steering-wheel angle per road-wheel angle, dimensionless.
        steering_ratio: f64 = s.inner.steering_ratio => real;
        /// Body length (bumper to bumper), m, in (0, 100] and at least wheelbase + front overhang.
        length_m: f64 = s.inner.length_m => real;
        /// Body width (without mirrors), m, in [0.3, 5] and at least `track_width_m`.
        width_m: f64 = s.inner.width_m => real;
        /// Front overhang: front axle to front bumper, m, in [0, 20].
        front_overhang_m: f64 = s.inner.front_overhang_m => real;
        /// Largest brake force one wheel's actuator can apply, N, in [1, 1e7] (a plausibility bound).
        max_brake_force_per_wheel_n: f64 = s.inner.max_brake_force_per_wheel_n => real;
        /// Tyre rolling radius, m.
        wheel_radius_m: f64 = s.inner.wheel_radius_m => real;
        /// Steering setpoint transport delay T_d, s.
        #[optional = "the value of Vehicle.passenger_car()"]
        steering_delay_s: f64 = s.inner.steering_delay_s => real;
        /// Time constant of the first-order steering servo, s.
        #[optional = "the value of Vehicle.passenger_car()"]
        steering_time_constant_s: f64 = s.inner.steering_time_constant_s => real;
        /// Natural frequency ω_n of the second-order steering servo, rad/s (0: first order).
        #[optional = "the value of Vehicle.passenger_car()"]
        steering_natural_frequency_radps: f64 = s.inner.steering_natural_frequency_radps => real;
        /// Damping ratio ζ of the second-order steering servo.
        #[optional = "the value of Vehicle.passenger_car()"]
        steering_damping_ratio: f64 = s.inner.steering_damping_ratio => real;
        /// Time constant of the brake actuator lag, s.
        #[optional = "the value of Vehicle.passenger_car()"]
        brake_time_constant_s: f64 = s.inner.brake_time_constant_s => real;
    }
    derived {
        /// Wheelbase l = a + b, m.
        wheelbase_m: f64 = s.inner.wheelbase_m();
        /// Rear overhang: rear axle to rear bumper, m.
        rear_overhang_m: f64 = s.inner.rear_overhang_m();
        /// Front bumper ahead of the centre of gravity, m (> 0).
        cog_to_front_bumper_m: f64 = s.inner.cog_to_front_bumper_m();
        /// Rear bumper relative to the centre of gravity along x, m (< 0).
        cog_to_rear_bumper_m: f64 = s.inner.cog_to_rear_bumper_m();
        /// Static normal load on the front axle m·g·b/l, N.
        static_front_axle_load_n: f64 = s.inner.static_front_axle_load_n();
        /// Static normal load on the rear axle m·g·a/l, N.
        static_rear_axle_load_n: f64 = s.inner.static_rear_axle_load_n();
        /// Understeer gradient K_us = (m/l)·(b/C_f − a/C_r), rad per m/s².
        understeer_gradient_rad_per_mps2: f64 = s.inner.understeer_gradient_rad_per_mps2();
        /// Equivalent dead time of the steering system T_d + τ_eq, s (τ_eq: τ or 2ζ/ω_n).
        steering_equivalent_lag_s: f64 = s.inner.steering_equivalent_lag_s();
    }
    methods {
        /// A mid-size MPV modelled on the Renault Espace V (the paper's test car).
        #[staticmethod]
        fn passenger_car() -> Self {
            Self {
                inner: Vehicle::passenger_car(),
            }
        }

        /// Reads a vehicle from a TOML file that names every field exactly once.
        ///
        /// Raises:
        ///     OSError: the file cannot be read (e.g. ``FileNotFoundError``).
        ///     InputError: TOML syntax, a missing, unknown or mistyped key, or a
        ///         value the core refuses; the message names the field and file.
        #[staticmethod]
        fn from_toml(path: Arg<PathBuf>) -> PyResult<Self> {
            load_checked_toml(&path, Vehicle::validate).map(|inner| Self { inner })
        }

        /// Writes every field to a TOML file; ``from_toml`` reads it back exactly.
        fn to_toml(&self, path: Arg<PathBuf>) -> PyResult<()> {
            save_toml(
                &path,
                "# aes vehicle parameters (SI units, ISO 8855 axes)",
                &self.inner,
            )
        }
    }
}

/// The `vehicle` argument: an `aes.Vehicle` (already validated).
///
/// # Errors
/// `TypeError` naming `vehicle` for anything else.
pub fn vehicle_arg(obj: &Bound<'_, PyAny>) -> PyResult<Vehicle> {
    obj.cast::<PyVehicle>()
        .map(|v| v.get().inner)
        .map_err(|_| type_error("vehicle", "an aes.Vehicle", obj))
}

impl ArgValue for Vehicle {
    const STUB: &'static str = "Vehicle";

    fn from_arg(obj: &Bound<'_, PyAny>) -> PyResult<Self> {
        vehicle_arg(obj)
    }
}

//! `aes.Vehicle`: the ego vehicle's physical parameters (binding of
//! [`aes_core::Vehicle`]).
//!
//! Frozen: an instance is validated once, when it is built, and never
//! changes; `replace(**changes)` returns a validated copy.

use std::hash::{Hash, Hasher};
use std::path::PathBuf;

use aes_core::Vehicle;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};

use crate::config::{
    float_repr, hash_bits, keyword_items, load_toml, missing_keyword, path_arg, save_toml,
    unexpected_keyword,
};
use crate::convert::real;
use crate::error::{core_error, core_error_in};

/// One float field of [`Vehicle`]: its name and accessors.
struct Field {
    name: &'static str,
    get: fn(&Vehicle) -> f64,
    set: fn(&mut Vehicle, f64),
}

macro_rules! fields {
    ($($name:ident),* $(,)?) => {
        [$(Field {
            name: stringify!($name),
            get: |v| v.$name,
            set: |v, x| v.$name = x,
        }),*]
    };
}

/// Every field of [`Vehicle`], in declaration (and TOML) order.
const FIELDS: [Field; 21] = fields!(
    mass_kg,
    yaw_inertia_kgm2,
    cog_to_front_axle_m,
    cog_to_rear_axle_m,
    cog_height_m,
    track_width_m,
    cornering_stiffness_front_n_per_rad,
    cornering_stiffness_rear_n_per_rad,
    max_road_wheel_angle_rad,
    max_road_wheel_rate_radps,
    steering_ratio,
    length_m,
    width_m,
    front_overhang_m,
    max_brake_force_per_wheel_n,
    wheel_radius_m,
    steering_delay_s,
    steering_time_constant_s,
    steering_natural_frequency_radps,
    steering_damping_ratio,
    brake_time_constant_s,
);

/// Fields that `Vehicle(...)` may omit (the actuator dynamics, added after
/// the others): they take the preset's values.
const OPTIONAL: [&str; 5] = [
    "steering_delay_s",
    "steering_time_constant_s",
    "steering_natural_frequency_radps",
    "steering_damping_ratio",
    "brake_time_constant_s",
];

/// Compile-time reminder: adding a field to [`Vehicle`] breaks this
/// destructuring until the field is also added to [`FIELDS`] (and a getter).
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

/// Physical parameters of the ego vehicle (SI units, ISO 8855 axes).
///
/// Build with every field as a keyword argument, from the preset
/// `Vehicle.passenger_car()`, or from a TOML file. Instances are immutable;
/// `replace(**changes)` returns a validated copy.
#[pyclass(name = "Vehicle", module = "aes._core", frozen, eq, hash)]
#[derive(Clone, PartialEq)]
pub struct PyVehicle {
    /// The validated core value.
    pub inner: Vehicle,
}

impl Hash for PyVehicle {
    fn hash<H: Hasher>(&self, state: &mut H) {
        for field in &FIELDS {
            hash_bits((field.get)(&self.inner)).hash(state);
        }
    }
}

impl PyVehicle {
    /// `base` with the keyword arguments applied, validated. With
    /// `require_all`, every field must be given.
    fn with_keywords(
        base: Vehicle,
        kwargs: Option<&Bound<'_, PyDict>>,
        require_all: bool,
    ) -> PyResult<Self> {
        let mut vehicle = base;
        let mut given = [false; FIELDS.len()];
        for (name, value) in keyword_items(kwargs)? {
            let Some((index, field)) = FIELDS.iter().enumerate().find(|(_, f)| f.name == name)
            else {
                let valid: Vec<&str> = FIELDS.iter().map(|f| f.name).collect();
                return Err(unexpected_keyword("Vehicle", &name, &valid));
            };
            (field.set)(&mut vehicle, real(field.name, &value)?);
            if let Some(flag) = given.get_mut(index) {
                *flag = true;
            }
        }
        if require_all {
            if let Some((field, _)) = FIELDS
                .iter()
                .zip(given)
                .find(|(f, g)| !g && !OPTIONAL.contains(&f.name))
            {
                return Err(missing_keyword("Vehicle", field.name));
            }
        }
        vehicle.validate().map_err(core_error)?;
        Ok(Self { inner: vehicle })
    }
}

#[pymethods]
impl PyVehicle {
    /// Vehicle(*, mass_kg, yaw_inertia_kgm2, ..., wheel_radius_m)
    ///
    /// Every field is a required keyword argument, except the actuator
    /// dynamics (`steering_delay_s`, `steering_time_constant_s`,
    /// `steering_natural_frequency_radps`, `steering_damping_ratio`,
    /// `brake_time_constant_s`), which default to the preset's.
    #[new]
    #[pyo3(signature = (**fields))]
    fn new(fields: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        Self::with_keywords(Vehicle::passenger_car(), fields, true)
    }

    /// The documented preset: a mid-size MPV modelled on the Renault Espace V
    /// (the paper's test car); see the Rust docs of `Vehicle::passenger_car`.
    #[staticmethod]
    fn passenger_car() -> Self {
        Self {
            inner: Vehicle::passenger_car(),
        }
    }

    /// A validated copy with the given fields changed.
    #[pyo3(signature = (**changes))]
    fn replace(&self, changes: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        Self::with_keywords(self.inner, changes, false)
    }

    /// Reads a vehicle from a TOML file that names every field exactly once.
    #[staticmethod]
    fn from_toml(#[pyo3(from_py_with = path_arg)] path: PathBuf) -> PyResult<Self> {
        let vehicle: Vehicle = load_toml(&path)?;
        vehicle
            .validate()
            .map_err(|e| core_error_in(e, Some(&path)))?;
        Ok(Self { inner: vehicle })
    }

    /// Writes the vehicle to a TOML file (every field; `from_toml` reads it back
    /// bit for bit).
    fn to_toml(&self, #[pyo3(from_py_with = path_arg)] path: PathBuf) -> PyResult<()> {
        save_toml(
            &path,
            "# aes vehicle parameters (SI units, ISO 8855 axes)",
            &self.inner,
        )
    }

    /// The fields as a dict (`Vehicle(**v.to_dict()) == v`).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for field in &FIELDS {
            dict.set_item(field.name, (field.get)(&self.inner))?;
        }
        Ok(dict)
    }

    /// Pickle support: `Vehicle.__new__(**self.to_dict())` rebuilds (and
    /// re-validates) the value.
    fn __getnewargs_ex__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyTuple>, Bound<'py, PyDict>)> {
        Ok((PyTuple::empty(py), self.to_dict(py)?))
    }

    fn __repr__(&self) -> String {
        let body: Vec<String> = FIELDS
            .iter()
            .map(|f| format!("{}={}", f.name, float_repr((f.get)(&self.inner))))
            .collect();
        format!("Vehicle({})", body.join(", "))
    }

    /// Wheelbase l = a + b, m.
    #[getter]
    fn wheelbase_m(&self) -> f64 {
        self.inner.wheelbase_m()
    }

    /// Rear overhang: rear axle to rear bumper, m.
    #[getter]
    fn rear_overhang_m(&self) -> f64 {
        self.inner.rear_overhang_m()
    }

    /// Front bumper ahead of the centre of gravity, m (> 0).
    #[getter]
    fn cog_to_front_bumper_m(&self) -> f64 {
        self.inner.cog_to_front_bumper_m()
    }

    /// Rear bumper relative to the centre of gravity along x, m (< 0).
    #[getter]
    fn cog_to_rear_bumper_m(&self) -> f64 {
        self.inner.cog_to_rear_bumper_m()
    }

    /// Static normal load on the front axle m·g·b/l, N.
    #[getter]
    fn static_front_axle_load_n(&self) -> f64 {
        self.inner.static_front_axle_load_n()
    }

    /// Static normal load on the rear axle m·g·a/l, N.
    #[getter]
    fn static_rear_axle_load_n(&self) -> f64 {
        self.inner.static_rear_axle_load_n()
    }

    /// Understeer gradient K_us = (m/l)·(b/C_f − a/C_r), rad per m/s².
    #[getter]
    fn understeer_gradient_rad_per_mps2(&self) -> f64 {
        self.inner.understeer_gradient_rad_per_mps2()
    }

    /// Total mass m, kg.
    #[getter]
    fn mass_kg(&self) -> f64 {
        self.inner.mass_kg
    }

    /// Yaw moment of inertia I_zz about the centre of gravity, kg·m².
    #[getter]
    fn yaw_inertia_kgm2(&self) -> f64 {
        self.inner.yaw_inertia_kgm2
    }

    /// Distance a from the centre of gravity to the front axle, m.
    #[getter]
    fn cog_to_front_axle_m(&self) -> f64 {
        self.inner.cog_to_front_axle_m
    }

    /// Distance b from the centre of gravity to the rear axle, m.
    #[getter]
    fn cog_to_rear_axle_m(&self) -> f64 {
        self.inner.cog_to_rear_axle_m
    }

    /// Height h_cog of the centre of gravity above the ground, m.
    #[getter]
    fn cog_height_m(&self) -> f64 {
        self.inner.cog_height_m
    }

    /// Track width w (front and rear), m.
    #[getter]
    fn track_width_m(&self) -> f64 {
        self.inner.track_width_m
    }

    /// Front-axle cornering stiffness C_f (both tyres, positive magnitude), N/rad.
    #[getter]
    fn cornering_stiffness_front_n_per_rad(&self) -> f64 {
        self.inner.cornering_stiffness_front_n_per_rad
    }

    /// Rear-axle cornering stiffness C_r (both tyres, positive magnitude), N/rad.
    #[getter]
    fn cornering_stiffness_rear_n_per_rad(&self) -> f64 {
        self.inner.cornering_stiffness_rear_n_per_rad
    }

    /// Largest road-wheel steering angle δ_max the AES may command, rad.
    #[getter]
    fn max_road_wheel_angle_rad(&self) -> f64 {
        self.inner.max_road_wheel_angle_rad
    }

    /// Largest road-wheel steering rate of the actuator, rad/s.
    #[getter]
    fn max_road_wheel_rate_radps(&self) -> f64 {
        self.inner.max_road_wheel_rate_radps
    }

    /// Steering-wheel angle per road-wheel angle, dimensionless.
    #[getter]
    fn steering_ratio(&self) -> f64 {
        self.inner.steering_ratio
    }

    /// Body length (bumper to bumper), m.
    #[getter]
    fn length_m(&self) -> f64 {
        self.inner.length_m
    }

    /// Body width (without mirrors), m.
    #[getter]
    fn width_m(&self) -> f64 {
        self.inner.width_m
    }

    /// Front overhang: front axle to front bumper, m.
    #[getter]
    fn front_overhang_m(&self) -> f64 {
        self.inner.front_overhang_m
    }

    /// Largest brake force one wheel's actuator can apply, N.
    #[getter]
    fn max_brake_force_per_wheel_n(&self) -> f64 {
        self.inner.max_brake_force_per_wheel_n
    }

    /// Tyre rolling radius, m.
    #[getter]
    fn wheel_radius_m(&self) -> f64 {
        self.inner.wheel_radius_m
    }

    /// Steering setpoint transport delay T_d, s.
    #[getter]
    fn steering_delay_s(&self) -> f64 {
        self.inner.steering_delay_s
    }

    /// Time constant of the first-order steering servo, s.
    #[getter]
    fn steering_time_constant_s(&self) -> f64 {
        self.inner.steering_time_constant_s
    }

    /// Natural frequency ω_n of the second-order steering servo, rad/s (0: first order).
    #[getter]
    fn steering_natural_frequency_radps(&self) -> f64 {
        self.inner.steering_natural_frequency_radps
    }

    /// Damping ratio ζ of the second-order steering servo.
    #[getter]
    fn steering_damping_ratio(&self) -> f64 {
        self.inner.steering_damping_ratio
    }

    /// Time constant of the brake actuator lag, s.
    #[getter]
    fn brake_time_constant_s(&self) -> f64 {
        self.inner.brake_time_constant_s
    }

    /// Equivalent dead time of the steering system T_d + τ_eq, s (τ_eq: the
    /// servo's ramp-following lag, τ or 2ζ/ω_n).
    #[getter]
    fn steering_equivalent_lag_s(&self) -> f64 {
        self.inner.steering_equivalent_lag_s()
    }
}

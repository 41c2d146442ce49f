//! `aes.capabilities`: capability estimation (paper §IV-A), binding of
//! [`aes_core::capability`].

use aes_core::capability::{
    estimate_capabilities, Capabilities, CapabilityInput, Scenario, ScenarioCapability,
};
use aes_core::{Tuning, Vehicle};
use pyo3::prelude::*;

use crate::config::Arg;
use crate::convert;
use crate::error::{core_error, input_error};
use crate::record::py_record;

py_record! {
    /// The capability of one scenario of the paper's Table I.
    #[pyclass(name = "ScenarioCapability", module = "aes._core", frozen)]
    #[derive(Clone)]
    pub struct PyScenarioCapability {
        pub inner: ScenarioCapability,
    }
    name = "ScenarioCapability";
    fields(s, py) {
        /// The paper's scenario number, 1…6.
        number: u8 = s.inner.scenario.number();
        /// Longitudinal pre-braking before the evasion (scenarios 1–3).
        pre_braking: bool = s.inner.scenario.pre_braking();
        /// Lateral motion by steering (scenarios 1, 3, 4, 6).
        steering: bool = s.inner.scenario.steering();
        /// Lateral motion by differential braking (scenarios 2, 3, 5, 6).
        differential_braking: bool = s.inner.scenario.differential_braking();
        /// Pre-braking deceleration a_x,min, m/s² (≤ 0; 0 without pre-braking).
        decel_mps2: f64 = s.inner.decel_mps2;
        /// Speed after pre-braking (at t1), m/s; the input speed without.
        speed_mps: f64 = s.inner.speed_mps;
        /// ρ_max = min(ρ_steering + ρ_diff, ρ_fric, ρ_threshold), 1/m (≥ 0).
        max_curvature_per_m: f64 = s.inner.max_curvature_per_m;
    }
    hidden {
        /// ρ̇_max, 1/(m·s) (the tuning constant).
        max_curvature_rate_per_m_s: f64 = s.inner.max_curvature_rate_per_m_s;
        /// Steady-state steering curvature ρ_max,steering at `speed_mps`, 1/m (0
        /// when the scenario does not steer).
        curvature_steering_per_m: f64 = s.inner.curvature_steering_per_m;
        /// Steady-state differential-braking curvature ρ_max,diff at `speed_mps`,
        /// 1/m (0 without differential braking).
        curvature_differential_per_m: f64 = s.inner.curvature_differential_per_m;
        /// Friction limit ρ_max,fric = min(μ_f, μ_r)·g / v², 1/m.
        curvature_friction_per_m: f64 = s.inner.curvature_friction_per_m;
        /// Threshold limit ρ_max,threshold = a_y,threshold(v) / v², 1/m.
        curvature_threshold_per_m: f64 = s.inner.curvature_threshold_per_m;
    }
    methods {}
}

py_record! {
    /// Capabilities of all six scenarios.
    #[pyclass(name = "Capabilities", module = "aes._core", frozen)]
    pub struct PyCapabilities {
        pub inner: Capabilities,
    }
    name = "Capabilities";
    fields(s, py) {
        /// a_x,min, the largest deceleration, m/s² (≤ 0).
        max_decel_mps2: f64 = s.inner.max_decel_mps2;
        /// Front axle normal load at the measured a_x, N.
        front_axle_load_n: f64 = s.inner.front_axle_load_n;
        /// Rear axle normal load at the measured a_x, N.
        rear_axle_load_n: f64 = s.inner.rear_axle_load_n;
    }
    hidden {
        /// The six scenarios in the paper's table order (numbers 1…6).
        scenarios: Vec<PyScenarioCapability> = s
            .inner
            .scenarios
            .iter()
            .map(|c| PyScenarioCapability { inner: *c })
            .collect();
    }
    methods {
        /// The scenario with the paper's number (1…6).
        fn scenario(
            &self,
            #[gen_stub(override_type(type_repr = "int", imports = ()))] number: &Bound<'_, PyAny>,
        ) -> PyResult<PyScenarioCapability> {
            let n = convert::integer("number", number, 1, 6)?;
            let scenario = u8::try_from(n)
                .ok()
                .and_then(|n| Scenario::from_number(n).ok())
                .ok_or_else(|| input_error("number", "must be an integer in [1, 6]", None))?;
            Ok(PyScenarioCapability {
                inner: *self.inner.get(scenario),
            })
        }

        fn __len__(&self) -> usize {
            self.inner.scenarios.len()
        }
    }
}

/// The vehicle's braking and turning capabilities now (paper §IV-A).
///
/// Args:
///     speed_mps: longitudinal speed v_x,0, in [0, 100] m/s.
///     accel_x_mps2: measured longitudinal acceleration (negative braking).
///     mu_front, mu_rear: tyre-road friction coefficients, in [0, 2].
///     brake_effectiveness_front, brake_effectiveness_rear: S_f, S_r in [0, 1].
///
/// Raises:
///     InputError: an argument that is non-finite or out of range (named).
///     TypeError: an argument of the wrong type (named).
#[pyo3_stub_gen::derive::gen_stub_pyfunction]
#[pyfunction]
#[pyo3(signature = (
    vehicle,
    tuning,
    *,
    speed_mps,
    accel_x_mps2 = 0.0,
    mu_front = 1.0,
    mu_rear = 1.0,
    brake_effectiveness_front = 1.0,
    brake_effectiveness_rear = 1.0,
))]
#[allow(clippy::too_many_arguments)]
pub fn capabilities(
    vehicle: Arg<Vehicle>,
    tuning: Arg<Tuning>,
    #[pyo3(from_py_with = convert::speed_mps)] speed_mps: f64,
    #[pyo3(from_py_with = convert::accel_x_mps2)] accel_x_mps2: f64,
    #[pyo3(from_py_with = convert::mu_front)] mu_front: f64,
    #[pyo3(from_py_with = convert::mu_rear)] mu_rear: f64,
    #[pyo3(from_py_with = convert::brake_effectiveness_front)] brake_effectiveness_front: f64,
    #[pyo3(from_py_with = convert::brake_effectiveness_rear)] brake_effectiveness_rear: f64,
) -> PyResult<PyCapabilities> {
    let input = CapabilityInput {
        speed_mps,
        accel_x_mps2,
        mu_front,
        mu_rear,
        brake_effectiveness_front,
        brake_effectiveness_rear,
    };
    let inner = estimate_capabilities(&vehicle, &tuning, &input).map_err(core_error)?;
    Ok(PyCapabilities { inner })
}

//! Vehicle parameters (validated once, immutable afterwards).
//!
//! Conventions: SI units, ISO 8855 axes (x forward, y left, z up, positive yaw
//! to the left). Cornering stiffnesses are **positive per-axle magnitudes**
//! (`F_y = C·α` with the slip angle α positive when the tyre force points
//! left). The paper's motion-control section uses negative stiffnesses; see
//! `docs/paper-notes.md`.
//!
//! The vehicle reference point is the centre of gravity projected onto the
//! ground; every path, pose and error in the core refers to it.

use serde::{Deserialize, Serialize};

use crate::error::{check_range, AesError};
use crate::math::GRAVITY_MPS2;

/// Plausibility bound of [`Vehicle::max_brake_force_per_wheel_n`], N.
///
/// Far above any real actuator (a passenger car's wheel brake gives about
/// 10 kN, a heavy truck's well under 100 kN) and above the largest tyre
/// force any accepted vehicle can transmit (μ·m·g ≈ 1.2e6 N for the largest
/// mass of 1e5 kg at μ = 1.2, all on one wheel), so it never caps a real
/// car; it only keeps absurd values such as 1e300 N, whose torques and
/// moments overflow, out of the core.
pub const MAX_BRAKE_FORCE_PER_WHEEL_N: f64 = 1.0e7;

/// Physical parameters of the ego vehicle.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Vehicle {
    /// Total mass m, kg.
    pub mass_kg: f64,
    /// Yaw moment of inertia I_zz about the centre of gravity, kg·m².
    pub yaw_inertia_kgm2: f64,
    /// Distance a from the centre of gravity to the front axle, m.
    pub cog_to_front_axle_m: f64,
    /// Distance b from the centre of gravity to the rear axle, m.
    pub cog_to_rear_axle_m: f64,
    /// Height h_cog of the centre of gravity above the ground, m.
    pub cog_height_m: f64,
    /// Track width t_w (the paper's w), m; the same front and rear.
    pub track_width_m: f64,
    /// Front-axle cornering stiffness C_f (both tyres), N/rad, > 0.
    pub cornering_stiffness_front_n_per_rad: f64,
    /// Rear-axle cornering stiffness C_r (both tyres), N/rad, > 0.
    pub cornering_stiffness_rear_n_per_rad: f64,
    /// Largest road-wheel (ground) steering angle δ_max the AES may command, rad.
    pub max_road_wheel_angle_rad: f64,
    /// Largest road-wheel steering rate of the actuator, rad/s.
    pub max_road_wheel_rate_radps: f64,
    /// Steering-wheel angle per road-wheel angle, dimensionless.
    pub steering_ratio: f64,
    /// Body length (bumper to bumper), m, in (0, 100] and at least
    /// wheelbase + `front_overhang_m`.
    pub length_m: f64,
    /// Body width (without mirrors), m, in [0.3, 5] and at least
    /// `track_width_m` (the wheels are inside the body).
    pub width_m: f64,
    /// Front overhang: front axle to front bumper, m, in [0, 20].
    pub front_overhang_m: f64,
    /// Largest brake force one wheel's actuator can apply, N, in
    /// [1, [`MAX_BRAKE_FORCE_PER_WHEEL_N`] = 1e7].
    pub max_brake_force_per_wheel_n: f64,
    /// Tyre rolling radius, m (brake torque = force × radius).
    pub wheel_radius_m: f64,
    /// Transport delay T_d of the steering request (bus and EPS ECU cycles)
    /// before the servo starts to act on it, s, in [0, 0.5]. The motion
    /// controller compensates it by predicting the error state T_d ahead.
    /// Default 0 (older files without the field read as the preset).
    #[serde(default = "defaults::steering_delay_s")]
    pub steering_delay_s: f64,
    /// Time constant τ_δ of the first-order steering servo
    /// δ̇ = (δ_c − δ)/τ_δ, s, in [0.001, 2]; not used when
    /// `steering_natural_frequency_radps` is set (> 0). Default 0.1 s.
    #[serde(default = "defaults::steering_time_constant_s")]
    pub steering_time_constant_s: f64,
    /// Natural frequency ω_n of a second-order steering position servo
    /// δ/δ_c = ω_n²/(s² + 2ζω_n s + ω_n²), rad/s: 0 (the default) selects the
    /// first-order servo `steering_time_constant_s`; otherwise in [1, 200].
    #[serde(default = "defaults::steering_natural_frequency_radps")]
    pub steering_natural_frequency_radps: f64,
    /// Damping ratio ζ of the second-order steering servo, in [0.1, 5]
    /// (used only with `steering_natural_frequency_radps` > 0). Default 0.7.
    #[serde(default = "defaults::steering_damping_ratio")]
    pub steering_damping_ratio: f64,
    /// Time constant τ_b of the first-order brake actuator lag (pressure
    /// build-up), s, in [0.001, 2]. Default 0.05 s.
    #[serde(default = "defaults::brake_time_constant_s")]
    pub brake_time_constant_s: f64,
}

/// Defaults of the actuator-dynamics fields (those of
/// [`Vehicle::passenger_car`]), so that a vehicle file written before they
/// existed still reads as before.
mod defaults {
    pub(super) const fn steering_delay_s() -> f64 {
        0.0
    }
    pub(super) const fn steering_time_constant_s() -> f64 {
        0.1
    }
    pub(super) const fn steering_natural_frequency_radps() -> f64 {
        0.0
    }
    pub(super) const fn steering_damping_ratio() -> f64 {
        0.7
    }
    pub(super) const fn brake_time_constant_s() -> f64 {
        0.05
    }
}

impl Vehicle {
    /// A mid-size MPV modelled on the Renault Espace V, the paper's test car.
    ///
    /// Sources and assumptions:
    /// - length 4.857 m, width 1.888 m, wheelbase 2.884 m, front track
    ///   1.630 m: Renault's published dimensions of the Espace V (2015).
    /// - mass 1800 kg: kerb mass of about 1.7 t plus driver and test equipment.
    /// - 58 % of the static load on the front axle (front-wheel-drive MPV,
    ///   assumed), which puts the centre of gravity b = 0.58·l = 1.673 m ahead
    ///   of the rear axle.
    /// - h_cog 0.65 m, I_zz ≈ m·a·b = 3650 kg·m² (the usual estimate for a
    ///   passenger car), C_f 120 kN/rad and C_r 150 kN/rad (about 12 and 20 N/rad
    ///   per newton of axle load, typical of passenger-car tyres): these are
    ///   estimates, not measurements; they give an understeer gradient of
    ///   3.7 mrad per m/s² (2.1°/g), a mildly understeering car.
    /// - δ_max 0.55 rad, 0.7 rad/s road-wheel rate, steering ratio 15.5, 8 kN per
    ///   wheel brake force, 0.37 m rolling radius (235/55 R19): typical values.
    /// - actuators: a directly driven EPS position loop with no setpoint delay
    ///   and a first-order lag of 0.1 s, brakes with a 0.05 s lag (assumptions,
    ///   the simulator's default plant; a retrofitted steering-wheel setpoint
    ///   interface is slower, see the lane-change scenarios).
    #[must_use]
    pub const fn passenger_car() -> Self {
        Self {
            mass_kg: 1800.0,
            yaw_inertia_kgm2: 3650.0,
            cog_to_front_axle_m: 1.211,
            cog_to_rear_axle_m: 1.673,
            cog_height_m: 0.65,
            track_width_m: 1.63,
            cornering_stiffness_front_n_per_rad: 120_000.0,
            cornering_stiffness_rear_n_per_rad: 150_000.0,
            max_road_wheel_angle_rad: 0.55,
            max_road_wheel_rate_radps: 0.7,
            steering_ratio: 15.5,
            length_m: 4.857,
            width_m: 1.888,
            front_overhang_m: 0.95,
            max_brake_force_per_wheel_n: 8000.0,
            wheel_radius_m: 0.37,
            steering_delay_s: defaults::steering_delay_s(),
            steering_time_constant_s: defaults::steering_time_constant_s(),
            steering_natural_frequency_radps: defaults::steering_natural_frequency_radps(),
            steering_damping_ratio: defaults::steering_damping_ratio(),
            brake_time_constant_s: defaults::brake_time_constant_s(),
        }
    }

    /// Checks every field once; the core trusts a validated `Vehicle`.
    ///
    /// # Errors
    /// The first field that is non-finite, out of range or inconsistent.
    pub fn validate(&self) -> Result<(), AesError> {
        check_range(
            "mass_kg",
            self.mass_kg,
            1.0,
            1.0e5,
            "must be in [1, 1e5] kg",
        )?;
        check_range(
            "yaw_inertia_kgm2",
            self.yaw_inertia_kgm2,
            1.0,
            1.0e7,
            "must be in [1, 1e7] kg*m^2",
        )?;
        check_range(
            "cog_to_front_axle_m",
            self.cog_to_front_axle_m,
            0.05,
            20.0,
            "must be in [0.05, 20] m",
        )?;
        check_range(
            "cog_to_rear_axle_m",
            self.cog_to_rear_axle_m,
            0.05,
            20.0,
            "must be in [0.05, 20] m",
        )?;
        check_range(
            "cog_height_m",
            self.cog_height_m,
            0.0,
            5.0,
            "must be in [0, 5] m",
        )?;
        check_range(
            "track_width_m",
            self.track_width_m,
            0.3,
            5.0,
            "must be in [0.3, 5] m",
        )?;
        check_range(
            "cornering_stiffness_front_n_per_rad",
            self.cornering_stiffness_front_n_per_rad,
            1.0,
            1.0e8,
            "must be a positive magnitude in [1, 1e8] N/rad",
        )?;
        check_range(
            "cornering_stiffness_rear_n_per_rad",
            self.cornering_stiffness_rear_n_per_rad,
            1.0,
            1.0e8,
            "must be a positive magnitude in [1, 1e8] N/rad",
        )?;
        check_range(
            "max_road_wheel_angle_rad",
            self.max_road_wheel_angle_rad,
            1.0e-3,
            1.2,
            "must be in [0.001, 1.2] rad",
        )?;
        check_range(
            "max_road_wheel_rate_radps",
            self.max_road_wheel_rate_radps,
            1.0e-3,
            20.0,
            "must be in [0.001, 20] rad/s",
        )?;
        check_range(
            "steering_ratio",
            self.steering_ratio,
            1.0,
            100.0,
            "must be in [1, 100]",
        )?;
        check_range(
            "length_m",
            self.length_m,
            f64::MIN_POSITIVE,
            100.0,
            "must be in (0, 100] m",
        )?;
        check_range("width_m", self.width_m, 0.3, 5.0, "must be in [0.3, 5] m")?;
        check_range(
            "front_overhang_m",
            self.front_overhang_m,
            0.0,
            20.0,
            "must be in [0, 20] m",
        )?;
        check_range(
            "max_brake_force_per_wheel_n",
            self.max_brake_force_per_wheel_n,
            1.0,
            MAX_BRAKE_FORCE_PER_WHEEL_N,
            "must be in [1, 1e7] N",
        )?;
        check_range(
            "wheel_radius_m",
            self.wheel_radius_m,
            0.05,
            2.0,
            "must be in [0.05, 2] m",
        )?;
        check_range(
            "steering_delay_s",
            self.steering_delay_s,
            0.0,
            0.5,
            "must be in [0, 0.5] s",
        )?;
        check_range(
            "steering_time_constant_s",
            self.steering_time_constant_s,
            1.0e-3,
            2.0,
            "must be in [0.001, 2] s",
        )?;
        if self.steering_natural_frequency_radps != 0.0 {
            check_range(
                "steering_natural_frequency_radps",
                self.steering_natural_frequency_radps,
                1.0,
                200.0,
                "must be 0 (first-order servo) or in [1, 200] rad/s",
            )?;
        }
        check_range(
            "steering_damping_ratio",
            self.steering_damping_ratio,
            0.1,
            5.0,
            "must be in [0.1, 5]",
        )?;
        check_range(
            "brake_time_constant_s",
            self.brake_time_constant_s,
            1.0e-3,
            2.0,
            "must be in [0.001, 2] s",
        )?;
        if self.width_m < self.track_width_m {
            return Err(AesError::Inconsistent {
                field: "width_m",
                expected: "must be >= track_width_m (the wheels are inside the body)",
            });
        }
        if self.rear_overhang_m() < 0.0 {
            return Err(AesError::Inconsistent {
                field: "length_m",
                expected: "must be >= wheelbase + front_overhang_m",
            });
        }
        if self.cog_height_m >= self.wheelbase_m() {
            return Err(AesError::Inconsistent {
                field: "cog_height_m",
                expected: "must be below the wheelbase (else the car tips over under braking)",
            });
        }
        Ok(())
    }

    /// Wheelbase l = a + b, m.
    #[must_use]
    pub fn wheelbase_m(&self) -> f64 {
        self.cog_to_front_axle_m + self.cog_to_rear_axle_m
    }

    /// Rear overhang: rear axle to rear bumper, m.
    #[must_use]
    pub fn rear_overhang_m(&self) -> f64 {
        self.length_m - self.wheelbase_m() - self.front_overhang_m
    }

    /// Longitudinal position of the front bumper relative to the CoG, m (> 0).
    #[must_use]
    pub fn cog_to_front_bumper_m(&self) -> f64 {
        self.cog_to_front_axle_m + self.front_overhang_m
    }

    /// Longitudinal position of the rear bumper relative to the CoG, m (< 0).
    #[must_use]
    pub fn cog_to_rear_bumper_m(&self) -> f64 {
        self.cog_to_front_bumper_m() - self.length_m
    }

    /// Centre of the body rectangle relative to the CoG along x, m.
    #[must_use]
    pub fn body_center_offset_m(&self) -> f64 {
        0.5 * (self.cog_to_front_bumper_m() + self.cog_to_rear_bumper_m())
    }

    /// Static normal load on the front axle, N: m·g·b/l.
    #[must_use]
    pub fn static_front_axle_load_n(&self) -> f64 {
        self.mass_kg * GRAVITY_MPS2 * self.cog_to_rear_axle_m / self.wheelbase_m()
    }

    /// Static normal load on the rear axle, N: m·g·a/l.
    #[must_use]
    pub fn static_rear_axle_load_n(&self) -> f64 {
        self.mass_kg * GRAVITY_MPS2 * self.cog_to_front_axle_m / self.wheelbase_m()
    }

    /// Understeer gradient K_us = (m/l)·(b/C_f − a/C_r), rad per m/s².
    ///
    /// Steady state of the linear single-track model: δ = l·ρ + K_us·v²·ρ.
    /// Positive for an understeering car.
    #[must_use]
    pub fn understeer_gradient_rad_per_mps2(&self) -> f64 {
        self.mass_kg / self.wheelbase_m()
            * (self.cog_to_rear_axle_m / self.cornering_stiffness_front_n_per_rad
                - self.cog_to_front_axle_m / self.cornering_stiffness_rear_n_per_rad)
    }
}

impl Vehicle {
    /// Whether the steering servo is the second-order one
    /// (`steering_natural_frequency_radps` > 0).
    #[must_use]
    pub fn has_second_order_steering_servo(&self) -> bool {
        self.steering_natural_frequency_radps > 0.0
    }

    /// Ramp-following lag of the steering servo alone, s: τ_δ for the
    /// first-order servo, 2ζ/ω_n for the second-order one.
    ///
    /// Derivation: for a ramp request r(t) = ṙ·t the steady error of
    /// H(s) = 1/(1 + τs) is ṙ·τ, and of H(s) = ω_n²/(s² + 2ζω_n s + ω_n²) it is
    /// ṙ·2ζ/ω_n (final value of (1 − H(s))·ṙ/s²): after the transient the
    /// servo follows a ramp exactly that much later. It is also the first
    /// moment (mean delay) of either servo's impulse response.
    #[must_use]
    pub fn steering_servo_lag_s(&self) -> f64 {
        if self.has_second_order_steering_servo() {
            2.0 * self.steering_damping_ratio / self.steering_natural_frequency_radps
        } else {
            self.steering_time_constant_s
        }
    }

    /// Peak of the servo's rate, per unit of the requested rate, when the
    /// lead-compensated request δ_c = δ_des + τ_eq·δ̇_des starts a ramp of
    /// δ_des (dimensionless, ≥ 1): the road-wheel rate the actuator must give
    /// to follow a planned curvature ramp.
    ///
    /// Derivation: the servo's rate is ṙ·(s(t) + τ_eq·h(t)) with s and h the
    /// step and impulse responses. First order: 1 − e^(−t/τ) + e^(−t/τ) = 1.
    /// Second order, in x = ω_n·t with β = √|1 − ζ²|:
    /// f(x) = 1 − e^(−ζx)·(cos βx − (ζ/β)·sin βx) (ζ < 1; cosh/sinh for ζ > 1,
    /// 1 − e^(−x)(1 − x) for ζ = 1), whose first maximum solves
    /// 2ζ·cos βx + ((1 − 2ζ²)/β)·sin βx = 0. E.g. 1.21 at ζ = 0.7, 1.135 at
    /// ζ = 1.
    #[must_use]
    pub fn steering_servo_rate_overshoot(&self) -> f64 {
        if !self.has_second_order_steering_servo() {
            return 1.0;
        }
        let z = self.steering_damping_ratio;
        let e = |x: f64| libm::exp(-z * x);
        let peak = if (z - 1.0).abs() < 1.0e-9 {
            // f(x) = 1 − e^(−x)(1 − x), maximum at x = 2.
            1.0 + libm::exp(-2.0)
        } else if z < 1.0 {
            let beta = libm::sqrt(1.0 - z * z);
            // 2ζ cos θ + c sin θ = ρ cos(θ − φ), φ = atan2(c, 2ζ): zero at θ = π/2 + φ.
            let phi = libm::atan2((1.0 - 2.0 * z * z) / beta, 2.0 * z);
            let theta = core::f64::consts::FRAC_PI_2 + phi;
            let x = theta / beta;
            1.0 - e(x) * (libm::cos(theta) - z / beta * libm::sin(theta))
        } else {
            let beta = libm::sqrt(z * z - 1.0);
            // 2ζ cosh θ + ((1 − 2ζ²)/β) sinh θ = 0: tanh θ = 2ζβ/(2ζ² − 1) < 1.
            let theta = libm::atanh(2.0 * z * beta / (2.0 * z * z - 1.0));
            let x = theta / beta;
            1.0 - e(x) * (libm::cosh(theta) - z / beta * libm::sinh(theta))
        };
        if peak.is_finite() {
            peak.max(1.0)
        } else {
            1.0
        }
    }

    /// Equivalent dead time of the whole steering system, s: the setpoint
    /// delay plus the servo's ramp-following lag, T_d + τ_eq. A ramped
    /// curvature request is realised that much later (`docs/paper-notes.md`,
    /// "The self-model of the actuators").
    #[must_use]
    pub fn steering_equivalent_lag_s(&self) -> f64 {
        self.steering_delay_s + self.steering_servo_lag_s()
    }
}

impl Default for Vehicle {
    fn default() -> Self {
        Self::passenger_car()
    }
}

#[cfg(test)]
#[allow(clippy::arithmetic_side_effects)]
mod tests {
    use super::*;

    #[test]
    fn preset_is_valid_and_understeers() {
        let v = Vehicle::passenger_car();
        v.validate().unwrap();
        assert!(v.understeer_gradient_rad_per_mps2() > 0.0);
        let total = v.static_front_axle_load_n() + v.static_rear_axle_load_n();
        assert!((total - v.mass_kg * GRAVITY_MPS2).abs() < 1e-6);
        assert!((v.static_front_axle_load_n() / total - 0.58).abs() < 1e-3);
        assert!(v.rear_overhang_m() > 0.0);
    }

    #[test]
    fn bad_fields_are_named() {
        let mut v = Vehicle::passenger_car();
        v.mass_kg = -3.0;
        assert_eq!(v.validate().unwrap_err().field(), "mass_kg");
        let mut v = Vehicle::passenger_car();
        v.cornering_stiffness_rear_n_per_rad = f64::NAN;
        assert_eq!(
            v.validate().unwrap_err().field(),
            "cornering_stiffness_rear_n_per_rad"
        );
        let mut v = Vehicle::passenger_car();
        v.length_m = 3.0;
        assert_eq!(v.validate().unwrap_err().field(), "length_m");
        for (name, set) in [
            (
                "steering_delay_s",
                (|v, x| v.steering_delay_s = x) as fn(&mut Vehicle, f64),
            ),
            ("steering_time_constant_s", |v, x| {
                v.steering_time_constant_s = x
            }),
            ("steering_natural_frequency_radps", |v, x| {
                v.steering_natural_frequency_radps = x;
            }),
            ("steering_damping_ratio", |v, x| {
                v.steering_damping_ratio = x
            }),
            ("brake_time_constant_s", |v, x| v.brake_time_constant_s = x),
        ] {
            for bad in [f64::NAN, -0.5, 0.6 * 1.0e3] {
                let mut v = Vehicle::passenger_car();
                set(&mut v, bad);
                assert_eq!(v.validate().unwrap_err().field(), name, "{bad}");
            }
        }
        let mut v = Vehicle::passenger_car();
        v.steering_natural_frequency_radps = 0.5;
        assert_eq!(
            v.validate().unwrap_err().field(),
            "steering_natural_frequency_radps"
        );
    }

    #[test]
    fn an_implausible_brake_force_is_refused_naming_the_field() {
        for bad in [1.0e300, f64::MAX, 1.0001e7, 0.5, 0.0, -1.0, f64::INFINITY] {
            let mut v = Vehicle::passenger_car();
            v.max_brake_force_per_wheel_n = bad;
            let err = v.validate().unwrap_err();
            assert_eq!(err.field(), "max_brake_force_per_wheel_n", "{bad}");
        }
        for fine in [1.0, 8000.0, MAX_BRAKE_FORCE_PER_WHEEL_N] {
            let mut v = Vehicle::passenger_car();
            v.max_brake_force_per_wheel_n = fine;
            v.validate().unwrap();
        }
    }

    #[test]
    fn an_implausible_length_or_overhang_is_refused_naming_the_field() {
        for (name, set) in [
            ("length_m", (|v, x| v.length_m = x) as fn(&mut Vehicle, f64)),
            ("front_overhang_m", |v, x| v.front_overhang_m = x),
        ] {
            for bad in [1.0e300, 1.0e6, 100.5] {
                let mut v = Vehicle::passenger_car();
                set(&mut v, bad);
                assert_eq!(v.validate().unwrap_err().field(), name, "{bad}");
            }
        }
        let mut v = Vehicle::passenger_car();
        v.length_m = 100.0;
        v.front_overhang_m = 20.0;
        v.validate().unwrap();
    }

    #[test]
    fn a_body_narrower_than_the_track_is_refused_naming_both_fields() {
        let mut v = Vehicle::passenger_car();
        v.width_m = 1.0;
        let err = v.validate().unwrap_err();
        assert_eq!(err.field(), "width_m");
        let AesError::Inconsistent { expected, .. } = err else {
            panic!("{err:?}");
        };
        assert!(expected.contains("track_width_m"), "{expected}");
        // Equal is the limit and is accepted.
        v.width_m = v.track_width_m;
        v.validate().unwrap();
    }

    #[test]
    fn rate_overshoot_is_the_peak_of_the_compensated_ramp_response() {
        let mut v = Vehicle::passenger_car();
        assert_eq!(v.steering_servo_rate_overshoot(), 1.0);
        for (wn, z) in [
            (8.0, 0.7),
            (12.0, 0.4),
            (10.0, 1.0),
            (15.0, 1.8),
            (9.0, 0.999_999),
        ] {
            v.steering_natural_frequency_radps = wn;
            v.steering_damping_ratio = z;
            // Simulate the servo on the compensated ramp request r + τ_eq·ṙ.
            let tau = v.steering_servo_lag_s();
            let (rate, dt) = (1.0, 1.0e-5);
            let (mut d, mut dd, mut peak) = (0.0_f64, 0.0_f64, 0.0_f64);
            for k in 0..300_000 {
                let r = rate * (f64::from(k) * dt + tau);
                let acc = wn * wn * (r - d) - 2.0 * z * wn * dd;
                dd += acc * dt;
                d += dd * dt;
                peak = peak.max(dd);
            }
            let p = v.steering_servo_rate_overshoot();
            assert!((p - peak / rate).abs() < 2e-3, "{wn} {z}: {p} vs {peak}");
        }
    }

    #[test]
    fn steering_lag_is_the_ramp_following_lag_of_the_servo() {
        let mut v = Vehicle::passenger_car();
        assert!(!v.has_second_order_steering_servo());
        assert_eq!(v.steering_equivalent_lag_s(), 0.1);
        v.steering_delay_s = 0.1;
        v.steering_natural_frequency_radps = 8.0;
        v.steering_damping_ratio = 0.7;
        v.validate().unwrap();
        // The lane-change car's identified steering system: 0.1 + 1.4/8 s.
        assert!((v.steering_equivalent_lag_s() - 0.275).abs() < 1e-12);
        // Ramp error of the second-order servo by simulation: after the
        // transient, r(t) − δ(t) → ṙ·2ζ/ω_n.
        let (wn, z, rate, dt) = (8.0, 0.7, 0.3, 1.0e-4);
        let (mut d, mut dd) = (0.0_f64, 0.0_f64);
        let steps = 60_000;
        for k in 0..steps {
            let r = rate * f64::from(k) * dt;
            let acc = wn * wn * (r - d) - 2.0 * z * wn * dd;
            dd += acc * dt;
            d += dd * dt;
        }
        let r_end = rate * f64::from(steps) * dt;
        let lag = (r_end - d) / rate;
        assert!((lag - v.steering_servo_lag_s()).abs() < 2e-3, "{lag}");
    }
}

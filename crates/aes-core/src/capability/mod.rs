//! Capability estimation (paper §IV-A): how hard the vehicle can brake and
//! turn right now, for the six scenarios of the paper's Table I.
//!
//! Every equation is a public function so that tests (and the Python
//! bindings) can check it on its own. All of them are derived from the
//! linear single-track model with **positive** per-axle cornering
//! stiffnesses C_f, C_r (`F_y = C·α`), a = CoG→front axle, b = CoG→rear
//! axle, l = a + b, h = CoG height, w = track width. Where they differ from
//! the paper, `docs/paper-notes.md` ("Capability estimation") has the
//! derivation:
//!
//! | quantity | implemented | paper |
//! |---|---|---|
//! | axle loads | F_n,f = m(g·b − h·a_x)/l, F_n,r = m(g·a + h·a_x)/l | a and b swapped |
//! | a_x,min | fixed point of the load transfer at a_x,min (closed form) | measured a_x |
//! | ρ_steering | δ_max / (l + K_us·v²), K_us = (m/l)(b/C_f − a/C_r) | `+` in K_us, K_us·v²/g |
//! | ρ_diff | M_max(C_f+C_r) / (C_f C_r l² − m v²(a C_f − b C_r)) | no l², speed term sign flipped |
//! | M_max | inner wheels at μ·(F_n/2 − ΔF(a_y)), a_y of the resulting turn (fixed point) | w μ m g/4: static loads |
//! | ρ̇_max | min(tuning, δ̇_max/(l + K_us v²)) when steering alone; tuning otherwise | tuning constant |
//! | ρ_fric | per-axle friction circles with margin η and the differential braking's force ([`friction_circle`]) | μg/v², braking costs no lateral grip |
//!
//! Low or zero speed never divides by zero: the friction and threshold
//! curvatures use max(v, [`CURVATURE_SPEED_FLOOR_MPS`]), and the steering and
//! differential-braking curvatures are finite at v = 0 (the kinematic
//! δ_max/l and the standstill yaw-moment limit).
//!
//! The equations live in one file per family: [`braking`] (axle loads,
//! a_x,min, pre-braking), [`steering`] (steady-state steering curvature and
//! its rate), [`differential`] (yaw moment and curvature of differential
//! braking, lateral load transfer) and [`threshold`] (the friction and
//! threshold-table curvature limits). This module combines them per
//! scenario ([`estimate_capabilities`]) and re-exports every function, so
//! `aes_core::capability::axle_loads_n` and the like keep their paths.

pub mod braking;
pub mod differential;
pub mod friction_circle;
pub mod steering;
pub mod threshold;

pub use braking::{
    axle_loads_n, friction_limited_deceleration_mps2, max_deceleration_mps2,
    speed_after_prebraking_mps,
};
pub use differential::{
    differential_braking_curvature_per_m, differential_braking_yaw_moment_nm,
    differential_braking_yaw_moment_with_load_transfer_nm, inner_side_braking_yaw_moment_nm,
    lateral_load_transfer_n,
};
pub use friction_circle::{
    friction_circle_curvature_per_m, friction_circle_deceleration_reserve_mps2,
    friction_circle_lateral_accel_mps2,
};
pub use steering::{steering_curvature_per_m, steering_curvature_rate_per_m_s};
pub use threshold::{
    friction_curvature_per_m, threshold_curvature_per_m, CURVATURE_SPEED_FLOOR_MPS,
};

use crate::error::{check_finite, check_non_negative, check_range, AesError};
use crate::limits::{MAX_SPEED_MPS, SPEED_RANGE_EXPECTED};
use crate::math::GRAVITY_MPS2;
use crate::tuning::Tuning;
use crate::vehicle::Vehicle;

/// Smallest denominator of the steady-state curvature formulas, as a share
/// of its standstill value. An oversteering car (K_us < 0) has no steady
/// state at and above its critical speed √(−l/K_us); there the formulas are
/// evaluated with this floor (a large, finite curvature that the friction
/// limit then saturates).
pub const STEADY_STATE_DENOMINATOR_FLOOR: f64 = 0.1;

/// The six capability scenarios of the paper's Table I, in table order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Scenario {
    /// 1: pre-braking, then steering.
    PrebrakeSteering,
    /// 2: pre-braking, then differential braking.
    PrebrakeDifferential,
    /// 3: pre-braking, then steering and differential braking.
    PrebrakeCombined,
    /// 4: steering.
    Steering,
    /// 5: differential braking.
    Differential,
    /// 6: steering and differential braking.
    Combined,
}

impl Scenario {
    /// All scenarios in the paper's table order (numbers 1…6).
    pub const ALL: [Scenario; 6] = [
        Scenario::PrebrakeSteering,
        Scenario::PrebrakeDifferential,
        Scenario::PrebrakeCombined,
        Scenario::Steering,
        Scenario::Differential,
        Scenario::Combined,
    ];

    /// The paper's scenario number, 1…6.
    #[must_use]
    pub const fn number(self) -> u8 {
        match self {
            Self::PrebrakeSteering => 1,
            Self::PrebrakeDifferential => 2,
            Self::PrebrakeCombined => 3,
            Self::Steering => 4,
            Self::Differential => 5,
            Self::Combined => 6,
        }
    }

    /// The scenario with the paper's number `n`.
    ///
    /// # Errors
    /// [`AesError::OutOfRange`] naming `scenario` unless 1 ≤ n ≤ 6.
    pub const fn from_number(n: u8) -> Result<Self, AesError> {
        match n {
            1 => Ok(Self::PrebrakeSteering),
            2 => Ok(Self::PrebrakeDifferential),
            3 => Ok(Self::PrebrakeCombined),
            4 => Ok(Self::Steering),
            5 => Ok(Self::Differential),
            6 => Ok(Self::Combined),
            _ => Err(AesError::OutOfRange {
                field: "scenario",
                expected: "must be a scenario number in 1..=6",
            }),
        }
    }

    /// Longitudinal pre-braking before the evasion (scenarios 1–3).
    #[must_use]
    pub const fn pre_braking(self) -> bool {
        matches!(
            self,
            Self::PrebrakeSteering | Self::PrebrakeDifferential | Self::PrebrakeCombined
        )
    }

    /// Lateral motion by steering (scenarios 1, 3, 4, 6).
    #[must_use]
    pub const fn steering(self) -> bool {
        matches!(
            self,
            Self::PrebrakeSteering | Self::PrebrakeCombined | Self::Steering | Self::Combined
        )
    }

    /// Lateral motion by differential braking (scenarios 2, 3, 5, 6).
    #[must_use]
    pub const fn differential_braking(self) -> bool {
        matches!(
            self,
            Self::PrebrakeDifferential
                | Self::PrebrakeCombined
                | Self::Differential
                | Self::Combined
        )
    }

    /// Index into [`Capabilities::scenarios`] (number − 1).
    #[must_use]
    pub const fn index(self) -> usize {
        match self {
            Self::PrebrakeSteering => 0,
            Self::PrebrakeDifferential => 1,
            Self::PrebrakeCombined => 2,
            Self::Steering => 3,
            Self::Differential => 4,
            Self::Combined => 5,
        }
    }
}

/// The measured state the capabilities depend on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CapabilityInput {
    /// Longitudinal speed v_x,0, m/s (≥ 0).
    pub speed_mps: f64,
    /// Measured longitudinal acceleration a_x, m/s² (negative when braking).
    pub accel_x_mps2: f64,
    /// Friction coefficient μ_f of the front tyres (the lower of the two).
    pub mu_front: f64,
    /// Friction coefficient μ_r of the rear tyres (the lower of the two).
    pub mu_rear: f64,
    /// Brake effectiveness S_f of the front axle, 0 (failed) … 1 (nominal).
    pub brake_effectiveness_front: f64,
    /// Brake effectiveness S_r of the rear axle, 0 (failed) … 1 (nominal).
    pub brake_effectiveness_rear: f64,
}

impl CapabilityInput {
    /// Dry road, nominal brakes, constant speed.
    #[must_use]
    pub const fn nominal(speed_mps: f64) -> Self {
        Self {
            speed_mps,
            accel_x_mps2: 0.0,
            mu_front: 1.0,
            mu_rear: 1.0,
            brake_effectiveness_front: 1.0,
            brake_effectiveness_rear: 1.0,
        }
    }

    /// Checks every field.
    ///
    /// # Errors
    /// The first bad field: `speed_mps` (finite, in [0, 100] m/s),
    /// `accel_x_mps2` (finite, |a| ≤ 50 m/s²), `mu_front`/`mu_rear` (in
    /// [0, 2]), `brake_effectiveness_front`/`_rear` (in [0, 1]).
    pub fn validate(&self) -> Result<(), AesError> {
        check_non_negative("speed_mps", self.speed_mps)?;
        check_range(
            "speed_mps",
            self.speed_mps,
            0.0,
            MAX_SPEED_MPS,
            SPEED_RANGE_EXPECTED,
        )?;
        check_range(
            "accel_x_mps2",
            self.accel_x_mps2,
            -50.0,
            50.0,
            "must be in [-50, 50] m/s^2",
        )?;
        check_range("mu_front", self.mu_front, 0.0, 2.0, "must be in [0, 2]")?;
        check_range("mu_rear", self.mu_rear, 0.0, 2.0, "must be in [0, 2]")?;
        check_range(
            "brake_effectiveness_front",
            self.brake_effectiveness_front,
            0.0,
            1.0,
            "must be in [0, 1]",
        )?;
        check_range(
            "brake_effectiveness_rear",
            self.brake_effectiveness_rear,
            0.0,
            1.0,
            "must be in [0, 1]",
        )?;
        Ok(())
    }
}

/// The capability of one scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScenarioCapability {
    /// Which scenario.
    pub scenario: Scenario,
    /// Pre-braking deceleration a_x,min, m/s² (≤ 0; 0 without pre-braking).
    pub decel_mps2: f64,
    /// Speed after pre-braking (t1), m/s (≥ 0; the input speed without).
    pub speed_mps: f64,
    /// ρ_max = min(ρ_steering + ρ_diff, ρ_fric, ρ_threshold), 1/m (≥ 0).
    pub max_curvature_per_m: f64,
    /// ρ̇_max, 1/(m·s) ([`curvature_rate_per_m_s`]: the tuning constant,
    /// bounded by the steering actuator's rate in scenarios 1 and 4).
    pub max_curvature_rate_per_m_s: f64,
    /// ρ_max,steering at `speed_mps` (0 when the scenario does not steer).
    pub curvature_steering_per_m: f64,
    /// ρ_max,diff at `speed_mps` (0 without differential braking): G(v)·M
    /// with the moment of
    /// [`differential_braking_yaw_moment_with_load_transfer_nm`], whose
    /// load transfer comes from the total lateral acceleration (steering
    /// included in scenarios 3 and 6).
    pub curvature_differential_per_m: f64,
    /// The friction limit of the planned curvature, 1/m: a_y,circle/v², the
    /// largest lateral acceleration inside both axles' friction circles
    /// with the margin η = `tuning.max_friction_utilisation` and the
    /// longitudinal force of the differential braking the plan uses
    /// ([`friction_circle`]); η·min(μ_f, μ_r)·g/v² without differential
    /// braking. (The paper's ρ_max,fric = μg/v² is the case η = 1 without
    /// braking; [`friction_curvature_per_m`] still computes it.)
    pub curvature_friction_per_m: f64,
    /// ρ_max,threshold = a_y,threshold(v) / v², 1/m.
    pub curvature_threshold_per_m: f64,
}

/// Capabilities of all six scenarios.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capabilities {
    /// Indexed by [`Scenario::index`], in table order.
    pub scenarios: [ScenarioCapability; 6],
    /// a_x,min, the largest deceleration, m/s² (≤ 0).
    pub max_decel_mps2: f64,
    /// Front axle load at the measured a_x, N.
    pub front_axle_load_n: f64,
    /// Rear axle load at the measured a_x, N.
    pub rear_axle_load_n: f64,
}

impl Capabilities {
    /// The capability of one scenario.
    #[must_use]
    pub fn get(&self, scenario: Scenario) -> &ScenarioCapability {
        let [s1, s2, s3, s4, s5, s6] = &self.scenarios;
        match scenario {
            Scenario::PrebrakeSteering => s1,
            Scenario::PrebrakeDifferential => s2,
            Scenario::PrebrakeCombined => s3,
            Scenario::Steering => s4,
            Scenario::Differential => s5,
            Scenario::Combined => s6,
        }
    }
}

/// ρ̇_max of a scenario, 1/(m·s) (> 0 for a validated tuning).
///
/// - Steering without differential braking (scenarios 1, 4):
///   min(`tuning.max_curvature_rate_per_m_s`, [`steering_curvature_rate_per_m_s`]).
/// - With differential braking (2, 3, 5, 6): the tuning constant. In the
///   linear model the curvature is ρ_steering(δ) + G·M, so the rates add,
///   ρ̇ = δ̇/(l + K_us v²) + G·Ṁ; the brake actuator is a first-order lag
///   without a rate limit, so the quasi-static Ṁ (and hence the sum) is not
///   bounded by it, and the paper's constant ("out of scope") remains.
#[must_use]
pub fn curvature_rate_per_m_s(
    vehicle: &Vehicle,
    tuning: &Tuning,
    scenario: Scenario,
    speed_mps: f64,
) -> f64 {
    let constant = tuning.max_curvature_rate_per_m_s;
    if scenario.steering() && !scenario.differential_braking() {
        constant.min(steering_curvature_rate_per_m_s(vehicle, speed_mps))
    } else {
        constant
    }
}

/// The capability of one scenario from already computed shared parts.
fn scenario_capability(
    vehicle: &Vehicle,
    tuning: &Tuning,
    input: &CapabilityInput,
    scenario: Scenario,
    max_decel_mps2: f64,
) -> ScenarioCapability {
    let (decel, speed, load_accel) = if scenario.pre_braking() {
        let v = speed_after_prebraking_mps(input.speed_mps, max_decel_mps2, tuning.prebrake_time_s);
        // The evasion starts at the end of pre-braking, with the load
        // transfer of a_x,min still present (the paper's reason for
        // pre-braking).
        (max_decel_mps2, v, max_decel_mps2)
    } else {
        (0.0, input.speed_mps, input.accel_x_mps2)
    };
    let steering = if scenario.steering() {
        steering_curvature_per_m(vehicle, speed)
    } else {
        0.0
    };
    let threshold = threshold_curvature_per_m(tuning, speed);
    let (differential, moment) = if scenario.differential_braking() {
        let (front, rear) = axle_loads_n(vehicle, load_accel);
        // The lateral acceleration the capability is clamped to (a_y of
        // min(ρ_fric, ρ_threshold)): no steady state goes beyond it.
        let ay_max = (input.mu_front.min(input.mu_rear).max(0.0) * GRAVITY_MPS2)
            .min(tuning.lateral_accel_threshold_at(speed));
        let moment = differential_braking_yaw_moment_with_load_transfer_nm(
            vehicle,
            front,
            rear,
            input.mu_front,
            input.mu_rear,
            input.brake_effectiveness_front,
            input.brake_effectiveness_rear,
            speed,
            steering,
            ay_max,
        );
        (
            differential_braking_curvature_per_m(vehicle, speed, moment),
            moment,
        )
    } else {
        (0.0, 0.0)
    };
    // The friction circle with the margin η, at the moment that maximises
    // the planned curvature (friction_circle.rs). The evasion itself does
    // not brake longitudinally beyond the differential braking (the
    // pre-braking ends at t1, before the lateral demand builds up).
    let (_, planned_moment) = friction_circle_curvature_per_m(
        vehicle,
        tuning,
        input.mu_front,
        input.mu_rear,
        0.0,
        speed,
        steering,
        moment,
    );
    let friction = friction_circle_lateral_accel_mps2(
        vehicle,
        tuning,
        input.mu_front,
        input.mu_rear,
        0.0,
        planned_moment,
    ) / {
        let v = speed.max(CURVATURE_SPEED_FLOOR_MPS);
        v * v
    };
    ScenarioCapability {
        scenario,
        decel_mps2: decel,
        speed_mps: speed,
        max_curvature_per_m: (steering + differential).min(friction).min(threshold),
        max_curvature_rate_per_m_s: curvature_rate_per_m_s(vehicle, tuning, scenario, speed),
        curvature_steering_per_m: steering,
        curvature_differential_per_m: differential,
        curvature_friction_per_m: friction,
        curvature_threshold_per_m: threshold,
    }
}

/// Capabilities of all six scenarios (paper §IV-A).
///
/// Per scenario: speed v = v0 (or v0 + a_x,min·t_pb ≥ 0 with pre-braking),
/// ρ_max = min(ρ_steering(v) + ρ_diff(v), ρ_fric(v), ρ_threshold(v)) with the
/// terms of scenarios that do not steer / brake differentially set to 0, and
/// ρ̇_max from [`curvature_rate_per_m_s`]. Differential braking uses the axle
/// loads at a_x,min with pre-braking and at the measured a_x without, the
/// lateral load transfer of the turn it produces (steering included, capped
/// at the a_y of min(ρ_fric, ρ_threshold)), see
/// [`differential_braking_yaw_moment_with_load_transfer_nm`]. ρ_fric is the
/// friction circle with the margin η at the yaw moment that maximises the
/// planned curvature ([`friction_circle::friction_circle_curvature_per_m`]),
/// so ρ_max never asks the tyres for more than η of their grip.
/// `vehicle` and `tuning` must be validated.
///
/// # Errors
/// The first invalid field of `input` ([`CapabilityInput::validate`]).
pub fn estimate_capabilities(
    vehicle: &Vehicle,
    tuning: &Tuning,
    input: &CapabilityInput,
) -> Result<Capabilities, AesError> {
    input.validate()?;
    let max_decel = max_deceleration_mps2(
        vehicle,
        input.mu_front,
        input.mu_rear,
        input.brake_effectiveness_front,
        input.brake_effectiveness_rear,
    );
    check_finite("max_decel_mps2", max_decel)?;
    let (front, rear) = axle_loads_n(vehicle, input.accel_x_mps2);
    let scenarios =
        Scenario::ALL.map(|s| scenario_capability(vehicle, tuning, input, s, max_decel));
    Ok(Capabilities {
        scenarios,
        max_decel_mps2: max_decel,
        front_axle_load_n: front,
        rear_axle_load_n: rear,
    })
}
#[cfg(test)]
#[allow(clippy::arithmetic_side_effects)]
mod tests {
    use super::*;

    #[test]
    fn scenario_numbers_round_trip() {
        for (i, s) in Scenario::ALL.iter().enumerate() {
            assert_eq!(usize::from(s.number()), i + 1);
            assert_eq!(s.index(), i);
            assert_eq!(Scenario::from_number(s.number()).unwrap(), *s);
        }
        assert_eq!(Scenario::from_number(0).unwrap_err().field(), "scenario");
        assert!(Scenario::from_number(7).is_err());
    }
    #[test]
    fn invalid_input_names_the_field() {
        let v = Vehicle::passenger_car();
        let t = Tuning::standard();
        let mut i = CapabilityInput::nominal(20.0);
        i.mu_rear = f64::NAN;
        assert_eq!(
            estimate_capabilities(&v, &t, &i).unwrap_err().field(),
            "mu_rear"
        );
        let mut i = CapabilityInput::nominal(-1.0);
        assert_eq!(
            estimate_capabilities(&v, &t, &i).unwrap_err().field(),
            "speed_mps"
        );
        i.speed_mps = 1.0;
        i.brake_effectiveness_front = 1.5;
        assert_eq!(
            estimate_capabilities(&v, &t, &i).unwrap_err().field(),
            "brake_effectiveness_front"
        );
    }
}

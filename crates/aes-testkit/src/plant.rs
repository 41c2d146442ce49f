//! The kinematic closed-loop plant of the tests: enough vehicle to close
//! the loop around [`Aes::step`](aes_core::aes::Aes::step), not a vehicle
//! model (the simulator's double-track plant is in `aes-sim`).
//!
//! Per cycle of `dt`:
//!
//! 1. the steering actuator moves the road-wheel angle δ towards its target
//!    (the AES command while the AES steers, else the driver's angle): at
//!    once ([`SteeringActuator::Ideal`]) or as a first-order lag τ whose rate
//!    is limited to `max_road_wheel_rate_radps` ([`rate_limited_lag`]);
//! 2. the yaw rate follows the steady-state value of the linear single
//!    track, r_ss = u·(δ / (l + K_us·u²) + M_z·(C_f + C_r) / (C_f·C_r·l² −
//!    m·u²·(a·C_f − b·C_r))), with a first-order lag of `yaw_lag_s`;
//! 3. the brake forces decelerate the mass, a_x = −ΣF / m;
//! 4. the pose integrates with the speed along the heading (explicit Euler).
//!
//! u = max(v, 0.1 m/s) keeps the steady-state gains finite at standstill.

use aes_core::aes::{EgoState, StepOutput};
use aes_core::control::ControlMode;
use aes_core::math;
use aes_core::state_machine::AesState;
use aes_core::Vehicle;

/// Lag of the yaw rate behind its steady-state value, s.
pub const YAW_LAG_S: f64 = 0.15;

/// Whether the AES commands the steering in `out` (in regulation, in a mode
/// that steers): the actuator then follows the AES, else the driver.
#[must_use]
pub fn aes_steers(out: &StepOutput) -> bool {
    out.state == AesState::InRegulation
        && matches!(
            out.active_mode,
            Some(ControlMode::Steering | ControlMode::Combined)
        )
}

/// One cycle of a first-order lag `time_constant_s` from `angle_rad`
/// towards `target_rad` whose rate is limited to ±`max_rate_radps`:
/// `angle + clamp((target − angle) / τ, ±rate)·dt`.
#[must_use]
pub fn rate_limited_lag(
    angle_rad: f64,
    target_rad: f64,
    time_constant_s: f64,
    max_rate_radps: f64,
    dt_s: f64,
) -> f64 {
    let rate = clamp(
        (target_rad - angle_rad) / time_constant_s,
        -max_rate_radps,
        max_rate_radps,
    );
    angle_rad + rate * dt_s
}

/// `f64::clamp` without its assertion on the bounds (nothing here may leave
/// a panic path in the probe): NaN stays NaN, as there.
pub(crate) fn clamp(x: f64, lo: f64, hi: f64) -> f64 {
    if x < lo {
        lo
    } else if x > hi {
        hi
    } else {
        x
    }
}

/// How the steering actuator follows its target.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SteeringActuator {
    /// The road wheels are at the target at once.
    Ideal,
    /// A first-order lag with this time constant, s, rate-limited to the
    /// vehicle's `max_road_wheel_rate_radps`.
    Lagged {
        /// Time constant τ, s.
        time_constant_s: f64,
    },
}

impl SteeringActuator {
    /// The first-order lag of [`Vehicle::passenger_car`]
    /// (`steering_time_constant_s`, 0.1 s), the one the core's controller
    /// compensates for that vehicle.
    #[must_use]
    pub fn standard() -> Self {
        Self::Lagged {
            time_constant_s: Vehicle::passenger_car().steering_time_constant_s,
        }
    }
}

/// The plant's state and its few parameters (see the module docs).
#[derive(Clone, Copy, Debug)]
pub struct KinematicPlant {
    /// The true ego state in the world (odometry) frame.
    pub ego: EgoState,
    /// Actual road-wheel angle, rad.
    pub wheel_angle_rad: f64,
    /// The steering actuator.
    pub actuator: SteeringActuator,
    /// Lag of the yaw rate, s.
    pub yaw_lag_s: f64,
    /// |steady-state yaw rate| limit, rad/s (`+∞`: none; the fuzz harness
    /// bounds it so that hostile commands cannot spin the plant up).
    pub max_yaw_rate_radps: f64,
    /// |lateral acceleration| reported to the AES, m/s² (`+∞`: none).
    pub max_lateral_accel_mps2: f64,
}

impl KinematicPlant {
    /// At rest at the origin heading along x with `speed_mps`, the
    /// [standard](SteeringActuator::standard) actuator, no limits.
    #[must_use]
    pub fn new(speed_mps: f64) -> Self {
        Self {
            ego: EgoState {
                speed_mps,
                ..EgoState::default()
            },
            wheel_angle_rad: 0.0,
            actuator: SteeringActuator::standard(),
            yaw_lag_s: YAW_LAG_S,
            max_yaw_rate_radps: f64::INFINITY,
            max_lateral_accel_mps2: f64::INFINITY,
        }
    }

    /// Advances by `dt_s` with the commands of `out`; the driver holds the
    /// road wheels at `driver_angle_rad` while the AES does not steer.
    pub fn advance(
        &mut self,
        vehicle: &Vehicle,
        out: &StepOutput,
        driver_angle_rad: f64,
        dt_s: f64,
    ) {
        let v = vehicle;
        let u = self.ego.speed_mps.max(0.1);
        let l = v.wheelbase_m();
        let k = v.understeer_gradient_rad_per_mps2();
        let (cf, cr) = (
            v.cornering_stiffness_front_n_per_rad,
            v.cornering_stiffness_rear_n_per_rad,
        );
        let (a, b) = (v.cog_to_front_axle_m, v.cog_to_rear_axle_m);
        let target = if aes_steers(out) {
            out.steering_angle_rad
        } else {
            driver_angle_rad
        };
        self.wheel_angle_rad = match self.actuator {
            SteeringActuator::Ideal => target,
            SteeringActuator::Lagged { time_constant_s } => rate_limited_lag(
                self.wheel_angle_rad,
                target,
                time_constant_s,
                v.max_road_wheel_rate_radps,
                dt_s,
            ),
        };
        let rho_delta = self.wheel_angle_rad / (l + k * u * u);
        let rho_m = out.yaw_moment_nm * (cf + cr)
            / (cf * cr * l * l - v.mass_kg * u * u * (a * cf - b * cr));
        let target_rate = clamp(
            u * (rho_delta + rho_m),
            -self.max_yaw_rate_radps,
            self.max_yaw_rate_radps,
        );
        let r0 = self.ego.yaw_rate_radps;
        let r = r0 + (target_rate - r0) * (dt_s / self.yaw_lag_s).min(1.0);
        let [fl, fr, rl, rr] = out.brake_forces_n;
        let ax = -(fl + fr + rl + rr) / v.mass_kg;
        let e = &mut self.ego;
        e.yaw_rate_radps = r;
        e.accel_x_mps2 = ax;
        e.accel_y_mps2 = clamp(
            u * r,
            -self.max_lateral_accel_mps2,
            self.max_lateral_accel_mps2,
        );
        e.heading_rad += r * dt_s;
        let (s, c) = math::sin_cos(e.heading_rad);
        e.x_m += e.speed_mps * c * dt_s;
        e.y_m += e.speed_mps * s * dt_s;
        e.speed_mps = (e.speed_mps + ax * dt_s).max(0.0);
    }
}

//! The simulated vehicle: double-track body with Magic Formula tyres, its
//! steering and brake actuators and an ABS, plus the linear single-track
//! reference model.
//!
//! | file              | model                                              |
//! |-------------------|----------------------------------------------------|
//! | `double_track.rs` | nonlinear two-track body, wheels, load transfer    |
//! | `tyre.rs`         | Magic Formula, combined slip by normalised slip    |
//! | `actuators.rs`    | steering (delay, servo, rate, angle), brakes (lag, limit), ABS |
//! | `single_track.rs` | linear single-track (v_y, r) with δ and M_z inputs |
//! | `rk4.rs`          | fixed-step RK4                                     |
//!
//! One plant step (default 1 ms): the actuators move towards the held
//! request, the ABS caps the brake torque from the current wheel slip, then
//! the body and wheels advance by one RK4 step with the applied inputs held.

pub mod actuators;
pub mod double_track;
pub mod rk4;
pub mod single_track;
pub mod tyre;

use aes_core::Vehicle;
use serde::{Deserialize, Serialize};

use crate::error::SimError;
use actuators::{Abs, BrakeActuator, SteeringActuator, SteeringServo, SteeringState};
use double_track::{DoubleTrack, DoubleTrackOutputs, DoubleTrackState, WheelInputs, WHEELS};

/// Plant parameters not in [`Vehicle`] (every field has a documented
/// default; a scenario's `[plant]` table overrides any of them).
///
/// Sources. Tyre longitudinal curve: the "dry tarmac" coefficient set
/// B = 10, C = 1.9, E = 0.97 of the MathWorks *Tire-Road Interaction (Magic
/// Formula)* block documentation, which cites Pacejka (2006); its peak is at
/// 18 % slip and a locked wheel keeps 91 % of the peak. Tyre lateral shape
/// C = 1.3: the typical side-force value of Bakker, Nyborg and Pacejka,
/// "Tyre modelling for use in vehicle dynamics studies", SAE 870421 (1987);
/// E_y = −1 is our assumption (it puts the peak slip angle at about 0.2 rad
/// front and 0.12 rad rear at μ = 1 for the passenger-car preset; lateral B
/// is derived from the vehicle's cornering stiffness, see
/// [`DoubleTrack::new`]). Wheel inertia 1.2 kg·m² (a 19-inch wheel and tyre
/// of about 25 kg with a radius of gyration of 0.22 m), longitudinal
/// relaxation length 0.2 m (of the order of Pacejka 2006, ch. 7, for car
/// tyres). Lateral relaxation length 0.4 m: σ_α = C_α/c_y (Pacejka 2006,
/// §1.2 and ch. 7: the cornering stiffness of one tyre over the lateral
/// stiffness of its carcass), 60–75 kN/rad over 150–250 kN/m for the
/// passenger-car preset's tyres gives 0.25–0.5 m, about the wheel radius
/// (0.37 m); MF-Tyre data sets write it as PTY1·R0·sin(2·atan(F_z/(PTY2·F_z0)))
/// with PTY1 ≈ 1.2–2.1, 0.3–0.6 m at the nominal load. Actuator lags (0.1 s
/// steering, 0.05 s brakes) are assumptions chosen so that, as the paper
/// observes in §V, the brakes build a yaw moment faster than the steering;
/// they are not identified values. The default steering system has no
/// transport delay and a first-order servo; the second-order servo and the
/// delay are set per scenario (the lane-change car: its TOML files and
/// `docs/paper-notes.md`, "Steering system of the paper's test car").
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PlantParams {
    /// Spin inertia of one wheel (with tyre, disc and hub), kg·m².
    pub wheel_inertia_kgm2: f64,
    /// Longitudinal relaxation length σ_κ of the tyre, m.
    pub longitudinal_relaxation_length_m: f64,
    /// Lateral relaxation length σ_α of the tyre, m (the side force builds
    /// up from the transient slip angle, [`double_track`] module docs).
    pub lateral_relaxation_length_m: f64,
    /// Magic Formula stiffness factor B_x of the longitudinal curve.
    pub tyre_longitudinal_b: f64,
    /// Magic Formula shape factor C_x of the longitudinal curve, in (1, 2).
    pub tyre_longitudinal_c: f64,
    /// Magic Formula curvature factor E_x of the longitudinal curve, ≤ 1.
    pub tyre_longitudinal_e: f64,
    /// Magic Formula shape factor C_y of the lateral curve, in (1, 2).
    pub tyre_lateral_c: f64,
    /// Magic Formula curvature factor E_y of the lateral curve, ≤ 1.
    pub tyre_lateral_e: f64,
    /// Lag τ_z of the accelerations that drive the load transfer, s.
    pub load_transfer_time_constant_s: f64,
    /// Steering actuator lag τ_δ of the first-order servo, s (not used when
    /// `steering_natural_frequency_radps` is set).
    pub steering_time_constant_s: f64,
    /// Transport delay T_d of the steering request (bus and EPS ECU
    /// cycles), s; rounded to whole plant steps.
    pub steering_delay_s: f64,
    /// Natural frequency ω_n of a second-order steering servo, rad/s. Unset
    /// (the default): the first-order servo `steering_time_constant_s`.
    pub steering_natural_frequency_radps: Option<f64>,
    /// Damping ratio ζ of the second-order steering servo (used only with
    /// `steering_natural_frequency_radps`).
    pub steering_damping_ratio: f64,
    /// Brake actuator lag τ_b, s.
    pub brake_time_constant_s: f64,
    /// Rolling-resistance coefficient f_r (0 = none, the paper's constant-
    /// speed assumption; 0.01 is typical on asphalt).
    pub rolling_resistance_coefficient: f64,
    /// Drag area C_d·A, m² (0 = none; about 0.8 for an MPV).
    pub drag_area_m2: f64,
    /// Air density ρ, kg/m³.
    pub air_density_kgpm3: f64,
    /// Whether the ABS modulates the brake torque.
    pub abs_enabled: bool,
    /// Slip-ratio magnitude above which the ABS releases.
    pub abs_slip_threshold: f64,
    /// ABS release rate of the torque cap, N·m/s.
    pub abs_torque_drop_rate_nmps: f64,
    /// ABS recovery rate of the torque cap, N·m/s.
    pub abs_torque_rise_rate_nmps: f64,
    /// Speed below which the slip angle is regularised, m/s.
    pub low_speed_regularisation_mps: f64,
    /// A braked vehicle slower than this is put to rest, m/s.
    pub standstill_speed_mps: f64,
}

impl Default for PlantParams {
    fn default() -> Self {
        Self {
            wheel_inertia_kgm2: 1.2,
            longitudinal_relaxation_length_m: 0.2,
            lateral_relaxation_length_m: 0.4,
            tyre_longitudinal_b: 10.0,
            tyre_longitudinal_c: 1.9,
            tyre_longitudinal_e: 0.97,
            tyre_lateral_c: 1.3,
            tyre_lateral_e: -1.0,
            load_transfer_time_constant_s: 0.05,
            steering_time_constant_s: 0.1,
            steering_delay_s: 0.0,
            steering_natural_frequency_radps: None,
            steering_damping_ratio: 0.7,
            brake_time_constant_s: 0.05,
            rolling_resistance_coefficient: 0.0,
            drag_area_m2: 0.0,
            air_density_kgpm3: 1.2,
            abs_enabled: true,
            abs_slip_threshold: 0.15,
            abs_torque_drop_rate_nmps: 40_000.0,
            abs_torque_rise_rate_nmps: 10_000.0,
            low_speed_regularisation_mps: 1.0,
            standstill_speed_mps: 0.05,
        }
    }
}

/// The `[plant]` fields that follow the vehicle's actuator dynamics unless
/// a scenario sets them.
pub const VEHICLE_ACTUATOR_FIELDS: [&str; 5] = [
    "steering_time_constant_s",
    "steering_delay_s",
    "steering_natural_frequency_radps",
    "steering_damping_ratio",
    "brake_time_constant_s",
];

impl PlantParams {
    /// Takes the steering and brake actuator dynamics from `vehicle` (the
    /// AES's self-model of the car), except the fields for which `overridden`
    /// is true (a scenario's `[plant]` setting them on purpose, e.g. the
    /// lane-change car whose AES assumes the paper's 0.1 s lag while the
    /// plant has the identified steering system). A vehicle with
    /// `steering_natural_frequency_radps` = 0 has the first-order servo.
    /// For [`Vehicle::passenger_car`] the defaults do not change.
    pub fn follow_vehicle_actuators(
        &mut self,
        vehicle: &Vehicle,
        overridden: impl Fn(&str) -> bool,
    ) {
        let [tau, delay, wn, zeta, brake] = VEHICLE_ACTUATOR_FIELDS;
        if !overridden(tau) {
            self.steering_time_constant_s = vehicle.steering_time_constant_s;
        }
        if !overridden(delay) {
            self.steering_delay_s = vehicle.steering_delay_s;
        }
        if !overridden(wn) {
            self.steering_natural_frequency_radps = vehicle
                .has_second_order_steering_servo()
                .then_some(vehicle.steering_natural_frequency_radps);
        }
        if !overridden(zeta) {
            self.steering_damping_ratio = vehicle.steering_damping_ratio;
        }
        if !overridden(brake) {
            self.brake_time_constant_s = vehicle.brake_time_constant_s;
        }
    }

    /// Checks every field (the tyre shape factors are checked again, with
    /// their peak, when the tyre is built).
    ///
    /// # Errors
    /// [`SimError::Config`] naming `plant.<field>`.
    pub fn validate(&self) -> Result<(), SimError> {
        let ranges: [(&str, f64, f64, f64); 21] = [
            ("wheel_inertia_kgm2", self.wheel_inertia_kgm2, 0.05, 50.0),
            (
                "longitudinal_relaxation_length_m",
                self.longitudinal_relaxation_length_m,
                0.01,
                2.0,
            ),
            (
                "lateral_relaxation_length_m",
                self.lateral_relaxation_length_m,
                0.1,
                2.0,
            ),
            ("tyre_longitudinal_b", self.tyre_longitudinal_b, 0.1, 100.0),
            (
                "tyre_longitudinal_c",
                self.tyre_longitudinal_c,
                1.0001,
                1.9999,
            ),
            ("tyre_longitudinal_e", self.tyre_longitudinal_e, -10.0, 1.0),
            ("tyre_lateral_c", self.tyre_lateral_c, 1.0001, 1.9999),
            ("tyre_lateral_e", self.tyre_lateral_e, -10.0, 1.0),
            (
                "load_transfer_time_constant_s",
                self.load_transfer_time_constant_s,
                0.005,
                2.0,
            ),
            (
                "steering_time_constant_s",
                self.steering_time_constant_s,
                0.001,
                2.0,
            ),
            ("steering_delay_s", self.steering_delay_s, 0.0, 0.5),
            (
                "steering_natural_frequency_radps",
                self.steering_natural_frequency_radps.unwrap_or(10.0),
                1.0,
                200.0,
            ),
            (
                "steering_damping_ratio",
                self.steering_damping_ratio,
                0.1,
                5.0,
            ),
            (
                "brake_time_constant_s",
                self.brake_time_constant_s,
                0.001,
                2.0,
            ),
            (
                "rolling_resistance_coefficient",
                self.rolling_resistance_coefficient,
                0.0,
                0.1,
            ),
            ("drag_area_m2", self.drag_area_m2, 0.0, 20.0),
            ("air_density_kgpm3", self.air_density_kgpm3, 0.0, 5.0),
            ("abs_slip_threshold", self.abs_slip_threshold, 0.01, 1.0),
            (
                "abs_torque_drop_rate_nmps",
                self.abs_torque_drop_rate_nmps,
                1.0,
                1.0e7,
            ),
            (
                "abs_torque_rise_rate_nmps",
                self.abs_torque_rise_rate_nmps,
                1.0,
                1.0e7,
            ),
            (
                "low_speed_regularisation_mps",
                self.low_speed_regularisation_mps,
                0.01,
                10.0,
            ),
        ];
        for (name, value, lo, hi) in ranges {
            if !(value.is_finite() && value >= lo && value <= hi) {
                return Err(SimError::config(
                    &format!("plant.{name}"),
                    format!("must be in [{lo}, {hi}] (got {value})"),
                ));
            }
        }
        if !(self.standstill_speed_mps.is_finite()
            && (0.0..=1.0).contains(&self.standstill_speed_mps))
        {
            return Err(SimError::config(
                "plant.standstill_speed_mps",
                "must be in [0, 1] m/s",
            ));
        }
        Ok(())
    }
}

/// Largest number of Newton steps of [`Plant::steady_cornering_state`].
pub const TRIM_ITERATIONS: usize = 40;

/// Residual (|v̇_y| in m/s², |ṙ| in rad/s²) below which the steady
/// cornering state is taken as found.
pub const TRIM_TOLERANCE: f64 = 1e-9;

/// Drive torques are clamped to ±this, N·m (far above any car's wheel torque).
pub const MAX_DRIVE_TORQUE_NM: f64 = 20_000.0;

/// The whole simulated vehicle: body model plus actuators (configuration).
#[derive(Clone, Debug, PartialEq)]
pub struct Plant {
    /// The double-track body and wheel model.
    pub model: DoubleTrack,
    /// The steering actuator (delay and servo from the plant parameters,
    /// limits from the vehicle).
    pub steering: SteeringActuator,
    /// The brake actuator of each wheel (torque limit = force limit × R).
    pub brake: BrakeActuator,
    /// The ABS, when enabled.
    pub abs: Option<Abs>,
    wheel_radius_m: f64,
}

/// Everything that changes while the plant runs.
#[derive(Clone, Debug, PartialEq)]
pub struct PlantState {
    /// Body and wheel states.
    pub body: DoubleTrackState,
    /// Actual road-wheel angle δ (steering actuator output), rad.
    pub road_wheel_angle_rad: f64,
    /// Steering actuator state (its angle is copied to
    /// `road_wheel_angle_rad` after every step).
    pub steering: SteeringState,
    /// Brake actuator output torque per wheel, N·m.
    pub brake_torque_nm: [f64; WHEELS],
    /// Torque applied at each wheel after the ABS, N·m.
    pub applied_brake_torque_nm: [f64; WHEELS],
    /// ABS torque cap per wheel, N·m.
    pub abs_cap_nm: [f64; WHEELS],
}

/// What the plant is asked to do, held over a plant step.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlantCommand {
    /// Requested road-wheel angle, rad (left positive).
    pub road_wheel_angle_rad: f64,
    /// Requested brake torque per wheel, N·m (≥ 0).
    pub brake_torque_nm: [f64; WHEELS],
    /// Drive torque per wheel, N·m (applied directly, no actuator; clamped
    /// to ±[`MAX_DRIVE_TORQUE_NM`]).
    pub drive_torque_nm: [f64; WHEELS],
}

impl Plant {
    /// Builds the plant.
    ///
    /// # Errors
    /// See [`DoubleTrack::new`].
    pub fn new(
        vehicle: &Vehicle,
        params: &PlantParams,
        friction_coefficient: f64,
    ) -> Result<Self, SimError> {
        let model = DoubleTrack::new(vehicle, params, friction_coefficient)?;
        let max_torque_nm = vehicle.max_brake_force_per_wheel_n * vehicle.wheel_radius_m;
        Ok(Self {
            model,
            steering: SteeringActuator {
                servo: match params.steering_natural_frequency_radps {
                    Some(natural_frequency_radps) => SteeringServo::SecondOrder {
                        natural_frequency_radps,
                        damping_ratio: params.steering_damping_ratio,
                    },
                    None => SteeringServo::FirstOrder {
                        time_constant_s: params.steering_time_constant_s,
                    },
                },
                delay_s: params.steering_delay_s,
                max_rate_radps: vehicle.max_road_wheel_rate_radps,
                max_angle_rad: vehicle.max_road_wheel_angle_rad,
            },
            brake: BrakeActuator {
                time_constant_s: params.brake_time_constant_s,
                max_torque_nm,
            },
            abs: params.abs_enabled.then_some(Abs {
                slip_threshold: params.abs_slip_threshold,
                drop_rate_nmps: params.abs_torque_drop_rate_nmps,
                rise_rate_nmps: params.abs_torque_rise_rate_nmps,
                max_torque_nm,
            }),
            wheel_radius_m: vehicle.wheel_radius_m,
        })
    }

    /// Tyre rolling radius R, m.
    #[must_use]
    pub fn wheel_radius_m(&self) -> f64 {
        self.wheel_radius_m
    }

    /// Driving straight at `speed_mps` from (X, Y, ψ), actuators at rest.
    #[must_use]
    pub fn initial_state(&self, speed_mps: f64, x_m: f64, y_m: f64, yaw_rad: f64) -> PlantState {
        PlantState {
            body: DoubleTrackState::straight(speed_mps, x_m, y_m, yaw_rad, self.wheel_radius_m),
            road_wheel_angle_rad: 0.0,
            steering: SteeringState::at_rest(0.0),
            brake_torque_nm: [0.0; WHEELS],
            applied_brake_torque_nm: [0.0; WHEELS],
            abs_cap_nm: [self.brake.max_torque_nm; WHEELS],
        }
    }

    /// Steady-state cornering at longitudinal speed `speed_mps` on a
    /// circle of curvature `curvature_per_m` (left positive) from position
    /// (X, Y) with the CoG's velocity along ψ (the body's heading is ψ − β,
    /// β = atan(v_y/v_x) the side-slip angle): yaw rate r = v·κ, lateral acceleration v·r, wheels rolling
    /// freely (ω_i·R = the wheel-frame speed of its contact point, κ_i = 0),
    /// transient slip angles at their kinematic values, and the road-wheel
    /// angle δ and side-slip velocity v_y that make v̇_y = ṙ = 0 in the
    /// double-track model (Newton's method on (δ, v_y) from the linear
    /// single-track steady state δ = κ·(l + K_us·v²), v_y = b·r − v·α_r,
    /// α_r = m·v·r·a/(l·C_r); at most [`TRIM_ITERATIONS`] steps, finite-
    /// difference Jacobian). The load transfer's filtered accelerations are
    /// the steady ones. The speed is not held (no drive torque): the front
    /// tyres' side force has a small rearward component, the car slows by
    /// well under 0.1 m/s² on a passenger-car bend.
    ///
    /// # Errors
    /// A message when there is no such state: the tyres cannot carry v²·κ,
    /// or δ beyond the vehicle's road-wheel angle limit.
    pub fn steady_cornering_state(
        &self,
        vehicle: &Vehicle,
        speed_mps: f64,
        pose: (f64, f64, f64),
        curvature_per_m: f64,
    ) -> Result<PlantState, String> {
        let (x_m, y_m, yaw_rad) = pose;
        let v = speed_mps;
        let r = v * curvature_per_m;
        let radius = self.wheel_radius_m;
        let build = |delta: f64, vy: f64, ax: f64| -> DoubleTrackState {
            let mut body = DoubleTrackState::straight(v, x_m, y_m, yaw_rad, radius);
            body.vy_mps = vy;
            body.yaw_rate_radps = r;
            body.ay_filtered_mps2 = v * r;
            body.ax_filtered_mps2 = ax;
            let (sd, cd) = aes_core::math::sin_cos(delta);
            for i in 0..WHEELS {
                let (xi, yi) = self.model.wheel_position_m(i);
                let (sd, cd) = if i < 2 { (sd, cd) } else { (0.0, 1.0) };
                let vxw = cd * (v - r * yi) + sd * (vy + r * xi);
                if let Some(w) = body.wheel_speed_radps.get_mut(i) {
                    *w = vxw / radius;
                }
            }
            let input = WheelInputs {
                road_wheel_angle_rad: delta,
                ..WheelInputs::default()
            };
            let (_, out) = self.model.evaluate(&body, &input);
            body.slip_angle_rad = out.kinematic_slip_angle_rad;
            body
        };
        let residual = |delta: f64, vy: f64, ax: f64| -> (f64, f64, f64) {
            let body = build(delta, vy, ax);
            let input = WheelInputs {
                road_wheel_angle_rad: delta,
                ..WheelInputs::default()
            };
            let (dx, out) = self.model.evaluate(&body, &input);
            (dx.vy_mps, dx.yaw_rate_radps, out.longitudinal_accel_mps2)
        };
        let l = vehicle.wheelbase_m();
        let a_y = v * r;
        let mut delta = curvature_per_m * l + vehicle.understeer_gradient_rad_per_mps2() * a_y;
        let alpha_r = vehicle.mass_kg * a_y * vehicle.cog_to_front_axle_m
            / (l * vehicle.cornering_stiffness_rear_n_per_rad);
        let mut vy = vehicle.cog_to_rear_axle_m * r - v * alpha_r;
        let mut ax = 0.0;
        let no_state = || {
            format!(
                "no steady cornering at {} m/s on curvature {} 1/m (lateral acceleration {} m/s^2): the tyres cannot carry it",
                crate::error::display_number(v),
                crate::error::display_number(curvature_per_m),
                crate::error::display_number(a_y)
            )
        };
        let (h_delta, h_vy) = (1e-7, 1e-7);
        let mut converged = false;
        for _ in 0..TRIM_ITERATIONS {
            // The filtered a_x (load transfer) follows the state; the
            // residual and its Jacobian are taken at the same a_x.
            ax = residual(delta, vy, ax).2;
            let (f1, f2, _) = residual(delta, vy, ax);
            if !(f1.is_finite() && f2.is_finite()) {
                return Err(no_state());
            }
            if f1.abs() < TRIM_TOLERANCE && f2.abs() < TRIM_TOLERANCE {
                converged = true;
                break;
            }
            let (g1, g2, _) = residual(delta + h_delta, vy, ax);
            let (k1, k2, _) = residual(delta, vy + h_vy, ax);
            let (j11, j21) = ((g1 - f1) / h_delta, (g2 - f2) / h_delta);
            let (j12, j22) = ((k1 - f1) / h_vy, (k2 - f2) / h_vy);
            let det = j11 * j22 - j12 * j21;
            if !(det.abs() > 1e-12) || !det.is_finite() {
                return Err(no_state());
            }
            let d_delta = (j22 * f1 - j12 * f2) / det;
            let d_vy = (j11 * f2 - j21 * f1) / det;
            // Damped: at most 0.05 rad and 1 m/s per step.
            delta -= aes_core::math::clamp(d_delta, -0.05, 0.05);
            vy -= aes_core::math::clamp(d_vy, -1.0, 1.0);
        }
        if !converged || !(delta.abs() <= vehicle.max_road_wheel_angle_rad) {
            return Err(no_state());
        }
        let mut state = self.initial_state(v, x_m, y_m, yaw_rad);
        state.body = build(delta, vy, ax);
        // The CoG's velocity along ψ: the body yawed by −β = −atan(v_y/v_x).
        state.body.yaw_rad = yaw_rad - aes_core::math::atan2(vy, v);
        state.road_wheel_angle_rad = delta;
        state.steering = SteeringState::at_rest(delta);
        Ok(state)
    }

    /// One plant step of `dt_s` with `command` held (module docs).
    pub fn step(
        &self,
        state: &mut PlantState,
        command: &PlantCommand,
        dt_s: f64,
    ) -> DoubleTrackOutputs {
        self.steering
            .step(&mut state.steering, command.road_wheel_angle_rad, dt_s);
        state.road_wheel_angle_rad = state.steering.angle_rad;
        let mut applied = [0.0; WHEELS];
        for (i, slot) in applied.iter_mut().enumerate() {
            let (Some(torque), Some(request), Some(cap), Some(slip)) = (
                state.brake_torque_nm.get_mut(i),
                command.brake_torque_nm.get(i),
                state.abs_cap_nm.get_mut(i),
                state.body.slip_ratio.get(i),
            ) else {
                continue;
            };
            self.brake.step(torque, *request, dt_s);
            *slot = match &self.abs {
                Some(abs) => abs.step(cap, *torque, *slip, dt_s),
                None => *torque,
            };
        }
        state.applied_brake_torque_nm = applied;
        let drive = command.drive_torque_nm.map(|t| {
            if t.is_finite() {
                aes_core::math::clamp(t, -MAX_DRIVE_TORQUE_NM, MAX_DRIVE_TORQUE_NM)
            } else {
                0.0
            }
        });
        let input = WheelInputs {
            road_wheel_angle_rad: state.road_wheel_angle_rad,
            brake_torque_nm: applied,
            drive_torque_nm: drive,
        };
        self.model.step(&mut state.body, &input, dt_s)
    }
}

//! Closed-loop harness shared by the `robustness_*` tests: a kinematic plant
//! (steady-state single-track yaw response with a first-order lag, a steering
//! actuator with lag τ and rate limit), a world of walkers, and one call per
//! cycle that builds the nominal inputs, lets the test change them, runs
//! `Aes::step`, checks every invariant of `aes-fuzz` on the output and
//! advances the world.
#![allow(dead_code)]

#[path = "../../../aes-fuzz/src/invariants.rs"]
pub mod invariants;

use aes_core::aes::{Aes, AesConfig, EgoState, Faults, StepInput, StepOutput};
use aes_core::control::controller::STEERING_ACTUATOR_TIME_CONSTANT_S;
use aes_core::control::ControlMode;
use aes_core::drivable::DrivableSpace;
use aes_core::state_machine::AesState;
use aes_core::target::{Target, TargetKind, TargetSet};
use aes_core::{Tuning, Vehicle};

use invariants::{check_step, Previous};

/// A pedestrian (or other object) moving with constant velocity in the world.
#[derive(Clone, Copy, Debug)]
pub struct Walker {
    pub x_m: f64,
    pub y_m: f64,
    pub vx_mps: f64,
    pub vy_mps: f64,
}

/// The inputs of one cycle, owned (the test edits them before the step).
#[derive(Clone, Debug)]
pub struct Cycle {
    pub time_s: f64,
    pub ego: EgoState,
    pub targets: TargetSet,
    pub drivable: DrivableSpace,
    pub heading_to_road_rad: f64,
    pub driver_steering_angle_rad: f64,
    pub driver_override: bool,
    pub perception_ok: bool,
    pub enable: bool,
    pub reset: bool,
    pub faults: Faults,
    pub mu: f64,
    pub driver_brake_override: bool,
}

impl Cycle {
    pub fn input(&self) -> StepInput<'_> {
        StepInput {
            time_s: self.time_s,
            ego: self.ego,
            targets: &self.targets,
            drivable: &self.drivable,
            heading_to_road_rad: self.heading_to_road_rad,
            driver_steering_angle_rad: self.driver_steering_angle_rad,
            driver_override: self.driver_override,
            perception_ok: self.perception_ok,
            enable: self.enable,
            reset: self.reset,
            faults: self.faults,
            mu: self.mu,
            driver_brake_override: self.driver_brake_override,
        }
    }
}

pub struct Sim {
    pub aes: Box<Aes>,
    pub config: AesConfig,
    pub ego: EgoState,
    /// Actual road-wheel angle, rad.
    pub wheel_angle_rad: f64,
    /// The driver's own road-wheel angle (followed when the AES does not steer).
    pub driver_angle_rad: f64,
    pub walkers: Vec<Walker>,
    /// True time, s.
    pub time_s: f64,
    pub previous: Previous,
    pub outputs: Vec<StepOutput>,
}

/// A pedestrian standing in the ego lane 45 m ahead of an ego at 20 m/s:
/// the base case of `tests/aes_step.rs` (warned, then evaded to the left).
pub fn standing_pedestrian() -> Walker {
    Walker {
        x_m: 45.0,
        y_m: 0.0,
        vx_mps: 0.0,
        vy_mps: 0.0,
    }
}

impl Sim {
    pub fn new(mode: ControlMode, walkers: Vec<Walker>) -> Self {
        let config = AesConfig {
            mode,
            ..AesConfig::standard(Vehicle::passenger_car(), Tuning::standard())
        };
        Self {
            aes: Box::new(Aes::new(config.clone()).unwrap()),
            config,
            ego: EgoState {
                speed_mps: 20.0,
                ..EgoState::default()
            },
            wheel_angle_rad: 0.0,
            driver_angle_rad: 0.0,
            walkers,
            time_s: 0.0,
            previous: Previous::default(),
            outputs: Vec::new(),
        }
    }

    pub fn dt(&self) -> f64 {
        self.config.cycle_dt_s
    }

    /// The nominal inputs of this cycle.
    pub fn cycle(&self) -> Cycle {
        let (s, c) = self.ego.heading_rad.sin_cos();
        let mut targets = TargetSet::new();
        for w in &self.walkers {
            let (dx, dy) = (w.x_m - self.ego.x_m, w.y_m - self.ego.y_m);
            let (vx, vy) = (c * w.vx_mps + s * w.vy_mps, -s * w.vx_mps + c * w.vy_mps);
            let moving = vx.hypot(vy) > 0.0;
            targets
                .push(Target {
                    x_m: c * dx + s * dy,
                    y_m: -s * dx + c * dy,
                    heading_rad: if moving { vy.atan2(vx) } else { 0.0 },
                    speed_mps: vx.hypot(vy),
                    length_m: 0.5,
                    width_m: 0.5,
                    yaw_rate_radps: 0.0,
                    accel_mps2: 0.0,
                    kind: if moving {
                        TargetKind::Pedestrian
                    } else {
                        TargetKind::Static
                    },
                })
                .unwrap();
        }
        Cycle {
            time_s: self.time_s,
            ego: self.ego,
            targets,
            drivable: DrivableSpace::new(5.25 - self.ego.y_m, -1.75 - self.ego.y_m, 0.5, 80.0, 0.0)
                .unwrap(),
            heading_to_road_rad: self.ego.heading_rad,
            driver_steering_angle_rad: self.wheel_angle_rad,
            driver_override: false,
            perception_ok: true,
            enable: true,
            reset: false,
            faults: Faults::default(),
            mu: 1.0,
            driver_brake_override: false,
        }
    }

    /// Runs one cycle with `cycle`, checks the invariants, advances the
    /// plant and the world by one true cycle.
    pub fn apply(&mut self, cycle: &Cycle) -> StepOutput {
        let input = cycle.input();
        let out = self.aes.step(&input);
        if let Err(e) = check_step(&self.config, &input, &out, self.previous) {
            panic!("invariant violated at t = {}: {e}\n{out:?}", self.time_s);
        }
        self.previous = Previous { state: out.state };
        self.outputs.push(out);
        self.advance(&out);
        out
    }

    /// One nominal cycle, changed by `edit`.
    pub fn step_with(&mut self, edit: impl FnOnce(&mut Cycle)) -> StepOutput {
        let mut cycle = self.cycle();
        edit(&mut cycle);
        self.apply(&cycle)
    }

    /// One nominal cycle.
    pub fn step(&mut self) -> StepOutput {
        self.step_with(|_| {})
    }

    /// Nominal cycles until the state is `state` (at most `max` cycles).
    pub fn run_until(&mut self, state: AesState, max: usize) -> Option<StepOutput> {
        for _ in 0..max {
            let out = self.step();
            if out.state == state {
                return Some(out);
            }
        }
        None
    }

    fn advance(&mut self, out: &StepOutput) {
        let dt = self.dt();
        let v = self.config.vehicle;
        let u = self.ego.speed_mps.max(0.1);
        let l = v.wheelbase_m();
        let k = v.understeer_gradient_rad_per_mps2();
        let (cf, cr) = (
            v.cornering_stiffness_front_n_per_rad,
            v.cornering_stiffness_rear_n_per_rad,
        );
        let (a, b) = (v.cog_to_front_axle_m, v.cog_to_rear_axle_m);
        let aes_steers = out.state == AesState::InRegulation
            && matches!(
                out.active_mode,
                Some(ControlMode::Steering | ControlMode::Combined)
            );
        let target = if aes_steers {
            out.steering_angle_rad
        } else {
            self.driver_angle_rad
        };
        let tau = STEERING_ACTUATOR_TIME_CONSTANT_S;
        let rate = ((target - self.wheel_angle_rad) / tau)
            .clamp(-v.max_road_wheel_rate_radps, v.max_road_wheel_rate_radps);
        self.wheel_angle_rad += rate * dt;
        let rho_delta = self.wheel_angle_rad / (l + k * u * u);
        let rho_m = out.yaw_moment_nm * (cf + cr)
            / (cf * cr * l * l - v.mass_kg * u * u * (a * cf - b * cr));
        let target_rate = u * (rho_delta + rho_m);
        let r = self.ego.yaw_rate_radps
            + (target_rate - self.ego.yaw_rate_radps) * (dt / 0.15).min(1.0);
        let braking: f64 = out.brake_forces_n.iter().sum();
        let ax = -braking / v.mass_kg;
        self.ego.yaw_rate_radps = r;
        self.ego.accel_x_mps2 = ax;
        self.ego.accel_y_mps2 = u * r;
        self.ego.heading_rad += r * dt;
        self.ego.x_m += self.ego.speed_mps * self.ego.heading_rad.cos() * dt;
        self.ego.y_m += self.ego.speed_mps * self.ego.heading_rad.sin() * dt;
        self.ego.speed_mps = (self.ego.speed_mps + ax * dt).max(0.0);
        for w in &mut self.walkers {
            w.x_m += w.vx_mps * dt;
            w.y_m += w.vy_mps * dt;
        }
        self.time_s += dt;
    }
}

/// The states of `outputs` with repeats removed.
pub fn compressed(outputs: &[StepOutput]) -> Vec<AesState> {
    let mut v: Vec<AesState> = Vec::new();
    for o in outputs {
        if v.last() != Some(&o.state) {
            v.push(o.state);
        }
    }
    v
}

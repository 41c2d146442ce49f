//! Closed-loop runner: plant at the plant rate (default 1 kHz), controller at
//! its own cycle (default 100 Hz) with its request held in between
//! (zero-order hold), perception sampled at the controller cycle.
//!
//! One cycle k at t_k = k·Δt_c: the controller gets [`ControllerInput`]
//! (measurements at t_k, targets as sensed at t_k minus the latency) and
//! returns an [`ActuatorRequest`]; a row is logged; then the plant, the
//! targets and the collision check advance by Δt_c/Δt_p plant steps with the
//! request held. Times are computed as index × step (no accumulated
//! rounding), every operation runs in a fixed order: the same scenario and
//! controller give the same bits.
//!
//! Two ways to drive it: [`run`] with a [`Controller`], or step by step
//! ([`Simulation::input`], then [`Simulation::advance`]) for a controller
//! that lives elsewhere (Python).

use aes_core::geometry::Obb;
use aes_core::math::{abs, hypot, sin_cos, to_f64, wrap_angle};
use aes_core::road::{from_road, to_road, RoadPoint};
use aes_core::Vehicle;

use crate::controllers::AebBaseline;
use crate::error::SimError;
use crate::geometry::{obb_distance_m, obb_intersects};
use crate::perception::{Perception, Pose, SensedObstacle, SensedTarget, WorldObstacle};
use crate::plant::double_track::{DoubleTrack, DoubleTrackOutputs, WHEELS, WHEEL_NAMES};
use crate::plant::{Plant, PlantCommand, PlantState};
use crate::results::{Collision, SimResult, Summary, TimeSeries};
use crate::scenario::{Scenario, TargetKind};
use crate::targets::{ego_gap_m, TargetMotion, TargetPose};

/// What the ego's own sensors measure (ideal: no noise, no drift).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EgoMeasurement {
    /// Odometry X of the CoG in the world (scenario) frame, m.
    pub x_m: f64,
    /// Odometry Y of the CoG in the world frame, m.
    pub y_m: f64,
    /// Odometry heading in the world frame, rad (continuous, not wrapped).
    pub yaw_rad: f64,
    /// Longitudinal velocity v_x (vehicle frame), m/s.
    pub speed_mps: f64,
    /// Lateral velocity v_y (vehicle frame), m/s.
    pub lateral_velocity_mps: f64,
    /// Yaw rate, rad/s.
    pub yaw_rate_radps: f64,
    /// Longitudinal acceleration a_x at the CoG (vehicle frame), m/s².
    pub longitudinal_accel_mps2: f64,
    /// Lateral acceleration a_y at the CoG (vehicle frame), m/s².
    pub lateral_accel_mps2: f64,
    /// Actual road-wheel angle (steering actuator output), rad.
    pub road_wheel_angle_rad: f64,
    /// Wheel spin speeds (FL, FR, RL, RR), rad/s.
    pub wheel_speed_radps: [f64; WHEELS],
    /// Brake torque applied at each wheel (after the ABS), N·m.
    pub brake_torque_nm: [f64; WHEELS],
}

/// The road relative to the ego.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct RoadGeometry {
    /// Arc length of the ego's CoG along the reference line, m.
    pub s_m: f64,
    /// Lateral offset d of the CoG from the reference line, m (left +).
    pub lateral_offset_m: f64,
    /// Ego heading relative to the road tangent, rad.
    pub heading_relative_rad: f64,
    /// Curvature of the road at the ego's offset, κ/(1 − κ·d), 1/m (the
    /// curvature of the road-parallel line through the CoG).
    pub curvature_per_m: f64,
    /// Curvature of the reference line κ, 1/m.
    pub reference_curvature_per_m: f64,
    /// Distance from the CoG to the left edge along the road normal, m (> 0
    /// while the CoG is on the road): left_edge − d.
    pub left_edge_offset_m: f64,
    /// Distance from the CoG to the right edge along the road normal, m
    /// (< 0 while on the road): right_edge − d.
    pub right_edge_offset_m: f64,
    /// Lane width, m.
    pub lane_width_m: f64,
    /// The road's friction coefficient (an ideal estimator).
    pub friction_coefficient: f64,
}

/// Everything a controller gets at one cycle.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ControllerInput {
    /// Time of this cycle, s.
    pub t_s: f64,
    /// Ego measurements.
    pub ego: EgoMeasurement,
    /// Targets as sensed (current vehicle frame, delayed by the latency).
    pub targets: Vec<SensedTarget>,
    /// Static obstacles in range and field of view (current vehicle frame).
    pub obstacles: Vec<SensedObstacle>,
    /// The road relative to the ego.
    pub road: RoadGeometry,
    /// The driver's steering-wheel angle, rad.
    pub driver_steering_wheel_angle_rad: f64,
    /// The driver's steering as a road-wheel angle (÷ steering ratio), rad.
    pub driver_road_wheel_angle_rad: f64,
}

impl ControllerInput {
    /// A vehicle-frame point in the road-aligned frame at the ego (origin at
    /// the CoG, x along the road tangent, y to the left): rotation by the
    /// heading relative to the road.
    #[must_use]
    pub fn vehicle_to_road_frame(&self, x_m: f64, y_m: f64) -> (f64, f64) {
        let (s, c) = sin_cos(self.road.heading_relative_rad);
        (c * x_m - s * y_m, s * x_m + c * y_m)
    }
}

/// What a controller asks for at one cycle (held until the next).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ActuatorRequest {
    /// Road-wheel angle request, rad; `None` leaves the steering to the
    /// driver. Non-finite values are treated as `None`.
    pub road_wheel_angle_rad: Option<f64>,
    /// Brake force request per wheel (FL, FR, RL, RR) at the tyre, N (torque
    /// = force × wheel radius); negative or non-finite values mean 0.
    pub brake_force_n: [f64; WHEELS],
    /// Whether the controller is intervening (defines the activation time).
    pub intervening: bool,
    /// Free-form numeric status, logged as `status.<name>` channels.
    pub status: Vec<(String, f64)>,
    /// Why the controller's function could not run this cycle (an input it
    /// refused, a drivable space it could not build, ...), by field name;
    /// None when it ran. Counted in the summary (`aes_unavailable_*`).
    pub unavailable_reason: Option<&'static str>,
}

/// A controller called at the controller cycle.
pub trait Controller {
    /// Name used in summaries.
    fn name(&self) -> &str {
        "controller"
    }

    /// One cycle at time `t_s`.
    fn step(&mut self, t_s: f64, input: &ControllerInput) -> ActuatorRequest;
}

/// A controller from a closure (tests, quick experiments).
pub struct FnController<F: FnMut(f64, &ControllerInput) -> ActuatorRequest> {
    name: String,
    f: F,
}

impl<F: FnMut(f64, &ControllerInput) -> ActuatorRequest> FnController<F> {
    /// Wraps `f` under `name`.
    pub fn new(name: &str, f: F) -> Self {
        Self {
            name: name.to_owned(),
            f,
        }
    }
}

impl<F: FnMut(f64, &ControllerInput) -> ActuatorRequest> Controller for FnController<F> {
    fn name(&self) -> &str {
        &self.name
    }
    fn step(&mut self, t_s: f64, input: &ControllerInput) -> ActuatorRequest {
        (self.f)(t_s, input)
    }
}

/// The ego body box (vehicle length × width, centred at the body centre).
#[must_use]
pub fn ego_body_obb(vehicle: &Vehicle, pose: &Pose) -> Obb {
    let (s, c) = sin_cos(pose.yaw_rad);
    let off = vehicle.body_center_offset_m();
    Obb::from_validated(
        pose.x_m + c * off,
        pose.y_m + s * off,
        pose.yaw_rad,
        0.5 * vehicle.length_m,
        0.5 * vehicle.width_m,
    )
}

/// Running extrema for the summary.
#[derive(Clone, Debug)]
struct Tracker {
    collision: Option<Collision>,
    min_target: Vec<f64>,
    min_obstacle: f64,
    max_ay: f64,
    max_decel: f64,
    max_yaw_rate: f64,
    max_delta: f64,
    max_departure: f64,
    activation_s: Option<f64>,
    /// First cycle a controller reported itself unavailable, and why.
    unavailable_first: Option<(&'static str, f64)>,
    /// Cycles it reported itself unavailable.
    unavailable_cycles: usize,
}

/// Margin by which a target's circumscribed-circle gap must exceed the
/// closest distance so far before [`Simulation::track`] skips its exact
/// distance, m.
const FAR_GAP_M: f64 = 1e-6;

/// A running closed-loop simulation.
#[derive(Clone, Debug)]
pub struct Simulation {
    scenario: Scenario,
    plant: Plant,
    state: PlantState,
    outputs: DoubleTrackOutputs,
    perception: Perception,
    motions: Vec<TargetMotion>,
    obstacles: Vec<WorldObstacle>,
    cycle: usize,
    cycles_total: usize,
    steps_per_cycle: usize,
    dt_plant_s: f64,
    dt_cycle_s: f64,
    input: ControllerInput,
    visible_now: Vec<bool>,
    series: TimeSeries,
    tracker: Tracker,
    last_request: ActuatorRequest,
    controller_name: String,
    finished: bool,
    t_state_s: f64,
}

fn finite_or(x: f64, fallback: f64) -> f64 {
    if x.is_finite() {
        x
    } else {
        fallback
    }
}

impl Simulation {
    /// Sets up a run of a scenario (validated again here, so that a
    /// scenario built or edited in code cannot bypass the checks).
    ///
    /// # Errors
    /// [`SimError::Scenario`] (file = the scenario's name) for a field out
    /// of range; [`SimError::Config`] when the plant cannot be built from
    /// the scenario's vehicle and plant parameters.
    pub fn new(scenario: &Scenario) -> Result<Self, SimError> {
        scenario.validate(&scenario.name)?;
        scenario
            .ego
            .vehicle
            .validate()
            .map_err(|e| SimError::from_core(&scenario.name, "ego.vehicle", e))?;
        let plant = Plant::new(
            &scenario.ego.vehicle,
            &scenario.plant,
            scenario.road.friction_coefficient,
        )?;
        let k = scenario.road.curvature_per_m;
        let (x0, y0) = from_road(
            RoadPoint {
                s_m: scenario.ego.s_m,
                d_m: scenario.ego.lateral_offset_m,
            },
            k,
        );
        let yaw0 = k * scenario.ego.s_m + scenario.ego.heading_rad;
        let state = plant.initial_state(scenario.ego.speed_mps, x0, y0, yaw0);
        let steps_per_cycle = scenario.plant_steps_per_cycle();
        let dt_cycle_s = 1.0 / scenario.controller_rate_hz;
        let dt_plant_s = dt_cycle_s / to_f64(steps_per_cycle);
        let cycles = libm::round(scenario.duration_s / dt_cycle_s);
        let mut cycles_total: usize = 0;
        // Bounded: duration ≤ 600 s at ≤ 1 kHz.
        while to_f64(cycles_total) < cycles && cycles_total < 1_000_000 {
            cycles_total = cycles_total.saturating_add(1);
        }
        let obstacles = scenario
            .obstacles
            .iter()
            .map(|o| {
                let (x, y) = from_road(
                    RoadPoint {
                        s_m: o.s_m,
                        d_m: o.d_m,
                    },
                    k,
                );
                WorldObstacle {
                    obb: Obb::from_validated(
                        x,
                        y,
                        k * o.s_m + o.heading_rad,
                        0.5 * o.length_m,
                        0.5 * o.width_m,
                    ),
                    occludes: o.occludes,
                }
            })
            .collect();
        let motions = scenario.targets.iter().map(TargetMotion::new).collect();
        let perception = Perception::new(&scenario.sensor, &scenario.ego.vehicle, dt_cycle_s);
        let mut sim = Self {
            scenario: scenario.clone(),
            plant,
            state,
            outputs: DoubleTrackOutputs::default(),
            perception,
            motions,
            obstacles,
            cycle: 0,
            cycles_total,
            steps_per_cycle,
            dt_plant_s,
            dt_cycle_s,
            input: ControllerInput::default(),
            visible_now: Vec::new(),
            series: TimeSeries::new(),
            tracker: Tracker {
                collision: None,
                min_target: vec![f64::INFINITY; scenario.targets.len()],
                min_obstacle: f64::INFINITY,
                max_ay: 0.0,
                max_decel: 0.0,
                max_yaw_rate: 0.0,
                max_delta: 0.0,
                max_departure: 0.0,
                activation_s: None,
                unavailable_first: None,
                unavailable_cycles: 0,
            },
            last_request: ActuatorRequest::default(),
            controller_name: String::from("controller"),
            finished: cycles_total == 0,
            t_state_s: 0.0,
        };
        // Targets whose triggers hold at t = 0, then the first measurement.
        sim.update_target_triggers(0.0);
        sim.outputs = sim
            .plant
            .model
            .evaluate(
                &sim.state.body,
                &crate::plant::double_track::WheelInputs::default(),
            )
            .1;
        sim.track(0.0);
        sim.sense();
        Ok(sim)
    }

    /// The scenario being run.
    #[must_use]
    pub fn scenario(&self) -> &Scenario {
        &self.scenario
    }

    /// The plant (configuration).
    #[must_use]
    pub fn plant(&self) -> &Plant {
        &self.plant
    }

    /// The plant state now.
    #[must_use]
    pub fn plant_state(&self) -> &PlantState {
        &self.state
    }

    /// Time of the current cycle, s.
    #[must_use]
    pub fn time_s(&self) -> f64 {
        to_f64(self.cycle) * self.dt_cycle_s
    }

    /// Whether the run is over (duration reached, or a collision with
    /// `stop_on_collision`).
    #[must_use]
    pub fn is_finished(&self) -> bool {
        self.finished
    }

    /// Sets the controller name used in the summary.
    pub fn set_controller_name(&mut self, name: &str) {
        name.clone_into(&mut self.controller_name);
    }

    /// The controller input of the current cycle.
    #[must_use]
    pub fn input(&self) -> &ControllerInput {
        &self.input
    }

    /// Ground truth of the targets now (world frame).
    #[must_use]
    pub fn target_poses(&self) -> Vec<TargetPose> {
        let k = self.scenario.road.curvature_per_m;
        self.motions.iter().map(|m| m.pose(k)).collect()
    }

    fn ego_pose(&self) -> Pose {
        Pose {
            x_m: self.state.body.x_m,
            y_m: self.state.body.y_m,
            yaw_rad: self.state.body.yaw_rad,
        }
    }

    fn ego_road(&self) -> RoadPoint {
        to_road(
            self.state.body.x_m,
            self.state.body.y_m,
            self.scenario.road.curvature_per_m,
        )
    }

    fn update_target_triggers(&mut self, t_s: f64) {
        let ego_s = self.ego_road().s_m;
        let front = self.scenario.ego.vehicle.cog_to_front_bumper_m();
        for (m, spec) in self.motions.iter_mut().zip(&self.scenario.targets) {
            let gap = ego_gap_m(m.s_m, ego_s, front);
            m.update_triggers(spec, t_s, gap);
        }
    }

    fn driver_angles(&self, t_s: f64) -> (f64, f64) {
        let sw = self.scenario.driver.steering_wheel_angle_at(t_s);
        (sw, sw / self.scenario.ego.vehicle.steering_ratio)
    }

    /// Perception and measurements at the current cycle.
    fn sense(&mut self) {
        let t = self.time_s();
        let pose = self.ego_pose();
        let k = self.scenario.road.curvature_per_m;
        let truth: Vec<(TargetKind, TargetPose)> = self
            .motions
            .iter()
            .zip(&self.scenario.targets)
            .map(|(m, spec)| (spec.kind, m.pose(k)))
            .collect();
        let revealed: Vec<bool> = self.motions.iter().map(|m| m.revealed).collect();
        let frame = self
            .perception
            .sense(&pose, &truth, &revealed, &self.obstacles);
        self.visible_now = frame.visible_now;
        let b = &self.state.body;
        let rp = self.ego_road();
        let road = &self.scenario.road;
        let metric = 1.0 - k * rp.d_m;
        let (sw, rw) = self.driver_angles(t);
        self.input = ControllerInput {
            t_s: t,
            ego: EgoMeasurement {
                x_m: b.x_m,
                y_m: b.y_m,
                yaw_rad: b.yaw_rad,
                speed_mps: b.vx_mps,
                lateral_velocity_mps: b.vy_mps,
                yaw_rate_radps: b.yaw_rate_radps,
                longitudinal_accel_mps2: self.outputs.longitudinal_accel_mps2,
                lateral_accel_mps2: self.outputs.lateral_accel_mps2,
                road_wheel_angle_rad: self.state.road_wheel_angle_rad,
                wheel_speed_radps: b.wheel_speed_radps,
                brake_torque_nm: self.state.applied_brake_torque_nm,
            },
            targets: frame.targets,
            obstacles: frame.obstacles,
            road: RoadGeometry {
                s_m: rp.s_m,
                lateral_offset_m: rp.d_m,
                heading_relative_rad: wrap_angle(b.yaw_rad - k * rp.s_m),
                curvature_per_m: if metric > 0.05 { k / metric } else { k / 0.05 },
                reference_curvature_per_m: k,
                left_edge_offset_m: road.left_edge_m - rp.d_m,
                right_edge_offset_m: road.right_edge_m - rp.d_m,
                lane_width_m: road.lane_width_m,
                friction_coefficient: road.friction_coefficient,
            },
            driver_steering_wheel_angle_rad: sw,
            driver_road_wheel_angle_rad: rw,
        };
    }

    /// Collision, distances and extrema at time `t_s` (every plant step).
    fn track(&mut self, t_s: f64) {
        let vehicle = &self.scenario.ego.vehicle;
        let pose = self.ego_pose();
        let body = ego_body_obb(vehicle, &pose);
        let k = self.scenario.road.curvature_per_m;
        let (evx, evy) = DoubleTrack::world_velocity_mps(&self.state.body);
        let body_radius_m = body.circumscribed_radius_m();
        let mut hit: Option<Collision> = None;
        for ((m, spec), min) in self
            .motions
            .iter()
            .zip(&self.scenario.targets)
            .zip(self.tracker.min_target.iter_mut())
        {
            let p = m.pose(k);
            let ob = p.obb();
            // The circumscribed circles bound the distance from below: a
            // target provably farther than the closest distance so far (by
            // 1 µm, far above rounding) changes neither the minimum nor the
            // contact check, so its exact distance is not needed.
            let gap = hypot(
                ob.center_x_m - body.center_x_m,
                ob.center_y_m - body.center_y_m,
            ) - ob.circumscribed_radius_m()
                - body_radius_m;
            if gap > *min + FAR_GAP_M {
                continue;
            }
            let d = obb_distance_m(&body, &ob);
            if d < *min {
                *min = d;
            }
            if hit.is_none() && obb_intersects(&body, &ob) {
                hit = Some(Collision {
                    time_s: t_s,
                    with: spec.label.clone(),
                    ego_speed_mps: self.state.body.speed_mps(),
                    relative_speed_mps: aes_core::math::hypot(evx - p.vx_mps, evy - p.vy_mps),
                });
            }
        }
        for (o, spec) in self.obstacles.iter().zip(&self.scenario.obstacles) {
            let d = obb_distance_m(&body, &o.obb);
            if d < self.tracker.min_obstacle {
                self.tracker.min_obstacle = d;
            }
            if hit.is_none() && obb_intersects(&body, &o.obb) {
                hit = Some(Collision {
                    time_s: t_s,
                    with: spec.label.clone(),
                    ego_speed_mps: self.state.body.speed_mps(),
                    relative_speed_mps: self.state.body.speed_mps(),
                });
            }
        }
        if self.tracker.collision.is_none() {
            self.tracker.collision = hit;
        }
        let road = &self.scenario.road;
        for (x, y) in body.corners() {
            let rp = to_road(x, y, k);
            let out = (rp.d_m - road.left_edge_m).max(road.right_edge_m - rp.d_m);
            if out > self.tracker.max_departure {
                self.tracker.max_departure = out;
            }
        }
        let t = &mut self.tracker;
        t.max_ay = t.max_ay.max(abs(self.outputs.lateral_accel_mps2));
        t.max_decel = t.max_decel.max(-self.outputs.longitudinal_accel_mps2);
        t.max_yaw_rate = t.max_yaw_rate.max(abs(self.state.body.yaw_rate_radps));
        t.max_delta = t.max_delta.max(abs(self.state.road_wheel_angle_rad));
    }

    /// Logs one row for the current cycle with `request`.
    fn log(&mut self, request: &ActuatorRequest, command: &PlantCommand) {
        let b = &self.state.body;
        let o = &self.outputs;
        let rp = self.ego_road();
        let k = self.scenario.road.curvature_per_m;
        let mut row: Vec<(String, f64)> = vec![
            ("time_s".into(), self.t_state_s),
            ("ego.x_m".into(), b.x_m),
            ("ego.y_m".into(), b.y_m),
            ("ego.yaw_rad".into(), b.yaw_rad),
            ("ego.vx_mps".into(), b.vx_mps),
            ("ego.vy_mps".into(), b.vy_mps),
            ("ego.speed_mps".into(), b.speed_mps()),
            ("ego.yaw_rate_radps".into(), b.yaw_rate_radps),
            ("ego.ax_mps2".into(), o.longitudinal_accel_mps2),
            ("ego.ay_mps2".into(), o.lateral_accel_mps2),
            ("ego.s_m".into(), rp.s_m),
            ("ego.d_m".into(), rp.d_m),
            (
                "ego.heading_relative_rad".into(),
                wrap_angle(b.yaw_rad - k * rp.s_m),
            ),
            ("steer.request_rad".into(), command.road_wheel_angle_rad),
            ("steer.actual_rad".into(), self.state.road_wheel_angle_rad),
            (
                "steer.driver_rad".into(),
                self.input.driver_road_wheel_angle_rad,
            ),
            ("yaw_moment_nm".into(), o.yaw_moment_nm),
            (
                "yaw_moment_longitudinal_nm".into(),
                self.plant
                    .model
                    .longitudinal_yaw_moment_nm(o, self.state.road_wheel_angle_rad),
            ),
            (
                "controller.intervening".into(),
                if request.intervening { 1.0 } else { 0.0 },
            ),
        ];
        for (i, w) in WHEEL_NAMES.iter().enumerate() {
            let g = |a: &[f64; WHEELS]| a.get(i).copied().unwrap_or(f64::NAN);
            row.push((format!("brake.{w}.request_nm"), g(&command.brake_torque_nm)));
            row.push((
                format!("brake.{w}.actuator_nm"),
                g(&self.state.brake_torque_nm),
            ));
            row.push((
                format!("brake.{w}.applied_nm"),
                g(&self.state.applied_brake_torque_nm),
            ));
            row.push((format!("wheel.{w}.speed_radps"), g(&b.wheel_speed_radps)));
            row.push((format!("wheel.{w}.slip_ratio"), g(&b.slip_ratio)));
            row.push((format!("wheel.{w}.slip_angle_rad"), g(&o.slip_angle_rad)));
            row.push((format!("tyre.{w}.fx_n"), g(&o.force_x_n)));
            row.push((format!("tyre.{w}.fy_n"), g(&o.force_y_n)));
            row.push((format!("tyre.{w}.fz_n"), g(&o.normal_load_n)));
        }
        let pose = self.ego_pose();
        let body = ego_body_obb(&self.scenario.ego.vehicle, &pose);
        for (i, m) in self.motions.iter().enumerate() {
            let p = m.pose(k);
            row.push((format!("target{i}.true.x_m"), p.x_m));
            row.push((format!("target{i}.true.y_m"), p.y_m));
            row.push((format!("target{i}.true.heading_rad"), p.heading_rad));
            row.push((format!("target{i}.true.speed_mps"), m.speed_mps));
            row.push((format!("target{i}.true.s_m"), m.s_m));
            row.push((format!("target{i}.true.d_m"), m.d_m));
            row.push((
                format!("target{i}.distance_m"),
                obb_distance_m(&body, &p.obb()),
            ));
            let vis = self.visible_now.get(i).copied().unwrap_or(false);
            row.push((format!("target{i}.visible"), if vis { 1.0 } else { 0.0 }));
            let seen = self.input.targets.iter().find(|s| s.id == i);
            let v = |f: fn(&SensedTarget) -> f64| seen.map_or(f64::NAN, f);
            row.push((format!("target{i}.seen.x_m"), v(|s| s.x_m)));
            row.push((format!("target{i}.seen.y_m"), v(|s| s.y_m)));
            row.push((format!("target{i}.seen.vx_mps"), v(|s| s.vx_mps)));
            row.push((format!("target{i}.seen.vy_mps"), v(|s| s.vy_mps)));
        }
        for (name, value) in &request.status {
            row.push((format!("status.{name}"), *value));
        }
        self.series.push_row(&row);
    }

    /// The plant command for `request` (driver steering when none).
    fn command(&self, request: &ActuatorRequest) -> PlantCommand {
        let driver = self.input.driver_road_wheel_angle_rad;
        let steer = request
            .road_wheel_angle_rad
            .map_or(driver, |d| finite_or(d, driver));
        let r = self.plant.wheel_radius_m();
        PlantCommand {
            road_wheel_angle_rad: steer,
            brake_torque_nm: request.brake_force_n.map(|f| {
                let f = finite_or(f, 0.0);
                if f > 0.0 {
                    f * r
                } else {
                    0.0
                }
            }),
            drive_torque_nm: [0.0; WHEELS],
        }
    }

    /// Applies `request` for one controller cycle and advances the plant,
    /// targets and checks; then senses for the next cycle. Does nothing once
    /// [`Self::is_finished`].
    pub fn advance(&mut self, request: &ActuatorRequest) {
        if self.finished {
            return;
        }
        let t_cycle = self.time_s();
        if let Some(reason) = request.unavailable_reason {
            self.tracker.unavailable_cycles = self.tracker.unavailable_cycles.saturating_add(1);
            if self.tracker.unavailable_first.is_none() {
                self.tracker.unavailable_first = Some((reason, t_cycle));
            }
        }
        if request.intervening && self.tracker.activation_s.is_none() {
            self.tracker.activation_s = Some(t_cycle);
        }
        let command = self.command(request);
        self.log(request, &command);
        self.last_request = request.clone();
        let k = self.scenario.road.curvature_per_m;
        let base = self.cycle.saturating_mul(self.steps_per_cycle);
        for j in 0..self.steps_per_cycle {
            let t_now = to_f64(base.saturating_add(j)) * self.dt_plant_s;
            self.update_target_triggers(t_now);
            for (m, spec) in self.motions.iter_mut().zip(&self.scenario.targets) {
                m.advance(spec, k, self.dt_plant_s);
            }
            self.outputs = self.plant.step(&mut self.state, &command, self.dt_plant_s);
            let t_after = to_f64(base.saturating_add(j).saturating_add(1)) * self.dt_plant_s;
            self.t_state_s = t_after;
            self.track(t_after);
            if self.tracker.collision.is_some() && self.scenario.stop_on_collision {
                self.finished = true;
                break;
            }
        }
        self.cycle = self.cycle.saturating_add(1);
        if self.cycle >= self.cycles_total {
            self.finished = true;
        }
        self.sense();
        if self.finished {
            // Final row: the state at the end, with the last request.
            // (stamped with the state's time: the collision time when the
            // run stopped on contact).
            let last = self.last_request.clone();
            let command = self.command(&last);
            self.log(&last, &command);
        }
    }

    /// Runs one cycle with `controller`.
    pub fn step(&mut self, controller: &mut dyn Controller) {
        if self.finished {
            return;
        }
        let t = self.time_s();
        let request = controller.step(t, &self.input);
        self.advance(&request);
    }

    /// The result so far (the series and the summary).
    #[must_use]
    pub fn result(&self) -> SimResult {
        let t_end = self.t_state_s;
        let rp = self.ego_road();
        let lateral = self
            .tracker
            .activation_s
            .and_then(|t0| Summary::lateral_offset_after(&self.series, t0, 1.0));
        let summary = Summary {
            scenario: self.scenario.name.clone(),
            controller: self.controller_name.clone(),
            simulated_s: t_end,
            collision: self.tracker.collision.is_some(),
            first_collision: self.tracker.collision.clone(),
            impact_speed_mps: self.tracker.collision.as_ref().map(|c| c.ego_speed_mps),
            min_target_distance_m: self
                .tracker
                .min_target
                .iter()
                .fold(f64::INFINITY, |a, b| a.min(*b)),
            min_distance_by_target_m: self
                .scenario
                .targets
                .iter()
                .zip(&self.tracker.min_target)
                .map(|(s, d)| (s.label.clone(), *d))
                .collect(),
            min_obstacle_distance_m: self.tracker.min_obstacle,
            max_lateral_accel_mps2: self.tracker.max_ay,
            max_deceleration_mps2: self.tracker.max_decel,
            max_yaw_rate_radps: self.tracker.max_yaw_rate,
            max_road_wheel_angle_rad: self.tracker.max_delta,
            max_road_departure_m: self.tracker.max_departure,
            activation_time_s: self.tracker.activation_s,
            lateral_offset_1s_after_activation_m: lateral,
            final_speed_mps: self.state.body.speed_mps(),
            final_s_m: rp.s_m,
            final_lateral_offset_m: rp.d_m,
            aes_unavailable_reason: self
                .tracker
                .unavailable_first
                .map(|(reason, _)| reason.to_owned()),
            aes_unavailable_first_s: self.tracker.unavailable_first.map(|(_, t)| t),
            aes_unavailable_cycles: self.tracker.unavailable_cycles,
        };
        SimResult {
            series: self.series.clone(),
            summary,
        }
    }
}

/// Runs `scenario` to the end with `controller`.
///
/// # Errors
/// As [`Simulation::new`].
pub fn run(scenario: &Scenario, controller: &mut dyn Controller) -> Result<SimResult, SimError> {
    let mut sim = Simulation::new(scenario)?;
    sim.set_controller_name(controller.name());
    while !sim.is_finished() {
        sim.step(controller);
    }
    Ok(sim.result())
}

/// A run and the AEB-only baseline on the same scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// The run with the given controller.
    pub controller: SimResult,
    /// The run with [`AebBaseline`] (configured from the scenario's `[aeb]`).
    pub aeb: SimResult,
}

/// Runs `scenario` with `controller` and with the AEB baseline.
///
/// # Errors
/// As [`Simulation::new`].
pub fn run_with_baseline(
    scenario: &Scenario,
    controller: &mut dyn Controller,
) -> Result<Comparison, SimError> {
    let with_controller = run(scenario, controller)?;
    let mut aeb = AebBaseline::new(&scenario.ego.vehicle, &scenario.aeb);
    let baseline = run(scenario, &mut aeb)?;
    Ok(Comparison {
        controller: with_controller,
        aeb: baseline,
    })
}

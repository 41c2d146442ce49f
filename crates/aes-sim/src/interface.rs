//! What a controller sees and asks for: the interface between the
//! closed loop ([`crate::runner`]) and a controller ([`crate::controllers`],
//! [`crate::aes_adapter`], a closure, or Python). Depends on neither side.

use std::borrow::Cow;

use aes_core::math::sin_cos;

use crate::perception::{SensedObstacle, SensedTarget};
use crate::plant::double_track::WHEELS;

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
    /// Numeric status, logged as `status.<name>` channels in this order.
    /// A fixed name (`"aes.state".into()`) is borrowed, not allocated; a
    /// controller with a fixed set of channels builds them from a typed
    /// record (e.g. [`crate::aes_adapter::AesStatus`]).
    pub status: Vec<(Cow<'static, str>, f64)>,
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

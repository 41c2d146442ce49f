//! One logged row per controller cycle (and the final state): a typed
//! [`CycleRecord`] of the ego, steering, brakes, wheels, tyres and targets
//! (true and as seen), written by position into the columns whose names
//! are computed once per run ([`CycleRecord::channel_names`]), then the
//! controller's status channels. No channel name is built on the way: a
//! row allocates nothing once the run's first row has been logged.

use aes_core::math::wrap_angle;

use super::tracking::ego_body_obb;
use super::Simulation;
use crate::geometry::obb_distance_m;
use crate::interface::ActuatorRequest;
use crate::perception::SensedTarget;
use crate::plant::double_track::{WHEELS, WHEEL_NAMES};
use crate::plant::PlantCommand;

/// Channels of the ego and the actuators, in the order of
/// [`CycleRecord::head_values`].
const HEAD_CHANNELS: [&str; 19] = [
    "time_s",
    "ego.x_m",
    "ego.y_m",
    "ego.yaw_rad",
    "ego.vx_mps",
    "ego.vy_mps",
    "ego.speed_mps",
    "ego.yaw_rate_radps",
    "ego.ax_mps2",
    "ego.ay_mps2",
    "ego.s_m",
    "ego.d_m",
    "ego.heading_relative_rad",
    "steer.request_rad",
    "steer.actual_rad",
    "steer.driver_rad",
    "yaw_moment_nm",
    "yaw_moment_longitudinal_nm",
    "controller.intervening",
];

/// Per-wheel channels `<group>.<wheel>.<quantity>`, in the order of
/// [`WheelRecord::values`].
const WHEEL_CHANNELS: [(&str, &str); 9] = [
    ("brake", "request_nm"),
    ("brake", "actuator_nm"),
    ("brake", "applied_nm"),
    ("wheel", "speed_radps"),
    ("wheel", "slip_ratio"),
    ("wheel", "slip_angle_rad"),
    ("tyre", "fx_n"),
    ("tyre", "fy_n"),
    ("tyre", "fz_n"),
];

/// Per-target channels `target<i>.<quantity>`, in the order of
/// [`TargetRecord::values`].
const TARGET_CHANNELS: [&str; 12] = [
    "true.x_m",
    "true.y_m",
    "true.heading_rad",
    "true.speed_mps",
    "true.s_m",
    "true.d_m",
    "distance_m",
    "visible",
    "seen.x_m",
    "seen.y_m",
    "seen.vx_mps",
    "seen.vy_mps",
];

/// One wheel's brake, spin and tyre quantities.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WheelRecord {
    /// Brake torque requested, N·m.
    pub brake_request_nm: f64,
    /// Brake actuator output, N·m.
    pub brake_actuator_nm: f64,
    /// Brake torque applied after the ABS, N·m.
    pub brake_applied_nm: f64,
    /// Spin speed, rad/s.
    pub speed_radps: f64,
    /// Longitudinal slip ratio.
    pub slip_ratio: f64,
    /// Slip angle, rad.
    pub slip_angle_rad: f64,
    /// Tyre force along the wheel, N.
    pub fx_n: f64,
    /// Tyre force across the wheel, N.
    pub fy_n: f64,
    /// Normal load, N.
    pub fz_n: f64,
}

impl WheelRecord {
    fn values(&self) -> [f64; 9] {
        [
            self.brake_request_nm,
            self.brake_actuator_nm,
            self.brake_applied_nm,
            self.speed_radps,
            self.slip_ratio,
            self.slip_angle_rad,
            self.fx_n,
            self.fy_n,
            self.fz_n,
        ]
    }
}

/// One target: ground truth (world frame and road coordinates) and, when
/// seen this cycle, the measurement (current vehicle frame; NaN if not).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TargetRecord {
    /// True centre X, m.
    pub x_m: f64,
    /// True centre Y, m.
    pub y_m: f64,
    /// True heading, rad.
    pub heading_rad: f64,
    /// True speed, m/s.
    pub speed_mps: f64,
    /// True arc length, m.
    pub s_m: f64,
    /// True lateral offset, m.
    pub d_m: f64,
    /// Distance from the ego body, m.
    pub distance_m: f64,
    /// In the sensor's view this cycle.
    pub visible: bool,
    /// Seen x (vehicle frame), m; NaN when not seen.
    pub seen_x_m: f64,
    /// Seen y, m; NaN when not seen.
    pub seen_y_m: f64,
    /// Seen v_x, m/s; NaN when not seen.
    pub seen_vx_mps: f64,
    /// Seen v_y, m/s; NaN when not seen.
    pub seen_vy_mps: f64,
}

impl TargetRecord {
    fn values(&self) -> [f64; 12] {
        [
            self.x_m,
            self.y_m,
            self.heading_rad,
            self.speed_mps,
            self.s_m,
            self.d_m,
            self.distance_m,
            flag(self.visible),
            self.seen_x_m,
            self.seen_y_m,
            self.seen_vx_mps,
            self.seen_vy_mps,
        ]
    }
}

fn flag(b: bool) -> f64 {
    if b {
        1.0
    } else {
        0.0
    }
}

/// The fixed channels of one row (every channel but the controller's
/// status).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CycleRecord {
    /// Time of the plant state, s.
    pub time_s: f64,
    /// Ego X, Y (world), yaw, v_x, v_y, speed, yaw rate, a_x, a_y, s, d,
    /// heading relative to the road (the `ego.*` channels, in order).
    pub ego: [f64; 12],
    /// Road-wheel angle requested, rad.
    pub steer_request_rad: f64,
    /// Road-wheel angle of the actuator, rad.
    pub steer_actual_rad: f64,
    /// The driver's road-wheel angle, rad.
    pub steer_driver_rad: f64,
    /// Yaw moment of the tyre forces, N·m.
    pub yaw_moment_nm: f64,
    /// Its part from the longitudinal forces, N·m.
    pub yaw_moment_longitudinal_nm: f64,
    /// The controller intervenes.
    pub intervening: bool,
    /// FL, FR, RL, RR.
    pub wheels: [WheelRecord; WHEELS],
    /// In scenario order.
    pub targets: Vec<TargetRecord>,
}

impl CycleRecord {
    /// The channel names of a run with `targets` targets, in the order
    /// [`Self::write_values`] writes them.
    #[must_use]
    pub fn channel_names(targets: usize) -> Vec<String> {
        let mut names: Vec<String> = HEAD_CHANNELS.iter().map(|n| (*n).to_owned()).collect();
        for w in WHEEL_NAMES {
            for (group, quantity) in WHEEL_CHANNELS {
                names.push(format!("{group}.{w}.{quantity}"));
            }
        }
        for i in 0..targets {
            for quantity in TARGET_CHANNELS {
                names.push(format!("target{i}.{quantity}"));
            }
        }
        names
    }

    fn head_values(&self) -> [f64; 19] {
        let e = &self.ego;
        [
            self.time_s,
            e[0],
            e[1],
            e[2],
            e[3],
            e[4],
            e[5],
            e[6],
            e[7],
            e[8],
            e[9],
            e[10],
            e[11],
            self.steer_request_rad,
            self.steer_actual_rad,
            self.steer_driver_rad,
            self.yaw_moment_nm,
            self.yaw_moment_longitudinal_nm,
            flag(self.intervening),
        ]
    }

    /// Replaces `out` with the values, in the order of
    /// [`Self::channel_names`].
    pub fn write_values(&self, out: &mut Vec<f64>) {
        out.clear();
        out.extend(self.head_values());
        for w in &self.wheels {
            out.extend(w.values());
        }
        for t in &self.targets {
            out.extend(t.values());
        }
    }
}

impl Simulation {
    /// Fills `self.record` for the current cycle with `request`.
    fn fill_record(&mut self, request: &ActuatorRequest, command: &PlantCommand) {
        let b = &self.state.body;
        let o = &self.outputs;
        let rp = self.ego_road();
        let k = self.scenario.road.curvature_per_m;
        let pose = self.ego_pose();
        let body = ego_body_obb(&self.scenario.ego.vehicle, &pose);
        let r = &mut self.record;
        r.time_s = self.t_state_s;
        r.ego = [
            b.x_m,
            b.y_m,
            b.yaw_rad,
            b.vx_mps,
            b.vy_mps,
            b.speed_mps(),
            b.yaw_rate_radps,
            o.longitudinal_accel_mps2,
            o.lateral_accel_mps2,
            rp.s_m,
            rp.d_m,
            wrap_angle(b.yaw_rad - k * rp.s_m),
        ];
        r.steer_request_rad = command.road_wheel_angle_rad;
        r.steer_actual_rad = self.state.road_wheel_angle_rad;
        r.steer_driver_rad = self.input.driver_road_wheel_angle_rad;
        r.yaw_moment_nm = o.yaw_moment_nm;
        r.yaw_moment_longitudinal_nm = self
            .plant
            .model
            .longitudinal_yaw_moment_nm(o, self.state.road_wheel_angle_rad);
        r.intervening = request.intervening;
        for (i, w) in r.wheels.iter_mut().enumerate() {
            let g = |a: &[f64; WHEELS]| a.get(i).copied().unwrap_or(f64::NAN);
            *w = WheelRecord {
                brake_request_nm: g(&command.brake_torque_nm),
                brake_actuator_nm: g(&self.state.brake_torque_nm),
                brake_applied_nm: g(&self.state.applied_brake_torque_nm),
                speed_radps: g(&b.wheel_speed_radps),
                slip_ratio: g(&b.slip_ratio),
                slip_angle_rad: g(&o.slip_angle_rad),
                fx_n: g(&o.force_x_n),
                fy_n: g(&o.force_y_n),
                fz_n: g(&o.normal_load_n),
            };
        }
        r.targets.clear();
        for (i, m) in self.motions.iter().enumerate() {
            let p = m.pose(k);
            let seen = self.input.targets.iter().find(|s| s.id == i);
            let v = |f: fn(&SensedTarget) -> f64| seen.map_or(f64::NAN, f);
            r.targets.push(TargetRecord {
                x_m: p.x_m,
                y_m: p.y_m,
                heading_rad: p.heading_rad,
                speed_mps: m.speed_mps,
                s_m: m.s_m,
                d_m: m.d_m,
                distance_m: obb_distance_m(&body, &p.obb()),
                visible: self.visible_now.get(i).copied().unwrap_or(false),
                seen_x_m: v(|s| s.x_m),
                seen_y_m: v(|s| s.y_m),
                seen_vx_mps: v(|s| s.vx_mps),
                seen_vy_mps: v(|s| s.vy_mps),
            });
        }
    }

    /// Logs one row for the current cycle with `request`.
    pub(super) fn log(&mut self, request: &ActuatorRequest, command: &PlantCommand) {
        self.fill_record(request, command);
        self.record.write_values(&mut self.row);
        self.series
            .push_record(&self.channels, &self.row, "status.", &request.status);
    }

    /// The typed record of the last logged row.
    #[must_use]
    pub fn last_record(&self) -> &CycleRecord {
        &self.record
    }
}

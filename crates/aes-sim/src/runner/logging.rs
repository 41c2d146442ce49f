//! One logged row per controller cycle (and the final state): the ego,
//! steering, brakes, wheels, tyres, targets (true and as seen) and the
//! controller's status channels.

use aes_core::math::wrap_angle;

use super::tracking::ego_body_obb;
use super::Simulation;
use crate::geometry::obb_distance_m;
use crate::interface::ActuatorRequest;
use crate::perception::SensedTarget;
use crate::plant::double_track::{WHEELS, WHEEL_NAMES};
use crate::plant::PlantCommand;

impl Simulation {
    /// Logs one row for the current cycle with `request`.
    pub(super) fn log(&mut self, request: &ActuatorRequest, command: &PlantCommand) {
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
}

//! Reference controllers: the AEB-only baseline and a do-nothing driver.

use aes_core::math::{abs, cos, sin, GRAVITY_MPS2};
use aes_core::Vehicle;

use crate::interface::{ActuatorRequest, Controller, ControllerInput};
use crate::scenario::Aeb;

/// The driver alone: holds the wheel as the scenario says, never brakes.
#[derive(Clone, Copy, Debug, Default)]
pub struct NoIntervention;

impl Controller for NoIntervention {
    fn name(&self) -> &str {
        "none"
    }
    fn step(&mut self, _t_s: f64, _input: &ControllerInput) -> ActuatorRequest {
        ActuatorRequest::default()
    }
}

/// Horizon of the AEB's time-to-collision search, s.
pub const AEB_TTC_HORIZON_S: f64 = 10.0;

/// A conventional AEB: brakes straight, never steers.
///
/// - **Time to collision** (constant velocities, straight lines): every
///   sensed target and obstacle is a box; in the current vehicle frame its
///   axis-aligned extent moves with its velocity relative to the ego, and the
///   ego occupies x ∈ [rear bumper, front bumper], |y| ≤ w/2 + lateral
///   margin. TTC is the first t ≥ 0 at which the x- and y-extents overlap at
///   the same time (two 1-D interval intersections, exact for these boxes).
/// - **Trigger**: TTC ≤ v/(2a) + t_ramp/2 + t_margin, the TTC at which a stop
///   with a linear ramp to a (then constant a) from speed v just reaches a
///   standing obstacle: stopping distance v·t_ramp/2 + v²/(2a) (to first
///   order in t_ramp) divided by v. Latched until the end of the run.
/// - **Deceleration request** a_req(t) = a·min(1, (t − t_trigger)/t_ramp)
///   (jerk-limited build-up), distributed over the wheels in proportion to
///   their quasi-static loads at a_req (ideal electronic brake-force
///   distribution: F_axle,f = m·a_req·(g·b + a_req·h)/(g·l), half per
///   wheel), each clipped to the vehicle's per-wheel limit.
#[derive(Clone, Debug)]
pub struct AebBaseline {
    config: Aeb,
    vehicle: Vehicle,
    triggered_at_s: Option<f64>,
}

/// Time interval (within [0, ∞)) during which the moving 1-D extent
/// [p − h + v·t, p + h + v·t] meets the fixed interval [lo, hi].
fn overlap_interval(p: f64, h: f64, v: f64, lo: f64, hi: f64) -> Option<(f64, f64)> {
    let (mut t0, mut t1) = (0.0_f64, f64::INFINITY);
    // c + rate·t ≤ 0 for both conditions p − h + v·t ≤ hi and lo ≤ p + h + v·t.
    for (c, rate) in [(p - h - hi, v), (lo - p - h, -v)] {
        if rate == 0.0 {
            if c > 0.0 {
                return None;
            }
        } else if rate > 0.0 {
            t1 = t1.min(-c / rate);
        } else {
            t0 = t0.max(-c / rate);
        }
    }
    (t0 <= t1).then_some((t0, t1))
}

impl AebBaseline {
    /// The baseline for `vehicle` with the scenario's `[aeb]` settings.
    #[must_use]
    pub fn new(vehicle: &Vehicle, config: &Aeb) -> Self {
        Self {
            config: config.clone(),
            vehicle: *vehicle,
            triggered_at_s: None,
        }
    }

    /// Time the AEB triggered, if it did.
    #[must_use]
    pub fn triggered_at_s(&self) -> Option<f64> {
        self.triggered_at_s
    }

    /// TTC threshold v/(2a) + t_ramp/2 + t_margin at speed `speed_mps`, s.
    #[must_use]
    pub fn braking_time_needed_s(&self, speed_mps: f64) -> f64 {
        let v = if speed_mps > 0.0 { speed_mps } else { 0.0 };
        v / (2.0 * self.config.deceleration_mps2)
            + 0.5 * self.config.ramp_time_s
            + self.config.ttc_margin_s
    }

    /// First time to collision over the sensed targets and obstacles, s.
    #[must_use]
    pub fn time_to_collision_s(&self, input: &ControllerInput) -> Option<f64> {
        let ego = &input.ego;
        let front = self.vehicle.cog_to_front_bumper_m();
        let rear = self.vehicle.cog_to_rear_bumper_m();
        let half_w = 0.5 * self.vehicle.width_m + self.config.lateral_margin_m;
        let boxes = input
            .targets
            .iter()
            .map(|t| {
                (
                    t.x_m,
                    t.y_m,
                    t.heading_rad,
                    t.length_m,
                    t.width_m,
                    t.vx_mps,
                    t.vy_mps,
                )
            })
            .chain(
                input
                    .obstacles
                    .iter()
                    .map(|o| (o.x_m, o.y_m, o.heading_rad, o.length_m, o.width_m, 0.0, 0.0)),
            );
        let mut best: Option<f64> = None;
        for (x, y, heading, length, width, vx, vy) in boxes {
            let (c, s) = (abs(cos(heading)), abs(sin(heading)));
            let hx = 0.5 * (c * length + s * width);
            let hy = 0.5 * (s * length + c * width);
            let rvx = vx - ego.speed_mps;
            let rvy = vy - ego.lateral_velocity_mps;
            let (Some((ax, bx)), Some((ay, by))) = (
                overlap_interval(x, hx, rvx, rear, front),
                overlap_interval(y, hy, rvy, -half_w, half_w),
            ) else {
                continue;
            };
            let t0 = ax.max(ay);
            if t0 <= bx.min(by) && t0 <= AEB_TTC_HORIZON_S && best.is_none_or(|b| t0 < b) {
                best = Some(t0);
            }
        }
        best
    }

    /// Per-wheel brake forces (FL, FR, RL, RR) for deceleration `a_mps2`, N.
    #[must_use]
    pub fn brake_forces_n(&self, a_mps2: f64) -> [f64; 4] {
        let v = &self.vehicle;
        let l = v.wheelbase_m();
        let front_share =
            (GRAVITY_MPS2 * v.cog_to_rear_axle_m + a_mps2 * v.cog_height_m) / (GRAVITY_MPS2 * l);
        let front_share = aes_core::math::clamp(front_share, 0.0, 1.0);
        let total = v.mass_kg * a_mps2;
        let f = (0.5 * total * front_share).min(v.max_brake_force_per_wheel_n);
        let r = (0.5 * total * (1.0 - front_share)).min(v.max_brake_force_per_wheel_n);
        [f, f, r, r]
    }
}

impl Controller for AebBaseline {
    fn name(&self) -> &str {
        "aeb"
    }

    fn step(&mut self, t_s: f64, input: &ControllerInput) -> ActuatorRequest {
        let ttc = self.time_to_collision_s(input);
        let needed = self.braking_time_needed_s(input.ego.speed_mps);
        if self.triggered_at_s.is_none() && ttc.is_some_and(|t| t <= needed) {
            self.triggered_at_s = Some(t_s);
        }
        let decel = match self.triggered_at_s {
            None => 0.0,
            Some(t0) => {
                let ramp = self.config.ramp_time_s;
                let f = if ramp > 0.0 {
                    ((t_s - t0) / ramp).min(1.0)
                } else {
                    1.0
                };
                self.config.deceleration_mps2 * f
            }
        };
        ActuatorRequest {
            road_wheel_angle_rad: None,
            brake_force_n: if decel > 0.0 {
                self.brake_forces_n(decel)
            } else {
                [0.0; 4]
            },
            intervening: self.triggered_at_s.is_some(),
            status: vec![
                ("aeb.ttc_s".into(), ttc.unwrap_or(f64::NAN)),
                ("aeb.threshold_s".into(), needed),
                ("aeb.decel_request_mps2".into(), decel),
                (
                    "aeb.active".into(),
                    if self.triggered_at_s.is_some() {
                        1.0
                    } else {
                        0.0
                    },
                ),
            ],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::perception::SensedTarget;
    use crate::scenario::TargetKind;

    fn input_with(target: SensedTarget, speed: f64) -> ControllerInput {
        let mut i = ControllerInput::default();
        i.ego.speed_mps = speed;
        i.targets.push(target);
        i
    }

    fn ped(x: f64, y: f64, vy: f64) -> SensedTarget {
        SensedTarget {
            id: 0,
            kind: TargetKind::Pedestrian,
            x_m: x,
            y_m: y,
            heading_rad: core::f64::consts::FRAC_PI_2,
            vx_mps: 0.0,
            vy_mps: vy,
            length_m: 0.4,
            width_m: 0.6,
            age_s: 0.0,
        }
    }

    #[test]
    fn ttc_of_a_standing_and_a_crossing_target() {
        let v = Vehicle::passenger_car();
        let aeb = AebBaseline::new(&v, &Aeb::default());
        // Standing in the path 30 m ahead of the CoG: the front bumper
        // reaches its near edge (x − 0.3) after (30 − 0.3 − front)/20 s.
        let ttc = aeb
            .time_to_collision_s(&input_with(ped(30.0, 0.0, 0.0), 20.0))
            .unwrap();
        let expected = (30.0 - 0.3 - v.cog_to_front_bumper_m()) / 20.0;
        assert!((ttc - expected).abs() < 1e-12, "{ttc} {expected}");
        // Off the path, not moving: never.
        assert!(aeb
            .time_to_collision_s(&input_with(ped(30.0, 3.0, 0.0), 20.0))
            .is_none());
        // Crossing from the right at 1 m/s, 3 m off: it enters the corridor
        // (|y| ≤ w/2 + margin + 0.2) after (3 − 1.144 − 0.2)/1 = 1.656 s,
        // by which time the ego has long passed x = 10 m (0.33 s): no TTC.
        assert!(aeb
            .time_to_collision_s(&input_with(ped(10.0, -3.0, 1.0), 20.0))
            .is_none());
        // 40 m ahead it is in the corridor when the bumper arrives.
        let ttc = aeb
            .time_to_collision_s(&input_with(ped(40.0, -3.0, 1.0), 20.0))
            .unwrap();
        let arrive = (40.0 - 0.3 - v.cog_to_front_bumper_m()) / 20.0;
        assert!((ttc - arrive).abs() < 1e-12, "{ttc} {arrive}");
    }

    #[test]
    fn brake_forces_sum_to_m_a_and_follow_the_loads() {
        let v = Vehicle::passenger_car();
        let aeb = AebBaseline::new(&v, &Aeb::default());
        let f = aeb.brake_forces_n(6.0);
        let total: f64 = f.iter().sum();
        assert!((total - v.mass_kg * 6.0).abs() < 1e-9);
        // Front share grows with deceleration (load transfer).
        let share = (f[0] + f[1]) / total;
        let static_share = v.cog_to_rear_axle_m / v.wheelbase_m();
        assert!(share > static_share + 0.1);
        // At 11 m/s² the front wheels hit the per-wheel limit.
        let f = aeb.brake_forces_n(11.0);
        assert!((f[0] - v.max_brake_force_per_wheel_n).abs() < 1e-9);
    }
}

//! The phases of [`Aes::step`] after conditioning: plan, monitor, decide and
//! control, each returning its typed part of the events (or of the output).
//! The stabilisation phase after the path ([`Aes::stabilisation_phase`],
//! issue 12) is part of control; a later phase (a braking fallback) goes
//! here as one more method with its own part.

use super::{
    odometry_from_vehicle, scenario_for, Aes, Health, Manoeuvre, Monitored, Planned, StepInput,
    StepOutput,
};
use crate::conditioning::{Conditioned, Conditioning};
use crate::control::stabilisation::{
    is_stable, stabilise, RoadMotion, StabilisationInput, StabilisationState,
};
use crate::control::{ControlInput, ControlMode, ControllerState, MotionController};
use crate::geometry::{frame_from_body, Pose2};
use crate::math::abs;
use crate::planner::{plan_paths, PlanInput};
use crate::ranking::evaluate_paths;
use crate::selection::{
    monitor_active, resample_fine_into, select_controllable_path, PathValidity,
};
use crate::state_machine::{AesState, Check, Events, Transition, TransitionReason};
use crate::step_io::InputIssue;
use crate::trigger::{
    time_to_collision_s, time_to_evade_with_dead_time_s, trigger_decision, TriggerDecision,
    TtcInput,
};
use crate::tuning::Tuning;

/// The actuation a manoeuvre can use with the working actuators: the
/// configured mode, Combined degraded to the remaining actuator, `None` when
/// the configured mode's actuator is faulty.
pub(super) fn available_mode(
    configured: ControlMode,
    steer_ok: bool,
    brake_ok: bool,
) -> Option<ControlMode> {
    match (configured, steer_ok, brake_ok) {
        (ControlMode::Combined, true, true) => Some(ControlMode::Combined),
        (ControlMode::Combined | ControlMode::Steering, true, _) => Some(ControlMode::Steering),
        (ControlMode::Combined | ControlMode::Braking, _, true) => Some(ControlMode::Braking),
        _ => None,
    }
}

impl Aes {
    /// Plan phase (§IV-A…E): plans, evaluates and selects from the current
    /// state against `targets_in_road`, then the trigger: TTC of the
    /// no-intervention path against the TTE of the selected path.
    pub(super) fn plan_phase(&mut self, input: &StepInput, health: &Health) -> Planned {
        let feasible = self.plan_now(input, health);
        let tte_s = self
            .selected
            .and_then(|i| self.path_set.paths().get(i))
            .map_or(f64::INFINITY, |p| {
                // The planner's dead segment (the steering setpoint delay)
                // counts in full in the time to evade.
                let dead_s = if scenario_for(health.plan_mode, self.config.tuning.use_prebraking)
                    .steering()
                {
                    self.config.vehicle.steering_delay_s
                } else {
                    0.0
                };
                time_to_evade_with_dead_time_s(p, &self.config.tuning, dead_s)
            });
        let ttc_s = self.ttc_now(input);
        Planned {
            feasible_path: Check::from_outcome(feasible),
            trigger: Some(trigger_decision(ttc_s, tte_s, &self.config.tuning)),
            ttc_s,
            tte_s,
        }
    }

    /// Monitor phase (§IV-D) while regulating: the active path re-checked in
    /// its own frame, the TTC of the no-intervention path, and a replan
    /// when the check failed. Outside regulation every check is
    /// `NotChecked`.
    pub(super) fn monitor_phase(
        &mut self,
        input: &StepInput,
        health: &Health,
        conditioning: &Conditioning,
        regulating: bool,
    ) -> Monitored {
        let mut out = Monitored {
            manoeuvre_complete: false,
            active_path: Check::NotChecked,
            replan: Check::NotChecked,
            // In regulation without a path to drive (its resampling
            // failed): the manoeuvre cannot be completed.
            no_path: self.sm_state.state == AesState::InRegulation && self.manoeuvre.is_none(),
            ttc_s: f64::INFINITY,
            dropped_targets: None,
        };
        if !regulating {
            return out;
        }
        if let Some(m) = self.manoeuvre.as_ref() {
            let tau = input.time_s - m.start_time_s;
            out.manoeuvre_complete = !(tau < m.path.duration_s());
            if health.usable && !out.manoeuvre_complete {
                let path_from_vehicle =
                    frame_from_body(m.odometry_from_path, odometry_from_vehicle(&input.ego));
                let (_, dropped) = conditioning.targets_in_frame_on_road(
                    input.targets,
                    path_from_vehicle,
                    input.ego.speed_mps,
                    m.drivable.road_curvature_per_m(),
                    &mut self.targets_in_path,
                );
                out.dropped_targets = Some(dropped);
                // On the trigger's own grid with half the safety margin: an
                // unchanged world keeps the accepted path valid; the other
                // half is the tracking-error bound (docs/paper-notes.md,
                // "The emergency policy", 4).
                let validity = monitor_active(
                    &m.path,
                    tau,
                    &self.config.vehicle,
                    &self.config.tuning,
                    &self.targets_in_path,
                    &m.drivable,
                );
                // A Combined path needs both actuators: after losing one,
                // replan with the capability of the remaining one.
                let degraded =
                    m.mode == ControlMode::Combined && health.mode != Some(ControlMode::Combined);
                out.active_path = Check::from_outcome(validity == PathValidity::Valid && !degraded);
            }
        }
        if health.usable {
            // The TTC reported during the manoeuvre (paper Fig. sim2).
            out.ttc_s = self.ttc_now(input);
        }
        if out.active_path.failed() {
            // Replan from the current state in the road frame at now.
            out.replan = Check::from_outcome(self.plan_now(input, health));
        }
        out
    }

    /// Decide (§IV-F): the state machine on `events`; hands the selected
    /// path to motion control when a manoeuvre starts or is replanned, and
    /// drops it when the manoeuvre ends. Returns the transition and whether
    /// the start / the replan took effect.
    pub(super) fn decide(
        &mut self,
        input: &StepInput,
        events: &Events,
        plan_mode: ControlMode,
    ) -> (Transition, bool, bool) {
        let transition = self.state_machine.step(&mut self.sm_state, events);
        if transition.stop_manoeuvre || transition.state != AesState::InRegulation {
            self.manoeuvre = None;
            self.fine_path.clear();
        }
        let (mut started, mut replanned) = (false, false);
        if transition.start_manoeuvre {
            started = self.activate_selected(input, plan_mode);
            self.controller_state = ControllerState::default();
            self.stabilisation_state = StabilisationState::default();
        } else if transition.replan {
            replanned = self.activate_selected(input, plan_mode);
            if replanned {
                self.replans = self.replans.saturating_add(1);
            }
        }
        (transition, started, replanned)
    }

    /// The output of the cycle before motion control.
    pub(super) fn output(
        &self,
        cond: &Conditioned,
        plan: &Planned,
        monitor: &Monitored,
        decision: (Transition, bool, bool),
        planned: bool,
    ) -> StepOutput {
        let (transition, started, replanned) = decision;
        // Counters of this cycle only (the set of an earlier cycle stays
        // available through `path_set()`).
        let (selected_index, paths_planned, paths_feasible) = if planned {
            (
                self.selected,
                self.path_set.len(),
                self.evaluations.iter().filter(|e| e.feasible).count(),
            )
        } else {
            (None, 0, 0)
        };
        StepOutput {
            state: transition.state,
            reason: transition.reason,
            trigger: plan.trigger.unwrap_or(TriggerDecision::None),
            ttc_s: if plan.trigger.is_some() {
                plan.ttc_s
            } else {
                monitor.ttc_s
            },
            tte_s: plan.tte_s,
            steering_angle_rad: 0.0,
            yaw_moment_nm: 0.0,
            brake_forces_n: [0.0; 4],
            lateral_error_m: 0.0,
            heading_error_rad: 0.0,
            replanned,
            started,
            selected_index,
            paths_planned,
            paths_feasible,
            manoeuvre_time_s: None,
            targets_in_range: cond.targets_in_range,
            dropped_targets: monitor.dropped_targets.unwrap_or(cond.dropped_targets),
            input_issue: cond.input_issue,
            active_path_invalid: monitor.active_path.failed(),
            active_mode: None,
            time_issue: cond.time_issue,
            unavailable_reason: match cond.input_issue {
                InputIssue::Invalid(field) => Some(field),
                InputIssue::None => self.plan_error.map(|e| e.field()),
            },
            deceleration_request_mps2: 0.0,
            intervention: crate::policy::Intervention::None,
            braking_avoids: true,
        }
    }

    /// Control phase (§IV-G): the motion controller along the fine path in
    /// regulation; otherwise the driver's measured angle passes through (0
    /// when it is not finite or beyond the ±1.5 rad the validation accepts).
    pub(super) fn control_phase(
        &mut self,
        input: &StepInput,
        health: &Health,
        out: &mut StepOutput,
    ) {
        let driver_angle_rad = input.driver_steering_angle_rad;
        out.steering_angle_rad = if driver_angle_rad.is_finite() && abs(driver_angle_rad) <= 1.5 {
            driver_angle_rad
        } else {
            0.0
        };
        if self.sm_state.state != AesState::InRegulation {
            return;
        }
        if out.reason == TransitionReason::Stabilising {
            self.stabilisation_phase(input, health, out);
            return;
        }
        let Some(m) = self.manoeuvre.as_ref() else {
            return;
        };
        let tau = input.time_s - m.start_time_s;
        out.manoeuvre_time_s = Some(if tau.is_finite() { tau } else { 0.0 });
        let control_input = ControlInput {
            path_samples: self.fine_path.samples(),
            ego_in_path_frame: frame_from_body(
                m.odometry_from_path,
                odometry_from_vehicle(&input.ego),
            ),
            speed_mps: input.ego.speed_mps,
            lateral_velocity_mps: input.ego.lateral_velocity_mps,
            yaw_rate_radps: input.ego.yaw_rate_radps,
            accel_x_mps2: input.ego.accel_x_mps2,
            accel_y_mps2: input.ego.accel_y_mps2,
            driver_steering_angle_rad: out.steering_angle_rad,
            mode: self.config.mode,
            mu: input.mu,
            dt_s: self.config.cycle_dt_s,
            steer_actuator_ok: health.steer_ok,
            brake_actuator_ok: health.brake_ok,
        };
        let controller =
            MotionController::from_validated(&self.config.vehicle, &self.config.tuning);
        let c = controller.step(&mut self.controller_state, &control_input);
        out.steering_angle_rad = c.steering_angle_rad;
        out.yaw_moment_nm = c.yaw_moment_nm;
        out.brake_forces_n = c.brake_forces_n;
        out.lateral_error_m = c.errors.lateral_error_m;
        out.heading_error_rad = c.errors.heading_error_rad;
        out.active_mode = c.active_mode;
        self.evasion_braking(input, health, c.commanded_yaw_moment_nm, out);
    }

    /// The car's motion relative to the road, as measured this cycle.
    fn road_motion(input: &StepInput) -> RoadMotion {
        RoadMotion {
            speed_mps: input.ego.speed_mps,
            yaw_rate_radps: input.ego.yaw_rate_radps,
            lateral_velocity_mps: input.ego.lateral_velocity_mps,
            heading_to_road_rad: input.heading_to_road_rad,
            road_curvature_per_m: input.drivable.road_curvature_per_m(),
        }
    }

    /// The hand-back test of the decide phase
    /// ([`crate::control::stabilisation::is_stable`]), from the ego's own
    /// measurements (it needs no perception).
    pub(super) fn vehicle_stable(&self, input: &StepInput) -> bool {
        is_stable(&self.config.tuning, &Self::road_motion(input))
    }

    /// Stabilisation phase ([`crate::control::stabilisation`]): after the
    /// path is complete (or became infeasible without a replan) and until
    /// the car is stable enough to hand back, hold its course along the
    /// road towards the path's end lane, and brake.
    fn stabilisation_phase(&mut self, input: &StepInput, health: &Health, out: &mut StepOutput) {
        // The end lane's offset from the ego, in the path's road frame,
        // after a complete path; after an infeasible one (its end lane is
        // not known to be free) the course is held where the car is.
        let complete = |m: &Manoeuvre| !(input.time_s - m.start_time_s < m.path.duration_s());
        let lane_offset_m = self
            .manoeuvre
            .as_ref()
            .filter(|m| complete(m))
            .map_or(0.0, |m| {
                let kappa = m.path.road_curvature_per_m();
                let end = m.path.sample_at(m.path.duration_s());
                let ego = frame_from_body(m.odometry_from_path, odometry_from_vehicle(&input.ego));
                let offset = crate::road::to_road(end.x_m, end.y_m, kappa).d_m
                    - crate::road::to_road(ego.x_m, ego.y_m, kappa).d_m;
                if offset.is_finite() {
                    offset
                } else {
                    0.0
                }
            });
        if let Some(m) = self.manoeuvre.as_ref() {
            let tau = input.time_s - m.start_time_s;
            out.manoeuvre_time_s = Some(if tau.is_finite() { tau } else { 0.0 });
        }
        let steer = health.steer_ok && self.config.mode != ControlMode::Braking;
        let brake = health.brake_ok && self.config.mode != ControlMode::Steering;
        let c = stabilise(
            &self.config.vehicle,
            &self.config.tuning,
            &mut self.stabilisation_state,
            &StabilisationInput {
                motion: Self::road_motion(input),
                accel_y_mps2: input.ego.accel_y_mps2,
                accel_x_mps2: input.ego.accel_x_mps2,
                lane_offset_m,
                measured_steering_angle_rad: out.steering_angle_rad,
                mu: input.mu,
                dt_s: self.config.cycle_dt_s,
                // Only the actuation the AES is configured for (braking-only
                // never steers, steering-only never brakes).
                steer_ok: steer,
                brake_ok: brake,
            },
        );
        out.steering_angle_rad = c.steering_angle_rad;
        out.yaw_moment_nm = c.yaw_moment_nm;
        out.brake_forces_n = c.brake_forces_n;
        out.active_mode = match (steer, brake) {
            (true, true) => Some(ControlMode::Combined),
            (true, false) => Some(ControlMode::Steering),
            (false, true) => Some(ControlMode::Braking),
            (false, false) => None,
        };
        // The stabilisation is the end of the evasion (its braking, the
        // request the forces carry).
        out.deceleration_request_mps2 = c.deceleration_mps2;
        out.intervention = if c.deceleration_mps2 > 0.0 {
            crate::policy::Intervention::EvadingWithBraking
        } else {
            crate::policy::Intervention::Evading
        };
    }

    /// Plans, evaluates and selects from the ego's current state, in the
    /// road-aligned frame at now (`targets_in_road`). Returns whether a
    /// feasible path was selected.
    fn plan_now(&mut self, input: &StepInput, health: &Health) -> bool {
        let tuning = &self.config.tuning;
        let ego = &input.ego;
        let brake_effectiveness = if health.brake_ok { 1.0 } else { 0.0 };
        let plan_input = PlanInput {
            speed_mps: ego.speed_mps,
            yaw_rate_radps: ego.yaw_rate_radps,
            heading_rad: input.heading_to_road_rad,
            road_curvature_per_m: input.drivable.road_curvature_per_m(),
            left_limit_m: input.drivable.left_limit_m(),
            right_limit_m: input.drivable.right_limit_m(),
            accel_x_mps2: ego.accel_x_mps2,
            mu_front: input.mu,
            mu_rear: input.mu,
            brake_effectiveness_front: brake_effectiveness,
            brake_effectiveness_rear: brake_effectiveness,
            scenario: scenario_for(health.plan_mode, tuning.use_prebraking),
        };
        self.selected = None;
        let vehicle = &self.config.vehicle;
        if let Err(e) = plan_paths(vehicle, tuning, &plan_input, &mut self.path_set) {
            self.path_set.clear();
            self.evaluations.clear();
            self.plan_error = Some(e);
            return false;
        }
        let paths = self.path_set.paths();
        let evaluated = evaluate_paths(
            vehicle,
            tuning,
            paths,
            &self.targets_in_road,
            input.drivable,
            &mut self.evaluations,
        );
        if let Err(e) = evaluated {
            self.evaluations.clear();
            self.plan_error = Some(e);
            return false;
        }
        self.selected = select_controllable_path(&self.evaluations, paths, tuning.fine_dt_s);
        // A replan in regulation whose every path fails only by the
        // tracking-error bound: the alternative is an abort from a car
        // already swerving, so the paths are taken with the bare safety
        // margin (docs/paper-notes.md, "Tracking-error bound"). A new
        // evasion (from Monitoring) keeps the bound: its alternative is
        // the braking of the AEB-only car.
        if self.selected.is_none()
            && self.sm_state.state == AesState::InRegulation
            && tuning.tracking_lag_s > 0.0
        {
            let bare = Tuning {
                tracking_lag_s: 0.0,
                ..tuning.clone()
            };
            if evaluate_paths(
                vehicle,
                &bare,
                paths,
                &self.targets_in_road,
                input.drivable,
                &mut self.evaluations,
            )
            .is_ok()
            {
                self.selected =
                    select_controllable_path(&self.evaluations, paths, tuning.fine_dt_s);
            } else {
                self.evaluations.clear();
            }
        }
        self.selected.is_some()
    }

    /// Time to collision of the no-intervention path from the ego's current
    /// state (constant speed and curvature), against `targets_in_road`.
    pub(super) fn ttc_now(&self, input: &StepInput) -> f64 {
        time_to_collision_s(
            &self.config.vehicle,
            &self.config.tuning,
            &TtcInput {
                speed_mps: input.ego.speed_mps,
                yaw_rate_radps: input.ego.yaw_rate_radps,
                heading_rad: input.heading_to_road_rad,
                road_curvature_per_m: input.drivable.road_curvature_per_m(),
                // The classical constant-speed TTC.
                accel_x_mps2: 0.0,
            },
            &self.targets_in_road,
        )
    }

    /// Makes the selected path of this cycle the active one, with its frame
    /// at the ego's current pose turned to the road.
    fn activate_selected(&mut self, input: &StepInput, mode: ControlMode) -> bool {
        let Some(path) = self
            .selected
            .and_then(|i| self.path_set.paths().get(i))
            .copied()
        else {
            return false;
        };
        if resample_fine_into(&path, &self.config.tuning, &mut self.fine_path).is_err() {
            return false;
        }
        self.manoeuvre = Some(Manoeuvre {
            path,
            odometry_from_path: Pose2 {
                x_m: input.ego.x_m,
                y_m: input.ego.y_m,
                heading_rad: input.ego.heading_rad - input.heading_to_road_rad,
            },
            start_time_s: input.time_s,
            drivable: input.drivable.clone(),
            mode,
        });
        true
    }
}

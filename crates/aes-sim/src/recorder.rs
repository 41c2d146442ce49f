//! The AES in the loop with a record of what it acted on: [`AesRecorder`]
//! wraps [`AesController`] and keeps
//!
//! - the path set the AES planned at each event it acted on
//!   ([`PlanSnapshot`]: the trigger, every replan, the abort), so that the
//!   candidate paths can be drawn without planning again;
//! - the monitor TTC, logged as `monitor.ttc_s` at *every* cycle: the time
//!   to collision of the ego's current motion against the sensed targets
//!   and obstacles, computed with the core's own
//!   `trigger::time_to_collision_s` on the targets the adapter hands to the
//!   AES ([`crate::aes_adapter::core_target`]), moved into the road-aligned
//!   frame at the ego as `Aes::step` moves them. The AES itself reports
//!   `aes.ttc_s` only while it plans (∞ in regulation); outside regulation
//!   the two are the same computation (checked by the Python suite);
//! - `monitor.dropped`: how many sensed objects in range did not fit the
//!   monitor's `TargetSet` this cycle (counted, never silently lost).
//!
//! The Python `run_scenario(..., controller="aes")` is this recorder.

use aes_core::math::{hypot, to_f64};
use aes_core::path::Path;
use aes_core::ranking::PathEvaluation;
use aes_core::state_machine::AesState;
use aes_core::target::{Target, TargetSet};
use aes_core::trigger::{time_to_collision_s, TtcInput};
use aes_core::{Tuning, Vehicle};

use crate::aes_adapter::{core_target, AesController};
use crate::error::SimError;
use crate::interface::{ActuatorRequest, Controller, ControllerInput};
use crate::scenario::Scenario;

/// The event at which a [`PlanSnapshot`] was taken.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum PlanEvent {
    /// The cycle the manoeuvre started.
    Trigger,
    /// A cycle that switched to a replanned path.
    Replan,
    /// The first cycle in Aborted.
    Abort,
}

impl PlanEvent {
    /// `"trigger"`, `"replan"` or `"abort"`.
    #[must_use]
    pub const fn as_str(self) -> &'static str {
        match self {
            Self::Trigger => "trigger",
            Self::Replan => "replan",
            Self::Abort => "abort",
        }
    }
}

/// The path set of one planning cycle the AES acted on.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanSnapshot {
    /// Why it was taken.
    pub event: PlanEvent,
    /// Time of the cycle, s.
    pub time_s: f64,
    /// X of the path set's frame (road-aligned at the ego's CoG) in the
    /// world frame, m.
    pub frame_x_m: f64,
    /// Y of that frame in the world frame, m.
    pub frame_y_m: f64,
    /// Heading of that frame in the world frame (the road tangent), rad.
    pub frame_heading_rad: f64,
    /// Ego speed at the cycle, m/s.
    pub speed_mps: f64,
    /// The planned paths, in the path set's order.
    pub paths: Vec<Path>,
    /// Their evaluations, same order.
    pub evaluations: Vec<PathEvaluation>,
    /// Index of the selected path, if any.
    pub selected: Option<usize>,
}

/// The monitor TTC of the ego's current motion (module docs).
#[derive(Clone, Debug)]
struct Monitor {
    vehicle: Vehicle,
    tuning: Tuning,
    targets: TargetSet,
}

impl Monitor {
    /// (TTC, s; objects in range that did not fit).
    fn ttc_s(&mut self, input: &ControllerInput) -> (f64, usize) {
        self.targets.clear();
        let mut dropped: usize = 0;
        let range = self.tuning.max_target_range_m;
        let psi = input.road.heading_relative_rad;
        let sensed = input.targets.iter().map(core_target);
        let obstacles = input
            .obstacles
            .iter()
            .map(|o| Target::stationary(o.x_m, o.y_m, o.heading_rad, o.length_m, o.width_m));
        for mut target in sensed.chain(obstacles) {
            let (x_m, y_m) = input.vehicle_to_road_frame(target.x_m, target.y_m);
            // NaN positions are out of range, as in `Aes::step`.
            if !(hypot(x_m, y_m) <= range) {
                continue;
            }
            target.x_m = x_m;
            target.y_m = y_m;
            target.heading_rad += psi;
            if self.targets.push(target).is_err() {
                dropped = dropped.saturating_add(1);
            }
        }
        let e = &input.ego;
        let ttc = time_to_collision_s(
            &self.vehicle,
            &self.tuning,
            &TtcInput {
                speed_mps: if e.speed_mps > 0.0 { e.speed_mps } else { 0.0 },
                yaw_rate_radps: e.yaw_rate_radps,
                heading_rad: psi,
                road_curvature_per_m: input.road.curvature_per_m,
                accel_x_mps2: 0.0,
            },
            &self.targets,
        );
        (ttc, dropped)
    }
}

/// The AES in the loop, recording its path sets and the monitor TTC
/// (module docs).
#[derive(Clone, Debug)]
pub struct AesRecorder {
    aes: AesController,
    monitor: Monitor,
    plans: Vec<PlanSnapshot>,
    last_state: Option<AesState>,
}

impl AesRecorder {
    /// The AES of `scenario` ([`AesController::new`]) with an empty record.
    ///
    /// # Errors
    /// As [`AesController::new`].
    pub fn new(scenario: &Scenario) -> Result<Self, SimError> {
        Ok(Self {
            aes: AesController::new(scenario)?,
            monitor: Monitor {
                vehicle: scenario.ego.vehicle,
                tuning: scenario.tuning.clone(),
                targets: TargetSet::new(),
            },
            plans: Vec::new(),
            last_state: None,
        })
    }

    /// The wrapped controller.
    #[must_use]
    pub fn controller(&self) -> &AesController {
        &self.aes
    }

    /// The path sets recorded so far, in time order.
    #[must_use]
    pub fn plans(&self) -> &[PlanSnapshot] {
        &self.plans
    }

    /// The recorded path sets (consumes the recorder).
    #[must_use]
    pub fn into_plans(self) -> Vec<PlanSnapshot> {
        self.plans
    }

    fn snapshot(&mut self, event: PlanEvent, t_s: f64, input: &ControllerInput) {
        let aes = self.aes.aes();
        let e = &input.ego;
        self.plans.push(PlanSnapshot {
            event,
            time_s: t_s,
            frame_x_m: e.x_m,
            frame_y_m: e.y_m,
            frame_heading_rad: e.yaw_rad - input.road.heading_relative_rad,
            speed_mps: e.speed_mps,
            paths: aes.path_set().paths().to_vec(),
            evaluations: aes.evaluations().to_vec(),
            selected: self.aes.last_output().and_then(|o| o.selected_index),
        });
    }
}

impl Controller for AesRecorder {
    fn name(&self) -> &str {
        "aes"
    }

    fn step(&mut self, t_s: f64, input: &ControllerInput) -> ActuatorRequest {
        let mut request = self.aes.step(t_s, input);
        if let Some(out) = self
            .aes
            .last_output()
            .copied()
            .filter(|_| self.aes.stepped())
        {
            if out.started {
                self.snapshot(PlanEvent::Trigger, t_s, input);
            } else if out.replanned {
                self.snapshot(PlanEvent::Replan, t_s, input);
            } else if out.state == AesState::Aborted && self.last_state != Some(AesState::Aborted) {
                self.snapshot(PlanEvent::Abort, t_s, input);
            }
            self.last_state = Some(out.state);
        }
        let (ttc, dropped) = self.monitor.ttc_s(input);
        request.status.push(("monitor.ttc_s".into(), ttc));
        request
            .status
            .push(("monitor.dropped".into(), to_f64(dropped)));
        request
    }
}

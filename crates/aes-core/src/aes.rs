//! The one-call real-time step: every block of the paper in one cycle.
//!
//! [`Aes::step`] runs the paper's Fig. "Proposed architecture" as five
//! phases, each a method that returns its typed part of the state
//! machine's [`Events`]:
//!
//! 1. **Condition** ([`crate::conditioning`]): validate the ego state and
//!    time, check the time sequence, drop implausible targets and move the
//!    rest from the vehicle frame into the road-aligned frame at now
//!    (`targets_in_road`, by `road_from_vehicle`).
//! 2. **Plan** (§IV-A…E, `aes/phases.rs`) whenever the state plans paths
//!    (Monitoring, Warning), targets are in range and the threat gate
//!    ([`crate::threat`]) cannot prove that none of them can touch the
//!    no-intervention prediction within the TTC horizon (when it can, the
//!    trigger is an evaluated "no threat", TTC = TTE = +∞, no path is
//!    searched and the braking facts are "no threat": the decisions of the
//!    exhaustive cycle, at a fraction of its work): capability
//!    estimation, path generation, rejection, ranking and selection from
//!    the current state, then the trigger (TTC of the no-intervention path
//!    against the TTE of the selected path). Returns the path search's
//!    [`Check`] and the trigger decision.
//! 3. **Monitor** (§IV-D, `aes/phases.rs`) in regulation: the path
//!    driven since the trigger is re-checked from the current path time
//!    against the current targets (`targets_in_path`, carried into the
//!    path's frame through the odometry); when it fails, **replanning**
//!    plans a new set from the current state (§IV-B "Replanning concept").
//!    Returns the active path's and the replan's [`Check`]s.
//! 4. **Decide** (§IV-F, [`crate::state_machine`]): the events of 1–3 and
//!    the faults; a check that did not run is [`Check::NotChecked`], never
//!    "fine". Starting or replanning a manoeuvre hands its path on.
//! 5. **Control** (§IV-G, [`crate::control`]) along the fine resampling of
//!    the active path, with the path's pre-braking (scenarios 1–3)
//!    allocated together with the yaw moment (`aes/emergency.rs`).
//! 6. **Brake** ([`crate::policy`], `aes/emergency.rs`): every cycle with a
//!    fresh world, between 3 and 4, the braking facts (a braked
//!    no-intervention path against the predicted targets,
//!    [`crate::braking`]); the trigger the state machine sees is held at
//!    Warning while braking alone still avoids. After 5, whenever no
//!    evasion runs, the last-moment braking, the mitigation braking when
//!    braking cannot avoid (before the trigger, without a feasible path,
//!    after an abort), released by the driver's brake override;
//!    [`StepOutput::deceleration_request_mps2`] and the brake forces carry
//!    it, [`StepOutput::intervention`] names the acting branch.
//!
//! The step never allocates, never panics and is bounded: every loop runs
//! over a fixed-capacity collection. Invalid per-cycle inputs never reach
//! the maths: a non-finite ego state or time is a system error (no new
//! intervention; a running one is aborted as a malfunction), an invalid
//! target is dropped and counted in [`StepOutput::dropped_targets`]. A time
//! that does not advance makes the cycle stale (treated as a perception
//! failure), a jump of more than `time_gap.max_time_gap_cycles` cycles
//! aborts a running manoeuvre ([`TimeIssue`]).
//!
//! # Example
//!
//! A car at 20 m/s towards a stopped car 40 m ahead on a straight road:
//! the AES initialises, monitors, and steers around it once braking alone
//! can no longer avoid it.
//!
//! ```
//! use aes_core::aes::{Aes, AesConfig, EgoState, StepInput};
//! use aes_core::drivable::DrivableSpace;
//! use aes_core::state_machine::AesState;
//! use aes_core::target::{Target, TargetSet};
//! use aes_core::{Tuning, Vehicle};
//!
//! let mut aes = Aes::new(AesConfig::standard(Vehicle::passenger_car(), Tuning::standard()))?;
//! // Free from 1.75 m right to 5.25 m left of the ego (a lane to the left),
//! // in 0.5 m strips over 80 m, straight road.
//! let drivable = DrivableSpace::new(5.25, -1.75, 0.5, 80.0, 0.0)?;
//! let (dt_s, speed_mps) = (0.01, 20.0);
//! let mut states = Vec::new();
//! let mut started = None;
//! for k in 0..300_u32 {
//!     let time_s = f64::from(k) * dt_s;
//!     // The ego drives straight on; the stopped car is `gap_m` ahead of its CoG.
//!     let gap_m = 40.0 - speed_mps * time_s;
//!     let mut targets = TargetSet::new();
//!     targets.push(Target::stationary(gap_m, 0.0, 0.0, 4.5, 1.8))?;
//!     let ego = EgoState {
//!         x_m: speed_mps * time_s,
//!         speed_mps,
//!         ..EgoState::default()
//!     };
//!     let out = aes.step(&StepInput::nominal(time_s, ego, &targets, &drivable));
//!     assert!(out.steering_angle_rad.is_finite());
//!     assert!(out.brake_forces_n.iter().all(|f| f.is_finite() && *f >= 0.0));
//!     states.push(out.state);
//!     if out.started {
//!         started = Some(out);
//!         break;
//!     }
//! }
//! // Off → Standby → Monitoring (→ Warning) → InRegulation.
//! assert_eq!(states.first(), Some(&AesState::Standby));
//! assert!(states.contains(&AesState::Monitoring));
//! let start = started.expect("the AES steers around the stopped car");
//! assert_eq!(start.state, AesState::InRegulation);
//! // A threat (finite TTC, no contact yet), a verified path, and the
//! // controller acting from the first cycle.
//! assert!(start.ttc_s > 0.0 && start.ttc_s.is_finite() && start.tte_s.is_finite());
//! assert!(start.selected_index.is_some() && start.active_mode.is_some());
//! # Ok::<(), aes_core::AesError>(())
//! ```

mod accessors;
mod emergency;
mod facts;
mod phases;

use heapless::Vec;

use crate::conditioning::{Conditioning, TimeState};
use crate::control::stabilisation::StabilisationState;
use crate::control::{ControlMode, ControllerState};
use crate::drivable::DrivableSpace;
use crate::error::AesError;
use crate::geometry::Pose2;
use crate::limits::MAX_PATHS;
use crate::path::Path;
use crate::planner::PathSet;
use crate::policy::{gate_trigger, BrakingLatch};
use crate::ranking::PathEvaluation;
use crate::selection::FinePath;
use crate::state_machine::{AesState, Check, Events, StateMachine, StateMachineState};
use crate::target::TargetSet;
use crate::trigger::TriggerDecision;
use facts::{odometry_from_vehicle, scenario_for, Health, Monitored, Planned};
use phases::available_mode;

pub use crate::conditioning::{
    target_is_plausible, MAX_FRICTION_COEFFICIENT, MAX_HEADING_RAD, MAX_ODOMETRY_POSITION_M,
    MAX_TARGET_ACCEL_MPS2, MAX_TARGET_SIZE_M, MAX_TARGET_SPEED_MPS, MAX_TARGET_YAW_RATE_RADPS,
    MAX_TIME_GAP_CYCLES, MAX_TRAJECTORY_EXTENT, MIN_FRICTION_COEFFICIENT,
};
pub use crate::config::AesConfig;
pub use crate::step_io::{EgoState, Faults, InputIssue, StepInput, StepOutput, TimeIssue};

/// A manoeuvre being driven.
#[derive(Clone, Debug)]
struct Manoeuvre {
    /// The path, in its own road-aligned frame at its t0.
    path: Path,
    /// Pose of that frame in the odometry frame.
    odometry_from_path: Pose2,
    /// Cycle time at the path's t0, s.
    start_time_s: f64,
    /// The drivable space, in the path's frame (the space at the trigger).
    drivable: DrivableSpace,
    /// The actuation the path was planned for.
    mode: ControlMode,
}

/// The AES function: configuration plus the memory carried between cycles.
///
/// All storage is inline (no heap); the struct is large (the path set, the
/// fine path, the manoeuvre's drivable space and two target sets), so keep
/// it in a `static` or on a task's stack sized for it.
/// [`core::mem::size_of::<Aes>()`] gives the figure.
#[derive(Clone, Debug)]
pub struct Aes {
    config: AesConfig,
    state_machine: StateMachine,
    sm_state: StateMachineState,
    controller_state: ControllerState,
    /// Memory of the stabilisation phase after the path.
    stabilisation_state: StabilisationState,
    path_set: PathSet,
    evaluations: Vec<PathEvaluation, MAX_PATHS>,
    selected: Option<usize>,
    /// This cycle's targets in the road-aligned frame at now.
    targets_in_road: TargetSet,
    /// This cycle's targets in the frame of the active path.
    targets_in_path: TargetSet,
    manoeuvre: Option<Manoeuvre>,
    fine_path: FinePath,
    replans: u32,
    time: TimeState,
    /// The error of this cycle's planning or path evaluation, if any.
    plan_error: Option<AesError>,
    /// The braking branch's memory ([`crate::policy`]).
    braking_latch: BrakingLatch,
}

impl Aes {
    /// Builds the function after validating the whole configuration.
    ///
    /// # Errors
    /// The first invalid field of the configuration ([`AesConfig::validate`]).
    pub fn new(config: AesConfig) -> Result<Self, AesError> {
        config.validate()?;
        let state_machine = StateMachine::new(&config.state_machine_config())?;
        Ok(Self {
            config,
            state_machine,
            sm_state: StateMachineState::new(),
            controller_state: ControllerState::default(),
            stabilisation_state: StabilisationState::default(),
            path_set: PathSet::new(),
            evaluations: Vec::new(),
            selected: None,
            targets_in_road: TargetSet::new(),
            targets_in_path: TargetSet::new(),
            manoeuvre: None,
            fine_path: FinePath::default(),
            replans: 0,
            time: TimeState::default(),
            plan_error: None,
            braking_latch: BrakingLatch::default(),
        })
    }

    /// Back to the initial memory (Off; the next enabled cycle initialises).
    pub fn reset(&mut self) {
        self.sm_state = StateMachineState::new();
        self.controller_state = ControllerState::default();
        self.stabilisation_state = StabilisationState::default();
        self.path_set.clear();
        self.evaluations.clear();
        self.selected = None;
        self.targets_in_road.clear();
        self.targets_in_path.clear();
        self.manoeuvre = None;
        self.fine_path.clear();
        self.replans = 0;
        self.time = TimeState::default();
        self.braking_latch = BrakingLatch::default();
    }

    /// The threat gate of this cycle ([`crate::threat::no_threat`]) on
    /// `targets_in_road`, from the ego's current state.
    fn no_threat_now(&self, input: &StepInput) -> bool {
        crate::threat::no_threat(
            &self.config.vehicle,
            &self.config.tuning,
            &crate::threat::GateEgo {
                speed_mps: input.ego.speed_mps,
                yaw_rate_radps: input.ego.yaw_rate_radps,
                heading_rad: input.heading_to_road_rad,
                left_limit_m: input.drivable.left_limit_m(),
                right_limit_m: input.drivable.right_limit_m(),
            },
            &self.targets_in_road,
        )
    }

    /// One cycle of the whole pipeline (module docs). Never panics, never
    /// allocates; every output is finite (TTC/TTE may be +∞).
    pub fn step(&mut self, input: &StepInput) -> StepOutput {
        self.plan_error = None;
        // 1. Condition.
        let conditioning = Conditioning {
            plausibility: self.config.plausibility,
            max_time_gap_s: self.config.time_gap.max_time_gap_cycles * self.config.cycle_dt_s,
            max_target_range_m: self.config.tuning.max_target_range_m,
            closing_horizon_s: crate::relevance::relevance_horizon_s(&self.config.tuning),
        };
        let cond = conditioning.condition(input, &mut self.time, &mut self.targets_in_road);
        let steer_ok = !input.faults.steering_actuator_fault;
        let brake_ok = !input.faults.brake_actuator_fault;
        let mode = available_mode(self.config.mode, steer_ok, brake_ok);
        let health = Health {
            usable: cond.inputs_ok && cond.perception_ok,
            steer_ok,
            brake_ok,
            mode,
            plan_mode: mode.unwrap_or(self.config.mode),
        };
        let regulating = self.sm_state.state == AesState::InRegulation && self.manoeuvre.is_some();
        // Threat gating (crate::threat): outside regulation, a proof that
        // no target can touch the no-intervention prediction within the
        // TTC horizon means TTC = +∞ (also at the floor speed); the plan
        // phase and the TTC are skipped with the same decisions.
        let no_threat =
            self.config.threat_gating && health.usable && !regulating && self.no_threat_now(input);
        let mut planned = false;
        // 2. Plan.
        let plan = if !regulating
            && health.usable
            && self.sm_state.state.plans_paths()
            && cond.targets_in_range > 0
        {
            if no_threat {
                // The trigger was evaluated: TTC = +∞ gives "no threat"
                // whatever the TTE; no path was searched, so this cycle's
                // set is empty (as its `paths_planned`).
                self.selected = None;
                self.path_set.clear();
                self.evaluations.clear();
                Planned {
                    feasible_path: Check::NotChecked,
                    trigger: Some(TriggerDecision::None),
                    ttc_s: f64::INFINITY,
                    tte_s: f64::INFINITY,
                }
            } else {
                planned = true;
                self.plan_phase(input, &health)
            }
        } else {
            Planned {
                feasible_path: Check::NotChecked,
                trigger: None,
                ttc_s: f64::INFINITY,
                tte_s: f64::INFINITY,
            }
        };
        // 3. Monitor.
        let monitor = self.monitor_phase(input, &health, &conditioning, regulating);
        planned = planned || monitor.replan != Check::NotChecked;
        // The braking facts (crate::policy): every cycle with a fresh
        // world, against the targets in the road frame at now; the trigger
        // the state machine sees is held at Warning while braking alone
        // still avoids.
        let facts = health.usable.then(|| {
            if no_threat {
                return self.no_threat_facts(input, &health);
            }
            let ttc_s = if plan.trigger.is_some() {
                plan.ttc_s
            } else if regulating {
                monitor.ttc_s
            } else {
                self.ttc_now(input)
            };
            self.braking_facts(input, &health, ttc_s)
        });
        let policy = self.config.tuning.intervention_policy;
        let trigger = plan
            .trigger
            .map(|t| facts.map_or(t, |f| gate_trigger(policy, &f.assessment, t)));
        let plan = Planned { trigger, ..plan };
        // 4. Decide.
        let events = Events {
            enable: input.enable,
            reset: input.reset,
            fatal: input.faults.fatal,
            system_error: !cond.inputs_ok || mode.is_none(),
            malfunction: !cond.inputs_ok
                || mode.is_none()
                || cond.time_issue == TimeIssue::Jump
                || monitor.no_path,
            perception_ok: cond.perception_ok,
            targets_available: cond.targets_in_range > 0,
            trigger: plan.trigger,
            feasible_path: plan.feasible_path,
            active_path: monitor.active_path,
            replan: monitor.replan,
            manoeuvre_complete: monitor.manoeuvre_complete,
            vehicle_stable: cond.inputs_ok && self.vehicle_stable(input),
            driver_override: input.driver_override,
        };
        let was_regulating = self.sm_state.state == AesState::InRegulation;
        let decision = self.decide(input, &events, health.plan_mode);
        let evasion_aborted = was_regulating && decision.0.state == AesState::Aborted;
        let mut out = self.output(&cond, &plan, &monitor, decision, planned);
        // 5. Control.
        self.control_phase(input, &health, &mut out);
        // 6. The braking branch, whenever no evasion runs.
        let feasible_path = if monitor.replan != Check::NotChecked {
            Some(monitor.replan.passed())
        } else if plan.feasible_path != Check::NotChecked {
            Some(plan.feasible_path.passed())
        } else {
            None
        };
        self.brake_phase(
            input,
            &health,
            &emergency::BrakeContext {
                facts,
                evasion_aborted,
                feasible_path,
            },
            &mut out,
        );
        out
    }
}

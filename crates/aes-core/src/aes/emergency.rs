//! The emergency policy's phase of [`Aes::step`] ([`crate::policy`]): the
//! braking facts of the cycle (after plan and monitor, before decide: the
//! trigger the state machine sees is held while braking alone avoids), and
//! the braking branch (after control: the last-moment and mitigation
//! braking whenever no evasion runs, and the acting branch).

use super::{Aes, Health, StepInput, StepOutput};
use crate::braking::{assess_braking, braking_capability_mps2, BrakingAssessment, BrakingInput};
use crate::control::allocation::allocate_deceleration_and_yaw_moment;
use crate::control::wheel_force_limits_n;
use crate::path::Path;
use crate::policy::{decide_longitudinal, Intervention, LongitudinalInput};
use crate::state_machine::{AesState, TransitionReason};
use crate::trigger::{time_to_collision_s, TtcInput};

/// The braking facts of one cycle with a fresh world.
#[derive(Clone, Copy, Debug)]
pub(super) struct BrakingFacts {
    /// The no-intervention path (current speed) collides.
    pub threat: bool,
    /// The no-intervention path at max(v, `min_speed_mps`) collides (holds
    /// the braking latch at standstill).
    pub threat_at_floor_speed: bool,
    /// Whether braking alone avoids, and since when it must start.
    pub assessment: BrakingAssessment,
}

/// What the braking branch needs from the rest of the cycle.
#[derive(Clone, Copy, Debug)]
pub(super) struct BrakeContext {
    /// The facts (None: no fresh world this cycle).
    pub facts: Option<BrakingFacts>,
    /// An evasion ended this cycle before completion.
    pub evasion_aborted: bool,
    /// Whether this cycle's planning (or replanning) found a feasible path
    /// (None: no planning).
    pub feasible_path: Option<bool>,
}

/// Deceleration of `path` over [τ, τ + dt], m/s² (≥ 0): its pre-braking
/// phase (scenarios 1–3), 0 where the speed is constant.
fn path_deceleration_mps2(path: &Path, tau_s: f64, dt_s: f64) -> f64 {
    if !(dt_s > 0.0) || !tau_s.is_finite() {
        return 0.0;
    }
    let v0 = path.sample_at(tau_s).speed_mps;
    let v1 = path.sample_at(tau_s + dt_s).speed_mps;
    let a = (v0 - v1) / dt_s;
    if a.is_finite() && a > 0.0 {
        a
    } else {
        0.0
    }
}

impl Aes {
    /// The braking facts against `targets_in_road` (road frame at now), with
    /// `ttc_s` the constant-speed TTC of this cycle.
    pub(super) fn braking_facts(
        &self,
        input: &StepInput,
        health: &Health,
        ttc_s: f64,
    ) -> BrakingFacts {
        let vehicle = &self.config.vehicle;
        let tuning = &self.config.tuning;
        let threat = ttc_s.is_finite();
        let floor_mps = tuning.min_speed_mps;
        let threat_at_floor_speed = if input.ego.speed_mps >= floor_mps {
            threat
        } else {
            time_to_collision_s(
                vehicle,
                tuning,
                &TtcInput {
                    speed_mps: floor_mps,
                    yaw_rate_radps: input.ego.yaw_rate_radps,
                    heading_rad: input.heading_to_road_rad,
                    road_curvature_per_m: input.drivable.road_curvature_per_m(),
                    accel_x_mps2: 0.0,
                },
                &self.targets_in_road,
            )
            .is_finite()
        };
        let assessment = if threat || threat_at_floor_speed {
            assess_braking(
                vehicle,
                tuning,
                &BrakingInput {
                    speed_mps: input.ego.speed_mps,
                    yaw_rate_radps: input.ego.yaw_rate_radps,
                    heading_rad: input.heading_to_road_rad,
                    road_curvature_per_m: input.drivable.road_curvature_per_m(),
                    accel_x_mps2: input.ego.accel_x_mps2,
                    mu: input.mu,
                    brake_ok: health.brake_ok,
                    cycle_dt_s: self.config.cycle_dt_s,
                    targets: &self.targets_in_road,
                },
            )
        } else {
            BrakingAssessment::clear(braking_capability_mps2(vehicle, input.mu, health.brake_ok))
        };
        BrakingFacts {
            threat,
            threat_at_floor_speed,
            assessment,
        }
    }

    /// The braking facts of a cycle the threat gate cleared
    /// ([`crate::threat`]): both TTCs are +∞, so [`Aes::braking_facts`]
    /// would give no threat and the clear assessment; the same, without
    /// the TTCs.
    pub(super) fn no_threat_facts(&self, input: &StepInput, health: &Health) -> BrakingFacts {
        BrakingFacts {
            threat: false,
            threat_at_floor_speed: false,
            assessment: BrakingAssessment::clear(braking_capability_mps2(
                &self.config.vehicle,
                input.mu,
                health.brake_ok,
            )),
        }
    }

    /// Wheel limits μ·F_z at the measured accelerations (the limits the
    /// controller and the step's invariants use; the front wheels gain
    /// their share of the deceleration's load transfer as the measured a_x
    /// builds up, so the first cycles of a braking request realise a little
    /// less than a_b: the prediction's derating covers it,
    /// [`crate::braking::PREDICTED_DECELERATION_FACTOR`]).
    fn brake_limits(&self, input: &StepInput, health: &Health) -> [f64; 4] {
        wheel_force_limits_n(
            &self.config.vehicle,
            input.mu,
            input.ego.accel_x_mps2,
            input.ego.accel_y_mps2,
            health.brake_ok,
        )
    }

    /// The evasion's longitudinal part, after the controller in regulation:
    /// the active path's pre-braking (scenarios 1–3) allocated with the
    /// controller's yaw moment, and the branch `evading` /
    /// `evading_with_braking`.
    pub(super) fn evasion_braking(
        &self,
        input: &StepInput,
        health: &Health,
        commanded_yaw_moment_nm: f64,
        out: &mut StepOutput,
    ) {
        let Some(m) = self.manoeuvre.as_ref() else {
            return;
        };
        out.intervention = Intervention::Evading;
        let tau = input.time_s - m.start_time_s;
        let decel = if health.brake_ok && !input.driver_brake_override {
            path_deceleration_mps2(&m.path, tau, self.config.cycle_dt_s)
        } else {
            0.0
        };
        if decel > 0.0 {
            let alloc = allocate_deceleration_and_yaw_moment(
                &self.config.vehicle,
                &self.config.tuning,
                decel,
                commanded_yaw_moment_nm,
                self.brake_limits(input, health),
            );
            out.brake_forces_n = alloc.forces_n;
            out.yaw_moment_nm = alloc.achieved_yaw_moment_nm;
            out.deceleration_request_mps2 = decel;
            out.intervention = Intervention::EvadingWithBraking;
        }
    }

    /// The braking branch ([`crate::policy::decide_longitudinal`]) after
    /// the control phase: outside an evasion, the last-moment or mitigation
    /// braking at full capability, symmetric forces without a yaw moment;
    /// the warning branch; nothing otherwise.
    pub(super) fn brake_phase(
        &mut self,
        input: &StepInput,
        health: &Health,
        ctx: &BrakeContext,
        out: &mut StepOutput,
    ) {
        let regulating = self.sm_state.state == AesState::InRegulation && self.manoeuvre.is_some();
        // The stabilisation phase ends the evasion: no path owns the
        // longitudinal command any more, so the braking branch decides as
        // outside an evasion; after a path that became infeasible (not
        // complete) as after an abort: any threat brakes at once
        // (docs/paper-notes.md, "Braking while stabilising").
        let stabilising = regulating && out.reason == TransitionReason::Stabilising;
        let path_broken = stabilising
            && self
                .manoeuvre
                .as_ref()
                .is_some_and(|m| input.time_s - m.start_time_s < m.path.duration_s());
        let evading = regulating && !stabilising;
        let assessment = ctx
            .facts
            .map_or(BrakingAssessment::clear(0.0), |f| f.assessment);
        out.braking_avoids = assessment.braking_avoids();
        let decision = decide_longitudinal(
            &mut self.braking_latch,
            &LongitudinalInput {
                policy: self.config.tuning.intervention_policy,
                enabled: input.enable && !self.sm_state.fatal_latched,
                fresh: ctx.facts.is_some(),
                threat: ctx.facts.is_some_and(|f| f.threat),
                threat_at_floor_speed: ctx.facts.is_some_and(|f| f.threat_at_floor_speed),
                assessment,
                feasible_path: ctx.feasible_path,
                evading,
                evasion_aborted: ctx.evasion_aborted || path_broken,
                driver_brake_override: input.driver_brake_override,
                speed_mps: input.ego.speed_mps,
                dt_s: self.config.cycle_dt_s,
                release_time_s: self.config.tuning.brake_release_time_s,
            },
        );
        if evading {
            return;
        }
        if stabilising {
            // The stabilisation's course keeping (its yaw moment) stays;
            // its deceleration rises to the braking branch's where that
            // asks more.
            if decision.braking && decision.deceleration_mps2 > out.deceleration_request_mps2 {
                let alloc = allocate_deceleration_and_yaw_moment(
                    &self.config.vehicle,
                    &self.config.tuning,
                    decision.deceleration_mps2,
                    out.yaw_moment_nm,
                    self.brake_limits(input, health),
                );
                out.brake_forces_n = alloc.forces_n;
                out.yaw_moment_nm = alloc.achieved_yaw_moment_nm;
                out.deceleration_request_mps2 = decision.deceleration_mps2;
                out.intervention = Intervention::EvadingWithBraking;
            }
            return;
        }
        if decision.braking {
            let decel = decision.deceleration_mps2;
            out.deceleration_request_mps2 = decel;
            // Both wheels of an axle at the mean of their two limits: the
            // braking branch never yaws the car (equal forces left and
            // right). Not the lower of the two (before): in a bend the
            // lateral load transfer clips the inner wheels, and at 4.6 m/s²
            // of lateral acceleration the car braked about a third below
            // what its axles carry and slowed less than the AEB-only car (a
            // stopped car seen late at 100 km/h on R 167 m: impact 22.4
            // m/s against 21.4 m/s). The inner wheel may be asked more than
            // its own μ·F_z: the ABS holds it at its peak (as it does for
            // the AEB, which asks m·a with no per-wheel cap), the outer one
            // has the headroom. Each axle stays within the sum of its
            // wheels' limits.
            let [fl, fr, rl, rr] = self.brake_limits(input, health);
            let (front, rear) = (0.5 * (fl + fr), 0.5 * (rl + rr));
            out.brake_forces_n = allocate_deceleration_and_yaw_moment(
                &self.config.vehicle,
                &self.config.tuning,
                decel,
                0.0,
                [front, front, rear, rear],
            )
            .forces_n;
            out.yaw_moment_nm = 0.0;
            out.intervention = Intervention::Braking;
        } else if decision.warn_to_brake || out.state == AesState::Warning {
            out.intervention = Intervention::Warning;
        }
    }
}

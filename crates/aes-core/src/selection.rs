//! Path selection (paper §IV-D): pick the lowest-cost feasible path,
//! resample it on the fine grid for the motion controller, and monitor the
//! validity of the active path so the caller knows when to replan.

use heapless::Vec;

use crate::collision::path_check::check_path_monitored;
use crate::drivable::DrivableSpace;
use crate::error::AesError;
use crate::limits::MAX_FINE_SAMPLES;
use crate::path::{Path, PathSample};
use crate::ranking::PathEvaluation;
use crate::target::TargetSet;
use crate::tuning::Tuning;
use crate::vehicle::Vehicle;

/// Index of the feasible evaluation with the lowest cost; ties go to the
/// lowest index (deterministic); `None` when no path is feasible. A NaN
/// cost is never selected.
#[must_use]
pub fn select_path(evals: &[PathEvaluation]) -> Option<usize> {
    lowest_cost(evals.iter().map(|e| (e.feasible, e.cost)))
}

/// [`select_path`] among the paths the motion controller can be given: a
/// feasible path is selectable only when its fine resampling at
/// `fine_dt_s` fits [`MAX_FINE_SAMPLES`] (t9 ≤ 10.23 s at 0.01 s). A longer
/// one (very low μ at high speed) would start a regulation that commands
/// nothing and aborts as a malfunction the next cycle. `evals` and `paths`
/// are in the same order (extra entries of either are not selectable).
#[must_use]
pub fn select_controllable_path(
    evals: &[PathEvaluation],
    paths: &[Path],
    fine_dt_s: f64,
) -> Option<usize> {
    lowest_cost(evals.iter().zip(paths).map(|(e, path)| {
        let fits = path
            .sample_count(fine_dt_s)
            .is_some_and(|n| n <= MAX_FINE_SAMPLES);
        (e.feasible && fits, e.cost)
    }))
}

/// Index of the lowest cost among the feasible (`true`) entries; ties go to
/// the lowest index; a NaN cost is never selected.
fn lowest_cost(entries: impl Iterator<Item = (bool, f64)>) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for (index, (feasible, cost)) in entries.enumerate() {
        if !feasible || cost.is_nan() {
            continue;
        }
        match best {
            Some((_, best_cost)) if !(cost < best_cost) => {}
            _ => best = Some((index, cost)),
        }
    }
    best.map(|(index, _)| index)
}

/// The selected path sampled on the fine grid t0, t0 + dt, …, t9
/// (`tuning.fine_dt_s`) for the motion controller.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct FinePath {
    samples: Vec<PathSample, MAX_FINE_SAMPLES>,
    dt_s: f64,
}

impl FinePath {
    /// The samples (times from 0 to t9, the last one exactly t9).
    #[must_use]
    pub fn samples(&self) -> &[PathSample] {
        &self.samples
    }

    /// Grid step, s.
    #[must_use]
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// Number of samples.
    #[must_use]
    pub fn len(&self) -> usize {
        self.samples.len()
    }

    /// Whether there are no samples (only for a default-constructed or
    /// cleared value).
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.samples.is_empty()
    }

    /// Back to the default value (no samples, step 0) without writing the
    /// whole 57 KB of storage: the step drops the fine path every cycle
    /// outside regulation.
    pub(crate) fn clear(&mut self) {
        self.samples.clear();
        self.dt_s = 0.0;
    }
}

/// Samples `path` on the fine grid (see [`resample_fine_into`]).
///
/// # Errors
/// As [`resample_fine_into`].
pub fn resample_fine(path: &Path, tuning: &Tuning) -> Result<FinePath, AesError> {
    let mut out = FinePath::default();
    resample_fine_into(path, tuning, &mut out)?;
    Ok(out)
}

/// Samples `path` on the grid of [`Path::sampler`] with step
/// `tuning.fine_dt_s` into `out` (no large move on the stack). All or
/// nothing: on error `out` is left empty.
///
/// # Errors
/// [`AesError::CapacityExceeded`] (`what = "fine_samples"`) when the path
/// needs more than [`MAX_FINE_SAMPLES`] samples (t9 > 10.23 s at 0.01 s);
/// the errors of [`Path::try_sampler`].
pub fn resample_fine_into(
    path: &Path,
    tuning: &Tuning,
    out: &mut FinePath,
) -> Result<(), AesError> {
    out.samples.clear();
    out.dt_s = tuning.fine_dt_s;
    let sampler = path.try_sampler(tuning.fine_dt_s)?;
    if sampler.len() > MAX_FINE_SAMPLES {
        return Err(AesError::CapacityExceeded {
            what: "fine_samples",
            capacity: MAX_FINE_SAMPLES,
        });
    }
    for sample in sampler {
        if out.samples.push(sample).is_err() {
            out.samples.clear();
            return Err(AesError::CapacityExceeded {
                what: "fine_samples",
                capacity: MAX_FINE_SAMPLES,
            });
        }
    }
    Ok(())
}

/// Validity of the active path from the current time on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PathValidity {
    /// Inside the drivable space and collision-free until t9 plus the
    /// post-manoeuvre horizon.
    Valid,
    /// The swept body leaves the drivable space at `time_s` (path clock,
    /// grid time), before any collision.
    LeavesDrivableSpace {
        /// First grid time outside, s.
        time_s: f64,
    },
    /// A collision with target `target_index` cannot be excluded at grid
    /// time `time_s` (from `earliest_time_s` on), no later than any exit
    /// from the drivable space.
    Collides {
        /// Grid time of the first colliding sample, s.
        time_s: f64,
        /// Start of that sample's window, s.
        earliest_time_s: f64,
        /// Index in the [`TargetSet`].
        target_index: usize,
    },
}

impl PathValidity {
    /// Whether the path is still valid.
    #[must_use]
    pub fn is_valid(&self) -> bool {
        matches!(self, Self::Valid)
    }
}

/// Re-checks the active `path` from path time `start_time_s` (the current
/// time along it) to t9 plus the post-manoeuvre horizon
/// ([`check_end_time_s`], the same end as the check at the trigger) against
/// the current `targets` (state at that instant, expressed in the path's
/// frame) and `drivable` space (also in the path's frame). Reports the
/// earliest problem; a collision wins a tie.
#[must_use]
pub fn monitor_active(
    path: &Path,
    start_time_s: f64,
    vehicle: &Vehicle,
    tuning: &Tuning,
    targets: &TargetSet,
    drivable: &DrivableSpace,
) -> PathValidity {
    monitor_active_tracked(path, start_time_s, vehicle, tuning, targets, drivable, 0.0)
}

/// The share of `tuning.safety_margin_m` below which the monitoring margin
/// never falls ([`monitoring_margin_m`]).
pub const MONITORING_MARGIN_FLOOR_SHARE: f64 = 0.5;

/// Margin of the monitoring collision check for a tracking deviation
/// `deviation_m` (≥ 0) of the ego from the path, m:
/// m_mon = max(s·m_s, deviation), m_s = `tuning.safety_margin_m`, s =
/// [`MONITORING_MARGIN_FLOOR_SHARE`].
///
/// The safety margin of the check that accepted the path is the bound the
/// tracking error may use: while the deviation stays within m_s the
/// monitoring is no stricter than that check, so an unchanged world never
/// invalidates the path (the floor s·m_s < m_s leaves the rounding of the
/// frame changes and the sensor's sampling room, and a world that changed
/// by less than (1 − s)·m_s is not yet a reason to abort). Beyond m_s the
/// ego no longer drives the path it was verified on: the monitoring checks
/// the body around where it actually is (the path's body inflated by the
/// deviation), and a hit there is a real change of the ego's tracking.
#[must_use]
pub fn monitoring_margin_m(tuning: &Tuning, deviation_m: f64) -> f64 {
    let deviation = if deviation_m.is_finite() && deviation_m > 0.0 {
        deviation_m
    } else {
        0.0
    };
    let floor = MONITORING_MARGIN_FLOOR_SHARE * tuning.safety_margin_m;
    if deviation > floor {
        deviation
    } else {
        floor
    }
}

/// [`monitor_active`] for an ego that deviates from the path by up to
/// `deviation_m` (lateral error plus the heading error's reach over the
/// body, ≥ 0): the check that accepted the path, on its own time grid,
/// from `start_time_s` on, with the ego inflated by
/// [`monitoring_margin_m`] (see
/// [`crate::collision::path_check::check_path_monitored`] for why an
/// unchanged world keeps the path valid).
#[must_use]
pub fn monitor_active_tracked(
    path: &Path,
    start_time_s: f64,
    vehicle: &Vehicle,
    tuning: &Tuning,
    targets: &TargetSet,
    drivable: &DrivableSpace,
    deviation_m: f64,
) -> PathValidity {
    let exit = drivable.check_path_monitored(path, vehicle, tuning, start_time_s);
    let collision = check_path_monitored(
        path,
        vehicle,
        tuning,
        targets,
        start_time_s,
        monitoring_margin_m(tuning, deviation_m),
    );
    let hit = match (
        collision.first_collision_time_s,
        collision.first_collision_earliest_s,
        collision.target_index,
    ) {
        (Some(time_s), Some(earliest_time_s), Some(target_index)) => Some(PathValidity::Collides {
            time_s,
            earliest_time_s,
            target_index,
        }),
        _ => None,
    };
    match (hit, exit) {
        (Some(PathValidity::Collides { time_s, .. }), Some(exit_s)) if exit_s < time_s => {
            PathValidity::LeavesDrivableSpace { time_s: exit_s }
        }
        (Some(collides), _) => collides,
        (None, Some(time_s)) => PathValidity::LeavesDrivableSpace { time_s },
        (None, None) => PathValidity::Valid,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::collision::StageCounts;
    use crate::ranking::RejectReason;

    fn eval(feasible: bool, cost: f64) -> PathEvaluation {
        PathEvaluation {
            feasible,
            reason: if feasible {
                RejectReason::Ok
            } else {
                RejectReason::Collision
            },
            collision_time_s: None,
            target_index: None,
            cost,
            severity_cost: cost,
            proximity_cost: 0.0,
            stage_counts: StageCounts::default(),
            drivable_exit_time_s: None,
        }
    }

    #[test]
    fn lowest_feasible_cost_wins_and_ties_go_to_the_first() {
        let evals = [
            eval(false, 0.1),
            eval(true, 2.0),
            eval(true, 1.5),
            eval(true, 1.5),
            eval(true, f64::NAN),
        ];
        assert_eq!(select_path(&evals), Some(2));
        assert_eq!(select_path(&evals[..2]), Some(1));
        assert_eq!(select_path(&[eval(false, 0.0)]), None);
        assert_eq!(select_path(&[]), None);
    }
}

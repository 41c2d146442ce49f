//! Instruction counts of one `Aes::step` per workload, under callgrind
//! (gungraun), with a hard limit per workload that fails the run (and
//! `.ci/run`) when a count exceeds it.
//!
//! ```sh
//! cargo install gungraun-runner --version 0.18.2   # once; valgrind installed
//! cargo bench -p aes-bench --features instructions --bench instructions
//! ```
//!
//! Instruction counts do not depend on the machine's load, so unlike the
//! criterion benches these can gate CI. Each benchmark is one call of
//! `Aes::step`; its fixture (the `Aes` warmed up into the right state, the
//! inputs) is built in the setup, outside the measurement, and handed over
//! boxed so that no 119 KB move of the `Aes` is counted; the boxed fixture is
//! handed back and dropped outside the measurement too.
//!
//! # The limits
//! [`BUDGETS`] is the one table of the figures: per workload the count
//! measured when the limit was last set, the **hard limit** of CI (the
//! measured count plus [`MARGIN_PERCENT`], a regression gate: a change that
//! adds more than 3 % work fails and must raise the limit in this table,
//! with its reason in the commit), and the budget of issue #16 (the goal:
//! a workload above it does not fail yet; once the work that reaches it
//! lands, its measured count and so its hard limit drop below it).
//!
//! The counts are those of this workspace's `bench` profile (opt-level 3,
//! codegen-units 4) with the toolchain of CI; another compiler version
//! can move them by a few percent.
use std::hint::black_box;

use aes_bench::{regulating_aes, scene, standby_scene, warmed_up_aes, worst_case};
use aes_core::aes::{Aes, AesConfig, EgoState, StepInput, StepOutput};
use aes_core::drivable::DrivableSpace;
use aes_core::state_machine::AesState;
use aes_core::target::TargetSet;
use aes_core::{Tuning, Vehicle};
use aes_testkit::world::test_road;
use gungraun::{
    library_benchmark, library_benchmark_group, main, Callgrind, EventKind, LibraryBenchmarkConfig,
};

/// One workload's figures, in instructions per `Aes::step` (callgrind `Ir`).
struct Budget {
    /// The benchmark's name.
    name: &'static str,
    /// Measured when the limit was last set.
    measured: u64,
    /// Issue #16's budget.
    budget: u64,
}

/// The hard limit is the measured count plus this much, %.
const MARGIN_PERCENT: u64 = 3;

/// Measured at the commit that set them (see `docs/benchmarks.md`).
const BUDGETS: [Budget; 5] = [
    // The monitoring cycle that plans: paper size, 2 × 10 paths, ≈ 40
    // samples, 8 targets (`aes_bench::scene(7, 8)`, the `workload` "step").
    Budget {
        name: "step",
        measured: 3_079_998,
        budget: 250_000,
    },
    // A cycle 0.5 s into a manoeuvre (`aes_bench::regulating_aes`).
    Budget {
        name: "regulation",
        measured: 567_191,
        budget: 60_000,
    },
    // Every capacity at its bound (`benches/worst_case.rs`'s planning cycle).
    Budget {
        name: "worst_case",
        measured: 32_094_614,
        budget: 1_500_000,
    },
    // Monitoring with targets in range but no threat
    // (`aes_bench::standby_scene`: parked cars and sidewalk pedestrians),
    // a cycle the threat gate clears (3 907 466 before the gate).
    Budget {
        name: "standby",
        measured: 9_218,
        budget: 20_000,
    },
    // Standby: no target at all, free road.
    Budget {
        name: "standby_empty",
        measured: 1_092,
        budget: 20_000,
    },
];

/// The hard limit of workload `name`: measured + [`MARGIN_PERCENT`] %,
/// rounded up.
fn hard_limit(name: &str) -> u64 {
    let b = BUDGETS
        .iter()
        .find(|b| b.name == name)
        .unwrap_or_else(|| panic!("no budget for {name}"));
    b.measured + (b.measured * MARGIN_PERCENT).div_ceil(100)
}

/// The callgrind configuration of workload `name`: its hard limit on `Ir`.
fn limit(name: &str) -> LibraryBenchmarkConfig {
    if let Some(b) = BUDGETS.iter().find(|b| b.name == name) {
        let over = if b.measured > b.budget {
            "above its budget"
        } else {
            "within its budget"
        };
        println!(
            "{name}: measured {} instructions, hard limit {}, issue #16 budget {} ({over})",
            b.measured,
            hard_limit(name),
            b.budget
        );
    }
    let mut config = LibraryBenchmarkConfig::default();
    config.tool(Callgrind::default().hard_limits([(EventKind::Ir, hard_limit(name))]));
    config
}

/// Everything one cycle needs, built outside the measurement.
struct Cycle {
    aes: Aes,
    targets: TargetSet,
    drivable: DrivableSpace,
    ego: EgoState,
    time_s: f64,
    heading_to_road_rad: f64,
    mu: f64,
}

impl Cycle {
    /// The cycle after `scene` was stepped through warm-up (standard tuning,
    /// μ 1, 30 ms in, straight along the road).
    fn warmed_up(scene: aes_bench::Scene) -> Self {
        Cycle {
            aes: warmed_up_aes(&scene, Tuning::standard()).expect("aes"),
            targets: scene.targets,
            drivable: scene.drivable,
            ego: scene.ego,
            time_s: 0.03,
            heading_to_road_rad: 0.0,
            mu: 1.0,
        }
    }

    fn input(&self) -> StepInput<'_> {
        let mut input = StepInput::nominal(self.time_s, self.ego, &self.targets, &self.drivable);
        input.heading_to_road_rad = self.heading_to_road_rad;
        input.mu = self.mu;
        input
    }
}

/// The fixture of workload `name`, checked to be the cycle it claims
/// (a clone of the `Aes` runs the cycle once).
fn fixture(name: &str) -> Box<Cycle> {
    let cycle = match name {
        "step" => {
            let s = scene(7, 8).expect("scene");
            Cycle::warmed_up(s)
        }
        "regulation" => {
            let (aes, targets, drivable, ego, time_s) = regulating_aes().expect("fixture");
            Cycle {
                aes,
                targets,
                drivable,
                ego,
                time_s,
                heading_to_road_rad: ego.heading_rad,
                mu: 1.0,
            }
        }
        "worst_case" => {
            let config = AesConfig::standard(Vehicle::passenger_car(), worst_case::tuning());
            let (targets, drivable, ego) = (
                worst_case::targets().expect("targets"),
                worst_case::drivable().expect("drivable space"),
                worst_case::ego(),
            );
            let mut aes = Aes::new(config).expect("aes");
            for k in 0..3_u32 {
                let t = f64::from(k) * 0.01;
                let _ = aes.step(&worst_case::input(t, ego, &targets, &drivable));
            }
            Cycle {
                aes,
                targets,
                drivable,
                ego,
                time_s: 0.03,
                heading_to_road_rad: 0.0,
                mu: worst_case::MU,
            }
        }
        "standby" => {
            let s = standby_scene().expect("scene");
            Cycle::warmed_up(s)
        }
        "standby_empty" => {
            let s = aes_bench::Scene {
                targets: TargetSet::new(),
                drivable: test_road(0.0).expect("road"),
                ego: EgoState {
                    speed_mps: 20.0,
                    ..EgoState::default()
                },
            };
            Cycle::warmed_up(s)
        }
        other => panic!("unknown workload {other}"),
    };
    let out = cycle.aes.clone().step(&cycle.input());
    // The planning workloads plan the whole set from Monitoring or Warning.
    let (states, planned): (&[AesState], usize) = match name {
        "step" => (&[AesState::Monitoring, AesState::Warning], 20),
        "regulation" => (&[AesState::InRegulation], 0),
        "worst_case" => (&[AesState::Monitoring, AesState::Warning], 32),
        // Cleared by the threat gate (aes_core::threat): nothing planned.
        "standby" => (&[AesState::Monitoring], 0),
        _ => (&[AesState::Standby], 0),
    };
    assert!(states.contains(&out.state), "{name}: {out:?}");
    assert_eq!(out.paths_planned, planned, "{name}: {out:?}");
    Box::new(cycle)
}

// One `Aes::step` of the fixture; the fixture goes back out unmeasured.
#[library_benchmark]
#[bench::step(args = ("step"), setup = fixture, config = limit("step"))]
#[bench::regulation(args = ("regulation"), setup = fixture, config = limit("regulation"))]
#[bench::worst_case(args = ("worst_case"), setup = fixture, config = limit("worst_case"))]
#[bench::standby(args = ("standby"), setup = fixture, config = limit("standby"))]
#[bench::standby_empty(args = ("standby_empty"), setup = fixture, config = limit("standby_empty"))]
fn cycle(mut c: Box<Cycle>) -> (Box<Cycle>, StepOutput) {
    let mut input = StepInput::nominal(
        c.time_s,
        c.ego,
        black_box(&c.targets),
        black_box(&c.drivable),
    );
    input.heading_to_road_rad = c.heading_to_road_rad;
    input.mu = c.mu;
    let out = c.aes.step(black_box(&input));
    (c, out)
}

library_benchmark_group!(name = cycles, benchmarks = [cycle]);

main!(library_benchmark_groups = cycles);

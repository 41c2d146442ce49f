//! Property tests of `Aes::step` sequences: the closed loop of
//! `aes_testkit::harness` (a pedestrian ahead, chosen by proptest, an ego at
//! 8–30 m/s (8–14 m/s in the braking mode), any actuation mode) with hostile values poked into random
//! cycles — NaN, ±∞, ±0, ±`f64::MAX`, subnormals, huge and negative numbers
//! in every ego field, the time, the heading to the road, the driver's angle
//! and μ; repeated, backward and jumping times; fault and override episodes;
//! extreme targets. Every cycle must satisfy `aes_testkit::invariants`
//! (no panic, finite commands within the steering and brake limits, nothing
//! commanded when the AES must not act, counters within the capacities).
//! Proptest shrinks a failure to a minimal poke list.
#![allow(
    clippy::unwrap_used,
    clippy::expect_used,
    clippy::indexing_slicing,
    clippy::panic,
    clippy::arithmetic_side_effects
)]

use aes_core::control::ControlMode;
use aes_core::state_machine::AesState;
use aes_core::target::{Target, TargetKind};
use aes_testkit::harness::{compressed, Cycle, Sim, Walker};
use aes_testkit::strategies::{control_mode, extreme_non_negative, hostile_or_moderate as hostile};
use proptest::prelude::*;
use proptest::strategy::ValueTree;

/// One change to one cycle's inputs.
#[derive(Clone, Debug)]
enum Poke {
    /// Ego field `0..8` (x, y, heading, speed, yaw rate, a_x, a_y, v_y).
    Ego(u8, f64),
    Time(f64),
    /// The previous cycle's time again.
    RepeatTime,
    /// The time shifted by this many seconds.
    ShiftTime(f64),
    HeadingToRoad(f64),
    DriverAngle(f64),
    Mu(f64),
    /// Flag `0..7` (perception off, brake fault, steering fault, override,
    /// switched off, fatal, reset) for this many cycles.
    Flag(u8, u8),
    /// An extra target with field `0..6` extreme.
    Target(u8, f64),
    /// The object list empty this cycle.
    Dropout,
}

fn poke() -> impl Strategy<Value = Poke> {
    prop_oneof![
        (0..8_u8, hostile()).prop_map(|(i, v)| Poke::Ego(i, v)),
        hostile().prop_map(Poke::Time),
        Just(Poke::RepeatTime),
        prop_oneof![-2.0..0.2_f64, Just(-1000.0), Just(0.1001), Just(5.0)]
            .prop_map(Poke::ShiftTime),
        hostile().prop_map(Poke::HeadingToRoad),
        hostile().prop_map(Poke::DriverAngle),
        hostile().prop_map(Poke::Mu),
        (0..7_u8, 1..80_u8).prop_map(|(f, n)| Poke::Flag(f, n)),
        (0..6_u8, extreme_non_negative()).prop_map(|(i, v)| Poke::Target(i, v)),
        Just(Poke::Dropout),
    ]
}

/// Flags held over several cycles.
#[derive(Default)]
struct Episodes {
    remaining: [u8; 7],
}

fn apply(poke: &Poke, c: &mut Cycle, previous_time_s: f64, episodes: &mut Episodes) {
    match *poke {
        Poke::Ego(i, v) => {
            let e = &mut c.ego;
            let field = match i {
                0 => &mut e.x_m,
                1 => &mut e.y_m,
                2 => &mut e.heading_rad,
                3 => &mut e.speed_mps,
                4 => &mut e.yaw_rate_radps,
                5 => &mut e.accel_x_mps2,
                6 => &mut e.accel_y_mps2,
                _ => &mut e.lateral_velocity_mps,
            };
            *field = v;
        }
        Poke::Time(v) => c.time_s = v,
        Poke::RepeatTime => c.time_s = previous_time_s,
        Poke::ShiftTime(s) => c.time_s += s,
        Poke::HeadingToRoad(v) => c.heading_to_road_rad = v,
        Poke::DriverAngle(v) => c.driver_steering_angle_rad = v,
        Poke::Mu(v) => c.mu = v,
        Poke::Flag(f, n) => episodes.remaining[usize::from(f)] = n,
        Poke::Target(i, v) => {
            let mut t = Target {
                x_m: 20.0,
                y_m: 0.5,
                heading_rad: 1.0,
                speed_mps: 1.0,
                length_m: 0.5,
                width_m: 0.5,
                yaw_rate_radps: 0.1,
                accel_mps2: -0.5,
                kind: TargetKind::Pedestrian,
            };
            match i {
                0 => t.speed_mps = v,
                1 => t.length_m = v,
                2 => t.width_m = v,
                3 => t.yaw_rate_radps = -v,
                4 => t.accel_mps2 = v,
                _ => t.heading_rad = v,
            }
            // The set may be full: a refused push is fine.
            let _ = c.targets.push(t);
        }
        Poke::Dropout => c.targets.clear(),
    }
}

fn flags(c: &mut Cycle, episodes: &mut Episodes) {
    for (i, n) in episodes.remaining.iter_mut().enumerate() {
        if *n == 0 {
            continue;
        }
        *n -= 1;
        match i {
            0 => c.perception_ok = false,
            1 => c.faults.brake_actuator_fault = true,
            2 => c.faults.steering_actuator_fault = true,
            3 => c.driver_override = true,
            4 => c.enable = false,
            5 => c.faults.fatal = true,
            _ => c.reset = true,
        }
    }
}

#[derive(Clone, Debug)]
struct Scenario {
    mode: ControlMode,
    speed_mps: f64,
    walker: Walker,
    /// (cycle, poke), applied in that cycle.
    pokes: Vec<(u16, Poke)>,
    cycles: u16,
}

fn scenario() -> impl Strategy<Value = Scenario> {
    let walker = (1.5..3.0_f64, -0.8..0.8_f64, -0.5..0.5_f64);
    let pokes = prop::collection::vec((0..350_u16, poke()), 0..12);
    (control_mode(), 0.0..1.0_f64, walker, pokes, 100..350_u16).prop_map(
        |(mode, speed, (reach_s, y_m, vy_mps), pokes, cycles)| {
            // Differential braking alone evades only at lower speeds.
            let speed_mps = if mode == ControlMode::Braking {
                8.0 + 6.0 * speed
            } else {
                8.0 + 22.0 * speed
            };
            Scenario {
                mode,
                speed_mps,
                // Reached in 1.5–3 s: the trigger falls inside the run.
                walker: Walker {
                    x_m: 5.0 + speed_mps * reach_s,
                    y_m,
                    vx_mps: 0.0,
                    vy_mps,
                },
                pokes,
                cycles,
            }
        },
    )
}

fn run(s: &Scenario) -> Sim {
    let mut sim = Sim::new(s.mode, vec![s.walker]);
    sim.plant.ego.speed_mps = s.speed_mps;
    let mut episodes = Episodes::default();
    let mut previous_time_s = 0.0;
    for k in 0..s.cycles {
        let mut c = sim.cycle();
        for (_, p) in s.pokes.iter().filter(|(at, _)| *at == k) {
            apply(p, &mut c, previous_time_s, &mut episodes);
        }
        flags(&mut c, &mut episodes);
        previous_time_s = c.time_s;
        // `apply` checks every invariant and panics with the violation.
        sim.apply(&c);
    }
    sim
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    #[test]
    fn every_cycle_of_a_poked_closed_loop_satisfies_the_invariants(s in scenario()) {
        let sim = run(&s);
        prop_assert_eq!(sim.outputs.len(), usize::from(s.cycles));
    }
}

#[test]
fn the_unpoked_scenarios_reach_regulation() {
    // The property above is only as strong as the states it visits: without
    // pokes, the scenario family evades (or at least warns) in most draws.
    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let strategy = scenario();
    let mut regulated = 0;
    let n = 12;
    for _ in 0..n {
        let mut s = strategy.new_tree(&mut runner).unwrap().current();
        s.pokes.clear();
        s.cycles = 350;
        let sim = run(&s);
        eprintln!(
            "{:?} {:.1} m/s {:?}: {:?}",
            s.mode,
            s.speed_mps,
            s.walker,
            compressed(&sim.outputs)
        );
        if sim
            .outputs
            .iter()
            .any(|o| o.state == AesState::InRegulation)
        {
            regulated += 1;
        }
    }
    assert!(
        regulated * 2 >= n,
        "only {regulated} of {n} scenarios regulate"
    );
}

//! The proptest strategies of the core's property tests.
//!
//! Each keeps the exact composition it had in its test file (the order of
//! the listed values, the branches of each `prop_oneof!` and their weights),
//! so a stored regression seed (`*.proptest-regressions`) replays the same
//! case through it as before.

use std::vec;
use std::vec::Vec;

use aes_core::capability::Scenario;
use aes_core::control::ControlMode;
use proptest::prelude::*;

use crate::floats::HOSTILE_FLOATS;

/// Floats that break naive arithmetic: NaN, ±∞, ±0, ±`f64::MAX`, the
/// smallest normal and ±subnormal, ±1e300, 1e15 and −1, in this order
/// ([`HOSTILE_FLOATS`] without −MIN_POSITIVE, 1e−300, −1e15, 2⁵³ + 1, ±1e6
/// and ε, plus −1: the list the stored regression seeds were drawn from).
#[must_use]
pub fn special_floats() -> Vec<f64> {
    let h = &HOSTILE_FLOATS;
    let mut listed = h[..8].to_vec();
    listed.extend_from_slice(&h[9..13]);
    listed.extend([h[14], -1.0]);
    listed
}

/// One of [`special_floats`].
pub fn special() -> impl Strategy<Value = f64> {
    prop::sample::select(special_floats())
}

/// A hostile float: one of [`special_floats`] or any bit pattern.
pub fn hostile() -> impl Strategy<Value = f64> {
    prop_oneof![special(), prop::num::f64::ANY]
}

/// Mostly (3 in 4) a plausible value in `range`, else [`hostile`].
pub fn mostly(range: core::ops::Range<f64>) -> impl Strategy<Value = f64> {
    prop_oneof![3 => range, 1 => hostile()]
}

/// A hostile value poked into a closed loop: one of [`special_floats`] or
/// 2⁵³ + 1, any bit pattern, or a moderate value in ±1000 (so that a poke
/// is sometimes plausible).
pub fn hostile_or_moderate() -> impl Strategy<Value = f64> {
    let mut listed = special_floats();
    listed.push(HOSTILE_FLOATS[16]);
    prop_oneof![
        prop::sample::select(listed),
        prop::num::f64::ANY,
        -1e3..1e3_f64,
    ]
}

/// Finite values ≥ 0 that `Target::validate` accepts, extreme ones first.
pub fn extreme_non_negative() -> impl Strategy<Value = f64> {
    prop_oneof![
        prop::sample::select(vec![
            0.0,
            5e-324,
            1e-300,
            99.999,
            100.0,
            500.0,
            1e6,
            1e300,
            f64::MAX
        ]),
        0.0..1e3_f64,
    ]
}

/// One of the six capability scenarios (drawn by number, 1…6).
pub fn capability_scenario() -> impl Strategy<Value = Scenario> {
    (1..=6_u8).prop_map(|n| Scenario::from_number(n).unwrap_or(Scenario::Combined))
}

/// One of the three actuation modes.
pub fn control_mode() -> impl Strategy<Value = ControlMode> {
    prop::sample::select(vec![
        ControlMode::Steering,
        ControlMode::Braking,
        ControlMode::Combined,
    ])
}

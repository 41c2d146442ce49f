//! Hostile values: the floats the harness injects into the plausible input
//! stream ([`hostile_f64`] and its finite variants, [`perturb`]).

use rand::{Rng, RngExt};

use aes_testkit::floats::HOSTILE_FLOATS;

/// A hostile float: one of [`HOSTILE_FLOATS`] or a random bit pattern.
pub fn hostile_f64<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    if rng.random_bool(0.25) {
        f64::from_bits(rng.random::<u64>())
    } else {
        HOSTILE_FLOATS[rng.random_range(0..HOSTILE_FLOATS.len())]
    }
}

/// A finite hostile float ≥ 0 (passes `check_non_negative`).
pub fn hostile_non_negative<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    const FINITE: [f64; 9] = [
        0.0,
        5e-324,
        f64::MIN_POSITIVE,
        1e-300,
        f64::EPSILON,
        1e6,
        1e15,
        1e300,
        f64::MAX,
    ];
    FINITE[rng.random_range(0..FINITE.len())]
}

/// A finite hostile float of either sign (passes `check_finite`).
pub fn hostile_finite<R: Rng + ?Sized>(rng: &mut R) -> f64 {
    let x = hostile_non_negative(rng);
    if rng.random_bool(0.5) {
        -x
    } else {
        x
    }
}

/// Replaces `value` by a hostile float with probability `p`.
pub(crate) fn perturb<R: Rng + ?Sized>(rng: &mut R, p: f64, value: f64) -> f64 {
    if rng.random_bool(p) {
        hostile_f64(rng)
    } else {
        value
    }
}

//! Floats that break naive arithmetic, for the hostile inputs of the fuzz
//! harness and the property tests (no_std: plain constants).

/// NaN, ±∞, ±0, ±`f64::MAX`, ±the smallest normal, ±the smallest
/// subnormal, ±1e300, 1e−300, ±1e15, 2⁵³ + 1, ±1e6 and ε. The fuzz harness
/// draws from it by index: keep the order (a reordering changes every
/// seeded fuzz run).
pub const HOSTILE_FLOATS: [f64; 20] = [
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    0.0,
    -0.0,
    f64::MAX,
    f64::MIN,
    f64::MIN_POSITIVE,
    -f64::MIN_POSITIVE,
    5e-324,
    -5e-324,
    1e300,
    -1e300,
    1e-300,
    1e15,
    -1e15,
    9_007_199_254_740_993.0,
    1e6,
    -1e6,
    f64::EPSILON,
];

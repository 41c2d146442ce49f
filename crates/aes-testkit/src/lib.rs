//! The one test kit of aes: everything the closed-loop tests, the fuzz
//! harness, the no_std probe and the benchmarks drive [`Aes::step`] with.
//!
//! - [`plant`]: the kinematic plant (steady-state single-track yaw response
//!   with a first-order lag, a steering actuator with lag and rate limit,
//!   brakes decelerating the mass);
//! - [`world`]: walkers and the scene builders (world → vehicle frame, the
//!   straight test road, small targets);
//! - [`paths`]: the reference lane change of the controller tests and
//!   benches;
//! - [`determinism`]: the fixed seeded scenario and the hash of every output
//!   bit that the std build, the no_std probe and the Python mirror compare;
//! - with the `std` feature: [`invariants`] of one step, the closed-loop
//!   [`harness`] of the robustness tests and the proptest [`strategies`].
//!
//! Without `std` the crate is `#![no_std]` and allocation-free: the probe
//! (`probe/no-std`) links it, so nothing here may pull `std` or `alloc`
//! into that graph. Trigonometry goes through `aes_core::math` (the `libm`
//! port the core uses), so a plant trace is the same in every build.
//!
//! [`Aes::step`]: aes_core::aes::Aes::step
#![no_std]

#[cfg(feature = "std")]
extern crate std;

pub mod determinism;
pub mod floats;
pub mod paths;
pub mod plant;
pub mod world;

#[cfg(feature = "std")]
pub mod harness;
#[cfg(feature = "std")]
pub mod invariants;
#[cfg(feature = "std")]
pub mod strategies;

//! Capability estimation (paper §IV-A): how hard the vehicle can brake and
//! turn right now, for the six scenarios of the paper's Table I.
//!
//! Every equation is a public function so that tests (and the Python
//! bindings) can check it on its own. All of them are derived from the
//! linear single-track model with **positive** per-axle cornering
//! stiffnesses C_f, C_r (`F_y = C·α`), a = CoG→front axle, b = CoG→rear
//! axle, l = a + b, h = CoG height, w = track width. Where they differ from
//! the paper, `docs/paper-notes.md` ("Capability estimation") has the
//! derivation:
//!
//! | quantity | implemented | paper |
//! |---|---|---|
//! | axle loads | F_n,f = m(g·b − h·a_x)/l, F_n,r = m(g·a + h·a_x)/l | a and b swapped |
//! | a_x,min | fixed point of the load transfer at a_x,min (closed form) | measured a_x |
//! | ρ_steering | δ_max / (l + K_us·v²), K_us = (m/l)(b/C_f − a/C_r) | `+` in K_us, K_us·v²/g |
//! | ρ_diff | M_max(C_f+C_r) / (C_f C_r l² − m v²(a C_f − b C_r)) | no l², speed term sign flipped |
//! | M_max | inner wheels at μ·(F_n/2 − ΔF(a_y)), a_y of the resulting turn (fixed point) | w μ m g/4: static loads |
//! | ρ̇_max | min(tuning, δ̇_max/(l + K_us v²)) when steering alone; tuning otherwise | tuning constant |
//!
//! Low or zero speed never divides by zero: the friction and threshold
//! curvatures use max(v, [`CURVATURE_SPEED_FLOOR_MPS`]), and the steering and
//! differential-braking curvatures are finite at v = 0 (the kinematic
//! δ_max/l and the standstill yaw-moment limit).

use crate::error::{check_finite, check_non_negative, check_range, AesError};
use crate::math::{abs, clamp, GRAVITY_MPS2};
use crate::tuning::Tuning;
use crate::vehicle::Vehicle;

/// Speed floor, m/s, of the friction and threshold curvatures a_y/v²: at
/// 0.1 m/s and μ = 1 they are 980 1/m, far above the kinematic δ_max/l, so the
/// floor never binds in practice and only keeps the numbers finite.
pub const CURVATURE_SPEED_FLOOR_MPS: f64 = 0.1;

/// Smallest denominator of the steady-state curvature formulas, as a share
/// of its standstill value. An oversteering car (K_us < 0) has no steady
/// state at and above its critical speed √(−l/K_us); there the formulas are
/// evaluated with this floor (a large, finite curvature that the friction
/// limit then saturates).
pub const STEADY_STATE_DENOMINATOR_FLOOR: f64 = 0.1;

/// Bisection iterations of the general (actuator-limited) deceleration solve.
const DECEL_BISECTION_ITERATIONS: usize = 80;

/// Bisection iterations of the differential-braking moment fixed point with
/// saturated or lifted wheels (2⁻⁸⁰ of the static moment).
const MOMENT_BISECTION_ITERATIONS: usize = 80;

/// The six capability scenarios of the paper's Table I, in table order.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Scenario {
    /// 1: pre-braking, then steering.
    PrebrakeSteering,
    /// 2: pre-braking, then differential braking.
    PrebrakeDifferential,
    /// 3: pre-braking, then steering and differential braking.
    PrebrakeCombined,
    /// 4: steering.
    Steering,
    /// 5: differential braking.
    Differential,
    /// 6: steering and differential braking.
    Combined,
}

impl Scenario {
    /// All scenarios in the paper's table order (numbers 1…6).
    pub const ALL: [Scenario; 6] = [
        Scenario::PrebrakeSteering,
        Scenario::PrebrakeDifferential,
        Scenario::PrebrakeCombined,
        Scenario::Steering,
        Scenario::Differential,
        Scenario::Combined,
    ];

    /// The paper's scenario number, 1…6.
    #[must_use]
    pub const fn number(self) -> u8 {
        match self {
            Self::PrebrakeSteering => 1,
            Self::PrebrakeDifferential => 2,
            Self::PrebrakeCombined => 3,
            Self::Steering => 4,
            Self::Differential => 5,
            Self::Combined => 6,
        }
    }

    /// The scenario with the paper's number `n`.
    ///
    /// # Errors
    /// [`AesError::OutOfRange`] naming `scenario` unless 1 ≤ n ≤ 6.
    pub const fn from_number(n: u8) -> Result<Self, AesError> {
        match n {
            1 => Ok(Self::PrebrakeSteering),
            2 => Ok(Self::PrebrakeDifferential),
            3 => Ok(Self::PrebrakeCombined),
            4 => Ok(Self::Steering),
            5 => Ok(Self::Differential),
            6 => Ok(Self::Combined),
            _ => Err(AesError::OutOfRange {
                field: "scenario",
                expected: "must be a scenario number in 1..=6",
            }),
        }
    }

    /// Longitudinal pre-braking before the evasion (scenarios 1–3).
    #[must_use]
    pub const fn pre_braking(self) -> bool {
        matches!(
            self,
            Self::PrebrakeSteering | Self::PrebrakeDifferential | Self::PrebrakeCombined
        )
    }

    /// Lateral motion by steering (scenarios 1, 3, 4, 6).
    #[must_use]
    pub const fn steering(self) -> bool {
        matches!(
            self,
            Self::PrebrakeSteering | Self::PrebrakeCombined | Self::Steering | Self::Combined
        )
    }

    /// Lateral motion by differential braking (scenarios 2, 3, 5, 6).
    #[must_use]
    pub const fn differential_braking(self) -> bool {
        matches!(
            self,
            Self::PrebrakeDifferential
                | Self::PrebrakeCombined
                | Self::Differential
                | Self::Combined
        )
    }

    /// Index into [`Capabilities::scenarios`] (number − 1).
    #[must_use]
    pub const fn index(self) -> usize {
        match self {
            Self::PrebrakeSteering => 0,
            Self::PrebrakeDifferential => 1,
            Self::PrebrakeCombined => 2,
            Self::Steering => 3,
            Self::Differential => 4,
            Self::Combined => 5,
        }
    }
}

/// The measured state the capabilities depend on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CapabilityInput {
    /// Longitudinal speed v_x,0, m/s (≥ 0).
    pub speed_mps: f64,
    /// Measured longitudinal acceleration a_x, m/s² (negative when braking).
    pub accel_x_mps2: f64,
    /// Friction coefficient μ_f of the front tyres (the lower of the two).
    pub mu_front: f64,
    /// Friction coefficient μ_r of the rear tyres (the lower of the two).
    pub mu_rear: f64,
    /// Brake effectiveness S_f of the front axle, 0 (failed) … 1 (nominal).
    pub brake_effectiveness_front: f64,
    /// Brake effectiveness S_r of the rear axle, 0 (failed) … 1 (nominal).
    pub brake_effectiveness_rear: f64,
}

impl CapabilityInput {
    /// Dry road, nominal brakes, constant speed.
    #[must_use]
    pub const fn nominal(speed_mps: f64) -> Self {
        Self {
            speed_mps,
            accel_x_mps2: 0.0,
            mu_front: 1.0,
            mu_rear: 1.0,
            brake_effectiveness_front: 1.0,
            brake_effectiveness_rear: 1.0,
        }
    }

    /// Checks every field.
    ///
    /// # Errors
    /// The first bad field: `speed_mps` (finite, in [0, 100] m/s),
    /// `accel_x_mps2` (finite, |a| ≤ 50 m/s²), `mu_front`/`mu_rear` (in
    /// [0, 2]), `brake_effectiveness_front`/`_rear` (in [0, 1]).
    pub fn validate(&self) -> Result<(), AesError> {
        check_non_negative("speed_mps", self.speed_mps)?;
        check_range(
            "speed_mps",
            self.speed_mps,
            0.0,
            100.0,
            "must be in [0, 100] m/s",
        )?;
        check_range(
            "accel_x_mps2",
            self.accel_x_mps2,
            -50.0,
            50.0,
            "must be in [-50, 50] m/s^2",
        )?;
        check_range("mu_front", self.mu_front, 0.0, 2.0, "must be in [0, 2]")?;
        check_range("mu_rear", self.mu_rear, 0.0, 2.0, "must be in [0, 2]")?;
        check_range(
            "brake_effectiveness_front",
            self.brake_effectiveness_front,
            0.0,
            1.0,
            "must be in [0, 1]",
        )?;
        check_range(
            "brake_effectiveness_rear",
            self.brake_effectiveness_rear,
            0.0,
            1.0,
            "must be in [0, 1]",
        )?;
        Ok(())
    }
}

/// The capability of one scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ScenarioCapability {
    /// Which scenario.
    pub scenario: Scenario,
    /// Pre-braking deceleration a_x,min, m/s² (≤ 0; 0 without pre-braking).
    pub decel_mps2: f64,
    /// Speed after pre-braking (t1), m/s (≥ 0; the input speed without).
    pub speed_mps: f64,
    /// ρ_max = min(ρ_steering + ρ_diff, ρ_fric, ρ_threshold), 1/m (≥ 0).
    pub max_curvature_per_m: f64,
    /// ρ̇_max, 1/(m·s) ([`curvature_rate_per_m_s`]: the tuning constant,
    /// bounded by the steering actuator's rate in scenarios 1 and 4).
    pub max_curvature_rate_per_m_s: f64,
    /// ρ_max,steering at `speed_mps` (0 when the scenario does not steer).
    pub curvature_steering_per_m: f64,
    /// ρ_max,diff at `speed_mps` (0 without differential braking): G(v)·M
    /// with the moment of
    /// [`differential_braking_yaw_moment_with_load_transfer_nm`], whose
    /// load transfer comes from the total lateral acceleration (steering
    /// included in scenarios 3 and 6).
    pub curvature_differential_per_m: f64,
    /// ρ_max,fric = min(μ_f, μ_r)·g / v², 1/m.
    pub curvature_friction_per_m: f64,
    /// ρ_max,threshold = a_y,threshold(v) / v², 1/m.
    pub curvature_threshold_per_m: f64,
}

/// Capabilities of all six scenarios.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Capabilities {
    /// Indexed by [`Scenario::index`], in table order.
    pub scenarios: [ScenarioCapability; 6],
    /// a_x,min, the largest deceleration, m/s² (≤ 0).
    pub max_decel_mps2: f64,
    /// Front axle load at the measured a_x, N.
    pub front_axle_load_n: f64,
    /// Rear axle load at the measured a_x, N.
    pub rear_axle_load_n: f64,
}

impl Capabilities {
    /// The capability of one scenario.
    #[must_use]
    pub fn get(&self, scenario: Scenario) -> &ScenarioCapability {
        let [s1, s2, s3, s4, s5, s6] = &self.scenarios;
        match scenario {
            Scenario::PrebrakeSteering => s1,
            Scenario::PrebrakeDifferential => s2,
            Scenario::PrebrakeCombined => s3,
            Scenario::Steering => s4,
            Scenario::Differential => s5,
            Scenario::Combined => s6,
        }
    }
}

/// Axle normal loads (F_n,f, F_n,r), N, at longitudinal acceleration a_x.
///
/// Moment balance about the rear and front contact points with the inertial
/// force −m·a_x at height h:
/// F_n,f = m(g·b − h·a_x)/l, F_n,r = m(g·a + h·a_x)/l (so F_n,f + F_n,r = m g).
/// Braking (a_x < 0) moves load to the front. Loads are clamped at ≥ 0 (a
/// lifted axle); the total is then still m g.
#[must_use]
pub fn axle_loads_n(vehicle: &Vehicle, accel_x_mps2: f64) -> (f64, f64) {
    let m = vehicle.mass_kg;
    let l = vehicle.wheelbase_m();
    let h = vehicle.cog_height_m;
    let front = m * (GRAVITY_MPS2 * vehicle.cog_to_rear_axle_m - h * accel_x_mps2) / l;
    let weight = m * GRAVITY_MPS2;
    // `crate::math::clamp`, not `f64::clamp`: the latter panics when a bound
    // is NaN (an unvalidated vehicle with a NaN mass).
    let front = clamp(front, 0.0, weight);
    (front, weight - front)
}

/// Friction-limited largest deceleration, m/s² (≤ 0), in closed form.
///
/// a_x = −(μ_f S_f F_n,f(a_x) + μ_r S_r F_n,r(a_x))/m with the loads of
/// [`axle_loads_n`] taken *at that deceleration* is linear in a_x:
///
/// a_x,min = −g (μ_f S_f b + μ_r S_r a) / (l − h (μ_f S_f − μ_r S_r)).
///
/// μ = S = 1 gives −g. If the denominator is not positive (h·μ_f S_f ≥
/// l + h·μ_r S_r: the front alone could tip the car) the result is the
/// tip-over limit −g·a/h. It is also never beyond −g·a/h (rear lift-off).
#[must_use]
pub fn friction_limited_deceleration_mps2(
    vehicle: &Vehicle,
    mu_front: f64,
    mu_rear: f64,
    brake_effectiveness_front: f64,
    brake_effectiveness_rear: f64,
) -> f64 {
    let a = vehicle.cog_to_front_axle_m;
    let b = vehicle.cog_to_rear_axle_m;
    let h = vehicle.cog_height_m;
    let l = vehicle.wheelbase_m();
    let kf = mu_front * brake_effectiveness_front;
    let kr = mu_rear * brake_effectiveness_rear;
    let denominator = l - h * (kf - kr);
    let tip_limit = if h > 0.0 {
        -GRAVITY_MPS2 * a / h
    } else {
        f64::NEG_INFINITY
    };
    let ax = if denominator > 0.0 {
        -GRAVITY_MPS2 * (kf * b + kr * a) / denominator
    } else {
        tip_limit
    };
    ax.max(tip_limit).min(0.0)
}

/// Brake force of one axle, N (≥ 0): S·min(μ·F_n, 2·F_wheel,max).
fn axle_brake_force_n(mu: f64, effectiveness: f64, load_n: f64, wheel_max_n: f64) -> f64 {
    effectiveness * (mu * load_n).min(2.0 * wheel_max_n)
}

/// Largest deceleration a_x,min, m/s² (≤ 0): the paper's eq. (capability0)
/// F_x,min / m with F_x,min = −Σ S_i·min(μ_i F_n,i, 2 F_wheel,max), the loads
/// taken at a_x,min itself (fixed point).
///
/// When no brake actuator saturates this is
/// [`friction_limited_deceleration_mps2`] (closed form). Otherwise the
/// fixed point of the piecewise-linear map is found by a bounded bisection
/// (80 halvings of [−(S_f+S_r)·2F_wheel,max/m, 0], below 1e-20 m/s²).
#[must_use]
pub fn max_deceleration_mps2(
    vehicle: &Vehicle,
    mu_front: f64,
    mu_rear: f64,
    brake_effectiveness_front: f64,
    brake_effectiveness_rear: f64,
) -> f64 {
    let m = vehicle.mass_kg;
    let wheel_max = vehicle.max_brake_force_per_wheel_n;
    let closed = friction_limited_deceleration_mps2(
        vehicle,
        mu_front,
        mu_rear,
        brake_effectiveness_front,
        brake_effectiveness_rear,
    );
    let (front, rear) = axle_loads_n(vehicle, closed);
    if mu_front * front <= 2.0 * wheel_max && mu_rear * rear <= 2.0 * wheel_max {
        return closed;
    }
    // residual(a) = a + F(a)/m: ≥ 0 at a = 0, < 0 below −F_cap/m.
    let residual = |ax: f64| {
        let (f, r) = axle_loads_n(vehicle, ax);
        ax + (axle_brake_force_n(mu_front, brake_effectiveness_front, f, wheel_max)
            + axle_brake_force_n(mu_rear, brake_effectiveness_rear, r, wheel_max))
            / m
    };
    let mut hi = 0.0;
    let mut lo =
        -(brake_effectiveness_front + brake_effectiveness_rear) * 2.0 * wheel_max / m - 1.0;
    for _ in 0..DECEL_BISECTION_ITERATIONS {
        let mid = 0.5 * (lo + hi);
        if residual(mid) >= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    // `hi` keeps residual ≥ 0: the brakes can deliver at least this much.
    let tip_limit = if vehicle.cog_height_m > 0.0 {
        -GRAVITY_MPS2 * vehicle.cog_to_front_axle_m / vehicle.cog_height_m
    } else {
        f64::NEG_INFINITY
    };
    hi.max(tip_limit).min(0.0)
}

/// Speed after pre-braking, m/s: eq. (prebraking) v = v0 + a_x,min·t_b,
/// clamped at ≥ 0 (the car stops within t_b when v0 < |a_x,min|·t_b).
#[must_use]
pub fn speed_after_prebraking_mps(speed_mps: f64, decel_mps2: f64, prebrake_time_s: f64) -> f64 {
    let v = speed_mps + decel_mps2 * prebrake_time_s;
    if v > 0.0 {
        v
    } else {
        0.0
    }
}

/// Steady-state steering curvature capability, 1/m (≥ 0).
///
/// The steady state of the linear single-track model is δ = l·ρ + K_us·v²·ρ
/// with K_us = (m/l)(b/C_f − a/C_r) (rad per m/s², positive = understeer), so
///
/// ρ_max,steering = |δ_max| / (l + K_us·v²).
///
/// (The paper writes K_us = (m/l)(b/C_f **+** a/C_r) and divides K_us·v² by
/// g; see the module table.) v = 0 gives the kinematic δ_max/l. The
/// denominator is floored at 0.1·l ([`STEADY_STATE_DENOMINATOR_FLOOR`]) for an
/// oversteering car near or above its critical speed.
#[must_use]
pub fn steering_curvature_per_m(vehicle: &Vehicle, speed_mps: f64) -> f64 {
    abs(vehicle.max_road_wheel_angle_rad) / steady_state_steering_gain_m(vehicle, speed_mps)
}

/// The steady-state road-wheel angle per unit curvature, l + K_us·v², m,
/// floored at [`STEADY_STATE_DENOMINATOR_FLOOR`]·l (an oversteering car near
/// or above its critical speed).
fn steady_state_steering_gain_m(vehicle: &Vehicle, speed_mps: f64) -> f64 {
    let l = vehicle.wheelbase_m();
    (l + vehicle.understeer_gradient_rad_per_mps2() * speed_mps * speed_mps)
        .max(STEADY_STATE_DENOMINATOR_FLOOR * l)
}

/// Largest yaw moment of differential braking without lateral load
/// transfer, N·m (≥ 0): both wheels of one side braked at their limit with
/// half the axle load each, lever w/2 each:
///
/// M_max = (w/2)·(S_f·min(μ_f F_n,f/2, F_wheel,max) + S_r·min(μ_r F_n,r/2, F_wheel,max)).
///
/// With μ_f = μ_r = μ, S = 1 and unsaturated actuators this is the paper's
/// w·μ·m·g/4 (the numerator of eq. capability2 without C_f + C_r). It is
/// [`inner_side_braking_yaw_moment_nm`] at a_y = 0; the capability uses the
/// load-transfer fixed point [`differential_braking_yaw_moment_with_load_transfer_nm`].
#[must_use]
pub fn differential_braking_yaw_moment_nm(
    vehicle: &Vehicle,
    front_axle_load_n: f64,
    rear_axle_load_n: f64,
    mu_front: f64,
    mu_rear: f64,
    brake_effectiveness_front: f64,
    brake_effectiveness_rear: f64,
) -> f64 {
    inner_side_braking_yaw_moment_nm(
        vehicle,
        front_axle_load_n,
        rear_axle_load_n,
        mu_front,
        mu_rear,
        brake_effectiveness_front,
        brake_effectiveness_rear,
        0.0,
    )
}

/// Lateral load transfer (ΔF_f, ΔF_r), N, at lateral acceleration a_y: the
/// load each wheel on the inside of the turn loses and each wheel on the
/// outside gains.
///
/// Roll moment balance: the inertial force m·a_y at height h is carried by
/// the two axles' load differences across the track, Σ 2ΔF·(w/2) = m a_y h;
/// shared in proportion to the static axle loads (the roll-stiffness split
/// of `aes_sim`'s double-track plant):
///
/// ΔF_f = m h a_y b / (l w),  ΔF_r = m h a_y a / (l w),  ΔF_f + ΔF_r = m h a_y / w.
///
/// Signed like a_y (a_y > 0 turning left unloads the left wheels).
#[must_use]
pub fn lateral_load_transfer_n(vehicle: &Vehicle, lateral_accel_mps2: f64) -> (f64, f64) {
    let total = vehicle.mass_kg * vehicle.cog_height_m * lateral_accel_mps2
        / (vehicle.wheelbase_m() * vehicle.track_width_m);
    (
        total * vehicle.cog_to_rear_axle_m,
        total * vehicle.cog_to_front_axle_m,
    )
}

/// Yaw moment of braking the two wheels on the inside of a turn at their
/// limit, at lateral acceleration a_y ≥ 0 towards that side, N·m (≥ 0).
///
/// The inner wheels carry F_z,i = max(F_n/2 − ΔF, 0) per axle
/// ([`lateral_load_transfer_n`]); each brakes with S·min(μ F_z,i,
/// F_wheel,max) at the lever w/2:
///
/// M(a_y) = (w/2)·Σ_axles S·min(μ·max(F_n/2 − ΔF(a_y), 0), F_wheel,max).
///
/// Non-increasing in a_y; a_y = 0 gives [`differential_braking_yaw_moment_nm`].
#[must_use]
#[allow(clippy::too_many_arguments)]
pub fn inner_side_braking_yaw_moment_nm(
    vehicle: &Vehicle,
    front_axle_load_n: f64,
    rear_axle_load_n: f64,
    mu_front: f64,
    mu_rear: f64,
    brake_effectiveness_front: f64,
    brake_effectiveness_rear: f64,
    lateral_accel_mps2: f64,
) -> f64 {
    let wheel_max = vehicle.max_brake_force_per_wheel_n;
    let (df, dr) = lateral_load_transfer_n(vehicle, lateral_accel_mps2);
    let inner_front = (0.5 * front_axle_load_n - df).max(0.0);
    let inner_rear = (0.5 * rear_axle_load_n - dr).max(0.0);
    let front = brake_effectiveness_front * (mu_front * inner_front).min(wheel_max);
    let rear = brake_effectiveness_rear * (mu_rear * inner_rear).min(wheel_max);
    0.5 * vehicle.track_width_m * (front + rear)
}

/// Largest yaw moment of differential braking with the lateral load
/// transfer it causes itself, N·m (≥ 0, finite).
///
/// The braked wheels are on the inside of the turn they produce, so the
/// lateral acceleration of the resulting steady state,
/// a_y(M) = min(v²·(ρ_s + G(v)·M), a_y,max) with G(v) =
/// [`differential_braking_curvature_per_m`] per N·m and ρ_s the curvature
/// the steering adds (0 without steering), unloads them. a_y,max (the
/// friction or threshold limit the capability is clamped to anyway) caps the
/// transfer where the linear steady state would exceed what the car can
/// reach. M is the fixed point M = M_in(a_y(M)) of
/// [`inner_side_braking_yaw_moment_nm`]. While no wheel saturates or lifts
/// and a_y < a_y,max it is linear:
///
/// M = (M_0 − k v² ρ_s) / (1 + k v² G),  M_0 = (w/4)(S_f μ_f F_n,f + S_r μ_r F_n,r),
/// k = m h (S_f μ_f b + S_r μ_r a) / (2 l),
///
/// which for μ_f = μ_r = μ, S = 1 and the static loads is
/// (w μ m g / 4)/(1 + μ m h v² G / 2). Otherwise (a saturated actuator, a
/// lifted wheel, the cap) the unique fixed point of the non-increasing map is
/// found by 80 halvings of [0, M_in(a_y(0))]. v = 0 gives M_in(0), the
/// static moment.
///
/// The axle loads F_n,f, F_n,r are the caller's (at a_x,min with
/// pre-braking, at the measured a_x without); the deceleration of the
/// differential braking itself is not added: it moves load from the rear to
/// the front wheel on *both* sides, so the inner side's total is unchanged,
/// and so is M whenever μ_f S_f = μ_r S_r and no actuator saturates. G is the
/// linear single-track gain with the constant C_f, C_r (no load dependence of
/// the cornering stiffness, no side-force loss of the braked wheels); see
/// `docs/paper-notes.md` (A8) for how this compares
/// with the double-track plant.
#[must_use]
#[allow(clippy::too_many_arguments)]
pub fn differential_braking_yaw_moment_with_load_transfer_nm(
    vehicle: &Vehicle,
    front_axle_load_n: f64,
    rear_axle_load_n: f64,
    mu_front: f64,
    mu_rear: f64,
    brake_effectiveness_front: f64,
    brake_effectiveness_rear: f64,
    speed_mps: f64,
    steering_curvature_per_m: f64,
    max_lateral_accel_mps2: f64,
) -> f64 {
    let v2 = speed_mps * speed_mps;
    let gain = differential_braking_curvature_per_m(vehicle, speed_mps, 1.0);
    let moment_at = |ay: f64| {
        inner_side_braking_yaw_moment_nm(
            vehicle,
            front_axle_load_n,
            rear_axle_load_n,
            mu_front,
            mu_rear,
            brake_effectiveness_front,
            brake_effectiveness_rear,
            ay,
        )
    };
    let ay_cap = max_lateral_accel_mps2.max(0.0);
    let ay_of = |moment: f64| (v2 * (steering_curvature_per_m + gain * moment)).min(ay_cap);
    // Linear branch: every inner wheel loaded and below its actuator limit.
    let (m, a, b, h, l, w) = (
        vehicle.mass_kg,
        vehicle.cog_to_front_axle_m,
        vehicle.cog_to_rear_axle_m,
        vehicle.cog_height_m,
        vehicle.wheelbase_m(),
        vehicle.track_width_m,
    );
    let kf = mu_front * brake_effectiveness_front;
    let kr = mu_rear * brake_effectiveness_rear;
    let m0 = 0.25 * w * (kf * front_axle_load_n + kr * rear_axle_load_n);
    let k = m * h * (kf * b + kr * a) / (2.0 * l);
    let linear = (m0 - k * v2 * steering_curvature_per_m) / (1.0 + k * v2 * gain);
    let linear_ay = v2 * (steering_curvature_per_m + gain * linear);
    if linear >= 0.0 && linear.is_finite() && linear_ay <= ay_cap {
        let ay = linear_ay;
        let (df, dr) = lateral_load_transfer_n(vehicle, ay);
        let (fi, ri) = (0.5 * front_axle_load_n - df, 0.5 * rear_axle_load_n - dr);
        let wheel_max = vehicle.max_brake_force_per_wheel_n;
        if fi >= 0.0 && ri >= 0.0 && mu_front * fi <= wheel_max && mu_rear * ri <= wheel_max {
            return linear;
        }
    }
    // residual(M) = M_in(a_y(M)) − M: > 0 below the fixed point, ≤ 0 above.
    let mut lo = 0.0;
    let mut hi = moment_at(ay_of(0.0));
    if !(hi > 0.0) || !hi.is_finite() {
        return 0.0;
    }
    for _ in 0..MOMENT_BISECTION_ITERATIONS {
        let mid = 0.5 * (lo + hi);
        if moment_at(ay_of(mid)) - mid > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    // `lo` keeps residual > 0: the brakes deliver at least this much.
    lo
}

/// Steady-state curvature from a yaw moment M at δ = 0, 1/m (≥ 0).
///
/// Solving the single-track steady state with an external yaw moment:
///
/// ρ = M·(C_f + C_r) / (C_f C_r l² − m v² (a C_f − b C_r)).
///
/// (The paper's eq. capability2 has C_f C_r without l², dimensionally
/// inconsistent, and the speed term with the opposite sign, which makes it
/// diverge at a finite speed for an understeering car.) The denominator is
/// floored at 0.1·C_f C_r l² for an oversteering car near its critical speed.
#[must_use]
pub fn differential_braking_curvature_per_m(
    vehicle: &Vehicle,
    speed_mps: f64,
    yaw_moment_nm: f64,
) -> f64 {
    let cf = vehicle.cornering_stiffness_front_n_per_rad;
    let cr = vehicle.cornering_stiffness_rear_n_per_rad;
    let l = vehicle.wheelbase_m();
    let a = vehicle.cog_to_front_axle_m;
    let b = vehicle.cog_to_rear_axle_m;
    let standstill = cf * cr * l * l;
    let denominator = (standstill - vehicle.mass_kg * speed_mps * speed_mps * (a * cf - b * cr))
        .max(STEADY_STATE_DENOMINATOR_FLOOR * standstill);
    abs(yaw_moment_nm) * (cf + cr) / denominator
}

/// Curvature rate the steering actuator can produce, 1/(m·s) (≥ 0).
///
/// Differentiating the steady state δ = (l + K_us·v²)·ρ of
/// [`steering_curvature_per_m`] at constant speed gives
///
/// ρ̇_max,steering = δ̇_max / (l + K_us·v²),  δ̇_max = `max_road_wheel_rate_radps`,
///
/// divided by the servo's rate overshoot p ≥ 1
/// ([`Vehicle::steering_servo_rate_overshoot`]: 1 for a first-order servo,
/// 1.21 for a second-order one at ζ 0.7), the peak rate the lead-compensated
/// servo needs per unit of a ramped request; the quasi-static bound: a path whose curvature changes faster needs a
/// road-wheel rate the actuator does not have (the yaw and side-slip
/// dynamics add their own lag on top, which the controller's ramp
/// feed-forward compensates only within this rate). Same denominator floor as
/// [`steering_curvature_per_m`]; v = 0 gives the kinematic δ̇_max/l.
#[must_use]
pub fn steering_curvature_rate_per_m_s(vehicle: &Vehicle, speed_mps: f64) -> f64 {
    abs(vehicle.max_road_wheel_rate_radps)
        / (vehicle.steering_servo_rate_overshoot()
            * steady_state_steering_gain_m(vehicle, speed_mps))
}

/// ρ̇_max of a scenario, 1/(m·s) (> 0 for a validated tuning).
///
/// - Steering without differential braking (scenarios 1, 4):
///   min(`tuning.max_curvature_rate_per_m_s`, [`steering_curvature_rate_per_m_s`]).
/// - With differential braking (2, 3, 5, 6): the tuning constant. In the
///   linear model the curvature is ρ_steering(δ) + G·M, so the rates add,
///   ρ̇ = δ̇/(l + K_us v²) + G·Ṁ; the brake actuator is a first-order lag
///   without a rate limit, so the quasi-static Ṁ (and hence the sum) is not
///   bounded by it, and the paper's constant ("out of scope") remains.
#[must_use]
pub fn curvature_rate_per_m_s(
    vehicle: &Vehicle,
    tuning: &Tuning,
    scenario: Scenario,
    speed_mps: f64,
) -> f64 {
    let constant = tuning.max_curvature_rate_per_m_s;
    if scenario.steering() && !scenario.differential_braking() {
        constant.min(steering_curvature_rate_per_m_s(vehicle, speed_mps))
    } else {
        constant
    }
}

/// Friction curvature limit ρ_max,fric = min(μ_f, μ_r)·g / v², 1/m
/// (eq. capability3), with v floored at [`CURVATURE_SPEED_FLOOR_MPS`].
#[must_use]
pub fn friction_curvature_per_m(mu_front: f64, mu_rear: f64, speed_mps: f64) -> f64 {
    let v = speed_mps.max(CURVATURE_SPEED_FLOOR_MPS);
    mu_front.min(mu_rear).max(0.0) * GRAVITY_MPS2 / (v * v)
}

/// Threshold curvature ρ_max,threshold = a_y,threshold(v) / v², 1/m
/// (eq. capability4), with v floored at [`CURVATURE_SPEED_FLOOR_MPS`].
#[must_use]
pub fn threshold_curvature_per_m(tuning: &Tuning, speed_mps: f64) -> f64 {
    let v = speed_mps.max(CURVATURE_SPEED_FLOOR_MPS);
    tuning.lateral_accel_threshold_at(speed_mps) / (v * v)
}

/// The capability of one scenario from already computed shared parts.
fn scenario_capability(
    vehicle: &Vehicle,
    tuning: &Tuning,
    input: &CapabilityInput,
    scenario: Scenario,
    max_decel_mps2: f64,
) -> ScenarioCapability {
    let (decel, speed, load_accel) = if scenario.pre_braking() {
        let v = speed_after_prebraking_mps(input.speed_mps, max_decel_mps2, tuning.prebrake_time_s);
        // The evasion starts at the end of pre-braking, with the load
        // transfer of a_x,min still present (the paper's reason for
        // pre-braking).
        (max_decel_mps2, v, max_decel_mps2)
    } else {
        (0.0, input.speed_mps, input.accel_x_mps2)
    };
    let steering = if scenario.steering() {
        steering_curvature_per_m(vehicle, speed)
    } else {
        0.0
    };
    let friction = friction_curvature_per_m(input.mu_front, input.mu_rear, speed);
    let threshold = threshold_curvature_per_m(tuning, speed);
    let differential = if scenario.differential_braking() {
        let (front, rear) = axle_loads_n(vehicle, load_accel);
        // The lateral acceleration the capability is clamped to (a_y of
        // min(ρ_fric, ρ_threshold)): no steady state goes beyond it.
        let ay_max = (input.mu_front.min(input.mu_rear).max(0.0) * GRAVITY_MPS2)
            .min(tuning.lateral_accel_threshold_at(speed));
        let moment = differential_braking_yaw_moment_with_load_transfer_nm(
            vehicle,
            front,
            rear,
            input.mu_front,
            input.mu_rear,
            input.brake_effectiveness_front,
            input.brake_effectiveness_rear,
            speed,
            steering,
            ay_max,
        );
        differential_braking_curvature_per_m(vehicle, speed, moment)
    } else {
        0.0
    };
    ScenarioCapability {
        scenario,
        decel_mps2: decel,
        speed_mps: speed,
        max_curvature_per_m: (steering + differential).min(friction).min(threshold),
        max_curvature_rate_per_m_s: curvature_rate_per_m_s(vehicle, tuning, scenario, speed),
        curvature_steering_per_m: steering,
        curvature_differential_per_m: differential,
        curvature_friction_per_m: friction,
        curvature_threshold_per_m: threshold,
    }
}

/// Capabilities of all six scenarios (paper §IV-A).
///
/// Per scenario: speed v = v0 (or v0 + a_x,min·t_pb ≥ 0 with pre-braking),
/// ρ_max = min(ρ_steering(v) + ρ_diff(v), ρ_fric(v), ρ_threshold(v)) with the
/// terms of scenarios that do not steer / brake differentially set to 0, and
/// ρ̇_max from [`curvature_rate_per_m_s`]. Differential braking uses the axle
/// loads at a_x,min with pre-braking and at the measured a_x without, the
/// lateral load transfer of the turn it produces (steering included, capped
/// at the a_y of min(ρ_fric, ρ_threshold)), see
/// [`differential_braking_yaw_moment_with_load_transfer_nm`]. `vehicle` and
/// `tuning` must be validated.
///
/// # Errors
/// The first invalid field of `input` ([`CapabilityInput::validate`]).
pub fn estimate_capabilities(
    vehicle: &Vehicle,
    tuning: &Tuning,
    input: &CapabilityInput,
) -> Result<Capabilities, AesError> {
    input.validate()?;
    let max_decel = max_deceleration_mps2(
        vehicle,
        input.mu_front,
        input.mu_rear,
        input.brake_effectiveness_front,
        input.brake_effectiveness_rear,
    );
    check_finite("max_decel_mps2", max_decel)?;
    let (front, rear) = axle_loads_n(vehicle, input.accel_x_mps2);
    let scenarios =
        Scenario::ALL.map(|s| scenario_capability(vehicle, tuning, input, s, max_decel));
    Ok(Capabilities {
        scenarios,
        max_decel_mps2: max_decel,
        front_axle_load_n: front,
        rear_axle_load_n: rear,
    })
}

#[cfg(test)]
#[allow(clippy::arithmetic_side_effects)]
mod tests {
    use super::*;

    #[test]
    fn scenario_numbers_round_trip() {
        for (i, s) in Scenario::ALL.iter().enumerate() {
            assert_eq!(usize::from(s.number()), i + 1);
            assert_eq!(s.index(), i);
            assert_eq!(Scenario::from_number(s.number()).unwrap(), *s);
        }
        assert_eq!(Scenario::from_number(0).unwrap_err().field(), "scenario");
        assert!(Scenario::from_number(7).is_err());
    }

    #[test]
    fn prebraking_speed_clamps_at_zero() {
        assert!((speed_after_prebraking_mps(20.0, -9.0, 0.2) - 18.2).abs() < 1e-12);
        assert_eq!(speed_after_prebraking_mps(1.0, -9.0, 0.2), 0.0);
    }

    #[test]
    fn invalid_input_names_the_field() {
        let v = Vehicle::passenger_car();
        let t = Tuning::standard();
        let mut i = CapabilityInput::nominal(20.0);
        i.mu_rear = f64::NAN;
        assert_eq!(
            estimate_capabilities(&v, &t, &i).unwrap_err().field(),
            "mu_rear"
        );
        let mut i = CapabilityInput::nominal(-1.0);
        assert_eq!(
            estimate_capabilities(&v, &t, &i).unwrap_err().field(),
            "speed_mps"
        );
        i.speed_mps = 1.0;
        i.brake_effectiveness_front = 1.5;
        assert_eq!(
            estimate_capabilities(&v, &t, &i).unwrap_err().field(),
            "brake_effectiveness_front"
        );
    }

    #[test]
    fn actuator_limit_binds_with_weak_brakes() {
        let mut v = Vehicle::passenger_car();
        v.max_brake_force_per_wheel_n = 2000.0;
        // 4 wheels × 2 kN on 1800 kg: at most 4.44 m/s², whatever the friction.
        let ax = max_deceleration_mps2(&v, 1.0, 1.0, 1.0, 1.0);
        assert!((ax + 8000.0 / 1800.0).abs() < 1e-9, "{ax}");
    }
}

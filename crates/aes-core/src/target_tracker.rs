//! Target tracker: per target a constant-velocity Kalman filter fed by noisy,
//! delayed, dropping-out detections, with a stationary hypothesis. Its
//! output is the [`Target`]s the AES plans against (not to be confused with
//! [`crate::control::tracking`], the path-tracking controller).
//!
//! # Frame and time
//! Detections and tracks are in one **non-rotating ground frame** (the
//! odometry frame of [`crate::step_io`]): x, y in m, velocities over ground
//! in m/s. A detection carries its own measurement time `time_s` (the
//! capture instant, i.e. the cycle time minus the sensor latency); a track's
//! state describes the instant of its last update, and [`TrackerState::targets_at`]
//! predicts it to the output time (latency compensation).
//!
//! # Filter (per track, per axis)
//! The state is (p, v) on x and on y; the axes are independent (white
//! acceleration noise of the same spectral density q on each axis,
//! measurement noise diagonal), so each axis is a 2-state filter and the
//! 4×4 covariance is block diagonal. Over Δt:
//!
//! ```text
//! p ← p + v·Δt
//! P ← F P Fᵀ + q·[Δt³/3  Δt²/2; Δt²/2  Δt]        F = [1 Δt; 0 1]
//! ```
//!
//! The sensor measures position and velocity, z = (p, v) with
//! R = diag(σ_p², σ_v²), H = I: S = P + R, K = P S⁻¹, x ← x + K (z − x),
//! P ← P − P S⁻¹ P. The normalised innovation squared
//! NIS = Σ_axes yᵀ S⁻¹ y is χ² with 4 degrees of freedom for a consistent
//! filter (mean 4); it is reported per cycle ([`TrackerReport::nis_sum`]).
//!
//! # Stationary vs moving (documented classification)
//! With v̂ the velocity estimate and σ_v̂ = √(max(P_vx, P_vy)) its standard
//! deviation, a track is *evidently moving* in a cycle when
//! |v̂| > max(k·σ_v̂, v_floor) (`stationary_sigmas` = k,
//! `moving_speed_floor_mps` = v_floor), else *evidently stopped*. A new
//! track takes the class of its first cycle; afterwards the class flips only
//! after `classification_cycles` consecutive cycles of the other evidence
//! (hysteresis, so noise does not toggle it). A detection of kind
//! [`TargetKind::Static`] is always stationary.
//!
//! A **stationary** track is output with speed 0, yaw rate 0 and the
//! heading of its box (the detection's `heading_rad`), never the direction
//! of its noisy velocity; a **moving** track with speed |v̂| and the
//! direction of v̂ (whose standard deviation is below σ_v̂/|v̂| < 1/k rad).
//! Yaw rate and acceleration are output as 0 (constant-velocity model; a
//! constant-turn-rate model is not implemented).
//!
//! # Dropouts and bad data
//! - A track without a detection coasts: [`TrackerState::targets_at`]
//!   predicts it further, its covariance grows with the gap; it is deleted
//!   once `now − last update > coast_timeout_s`, "last update" being the
//!   cycle time at which a detection last reached the track (not the
//!   detection's own measurement time, which lags the cycle by the sensor
//!   latency: a timeout shorter than the latency would otherwise delete
//!   every track in the cycle that made it).
//! - A detection with a NaN/∞ field, a position beyond `max_range_m`, a
//!   speed above [`MAX_SPEED_MPS`], a negative or oversized box, or a
//!   measurement time after the cycle time or more than
//!   [`MAX_DETECTION_AGE_S`] before it is dropped and counted
//!   ([`TrackerReport::invalid`]).
//! - A second detection with an id already seen this cycle is dropped and
//!   counted ([`TrackerReport::duplicates`]).
//! - A detection older than its track's state (out of sequence) is dropped
//!   and counted ([`TrackerReport::out_of_sequence`]).
//! - The cycle time going backwards (or not finite) deletes every track
//!   ([`TrackerReport::time_reset`]); the cycle's detections then start new
//!   tracks.
//! - A detection whose NIS exceeds `gate_nis` (a teleport, or a track
//!   confused with another) re-initialises its track from the detection
//!   ([`TrackerReport::track_resets`]).
//! - A filter whose innovation covariance is not positive definite (never
//!   expected; guards the arithmetic) is re-initialised the same way.
//! - No room for a new track: the detection is counted in
//!   [`TrackerReport::capacity_dropped`] ([`TargetTracker::update`], list
//!   order); with [`TargetTracker::update_by_relevance`] it replaces the
//!   least relevant track when it is more relevant
//!   ([`TrackerReport::evicted`], [`crate::relevance`]).
//!
//! So every output is finite: states come only from finite, range-checked
//! detections and from predictions over bounded times.
//!
//! # Box growth over the horizon
//! [`TrackOutput::position_std_m`] is the standard deviation of the
//! position at the output time (largest axis), and
//! [`TrackOutput::position_std_at`] its growth over a prediction time τ:
//! σ²(τ) = P_pp + 2τ P_pv + τ² P_vv + q τ³/3 (largest axis). A caller may
//! grow the target's box by a multiple of it (the simulator's adapter adds
//! `box_margin_sigmas · σ(0)` to each side).
//!
//! # One file
//! About 730 lines without the tests (a hundred of them are this
//! specification): one block of the architecture, the tracker. The per-axis
//! filter, the track with its classification and the tracker's association,
//! capacity and report share the track's private state, and the rules above
//! cover all three. A split would need that state public to the crate
//! without making any part easier to read.

use core::cmp::Ordering;

use heapless::Vec;

use crate::error::{check_non_negative, check_positive, check_range, AesError};
use crate::limits::{MAX_SPEED_MPS, MAX_TRACKS};
use crate::math::{abs, atan2, hypot, sqrt};
use crate::relevance::RelevanceKey;
use crate::target::{Target, TargetKind};

/// Oldest measurement accepted, s before the cycle time: a sensor pipeline
/// delivers within a few hundred milliseconds; an older time stamp is a
/// fault (and would be predicted over an unbounded time).
pub const MAX_DETECTION_AGE_S: f64 = 1.0;

/// Largest box side accepted in a detection, m.
pub const MAX_BOX_SIDE_M: f64 = 50.0;

/// One detection of one target (ground frame, see the module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Detection {
    /// Track id given by the sensor.
    pub id: u32,
    /// What it is.
    pub kind: TargetKind,
    /// Measurement (capture) time, s.
    pub time_s: f64,
    /// Box centre x, m.
    pub x_m: f64,
    /// Box centre y, m.
    pub y_m: f64,
    /// Heading of the box's length axis, rad.
    pub heading_rad: f64,
    /// Velocity over ground along x, m/s.
    pub vx_mps: f64,
    /// Velocity over ground along y, m/s.
    pub vy_mps: f64,
    /// Length, m.
    pub length_m: f64,
    /// Width, m.
    pub width_m: f64,
}

/// Tracker configuration (validated by [`TrackerConfig::new`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackerConfig {
    /// Measurement noise σ_p on each position axis, m (> 0).
    pub position_noise_std_m: f64,
    /// Measurement noise σ_v on each velocity axis, m/s (> 0).
    pub velocity_noise_std_mps: f64,
    /// White-acceleration spectral density q, m²/s³ (> 0).
    pub accel_noise_psd_m2ps3: f64,
    /// k of the stationary test |v̂| ≤ k·σ_v̂ (≥ 0).
    pub stationary_sigmas: f64,
    /// Speed below which a track is never evidently moving, m/s (≥ 0).
    pub moving_speed_floor_mps: f64,
    /// Consecutive cycles of contrary evidence before the class flips (≥ 1).
    pub classification_cycles: u16,
    /// Time without detection after which a track is deleted, s (> 0).
    pub coast_timeout_s: f64,
    /// NIS (4 degrees of freedom) above which a detection re-initialises
    /// its track, (> 0).
    pub gate_nis: f64,
    /// Largest |x|, |y| of a plausible detection, m (> 0).
    pub max_range_m: f64,
}

impl TrackerConfig {
    /// Defaults for the given sensor noise: q = 2 m²/s³ (accelerations of a
    /// few m/s² over a cycle), k = 3, v_floor = 0.1 m/s, 5 cycles of
    /// hysteresis, 0.5 s coast, gate 30 (χ²₄ tail probability ≈ 5·10⁻⁶),
    /// range 500 m.
    ///
    /// # Errors
    /// [`TrackerConfig::validate`]'s.
    pub fn new(position_noise_std_m: f64, velocity_noise_std_mps: f64) -> Result<Self, AesError> {
        let config = Self {
            position_noise_std_m,
            velocity_noise_std_mps,
            accel_noise_psd_m2ps3: 2.0,
            stationary_sigmas: 3.0,
            moving_speed_floor_mps: 0.1,
            classification_cycles: 5,
            coast_timeout_s: 0.5,
            gate_nis: 30.0,
            max_range_m: 500.0,
        };
        config.validate()?;
        Ok(config)
    }

    /// Checks every field.
    ///
    /// # Errors
    /// [`AesError::NonFinite`] / [`AesError::OutOfRange`] naming the field.
    pub fn validate(&self) -> Result<(), AesError> {
        check_positive("position_noise_std_m", self.position_noise_std_m)?;
        check_positive("velocity_noise_std_mps", self.velocity_noise_std_mps)?;
        check_positive("accel_noise_psd_m2ps3", self.accel_noise_psd_m2ps3)?;
        check_non_negative("stationary_sigmas", self.stationary_sigmas)?;
        check_non_negative("moving_speed_floor_mps", self.moving_speed_floor_mps)?;
        if self.classification_cycles == 0 {
            return Err(AesError::OutOfRange {
                field: "classification_cycles",
                expected: "must be >= 1",
            });
        }
        check_range(
            "coast_timeout_s",
            self.coast_timeout_s,
            1e-6,
            60.0,
            "must be in (0, 60] s",
        )?;
        check_positive("gate_nis", self.gate_nis)?;
        check_positive("max_range_m", self.max_range_m)?;
        Ok(())
    }
}

/// One axis: (p, v) and the symmetric covariance [pp pv; pv vv].
#[derive(Clone, Copy, Debug, PartialEq)]
struct Axis {
    p: f64,
    v: f64,
    pp: f64,
    pv: f64,
    vv: f64,
}

impl Axis {
    fn init(p: f64, v: f64, rp: f64, rv: f64) -> Self {
        Self {
            p,
            v,
            pp: rp,
            pv: 0.0,
            vv: rv,
        }
    }

    /// Prediction over `dt` ≥ 0 with spectral density `q`.
    fn predicted(&self, dt: f64, q: f64) -> Self {
        let dt2 = dt * dt;
        Self {
            p: self.p + self.v * dt,
            v: self.v,
            pp: self.pp + 2.0 * dt * self.pv + dt2 * self.vv + q * dt2 * dt / 3.0,
            pv: self.pv + dt * self.vv + 0.5 * q * dt2,
            vv: self.vv + q * dt,
        }
    }

    /// Update with z = (zp, zv), R = diag(rp, rv); returns the NIS, or
    /// `None` when S is not positive definite (state unchanged).
    fn update(&mut self, zp: f64, zv: f64, rp: f64, rv: f64) -> Option<f64> {
        let (s11, s12, s22) = (self.pp + rp, self.pv, self.vv + rv);
        let det = s11 * s22 - s12 * s12;
        if !(det > 0.0) || !(s11 > 0.0) || !det.is_finite() {
            return None;
        }
        let (i11, i12, i22) = (s22 / det, -s12 / det, s11 / det);
        let (y1, y2) = (zp - self.p, zv - self.v);
        let nis = y1 * (i11 * y1 + i12 * y2) + y2 * (i12 * y1 + i22 * y2);
        // K = P S⁻¹ (P symmetric: [pp pv; pv vv]).
        let k11 = self.pp * i11 + self.pv * i12;
        let k12 = self.pp * i12 + self.pv * i22;
        let k21 = self.pv * i11 + self.vv * i12;
        let k22 = self.pv * i12 + self.vv * i22;
        self.p += k11 * y1 + k12 * y2;
        self.v += k21 * y1 + k22 * y2;
        // P ← P − K P.
        let pp = self.pp - (k11 * self.pp + k12 * self.pv);
        let pv = self.pv - (k11 * self.pv + k12 * self.vv);
        let vv = self.vv - (k21 * self.pv + k22 * self.vv);
        self.pp = if pp > 0.0 { pp } else { 0.0 };
        self.pv = pv;
        self.vv = if vv > 0.0 { vv } else { 0.0 };
        Some(nis)
    }

    fn position_var_at(&self, tau: f64, q: f64) -> f64 {
        let t = if tau > 0.0 { tau } else { 0.0 };
        self.predicted(t, q).pp
    }
}

/// One track.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Track {
    id: u32,
    kind: TargetKind,
    time_s: f64,
    /// Cycle time of the last detection that reached the track, s.
    received_s: f64,
    x: Axis,
    y: Axis,
    heading_rad: f64,
    length_m: f64,
    width_m: f64,
    stationary: bool,
    contrary_cycles: u16,
    updates: u32,
}

impl Track {
    fn new(d: &Detection, config: &TrackerConfig, now_s: f64) -> Self {
        let rp = config.position_noise_std_m * config.position_noise_std_m;
        let rv = config.velocity_noise_std_mps * config.velocity_noise_std_mps;
        let mut track = Self {
            id: d.id,
            kind: d.kind,
            time_s: d.time_s,
            received_s: now_s,
            x: Axis::init(d.x_m, d.vx_mps, rp, rv),
            y: Axis::init(d.y_m, d.vy_mps, rp, rv),
            heading_rad: d.heading_rad,
            length_m: d.length_m,
            width_m: d.width_m,
            stationary: false,
            contrary_cycles: 0,
            updates: 1,
        };
        track.stationary = d.kind == TargetKind::Static || !track.evidently_moving(config);
        track
    }

    /// The sensor's id of the track.
    #[must_use]
    pub fn id(&self) -> u32 {
        self.id
    }

    /// Whether the track is classified stationary.
    #[must_use]
    pub fn is_stationary(&self) -> bool {
        self.stationary
    }

    /// Time of the last update, s.
    #[must_use]
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Estimated (x, y, vx, vy) at the last update.
    #[must_use]
    pub fn estimate(&self) -> (f64, f64, f64, f64) {
        (self.x.p, self.y.p, self.x.v, self.y.v)
    }

    fn velocity_std(&self) -> f64 {
        sqrt(if self.x.vv > self.y.vv {
            self.x.vv
        } else {
            self.y.vv
        })
    }

    fn evidently_moving(&self, config: &TrackerConfig) -> bool {
        let threshold = config.stationary_sigmas * self.velocity_std();
        let threshold = if threshold > config.moving_speed_floor_mps {
            threshold
        } else {
            config.moving_speed_floor_mps
        };
        hypot(self.x.v, self.y.v) > threshold
    }

    fn classify(&mut self, config: &TrackerConfig) {
        if self.kind == TargetKind::Static {
            self.stationary = true;
            return;
        }
        let contrary = self.evidently_moving(config) == self.stationary;
        if contrary {
            self.contrary_cycles = self.contrary_cycles.saturating_add(1);
            if self.contrary_cycles >= config.classification_cycles {
                self.stationary = !self.stationary;
                self.contrary_cycles = 0;
            }
        } else {
            self.contrary_cycles = 0;
        }
    }

    /// Predict to the detection's time and update; `None` when the gate or
    /// the arithmetic refuses it (the caller re-initialises).
    fn update(&mut self, d: &Detection, config: &TrackerConfig) -> Option<f64> {
        let q = config.accel_noise_psd_m2ps3;
        let dt = d.time_s - self.time_s;
        let rp = config.position_noise_std_m * config.position_noise_std_m;
        let rv = config.velocity_noise_std_mps * config.velocity_noise_std_mps;
        let mut x = self.x.predicted(dt, q);
        let mut y = self.y.predicted(dt, q);
        let nis = x.update(d.x_m, d.vx_mps, rp, rv)? + y.update(d.y_m, d.vy_mps, rp, rv)?;
        if !(nis <= config.gate_nis) || !x.p.is_finite() || !y.p.is_finite() {
            return None;
        }
        self.x = x;
        self.y = y;
        self.time_s = d.time_s;
        self.heading_rad = d.heading_rad;
        self.length_m = d.length_m;
        self.width_m = d.width_m;
        self.kind = d.kind;
        self.updates = self.updates.saturating_add(1);
        self.classify(config);
        Some(nis)
    }

    /// The track as a target at `now_s` (module docs).
    #[must_use]
    pub fn output_at(&self, config: &TrackerConfig, now_s: f64) -> TrackOutput {
        let q = config.accel_noise_psd_m2ps3;
        let dt = now_s - self.time_s;
        let dt = if dt > 0.0 { dt } else { 0.0 };
        let (x, y) = if self.stationary {
            // A stationary target does not move: no extrapolation of its
            // noisy velocity; the covariance still grows.
            let mut x = self.x.predicted(dt, q);
            let mut y = self.y.predicted(dt, q);
            x.p = self.x.p;
            y.p = self.y.p;
            (x, y)
        } else {
            (self.x.predicted(dt, q), self.y.predicted(dt, q))
        };
        let speed = hypot(x.v, y.v);
        let (heading_rad, speed_mps) = if self.stationary {
            (self.heading_rad, 0.0)
        } else {
            (atan2(y.v, x.v), speed)
        };
        let kind = if self.kind == TargetKind::Static && speed_mps > 0.0 {
            TargetKind::Vehicle
        } else {
            self.kind
        };
        TrackOutput {
            id: self.id,
            target: Target {
                x_m: x.p,
                y_m: y.p,
                heading_rad,
                speed_mps,
                length_m: self.length_m,
                width_m: self.width_m,
                yaw_rate_radps: 0.0,
                accel_mps2: 0.0,
                kind,
            },
            stationary: self.stationary,
            x,
            y,
            accel_noise_psd_m2ps3: q,
        }
    }
}

/// A track as the AES sees it at the output time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrackOutput {
    /// The sensor's id.
    pub id: u32,
    /// The target (ground frame of the detections).
    pub target: Target,
    /// Classified stationary.
    pub stationary: bool,
    x: Axis,
    y: Axis,
    accel_noise_psd_m2ps3: f64,
}

impl TrackOutput {
    /// Position standard deviation at the output time (largest axis), m.
    #[must_use]
    pub fn position_std_m(&self) -> f64 {
        self.position_std_at(0.0)
    }

    /// Position standard deviation τ seconds after the output time (largest
    /// axis, module docs), m.
    #[must_use]
    pub fn position_std_at(&self, tau_s: f64) -> f64 {
        let q = self.accel_noise_psd_m2ps3;
        let vx = self.x.position_var_at(tau_s, q);
        let vy = self.y.position_var_at(tau_s, q);
        sqrt(if vx > vy { vx } else { vy })
    }

    /// Velocity standard deviation (largest axis), m/s.
    #[must_use]
    pub fn velocity_std_mps(&self) -> f64 {
        sqrt(if self.x.vv > self.y.vv {
            self.x.vv
        } else {
            self.y.vv
        })
    }
}

/// What one [`TargetTracker::update`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TrackerReport {
    /// Detections that updated a track.
    pub updated: usize,
    /// Detections that started a track.
    pub created: usize,
    /// Detections dropped as invalid (NaN, out of range, from the future).
    pub invalid: usize,
    /// Detections dropped as a repeated id within the cycle.
    pub duplicates: usize,
    /// Detections dropped as older than their track.
    pub out_of_sequence: usize,
    /// Detections dropped for lack of track capacity.
    pub capacity_dropped: usize,
    /// Tracks replaced by a more relevant new detection for lack of capacity
    /// ([`TargetTracker::update_by_relevance`]; the new track is counted in
    /// `created` too).
    pub evicted: usize,
    /// Tracks re-initialised (gate exceeded: teleport).
    pub track_resets: usize,
    /// Tracks deleted after their coast timeout.
    pub deleted: usize,
    /// Time went backwards: every track was deleted first.
    pub time_reset: bool,
    /// Sum of the NIS of the updates (4 degrees of freedom each).
    pub nis_sum: f64,
}

/// The tracker's state: up to [`MAX_TRACKS`] tracks and the last cycle time.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TrackerState {
    tracks: Vec<Track, MAX_TRACKS>,
    last_time_s: Option<f64>,
}

impl TrackerState {
    /// No tracks.
    #[must_use]
    pub const fn new() -> Self {
        Self {
            tracks: Vec::new(),
            last_time_s: None,
        }
    }

    /// The tracks.
    #[must_use]
    pub fn tracks(&self) -> &[Track] {
        &self.tracks
    }

    /// Every track as a target at `now_s`, in track order.
    pub fn targets_at<'a>(
        &'a self,
        config: &'a TrackerConfig,
        now_s: f64,
    ) -> impl Iterator<Item = TrackOutput> + 'a {
        self.tracks.iter().map(move |t| t.output_at(config, now_s))
    }
}

/// The tracker (configuration only; the state is [`TrackerState`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TargetTracker {
    config: TrackerConfig,
}

impl TargetTracker {
    /// A tracker with a validated configuration.
    ///
    /// # Errors
    /// [`TrackerConfig::validate`]'s.
    pub fn new(config: TrackerConfig) -> Result<Self, AesError> {
        config.validate()?;
        Ok(Self { config })
    }

    /// The configuration.
    #[must_use]
    pub fn config(&self) -> &TrackerConfig {
        &self.config
    }

    fn plausible(&self, d: &Detection, now_s: f64) -> bool {
        let finite = [
            d.time_s,
            d.x_m,
            d.y_m,
            d.heading_rad,
            d.vx_mps,
            d.vy_mps,
            d.length_m,
            d.width_m,
        ]
        .iter()
        .all(|v| v.is_finite());
        let r = self.config.max_range_m;
        let side_ok = |s: f64| (0.0..=MAX_BOX_SIDE_M).contains(&s);
        finite
            && d.time_s <= now_s
            && now_s - d.time_s <= MAX_DETECTION_AGE_S
            && abs(d.x_m) <= r
            && abs(d.y_m) <= r
            && hypot(d.vx_mps, d.vy_mps) <= MAX_SPEED_MPS
            && side_ok(d.length_m)
            && side_ok(d.width_m)
    }

    /// One cycle at time `now_s` with this cycle's `detections` (module
    /// docs for every reaction). Bounded: |detections|² + |detections| × [`MAX_TRACKS`].
    /// A detection that finds no room for its track is dropped (in list
    /// order); [`TargetTracker::update_by_relevance`] keeps the most
    /// relevant instead.
    pub fn update(
        &self,
        state: &mut TrackerState,
        now_s: f64,
        detections: &[Detection],
    ) -> TrackerReport {
        // Every key equal: no track is ever evicted, the same bits as a
        // tracker without relevance.
        self.update_by_relevance(state, now_s, detections, |_| RelevanceKey::NEVER)
    }

    /// [`TargetTracker::update`] with relevance before capacity
    /// ([`crate::relevance`]): when a detection needs a new track and all
    /// [`MAX_TRACKS`] are taken, `key` ranks the new track (its target at
    /// `now_s`, in the ground frame of the detections) against every
    /// existing track (its [`Track::output_at`] `now_s`); the least relevant
    /// track (ties: the later in track order) is replaced by the new one
    /// when the new one is strictly more relevant (counted in
    /// [`TrackerReport::evicted`]), else the detection is dropped and
    /// counted in [`TrackerReport::capacity_dropped`]. Over the cycle this
    /// is a partial selection of the tracks and the new detections: a
    /// threat listed after [`MAX_TRACKS`] irrelevant detections gets a
    /// track in its first cycle, and a coasting track (a car that left the
    /// field of view) stays while it outranks the new ones. Bounded:
    /// |detections|² + |detections| × [`MAX_TRACKS`] (track outputs and
    /// keys).
    pub fn update_by_relevance(
        &self,
        state: &mut TrackerState,
        now_s: f64,
        detections: &[Detection],
        mut key: impl FnMut(&Target) -> RelevanceKey,
    ) -> TrackerReport {
        let mut report = TrackerReport::default();
        let backwards = match state.last_time_s {
            Some(last) => !(now_s >= last),
            None => !now_s.is_finite(),
        };
        if backwards {
            state.tracks.clear();
            report.time_reset = true;
        }
        state.last_time_s = now_s.is_finite().then_some(now_s);
        for (index, d) in detections.iter().enumerate() {
            if !now_s.is_finite() || !self.plausible(d, now_s) {
                report.invalid = report.invalid.saturating_add(1);
                continue;
            }
            // An earlier valid detection with this id was used this cycle.
            let repeated = detections.get(..index).is_some_and(|before| {
                before
                    .iter()
                    .any(|b| b.id == d.id && self.plausible(b, now_s))
            });
            if repeated {
                report.duplicates = report.duplicates.saturating_add(1);
                continue;
            }
            match state.tracks.iter_mut().find(|t| t.id == d.id) {
                Some(track) => {
                    if d.time_s < track.time_s {
                        report.out_of_sequence = report.out_of_sequence.saturating_add(1);
                    } else if let Some(nis) = track.update(d, &self.config) {
                        track.received_s = now_s;
                        report.updated = report.updated.saturating_add(1);
                        report.nis_sum += nis;
                    } else {
                        *track = Track::new(d, &self.config, now_s);
                        report.track_resets = report.track_resets.saturating_add(1);
                    }
                }
                None => {
                    let new = Track::new(d, &self.config, now_s);
                    if state.tracks.push(new).is_ok() {
                        report.created = report.created.saturating_add(1);
                    } else if self.evict_for(state, &new, now_s, &mut key) {
                        report.created = report.created.saturating_add(1);
                        report.evicted = report.evicted.saturating_add(1);
                    } else {
                        report.capacity_dropped = report.capacity_dropped.saturating_add(1);
                    }
                }
            }
        }
        let timeout = self.config.coast_timeout_s;
        let before = state.tracks.len();
        state.tracks.retain(|t| !(now_s - t.received_s > timeout));
        report.deleted = before.saturating_sub(state.tracks.len());
        report
    }

    /// Replaces the least relevant track (ties: the later) by `new` when
    /// `new` is strictly more relevant; whether it did.
    fn evict_for(
        &self,
        state: &mut TrackerState,
        new: &Track,
        now_s: f64,
        key: &mut impl FnMut(&Target) -> RelevanceKey,
    ) -> bool {
        let new_key = key(&new.output_at(&self.config, now_s).target);
        let mut worst: Option<(usize, RelevanceKey)> = None;
        for (slot, track) in state.tracks.iter().enumerate() {
            let k = key(&track.output_at(&self.config, now_s).target);
            match worst {
                Some((_, w)) if k.total_cmp(&w) == Ordering::Less => {}
                _ => worst = Some((slot, k)),
            }
        }
        match worst {
            Some((slot, w)) if new_key.total_cmp(&w) == Ordering::Less => {
                state.tracks.get_mut(slot).is_some_and(|t| {
                    *t = *new;
                    true
                })
            }
            _ => false,
        }
    }
}

#[cfg(test)]
#[allow(
    clippy::unwrap_used,
    clippy::indexing_slicing,
    clippy::arithmetic_side_effects,
    clippy::cast_precision_loss
)]
mod tests {
    extern crate std;

    use super::*;
    use proptest::prelude::*;
    use rand::{RngExt, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    const DT: f64 = 0.01;

    fn normal(rng: &mut ChaCha8Rng) -> f64 {
        let u1: f64 = 1.0 - rng.random::<f64>();
        let u2: f64 = rng.random::<f64>();
        libm::sqrt(-2.0 * libm::log(u1)) * libm::cos(2.0 * core::f64::consts::PI * u2)
    }

    /// A detection of a target at (x, y) moving with (vx, vy), noisy.
    fn noisy(
        rng: &mut ChaCha8Rng,
        t: f64,
        truth: (f64, f64, f64, f64),
        sp: f64,
        sv: f64,
    ) -> Detection {
        Detection {
            id: 7,
            kind: TargetKind::Vehicle,
            time_s: t,
            x_m: truth.0 + sp * normal(rng),
            y_m: truth.1 + sp * normal(rng),
            heading_rad: 0.3,
            vx_mps: truth.2 + sv * normal(rng),
            vy_mps: truth.3 + sv * normal(rng),
            length_m: 4.5,
            width_m: 1.8,
        }
    }

    fn tracker(sp: f64, sv: f64) -> TargetTracker {
        TargetTracker::new(TrackerConfig::new(sp, sv).unwrap()).unwrap()
    }

    #[test]
    fn a_stopped_car_under_velocity_noise_stays_stopped_with_its_box_heading() {
        for (seed, sv) in [(1_u64, 0.1), (2, 0.2), (3, 0.3), (4, 0.5)] {
            let tr = tracker(0.2, sv);
            let mut state = TrackerState::new();
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            for i in 0..1000 {
                let t = i as f64 * DT;
                let d = noisy(&mut rng, t - 0.15, (30.0, 1.0, 0.0, 0.0), 0.2, sv);
                tr.update(&mut state, t, &[d]);
                let out = state.targets_at(tr.config(), t).next().unwrap();
                assert!(out.stationary, "sv {sv}, cycle {i}");
                assert_eq!(out.target.speed_mps, 0.0);
                assert_eq!(out.target.heading_rad, 0.3, "heading from the box");
                assert!((out.target.x_m - 30.0).abs() < 0.5);
            }
        }
    }

    #[test]
    fn a_walking_pedestrian_is_moving_with_its_velocity_heading() {
        let tr = tracker(0.2, 0.3);
        let mut state = TrackerState::new();
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let mut moving_since = None;
        for i in 0..300 {
            let t = i as f64 * DT;
            let truth = (20.0, -5.0 + 1.4 * t, 0.0, 1.4);
            let mut d = noisy(&mut rng, t, truth, 0.2, 0.3);
            d.kind = TargetKind::Pedestrian;
            tr.update(&mut state, t, &[d]);
            let out = state.targets_at(tr.config(), t).next().unwrap();
            if !out.stationary && moving_since.is_none() {
                moving_since = Some(i);
            }
        }
        assert!(moving_since.unwrap() < 20, "{moving_since:?}");
        let out = state.targets_at(tr.config(), 3.0).next().unwrap();
        assert!((out.target.speed_mps - 1.4).abs() < 0.3);
        assert!((out.target.heading_rad - core::f64::consts::FRAC_PI_2).abs() < 0.3);
    }

    #[test]
    fn nis_is_within_its_chi_square_bounds_on_simulated_detections() {
        // Truth: constant velocity plus white acceleration of the model's
        // density q (sampled per cycle), sensor noise σ_p, σ_v. Average NIS
        // over N updates ~ χ²_{4N}/N: mean 4, 99 % two-sided bounds for
        // N = 2000 at 4 ± 2.576·√(8/N) ≈ [3.84, 4.16].
        for (seed, sp, sv) in [(11_u64, 0.2, 0.1), (12, 0.3, 0.5), (13, 0.1, 0.3)] {
            let tr = tracker(sp, sv);
            let q = tr.config().accel_noise_psd_m2ps3;
            let mut state = TrackerState::new();
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let (mut x, mut y, mut vx, mut vy) = (10.0, 0.0, 5.0, 1.0);
            let mut sum = 0.0;
            let mut n = 0;
            for i in 0..2001 {
                let t = i as f64 * DT;
                if i > 0 {
                    // Exact discretisation of white acceleration over DT.
                    for (p, v) in [(&mut x, &mut vx), (&mut y, &mut vy)] {
                        let a = normal(&mut rng);
                        let b = normal(&mut rng);
                        let sv_dt = (q * DT).sqrt();
                        // cov [dt³/3 dt²/2; dt²/2 dt]·q via Cholesky.
                        let dv = sv_dt * a;
                        let dp = *v * DT + sv_dt * DT * (0.5 * a + b / 12.0_f64.sqrt());
                        *p += dp;
                        *v += dv;
                    }
                }
                let d = noisy(&mut rng, t, (x, y, vx, vy), sp, sv);
                let r = tr.update(&mut state, t, &[d]);
                if i > 0 {
                    assert_eq!(r.updated, 1);
                    sum += r.nis_sum;
                    n += 1;
                }
            }
            let mean = sum / n as f64;
            assert!(
                (3.84..=4.16).contains(&mean),
                "seed {seed}: mean NIS {mean}"
            );
        }
    }

    #[test]
    fn dropouts_coast_with_growing_covariance_then_delete() {
        let tr = tracker(0.2, 0.2);
        let mut state = TrackerState::new();
        let d = |t: f64| Detection {
            id: 1,
            kind: TargetKind::Vehicle,
            time_s: t,
            x_m: 10.0 * t,
            y_m: 0.0,
            heading_rad: 0.0,
            vx_mps: 10.0,
            vy_mps: 0.0,
            length_m: 4.0,
            width_m: 2.0,
        };
        for i in 0..50 {
            tr.update(&mut state, i as f64 * DT, &[d(i as f64 * DT)]);
        }
        let last = 49.0 * DT;
        let mut previous = 0.0;
        for k in 1..50 {
            let t = last + k as f64 * DT;
            let r = tr.update(&mut state, t, &[]);
            assert_eq!(r.deleted, 0, "{k}");
            let out = state.targets_at(tr.config(), t).next().unwrap();
            assert!(out.position_std_m() > previous);
            previous = out.position_std_m();
            assert!((out.target.x_m - 10.0 * t).abs() < 1e-6, "coasts at 10 m/s");
        }
        let r = tr.update(&mut state, last + 0.51, &[]);
        assert_eq!(r.deleted, 1);
        assert!(state.tracks().is_empty());
    }

    /// The coast timeout counts from the cycle a detection last reached
    /// the track, not from its (latency-delayed) measurement time: with a
    /// timeout shorter than the latency, a track fed every cycle lives and
    /// is output (it was deleted in the cycle that made it), and it is
    /// deleted one cycle after its detections stop.
    #[test]
    fn a_timeout_shorter_than_the_latency_keeps_a_fed_track() {
        let mut config = TrackerConfig::new(0.2, 0.2).unwrap();
        config.coast_timeout_s = 0.005;
        let tr = TargetTracker::new(config).unwrap();
        let mut state = TrackerState::new();
        let latency = 0.15;
        let d = |t: f64| Detection {
            id: 3,
            kind: TargetKind::Vehicle,
            time_s: t - latency,
            x_m: 20.0,
            y_m: 0.0,
            heading_rad: 0.0,
            vx_mps: 0.0,
            vy_mps: 0.0,
            length_m: 4.5,
            width_m: 1.8,
        };
        for i in 20..40 {
            let t = i as f64 * DT;
            let r = tr.update(&mut state, t, &[d(t)]);
            assert_eq!(r.deleted, 0, "{i}");
            assert_eq!(state.targets_at(tr.config(), t).count(), 1, "{i}");
        }
        let r = tr.update(&mut state, 40.0 * DT, &[]);
        assert_eq!(r.deleted, 1);
        assert!(state.tracks().is_empty());
        // A measurement older than MAX_DETECTION_AGE_S is a fault: refused.
        let mut old = d(1.0);
        old.time_s = 1.0 - MAX_DETECTION_AGE_S - 1e-9;
        let r = tr.update(&mut state, 1.0, &[old]);
        assert_eq!((r.invalid, r.created), (1, 0));
        old.time_s = 1.0 - MAX_DETECTION_AGE_S;
        let r = tr.update(&mut state, 1.0, &[old]);
        assert_eq!((r.invalid, r.created), (0, 1));
    }

    #[test]
    fn bad_data_is_dropped_and_counted() {
        let tr = tracker(0.2, 0.2);
        let mut state = TrackerState::new();
        let good = Detection {
            id: 3,
            kind: TargetKind::Pedestrian,
            time_s: 1.0,
            x_m: 5.0,
            y_m: 1.0,
            heading_rad: 0.0,
            vx_mps: 0.0,
            vy_mps: 1.0,
            length_m: 0.5,
            width_m: 0.5,
        };
        let mut nan = good;
        nan.id = 4;
        nan.y_m = f64::NAN;
        let mut far = good;
        far.id = 5;
        far.x_m = 1e6;
        let mut fast = good;
        fast.id = 6;
        fast.vx_mps = 200.0;
        let mut future = good;
        future.id = 8;
        future.time_s = 1.5;
        let mut negative = good;
        negative.id = 9;
        negative.width_m = -1.0;
        let r = tr.update(
            &mut state,
            1.0,
            &[nan, good, far, fast, good, future, negative],
        );
        assert_eq!((r.invalid, r.duplicates, r.created), (5, 1, 1));
        // Out of sequence for its track.
        let mut old = good;
        old.time_s = 0.5;
        let r = tr.update(&mut state, 1.01, &[old]);
        assert_eq!(r.out_of_sequence, 1);
        // A teleport re-initialises the track at the detection.
        let mut jump = good;
        jump.time_s = 1.02;
        jump.x_m = 25.0;
        let r = tr.update(&mut state, 1.02, &[jump]);
        assert_eq!(r.track_resets, 1);
        assert_eq!(state.tracks()[0].estimate().0, 25.0);
        // Time going backwards deletes every track, then starts afresh.
        let mut again = good;
        again.time_s = 0.2;
        let r = tr.update(&mut state, 0.2, &[again]);
        assert!(r.time_reset);
        assert_eq!((r.created, state.tracks().len()), (1, 1));
        // NaN cycle time: everything dropped, no track survives, no NaN.
        let r = tr.update(&mut state, f64::NAN, &[good]);
        assert!(r.time_reset);
        assert_eq!(r.invalid, 1);
    }

    #[test]
    fn capacity_is_counted_not_silent() {
        let tr = tracker(0.2, 0.2);
        let mut state = TrackerState::new();
        let many: std::vec::Vec<Detection> = (0..40)
            .map(|i| Detection {
                id: i,
                kind: TargetKind::Static,
                time_s: 0.0,
                x_m: f64::from(i),
                y_m: 0.0,
                heading_rad: 0.0,
                vx_mps: 0.0,
                vy_mps: 0.0,
                length_m: 1.0,
                width_m: 1.0,
            })
            .collect();
        let r = tr.update(&mut state, 0.0, &many);
        assert_eq!(
            (r.created, r.capacity_dropped),
            (MAX_TRACKS, 40 - MAX_TRACKS)
        );
    }

    /// With a relevance key, a detection listed after MAX_TRACKS less
    /// relevant ones gets a track in its first cycle (evicting the least
    /// relevant), keeps it in the next cycles without churn, and a less
    /// relevant newcomer never evicts.
    #[test]
    fn a_relevant_detection_beyond_capacity_evicts_the_least_relevant_track() {
        use crate::relevance::Corridor;
        let tr = tracker(0.2, 0.2);
        let corridor = Corridor {
            left_m: 2.75,
            right_m: -2.75,
            rear_m: -2.5,
            horizon_s: 8.3,
            road_curvature_per_m: 0.0,
            heading_to_road_rad: 0.0,
        };
        let detection = |id: u32, x_m: f64, y_m: f64, time_s: f64| Detection {
            id,
            kind: TargetKind::Pedestrian,
            time_s,
            x_m,
            y_m,
            heading_rad: 0.0,
            vx_mps: 0.0,
            vy_mps: 0.0,
            length_m: 0.4,
            width_m: 0.6,
        };
        let scene = |time_s: f64| {
            let mut d: std::vec::Vec<Detection> = (0..60)
                .map(|i| detection(i, 10.0 + f64::from(i), -4.5, time_s))
                .collect();
            d.push(detection(60, 70.0, 0.0, time_s));
            d
        };
        let mut state = TrackerState::new();
        let r = tr.update_by_relevance(&mut state, 0.0, &scene(0.0), |t| corridor.key(t));
        assert!(state.tracks().iter().any(|t| t.id() == 60));
        // The kept: the in-lane one and the 31 nearest sidewalk ones.
        let mut ids: std::vec::Vec<u32> = state.tracks().iter().map(Track::id).collect();
        ids.sort_unstable();
        let mut expected: std::vec::Vec<u32> = (0..31).collect();
        expected.push(60);
        assert_eq!(ids, expected);
        assert_eq!(r.evicted, 1);
        assert_eq!(r.created, MAX_TRACKS + 1);
        assert_eq!(r.capacity_dropped, 61 - MAX_TRACKS - 1);
        // Next cycles: the same tracks, updated, nothing evicted.
        for k in 1..5 {
            let t = 0.1 * f64::from(k);
            let r = tr.update_by_relevance(&mut state, t, &scene(t), |t| corridor.key(t));
            assert_eq!((r.evicted, r.updated), (0, MAX_TRACKS), "{k}");
            let mut again: std::vec::Vec<u32> = state.tracks().iter().map(Track::id).collect();
            again.sort_unstable();
            assert_eq!(again, expected);
        }
        // Without a key (list order) the in-lane one is dropped.
        let mut plain = TrackerState::new();
        let r = tr.update(&mut plain, 0.0, &scene(0.0));
        assert!(!plain.tracks().iter().any(|t| t.id() == 60));
        assert_eq!((r.evicted, r.capacity_dropped), (0, 61 - MAX_TRACKS));
    }

    #[test]
    fn the_config_names_a_bad_field() {
        assert_eq!(
            TrackerConfig::new(0.0, 0.1).unwrap_err().field(),
            "position_noise_std_m"
        );
        let mut c = TrackerConfig::new(0.1, 0.1).unwrap();
        c.classification_cycles = 0;
        assert_eq!(c.validate().unwrap_err().field(), "classification_cycles");
        c = TrackerConfig::new(0.1, 0.1).unwrap();
        c.gate_nis = f64::NAN;
        assert_eq!(TargetTracker::new(c).unwrap_err().field(), "gate_nis");
    }

    fn any_f64() -> impl Strategy<Value = f64> {
        prop_oneof![
            -1e3..1e3_f64,
            Just(f64::NAN),
            Just(f64::INFINITY),
            Just(-1e300),
            Just(0.0)
        ]
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]
        #[test]
        fn outputs_are_always_finite(
            steps in proptest::collection::vec(
                (any_f64(), proptest::collection::vec(
                    (0_u32..4, any_f64(), any_f64(), any_f64(), any_f64(), any_f64(), any_f64()),
                    0..6)),
                1..30)
        ) {
            let tr = tracker(0.2, 0.3);
            let mut state = TrackerState::new();
            for (now, dets) in steps {
                let dets: std::vec::Vec<Detection> = dets
                    .into_iter()
                    .map(|(id, dt, x, y, vx, vy, h)| Detection {
                        id,
                        kind: TargetKind::Vehicle,
                        time_s: now - dt.abs() * 1e-3,
                        x_m: x,
                        y_m: y,
                        heading_rad: h,
                        vx_mps: vx,
                        vy_mps: vy,
                        length_m: 4.0,
                        width_m: 2.0,
                    })
                    .collect();
                let report = tr.update(&mut state, now, &dets);
                prop_assert!(report.nis_sum.is_finite());
                for out in state.targets_at(tr.config(), now + 0.5) {
                    prop_assert!(out.target.validate().is_ok(), "{:?}", out);
                    prop_assert!(out.position_std_at(2.0).is_finite());
                }
            }
        }
    }
}

//! Scenario files (TOML): road, ego, driver, sensor, plant, targets, static
//! obstacles, control mode and timing. `docs/scenarios.md` documents every
//! field with its unit and default.
//!
//! Parsing is strict: unknown fields are refused (`deny_unknown_fields`),
//! every error names the file and the field path (`a.toml: ego.speed_mps:
//! invalid type: string "20 km/h", expected f64 (line 7, column 13)`), and
//! every value is range-checked once after parsing. Nothing here panics.
//!
//! Positions are given in road (Frenet) coordinates — arc length `s_m` along
//! the road's reference line and lateral offset `d_m` (left positive) — and
//! headings relative to the road tangent, so a scenario reads the same on a
//! straight and on a curved road. The world frame is the road-aligned frame
//! at s = 0: the reference line starts at the origin heading along +X.

use std::path::Path;

use aes_core::{Tuning, Vehicle};
use serde::{Deserialize, Serialize};

use crate::error::SimError;
use crate::plant::PlantParams;
use crate::toml_path;

/// How the AES may actuate (the paper's three experiments, §V).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ControlMode {
    /// Steering only.
    Steering,
    /// Differential braking only (the driver's steering is a disturbance).
    Braking,
    /// Steering and differential braking.
    #[default]
    Combined,
}

impl From<ControlMode> for aes_core::control::ControlMode {
    fn from(mode: ControlMode) -> Self {
        match mode {
            ControlMode::Steering => Self::Steering,
            ControlMode::Braking => Self::Braking,
            ControlMode::Combined => Self::Combined,
        }
    }
}

/// Kind of a moving target.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TargetKind {
    /// A pedestrian (default size 0.4 m along its heading × 0.6 m).
    Pedestrian,
    /// A cyclist (default 1.8 m × 0.6 m).
    Cyclist,
    /// A car (default 4.5 m × 1.8 m).
    Car,
    /// A stationary object (default 1.0 m × 1.0 m); it must not move
    /// (`speed_mps` 0, no speed changes), like the core's `Static`.
    Object,
}

impl From<TargetKind> for aes_core::target::TargetKind {
    fn from(kind: TargetKind) -> Self {
        match kind {
            TargetKind::Pedestrian => Self::Pedestrian,
            TargetKind::Cyclist => Self::Cyclist,
            TargetKind::Car => Self::Vehicle,
            TargetKind::Object => Self::Static,
        }
    }
}

impl TargetKind {
    /// Default (length along heading, width), m.
    #[must_use]
    pub const fn default_size_m(self) -> (f64, f64) {
        match self {
            Self::Pedestrian => (0.4, 0.6),
            Self::Cyclist => (1.8, 0.6),
            Self::Car => (4.5, 1.8),
            Self::Object => (1.0, 1.0),
        }
    }

    /// Lower-case name as written in scenario files.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Pedestrian => "pedestrian",
            Self::Cyclist => "cyclist",
            Self::Car => "car",
            Self::Object => "object",
        }
    }
}

/// When something happens: exactly one of the two fields.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Trigger {
    /// At this simulation time, s.
    pub time_s: Option<f64>,
    /// When the gap along the road from the ego's front bumper to the
    /// target's centre, s_target − s_ego − (CoG to front bumper), first drops
    /// to or below this value, m.
    pub ego_gap_m: Option<f64>,
}

/// The road: a constant-curvature reference line with two edges.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Road {
    /// Lateral offset d of the left road edge from the reference line, m
    /// (left positive). The drivable space ends here.
    pub left_edge_m: f64,
    /// Lateral offset d of the right road edge, m (negative when right of
    /// the reference line). Must be < `left_edge_m`.
    pub right_edge_m: f64,
    /// Lane width, m (information for the controller). Default 3.5.
    #[serde(default = "default_lane_width")]
    pub lane_width_m: f64,
    /// Curvature κ of the reference line, 1/m (left positive). Default 0.
    #[serde(default)]
    pub curvature_per_m: f64,
    /// Peak tyre–road friction coefficient μ (the Magic Formula D = μ·F_z).
    /// Default 1.0.
    #[serde(default = "default_friction")]
    pub friction_coefficient: f64,
}

/// The ego vehicle at t = 0 (file form; `vehicle` is resolved later).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct EgoFile {
    speed_mps: f64,
    #[serde(default)]
    s_m: f64,
    #[serde(default)]
    lateral_offset_m: f64,
    #[serde(default)]
    heading_rad: f64,
    #[serde(default)]
    vehicle: Option<toml::Value>,
}

/// The ego vehicle at t = 0.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Ego {
    /// Initial speed (straight ahead, v_y = r = 0), m/s.
    pub speed_mps: f64,
    /// Initial arc length of the CoG along the road, m. Default 0.
    pub s_m: f64,
    /// Initial lateral offset d of the CoG, m. Default 0.
    pub lateral_offset_m: f64,
    /// Initial heading relative to the road tangent, rad. Default 0.
    pub heading_rad: f64,
    /// The vehicle (preset `"passenger_car"` by default, or a table: either
    /// every field of [`Vehicle`], or `preset = "..."` plus overrides).
    pub vehicle: Vehicle,
}

/// The driver: holds the steering wheel (road-wheel angle = steering-wheel
/// angle / steering ratio) and does not brake.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Driver {
    /// Constant steering-wheel angle, rad (left positive). Default 0.
    #[serde(default)]
    pub steering_wheel_angle_rad: f64,
    /// Optional piecewise-linear profile `[[time_s, steering_wheel_angle_rad],
    /// ...]` (times strictly increasing; held constant outside). Replaces the
    /// constant when given.
    #[serde(default)]
    pub steering_wheel_profile: Vec<[f64; 2]>,
}

impl Driver {
    /// Steering-wheel angle at `t_s`, rad.
    #[must_use]
    pub fn steering_wheel_angle_at(&self, t_s: f64) -> f64 {
        let p = &self.steering_wheel_profile;
        let (Some(first), Some(last)) = (p.first(), p.last()) else {
            return self.steering_wheel_angle_rad;
        };
        if t_s <= first[0] {
            return first[1];
        }
        if t_s >= last[0] {
            return last[1];
        }
        for w in p.windows(2) {
            if let [a, b] = w {
                if t_s <= b[0] {
                    let f = (t_s - a[0]) / (b[0] - a[0]);
                    return a[1] + f * (b[1] - a[1]);
                }
            }
        }
        last[1]
    }
}

/// The forward sensor (camera/radar fusion seen as one ideal sensor).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sensor {
    /// Mounting position x relative to the CoG, m. Default: the front bumper.
    #[serde(default)]
    pub mount_x_m: Option<f64>,
    /// Mounting position y relative to the CoG, m. Default 0.
    #[serde(default)]
    pub mount_y_m: f64,
    /// Range, m. Default 80.
    #[serde(default = "default_range")]
    pub range_m: f64,
    /// Full horizontal field of view, rad (centred on the x axis). Default 1.0.
    #[serde(default = "default_fov")]
    pub field_of_view_rad: f64,
    /// Standard deviation of the Gaussian position noise per axis, m. Default 0.
    #[serde(default)]
    pub position_noise_std_m: f64,
    /// Standard deviation of the Gaussian velocity noise per axis, m/s. Default 0.
    #[serde(default)]
    pub velocity_noise_std_mps: f64,
    /// Latency: a measurement reaches the controller this long after it was
    /// taken, s (rounded to whole controller cycles). Default 0.
    #[serde(default)]
    pub latency_s: f64,
    /// Seed of the noise generator. Default 0.
    #[serde(default)]
    pub seed: u64,
    /// How many of a target's five probe points (four corners and centre)
    /// must be in the field of view and in line of sight. Default 1.
    #[serde(default = "default_min_visible")]
    pub min_visible_points: u32,
}

impl Default for Sensor {
    fn default() -> Self {
        Self {
            mount_x_m: None,
            mount_y_m: 0.0,
            range_m: default_range(),
            field_of_view_rad: default_fov(),
            position_noise_std_m: 0.0,
            velocity_noise_std_mps: 0.0,
            latency_s: 0.0,
            seed: 0,
            min_visible_points: default_min_visible(),
        }
    }
}

/// The AEB-only baseline controller run alongside every scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Aeb {
    /// Target deceleration, m/s². Default 11 (the paper, §V).
    #[serde(default = "default_aeb_decel")]
    pub deceleration_mps2: f64,
    /// Linear (jerk-limited) build-up from 0 to full deceleration, s. Default 0.3.
    #[serde(default = "default_aeb_ramp")]
    pub ramp_time_s: f64,
    /// Extra time added to the braking time needed, s. Default 0.2.
    #[serde(default = "default_aeb_margin")]
    pub ttc_margin_s: f64,
    /// Half-width added on each side of the ego's body for "in its path", m.
    /// Default 0.2.
    #[serde(default = "default_aeb_lateral_margin")]
    pub lateral_margin_m: f64,
}

impl Default for Aeb {
    fn default() -> Self {
        Self {
            deceleration_mps2: default_aeb_decel(),
            ramp_time_s: default_aeb_ramp(),
            ttc_margin_s: default_aeb_margin(),
            lateral_margin_m: default_aeb_lateral_margin(),
        }
    }
}

/// A static box: blocks the drivable space, can be hit, and can occlude.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Obstacle {
    /// Free label used in logs and summaries. Default `"obstacle<i>"`.
    #[serde(default)]
    pub label: String,
    /// Arc length of the centre, m.
    pub s_m: f64,
    /// Lateral offset of the centre, m.
    pub d_m: f64,
    /// Heading of the length axis relative to the road, rad. Default 0.
    #[serde(default)]
    pub heading_rad: f64,
    /// Length, m.
    pub length_m: f64,
    /// Width, m.
    pub width_m: f64,
    /// Whether it hides what is behind it from the sensor. Default true.
    #[serde(default = "yes")]
    pub occludes: bool,
}

/// A change of a target's motion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Change {
    /// When it happens.
    pub at: Trigger,
    /// New speed, m/s (reached at `accel_mps2`, or at once).
    #[serde(default)]
    pub speed_mps: Option<f64>,
    /// New heading relative to the road, rad (at once).
    #[serde(default)]
    pub heading_rad: Option<f64>,
    /// New rate of speed changes, m/s².
    #[serde(default)]
    pub accel_mps2: Option<f64>,
}

/// A moving (or standing) target.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TargetSpec {
    /// Free label used in logs and summaries. Default `"target<i>"`.
    #[serde(default)]
    pub label: String,
    /// Kind.
    pub kind: TargetKind,
    /// Arc length of the centre at t = 0, m.
    pub s_m: f64,
    /// Lateral offset of the centre at t = 0, m.
    pub d_m: f64,
    /// Heading (direction of motion) relative to the road, rad. Default 0.
    #[serde(default)]
    pub heading_rad: f64,
    /// Speed once started, m/s. Default 0.
    #[serde(default)]
    pub speed_mps: f64,
    /// Rate of speed changes, m/s² (absent: changes are instantaneous).
    #[serde(default)]
    pub accel_mps2: Option<f64>,
    /// Length along the heading, m. Default by kind.
    #[serde(default)]
    pub length_m: Option<f64>,
    /// Width, m. Default by kind.
    #[serde(default)]
    pub width_m: Option<f64>,
    /// The target stands still until this trigger (absent: moves from t = 0).
    #[serde(default)]
    pub start: Option<Trigger>,
    /// The sensor does not report the target before this trigger (an object
    /// "appearing"; it is physically there all along).
    #[serde(default)]
    pub hidden_until: Option<Trigger>,
    /// Optional path `[[s_m, d_m], ...]`: once started, the target walks to
    /// each point in turn at its speed, heading towards it, and stops at the
    /// last one.
    #[serde(default)]
    pub waypoints: Vec<[f64; 2]>,
    /// Changes of speed, heading or acceleration.
    #[serde(default)]
    pub changes: Vec<Change>,
}

impl TargetSpec {
    /// (length, width) with the kind's defaults filled in, m.
    #[must_use]
    pub fn size_m(&self) -> (f64, f64) {
        let (l, w) = self.kind.default_size_m();
        (self.length_m.unwrap_or(l), self.width_m.unwrap_or(w))
    }
}

/// The file form of a scenario.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    name: String,
    #[serde(default)]
    description: String,
    duration_s: f64,
    #[serde(default)]
    control_mode: ControlMode,
    #[serde(default = "default_controller_rate")]
    controller_rate_hz: f64,
    #[serde(default = "default_plant_rate")]
    plant_rate_hz: f64,
    #[serde(default = "yes")]
    stop_on_collision: bool,
    road: Road,
    ego: EgoFile,
    #[serde(default)]
    driver: Driver,
    #[serde(default)]
    sensor: Sensor,
    #[serde(default)]
    plant: PlantParams,
    #[serde(default)]
    aeb: Aeb,
    #[serde(default)]
    tuning: Option<toml::Table>,
    #[serde(default)]
    obstacles: Vec<Obstacle>,
    #[serde(default)]
    targets: Vec<TargetSpec>,
}

/// A parsed and validated scenario.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Scenario {
    /// Name (the catalog key for catalog scenarios).
    pub name: String,
    /// One-line description.
    pub description: String,
    /// Simulated duration, s.
    pub duration_s: f64,
    /// How the AES may actuate. Default `combined`.
    pub control_mode: ControlMode,
    /// Controller (AES) cycle rate, Hz. Default 100.
    pub controller_rate_hz: f64,
    /// Plant integration rate, Hz (an integer multiple of the controller
    /// rate). Default 1000.
    pub plant_rate_hz: f64,
    /// End the run at the first contact (no crash dynamics are modelled).
    /// Default true.
    pub stop_on_collision: bool,
    /// The road.
    pub road: Road,
    /// The ego vehicle.
    pub ego: Ego,
    /// The driver.
    pub driver: Driver,
    /// The sensor.
    pub sensor: Sensor,
    /// Plant parameters: the defaults of [`PlantParams`], the actuator
    /// dynamics of the ego vehicle ([`PlantParams::follow_vehicle_actuators`]),
    /// then the file's `[plant]`.
    pub plant: PlantParams,
    /// The AEB baseline.
    pub aeb: Aeb,
    /// The AES calibration ([`Tuning::standard`] plus the file's `[tuning]`).
    pub tuning: Tuning,
    /// Static obstacles.
    pub obstacles: Vec<Obstacle>,
    /// Targets.
    pub targets: Vec<TargetSpec>,
}

fn default_lane_width() -> f64 {
    3.5
}
fn default_friction() -> f64 {
    1.0
}
fn default_range() -> f64 {
    80.0
}
fn default_fov() -> f64 {
    1.0
}
fn default_min_visible() -> u32 {
    1
}
fn default_aeb_decel() -> f64 {
    11.0
}
fn default_aeb_ramp() -> f64 {
    0.3
}
fn default_aeb_margin() -> f64 {
    0.2
}
fn default_aeb_lateral_margin() -> f64 {
    0.2
}
fn default_controller_rate() -> f64 {
    100.0
}
fn default_plant_rate() -> f64 {
    1000.0
}
fn yes() -> bool {
    true
}

/// Names of the vehicle presets accepted by `ego.vehicle`.
pub const VEHICLE_PRESETS: &[&str] = &["passenger_car"];

fn vehicle_preset(name: &str) -> Option<Vehicle> {
    match name {
        "passenger_car" => Some(Vehicle::passenger_car()),
        _ => None,
    }
}

/// Range checker that names the file and the field.
struct Check<'a> {
    file: &'a str,
}

impl Check<'_> {
    fn err(&self, field: &str, message: impl Into<String>) -> SimError {
        SimError::scenario(self.file, field, message)
    }

    fn range(&self, field: &str, value: f64, lo: f64, hi: f64, unit: &str) -> Result<(), SimError> {
        if !value.is_finite() {
            return Err(self.err(field, "must be finite"));
        }
        if value < lo || value > hi {
            return Err(self.err(
                field,
                format!("must be in [{lo}, {hi}] {unit} (got {value})"),
            ));
        }
        Ok(())
    }

    fn trigger(&self, field: &str, t: &Trigger) -> Result<(), SimError> {
        match (t.time_s, t.ego_gap_m) {
            (Some(v), None) => self.range(&format!("{field}.time_s"), v, 0.0, 1.0e4, "s"),
            (None, Some(v)) => self.range(&format!("{field}.ego_gap_m"), v, -1.0e4, 1.0e4, "m"),
            _ => Err(self.err(field, "give exactly one of `time_s` or `ego_gap_m`")),
        }
    }
}

/// Overlays `overrides` on `base` key by key. Unknown keys and values of
/// another TOML type than the base's are refused, naming `prefix.key`; an
/// integer is accepted where the base holds a float.
fn overlay(
    file: &str,
    prefix: &str,
    base: &mut toml::Table,
    overrides: &toml::Table,
    reference: &toml::Table,
) -> Result<(), SimError> {
    for (key, value) in overrides {
        let field = format!("{prefix}.{key}");
        let Some(expected) = reference.get(key) else {
            let known: Vec<&str> = reference.keys().map(String::as_str).collect();
            return Err(SimError::scenario(
                file,
                &field,
                format!(
                    "unknown field `{key}`, expected one of {}",
                    known.join(", ")
                ),
            ));
        };
        let value = match (expected, value) {
            (toml::Value::Float(_), toml::Value::Integer(i)) => {
                #[allow(clippy::cast_precision_loss, clippy::as_conversions)]
                let f = *i as f64;
                toml::Value::Float(f)
            }
            (e, v) if e.same_type(v) => v.clone(),
            (e, v) => {
                return Err(SimError::scenario(
                    file,
                    &field,
                    format!("invalid type: {}, expected {}", v.type_str(), e.type_str()),
                ))
            }
        };
        base.insert(key.clone(), value);
    }
    Ok(())
}

/// Converts a serde error from a `toml::Value` into a field-naming error.
fn value_error(file: &str, prefix: &str, e: &toml::de::Error) -> SimError {
    let message = e.message().trim().to_owned();
    let field = if message.starts_with("missing field") || message.starts_with("unknown field") {
        let start = message.find('`').map(|i| i.saturating_add(1));
        let name = start.and_then(|s| {
            let rest = message.get(s..)?;
            rest.get(..rest.find('`')?)
        });
        name.map_or_else(|| prefix.to_owned(), |n| format!("{prefix}.{n}"))
    } else {
        prefix.to_owned()
    };
    SimError::scenario(file, &field, message)
}

fn resolve_vehicle(file: &str, value: Option<&toml::Value>) -> Result<Vehicle, SimError> {
    let field = "ego.vehicle";
    let reference = toml::Table::try_from(Vehicle::passenger_car())
        .map_err(|e| SimError::scenario(file, field, e.to_string()))?;
    let vehicle = match value {
        None => Vehicle::passenger_car(),
        Some(toml::Value::String(name)) => vehicle_preset(name).ok_or_else(|| {
            SimError::scenario(
                file,
                field,
                format!(
                    "unknown preset `{name}`, expected one of {}",
                    VEHICLE_PRESETS.join(", ")
                ),
            )
        })?,
        Some(toml::Value::Table(table)) => {
            let mut overrides = table.clone();
            let mut base = match overrides.remove("preset") {
                None => toml::Table::new(),
                Some(toml::Value::String(name)) => {
                    let v = vehicle_preset(&name).ok_or_else(|| {
                        SimError::scenario(
                            file,
                            "ego.vehicle.preset",
                            format!(
                                "unknown preset `{name}`, expected one of {}",
                                VEHICLE_PRESETS.join(", ")
                            ),
                        )
                    })?;
                    toml::Table::try_from(v)
                        .map_err(|e| SimError::scenario(file, field, e.to_string()))?
                }
                Some(other) => {
                    return Err(SimError::scenario(
                        file,
                        "ego.vehicle.preset",
                        format!(
                            "invalid type: {}, expected a preset name string",
                            other.type_str()
                        ),
                    ))
                }
            };
            overlay(file, field, &mut base, &overrides, &reference)?;
            toml::Value::Table(base)
                .try_into::<Vehicle>()
                .map_err(|e| value_error(file, field, &e))?
        }
        Some(other) => {
            return Err(SimError::scenario(
                file,
                field,
                format!(
                    "invalid type: {}, expected a preset name (\"passenger_car\") or a table",
                    other.type_str()
                ),
            ))
        }
    };
    vehicle
        .validate()
        .map_err(|e| SimError::from_core(file, field, e))?;
    Ok(vehicle)
}

fn resolve_tuning(file: &str, overrides: Option<&toml::Table>) -> Result<Tuning, SimError> {
    let standard = Tuning::standard();
    let Some(overrides) = overrides else {
        return Ok(standard);
    };
    let reference = toml::Table::try_from(&standard)
        .map_err(|e| SimError::scenario(file, "tuning", e.to_string()))?;
    let mut base = reference.clone();
    overlay(file, "tuning", &mut base, overrides, &reference)?;
    let tuning = toml::Value::Table(base)
        .try_into::<Tuning>()
        .map_err(|e| value_error(file, "tuning", &e))?;
    tuning
        .validate()
        .map_err(|e| SimError::from_core(file, "tuning", e))?;
    Ok(tuning)
}

impl Scenario {
    /// Parses and validates a scenario document; `file` names it in errors.
    ///
    /// # Errors
    /// [`SimError::Scenario`] naming `file` and the field: TOML syntax,
    /// missing field, wrong type, unknown field, or a value out of range.
    pub fn from_toml_str(text: &str, file: &str) -> Result<Self, SimError> {
        let raw: ScenarioFile =
            toml::from_str(text).map_err(|e| toml_path::to_sim_error(file, text, &e))?;
        let vehicle = resolve_vehicle(file, raw.ego.vehicle.as_ref())?;
        let tuning = resolve_tuning(file, raw.tuning.as_ref())?;
        // The plant's actuators follow the vehicle (the AES's self-model)
        // unless the file's [plant] sets them on purpose.
        let mut plant = raw.plant;
        let document: toml::Table =
            toml::from_str(text).map_err(|e| toml_path::to_sim_error(file, text, &e))?;
        let plant_keys = document.get("plant").and_then(toml::Value::as_table);
        plant.follow_vehicle_actuators(&vehicle, |key| {
            plant_keys.is_some_and(|t| t.contains_key(key))
        });
        let mut obstacles = raw.obstacles;
        for (i, o) in obstacles.iter_mut().enumerate() {
            if o.label.is_empty() {
                o.label = format!("obstacle{i}");
            }
        }
        let mut targets = raw.targets;
        for (i, t) in targets.iter_mut().enumerate() {
            if t.label.is_empty() {
                t.label = format!("target{i}");
            }
        }
        let scenario = Self {
            name: raw.name,
            description: raw.description,
            duration_s: raw.duration_s,
            control_mode: raw.control_mode,
            controller_rate_hz: raw.controller_rate_hz,
            plant_rate_hz: raw.plant_rate_hz,
            stop_on_collision: raw.stop_on_collision,
            road: raw.road,
            ego: Ego {
                speed_mps: raw.ego.speed_mps,
                s_m: raw.ego.s_m,
                lateral_offset_m: raw.ego.lateral_offset_m,
                heading_rad: raw.ego.heading_rad,
                vehicle,
            },
            driver: raw.driver,
            sensor: raw.sensor,
            plant,
            aeb: raw.aeb,
            tuning,
            obstacles,
            targets,
        };
        scenario.validate(file)?;
        Ok(scenario)
    }

    /// Reads, parses and validates a scenario file.
    ///
    /// # Errors
    /// [`SimError::Io`] when the file cannot be read, else as
    /// [`Self::from_toml_str`] with the file's name.
    pub fn from_file(path: &Path) -> Result<Self, SimError> {
        let file = path.display().to_string();
        let text = std::fs::read_to_string(path).map_err(|e| SimError::Io {
            file: file.clone(),
            message: e.to_string(),
        })?;
        Self::from_toml_str(&text, &file)
    }

    /// Number of plant steps per controller cycle.
    #[must_use]
    pub fn plant_steps_per_cycle(&self) -> usize {
        let ratio = libm::round(self.plant_rate_hz / self.controller_rate_hz);
        let mut n: usize = 1;
        // Bounded: the ratio is validated to be at most 100.
        while aes_core::math::to_f64(n) < ratio && n < 100 {
            n = n.saturating_add(1);
        }
        n
    }

    /// Checks every value once (ranges, consistency), naming the field.
    ///
    /// # Errors
    /// The first offending field.
    pub fn validate(&self, file: &str) -> Result<(), SimError> {
        let c = Check { file };
        if self.name.trim().is_empty() {
            return Err(c.err("name", "must not be empty"));
        }
        c.range("duration_s", self.duration_s, 0.01, 600.0, "s")?;
        c.range(
            "controller_rate_hz",
            self.controller_rate_hz,
            1.0,
            1000.0,
            "Hz",
        )?;
        c.range("plant_rate_hz", self.plant_rate_hz, 200.0, 20_000.0, "Hz")?;
        let ratio = self.plant_rate_hz / self.controller_rate_hz;
        if (ratio - libm::round(ratio)).abs() > 1e-9 || !(1.0..=100.0).contains(&ratio) {
            return Err(c.err(
                "plant_rate_hz",
                "must be an integer multiple (1 to 100) of controller_rate_hz",
            ));
        }
        // Road.
        let r = &self.road;
        c.range("road.left_edge_m", r.left_edge_m, -100.0, 100.0, "m")?;
        c.range("road.right_edge_m", r.right_edge_m, -100.0, 100.0, "m")?;
        if r.right_edge_m >= r.left_edge_m {
            return Err(c.err("road.right_edge_m", "must be < road.left_edge_m"));
        }
        c.range("road.lane_width_m", r.lane_width_m, 1.0, 10.0, "m")?;
        c.range("road.curvature_per_m", r.curvature_per_m, -0.1, 0.1, "1/m")?;
        // The core's range: a μ the AES refuses would keep it off every cycle.
        c.range(
            "road.friction_coefficient",
            r.friction_coefficient,
            aes_core::aes::MIN_FRICTION_COEFFICIENT,
            aes_core::aes::MAX_FRICTION_COEFFICIENT,
            "(the range the AES accepts)",
        )?;
        // Ego.
        let e = &self.ego;
        c.range("ego.speed_mps", e.speed_mps, 0.0, 70.0, "m/s")?;
        c.range("ego.s_m", e.s_m, -1.0e4, 1.0e4, "m")?;
        c.range("ego.heading_rad", e.heading_rad, -1.5, 1.5, "rad")?;
        c.range(
            "ego.lateral_offset_m",
            e.lateral_offset_m,
            r.right_edge_m,
            r.left_edge_m,
            "m (between the road edges)",
        )?;
        let reach = aes_core::math::abs(r.curvature_per_m)
            * (aes_core::math::abs(e.s_m) + e.speed_mps * self.duration_s + 100.0);
        if reach > 0.9 * core::f64::consts::PI {
            return Err(c.err(
                "road.curvature_per_m",
                "the run would cover more than 0.9 half-turns of the road (road coordinates need |κ·s| < π)",
            ));
        }
        // Driver.
        c.range(
            "driver.steering_wheel_angle_rad",
            self.driver.steering_wheel_angle_rad,
            -20.0,
            20.0,
            "rad",
        )?;
        // The core takes the driver's road-wheel angle within ±1.5 rad.
        let ratio = e.vehicle.steering_ratio;
        let wheel_limit = 1.5 * ratio;
        c.range(
            "driver.steering_wheel_angle_rad",
            self.driver.steering_wheel_angle_rad,
            -wheel_limit,
            wheel_limit,
            "rad (±1.5 rad at the road wheel, the range the AES accepts)",
        )?;
        let mut previous = f64::NEG_INFINITY;
        for (i, [t, a]) in self.driver.steering_wheel_profile.iter().enumerate() {
            let f = format!("driver.steering_wheel_profile[{i}]");
            c.range(&f, *t, 0.0, 1.0e4, "s (time)")?;
            c.range(&f, *a, -20.0, 20.0, "rad (angle)")?;
            c.range(
                &f,
                *a,
                -wheel_limit,
                wheel_limit,
                "rad (angle; ±1.5 rad at the road wheel, the range the AES accepts)",
            )?;
            if *t <= previous {
                return Err(c.err(&f, "times must be strictly increasing"));
            }
            previous = *t;
        }
        // Sensor.
        let s = &self.sensor;
        if let Some(x) = s.mount_x_m {
            c.range("sensor.mount_x_m", x, -20.0, 20.0, "m")?;
        }
        c.range("sensor.mount_y_m", s.mount_y_m, -5.0, 5.0, "m")?;
        c.range("sensor.range_m", s.range_m, 1.0, 1000.0, "m")?;
        c.range(
            "sensor.field_of_view_rad",
            s.field_of_view_rad,
            0.01,
            2.0 * core::f64::consts::PI,
            "rad",
        )?;
        c.range(
            "sensor.position_noise_std_m",
            s.position_noise_std_m,
            0.0,
            10.0,
            "m",
        )?;
        c.range(
            "sensor.velocity_noise_std_mps",
            s.velocity_noise_std_mps,
            0.0,
            10.0,
            "m/s",
        )?;
        c.range("sensor.latency_s", s.latency_s, 0.0, 2.0, "s")?;
        if !(1..=5).contains(&s.min_visible_points) {
            return Err(c.err("sensor.min_visible_points", "must be in [1, 5]"));
        }
        // Plant.
        self.plant.validate().map_err(|err| match err {
            SimError::Config { field, message } => c.err(&field, message),
            other => other,
        })?;
        // AEB.
        c.range(
            "aeb.deceleration_mps2",
            self.aeb.deceleration_mps2,
            0.5,
            15.0,
            "m/s^2",
        )?;
        c.range("aeb.ramp_time_s", self.aeb.ramp_time_s, 0.0, 2.0, "s")?;
        c.range("aeb.ttc_margin_s", self.aeb.ttc_margin_s, 0.0, 5.0, "s")?;
        c.range(
            "aeb.lateral_margin_m",
            self.aeb.lateral_margin_m,
            0.0,
            5.0,
            "m",
        )?;
        // Obstacles.
        for (i, o) in self.obstacles.iter().enumerate() {
            let p = format!("obstacles[{i}]");
            c.range(&format!("{p}.s_m"), o.s_m, -1.0e4, 1.0e4, "m")?;
            c.range(&format!("{p}.d_m"), o.d_m, -1.0e3, 1.0e3, "m")?;
            c.range(
                &format!("{p}.heading_rad"),
                o.heading_rad,
                -10.0,
                10.0,
                "rad",
            )?;
            c.range(&format!("{p}.length_m"), o.length_m, 0.01, 100.0, "m")?;
            c.range(&format!("{p}.width_m"), o.width_m, 0.01, 100.0, "m")?;
        }
        // Targets.
        for (i, t) in self.targets.iter().enumerate() {
            let p = format!("targets[{i}]");
            c.range(&format!("{p}.s_m"), t.s_m, -1.0e4, 1.0e4, "m")?;
            c.range(&format!("{p}.d_m"), t.d_m, -1.0e3, 1.0e3, "m")?;
            c.range(
                &format!("{p}.heading_rad"),
                t.heading_rad,
                -10.0,
                10.0,
                "rad",
            )?;
            c.range(&format!("{p}.speed_mps"), t.speed_mps, 0.0, 70.0, "m/s")?;
            if let Some(a) = t.accel_mps2 {
                c.range(&format!("{p}.accel_mps2"), a, 0.01, 50.0, "m/s^2")?;
            }
            if let Some(l) = t.length_m {
                c.range(&format!("{p}.length_m"), l, 0.05, 30.0, "m")?;
            }
            if let Some(w) = t.width_m {
                c.range(&format!("{p}.width_m"), w, 0.05, 10.0, "m")?;
            }
            if let Some(tr) = &t.start {
                c.trigger(&format!("{p}.start"), tr)?;
            }
            if t.kind == TargetKind::Object {
                let moves = t.speed_mps != 0.0
                    || !t.waypoints.is_empty()
                    || t.changes
                        .iter()
                        .any(|ch| ch.speed_mps.is_some_and(|v| v != 0.0));
                if moves {
                    return Err(c.err(
                        &format!("{p}.kind"),
                        "an `object` is stationary (speed_mps 0, no waypoints, no speed change); use pedestrian, cyclist or car for a moving target",
                    ));
                }
            }
            if let Some(tr) = &t.hidden_until {
                c.trigger(&format!("{p}.hidden_until"), tr)?;
            }
            for (k, [ws, wd]) in t.waypoints.iter().enumerate() {
                c.range(&format!("{p}.waypoints[{k}]"), *ws, -1.0e4, 1.0e4, "m (s)")?;
                c.range(&format!("{p}.waypoints[{k}]"), *wd, -1.0e3, 1.0e3, "m (d)")?;
            }
            for (k, ch) in t.changes.iter().enumerate() {
                let q = format!("{p}.changes[{k}]");
                c.trigger(&format!("{q}.at"), &ch.at)?;
                if let Some(v) = ch.speed_mps {
                    c.range(&format!("{q}.speed_mps"), v, 0.0, 70.0, "m/s")?;
                }
                if let Some(h) = ch.heading_rad {
                    c.range(&format!("{q}.heading_rad"), h, -10.0, 10.0, "rad")?;
                }
                if let Some(a) = ch.accel_mps2 {
                    c.range(&format!("{q}.accel_mps2"), a, 0.01, 50.0, "m/s^2")?;
                }
                if ch.speed_mps.is_none() && ch.heading_rad.is_none() && ch.accel_mps2.is_none() {
                    return Err(c.err(
                        &q,
                        "must change at least one of speed_mps, heading_rad, accel_mps2",
                    ));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const MINIMAL: &str = "name = \"m\"\nduration_s = 1.0\n[road]\nleft_edge_m = 5.0\nright_edge_m = -2.0\n[ego]\nspeed_mps = 20\n";

    #[test]
    fn minimal_document_gets_the_documented_defaults() {
        let s = Scenario::from_toml_str(MINIMAL, "m.toml").unwrap();
        assert_eq!(s.control_mode, ControlMode::Combined);
        assert!(
            (s.controller_rate_hz - 100.0).abs() < 1e-12
                && (s.plant_rate_hz - 1000.0).abs() < 1e-12
        );
        assert_eq!(s.plant_steps_per_cycle(), 10);
        assert_eq!(s.ego.vehicle, Vehicle::passenger_car());
        assert_eq!(s.tuning, Tuning::standard());
        assert!((s.ego.speed_mps - 20.0).abs() < 1e-12);
        assert!((s.road.friction_coefficient - 1.0).abs() < 1e-12);
    }

    #[test]
    fn vehicle_and_tuning_overrides_merge_onto_the_defaults() {
        let doc = format!(
            "{MINIMAL}vehicle = {{ preset = \"passenger_car\", mass_kg = 2000 }}\n[tuning]\ntte_factor = 0.7\n"
        );
        let s = Scenario::from_toml_str(&doc, "m.toml").unwrap();
        assert!((s.ego.vehicle.mass_kg - 2000.0).abs() < 1e-12);
        assert!((s.tuning.tte_factor - 0.7).abs() < 1e-12);
        let bad = format!("{MINIMAL}[tuning]\ntte_factr = 0.7\n");
        let e = Scenario::from_toml_str(&bad, "m.toml").unwrap_err();
        assert_eq!(e.field(), "tuning.tte_factr");
        let bad = format!("{MINIMAL}[tuning]\npaths_per_side = 0\n");
        let e = Scenario::from_toml_str(&bad, "m.toml").unwrap_err();
        assert_eq!(e.field(), "tuning.paths_per_side");
        let bad = format!("{MINIMAL}vehicle = {{ mass_kg = 2000 }}\n");
        let e = Scenario::from_toml_str(&bad, "m.toml").unwrap_err();
        assert!(e.field().starts_with("ego.vehicle."), "{e}");
    }

    #[test]
    fn driver_profile_interpolates() {
        let d = Driver {
            steering_wheel_angle_rad: 0.0,
            steering_wheel_profile: vec![[1.0, 0.0], [2.0, 1.0]],
        };
        assert!((d.steering_wheel_angle_at(0.0)).abs() < 1e-12);
        assert!((d.steering_wheel_angle_at(1.5) - 0.5).abs() < 1e-12);
        assert!((d.steering_wheel_angle_at(9.0) - 1.0).abs() < 1e-12);
    }
}

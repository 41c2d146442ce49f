//! Resolution of the ego vehicle (preset, full table or preset plus
//! overrides) and of the `[tuning]` overrides, each checked once by the
//! core's `validate`; errors name the file and the field.

use aes_core::{Tuning, Vehicle};

use crate::error::SimError;

/// Names of the vehicle presets accepted by `ego.vehicle`.
pub const VEHICLE_PRESETS: &[&str] = &["passenger_car"];

fn vehicle_preset(name: &str) -> Option<Vehicle> {
    match name {
        "passenger_car" => Some(Vehicle::passenger_car()),
        _ => None,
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

pub(super) fn resolve_vehicle(
    file: &str,
    value: Option<&toml::Value>,
) -> Result<Vehicle, SimError> {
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

pub(super) fn resolve_tuning(
    file: &str,
    overrides: Option<&toml::Table>,
) -> Result<Tuning, SimError> {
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

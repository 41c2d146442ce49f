//! The error type of the simulator.
//!
//! Every fallible entry point returns `Result<_, SimError>`. Scenario errors
//! always name the file and the field as it is spelled in the TOML document
//! (`ego.speed_mps`, `targets[1].start.ego_gap_m`), so that a user can find the
//! offending line; configuration errors coming from `aes-core` keep the core's
//! field name and get the scenario path in front of it.

use std::fmt;

use aes_core::AesError;

/// Why the simulator refused an input.
#[derive(Clone, Debug, PartialEq)]
#[non_exhaustive]
pub enum SimError {
    /// A scenario document is malformed, has a wrong type, misses a field,
    /// has an unknown field, or holds a value out of its physical range.
    Scenario {
        /// File name (or `<string>` for an in-memory document).
        file: String,
        /// Dotted path of the field, e.g. `ego.speed_mps`; empty for the
        /// document itself (e.g. a TOML syntax error before any key).
        field: String,
        /// What is wrong, with the expected type, unit or range.
        message: String,
    },
    /// A name passed to [`crate::catalog::scenario`] is not in the catalog.
    UnknownScenario {
        /// The name that was asked for.
        name: String,
    },
    /// A plant, perception or controller configuration was refused.
    Config {
        /// Field name, e.g. `plant.wheel_inertia_kgm2`.
        field: String,
        /// The rule it broke.
        message: String,
    },
    /// A file could not be read.
    Io {
        /// File name.
        file: String,
        /// The operating-system error text.
        message: String,
    },
}

impl SimError {
    /// A scenario error for `file` and `field`.
    #[must_use]
    pub fn scenario(file: &str, field: &str, message: impl Into<String>) -> Self {
        Self::Scenario {
            file: file.to_owned(),
            field: field.to_owned(),
            message: message.into(),
        }
    }

    /// A scenario error from a core validation error: the core's field name
    /// is appended to `prefix` (e.g. `ego.vehicle` + `mass_kg`).
    #[must_use]
    pub fn from_core(file: &str, prefix: &str, error: AesError) -> Self {
        let field = if prefix.is_empty() {
            error.field().to_owned()
        } else {
            format!("{prefix}.{}", error.field())
        };
        // The core's Display is "<field>: <rule>"; keep only the rule.
        let text = error.to_string();
        let message = text
            .strip_prefix(error.field())
            .and_then(|rest| rest.strip_prefix(": "))
            .map_or_else(|| text.clone(), str::to_owned);
        Self::Scenario {
            file: file.to_owned(),
            field,
            message,
        }
    }

    /// A configuration error (no file involved).
    #[must_use]
    pub fn config(field: &str, message: impl Into<String>) -> Self {
        Self::Config {
            field: field.to_owned(),
            message: message.into(),
        }
    }

    /// The offending field (empty when the error is not about one field).
    #[must_use]
    pub fn field(&self) -> &str {
        match self {
            Self::Scenario { field, .. } | Self::Config { field, .. } => field,
            Self::UnknownScenario { .. } | Self::Io { .. } => "",
        }
    }

    /// The offending file, when there is one.
    #[must_use]
    pub fn file(&self) -> Option<&str> {
        match self {
            Self::Scenario { file, .. } | Self::Io { file, .. } => Some(file),
            Self::UnknownScenario { .. } | Self::Config { .. } => None,
        }
    }
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Scenario {
                file,
                field,
                message,
            } => {
                if field.is_empty() {
                    write!(f, "{file}: {message}")
                } else {
                    write!(f, "{file}: {field}: {message}")
                }
            }
            Self::UnknownScenario { name } => write!(
                f,
                "unknown scenario `{name}` (see aes_sim::catalog::catalog() for the names)"
            ),
            Self::Config { field, message } => write!(f, "{field}: {message}"),
            Self::Io { file, message } => write!(f, "{file}: {message}"),
        }
    }
}

impl std::error::Error for SimError {}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn core_errors_keep_the_rule_and_get_the_path() {
        let e = SimError::from_core(
            "a.toml",
            "ego.vehicle",
            AesError::OutOfRange {
                field: "mass_kg",
                expected: "must be in [1, 1e5] kg",
            },
        );
        assert_eq!(e.field(), "ego.vehicle.mass_kg");
        assert_eq!(
            e.to_string(),
            "a.toml: ego.vehicle.mass_kg: must be in [1, 1e5] kg"
        );
    }
}

/// A number as an error message shows it: Rust's shortest round-trip form
/// (`3.01`, `-0.5`, `600`) for magnitudes in [1e-4, 1e6) and zero, the
/// exponent form otherwise (`1e308`, `2.5e-7`, not a 309-digit integer);
/// `NaN`, `inf`, `-inf` as such.
#[must_use]
pub fn display_number(x: f64) -> String {
    let magnitude = x.abs();
    if !x.is_finite() {
        if x.is_nan() {
            "NaN".to_owned()
        } else if x > 0.0 {
            "inf".to_owned()
        } else {
            "-inf".to_owned()
        }
    } else if x == 0.0 || (1e-4..1e6).contains(&magnitude) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

#[cfg(test)]
mod display_number_tests {
    use super::display_number;

    #[test]
    fn numbers_are_short_in_both_ranges() {
        assert_eq!(display_number(600.0), "600");
        assert_eq!(display_number(3.01), "3.01");
        assert_eq!(display_number(-0.5), "-0.5");
        assert_eq!(display_number(1e308), "1e308");
        assert_eq!(display_number(-2.5e-7), "-2.5e-7");
        assert_eq!(display_number(1e6), "1e6");
        assert_eq!(display_number(f64::NAN), "NaN");
        assert_eq!(display_number(f64::NEG_INFINITY), "-inf");
        assert!(display_number(f64::MAX).len() < 30);
    }
}

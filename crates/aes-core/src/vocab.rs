//! One vocabulary: the word of every variant of the core's public enums.
//!
//! Each enum listed here has exactly one spelling per variant, used by
//! `as_str`, [`FromStr`], [`Display`](fmt::Display) and serde, and therefore
//! by the simulator's TOML, its telemetry, the Python binding and the CLI:
//!
//! | enum | words |
//! |------|-------|
//! | [`AesState`] | `off`, `standby`, `monitoring`, `warning`, `in_regulation`, `aborted` |
//! | [`TransitionReason`] | the variant in snake case (`regulation_triggered`, …) |
//! | [`ControlMode`] | `steering`, `braking`, `combined` |
//! | [`TargetKind`] | `pedestrian`, `cyclist`, `vehicle`, `static` |
//! | [`RejectReason`] | `ok`, `drivable`, `collision` |
//! | [`TriggerDecision`] | `none`, `warning`, `regulation`, `too_late` |
//! | [`TimeIssue`] | `none`, `stale`, `jump` |
//! | [`Side`] | `left`, `right` |
//!
//! The table of one enum is written once (the `vocabulary!` invocations
//! below): `as_str` is an exhaustive `match` (a new variant without a word
//! does not compile) and parsing matches the same literals, so the two
//! directions cannot drift. Parsing is exact (case-sensitive, no
//! whitespace trimming); an unknown word is an [`UnknownName`] that names
//! the enum, the word and the accepted words. No allocation: the word is
//! kept in a fixed-capacity buffer (truncated beyond
//! [`UnknownName::WORD_CAPACITY`] bytes).

use core::fmt;
use core::str::FromStr;

use serde::de::{self, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::aes::TimeIssue;
use crate::control::ControlMode;
use crate::path::Side;
use crate::ranking::RejectReason;
use crate::state_machine::{AesState, TransitionReason};
use crate::target::TargetKind;
use crate::trigger::TriggerDecision;

/// A word that is not one of an enum's names.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownName {
    what: &'static str,
    word: heapless::String<{ UnknownName::WORD_CAPACITY }>,
    truncated: bool,
    expected: &'static [&'static str],
}

impl UnknownName {
    /// Bytes of the refused word kept for the message.
    pub const WORD_CAPACITY: usize = 48;

    fn new(what: &'static str, word: &str, expected: &'static [&'static str]) -> Self {
        let mut kept = heapless::String::new();
        let mut truncated = false;
        for c in word.chars() {
            if kept.push(c).is_err() {
                truncated = true;
                break;
            }
        }
        Self {
            what,
            word: kept,
            truncated,
            expected,
        }
    }

    /// What was parsed, e.g. `"target kind"`.
    #[must_use]
    pub const fn what(&self) -> &'static str {
        self.what
    }

    /// The refused word (its first [`Self::WORD_CAPACITY`] bytes).
    #[must_use]
    pub fn word(&self) -> &str {
        self.word.as_str()
    }

    /// The accepted words.
    #[must_use]
    pub const fn expected(&self) -> &'static [&'static str] {
        self.expected
    }
}

impl fmt::Display for UnknownName {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let ellipsis = if self.truncated { "…" } else { "" };
        write!(
            f,
            "unknown {} '{}{ellipsis}': expected one of ",
            self.what, self.word
        )?;
        for (i, name) in self.expected.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            write!(f, "'{name}'")?;
        }
        Ok(())
    }
}

impl core::error::Error for UnknownName {}

/// Serde visitor accepting exactly the words of `T`.
struct WordVisitor<T>(core::marker::PhantomData<T>);

/// `as_str`, `NAMES`, `VARIANTS`, `FromStr`, `Display` and serde for one
/// enum from its one table of words.
macro_rules! vocabulary {
    ($ty:ident, $what:literal { $($variant:ident => $word:literal),+ $(,)? }) => {
        impl $ty {
            /// Every word, in declaration order.
            pub const NAMES: &'static [&'static str] = &[$($word),+];

            /// Every variant, in declaration order (`NAMES[i]` is the word
            /// of `VARIANTS[i]`).
            pub const VARIANTS: &'static [Self] = &[$(Self::$variant),+];

            /// Position of the variant in [`Self::VARIANTS`] and
            /// [`Self::NAMES`] (declaration order): the numeric code where a
            /// channel must be a number (the simulator's `aes.state`).
            #[must_use]
            pub const fn index(self) -> usize {
                self as usize
            }

            /// The variant's word (the module table).
            #[must_use]
            pub const fn as_str(self) -> &'static str {
                match self {
                    $(Self::$variant => $word),+
                }
            }
        }

        impl FromStr for $ty {
            type Err = UnknownName;

            /// The variant whose word is exactly `s`.
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                match s {
                    $($word => Ok(Self::$variant),)+
                    _ => Err(UnknownName::new($what, s, Self::NAMES)),
                }
            }
        }

        impl fmt::Display for $ty {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str(self.as_str())
            }
        }

        impl Serialize for $ty {
            fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
                serializer.serialize_str(self.as_str())
            }
        }

        impl<'de> Visitor<'de> for WordVisitor<$ty> {
            type Value = $ty;

            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "a {} word", $what)
            }

            fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
                v.parse::<$ty>()
                    .map_err(|_| E::unknown_variant(v, <$ty>::NAMES))
            }
        }

        impl<'de> Deserialize<'de> for $ty {
            fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
                deserializer.deserialize_str(WordVisitor::<$ty>(core::marker::PhantomData))
            }
        }
    };
}

vocabulary!(AesState, "AES state" {
    Off => "off",
    Standby => "standby",
    Monitoring => "monitoring",
    Warning => "warning",
    InRegulation => "in_regulation",
    Aborted => "aborted",
});

vocabulary!(TransitionReason, "transition reason" {
    SwitchedOff => "switched_off",
    FatalFault => "fatal_fault",
    Initialised => "initialised",
    NoTargets => "no_targets",
    TargetsAvailable => "targets_available",
    TargetsOutOfRange => "targets_out_of_range",
    PerceptionFailure => "perception_failure",
    NoThreat => "no_threat",
    SystemError => "system_error",
    WarningTriggered => "warning_triggered",
    TtcRecovered => "ttc_recovered",
    RegulationTriggered => "regulation_triggered",
    LateRegulationTriggered => "late_regulation_triggered",
    TooLate => "too_late",
    NoFeasiblePath => "no_feasible_path",
    Regulating => "regulating",
    Replanned => "replanned",
    PerceptionLostContinuing => "perception_lost_continuing",
    ManoeuvreComplete => "manoeuvre_complete",
    Stabilising => "stabilising",
    NoFeasibleReplan => "no_feasible_replan",
    Malfunction => "malfunction",
    DriverOverride => "driver_override",
    AbortHold => "abort_hold",
    Reinitialised => "reinitialised",
});

vocabulary!(ControlMode, "control mode" {
    Steering => "steering",
    Braking => "braking",
    Combined => "combined",
});

vocabulary!(TargetKind, "target kind" {
    Pedestrian => "pedestrian",
    Cyclist => "cyclist",
    Vehicle => "vehicle",
    Static => "static",
});

vocabulary!(RejectReason, "reject reason" {
    Ok => "ok",
    Drivable => "drivable",
    Collision => "collision",
});

vocabulary!(TriggerDecision, "trigger decision" {
    None => "none",
    Warning => "warning",
    Regulation => "regulation",
    TooLate => "too_late",
});

vocabulary!(TimeIssue, "time issue" {
    None => "none",
    Stale => "stale",
    Jump => "jump",
});

vocabulary!(Side, "side" {
    Left => "left",
    Right => "right",
});

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::indexing_slicing, clippy::panic)]

    extern crate std;
    use std::format;
    use std::string::{String, ToString};
    use std::vec::Vec;

    use super::*;

    /// Word → variant → word and variant → word → variant for every
    /// variant; the words are distinct, lower snake case and as many as
    /// the variants.
    fn round_trips<T>(
        names: &[&str],
        variants: &[T],
        as_str: fn(T) -> &'static str,
        index: fn(T) -> usize,
    ) where
        T: Copy + PartialEq + fmt::Debug + FromStr<Err = UnknownName> + Serialize,
        T: for<'de> Deserialize<'de>,
    {
        assert_eq!(names.len(), variants.len());
        for (i, (name, &variant)) in names.iter().zip(variants).enumerate() {
            assert_eq!(as_str(variant), *name);
            assert_eq!(name.parse::<T>().unwrap(), variant);
            assert_eq!(variant_via_serde::<T>(name), variant);
            assert_eq!(index(variant), i);
            assert!(
                name.chars().all(|c| c.is_ascii_lowercase() || c == '_'),
                "{name}"
            );
        }
        let mut sorted: Vec<&str> = names.to_vec();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), names.len(), "duplicate word in {names:?}");
    }

    /// A tiny serde round trip without a format crate: serialise to a
    /// string by capturing `serialize_str`, deserialise from a `&str`.
    fn variant_via_serde<T: for<'de> Deserialize<'de> + Serialize>(word: &str) -> T {
        use serde::de::value::{Error, StrDeserializer};
        use serde::de::IntoDeserializer;
        let de: StrDeserializer<'_, Error> = word.into_deserializer();
        let value = T::deserialize(de).unwrap();
        assert_eq!(serialized(&value), word);
        value
    }

    /// The serde serialisation of `value`, through serde's own
    /// `Serializer for &mut fmt::Formatter` (no format crate needed).
    fn serialized<T: Serialize>(value: &T) -> String {
        struct Shown<'a, T>(&'a T);
        impl<T: Serialize> fmt::Display for Shown<'_, T> {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                self.0.serialize(f)
            }
        }
        format!("{}", Shown(value))
    }

    #[test]
    fn every_enum_round_trips_through_its_words() {
        round_trips(
            AesState::NAMES,
            AesState::VARIANTS,
            AesState::as_str,
            AesState::index,
        );
        round_trips(
            TransitionReason::NAMES,
            TransitionReason::VARIANTS,
            TransitionReason::as_str,
            TransitionReason::index,
        );
        round_trips(
            ControlMode::NAMES,
            ControlMode::VARIANTS,
            ControlMode::as_str,
            ControlMode::index,
        );
        round_trips(
            TargetKind::NAMES,
            TargetKind::VARIANTS,
            TargetKind::as_str,
            TargetKind::index,
        );
        round_trips(
            RejectReason::NAMES,
            RejectReason::VARIANTS,
            RejectReason::as_str,
            RejectReason::index,
        );
        round_trips(
            TriggerDecision::NAMES,
            TriggerDecision::VARIANTS,
            TriggerDecision::as_str,
            TriggerDecision::index,
        );
        round_trips(
            TimeIssue::NAMES,
            TimeIssue::VARIANTS,
            TimeIssue::as_str,
            TimeIssue::index,
        );
        round_trips(Side::NAMES, Side::VARIANTS, Side::as_str, Side::index);
        assert_eq!(AesState::VARIANTS, AesState::ALL.as_slice());
        assert_eq!(Side::VARIANTS, Side::BOTH.as_slice());
    }

    #[test]
    fn the_words_are_the_snake_case_variant_names() {
        // Debug prints the variant identifier; its snake case is the word
        // (one rule for every enum, so no word is a local invention).
        fn snake(ident: &str) -> String {
            let mut out = String::new();
            for (i, c) in ident.chars().enumerate() {
                if c.is_ascii_uppercase() {
                    if i > 0 {
                        out.push('_');
                    }
                    out.push(c.to_ascii_lowercase());
                } else {
                    out.push(c);
                }
            }
            out
        }
        for s in AesState::VARIANTS {
            assert_eq!(snake(&format!("{s:?}")), s.as_str());
        }
        for r in TransitionReason::VARIANTS {
            assert_eq!(snake(&format!("{r:?}")), r.as_str());
        }
        for d in TriggerDecision::VARIANTS {
            assert_eq!(snake(&format!("{d:?}")), d.to_string());
        }
    }

    #[test]
    fn an_unknown_word_is_refused_naming_the_enum_the_word_and_the_choices() {
        let e = "car".parse::<TargetKind>().unwrap_err();
        assert_eq!(e.what(), "target kind");
        assert_eq!(e.word(), "car");
        assert_eq!(
            e.to_string(),
            "unknown target kind 'car': expected one of 'pedestrian', 'cyclist', 'vehicle', 'static'"
        );
        // Exact: no case folding, no trimming.
        assert!("Steering".parse::<ControlMode>().is_err());
        assert!(" off".parse::<AesState>().is_err());
        assert!("".parse::<Side>().is_err());
        // A long word is kept truncated, at a character boundary.
        let long: String = "é".repeat(100);
        let e = long.parse::<AesState>().unwrap_err();
        assert!(e.word().len() <= UnknownName::WORD_CAPACITY);
        assert!(e.word().chars().all(|c| c == 'é'));
        assert!(e.to_string().contains("…"));
        // Serde refuses it too (its message, naming the word and the
        // choices, is checked where a format crate exists: aes-sim's TOML).
        use serde::de::value::{Error, StrDeserializer};
        use serde::de::IntoDeserializer;
        let de: StrDeserializer<'_, Error> = "object".into_deserializer();
        assert!(TargetKind::deserialize(de).is_err());
    }
}

//! Control modes and target kinds in scenario files: the core's enums and
//! their words (`aes_core::vocab`), plus the deprecated target-kind
//! aliases of earlier scenario files.

use serde::Deserialize;

/// How the AES may actuate (the paper's three experiments, §V): the core's
/// enum, written as its words (`steering`, `braking`, `combined`).
pub use aes_core::control::ControlMode;
/// Kind of a target: the core's enum, written as its words (`pedestrian`,
/// `cyclist`, `vehicle`, `static`; the deprecated `car` and `object` are
/// read as `vehicle` and `static`, see [`TARGET_KIND_ALIASES`]).
pub use aes_core::target::TargetKind;

/// Deprecated target-kind words still accepted in scenario files, and the
/// word each stands for (the simulator's own words before the vocabulary
/// was unified with the core's; `docs/scenarios.md`).
pub const TARGET_KIND_ALIASES: &[(&str, TargetKind)] =
    &[("car", TargetKind::Vehicle), ("object", TargetKind::Static)];

/// The control mode of a file without `control_mode`.
pub const DEFAULT_CONTROL_MODE: ControlMode = ControlMode::Combined;

pub(super) fn default_control_mode() -> ControlMode {
    DEFAULT_CONTROL_MODE
}

/// Default (length along heading, width) of a target of `kind`, m:
/// pedestrian 0.4 × 0.6, cyclist 1.8 × 0.6, vehicle 4.5 × 1.8, static
/// 1.0 × 1.0.
#[must_use]
pub const fn default_target_size_m(kind: TargetKind) -> (f64, f64) {
    match kind {
        TargetKind::Pedestrian => (0.4, 0.6),
        TargetKind::Cyclist => (1.8, 0.6),
        TargetKind::Vehicle => (4.5, 1.8),
        TargetKind::Static => (1.0, 1.0),
    }
}

/// A target kind as a word of [`TargetKind::NAMES`] or of
/// [`TARGET_KIND_ALIASES`].
///
/// # Errors
/// The word is neither; the message lists the words.
pub fn parse_target_kind(word: &str) -> Result<TargetKind, String> {
    if let Some((_, kind)) = TARGET_KIND_ALIASES.iter().find(|(w, _)| *w == word) {
        return Ok(*kind);
    }
    word.parse::<TargetKind>().map_err(|_| {
        let quoted: Vec<String> = TargetKind::NAMES.iter().map(|n| format!("`{n}`")).collect();
        let aliases: Vec<String> = TARGET_KIND_ALIASES
            .iter()
            .map(|(w, k)| format!("`{w}` for `{}`", k.as_str()))
            .collect();
        format!(
            "unknown target kind `{word}`, expected one of {} (deprecated: {})",
            quoted.join(", "),
            aliases.join(", ")
        )
    })
}

/// serde `deserialize_with` for `kind`: [`parse_target_kind`].
pub(super) fn target_kind_word<'de, D: serde::Deserializer<'de>>(
    d: D,
) -> Result<TargetKind, D::Error> {
    let word = String::deserialize(d)?;
    parse_target_kind(&word).map_err(serde::de::Error::custom)
}

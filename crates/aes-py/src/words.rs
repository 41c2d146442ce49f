//! Enum arguments and results as the core's words (`aes_core::vocab`):
//! every string the binding accepts or returns for an enum is its
//! `as_str`, parsed back with its `FromStr`; no table of names here.

use std::str::FromStr;

use aes_core::UnknownName;
use pyo3::prelude::*;
use pyo3::types::PyString;

use crate::error::{input_error, type_error};

/// `'a', 'b' or 'c'`: the accepted words, quoted, for messages.
pub fn choices(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("'{n}'")).collect();
    match quoted.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
    }
}

/// An enum argument named `arg`: one of `names` (the enum's `NAMES`).
///
/// # Errors
/// `TypeError` naming `arg` for a non-string; `InputError` naming `arg`
/// (`must be 'a', 'b' or 'c' (got 'x')`) for another word.
pub fn word_arg<T: FromStr<Err = UnknownName>>(
    arg: &str,
    names: &[&str],
    obj: &Bound<'_, PyAny>,
) -> PyResult<T> {
    let text = obj
        .cast::<PyString>()
        .map_err(|_| type_error(arg, &choices(names), obj))?
        .to_cow()?;
    text.parse::<T>().map_err(|_| {
        input_error(
            arg,
            &format!("must be {} (got '{text}')", choices(names)),
            None,
        )
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_choices_read_as_a_sentence() {
        assert_eq!(choices(&["left", "right"]), "'left' or 'right'");
        assert_eq!(
            choices(aes_core::control::ControlMode::NAMES),
            "'steering', 'braking' or 'combined'"
        );
        assert_eq!(choices(&["x"]), "'x'");
    }
}

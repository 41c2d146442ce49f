//! Edits of a scenario document that keep its text (comments, layout).

use toml::{Table, Value};

use super::words::ControlMode;
use crate::error::SimError;

/// `text` (a scenario document) with its top-level `control_mode` set to
/// `mode`, comments and layout kept: the assignment before the first table
/// header is replaced, or inserted in front of that header (appended when
/// there is none). Parsing the result gives [`Scenario::with_mode`] of the
/// parsed `text` (tested on every catalog scenario).
#[must_use]
pub fn toml_with_control_mode(text: &str, mode: ControlMode) -> String {
    let line = format!("control_mode = \"{}\"", mode.as_str());
    let mut out: Vec<String> = Vec::new();
    let mut in_header = true;
    let mut done = false;
    for raw in text.lines() {
        let trimmed = raw.trim_start();
        if in_header && trimmed.starts_with('[') {
            in_header = false;
            if !done {
                out.push(line.clone());
                done = true;
            }
        }
        let is_mode = trimmed
            .strip_prefix("control_mode")
            .is_some_and(|rest| rest.trim_start().starts_with('='));
        if in_header && is_mode {
            if !done {
                out.push(line.clone());
                done = true;
            }
            continue;
        }
        out.push(raw.to_owned());
    }
    if !done {
        out.push(line);
    }
    let mut joined = out.join("\n");
    joined.push('\n');
    joined
}

/// One step of a field path: a key, optionally indexing an array of tables
/// (`targets[0]`).
struct Step<'a> {
    key: &'a str,
    index: Option<usize>,
}

/// Splits `ego.vehicle.mass_kg` or `targets[0].start.ego_gap_m` into steps.
fn parse_field_path<'a>(path: &'a str, file: &str) -> Result<Vec<Step<'a>>, SimError> {
    let bad = |why: &str| SimError::scenario(file, path, format!("not a field path: {why}"));
    if path.is_empty() {
        return Err(bad("it is empty"));
    }
    let mut steps = Vec::new();
    for part in path.split('.') {
        let (key, index) = match part.split_once('[') {
            None => (part, None),
            Some((key, rest)) => {
                let digits = rest
                    .strip_suffix(']')
                    .ok_or_else(|| bad("an index is written `name[i]`"))?;
                let index = digits
                    .parse::<usize>()
                    .map_err(|_| bad("an index is a non-negative integer"))?;
                (key, Some(index))
            }
        };
        let word = !key.is_empty()
            && key
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
        if !word {
            return Err(bad("keys are words joined by `.`"));
        }
        steps.push(Step { key, index });
    }
    Ok(steps)
}

/// Names a TOML value's type for errors.
fn type_word(value: &Value) -> &'static str {
    match value {
        Value::String(_) => "a string",
        Value::Integer(_) => "an integer",
        Value::Float(_) => "a float",
        Value::Boolean(_) => "a boolean",
        Value::Datetime(_) => "a date",
        Value::Array(_) => "an array",
        Value::Table(_) => "a table",
    }
}

/// `text` (a scenario document) with the fields at `changes` (field paths as
/// the errors spell them: `ego.speed_mps`, `targets[0].speed_mps`,
/// `road.friction_coefficient`, `ego.vehicle.mass_kg`, `tuning.tte_factor`)
/// set to the given values, or removed (back to their default) where the
/// value is `None`. Missing tables are created (`[sensor]`,
/// `[tuning]`); a vehicle given by its preset name becomes `{ preset = …,
/// field = … }`. The result is a new document without the comments; parsing
/// it (which validates every field) is the caller's step, see
/// [`super::Scenario::with_changes`].
///
/// # Errors
/// [`SimError::Scenario`] naming `file` and the path: a malformed path, an
/// index past the end of an array, or a path through a value that is not a
/// table. Unknown keys and bad values are reported by the parse.
pub fn toml_with_changes(
    text: &str,
    file: &str,
    changes: &[(String, Option<Value>)],
) -> Result<String, SimError> {
    let mut doc: Table =
        toml::from_str(text).map_err(|e| crate::toml_path::to_sim_error(file, text, &e))?;
    for (path, value) in changes {
        set_field(&mut doc, file, path, value.clone())?;
    }
    toml::to_string(&doc).map_err(|e| SimError::scenario(file, "", e.to_string()))
}

fn set_field(
    doc: &mut Table,
    file: &str,
    path: &str,
    value: Option<Value>,
) -> Result<(), SimError> {
    let steps = parse_field_path(path, file)?;
    let mut table = doc;
    let mut walked = String::new();
    let last = steps.len().saturating_sub(1);
    for (i, step) in steps.iter().enumerate() {
        if !walked.is_empty() {
            walked.push('.');
        }
        walked.push_str(step.key);
        let is_last = i == last;
        if is_last && step.index.is_none() {
            match value {
                Some(v) => table.insert(step.key.to_owned(), v),
                None => table.remove(step.key),
            };
            return Ok(());
        }
        // A vehicle given by its preset name becomes a table that names it.
        if walked == "ego.vehicle" {
            let preset = match table.get(step.key) {
                None => Some(Value::String("passenger_car".to_owned())),
                Some(Value::String(name)) => Some(Value::String(name.clone())),
                Some(_) => None,
            };
            if let Some(preset) = preset {
                let mut t = Table::new();
                t.insert("preset".to_owned(), preset);
                table.insert(step.key.to_owned(), Value::Table(t));
            }
        }
        let entry = table
            .entry(step.key.to_owned())
            .or_insert_with(|| match step.index {
                Some(_) => Value::Array(Vec::new()),
                None => Value::Table(Table::new()),
            });
        let next = match step.index {
            None => entry,
            Some(index) => {
                let Value::Array(items) = entry else {
                    return Err(SimError::scenario(
                        file,
                        path,
                        format!("`{walked}` is {}, not an array", type_word(entry)),
                    ));
                };
                let count = items.len();
                walked.push_str(&format!("[{index}]"));
                if is_last {
                    let slot = items.get_mut(index).ok_or_else(|| {
                        SimError::scenario(
                            file,
                            path,
                            format!("no entry {index}: `{}` has {count}", step.key),
                        )
                    })?;
                    let Some(v) = value else {
                        return Err(SimError::scenario(
                            file,
                            path,
                            "an array entry cannot be removed",
                        ));
                    };
                    *slot = v;
                    return Ok(());
                }
                items.get_mut(index).ok_or_else(|| {
                    SimError::scenario(
                        file,
                        path,
                        format!("no entry {index}: `{}` has {count}", step.key),
                    )
                })?
            }
        };
        table = match next {
            Value::Table(t) => t,
            other => {
                return Err(SimError::scenario(
                    file,
                    path,
                    format!("`{walked}` is {}, not a table", type_word(other)),
                ))
            }
        };
    }
    Ok(())
}

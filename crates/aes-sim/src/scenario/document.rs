//! Edits of a scenario document that keep its text (comments, layout).

use super::words::ControlMode;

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

//! Writes `python/aes/_core.pyi`, the type stubs of `aes._core`, from the
//! binding's own declarations (the `gen_stub` registrations of pyo3-stub-gen
//! and the `py_record!` field lists): `cargo run -p aes-py --bin stub_gen`.
//!
//! `--check` writes nothing and exits with status 1 when the checked-in stub
//! differs from the generated one (`make test` and CI run it).

use std::path::Path;
use std::process::ExitCode;

/// The generated stub text of `aes._core`.
fn generated() -> Result<String, String> {
    let info = _core::stub_info().map_err(|e| e.to_string())?;
    let module = info
        .modules
        .get("aes._core")
        .ok_or("no stub information for aes._core")?;
    Ok(tidy(&module.to_string()))
}

/// Removes the `Name(signature)\n--\n` header that `py_record!` puts at the
/// start of a class docstring for `help()` and `inspect.signature` (the stub
/// states the signature itself).
fn tidy(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut lines = text.lines().peekable();
    while let Some(line) = lines.next() {
        let trimmed = line.trim_start();
        if let Some(rest) = trimmed
            .strip_prefix("r\"\"\"")
            .or(trimmed.strip_prefix("\"\"\""))
        {
            if rest.contains("(*, ") && lines.peek().is_some_and(|l| l.trim() == "--") {
                let indent = line.get(..line.len() - trimmed.len()).unwrap_or("");
                let quote = if trimmed.starts_with('r') {
                    "r\"\"\""
                } else {
                    "\"\"\""
                };
                lines.next();
                while lines.peek().is_some_and(|l| l.trim().is_empty()) {
                    lines.next();
                }
                let first = lines.next().unwrap_or("").trim_start();
                out.push_str(&format!("{indent}{quote}{first}\n"));
                continue;
            }
        }
        out.push_str(line);
        out.push('\n');
    }
    out
}

fn main() -> ExitCode {
    // pyo3-stub-gen reads the variable that `cargo run` sets; running the
    // binary directly works too.
    if std::env::var_os("CARGO_MANIFEST_DIR").is_none() {
        std::env::set_var("CARGO_MANIFEST_DIR", env!("CARGO_MANIFEST_DIR"));
    }
    let stub_path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../python/aes/_core.pyi");
    let text = match generated() {
        Ok(text) => text,
        Err(err) => {
            eprintln!("stub_gen: {err}");
            return ExitCode::from(2);
        }
    };
    if std::env::args().any(|a| a == "--check") {
        let current = std::fs::read_to_string(&stub_path).unwrap_or_default();
        if current == text {
            return ExitCode::SUCCESS;
        }
        eprintln!(
            "stub_gen: {} differs from the generated stub; run `cargo run -p aes-py --bin stub_gen`",
            stub_path.display()
        );
        return ExitCode::from(1);
    }
    match std::fs::write(&stub_path, text) {
        Ok(()) => ExitCode::SUCCESS,
        Err(err) => {
            eprintln!("stub_gen: {}: {err}", stub_path.display());
            ExitCode::from(2)
        }
    }
}

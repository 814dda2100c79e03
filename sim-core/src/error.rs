//! Errors about untrusted input: one line that names the field and the problem.
use core::fmt;

/// A problem with user input (a genome, a path, a command-line value).
/// `field` is a JSON path such as `nodes[2].radius`, or empty when the whole input is wrong.
#[derive(Clone, Debug, PartialEq)]
pub struct InputError {
    pub field: String,
    pub message: String,
}

impl InputError {
    pub fn new(field: impl Into<String>, message: impl Into<String>) -> Self {
        InputError {
            field: printable(&field.into(), MAX_FIELD_CHARS),
            message: printable(&one_line(&message.into()), MAX_MESSAGE_CHARS),
        }
    }

    pub fn whole(message: impl Into<String>) -> Self {
        InputError::new("", message)
    }
}

/// Longest field and message kept: a hostile file's key names are echoed, and
/// a megabyte of key must not become a megabyte of error line.
const MAX_FIELD_CHARS: usize = 200;
const MAX_MESSAGE_CHARS: usize = 1000;

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
}

/// `s` with control characters escaped (a JSON key may hold a newline) and
/// cut to `max` characters.
fn printable(s: &str, max: usize) -> String {
    let mut out = String::new();
    for (n, c) in s.chars().enumerate() {
        if n == max {
            out.push('…');
            break;
        }
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.field.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "{}: {}", self.field, self.message)
        }
    }
}

impl std::error::Error for InputError {}

/// Parses JSON into `T`, reporting the JSON path of the first problem.
pub fn parse_json<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, InputError> {
    let mut de = serde_json::Deserializer::from_str(text);
    let value: T = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let field = if path == "." { String::new() } else { path };
        InputError::new(field, format!("invalid JSON: {inner}"))
    })?;
    de.end()
        .map_err(|e| InputError::whole(format!("invalid JSON: {e}")))?;
    Ok(value)
}

/// Checks that `x` is finite and within `range`, naming `field` otherwise.
pub fn check_range(field: &str, x: f32, range: (f32, f32)) -> Result<(), InputError> {
    if !x.is_finite() {
        return Err(InputError::new(
            field,
            format!("{x} is not a finite number"),
        ));
    }
    if x < range.0 || x > range.1 {
        return Err(InputError::new(
            field,
            format!("{x} is out of range [{}, {}]", range.0, range.1),
        ));
    }
    Ok(())
}

/// Checks that a count lies within `range`.
pub fn check_count(field: &str, n: usize, range: (usize, usize)) -> Result<(), InputError> {
    if n < range.0 || n > range.1 {
        return Err(InputError::new(
            field,
            format!("has {n} entries; allowed {} to {}", range.0, range.1),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_key_with_control_characters_stays_one_short_line() {
        let e = InputError::new("edges[0].l_perc\nt\r", "unknown field `l_perc\nt`");
        let line = e.to_string();
        assert_eq!(line, "edges[0].l_perc\\nt\\r: unknown field `l_perc t`");
        let long = InputError::new("k".repeat(10_000), "m ".repeat(10_000)).to_string();
        assert!(
            !long.contains('\n') && long.chars().count() < 1300,
            "{}",
            long.len()
        );
    }
}

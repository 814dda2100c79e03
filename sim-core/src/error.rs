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
            field: field.into(),
            message: one_line(&message.into()),
        }
    }

    pub fn whole(message: impl Into<String>) -> Self {
        InputError::new("", message)
    }
}

fn one_line(s: &str) -> String {
    s.split_whitespace().collect::<Vec<_>>().join(" ")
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

//! Error types shared by every stage.
//!
//! Bad input is the user's to fix, so an [`InputError`] carries everything needed to find it: the
//! file, the line and column where known, the field path, the offending value and what is allowed.
//! Every [`Error`] maps to exit code 2 (1 is reserved for "a rule failed", which is not an error).

use std::fmt;
use std::path::{Path, PathBuf};

/// One problem with one input value.
#[derive(Debug, Clone, PartialEq)]
pub struct InputError {
    /// File the value came from (`None` for command-line values).
    pub file: Option<PathBuf>,
    /// 1-based line, where the parser could tell.
    pub line: Option<usize>,
    /// 1-based column, where the parser could tell.
    pub column: Option<usize>,
    /// Dotted field path, e.g. `rows.contact_angle_outer_deg` or `segments[2].speed_kmh`,
    /// or a command-line flag such as `--radial-kn`.
    pub field: Option<String>,
    /// The offending value as written.
    pub value: Option<String>,
    /// What is wrong and what is allowed.
    pub message: String,
}

impl InputError {
    pub fn new(message: impl Into<String>) -> Self {
        InputError {
            file: None,
            line: None,
            column: None,
            field: None,
            value: None,
            message: message.into(),
        }
    }
    pub fn in_file(mut self, file: impl AsRef<Path>) -> Self {
        self.file = Some(file.as_ref().to_path_buf());
        self
    }
    pub fn at(mut self, line: usize, column: usize) -> Self {
        self.line = Some(line);
        self.column = Some(column);
        self
    }
    pub fn field(mut self, field: impl Into<String>) -> Self {
        self.field = Some(field.into());
        self
    }
    /// The offending value as shown in the message: a number printed with hundreds of digits
    /// (1e308 through `Display`) is shown compactly, "-0" as "0", and a long value is cut (the
    /// full length is said).
    pub fn value(mut self, value: impl fmt::Display) -> Self {
        self.value = Some(shown_value(&value.to_string()));
        self
    }
}

/// Process exit status: 0 ok, 1 a rule failed, 2 bad input or error.
pub const EXIT_OK: u8 = 0;
pub const EXIT_RULE_FAILED: u8 = 1;
pub const EXIT_ERROR: u8 = 2;

/// `s` cut to at most `max` characters, with the full length said when cut.
pub fn truncate(s: &str, max: usize) -> String {
    let n = s.chars().count();
    if n <= max {
        s.to_string()
    } else {
        let head: String = s.chars().take(max).collect();
        format!("{head}… ({n} characters)")
    }
}

/// Longest value shown in a message, characters.
pub const MAX_SHOWN_VALUE_CHARS: usize = 80;

/// A value as shown in messages (see [`InputError::value`]).
pub fn shown_value(s: &str) -> String {
    if s.len() > 24 && s.len() < 400 {
        if let Ok(x) = s.parse::<f64>() {
            return crate::render::num_exact(x);
        }
    }
    if s == "-0" {
        return "0".into();
    }
    truncate(s, MAX_SHOWN_VALUE_CHARS)
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut wrote_prefix = false;
        if let Some(file) = &self.file {
            write!(f, "{}", file.display())?;
            wrote_prefix = true;
            if let Some(line) = self.line {
                write!(f, ":{line}")?;
                if let Some(col) = self.column {
                    write!(f, ":{col}")?;
                }
            }
        } else if let Some(line) = self.line {
            write!(f, "line {line}")?;
            if let Some(col) = self.column {
                write!(f, ", column {col}")?;
            }
            wrote_prefix = true;
        }
        if wrote_prefix {
            write!(f, ": ")?;
        }
        if let Some(field) = &self.field {
            write!(f, "`{field}`")?;
            if let Some(v) = &self.value {
                write!(f, " = {v}")?;
            }
            write!(f, ": ")?;
        } else if let Some(v) = &self.value {
            write!(f, "value {v}: ")?;
        }
        write!(f, "{}", self.message)
    }
}

/// Everything that can stop a command. All variants exit with code 2.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// One or more bad input values (all of them are reported, not just the first).
    #[error("{}", join_lines(.0))]
    Input(Vec<InputError>),
    /// A file could not be read or written.
    #[error("{}: {source}", path.display())]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    /// A numerical method failed (no convergence, divergence, non-finite state): names what and where.
    #[error("numerical failure in {what}: {detail}")]
    Numerical { what: String, detail: String },
    /// Anything else that is not the user's input (e.g. a table writer failed).
    #[error("{0}")]
    Other(String),
    /// The caller's progress sink asked to stop ([`crate::route::execute::Progress::stop_requested`],
    /// Ctrl-C in the Python package); the conditions finished by then are in the cache.
    #[error(
        "interrupted: stopped before every condition was simulated (the finished ones are cached)"
    )]
    Interrupted,
}

fn join_lines(errors: &[InputError]) -> String {
    let lines: Vec<String> = errors.iter().map(|e| e.to_string()).collect();
    lines.join("\n")
}

impl From<InputError> for Error {
    fn from(e: InputError) -> Self {
        Error::Input(vec![e])
    }
}

impl Error {
    pub fn io(path: impl AsRef<Path>, source: std::io::Error) -> Self {
        Error::Io {
            path: path.as_ref().to_path_buf(),
            source,
        }
    }
    pub fn numerical(what: impl Into<String>, detail: impl Into<String>) -> Self {
        Error::Numerical {
            what: what.into(),
            detail: detail.into(),
        }
    }
    /// Exit code of the process for this error (always [`EXIT_ERROR`]: bad input or error).
    pub fn exit_code(&self) -> i32 {
        EXIT_ERROR.into()
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn display_names_file_line_field_value_and_rule() {
        let e = InputError::new("must be > 0")
            .in_file("b.yaml")
            .at(3, 7)
            .field("rollers_per_row")
            .value(-2);
        assert_eq!(
            e.to_string(),
            "b.yaml:3:7: `rollers_per_row` = -2: must be > 0"
        );
    }

    #[test]
    fn values_are_compact_and_cut() {
        let e = InputError::new("x").value(1e308);
        assert_eq!(e.value.as_deref(), Some("1e308"));
        assert_eq!(InputError::new("x").value(-0.0).value.as_deref(), Some("0"));
        let long = "7".repeat(10_000_000);
        let v = InputError::new("x").value(&long).value.unwrap();
        assert!(v.len() < 200 && v.contains("10000000 characters"), "{v}");
    }

    #[test]
    fn display_without_file() {
        let e = InputError::new("must be finite")
            .field("--radial-kn")
            .value("NaN");
        assert_eq!(e.to_string(), "`--radial-kn` = NaN: must be finite");
    }
}

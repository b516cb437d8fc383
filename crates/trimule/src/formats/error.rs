//! A text input that does not parse, with its line and column.

use thiserror::Error;

/// A text input that does not parse: where (line, and column where known) and what was
/// expected. File names are added by the caller, which knows them.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
#[error("line {line}{}: {message}", column.as_ref().map(|c| format!(", column {c}")).unwrap_or_default())]
pub struct ParseError {
    /// 1-based line number.
    pub line: u64,
    /// The column: a 1-based character position or a CSV column name.
    pub column: Option<String>,
    /// What was expected and what was found.
    pub message: String,
}

impl ParseError {
    /// A parse error at a line, with no column.
    ///
    /// ```
    /// let e = trimule::formats::ParseError::at_line(3, "empty record");
    /// assert_eq!(e.to_string(), "line 3: empty record");
    /// ```
    #[must_use]
    pub fn at_line(line: u64, message: impl Into<String>) -> Self {
        Self { line, column: None, message: message.into() }
    }

    /// A parse error at a line and column.
    ///
    /// ```
    /// let e = trimule::formats::ParseError::at(3, "wx", "expected a number, found \"a\"");
    /// assert_eq!(e.to_string(), "line 3, column wx: expected a number, found \"a\"");
    /// ```
    #[must_use]
    pub fn at(line: u64, column: impl Into<String>, message: impl Into<String>) -> Self {
        Self { line, column: Some(column.into()), message: message.into() }
    }
}

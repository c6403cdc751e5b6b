//! The library's error type.
//!
//! Every error caused by user input names the offending field (or flag), the value given and,
//! where one exists, the accepted range, so the command-line front can print it verbatim and
//! exit with status 2.

use thiserror::Error;

/// Errors of the `cimt` library.
#[derive(Debug, Error)]
pub enum CimtError {
    /// A parameter is outside its accepted range or otherwise inconsistent.
    #[error("invalid `{field}` = {value}: {expected}")]
    InvalidParameter {
        /// Name of the field or flag, e.g. `gear.module` or `--wavelength`.
        field: String,
        /// The value as given, formatted for the message.
        value: String,
        /// What is accepted, e.g. `must lie in (0, 0.1] m`.
        expected: String,
    },
    /// A problem or plan file could not be parsed.
    #[error("cannot parse {what}: {message}")]
    Parse {
        /// What was being parsed (a file name or a format).
        what: String,
        /// The parser's message, including the location where available.
        message: String,
    },
    /// A file could not be read or written.
    #[error("{path}: {source}")]
    Io {
        /// The path involved.
        path: String,
        /// The underlying error.
        #[source]
        source: std::io::Error,
    },
    /// A file exists but its content is not what the reader expects.
    #[error("{path}: bad file format: {message}")]
    Format {
        /// The path involved.
        path: String,
        /// What is wrong with it.
        message: String,
    },
    /// An iterative solver stopped before reaching its tolerance.
    #[error(
        "{solver} did not converge: residual {residual:.3e} after {iterations} iterations (tolerance {tolerance:.1e})"
    )]
    NotConverged {
        /// Which solver.
        solver: String,
        /// Iterations performed.
        iterations: usize,
        /// Final residual.
        residual: f64,
        /// Requested tolerance.
        tolerance: f64,
    },
    /// A numerical kernel failed (a singular factorization, an allocation of a factor).
    #[error("numerical failure: {0}")]
    Numerical(String),
}

impl CimtError {
    /// Shorthand for [`CimtError::InvalidParameter`].
    pub fn invalid(
        field: impl Into<String>,
        value: impl std::fmt::Display,
        expected: impl Into<String>,
    ) -> Self {
        CimtError::InvalidParameter {
            field: field.into(),
            value: value.to_string(),
            expected: expected.into(),
        }
    }

    /// Shorthand for [`CimtError::Io`].
    pub fn io(path: impl AsRef<std::path::Path>, source: std::io::Error) -> Self {
        CimtError::Io {
            path: path.as_ref().display().to_string(),
            source,
        }
    }

    /// True for errors caused by bad user input (CLI exit status 2).
    pub fn is_user_input(&self) -> bool {
        matches!(
            self,
            CimtError::InvalidParameter { .. } | CimtError::Parse { .. } | CimtError::Format { .. }
        )
    }
}

/// Result alias of the library.
pub type Result<T> = std::result::Result<T, CimtError>;

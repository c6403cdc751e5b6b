//! The library's error type.
//!
//! Every error caused by user input names the offending field (or flag), the value given and,
//! where one exists, the accepted range, so the command-line front can print it verbatim and
//! exit with status 2.

use std::fmt;

/// Errors of the `cimt` library.
#[derive(Debug)]
pub enum CimtError {
    /// A parameter is outside its accepted range or otherwise inconsistent.
    InvalidParameter {
        /// Name of the field or flag, e.g. `gear.module` or `--wavelength`.
        field: String,
        /// The value as given, formatted for the message.
        value: String,
        /// What is accepted, e.g. `must lie in (0, 0.1] m`.
        expected: String,
    },
    /// A problem or plan file could not be parsed.
    Parse {
        /// What was being parsed (a file name or a format).
        what: String,
        /// The parser's message, including the location where available.
        message: String,
    },
    /// A file could not be read or written. The message is `path: OS error`; the OS error is
    /// not reported again as [`std::error::Error::source`], so a printed error chain (`{:#}`)
    /// shows it once.
    Io {
        /// The path involved.
        path: String,
        /// The underlying error (its message is part of this error's message).
        source: std::io::Error,
    },
    /// A file exists but its content is not what the reader expects.
    Format {
        /// The path involved.
        path: String,
        /// What is wrong with it.
        message: String,
    },
    /// An iterative solver stopped before reaching its tolerance.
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

impl fmt::Display for CimtError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CimtError::InvalidParameter {
                field,
                value,
                expected,
            } => write!(f, "invalid `{field}` = {value}: {expected}"),
            CimtError::Parse { what, message } => write!(f, "cannot parse {what}: {message}"),
            CimtError::Io { path, source } => write!(f, "{path}: {source}"),
            CimtError::Format { path, message } => write!(f, "{path}: bad file format: {message}"),
            CimtError::NotConverged {
                solver,
                iterations,
                residual,
                tolerance,
            } => write!(
                f,
                "{solver} did not converge: residual {residual:.3e} after {iterations} iterations \
                 (tolerance {tolerance:.1e})"
            ),
            CimtError::Numerical(message) => write!(f, "numerical failure: {message}"),
        }
    }
}

/// No variant has a [`std::error::Error::source`]: the only wrapped error, the OS error of
/// [`CimtError::Io`], is already part of the message, and reporting it as the source too made
/// every chained print (`error: {err:#}`) show it twice.
impl std::error::Error for CimtError {}

/// Result alias of the library.
pub type Result<T> = std::result::Result<T, CimtError>;

//! The one error type of flexring-io.

/// Errors of the file-format layer.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum IoError {
    /// The TOML text does not parse.
    #[error("{source_name}: not valid TOML: {message}")]
    Toml {
        /// File name (or `<string>`).
        source_name: String,
        /// Parser message, with line and column.
        message: String,
    },
    /// A parameter key is neither known nor `preset`.
    #[error("{source_name}: unknown key `{key}` (known keys: preset, {known})")]
    UnknownKey {
        /// File name.
        source_name: String,
        /// The key.
        key: String,
        /// The known keys.
        known: String,
    },
    /// A key's value is not a number.
    #[error("{source_name}: key `{key}` must be a number in SI units, got {found}")]
    NotANumber {
        /// File name.
        source_name: String,
        /// The key.
        key: String,
        /// What was found.
        found: String,
    },
    /// Keys are missing and no `preset` supplies them.
    #[error("{source_name}: missing keys {missing} (give them, or a `preset = \"table2\"` base)")]
    MissingKeys {
        /// File name.
        source_name: String,
        /// The missing keys, comma separated.
        missing: String,
    },
    /// The physics core rejected a value.
    #[error("{source_name}: {error}")]
    Core {
        /// File name.
        source_name: String,
        /// The core's error (in the message, not as a `source()`, so that a chain of causes
        /// does not print it twice).
        error: flexring::Error,
    },
    /// A sweep's axes, cases or threads were refused.
    #[error("{source_name}: {error}")]
    Sweep {
        /// File name (or `sweep`).
        source_name: String,
        /// The sweep's error (in the message, as [`IoError::Core`]'s).
        error: flexring_sweep::SweepError,
    },
    /// A measurement record is malformed: the file, the line (1-based; 0 for the file as a
    /// whole) and what is wrong.
    #[error("{path}:{line}: {message}")]
    Record {
        /// The file.
        path: String,
        /// The line, 1-based (0: the whole file).
        line: usize,
        /// What is wrong.
        message: String,
    },
    /// Reading or writing a file failed. The message says which; the OS's reason is the
    /// source (printed once, after it, by an error chain).
    #[error("{path}: cannot {action}")]
    File {
        /// The path.
        path: String,
        /// `read` or `write`.
        action: &'static str,
        /// The OS error.
        #[source]
        source: std::io::Error,
    },
}

/// A sweep's error where no file is named: a sink of [`flexring_sweep::Sweep::run`] writing
/// with this crate returns [`IoError`].
impl From<flexring_sweep::SweepError> for IoError {
    fn from(error: flexring_sweep::SweepError) -> Self {
        IoError::Sweep {
            source_name: "sweep".to_string(),
            error,
        }
    }
}

/// Result type of this crate.
pub type Result<T> = std::result::Result<T, IoError>;

pub(crate) fn record_error(path: &str, line: usize, message: String) -> IoError {
    IoError::Record {
        path: path.to_string(),
        line,
        message,
    }
}

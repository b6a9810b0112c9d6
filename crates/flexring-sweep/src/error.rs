//! The one error type of flexring-sweep.

/// Errors of sweeps: an axis or case that cannot be read, a case the model refuses, threads
/// that cannot start.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SweepError {
    /// A sweep axis `KEY=SPEC` that cannot be read.
    #[error("invalid sweep axis `{key}={spec}`: {reason}")]
    Spec {
        /// The key as given.
        key: String,
        /// The spec as given.
        spec: String,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// The model (or a rule of the core) refused a value.
    #[error(transparent)]
    Model(#[from] flexring::Error),
    /// One case's list columns (signal samples and curve points) would be too long.
    #[error(
        "each case would carry {values} list values (signal samples and curve points), more \
         than {max}: lower sample_rate_hz (--sample-rate-hz) or curves_points (--points), or \
         raise the slowest speed"
    )]
    TooManyListValues {
        /// The values one case would carry.
        values: usize,
        /// The most allowed ([`crate::MAX_LIST_VALUES`]).
        max: usize,
    },
    /// The worker threads cannot start.
    #[error("cannot start {threads} sweep threads: {message}")]
    Threads {
        /// How many were asked for.
        threads: usize,
        /// The thread pool's reason.
        message: String,
    },
}

/// Result type of this crate.
pub type Result<T> = std::result::Result<T, SweepError>;

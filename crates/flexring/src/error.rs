//! The error type of the physics core.

use alloc::string::String;

/// Everything that can go wrong in the physics core. No function of this crate panics on bad
/// input: it returns one of these, naming the offending key or input, its value and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A tire parameter ([`crate::Params`]) is non-finite or physically impossible.
    #[error("invalid parameter `{name}` = {}: {reason}", Num(*.value))]
    InvalidParameter {
        /// The parameter key, as in TOML files (`k_w`, `p0`, ...).
        name: &'static str,
        /// The rejected value, in SI units.
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A load-case or configuration input (Fz, slip, speed, modes, patch, ...) is invalid.
    #[error("invalid input `{name}` = {}: {reason}", Num(*.value))]
    InvalidInput {
        /// The input's name (`fz_n`, `slip`, `modes`, ...).
        name: &'static str,
        /// The rejected value (counts are given as floats).
        value: f64,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// An input that is not a number is invalid: a choice, a list or a combination.
    #[error("invalid input `{name}`: {reason}")]
    InvalidChoice {
        /// The input's name (`fit`, `records`, ...).
        name: &'static str,
        /// Why it is rejected.
        reason: &'static str,
    },
    /// A parameter key that does not exist.
    #[error("unknown parameter key `{key}` (known keys: {})", .known.join(", "))]
    UnknownKey {
        /// The key as given.
        key: String,
        /// The known keys.
        known: &'static [&'static str],
    },
    /// A key listed twice where each may appear once.
    #[error("invalid input `{name}`: `{key}` is listed twice")]
    DuplicateKey {
        /// The list (`fit`, ...).
        name: &'static str,
        /// The repeated key.
        key: String,
    },
    /// A preset name that does not exist.
    #[error("unknown preset `{name}` (known presets: table2, int1, int2)")]
    UnknownPreset {
        /// The name as given.
        name: String,
    },
    /// A caller-provided buffer has the wrong length.
    #[error("buffer `{name}` has length {got}, expected {expected}")]
    BufferLength {
        /// Which buffer.
        name: &'static str,
        /// The length the call needs.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// The self-consistent geometric contact patch has no solution.
    #[error("no self-consistent contact patch for Fz = {} N: {reason}", Num(*.fz_n))]
    PatchNotFound {
        /// The vertical load \[N\].
        fz_n: f64,
        /// Why the root finder failed.
        reason: &'static str,
    },
    /// The sample rate puts fewer than 8 samples across the contact patch.
    #[error(
        "sample rate {sample_rate_hz} Hz aliases the contact patch ({samples_per_patch:.1} samples across it, at least 8 needed): use at least {minimum_hz:.0} Hz"
    )]
    Aliasing {
        /// The requested rate \[Hz\].
        sample_rate_hz: f64,
        /// The minimum rate \[Hz\].
        minimum_hz: f64,
        /// Samples across the patch at the requested rate.
        samples_per_patch: f64,
    },
    /// A mode's compliance is not a finite number: a stiffness (`k_w`, `k_v`, `ei`, `p0`)
    /// so small or so large that the mode's response overflows.
    #[error(
        "mode n = {n} is singular: its stiffness k_n = {k_n:e} N/m^2 gives a compliance A_n1 = {a_n1:e} m^2/N; a stiffness parameter (k_w, k_v, ei or p0) is too small or too large"
    )]
    SingularMode {
        /// Mode number.
        n: usize,
        /// Its static stiffness \[N/m²\].
        k_n: f64,
        /// Its compliance \[m²/N\].
        a_n1: f64,
    },
    /// An output would not be a finite number (an overflow of extreme inputs): the one
    /// finiteness check of outputs ([`check_finite`]) names the output and its cause.
    #[error("output `{name}` = {value} is not a finite number: {cause}")]
    NonFinite {
        /// The output (its JSON key or column).
        name: &'static str,
        /// The first value that is not finite.
        value: f64,
        /// What makes it overflow.
        cause: &'static str,
    },
    /// The solve's deflection is outside the linear ring theory's range
    /// ([`crate::config::MAX_RIM_LOWERING_OVER_RADIUS`]).
    #[error(
        "rim lowering {rim_lowering_m:.4} m is more than {limit} of the radius {radius_m} m: outside the range of the linear ring theory (lower fz_n, or check the tire's stiffnesses)"
    )]
    BeyondLinearRange {
        /// The solve's rim lowering \[m\].
        rim_lowering_m: f64,
        /// The tire's radius \[m\].
        radius_m: f64,
        /// The largest share of the radius allowed.
        limit: f64,
    },
    /// A mode's static stiffness is not positive: the ring would buckle.
    #[error(
        "mode n = {n} has non-positive static stiffness k_n = {k_n} N/m^2: the ring is unstable"
    )]
    UnstableMode {
        /// Mode number.
        n: usize,
        /// Its stiffness \[N/m²\].
        k_n: f64,
    },
}

/// The one finiteness check of outputs: `Ok` when every value is finite, else
/// [`Error::NonFinite`] with the output's `name`, its first non-finite value and `cause`.
pub fn check_finite(name: &'static str, values: &[f64], cause: &'static str) -> Result<(), Error> {
    match values.iter().find(|v| !v.is_finite()) {
        None => Ok(()),
        Some(&value) => Err(Error::NonFinite { name, value, cause }),
    }
}

/// A number in a message: as written when moderate, in `{:e}` form when very large or very
/// small (1e300 is not printed as 301 digits).
pub struct Num(pub f64);

impl core::fmt::Display for Num {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        let a = self.0.abs();
        if a != 0.0 && a.is_finite() && !(1e-4..1e7).contains(&a) {
            write!(f, "{:e}", self.0)
        } else {
            write!(f, "{}", self.0)
        }
    }
}

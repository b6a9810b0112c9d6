//! Reasons an estimate is not to be trusted: the flag bits, and the one table of their
//! names.

use core::ffi::CStr;

/// The sensor saturated: runs of samples stuck at the revolution's extreme.
pub const CLIPPED: u32 = 1;
/// No patch passage stands out of the noise.
pub const NO_PATCH: u32 = 2;
/// The model does not fit: the residual is far above the noise.
pub const MISFIT: u32 = 4;
/// The solver did not converge.
pub const NOT_CONVERGED: u32 = 8;
/// The load reached the end of the patch table.
pub const OUT_OF_RANGE: u32 = 16;
/// The tire slides: `|∂Fx/∂s|` is below [`super::SLIDING_SLOPE`] of the brush's
/// zero-slip stiffness, or `|Fx|` is within [`super::SLIDING_FORCE`] of `μ_d Fz`, so
/// the slip is not identifiable (reported as None) while Fx is.
pub const SLIDING: u32 = 32;
/// In a stream ([`crate::inverse::stream`]): the revolution's length differs from its
/// neighbours' by more than the stream's largest acceleration allows (a speed step, a
/// missed or false passage), so its angle map is not to be trusted.
pub const SPEED_CHANGE: u32 = 64;
/// In a stream: a spike (a sample more than 10 noise deviations off the cubic through its
/// four neighbours, which are smooth once it is put back on it; or a gross outlier) was
/// replaced before the estimate.
pub const GLITCH: u32 = 128;
/// In a stream: the revolution holds missing (non-finite) samples, so it has no
/// estimate.
pub const DROPOUT: u32 = 256;
/// In a stream: a neighbouring passage is more than twice the usual gap away with no
/// passage or missing sample between (the wheel stood still, or the patch was lost).
pub const STANDSTILL: u32 = 512;
/// Set by the readers (`flexring estimate`): a line of the revolution did not parse
/// (its sample counts as missing).
pub const PARSE_ERROR: u32 = 1024;
/// In a stream that tracks tire parameters ([`crate::inverse::stream::TrackSpec`]): the
/// revolutions in the tracker's memory do not fix every tracked key (the load did not vary
/// enough), so the tracker holds its values rather than drift.
pub const TRACK_UNIDENTIFIABLE: u32 = 2048;

/// The flags with their names, for reports: the one table of the names that JSON files,
/// Python and the C ABI (`flexring_flag_name`, hence NUL-terminated) use.
pub const NAMES: [(u32, &CStr); 12] = [
    (CLIPPED, c"clipped"),
    (NO_PATCH, c"no_patch"),
    (MISFIT, c"misfit"),
    (NOT_CONVERGED, c"not_converged"),
    (OUT_OF_RANGE, c"out_of_range"),
    (SLIDING, c"sliding"),
    (SPEED_CHANGE, c"speed_change"),
    (GLITCH, c"glitch"),
    (DROPOUT, c"dropout"),
    (STANDSTILL, c"standstill"),
    (PARSE_ERROR, c"parse_error"),
    (TRACK_UNIDENTIFIABLE, c"track_unidentifiable"),
];

fn text(name: &'static CStr) -> &'static str {
    // The names above are ASCII.
    name.to_str().unwrap_or("")
}

/// The names of the flags set in `bits`.
pub fn names(bits: u32) -> impl Iterator<Item = &'static str> {
    NAMES
        .into_iter()
        .filter(move |(b, _)| bits & b != 0)
        .map(|(_, n)| text(n))
}

/// The name of one flag bit, None for a value that is not a single known flag.
pub fn name(bit: u32) -> Option<&'static str> {
    c_name(bit).map(text)
}

/// The NUL-terminated name of one flag bit (for the C ABI).
pub fn c_name(bit: u32) -> Option<&'static CStr> {
    NAMES.into_iter().find(|(b, _)| *b == bit).map(|(_, n)| n)
}

/// Serialises a flag set as the list of its names (`[]` when none is set), the form of
/// every JSON file and Python dict.
#[cfg(feature = "serde")]
pub fn serialize<S: serde::Serializer>(bits: &u32, s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(names(*bits))
}

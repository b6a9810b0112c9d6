//! The CLI's output tables and the help texts made from them and from the core's tables, so
//! that the help says what the code does.

use flexring::inverse::estimate::flags;

/// The CSV columns of `flexring estimate`, one line per revolution.
pub(crate) const ESTIMATE_HEADER: &str =
    "rev,t_s,fz_n,fz_se_n,fx_n,fx_se_n,slip,contact_length_m,rim_lowering_m,rms,flags,error";

/// The CSV columns `flexring estimate` adds when the record has a lateral channel
/// (`strain_diff` or `a_y_mps2`), after the tracked keys': empty where the revolution has no
/// lateral estimate, `lateral_error` then saying why.
pub(crate) const ESTIMATE_LATERAL_HEADER: &str =
    "slip_angle_rad,slip_angle_se_rad,fy_n,fy_se_n,mz_nm,lateral_error";

/// `flexring help estimate`'s output paragraph: the columns and every flag, from their tables.
pub(crate) fn estimate_output_help() -> String {
    let names: Vec<&str> = flags::NAMES
        .iter()
        .map(|(_, n)| n.to_str().unwrap_or(""))
        .collect();
    format!(
        "Output, one line per revolution: CSV ({ESTIMATE_HEADER}; flags `ok` or names joined \
         by `|`, error empty or why the revolution has no estimate; with a lateral channel \
         also {ESTIMATE_LATERAL_HEADER}) or JSON lines (every field of the estimate; flags a list of names). Flags: {} \
         (with sliding the slip is empty: not identifiable).",
        names.join(", ")
    )
}

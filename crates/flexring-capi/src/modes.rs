//! The number of modes: the converged rule, which a `modes` (or `patch_modes`) of 0 takes.

use crate::params::FlexringParams;
use flexring::Params;

/// The modes of a call: the given number, or the converged rule for 0.
pub(crate) fn resolve_modes(p: &Params, modes: u32) -> usize {
    flexring::modes::resolve_modes(p, modes as usize)
}

/// The number of modes that converges the strain of a tire (`max(120, 8·√(p0·b·R³/EI))`:
/// strain within 0.5 % of a 2000-mode result, peak angles within 2 mrad), the default of
/// every interface; 0 for a NULL `params` or invalid ones (then
/// `flexring_last_error_message` says why).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_converged_modes(params: *const FlexringParams) -> u32 {
    let mut modes = 0;
    crate::error::guard(|| {
        crate::error::non_null(params, "params")?;
        // SAFETY: checked non-null.
        let p: Params = unsafe { *params }.into();
        p.validate().map_err(crate::error::invalid)?;
        modes = flexring::modes::converged_modes(&p).0 as u32;
        Ok(())
    });
    modes
}

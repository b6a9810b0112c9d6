//! Out of the plane (issue #27): the lateral brush on a model's last solve.

use crate::error::{FlexringStatus, guard, invalid, non_null};
use crate::model::FlexringModel;

/// The lateral brush's results (ISO 8855 signs: a positive slip angle gives `fy_n < 0`,
/// `mz_nm > 0`), the keys of `flexring simulate --slip-angle-rad`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FlexringLateral {
    /// Slip angle \[rad\].
    pub slip_angle_rad: f64,
    /// Lateral force \[N\].
    pub fy_n: f64,
    /// Self-aligning moment \[N m\].
    pub mz_nm: f64,
    /// The combined brush's longitudinal force \[N\].
    pub fx_combined_n: f64,
    /// Pneumatic trail `−Mz/Fy` \[m\] (the small-α limit at α = 0).
    pub pneumatic_trail_m: f64,
    /// Cornering stiffness `−∂Fy/∂α` at α = 0 \[N/rad\].
    pub cornering_stiffness_n_per_rad: f64,
    /// Aligning stiffness `∂Mz/∂α` at α = 0 \[N m/rad\].
    pub aligning_stiffness_nm_per_rad: f64,
    /// Share of the patch's points that slide \[-\].
    pub sliding_share: f64,
}

/// Solves the lateral brush at `slip_angle_rad` \[rad\] on the model's last solve (its
/// pressure, patch and slip; the tire's out-of-plane keys, 0 meaning derived), as
/// `flexring simulate --slip-angle-rad` does, into `out` (may be NULL), and the carcass's
/// lateral displacement `u` \[m\] and twist `theta` \[rad\] at `n` angles `phi` \[rad\] into the
/// caller's buffers (`n` = 0: none; the pointers may then be NULL). Plans the brush each call
/// (allocates). Before any successful solve, with a concentrated load or a slip angle
/// outside [−1.5, 1.5] rad: `FLEXRING_STATUS_INVALID_ARGUMENT`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn flexring_lateral(
    model: *const FlexringModel,
    slip_angle_rad: f64,
    phi: *const f64,
    n: usize,
    u: *mut f64,
    theta: *mut f64,
    out: *mut FlexringLateral,
) -> FlexringStatus {
    guard(|| {
        non_null(model, "model")?;
        if n > 0 {
            non_null(phi, "phi")?;
            non_null(u, "u")?;
            non_null(theta, "theta")?;
        }
        // SAFETY: checked non-null; the caller owns the model.
        let m = unsafe { &*model };
        let Some(summary) = m.last else {
            return Err(invalid(flexring::Error::InvalidChoice {
                name: "model",
                reason: "no load case has been solved yet: call flexring_solve first",
            }));
        };
        let (mut brush, l) =
            flexring::lateral::LateralContact::of_solved(&m.model, &summary, slip_angle_rad)
                .map_err(invalid)?;
        if n > 0 {
            // SAFETY: checked non-null; the caller guarantees n elements each.
            let (phi, u, theta) = unsafe {
                (
                    std::slice::from_raw_parts(phi, n),
                    std::slice::from_raw_parts_mut(u, n),
                    std::slice::from_raw_parts_mut(theta, n),
                )
            };
            brush.respond(phi, u, theta).map_err(invalid)?;
        }
        if !out.is_null() {
            // SAFETY: checked non-null.
            unsafe {
                *out = FlexringLateral {
                    slip_angle_rad: l.slip_angle_rad,
                    fy_n: l.fy_n,
                    mz_nm: l.mz_nm,
                    fx_combined_n: l.fx_combined_n,
                    pneumatic_trail_m: l.pneumatic_trail_m,
                    cornering_stiffness_n_per_rad: l.cornering_stiffness_n_per_rad,
                    aligning_stiffness_nm_per_rad: l.aligning_stiffness_nm_per_rad,
                    sliding_share: l.sliding_share,
                }
            };
        }
        Ok(())
    })
}

//! The self-consistent geometric contact patch (its root by [`crate::numeric::roots::brent`]).
//!
//! The paper takes the patch half-angle φ_r as known. flexring's default finds it from the
//! ring itself: the road cuts the undeformed circle at the computed centre deflection
//! (docs/corrections.md in the repository, "Geometric patch").

use crate::contact::Loads;
use crate::math::acos;
use crate::modes::ModalBasis;
use crate::numeric::roots::brent;
use crate::response::ModalResponse;
use crate::{Error, Result};
use core::f64::consts::FRAC_PI_2;

/// Outcome of the geometric patch solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeometricPatch {
    /// Half-angle φ_r \[rad\].
    pub phi_r: f64,
    /// Radial deflection δ = −w(0) under the normal load of that patch \[m\].
    pub deflection_m: f64,
    /// Residual `φ_r − arccos(1 − δ/R)` at the returned root \[rad\].
    pub residual_rad: f64,
    /// Root-finder iterations.
    pub iterations: usize,
}

/// The self-consistent geometric contact patch (docs/corrections.md, C12): the root of
///
/// ```text
/// f(φ_r) = φ_r − arccos(1 − δ(φ_r)/R) = 0,    δ(φ_r) = −w(0) under q_w^NI of that patch
/// ```
///
/// with `R` \[m\], δ \[m\], φ_r \[rad\]. δ uses the normal load only (no slip), so the patch does
/// not depend on slip, and the same `steps` load steps and modal basis as the solution. The
/// root is bracketed on `[1e-6, π/2 − 1e-6]` and found with Brent's method to
/// [`PATCH_XTOL_RAD`].
///
/// `loads` and `response` are scratch (they hold the normal load of the root on return).
pub fn solve_geometric_patch(
    basis: &ModalBasis,
    loads: &mut Loads,
    response: &mut ModalResponse,
    fz: f64,
    steps: usize,
) -> Result<GeometricPatch> {
    solve_geometric_patch_near(basis, loads, response, fz, steps, None)
}

/// The tolerance of the geometric patch's root \[rad\]: near the double's resolution of φ_r,
/// so that two solves from different brackets (a sweep's warm start, a cold `simulate`)
/// agree to about 1e-14 relative.
pub const PATCH_XTOL_RAD: f64 = 1e-16;

/// A patch known near the one sought: the half-angle `phi_r` \[rad\] of a solve at the load
/// `fz_n` \[N\] on the same basis (a sweep's previous case).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PatchHint {
    /// The load of the known patch \[N\].
    pub fz_n: f64,
    /// Its half-angle \[rad\].
    pub phi_r: f64,
}

/// [`solve_geometric_patch`], started from a `hint`: the bracket is
/// `φ_g (1 ∓ w)` around the guess `φ_g = φ_h (Fz/Fz_h)^0.45` (φ ∝ √δ and δ ∝ Fz for small
/// patches, the exponent a little below ½ because δ per newton falls as the patch widens),
/// `w = 0.01 + 0.1 |ln(Fz/Fz_h)|`; when the root is not inside it, the full bracket. The
/// root is the same to [`PATCH_XTOL_RAD`]; a close hint saves about half the evaluations.
pub fn solve_geometric_patch_near(
    basis: &ModalBasis,
    loads: &mut Loads,
    response: &mut ModalResponse,
    fz: f64,
    steps: usize,
    hint: Option<PatchHint>,
) -> Result<GeometricPatch> {
    let params = *basis.params();
    let r = params.radius;
    let mut f = |phi_r: f64| -> Result<(f64, f64)> {
        loads.fill_distributed(&params, fz, 0.0, phi_r, steps)?;
        response.project(basis, loads)?;
        let delta = -response.w_at_centre();
        let arg = (1.0 - delta / r).clamp(-1.0, 1.0);
        Ok((phi_r - acos(arg), delta))
    };
    let lo = 1e-6;
    let hi = FRAC_PI_2 - 1e-6;
    let mut bracket = None;
    if let Some(h) = hint.filter(|h| h.fz_n > 0.0 && h.phi_r > lo && h.phi_r < hi) {
        let ratio = fz / h.fz_n;
        let guess = h.phi_r * libm::pow(ratio, 0.45);
        let w = 0.01 + 0.1 * libm::log(ratio).abs();
        let (a, b) = ((guess * (1.0 - w)).max(lo), (guess * (1.0 + w)).min(hi));
        if a < b {
            let (fa, _) = f(a)?;
            if fa < 0.0 {
                let (fb, _) = f(b)?;
                if fb > 0.0 {
                    bracket = Some((a, b, fa, fb));
                }
            }
        }
    }
    let (a, b, fa, fb) = match bracket {
        Some(br) => br,
        None => {
            let (flo, _) = f(lo)?;
            let (fhi, _) = f(hi)?;
            if flo >= 0.0 {
                return Err(Error::PatchNotFound {
                    fz_n: fz,
                    reason: "the load is too small to open a patch of 1e-6 rad",
                });
            }
            if fhi <= 0.0 {
                return Err(Error::PatchNotFound {
                    fz_n: fz,
                    reason: "the load is too large: the patch would reach pi/2",
                });
            }
            (lo, hi, flo, fhi)
        }
    };
    let (root, iterations) = brent(
        &mut |x| f(x).map(|v| v.0),
        a,
        b,
        fa,
        fb,
        PATCH_XTOL_RAD,
        200,
    )?
    .ok_or(Error::PatchNotFound {
        fz_n: fz,
        reason: "the root finder did not converge in 200 iterations",
    })?;
    let (residual, delta) = f(root)?;
    Ok(GeometricPatch {
        phi_r: root,
        deflection_m: delta,
        residual_rad: residual,
        iterations,
    })
}

//! The self-consistent geometric contact patch and the root finder it uses.
//!
//! The paper takes the patch half-angle φ_r as known. flexring's default finds it from the
//! ring itself: the road cuts the undeformed circle at the computed centre deflection
//! (docs/corrections.md in the repository, "Geometric patch").

use crate::contact::Loads;
use crate::math::acos;
use crate::modes::ModalBasis;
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

/// Brent's root finder on a bracket `[a, b]` with `f(a) = fa`, `f(b) = fb` of opposite signs
/// (R. P. Brent, *Algorithms for Minimization without Derivatives*, 1973, ch. 4): inverse
/// quadratic interpolation, secant or bisection steps, to `xtol` \[x's unit\]. Returns the
/// root and the iterations, `None` when `max_iter` iterations do not converge; an error of
/// `f` is passed on, and a bracket that does not change sign is an error.
pub fn brent(
    f: &mut dyn FnMut(f64) -> Result<f64>,
    mut a: f64,
    mut b: f64,
    mut fa: f64,
    mut fb: f64,
    xtol: f64,
    max_iter: usize,
) -> Result<Option<(f64, usize)>> {
    if fa == 0.0 {
        return Ok(Some((a, 0)));
    }
    if fb == 0.0 {
        return Ok(Some((b, 0)));
    }
    if (fa > 0.0) == (fb > 0.0) || !fa.is_finite() || !fb.is_finite() {
        return Err(Error::InvalidChoice {
            name: "bracket",
            reason: "f(a) and f(b) must be finite and of opposite signs",
        });
    }
    let mut c = a;
    let mut fc = fa;
    let mut d = b - a;
    let mut e = d;
    for iter in 1..=max_iter {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Ok(Some((b, iter)));
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b)?;
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root(f: fn(f64) -> f64, a: f64, b: f64) -> (f64, usize) {
        brent(&mut |x| Ok(f(x)), a, b, f(a), f(b), 1e-15, 100)
            .unwrap()
            .unwrap()
    }

    /// Known roots: the Dottie number (cos x = x), the cube root of 2, and a root at a
    /// bracket end; a bracket without a sign change is refused.
    #[test]
    fn brent_finds_known_roots() {
        let (x, it) = root(|x| libm::cos(x) - x, 0.0, 1.0);
        assert!(
            (x - 0.739_085_133_215_160_6).abs() < 1e-15,
            "{x} after {it}"
        );
        assert!(it < 12, "{it} iterations");
        let (x, _) = root(|x| x * x * x - 2.0, 0.0, 2.0);
        assert!((x - 1.259_921_049_894_873_2).abs() < 1e-15, "{x}");
        assert_eq!(root(|x| x - 1.0, 1.0, 3.0), (1.0, 0));
        let e = brent(&mut |x| Ok(x * x + 1.0), -1.0, 1.0, 2.0, 2.0, 1e-12, 50);
        assert!(matches!(
            e,
            Err(Error::InvalidChoice {
                name: "bracket",
                ..
            })
        ));
        // A function that keeps its sign change but converges slowly runs out of iterations.
        let slow = brent(
            &mut |x| Ok(libm::cbrt(x)),
            -1.0,
            2.0,
            -1.0,
            libm::cbrt(2.0),
            1e-300,
            3,
        );
        assert_eq!(slow.unwrap(), None);
    }
}

//! The tread as a bonded elastic layer: what the unilateral contact needs of it.
//!
//! Between the belt and the road lies a tread of thickness `t_t` = H \[m\], Young's modulus
//! `e_t` = E \[Pa\] and Poisson's ratio `nu_t` = ν, bonded to the belt and pressed on the road
//! through a frictionless face. In the patch the belt is flattened, so the layer is taken as
//! flat, in plane strain (no strain across the tire's width), on a base that is the belt.
//! Its response to a road pressure `p(x) = P cos kx` is the solution of the Navier equations
//! in the layer with the base fixed and the face loaded (derived in docs/model.md, "The tread
//! layer"); with `κ = 3 − 4ν` and `s = 2kH`:
//!
//! ```text
//! compression      C(k) = (2(1−ν²)/(E k)) · 2(κ sinh s − s) / (2κ cosh s + s² + κ² + 1)   [m/Pa]
//! base traction    T(k) = 8(1−ν)(kH sinh kH + 2(1−ν) cosh kH) / (2κ cosh s + s² + κ² + 1)  [-]
//! ```
//!
//! - `C(0) = H(1+ν)(1−2ν)/((1−ν)E)`: a long wave compresses the layer as a confined column
//!   (3.8 times stiffer than `E/H` at ν = 0.45, which is why a Winkler bed of springs
//!   `E·b/H` makes the patch too long);
//! - `C(k) → 2(1−ν²)/(E k)` for `kH ≫ 1`: a short wave sees a half-space;
//! - `T(0) = 1` (the whole load reaches the belt), `T → 0` for `kH ≫ 1`: the layer spreads
//!   the load over a few thicknesses before the belt carries it.
//!
//! The layer also bends with the belt: with the belt's mid-surface inextensible, a fibre of
//! the layer at the distance y from it strains by `y·κ_b` (κ_b the change of curvature),
//! so the layer adds ([`bending_stiffness`])
//!
//! ```text
//! EI_t = E/(1−ν²) · b · ((h/2 + H)³ − (h/2)³) / 3        [N m²]
//! ```
//!
//! to the belt's EI (plane-strain modulus; the layer spans `h/2 ≤ y ≤ h/2 + H`). For
//! `h → 0` this is `E/(1−ν²)·b·H³/3`.
//!
//! Left out, to first order: the shear the bonded base carries to the belt (the face is
//! frictionless, so it is the layer's own Poisson constraint, antisymmetric about the patch
//! centre); the tread's mass; grooves (a void ratio would soften both C and EI_t; the
//! presets' 4 MPa is already an effective modulus over a grooved footprint).

/// `κ = 3 − 4ν`, the plane-strain Kolosov constant.
fn kolosov(nu: f64) -> f64 {
    3.0 - 4.0 * nu
}

/// Above this `s = 2kH` the hyperbolic functions are replaced by their exponential limits
/// (relative error below e⁻⁶⁰).
const LARGE: f64 = 60.0;

/// The layer's compression per unit pressure of the wave number `k` \[1/m\] ≥ 0, `C(k)`
/// \[m/Pa\] (module docs), for thickness `h_t` \[m\], modulus `e` \[Pa\], Poisson's ratio `nu`.
pub fn compliance(k: f64, h_t: f64, e: f64, nu: f64) -> f64 {
    let kap = kolosov(nu);
    if k * h_t < 1e-4 {
        // C(0) + O((kH)²): the confined column.
        return h_t * (1.0 + nu) * (1.0 - 2.0 * nu) / ((1.0 - nu) * e);
    }
    let s = 2.0 * k * h_t;
    let ratio = if s > LARGE {
        1.0
    } else {
        let (sh, ch) = (libm::sinh(s), libm::cosh(s));
        2.0 * (kap * sh - s) / (2.0 * kap * ch + s * s + kap * kap + 1.0)
    };
    2.0 * (1.0 - nu * nu) / (e * k) * ratio
}

/// The share of a road pressure of wave number `k` \[1/m\] that reaches the belt as normal
/// traction, `T(k)` \[-\] (module docs), for thickness `h_t` \[m\] and Poisson's ratio `nu`.
pub fn base_traction(k: f64, h_t: f64, nu: f64) -> f64 {
    let kap = kolosov(nu);
    let kh = k * h_t;
    let s = 2.0 * kh;
    if s > LARGE {
        // 8(1−ν)(kH + 2(1−ν)) e^{kH}/2 / (κ e^{2kH}) → 0.
        return 4.0 * (1.0 - nu) * (kh + 2.0 * (1.0 - nu)) * libm::exp(-kh) / kap;
    }
    8.0 * (1.0 - nu) * (kh * libm::sinh(kh) + 2.0 * (1.0 - nu) * libm::cosh(kh))
        / (2.0 * kap * libm::cosh(s) + s * s + kap * kap + 1.0)
}

/// The layer's bending stiffness about the belt's mid-surface, `EI_t` \[N m²\] (module docs):
/// width `b`, belt thickness `h`, layer thickness `h_t` \[m\], modulus `e` \[Pa\], Poisson's
/// ratio `nu`.
pub fn bending_stiffness(b: f64, h: f64, h_t: f64, e: f64, nu: f64) -> f64 {
    let (y0, y1) = (0.5 * h, 0.5 * h + h_t);
    e / (1.0 - nu * nu) * b * (y1 * y1 * y1 - y0 * y0 * y0) / 3.0
}

/// `sinc x = sin x / x`.
fn sinc(x: f64) -> f64 {
    if x.abs() < 1e-6 {
        1.0 - x * x / 6.0
    } else {
        libm::sin(x) / x
    }
}

/// The compression kernel of the layer on a grid of cells of width `dx` \[m\]: `out[m]`
/// \[m/Pa\] is the mean compression over cell m of a unit pressure \[Pa\] on cell 0 (the
/// Galerkin form: a pressure constant on each cell, the compression averaged over each
/// cell; symmetric, so `out[m]` serves ±m), m = 0..out.len().
///
/// ```text
/// κ(m) = (1/π) ∫₀^∞ C(k) · Δx · sinc²(kΔx/2) · cos(k m Δx) dk
/// ```
///
/// evaluated as the periodic sum over a flat layer of `period` cells (far longer than the
/// kernel's decay length, a few H), each DFT coefficient with its aliases up to ±`ALIASES`
/// periods (the terms fall as k⁻³). `scratch` holds `period` values; no allocation.
pub fn compression_kernel(
    dx: f64,
    h_t: f64,
    e: f64,
    nu: f64,
    out: &mut [f64],
    scratch: &mut [f64],
) {
    const ALIASES: i64 = 12;
    let period = scratch.len();
    let length = period as f64 * dx;
    // The cosine coefficients c_j = (Δx/L) Σ_l C(k) sinc²(kΔx/2), k = 2π(j + lP)/L.
    for (j, c) in scratch.iter_mut().enumerate() {
        let mut sum = 0.0;
        for l in -ALIASES..=ALIASES {
            let n = j as i64 + l * period as i64;
            let k = 2.0 * core::f64::consts::PI * (n.unsigned_abs() as f64) / length;
            let sc = sinc(0.5 * k * dx);
            sum += compliance(k, h_t, e, nu) * sc * sc;
        }
        *c = dx / length * sum;
    }
    // κ(m) = Σ_j c_j cos(2π j m / P): a direct cosine sum (the kernel is made once per
    // tread, O(P·len)), by a rotation recurrence per m.
    for (m, o) in out.iter_mut().enumerate() {
        let th = 2.0 * core::f64::consts::PI * m as f64 / period as f64;
        let (c1, s1) = (libm::cos(th), libm::sin(th));
        let (mut c, mut s) = (1.0, 0.0);
        let mut sum = 0.0;
        for (j, cj) in scratch.iter().enumerate() {
            sum += cj * c;
            // Re-anchor the rotation every 64 steps to keep its error at a few eps.
            if j % 64 == 63 {
                let a = th * (j + 1) as f64;
                c = libm::cos(a);
                s = libm::sin(a);
            } else {
                let cn = c * c1 - s * s1;
                s = s * c1 + c * s1;
                c = cn;
            }
        }
        *o = sum;
    }
}

/// The ring the unilateral contact loads: the belt of `params`, with, for the layer tread
/// ([`crate::Tread::Layer`]), the layer's [`bending_stiffness`] added to its EI. A Winkler
/// tread adds nothing (it is independent springs).
pub fn ring_params(params: &crate::Params) -> crate::Params {
    let mut p = *params;
    if let crate::Tread::Layer { e_t, nu_t, t_t } = params.tread() {
        p.ei += bending_stiffness(params.b, params.h, t_t, e_t, nu_t);
    }
    p
}

/// The radius of the tread's road face \[m\]: `R + h/2 + t_t` for the layer, `R` for a
/// Winkler tread (its springs have no thickness in the model).
pub fn face_radius(params: &crate::Params) -> f64 {
    match params.tread() {
        crate::Tread::Layer { t_t, .. } => params.radius + 0.5 * params.h + t_t,
        crate::Tread::Winkler(_) => params.radius,
    }
}

/// The share of each mode's load that reaches the belt through the layer,
/// `T(n/R_f)` for n = 0..=modes ([`base_traction`], `R_f` the [`face_radius`]: mode n is the
/// wave number n/R_f along the road face), kept for the tread it was made for (a change of
/// pressure or foundation does not make it again).
#[derive(Debug, Clone, Default)]
pub struct Spread {
    key: [f64; 3],
    factors: alloc::vec::Vec<f64>,
}

impl Spread {
    /// The factors for the layer `(t_t, nu_t)` on the face radius `rf` \[m\], modes
    /// `0..len` (made when the tread or the length changed; allocation-free at a fixed
    /// length).
    fn factors(&mut self, t_t: f64, nu_t: f64, rf: f64, len: usize) -> &[f64] {
        let key = [t_t, nu_t, rf];
        if key != self.key || self.factors.len() != len {
            self.factors.resize(len, 0.0);
            for (n, f) in self.factors.iter_mut().enumerate() {
                *f = base_traction(n as f64 / rf, t_t, nu_t);
            }
            self.key = key;
        }
        &self.factors
    }
}

/// The modal basis of the ring the road loads through the tread, for `params` at
/// `speed_kmh` (in place, allocation-free): [`ring_params`], and for the layer each mode's
/// compliance times the share of its load that reaches the belt ([`Spread`]).
pub fn set_ring_basis(
    basis: &mut crate::modes::ModalBasis,
    params: &crate::Params,
    speed_kmh: f64,
    spread: &mut Spread,
) -> crate::Result<()> {
    basis.set_params_at(&ring_params(params), speed_kmh)?;
    if let crate::Tread::Layer { t_t, nu_t, .. } = params.tread() {
        let f = spread.factors(t_t, nu_t, face_radius(params), basis.modes() + 1);
        basis.scale_compliance(|n| f[n]);
    }
    Ok(())
}

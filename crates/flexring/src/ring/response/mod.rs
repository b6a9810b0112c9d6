//! The ring's response to the contact loads: radial displacement w, tangential displacement
//! v and circumferential strain ε, eqs. (1), (2), (4), (15) and (16).
//!
//! Frames and signs: see the [crate docs](crate#frames-and-sign-conventions).
//!
//! ## The fast path
//! Eq. (15) is a triple sum over evaluation points j, load points i and modes n. Expanding
//! `cos(n(φ_0,i + γ_n − φ))` and `sin(…)` separates it into a projection of the loads onto the
//! modes, done once per load case in `O(N_φ · N_modes)` by [`ModalResponse::project`],
//!
//! ```text
//! v(φ) = Σ_n a_n cos nφ + b_n sin nφ
//! a_n  = Σ_i A_n1 Q_v,i cos n(φ_0,i + γ_n) + A_n2 Q_w,i sin n(φ_0,i + γ_n)
//! b_n  = Σ_i A_n1 Q_v,i sin n(φ_0,i + γ_n) − A_n2 Q_w,i cos n(φ_0,i + γ_n)
//! ```
//!
//! and an evaluation of the Fourier series, `O(N_points · N_modes)` at arbitrary angles
//! ([`ModalResponse::evaluate`]) or `O(N_points log N_points)` on a uniform grid
//! ([`GridEvaluator`], with `std`). The trigonometric functions of `nφ` come from rotation
//! recurrences, so a load case calls `libm` only a handful of times.

use crate::contact::Loads;
use crate::math::{cos, sin};
use crate::modes::ModalBasis;
use crate::{Error, Result};
use alloc::vec;
use alloc::vec::Vec;

#[cfg(feature = "std")]
mod grid;
mod kernel;

use kernel::{PB, chebyshev_sums};

/// The response at one angle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Point {
    /// Radial displacement w \[m\], positive outward.
    pub w: f64,
    /// Tangential displacement v \[m\], positive towards increasing φ.
    pub v: f64,
    /// Circumferential strain ε \[-\], positive in tension, at the requested offset y.
    pub strain: f64,
}

/// v, w and derivatives of w with respect to φ at one angle (see
/// [`ModalResponse::derivatives_at`]).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Derivatives {
    /// v \[m\].
    pub v: f64,
    /// w \[m\].
    pub w: f64,
    /// ∂w/∂φ \[m/rad\].
    pub dw: f64,
    /// ∂²w/∂φ² \[m/rad²\].
    pub d2w: f64,
    /// ∂³w/∂φ³ \[m/rad³\].
    pub d3w: f64,
}

/// The modal coefficients of one solved load case: `v(φ) = Σ a_n cos nφ + b_n sin nφ`.
///
/// From them, with `w = −∂v/∂φ` (eq. 1) and eq. (2):
///
/// ```text
/// w(φ) = Σ_n n (a_n sin nφ − b_n cos nφ)                       [m]
/// ε(φ) = −(y/R²)(w + ∂²w/∂φ²) = (y/R²) Σ_n (n³ − n)(a_n sin nφ − b_n cos nφ)   [-]
/// ```
///
/// with y \[m\] the offset from the mid-surface (outward) and R \[m\] the radius. This is
/// eq. (16) with the factor `n³ − n` of docs/corrections.md, C4; its overall sign is the one
/// that makes flattening stretch the inner liner (y < 0) in our outward-positive frame, the
/// opposite of the paper's printed sign, which counts loads and displacements inward. The
/// n = 1 mode (a rigid translation) gives no strain and n = 0 (a rigid rotation) neither w
/// nor strain.
#[derive(Debug, Clone)]
pub struct ModalResponse {
    radius: f64,
    a: Vec<f64>,
    b: Vec<f64>,
    // Derived per-mode weights: n·a_n, n·b_n, (n³−n)·a_n, (n³−n)·b_n.
    wa: Vec<f64>,
    wb: Vec<f64>,
    ea: Vec<f64>,
    eb: Vec<f64>,
    rows: Vec<f64>,
    sums: Vec<[f64; 4]>,
}

const LANES: usize = 4;

impl ModalResponse {
    /// A response for modes `0..=modes` and loads of up to `load_steps` points (the scratch
    /// of the projection is sized here, so [`ModalResponse::project`] does not allocate).
    pub fn new(basis: &ModalBasis, load_steps: usize) -> ModalResponse {
        let m = basis.modes() + 1;
        let p = crate::contact::padded_pairs(load_steps.max(1));
        ModalResponse {
            radius: basis.params().radius,
            a: vec![0.0; m],
            b: vec![0.0; m],
            wa: vec![0.0; m],
            wb: vec![0.0; m],
            ea: vec![0.0; m],
            eb: vec![0.0; m],
            rows: vec![0.0; 3 * p],
            sums: vec![[0.0; 4]; m],
        }
    }

    /// Highest mode number.
    pub fn modes(&self) -> usize {
        self.a.len() - 1
    }

    /// Ring radius R \[m\].
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The coefficients `(a_n, b_n)` \[m\], n = 0..=modes.
    pub fn coefficients(&self) -> (&[f64], &[f64]) {
        (&self.a, &self.b)
    }

    /// Projects `loads` onto the modes of `basis` (the load sums of eq. 15). Allocation-free.
    ///
    /// Cost: `(N_φ/2)·(N_modes+1)` multiply-adds for each of 4 load sums plus a rotation,
    /// using the even/odd folding of the symmetric load points.
    pub fn project(&mut self, basis: &ModalBasis, loads: &Loads) -> Result<()> {
        let m = basis.modes() + 1;
        if self.a.len() != m {
            return Err(Error::BufferLength {
                name: "modal coefficients",
                expected: m,
                got: self.a.len(),
            });
        }
        self.radius = basis.params().radius;
        let p = loads.pairs.div_ceil(PB) * PB;
        if 3 * p > self.rows.len() {
            return Err(Error::BufferLength {
                name: "projection scratch (load steps)",
                expected: 3 * p,
                got: self.rows.len(),
            });
        }
        let nb = p / PB;
        fn blocks(x: &[f64], p: usize) -> &[[f64; PB]] {
            x[..p].as_chunks::<PB>().0
        }
        let pc = blocks(&loads.pair_cos, p);
        let ps = blocks(&loads.pair_sin, p);
        let ew = blocks(&loads.even_w, p);
        let ow = blocks(&loads.odd_w, p);
        let ev = blocks(&loads.even_v, p);
        let ov = blocks(&loads.odd_v, p);
        // Rows of cos nφ_k and sin nφ_k, advanced over n by the Chebyshev recurrence
        // X_{n+1} = 2 cos φ_k · X_n − X_{n−1} (see `chebyshev_sums`).
        let (x2, rest) = self.rows.split_at_mut(p);
        let (prev, cur) = rest.split_at_mut(p);
        let x2 = &mut x2.as_chunks_mut::<PB>().0[..nb];
        let prev = &mut prev.as_chunks_mut::<PB>().0[..nb];
        let cur = &mut cur[..p].as_chunks_mut::<PB>().0[..nb];
        for b in 0..nb {
            for l in 0..PB {
                x2[b][l] = 2.0 * pc[b][l];
            }
        }
        let x2 = &*x2;
        let sums = &mut self.sums[..m];
        // Cosine rows start at n = 0 with cos 0 = 1 and the row n = −1, cos(−φ) = cos φ.
        let start_cos = |prev: &mut [[f64; PB]], cur: &mut [[f64; PB]]| {
            prev.copy_from_slice(pc);
            cur.fill([1.0; PB]);
        };
        if loads.has_tangential() {
            start_cos(prev, cur);
            chebyshev_sums(x2, prev, cur, [ev, ew], sums, 0);
            // Sine rows: sin 0 = 0, sin(−φ) = −sin φ.
            for b in 0..nb {
                for l in 0..PB {
                    prev[b][l] = -ps[b][l];
                }
            }
            cur.fill([0.0; PB]);
            chebyshev_sums(x2, prev, cur, [ov, ow], sums, 2);
            for (k, t) in sums.iter().enumerate() {
                let [cv, cw, sv, sw] = *t;
                let (a1c, a1s, a2c, a2s) = (basis.a1c[k], basis.a1s[k], basis.a2c[k], basis.a2s[k]);
                self.a[k] = a1c * cv - a1s * sv + a2c * sw + a2s * cw;
                self.b[k] = a1c * sv + a1s * cv - a2c * cw + a2s * sw;
            }
        } else {
            // Symmetric radial load only: Q_v = 0 and the odd part of Q_w is 0, so only
            // Cw = Σ Q_w cos nφ survives.
            start_cos(prev, cur);
            chebyshev_sums(x2, prev, cur, [ew], sums, 1);
            for (k, t) in sums.iter().enumerate() {
                let cw = t[1];
                self.a[k] = basis.a2s[k] * cw;
                self.b[k] = -basis.a2c[k] * cw;
            }
        }
        self.derive_weights();
        Ok(())
    }

    /// Scales mode n's coefficients by `f(n)` (a series with other weights from the same
    /// solve, e.g. the rotation `β = Σ (1 − n²)/R · P_n` as a "v"; the FFT kernel's, `std`).
    #[cfg_attr(not(feature = "std"), allow(dead_code))]
    pub(crate) fn scale_modes(&mut self, f: impl Fn(usize) -> f64) {
        for n in 0..self.a.len() {
            let s = f(n);
            self.a[n] *= s;
            self.b[n] *= s;
        }
        self.derive_weights();
    }

    fn derive_weights(&mut self) {
        for n in 0..self.a.len() {
            let nf = n as f64;
            let e = crate::modes::strain_factor(nf);
            self.wa[n] = nf * self.a[n];
            self.wb[n] = nf * self.b[n];
            self.ea[n] = e * self.a[n];
            self.eb[n] = e * self.b[n];
        }
    }

    /// w, v and the strain at offset `y` \[m\] at one angle `phi` \[rad\]. `O(N_modes)`.
    pub fn at(&self, phi: f64, y: f64) -> Point {
        let mut out = [Point::default(); 1];
        self.eval_block::<1>(&[phi], y, &mut out);
        out[0]
    }

    /// The radial displacement at the patch centre, `w(0) = −Σ_n n b_n` \[m\] (the series at
    /// φ = 0, where every sine is 0 and every cosine 1): the same number as
    /// `self.at(0.0, y).w`, summed in the same order, without the rotation. `O(N_modes)`.
    pub fn w_at_centre(&self) -> f64 {
        let mut w = 0.0;
        for wb in &self.wb {
            w -= wb;
        }
        w
    }

    /// v, w and the derivatives of w up to the third at one angle, summed term by term from
    /// the modal series (exact, `O(N_modes)`, for checks and slow paths): with
    /// `P_n = a_n cos nφ + b_n sin nφ` and `Q_n = a_n sin nφ − b_n cos nφ`,
    /// `v = Σ P_n`, `w = Σ n Q_n`, `∂w/∂φ = Σ n² P_n`, `∂²w/∂φ² = −Σ n³ Q_n`,
    /// `∂³w/∂φ³ = −Σ n⁴ P_n` (and `∂v/∂φ = −w` by eq. 1).
    pub fn derivatives_at(&self, phi: f64) -> Derivatives {
        let mut d = Derivatives::default();
        for n in 0..self.a.len() {
            let nf = n as f64;
            let (s, c) = (sin(nf * phi), cos(nf * phi));
            let p = self.a[n] * c + self.b[n] * s;
            let q = self.a[n] * s - self.b[n] * c;
            let n2 = nf * nf;
            d.v += p;
            d.w += nf * q;
            d.dw += n2 * p;
            d.d2w -= n2 * nf * q;
            d.d3w -= n2 * n2 * p;
        }
        d
    }

    /// w \[m\], v \[m\] and strain \[-\] at offset `y` \[m\] at the angles `phi` \[rad\], into
    /// the caller's buffers (each as long as `phi`). `O(N_points · N_modes)`, allocation-free.
    pub fn evaluate(
        &self,
        phi: &[f64],
        y: f64,
        w: &mut [f64],
        v: &mut [f64],
        strain: &mut [f64],
    ) -> Result<()> {
        check_len("w", phi.len(), w.len())?;
        check_len("v", phi.len(), v.len())?;
        check_len("strain", phi.len(), strain.len())?;
        if !(y.is_finite() && y.abs() < self.radius()) {
            return Err(Error::InvalidInput {
                name: "sensor_offset_m",
                value: y,
                reason: "the offset from the mid-surface must be finite and inside the ring",
            });
        }
        check_angles(phi)?;
        let mut block = [Point::default(); LANES];
        let mut start = 0;
        while start < phi.len() {
            let end = (start + LANES).min(phi.len());
            let mut angles = [0.0; LANES];
            angles[..end - start].copy_from_slice(&phi[start..end]);
            self.eval_block::<LANES>(&angles, y, &mut block);
            for (j, p) in block[..end - start].iter().enumerate() {
                w[start + j] = p.w;
                v[start + j] = p.v;
                strain[start + j] = p.strain;
            }
            start = end;
        }
        Ok(())
    }

    /// A real modal series at the angles `phi` \[rad\], into `out` (as long as `phi`):
    ///
    /// ```text
    /// u(φ) = c + Σ_n α_n P_n(φ) + γ_n Q_n(φ),  P_n = a_n cos nφ + b_n sin nφ,  Q_n = a_n sin nφ − b_n cos nφ
    /// ```
    ///
    /// with `weights(n) = (α_n, γ_n)` and the constant `c`. Every field of the ring is such a
    /// series (`v`: α = 1; `w`: γ = n; the sensor readings of
    /// [`crate::sensor::SensorKind::weights`]). `O(N_points · N_modes)`, allocation-free.
    pub fn evaluate_series(
        &self,
        phi: &[f64],
        weights: impl Fn(usize) -> (f64, f64),
        constant: f64,
        out: &mut [f64],
    ) -> Result<()> {
        check_len("series", phi.len(), out.len())?;
        check_angles(phi)?;
        let mut start = 0;
        while start < phi.len() {
            let end = (start + LANES).min(phi.len());
            let mut cp = [1.0; LANES];
            let mut sp = [0.0; LANES];
            for (l, p) in phi[start..end].iter().enumerate() {
                cp[l] = cos(*p);
                sp[l] = sin(*p);
            }
            let (mut c, mut s, mut u) = ([1.0; LANES], [0.0; LANES], [constant; LANES]);
            for n in 0..self.a.len() {
                let (al, ga) = weights(n);
                let (a, b) = (self.a[n], self.b[n]);
                let (kc, ks) = (al * a - ga * b, al * b + ga * a);
                for l in 0..LANES {
                    u[l] += kc * c[l] + ks * s[l];
                    let cn = c[l] * cp[l] - s[l] * sp[l];
                    s[l] = s[l] * cp[l] + c[l] * sp[l];
                    c[l] = cn;
                }
            }
            out[start..end].copy_from_slice(&u[..end - start]);
            start = end;
        }
        Ok(())
    }

    /// Sums the series for L angles at once (the lanes vectorise).
    fn eval_block<const L: usize>(&self, phi: &[f64; L], y: f64, out: &mut [Point; L]) {
        let mut cp = [0.0; L];
        let mut sp = [0.0; L];
        for l in 0..L {
            cp[l] = cos(phi[l]);
            sp[l] = sin(phi[l]);
        }
        let mut c = [1.0; L];
        let mut s = [0.0; L];
        let mut v = [0.0; L];
        let mut w = [0.0; L];
        let mut e = [0.0; L];
        for n in 0..self.a.len() {
            let (a, b) = (self.a[n], self.b[n]);
            let (wa, wb) = (self.wa[n], self.wb[n]);
            let (ea, eb) = (self.ea[n], self.eb[n]);
            for l in 0..L {
                v[l] += a * c[l] + b * s[l];
                w[l] += wa * s[l] - wb * c[l];
                e[l] += ea * s[l] - eb * c[l];
                let cn = c[l] * cp[l] - s[l] * sp[l];
                s[l] = s[l] * cp[l] + c[l] * sp[l];
                c[l] = cn;
            }
        }
        let k = y / (self.radius * self.radius);
        for l in 0..L {
            out[l] = Point {
                w: w[l],
                v: v[l],
                strain: k * e[l],
            };
        }
    }
}

/// Every angle finite.
fn check_angles(phi: &[f64]) -> Result<()> {
    match phi.iter().find(|p| !p.is_finite()) {
        Some(bad) => Err(Error::InvalidInput {
            name: "phi_rad",
            value: *bad,
            reason: "angles must be finite",
        }),
        None => Ok(()),
    }
}

fn check_len(name: &'static str, expected: usize, got: usize) -> Result<()> {
    if expected != got {
        return Err(Error::BufferLength {
            name,
            expected,
            got,
        });
    }
    Ok(())
}

/// The deformed ring in wheel-fixed x/z coordinates \[m\]:
/// `(x, z) = (R + w)·e_r + v·e_φ` with `e_r = (−sin φ, −cos φ)`, `e_φ = (−cos φ, sin φ)`
/// (see [frames](crate#frames-and-sign-conventions)). Writes into `x`, `z`.
pub fn deformed_shape(
    radius: f64,
    phi: &[f64],
    w: &[f64],
    v: &[f64],
    x: &mut [f64],
    z: &mut [f64],
) -> Result<()> {
    for (name, len) in [
        ("w", w.len()),
        ("v", v.len()),
        ("x", x.len()),
        ("z", z.len()),
    ] {
        check_len(name, phi.len(), len)?;
    }
    for j in 0..phi.len() {
        let (s, c) = (sin(phi[j]), cos(phi[j]));
        let r = radius + w[j];
        x[j] = -r * s - v[j] * c;
        z[j] = -r * c + v[j] * s;
    }
    Ok(())
}

/// The uniform grid of `n` angles over `[−π, π)` starting at −π: `φ_j = −π + 2πj/n` \[rad\].
pub fn uniform_grid(n: usize, out: &mut [f64]) -> Result<()> {
    check_len("grid", n, out.len())?;
    let step = 2.0 * core::f64::consts::PI / n as f64;
    for (j, o) in out.iter_mut().enumerate() {
        *o = -core::f64::consts::PI + step * j as f64;
    }
    Ok(())
}

#[cfg(feature = "std")]
pub use grid::GridEvaluator;

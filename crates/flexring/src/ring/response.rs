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
            let e = nf * nf * nf - nf;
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

const PB: usize = crate::contact::PAIR_BLOCK;

/// The load sums `Σ_k w_k X_n(φ_k)` for every mode n and each of the K weight rows, where the
/// rows X_n (cos nφ_k or sin nφ_k, both satisfy the same recurrence) start from `prev` = X_{−1}
/// and `cur` = X_0 and advance by the Chebyshev recurrence `X_{n+1} = x2 · X_n − X_{n−1}`,
/// `x2 = 2 cos φ_k`: 2 flops per entry, rounding error growing like n²·eps (1e-13 relative at
/// n = 30). Four modes per pass keep the rows in registers between them (the rows are loaded
/// and stored once per four modes) and give four independent sums per weight row, so the
/// adds do not wait on each other. The sum of weight row j goes to `out[n][first + j]`.
///
/// Dispatched at run time ([`crate::simd`]): the AVX2 build (`std::arch` intrinsics, fused
/// multiply-adds) when the CPU has AVX2 and FMA and dispatch is on, else the portable code
/// (SSE2 on x86-64, separate multiplications and additions). The two sum in the same order
/// and differ only by the fused roundings: 1e-15 of the coefficients' scale, checked to
/// 1e-12 on the reference test's 48 seeded cases (tests/simd.rs).
fn chebyshev_sums<const K: usize>(
    x2: &[[f64; PB]],
    prev: &mut [[f64; PB]],
    cur: &mut [[f64; PB]],
    weights: [&[[f64; PB]]; K],
    out: &mut [[f64; 4]],
    first: usize,
) {
    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    if crate::simd::avx2() {
        // SAFETY: the CPU has AVX2 and FMA (checked at run time by `simd::avx2`).
        unsafe { avx2::chebyshev_sums::<K>(x2, prev, cur, weights, out, first) };
        return;
    }
    chebyshev_sums_body::<K>(x2, prev, cur, weights, out, first);
}

/// Modes per pass of [`chebyshev_sums`].
const MODES_PER_PASS: usize = 4;

/// Writes the four sums of one pass (modes n..n+4, those below `out.len()`).
#[inline(always)]
fn store_pass<const K: usize>(
    out: &mut [[f64; 4]],
    n: usize,
    first: usize,
    sums: impl Fn(usize, usize) -> f64,
) {
    for q in 0..MODES_PER_PASS {
        if let Some(row) = out.get_mut(n + q) {
            for j in 0..K {
                row[first + j] = sums(q, j);
            }
        }
    }
}

/// The AVX2 build of [`chebyshev_sums_body`]: the same recurrence, products and sums in the
/// same order, with fused multiply-adds, four lanes per register.
#[cfg(all(feature = "std", target_arch = "x86_64"))]
mod avx2 {
    use super::{MODES_PER_PASS, PB, store_pass};
    use core::arch::x86_64::*;

    #[target_feature(enable = "avx2,fma")]
    pub(super) unsafe fn chebyshev_sums<const K: usize>(
        x2: &[[f64; PB]],
        prev: &mut [[f64; PB]],
        cur: &mut [[f64; PB]],
        weights: [&[[f64; PB]]; K],
        out: &mut [[f64; 4]],
        first: usize,
    ) {
        let nb = x2.len();
        let (prev, cur) = (&mut prev[..nb], &mut cur[..nb]);
        let weights = weights.map(|w| &w[..nb]);
        let m = out.len();
        let sum = |v: __m256d| {
            let mut x = [0.0; 4];
            // SAFETY: `x` holds four f64.
            unsafe { _mm256_storeu_pd(x.as_mut_ptr(), v) };
            (x[0] + x[1]) + (x[2] + x[3])
        };
        let mut n = 0;
        while n < m {
            let mut acc = [[_mm256_setzero_pd(); K]; MODES_PER_PASS];
            for b in 0..nb {
                // SAFETY: every pointer is to a [f64; 4] of the slices (b < nb).
                unsafe {
                    let r0 = _mm256_loadu_pd(cur[b].as_ptr());
                    let rm = _mm256_loadu_pd(prev[b].as_ptr());
                    let x = _mm256_loadu_pd(x2[b].as_ptr());
                    let r1 = _mm256_fmsub_pd(x, r0, rm);
                    let r2 = _mm256_fmsub_pd(x, r1, r0);
                    let r3 = _mm256_fmsub_pd(x, r2, r1);
                    let r4 = _mm256_fmsub_pd(x, r3, r2);
                    for j in 0..K {
                        let w = _mm256_loadu_pd(weights[j][b].as_ptr());
                        acc[0][j] = _mm256_fmadd_pd(w, r0, acc[0][j]);
                        acc[1][j] = _mm256_fmadd_pd(w, r1, acc[1][j]);
                        acc[2][j] = _mm256_fmadd_pd(w, r2, acc[2][j]);
                        acc[3][j] = _mm256_fmadd_pd(w, r3, acc[3][j]);
                    }
                    _mm256_storeu_pd(prev[b].as_mut_ptr(), r3);
                    _mm256_storeu_pd(cur[b].as_mut_ptr(), r4);
                }
            }
            store_pass::<K>(out, n, first, |q, j| sum(acc[q][j]));
            n += MODES_PER_PASS;
        }
    }
}

#[inline(always)]
fn chebyshev_sums_body<const K: usize>(
    x2: &[[f64; PB]],
    prev: &mut [[f64; PB]],
    cur: &mut [[f64; PB]],
    weights: [&[[f64; PB]]; K],
    out: &mut [[f64; 4]],
    first: usize,
) {
    let nb = x2.len();
    let (prev, cur) = (&mut prev[..nb], &mut cur[..nb]);
    let weights = weights.map(|w| &w[..nb]);
    let sum = |x: [f64; PB]| (x[0] + x[1]) + (x[2] + x[3]);
    let m = out.len();
    let mut n = 0;
    while n < m {
        let mut acc = [[[0.0f64; PB]; K]; MODES_PER_PASS];
        for b in 0..nb {
            let (r0, rm, x) = (cur[b], prev[b], x2[b]);
            let r1 = mul_sub(x, r0, rm);
            let r2 = mul_sub(x, r1, r0);
            let r3 = mul_sub(x, r2, r1);
            let r4 = mul_sub(x, r3, r2);
            for j in 0..K {
                let w = weights[j][b];
                acc[0][j] = mul_add(w, r0, acc[0][j]);
                acc[1][j] = mul_add(w, r1, acc[1][j]);
                acc[2][j] = mul_add(w, r2, acc[2][j]);
                acc[3][j] = mul_add(w, r3, acc[3][j]);
            }
            prev[b] = r3;
            cur[b] = r4;
        }
        store_pass::<K>(out, n, first, |q, j| sum(acc[q][j]));
        n += MODES_PER_PASS;
    }
}

/// `a·b − c` lane by lane (a multiply, then a subtraction: no fused rounding).
#[inline(always)]
fn mul_sub(a: [f64; PB], b: [f64; PB], c: [f64; PB]) -> [f64; PB] {
    core::array::from_fn(|l| a[l] * b[l] - c[l])
}

/// `a·b + c` lane by lane (no fused rounding).
#[inline(always)]
fn mul_add(a: [f64; PB], b: [f64; PB], c: [f64; PB]) -> [f64; PB] {
    core::array::from_fn(|l| a[l] * b[l] + c[l])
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

#[cfg(feature = "std")]
mod grid {
    use super::{ModalResponse, check_len};
    use crate::math::{cos, sin};
    use crate::{Error, Result};
    use alloc::sync::Arc;
    use alloc::vec;
    use alloc::vec::Vec;
    use realfft::{ComplexToReal, RealFftPlanner};
    use rustfft::num_complex::Complex64;
    use rustfft::{Fft, FftPlanner};

    /// Evaluates a [`ModalResponse`] on the uniform grid `φ_j = −π + 2πj/N` (see
    /// [`super::uniform_grid`]) by inverse FFTs. `O(N log N)` instead of `O(N · N_modes)`;
    /// allocation-free after [`GridEvaluator::new`], which plans the FFTs (RustFFT's planner).
    ///
    /// Each field u (v, w, ε) is a real series of modes 0..=M on N points. On an even grid
    /// with `4M < N` (the usual case: the reference case has M = 30 on N = 360), the even and
    /// the odd points are two grids of H = N/2 points on which the modes do not alias, and
    ///
    /// ```text
    /// u(φ_{2l}) + i·u(φ_{2l+1}) = Σ_k U_k (1 + i t_k) e^{2πi k l / H},   t_k = e^{2πi k / N}
    /// ```
    ///
    /// with U_k the field's spectrum on the N-point grid. So one complex inverse FFT of length
    /// H per field gives it, written in place in the caller's buffer (N reals are H complex
    /// numbers, even points in the real parts): 3·H = 1.5·N points of FFT, no real-FFT
    /// post-processing and no copy. Otherwise (N odd, or `4M ≥ N > 2M`), a complex FFT of
    /// length N gives `v + i·w` and a real one the strain. The series is exact on the grid
    /// when `N > 2M`; for coarser grids the evaluator falls back on the direct series
    /// ([`ModalResponse::evaluate`]).
    #[derive(Clone)]
    pub struct GridEvaluator {
        n: usize,
        phi: Vec<f64>,
        fft: Arc<dyn Fft<f64>>,
        c2r: Arc<dyn ComplexToReal<f64>>,
        buf: Vec<Complex64>,
        spectrum: Vec<Complex64>,
        scratch: Vec<Complex64>,
        real_scratch: Vec<Complex64>,
        halves: Option<Halves>,
    }

    /// The plan of the even/odd split: the FFT of length H = N/2 and, for k < H/2, the
    /// packing factors of bin k and bin −k with the grid's sign (−1)^k/2 folded in:
    /// `((−1)^k/2·(1 + i t_k), (−1)^k/2·(1 + i conj(t_k)))`, `t_k = e^{2πik/N}`.
    #[derive(Clone)]
    struct Halves {
        h: usize,
        fft: Arc<dyn Fft<f64>>,
        /// Per bin k, `[p.re, p.im, −p.im, p.re, q.re, q.im, q.im, −q.re]` of the factors p
        /// (bin k) and q (bin −k), laid out for two-lane products (see `Halves::field`).
        packing: Vec<[f64; 8]>,
        scratch: Vec<Complex64>,
    }

    impl core::fmt::Debug for GridEvaluator {
        fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
            f.debug_struct("GridEvaluator").field("n", &self.n).finish()
        }
    }

    /// `i·z`.
    #[inline(always)]
    fn times_i(z: Complex64) -> Complex64 {
        Complex64::new(-z.im, z.re)
    }

    /// The signs `(−1)^m / 2` of the grid's start at −π (`e^{imφ_j} = (−1)^m e^{2πimj/N}`)
    /// and of the two conjugate bins that carry each real mode.
    #[inline(always)]
    fn half_sign(m: usize) -> f64 {
        if m.is_multiple_of(2) { 0.5 } else { -0.5 }
    }

    /// N = 2H reals as H complex numbers (re = even index, im = odd index).
    fn as_complex(x: &mut [f64]) -> &mut [Complex64] {
        let h = x.len() / 2;
        // SAFETY: `Complex<f64>` is `#[repr(C)]` with two `f64` fields (size 16, alignment
        // 8, that of f64), so 2h contiguous f64 are h valid Complex64; the borrow of `x` is
        // held for the lifetime of the result.
        unsafe { core::slice::from_raw_parts_mut(x.as_mut_ptr().cast::<Complex64>(), h) }
    }

    impl Halves {
        /// The even/odd plan of an N-point grid, when N is even.
        fn new(n: usize, planner: &mut FftPlanner<f64>) -> Option<Halves> {
            if !n.is_multiple_of(2) || n < 4 {
                return None;
            }
            let h = n / 2;
            let fft = planner.plan_fft_inverse(h);
            let step = 2.0 * core::f64::consts::PI / n as f64;
            let packing = (0..h.div_ceil(2))
                .map(|k| {
                    let a = step * k as f64;
                    let t = Complex64::new(cos(a), sin(a));
                    let one = Complex64::new(1.0, 0.0);
                    let sign = half_sign(k);
                    let p = (one + times_i(t)) * sign;
                    let q = (one + times_i(t.conj())) * sign;
                    [p.re, p.im, -p.im, p.re, q.re, q.im, q.im, -q.re]
                })
                .collect();
            Some(Halves {
                h,
                scratch: vec![Complex64::new(0.0, 0.0); fft.get_inplace_scratch_len()],
                fft,
                packing,
            })
        }

        /// Whether modes 0..=`modes` fit (do not alias on H points: bins m and H − m apart).
        fn fits(&self, modes: usize) -> bool {
            2 * modes < self.h && modes < self.packing.len()
        }

        /// One real field into `out` (length N = 2H): its constant `dc` and its coefficient
        /// `coefficient(m)` = c_m of `Re(c_m e^{imφ})`, m = 1..=modes (the spectrum
        /// U_m = (−1)^m c_m/2 on bin m, its conjugate on bin −m), packed as `U (1 + i t)` and
        /// transformed in place.
        fn field(
            &mut self,
            modes: usize,
            dc: f64,
            coefficient: impl Fn(usize) -> Complex64,
            out: &mut [f64],
        ) {
            let h = self.h;
            let z = as_complex(out);
            // Bins 0..=M, the empty middle, and bins H − M..H (bin −m at H − m).
            let (low, rest) = z.split_at_mut(modes + 1);
            let (middle, high) = rest.split_at_mut(h - 2 * modes - 1);
            low[0] = Complex64::new(dc, dc);
            let bins = low[1..].iter_mut().zip(high.iter_mut().rev());
            // c·p and conj(c)·q as two-lane products: (c.re·[p.re, p.im] + c.im·[−p.im, p.re])
            // and (c.re·[q.re, q.im] + c.im·[q.im, −q.re]), the same operations as the complex
            // products.
            for (m, ((plus, minus), f)) in bins.zip(&self.packing[1..=modes]).enumerate() {
                let c = coefficient(m + 1);
                let lanes = |a: usize| {
                    let re = c.re * f[a] + c.im * f[a + 2];
                    let im = c.re * f[a + 1] + c.im * f[a + 3];
                    Complex64::new(re, im)
                };
                *plus = lanes(0);
                *minus = lanes(4);
            }
            middle.fill(Complex64::new(0.0, 0.0));
            self.fft.process_with_scratch(z, &mut self.scratch);
        }
    }

    /// The complex coefficients c_m of the fields, `u = Re Σ c_m e^{imφ}` (m ≥ 1): v is
    /// `Re((a − ib) e^{imφ})`, w is `Re((−m b − i m a) e^{imφ})`, ε is `k (m³ − m)·(…)`, with
    /// `k = y/R²`.
    fn v_coefficient(r: &ModalResponse, m: usize) -> Complex64 {
        Complex64::new(r.a[m], -r.b[m])
    }

    fn w_coefficient(r: &ModalResponse, m: usize) -> Complex64 {
        Complex64::new(-r.wb[m], -r.wa[m])
    }

    fn strain_coefficient(r: &ModalResponse, k: f64, m: usize) -> Complex64 {
        Complex64::new(-r.eb[m], -r.ea[m]) * k
    }

    /// The bin m of a field on the N-point grid: `(−1)^m c_m / 2` (the grid's start at −π
    /// and the two conjugate bins of a real mode).
    fn bin(c: Complex64, m: usize) -> Complex64 {
        c * half_sign(m)
    }

    impl GridEvaluator {
        /// Plans the evaluation on `n ≥ 1` uniform points.
        pub fn new(n: usize) -> Result<GridEvaluator> {
            if n == 0 || n > 10_000_000 {
                return Err(Error::InvalidInput {
                    name: "points",
                    value: n as f64,
                    reason: "number of points must be between 1 and 10000000",
                });
            }
            let mut planner = FftPlanner::<f64>::new();
            let fft = planner.plan_fft_inverse(n);
            let scratch = vec![Complex64::new(0.0, 0.0); fft.get_inplace_scratch_len()];
            let c2r = RealFftPlanner::<f64>::new().plan_fft_inverse(n);
            let mut phi = vec![0.0; n];
            super::uniform_grid(n, &mut phi)?;
            Ok(GridEvaluator {
                n,
                phi,
                fft,
                buf: vec![Complex64::new(0.0, 0.0); n],
                spectrum: c2r.make_input_vec(),
                real_scratch: c2r.make_scratch_vec(),
                c2r,
                scratch,
                halves: Halves::new(n, &mut planner),
            })
        }

        /// The grid angles \[rad\].
        pub fn phi(&self) -> &[f64] {
            &self.phi
        }

        /// Number of points.
        pub fn len(&self) -> usize {
            self.n
        }

        /// Always false: a grid has at least one point.
        pub fn is_empty(&self) -> bool {
            false
        }

        /// The even/odd plan, when the response's modes fit it.
        fn halves_for(&mut self, modes: usize) -> Option<&mut Halves> {
            self.halves.as_mut().filter(|h| h.fits(modes))
        }

        /// The strain \[-\] alone at offset `y` \[m\] on the grid (as [`GridEvaluator::evaluate`]'s
        /// strain: the same spectrum, the same FFT), into `strain` (length N).
        /// Allocation-free.
        pub fn evaluate_strain(
            &mut self,
            response: &ModalResponse,
            y: f64,
            strain: &mut [f64],
        ) -> Result<()> {
            check_len("strain", self.n, strain.len())?;
            let modes = response.modes();
            let k = y / (response.radius * response.radius);
            if 2 * modes >= self.n {
                return response.evaluate_series(
                    &self.phi,
                    |n| {
                        let nf = n as f64;
                        (0.0, k * (nf * nf * nf - nf))
                    },
                    0.0,
                    strain,
                );
            }
            if let Some(hv) = self.halves_for(modes) {
                hv.field(modes, 0.0, |m| strain_coefficient(response, k, m), strain);
                return Ok(());
            }
            self.real_strain(response, k, modes, strain)
        }

        /// The strain by the real inverse FFT of length N (the half spectrum `X_m`, m ≤ N/2,
        /// with `X_{N−m} = conj(X_m)` implied).
        fn real_strain(
            &mut self,
            response: &ModalResponse,
            k: f64,
            modes: usize,
            strain: &mut [f64],
        ) -> Result<()> {
            self.spectrum.fill(Complex64::new(0.0, 0.0));
            for m in 1..=modes {
                self.spectrum[m] = bin(strain_coefficient(response, k, m), m);
            }
            self.c2r
                .process_with_scratch(&mut self.spectrum, strain, &mut self.real_scratch)
                .map_err(|_| Error::BufferLength {
                    name: "strain",
                    expected: self.n,
                    got: strain.len(),
                })
        }

        /// w \[m\], v \[m\] and strain \[-\] at offset `y` \[m\] on the grid, into the caller's
        /// buffers (each of length N).
        pub fn evaluate(
            &mut self,
            response: &ModalResponse,
            y: f64,
            w: &mut [f64],
            v: &mut [f64],
            strain: &mut [f64],
        ) -> Result<()> {
            check_len("w", self.n, w.len())?;
            check_len("v", self.n, v.len())?;
            check_len("strain", self.n, strain.len())?;
            let modes = response.modes();
            if 2 * modes >= self.n {
                return response.evaluate(&self.phi, y, w, v, strain);
            }
            let k = y / (response.radius * response.radius);
            if let Some(hv) = self.halves_for(modes) {
                hv.field(modes, response.a[0], |m| v_coefficient(response, m), v);
                hv.field(modes, 0.0, |m| w_coefficient(response, m), w);
                hv.field(modes, 0.0, |m| strain_coefficient(response, k, m), strain);
                return Ok(());
            }
            // One complex series v + i·w: bin m carries V_m + i·W_m, bin −m conj(V_m) + i·conj(W_m).
            let n = self.n;
            self.buf.fill(Complex64::new(0.0, 0.0));
            self.buf[0] = Complex64::new(response.a[0], 0.0);
            for m in 1..=modes {
                let cv = bin(v_coefficient(response, m), m);
                let cw = bin(w_coefficient(response, m), m);
                self.buf[m] = cv + times_i(cw);
                self.buf[n - m] = cv.conj() + times_i(cw.conj());
            }
            self.fft
                .process_with_scratch(&mut self.buf, &mut self.scratch);
            self.real_strain(response, k, modes, strain)?;
            for ((b, v), w) in self.buf.iter().zip(v.iter_mut()).zip(w.iter_mut()) {
                *v = b.re;
                *w = b.im;
            }
            Ok(())
        }
    }
}

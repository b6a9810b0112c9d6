//! The FFT evaluator of a modal response on a uniform grid (std only): a real FFT planned
//! once per grid size.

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
                    (0.0, k * crate::modes::strain_factor(nf))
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

//! The harmonics of samples uniform in angle, by Goertzel's recurrence: what the in-plane
//! estimator's measured coefficients, the lateral estimator's and the lateral ring's
//! projection of its patch share.
//!
//! ```text
//! X_n = Σ_{j<N} x_j e^{−inφ_j},   φ_j = φ₀ + jΔ
//!     = e^{−in(φ₀ + Δ(N−1))} (s_{N−1} − e^{−inΔ} s_{N−2}),
//! s_j = x_j + 2cos(nΔ) s_{j−1} − s_{j−2},   s_{−1} = s_{−2} = 0
//! ```
//!
//! Three flops per sample and harmonic, with no sine or cosine per sample; the harmonics are
//! the lanes of the inner loop (eight at a time), so it vectorises on any target. Its
//! rounding grows as `N ε / sin(nΔ)` (Goertzel's), some 1e-11 of the signal's scale for a
//! revolution of 1000 samples, far below any sensor's noise.

use crate::math::{cos, sin};

/// The harmonics a pass of the samples computes at once.
const LANES: usize = 8;

/// `out[n] = Σ_j x_j e^{−in(φ₀ + jΔ)}` for `n = 0..out.len()`, as (re, im); `x = values`,
/// `φ₀ = phi0` \[rad\], `Δ = dphi` \[rad\]. Allocation-free.
pub fn uniform_dft(values: &[f64], phi0: f64, dphi: f64, out: &mut [(f64, f64)]) {
    uniform_dft_each(values, phi0, dphi, out.len(), |n, x| out[n] = x);
}

/// [`uniform_dft`] for `n = 0..count`, each harmonic handed to `put(n, X_n)`.
pub fn uniform_dft_each(
    values: &[f64],
    phi0: f64,
    dphi: f64,
    count: usize,
    mut put: impl FnMut(usize, (f64, f64)),
) {
    let last = values.len().saturating_sub(1) as f64;
    let mut base = 0;
    while base < count {
        let (mut cw, mut c2) = ([0.0; LANES], [0.0; LANES]);
        for l in 0..LANES {
            cw[l] = cos((base + l) as f64 * dphi);
            c2[l] = 2.0 * cw[l];
        }
        let (mut s1, mut s2) = ([0.0; LANES], [0.0; LANES]);
        for &v in values {
            for l in 0..LANES {
                let s0 = v + c2[l] * s1[l] - s2[l];
                s2[l] = s1[l];
                s1[l] = s0;
            }
        }
        for l in 0..LANES.min(count - base) {
            let n = (base + l) as f64;
            let w = n * dphi;
            let (xr, xi) = (s1[l] - cw[l] * s2[l], sin(w) * s2[l]);
            let ph = -n * (phi0 + dphi * last);
            let (c, s) = (cos(ph), sin(ph));
            put(base + l, (xr * c - xi * s, xr * s + xi * c));
        }
        base += LANES;
    }
}

/// Whether `phi` is uniform: `φ_j = φ₀ + jΔ` within `tolerance` \[rad\] each, with `Δ` from
/// its ends; `Some(Δ)` if so (and at least two points).
pub fn uniform_step(phi: &[f64], tolerance: f64) -> Option<f64> {
    let m = phi.len();
    if m < 2 {
        return None;
    }
    let dphi = (phi[m - 1] - phi[0]) / (m - 1) as f64;
    phi.iter()
        .enumerate()
        .all(|(j, p)| (p - (phi[0] + j as f64 * dphi)).abs() <= tolerance)
        .then_some(dphi)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The recurrence is the direct sum.
    #[test]
    fn it_is_the_direct_sum() {
        let n = 257;
        let (phi0, dphi) = (-0.7, 2.0 * core::f64::consts::PI / n as f64);
        let x: alloc::vec::Vec<f64> = (0..n)
            .map(|j| libm::sin(0.37 * j as f64) + 0.1 * (j % 7) as f64)
            .collect();
        let mut out = [(0.0, 0.0); 19];
        uniform_dft(&x, phi0, dphi, &mut out);
        for (k, o) in out.iter().enumerate() {
            let (mut re, mut im) = (0.0, 0.0);
            for (j, v) in x.iter().enumerate() {
                let p = -(k as f64) * (phi0 + j as f64 * dphi);
                re += v * libm::cos(p);
                im += v * libm::sin(p);
            }
            assert!(
                (o.0 - re).abs() < 1e-10 && (o.1 - im).abs() < 1e-10,
                "{k}: {o:?} {re} {im}"
            );
        }
    }
}

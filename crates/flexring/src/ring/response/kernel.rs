//! The load sums of the modal projection: the Chebyshev recurrence over the modes, with its
//! AVX2 build dispatched at run time.

pub(super) const PB: usize = crate::contact::PAIR_BLOCK;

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
pub(super) fn chebyshev_sums<const K: usize>(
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

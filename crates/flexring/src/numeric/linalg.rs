//! Small dense linear algebra for the contact and inverse solvers. Nothing here allocates:
//! every routine works in buffers the caller made once.
//!
//! - [`Qr`]: Householder QR of an m×n matrix (m ≥ n), least squares `min ‖A x − b‖` and the
//!   unscaled covariance `(AᵀA)⁻¹ = R⁻¹R⁻ᵀ`, without forming `AᵀA` (which squares the
//!   condition number and loses half the digits where parameters correlate).
//! - [`cholesky_solve`], [`spd_inverse`]: for symmetric positive definite systems.
//! - [`lu_factor`], [`lu_solve`]: Gaussian elimination with partial pivoting, for general
//!   square systems (the unilateral contact's active set).
//! - [`invert3`], [`solve3`]: the 3×3 inverse by cofactors, for the estimator.

use crate::math::sqrt;

/// A Householder QR factorisation `A = Q R` of an m×n matrix, m ≥ n, stored column-major in
/// a buffer of at least m·n values (overwritten by the Householder vectors and R's upper
/// triangle), with R's diagonal in `rdiag` (n values).
///
/// Householder (1958); the algorithm of Golub & Van Loan, *Matrix Computations*, 4th ed.,
/// §5.2.2: each column k is reflected onto `−sgn(a_kk)‖a_k‖ e_k`, which is backward stable.
#[derive(Debug)]
pub struct Qr<'a> {
    a: &'a mut [f64],
    rdiag: &'a mut [f64],
    m: usize,
    n: usize,
}

impl<'a> Qr<'a> {
    /// Factorises the m×n column-major matrix in `a` in place. `rdiag` holds n values.
    /// Returns None when the buffers are too short or m < n.
    pub fn new(a: &'a mut [f64], rdiag: &'a mut [f64], m: usize, n: usize) -> Option<Qr<'a>> {
        if m < n || a.len() < m * n || rdiag.len() < n {
            return None;
        }
        for k in 0..n {
            let (done, rest) = a.split_at_mut(k * m + m);
            let col = &mut done[k * m..];
            let norm = sqrt(col[k..].iter().map(|x| x * x).sum());
            if norm == 0.0 {
                rdiag[k] = 0.0;
                continue;
            }
            let alpha = if col[k] > 0.0 { -norm } else { norm };
            col[k] -= alpha;
            let vtv: f64 = col[k..].iter().map(|x| x * x).sum();
            rdiag[k] = alpha;
            // Reflect the later columns: a_j −= 2 v (vᵀa_j)/(vᵀv).
            for j in 0..n - k - 1 {
                let cj = &mut rest[j * m..j * m + m];
                let dot: f64 = col[k..].iter().zip(&cj[k..]).map(|(v, x)| v * x).sum();
                let f = 2.0 * dot / vtv;
                for (x, v) in cj[k..].iter_mut().zip(&col[k..]) {
                    *x -= f * v;
                }
            }
        }
        Some(Qr {
            a: &mut a[..m * n],
            rdiag: &mut rdiag[..n],
            m,
            n,
        })
    }

    /// The magnitudes of R's diagonal: the rank test of [`Qr::is_full_rank`].
    pub fn r_diagonal(&self) -> &[f64] {
        self.rdiag
    }

    /// Whether every `|r_kk|` exceeds `rtol · max |r_jj|`.
    pub fn is_full_rank(&self, rtol: f64) -> bool {
        let max = self.rdiag.iter().fold(0.0f64, |m, r| m.max(r.abs()));
        max > 0.0 && self.rdiag.iter().all(|r| r.abs() > rtol * max)
    }

    /// Replaces `b` (m values) by `Qᵀb`.
    pub fn apply_qt(&self, b: &mut [f64]) {
        let m = self.m;
        for k in 0..self.n {
            let v = &self.a[k * m + k..k * m + m];
            let vtv: f64 = v.iter().map(|x| x * x).sum();
            if vtv == 0.0 {
                continue;
            }
            let dot: f64 = v.iter().zip(&b[k..]).map(|(v, x)| v * x).sum();
            let f = 2.0 * dot / vtv;
            for (x, vi) in b[k..m].iter_mut().zip(v) {
                *x -= f * vi;
            }
        }
    }

    fn r(&self, i: usize, j: usize) -> f64 {
        if i == j {
            self.rdiag[i]
        } else {
            self.a[j * self.m + i]
        }
    }

    /// Solves the least-squares problem `min ‖A x − b‖`: `b` (m values) is overwritten by
    /// `Qᵀb` and the solution goes into `x` (n values). Returns false when R is singular.
    pub fn solve_least_squares(&self, b: &mut [f64], x: &mut [f64]) -> bool {
        self.apply_qt(b);
        for i in (0..self.n).rev() {
            let s = b[i] - (i + 1..self.n).map(|j| self.r(i, j) * x[j]).sum::<f64>();
            let d = self.rdiag[i];
            if d == 0.0 || !d.is_finite() {
                return false;
            }
            x[i] = s / d;
        }
        true
    }

    /// The unscaled covariance `(AᵀA)⁻¹ = R⁻¹R⁻ᵀ` into `out` (n×n, row-major), using `work`
    /// (n×n) for R⁻¹. Returns false when R is singular.
    pub fn inverse_gram(&self, out: &mut [f64], work: &mut [f64]) -> bool {
        let n = self.n;
        if out.len() < n * n || work.len() < n * n {
            return false;
        }
        // R⁻¹ (upper triangular), column by column: R x = e_c.
        let rinv = &mut work[..n * n];
        rinv.fill(0.0);
        for c in 0..n {
            for i in (0..=c).rev() {
                let mut s = if i == c { 1.0 } else { 0.0 };
                for j in i + 1..=c {
                    s -= self.r(i, j) * rinv[j * n + c];
                }
                let d = self.rdiag[i];
                if d == 0.0 || !d.is_finite() {
                    return false;
                }
                rinv[i * n + c] = s / d;
            }
        }
        for i in 0..n {
            for j in 0..n {
                let lo = i.max(j);
                out[i * n + j] = (lo..n).map(|k| rinv[i * n + k] * rinv[j * n + k]).sum();
            }
        }
        true
    }
}

/// Solves `A x = b` for a symmetric positive definite A (n×n, row-major) by Cholesky, in
/// place: A is overwritten by its factor and b by x. Returns false when A is not positive
/// definite.
pub fn cholesky_solve(a: &mut [f64], b: &mut [f64], n: usize) -> bool {
    if a.len() < n * n || b.len() < n {
        return false;
    }
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k];
        }
        if d <= 0.0 || !d.is_finite() {
            return false;
        }
        let d = sqrt(d);
        a[j * n + j] = d;
        for i in j + 1..n {
            let mut s = a[i * n + j];
            for k in 0..j {
                s -= a[i * n + k] * a[j * n + k];
            }
            a[i * n + j] = s / d;
        }
    }
    for i in 0..n {
        let mut s = b[i];
        for k in 0..i {
            s -= a[i * n + k] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= a[k * n + i] * b[k];
        }
        b[i] = s / a[i * n + i];
    }
    true
}

/// The inverse of a symmetric positive definite matrix `a` (n×n, row-major) into `out`, by n
/// Cholesky solves in `work` (n·n + n values). Returns false when `a` is not positive
/// definite.
pub fn spd_inverse(a: &[f64], n: usize, out: &mut [f64], work: &mut [f64]) -> bool {
    if a.len() < n * n || out.len() < n * n || work.len() < n * n + n {
        return false;
    }
    let (m, e) = work.split_at_mut(n * n);
    for c in 0..n {
        m.copy_from_slice(&a[..n * n]);
        e[..n].fill(0.0);
        e[c] = 1.0;
        if !cholesky_solve(m, e, n) {
            return false;
        }
        for r in 0..n {
            out[r * n + c] = e[r];
        }
    }
    true
}

/// LU factorisation with partial pivoting of the n×n row-major matrix `a`, in place
/// (`PA = LU`, L unit lower triangular below the diagonal, U on and above it), the row
/// permutation in `perm` (n values). Returns false when a pivot is below `rtol` times the
/// largest entry of `a` (singular to working precision). Golub & Van Loan, §3.4.
pub fn lu_factor(a: &mut [f64], n: usize, perm: &mut [usize], rtol: f64) -> bool {
    if a.len() < n * n || perm.len() < n {
        return false;
    }
    let scale = a[..n * n].iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if scale == 0.0 || !scale.is_finite() {
        return false;
    }
    for (i, p) in perm.iter_mut().enumerate().take(n) {
        *p = i;
    }
    for k in 0..n {
        let (mut piv, mut best) = (k, a[k * n + k].abs());
        for i in k + 1..n {
            let v = a[i * n + k].abs();
            if v > best {
                piv = i;
                best = v;
            }
        }
        if best <= rtol * scale {
            return false;
        }
        if piv != k {
            for j in 0..n {
                a.swap(k * n + j, piv * n + j);
            }
            perm.swap(k, piv);
        }
        let d = a[k * n + k];
        let (top, bottom) = a.split_at_mut((k + 1) * n);
        let row_k = &top[k * n..];
        for row in bottom.chunks_exact_mut(n).take(n - k - 1) {
            let f = row[k] / d;
            row[k] = f;
            if f != 0.0 {
                for (x, u) in row[k + 1..n].iter_mut().zip(&row_k[k + 1..n]) {
                    *x -= f * u;
                }
            }
        }
    }
    true
}

/// Solves `A x = b` with the factors of [`lu_factor`]: `b` (n values) is overwritten by x.
/// `work` holds n values.
pub fn lu_solve(lu: &[f64], n: usize, perm: &[usize], b: &mut [f64], work: &mut [f64]) {
    let y = &mut work[..n];
    for i in 0..n {
        y[i] = b[perm[i]];
    }
    for i in 0..n {
        let s: f64 = (0..i).map(|j| lu[i * n + j] * y[j]).sum();
        y[i] -= s;
    }
    for i in (0..n).rev() {
        let s: f64 = (i + 1..n).map(|j| lu[i * n + j] * y[j]).sum();
        y[i] = (y[i] - s) / lu[i * n + i];
    }
    b[..n].copy_from_slice(y);
}

/// The inverse of a 3×3 matrix by cofactors; None when it is singular or not finite.
pub fn invert3(m: [[f64; 3]; 3]) -> Option<[[f64; 3]; 3]> {
    let c00 = m[1][1] * m[2][2] - m[1][2] * m[2][1];
    let c01 = m[1][2] * m[2][0] - m[1][0] * m[2][2];
    let c02 = m[1][0] * m[2][1] - m[1][1] * m[2][0];
    let det = m[0][0] * c00 + m[0][1] * c01 + m[0][2] * c02;
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let inv_det = 1.0 / det;
    Some([
        [
            c00 * inv_det,
            (m[0][2] * m[2][1] - m[0][1] * m[2][2]) * inv_det,
            (m[0][1] * m[1][2] - m[0][2] * m[1][1]) * inv_det,
        ],
        [
            c01 * inv_det,
            (m[0][0] * m[2][2] - m[0][2] * m[2][0]) * inv_det,
            (m[0][2] * m[1][0] - m[0][0] * m[1][2]) * inv_det,
        ],
        [
            c02 * inv_det,
            (m[0][1] * m[2][0] - m[0][0] * m[2][1]) * inv_det,
            (m[0][0] * m[1][1] - m[0][1] * m[1][0]) * inv_det,
        ],
    ])
}

/// Solves the 3×3 system `a x = b` by [`invert3`].
pub fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let inv = invert3(a)?;
    Some(core::array::from_fn(|i| {
        inv[i][0] * b[0] + inv[i][1] * b[1] + inv[i][2] * b[2]
    }))
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)] // matrix tests read best with explicit indices
mod tests {
    use super::*;
    use alloc::vec;

    /// A 5×3 least-squares problem with a known solution: QR equals the normal equations on
    /// a well-conditioned matrix, and the residual is orthogonal to the columns.
    #[test]
    fn qr_least_squares_matches_normal_equations() {
        let rows = [
            [1.0, 2.0, 0.5],
            [0.3, -1.0, 2.0],
            [4.0, 0.1, -0.7],
            [-2.0, 1.5, 1.1],
            [0.9, 0.9, 0.9],
        ];
        let b0 = [1.0, -2.0, 0.5, 3.0, 0.25];
        let (m, n) = (5, 3);
        let mut a = vec![0.0; m * n];
        for i in 0..m {
            for j in 0..n {
                a[j * m + i] = rows[i][j];
            }
        }
        let mut rdiag = [0.0; 3];
        let qr = Qr::new(&mut a, &mut rdiag, m, n).unwrap();
        assert!(qr.is_full_rank(1e-12));
        let mut b = b0;
        let mut x = [0.0; 3];
        assert!(qr.solve_least_squares(&mut b, &mut x));
        // Normal equations by Cholesky.
        let mut ata = [0.0; 9];
        let mut atb = [0.0; 3];
        for i in 0..m {
            for p in 0..n {
                atb[p] += rows[i][p] * b0[i];
                for q in 0..n {
                    ata[p * n + q] += rows[i][p] * rows[i][q];
                }
            }
        }
        let mut chol = ata;
        assert!(cholesky_solve(&mut chol, &mut atb, n));
        for k in 0..n {
            assert!((x[k] - atb[k]).abs() < 1e-13, "{x:?} vs {atb:?}");
        }
        // Residual ⟂ columns.
        for p in 0..n {
            let dot: f64 = (0..m)
                .map(|i| {
                    rows[i][p] * (rows[i].iter().zip(&x).map(|(a, x)| a * x).sum::<f64>() - b0[i])
                })
                .sum();
            assert!(dot.abs() < 1e-12);
        }
        // (AᵀA)⁻¹ from R equals the SPD inverse of AᵀA.
        let (mut cov, mut work) = ([0.0; 9], [0.0; 9]);
        assert!(qr.inverse_gram(&mut cov, &mut work));
        let (mut inv, mut w2) = ([0.0; 9], [0.0; 12]);
        assert!(spd_inverse(&ata, n, &mut inv, &mut w2));
        for k in 0..9 {
            assert!((cov[k] - inv[k]).abs() < 1e-12 * inv[k].abs().max(1.0));
        }
    }

    #[test]
    fn rank_deficiency_is_detected() {
        // Third column = first + second.
        let (m, n) = (4, 3);
        let cols = [[1.0, 2.0, 3.0, 4.0], [0.5, -1.0, 0.0, 2.0]];
        let mut a = vec![0.0; m * n];
        for i in 0..m {
            a[i] = cols[0][i];
            a[m + i] = cols[1][i];
            a[2 * m + i] = cols[0][i] + cols[1][i];
        }
        let mut rdiag = [0.0; 3];
        let qr = Qr::new(&mut a, &mut rdiag, m, n).unwrap();
        assert!(!qr.is_full_rank(1e-12));
    }

    #[test]
    fn cholesky_and_inverse_of_a_known_matrix() {
        // A = [[4, 2], [2, 3]], A⁻¹ = [[3, −2], [−2, 4]] / 8.
        let a = [4.0, 2.0, 2.0, 3.0];
        let mut f = a;
        let mut b = [2.0, 1.0];
        assert!(cholesky_solve(&mut f, &mut b, 2));
        assert!((b[0] - 0.5).abs() < 1e-15 && b[1].abs() < 1e-15);
        let (mut inv, mut work) = ([0.0; 4], [0.0; 6]);
        assert!(spd_inverse(&a, 2, &mut inv, &mut work));
        for (x, y) in inv.iter().zip([3.0 / 8.0, -0.25, -0.25, 0.5]) {
            assert!((x - y).abs() < 1e-15);
        }
        let mut neg = [1.0, 2.0, 2.0, 1.0];
        assert!(!cholesky_solve(&mut neg, &mut [1.0, 1.0], 2));
    }

    #[test]
    fn lu_solves_a_nonsymmetric_system_and_refuses_singular() {
        // A x = b with a pivot needed in the first column.
        let a0 = [0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, -1.0, 2.0];
        let x0 = [1.0, -2.0, 0.5];
        let mut b = [0.0; 3];
        for i in 0..3 {
            b[i] = (0..3).map(|j| a0[i * 3 + j] * x0[j]).sum();
        }
        let (mut a, mut perm, mut work) = (a0, [0usize; 3], [0.0; 3]);
        assert!(lu_factor(&mut a, 3, &mut perm, 1e-14));
        lu_solve(&a, 3, &perm, &mut b, &mut work);
        for k in 0..3 {
            assert!((b[k] - x0[k]).abs() < 1e-14, "{b:?}");
        }
        let mut s = [1.0, 2.0, 2.0, 4.0];
        assert!(!lu_factor(&mut s, 2, &mut perm, 1e-14));
    }

    #[test]
    fn invert3_inverts_and_refuses_singular() {
        let m = [[2.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 2.0]];
        let inv = invert3(m).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let p: f64 = (0..3).map(|k| m[i][k] * inv[k][j]).sum();
                assert!((p - if i == j { 1.0 } else { 0.0 }).abs() < 1e-15);
            }
        }
        let x = solve3(m, [1.0, 0.0, 1.0]).unwrap();
        assert!(x.iter().all(|v| (v - 1.0).abs() < 1e-15));
        assert!(invert3([[1.0, 2.0, 3.0], [2.0, 4.0, 6.0], [0.0, 1.0, 1.0]]).is_none());
    }
}

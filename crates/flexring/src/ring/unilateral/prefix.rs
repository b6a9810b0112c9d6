//! The fast path of the symmetric contact: the active set is the first m points of the half
//! grid from the centre, and its solution is found by one growing LU factorization.
//!
//! Without damping the normal problem is symmetric about φ = 0, and the points in contact
//! are one interval about it: on the positive half grid (point r at `(r + ½)Δφ`), a prefix
//! `r < m`. With `A` the folded kernel on the half grid (`A_rs = K(c+r, c+s) + K(c+r, c−1−s)`,
//! c = N/2, the mirror point's load added), the prefix system is
//!
//! ```text
//! A_m q = δ·1 + g,   Σ q = F/2        (q ≥ 0 on the prefix, penetration ≤ 0 beyond)
//! ```
//!
//! with `F = Fz/(R Δφ)`. Its solution is `q = δ x + y`, `x = A_m⁻¹ 1`, `y = A_m⁻¹ g`, and
//! `δ = (F/2 − 1ᵀy)/(1ᵀx)`. Neither x nor y depends on the load, and with `A_m = L U` (no
//! pivoting) every prefix's `1ᵀx = wᵀ(L⁻¹1)`, `1ᵀy = wᵀ(L⁻¹g)` (`w = U⁻ᵀ1`) and last
//! components `x_{m−1} = (L⁻¹1)_{m−1}/U_{m−1,m−1}` come out of the factorization as it
//! grows by one row and column (bordering, `O(m²)` a step). So:
//!
//! - the edge pressure `q_{m−1}(m) = δ_m x_{m−1} + y_{m−1}` of every prefix is `O(1)` once
//!   factored, and m is the prefix whose edge carries pressure while the next prefix's does
//!   not (a walk from the last solve's m: warm, a few steps);
//! - x, y (back substitution, `O(m²)`) and the penetration beyond the prefix (`O(N m)`)
//!   are kept for the m found, so that the next load with the same m costs `O(N)`;
//! - the factorization is kept across loads: it depends on the tire only.
//!
//! The result is checked against the conditions of the contact (every pressure ≥ 0 on the
//! prefix, no penetration beyond it, the same tolerances as the general solver). Where they
//! fail (a pressure that leaves the centre, a second interval) or a pivot of the LU without
//! pivoting is not positive, the caller falls back on the general active set.

use super::N;
use super::kernel::Kernel;

/// Points on the half grid.
const H: usize = N / 2;

/// The fast symmetric solver's state: the folded kernel, its growing factorization and the
/// solution vectors of the last prefix. Allocated once (some 470 kB).
///
/// Storage is laid out for the factorization's inner products and updates to run over
/// contiguous memory: the folded kernel column by column (made as the prefix reaches it),
/// L row by row, U column by column.
#[derive(Debug, Clone)]
pub(super) struct Prefix {
    /// The folded kernel on the half grid, column-major: `raw[s·H + r] = A_rs`; columns
    /// `0..built` are made.
    raw: alloc::vec::Vec<f64>,
    built: usize,
    /// The kernel's pieces for the columns still to make.
    g_w: alloc::vec::Vec<f64>,
    g_v: alloc::vec::Vec<f64>,
    tread: alloc::vec::Vec<f64>,
    cos: [f64; H],
    sin: [f64; H],
    load_per_q: [f64; H],
    /// L (unit lower, row-major: `l[i·H + k]`, k < i) and U (upper, column-major:
    /// `u[j·H + i]`, i ≤ j) of the leading `factored × factored` block.
    l: alloc::vec::Vec<f64>,
    u: alloc::vec::Vec<f64>,
    /// The working matrix of a block factorization (row-major).
    work: alloc::vec::Vec<f64>,
    factored: usize,
    /// A pivot of the LU was not positive at `factored`: no prefix beyond it.
    broken: bool,
    z1: [f64; H],
    zg: [f64; H],
    w: [f64; H],
    /// `1ᵀx`, `1ᵀy` of the prefix m at index m.
    sx: [f64; H + 1],
    sy: [f64; H + 1],
    /// `x_{m−1}`, `y_{m−1}` of the prefix m at index m.
    ex: [f64; H + 1],
    ey: [f64; H + 1],
    g: [f64; H],
    /// The prefix whose x, y, Ax, Ay are below (0: none).
    solved: usize,
    x: [f64; H],
    y: [f64; H],
    ax: [f64; H],
    ay: [f64; H],
    /// The prefix of the last solve (the warm start).
    pub last: usize,
}

/// `Σ a_k b_k` with eight running sums (so that the sum vectorises and its additions do not
/// wait on each other).
#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let n = a.len().min(b.len());
    let (a, b) = (&a[..n], &b[..n]);
    let mut s = [0.0f64; 8];
    let (ca, ra) = a.as_chunks::<8>();
    let (cb, rb) = b.as_chunks::<8>();
    for (x, y) in ca.iter().zip(cb) {
        for l in 0..8 {
            s[l] += x[l] * y[l];
        }
    }
    let mut t = ((s[0] + s[4]) + (s[1] + s[5])) + ((s[2] + s[6]) + (s[3] + s[7]));
    for (x, y) in ra.iter().zip(rb) {
        t += x * y;
    }
    t
}

/// Right-looking LU without pivoting of the leading `m × m` block of the row-major `w`
/// (stride H), in place; returns how many pivots were positive (`raw`'s diagonal sets the
/// scale of "positive"). Dispatched to an AVX2 build of the same operations (bit for bit the
/// portable result: no fused multiply-adds).
fn eliminate(w: &mut [f64], raw: &[f64], m: usize) -> usize {
    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    if crate::simd::avx2() {
        // SAFETY: the CPU has AVX2 (checked at run time).
        return unsafe { eliminate_avx2(w, raw, m) };
    }
    eliminate_portable(w, raw, m)
}

#[cfg(all(feature = "std", target_arch = "x86_64"))]
#[target_feature(enable = "avx2")]
unsafe fn eliminate_avx2(w: &mut [f64], raw: &[f64], m: usize) -> usize {
    eliminate_portable(w, raw, m)
}

#[inline(always)]
fn eliminate_portable(w: &mut [f64], raw: &[f64], m: usize) -> usize {
    for k in 0..m {
        let pivot = w[k * H + k];
        let positive = pivot > 1e-13 * raw[k * H + k].abs() && pivot.is_finite();
        if !positive {
            return k;
        }
        let (top, rest) = w.split_at_mut((k + 1) * H);
        let urow = &top[k * H + k + 1..k * H + m];
        let rows = m - k - 1;
        // Two rows at a time: each load of the pivot row serves both.
        let mut i = 0;
        while i + 1 < rows {
            let (ra, rb) = rest[i * H..(i + 2) * H].split_at_mut(H);
            let (la, lb) = (ra[k] / pivot, rb[k] / pivot);
            ra[k] = la;
            rb[k] = lb;
            for ((a, b), u) in ra[k + 1..m]
                .iter_mut()
                .zip(rb[k + 1..m].iter_mut())
                .zip(urow)
            {
                *a -= la * u;
                *b -= lb * u;
            }
            i += 2;
        }
        if i < rows {
            let row = &mut rest[i * H..i * H + m];
            let l = row[k] / pivot;
            row[k] = l;
            for (a, u) in row[k + 1..m].iter_mut().zip(urow) {
                *a -= l * u;
            }
        }
    }
    m
}

/// What the fast path found.
#[derive(Debug, Clone, Copy)]
pub(super) struct PrefixSolution {
    /// Points of the half grid in contact.
    pub m: usize,
    /// Rim lowering \[m\].
    pub delta: f64,
    /// Steps of the walk over prefixes.
    pub steps: usize,
}

/// Why the fast path gives up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Fallback {
    /// The prefix reaches the end of the grid.
    GridEnd,
    /// The conditions of the contact fail on the prefix found, or the LU without pivoting
    /// broke down: the general solver decides.
    General,
}

impl Prefix {
    pub fn new() -> Prefix {
        Prefix {
            raw: alloc::vec![0.0; H * H],
            built: 0,
            g_w: alloc::vec![0.0; 2 * N - 1],
            g_v: alloc::vec![0.0; 2 * N - 1],
            tread: alloc::vec![0.0; N],
            cos: [0.0; H],
            sin: [0.0; H],
            load_per_q: [0.0; H],
            l: alloc::vec![0.0; H * H],
            u: alloc::vec![0.0; H * H],
            work: alloc::vec![0.0; H * H],
            factored: 0,
            broken: false,
            z1: [0.0; H],
            zg: [0.0; H],
            w: [0.0; H],
            sx: [0.0; H + 1],
            sy: [0.0; H + 1],
            ex: [0.0; H + 1],
            ey: [0.0; H + 1],
            g: [0.0; H],
            solved: 0,
            x: [0.0; H],
            y: [0.0; H],
            ax: [0.0; H],
            ay: [0.0; H],
            last: 0,
        }
    }

    /// Takes a new kernel (the tire changed): the factorization starts again.
    pub fn reset(&mut self, k: &Kernel) {
        let c = N / 2;
        self.g_w.copy_from_slice(&k.g_w);
        self.g_v.copy_from_slice(&k.g_v);
        self.tread.copy_from_slice(&k.tread);
        for r in 0..H {
            self.cos[r] = k.cos[c + r];
            self.sin[r] = k.sin[c + r];
            self.load_per_q[r] = k.load_per_q[c + r];
            self.g[r] = k.gap0[c + r];
        }
        self.built = 0;
        self.factored = 0;
        self.broken = false;
        self.solved = 0;
    }

    /// Makes column s of the folded kernel: for every row r,
    /// `A_rs = λ_s[(G_w(r−s) + G_w(r+s+1)) cos φ_r − (G_v(r−s) + G_v(r+s+1)) sin φ_r]
    /// + T(|r−s|) + T(r+s+1)` (the point s and its mirror −s−1, λ_s = Δφ/cos φ_s).
    fn build_column(&mut self, s: usize) {
        #[cfg(all(feature = "std", target_arch = "x86_64"))]
        if crate::simd::avx2() {
            // SAFETY: the CPU has AVX2 (checked at run time).
            return unsafe { self.build_column_avx2(s) };
        }
        self.build_column_portable(s);
    }

    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    #[target_feature(enable = "avx2")]
    unsafe fn build_column_avx2(&mut self, s: usize) {
        self.build_column_portable(s);
    }

    #[inline(always)]
    fn build_column_portable(&mut self, s: usize) {
        let lam = self.load_per_q[s];
        let col = &mut self.raw[s * H..(s + 1) * H];
        // G at r − s and r + s + 1 for r = 0..H: contiguous runs of the kernel arrays.
        let (d1, d2) = (N - 1 - s, N + s);
        let (gw1, gw2) = (&self.g_w[d1..d1 + H], &self.g_w[d2..d2 + H]);
        let (gv1, gv2) = (&self.g_v[d1..d1 + H], &self.g_v[d2..d2 + H]);
        let mirror = &self.tread[s + 1..s + 1 + H];
        for r in 0..H {
            col[r] = lam * ((gw1[r] + gw2[r]) * self.cos[r] - (gv1[r] + gv2[r]) * self.sin[r])
                + mirror[r];
        }
        // T(|r − s|): reversed below the diagonal, forward from it.
        for (c, t) in col[..s].iter_mut().zip(self.tread[1..=s].iter().rev()) {
            *c += t;
        }
        for (c, t) in col[s..].iter_mut().zip(&self.tread[..H - s]) {
            *c += t;
        }
    }

    /// `A_rs` of a built column.
    #[inline]
    fn a(&self, r: usize, s: usize) -> f64 {
        self.raw[s * H + r]
    }

    /// Factors one more row and column (bordering). False when the grid is used up or the
    /// pivot is not positive (then `broken`).
    fn extend(&mut self) -> bool {
        let m = self.factored;
        if m >= H || self.broken {
            return false;
        }
        while self.built <= m {
            self.build_column(self.built);
            self.built += 1;
        }
        // Column m of U: u_im = a_im − Σ_{k<i} l_ik u_km (row i of L · column m of U).
        for i in 0..m {
            let v = self.a(i, m) - dot(&self.l[i * H..i * H + i], &self.u[m * H..m * H + i]);
            self.u[m * H + i] = v;
        }
        // Row m of L: l_mj = (a_mj − Σ_{k<j} l_mk u_kj) / u_jj (row m of L · column j of U).
        for j in 0..m {
            let v = self.a(m, j) - dot(&self.l[m * H..m * H + j], &self.u[j * H..j * H + j]);
            self.l[m * H + j] = v / self.u[j * H + j];
        }
        let diag = self.a(m, m);
        let pivot = diag - dot(&self.l[m * H..m * H + m], &self.u[m * H..m * H + m]);
        let positive = pivot > 1e-13 * diag.abs() && pivot.is_finite();
        if !positive {
            self.broken = true;
            return false;
        }
        self.u[m * H + m] = pivot;
        let lrow = &self.l[m * H..m * H + m];
        let z1 = 1.0 - dot(lrow, &self.z1[..m]);
        let zg = self.g[m] - dot(lrow, &self.zg[..m]);
        // Uᵀw = 1: row m of Uᵀ is column m of U.
        let wv = 1.0 - dot(&self.u[m * H..m * H + m], &self.w[..m]);
        self.z1[m] = z1;
        self.zg[m] = zg;
        self.w[m] = wv / pivot;
        self.sx[m + 1] = self.sx[m] + self.w[m] * z1;
        self.sy[m + 1] = self.sy[m] + self.w[m] * zg;
        self.ex[m + 1] = z1 / pivot;
        self.ey[m + 1] = zg / pivot;
        self.factored = m + 1;
        true
    }

    /// Factors the leading `m × m` block anew, right-looking (row updates over contiguous
    /// memory: the fast way to factor many rows at once), then derives the prefix vectors.
    /// Stops at a pivot that is not positive (then `broken`).
    fn refactor(&mut self, m: usize) {
        let m = m.min(H);
        while self.built < m {
            self.build_column(self.built);
            self.built += 1;
        }
        let w = &mut self.work;
        for i in 0..m {
            for j in 0..m {
                w[i * H + j] = self.raw[j * H + i];
            }
        }
        let good = eliminate(w, &self.raw, m);
        if good < m {
            self.broken = true;
        }
        for i in 0..good {
            for k in 0..i {
                self.l[i * H + k] = w[i * H + k];
            }
            for j in i..good {
                self.u[j * H + i] = w[i * H + j];
            }
        }
        for i in 0..good {
            let lrow = &self.l[i * H..i * H + i];
            let pivot = self.u[i * H + i];
            let z1 = 1.0 - dot(lrow, &self.z1[..i]);
            let zg = self.g[i] - dot(lrow, &self.zg[..i]);
            let wv = 1.0 - dot(&self.u[i * H..i * H + i], &self.w[..i]);
            self.z1[i] = z1;
            self.zg[i] = zg;
            self.w[i] = wv / pivot;
            self.sx[i + 1] = self.sx[i] + self.w[i] * z1;
            self.sy[i + 1] = self.sy[i] + self.w[i] * zg;
            self.ex[i + 1] = z1 / pivot;
            self.ey[i + 1] = zg / pivot;
        }
        self.factored = good;
        self.solved = 0;
    }

    /// The lowering and the edge pressure of the prefix m (factored) for the half load `f`.
    fn edge(&self, m: usize, f: f64) -> (f64, f64) {
        let delta = (f - self.sy[m]) / self.sx[m];
        (delta, delta * self.ex[m] + self.ey[m])
    }

    /// The edge pressure of prefix m, factoring as far as needed; None when it cannot be
    /// factored.
    fn edge_at(&mut self, m: usize, f: f64) -> Option<(f64, f64)> {
        if m > self.factored + 4 && !self.broken {
            // Many rows at once (a cold start): a block factorization, with room to grow.
            self.refactor(m.max(self.factored + self.factored / 2).max(16));
        }
        while self.factored < m {
            if !self.extend() {
                return None;
            }
        }
        Some(self.edge(m, f))
    }

    /// x, y (back substitution by columns of U) and the rows beyond the prefix m applied to
    /// them (by columns of the kernel).
    fn solve_vectors(&mut self, m: usize) {
        if self.solved == m {
            return;
        }
        self.x[..m].copy_from_slice(&self.z1[..m]);
        self.y[..m].copy_from_slice(&self.zg[..m]);
        for k in (0..m).rev() {
            let col = &self.u[k * H..k * H + k + 1];
            let (xk, yk) = (self.x[k] / col[k], self.y[k] / col[k]);
            self.x[k] = xk;
            self.y[k] = yk;
            for ((x, y), u) in self.x[..k].iter_mut().zip(&mut self.y[..k]).zip(&col[..k]) {
                *x -= u * xk;
                *y -= u * yk;
            }
        }
        self.ax[m..].fill(0.0);
        self.ay[m..].fill(0.0);
        for s in 0..m {
            let col = &self.raw[s * H + m..(s + 1) * H];
            let (xs, ys) = (self.x[s], self.y[s]);
            for (r, a) in col.iter().enumerate() {
                self.ax[m + r] += a * xs;
                self.ay[m + r] += a * ys;
            }
        }
        self.solved = m;
    }
    /// Solves the symmetric normal contact for the half load `f` = Fz/(2RΔφ); writes the
    /// half grid's pressures into `q_half` (length H, zero beyond the prefix). `radius` \[m\]
    /// sets the penetration tolerance (as the general solver's).
    pub fn solve(
        &mut self,
        f: f64,
        radius: f64,
        q_half: &mut [f64],
    ) -> Result<PrefixSolution, Fallback> {
        // The walk starts where the last solve ended (on this tire or the one before: a fit
        // or an estimator changes it a little at a time).
        let mut m = self.last.clamp(1, H - 1);
        let mut steps = 0;
        // The walk: down while the edge carries no pressure, up while the next does.
        loop {
            steps += 1;
            let (_, e) = self.edge_at(m, f).ok_or(Fallback::General)?;
            // (NaN counts as no pressure.)
            if e.is_nan() || e <= 0.0 {
                if m == 1 {
                    return Err(Fallback::General);
                }
                m -= 1;
                continue;
            }
            let (_, next) = self.edge_at(m + 1, f).ok_or(Fallback::General)?;
            if next > 0.0 {
                if m + 1 == H {
                    // The contact would reach the grid's last point.
                    return Err(Fallback::GridEnd);
                }
                m += 1;
                continue;
            }
            break;
        }
        let (delta, _) = self.edge(m, f);
        self.solve_vectors(m);
        // The conditions of the contact, with the general solver's tolerance.
        let tol = 1e-12 * (delta.abs() + radius * 1e-9);
        for (i, q) in q_half.iter_mut().enumerate() {
            *q = if i < m {
                delta * self.x[i] + self.y[i]
            } else {
                0.0
            };
        }
        if q_half[..m].iter().any(|q| *q < 0.0 || !q.is_finite()) {
            return Err(Fallback::General);
        }
        for r in m..H {
            let p = delta * (1.0 - self.ax[r]) + (self.g[r] - self.ay[r]);
            if p > tol {
                return Err(Fallback::General);
            }
        }
        self.last = m;
        Ok(PrefixSolution { m, delta, steps })
    }
}

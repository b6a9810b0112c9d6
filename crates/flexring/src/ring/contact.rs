//! Contact loads: the parabolic pressure (eqs. 8-9), its discretisation into concentrated line
//! loads (eq. 14), the concentrated-force model (eq. 3) and the contact patch extent.
//!
//! Frames and signs: see the [crate docs](crate#frames-and-sign-conventions). Loads are
//! positive along `e_r` (outward) and `e_φ` (towards increasing φ), so the road's normal
//! push is negative.

use crate::brush::tangential_stress;
use crate::math::{asin, cos, sin};
use crate::{Error, Params, Result};
use alloc::vec;
use alloc::vec::Vec;

/// How the contact patch half-angle φ_r is set.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum PatchSpec {
    /// The self-consistent geometric rule (the default; docs/corrections.md, "Geometric patch"):
    /// `φ_r = arccos(1 − δ/R)`, δ the radial deflection at φ = 0 under the normal load of that
    /// same patch. See [`crate::patch::solve_geometric_patch`].
    #[default]
    Geometric,
    /// A given half-angle φ_r \[rad\], 0 < φ_r < π/2.
    HalfAngle(f64),
    /// A given contact length L \[m\] on the road, 0 < L < 2R: `φ_r = arcsin(L / 2R)`.
    Length(f64),
}

/// The parabolic contact pressure, eq. (8):
///
/// ```text
/// q_z(φ) = (3/4) Fz / (R φ_r³) · (φ_r² − φ²)     for |φ| ≤ φ_r, else 0
/// ```
///
/// `fz` Fz \[N\], `radius` R \[m\], `phi_r` φ_r \[rad\], `phi` φ \[rad\]; returns q_z \[N/m\]
/// per unit arc length, pointing up (from the road into the tire). It integrates to Fz:
/// `∫ q_z R dφ = Fz` (docs/corrections.md, C5).
#[inline]
pub fn pressure(fz: f64, radius: f64, phi_r: f64, phi: f64) -> f64 {
    if phi.abs() > phi_r {
        return 0.0;
    }
    pressure_amplitude(fz, radius, phi_r) * (phi_r * phi_r - phi * phi)
}

/// The amplitude of eq. (8), `(3/4) Fz / (R φ_r³)` \[N/m per rad²\]: [`pressure`] is it times
/// `φ_r² − φ²` inside the patch (split out so that a loop over a patch computes it once).
#[inline]
pub fn pressure_amplitude(fz: f64, radius: f64, phi_r: f64) -> f64 {
    0.75 * fz / (radius * phi_r * phi_r * phi_r)
}

/// The radial load of the normal interaction, eq. (9), in this crate's outward-positive
/// frame:
///
/// ```text
/// q_w^NI(φ) = −q_z(φ) / cos φ      [N/m]
/// ```
///
/// The paper prints `+q_z/cos φ` as a pressure magnitude; the minus sign says it pushes
/// inward. Its vertical projection is exactly q_z, so the load integrates to Fz.
#[inline]
pub fn radial_normal_load(q_z: f64, cos_phi: f64) -> f64 {
    -q_z / cos_phi
}

/// The radial and tangential loads of the tangential interaction, eq. (11), in this crate's
/// frame (τ_x positive forward, loads along `e_r` and `e_φ`):
///
/// ```text
/// q_w^TI = −τ_x sin φ,   q_v^TI = −τ_x cos φ      [N/m]
/// ```
///
/// The paper's `+τ_x sin φ`, `+τ_x cos φ` count τ_x along the material motion (rearward).
/// Returns `(q_w^TI, q_v^TI)`.
#[inline]
pub fn tangential_loads(tau_x: f64, cos_phi: f64, sin_phi: f64) -> (f64, f64) {
    (-tau_x * sin_phi, -tau_x * cos_phi)
}

/// Checks a patch half-angle by its rule, [`crate::rules::PATCH_HALF_ANGLE_RAD`]: finite and
/// in [10⁻⁶, π/2).
pub fn check_half_angle(phi_r: f64) -> Result<f64> {
    crate::rules::PATCH_HALF_ANGLE_RAD.check(phi_r)
}

/// The half-angle of a patch of road length `length` \[m\] on a ring of radius `radius` \[m\]:
/// `φ_r = arcsin(L / 2R)`, the circle cut by the road along a chord of length L.
pub fn half_angle_from_length(length: f64, radius: f64) -> Result<f64> {
    let phi_r = asin(length / (2.0 * radius));
    if !length.is_finite()
        || length <= 0.0
        || length >= 2.0 * radius
        || !crate::rules::PATCH_HALF_ANGLE_RAD.allows(phi_r)
    {
        return Err(Error::InvalidInput {
            name: "patch_length_m",
            value: length,
            reason: "contact length must be finite, below the diameter 2R, and span at least \
                     the shortest patch half-angle (1e-6 rad: 2e-6 R)",
        });
    }
    Ok(phi_r)
}

/// The road contact length of a half-angle: `L = 2 R sin φ_r` \[m\].
pub fn contact_length(phi_r: f64, radius: f64) -> f64 {
    2.0 * radius * sin(phi_r)
}

/// A set of concentrated line loads `Q_w,i`, `Q_v,i` \[N/m\] at angles `φ_0,i` \[rad\], eq. (14):
/// the discrete approach of the paper, or a single concentrated force (eq. 3).
///
/// Made once with a capacity (the number of load steps N_φ); refilled for each load case
/// without allocating. Besides the plain list, it keeps the points folded into symmetric
/// pairs ±φ_k (even and odd parts of the loads), which halves the work of the modal
/// projection in [`crate::response::ModalResponse::project`].
#[derive(Debug, Clone)]
pub struct Loads {
    capacity: usize,
    len: usize,
    dphi: f64,
    phi: Vec<f64>,
    q_w: Vec<f64>,
    q_v: Vec<f64>,
    q_z: Vec<f64>,
    tau: Vec<f64>,
    // Folded pairs, padded with zeros to a multiple of PAIR_BLOCK.
    tangential: bool,
    pub(crate) pairs: usize,
    pub(crate) pair_cos: Vec<f64>,
    pub(crate) pair_sin: Vec<f64>,
    pub(crate) even_w: Vec<f64>,
    pub(crate) odd_w: Vec<f64>,
    pub(crate) even_v: Vec<f64>,
    pub(crate) odd_v: Vec<f64>,
}

/// Checks a number of load steps N_φ: between 1 and 10⁶.
pub fn check_load_steps(steps: usize) -> Result<usize> {
    if steps == 0 || steps > 1_000_000 {
        return Err(Error::InvalidInput {
            name: "load_steps",
            value: steps as f64,
            reason: "number of load steps must be between 1 and 1000000",
        });
    }
    Ok(steps)
}

/// Load pairs per SIMD block of the projection kernel (one AVX2 register of f64).
pub(crate) const PAIR_BLOCK: usize = 4;

/// Rounds a pair count up to the SIMD block of the projection kernel.
pub(crate) fn padded_pairs(steps: usize) -> usize {
    steps.div_ceil(2).div_ceil(PAIR_BLOCK) * PAIR_BLOCK
}

impl Loads {
    /// Empty loads with room for `steps` load points (N_φ ≥ 1).
    pub fn new(steps: usize) -> Result<Loads> {
        check_load_steps(steps)?;
        let p = padded_pairs(steps);
        Ok(Loads {
            capacity: steps,
            len: 0,
            dphi: 0.0,
            phi: vec![0.0; steps],
            q_w: vec![0.0; steps],
            q_v: vec![0.0; steps],
            q_z: vec![0.0; steps],
            tau: vec![0.0; steps],
            tangential: false,
            pairs: 0,
            pair_cos: vec![1.0; p],
            pair_sin: vec![0.0; p],
            even_w: vec![0.0; p],
            odd_w: vec![0.0; p],
            even_v: vec![0.0; p],
            odd_v: vec![0.0; p],
        })
    }

    /// Whether the loads have a tangential part or an asymmetric radial part (any slip).
    /// When false the projection only needs the cosine sums of the radial load.
    pub fn has_tangential(&self) -> bool {
        self.tangential
    }

    /// Capacity (maximum number of load points).
    pub fn capacity(&self) -> usize {
        self.capacity
    }

    /// Load points `φ_0,i` \[rad\].
    pub fn phi(&self) -> &[f64] {
        &self.phi[..self.len]
    }
    /// Radial line loads `Q_w,i` \[N/m\], positive outward.
    pub fn q_w(&self) -> &[f64] {
        &self.q_w[..self.len]
    }
    /// Tangential line loads `Q_v,i` \[N/m\], positive towards increasing φ.
    pub fn q_v(&self) -> &[f64] {
        &self.q_v[..self.len]
    }
    /// Contact pressure `q_z` at the load points \[N/m\] (eq. 8, after the scaling of
    /// [`Loads::fill_distributed`]); zero for a concentrated load.
    pub fn pressure(&self) -> &[f64] {
        &self.q_z[..self.len]
    }
    /// How many load points carry pressure (`q_z > 0`): the patch's points in contact, where
    /// a tabulated pressure's grid is wider than its patch (the lateral brush's size).
    pub fn points_in_contact(&self) -> usize {
        self.pressure().iter().filter(|q| **q > 0.0).count()
    }
    /// Brush stress τ_x at the load points \[N/m\], positive forward (eq. 10).
    pub fn tau_x(&self) -> &[f64] {
        &self.tau[..self.len]
    }
    /// Angular step Δφ \[rad\] (0 for a concentrated load).
    pub fn dphi(&self) -> f64 {
        self.dphi
    }

    /// The resultant force of the loads on the ring, `(Fx, Fz)` \[N\] in wheel-fixed x/z:
    /// `Σ R (Q_w,i e_r + Q_v,i e_φ)`. It returns the applied Fz and the brush Fx (equilibrium).
    ///
    /// Summed over the mirror pairs ±φ_k (cos c_k, sin σ_k of the trailing point, even and
    /// odd parts of the loads): `Fx = R Σ_k (−σ_k Q_w,k^odd − c_k Q_v,k^even)`,
    /// `Fz = R Σ_k (−c_k Q_w,k^even + σ_k Q_v,k^odd)`, in blocks of four pairs.
    pub fn resultant(&self, radius: f64) -> (f64, f64) {
        let p = self.pairs.div_ceil(PAIR_BLOCK) * PAIR_BLOCK;
        fn blocks(x: &[f64], p: usize) -> &[[f64; PAIR_BLOCK]] {
            x[..p].as_chunks::<PAIR_BLOCK>().0
        }
        let (pc, ps) = (blocks(&self.pair_cos, p), blocks(&self.pair_sin, p));
        let (ew, ow) = (blocks(&self.even_w, p), blocks(&self.odd_w, p));
        let (ev, ov) = (blocks(&self.even_v, p), blocks(&self.odd_v, p));
        let mut fx = [0.0; PAIR_BLOCK];
        let mut fz = [0.0; PAIR_BLOCK];
        for b in 0..pc.len() {
            for l in 0..PAIR_BLOCK {
                let (c, s) = (pc[b][l], ps[b][l]);
                fx[l] -= s * ow[b][l] + c * ev[b][l];
                fz[l] += s * ov[b][l] - c * ew[b][l];
            }
        }
        let sum = |x: [f64; PAIR_BLOCK]| (x[0] + x[1]) + (x[2] + x[3]);
        (radius * sum(fx), radius * sum(fz))
    }

    /// The brush force `Fx = Σ τ_x,i R Δφ` \[N\] of the last distributed fill.
    pub fn brush_force(&self, radius: f64) -> f64 {
        // Four running sums, so that the additions do not wait on each other.
        let (blocks, rest) = self.tau[..self.len].as_chunks::<4>();
        let mut acc = [0.0; 4];
        for b in blocks {
            for l in 0..4 {
                acc[l] += b[l];
            }
        }
        let sum = rest
            .iter()
            .fold((acc[0] + acc[1]) + (acc[2] + acc[3]), |s, t| s + t);
        sum * radius * self.dphi
    }

    /// The slip stiffness `∂Fx/∂s = Σ (∂τ_x,i/∂s) R Δφ` \[N\] of the last distributed or
    /// tabulated fill at slip `slip` \[-\] with leading edge `phi_f` \[rad\]: the exact
    /// derivative of [`Loads::brush_force`]
    /// ([`crate::brush::tangential_stress_slip_derivative`] at each point).
    pub fn brush_slip_stiffness(&self, params: &Params, slip: f64, phi_f: f64) -> f64 {
        let mut sum = 0.0;
        for i in 0..self.len {
            sum += crate::brush::tangential_stress_slip_derivative(
                params.k_x,
                params.mu_s,
                slip,
                self.phi[i],
                phi_f,
                self.q_z[i],
            );
        }
        sum * params.radius * self.dphi
    }

    /// Fills the discrete distributed contact load, eqs. (8)-(14), with `steps` ≤ capacity
    /// points (the midpoint rule on `[−φ_r, φ_r]`):
    ///
    /// ```text
    /// Δφ = 2φ_r / N_φ,  φ_0,i = −φ_r + (i + ½) Δφ
    /// q_z,i = q_z(φ_0,i) / (1 + 1/(2N_φ²))                      eq. (8), rescaled
    /// τ_i   = τ_x(φ_0,i; q_z,i)                                  eq. (10)
    /// Q_w,i = (−q_z,i / cos φ_0,i − τ_i sin φ_0,i) Δφ             eqs. (9), (11)-(14)
    /// Q_v,i = (−τ_i cos φ_0,i) Δφ
    /// ```
    ///
    /// Symbols: Fz \[N\], slip s \[-\] (SAE/ISO), φ_r \[rad\], q \[N/m\], Q \[N/m\].
    /// Departure from the paper: the midpoint values of the parabola sum to
    /// `Fz (1 + 1/(2N_φ²))`, not Fz; they are rescaled by the inverse so that the discrete
    /// load is in exact vertical equilibrium (5·10⁻⁵ at N_φ = 100). The brush limit uses the
    /// same rescaled pressure. `params` must be valid; the inputs are checked.
    pub fn fill_distributed(
        &mut self,
        params: &Params,
        fz: f64,
        slip: f64,
        phi_r: f64,
        steps: usize,
    ) -> Result<()> {
        check_half_angle(phi_r)?;
        self.check_steps(steps)?;
        let r = params.radius;
        let n = steps as f64;
        // The midpoint rule's sum of the parabola is Fz·(1 + 1/(2N²)): rescale to Fz (C11).
        let scale = 1.0 / (1.0 + 1.0 / (2.0 * n * n));
        // The parabola is even: one evaluation serves a mirror pair.
        // Eq. (8) inside the patch, its amplitude once for all points.
        let amp = pressure_amplitude(fz, r, phi_r) * scale;
        self.fill_mirror_pairs(params, slip, steps, 2.0 * phi_r / n, -phi_r, |_, _, phi| {
            let q = amp * (phi_r * phi_r - phi * phi);
            (q, q)
        });
        Ok(())
    }

    /// Fills the loads of a tabulated vertical pressure on the uniform grid
    /// `φ_i = (i + ½ − N/2)·Δφ`, i = 0..N (`pressure[i]` \[N/m\] at `φ_i`, N = its length),
    /// with the same eqs. (9)-(11) and brush model (eq. 10, leading edge `phi_f` \[rad\]) as
    /// [`Loads::fill_distributed`]: the unilateral contact's pressure. N must be even, and at
    /// most the capacity.
    pub fn fill_pressure(
        &mut self,
        params: &Params,
        slip: f64,
        dphi: f64,
        phi_f: f64,
        pressure: &[f64],
    ) -> Result<()> {
        let steps = pressure.len();
        self.check_steps(steps)?;
        if !steps.is_multiple_of(2) || !dphi.is_finite() || dphi <= 0.0 {
            return Err(Error::InvalidChoice {
                name: "pressure",
                reason: "a tabulated pressure needs an even number of points and a positive step",
            });
        }
        self.fill_mirror_pairs(params, slip, steps, dphi, phi_f, |lo, hi, _| {
            (pressure[lo], pressure[hi])
        });
        Ok(())
    }

    /// The discrete loads of a vertical pressure \[N/m\] at the midpoints
    /// `φ_i = (i + ½ − N/2)·Δφ` (eqs. 9-14):
    ///
    /// ```text
    /// τ_i   = τ_x(φ_i; q_i)                                  eq. (10), leading edge φ_f
    /// Q_w,i = (−q_i / cos φ_i − τ_i sin φ_i) Δφ             eqs. (9), (11)-(14)
    /// Q_v,i = (−τ_i cos φ_i) Δφ
    /// ```
    ///
    /// φ_i is exactly antisymmetric about the patch centre. The points are made in mirror
    /// pairs (i, N−1−i), leading point first, in three steps: the points and their pressures
    /// (`q`), cos/sin of the pairs by four interleaved rotation recurrences (error ~ N·eps;
    /// four libm calls in all, cos and sin of the first point and of the step), then the
    /// loads pair by pair (`pair_loads`, dispatched to AVX2 where the CPU has it, bit for
    /// bit the portable result).
    /// `q(lo, hi, φ_lo)` gives the pressures `(q_lo, q_hi)` of the pair at indices `lo`, `hi`
    /// (at `φ_lo < 0` and `−φ_lo`; `lo = hi` at the centre of an odd count).
    fn fill_mirror_pairs(
        &mut self,
        params: &Params,
        slip: f64,
        steps: usize,
        dphi: f64,
        phi_f: f64,
        q: impl Fn(usize, usize, f64) -> (f64, f64),
    ) {
        let n = steps as f64;
        let phi0 = (0.5 - 0.5 * n) * dphi;
        let (kx, mu_s, mu_d) = (params.k_x, params.mu_s, params.mu_d);
        let half = steps / 2;
        // The buffers as local slices of known length, so that the stores below are not
        // each preceded by a reload of the Vec's length (they might alias `self` otherwise).
        // 1. The points and their pressures (the closure may read a table by index).
        {
            let (phi_s, qz_s) = (&mut self.phi[..steps], &mut self.q_z[..steps]);
            for k in 0..half {
                let (lo, hi) = (k, steps - 1 - k);
                let phi_lo = (k as f64 + 0.5 - 0.5 * n) * dphi;
                let (qz_lo, qz_hi) = q(lo, hi, phi_lo);
                phi_s[lo] = phi_lo;
                phi_s[hi] = -phi_lo;
                qz_s[lo] = qz_lo;
                qz_s[hi] = qz_hi;
            }
        }
        // 2. cos φ and sin φ of each pair's trailing point φ_k = −φ_lo > 0, by rotation from
        // the first leading point: four interleaved rotations by 4Δφ (points k..k+4 in
        // flight), so that each step waits on the one four points back, not on the last.
        {
            let (c0, s0) = (cos(phi0), sin(phi0));
            let (cd, sd) = (cos(dphi), sin(dphi));
            let rotate =
                |(c, s): (f64, f64), (cr, sr): (f64, f64)| (c * cr - s * sr, s * cr + c * sr);
            let one = (cd, sd);
            let two = rotate(one, one);
            let four = rotate(two, two);
            let mut lanes = [(c0, s0); 4];
            for l in 1..4 {
                lanes[l] = rotate(lanes[l - 1], one);
            }
            let (pc, ps) = (&mut self.pair_cos[..half], &mut self.pair_sin[..half]);
            for (pc, ps) in pc.chunks_mut(4).zip(ps.chunks_mut(4)) {
                for (l, (pc, ps)) in pc.iter_mut().zip(ps.iter_mut()).enumerate() {
                    *pc = lanes[l].0;
                    *ps = -lanes[l].1;
                }
                for lane in &mut lanes {
                    *lane = rotate(*lane, four);
                }
            }
        }
        // 3. The loads of each pair: independent pair by pair, dispatched ([`pair_loads`]).
        // The trailing points N − 1 − k of the pairs k = 0..half are the indices
        // N − half..N in reverse order (an odd count's centre, index half, is skipped).
        let hi = steps - half..steps;
        let (phi_lo, _) = self.phi[..steps].split_at(half);
        let (qz_lo, qz_hi) = (&self.q_z[..half], &self.q_z[hi.clone()]);
        let (tau_lo, tau_rest) = self.tau[..steps].split_at_mut(half);
        let (qw_lo, qw_rest) = self.q_w[..steps].split_at_mut(half);
        let (qv_lo, qv_rest) = self.q_v[..steps].split_at_mut(half);
        let skip = steps - 2 * half;
        let mut tangential = pair_loads::run(
            pair_loads::Constants {
                kx,
                mu_s,
                mu_d,
                slip,
                phi_f,
                dphi,
            },
            pair_loads::Inputs {
                phi_lo,
                qz_lo,
                qz_hi,
                cos: &self.pair_cos[..half],
                sin: &self.pair_sin[..half],
            },
            pair_loads::Outputs {
                tau_lo,
                tau_hi: &mut tau_rest[skip..],
                qw_lo,
                qw_hi: &mut qw_rest[skip..],
                qv_lo,
                qv_hi: &mut qv_rest[skip..],
                even_w: &mut self.even_w[..half],
                odd_w: &mut self.odd_w[..half],
                even_v: &mut self.even_v[..half],
                odd_v: &mut self.odd_v[..half],
            },
        );
        let mut pairs = half;
        if steps % 2 == 1 {
            let qz = q(half, half, 0.0).0;
            let tau = tangential_stress(kx, mu_s, mu_d, slip, 0.0, phi_f, qz);
            tangential |= tau != 0.0;
            self.phi[half] = 0.0;
            self.q_z[half] = qz;
            self.tau[half] = tau;
            let (qw_ti, qv_ti) = tangential_loads(tau, 1.0, 0.0);
            self.q_w[half] = (radial_normal_load(qz, 1.0) + qw_ti) * dphi;
            self.q_v[half] = qv_ti * dphi;
            self.set_centre_pair(half, self.q_w[half], self.q_v[half]);
            pairs += 1;
        }
        self.len = steps;
        self.dphi = dphi;
        self.finish_pairs(pairs, tangential);
    }

    /// Fills a single concentrated force at φ = 0 (eq. 3 with φ_0 = 0): the vertical load Fz
    /// \[N\] and the longitudinal force Fx \[N\] (positive forward) as line loads
    /// `Q_w = −Fz/R`, `Q_v = −Fx/R` \[N/m\] (docs/corrections.md, C5; at φ = 0, `e_r` points down
    /// and `e_φ` rearward).
    pub fn fill_concentrated(&mut self, params: &Params, fz: f64, fx: f64) {
        let r = params.radius;
        self.phi[0] = 0.0;
        self.q_w[0] = -fz / r;
        self.q_v[0] = -fx / r;
        self.q_z[0] = 0.0;
        self.tau[0] = 0.0;
        self.len = 1;
        self.dphi = 0.0;
        self.set_centre_pair(0, self.q_w[0], self.q_v[0]);
        self.finish_pairs(1, fx != 0.0);
    }

    fn check_steps(&self, steps: usize) -> Result<()> {
        if steps == 0 || steps > self.capacity {
            return Err(Error::InvalidInput {
                name: "load_steps",
                value: steps as f64,
                reason: "number of load steps must be at least 1 and within the capacity",
            });
        }
        Ok(())
    }

    /// A pair at φ = 0: only the cosine sums see it (the odd part multiplies sin 0).
    fn set_centre_pair(&mut self, k: usize, q_w: f64, q_v: f64) {
        self.pair_cos[k] = 1.0;
        self.pair_sin[k] = 0.0;
        self.even_w[k] = q_w;
        self.odd_w[k] = 0.0;
        self.even_v[k] = q_v;
        self.odd_v[k] = 0.0;
    }

    /// Records the pair count and pads the pair arrays with zero loads to the SIMD block.
    fn finish_pairs(&mut self, pairs: usize, tangential: bool) {
        self.pairs = pairs;
        self.tangential = tangential;
        let padded = pairs.div_ceil(PAIR_BLOCK) * PAIR_BLOCK;
        for k in pairs..padded {
            self.set_centre_pair(k, 0.0, 0.0);
        }
    }
}

/// Step 3 of [`Loads::fill_mirror_pairs`]: the loads of each mirror pair from its points'
/// pressures and the cosine c and sine σ of its trailing point (eqs. 9-14 and the brush
/// stress of eq. 10, as there):
///
/// ```text
/// τ_lo = τ_x(φ_lo; q_lo), τ_hi = τ_x(−φ_lo; q_hi)                    eq. (10)
/// Q_w = (−q/c − τ sin φ) Δφ,  Q_v = −τ c Δφ,  sin φ = ∓σ (leading, trailing)
/// even/odd parts: Q_hi ± Q_lo
/// ```
///
/// Dispatched at run time ([`crate::simd`]): an AVX2 build four pairs at a time where the
/// CPU has it, else the portable code. The AVX2 build performs the same operations in the
/// same order (no fused multiply-add), so the two give the same numbers bit for bit
/// (tests/simd.rs).
mod pair_loads {
    use super::{radial_normal_load, tangential_loads, tangential_stress};

    /// The case's constants: brush k_x \[N/m\], μ_s, μ_d, slip, leading edge φ_f \[rad\],
    /// step Δφ \[rad\].
    #[derive(Clone, Copy)]
    pub(super) struct Constants {
        pub kx: f64,
        pub mu_s: f64,
        pub mu_d: f64,
        pub slip: f64,
        pub phi_f: f64,
        pub dphi: f64,
    }

    /// Pair k's leading point φ_lo < 0 and pressure `qz_lo[k]`, trailing pressure
    /// `qz_hi[m − 1 − k]` (the trailing points in index order), and c, σ. All of length m.
    pub(super) struct Inputs<'a> {
        pub phi_lo: &'a [f64],
        pub qz_lo: &'a [f64],
        pub qz_hi: &'a [f64],
        pub cos: &'a [f64],
        pub sin: &'a [f64],
    }

    /// The point loads (trailing ones in index order, as [`Inputs::qz_hi`]) and the pairs'
    /// even and odd parts. All of length m.
    pub(super) struct Outputs<'a> {
        pub tau_lo: &'a mut [f64],
        pub tau_hi: &'a mut [f64],
        pub qw_lo: &'a mut [f64],
        pub qw_hi: &'a mut [f64],
        pub qv_lo: &'a mut [f64],
        pub qv_hi: &'a mut [f64],
        pub even_w: &'a mut [f64],
        pub odd_w: &'a mut [f64],
        pub even_v: &'a mut [f64],
        pub odd_v: &'a mut [f64],
    }

    /// Fills the outputs; returns whether any pair has a tangential or asymmetric load.
    pub(super) fn run(k: Constants, i: Inputs<'_>, o: Outputs<'_>) -> bool {
        #[cfg(all(feature = "std", target_arch = "x86_64"))]
        if crate::simd::avx2() {
            // SAFETY: the CPU has AVX2 and FMA (checked at run time by `simd::avx2`).
            return unsafe { avx2::run(k, i, o) };
        }
        portable(k, i, o)
    }

    /// The portable build: pair by pair.
    pub(super) fn portable(k: Constants, i: Inputs<'_>, o: Outputs<'_>) -> bool {
        let m = i.phi_lo.len();
        let mut tangential = false;
        for p in 0..m {
            let r = m - 1 - p;
            let (phi_lo, qz_lo, qz_hi) = (i.phi_lo[p], i.qz_lo[p], i.qz_hi[r]);
            let (c, sigma) = (i.cos[p], i.sin[p]);
            let tau_lo = tangential_stress(k.kx, k.mu_s, k.mu_d, k.slip, phi_lo, k.phi_f, qz_lo);
            let tau_hi = tangential_stress(k.kx, k.mu_s, k.mu_d, k.slip, -phi_lo, k.phi_f, qz_hi);
            tangential |= tau_lo != 0.0 || tau_hi != 0.0 || qz_lo != qz_hi;
            let (tw_lo, tv_lo) = tangential_loads(tau_lo, c, -sigma);
            let (tw_hi, tv_hi) = tangential_loads(tau_hi, c, sigma);
            // The normal load is linear in q_z: one division serves the pair.
            let per_pressure = radial_normal_load(1.0, c);
            let w_lo = (qz_lo * per_pressure + tw_lo) * k.dphi;
            let w_hi = (qz_hi * per_pressure + tw_hi) * k.dphi;
            let (v_lo, v_hi) = (tv_lo * k.dphi, tv_hi * k.dphi);
            o.tau_lo[p] = tau_lo;
            o.tau_hi[r] = tau_hi;
            o.qw_lo[p] = w_lo;
            o.qw_hi[r] = w_hi;
            o.qv_lo[p] = v_lo;
            o.qv_hi[r] = v_hi;
            o.even_w[p] = w_hi + w_lo;
            o.odd_w[p] = w_hi - w_lo;
            o.even_v[p] = v_hi + v_lo;
            o.odd_v[p] = v_hi - v_lo;
        }
        tangential
    }

    /// The AVX2 build: four pairs per step, the trailing points loaded and stored in
    /// reverse lane order; the remainder by the portable code.
    #[cfg(all(feature = "std", target_arch = "x86_64"))]
    mod avx2 {
        use super::{Constants, Inputs, Outputs, portable};
        use core::arch::x86_64::*;

        #[target_feature(enable = "avx2,fma")]
        pub(in super::super) unsafe fn run(k: Constants, i: Inputs<'_>, o: Outputs<'_>) -> bool {
            let m = i.phi_lo.len();
            let lengths = [
                i.qz_lo.len(),
                i.qz_hi.len(),
                i.cos.len(),
                i.sin.len(),
                o.tau_lo.len(),
                o.tau_hi.len(),
                o.qw_lo.len(),
                o.qw_hi.len(),
                o.qv_lo.len(),
                o.qv_hi.len(),
                o.even_w.len(),
                o.odd_w.len(),
                o.even_v.len(),
                o.odd_v.len(),
            ];
            if lengths.iter().any(|&l| l != m) {
                return portable(k, i, o);
            }
            let sign = _mm256_set1_pd(-0.0);
            let kxs = _mm256_set1_pd(k.kx * k.slip);
            let phi_f = _mm256_set1_pd(k.phi_f);
            let mu_s = _mm256_set1_pd(k.mu_s);
            // τ_x's sliding branch: μ_d q for s > 0, (−μ_d) q otherwise.
            let mu_d = _mm256_set1_pd(if k.slip > 0.0 { k.mu_d } else { -k.mu_d });
            let dphi = _mm256_set1_pd(k.dphi);
            let minus_one = _mm256_set1_pd(-1.0);
            let zero = _mm256_setzero_pd();
            let mut flags = _mm256_setzero_pd();
            // τ_x(φ; q) of `brush::tangential_stress`, lane by lane.
            let stress = |phi: __m256d, q: __m256d| {
                let adhesion = _mm256_mul_pd(kxs, _mm256_sub_pd(phi, phi_f));
                let abs = _mm256_andnot_pd(sign, adhesion);
                let sticks = _mm256_cmp_pd::<_CMP_LE_OQ>(abs, _mm256_mul_pd(mu_s, q));
                _mm256_blendv_pd(_mm256_mul_pd(mu_d, q), adhesion, sticks)
            };
            let reverse = |x: __m256d| _mm256_permute4x64_pd::<0b00_01_10_11>(x);
            let blocks = m / 4;
            for b in 0..blocks {
                let p = 4 * b;
                let r = m - 4 - p;
                // SAFETY: p + 4 ≤ m and r + 4 ≤ m, and every slice has length m.
                unsafe {
                    let phi_lo = _mm256_loadu_pd(i.phi_lo.as_ptr().add(p));
                    let qz_lo = _mm256_loadu_pd(i.qz_lo.as_ptr().add(p));
                    let qz_hi = reverse(_mm256_loadu_pd(i.qz_hi.as_ptr().add(r)));
                    let c = _mm256_loadu_pd(i.cos.as_ptr().add(p));
                    let sigma = _mm256_loadu_pd(i.sin.as_ptr().add(p));
                    let tau_lo = stress(phi_lo, qz_lo);
                    let tau_hi = stress(_mm256_xor_pd(phi_lo, sign), qz_hi);
                    let any = _mm256_or_pd(
                        _mm256_or_pd(
                            _mm256_cmp_pd::<_CMP_NEQ_UQ>(tau_lo, zero),
                            _mm256_cmp_pd::<_CMP_NEQ_UQ>(tau_hi, zero),
                        ),
                        _mm256_cmp_pd::<_CMP_NEQ_UQ>(qz_lo, qz_hi),
                    );
                    flags = _mm256_or_pd(flags, any);
                    // tangential_loads(τ, c, sin φ) = (−τ sin φ, −τ c), sin φ = −σ, +σ.
                    let (neg_lo, neg_hi) =
                        (_mm256_xor_pd(tau_lo, sign), _mm256_xor_pd(tau_hi, sign));
                    let tw_lo = _mm256_mul_pd(neg_lo, _mm256_xor_pd(sigma, sign));
                    let tv_lo = _mm256_mul_pd(neg_lo, c);
                    let tw_hi = _mm256_mul_pd(neg_hi, sigma);
                    let tv_hi = _mm256_mul_pd(neg_hi, c);
                    let per_pressure = _mm256_div_pd(minus_one, c);
                    let w_lo = _mm256_mul_pd(
                        _mm256_add_pd(_mm256_mul_pd(qz_lo, per_pressure), tw_lo),
                        dphi,
                    );
                    let w_hi = _mm256_mul_pd(
                        _mm256_add_pd(_mm256_mul_pd(qz_hi, per_pressure), tw_hi),
                        dphi,
                    );
                    let v_lo = _mm256_mul_pd(tv_lo, dphi);
                    let v_hi = _mm256_mul_pd(tv_hi, dphi);
                    _mm256_storeu_pd(o.tau_lo.as_mut_ptr().add(p), tau_lo);
                    _mm256_storeu_pd(o.tau_hi.as_mut_ptr().add(r), reverse(tau_hi));
                    _mm256_storeu_pd(o.qw_lo.as_mut_ptr().add(p), w_lo);
                    _mm256_storeu_pd(o.qw_hi.as_mut_ptr().add(r), reverse(w_hi));
                    _mm256_storeu_pd(o.qv_lo.as_mut_ptr().add(p), v_lo);
                    _mm256_storeu_pd(o.qv_hi.as_mut_ptr().add(r), reverse(v_hi));
                    _mm256_storeu_pd(o.even_w.as_mut_ptr().add(p), _mm256_add_pd(w_hi, w_lo));
                    _mm256_storeu_pd(o.odd_w.as_mut_ptr().add(p), _mm256_sub_pd(w_hi, w_lo));
                    _mm256_storeu_pd(o.even_v.as_mut_ptr().add(p), _mm256_add_pd(v_hi, v_lo));
                    _mm256_storeu_pd(o.odd_v.as_mut_ptr().add(p), _mm256_sub_pd(v_hi, v_lo));
                }
            }
            let tangential = _mm256_movemask_pd(flags) != 0;
            // The remaining pairs p = 4·blocks..m (their trailing points 0..m − 4·blocks).
            let (p, r) = (4 * blocks, m - 4 * blocks);
            let rest = portable(
                k,
                Inputs {
                    phi_lo: &i.phi_lo[p..],
                    qz_lo: &i.qz_lo[p..],
                    qz_hi: &i.qz_hi[..r],
                    cos: &i.cos[p..],
                    sin: &i.sin[p..],
                },
                Outputs {
                    tau_lo: &mut o.tau_lo[p..],
                    tau_hi: &mut o.tau_hi[..r],
                    qw_lo: &mut o.qw_lo[p..],
                    qw_hi: &mut o.qw_hi[..r],
                    qv_lo: &mut o.qv_lo[p..],
                    qv_hi: &mut o.qv_hi[..r],
                    even_w: &mut o.even_w[p..],
                    odd_w: &mut o.odd_w[p..],
                    even_v: &mut o.even_v[p..],
                    odd_v: &mut o.odd_v[p..],
                },
            );
            tangential || rest
        }
    }
}

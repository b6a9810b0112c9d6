//! The modal basis of the rolling ring: the per-mode coefficients of eq. (5).
//!
//! Built once for a parameter set, a rolling speed and a number of modes (plan once, run
//! many); then reused for every load case. See the crate docs for
//! [frames and signs](crate#frames-and-sign-conventions).

use crate::math::{atan2, cos, sin, sqrt};
use crate::{Error, Params, Result};
use alloc::vec;
use alloc::vec::Vec;
use core::f64::consts::PI;

/// The coefficients of one mode n, eq. (5) with docs/corrections.md, C1-C3.
///
/// With `Ω = V/R` \[rad/s\], `ρA` \[kg/m\], `EI` \[N m²\], `R` \[m\], `b` \[m\], `p0` \[Pa\],
/// `k_w, k_v` \[N/m²\] and `c_w, c_v` \[N s/m²\]:
///
/// ```text
/// σ_A  = p0 b R + ρA R² Ω²                                  [N]     (item 1: a force)
/// k_n  = (EI n²/R⁴ + σ_A/R²)(1 − n²)² − (p0 b/R)(1 − n²)
///        + k_v + k_w n² − ρA (1 + n²) Ω²                    [N/m²]
/// m_n  = ρA (1 + n²)                                        [kg/m]
/// g_n  = −4 ρA n Ω                                          [kg/(m s)]
/// c_n  = c_v + c_w n²                                       [N s/m²]
/// M_n  = k_n − (nΩ)² m_n,  G_n = (nΩ) g_n,  C_n = (nΩ) c_n  [N/m²]
/// A_n1 = 1 / (π √((M_n − G_n)² + C_n²))                     [m²/N]  (n = 0: 1/(2π …), item 3)
/// A_n2 = n A_n1                                             [m²/N]
/// nγ_n = atan2(C_n, M_n − G_n)                              [rad]   (item 2: atan2)
/// ```
///
/// The Ω² terms cancel in `M_n − G_n` (docs/corrections.md, "Facts"), so without damping the
/// deformation does not depend on speed.
///
/// With the `serde` feature the fields serialise under their column names with units
/// (`k_n_n_per_m2`, ..., `natural_frequency_hz`), the names of `flexring modes` in CSV and
/// JSON alike.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ModeCoefficients {
    /// Mode number n \[-\].
    pub n: usize,
    /// Generalised stiffness k_n \[N/m²\].
    #[cfg_attr(feature = "serde", serde(rename = "k_n_n_per_m2"))]
    pub k_n: f64,
    /// Generalised mass m_n \[kg/m\].
    #[cfg_attr(feature = "serde", serde(rename = "m_n_kg_per_m"))]
    pub m_n: f64,
    /// Gyroscopic coefficient g_n \[kg/(m s)\].
    #[cfg_attr(feature = "serde", serde(rename = "g_n_kg_per_m_s"))]
    pub g_n: f64,
    /// Generalised damping c_n \[N s/m²\].
    #[cfg_attr(feature = "serde", serde(rename = "c_n_n_s_per_m2"))]
    pub c_n: f64,
    /// Dynamic stiffness M_n \[N/m²\].
    #[cfg_attr(feature = "serde", serde(rename = "big_m_n_n_per_m2"))]
    pub big_m_n: f64,
    /// Gyroscopic term G_n \[N/m²\].
    #[cfg_attr(feature = "serde", serde(rename = "big_g_n_n_per_m2"))]
    pub big_g_n: f64,
    /// Damping term C_n \[N/m²\].
    #[cfg_attr(feature = "serde", serde(rename = "big_c_n_n_per_m2"))]
    pub big_c_n: f64,
    /// Modal compliance A_n1 \[m²/N\].
    #[cfg_attr(feature = "serde", serde(rename = "a_n1_m2_per_n"))]
    pub a_n1: f64,
    /// Modal compliance A_n2 = n A_n1 \[m²/N\].
    #[cfg_attr(feature = "serde", serde(rename = "a_n2_m2_per_n"))]
    pub a_n2: f64,
    /// Phase n γ_n \[rad\].
    #[cfg_attr(feature = "serde", serde(rename = "n_gamma_n_rad"))]
    pub n_gamma_n: f64,
    /// Natural frequency at rest `√(k_n/m_n)/(2π)` with Ω = 0 \[Hz\].
    pub natural_frequency_hz: f64,
}

impl ModeCoefficients {
    /// Eq. (5) for mode `n` at rotation speed `omega` \[rad/s\]. This is the one place eq. (5)
    /// is implemented. `params` must be valid.
    pub fn new(params: &Params, omega: f64, n: usize) -> ModeCoefficients {
        let p = params;
        let nf = n as f64;
        let n2 = nf * nf;
        let r = p.radius;
        let r2 = r * r;
        let stiffness = |om: f64| {
            let sigma_a = p.p0 * p.b * r + p.rho_a * r2 * om * om;
            let one_minus = 1.0 - n2;
            (p.ei / (r2 * r2) * n2 + sigma_a / r2) * one_minus * one_minus
                - p.p0 * p.b / r * one_minus
                + p.k_v
                + p.k_w * n2
                - p.rho_a * (1.0 + n2) * om * om
        };
        let k_n = stiffness(omega);
        let m_n = p.rho_a * (1.0 + n2);
        let g_n = 0.0 - 4.0 * p.rho_a * nf * omega; // 0.0 − …: no negative zero at rest
        let c_n = p.c_v + p.c_w * n2;
        let n_om = nf * omega;
        let big_m_n = k_n - n_om * n_om * m_n;
        let big_g_n = n_om * g_n;
        let big_c_n = n_om * c_n;
        let dyn_stiff = big_m_n - big_g_n;
        let norm = if n == 0 { 2.0 * PI } else { PI };
        let a_n1 = 1.0 / (norm * sqrt(dyn_stiff * dyn_stiff + big_c_n * big_c_n));
        let k_rest = stiffness(0.0);
        ModeCoefficients {
            n,
            k_n,
            m_n,
            g_n,
            c_n,
            big_m_n,
            big_g_n,
            big_c_n,
            a_n1,
            a_n2: nf * a_n1,
            n_gamma_n: atan2(big_c_n, dyn_stiff),
            natural_frequency_hz: sqrt(k_rest.max(0.0) / m_n) / (2.0 * PI),
        }
    }

    /// Every coefficient with its JSON key, in the order of the struct.
    pub fn named(&self) -> [(&'static str, f64); 11] {
        [
            ("k_n_n_per_m2", self.k_n),
            ("m_n_kg_per_m", self.m_n),
            ("g_n_kg_per_m_s", self.g_n),
            ("c_n_n_s_per_m2", self.c_n),
            ("big_m_n_n_per_m2", self.big_m_n),
            ("big_g_n_n_per_m2", self.big_g_n),
            ("big_c_n_n_per_m2", self.big_c_n),
            ("a_n1_m2_per_n", self.a_n1),
            ("a_n2_m2_per_n", self.a_n2),
            ("n_gamma_n_rad", self.n_gamma_n),
            ("natural_frequency_hz", self.natural_frequency_hz),
        ]
    }

    /// The static stiffness at rest, k_n with Ω = 0 \[N/m²\]; equal to `M_n − G_n` at any
    /// speed.
    pub fn static_stiffness(&self) -> f64 {
        self.big_m_n - self.big_g_n
    }
}

/// The modal basis for one parameter set, speed and number of modes: the coefficients of
/// modes `n = 0..=modes` (eq. 5), stored as arrays for the fast path.
///
/// `modes` is the highest mode number kept (the paper's "number of modes"); mode 0, the
/// rigid rotation of the belt against the rim, is always kept (docs/corrections.md, C3).
#[derive(Debug, Clone)]
pub struct ModalBasis {
    params: Params,
    speed_kmh: f64,
    omega: f64,
    coeffs: Vec<ModeCoefficients>,
    /// The coefficients of a rebuild being checked (swapped in when they are all valid).
    spare: Vec<ModeCoefficients>,
    /// `A_n1 cos nγ_n`, `A_n1 sin nγ_n`, `A_n2 cos nγ_n`, `A_n2 sin nγ_n` per mode.
    pub(crate) a1c: Vec<f64>,
    pub(crate) a1s: Vec<f64>,
    pub(crate) a2c: Vec<f64>,
    pub(crate) a2s: Vec<f64>,
}

impl ModalBasis {
    /// Builds the basis for `params` (validated here), rolling speed `speed_kmh` \[km/h\] ≥ 0 and
    /// modes `0..=modes` (1 ≤ `modes` ≤ [`MAX_MODES`]).
    pub fn new(params: &Params, speed_kmh: f64, modes: usize) -> Result<ModalBasis> {
        params.validate()?;
        crate::rules::SPEED_KMH.check(speed_kmh)?;
        if modes == 0 || modes > MAX_MODES {
            return Err(Error::InvalidInput {
                name: "modes",
                value: modes as f64,
                reason: "number of modes must be between 1 and 20000",
            });
        }
        let m = modes + 1;
        let mut basis = ModalBasis {
            params: *params,
            speed_kmh,
            omega: crate::kmh_to_mps(speed_kmh) / params.radius,
            coeffs: Vec::with_capacity(m),
            spare: Vec::with_capacity(m),
            a1c: vec![0.0; m],
            a1s: vec![0.0; m],
            a2c: vec![0.0; m],
            a2s: vec![0.0; m],
        };
        for n in 0..m {
            basis
                .coeffs
                .push(ModeCoefficients::new(params, basis.omega, n));
        }
        basis.spare.clone_from(&basis.coeffs);
        basis.set_params(params)?;
        Ok(basis)
    }

    /// Rebuilds the basis in place for new parameters (same speed and modes), without
    /// allocating: what a parameter fit does at every evaluation. On error the basis is left
    /// unchanged.
    pub fn set_params(&mut self, params: &Params) -> Result<()> {
        self.set_params_at(params, self.speed_kmh)
    }

    /// Rebuilds the basis in place for new parameters and a new rolling speed `speed_kmh`
    /// \[km/h\] (same modes), without allocating: what a sweep does when its cases change
    /// tire or speed. The result is the one [`ModalBasis::new`] gives (the coefficients are
    /// a function of the parameters, the speed and n only). On error the basis is left
    /// unchanged.
    pub fn set_params_at(&mut self, params: &Params, speed_kmh: f64) -> Result<()> {
        params.validate()?;
        crate::rules::SPEED_KMH.check(speed_kmh)?;
        let omega = crate::kmh_to_mps(speed_kmh) / params.radius;
        // Each mode once, into the spare coefficients; swapped in when every one is valid.
        for n in 0..self.spare.len() {
            let c = ModeCoefficients::new(params, omega, n);
            self.spare[n] = c;
            let k = c.static_stiffness();
            if k.is_nan() {
                // Not a buckling ring: an overflow of extreme parameters (radius = 1e300
                // said "non-positive k_n = NaN").
                return Err(Error::NonFinite {
                    name: "k_n_n_per_m2",
                    value: k,
                    cause: "a parameter (radius, ei, b, rho_a, k_w, k_v, p0, ...) is so large or \
                            so small that the mode's stiffness overflows",
                });
            }
            if k <= 0.0 {
                return Err(Error::UnstableMode { n, k_n: k });
            }
            // A stiffness so small (or large) that the mode's compliance is not a finite
            // number would give NaN displacements: refuse it here, naming the mode.
            if !(c.a_n1.is_finite() && c.a_n2.is_finite() && c.n_gamma_n.is_finite()) {
                return Err(Error::SingularMode {
                    n,
                    k_n: k,
                    a_n1: c.a_n1,
                });
            }
            // Every coefficient is an output (`flexring modes`, Python's `Model.modes()`):
            // one that overflows (ei = 1e300, rho_a = 1e-300) is an error naming it.
            for (name, value) in c.named() {
                crate::error::check_finite(
                    name,
                    &[value],
                    "a parameter (ei, b, radius, rho_a, k_w, k_v, p0, ...) is so large or so \
                     small that the mode's coefficient overflows",
                )?;
            }
        }
        self.params = *params;
        self.speed_kmh = speed_kmh;
        self.omega = omega;
        core::mem::swap(&mut self.coeffs, &mut self.spare);
        for (n, c) in self.coeffs.iter().enumerate() {
            self.a1c[n] = c.a_n1 * cos(c.n_gamma_n);
            self.a1s[n] = c.a_n1 * sin(c.n_gamma_n);
            self.a2c[n] = c.a_n2 * cos(c.n_gamma_n);
            self.a2s[n] = c.a_n2 * sin(c.n_gamma_n);
        }
        Ok(())
    }

    /// Scales the compliance of each mode n by `f(n)` (the share of a load that reaches the
    /// ring through a tread layer, [`crate::tread::set_ring_basis`]). The coefficients of
    /// [`ModalBasis::coefficients`] stay those of eq. (5); the projection uses the scaled
    /// ones. Undone by the next `set_params`.
    pub(crate) fn scale_compliance(&mut self, f: impl Fn(usize) -> f64) {
        for n in 0..self.a1c.len() {
            let s = f(n);
            self.a1c[n] *= s;
            self.a1s[n] *= s;
            self.a2c[n] *= s;
            self.a2s[n] *= s;
        }
    }

    /// The parameters the basis was built for.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Rolling speed \[km/h\].
    pub fn speed_kmh(&self) -> f64 {
        self.speed_kmh
    }

    /// Rotation speed Ω = V/R \[rad/s\].
    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// Highest mode number kept.
    pub fn modes(&self) -> usize {
        self.coeffs.len() - 1
    }

    /// The coefficients of every mode, `n = 0..=modes`.
    pub fn coefficients(&self) -> &[ModeCoefficients] {
        &self.coeffs
    }
}

/// The modal strain factor of eq. (16), `n³ − n` \[-\] for mode n (C4: the paper prints
/// `n³`). Mode n's curvature change `w + ∂²w/∂φ²` is `(1 − n²) w_n`, and its w is n times its
/// v amplitude (eq. 1, `w = −∂v/∂φ`), so the strain `ε = −(y/R²)(w + ∂²w/∂φ²)` carries
/// `n (n² − 1) = n³ − n` times the v coefficient. The one place of this factor: the
/// response, its grid evaluator, the reference sum and the sweep's peaks call it.
#[inline]
pub fn strain_factor(n: f64) -> f64 {
    n * n * n - n
}

/// The number of modes that converges the strain, from the ring's parameters: the mode at
/// which bending overtakes the pretension, `n* = √(p0·b·R³/EI)` (above it k_n grows as n⁶
/// and the strain's modal terms decay as n⁻⁴, below it only as n⁻²), times 8, and at least
/// 120: `M = max(120, ⌈8 n*⌉)`, at most [`MAX_MODES`]. Returns `(M, n*)`. The study that fixes
/// the factor (strain within 0.5 % of a 2000-mode result over the whole ring, peak angles
/// within 2 mrad, every preset from 300 to 6000 N) is in BENCHMARKS.md
/// (`cargo run --release -p flexring --example convergence`).
pub fn converged_modes(params: &Params) -> (usize, usize) {
    let r = params.radius;
    let n_star = sqrt(params.p0 * params.b * r * r * r / params.ei);
    let n_star = if n_star.is_finite() { n_star } else { 0.0 };
    let m = libm::ceil(CONVERGED_FACTOR * n_star).max(CONVERGED_MIN as f64);
    ((m as usize).min(MAX_MODES), libm::ceil(n_star) as usize)
}

pub use crate::config::{CONVERGED_FACTOR, CONVERGED_MIN_MODES as CONVERGED_MIN, MAX_MODES};

/// `modes`, or the converged rule's for this tire where `modes` is
/// [`crate::config::MODES_CONVERGED`] (0).
pub fn resolve_modes(params: &Params, modes: usize) -> usize {
    if modes == crate::config::MODES_CONVERGED {
        converged_modes(params).0
    } else {
        modes
    }
}

/// The load steps N_φ for M modes, so that the discrete load does not show through: its
/// first alias sits at `n ≈ π N_φ/φ_r`, kept above 2M for patches up to φ_r = 0.6 rad:
/// `N_φ = max(100, ⌈2M·0.6/π⌉)`.
pub fn load_steps_for(modes: usize) -> usize {
    (libm::ceil(2.0 * modes as f64 * 0.6 / PI) as usize).max(crate::config::LOAD_STEPS)
}

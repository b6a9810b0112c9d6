//! The slow, obviously correct reference: eq. (15) as the paper writes it, a triple sum over
//! evaluation points, load points and modes, with every sine and cosine evaluated directly.
//!
//! It exists to check the fast path ([`crate::response`]) and to time it against (as RustFFT
//! keeps its naive `Dft`). Do not use it in production: it costs
//! `O(N_points · N_φ · N_modes)` trigonometric calls.

use crate::contact::Loads;
use crate::math::{cos, sin};
use crate::modes::ModalBasis;
use crate::response::Point;

/// w, v and strain at `phi` \[rad\] and offset `y` \[m\] by direct summation of eq. (15) and
/// eq. (16) (with `n³ − n` and this crate's sign, see [`crate::response::ModalResponse`]):
///
/// ```text
/// θ = n(φ_0,i − φ + γ_n)
/// v = Σ_i Σ_n  A_n1 Q_v,i cos θ + A_n2 Q_w,i sin θ
/// w = Σ_i Σ_n  n (−A_n1 Q_v,i sin θ + A_n2 Q_w,i cos θ)
/// ε = −(y/R²) Σ_i Σ_n (n³ − n)(A_n1 Q_v,i sin θ − A_n2 Q_w,i cos θ)
/// ```
pub fn direct(basis: &ModalBasis, loads: &Loads, phi: f64, y: f64) -> Point {
    let r = basis.params().radius;
    let mut p = Point::default();
    for ((&phi0, &qw), &qv) in loads.phi().iter().zip(loads.q_w()).zip(loads.q_v()) {
        for c in basis.coefficients() {
            let n = c.n as f64;
            let theta = n * (phi0 - phi) + c.n_gamma_n;
            let (s, co) = (sin(theta), cos(theta));
            p.v += c.a_n1 * qv * co + c.a_n2 * qw * s;
            p.w += n * (-c.a_n1 * qv * s + c.a_n2 * qw * co);
            p.strain += -(y / (r * r))
                * crate::modes::strain_factor(n)
                * (c.a_n1 * qv * s - c.a_n2 * qw * co);
        }
    }
    p
}

/// [`direct`] at many angles, into the caller's buffers (each as long as `phi`; extra
/// entries are left alone).
pub fn direct_many(
    basis: &ModalBasis,
    loads: &Loads,
    phi: &[f64],
    y: f64,
    w: &mut [f64],
    v: &mut [f64],
    strain: &mut [f64],
) {
    for (j, &angle) in phi
        .iter()
        .enumerate()
        .take(w.len().min(v.len()).min(strain.len()))
    {
        let p = direct(basis, loads, angle, y);
        w[j] = p.w;
        v[j] = p.v;
        strain[j] = p.strain;
    }
}

//! The brush model of the tangential (longitudinal) contact stress, eq. (10).
//!
//! Signs follow the crate's [conventions](crate#frames-and-sign-conventions): the slip ratio
//! `s` has the SAE/ISO sign and τ_x is positive forward, so eq. (10) is used with
//! `ε_x = −s`.

use crate::{Error, Result};

/// The slip at which a longitudinal force `fx(s)` \[N\] (the brush force of a load case:
/// monotone in the slip, zero at zero slip) reaches `target` \[N\]: the smallest |s| of the
/// slips `±1e-4·2^k` (k = 0..13, then ±1) where the force passes the target, then Brent's
/// method on that step to 1e-15. An error naming `fx_n` when even full slip (|s| = 1) falls
/// short: the brush cannot transmit more than its friction limit. The one slip solver of the
/// sweep's force targets and of the fit's records given by force.
pub fn slip_for_force(fx: &mut dyn FnMut(f64) -> Result<f64>, target: f64) -> Result<f64> {
    use crate::numeric::roots::{bracket_geometric, brent};
    if target == 0.0 {
        return Ok(0.0);
    }
    let sign = if target > 0.0 { 1.0 } else { -1.0 };
    let mut force = |s: f64| -> Result<f64> { Ok(fx(s)? - target) };
    let beyond = Error::InvalidInput {
        name: "fx_n",
        value: target,
        reason: "the brush cannot give this force at this load: beyond the friction limit",
    };
    let Some((a, fa, b, fb)) =
        bracket_geometric(&mut force, (0.0, -target), sign * 1e-4, 2.0, 14, sign)?
    else {
        return Err(beyond);
    };
    let root = brent(&mut force, a, b, fa, fb, 1e-15, 200)?;
    root.map(|(s, _)| s).ok_or(Error::InvalidInput {
        name: "fx_n",
        value: target,
        reason: "the slip of this force was not found in 200 iterations",
    })
}

/// Longitudinal contact stress τ_x at angle `phi`, eq. (10).
///
/// ```text
/// adhesion:  τ_x = (φ_f − φ) k_x ε_x = k_x s (φ − φ_f)     if |k_x s (φ − φ_f)| ≤ μ_s q_z(φ)
/// sliding:   τ_x = −μ_d q_z(φ) sgn(ε_x) = μ_d q_z(φ) sgn(s)  elsewhere
/// ```
///
/// - `k_x`: bristle stiffness \[N/m\];
/// - `mu_s`, `mu_d`: static and dynamic friction coefficients \[-\];
/// - `slip`: slip ratio s \[-\], SAE/ISO sign (ε_x = −s of the paper);
/// - `phi`, `phi_f`: the angle and the leading-edge angle φ_f = −φ_r \[rad\];
/// - `q_z`: contact pressure at `phi`, eq. (8) \[N/m\];
/// - returns τ_x \[N/m\], positive forward.
///
/// The rule is applied point by point, as the paper does: from the leading edge the bristle
/// stress grows linearly until it meets the static-friction parabola `μ_s q_z`, then follows
/// the dynamic one `μ_d q_z` (Fig. 7). With zero slip the stress is zero.
///
/// The load fill's AVX2 kernel (`contact::pair_loads`) applies the same rule four points at
/// a time with the same operations; tests/simd.rs checks it against this function's results
/// bit for bit.
#[inline]
pub fn tangential_stress(
    k_x: f64,
    mu_s: f64,
    mu_d: f64,
    slip: f64,
    phi: f64,
    phi_f: f64,
    q_z: f64,
) -> f64 {
    let adhesion = k_x * slip * (phi - phi_f);
    if adhesion.abs() <= mu_s * q_z {
        adhesion
    } else if slip > 0.0 {
        mu_d * q_z
    } else {
        -mu_d * q_z
    }
}

/// The slip derivative `∂τ_x/∂s` of [`tangential_stress`] at `phi` \[N/m\]: `k_x (φ − φ_f)` where
/// the bristle adheres (`|k_x s (φ − φ_f)| ≤ μ_s q_z`), 0 where it slides (the sliding stress
/// `μ_d q_z sgn(s)` does not depend on |s|). At a point that just starts sliding this is the
/// derivative from the adhesion side. Symbols and units as [`tangential_stress`].
#[inline]
pub fn tangential_stress_slip_derivative(
    k_x: f64,
    mu_s: f64,
    slip: f64,
    phi: f64,
    phi_f: f64,
    q_z: f64,
) -> f64 {
    let lever = k_x * (phi - phi_f);
    if (lever * slip).abs() <= mu_s * q_z {
        lever
    } else {
        0.0
    }
}

/// The textbook brush-model force for a parabolic pressure with one friction coefficient
/// (μ_s = μ_d = μ), used to check the discrete model.
///
/// ```text
/// θ = 2 k_x R φ_r² / (3 μ Fz)
/// Fx = sgn(s) μ Fz (3θσ − 3(θσ)² + (θσ)³)   for θσ ≤ 1 (partial sliding), σ = |s|
/// Fx = sgn(s) μ Fz                          for θσ > 1 (full sliding)
/// ```
///
/// Symbols: `k_x` \[N/m\], `radius` R \[m\], `phi_r` half-angle \[rad\], `mu` \[-\], `fz` \[N\],
/// `slip` s \[-\]; returns Fx \[N\]. Source: the brush model with a parabolic pressure,
/// e.g. H. B. Pacejka, *Tire and Vehicle Dynamics*, 3rd ed., section 3.2 (with the bristle
/// stiffness per unit angle of eq. (10)).
pub fn parabolic_brush_force(
    k_x: f64,
    radius: f64,
    phi_r: f64,
    mu: f64,
    fz: f64,
    slip: f64,
) -> f64 {
    let theta = 2.0 * k_x * radius * phi_r * phi_r / (3.0 * mu * fz);
    let ts = theta * slip.abs();
    let magnitude = if ts <= 1.0 {
        mu * fz * (3.0 * ts - 3.0 * ts * ts + ts * ts * ts)
    } else {
        mu * fz
    };
    if slip < 0.0 { -magnitude } else { magnitude }
}

//! Thin wrappers over `libm`, so that `std` and `no_std` builds give bit-identical results.

/// `sin x` (libm: the same bits with and without std).
#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}
/// `cos x` (libm: the same bits with and without std).
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}
#[inline]
pub(crate) fn sqrt(x: f64) -> f64 {
    libm::sqrt(x)
}
#[inline]
pub(crate) fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}
#[inline]
pub(crate) fn floor(x: f64) -> f64 {
    libm::floor(x)
}
#[inline]
pub(crate) fn tan(x: f64) -> f64 {
    libm::tan(x)
}
#[inline]
pub(crate) fn hypot(x: f64, y: f64) -> f64 {
    libm::hypot(x, y)
}
#[inline]
pub(crate) fn acos(x: f64) -> f64 {
    libm::acos(x)
}
#[inline]
pub(crate) fn asin(x: f64) -> f64 {
    libm::asin(x)
}

/// Catmull–Rom cubic interpolation between `p1` (t = 0) and `p2` (t = 1) on a uniform grid,
/// `p0` and `p3` the neighbours outside: exact for cubics' values at the nodes and
/// continuous in slope. The patch tables (in load and pressure) and the stream's resampling
/// use it.
pub(crate) fn catmull_rom(p0: f64, p1: f64, p2: f64, p3: f64, t: f64) -> f64 {
    0.5 * ((2.0 * p1)
        + (-p0 + p2) * t
        + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * t * t
        + (-p0 + 3.0 * p1 - 3.0 * p2 + p3) * t * t * t)
}

/// The vertex of the parabola through `(−1, ym)`, `(0, y0)`, `(1, yp)`: the sub-sample offset
/// of an extremum found at sample 0, clamped to `[−½, ½]` (0 when the three are collinear).
#[inline]
pub fn parabolic_vertex(ym: f64, y0: f64, yp: f64) -> f64 {
    let den = ym - 2.0 * y0 + yp;
    if den == 0.0 {
        0.0
    } else {
        (0.5 * (ym - yp) / den).clamp(-0.5, 0.5)
    }
}

/// `(sin x, cos x)` for the small angles of a belt's rotation: the Taylor series to x¹¹ and
/// x¹² in Horner form when |x| < 0.25 (truncation below 2·10⁻¹⁵ there, a dozen multiply-adds),
/// `libm` beyond.
#[inline]
pub(crate) fn sin_cos_small(x: f64) -> (f64, f64) {
    if x.abs() >= 0.25 {
        return (libm::sin(x), libm::cos(x));
    }
    // 1/n! for n = 2..12.
    const F: [f64; 11] = [
        1.0 / 2.0,
        1.0 / 6.0,
        1.0 / 24.0,
        1.0 / 120.0,
        1.0 / 720.0,
        1.0 / 5040.0,
        1.0 / 40320.0,
        1.0 / 362880.0,
        1.0 / 3628800.0,
        1.0 / 39916800.0,
        1.0 / 479001600.0,
    ];
    let x2 = x * x;
    let s = x * (1.0 - x2 * (F[1] - x2 * (F[3] - x2 * (F[5] - x2 * (F[7] - x2 * F[9])))));
    let c = 1.0 - x2 * (F[0] - x2 * (F[2] - x2 * (F[4] - x2 * (F[6] - x2 * (F[8] - x2 * F[10])))));
    (s, c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn small_angle_sine_and_cosine_match_libm() {
        for i in -1000..=1000 {
            let x = 0.3 * i as f64 / 1000.0;
            let (s, c) = sin_cos_small(x);
            assert!((s - libm::sin(x)).abs() < 3e-16, "sin {x}");
            assert!((c - libm::cos(x)).abs() < 3e-16, "cos {x}");
        }
    }
}

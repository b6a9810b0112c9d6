//! The strain's peaks over a revolution for a sweep row: the modal series and its
//! derivatives at three angles, refined on a grid.

use crate::Result;
use flexring::Error;

/// The strain `ε = k Σ (n³−n) Q_n`, its slope `∂ε/∂φ = k Σ n(n³−n) P_n` and curvature
/// `∂²ε/∂φ² = −k Σ n²(n³−n) Q_n` at three angles in one pass over the modes (k = y/R²;
/// `P_n = a_n cos nφ + b_n sin nφ`, `Q_n = a_n sin nφ − b_n cos nφ`, eq. 16 of
/// [`flexring::response::ModalResponse`]), cos nφ and sin nφ by rotation.
pub(crate) fn strain_series(a: &[f64], b: &[f64], k: f64, phi: &[f64; 3]) -> [[f64; 3]; 3] {
    // Four lanes (the last a copy) so that the loop vectorises.
    let mut acc = [[0.0; 4]; 3];
    let (mut cp, mut sp) = ([0.0; 4], [0.0; 4]);
    for l in 0..4 {
        cp[l] = flexring::numeric::math::cos(phi[l.min(2)]);
        sp[l] = flexring::numeric::math::sin(phi[l.min(2)]);
    }
    let (mut c, mut s) = ([1.0; 4], [0.0; 4]);
    for (n, (an, bn)) in a.iter().zip(b).enumerate() {
        let nf = n as f64;
        let e = flexring::modes::strain_factor(nf);
        let (w0, w1, w2) = (e, nf * e, -nf * nf * e);
        for l in 0..4 {
            let p = an * c[l] + bn * s[l];
            let q = an * s[l] - bn * c[l];
            acc[0][l] += w0 * q;
            acc[1][l] += w1 * p;
            acc[2][l] += w2 * q;
            let cn = c[l] * cp[l] - s[l] * sp[l];
            s[l] = s[l] * cp[l] + c[l] * sp[l];
            c[l] = cn;
        }
    }
    acc.map(|row| [k * row[0], k * row[1], k * row[2]])
}

/// The strain on a uniform grid of the whole ring, fine enough for the peak search: N the
/// power of two ≥ 4 (modes + 1), a quarter of the shortest modal wavelength.
pub(super) struct PeakGrid {
    n: usize,
    strain: Vec<f64>,
    eval: flexring::response::GridEvaluator,
}

impl PeakGrid {
    pub(crate) fn new(modes: usize) -> Result<PeakGrid> {
        let n = (4 * (modes + 1)).next_power_of_two();
        Ok(PeakGrid {
            n,
            strain: vec![0.0; n],
            eval: flexring::response::GridEvaluator::new(n)?,
        })
    }
}

/// The tensile peak and the compressive peaks before and after the patch centre of the
/// strain at offset `y`, as `(angle, value)`: the extremes of the strain on the
/// [`PeakGrid`] from one patch width before the leading edge to one after the trailing
/// edge, each refined by Newton's method on `∂ε/∂φ = 0` ([`strain_series`]) from the
/// parabola through the grid point and its neighbours, within one grid step either side
/// (to about 1e-13 rad; the grid point when the refined one is no better).
/// Allocation-free.
pub(crate) fn strain_peaks(
    r: &flexring::response::ModalResponse,
    y: f64,
    lead: f64,
    trail: f64,
    grid: &mut PeakGrid,
) -> Result<[(f64, f64); 3]> {
    use core::f64::consts::PI;
    let k = y / (r.radius() * r.radius());
    let n = grid.n;
    let h = 2.0 * PI / n as f64;
    let width = trail - lead;
    let (from, to) = ((lead - width).max(-PI), (trail + width).min(PI - h));
    let j_lo = ((from + PI) / h).ceil() as usize;
    let j_hi = (((to + PI) / h).floor() as usize).min(n - 1);
    let angle = |j: usize| -PI + h * j as f64;
    grid.eval.evaluate_strain(r, y, &mut grid.strain)?;
    let e = &grid.strain;
    let centre = 0.5 * (lead + trail);
    let pick = |sign: f64, lo: f64, hi: f64| -> Option<usize> {
        let mut best: Option<usize> = None;
        for j in j_lo..=j_hi {
            let phi = angle(j);
            if phi >= lo && phi <= hi && best.is_none_or(|b| sign * e[j] > sign * e[b]) {
                best = Some(j);
            }
        }
        best
    };
    let mut x = [0.0; 3];
    let mut v0 = [0.0; 3];
    let mut start = [0.0; 3];
    let signs = [1.0, -1.0, -1.0];
    for (i, (sign, lo, hi)) in [(1.0, from, to), (-1.0, from, centre), (-1.0, centre, to)]
        .into_iter()
        .enumerate()
    {
        let Some(j) = pick(sign, lo, hi) else {
            return Err(Error::InvalidChoice {
                name: "strain peaks",
                reason: "the patch is narrower than the peak grid's step",
            }
            .into());
        };
        x[i] = angle(j);
        v0[i] = e[j];
        // Newton starts from the vertex of the parabola through the grid point and its
        // neighbours (the grid covers the whole ring: indices wrap).
        let (jm, jp) = ((j + n - 1) % n, (j + 1) % n);
        start[i] = x[i] + h * flexring::numeric::math::parabolic_vertex(e[jm], e[j], e[jp]);
    }
    // Newton's method on the slope, the three peaks at once, each kept within one grid step
    // of its grid point.
    let x0 = x;
    let mut x = start;
    let (a, b) = r.coefficients();
    let mut at = x0;
    let mut v = v0;
    for _ in 0..8 {
        let [e, d1, d2] = strain_series(a, b, k, &x);
        let mut step = [0.0; 3];
        for i in 0..3 {
            if d2[i] != 0.0 && signs[i] * d2[i] < 0.0 {
                step[i] = (x[i] - d1[i] / d2[i]).clamp(x0[i] - h, x0[i] + h) - x[i];
            }
        }
        let largest = step.iter().fold(0.0f64, |m, s| m.max(s.abs()));
        if largest < 1e-8 {
            // After a step d, Newton's error is about (third / second derivative) d^2 / 2,
            // below 1e-13 rad here: take the step, and the value at it from the Taylor
            // series e + e' d + e'' d^2 / 2 (exact to O(d^3)).
            for i in 0..3 {
                let d = step[i];
                at[i] = x[i] + d;
                v[i] = e[i] + d1[i] * d + 0.5 * d2[i] * d * d;
            }
            break;
        }
        (at, v) = (x, e);
        for i in 0..3 {
            x[i] += step[i];
        }
    }
    let mut peaks = [(0.0, 0.0); 3];
    for i in 0..3 {
        // The refined point, unless it is no better than the grid's.
        peaks[i] = if signs[i] * v[i] >= signs[i] * v0[i] {
            (at[i], v[i])
        } else {
            (x0[i], v0[i])
        };
    }
    Ok(peaks)
}

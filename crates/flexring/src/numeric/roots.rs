//! Root finders: Brent's method on a bracket, a bracket found by geometric steps, and
//! bisection of a monotone function. Every solver of flexring that looks for a root uses
//! these (the geometric patch, the slip of a force, the feature-based estimate).

use crate::{Error, Result};

/// Brent's root finder on a bracket `[a, b]` with `f(a) = fa`, `f(b) = fb` of opposite signs
/// (R. P. Brent, *Algorithms for Minimization without Derivatives*, 1973, ch. 4): inverse
/// quadratic interpolation, secant or bisection steps, to `xtol` \[x's unit\]. Returns the
/// root and the iterations, `None` when `max_iter` iterations do not converge; an error of
/// `f` is passed on, and a bracket that does not change sign is an error.
pub fn brent(
    f: &mut dyn FnMut(f64) -> Result<f64>,
    mut a: f64,
    mut b: f64,
    mut fa: f64,
    mut fb: f64,
    xtol: f64,
    max_iter: usize,
) -> Result<Option<(f64, usize)>> {
    if fa == 0.0 {
        return Ok(Some((a, 0)));
    }
    if fb == 0.0 {
        return Ok(Some((b, 0)));
    }
    if (fa > 0.0) == (fb > 0.0) || !fa.is_finite() || !fb.is_finite() {
        return Err(Error::InvalidChoice {
            name: "bracket",
            reason: "f(a) and f(b) must be finite and of opposite signs",
        });
    }
    let mut c = a;
    let mut fc = fa;
    let mut d = b - a;
    let mut e = d;
    for iter in 1..=max_iter {
        if (fb > 0.0) == (fc > 0.0) {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Ok(Some((b, iter)));
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = f(b)?;
    }
    Ok(None)
}

/// Bisection of an increasing `f` on `[lo, hi]` for `f(x) = target`, `iterations` halvings
/// (60 reach the last bit of a bracket of order 1): the midpoint of the last bracket. Where
/// `target` is outside `[f(lo), f(hi)]` the result is the nearer end.
pub fn bisect_increasing(
    f: &mut dyn FnMut(f64) -> Result<f64>,
    target: f64,
    mut lo: f64,
    mut hi: f64,
    iterations: usize,
) -> Result<f64> {
    for _ in 0..iterations {
        let mid = 0.5 * (lo + hi);
        if f(mid)? < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// The first bracket of a root of `f` from `(a, f(a) = fa)` along the steps `b_k =
/// first·factor^k` (k = 0..steps), then `last`: the first `b_k` where `f` changes sign (or
/// vanishes), with the previous point: `Some((a, fa, b, fb))`. None when even `last` keeps
/// the sign of `fa`.
pub fn bracket_geometric(
    f: &mut dyn FnMut(f64) -> Result<f64>,
    (mut a, mut fa): (f64, f64),
    first: f64,
    factor: f64,
    steps: usize,
    last: f64,
) -> Result<Option<(f64, f64, f64, f64)>> {
    for k in 0..=steps {
        let b = if k < steps {
            first * libm::pow(factor, k as f64)
        } else {
            last
        };
        let fb = f(b)?;
        if (fb > 0.0) != (fa > 0.0) || fb == 0.0 {
            return Ok(Some((a, fa, b, fb)));
        }
        (a, fa) = (b, fb);
    }
    Ok(None)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root(f: fn(f64) -> f64, a: f64, b: f64) -> (f64, usize) {
        brent(&mut |x| Ok(f(x)), a, b, f(a), f(b), 1e-15, 100)
            .unwrap()
            .unwrap()
    }

    /// Known roots: the Dottie number (cos x = x), the cube root of 2, and a root at a
    /// bracket end; a bracket without a sign change is refused.
    #[test]
    fn brent_finds_known_roots() {
        let (x, it) = root(|x| libm::cos(x) - x, 0.0, 1.0);
        assert!(
            (x - 0.739_085_133_215_160_6).abs() < 1e-15,
            "{x} after {it}"
        );
        assert!(it < 12, "{it} iterations");
        let (x, _) = root(|x| x * x * x - 2.0, 0.0, 2.0);
        assert!((x - 1.259_921_049_894_873_2).abs() < 1e-15, "{x}");
        assert_eq!(root(|x| x - 1.0, 1.0, 3.0), (1.0, 0));
        let e = brent(&mut |x| Ok(x * x + 1.0), -1.0, 1.0, 2.0, 2.0, 1e-12, 50);
        assert!(matches!(
            e,
            Err(Error::InvalidChoice {
                name: "bracket",
                ..
            })
        ));
        // A function that keeps its sign change but converges slowly runs out of iterations.
        let slow = brent(
            &mut |x| Ok(libm::cbrt(x)),
            -1.0,
            2.0,
            -1.0,
            libm::cbrt(2.0),
            1e-300,
            3,
        );
        assert_eq!(slow.unwrap(), None);
    }
}

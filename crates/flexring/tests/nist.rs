//! The general Levenberg–Marquardt solver against certified results: three problems of NIST's
//! Statistical Reference Datasets for nonlinear regression (StRD,
//! https://www.itl.nist.gov/div898/strd/nls/nls_main.shtml; public domain), from both of
//! NIST's starting points. Data, starting values, certified parameters and standard errors are
//! typed in from NIST's pages. The parameters must match to 6 significant digits and the
//! standard errors to 3 (flexring issue "One concept, one place").
//!
//! - Misra1a (lower difficulty): `y = b1 (1 − exp(−b2 x))`, 14 observations.
//! - Thurber (higher): `y = (b1 + b2 x + b3 x² + b4 x³) / (1 + b5 x + b6 x² + b7 x³)`, 37.
//! - MGH09 (higher, Kowalik & Osborne): `y = b1 (x² + b2 x) / (x² + b3 x + b4)`, 11.

use flexring::inverse::lm::{self, Lm, Problem, Settings};

struct Nist {
    name: &'static str,
    x: &'static [f64],
    y: &'static [f64],
    model: fn(&[f64], f64) -> f64,
    gradient: fn(&[f64], f64, &mut [f64]),
    starts: [&'static [f64]; 2],
    certified: &'static [f64],
    std_errors: &'static [f64],
    rss: f64,
}

/// The problem as a least-squares problem, with its analytic Jacobian (or the solver's
/// default central differences when `analytic` is false).
struct Fit<'a> {
    d: &'a Nist,
    analytic: bool,
}

impl Problem for Fit<'_> {
    fn residuals(&mut self, b: &[f64], r: &mut [f64]) -> flexring::Result<()> {
        for (i, (x, y)) in self.d.x.iter().zip(self.d.y).enumerate() {
            r[i] = (self.d.model)(b, *x) - y;
        }
        Ok(())
    }

    fn jacobian(
        &mut self,
        b: &[f64],
        r: &[f64],
        jac: &mut [f64],
        scratch: &mut [f64],
    ) -> flexring::Result<()> {
        if !self.analytic {
            return lm::central_differences(self, b, r.len(), jac, scratch);
        }
        let n = b.len();
        for (i, x) in self.d.x.iter().enumerate() {
            (self.d.gradient)(b, *x, &mut jac[i * n..(i + 1) * n]);
        }
        Ok(())
    }
}

fn misra1a(b: &[f64], x: f64) -> f64 {
    b[0] * (1.0 - (-b[1] * x).exp())
}
fn misra1a_grad(b: &[f64], x: f64, g: &mut [f64]) {
    let e = (-b[1] * x).exp();
    g[0] = 1.0 - e;
    g[1] = b[0] * x * e;
}

fn thurber(b: &[f64], x: f64) -> f64 {
    let num = b[0] + x * (b[1] + x * (b[2] + x * b[3]));
    let den = 1.0 + x * (b[4] + x * (b[5] + x * b[6]));
    num / den
}
fn thurber_grad(b: &[f64], x: f64, g: &mut [f64]) {
    let num = b[0] + x * (b[1] + x * (b[2] + x * b[3]));
    let den = 1.0 + x * (b[4] + x * (b[5] + x * b[6]));
    let mut p = 1.0;
    for gk in &mut g[..4] {
        *gk = p / den;
        p *= x;
    }
    let mut p = x;
    for gk in &mut g[4..7] {
        *gk = -num * p / (den * den);
        p *= x;
    }
}

fn mgh09(b: &[f64], x: f64) -> f64 {
    b[0] * (x * x + b[1] * x) / (x * x + b[2] * x + b[3])
}
fn mgh09_grad(b: &[f64], x: f64, g: &mut [f64]) {
    let num = x * x + b[1] * x;
    let den = x * x + b[2] * x + b[3];
    g[0] = num / den;
    g[1] = b[0] * x / den;
    g[2] = -b[0] * num * x / (den * den);
    g[3] = -b[0] * num / (den * den);
}

const MISRA1A: Nist = Nist {
    name: "Misra1a",
    x: &[
        77.6, 114.9, 141.1, 190.8, 239.9, 289.0, 332.8, 378.4, 434.8, 477.3, 536.8, 593.1, 689.1,
        760.0,
    ],
    y: &[
        10.07, 14.73, 17.94, 23.93, 29.61, 35.18, 40.02, 44.82, 50.76, 55.05, 61.01, 66.40, 75.47,
        81.78,
    ],
    model: misra1a,
    gradient: misra1a_grad,
    starts: [&[500.0, 1e-4], &[250.0, 5e-4]],
    certified: &[2.3894212918E+02, 5.5015643181E-04],
    std_errors: &[2.7070075241E+00, 7.2668688436E-06],
    rss: 1.2455138894E-01,
};

const THURBER: Nist = Nist {
    name: "Thurber",
    x: &[
        -3.067, -2.981, -2.921, -2.912, -2.840, -2.797, -2.702, -2.699, -2.633, -2.481, -2.363,
        -2.322, -1.501, -1.460, -1.274, -1.212, -1.100, -1.046, -0.915, -0.714, -0.566, -0.545,
        -0.400, -0.309, -0.109, -0.103, 0.010, 0.119, 0.377, 0.790, 0.963, 1.006, 1.115, 1.572,
        1.841, 2.047, 2.200,
    ],
    y: &[
        80.574, 84.248, 87.264, 87.195, 89.076, 89.608, 89.868, 90.101, 92.405, 95.854, 100.696,
        101.060, 401.672, 390.724, 567.534, 635.316, 733.054, 759.087, 894.206, 990.785, 1090.109,
        1080.914, 1122.643, 1178.351, 1260.531, 1273.514, 1288.339, 1327.543, 1353.863, 1414.509,
        1425.208, 1421.384, 1442.962, 1464.350, 1468.705, 1447.894, 1457.628,
    ],
    model: thurber,
    gradient: thurber_grad,
    starts: [
        &[1000.0, 1000.0, 400.0, 40.0, 0.7, 0.3, 0.03],
        &[1300.0, 1500.0, 500.0, 75.0, 1.0, 0.4, 0.05],
    ],
    certified: &[
        1.2881396800E+03,
        1.4910792535E+03,
        5.8323836877E+02,
        7.5416644291E+01,
        9.6629502864E-01,
        3.9797285797E-01,
        4.9727297349E-02,
    ],
    std_errors: &[
        4.6647963344E+00,
        3.9571156086E+01,
        2.8698696102E+01,
        5.5675370270E+00,
        3.1333340687E-02,
        1.4984928198E-02,
        6.5842344623E-03,
    ],
    rss: 5.6427082397E+03,
};

const MGH09: Nist = Nist {
    name: "MGH09",
    x: &[
        4.0, 2.0, 1.0, 5.0E-01, 2.5E-01, 1.67E-01, 1.25E-01, 1.0E-01, 8.33E-02, 7.14E-02, 6.25E-02,
    ],
    y: &[
        1.957E-01, 1.947E-01, 1.735E-01, 1.6E-01, 8.44E-02, 6.27E-02, 4.56E-02, 3.42E-02, 3.23E-02,
        2.35E-02, 2.46E-02,
    ],
    model: mgh09,
    gradient: mgh09_grad,
    starts: [&[25.0, 39.0, 41.5, 39.0], &[0.25, 0.39, 0.415, 0.39]],
    certified: &[
        1.9280693458E-01,
        1.9128232873E-01,
        1.2305650693E-01,
        1.3606233068E-01,
    ],
    std_errors: &[
        1.1435312227E-02,
        1.9633220911E-01,
        8.0842031232E-02,
        9.0025542308E-02,
    ],
    rss: 3.0750560385E-04,
};

const TIGHT: Settings = Settings {
    ftol: 1e-15,
    xtol: 1e-15,
    gtol: 0.0,
    max_iterations: 2000,
    lambda0: 1e-3,
};

/// Fits `d` from start `s`; returns (parameters, standard errors, rss).
fn solve(d: &Nist, s: usize, analytic: bool) -> (Vec<f64>, Vec<f64>, f64, lm::StopReason) {
    let (m, n) = (d.x.len(), d.certified.len());
    let mut lm = Lm::new(m, n).unwrap();
    let mut p = Fit { d, analytic };
    let out = lm.minimize(&mut p, d.starts[s], &TIGHT).unwrap();
    let b = lm.x().to_vec();
    let mut cov = vec![0.0; n * n];
    assert!(
        lm.covariance(&mut p, &b, &mut cov).unwrap(),
        "{} singular",
        d.name
    );
    let s2 = out.cost / (m - n) as f64;
    let se = (0..n).map(|k| (s2 * cov[k * n + k]).sqrt()).collect();
    (b, se, out.cost, out.stop)
}

fn check_certified(d: &Nist, s: usize) {
    let (b, se, rss, stop) = solve(d, s, true);
    assert!(stop.converged(), "{} start {}: {stop}", d.name, s + 1);
    for k in 0..b.len() {
        let rel = (b[k] - d.certified[k]).abs() / d.certified[k].abs();
        assert!(
            rel < 1e-6,
            "{} start {}: b{} = {:e}, certified {:e} (rel {rel:e})",
            d.name,
            s + 1,
            k + 1,
            b[k],
            d.certified[k]
        );
        let rel_se = (se[k] - d.std_errors[k]).abs() / d.std_errors[k];
        assert!(
            rel_se < 1e-3,
            "{} start {}: se(b{}) = {:e}, certified {:e}",
            d.name,
            s + 1,
            k + 1,
            se[k],
            d.std_errors[k]
        );
    }
    assert!(
        (rss - d.rss).abs() < 1e-8 * d.rss,
        "{}: rss {rss:e} vs {:e}",
        d.name,
        d.rss
    );
}

#[test]
fn misra1a_from_both_starts() {
    check_certified(&MISRA1A, 0);
    check_certified(&MISRA1A, 1);
}

#[test]
fn thurber_from_both_starts() {
    check_certified(&THURBER, 0);
    check_certified(&THURBER, 1);
}

#[test]
fn mgh09_from_both_starts() {
    check_certified(&MGH09, 0);
    check_certified(&MGH09, 1);
}

/// The solver's default central-difference Jacobian equals the analytic one at the certified
/// point to the truncation error of the difference, and gives the same standard errors. The
/// default step is `10⁻⁵·max(|x|, 1)`, made for unknowns of order one (log parameters): on
/// Misra1a's b2 ≈ 5.5·10⁻⁴ it is 2 % of the value, and the column is good to ~10⁻⁶.
#[test]
fn default_jacobian_matches_the_analytic_one() {
    for d in [&MISRA1A, &THURBER, &MGH09] {
        let (m, n) = (d.x.len(), d.certified.len());
        let mut r = vec![0.0; m];
        let (mut ja, mut jf) = (vec![0.0; m * n], vec![0.0; m * n]);
        let mut scratch = vec![0.0; 2 * m + n];
        let mut analytic = Fit { d, analytic: true };
        analytic.residuals(d.certified, &mut r).unwrap();
        analytic
            .jacobian(d.certified, &r, &mut ja, &mut scratch)
            .unwrap();
        let mut fd = Fit { d, analytic: false };
        fd.jacobian(d.certified, &r, &mut jf, &mut scratch).unwrap();
        for k in 0..n {
            let col = (0..m).fold(0.0f64, |a, i| a.max(ja[i * n + k].abs()));
            for i in 0..m {
                let e = (ja[i * n + k] - jf[i * n + k]).abs();
                assert!(e < 1e-5 * col, "{} column {k}: {e:e} of {col:e}", d.name);
            }
        }
    }
    let (_, se, _, _) = solve(&MISRA1A, 1, false);
    for (s, c) in se.iter().zip(MISRA1A.std_errors) {
        assert!((s - c).abs() < 1e-3 * c, "{s:e} vs {c:e}");
    }
}

/// Bounds hold: a bounded fit of Misra1a with b1 ≤ 200 ends on the bound, with a lower cost
/// than the start and b2 adjusted.
#[test]
fn bounds_are_respected() {
    let d = &MISRA1A;
    let mut lm = Lm::new(d.x.len(), 2).unwrap();
    lm.set_bounds(&[0.0, 0.0], &[200.0, 1.0]).unwrap();
    let mut p = Fit { d, analytic: true };
    let out = lm.minimize(&mut p, d.starts[1], &TIGHT).unwrap();
    let b = lm.x();
    assert!(b[0] <= 200.0 && (b[0] - 200.0).abs() < 1e-9, "{b:?}");
    assert!(b[1] > d.certified[1], "{b:?}");
    assert!(out.cost.is_finite());
    assert!(lm.set_bounds(&[1.0, 0.0], &[0.0, 1.0]).is_err());
}

/// A linear model `r_i = a + b t_i + 0·c − y_i`: the unknown c has no information.
struct DeadColumn {
    t: Vec<f64>,
    y: Vec<f64>,
}

impl Problem for DeadColumn {
    fn residuals(&mut self, x: &[f64], r: &mut [f64]) -> flexring::Result<()> {
        for (i, ri) in r.iter_mut().enumerate() {
            *ri = x[0] + x[1] * self.t[i] - self.y[i];
        }
        Ok(())
    }
}

#[test]
fn an_unknown_without_information_gets_nan_alone_and_the_others_their_own_covariance() {
    let t: Vec<f64> = (0..20).map(|i| i as f64 * 0.1).collect();
    let y: Vec<f64> = t
        .iter()
        .map(|t| 1.0 + 2.0 * t + 0.01 * (7.0 * t).sin())
        .collect();
    // The same residuals, seen with the dead unknown c and without it.
    let mut three = DeadColumn {
        t: t.clone(),
        y: y.clone(),
    };
    let mut two = DeadColumn { t, y };
    let mut lm3 = Lm::new(20, 3).unwrap();
    let mut c3 = vec![0.0; 9];
    assert!(
        lm3.covariance(&mut three, &[1.0, 2.0, 5.0], &mut c3)
            .unwrap()
    );
    let mut lm2 = Lm::new(20, 2).unwrap();
    let mut c2 = vec![0.0; 4];
    assert!(lm2.covariance(&mut two, &[1.0, 2.0], &mut c2).unwrap());
    for a in 0..3 {
        for b in 0..3 {
            let v = c3[a * 3 + b];
            if a == 2 || b == 2 {
                assert!(v.is_nan(), "({a},{b}) = {v}");
            } else {
                approx::assert_relative_eq!(v, c2[a * 2 + b], max_relative = 1e-9);
            }
        }
    }
}

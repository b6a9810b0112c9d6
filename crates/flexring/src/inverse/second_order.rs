//! The accelerometer's radial reading beyond first order, as the harmonics the estimator
//! compares.
//!
//! The estimator models a revolution by the first-order reading's Fourier coefficients
//! ([`SensorKind::coefficient`]): exact for the strain gauge and the laser. The
//! accelerometer's radial reading is `a_r = −(a·e_r) cos β − (a·e_φ) sin β (+ g cos(φ + β))`
//! ([`crate::sensor`]): its first order is `−a·e_r (+ g cos φ − g β sin φ)`, and the rest,
//! products of the fields, some 1 % of its range, biased Fz by up to 0.9 % (Table 2 at
//! 3000 N). [`SecondOrder::harmonics`] gives the harmonics `0..=M` of that rest from the
//! model's modal coefficients: the three fields on P = 4(M + 1) uniform angles (the
//! products' harmonics up to 2M do not alias onto those ≤ M), the exact reading less its
//! first order, and its DFT.

use crate::sensor::{Placement, STANDARD_GRAVITY, SensorKind};
use alloc::vec;
use alloc::vec::Vec;

/// The tables and buffers of the correction for M harmonics, made once.
#[derive(Debug, Clone)]
pub(crate) struct SecondOrder {
    p: usize,
    m: usize,
    /// `cos nφ_j`, `sin nφ_j`, row n, column j.
    cos: Vec<f64>,
    sin: Vec<f64>,
    fields: [Vec<f64>; 3],
    rest: Vec<f64>,
    out: Vec<(f64, f64)>,
}

impl SecondOrder {
    /// For harmonics `0..=modes`.
    pub fn new(modes: usize) -> SecondOrder {
        let m = modes + 1;
        let p = (4 * m).next_multiple_of(8);
        let (mut cos, mut sin) = (vec![0.0; m * p], vec![0.0; m * p]);
        for n in 0..m {
            for j in 0..p {
                let phi = 2.0 * core::f64::consts::PI * (n * j % p) as f64 / p as f64;
                cos[n * p + j] = crate::math::cos(phi);
                sin[n * p + j] = crate::math::sin(phi);
            }
        }
        SecondOrder {
            p,
            m,
            cos,
            sin,
            fields: [vec![0.0; p], vec![0.0; p], vec![0.0; p]],
            rest: vec![0.0; p],
            out: vec![(0.0, 0.0); m],
        }
    }

    /// The harmonics `d_n` (reading `= Re Σ d_n e^{inφ}`) of the radial reading's part beyond
    /// first order, from the modal coefficients `a`, `b` (at least M + 1 of them are read),
    /// with gravity when `gravity` is on. Allocation-free.
    pub fn harmonics(
        &mut self,
        a: &[f64],
        b: &[f64],
        at: &Placement,
        gravity: bool,
    ) -> &[(f64, f64)] {
        let kind = SensorKind::Accelerometer;
        let (p, m) = (self.p, self.m.min(a.len()));
        for (f, field) in self.fields.iter_mut().enumerate() {
            field.fill(kind.field_constant(f, at));
            for n in 0..m {
                // α P_n + γ Q_n = cos nφ (α a − γ b) + sin nφ (α b + γ a).
                let (al, ga) = kind.field_weights(f, n, at);
                let (c, s) = (al * a[n] - ga * b[n], al * b[n] + ga * a[n]);
                let (cr, sr) = (&self.cos[n * p..(n + 1) * p], &self.sin[n * p..(n + 1) * p]);
                for ((x, cj), sj) in field.iter_mut().zip(cr).zip(sr) {
                    *x += c * cj + s * sj;
                }
            }
        }
        let g = STANDARD_GRAVITY;
        for j in 0..p {
            let (er, ep, beta) = (self.fields[0][j], self.fields[1][j], self.fields[2][j]);
            let phi = 2.0 * core::f64::consts::PI * j as f64 / p as f64;
            let exact = kind.readings([er, ep, beta], phi, gravity).0;
            let mut first = -er;
            if gravity {
                first += g * self.cos[p + j] - g * beta * self.sin[p + j];
            }
            self.rest[j] = exact - first;
        }
        for (n, d) in self.out.iter_mut().enumerate() {
            let (cr, sr) = (&self.cos[n * p..(n + 1) * p], &self.sin[n * p..(n + 1) * p]);
            let (mut re, mut im) = (0.0, 0.0);
            for ((r, cj), sj) in self.rest.iter().zip(cr).zip(sr) {
                re += r * cj;
                im -= r * sj;
            }
            let scale = if n == 0 { 1.0 } else { 2.0 } / p as f64;
            *d = (re * scale, im * scale);
        }
        &self.out
    }
}

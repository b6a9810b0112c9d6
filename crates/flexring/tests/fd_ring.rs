//! An independent check of the unilateral contact: the same ring on the same road, solved by
//! finite differences on a nodal grid instead of modal expansion, with its own contact active
//! set. The rim lowering and the contact length agree.
//!
//! ## The finite-difference ring
//! The static ring (Ω = 0, no damping) of eqs. (1)-(5) is, in the tangential displacement v
//! (w = −∂v/∂φ), the operator whose Fourier symbol is eq. (5)'s k_n with `n² → −D²`:
//!
//! ```text
//! L v = (EI/R⁴)(−D²)(1 + D²)² v + (σ/R²)(1 + D²)² v − (p0 b/R)(1 + D²) v + k_v v − k_w D² v,
//! σ = p0 b R,   L v = D q_w     (a radial load q_w [N/m] does the work ∫ q_w w = ∫ (D q_w) v)
//! ```
//!
//! discretised on N periodic nodes with the second difference for D² and the central
//! difference for D, and solved as a dense linear system (no modes anywhere). The road and the
//! tread are those of `flexring::unilateral`: the penetration
//! `p_i = δ − R(1 − cos φ_i) + w_i cos φ_i − v_i sin φ_i`, the pressure `q_i = k_t p_i` where
//! `p_i > 0`, applied as `q_w = −q / cos φ`, with `Σ q_i R h = Fz`. The active set and δ are
//! solved together: `[L − D K_A, ...; load row] [v; δ] = [0; Fz]` until no node changes.

use flexring::linalg::{lu_factor, lu_solve};
use flexring::{LoadCase, LoadModel, Model, ModelConfig, Params, Preset};

const N: usize = 720;

struct Fd {
    n: usize,
    h: f64,
    phi: Vec<f64>,
}

impl Fd {
    fn new(n: usize) -> Fd {
        let h = 2.0 * std::f64::consts::PI / n as f64;
        Fd {
            n,
            h,
            phi: (0..n)
                .map(|i| -std::f64::consts::PI + (i as f64 + 0.5) * h)
                .collect(),
        }
    }

    /// The dense matrix of an operator given by its stencil coefficients at offsets −k..k.
    fn stencil(&self, coeffs: &[f64]) -> Vec<f64> {
        let (n, k) = (self.n, coeffs.len() / 2);
        let mut m = vec![0.0; n * n];
        for i in 0..n {
            for (o, c) in coeffs.iter().enumerate() {
                let j = (i + n + o - k) % n;
                m[i * n + j] += c;
            }
        }
        m
    }

    fn mul(&self, a: &[f64], b: &[f64]) -> Vec<f64> {
        let n = self.n;
        let mut c = vec![0.0; n * n];
        for i in 0..n {
            for k in 0..n {
                let x = a[i * n + k];
                if x != 0.0 {
                    for j in 0..n {
                        c[i * n + j] += x * b[k * n + j];
                    }
                }
            }
        }
        c
    }

    /// The ring operator L of the module docs.
    fn ring(&self, p: &Params) -> Vec<f64> {
        let n = self.n;
        let h2 = self.h * self.h;
        let d2 = self.stencil(&[1.0 / h2, -2.0 / h2, 1.0 / h2]);
        let eye = self.stencil(&[1.0]);
        let one_d2: Vec<f64> = eye.iter().zip(&d2).map(|(a, b)| a + b).collect();
        let one_d2_sq = self.mul(&one_d2, &one_d2);
        let bend = self.mul(&d2, &one_d2_sq);
        let r = p.radius;
        let sigma = p.p0 * p.b * r;
        let mut l = vec![0.0; n * n];
        for idx in 0..n * n {
            l[idx] = -(p.ei / r.powi(4)) * bend[idx] + sigma / (r * r) * one_d2_sq[idx]
                - p.p0 * p.b / r * one_d2[idx]
                + p.k_v * eye[idx]
                - p.k_w * d2[idx];
        }
        l
    }
}

/// A preset with its tread as the Winkler bed of independent springs `k_t = e_t·b/t_t`
/// (the tread these tests check; the presets' own tread is the elastic layer).
fn winkler(preset: Preset) -> Params {
    let mut p = preset.params();
    p.k_t = p.layer_winkler_equivalent();
    p
}

/// The finite-difference ring pressed on the road: returns (δ, contact length, nodes).
fn fd_contact(p: &Params, fz: f64) -> (f64, f64, usize) {
    let fd = Fd::new(N);
    let (n, h, r) = (N, fd.h, p.radius);
    let l = fd.ring(p);
    // D: central difference, as a stencil matrix.
    let d = fd.stencil(&[-0.5 / h, 0.0, 0.5 / h]);
    let mut active: Vec<bool> = fd.phi.iter().map(|x| x.abs() < 0.1).collect();
    let dim = n + 1;
    let mut a = vec![0.0; dim * dim];
    let mut perm = vec![0; dim];
    let mut work = vec![0.0; dim];
    for _ in 0..100 {
        // Unknowns [v; δ]. With the penetration p = δ + g + P v (P: w cos − v sin, w = −D v)
        // and q = k_t p on the active nodes: L v − D diag(−k_t/cos φ) (δ + g + P v) = 0.
        a.fill(0.0);
        let mut rhs = vec![0.0; dim];
        for i in 0..n {
            for j in 0..n {
                a[i * dim + j] = l[i * n + j];
            }
        }
        // P = −diag(cos φ) D − diag(sin φ).
        let pm = |i: usize, j: usize| -> f64 {
            -fd.phi[i].cos() * d[i * n + j] - if i == j { fd.phi[i].sin() } else { 0.0 }
        };
        for k in 0..n {
            if !active[k] {
                continue;
            }
            let s = -p.k_t / fd.phi[k].cos(); // q_w per unit penetration
            let g = -r * (1.0 - fd.phi[k].cos());
            for i in 0..n {
                let dik = d[i * n + k];
                if dik == 0.0 {
                    continue;
                }
                // − D_ik s (δ + g_k + Σ_j P_kj v_j)
                for j in 0..n {
                    let pkj = pm(k, j);
                    if pkj != 0.0 {
                        a[i * dim + j] -= dik * s * pkj;
                    }
                }
                a[i * dim + n] -= dik * s;
                rhs[i] += dik * s * g;
            }
            // Load row: Σ k_t (δ + g + P v) R h = Fz.
            let c = p.k_t * r * h;
            for j in 0..n {
                a[n * dim + j] += c * pm(k, j);
            }
            a[n * dim + n] += c;
            rhs[n] -= c * g;
        }
        rhs[n] += fz;
        assert!(
            lu_factor(&mut a, dim, &mut perm, 1e-15),
            "FD system singular"
        );
        lu_solve(&a, dim, &perm, &mut rhs, &mut work);
        let delta = rhs[n];
        let v = &rhs[..n];
        let pen: Vec<f64> = (0..n)
            .map(|k| {
                let pv: f64 = (0..n).map(|j| pm(k, j) * v[j]).sum();
                delta - r * (1.0 - fd.phi[k].cos()) + pv
            })
            .collect();
        let next: Vec<bool> = pen.iter().map(|x| *x > 0.0).collect();
        if next == active {
            let first = active.iter().position(|x| *x).unwrap();
            let last = active.iter().rposition(|x| *x).unwrap();
            let (lead, trail) = (fd.phi[first] - 0.5 * h, fd.phi[last] + 0.5 * h);
            // The road-plane extent of the deformed edges, as the modal solver reports it.
            let x = |phi: f64, k: usize| {
                let w = -(0..n).map(|j| d[k * n + j] * v[j]).sum::<f64>();
                -(r + w) * phi.sin() - v[k] * phi.cos()
            };
            let length = x(lead, first) - x(trail, last);
            return (delta, length, last - first + 1);
        }
        active = next;
    }
    panic!("the FD contact did not settle");
}

#[test]
fn the_unilateral_contact_agrees_with_a_finite_difference_ring() {
    for (preset, fz) in [
        (Preset::Table2, 3000.0),
        (Preset::Int2, 1000.0),
        (Preset::Int1, 2000.0),
    ] {
        let p = winkler(preset);
        let (fd_delta, fd_length, nodes) = fd_contact(&p, fz);
        let mut m = Model::new(&p, ModelConfig::converged(&p, 0.0)).unwrap();
        let s = m
            .solve(&LoadCase {
                fz_n: fz,
                load: LoadModel::Unilateral,
                ..LoadCase::default()
            })
            .unwrap();
        let dd = (s.rim_lowering_m - fd_delta) / fd_delta;
        let dl = (s.contact_length_m - fd_length) / fd_length;
        eprintln!(
            "{preset:?} {fz} N: delta {:.4} mm (FD {:.4}, {:+.2} %), length {:.2} mm (FD {:.2}, {:+.2} %, {nodes} nodes)",
            s.rim_lowering_m * 1e3,
            fd_delta * 1e3,
            100.0 * dd,
            s.contact_length_m * 1e3,
            fd_length * 1e3,
            100.0 * dl
        );
        assert!(
            dd.abs() < 0.01,
            "{preset:?}: delta {} vs FD {fd_delta}",
            s.rim_lowering_m
        );
        // The FD grid's edges are known to a node (2π/720 rad, 2.6 mm on table2).
        let node = p.radius * 2.0 * std::f64::consts::PI / N as f64;
        assert!(
            (s.contact_length_m - fd_length).abs() < 2.5 * node,
            "{preset:?}: length {} vs FD {fd_length}",
            s.contact_length_m
        );
    }
}

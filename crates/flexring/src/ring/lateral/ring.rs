//! The out-of-plane ring's modes, eq. (L3), and its response to lateral loads.

use super::LateralParams;
use crate::math::{cos, sin};
use crate::{Error, Params, Result};
use alloc::vec;
use alloc::vec::Vec;
use core::f64::consts::PI;

/// A complex number as (re, im).
type C = (f64, f64);

fn mul(a: C, b: C) -> C {
    (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0)
}

/// `a / b` by Smith's method (no overflow of `|b|²`).
fn div(a: C, b: C) -> C {
    if b.1.abs() <= b.0.abs() {
        let r = b.1 / b.0;
        let d = b.0 + b.1 * r;
        ((a.0 + a.1 * r) / d, (a.1 - a.0 * r) / d)
    } else {
        let r = b.0 / b.1;
        let d = b.0 * r + b.1;
        ((a.0 * r + a.1) / d, (a.1 * r - a.0) / d)
    }
}

/// [`LateralRing::kernel`] on a uniform grid, read by Catmull–Rom interpolation (its
/// error, some 1e-9 of the kernel's range at the brush's grid, is checked in
/// tests/lateral.rs).
#[derive(Debug, Clone)]
pub struct KernelTable {
    span: f64,
    h: f64,
    values: Vec<f64>,
}

impl KernelTable {
    /// The kernel at `delta` \[rad\], or None outside the table (less a step at each end).
    pub fn at(&self, delta: f64) -> Option<f64> {
        let x = (delta + self.span) / self.h;
        let i = crate::math::floor(x);
        if !(i >= 1.0 && i + 2.0 < self.values.len() as f64) {
            return None;
        }
        let (k, t) = (i as usize, x - i);
        let v = &self.values;
        Some(crate::math::catmull_rom(
            v[k - 1],
            v[k],
            v[k + 1],
            v[k + 2],
            t,
        ))
    }
}

/// The out-of-plane ring of one tire at one speed: the inverse `H_n` of each mode's 2×2
/// matrix of eq. (L3), n = 0..=modes (plan once, then any number of load cases).
#[derive(Debug, Clone)]
pub struct LateralRing {
    radius: f64,
    /// Per mode: H_uu, H_uθ, H_θu, H_θθ, each (re, im).
    h: Vec<[C; 4]>,
    /// The modal loads of the last [`LateralRing::respond`], (Q_n, M_n) per mode.
    work: Vec<[C; 2]>,
    /// `lim n² H_θθ,n = R²/GJ` \[m²/N\]: the twist's compliance to a moment falls only as
    /// n⁻², so a point moment's series gets its tail in closed form.
    twist_tail: f64,
}

/// `H_n`, the inverse of mode n's 2×2 matrix of eq. (L3), for `params` with the out-of-plane
/// keys `lateral` rolling at `speed_kmh` \[km/h\]: an error where the matrix overflows.
fn mode_inverse(
    params: &Params,
    lateral: &LateralParams,
    speed_kmh: f64,
    n: usize,
) -> Result<[C; 4]> {
    let r = params.radius;
    let omega = speed_kmh / 3.6 / r;
    let tension = params.p0 * params.b * r;
    let c_y = params.c_w * lateral.k_y / params.k_w;
    let c_t = params.c_w * lateral.k_theta / params.k_w;
    let (ei, gj) = (lateral.ei_lat, lateral.gj);
    let nf = n as f64;
    let n2 = nf * nf;
    let r2 = r * r;
    let kuu = ei * n2 * n2 / (r2 * r2) + gj * n2 / (r2 * r2) + tension * n2 / r2 + lateral.k_y;
    let kut = (ei + gj) * n2 / (r2 * r);
    let ktt = ei / r2 + gj * n2 / r2 + lateral.k_theta;
    let a: C = (kuu, nf * omega * c_y);
    let d: C = (ktt, nf * omega * c_t);
    // K_uu K_θθ − K_uθ², expanded so that nothing cancels: the bending and torsion
    // terms leave `EI_lat GJ n²(n² − 1)²/R⁶` (zero for the rigid tilt n = 1).
    let r6 = r2 * r2 * r2;
    let det_static = ei * gj * n2 * (n2 - 1.0) * (n2 - 1.0) / r6
        + (ei * n2 * n2 + gj * n2) * lateral.k_theta / (r2 * r2)
        + (tension * n2 / r2 + lateral.k_y) * ktt;
    let det: C = (det_static - a.1 * d.1, a.1 * d.0 + d.1 * a.0);
    if !(det.0.is_finite() && det.1.is_finite() && kuu.is_finite() && ktt.is_finite())
        || (det.0 == 0.0 && det.1 == 0.0)
    {
        return Err(Error::InvalidParameter {
            name: "ei_lat",
            value: ei,
            reason: "the out-of-plane stiffnesses (ei_lat, gj, k_y, k_theta) are so large \
                     or so small that a mode's matrix overflows",
        });
    }
    let huu = div(d, det);
    let hut = div((-kut, 0.0), det);
    let htt = div(a, det);
    Ok([huu, hut, hut, htt])
}

/// Every mode's [`mode_inverse`] into `h` (mode n at `h[n]`).
fn fill_modes(
    params: &Params,
    lateral: &LateralParams,
    speed_kmh: f64,
    h: &mut [[C; 4]],
) -> Result<()> {
    for (n, hn) in h.iter_mut().enumerate() {
        *hn = mode_inverse(params, lateral, speed_kmh, n)?;
    }
    Ok(())
}

impl LateralRing {
    /// The ring of `params` with the out-of-plane keys `lateral`, rolling at `speed_kmh`
    /// \[km/h\], with modes `0..=modes` (1 ≤ modes ≤ [`crate::config::MAX_MODES`]).
    pub fn new(
        params: &Params,
        lateral: &LateralParams,
        speed_kmh: f64,
        modes: usize,
    ) -> Result<LateralRing> {
        params.validate()?;
        lateral.validate()?;
        crate::rules::SPEED_KMH.check(speed_kmh)?;
        if modes == 0 || modes > crate::config::MAX_MODES {
            return Err(Error::InvalidInput {
                name: "modes",
                value: modes as f64,
                reason: "number of modes must be between 1 and 20000",
            });
        }
        let mut h = vec![[(0.0, 0.0); 4]; modes + 1];
        fill_modes(params, lateral, speed_kmh, &mut h)?;
        Ok(LateralRing {
            radius: params.radius,
            twist_tail: params.radius * params.radius / lateral.gj,
            h,
            work: vec![[(0.0, 0.0); 2]; modes + 1],
        })
    }

    /// The ring re-planned in place for another tire or speed (as [`LateralRing::new`], the
    /// same modes): what the sensor FMU does when the pressure or the speed moves.
    /// Allocation-free; on an error the ring is as it was.
    pub fn set_tire(
        &mut self,
        params: &Params,
        lateral: &LateralParams,
        speed_kmh: f64,
    ) -> Result<()> {
        params.validate()?;
        lateral.validate()?;
        crate::rules::SPEED_KMH.check(speed_kmh)?;
        // Every mode checked before one is written.
        for n in 0..self.h.len() {
            mode_inverse(params, lateral, speed_kmh, n)?;
        }
        fill_modes(params, lateral, speed_kmh, &mut self.h)?;
        self.radius = params.radius;
        self.twist_tail = params.radius * params.radius / lateral.gj;
        Ok(())
    }

    /// The highest mode.
    pub fn modes(&self) -> usize {
        self.h.len() - 1
    }

    /// The response `(u, θ)` \[m, rad\] at `phi` \[rad\] to a point force `force_n` \[N\]
    /// along `e_y` and a point moment `moment_nm` \[N m\] about `e_φ`, both at `at_rad`:
    /// eq. (L3) summed over the modes, `u = (1/πR) Σ ε_n Re((H_uu F + H_uθ M) e^{in(φ−φ')})`,
    /// ε_0 = ½, ε_n = 1. The twist under a point moment has a kink (its compliance falls as
    /// `R²/(GJ n²)`): the series of that leading term beyond the last mode is added in closed
    /// form, `Σ_{n≥1} cos(nx)/n² = π²/6 − π|x|/2 + x²/4` for |x| ≤ π.
    pub fn point_response(
        &self,
        force_n: f64,
        moment_nm: f64,
        at_rad: f64,
        phi: f64,
    ) -> (f64, f64) {
        let (mut u, mut t) = (0.0, 0.0);
        let delta = phi - at_rad;
        let (c1, s1) = (cos(delta), sin(delta));
        let mut e: C = (1.0, 0.0);
        let mut partial = 0.0;
        for (n, hn) in self.h.iter().enumerate() {
            let w = if n == 0 { 0.5 } else { 1.0 };
            let fu = (
                hn[0].0 * force_n + hn[1].0 * moment_nm,
                hn[0].1 * force_n + hn[1].1 * moment_nm,
            );
            let ft = (
                hn[2].0 * force_n + hn[3].0 * moment_nm,
                hn[2].1 * force_n + hn[3].1 * moment_nm,
            );
            u += w * mul(fu, e).0;
            t += w * mul(ft, e).0;
            if n > 0 {
                partial += e.0 / (n * n) as f64;
            }
            e = mul(e, (c1, s1));
        }
        // The wrapped |x| in [0, π].
        let x = crate::math::atan2(s1, c1).abs();
        let whole = PI * PI / 6.0 - PI * x / 2.0 + x * x / 4.0;
        t += moment_nm * self.twist_tail * (whole - partial);
        let scale = 1.0 / (PI * self.radius);
        (u * scale, t * scale)
    }

    /// The lateral displacement \[m\] at an angle `delta` \[rad\] past a unit lateral force
    /// (1 N) applied `lever` \[m\] outward of the centreline (so with the moment `−lever`
    /// about `e_φ`), without the mode n = 0: the contact kernel of [`super::LateralContact`],
    /// which uses only differences of displacements in the patch, where the uniform
    /// translation `1/(2πR k_y)` cancels (and, for a soft `k_y`, would swamp the rest).
    pub fn kernel(&self, lever: f64, delta: f64) -> f64 {
        let (c1, s1) = (cos(delta), sin(delta));
        let mut e: C = (c1, s1);
        let mut u = 0.0;
        for hn in &self.h[1..] {
            let f = (hn[0].0 - lever * hn[1].0, hn[0].1 - lever * hn[1].1);
            u += mul(f, e).0;
            e = mul(e, (c1, s1));
        }
        u / (PI * self.radius)
    }

    /// [`LateralRing::kernel`] tabulated on `points + 1` uniform angles over `[−span, span]`
    /// \[rad\] (plan once: the brush then interpolates it for any patch).
    ///
    /// The series at the table's angles by Clenshaw's recurrence, eight angles to a pass:
    /// with `f_n = H_uu,n − ℓ H_uθ,n`, `Re Σ_{n≥1} f_n e^{inδ} = (y₁ cos δ − y₂) − z₁ sin δ`,
    /// `y_k = Re f_k + 2cos δ y_{k+1} − y_{k+2}` (and z with `Im f_k`) from the last mode
    /// down: four flops per mode and angle, no sine or cosine per term (a complex product
    /// per term in [`LateralRing::kernel`]).
    pub fn kernel_table(&self, lever: f64, span: f64, points: usize) -> KernelTable {
        let mut table = KernelTable {
            span,
            h: 2.0 * span / points as f64,
            values: vec![0.0; points + 1],
        };
        self.kernel_table_into(lever, &mut table);
        table
    }

    /// [`LateralRing::kernel_table`] written into `table` (its span and points kept):
    /// allocation-free, for a ring re-planned in place.
    pub fn kernel_table_into(&self, lever: f64, table: &mut KernelTable) {
        const LANES: usize = 8;
        let (span, h) = (table.span, table.h);
        let scale = 1.0 / (PI * self.radius);
        for (chunk, block) in table.values.chunks_mut(LANES).enumerate() {
            let (mut c2, mut cs, mut sn) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
            for l in 0..LANES {
                let delta = -span + (chunk * LANES + l) as f64 * h;
                (cs[l], sn[l]) = (cos(delta), sin(delta));
                c2[l] = 2.0 * cs[l];
            }
            let (mut y1, mut y2, mut z1, mut z2) =
                ([0.0; LANES], [0.0; LANES], [0.0; LANES], [0.0; LANES]);
            for hn in self.h[1..].iter().rev() {
                let f = (hn[0].0 - lever * hn[1].0, hn[0].1 - lever * hn[1].1);
                for l in 0..LANES {
                    let y0 = f.0 + c2[l] * y1[l] - y2[l];
                    let z0 = f.1 + c2[l] * z1[l] - z2[l];
                    (y2[l], y1[l]) = (y1[l], y0);
                    (z2[l], z1[l]) = (z1[l], z0);
                }
            }
            for (l, v) in block.iter_mut().enumerate() {
                *v = scale * ((y1[l] * cs[l] - y2[l]) - z1[l] * sn[l]);
            }
        }
    }

    /// The response at `phi_out` to point forces `forces` \[N\] along `e_y` at `phi_in`, each
    /// applied `lever` \[m\] outward of the centreline: `u_out` \[m\], `theta_out` \[rad\].
    /// Allocation-free. An error if the lengths differ.
    pub fn respond(
        &mut self,
        lever: f64,
        phi_in: &[f64],
        forces: &[f64],
        phi_out: &[f64],
        u_out: &mut [f64],
        theta_out: &mut [f64],
    ) -> Result<()> {
        self.project(lever, phi_in, forces)?;
        self.evaluate(phi_out, u_out, theta_out, None)
    }

    /// [`LateralRing::respond`] and the second derivatives along φ, `∂²u/∂φ²` \[m/rad²\] and
    /// `∂²θ/∂φ²` \[1/rad\] (mode n times `−n²`), for the sensors' curvature and acceleration.
    /// Allocation-free.
    #[allow(clippy::too_many_arguments)]
    pub fn respond_with_second(
        &mut self,
        lever: f64,
        phi_in: &[f64],
        forces: &[f64],
        phi_out: &[f64],
        (u_out, theta_out): (&mut [f64], &mut [f64]),
        (u_pp_out, theta_pp_out): (&mut [f64], &mut [f64]),
    ) -> Result<()> {
        self.project(lever, phi_in, forces)?;
        self.evaluate(phi_out, u_out, theta_out, Some((u_pp_out, theta_pp_out)))
    }

    /// The harmonics n = 0..out.len() (at most the modes) of `(u, θ)` under point forces
    /// `forces` \[N\] at `phi_in`, each `lever` \[m\] outward: `u = Re Σ U_n e^{inφ}` with
    /// `out[n] = [U_n, Θ_n]` (as (re, im)). On a uniform grid by Goertzel's recurrence
    /// ([`crate::numeric::dft`], 3 flops per force and harmonic), else by the phase factors'
    /// recurrence (a complex product per force and harmonic). Allocation-free; extra entries
    /// are zeroed.
    pub fn harmonics(&self, lever: f64, phi_in: &[f64], forces: &[f64], out: &mut [[C; 2]]) {
        let k = out.len().min(self.h.len());
        for o in out.iter_mut() {
            *o = [(0.0, 0.0); 2];
        }
        // Q_n = Σ P_j e^{−inφ_j}, into out[n][0] first: on a uniform grid (a brush's patch)
        // by Goertzel's recurrence, else by recurrence of each point's phase factors.
        let m = phi_in.len().min(forces.len());
        let grid = crate::numeric::dft::uniform_step(&phi_in[..m], 1e-12);
        if let Some(dphi) = grid {
            crate::numeric::dft::uniform_dft_each(&forces[..m], phi_in[0], dphi, k, |n, x| {
                out[n][0] = x
            });
        } else {
            for (p, f) in phi_in.iter().zip(forces) {
                let step: C = (cos(*p), -sin(*p));
                let mut e: C = (1.0, 0.0);
                for o in out[..k].iter_mut() {
                    o[0].0 += f * e.0;
                    o[0].1 += f * e.1;
                    e = mul(e, step);
                }
            }
        }
        for (n, o) in out[..k].iter_mut().enumerate() {
            let q = o[0];
            let hn = self.h[n];
            let m = (-lever * q.0, -lever * q.1);
            let u = mul(hn[0], q);
            let um = mul(hn[1], m);
            let t = mul(hn[2], q);
            let tm = mul(hn[3], m);
            let eps = if n == 0 { 0.5 } else { 1.0 } / (PI * self.radius);
            *o = [
                (eps * (u.0 + um.0), eps * (u.1 + um.1)),
                (eps * (t.0 + tm.0), eps * (t.1 + tm.1)),
            ];
        }
    }

    /// The modal loads of the point forces (with their lever's moments) times `H_n`, into
    /// `work`, scaled by `ε_n/(πR)`: [`LateralRing::harmonics`] over every mode.
    fn project(&mut self, lever: f64, phi_in: &[f64], forces: &[f64]) -> Result<()> {
        if phi_in.len() != forces.len() {
            return Err(Error::BufferLength {
                name: "forces",
                expected: phi_in.len(),
                got: forces.len(),
            });
        }
        let mut work = core::mem::take(&mut self.work);
        self.harmonics(lever, phi_in, forces, &mut work);
        self.work = work;
        Ok(())
    }

    /// u and θ at `phi_out` from `work` and, with `second`, their second φ-derivatives
    /// (mode n times `−n²`), in one pass.
    ///
    /// `Re Σ_n W_n e^{inφ} = Re W_0 + (y₁ cos φ − y₂) − z₁ sin φ` by Clenshaw's recurrence
    /// `y_k = Re W_k + 2cos φ y_{k+1} − y_{k+2}` (z with `Im W_k`) from the last mode down,
    /// eight angles to a pass: three flops per mode, series and angle, one sine and cosine
    /// per angle (instead of one per mode and angle).
    fn evaluate(
        &self,
        phi_out: &[f64],
        u_out: &mut [f64],
        theta_out: &mut [f64],
        mut second: Option<(&mut [f64], &mut [f64])>,
    ) -> Result<()> {
        let mut lens = [
            ("u_out", u_out.len()),
            ("theta_out", theta_out.len()),
            ("", 0),
            ("", 0),
        ];
        if let Some((a, b)) = &second {
            lens[2] = ("u_pp_out", a.len());
            lens[3] = ("theta_pp_out", b.len());
        }
        for (name, len) in lens.iter().take(if second.is_some() { 4 } else { 2 }) {
            if *len != phi_out.len() {
                return Err(Error::BufferLength {
                    name,
                    expected: phi_out.len(),
                    got: *len,
                });
            }
        }
        const LANES: usize = 8;
        // The series: u, θ, and (with `second`) u'', θ''.
        let series = if second.is_some() { 4 } else { 2 };
        for (chunk, phis) in phi_out.chunks(LANES).enumerate() {
            let (mut cs, mut sn, mut c2) = ([0.0; LANES], [0.0; LANES], [0.0; LANES]);
            for (l, p) in phis.iter().enumerate() {
                (cs[l], sn[l]) = (cos(*p), sin(*p));
                c2[l] = 2.0 * cs[l];
            }
            // [series][re/im][lane] for y_{k+1} and y_{k+2}.
            let mut y1 = [[[0.0; LANES]; 2]; 4];
            let mut y2 = [[[0.0; LANES]; 2]; 4];
            for (n, w) in self.work.iter().enumerate().skip(1).rev() {
                let nn = -((n * n) as f64);
                let coef = [
                    w[0],
                    w[1],
                    (nn * w[0].0, nn * w[0].1),
                    (nn * w[1].0, nn * w[1].1),
                ];
                for q in 0..series {
                    let (re, im) = coef[q];
                    for l in 0..LANES {
                        let a = re + c2[l] * y1[q][0][l] - y2[q][0][l];
                        let b = im + c2[l] * y1[q][1][l] - y2[q][1][l];
                        y2[q][0][l] = y1[q][0][l];
                        y1[q][0][l] = a;
                        y2[q][1][l] = y1[q][1][l];
                        y1[q][1][l] = b;
                    }
                }
            }
            let w0 = self.work.first().copied().unwrap_or([(0.0, 0.0); 2]);
            let at = chunk * LANES;
            for l in 0..phis.len() {
                let v = |q: usize| (y1[q][0][l] * cs[l] - y2[q][0][l]) - y1[q][1][l] * sn[l];
                u_out[at + l] = w0[0].0 + v(0);
                theta_out[at + l] = w0[1].0 + v(1);
                if let Some((a, b)) = second.as_mut() {
                    a[at + l] = v(2);
                    b[at + l] = v(3);
                }
            }
        }
        Ok(())
    }
}

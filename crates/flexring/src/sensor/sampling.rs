//! [`SensorPlan`]: the sampled signal of one sensor, by Bluestein's chirp-z transform.
//!
//! See the [module docs](super) for the readings and the fast sampling.

use super::{MIN_SAMPLES_PER_PATCH, Placement, SensorKind, wrap_angle};
use crate::response::ModalResponse;
use crate::{Error, LoadCase, Model, Params, Result, Summary};
use core::f64::consts::PI;

/// How a signal is sampled.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sampling {
    /// Sample rate f_s \[Hz\] > 0.
    pub sample_rate_hz: f64,
    /// Length of the record in revolutions (> 0; need not be whole).
    pub revolutions: f64,
    /// Fixed-frame angle of the sensor at t = 0, `φ_mount` \[rad\]. The default −π puts the
    /// sensor at the top, so that the patch passes in the middle of the first revolution.
    pub mount_angle_rad: f64,
    /// Add gravity to the accelerometer reading.
    pub gravity: bool,
    /// Offset y of the strain gauge or accelerometer from the ring mid-surface, outward \[m\]
    /// (−h/2 is the inner liner).
    pub sensor_offset_m: f64,
}

impl Sampling {
    /// One revolution at `sample_rate_hz`, mounted at −π, no gravity, on the inner liner of
    /// `params`.
    pub fn new(params: &Params, sample_rate_hz: f64) -> Sampling {
        Sampling {
            sample_rate_hz,
            revolutions: 1.0,
            mount_angle_rad: -PI,
            gravity: false,
            sensor_offset_m: params.inner_liner_offset(),
        }
    }
}

/// The plan for sampling one sensor: times, angles and the transforms, made once.
#[derive(Debug)]
pub struct SensorPlan {
    kind: SensorKind,
    at: Placement,
    speed_kmh: f64,
    gravity: bool,
    sample_rate_hz: f64,
    n: usize,
    mount: f64,
    dphi: f64,
    modes: usize,
    /// The accelerometer's third field (β) at the samples (the chirp-z path's).
    #[cfg(feature = "std")]
    third: alloc::vec::Vec<f64>,
    #[cfg(feature = "std")]
    chirp: chirp::Chirp,
}

impl SensorPlan {
    /// Plans the sampling of `kind` for a tire `params` rolling at `speed_kmh` \[km/h\] > 0 with
    /// modes `0..=modes` (as the [`crate::Model`] that makes the response). Allocates.
    pub fn new(
        params: &Params,
        speed_kmh: f64,
        modes: usize,
        kind: SensorKind,
        sampling: &Sampling,
    ) -> Result<SensorPlan> {
        params.validate()?;
        crate::rules::ROLLING_SPEED_KMH.check(speed_kmh)?;
        let fs = crate::rules::SAMPLE_RATE_HZ.check(sampling.sample_rate_hz)?;
        let revs = crate::rules::REVOLUTIONS.check(sampling.revolutions)?;
        crate::rules::MOUNT_ANGLE_RAD.check(sampling.mount_angle_rad)?;
        params.check_sensor_offset(sampling.sensor_offset_m)?;
        let omega = crate::kmh_to_mps(speed_kmh) / params.radius;
        let per_rev = fs * 2.0 * PI / omega;
        let total = revs * per_rev;
        if total > crate::config::MAX_RECORD_SAMPLES as f64 {
            return Err(Error::InvalidInput {
                name: "samples",
                value: libm::ceil(total),
                reason: "a record has at most 10 million samples (sample_rate_hz x revolutions x \
                         the revolution's time, config::MAX_RECORD_SAMPLES): lower the rate or \
                         the revolutions",
            });
        }
        let n = (libm::ceil(total - 1e-9) as usize).max(1);
        let dphi = omega / fs;
        let mount = sampling.mount_angle_rad;
        Ok(SensorPlan {
            kind,
            at: Placement {
                radius_m: params.radius,
                sensor_offset_m: sampling.sensor_offset_m,
                omega_rad_per_s: omega,
            },
            speed_kmh,
            gravity: sampling.gravity,
            sample_rate_hz: fs,
            n,
            mount,
            dphi,
            modes,
            #[cfg(feature = "std")]
            third: if kind.field_count() > 2 {
                alloc::vec![0.0; n]
            } else {
                alloc::vec::Vec::new()
            },
            #[cfg(feature = "std")]
            chirp: chirp::Chirp::new(n, modes, mount, dphi),
        })
    }

    /// The sensor.
    pub fn kind(&self) -> SensorKind {
        self.kind
    }

    /// Number of samples N.
    pub fn len(&self) -> usize {
        self.n
    }

    /// Always false: a plan has at least one sample.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Rolling speed \[km/h\].
    pub fn speed_kmh(&self) -> f64 {
        self.speed_kmh
    }

    /// Ω = V/R \[rad/s\].
    pub fn omega(&self) -> f64 {
        self.at.omega_rad_per_s
    }

    /// The revolution period `T = 2π/Ω` \[s\].
    pub fn period_s(&self) -> f64 {
        2.0 * PI / self.at.omega_rad_per_s
    }

    /// Samples per revolution `f_s T` (not a whole number in general).
    pub fn samples_per_revolution(&self) -> f64 {
        self.sample_rate_hz * self.period_s()
    }

    /// Highest mode number the plan was made for.
    pub fn modes(&self) -> usize {
        self.modes
    }

    /// Time of sample j \[s\].
    pub fn time(&self, j: usize) -> f64 {
        j as f64 / self.sample_rate_hz
    }

    /// Fixed-frame angle of the sensor at sample j, wrapped into `[−π, π)` \[rad\].
    pub fn angle(&self, j: usize) -> f64 {
        wrap_angle(self.mount + self.dphi * j as f64)
    }

    /// The minimum sample rate \[Hz\] that puts [`MIN_SAMPLES_PER_PATCH`] samples across a
    /// patch of half-angle `phi_r` \[rad\]: `8 Ω / (2 φ_r)`.
    pub fn minimum_sample_rate_hz(&self, phi_r: f64) -> f64 {
        MIN_SAMPLES_PER_PATCH * self.at.omega_rad_per_s / (2.0 * phi_r)
    }

    /// Rejects a sample rate that would alias the contact patch (fewer than 8 samples across
    /// it), naming the minimum rate.
    pub fn check_patch_resolution(&self, phi_r: f64) -> Result<()> {
        let min = self.minimum_sample_rate_hz(phi_r);
        if self.sample_rate_hz < min {
            return Err(Error::Aliasing {
                sample_rate_hz: self.sample_rate_hz,
                minimum_hz: min,
                samples_per_patch: 2.0 * phi_r / self.dphi,
            });
        }
        Ok(())
    }

    /// Samples the signal of `response` (a solve of a model with the same parameters, speed
    /// and number of modes) into the caller's buffers: the first channel into `ch1`, and for
    /// the accelerometer the tangential channel into `ch2` (each of length [`Self::len`];
    /// `ch2` may be empty for the other sensors). Allocation-free.
    pub fn sample(
        &mut self,
        response: &ModalResponse,
        ch1: &mut [f64],
        ch2: &mut [f64],
    ) -> Result<()> {
        if response.modes() != self.modes {
            return Err(Error::BufferLength {
                name: "response modes",
                expected: self.modes,
                got: response.modes(),
            });
        }
        check(ch1, self.n, "signal")?;
        if self.kind == SensorKind::Accelerometer {
            check(ch2, self.n, "tangential signal")?;
        }
        self.channels(response, ch1, ch2);
        Ok(())
    }

    /// Solves `case` on `model` and samples this plan's signal into `ch1` (and `ch2` for the
    /// accelerometer's tangential axis), after checking that the plan matches the model
    /// (speed, modes) and that its sample rate resolves the contact patch. Allocation-free.
    pub fn signal(
        &mut self,
        model: &mut Model,
        case: &LoadCase,
        ch1: &mut [f64],
        ch2: &mut [f64],
    ) -> Result<Summary> {
        if self.modes != model.basis().modes() {
            return Err(Error::InvalidInput {
                name: "modes",
                value: self.modes as f64,
                reason: "the sensor plan was made for another number of modes",
            });
        }
        let v = model.basis().speed_kmh();
        if (self.speed_kmh - v).abs() > 1e-12 * self.speed_kmh {
            return Err(Error::InvalidInput {
                name: "speed_kmh",
                value: self.speed_kmh,
                reason: "the sensor plan was made for another speed than the model",
            });
        }
        let summary = model.solve(case)?;
        self.check_patch_resolution(summary.patch_half_angle_rad)?;
        self.sample(model.response(), ch1, ch2)?;
        Ok(summary)
    }

    /// Evaluates the sensor's fields at every sample angle (by chirp-z with `std`, two
    /// fields per pass; by the modal series sample by sample without) and turns them into
    /// the readings ([`SensorKind::readings`]). The accelerometer's three fields go into
    /// `out1`, `out2` and the plan's own buffer, then become its two channels.
    fn channels(&mut self, response: &ModalResponse, out1: &mut [f64], out2: &mut [f64]) {
        let (kind, at) = (self.kind, self.at);
        let fields = kind.field_count();
        #[cfg(feature = "std")]
        {
            let (a, b) = response.coefficients();
            let d = |f: usize, n: usize| kind.field_coefficient(f, n, a[n], b[n], &at);
            if fields == 1 {
                self.chirp
                    .evaluate(|n| (d(0, n), (0.0, 0.0)), out1, &mut []);
            } else {
                self.chirp.evaluate(|n| (d(0, n), d(1, n)), out1, out2);
                let third = &mut self.third[..self.n];
                self.chirp
                    .evaluate(|n| (d(2, n), (0.0, 0.0)), third, &mut []);
            }
        }
        #[cfg(not(feature = "std"))]
        {
            for j in 0..self.n {
                let phi = self.mount + self.dphi * j as f64;
                // The angles are finite by construction: read_at cannot fail here.
                let (c1, c2) = kind
                    .read_at(response, phi, &at, self.gravity)
                    .unwrap_or((f64::NAN, f64::NAN));
                out1[j] = c1;
                if fields > 1 {
                    out2[j] = c2;
                }
            }
        }
        #[cfg(feature = "std")]
        if fields > 1 {
            for j in 0..self.n {
                let phi = self.mount + self.dphi * j as f64;
                let (ar, at) = kind.readings([out1[j], out2[j], self.third[j]], phi, self.gravity);
                out1[j] = ar;
                out2[j] = at;
            }
        }
    }
}

fn check(buf: &[f64], n: usize, name: &'static str) -> Result<()> {
    if buf.len() != n {
        return Err(Error::BufferLength {
            name,
            expected: n,
            got: buf.len(),
        });
    }
    Ok(())
}

#[cfg(feature = "std")]
mod chirp {
    //! Bluestein's chirp-z evaluation of `z_j = Σ_{n=−M}^{M} D_n e^{i n (φ_0 + jΔ)}`.
    use crate::math::{cos, sin};
    use alloc::sync::Arc;
    use alloc::vec;
    use alloc::vec::Vec;
    use rustfft::num_complex::Complex64;
    use rustfft::{Fft, FftPlanner};

    pub(super) struct Chirp {
        n: usize,
        m: usize,
        fwd: Arc<dyn Fft<f64>>,
        inv: Arc<dyn Fft<f64>>,
        b_hat: Vec<Complex64>,
        pre: Vec<Complex64>,
        post: Vec<Complex64>,
        buf: Vec<Complex64>,
        scratch: Vec<Complex64>,
    }

    impl core::fmt::Debug for Chirp {
        fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
            f.debug_struct("Chirp")
                .field("samples", &self.n)
                .field("fft_len", &self.buf.len())
                .finish()
        }
    }

    /// The smallest length ≥ `min` whose only prime factors are 2, 3 and 5.
    fn fft_length(min: usize) -> usize {
        let mut l = min.max(1);
        loop {
            let mut r = l;
            for p in [2, 3, 5] {
                while r.is_multiple_of(p) {
                    r /= p;
                }
            }
            if r == 1 {
                return l;
            }
            l += 1;
        }
    }

    fn expi(phase: f64) -> Complex64 {
        Complex64::new(cos(phase), sin(phase))
    }

    impl Chirp {
        pub(super) fn new(n: usize, m: usize, phi0: f64, dphi: f64) -> Chirp {
            let l = fft_length(n + 2 * m);
            let mut planner = FftPlanner::<f64>::new();
            let fwd = planner.plan_fft_forward(l);
            let inv = planner.plan_fft_inverse(l);
            let half = 0.5 * dphi;
            // B_k = e^{−iΔk²/2} at k mod L, for k = −2M..N−1.
            let mut b_hat = vec![Complex64::new(0.0, 0.0); l];
            for (k, b) in b_hat.iter_mut().enumerate().take(n) {
                let kf = k as f64;
                *b = expi(-half * kf * kf);
            }
            for k in 1..=2 * m {
                let kf = k as f64;
                b_hat[l - k] = expi(-half * kf * kf);
            }
            let mut scratch = vec![
                Complex64::new(0.0, 0.0);
                fwd.get_inplace_scratch_len()
                    .max(inv.get_inplace_scratch_len())
            ];
            fwd.process_with_scratch(&mut b_hat, &mut scratch);
            let mf = m as f64;
            let pre = (0..=2 * m)
                .map(|i| {
                    let i = i as f64;
                    expi((i - mf) * phi0 + half * i * i)
                })
                .collect();
            let lf = l as f64;
            let post = (0..n)
                .map(|j| {
                    let j = j as f64;
                    expi(-mf * dphi * j + half * j * j) / lf
                })
                .collect();
            Chirp {
                n,
                m,
                fwd,
                inv,
                b_hat,
                pre,
                post,
                buf: vec![Complex64::new(0.0, 0.0); l],
                scratch,
            }
        }

        /// Evaluates two real fields `u_k(φ_j) = Re Σ_{n≥0} d_k,n e^{inφ_j}` (k = 1, 2) into
        /// `out1`, `out2` (`out2` may be empty to skip it). `d(n)` gives `(d_1,n, d_2,n)` as
        /// `(re, im)` pairs.
        pub(super) fn evaluate(
            &mut self,
            d: impl Fn(usize) -> ((f64, f64), (f64, f64)),
            out1: &mut [f64],
            out2: &mut [f64],
        ) {
            let m = self.m;
            let zero = Complex64::new(0.0, 0.0);
            self.buf.fill(zero);
            let i = Complex64::new(0.0, 1.0);
            for n in 0..=m {
                let ((r1, i1), (r2, i2)) = d(n);
                let (d1, d2) = (Complex64::new(r1, i1), Complex64::new(r2, i2));
                if n == 0 {
                    self.buf[m] = Complex64::new(r1, r2) * self.pre[m];
                } else {
                    // D_n = (d1 + i d2)/2, D_−n = (conj d1 + i conj d2)/2; slot n + M.
                    self.buf[m + n] = (d1 + i * d2) * 0.5 * self.pre[m + n];
                    self.buf[m - n] = (d1.conj() + i * d2.conj()) * 0.5 * self.pre[m - n];
                }
            }
            self.fwd
                .process_with_scratch(&mut self.buf, &mut self.scratch);
            for (x, b) in self.buf.iter_mut().zip(&self.b_hat) {
                *x *= *b;
            }
            self.inv
                .process_with_scratch(&mut self.buf, &mut self.scratch);
            let two = !out2.is_empty();
            for j in 0..self.n {
                let z = self.buf[j] * self.post[j];
                out1[j] = z.re;
                if two {
                    out2[j] = z.im;
                }
            }
        }
    }
}

impl SensorPlan {
    /// The sample range of one revolution centred on the first patch passage (where the
    /// sensor comes nearest φ = 0 in the first revolution), clamped to the record: the
    /// window [`super::extract_features`] wants.
    pub fn first_revolution(&self) -> core::ops::Range<usize> {
        let n = self.n;
        let per = (libm::round(self.samples_per_revolution()) as usize).clamp(1, n);
        let first = (0..per)
            .min_by(|&i, &j| self.angle(i).abs().total_cmp(&self.angle(j).abs()))
            .unwrap_or(0);
        let lo = first.saturating_sub(per / 2).min(n - per);
        lo..lo + per
    }
}

#[cfg(all(test, feature = "std"))]
mod chirp_tests {
    use super::*;
    use crate::{LoadCase, Model, ModelConfig, Preset};

    /// The chirp-z evaluation equals the modal series summed at each angle (the `no_std`
    /// path), field by field and through the readings, for every channel of every sensor.
    #[test]
    fn chirp_matches_direct_sums() {
        let p = Preset::Int2.params();
        let v = 50.0;
        let mut m = Model::new(
            &p,
            ModelConfig {
                speed_kmh: v,
                modes: 45,
                load_steps: 80,
            },
        )
        .unwrap();
        m.solve(&LoadCase {
            slip: 0.08,
            ..LoadCase::default()
        })
        .unwrap();
        let s = Sampling {
            revolutions: 1.7,
            mount_angle_rad: 0.4,
            ..Sampling::new(&p, 3000.0)
        };
        for kind in SensorKind::ALL {
            let mut plan = SensorPlan::new(&p, v, 45, kind, &s).unwrap();
            let (mut o1, mut o2) = (vec![0.0; plan.len()], vec![0.0; plan.len()]);
            plan.sample(m.response(), &mut o1, &mut o2).unwrap();
            let phi: Vec<f64> = (0..plan.len())
                .map(|j| 0.4 + plan.dphi * j as f64)
                .collect();
            // The fields summed directly at each angle, and turned into readings.
            let (a, b) = m.response().coefficients();
            let mut direct = vec![vec![0.0; phi.len()]; 3];
            let mut scale = 0.0f64;
            for (f, out) in direct.iter_mut().enumerate().take(kind.field_count()) {
                m.response()
                    .evaluate_series(
                        &phi,
                        |n| kind.field_weights(f, n, &plan.at),
                        kind.field_constant(f, &plan.at),
                        out,
                    )
                    .unwrap();
                // The transform's error scales with the ℓ1 norm of the coefficients (large
                // for a·e_φ, whose weights grow as n⁴) times the rounding of the chirp phases
                // Δk²/2, which reach ~10⁴ rad at N ≈ 1300 samples (ulp ~10⁻¹²): ~10⁻¹⁰ in all.
                let l1: f64 = (0..a.len())
                    .map(|n| {
                        let d = kind.field_coefficient(f, n, a[n], b[n], &plan.at);
                        d.0.abs() + d.1.abs()
                    })
                    .sum();
                scale = scale.max(l1);
            }
            for j in 0..phi.len() {
                let fields = [direct[0][j], direct[1][j], direct[2][j]];
                let (r1, r2) = kind.readings(fields, phi[j], false);
                for (c, (got, want)) in [(o1[j], r1), (o2[j], r2)]
                    .into_iter()
                    .enumerate()
                    .take(kind.channels().len())
                {
                    assert!(
                        (got - want).abs() < 2e-10 * scale,
                        "{kind:?} channel {c} sample {j}: {got} vs {want} (scale {scale})"
                    );
                }
            }
        }
    }
}

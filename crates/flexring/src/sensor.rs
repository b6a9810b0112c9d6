//! Virtual sensors: the time signals that a strain gauge, a rim-mounted laser and a tri-axial
//! accelerometer on the inner liner record, and the features that estimators extract from
//! them.
//!
//! Frames and signs: see the [crate docs](crate#frames-and-sign-conventions).
//!
//! ## Kinematics
//! A sensor is fixed to the tire at a material point. Rolling at speed V (`Ω = V/R`), it
//! passes the fixed-frame angle `φ_s(t) = φ_mount + Ω t` \[rad\]. The steady response w(φ), v(φ)
//! is stationary in the fixed frame, so the signal is periodic with the revolution
//! `T = 2π/Ω` \[s\]. Samples are taken at `t_j = j / f_s`, j = 0..N−1, with
//! `N = ⌈revolutions · f_s · T⌉`.
//!
//! ## The three sensors
//! Write `G = w + ∂²w/∂φ²` \[m\] (the curvature change, `Δκ = −G/R²`) and `β = (v − ∂w/∂φ)/R`
//! \[rad\] (the rotation of the belt's cross-section). All three readings are first order in
//! the displacements, like the model itself.
//!
//! - **Strain gauge**: `ε = −(y/R²) G` at the offset y \[m\] (eq. 2; see
//!   [`crate::response::ModalResponse`]).
//! - **Laser on the rim** (INT2): the change of the rim-to-inner-liner distance along the
//!   rim-fixed ray, `dz = w(φ_s)` \[m\]. To first order the ray meets the liner at the point
//!   that the radial displacement moved, and a tangential displacement only slides the liner
//!   along the ray's foot (a second-order change of length).
//! - **Tri-axial accelerometer** at offset y: the material point sits at
//!   `P_y = (R + y + w) e_r + (v + yβ) e_φ` (the mid-surface point plus y along the rotated
//!   normal `n = e_r + β e_φ`). With `φ = φ_s(t)` and constant Ω, its acceleration is
//!   `a = Ω² d²P_y/dφ²`, using `de_r/dφ = e_φ`, `de_φ/dφ = −e_r` and `∂v/∂φ = −w` (eq. 1):
//!
//!   ```text
//!   a·e_r = Ω² [ −(R + y) + (1 + 2y/R) G ] + O(u²)
//!   a·e_φ = Ω² [ (∂w/∂φ − v) − (y/R)(v + ∂³w/∂φ³) ]
//!   ```
//!
//!   The sensor's axes turn with the cross-section: radial `n = e_r + β e_φ`, tangential
//!   `t = e_φ − β e_r`. It reads the specific force `f = a − g` (g the gravity vector, `(0, −g)`
//!   in wheel-fixed x/z, when gravity is on). To first order:
//!
//!   ```text
//!   a_r = −f·n = Ω² (R + y) − Ω² (1 + 2y/R) G + g (cos φ − β sin φ)      [m/s²]
//!   a_t =  f·t = −Ω² (y/R) ∂G/∂φ            + g (sin φ + β cos φ)      [m/s²]
//!   ```
//!
//!   `a_r` is counted positive towards the wheel centre, the way tire accelerometers are
//!   plotted: free rolling reads `+Ω²(R + y)`, the "centrifugal" level, and in the patch, where
//!   the belt flattens (G ≈ R), it drops to about zero. `a_t` is positive towards increasing
//!   φ (the sensor's direction of travel); without gravity it is `Ω² R ∂ε/∂φ`, the stretching
//!   of the liner fibre at offset y (the mid-surface is inextensible and reads none). The
//!   centripetal term `−β a·e_r` cancels the `(∂w/∂φ − v)` part of `a·e_φ` exactly.
//!
//! The tests check these expressions against a finite-difference second derivative of the
//! trajectory `P_y(φ_s(t))` projected on the turned axes.
//!
//! ## Fast sampling
//! Each reading is a real Fourier series in φ with per-mode weights, sampled at the uniform
//! angles `φ_j = φ_mount + jΔ`, `Δ = Ω/f_s`, which are not a divisor of 2π. Two real series
//! are packed into one complex one and evaluated at all N samples at once by Bluestein's
//! chirp-z transform (`n j = (n² + j² − (j − n)²)/2` turns the sum into a convolution, done
//! with FFTs of a length L ≥ N + 2·N_modes): `O(L log L)` instead of `O(N · N_modes)`. The
//! chirp's transform and all phase factors are computed in [`SensorPlan::new`]; sampling is
//! allocation-free. Without `std` the series are summed directly.

use crate::math::{cos, sin, sqrt};
use crate::response::ModalResponse;
use crate::{Error, Params, Result};
use alloc::vec::Vec;
use core::f64::consts::PI;

/// Standard gravity \[m/s²\].
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// Minimum number of samples across the contact patch that a signal must have.
pub const MIN_SAMPLES_PER_PATCH: f64 = 8.0;

/// Which sensor.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SensorKind {
    /// Circumferential strain gauge on the inner liner (INT1).
    Strain,
    /// Rim-mounted laser measuring the distance to the inner liner (INT2).
    Laser,
    /// Tri-axial accelerometer on the inner liner (radial and tangential axes).
    Accelerometer,
}

impl SensorKind {
    /// Name on the command line: `strain`, `laser`, `accel`.
    pub fn name(self) -> &'static str {
        match self {
            SensorKind::Strain => "strain",
            SensorKind::Laser => "laser",
            SensorKind::Accelerometer => "accel",
        }
    }

    /// The signal columns, with units in their names.
    pub fn channels(self) -> &'static [&'static str] {
        match self {
            SensorKind::Strain => &["strain"],
            SensorKind::Laser => &["dz_m"],
            SensorKind::Accelerometer => &["a_r_mps2", "a_t_mps2"],
        }
    }
}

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
            sensor_offset_m: -params.h / 2.0,
        }
    }
}

/// Wraps an angle into `[−π, π)`.
pub fn wrap_angle(phi: f64) -> f64 {
    let two_pi = 2.0 * PI;
    let mut x = phi - two_pi * libm::floor((phi + PI) / two_pi);
    if x >= PI {
        x -= two_pi;
    }
    x
}

/// The plan for sampling one sensor: times, angles and the transforms, made once.
#[derive(Debug)]
pub struct SensorPlan {
    kind: SensorKind,
    radius: f64,
    omega: f64,
    speed_mps: f64,
    y: f64,
    gravity: bool,
    sample_rate_hz: f64,
    n: usize,
    mount: f64,
    dphi: f64,
    modes: usize,
    #[cfg(feature = "std")]
    chirp: chirp::Chirp,
}

/// Per-mode weights `(α_n, γ_n)` of a real field `u = Σ α_n P_n + γ_n Q_n`, with
/// `P_n = a_n cos nφ + b_n sin nφ`, `Q_n = a_n sin nφ − b_n cos nφ`.
#[derive(Clone, Copy)]
enum Field {
    /// w: γ = n.
    W,
    /// G = w + w'': γ = n − n³.
    Curvature,
    /// ∂G/∂φ: α = n² − n⁴.
    CurvatureRate,
    /// βR = v − w': α = 1 − n².
    Rotation,
}

impl Field {
    fn weights(self, n: usize) -> (f64, f64) {
        let nf = n as f64;
        let n2 = nf * nf;
        match self {
            Field::W => (0.0, nf),
            Field::Curvature => (0.0, nf - n2 * nf),
            Field::CurvatureRate => (n2 - n2 * n2, 0.0),
            Field::Rotation => (1.0 - n2, 0.0),
        }
    }

    /// Direct sum at one angle.
    fn at(self, r: &ModalResponse, phi: f64) -> f64 {
        let (a, b) = r.coefficients();
        let mut u = 0.0;
        for n in 0..a.len() {
            let (s, c) = (sin(n as f64 * phi), cos(n as f64 * phi));
            let (al, ga) = self.weights(n);
            u += al * (a[n] * c + b[n] * s) + ga * (a[n] * s - b[n] * c);
        }
        u
    }
}

impl SensorPlan {
    /// Plans the sampling of `kind` for a tire `params` rolling at `speed_mps` \[m/s\] > 0 with
    /// modes `0..=modes` (as the [`crate::Model`] that makes the response). Allocates.
    pub fn new(
        params: &Params,
        speed_mps: f64,
        modes: usize,
        kind: SensorKind,
        sampling: &Sampling,
    ) -> Result<SensorPlan> {
        params.validate()?;
        if !speed_mps.is_finite() || speed_mps <= 0.0 {
            return Err(Error::InvalidInput {
                name: "speed_mps",
                value: speed_mps,
                reason: "a sensor signal needs a positive rolling speed",
            });
        }
        let fs = sampling.sample_rate_hz;
        if !fs.is_finite() || fs <= 0.0 {
            return Err(Error::InvalidInput {
                name: "sample_rate_hz",
                value: fs,
                reason: "sample rate must be finite and positive",
            });
        }
        let revs = sampling.revolutions;
        if !revs.is_finite() || revs <= 0.0 || revs > 1e4 {
            return Err(Error::InvalidInput {
                name: "revolutions",
                value: revs,
                reason: "number of revolutions must be positive and at most 10000",
            });
        }
        if !sampling.mount_angle_rad.is_finite() {
            return Err(Error::InvalidInput {
                name: "mount_angle_rad",
                value: sampling.mount_angle_rad,
                reason: "mount angle must be finite",
            });
        }
        crate::model::check_sensor_offset(sampling.sensor_offset_m, params)?;
        let omega = speed_mps / params.radius;
        let per_rev = fs * 2.0 * PI / omega;
        let total = revs * per_rev;
        if total > 5e7 {
            return Err(Error::InvalidInput {
                name: "sample_rate_hz",
                value: fs,
                reason: "the record would exceed 50 million samples",
            });
        }
        let n = (libm::ceil(total - 1e-9) as usize).max(1);
        let dphi = omega / fs;
        let mount = sampling.mount_angle_rad;
        Ok(SensorPlan {
            kind,
            radius: params.radius,
            omega,
            speed_mps,
            y: sampling.sensor_offset_m,
            gravity: sampling.gravity,
            sample_rate_hz: fs,
            n,
            mount,
            dphi,
            modes,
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

    /// Rolling speed \[m/s\].
    pub fn speed_mps(&self) -> f64 {
        self.speed_mps
    }

    /// Ω = V/R \[rad/s\].
    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// The revolution period `T = 2π/Ω` \[s\].
    pub fn period_s(&self) -> f64 {
        2.0 * PI / self.omega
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
        MIN_SAMPLES_PER_PATCH * self.omega / (2.0 * phi_r)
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
        let (r, y, om2) = (self.radius, self.y, self.omega * self.omega);
        match self.kind {
            SensorKind::Strain => {
                self.fields(response, Field::Curvature, None, ch1, &mut [])?;
                let k = -y / (r * r);
                ch1.iter_mut().for_each(|x| *x *= k);
            }
            SensorKind::Laser => {
                self.fields(response, Field::W, None, ch1, &mut [])?;
            }
            SensorKind::Accelerometer => {
                self.fields(
                    response,
                    Field::Curvature,
                    Some(Field::CurvatureRate),
                    ch1,
                    ch2,
                )?;
                let kr = -om2 * (1.0 + 2.0 * y / r);
                let kt = -om2 * y / r;
                let base = om2 * (r + y);
                for (g, gd) in ch1.iter_mut().zip(ch2.iter_mut()) {
                    *g = base + kr * *g;
                    *gd *= kt;
                }
                if self.gravity {
                    self.add_gravity(response, ch1, ch2);
                }
            }
        }
        Ok(())
    }

    /// Adds `g (cos φ − β sin φ)` to the radial and `g (sin φ + β cos φ)` to the tangential
    /// reading. β is summed directly (this is off the fast path: gravity is optional).
    fn add_gravity(&self, response: &ModalResponse, ar: &mut [f64], at: &mut [f64]) {
        let g = STANDARD_GRAVITY;
        for j in 0..self.n {
            let phi = self.mount + self.dphi * j as f64;
            let beta = Field::Rotation.at(response, phi) / self.radius;
            let (s, c) = (sin(phi), cos(phi));
            ar[j] += g * (c - beta * s);
            at[j] += g * (s + beta * c);
        }
    }

    /// Evaluates one or two real fields at every sample angle.
    fn fields(
        &mut self,
        response: &ModalResponse,
        first: Field,
        second: Option<Field>,
        out1: &mut [f64],
        out2: &mut [f64],
    ) -> Result<()> {
        #[cfg(feature = "std")]
        {
            let (a, b) = response.coefficients();
            let d = |f: Option<Field>, n: usize| -> (f64, f64) {
                // d_n = (α − iγ)(a − ib) = (αa − γb) − i(αb + γa)
                match f {
                    None => (0.0, 0.0),
                    Some(f) => {
                        let (al, ga) = f.weights(n);
                        (al * a[n] - ga * b[n], -(al * b[n] + ga * a[n]))
                    }
                }
            };
            self.chirp
                .evaluate(|n| (d(Some(first), n), d(second, n)), out1, out2);
            Ok(())
        }
        #[cfg(not(feature = "std"))]
        {
            for j in 0..self.n {
                let phi = self.mount + self.dphi * j as f64;
                out1[j] = first.at(response, phi);
                if let Some(f) = second {
                    out2[j] = f.at(response, phi);
                }
            }
            Ok(())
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

/// A deterministic pseudo-random generator (SplitMix64, Steele, Lea & Flood 2014), so that
/// noisy signals are reproducible from a seed on every platform.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator from a seed.
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in (0, 1).
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }

    /// A standard normal number (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let (u1, u2) = (self.uniform(), self.uniform());
        sqrt(-2.0 * libm::log(u1)) * cos(2.0 * PI * u2)
    }
}

/// Adds zero-mean Gaussian noise of standard deviation `std` (in the signal's unit) drawn from
/// `seed`. The same seed gives the same noise.
pub fn add_noise(signal: &mut [f64], std: f64, seed: u64) -> Result<()> {
    if !std.is_finite() || std < 0.0 {
        return Err(Error::InvalidInput {
            name: "noise",
            value: std,
            reason: "noise standard deviation must be finite and not negative",
        });
    }
    let mut rng = SplitMix64::new(seed);
    for x in signal {
        *x += std * rng.normal();
    }
    Ok(())
}

/// Rounds every value to the nearest multiple of `step` (an ADC's resolution, in the signal's
/// unit).
pub fn quantize(signal: &mut [f64], step: f64) -> Result<()> {
    if !step.is_finite() || step <= 0.0 {
        return Err(Error::InvalidInput {
            name: "quantize",
            value: step,
            reason: "quantisation step must be finite and positive",
        });
    }
    for x in signal {
        *x = libm::round(*x / step) * step;
    }
    Ok(())
}

/// Degrades a recorded signal as a real sensor chain would: Gaussian noise of standard
/// deviation `noise` (the signal's unit) from `seed`, then quantisation to `quantize`. The
/// second channel (the accelerometer's tangential axis; may be empty) gets its own,
/// independent noise.
pub fn degrade(
    ch1: &mut [f64],
    ch2: &mut [f64],
    noise: Option<f64>,
    seed: u64,
    quantize_step: Option<f64>,
) -> Result<()> {
    if let Some(std) = noise {
        add_noise(ch1, std, seed)?;
        add_noise(ch2, std, seed.wrapping_add(0x5EED))?;
    }
    if let Some(step) = quantize_step {
        quantize(ch1, step)?;
        quantize(ch2, step)?;
    }
    Ok(())
}

impl SensorPlan {
    /// The sample range of one revolution centred on the first patch passage (where the
    /// sensor comes nearest φ = 0 in the first revolution), clamped to the record: the
    /// window [`extract_features`] wants.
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

/// The features of one revolution that contact-patch estimators use.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Features {
    /// Time the sensor enters the contact patch \[s\].
    pub entry_t_s: f64,
    /// Time it leaves the patch \[s\].
    pub exit_t_s: f64,
    /// Fixed-frame angle at entry \[rad\] (the leading edge, about −φ_r).
    pub entry_angle_rad: f64,
    /// Fixed-frame angle at exit \[rad\] (the trailing edge, about φ_r).
    pub exit_angle_rad: f64,
    /// Contact length `2R sin(Ω (t_exit − t_entry)/2)` \[m\].
    pub contact_length_m: f64,
    /// Strain: the tensile peak in the patch \[-\].
    pub peak_strain: Option<f64>,
    /// Strain: the compressive peaks before and after the patch \[-\].
    pub compressive_peaks: Option<(f64, f64)>,
    /// Accelerometer: the peak-to-peak of the radial reading \[m/s²\].
    pub peak_to_peak_a_r_mps2: Option<f64>,
}

/// Savitzky–Golay (quadratic, half-width k) second difference at sample i, up to a positive
/// constant factor.
fn sg_second(x: &[f64], i: usize, k: usize) -> f64 {
    let m2 = (k * (k + 1)) as f64 / 3.0;
    let mut s = 0.0;
    for j in 0..=2 * k {
        let jf = j as f64 - k as f64;
        s += (jf * jf - m2) * x[i + j - k];
    }
    s
}

/// Sub-sample offset of an extremum at i from its neighbours (parabolic fit), in (−½, ½).
fn parabolic_offset(ym: f64, y0: f64, yp: f64) -> f64 {
    let den = ym - 2.0 * y0 + yp;
    if den == 0.0 {
        0.0
    } else {
        (0.5 * (ym - yp) / den).clamp(-0.5, 0.5)
    }
}

fn argmax(x: &[f64], lo: usize, hi: usize) -> usize {
    let mut best = lo;
    for i in lo..hi {
        if x[i] > x[best] {
            best = i;
        }
    }
    best
}

/// Extracts the [`Features`] of one revolution of a uniformly sampled signal.
///
/// - `kind`: the sensor; `t` \[s\] the sample times (uniform, increasing); `signal` its first
///   channel (`strain`, `dz_m` or `a_r_mps2`); `omega` Ω \[rad/s\]; `radius` R \[m\];
///   `phi_at_t0` the fixed-frame angle at `t[0]` \[rad\] (for the reported angles).
/// - The patch passage is the tensile strain peak, the deepest laser reading or the radial
///   acceleration dip.
/// - **Edges.** The literature marks the leading and trailing edges by the peaks of a
///   derivative of the signal: of the acceleration (Morinaga et al., "The possibility of
///   intelligent tire (technology of contact area information sensing)", FISITA 2006) or of
///   the strain (Garcia-Pozuelo et al., "A novel strain-based method to estimate tire
///   conditions using fuzzy logic for intelligent tires", Sensors 17(2), 350, 2017). On this
///   model's signals the first-derivative peaks lie 15-30 % inside the patch; the peaks of
///   the *second* derivative of the strain (and of the radial acceleration, which carries the
///   same curvature change G) mark the patch edges, where the pressure's slope jumps, to
///   within 5 % from 500 to 5000 N. flexring uses those, with a quadratic Savitzky–Golay
///   filter of half-width 1/32 of the trough-to-trough span and a parabolic sub-sample fit.
///   For the laser, whose w carries the edge only in its fourth derivative, the edges are
///   the extremes of the slope ∂w/∂t (Tuononen's carcass-deflection method, Vehicle System
///   Dynamics 46(6), 2008), accurate to about 20 %.
pub fn extract_features(
    kind: SensorKind,
    t: &[f64],
    signal: &[f64],
    omega: f64,
    radius: f64,
    phi_at_t0: f64,
) -> Result<Features> {
    let n = signal.len();
    if t.len() != n {
        return Err(Error::BufferLength {
            name: "t",
            expected: n,
            got: t.len(),
        });
    }
    if n < 16 {
        return Err(Error::InvalidInput {
            name: "samples",
            value: n as f64,
            reason: "feature extraction needs at least 16 samples in the revolution",
        });
    }
    if let Some(bad) = signal.iter().chain(t).find(|v| !v.is_finite()) {
        return Err(Error::InvalidInput {
            name: "signal",
            value: *bad,
            reason: "the signal and its times must be finite",
        });
    }
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    if dt <= 0.0 || t.windows(2).any(|w| w[1] <= w[0]) {
        return Err(Error::InvalidInput {
            name: "t_s",
            value: dt,
            reason: "sample times must increase",
        });
    }
    // Orient so that the patch is a peak of `x`.
    let sign = match kind {
        SensorKind::Strain => 1.0,
        SensorKind::Laser | SensorKind::Accelerometer => -1.0,
    };
    let x: Vec<f64> = signal.iter().map(|v| sign * v).collect();
    let peak = argmax(&x, 0, n);
    // Troughs on either side (within the revolution).
    let neg: Vec<f64> = x.iter().map(|v| -v).collect();
    let left = if peak > 0 { argmax(&neg, 0, peak) } else { 0 };
    let right = if peak + 1 < n {
        argmax(&neg, peak + 1, n)
    } else {
        n - 1
    };
    let span = right.saturating_sub(left);
    if peak < 4 || peak + 4 >= n || peak - left < 3 || right - peak < 3 {
        return Err(Error::InvalidInput {
            name: "signal",
            value: peak as f64,
            reason: "no complete contact patch passage in the revolution",
        });
    }
    let k = (span / 32).max(2);
    let edge = |lo: usize, hi: usize| -> Result<f64> {
        // The edge detector: second derivative (strain, accel) or slope (laser), in (lo, hi).
        let lo = lo.max(k + 1);
        let hi = hi.min(n - k - 1);
        if hi <= lo + 2 {
            return Err(Error::InvalidInput {
                name: "signal",
                value: (hi as f64) - (lo as f64),
                reason: "too few samples between the patch and its troughs to find an edge",
            });
        }
        let detector = |i: usize| -> f64 {
            match kind {
                SensorKind::Laser => {
                    // Slope of −w, by a centred difference over k samples; entry: steepest
                    // rise, exit: steepest fall (sign flipped by the caller's window).
                    x[i + k] - x[i - k]
                }
                _ => sg_second(&x, i, k),
            }
        };
        let flip = if kind == SensorKind::Laser && lo > peak {
            -1.0
        } else {
            1.0
        };
        let mut best = lo;
        let mut bv = f64::NEG_INFINITY;
        for i in lo..hi {
            let v = flip * detector(i);
            if v > bv {
                bv = v;
                best = i;
            }
        }
        let off = if best > lo && best + 1 < hi {
            parabolic_offset(flip * detector(best - 1), bv, flip * detector(best + 1))
        } else {
            0.0
        };
        Ok(t[best] + off * dt)
    };
    let entry = edge(left, peak)?;
    let exit = edge(peak + 1, right)?;
    let angle = |time: f64| wrap_angle(phi_at_t0 + omega * (time - t[0]));
    let mut f = Features {
        entry_t_s: entry,
        exit_t_s: exit,
        entry_angle_rad: angle(entry),
        exit_angle_rad: angle(exit),
        contact_length_m: 2.0 * radius * sin(0.5 * omega * (exit - entry)),
        ..Features::default()
    };
    match kind {
        SensorKind::Strain => {
            f.peak_strain = Some(signal[peak]);
            f.compressive_peaks = Some((signal[left], signal[right]));
        }
        SensorKind::Accelerometer => {
            let max = signal.iter().fold(f64::NEG_INFINITY, |m, v| m.max(*v));
            let min = signal.iter().fold(f64::INFINITY, |m, v| m.min(*v));
            f.peak_to_peak_a_r_mps2 = Some(max - min);
        }
        SensorKind::Laser => {}
    }
    Ok(f)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wrap_angle_lands_in_range() {
        for x in [-10.0, -PI, -1.0, 0.0, 1.0, PI, 7.0, 100.0] {
            let w = wrap_angle(x);
            assert!((-PI..PI).contains(&w), "{x} -> {w}");
            let k = (x - w) / (2.0 * PI);
            assert!((k - libm::round(k)).abs() < 1e-9);
        }
    }

    #[test]
    fn noise_is_reproducible() {
        let mut a = vec![0.0; 1000];
        let mut b = vec![0.0; 1000];
        add_noise(&mut a, 1.0, 7).unwrap();
        add_noise(&mut b, 1.0, 7).unwrap();
        assert_eq!(a, b);
    }
}

#[cfg(all(test, feature = "std"))]
mod chirp_tests {
    use super::*;
    use crate::{LoadCase, Model, ModelConfig, Preset};

    /// The chirp-z evaluation equals the direct sum of each field (the `no_std` path).
    #[test]
    fn chirp_matches_direct_sums() {
        let p = Preset::Int2.params();
        let v = 50.0 / 3.6;
        let mut m = Model::new(
            &p,
            ModelConfig {
                speed_mps: v,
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
        let mut plan = SensorPlan::new(&p, v, 45, SensorKind::Accelerometer, &s).unwrap();
        for (a, b) in [
            (Field::W, Field::Rotation),
            (Field::Curvature, Field::CurvatureRate),
        ] {
            let (mut o1, mut o2) = (vec![0.0; plan.len()], vec![0.0; plan.len()]);
            plan.fields(m.response(), a, Some(b), &mut o1, &mut o2)
                .unwrap();
            let s1 = o1.iter().fold(0.0f64, |x, y| x.max(y.abs()));
            let s2 = o2.iter().fold(0.0f64, |x, y| x.max(y.abs()));
            for j in (0..plan.len()).step_by(11) {
                let phi = 0.4 + plan.dphi * j as f64;
                assert!((o1[j] - a.at(m.response(), phi)).abs() < 1e-10 * s1);
                assert!((o2[j] - b.at(m.response(), phi)).abs() < 1e-10 * s2);
            }
        }
    }
}

//! Benchmark fixtures of flexring, shared by the criterion benches (`cargo bench -p
//! flexring-bench`) and `flexring bench`, so that both time the same cases. Not part of the
//! library's API (`publish = false`).

use flexring::response::GridEvaluator;
use flexring::{LoadCase, Model, ModelConfig, PatchSpec, Preset, Result};

/// The speed reference case of BENCHMARKS.md, set up once: Table 2, 3000 N, no slip,
/// distributed load, 100 load steps, 30 modes, w/v/strain at 360 grid points on the
/// inner liner. The patch is the geometric one, solved at set-up, then held fixed, so
/// [`ReferenceCase::run_fast`] times the load build, projection and evaluation only.
#[derive(Debug)]
pub struct ReferenceCase {
    /// The model.
    pub model: Model,
    /// The load case (with the patch fixed at the geometric half-angle).
    pub case: LoadCase,
    /// The grid evaluator (360 points).
    pub grid: GridEvaluator,
    /// Output buffers: w, v, strain.
    pub w: Vec<f64>,
    /// v \[m\].
    pub v: Vec<f64>,
    /// strain \[-\].
    pub strain: Vec<f64>,
    /// Sensor offset y = −h/2 \[m\].
    pub y: f64,
}

impl ReferenceCase {
    /// Number of evaluation points.
    pub const POINTS: usize = 360;

    /// Sets the case up (allocates).
    pub fn new() -> Result<ReferenceCase> {
        let params = Preset::Table2.params();
        let mut model = Model::new(&params, ModelConfig::default())?;
        let phi_r = model.geometric_patch(3000.0)?.phi_r;
        // The paper's model: the parabola on the geometric patch.
        let case = LoadCase {
            patch: PatchSpec::HalfAngle(phi_r),
            load: flexring::LoadModel::Distributed,
            ..LoadCase::default()
        };
        Ok(ReferenceCase {
            model,
            case,
            grid: GridEvaluator::new(Self::POINTS)?,
            w: vec![0.0; Self::POINTS],
            v: vec![0.0; Self::POINTS],
            strain: vec![0.0; Self::POINTS],
            y: -params.h / 2.0,
        })
    }

    /// The fast path: solve the load case and evaluate w, v, strain on the grid.
    pub fn run_fast(&mut self) -> Result<()> {
        self.model.solve(&self.case)?;
        self.grid.evaluate(
            self.model.response(),
            self.y,
            &mut self.w,
            &mut self.v,
            &mut self.strain,
        )
    }

    /// The direct triple sum of eq. (15) for the same outputs (after one solve for the
    /// loads).
    pub fn run_direct(&mut self) {
        let phi = self.grid.phi();
        flexring::reference::direct_many(
            self.model.basis(),
            self.model.loads(),
            phi,
            self.y,
            &mut self.w,
            &mut self.v,
            &mut self.strain,
        );
    }

    /// The geometric patch solve at 3000 N.
    pub fn run_patch_solve(&mut self) -> Result<f64> {
        Ok(self.model.geometric_patch(self.case.fz_n)?.phi_r)
    }
}

/// A counting global allocator for the allocation-free tests: it counts the allocations of
/// each thread (tests run in parallel threads and must not count each other's). Install it
/// in a test binary with `#[global_allocator] static A: Counting = Counting;`, then measure
/// with [`allocations`].
pub struct Counting;

thread_local! {
    static ALLOCATIONS: std::cell::Cell<usize> = const { std::cell::Cell::new(0) };
}

// SAFETY: forwards to the system allocator; the count is a const-initialised thread-local
// without a destructor, which does not allocate.
unsafe impl std::alloc::GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: std::alloc::Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
        // SAFETY: the caller's layout contract is passed on.
        unsafe { std::alloc::System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: std::alloc::Layout) {
        // SAFETY: `ptr` came from `alloc` above, with this layout.
        unsafe { std::alloc::System.dealloc(ptr, layout) }
    }
}

/// The allocations `f` makes on this thread (0 unless [`Counting`] is the global allocator).
pub fn allocations(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(std::cell::Cell::get);
    f();
    ALLOCATIONS.with(std::cell::Cell::get) - before
}

/// The unilateral cases of BENCHMARKS.md: INT1 at 120 modes, free rolling, 4500-5500 N
/// (110-140 points in contact). The solver and its influence kernel are made at set-up;
/// [`UnilateralCase::run`] times one load case.
///
/// - [`UnilateralKind::Reference`]: the measurement of the earlier releases, kept for
///   comparison: the general active set on the Winkler tread `k_t = e_t b/t_t`, loads of
///   4500, 5000 and 5500 N in turn (every solve starts from another load's set).
/// - [`UnilateralKind::Warm`]: the fast path on the preset tread (the layer), the load
///   stepping by 10 N over 4500-5500 N and back, as a sweep or a fit moves.
/// - [`UnilateralKind::Cold`]: the same, with the tire changed before every solve (k_w by
///   1e-9 relative: the kernel and its factorization made again), at 5000 N.
#[derive(Debug)]
pub struct UnilateralCase {
    /// The model.
    pub model: Model,
    kind: UnilateralKind,
    params: flexring::Params,
    next: usize,
}

/// Which unilateral case ([`UnilateralCase`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnilateralKind {
    /// The general solver on the Winkler tread (the earlier measurement).
    Reference,
    /// The fast path, loads near the last.
    Warm,
    /// The fast path, the tire (so the kernel) new at every solve.
    Cold,
}

impl UnilateralCase {
    /// Modes of the case.
    pub const MODES: usize = 120;
    /// The loads of the reference case, cycled through \[N\].
    pub const LOADS_N: [f64; 3] = [4500.0, 5000.0, 5500.0];

    /// Sets the case up and solves it once (which builds the kernel).
    pub fn new(kind: UnilateralKind) -> Result<UnilateralCase> {
        let mut params = Preset::Int1.params();
        if kind == UnilateralKind::Reference {
            params.k_t = params.layer_winkler_equivalent();
        }
        let mut model = Model::new(
            &params,
            ModelConfig {
                modes: Self::MODES,
                ..ModelConfig::default()
            },
        )?;
        model.prepare_unilateral()?;
        model.set_unilateral_general_only(kind == UnilateralKind::Reference)?;
        let mut case = UnilateralCase {
            model,
            kind,
            params,
            next: 0,
        };
        case.run()?;
        Ok(case)
    }

    /// One load case (the next of the case's sequence); returns the points in contact.
    pub fn run(&mut self) -> Result<usize> {
        let k = self.next;
        self.next += 1;
        let fz_n = match self.kind {
            UnilateralKind::Reference => Self::LOADS_N[k % Self::LOADS_N.len()],
            UnilateralKind::Warm => {
                // 4500 → 5500 → 4500 N in 10 N steps.
                let i = k % 200;
                4500.0 + 10.0 * (if i < 100 { i } else { 200 - i }) as f64
            }
            UnilateralKind::Cold => {
                let mut p = self.params;
                p.k_w *= 1.0 + 1e-9 * (k % 2) as f64;
                self.model.set_params(&p)?;
                5000.0
            }
        };
        let case = LoadCase {
            fz_n,
            load: flexring::LoadModel::Unilateral,
            ..LoadCase::default()
        };
        Ok(self.model.solve(&case)?.load_steps)
    }
}

/// The estimator case of BENCHMARKS.md, set up once: sixteen INT1 strain revolutions at
/// 10 kHz and 60 km/h (1500 N, slip −0.08, 120 modes, 1 % noise of the peak, seeds 0-15)
/// and an estimator on them.
#[derive(Debug)]
pub struct EstimateCase {
    /// The revolutions.
    pub revs: Vec<Vec<f64>>,
    /// The estimator.
    pub est: flexring::inverse::estimate::Estimator,
    /// Sample rate \[Hz\].
    pub fs: f64,
    /// Speed \[km/h\].
    pub speed_kmh: f64,
    next: usize,
}

impl EstimateCase {
    /// Sets the case up on the paper's parabola (allocates).
    pub fn new() -> Result<EstimateCase> {
        EstimateCase::with_load(flexring::LoadModel::Distributed)
    }

    /// Sets the case up with the signal made, and estimated, on the contact load model
    /// `load` (for the unilateral contact, on INT1's tread layer, the contact found on the
    /// signal's 120 modes).
    pub fn with_load(load: flexring::LoadModel) -> Result<EstimateCase> {
        use flexring::inverse::estimate::{Estimator, EstimatorConfig};
        use flexring::sensor::{Sampling, SensorKind, SensorPlan, add_noise};
        let p = Preset::Int1.params();
        let (v, fs) = (60.0, 10_000.0);
        let mut m = Model::new(
            &p,
            ModelConfig {
                speed_kmh: v,
                modes: 120,
                load_steps: 100,
            },
        )?;
        let mut plan = SensorPlan::new(&p, v, 120, SensorKind::Strain, &Sampling::new(&p, fs))?;
        let (mut a, mut b) = (vec![0.0; plan.len()], vec![]);
        plan.signal(
            &mut m,
            &LoadCase {
                fz_n: 1500.0,
                slip: -0.08,
                load,
                ..LoadCase::default()
            },
            &mut a,
            &mut b,
        )?;
        let n = plan.samples_per_revolution().round() as usize;
        let peak = a.iter().fold(0.0f64, |x, y| x.max(y.abs()));
        let mut revs = vec![];
        for s in 0..16 {
            let mut r = a[..n].to_vec();
            add_noise(&mut r, 0.01 * peak, s)?;
            revs.push(r);
        }
        let mut cfg = EstimatorConfig::new(SensorKind::Strain);
        cfg.load = load;
        Ok(EstimateCase {
            revs,
            est: Estimator::new(&p, 0.0, cfg)?,
            fs,
            speed_kmh: v,
            next: 0,
        })
    }

    /// Estimates the next revolution, warm (from the previous) or cold (after a reset).
    pub fn run(&mut self, cold: bool) -> Result<flexring::inverse::estimate::Estimate> {
        self.next = (self.next + 1) % self.revs.len();
        if cold {
            self.est.reset();
        }
        self.est
            .estimate(&self.revs[self.next], self.fs, Some(self.speed_kmh))
    }
}

/// The wheel angle of [`strain_record`] at each sample \[rad\]: the speed `kmh(t)` \[km/h\]
/// integrated (trapezoidal rule, 16 steps per sample) for a radius `r` \[m\], from 0.3
/// revolutions before a passage (the passages are at multiples of 2π).
pub fn wheel_angle(r: f64, kmh: &impl Fn(f64) -> f64, seconds: f64, fs: f64) -> Vec<f64> {
    use std::f64::consts::PI;
    let n = (seconds * fs) as usize;
    let mut theta = vec![0.0; n];
    let mut th = -0.3 * 2.0 * PI;
    let sub = 16;
    let h = 1.0 / fs / sub as f64;
    for (j, t) in theta.iter_mut().enumerate() {
        *t = th;
        for s in 0..sub {
            let t0 = j as f64 / fs + s as f64 * h;
            let w0 = flexring::kmh_to_mps(kmh(t0)) / r;
            let w1 = flexring::kmh_to_mps(kmh(t0 + h)) / r;
            th += 0.5 * (w0 + w1) * h;
        }
    }
    theta
}

/// A strain record of `seconds` at `fs` \[Hz\] with the wheel's speed `kmh(t)` \[km/h\]: the
/// wheel angle integrated from the speed (trapezoidal rule, 16 steps per sample, starting
/// 0.3 revolutions before a passage), every revolution's samples (half a revolution either
/// side of its patch passage) the model's strain at the sensor's angle (120 modes, the
/// modal series evaluated at each sample's own angle, not resampled), solved at the speed of
/// that passage, on the paper's model (the parabola, as the stream bench has always been
/// measured); Gaussian noise of `noise` times the record's range (seed 7). The test and
/// bench signal at varying speed.
pub fn strain_record(
    p: &flexring::Params,
    fz: f64,
    kmh: impl Fn(f64) -> f64,
    seconds: f64,
    fs: f64,
    noise: f64,
) -> Result<Vec<f64>> {
    use flexring::sensor::{Placement, SensorKind, add_noise};
    use std::f64::consts::PI;
    let n = (seconds * fs) as usize;
    let r = p.radius;
    let theta = wheel_angle(r, &kmh, seconds, fs);
    let kind = SensorKind::Strain;
    let mut y = vec![0.0; n];
    let mut j = 0;
    while j < n {
        let k = (theta[j] / (2.0 * PI)).round();
        let end = (j..n)
            .find(|&i| (theta[i] / (2.0 * PI)).round() != k)
            .unwrap_or(n);
        // The speed at this revolution's passage (θ = 2πk), at its nearest sample.
        let jp = (j..end)
            .min_by(|&a, &b| {
                (theta[a] - 2.0 * PI * k)
                    .abs()
                    .total_cmp(&(theta[b] - 2.0 * PI * k).abs())
            })
            .unwrap_or(j);
        let v = kmh(jp as f64 / fs);
        let mut m = Model::new(
            p,
            ModelConfig {
                speed_kmh: v,
                modes: 120,
                load_steps: 100,
            },
        )?;
        m.solve(&LoadCase {
            fz_n: fz,
            load: flexring::LoadModel::Distributed,
            ..LoadCase::default()
        })?;
        let phi: Vec<f64> = theta[j..end].iter().map(|t| t - 2.0 * PI * k).collect();
        let at = Placement {
            radius_m: r,
            sensor_offset_m: p.inner_liner_offset(),
            omega_rad_per_s: flexring::kmh_to_mps(v) / r,
        };
        m.response().evaluate_series(
            &phi,
            |n| kind.field_weights(0, n, &at),
            kind.field_constant(0, &at),
            &mut y[j..end],
        )?;
        j = end;
    }
    let (lo, hi) = y
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(*v), b.max(*v))
        });
    add_noise(&mut y, noise * (hi - lo), 7)?;
    Ok(y)
}

/// The stream case of BENCHMARKS.md: INT1 strain at 1500 N, 10 kHz, 1 % noise, the speed
/// going 40 → 100 → 40 km/h over 6 s (±5.6 m/s²), pushed in chunks of 4096 samples through
/// one stream whose every revolution has its own speed.
#[derive(Debug)]
pub struct StreamCase {
    /// The record.
    pub record: Vec<f64>,
    /// The stream.
    pub stream: flexring::inverse::stream::StreamEstimator,
}

impl StreamCase {
    /// Sets the case up (allocates).
    pub fn new() -> Result<StreamCase> {
        use flexring::inverse::estimate::EstimatorConfig;
        use flexring::inverse::stream::{StreamConfig, StreamEstimator};
        let p = Preset::Int1.params();
        let fs = 10_000.0;
        let kmh = |t: f64| 40.0 + 60.0 * (1.0 - (t / 3.0 - 1.0).abs()).clamp(0.0, 1.0);
        let record = strain_record(&p, 1500.0, kmh, 6.0, fs, 0.01)?;
        let mut cfg = EstimatorConfig::new(flexring::sensor::SensorKind::Strain);
        cfg.patch_modes = 120;
        cfg.load = flexring::LoadModel::Distributed;
        let stream = StreamEstimator::new(&p, cfg, StreamConfig::new(fs))?;
        Ok(StreamCase { record, stream })
    }

    /// Pushes the whole record once more; returns the revolutions it completed, and how
    /// many of them had an estimate without flags.
    pub fn run(&mut self) -> (usize, usize) {
        let (mut revs, mut ok) = (0, 0);
        for c in self.record.chunks(4096) {
            self.stream.push(c, &mut |r| {
                revs += 1;
                if r.estimate.is_ok_and(|e| e.flags == 0) {
                    ok += 1;
                }
            });
        }
        (revs, ok)
    }
}

/// One noiseless revolution of `kind` as `flexring signal` makes it (120 modes, 100 load
/// steps, 10 kHz, mounted at −π so the patch passes mid-revolution) for the tire `p` at `fz`
/// \[N\], `slip` and `kmh` \[km/h\], with the true summary. The accuracy example, the
/// mismatch example and the estimator's tests share it.
pub fn revolution(
    p: &flexring::Params,
    kind: flexring::sensor::SensorKind,
    fz: f64,
    slip: f64,
    kmh: f64,
    load: flexring::LoadModel,
) -> Result<(Vec<f64>, flexring::Summary)> {
    use flexring::sensor::{Sampling, SensorPlan};
    let fs = 10_000.0;
    let mut m = Model::new(
        p,
        ModelConfig {
            speed_kmh: kmh,
            modes: 120,
            load_steps: 100,
        },
    )?;
    let mut plan = SensorPlan::new(p, kmh, 120, kind, &Sampling::new(p, fs))?;
    let (mut a, mut b) = (vec![0.0; plan.len()], vec![0.0; plan.len()]);
    let s = plan.signal(
        &mut m,
        &LoadCase {
            fz_n: fz,
            slip,
            load,
            ..LoadCase::default()
        },
        &mut a,
        &mut b,
    )?;
    a.truncate(plan.samples_per_revolution().round() as usize);
    Ok((a, s))
}

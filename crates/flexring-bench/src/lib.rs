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
        use flexring::sensor::{SensorKind, add_noise};
        let p = Preset::Int1.params();
        let (v, fs) = (60.0, 10_000.0);
        // One revolution as `flexring signal` makes it (120 modes, 100 load steps, 10 kHz).
        let (a, _) =
            flexring::sensor::record::revolution(&p, SensorKind::Strain, 1500.0, -0.08, v, load)?;
        let n = a.len();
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
        let record = flexring::sensor::record::strain_record(&p, 1500.0, kmh, 6.0, fs, 0.01)?;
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

/// The tracking layer's bench case (#26): int1 strain at 10 kHz and 60 km/h, a new load every
/// three revolutions (1000-3000 N), 0.5 % noise, the default estimator (unilateral contact),
/// streamed twice over: tracking `p0` and `k_w` (the tire is the preset, so the tracked
/// values stay within the rebuild threshold: a warm revolution), and untracked. The
/// difference per revolution is the tracking layer's cost.
pub struct TrackCase {
    /// The record.
    pub record: Vec<f64>,
    /// The tracking stream.
    pub tracked: flexring::inverse::stream::StreamEstimator,
    /// The same stream without tracking.
    pub plain: flexring::inverse::stream::StreamEstimator,
}

impl TrackCase {
    /// Sets the case up (allocates).
    pub fn new() -> Result<TrackCase> {
        use flexring::inverse::estimate::EstimatorConfig;
        use flexring::inverse::stream::{StreamConfig, StreamEstimator, TrackSpec};
        let p = Preset::Int1.params();
        let loads = [1000.0, 2600.0, 1700.0, 3000.0, 1300.0, 2200.0];
        let (record, _) = flexring::sensor::record::varying_load_record(
            |_| p,
            &loads,
            3,
            36,
            |_| 60.0,
            0.005,
            5,
        )?;
        let cfg = EstimatorConfig::new(flexring::sensor::SensorKind::Strain);
        let s = StreamConfig::new(10_000.0);
        let spec = TrackSpec {
            keys: vec!["p0", "k_w"],
            config: flexring::inverse::track::TrackConfig::default(),
            state: None,
        };
        let mut tracked = StreamEstimator::with_tracking(&p, cfg, s, &spec)?;
        let mut plain = StreamEstimator::new(&p, cfg, s)?;
        // One pass first: the tracker learns (its information fills), the estimators warm.
        for c in record.chunks(4096) {
            tracked.push(c, &mut |_| {});
            plain.push(c, &mut |_| {});
        }
        Ok(TrackCase {
            record,
            tracked,
            plain,
        })
    }

    /// Pushes the record once more through one stream (`tracked` or not); returns the
    /// revolutions it completed.
    pub fn run(&mut self, tracked: bool) -> usize {
        let mut revs = 0;
        let st = if tracked {
            &mut self.tracked
        } else {
            &mut self.plain
        };
        for c in self.record.chunks(4096) {
            st.push(c, &mut |_| revs += 1);
        }
        revs
    }
}

/// The lateral estimate case of BENCHMARKS.md (#27): table2 on the unilateral contact at
/// 3000 N, 60 km/h, one revolution of a left-minus-right gauge pair at ±4 cm under a
/// 0.02 rad slip angle at 10 kHz, 0.5 % noise; the in-plane case known, 30 harmonics.
#[derive(Debug)]
pub struct LateralCase {
    model: flexring::Model,
    summary: flexring::Summary,
    phi: Vec<f64>,
    revs: Vec<Vec<f64>>,
    est: flexring::inverse::lateral::LateralEstimator,
    next: usize,
}

/// The gauge pair of [`LateralCase`].
const LATERAL_CHANNEL: flexring::inverse::lateral::LateralChannel =
    flexring::inverse::lateral::LateralChannel::StrainDiff { y_lat: 0.04 };

impl LateralCase {
    /// Sets the case up (allocates).
    pub fn new() -> Result<LateralCase> {
        use flexring::lateral::LateralContact;
        let p = Preset::Table2.params();
        let kmh = 60.0;
        let mut model = flexring::Model::new(&p, flexring::ModelConfig::converged(&p, kmh))?;
        let summary = model.solve(&flexring::LoadCase::default())?;
        let (mut brush, _) = LateralContact::of_solved(&model, &summary, 0.02)?;
        let n = (10_000.0 * 2.0 * std::f64::consts::PI * p.radius / (kmh / 3.6)) as usize;
        let phi: Vec<f64> = (0..n)
            .map(|j| -std::f64::consts::PI + 2.0 * std::f64::consts::PI * j as f64 / n as f64)
            .collect();
        let r = flexring::sensor::lateral::lateral_readings(
            &mut brush,
            &p,
            kmh,
            p.inner_liner_offset(),
            0.04,
            &phi,
        )?;
        let peak = r.strain_diff.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        let mut revs = vec![];
        for s in 0..8 {
            let mut x = r.strain_diff.clone();
            flexring::sensor::add_noise(&mut x, 0.005 * peak, s)?;
            revs.push(x);
        }
        let in_contact = model.loads().points_in_contact();
        let est = flexring::inverse::lateral::LateralEstimator::new(&p, kmh, in_contact, 30)?;
        Ok(LateralCase {
            model,
            summary,
            phi,
            revs,
            est,
            next: 0,
        })
    }

    /// Estimates the next revolution's slip angle and Fy.
    pub fn run(&mut self) -> Result<flexring::inverse::lateral::LateralEstimate> {
        self.next = (self.next + 1) % self.revs.len();
        self.est.estimate(
            self.model.loads(),
            self.summary.patch_lead_rad,
            self.summary.slip,
            LATERAL_CHANNEL,
            &self.phi,
            &self.revs[self.next],
        )
    }
}

//! The worker: one per thread, its models planned once, a case solved into a row without
//! allocating.

use crate::Result;
use flexring::contact::{Loads, PatchSpec};
use flexring::patch::PatchHint;
use flexring::sensor::{self, Sampling, SensorKind, SensorPlan};
use flexring::{Error, LoadCase, LoadModel, Model, ModelConfig, Params};

use crate::peaks::{PeakGrid, strain_peaks};
use crate::row::{SweepOptions, SweepRow};
use crate::spec::SweepCase;

/// Cases per block of warm starts (see the [module docs](crate)).
pub const WARM_BLOCK: usize = 64;

/// Slots of models a worker keeps (one per number of modes and load steps).
const SLOTS: usize = 4;

/// A model and what goes with it, for one number of modes and load steps.
struct Slot {
    config: ModelConfig,
    model: Model,
    /// The discrete brush of a concentrated or force-target case (its own loads, so that
    /// the model's stay those of the solve).
    brush: Loads,
    plan: Option<Plan>,
    grid: Option<flexring::response::GridEvaluator>,
    hint: Option<PatchHint>,
    peaks: PeakGrid,
    /// The lateral brush of the cases with a slip angle, with the tire and speed it was
    /// planned for (re-planned when they change).
    lateral: Option<(Params, f64, flexring::lateral::LateralContact)>,
    used: u64,
}

/// A sensor plan and the radius, speed and offset it was made for.
struct Plan {
    radius: f64,
    speed_kmh: f64,
    y: f64,
    kind: SensorKind,
    sample_rate_hz: f64,
    plan: SensorPlan,
    t: Vec<f64>,
    /// The revolution around the first patch passage ([`SensorPlan::first_revolution`]).
    first: core::ops::Range<usize>,
}

/// Solves sweep cases: one per thread. See the [module docs](crate).
pub struct SweepWorker {
    options: SweepOptions,
    slots: Vec<Slot>,
    clock: u64,
    current: Option<usize>,
    ch1: Vec<f64>,
    ch2: Vec<f64>,
    signal_len: usize,
    w: Vec<f64>,
    v: Vec<f64>,
    strain: Vec<f64>,
}

impl core::fmt::Debug for SweepWorker {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("SweepWorker")
            .field("options", &self.options)
            .field("slots", &self.slots.len())
            .finish()
    }
}

impl SweepWorker {
    /// A worker for `options` (checked here).
    pub fn new(options: SweepOptions) -> Result<SweepWorker> {
        if options.sampled().is_some() {
            flexring::rules::SAMPLE_RATE_HZ.check(options.sample_rate_hz)?;
        }
        if options.curves_points.saturating_mul(3) > crate::row::MAX_LIST_VALUES {
            return Err(crate::SweepError::TooManyListValues {
                values: options.curves_points.saturating_mul(3),
                max: crate::row::MAX_LIST_VALUES,
            });
        }
        if let Some(s) = options.load_steps {
            flexring::contact::check_load_steps(s)?;
        }
        if options.load == LoadModel::Unilateral && options.load_steps.is_some() {
            return Err(Error::InvalidChoice {
                name: "load_steps",
                reason: "the unilateral contact has its own grid: give no load steps",
            }
            .into());
        }
        let n = options.curves_points;
        Ok(SweepWorker {
            options,
            slots: Vec::new(),
            clock: 0,
            current: None,
            ch1: Vec::new(),
            ch2: Vec::new(),
            signal_len: 0,
            w: vec![0.0; n],
            v: vec![0.0; n],
            strain: vec![0.0; n],
        })
    }

    /// The options.
    pub fn options(&self) -> &SweepOptions {
        &self.options
    }

    /// Drops the warm starts: the next case is solved cold.
    pub fn reset(&mut self) {
        for s in &mut self.slots {
            s.hint = None;
        }
    }

    /// The first channel of the last case's sampled revolution (empty when none was asked or
    /// the case failed).
    pub fn signal(&self) -> &[f64] {
        &self.ch1[..self.signal_len]
    }

    /// The accelerometer's tangential channel of the last case (empty for other sensors).
    pub fn signal_tangential(&self) -> &[f64] {
        if self.options.sampled() == Some(SensorKind::Accelerometer) {
            &self.ch2[..self.signal_len]
        } else {
            &[]
        }
    }

    /// The last case's w \[m\], v \[m\] and strain \[-\] on the uniform grid
    /// `φ_j = −π + 2πj/N`, N = `curves_points` (as `flexring simulate --points N`).
    pub fn curves(&self) -> (&[f64], &[f64], &[f64]) {
        (&self.w, &self.v, &self.strain)
    }

    /// Runs case `index` of a sweep: the warm start is dropped when `index` is a multiple of
    /// [`WARM_BLOCK`], then [`SweepWorker::run`].
    pub fn run_indexed(&mut self, index: usize, case: &SweepCase) -> Result<SweepRow> {
        if index.is_multiple_of(WARM_BLOCK) {
            self.reset();
        }
        self.run(case)
    }

    /// Solves one case. An error leaves the worker ready for the next case.
    pub fn run(&mut self, case: &SweepCase) -> Result<SweepRow> {
        self.signal_len = 0;
        let r = self.solve(case);
        if r.is_err() {
            self.signal_len = 0;
            if let Some(s) = self.current.and_then(|i| self.slots.get_mut(i)) {
                s.hint = None;
            }
        }
        r
    }

    fn slot(&mut self, config: ModelConfig, params: &Params) -> Result<usize> {
        self.clock += 1;
        let key = |c: &ModelConfig| (c.modes, c.load_steps);
        let i = match self
            .slots
            .iter()
            .position(|s| key(&s.config) == key(&config))
        {
            Some(i) => i,
            None => {
                let model = Model::new(params, config)?;
                let slot = Slot {
                    config,
                    brush: Loads::new(config.load_steps)?,
                    model,
                    plan: None,
                    grid: None,
                    hint: None,
                    peaks: PeakGrid::new(config.modes)?,
                    lateral: None,
                    used: 0,
                };
                if self.slots.len() < SLOTS {
                    self.slots.push(slot);
                    self.slots.len() - 1
                } else {
                    let (oldest, _) = self
                        .slots
                        .iter()
                        .enumerate()
                        .min_by_key(|(_, s)| s.used)
                        .unwrap_or((0, &self.slots[0]));
                    self.slots[oldest] = slot;
                    oldest
                }
            }
        };
        let s = &mut self.slots[i];
        s.used = self.clock;
        let m = &s.model;
        if m.params() != params || m.config().speed_kmh != config.speed_kmh {
            s.model.set_params_at(params, config.speed_kmh)?;
            s.config.speed_kmh = config.speed_kmh;
            s.hint = None;
        }
        Ok(i)
    }

    fn solve(&mut self, case: &SweepCase) -> Result<SweepRow> {
        let o = self.options;
        let params = case.params;
        params.validate()?;
        flexring::rules::SPEED_KMH.check(case.speed_kmh)?;
        flexring::rules::FZ_N.check(case.fz_n)?;
        match case.fx_n {
            Some(fx) => {
                flexring::rules::FX_N.check(fx)?;
            }
            None => {
                flexring::rules::SLIP.check(case.slip)?;
            }
        }
        let y = params.check_sensor_offset(
            o.sensor_offset_m
                .unwrap_or_else(|| params.inner_liner_offset()),
        )?;
        let config = ModelConfig::converged_with(&params, case.speed_kmh, o.modes, o.load_steps);
        let i = self.slot(config, &params)?;
        self.current = Some(i);
        let slot = &mut self.slots[i];
        let steps = slot.config.load_steps;
        let mut load_case = LoadCase {
            fz_n: case.fz_n,
            slip: case.slip,
            load: o.load,
            patch: PatchSpec::Geometric,
        };
        if let Some(target) = case.fx_n {
            // The patch first (it does not depend on slip), then the slip of the brush force.
            // The normal load at no slip, then the brush on it (for a concentrated force,
            // the distributed load of the same patch, whose brush force it lumps).
            let normal = LoadCase {
                slip: 0.0,
                load: if o.load == LoadModel::Concentrated {
                    LoadModel::Distributed
                } else {
                    o.load
                },
                ..load_case
            };
            let g = slot.model.solve_near(&normal, slot.hint)?;
            if o.load != LoadModel::Unilateral {
                slot.hint = Some(PatchHint {
                    fz_n: case.fz_n,
                    phi_r: g.patch_half_angle_rad,
                });
            }
            let (model, brush) = (&slot.model, &mut slot.brush);
            load_case.slip = flexring::brush::slip_for_force(
                &mut |s| {
                    model.fill_brush(brush, s)?;
                    Ok(brush.brush_force(params.radius))
                },
                target,
            )?;
        }
        let hint = if o.load == LoadModel::Unilateral {
            None
        } else {
            slot.hint
        };
        let summary = slot.model.solve_near(&load_case, hint)?;
        if o.load != LoadModel::Unilateral {
            slot.hint = Some(PatchHint {
                fz_n: case.fz_n,
                phi_r: summary.patch_half_angle_rad,
            });
        }
        let cx = match o.load {
            LoadModel::Concentrated => {
                slot.brush.fill_distributed(
                    &params,
                    case.fz_n,
                    load_case.slip,
                    summary.patch_half_angle_rad,
                    steps,
                )?;
                slot.brush
                    .brush_slip_stiffness(&params, load_case.slip, summary.patch_lead_rad)
            }
            _ => slot.model.loads().brush_slip_stiffness(
                &params,
                load_case.slip,
                summary.patch_lead_rad,
            ),
        };
        let peaks = strain_peaks(
            slot.model.response(),
            y,
            summary.patch_lead_rad,
            summary.patch_trail_rad,
            &mut slot.peaks,
        )?;
        let mut row = SweepRow {
            fz_n: summary.fz_n,
            slip: summary.slip,
            speed_kmh: summary.speed_kmh,
            fx_n: summary.fx_n,
            cx_n: cx,
            contact_length_m: summary.contact_length_m,
            rim_lowering_m: summary.rim_lowering_m,
            patch_half_angle_rad: summary.patch_half_angle_rad,
            patch_lead_rad: summary.patch_lead_rad,
            patch_trail_rad: summary.patch_trail_rad,
            peak_strain: peaks[0].1,
            peak_strain_rad: peaks[0].0,
            compressive_peak_entry: peaks[1].1,
            compressive_peak_entry_rad: peaks[1].0,
            compressive_peak_exit: peaks[2].1,
            compressive_peak_exit_rad: peaks[2].0,
            modes: summary.modes,
            load_steps: summary.load_steps,
            features: None,
            lateral: None,
        };
        if let Some(alpha) = case.slip_angle_rad {
            let fresh = slot
                .lateral
                .as_ref()
                .is_none_or(|(p, v, _)| *p != params || *v != case.speed_kmh);
            if fresh {
                let brush = flexring::lateral::LateralContact::new(
                    &params,
                    &flexring::lateral::LateralParams::of(&params),
                    case.speed_kmh,
                    slot.model.loads().capacity(),
                )?;
                slot.lateral = Some((params, case.speed_kmh, brush));
            }
            let (_, _, brush) = slot.lateral.as_mut().expect("planned above");
            row.lateral = Some(brush.solve(
                slot.model.loads(),
                summary.patch_lead_rad,
                load_case.slip,
                alpha,
            )?);
        }
        if let Some(kind) = o.sampled() {
            let fresh = slot.plan.as_ref().is_none_or(|p| {
                p.radius != params.radius
                    || p.speed_kmh != case.speed_kmh
                    || p.y != y
                    || p.kind != kind
                    || p.sample_rate_hz != o.sample_rate_hz
            });
            if fresh {
                flexring::rules::ROLLING_SPEED_KMH.check(case.speed_kmh)?;
                let sampling = Sampling {
                    sensor_offset_m: y,
                    ..Sampling::new(&params, o.sample_rate_hz)
                };
                let plan =
                    SensorPlan::new(&params, case.speed_kmh, slot.config.modes, kind, &sampling)?;
                let t = (0..plan.len()).map(|j| plan.time(j)).collect();
                let first = plan.first_revolution();
                slot.plan = Some(Plan {
                    first,
                    radius: params.radius,
                    speed_kmh: case.speed_kmh,
                    y,
                    kind,
                    sample_rate_hz: o.sample_rate_hz,
                    plan,
                    t,
                });
            }
            let Some(p) = slot.plan.as_mut() else {
                unreachable!("made above")
            };
            let n = p.plan.len();
            if self.ch1.len() < n {
                self.ch1.resize(n, 0.0);
            }
            let n2 = if kind == SensorKind::Accelerometer {
                n
            } else {
                0
            };
            if self.ch2.len() < n2 {
                self.ch2.resize(n2, 0.0);
            }
            p.plan
                .check_patch_resolution(summary.patch_half_angle_rad)?;
            p.plan.sample(
                slot.model.response(),
                &mut self.ch1[..n],
                &mut self.ch2[..n2],
            )?;
            if o.features {
                let (lo, hi) = (p.first.start, p.first.end);
                row.features = Some(sensor::extract_features(
                    kind,
                    &p.t[lo..hi],
                    &self.ch1[lo..hi],
                    p.plan.omega(),
                    params.radius,
                    p.plan.angle(lo),
                )?);
            }
            if o.signal.is_some() {
                self.signal_len = n;
            }
        }
        if o.curves_points > 0 {
            let response = slot.model.response();
            {
                if slot.grid.is_none() {
                    slot.grid = Some(flexring::response::GridEvaluator::new(o.curves_points)?);
                }
                if let Some(g) = slot.grid.as_mut() {
                    g.evaluate(response, y, &mut self.w, &mut self.v, &mut self.strain)?;
                }
            }
        }
        let finite = row.values().iter().all(|v| v.is_finite())
            && row.feature_values().iter().flatten().all(|v| v.is_finite());
        if !finite {
            return Err(Error::InvalidInput {
                name: "case",
                value: f64::NAN,
                reason: "the case gave a non-finite result: out of the model's range",
            }
            .into());
        }
        Ok(row)
    }
}

//! `flexring signal`: what a sensor on the inner liner records.

use crate::args::{DataFormat, SensorArg, SignalArgs};
use anyhow::{Context, Result};
use flexring::sensor::record::{Degradation, make_lateral_signal};
use flexring::sensor::{self, Features, Sampling, SensorKind, SensorPlan};
use flexring::{Model, Params};
use flexring_io::{RunSummary, SignalTable};
use flexring_plot::{Figure, Panel, Series};

/// A sampled record with its summary.
pub struct SignalRun {
    pub kind: SensorKind,
    pub params: Params,
    pub plan: SensorPlan,
    pub record: RunSummary,
    pub t: Vec<f64>,
    pub phi: Vec<f64>,
    pub ch1: Vec<f64>,
    pub ch2: Vec<f64>,
    /// The lateral channels (`--slip-angle-rad`): `strain_diff`, `a_y_mps2`.
    pub lateral: Vec<(&'static str, Vec<f64>)>,
    /// The rest of what made the record (sampling, noise, model), as `# key=value` lines.
    pub made_with: Vec<(String, String)>,
}

impl SensorArg {
    pub fn kind(self) -> SensorKind {
        match self {
            SensorArg::Strain => SensorKind::Strain,
            SensorArg::Laser => SensorKind::Laser,
            SensorArg::Accel => SensorKind::Accelerometer,
        }
    }
}

/// Solves the case and samples the sensor (noise and quantisation included).
pub fn record(a: &SignalArgs) -> Result<SignalRun> {
    match a.model.speed_kmh {
        None => {
            anyhow::bail!("a sensor signal needs the rolling speed: give --speed-kmh KMH (> 0)")
        }
        Some(v) if v.is_nan() || v <= 0.0 => {
            anyhow::bail!("--speed-kmh {v}: a sensor signal needs a positive rolling speed")
        }
        Some(_) => {}
    }
    let s = a.model.setup()?;
    let kind = a.sensor.kind();
    let sampling = Sampling {
        sample_rate_hz: a.sample_rate_hz,
        revolutions: a.revolutions,
        mount_angle_rad: a.mount_angle_rad,
        gravity: a.gravity,
        sensor_offset_m: s.y,
    };
    let mut model = Model::new(&s.params, s.config)?;
    let degradation = Degradation {
        noise: a.noise,
        seed: a.seed,
        quantize: a.quantize,
    };
    let (made, lateral) = make_lateral_signal(
        &mut model,
        kind,
        &sampling,
        &s.case,
        degradation,
        a.slip_angle_rad,
        a.sensor_offset_lat_m,
    )?;
    let mut record = RunSummary::new(
        &made.summary,
        &model.contact_check(),
        s.y,
        &s.params,
        &s.source,
    );
    if let Some(l) = &lateral {
        record.lateral = Some(l.loads);
        record.lateral_params = Some(flexring::lateral::LateralParams::of(&s.params));
    }
    let lateral: Vec<_> = lateral.and_then(|l| l.channel).into_iter().collect();
    let mut made_with = vec![
        ("sample_rate_hz", format!("{:?}", a.sample_rate_hz)),
        ("revolutions", format!("{:?}", a.revolutions)),
        ("mount_angle_rad", format!("{:?}", a.mount_angle_rad)),
        ("gravity", a.gravity.to_string()),
        ("noise", format!("{:?}", a.noise.unwrap_or(0.0))),
        ("seed", a.seed.to_string()),
        ("quantize", format!("{:?}", a.quantize.unwrap_or(0.0))),
        ("modes", s.config.modes.to_string()),
        ("load_steps", s.config.load_steps.to_string()),
        ("load", s.case.load.name().to_string()),
    ];
    if let Some(alpha) = a.slip_angle_rad {
        made_with.push(("slip_angle_rad", format!("{alpha:?}")));
        made_with.push((
            "sensor_offset_lat_m",
            format!("{:?}", a.sensor_offset_lat_m),
        ));
    }
    match s.case.patch {
        flexring::PatchSpec::HalfAngle(v) => {
            made_with.push(("patch_half_angle_rad", format!("{v:?}")))
        }
        flexring::PatchSpec::Length(v) => made_with.push(("patch_length_m", format!("{v:?}"))),
        flexring::PatchSpec::Geometric => {}
    }
    let made_with = made_with
        .into_iter()
        .map(|(k, v)| (k.to_string(), v))
        .collect();
    Ok(SignalRun {
        made_with,
        kind,
        params: s.params,
        t: made.t_s,
        phi: made.phi_rad,
        plan: made.plan,
        record,
        ch1: made.ch1,
        ch2: made.ch2,
        lateral,
    })
}

impl SignalRun {
    fn channels(&self) -> Vec<(&'static str, &[f64])> {
        self.kind
            .channels()
            .iter()
            .zip([self.ch1.as_slice(), self.ch2.as_slice()])
            .map(|(c, v)| (c.column, v))
            .chain(self.lateral.iter().map(|(c, v)| (*c, v.as_slice())))
            .collect()
    }

    fn table(&self) -> SignalTable<'_> {
        let r = &self.record;
        SignalTable {
            conditions: vec![
                ("signal".into(), self.kind.channels()[0].column.into()),
                ("sensor".into(), self.kind.name().into()),
                ("fz_n".into(), format!("{:?}", r.summary.fz_n)),
                ("speed_kmh".into(), format!("{:?}", r.summary.speed_kmh)),
                ("slip".into(), format!("{:?}", r.summary.slip)),
                ("p0_pa".into(), format!("{:?}", self.params.p0)),
                ("fx_n".into(), format!("{:?}", r.summary.fx_n)),
                ("sensor_offset_m".into(), format!("{:?}", r.sensor_offset_m)),
                (
                    "params".into(),
                    flexring_io::self_contained_source(&self.params, &r.params_source),
                ),
            ]
            .into_iter()
            .chain(self.made_with.iter().cloned())
            .collect(),
            t_s: &self.t,
            phi_rad: &self.phi,
            channels: self.channels(),
        }
    }

    /// Features of one revolution centred on the first patch passage.
    pub fn features(&self) -> Result<Features> {
        let range = self.plan.first_revolution();
        let (lo, hi) = (range.start, range.end);
        sensor::extract_features(
            self.kind,
            &self.t[lo..hi],
            &self.ch1[lo..hi],
            self.plan.omega(),
            self.params.radius,
            self.phi[lo],
        )
        .context("extracting the contact-patch features of the first revolution")
    }
}

pub fn run(a: SignalArgs) -> Result<()> {
    if let Some(p) = &a.plot {
        flexring_plot::check_path(p)?;
    }
    crate::distinct_outputs(&[a.out.as_deref(), a.plot.as_deref()])?;
    let run = record(&a)?;
    let features = if a.features || a.format == DataFormat::Json {
        Some(run.features()?)
    } else {
        None
    };
    // The plot's data is checked before any output is written, so that a plot that cannot
    // be drawn does not leave --out replaced behind an error.
    let fig = a.plot.as_ref().map(|_| figure(&run));
    if let (Some(path), Some(fig)) = (&a.plot, &fig) {
        flexring_plot::validate(fig, path)?;
    }
    let table = run.table();
    let parquet = a
        .out
        .as_deref()
        .filter(|p| p.extension().is_some_and(|e| e == "parquet"));
    if let Some(p) = parquet {
        // A Parquet record: the CSV's columns, the condition lines as metadata.
        #[cfg(feature = "parquet")]
        flexring_io::signal_to_parquet(&table, p)?;
        #[cfg(not(feature = "parquet"))]
        anyhow::bail!(
            "{}: this build of flexring has no Parquet (the `parquet` feature)",
            p.display()
        );
    } else {
        let text = match a.format {
            DataFormat::Csv => flexring_io::signal_to_csv(&table),
            DataFormat::Json => flexring_io::signal_to_json(&table, &run.record, features.as_ref()),
        };
        flexring_io::write_output(a.out.as_deref(), &text)?;
    }
    if let (Some(path), Some(fig)) = (&a.plot, &fig) {
        flexring_plot::render(fig, path)?;
    }
    eprintln!(
        "{} sensor, {} samples at {} Hz ({:.1} per revolution): {}",
        run.kind.name(),
        run.t.len(),
        a.sample_rate_hz,
        run.plan.samples_per_revolution(),
        run.record.one_line()
    );
    if a.features && a.format == DataFormat::Csv {
        eprintln!("{}", serde_json::to_string(&features)?);
    }
    Ok(())
}

fn figure(run: &SignalRun) -> Figure {
    let t_ms: Vec<f64> = run.t.iter().map(|t| t * 1e3).collect();
    let panel = |label: &str, y: Vec<f64>| Panel {
        x_label: "t [ms]".into(),
        y_label: label.into(),
        series: vec![Series {
            label: label.into(),
            x: t_ms.clone(),
            y,
            ..Series::default()
        }],
        equal_aspect: false,
    };
    let panels = run
        .kind
        .channels()
        .iter()
        .zip([&run.ch1, &run.ch2])
        .map(|(c, v)| panel(c.label, v.iter().map(|x| x * c.display_scale).collect()))
        .chain(run.lateral.iter().map(|(c, v)| match *c {
            "strain_diff" => panel(
                "strain left - right [µm/m]",
                v.iter().map(|x| x * 1e6).collect(),
            ),
            _ => panel("a_y [m/s²]", v.clone()),
        }))
        .collect();
    Figure::new(
        format!(
            "{} sensor: {}",
            run.kind.name(),
            crate::plots::case_title(&run.record, &run.params)
        ),
        panels,
    )
}

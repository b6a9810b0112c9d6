//! `flexring fit`: identify a tire's ring parameters from measured records.

use crate::args::{FitArgs, ReportFormat};
use anyhow::{Context, Result, bail};
use flexring::inverse::identify::{self, FitConfig, FitReport, Record};
use flexring_plot::{Figure, LineStyle, Panel, Series};
use std::time::Instant;

pub fn run(a: FitArgs) -> Result<()> {
    if let Some(p) = &a.plot {
        flexring_plot::check_path(p)?;
    }
    crate::distinct_outputs(&[a.out.as_deref(), a.plot.as_deref()])?;
    let keys: Vec<&str> = a
        .fit
        .split(',')
        .map(str::trim)
        .filter(|k| !k.is_empty())
        .collect();
    if keys.is_empty() {
        bail!("--fit: give the parameters to fit, e.g. --fit ei,k_w,k_v");
    }
    let mut records: Vec<Record> = vec![];
    let mut tires = vec![];
    // The model the records were made with (`# modes=`, `# load_steps=`): the fit's default.
    let (mut modes, mut load_steps) = (Made::default(), Made::default());
    let mut loads = vec![];
    let mut lab = vec![];
    for d in &a.data {
        let (path, overrides) = flexring_io::split_record_spec(d)?;
        // A lab sheet (deflections, footprints, frequencies, a slip curve), by its header.
        if let Some(l) = flexring_io::read_lab_record(&path, &overrides)? {
            lab.push(l);
            continue;
        }
        let mut reader = a.columns.open(&path.display().to_string())?;
        tires.extend(crate::tire::TireLine::of(&reader)?);
        modes.add(&reader, "modes")?;
        load_steps.add(&reader, "load_steps")?;
        if let Some(l) = crate::tire::record_load(&reader)? {
            loads.push((l, reader.name().to_string()));
        }
        let mut r = flexring_io::record_from_reader(&mut reader, &overrides)?;
        if a.fit_offset {
            r.fit_offset = true;
        }
        if a.fit_patch {
            r.fit_patch = true;
        }
        records.push(r);
    }
    // The records' own pressures win over the tire's p0, so p0 may differ there too.
    let mut free = keys.clone();
    if !records.is_empty() && records.iter().all(|r| r.p0_pa.is_some()) {
        free.push("p0");
    }
    let (params, source) = a.source.resolve(&tires, &free)?;
    let model = crate::converged_config(
        &params,
        0.0,
        a.modes.or(modes.agreed()),
        a.load_steps.or(load_steps.agreed()),
    );
    // The load model: --load, else the records' (which must agree), else the default.
    let load = match (a.load, loads.first()) {
        (Some(l), _) => l,
        (None, Some((first, name))) => {
            if let Some((other, at)) = loads.iter().find(|(l, _)| l != first) {
                bail!(
                    "{name} was made with the {} load model and {at} with the {}: give --load",
                    first.name(),
                    other.name()
                );
            }
            *first
        }
        (None, None) => flexring::LoadModel::default(),
    };
    let cfg = FitConfig {
        modes: model.modes,
        load_steps: model.load_steps,
        starts: usize::from(a.starts),
        load,
        ..FitConfig::default()
    };
    // Each sheet against this fit's modes, named (the reader checked it against the most).
    for l in &lab {
        l.check(cfg.modes)
            .map_err(|e| anyhow::anyhow!("{}: {e}", l.name))?;
    }
    let t0 = Instant::now();
    let busy = crate::progress::spinner(
        format!(
            "fitting {} to {} record(s)",
            keys.join(", "),
            records.len() + lab.len()
        ),
        true,
    );
    let report = identify::fit_with_lab(&params, &keys, &records, &lab, &cfg);
    busy.finish_and_clear();
    let report = report?;
    let time_ms = t0.elapsed().as_secs_f64() * 1e3;
    let text = match a.format {
        ReportFormat::Toml => toml_report(&report, &records, &source, time_ms),
        ReportFormat::Json => json_report(&report, time_ms)?,
    };
    // The plot's data is checked before the report is written.
    let fig = a.plot.as_ref().map(|_| figure(&report, &records));
    if let (Some(path), Some(fig)) = (&a.plot, &fig) {
        flexring_plot::validate(fig, path)?;
    }
    flexring_io::write_output(a.out.as_deref(), &text)?;
    if let (Some(path), Some(fig)) = (&a.plot, &fig) {
        flexring_plot::render(fig, path)?;
    }
    eprintln!("{}", human(&report, records.len(), time_ms));
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    if !report.converged {
        return Err(NotConverged.into());
    }
    Ok(())
}

/// A count the records say they were made with (`# modes=`): the value when every record
/// that gives it gives the same, None when none does or they differ.
#[derive(Default)]
struct Made {
    values: Vec<usize>,
}

impl Made {
    fn add<R: std::io::BufRead>(
        &mut self,
        r: &flexring_io::reader::RecordReader<R>,
        key: &str,
    ) -> Result<()> {
        if let Some((v, line)) = r.condition(key) {
            let n = v
                .parse::<usize>()
                .with_context(|| format!("{}:{line}: `{key}={v}` is not a count", r.name()))?;
            self.values.push(n);
        }
        Ok(())
    }

    fn agreed(&self) -> Option<usize> {
        let first = *self.values.first()?;
        self.values.iter().all(|&v| v == first).then_some(first)
    }
}

/// A fit whose result is written but not to be trusted: `flexring fit` exits with status 3.
#[derive(Debug)]
pub struct NotConverged;

impl std::fmt::Display for NotConverged {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(
            "the fit did not converge (the warnings above say why): its result is written, \
             but do not trust it",
        )
    }
}

impl std::error::Error for NotConverged {}

/// The report for a person; `sensor_records` of `r.records` are sensor records (the rest lab
/// sheets, each with its own unit, so there is no overall RMS in one unit without them).
fn human(r: &FitReport, sensor_records: usize, time_ms: f64) -> String {
    let mut s = format!(
        "fit of {} signal(s): {} iterations, {} evaluations, {time_ms:.1} ms, stopped: {}\n",
        r.records.len(),
        r.iterations,
        r.evaluations,
        r.stop_reason
    );
    for ((k, v), se) in r.keys.iter().zip(&r.values).zip(&r.std_errors) {
        s.push_str(&format!("  {k:>5} = {v:.6e} ± {se:.2e}\n"));
    }
    for rec in &r.records {
        s.push_str(&format!(
            "  {}: rmse {:.4e} ({} samples)\n",
            rec.name, rec.rmse, rec.samples
        ));
    }
    if sensor_records > 0 {
        s.push_str(&format!(
            "  overall rmse {:.4e} (normalised {:.4e})",
            r.rmse, r.rmse_normalised
        ));
    } else {
        s.push_str(&format!(
            "  overall normalised rmse {:.4e} (lab sheets only: each rmse above is in its \
             sheet's unit)",
            r.rmse_normalised
        ));
    }
    s
}

/// The fitted set as TOML, its outcome as comments. The records' own pressures (their
/// `# p0=` lines, which the fit used instead of the start set's) are said in a comment, and
/// one pressure shared by all records is written as the file's `p0`.
fn toml_report(r: &FitReport, records: &[Record], source: &str, time_ms: f64) -> String {
    let mut header = vec![
        format!(
            "flexring fit: {} fitted from the start set {source}",
            r.keys.join(", ")
        ),
        format!(
            "overall rmse {:.6e}, normalised {:.6e}; {} iterations, {} evaluations, {time_ms:.1} ms ({})",
            r.rmse, r.rmse_normalised, r.iterations, r.evaluations, r.stop_reason
        ),
    ];
    if !r.converged {
        header.push("NOT CONVERGED: see the warnings".into());
    }
    for ((k, v), se) in r.keys.iter().zip(&r.values).zip(&r.std_errors) {
        header.push(format!("{k} = {v:e} +/- {se:e}"));
    }
    for w in &r.warnings {
        header.push(format!("warning: {w}"));
    }
    let mut params = r.params;
    let pressures: Vec<(&str, f64)> = records
        .iter()
        .filter_map(|rec| Some((rec.name.as_str(), rec.p0_pa?)))
        .collect();
    if let Some(&(_, first)) = pressures.first() {
        let all_same = pressures.len() == records.len() && pressures.iter().all(|p| p.1 == first);
        if all_same {
            header.push(format!(
                "p0 = {first} Pa is the records' own pressure (their `# p0=` lines), used by \
                 the fit instead of the start set's {} Pa",
                r.params.p0
            ));
            params.p0 = first;
        } else {
            header.push(format!(
                "the records have their own pressures, used by the fit: {}; p0 below is the \
                 start set's",
                pressures
                    .iter()
                    .map(|(n, p)| format!("{n} {p} Pa"))
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
    }
    let h: Vec<&str> = header.iter().map(String::as_str).collect();
    flexring_io::params_to_toml(&params, &h)
}

/// The JSON report: the core's [`FitReport`] in its serde form, and the time taken.
fn json_report(r: &FitReport, time_ms: f64) -> Result<String> {
    let mut v = serde_json::to_value(r)?;
    v["time_ms"] = serde_json::json!(time_ms);
    Ok(serde_json::to_string_pretty(&v)?)
}

fn figure(r: &FitReport, records: &[Record]) -> Figure {
    let mut panels = vec![];
    for (rec, fit) in records.iter().zip(&r.records) {
        let channel = rec.sensor.channels()[0];
        let (label, scale) = (channel.label, channel.display_scale);
        let (xlabel, xs): (&str, Vec<f64>) = if rec.x_is_time {
            ("t [ms]", rec.x.iter().map(|t| t * 1e3).collect())
        } else {
            ("phi [deg]", rec.x.iter().map(|p| p.to_degrees()).collect())
        };
        let measured: Vec<f64> = rec.y.iter().map(|v| v * scale).collect();
        let fitted: Vec<f64> = fit.fitted.iter().map(|v| v * scale).collect();
        let resid: Vec<f64> = fitted.iter().zip(&measured).map(|(f, m)| f - m).collect();
        panels.push(Panel {
            x_label: xlabel.into(),
            y_label: format!("{label}: {}", rec.name),
            series: vec![
                Series {
                    label: "measured".into(),
                    x: xs.clone(),
                    y: measured,
                    color: 0,
                    style: LineStyle::Solid,
                },
                Series {
                    label: "fitted".into(),
                    x: xs.clone(),
                    y: fitted,
                    color: 1,
                    style: LineStyle::Dashed,
                },
            ],
            equal_aspect: false,
        });
        panels.push(Panel {
            x_label: xlabel.into(),
            y_label: format!(
                "residual (fitted − measured) [{}]",
                &label[label.find('[').unwrap() + 1..label.len() - 1]
            ),
            series: vec![Series {
                label: "residual".into(),
                x: xs,
                y: resid,
                color: 2,
                style: LineStyle::Solid,
            }],
            equal_aspect: false,
        });
    }
    let mut f = Figure::new(
        format!(
            "flexring fit of {}: rmse {:.3e} (normalised {:.3e})",
            r.keys.join(", "),
            r.rmse,
            r.rmse_normalised
        ),
        panels,
    );
    f.panel_height = 300;
    f
}

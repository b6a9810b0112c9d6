//! `flexring characterize`: a tire's standard characteristics from its parameters, and its lab
//! sheets (the measurements a tire lab makes), which `flexring fit --data` reads back
//! (the model of both: `flexring::inverse::identify::lab`).

use crate::args::{CharacterizeArgs, TextFormat};
use anyhow::{Result, bail};
use flexring::inverse::identify::lab::{self, Characteristics, LabKind, LabRecord};
use flexring_plot::{Figure, LineStyle, Panel, Series};

pub fn run(a: CharacterizeArgs) -> Result<()> {
    if let Some(p) = &a.plot {
        flexring_plot::check_path(p)?;
    }
    let (params, source) = a.source.load()?;
    let config = crate::converged_config(&params, 0.0, a.modes, None);
    let load = a.load.unwrap_or_default();
    let mut model = lab::lab_model(&params, config.modes, config.load_steps, load)?;
    let c = lab::characterize(&mut model, &params, load, a.fz_n)?;
    let sheets = lab::lab_sheets(&mut model, &params, load, a.fz_n)?;
    // Every file is checked before any is written: a refused sheet leaves the others unmade.
    let files: Vec<(std::path::PathBuf, String)> = match &a.out_dir {
        Some(dir) => sheets
            .iter()
            .map(|s| {
                (
                    dir.join(format!("{}.csv", s.kind.name())),
                    flexring_io::lab_record_to_csv(s),
                )
            })
            .collect(),
        None => vec![],
    };
    if let Some(dir) = &a.out_dir {
        flexring_io::files::create_folder(dir)?;
        // A dangling symbolic link counts too: what it names is not ours to create.
        if let Some((p, _)) = files.iter().find(|(p, _)| p.symlink_metadata().is_ok()) {
            bail!(
                "{} exists: characterize writes its sheets only where there are none",
                p.display()
            );
        }
    }
    let fig = a.plot.as_ref().map(|_| figure(&sheets, &source));
    if let (Some(path), Some(fig)) = (&a.plot, &fig) {
        flexring_plot::validate(fig, path)?;
    }
    for (p, text) in &files {
        flexring_io::write_output(Some(p), text)?;
    }
    let text = match a.format {
        TextFormat::Json => {
            let mut v = serde_json::to_value(&c)?;
            v["params_source"] = serde_json::json!(source);
            v["load"] = serde_json::json!(load.name());
            v["modes"] = serde_json::json!(config.modes);
            serde_json::to_string_pretty(&v)? + "\n"
        }
        TextFormat::Text => table(&c, &source, load.name()),
    };
    flexring_io::write_output(None, &text)?;
    if let (Some(path), Some(fig)) = (&a.plot, &fig) {
        flexring_plot::render(fig, path)?;
    }
    Ok(())
}

/// The characteristics as a table for people.
fn table(c: &Characteristics, source: &str, load: &str) -> String {
    let mut rows = vec![
        format!("tire {source}, {load} contact, at rest, Fz {} N", c.fz_n),
        format!(
            "deflection (rim lowering)     {:>12.3} mm",
            c.deflection_m * 1e3
        ),
        format!(
            "vertical stiffness dFz/dδ     {:>12.1} N/mm",
            c.vertical_stiffness_n_per_m * 1e-3
        ),
        format!(
            "contact length                {:>12.1} mm",
            c.contact_length_m * 1e3
        ),
        format!("slip stiffness dFx/ds         {:>12.0} N", c.cx_n),
        format!(
            "loaded radius R − δ           {:>12.1} mm",
            c.loaded_radius_m * 1e3
        ),
        format!(
            "effective rolling radius      {:>12.1} mm (R: the belt is inextensible)",
            c.effective_rolling_radius_m * 1e3
        ),
    ];
    for (n, f) in c.natural_frequency_hz.iter().enumerate() {
        rows.push(format!("natural frequency, mode {n}     {f:>12.2} Hz"));
    }
    rows.join("\n") + "\n"
}

/// One panel per sheet: its values against its first input (the footprints one curve per
/// pressure).
fn figure(sheets: &[LabRecord], source: &str) -> Figure {
    let panels = sheets
        .iter()
        .map(|s| {
            let cols = s.kind.columns();
            let unit = |c: &str| {
                flexring::names::unit_of(c).map_or(c.to_string(), |u| format!("{c} [{u}]"))
            };
            let mut groups: Vec<(f64, Vec<f64>, Vec<f64>)> = vec![];
            for (x, y) in s.x.iter().zip(&s.y) {
                match groups.iter_mut().find(|g| g.0 == x[1]) {
                    Some(g) => {
                        g.1.push(x[0]);
                        g.2.push(*y);
                    }
                    None => groups.push((x[1], vec![x[0]], vec![*y])),
                }
            }
            Panel {
                x_label: unit(cols[0]),
                y_label: unit(cols[cols.len() - 1]),
                series: groups
                    .into_iter()
                    .enumerate()
                    .map(|(i, (p, x, y))| Series {
                        label: if s.kind == LabKind::Footprint {
                            format!("p0 {:.2} bar", p / 1e5)
                        } else {
                            s.kind.name().to_string()
                        },
                        x,
                        y,
                        color: i,
                        style: LineStyle::Solid,
                    })
                    .collect(),
                equal_aspect: false,
            }
        })
        .collect();
    Figure::new(format!("flexring characterize, {source}"), panels)
}

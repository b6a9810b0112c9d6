//! `flexring estimate --plot`: the loads of every estimated revolution against time and,
//! when the stream tracks tire keys, each tracked key with its band (± 2 standard errors).

use flexring::inverse::stream::Revolution;
use flexring_plot::{Figure, LineStyle, Panel, Series};

/// What the figure draws, gathered revolution by revolution.
#[derive(Default)]
pub(crate) struct History {
    t: Vec<f64>,
    fz: Vec<f64>,
    fx: Vec<f64>,
    /// Per tracked key: its name, values and standard errors.
    tracked: Vec<(&'static str, Vec<f64>, Vec<f64>)>,
}

impl History {
    /// Adds a revolution with an estimate (times on the record's clock); others are left out.
    pub(crate) fn push(&mut self, r: &Revolution) {
        let Ok(e) = &r.estimate else {
            return;
        };
        self.t.push(r.t_s);
        self.fz.push(e.fz_n);
        self.fx.push(e.fx_n);
        if let Some(v) = &r.track {
            if self.tracked.is_empty() {
                self.tracked = (0..v.n).map(|k| (v.keys[k], vec![], vec![])).collect();
            }
            for (k, (_, vals, ses)) in self.tracked.iter_mut().enumerate() {
                vals.push(v.values[k]);
                ses.push(v.std_errors[k]);
            }
        }
    }

    /// The figure: Fz and Fx against time, then each tracked key with its band.
    pub(crate) fn figure(&self, name: &str) -> Figure {
        let series = |label: &str, y: &[f64], color: usize, style: LineStyle| Series {
            label: label.into(),
            x: self.t.clone(),
            y: y.to_vec(),
            color,
            style,
        };
        let mut panels = vec![Panel {
            x_label: "t [s]".into(),
            y_label: "force [N]".into(),
            series: vec![
                series("Fz", &self.fz, 0, LineStyle::Solid),
                series("Fx", &self.fx, 1, LineStyle::Solid),
            ],
            equal_aspect: false,
        }];
        for (key, vals, ses) in &self.tracked {
            let unit = flexring::names::unit_of(key).unwrap_or("");
            let band = |sign: f64| -> Vec<f64> {
                vals.iter()
                    .zip(ses)
                    .map(|(v, s)| v + sign * 2.0 * s)
                    .collect()
            };
            panels.push(Panel {
                x_label: "t [s]".into(),
                y_label: if unit.is_empty() {
                    format!("tracked {key}")
                } else {
                    format!("tracked {key} [{unit}]")
                },
                series: vec![
                    series(key, vals, 2, LineStyle::Solid),
                    series("+2 SE", &band(1.0), 2, LineStyle::Dashed),
                    series("-2 SE", &band(-1.0), 2, LineStyle::Dashed),
                ],
                equal_aspect: false,
            });
        }
        let what = if self.tracked.is_empty() {
            String::new()
        } else {
            let keys: Vec<&str> = self.tracked.iter().map(|(k, _, _)| *k).collect();
            format!(", tracking {}", keys.join(", "))
        };
        Figure::new(
            format!(
                "flexring estimate of {name}: {} revolutions{what}",
                self.t.len()
            ),
            panels,
        )
    }
}

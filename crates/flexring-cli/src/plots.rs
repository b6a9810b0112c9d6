//! Turning simulation results into [`flexring_plot::Figure`]s.

use flexring::{Curves, Params};
use flexring_io::RunSummary;
use flexring_plot::{Figure, LineStyle, Panel, Series};

/// One curve of a figure: a label, the simulated curves, a colour and a stroke.
pub struct Curve<'a> {
    pub label: String,
    pub curves: &'a Curves,
    pub color: usize,
    pub style: LineStyle,
}

impl<'a> Curve<'a> {
    pub fn new(label: &str, curves: &'a Curves, color: usize) -> Curve<'a> {
        Curve {
            label: label.to_string(),
            curves,
            color,
            style: LineStyle::Solid,
        }
    }

    pub fn styled(mut self, style: LineStyle) -> Curve<'a> {
        self.style = style;
        self
    }
}

/// The case in words: parameter source, pressure, load model, Fz, slip, speed.
pub fn case_title(r: &RunSummary, params: &Params) -> String {
    format!(
        "{}, p0 {:.2} bar, {} load, Fz {:.0} N, slip {}, {:.0} km/h",
        r.params_source,
        params.p0 / 1e5,
        r.summary.load.name(),
        r.summary.fz_n,
        r.summary.slip,
        r.summary.speed_kmh
    )
}

fn series(c: &Curve, y: impl Fn(&Curves) -> Vec<f64>) -> Series {
    Series {
        label: c.label.clone(),
        x: c.curves.phi.iter().map(|p| p.to_degrees()).collect(),
        y: y(c.curves),
        color: c.color,
        style: c.style,
    }
}

/// A panel of one quantity against φ in degrees.
pub fn quantity_panel(curves: &[Curve], which: Quantity) -> Panel {
    Panel {
        x_label: "phi [deg]".into(),
        y_label: which.label().into(),
        series: curves
            .iter()
            .map(|c| series(c, |k| which.values(k)))
            .collect(),
        equal_aspect: false,
    }
}

/// The three response quantities, in plot units.
#[derive(Clone, Copy)]
pub enum Quantity {
    W,
    V,
    Strain,
}

impl Quantity {
    fn label(self) -> &'static str {
        match self {
            Quantity::W => "radial displacement w [mm]",
            Quantity::V => "tangential displacement v [mm]",
            Quantity::Strain => "strain [µm/m]",
        }
    }

    fn values(self, c: &Curves) -> Vec<f64> {
        match self {
            Quantity::W => c.w.iter().map(|x| x * 1e3).collect(),
            Quantity::V => c.v.iter().map(|x| x * 1e3).collect(),
            Quantity::Strain => c.strain.iter().map(|x| x * 1e6).collect(),
        }
    }
}

/// w, v and strain against φ, stacked.
pub fn response_figure(title: &str, curves: &[Curve]) -> Figure {
    Figure::new(
        title,
        vec![
            quantity_panel(curves, Quantity::W),
            quantity_panel(curves, Quantity::V),
            quantity_panel(curves, Quantity::Strain),
        ],
    )
}

/// The deformed ring (displacements scaled by `scale`) over the undeformed circle and the road
/// line `z = −(R − scale·δ)`, in wheel-fixed x/z at true aspect ratio, in mm.
pub fn shape_figure(
    title: &str,
    params: &Params,
    curves: &[Curve],
    rim_lowering_m: f64,
    scale: f64,
) -> Figure {
    let r = params.radius;
    let mm = |v: f64| v * 1e3;
    let n = 721;
    let circle = |f: fn(f64) -> f64| -> Vec<f64> {
        (0..n)
            .map(|j| mm(-r * f(2.0 * std::f64::consts::PI * j as f64 / (n - 1) as f64)))
            .collect()
    };
    let mut series = vec![Series {
        label: "undeformed".into(),
        x: circle(f64::sin),
        y: circle(f64::cos),
        color: 2,
        style: LineStyle::Dashed,
    }];
    for c in curves {
        let k = &c.curves;
        // Close the ring by repeating the first point.
        let mut x: Vec<f64> = Vec::with_capacity(k.phi.len() + 1);
        let mut z: Vec<f64> = Vec::with_capacity(k.phi.len() + 1);
        for j in (0..k.phi.len()).chain(std::iter::once(0)) {
            let (s, co) = k.phi[j].sin_cos();
            let rr = r + scale * k.w[j];
            x.push(mm(-rr * s - scale * k.v[j] * co));
            z.push(mm(-rr * co + scale * k.v[j] * s));
        }
        series.push(Series {
            label: c.label.clone(),
            x,
            y: z,
            color: c.color,
            style: c.style,
        });
    }
    let road = mm(-(r - scale * rim_lowering_m));
    series.push(Series {
        label: "road".into(),
        x: vec![mm(-1.1 * r), mm(1.1 * r)],
        y: vec![road, road],
        color: 3,
        style: LineStyle::Solid,
    });
    let mut fig = Figure::new(
        format!("{title} (displacements x{scale})"),
        vec![Panel {
            x_label: "x (forward) [mm]".into(),
            y_label: "z (up) [mm]".into(),
            series,
            equal_aspect: true,
        }],
    );
    fig.width = 820;
    fig.panel_height = 800;
    fig
}

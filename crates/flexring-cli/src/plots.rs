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

/// The road `z = −(R − δ)` under the same map as the ring: each point at angle φ moved from
/// the undeformed circle by `scale` times its distance from it, radially. At `scale` 1 the
/// line itself; at any scale the scaled belt lies on it where the belt lies on the road
/// (a straight line at `z = −(R − scale·δ)` would cut the scaled belt: its patch edges,
/// which do not move, hang below it). Drawn out to 10 % of R (at scale 1) off the circle.
pub fn road_series(r: f64, rim_lowering_m: f64, scale: f64) -> Series {
    let mm = |v: f64| v * 1e3;
    let h = r - rim_lowering_m;
    let phi_max = (h / (r * (1.0 + 0.1 / scale.max(1.0))))
        .clamp(-1.0, 1.0)
        .acos();
    let n = 201;
    let (mut x, mut y) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for j in 0..n {
        let phi = -phi_max + 2.0 * phi_max * j as f64 / (n - 1) as f64;
        let rr = r + scale * (h / phi.cos() - r);
        x.push(mm(-rr * phi.sin()));
        y.push(mm(-rr * phi.cos()));
    }
    Series {
        label: if scale == 1.0 {
            "road".into()
        } else {
            format!("road (mapped x{scale} as the ring)")
        },
        x,
        y,
        color: 3,
        style: LineStyle::Solid,
    }
}

/// The deformed ring (displacements scaled by `scale`) over the undeformed circle and the road
/// ([`road_series`], mapped as the ring is), in wheel-fixed x/z at true aspect ratio, in mm.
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
    series.push(road_series(r, rim_lowering_m, scale));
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

#[cfg(test)]
mod tests {
    use super::*;

    /// #25, item 8: at any scale the drawn belt stays on or above the drawn road (it went
    /// through a straight road line at scale 3, with no penetration in the solution).
    #[test]
    fn the_scaled_belt_does_not_cross_the_scaled_road() {
        let p = flexring::Preset::Int1.params();
        let mut model =
            flexring::Model::new(&p, flexring::ModelConfig::converged(&p, 0.0)).unwrap();
        let case = flexring::LoadCase {
            fz_n: 1500.0,
            ..Default::default()
        };
        let (s, c) = model.simulate(&case, 3600, p.inner_liner_offset()).unwrap();
        let h = p.radius - s.rim_lowering_m;
        // The belt's reach beyond the road along each ray, at a scale (the road's radius on
        // the ray is larger where they do not touch), the most of it.
        let beyond = |scale: f64| {
            let road = road_series(p.radius, s.rim_lowering_m, scale);
            let x_max = road.x.iter().fold(0.0f64, |m, x| m.max(x.abs())) * 1e-3;
            let mut most = f64::NEG_INFINITY;
            for (j, phi) in c.phi.iter().enumerate() {
                let belt = p.radius + scale * c.w[j];
                if (belt * phi.sin()).abs() < 0.9 * x_max && phi.cos() > 0.0 {
                    let ground = p.radius + scale * (h / phi.cos() - p.radius);
                    most = most.max(belt - ground);
                }
            }
            most
        };
        // At scale 1 the mid-surface reaches past the road by the tread's compression
        // (a fraction of a millimetre), no more.
        let at_one = beyond(1.0);
        assert!(at_one < 5e-4, "{at_one}");
        // Mapped as the ring, what the belt reaches beyond the road grows with the scale and
        // no more (a straight road at the scaled lowering was crossed by millimetres).
        for scale in [3.0, 10.0] {
            let b = beyond(scale);
            assert!(
                b <= scale * at_one.max(0.0) + 1e-12,
                "scale {scale}: {b}, {at_one}"
            );
        }
    }
}

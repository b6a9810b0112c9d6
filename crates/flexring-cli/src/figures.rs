//! `flexring figures`: the figures of the paper's section 3, one file per panel, each with the
//! CSV of its data, an `index.md` and a machine-readable `figures.json`.
//!
//! Every curve is a `flexring simulate` case, run through the same code as that command, so
//! its CSV rows are the numbers `flexring simulate ARGS` prints.

use crate::plots::{self, Curve, Quantity};
use crate::{Run, parse_simulate, run_case};
use anyhow::{Context, Result};
use flexring_plot::{Figure, LineStyle, Panel, Series};
use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

/// Grid of every response figure.
const POINTS: &str = "720";

/// What a figure shows.
enum Kind {
    /// One response quantity against φ.
    Response(Quantity),
    /// The deformed shape, displacements scaled by the factor.
    Shape(f64),
    /// The brush stress with its friction parabolas.
    Traction,
    /// Fx against slip.
    FxSlip,
    /// The road's pressure and the belt's gap to the road near the patch, at true scale.
    Contact,
    /// Fy and Mz against the slip angle, with the friction limit.
    FyMzAlpha,
}

struct CurveDef {
    label: String,
    args: Vec<String>,
    color: usize,
    style: LineStyle,
}

fn curve(label: &str, args: &[&str], color: usize, style: LineStyle) -> CurveDef {
    debug_assert!(!label.contains(','), "labels go into a CSV column");
    // The paper's section 3 settings: 30 modes and its parabolic pressure (the commands say
    // so: flexring's default load model is the unilateral contact).
    let mut args: Vec<String> = args.iter().map(|s| s.to_string()).collect();
    if !args.iter().any(|a| a == "--modes") {
        args.extend(["--modes".to_string(), "30".to_string()]);
    }
    if !args.iter().any(|a| a == "--load") {
        args.extend(["--load".to_string(), "distributed".to_string()]);
    }
    CurveDef {
        label: label.to_string(),
        args,
        color,
        style,
    }
}

struct FigureDef {
    id: &'static str,
    title: String,
    caption: String,
    kind: Kind,
    curves: Vec<CurveDef>,
}

#[derive(Serialize)]
struct CurveEntry {
    label: String,
    args: Vec<String>,
    command: String,
}

#[derive(Serialize)]
struct Entry {
    id: &'static str,
    caption: String,
    kind: &'static str,
    svg: String,
    png: String,
    csv: String,
    width: u32,
    height: u32,
    curves: Vec<CurveEntry>,
    /// Slip values of an Fx-slip figure, slip angles [rad] of the Fy-Mz one (each curve is
    /// run at each).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    slips: Vec<f64>,
}

/// A figure's caption, saying which load model its curves use when they are all the paper's
/// parabola (flexring's default is the unilateral contact).
fn caption_of(def: &FigureDef) -> String {
    let paper = def.curves.iter().all(|c| {
        c.args
            .windows(2)
            .any(|w| w[0] == "--load" && w[1] != "unilateral")
    });
    let distributed = def.curves.iter().any(|c| {
        c.args
            .windows(2)
            .any(|w| w[0] == "--load" && w[1] == "distributed")
    });
    if paper && distributed {
        format!(
            "{} On the paper's model: its parabolic pressure (--load distributed), not \
             flexring's default unilateral contact.",
            def.caption
        )
    } else {
        def.caption.clone()
    }
}

fn slips() -> Vec<f64> {
    (-30..=30).map(|i| i as f64 / 100.0).collect()
}

/// The slip angles of the Fy-Mz figure \[rad\]: 0 to 0.3 (17°).
fn slip_angles() -> Vec<f64> {
    (0..=30).map(|i| i as f64 / 100.0).collect()
}

fn definitions() -> Vec<FigureDef> {
    use LineStyle::{Dashed, Dotted, Solid};
    let mut defs = vec![];
    // Fig. 2: pressure (stroke) and load (colour).
    for (id, q, name) in [
        ("fig02a", Quantity::V, "Tangential"),
        ("fig02b", Quantity::W, "Radial"),
    ] {
        let mut curves = vec![];
        for (p0, bar, style) in [
            ("p0=120000", "1.2", Solid),
            ("p0=200000", "2.0", Dashed),
            ("p0=260000", "2.6", Dotted),
        ] {
            for (fz, color) in [("1000", 0), ("3000", 1), ("5000", 2)] {
                curves.push(curve(
                    &format!("{bar} bar {fz} N"),
                    &["--set", p0, "--fz-n", fz, "--points", POINTS],
                    color,
                    style,
                ));
            }
        }
        defs.push(FigureDef {
            id,
            title: format!(
                "Fig. 2{}: {name} displacement, table2, distributed load, free rolling, 0 km/h",
                &id[5..]
            ),
            caption: format!(
                "{name} displacement with the distributed load for inflation pressures of 1.2 \
                 (solid), 2.0 (dashed) and 2.6 bar (dotted) and loads of 1000, 3000 and 5000 N \
                 (Table 2, geometric patch)."
            ),
            kind: Kind::Response(q),
            curves,
        });
    }
    // Figs. 3-5: concentrated (red) against distributed (black) at 500 and 5000 N.
    for (num, q, name) in [
        (3, Quantity::W, "Radial displacement"),
        (4, Quantity::V, "Tangential displacement"),
        (5, Quantity::Strain, "Circumferential strain (inner liner)"),
    ] {
        for (sub, fz) in [("a", "500"), ("b", "5000")] {
            defs.push(FigureDef {
                id: leak(format!("fig{num:02}{sub}")),
                title: format!(
                    "Fig. {num}{sub}: {name}, table2, p0 1.20 bar, Fz {fz} N, slip 0, 0 km/h"
                ),
                caption: format!(
                    "{name}: concentrated force model (red) against distributed load (black), \
                     Fz = {fz} N, Table 2."
                ),
                kind: Kind::Response(q),
                curves: vec![
                    curve(
                        "concentrated",
                        &["--fz-n", fz, "--load", "concentrated", "--points", POINTS],
                        1,
                        Solid,
                    ),
                    curve("distributed", &["--fz-n", fz, "--points", POINTS], 0, Solid),
                ],
            });
        }
    }
    // Fig. 6: deformed shapes at 5000 N.
    for (sub, load, color) in [("a", "concentrated", 1), ("b", "distributed", 0)] {
        defs.push(FigureDef {
            id: leak(format!("fig06{sub}")),
            title: format!(
                "Fig. 6{sub}: table2, p0 1.20 bar, {load} load, Fz 5000 N, slip 0, 0 km/h"
            ),
            caption: format!(
                "Deformed shape at 5000 N, {load} load model, at true aspect ratio with the \
                 displacements scaled by 3 (Table 2). The concentrated force gives a cusp. The \
                 paper's models prescribe the contact pressure, not the contact: the ring \
                 touches the road at the patch centre only and lifts off towards the patch \
                 edges (up to half the rim lowering inside the patch), and may dip below the \
                 road line beside them; the scaling magnifies both. Fig. 'contact' shows the \
                 unilateral contact, which sits on the road."
            ),
            kind: Kind::Shape(3.0),
            curves: vec![curve(
                load,
                &["--fz-n", "5000", "--load", load, "--points", POINTS],
                color,
                Solid,
            )],
        });
    }
    // Fig. 7: tangential stress.
    defs.push(FigureDef {
        id: "fig07",
        title: "Fig. 7: brush stress, table2, p0 1.20 bar, Fz 3000 N, slip -0.15 (braking), 0 km/h"
            .into(),
        caption: "Longitudinal stress tau_x along the patch (black) under braking at slip -0.15 \
                  and 3000 N: it grows linearly from the leading edge until it meets the static \
                  friction parabola mu_s q_z (red, dashed), then follows the dynamic one \
                  mu_d q_z (blue, dotted). Stresses are positive forward; braking makes them \
                  negative. mu_s = 1.0, mu_d = 0.8."
            .into(),
        kind: Kind::Traction,
        curves: vec![curve(
            "tau_x",
            &["--fz-n", "3000", "--slip", "-0.15", "--points", POINTS],
            0,
            Solid,
        )],
    });
    // Figs. 8-9: braking against free rolling.
    for (id, q, name) in [
        ("fig08a", Quantity::W, "Fig. 8a: Radial displacement"),
        ("fig08b", Quantity::V, "Fig. 8b: Tangential displacement"),
        ("fig09", Quantity::Strain, "Fig. 9: Circumferential strain"),
    ] {
        defs.push(FigureDef {
            id,
            title: format!("{name}, table2, p0 1.20 bar, Fz 3000 N, slip -0.15, 0 km/h"),
            caption: format!(
                "{}: braking at slip -0.15 (black) against free rolling (blue, dashed), \
                 Fz = 3000 N, Table 2. The tangential load makes the response asymmetric.",
                &name[name.find(':').unwrap() + 2..]
            ),
            kind: Kind::Response(q),
            curves: vec![
                curve(
                    "slip -0.15",
                    &["--fz-n", "3000", "--slip", "-0.15", "--points", POINTS],
                    0,
                    Solid,
                ),
                curve("slip 0", &["--fz-n", "3000", "--points", POINTS], 2, Dashed),
            ],
        });
    }
    // Fig. 13: INT1 contour.
    defs.push(FigureDef {
        id: "fig13",
        title: "Fig. 13: int1, p0 1.00 bar, distributed load, Fz 1000 N, slip 0, 30 km/h".into(),
        caption: "Carcass contour of the INT1 strain-gauge tire (Table 3, 1 bar) at 30 km/h and \
                  1000 N, displacements scaled by 5. The paper's parabolic pressure does not \
                  flatten the belt on the road: it touches it at the patch centre and lifts \
                  off towards the edges (a gap of two thirds of the rim lowering inside the \
                  patch); see fig. 'contact' for the unilateral contact."
            .into(),
        kind: Kind::Shape(5.0),
        curves: vec![curve(
            "int1",
            &[
                "--preset",
                "int1",
                "--fz-n",
                "1000",
                "--speed-kmh",
                "30",
                "--points",
                POINTS,
            ],
            0,
            Solid,
        )],
    });
    // Beyond the paper: the contact that sits on the road.
    let winkler = format!(
        "k_t={}",
        flexring::Preset::Table2.params().layer_winkler_equivalent()
    );
    defs.push(FigureDef {
        id: "contact",
        title: "Not in the paper: contact pressure and gap, table2, p0 1.20 bar, Fz 3000 N, slip 0, 0 km/h".into(),
        caption: "Not in the paper: the road's vertical pressure (top) and the gap between the \
                  belt and the road (bottom, true scale) near the patch, Table 2 at 3000 N: the \
                  paper's parabola (black), under which the belt touches the road at the \
                  centre only and lifts off by up to 8 mm inside the patch, against the \
                  unilateral contact on the preset tread, an elastic layer of 4 MPa, Poisson's \
                  ratio 0.45 and 8 mm (red), and on that tread taken as a Winkler bed of \
                  independent springs k_t = E b/t = 7e7 N/m^2 (blue, dashed). Both sit on the \
                  road (gap 0 where there is pressure, beyond the tread's compression under \
                  it). The nearly incompressible layer is stiffer and spreads the load: its \
                  patch is shorter."
            .into(),
        kind: Kind::Contact,
        curves: vec![
            curve("parabola", &["--fz-n", "3000", "--points", POINTS, "--modes", "121"], 0, Solid),
            curve(
                "unilateral",
                &["--fz-n", "3000", "--load", "unilateral", "--points", POINTS, "--modes", "121"],
                1,
                Solid,
            ),
            curve(
                "unilateral Winkler",
                &[
                    "--fz-n", "3000", "--load", "unilateral", "--set", leak(winkler), "--points",
                    POINTS, "--modes", "121",
                ],
                2,
                Dashed,
            ),
        ],
    });
    // Beyond the paper: the longitudinal force curve.
    defs.push(FigureDef {
        id: "fx_slip",
        title: "Fx against slip, table2, p0 1.20 bar, 0 km/h, mu_s 1.0, mu_d 0.8".into(),
        caption: "Not in the paper: the brush model's longitudinal force against slip ratio \
                  (SAE sign, traction positive) for 1000, 3000 and 5000 N on Table 2. The peak \
                  is where the adhesion zone vanishes; beyond it the whole patch slides at mu_d."
            .into(),
        kind: Kind::FxSlip,
        curves: vec![
            curve(
                "1000 N",
                &["--fz-n", "1000", "--load-steps", "1000", "--points", "8"],
                0,
                Solid,
            ),
            curve(
                "3000 N",
                &["--fz-n", "3000", "--load-steps", "1000", "--points", "8"],
                1,
                Solid,
            ),
            curve(
                "5000 N",
                &["--fz-n", "5000", "--load-steps", "1000", "--points", "8"],
                2,
                Solid,
            ),
        ],
    });
    // Beyond the paper: out of the plane (issue #27).
    defs.push(FigureDef {
        id: "fy_mz_slip_angle",
        title: "Fy and Mz against slip angle, table2, unilateral contact, mu_s 1.0, mu_d 0.8"
            .into(),
        caption: "Not in the paper: the lateral brush on the flexible out-of-plane ring \
                  (docs/model.md, \"Out of the plane\"), on flexring's default unilateral \
                  contact, for 1000, 3000 and 5000 N on Table 2 with its derived out-of-plane \
                  keys. ISO 8855 signs: a positive slip angle gives Fy < 0 and a self-aligning \
                  Mz > 0. Dotted: the friction limit -mu_d Fz, reached when the whole patch \
                  slides; Mz falls to zero there."
            .into(),
        kind: Kind::FyMzAlpha,
        curves: [1000, 3000, 5000]
            .iter()
            .enumerate()
            .map(|(i, fz)| {
                curve(
                    &format!("{fz} N"),
                    &[
                        "--fz-n",
                        leak(fz.to_string()),
                        "--load",
                        "unilateral",
                        "--points",
                        "8",
                    ],
                    i,
                    LineStyle::Solid,
                )
            })
            .collect(),
    });
    defs
}

/// Figure ids are made once per run; leaking a few short strings keeps the table simple.
fn leak(s: String) -> &'static str {
    Box::leak(s.into_boxed_str())
}

fn solve(c: &CurveDef) -> Result<Run> {
    let args = parse_simulate(&c.args)?;
    run_case(&args).with_context(|| format!("case `flexring simulate {}`", c.args.join(" ")))
}

/// The curve's case with one more flag and value (a point of an Fx-slip or Fy-α curve).
fn solve_at(c: &CurveDef, flag: &str, value: f64) -> Result<Run> {
    let mut args = c.args.clone();
    args.extend([flag.to_string(), value.to_string()]);
    solve(&CurveDef {
        args,
        label: c.label.clone(),
        color: c.color,
        style: c.style,
    })
}

/// Makes one figure: its data (CSV text) and plot.
fn build(def: &FigureDef) -> Result<(Figure, String)> {
    let mut csv = String::new();
    let figure = match def.kind {
        Kind::Response(_) | Kind::Shape(_) => {
            let runs: Vec<Run> = def.curves.iter().map(solve).collect::<Result<_>>()?;
            csv.push_str("curve,");
            csv.push_str(flexring_io::CURVES_HEADER);
            csv.push('\n');
            for (c, r) in def.curves.iter().zip(&runs) {
                flexring_io::push_curve_rows(&mut csv, Some(&c.label), &r.curves);
            }
            let curves: Vec<Curve> = def
                .curves
                .iter()
                .zip(&runs)
                .map(|(c, r)| Curve::new(&c.label, &r.curves, c.color).styled(c.style))
                .collect();
            match def.kind {
                Kind::Response(q) => {
                    Figure::new(&def.title, vec![plots::quantity_panel(&curves, q)])
                }
                Kind::Shape(scale) => {
                    let r = &runs[0];
                    let mut f = plots::shape_figure(
                        "",
                        &r.params,
                        &curves,
                        r.record.summary.rim_lowering_m,
                        scale,
                    );
                    f.title = format!("{} (displacements x{scale})", def.title);
                    f
                }
                _ => unreachable!(),
            }
        }
        Kind::Contact => {
            let runs: Vec<Run> = def.curves.iter().map(solve).collect::<Result<_>>()?;
            csv.push_str("curve,phi_rad,pressure_n_per_m,gap_m\n");
            let window = 0.45;
            let mut pressure = vec![];
            let mut gap = vec![];
            for (c, r) in def.curves.iter().zip(&runs) {
                let (mut px, mut py, mut gy) = (vec![], vec![], vec![]);
                for j in 0..r.curves.phi.len() {
                    let phi = r.curves.phi[j];
                    if phi.abs() > window {
                        continue;
                    }
                    let q = r.model.pressure_at(phi);
                    let pen = r.model.penetration_at(phi);
                    // The gap between belt and road beyond the tread's compression (the
                    // unilateral model has a tread; the paper's models do not).
                    let unilateral = r.record.summary.load == flexring::LoadModel::Unilateral;
                    let compression = match r.model.unilateral() {
                        Some(u) if unilateral => u.compression_at(phi),
                        _ => 0.0,
                    };
                    let g = compression - pen;
                    let _ = writeln!(csv, "{},{phi:?},{q:?},{g:?}", c.label);
                    px.push(phi.to_degrees());
                    py.push(q * 1e-3);
                    gy.push(g * 1e3);
                }
                let series = |y: Vec<f64>| Series {
                    label: c.label.clone(),
                    x: px.clone(),
                    y,
                    color: c.color,
                    style: c.style,
                };
                pressure.push(series(py));
                gap.push(series(gy));
            }
            let panel = |y_label: &str, series| Panel {
                x_label: "phi [deg]".into(),
                y_label: y_label.into(),
                series,
                equal_aspect: false,
            };
            Figure::new(
                &def.title,
                vec![
                    panel("pressure q [kN/m]", pressure),
                    panel("gap to the road [mm]", gap),
                ],
            )
        }
        Kind::Traction => {
            let r = solve(&def.curves[0])?;
            let loads = r.model.loads();
            let sign = r.record.summary.slip.signum();
            csv.push_str("phi_rad,tau_x_n_per_m,mu_s_q_z_n_per_m,mu_d_q_z_n_per_m\n");
            let (mut deg, mut tau, mut st, mut dy) = (vec![], vec![], vec![], vec![]);
            for ((phi, t), q) in loads.phi().iter().zip(loads.tau_x()).zip(loads.pressure()) {
                let (s, d) = (sign * r.params.mu_s * q, sign * r.params.mu_d * q);
                let _ = writeln!(csv, "{phi:?},{t:?},{s:?},{d:?}");
                deg.push(phi.to_degrees());
                tau.push(*t);
                st.push(s);
                dy.push(d);
            }
            let s = |label: &str, y: Vec<f64>, color, style| Series {
                label: label.into(),
                x: deg.clone(),
                y,
                color,
                style,
            };
            Figure::new(
                &def.title,
                vec![Panel {
                    x_label: "phi [deg]".into(),
                    y_label: "longitudinal stress [N/m]".into(),
                    series: vec![
                        s("tau_x", tau, 0, LineStyle::Solid),
                        s("mu_s q_z sgn(slip)", st, 1, LineStyle::Dashed),
                        s("mu_d q_z sgn(slip)", dy, 2, LineStyle::Dotted),
                    ],
                    equal_aspect: false,
                }],
            )
        }
        Kind::FyMzAlpha => {
            csv.push_str("curve,slip_angle_rad,fy_n,mz_nm\n");
            let (mut fy_series, mut mz_series) = (vec![], vec![]);
            let deg: Vec<f64> = slip_angles().iter().map(|a| a.to_degrees()).collect();
            for c in &def.curves {
                let (mut fy, mut mz, mut limit) = (vec![], vec![], vec![]);
                for alpha in slip_angles() {
                    let r = solve_at(c, "--slip-angle-rad", alpha)?;
                    let l = r.record.lateral.context("a lateral run")?;
                    let _ = writeln!(csv, "{},{alpha:?},{:?},{:?}", c.label, l.fy_n, l.mz_nm);
                    fy.push(l.fy_n);
                    mz.push(l.mz_nm);
                    limit.push(-r.params.mu_d * r.record.summary.fz_n);
                }
                let series = |label: String, y: Vec<f64>, style| Series {
                    label,
                    x: deg.clone(),
                    y,
                    color: c.color,
                    style,
                };
                fy_series.push(series(c.label.clone(), fy, c.style));
                fy_series.push(series(
                    format!("{} limit", c.label),
                    limit,
                    LineStyle::Dotted,
                ));
                mz_series.push(series(c.label.clone(), mz, c.style));
            }
            let panel = |y_label: &str, series| Panel {
                x_label: "slip angle [deg]".into(),
                y_label: y_label.into(),
                series,
                equal_aspect: false,
            };
            Figure::new(
                &def.title,
                vec![panel("Fy [N]", fy_series), panel("Mz [N m]", mz_series)],
            )
        }
        Kind::FxSlip => {
            csv.push_str("curve,slip,fx_n\n");
            let mut series = vec![];
            for c in &def.curves {
                let mut fx = vec![];
                for slip in slips() {
                    let r = solve_at(c, "--slip", slip)?;
                    let _ = writeln!(csv, "{},{slip:?},{:?}", c.label, r.record.summary.fx_n);
                    fx.push(r.record.summary.fx_n);
                }
                series.push(Series {
                    label: c.label.clone(),
                    x: slips(),
                    y: fx,
                    color: c.color,
                    style: c.style,
                });
            }
            Figure::new(
                &def.title,
                vec![Panel {
                    x_label: "slip ratio [-]".into(),
                    y_label: "Fx [N]".into(),
                    series,
                    equal_aspect: false,
                }],
            )
        }
    };
    Ok((figure, csv))
}

/// Writes every figure into the folder `out`, made if missing. Only the files this command
/// writes are replaced (each atomically, by `flexring_io::files`); whatever else the folder
/// holds is left as it is, and a file at `out` is refused rather than turned into a folder.
pub fn run(out: &Path, json_stdout: bool) -> Result<()> {
    flexring_io::files::create_folder(out)?;
    let n = write_all(out, json_stdout)?;
    eprintln!(
        "wrote {n} figures (SVG, PNG, CSV), index.md and figures.json to {}",
        out.display()
    );
    Ok(())
}

/// Writes every figure into `out`; returns how many.
fn write_all(out: &Path, json_stdout: bool) -> Result<usize> {
    let defs = definitions();
    let bar = ProgressBar::new(defs.len() as u64);
    bar.set_style(
        ProgressStyle::with_template("{msg:>10} [{bar:40}] {pos}/{len} figures")
            .expect("static template")
            .progress_chars("=> "),
    );
    let mut entries = vec![];
    let mut index = String::from(
        "# flexring figures\n\nThe figures of the paper's section 3, regenerated by \
         `flexring figures --out DIR` (`cargo run --release -- figures --out DIR`). Each panel \
         is an SVG and a PNG, with the plotted data in a CSV beside it (SI units). Each \
         curve is the `flexring simulate` case listed under it; its CSV rows are exactly what \
         that command prints. The paper's figures are made on the paper's model, its \
         parabolic pressure (`--load distributed`, as each caption says); flexring's default \
         load model is the unilateral contact, as in the last figure.\n\n",
    );
    for def in &defs {
        bar.set_message(def.id);
        let (figure, csv) = build(def)?;
        let (svg, png, csv_name) = (
            format!("{}.svg", def.id),
            format!("{}.png", def.id),
            format!("{}.csv", def.id),
        );
        flexring_plot::render(&figure, &out.join(&svg))?;
        flexring_plot::render(&figure, &out.join(&png))?;
        flexring_io::write_output(Some(&out.join(&csv_name)), &csv)?;
        let curves: Vec<CurveEntry> = def
            .curves
            .iter()
            .map(|c| CurveEntry {
                label: c.label.clone(),
                args: c.args.clone(),
                command: format!("flexring simulate {}", c.args.join(" ")),
            })
            .collect();
        let _ = writeln!(
            index,
            "## {}\n\n![{}]({png})\n\n{}\n",
            figure.title,
            def.id,
            caption_of(def)
        );
        let _ = writeln!(
            index,
            "Data: [{csv_name}]({csv_name}) · vector: [{svg}]({svg})\n"
        );
        for c in &curves {
            match def.kind {
                Kind::FxSlip => {
                    let _ = writeln!(
                        index,
                        "- {}: `{} --slip S` for S = -0.30, -0.29, …, 0.30",
                        c.label, c.command
                    );
                }
                Kind::FyMzAlpha => {
                    let _ = writeln!(
                        index,
                        "- {}: `{} --slip-angle-rad A` for A = 0, 0.01, …, 0.30",
                        c.label, c.command
                    );
                }
                _ => {
                    let _ = writeln!(index, "- {}: `{}`", c.label, c.command);
                }
            }
        }
        index.push('\n');
        entries.push(Entry {
            id: def.id,
            caption: caption_of(def),
            kind: match def.kind {
                Kind::Response(_) => "response",
                Kind::Shape(_) => "shape",
                Kind::Traction => "traction",
                Kind::FxSlip => "fx_slip",
                Kind::Contact => "contact",
                Kind::FyMzAlpha => "fy_mz_slip_angle",
            },
            svg,
            png,
            csv: csv_name,
            width: figure.width,
            height: 50 + figure.panel_height * figure.panels.len() as u32,
            curves,
            slips: match def.kind {
                Kind::FxSlip => slips(),
                Kind::FyMzAlpha => slip_angles(),
                _ => vec![],
            },
        });
        bar.inc(1);
    }
    bar.finish_and_clear();
    flexring_io::write_output(Some(&out.join("index.md")), &index)?;
    let json = serde_json::to_string_pretty(&entries)?;
    flexring_io::write_output(Some(&out.join("figures.json")), &json)?;
    if json_stdout {
        // The index of what was written, as in figures.json.
        flexring_io::write_output(None, &format!("{json}\n"))?;
    }
    Ok(entries.len())
}

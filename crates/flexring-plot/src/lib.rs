//! Plots for flexring: line charts in stacked panels, written as SVG or PNG.
//!
//! This crate knows nothing of tires; it draws [`Figure`]s of [`Series`]. Text uses the
//! bundled DejaVu Sans font (registered once, on first use), so PNG output works on a machine
//! without system fonts. Every panel has axis labels (with units, which the caller writes into
//! the label), a legend when it holds more than one curve, and the figure a title.

use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

/// DejaVu Sans (Bitstream Vera licence, see `fonts/LICENSE-DejaVu.txt`).
static FONT: &[u8] = include_bytes!("../fonts/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";

/// Errors of the plotting layer.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum PlotError {
    /// The output file's extension is neither `.svg` nor `.png`.
    #[error("{path}: unknown plot format (use a .svg or .png file name)")]
    Format {
        /// The path.
        path: String,
    },
    /// A series has no points, mismatched x/y lengths or non-finite values.
    #[error("{path}: series `{label}`: {reason}")]
    BadSeries {
        /// The path.
        path: String,
        /// The series label.
        label: String,
        /// What is wrong.
        reason: &'static str,
    },
    /// The figure has no panel.
    #[error("{path}: the figure has no panel")]
    Empty {
        /// The path.
        path: String,
    },
    /// The drawing backend failed (typically the file cannot be written).
    #[error("{path}: cannot draw the plot: {message}")]
    Draw {
        /// The path.
        path: String,
        /// The backend's message.
        message: String,
    },
}

/// Result type of this crate.
pub type Result<T> = std::result::Result<T, PlotError>;

/// How a curve is stroked.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LineStyle {
    /// Continuous line.
    #[default]
    Solid,
    /// Long dashes.
    Dashed,
    /// Short dashes (the paper's dash-dotted curves).
    Dotted,
}

/// The palette, by index: black, red, blue, green, orange, purple.
pub const PALETTE: [RGBColor; 6] = [
    RGBColor(0, 0, 0),
    RGBColor(200, 30, 30),
    RGBColor(30, 80, 200),
    RGBColor(20, 140, 60),
    RGBColor(230, 130, 0),
    RGBColor(130, 50, 160),
];

/// One curve.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Series {
    /// Legend text.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// Index into [`PALETTE`] (wraps around).
    pub color: usize,
    /// Stroke.
    pub style: LineStyle,
}

/// One panel: axes with labels and its curves.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Panel {
    /// x-axis label, with unit, e.g. `phi [deg]`.
    pub x_label: String,
    /// y-axis label, with unit.
    pub y_label: String,
    /// The curves.
    pub series: Vec<Series>,
    /// Equal scales on both axes (true aspect ratio), for shapes.
    pub equal_aspect: bool,
}

/// A figure: a title and panels stacked top to bottom.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Title: says the case (preset, Fz, slip, speed, pressure).
    pub title: String,
    /// Panels, top to bottom.
    pub panels: Vec<Panel>,
    /// Width \[px\].
    pub width: u32,
    /// Height of each panel \[px\].
    pub panel_height: u32,
}

impl Figure {
    /// A figure of the given panels, 900 px wide and 420 px per panel.
    pub fn new(title: impl Into<String>, panels: Vec<Panel>) -> Figure {
        Figure {
            title: title.into(),
            panels,
            width: 900,
            panel_height: 420,
        }
    }
}

fn register_font() {
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        // The bytes are a valid TrueType font shipped with the crate: failure is impossible
        // short of a corrupted build, and the plot would then show no text.
        let _ = plotters::style::register_font(FAMILY, FontStyle::Normal, FONT);
    });
}

/// Checks that `path` names a format [`render`] can write (`.svg` or `.png`) in a folder that
/// exists, so that callers can refuse a bad name before doing any work.
pub fn check_path(path: &Path) -> Result<()> {
    if format_of(path).is_none() {
        return Err(PlotError::Format {
            path: path.display().to_string(),
        });
    }
    // The folder must exist: found now, before a command writes its other outputs.
    match path.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(dir) if !dir.is_dir() => Err(PlotError::Draw {
            path: path.display().to_string(),
            message: format!("the folder {} does not exist", dir.display()),
        }),
        _ => Ok(()),
    }
}

/// Whether `figure` can be drawn to `path` ([`render`]'s checks of the data, without
/// drawing), so that a command checks its plot before it writes its other outputs.
pub fn validate(figure: &Figure, path: &Path) -> Result<()> {
    check_path(path)?;
    check(figure, &path.display().to_string())
}

#[derive(Clone, Copy)]
enum Format {
    Svg,
    Png,
}

fn format_of(path: &Path) -> Option<Format> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("svg") => Some(Format::Svg),
        Some("png") => Some(Format::Png),
        _ => None,
    }
}

/// Draws `figure` to `path`: SVG for `.svg`, PNG for `.png` (case-insensitive).
pub fn render(figure: &Figure, path: &Path) -> Result<()> {
    let p = path.display().to_string();
    check(figure, &p)?;
    register_font();
    let title_h = 50;
    let size = (
        figure.width,
        title_h + figure.panel_height * figure.panels.len() as u32,
    );
    let draw_err = |e: String| PlotError::Draw {
        path: p.clone(),
        message: e,
    };
    let format = format_of(path).ok_or_else(|| PlotError::Format { path: p.clone() })?;
    // Drawn into a temporary file (with the target's extension, which the PNG encoder
    // reads), then put in place by the one file writer of flexring (`flexring_io::files`):
    // atomically over a regular file, in place into a FIFO or device, never over a folder.
    let written = flexring_io::files::replace_file(path, |tmp| {
        let drawn = match format {
            Format::Svg => {
                let root = SVGBackend::new(tmp, size).into_drawing_area();
                draw(figure, &root, title_h)
                    .and_then(|()| root.present().map_err(|e| e.to_string()))
            }
            Format::Png => {
                let root = BitMapBackend::new(tmp, size).into_drawing_area();
                draw(figure, &root, title_h)
                    .and_then(|()| root.present().map_err(|e| e.to_string()))
            }
        };
        drawn.map_err(std::io::Error::other)
    });
    written.map_err(|e| {
        draw_err(match std::error::Error::source(&e) {
            Some(cause) => format!("{cause}"),
            None => e.to_string(),
        })
    })
}

fn check(figure: &Figure, path: &str) -> Result<()> {
    if figure.panels.is_empty() {
        return Err(PlotError::Empty { path: path.into() });
    }
    for s in figure.panels.iter().flat_map(|p| &p.series) {
        let bad = |reason| PlotError::BadSeries {
            path: path.into(),
            label: s.label.clone(),
            reason,
        };
        if s.x.is_empty() {
            return Err(bad("no points"));
        }
        if s.x.len() != s.y.len() {
            return Err(bad("x and y have different lengths"));
        }
        if s.x.iter().chain(&s.y).any(|v| !v.is_finite()) {
            return Err(bad("non-finite value"));
        }
    }
    Ok(())
}

/// Data range of a panel with 5 % margins (a flat curve gets a unit-relative margin).
fn ranges(panel: &Panel) -> ((f64, f64), (f64, f64)) {
    let fold = |f: fn(&Series) -> &Vec<f64>| {
        panel
            .series
            .iter()
            .flat_map(|s| f(s).iter().copied())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            })
    };
    let pad = |(lo, hi): (f64, f64)| {
        let span = hi - lo;
        let m = if span > 0.0 {
            0.05 * span
        } else {
            0.05 * lo.abs().max(1e-12)
        };
        (lo - m, hi + m)
    };
    (pad(fold(|s| &s.x)), pad(fold(|s| &s.y)))
}

const X_LABEL_AREA: u32 = 55;
const Y_LABEL_AREA: u32 = 95;
const MARGIN: u32 = 18;

fn draw<DB: DrawingBackend>(
    figure: &Figure,
    root: &DrawingArea<DB, Shift>,
    title_h: u32,
) -> std::result::Result<(), String>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let (title_area, body) = root.split_vertically(title_h);
    title_area
        .titled(&figure.title, (FAMILY, title_size(figure)).into_font())
        .map_err(|e| e.to_string())?;
    let panels = body.split_evenly((figure.panels.len(), 1));
    for (panel, area) in figure.panels.iter().zip(panels.iter()) {
        draw_panel(panel, area).map_err(|e| e.to_string())?;
    }
    Ok(())
}

/// A title font size that fits the figure's width (about 0.55 em per character).
fn title_size(figure: &Figure) -> u32 {
    let chars = figure.title.chars().count().max(1) as f64;
    ((figure.width as f64 - 20.0) / (0.55 * chars)).clamp(11.0, 22.0) as u32
}

fn draw_panel<DB: DrawingBackend>(
    panel: &Panel,
    area: &DrawingArea<DB, Shift>,
) -> std::result::Result<(), DrawingAreaErrorKind<DB::ErrorType>>
where
    DB::ErrorType: 'static,
{
    let ((mut x0, mut x1), (mut y0, mut y1)) = ranges(panel);
    if panel.equal_aspect {
        let (w, h) = area.dim_in_pixel();
        let pw = w.saturating_sub(Y_LABEL_AREA + 2 * MARGIN).max(1) as f64;
        let ph = h.saturating_sub(X_LABEL_AREA + 2 * MARGIN).max(1) as f64;
        // Grow the shorter range so that one unit spans the same pixels on both axes.
        let (sx, sy) = ((x1 - x0) / pw, (y1 - y0) / ph);
        if sx > sy {
            let c = 0.5 * (y0 + y1);
            (y0, y1) = (c - 0.5 * sx * ph, c + 0.5 * sx * ph);
        } else {
            let c = 0.5 * (x0 + x1);
            (x0, x1) = (c - 0.5 * sy * pw, c + 0.5 * sy * pw);
        }
    }
    let mut chart = ChartBuilder::on(area)
        .margin(MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    let (x_span, y_span) = (x1 - x0, y1 - y0);
    let (x_fmt, y_fmt) = (
        move |v: &f64| tick_label(*v, x_span),
        move |v: &f64| tick_label(*v, y_span),
    );
    chart
        .configure_mesh()
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .x_desc(panel.x_label.as_str())
        .y_desc(panel.y_label.as_str())
        .label_style((FAMILY, 15).into_font())
        .axis_desc_style((FAMILY, 17).into_font())
        .light_line_style(RGBColor(235, 235, 235))
        .bold_line_style(RGBColor(205, 205, 205))
        .draw()?;
    for s in &panel.series {
        let color = PALETTE[s.color % PALETTE.len()];
        let style = color.stroke_width(2);
        let points: Vec<(f64, f64)> = s.x.iter().copied().zip(s.y.iter().copied()).collect();
        let anno = match s.style {
            LineStyle::Solid => chart.draw_series(LineSeries::new(points, style))?,
            LineStyle::Dashed => chart.draw_series(DashedLineSeries::new(points, 12, 7, style))?,
            LineStyle::Dotted => chart.draw_series(DashedLineSeries::new(points, 3, 5, style))?,
        };
        let legend_style = s.style;
        anno.label(s.label.as_str()).legend(move |(x, y)| {
            let pts = vec![(x, y), (x + 28, y)];
            match legend_style {
                LineStyle::Solid => PathElement::new(pts, style).into_dyn(),
                LineStyle::Dashed => DashedPathElement::new(pts, 7, 4, style).into_dyn(),
                LineStyle::Dotted => DashedPathElement::new(pts, 3, 4, style).into_dyn(),
            }
        });
    }
    if panel.series.len() > 1 {
        chart
            .configure_series_labels()
            .position(legend_corner(panel, (x0, x1), (y0, y1)))
            .background_style(WHITE.mix(0.85))
            .border_style(RGBColor(160, 160, 160))
            .label_font((FAMILY, 15).into_font())
            .draw()?;
    }
    Ok(())
}

/// A tick's label on an axis spanning `span`: as many digits as tell the ticks apart (about
/// a tenth of the span), in exponent notation for very small or large values, and `0` for a
/// value that is zero at that resolution (not `-0.0`; a noiseless residual at 1e-18 is
/// labelled `1.0e-18`, not `0.0`).
pub fn tick_label(v: f64, span: f64) -> String {
    let step = (span / 10.0).abs();
    if !v.is_finite() || !step.is_finite() || step == 0.0 {
        return format!("{v}");
    }
    if v.abs() < step * 1e-3 {
        return "0".into();
    }
    let mag = v.abs().max(step);
    if !(1e-3..1e5).contains(&mag) {
        let digits = (mag.log10() - step.log10()).ceil().clamp(0.0, 6.0) as usize;
        let text = format!("{v:.digits$e}");
        // `2.0e-18` → `2e-18`.
        return match text.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => text,
        };
    }
    let decimals = (-step.log10()).ceil().clamp(0.0, 9.0) as usize;
    format!("{v:.decimals$}")
}

/// The corner of the plot whose box (35 % of the width, 40 % of the height) holds the fewest
/// data points: where the legend hides the least.
fn legend_corner(panel: &Panel, xr: (f64, f64), yr: (f64, f64)) -> SeriesLabelPosition {
    let corners = [
        (SeriesLabelPosition::UpperRight, true, true),
        (SeriesLabelPosition::UpperLeft, false, true),
        (SeriesLabelPosition::LowerRight, true, false),
        (SeriesLabelPosition::LowerLeft, false, false),
    ];
    let inside = |right: bool, upper: bool, x: f64, y: f64| {
        let fx = (x - xr.0) / (xr.1 - xr.0);
        let fy = (y - yr.0) / (yr.1 - yr.0);
        (if right { fx > 0.65 } else { fx < 0.35 }) && (if upper { fy > 0.6 } else { fy < 0.4 })
    };
    let count = |right, upper| {
        panel
            .series
            .iter()
            .flat_map(|s| s.x.iter().zip(&s.y))
            .filter(|(x, y)| inside(right, upper, **x, **y))
            .count()
    };
    corners
        .into_iter()
        .min_by_key(|&(_, right, upper)| count(right, upper))
        .map(|c| c.0)
        .unwrap_or(SeriesLabelPosition::UpperRight)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Figure {
        let x: Vec<f64> = (0..50).map(|i| i as f64 / 10.0).collect();
        let sin: Vec<f64> = x.iter().map(|v| v.sin()).collect();
        let cos: Vec<f64> = x.iter().map(|v| v.cos()).collect();
        Figure::new(
            "test",
            vec![Panel {
                x_label: "t [s]".into(),
                y_label: "y [m]".into(),
                series: vec![
                    Series {
                        label: "sin".into(),
                        x: x.clone(),
                        y: sin,
                        ..Series::default()
                    },
                    Series {
                        label: "cos".into(),
                        x,
                        y: cos,
                        color: 1,
                        style: LineStyle::Dashed,
                    },
                ],
                equal_aspect: false,
            }],
        )
    }

    #[test]
    fn tick_labels_tell_ticks_apart() {
        assert_eq!(tick_label(0.0, 1e-17), "0");
        assert_eq!(tick_label(-1e-30, 1e-17), "0");
        assert_eq!(tick_label(2e-18, 1e-17), "2e-18");
        assert_eq!(tick_label(-4e-18, 1e-17), "-4e-18");
        assert_eq!(tick_label(1.25, 2.0), "1.2");
        assert_eq!(tick_label(-30.0, 60.0), "-30");
        assert_eq!(tick_label(2.5e-6, 1e-5), "2.5e-6");
        assert_eq!(tick_label(150000.0, 1e5), "1.5e5");
    }

    #[test]
    fn writes_svg_and_png() {
        let dir = std::env::temp_dir().join(format!("flexring-plot-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let svg = dir.join("a.svg");
        render(&sample(), &svg).unwrap();
        let text = std::fs::read_to_string(&svg).unwrap();
        assert!(text.contains("<svg") && text.contains("sin") && text.contains("t [s]"));
        let png = dir.join("a.png");
        render(&sample(), &png).unwrap();
        let bytes = std::fs::read(&png).unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn rejects_bad_input() {
        let p = Path::new("/tmp/never-written.svg");
        let mut f = sample();
        f.panels[0].series[0].y[3] = f64::NAN;
        assert!(matches!(render(&f, p), Err(PlotError::BadSeries { .. })));
        let mut f = sample();
        f.panels[0].series[1].y.pop();
        assert!(matches!(render(&f, p), Err(PlotError::BadSeries { .. })));
        let f = Figure::new("empty", vec![]);
        assert!(matches!(render(&f, p), Err(PlotError::Empty { .. })));
        assert!(matches!(
            render(&sample(), Path::new("/tmp/x.pdf")),
            Err(PlotError::Format { .. })
        ));
        assert!(matches!(
            render(&sample(), Path::new("/nonexistent-dir/x.png")),
            Err(PlotError::Draw { .. })
        ));
    }
}

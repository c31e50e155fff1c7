//! Figures of planned motions, like Fig. 3 and 4 of the paper: stacked panels over a shared
//! time axis `time [s]`, one panel each for the trolley position `x [m]`, velocity `v [m/s]`,
//! acceleration `a [m/s^2]`, swing angle `theta [deg]`, the payload's `theta2 [deg]` on the
//! double pendulum (`theta` is then the hook's), when any trajectory has a jerk
//! column or the limits bound the jerk, the jerk `jerk [m/s^3]`, and with hoisting the rope
//! length `l [m]`.
//!
//! A title names what is drawn (the problem file, the arrival time). Several trajectories (one
//! per method, say) are overlaid in distinct colours and named in a legend below the title;
//! a series may be drawn dashed ([`Stroke::Dashed`]), so that a simulated run drawn over its
//! plan shows where the two differ. The limits of the problem, `±v_max`, `±a_max`, `±θ_max`
//! (shown in degrees, like the swing angle itself) and `±j_max`, are drawn as dashed grey
//! lines, so a reader sees at once which bound is active when; the target position is a
//! dotted line on the `x` panel. Tick labels are plain decimals without a negative zero.
//!
//! Each curve is drawn as the model defines it between samples: the held input (`a` of the
//! acceleration-driven model, `jerk` of the jerk-driven one) as a staircase over
//! `[t_k, t_{k+1})`, the states as straight lines between samples. A trajectory without a jerk
//! column is left out of the jerk panel (it is still in the legend).
//!
//! The format follows the file's extension: `.svg` (text stays text, `<text>` elements) or
//! `.png` ([`WIDTH`] pixels wide, see [`image_size`]). Neither needs a system font or library:
//! text in a PNG is rasterized from Noto Sans Regular (Apache-2.0), embedded in the binary by
//! the `ttf-noto-sans` crate. Like every output of craneplan, the file appears whole or not at
//! all: it is rendered beside its target under a temporary name, then renamed.

pub mod two_axes;

use crate::crane::trajectory::Trajectory;
use crate::error::Error;
use crate::io::write::{write_atomic, write_atomic_with};
use crate::problem::Limits;
use plotters::chart::MeshStyle;
use plotters::coord::types::RangedCoordf64;
use plotters::coord::Shift;
use plotters::element::DashedPathElement;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;
use std::sync::OnceLock;

/// One curve set to draw: a method's name (legend), its trajectory and its stroke.
#[derive(Debug, Clone, Copy)]
pub struct Series<'a> {
    /// Name shown in the legend.
    pub name: &'a str,
    /// The trajectory drawn.
    pub trajectory: &'a Trajectory,
    /// Solid or dashed.
    pub stroke: Stroke,
}

impl<'a> Series<'a> {
    /// A solid series.
    pub fn solid(name: &'a str, trajectory: &'a Trajectory) -> Self {
        Series {
            name,
            trajectory,
            stroke: Stroke::Solid,
        }
    }
}

/// How a series' lines are drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stroke {
    /// A solid line.
    Solid,
    /// A dashed line: drawn over a solid one, both stay visible where they differ.
    Dashed,
}

/// What a figure shows.
#[derive(Debug, Clone, Copy)]
pub struct Figure<'a> {
    /// The title line: what is drawn, e.g. `examples/paper-simulation.toml: arrives at 7.68 s`.
    pub title: &'a str,
    /// The series, in legend order.
    pub series: &'a [Series<'a>],
    /// The problem's limits, drawn dashed.
    pub limits: &'a Limits,
    /// The target position (m), drawn dotted on the `x` panel.
    pub target: Option<f64>,
    /// A last panel of residual swing against rope length, when given.
    pub sensitivity: Option<&'a Sensitivity<'a>>,
}

/// The sensitivity panel: the residual swing amplitude against the true rope length, as
/// input-shaping papers draw it, for one or more named curves (each in the colour of the
/// series of its name, or a colour of its own), with the residual allowed dashed.
#[derive(Debug, Clone, Copy)]
pub struct Sensitivity<'a> {
    /// The curves: name, lengths (m), residual amplitudes (rad).
    pub curves: &'a [(&'a str, &'a [f64], &'a [f64])],
    /// The residual swing allowed (rad), drawn dashed.
    pub limit: f64,
}

/// Width of the figure (pixels; SVG user units).
pub const WIDTH: u32 = 960;
/// Height of the title and legend band above the panels.
pub const HEADER_HEIGHT: u32 = 76;
/// Height of the title line inside the band.
const TITLE_HEIGHT: u32 = 32;
/// Height of one panel.
pub const PANEL_HEIGHT: u32 = 180;
/// Extra height below the last panel for the time axis labels.
pub const AXIS_HEIGHT: u32 = 46;

/// Font family under which the embedded font is registered. SVG files name it as written, a
/// CSS font list: Noto Sans where the viewer has it (the metrics the layout was made with),
/// any sans-serif font otherwise.
const FONT: &str = "Noto Sans, sans-serif";
const LABEL_SIZE: f64 = 17.0;
const DESC_SIZE: f64 = 19.0;
const LEGEND_SIZE: f64 = 19.0;
const TITLE_SIZE: f64 = 21.0;
const DOT: i32 = 3;
const Y_LABEL_AREA: u32 = 78;
const RIGHT_MARGIN: u32 = 18;
const PANEL_GAP: u32 = 8;
const LINE_WIDTH: u32 = 2;
const DASH: i32 = 9;
const DASH_GAP: i32 = 6;

/// Distinct colours, one per series (Tableau 10), cycled beyond ten.
const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(23, 190, 207),
    RGBColor(188, 189, 34),
    RGBColor(127, 127, 127),
];
const LIMIT_COLOR: RGBColor = RGBColor(90, 90, 90);
const GRID_COLOR: RGBColor = RGBColor(225, 225, 225);

/// Draws stacked panels over time: `x [m]`, `v [m/s]`, `a [m/s^2]`, `theta [deg]`, and
/// `jerk [m/s^3]` when any series has a jerk column or `limits.jerk` is set. Methods are
/// overlaid with a legend; the limits (`±v_max`, `±a_max`, `±theta_max` in degrees, `±j_max`)
/// are dashed horizontal lines.
///
/// The format follows the extension of `path`: `.svg` or `.png` (case-insensitive); anything
/// else is `Error::InvalidOption { option: "--plot", value: path, rule: "must end in .svg or
/// .png" }`. The file appears whole or not at all (rendered to a buffer or a temporary file in
/// the same directory, then renamed); a missing directory or a failed write is
/// [`Error::Output`].
pub fn plot(path: &Path, figure: &Figure) -> Result<(), Error> {
    let panels = panels(figure.series, figure.limits, figure.target);
    let size = size_of(panels.len(), figure.sensitivity.is_some());
    render(path, size, &TimePanels { figure, panels })
}

/// What a figure draws onto any backend (SVG or PNG).
trait Drawing {
    /// Draws the whole figure onto `root`.
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB>;
}

/// [`plot`]'s figure and its panels.
struct TimePanels<'a> {
    figure: &'a Figure<'a>,
    panels: Vec<Panel>,
}

impl Drawing for TimePanels<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        draw(root, self.figure, &self.panels)
    }
}

/// Renders `drawing` at `size` into `path` in the format its extension names, whole or not
/// at all: an SVG from a string, a PNG into a temporary file beside `path` (named `*.png`,
/// which selects the encoder), then renamed over it ([`write_atomic_with`]).
fn render(path: &Path, size: (u32, u32), drawing: &impl Drawing) -> Result<(), Error> {
    let format = Format::of(path)?;
    register_font(path)?;
    match format {
        Format::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
                drawing.draw(&root).map_err(|e| output_error(path, e))?;
                root.present().map_err(|e| output_error(path, e))?;
            }
            write_atomic(path, &svg)
        }
        Format::Png => write_atomic_with(path, ".png", |tmp| {
            let root = BitMapBackend::new(tmp, size).into_drawing_area();
            drawing.draw(&root).map_err(|e| output_error(path, e))?;
            root.present().map_err(|e| output_error(path, e))
        }),
    }
}

/// A part of a figure's drawing area.
type Area<DB> = DrawingArea<DB, Shift>;

/// What drawing onto a backend can fail with: plotters' own error, about that backend's.
type DrawError<DB> = DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>;
/// A drawing step's outcome.
type DrawResult<DB> = Result<(), DrawError<DB>>;

/// Fills `root` white and draws `title` in the header band; returns the legend's band and
/// the body below the header.
fn header<DB: DrawingBackend>(
    root: &Area<DB>,
    title: &str,
) -> Result<(Area<DB>, Area<DB>), DrawError<DB>> {
    root.fill(&WHITE)?;
    let (header, body) = root.split_vertically(HEADER_HEIGHT);
    let (title_band, legend) = header.split_vertically(TITLE_HEIGHT);
    let style =
        TextStyle::from((FONT, TITLE_SIZE).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    title_band.draw(&Text::new(
        title.to_string(),
        (Y_LABEL_AREA as i32 + 4, TITLE_HEIGHT as i32 / 2 + 4),
        &style,
    ))?;
    Ok((legend, body))
}

/// Size in pixels (width, height) of the figure [`plot`] draws for these series and limits:
/// [`WIDTH`] by `HEADER_HEIGHT + panels * PANEL_HEIGHT + AXIS_HEIGHT`, with 4 panels, or 5
/// with the jerk panel.
pub fn image_size(series: &[Series], limits: &Limits) -> (u32, u32) {
    size_of(panels(series, limits, None).len(), false)
}

/// The figure's size with `panels` time panels and, when `sensitivity`, a sensitivity panel
/// below them with an axis of its own.
fn size_of(panels: usize, sensitivity: bool) -> (u32, u32) {
    let panels = panels + usize::from(sensitivity);
    let axes = 1 + u32::from(sensitivity);
    let height = HEADER_HEIGHT + panels as u32 * PANEL_HEIGHT + axes * AXIS_HEIGHT;
    (WIDTH, height)
}

/// The legend's names: the series', then the sensitivity curves' not among them; a curve is
/// drawn in the colour of its name's place.
fn names<'a>(figure: &Figure<'a>) -> Vec<&'a str> {
    let mut names: Vec<&str> = figure.series.iter().map(|s| s.name).collect();
    for (name, _, _) in figure.sensitivity.map_or(&[][..], |s| s.curves) {
        if !names.contains(name) {
            names.push(name);
        }
    }
    names
}

/// Checks that `path` names a format [`plot`] can write (`.svg` or `.png`), so that a
/// caller can refuse a bad path before any work.
pub fn check_path(path: &Path) -> Result<(), Error> {
    Format::of(path).map(|_| ())
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Format {
    Svg,
    Png,
}

impl Format {
    fn of(path: &Path) -> Result<Self, Error> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("svg") => Ok(Format::Svg),
            Some("png") => Ok(Format::Png),
            _ => Err(Error::invalid_option(
                "--plot",
                path.display(),
                "must end in .svg or .png",
            )),
        }
    }
}

/// The quantity a panel shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Quantity {
    Position,
    Velocity,
    Acceleration,
    Swing,
    /// The payload's angle on the double pendulum (`Swing` is then the hook's).
    PayloadSwing,
    Jerk,
    /// The rope length with hoisting.
    RopeLength,
}

/// One panel: what it shows, the limit drawn as `±limit` and a level drawn dotted (in the
/// panel's unit).
#[derive(Debug, Clone, Copy)]
struct Panel {
    quantity: Quantity,
    limit: Option<f64>,
    level: Option<f64>,
}

impl Quantity {
    fn label(self) -> &'static str {
        match self {
            Quantity::Position => "x [m]",
            Quantity::Velocity => "v [m/s]",
            Quantity::Acceleration => "a [m/s^2]",
            Quantity::Swing => "theta [deg]",
            Quantity::PayloadSwing => "theta2 [deg]",
            Quantity::Jerk => "jerk [m/s^3]",
            Quantity::RopeLength => "l [m]",
        }
    }

    /// The curve of one trajectory in this panel's unit, as the model has it between samples.
    fn curve(self, tr: &Trajectory) -> Vec<(f64, f64)> {
        let held_jerk = tr.jerk.is_some();
        match self {
            Quantity::Position => lines(&tr.t, tr.x.iter().copied()),
            Quantity::Velocity => lines(&tr.t, tr.v.iter().copied()),
            Quantity::Swing => lines(&tr.t, tr.theta.iter().map(|th| th.to_degrees())),
            Quantity::PayloadSwing => match &tr.theta2 {
                Some(theta2) => lines(&tr.t, theta2.iter().map(|th| th.to_degrees())),
                None => Vec::new(),
            },
            Quantity::Acceleration if held_jerk => lines(&tr.t, tr.a.iter().copied()),
            Quantity::Acceleration => staircase(&tr.t, &tr.a),
            Quantity::Jerk => match &tr.jerk {
                Some(j) => staircase(&tr.t, j),
                None => Vec::new(),
            },
            Quantity::RopeLength => match &tr.rope_length {
                Some(l) => lines(&tr.t, l.iter().copied()),
                None => Vec::new(),
            },
        }
    }
}

fn panels(series: &[Series], limits: &Limits, target: Option<f64>) -> Vec<Panel> {
    let panel = |quantity, limit| Panel {
        quantity,
        limit,
        level: None,
    };
    let mut panels = vec![
        Panel {
            quantity: Quantity::Position,
            limit: None,
            level: target,
        },
        panel(Quantity::Velocity, Some(limits.velocity)),
        panel(Quantity::Acceleration, Some(limits.acceleration)),
        panel(Quantity::Swing, Some(limits.swing_angle.to_degrees())),
    ];
    if series.iter().any(|s| s.trajectory.theta2.is_some()) {
        panels.push(panel(
            Quantity::PayloadSwing,
            Some(limits.swing_angle.to_degrees()),
        ));
    }
    if limits.jerk.is_some() || series.iter().any(|s| s.trajectory.jerk.is_some()) {
        panels.push(panel(Quantity::Jerk, limits.jerk));
    }
    if series.iter().any(|s| s.trajectory.rope_length.is_some()) {
        panels.push(panel(Quantity::RopeLength, None));
    }
    panels
}

/// A tick label: the shortest decimal of `value` at six decimals, without a negative zero.
fn tick(value: &f64) -> String {
    let text = format!("{value:.6}");
    let text = text.trim_end_matches('0').trim_end_matches('.');
    match text {
        "-0" | "" => "0".to_string(),
        t => t.to_string(),
    }
}

/// Samples joined by straight lines.
fn lines(t: &[f64], y: impl Iterator<Item = f64>) -> Vec<(f64, f64)> {
    t.iter().copied().zip(y).collect()
}

/// A held input: `u[k]` on `[t[k], t[k+1])`, then the last sample.
fn staircase(t: &[f64], u: &[f64]) -> Vec<(f64, f64)> {
    let n = t.len().min(u.len());
    let mut points = Vec::with_capacity(2 * n);
    for k in 0..n {
        points.push((t[k], u[k]));
        if k + 1 < n {
            points.push((t[k + 1], u[k]));
        }
    }
    points
}

/// Smallest and largest finite value, or `None` when there is none.
fn extent(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// A range around `[lo, hi]` with a margin, never empty.
fn padded((lo, hi): (f64, f64), margin: f64) -> (f64, f64) {
    let span = hi - lo;
    if span > 0.0 {
        (lo - margin * span, hi + margin * span)
    } else {
        let half = if lo != 0.0 { 0.5 * lo.abs() } else { 1.0 };
        (lo - half, hi + half)
    }
}

fn colour(index: usize) -> RGBColor {
    PALETTE[index % PALETTE.len()]
}

/// A drawing that failed, as the output error of `path`.
fn output_error<E: std::error::Error + Send + Sync + 'static>(path: &Path, error: E) -> Error {
    Error::Output {
        path: path.to_path_buf(),
        source: std::io::Error::other(error),
    }
}

/// Registers the embedded font once per process, for text layout (SVG and PNG) and
/// rasterization (PNG).
fn register_font(path: &Path) -> Result<(), Error> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let ok = *REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT, FontStyle::Normal, ttf_noto_sans::REGULAR).is_ok()
    });
    if ok {
        Ok(())
    } else {
        Err(Error::Output {
            path: path.to_path_buf(),
            source: std::io::Error::other("the embedded font (Noto Sans) cannot be read"),
        })
    }
}

/// Draws the title, the legend band and the panels onto `root`.
fn draw<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    figure: &Figure,
    panels: &[Panel],
) -> DrawResult<DB> {
    let series = figure.series;
    let (legend, body) = header(root, figure.title)?;
    draw_legend(&legend, figure)?;

    let times = extent(series.iter().flat_map(|s| s.trajectory.t.iter().copied()));
    let (t0, t1) = match times {
        Some((lo, hi)) if hi > lo => (lo, hi),
        Some((lo, _)) => (lo, lo + 1.0),
        None => (0.0, 1.0),
    };
    let curves: Vec<Vec<Vec<(f64, f64)>>> = panels
        .iter()
        .map(|p| {
            series
                .iter()
                .map(|s| p.quantity.curve(s.trajectory))
                .collect()
        })
        .collect();

    let (mut rest, sensitivity) = match figure.sensitivity {
        Some(s) => {
            let height = body.dim_in_pixel().1 - PANEL_HEIGHT - AXIS_HEIGHT;
            let (times, below) = body.split_vertically(height);
            (times, Some((below, s)))
        }
        None => (body, None),
    };
    for (index, (panel, curves)) in panels.iter().zip(&curves).enumerate() {
        let last = index + 1 == panels.len();
        let (area, below) = if last {
            (rest.clone(), rest.clone())
        } else {
            rest.split_vertically(PANEL_HEIGHT)
        };
        rest = below;
        let strokes: Vec<Stroke> = series.iter().map(|s| s.stroke).collect();
        draw_panel(&area, panel, curves, &strokes, (t0, t1), last)?;
    }
    if let Some((area, s)) = sensitivity {
        draw_sensitivity(&area, s, &names(figure))?;
    }
    Ok(())
}

/// Every panel's grid, axes, fonts, label counts and plain-decimal ticks.
fn house_style<'m, 'a, 'b, DB: DrawingBackend>(
    mesh: &'m mut MeshStyle<'a, 'b, RangedCoordf64, RangedCoordf64, DB>,
) -> &'m mut MeshStyle<'a, 'b, RangedCoordf64, RangedCoordf64, DB> {
    mesh.light_line_style(TRANSPARENT)
        .bold_line_style(GRID_COLOR)
        .axis_style(BLACK.mix(0.8))
        .label_style((FONT, LABEL_SIZE).into_font())
        .axis_desc_style((FONT, DESC_SIZE).into_font())
        .x_labels(12)
        .y_labels(5)
        .x_label_formatter(&tick)
        .y_label_formatter(&tick)
}

/// The sensitivity panel (see [`Sensitivity`]), residuals in degrees.
fn draw_sensitivity<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &Sensitivity,
    names: &[&str],
) -> DrawResult<DB> {
    let lengths = extent(s.curves.iter().flat_map(|c| c.1.iter().copied()));
    let (l0, l1) = match lengths {
        Some((lo, hi)) if hi > lo => (lo, hi),
        Some((lo, _)) => (lo - 0.5, lo + 0.5),
        None => (0.0, 1.0),
    };
    let limit = s.limit.to_degrees();
    let top = extent(
        s.curves
            .iter()
            .flat_map(|c| c.2.iter().map(|r| r.to_degrees())),
    )
    .map_or(limit, |(_, hi)| hi.max(limit));
    let (y0, y1) = padded((0.0, top), 0.08);
    let mut chart = ChartBuilder::on(area)
        .margin_top(PANEL_GAP)
        .margin_bottom(PANEL_GAP / 2)
        .margin_right(RIGHT_MARGIN)
        .x_label_area_size(AXIS_HEIGHT)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(l0..l1, y0.max(0.0)..y1)?;
    let mut mesh = chart.configure_mesh();
    house_style(&mut mesh)
        .y_desc("residual [deg]")
        .x_desc("rope length [m]")
        .draw()?;
    chart.draw_series(DashedLineSeries::new(
        vec![(l0, limit), (l1, limit)],
        DASH,
        DASH_GAP,
        LIMIT_COLOR.stroke_width(LINE_WIDTH),
    ))?;
    for (name, lengths, residual) in s.curves {
        let index = names.iter().position(|n| n == name).unwrap_or(0);
        let points = lengths
            .iter()
            .zip(residual.iter())
            .map(|(&l, &r)| (l, r.to_degrees()));
        chart.draw_series(LineSeries::new(
            points,
            colour(index).stroke_width(LINE_WIDTH),
        ))?;
    }
    Ok(())
}

fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    figure: &Figure,
) -> DrawResult<DB> {
    let series = figure.series;
    let font = (FONT, LEGEND_SIZE).into_font();
    let style = TextStyle::from(font.clone()).pos(Pos::new(HPos::Left, VPos::Center));
    let swatch = 34;
    let left = Y_LABEL_AREA as i32 + 4;
    let mut entries: Vec<(&str, Stroke, RGBColor)> = series
        .iter()
        .enumerate()
        .map(|(index, s)| (s.name, s.stroke, colour(index)))
        .collect();
    for (index, name) in names(figure).iter().enumerate().skip(series.len()) {
        entries.push((name, Stroke::Solid, colour(index)));
    }
    entries.push(("limits", Stroke::Dashed, LIMIT_COLOR));
    // Room for a wider substitute font in SVG viewers without Noto Sans.
    let mut widths = Vec::with_capacity(entries.len());
    for (name, _, _) in &entries {
        let (w, _) = area.estimate_text_size(name, &style)?;
        widths.push(swatch + 6 + (1.15 * w as f64) as i32 + 28);
    }
    // One row, or two when they do not fit the width.
    let right = (WIDTH - RIGHT_MARGIN) as i32;
    let band = (HEADER_HEIGHT - TITLE_HEIGHT) as i32;
    let two_rows = left + widths.iter().sum::<i32>() - 28 > right;
    let mut y = if two_rows { band / 4 } else { band / 2 };
    let mut x = left;
    for ((name, stroke, colour), width) in entries.into_iter().zip(widths) {
        if two_rows && x > left && x + width - 28 > right {
            (x, y) = (left, 3 * band / 4);
        }
        let from = (x, y);
        let to = (x + swatch, y);
        match stroke {
            Stroke::Dashed => area.draw(&DashedPathElement::new(
                vec![from, to],
                DASH,
                DASH_GAP,
                colour.stroke_width(LINE_WIDTH + 1),
            ))?,
            Stroke::Solid => area.draw(&PathElement::new(
                vec![from, to],
                colour.stroke_width(LINE_WIDTH + 1),
            ))?,
        }
        area.draw(&Text::new(name.to_string(), (x + swatch + 6, y), &style))?;
        x += width;
    }
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    panel: &Panel,
    curves: &[Vec<(f64, f64)>],
    strokes: &[Stroke],
    (t0, t1): (f64, f64),
    last: bool,
) -> DrawResult<DB> {
    let data = extent(curves.iter().flatten().map(|&(_, y)| y));
    let bounds = panel.limit.filter(|l| l.is_finite() && *l > 0.0);
    let with_limits = match (data, bounds) {
        (Some((lo, hi)), Some(l)) => Some((lo.min(-l), hi.max(l))),
        (None, Some(l)) => Some((-l, l)),
        (d, None) => d,
    };
    let with_limits = match (with_limits, panel.level.filter(|l| l.is_finite())) {
        (Some((lo, hi)), Some(level)) => Some((lo.min(level), hi.max(level))),
        (None, Some(level)) => Some((level, level)),
        (range, None) => range,
    };
    let (y0, y1) = padded(with_limits.unwrap_or((-1.0, 1.0)), 0.08);

    let mut chart = ChartBuilder::on(area)
        .margin_top(PANEL_GAP / 2)
        .margin_bottom(PANEL_GAP / 2)
        .margin_right(RIGHT_MARGIN)
        .x_label_area_size(if last { AXIS_HEIGHT } else { 0 })
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(t0..t1, y0..y1)?;

    let mut mesh = chart.configure_mesh();
    house_style(&mut mesh).y_desc(panel.quantity.label());
    if last {
        mesh.x_desc("time [s]");
    }
    mesh.draw()?;

    if let Some(l) = bounds {
        for level in [l, -l] {
            chart.draw_series(DashedLineSeries::new(
                vec![(t0, level), (t1, level)],
                DASH,
                DASH_GAP,
                LIMIT_COLOR.stroke_width(LINE_WIDTH),
            ))?;
        }
    }
    if let Some(level) = panel.level.filter(|l| l.is_finite()) {
        chart.draw_series(DashedLineSeries::new(
            vec![(t0, level), (t1, level)],
            DOT,
            DOT,
            LIMIT_COLOR.stroke_width(LINE_WIDTH),
        ))?;
    }
    for (index, curve) in curves.iter().enumerate() {
        if curve.is_empty() {
            continue;
        }
        let style = colour(index).stroke_width(LINE_WIDTH);
        match strokes.get(index).copied().unwrap_or(Stroke::Solid) {
            Stroke::Solid => {
                chart.draw_series(LineSeries::new(curve.iter().copied(), style))?;
            }
            Stroke::Dashed => {
                let style = colour(index).stroke_width(LINE_WIDTH + 1);
                chart.draw_series(DashedLineSeries::new(
                    curve.iter().copied(),
                    DASH,
                    DASH_GAP,
                    style,
                ))?;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_extension_picks_the_format_case_insensitively() {
        assert_eq!(Format::of(Path::new("a/b.SVG")).unwrap(), Format::Svg);
        assert_eq!(Format::of(Path::new("b.Png")).unwrap(), Format::Png);
        for bad in ["b.pdf", "b", "svg", "b.svg.txt"] {
            let msg = Format::of(Path::new(bad)).unwrap_err().to_string();
            assert_eq!(msg, format!("--plot = {bad}: must end in .svg or .png"));
        }
    }

    #[test]
    fn the_swing_angle_and_its_limit_are_in_degrees() {
        let tr = Trajectory {
            t: vec![0.0, 1.0],
            x: vec![0.0, 1.0],
            v: vec![0.0, 0.0],
            theta: vec![0.1, -std::f64::consts::FRAC_PI_4],
            omega: vec![0.0, 0.0],
            theta2: None,
            omega2: None,
            a: vec![1.0, 0.0],
            jerk: None,
            rope_length: None,
            rope_rate: None,
        };
        let swing = Quantity::Swing.curve(&tr);
        assert!((swing[0].1 - 5.729_577_951).abs() < 1e-8);
        assert!((swing[1].1 + 45.0).abs() < 1e-12);
        let limits = Limits {
            swing_angle: 0.1,
            velocity: 2.0,
            acceleration: 1.0,
            jerk: None,
        };
        let series = [Series::solid("m", &tr)];
        let panels = panels(&series, &limits, Some(1.0));
        let labels: Vec<_> = panels.iter().map(|p| p.quantity.label()).collect();
        assert_eq!(labels, ["x [m]", "v [m/s]", "a [m/s^2]", "theta [deg]"]);
        let limit = panels[3].limit.unwrap();
        assert!((limit - 5.729_577_951).abs() < 1e-8);
        // The acceleration-driven model holds `a`: a staircase.
        assert_eq!(Quantity::Acceleration.curve(&tr).len(), 3);
        // The double pendulum adds the payload's angle, with the same limit.
        let double = Trajectory {
            theta2: Some(vec![0.0, 0.05]),
            omega2: Some(vec![0.0, 0.0]),
            ..tr.clone()
        };
        let series = [Series::solid("m", &double)];
        let shown = super::panels(&series, &limits, Some(1.0));
        assert_eq!(shown[4].quantity.label(), "theta2 [deg]");
        assert_eq!(shown[4].limit, shown[3].limit);
        let payload = Quantity::PayloadSwing.curve(&double);
        assert!((payload[1].1 - 0.05f64.to_degrees()).abs() < 1e-12);
    }

    #[test]
    fn a_held_input_is_a_staircase() {
        let points = staircase(&[0.0, 1.0, 2.0], &[1.0, -1.0, 0.0]);
        assert_eq!(
            points,
            vec![(0.0, 1.0), (1.0, 1.0), (1.0, -1.0), (2.0, -1.0), (2.0, 0.0)]
        );
    }

    #[test]
    fn tick_labels_have_no_negative_zero() {
        assert_eq!(tick(&-0.0), "0");
        assert_eq!(tick(&-1e-12), "0");
        assert_eq!(tick(&2.5), "2.5");
        assert_eq!(tick(&-0.25), "-0.25");
        assert_eq!(tick(&10.0), "10");
    }

    #[test]
    fn a_flat_range_is_widened() {
        assert_eq!(padded((0.0, 0.0), 0.1), (-1.0, 1.0));
        assert_eq!(padded((2.0, 2.0), 0.1), (1.0, 3.0));
        let (lo, hi) = padded((0.0, 10.0), 0.1);
        assert!((lo + 1.0).abs() < 1e-12 && (hi - 11.0).abs() < 1e-12);
    }
}

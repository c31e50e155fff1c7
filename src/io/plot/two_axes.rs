//! The figure of a two-axis plan: a top view of the paths (`y [m]` against `x [m]`: the
//! payload's, linearized `(x + l θ_x, y + l θ_y)`, and the trolley's, with the target
//! dotted), then over time the total swing `√(θ_x² + θ_y²)` in degrees with its limit, and
//! each axis's velocity and acceleration with its own limits (dashed, in its colour); and the
//! figure of a two-axis comparison ([`ComparisonFigure`]): each method's payload path and
//! total swing. Format, fonts and whole-or-nothing writing are [`super::plot`]'s.

use super::{
    colour, extent, header, house_style, padded, render, staircase, DrawResult, Drawing,
    AXIS_HEIGHT, DASH, DASH_GAP, DOT, FONT, HEADER_HEIGHT, LABEL_SIZE, LEGEND_SIZE, LIMIT_COLOR,
    LINE_WIDTH, PANEL_GAP, PANEL_HEIGHT, RIGHT_MARGIN, TITLE_HEIGHT, WIDTH, Y_LABEL_AREA,
};
use crate::crane::trajectory::Trajectory;
use crate::error::Error;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use std::path::Path;

/// What a two-axis figure shows.
#[derive(Debug, Clone, Copy)]
pub struct TwoAxisFigure<'a> {
    /// The title line.
    pub title: &'a str,
    /// The x axis's and the y axis's trajectories (same times).
    pub trajectories: [&'a Trajectory; 2],
    /// The rope length (m) for the payload's position; with hoisting each sample's.
    pub rope_length: f64,
    /// The swing limit (rad).
    pub swing_limit: f64,
    /// Each axis's velocity and acceleration limits, `[x, y]`.
    pub velocity_limits: [f64; 2],
    /// Each axis's acceleration limits.
    pub acceleration_limits: [f64; 2],
    /// The target `(x, y)` (m), for a position target.
    pub target: Option<(f64, f64)>,
}

/// Height of the top view.
const TOP_VIEW_HEIGHT: u32 = 2 * PANEL_HEIGHT;

/// The figure's size: the header, the top view, three time panels and their axis.
pub fn image_size() -> (u32, u32) {
    let height = HEADER_HEIGHT + TOP_VIEW_HEIGHT + AXIS_HEIGHT + 3 * PANEL_HEIGHT + AXIS_HEIGHT;
    (WIDTH, height)
}

/// Draws `figure` to `path` (`.svg` or `.png`), whole or not at all.
pub fn plot_two_axes(path: &Path, figure: &TwoAxisFigure) -> Result<(), Error> {
    render(path, image_size(), figure)
}

impl Drawing for TwoAxisFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        draw(root, self)
    }
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, f: &TwoAxisFigure) -> DrawResult<DB> {
    let (legend, body) = header(root, f.title)?;
    draw_legend(&legend)?;
    let (top, time) = body.split_vertically(TOP_VIEW_HEIGHT + AXIS_HEIGHT);
    draw_top_view(&top, f)?;
    let [x, y] = f.trajectories;
    let t = &x.t;
    let total: Vec<(f64, f64)> = t
        .iter()
        .zip(x.theta.iter().zip(&y.theta))
        .map(|(&t, (a, b))| (t, a.hypot(*b).to_degrees()))
        .collect();
    let (swing, rest) = time.split_vertically(PANEL_HEIGHT);
    let limit = f.swing_limit.to_degrees();
    draw_time_panel(
        &swing,
        "total swing [deg]",
        &[(total, 2)],
        &[(limit, LIMIT_COLOR)],
        false,
    )?;
    let (velocity, acceleration) = rest.split_vertically(PANEL_HEIGHT);
    let lines = |tr: &Trajectory| t.iter().copied().zip(tr.v.iter().copied()).collect();
    draw_time_panel(
        &velocity,
        "v [m/s]",
        &[(lines(x), 0), (lines(y), 1)],
        &[
            (f.velocity_limits[0], colour(0)),
            (f.velocity_limits[1], colour(1)),
        ],
        false,
    )?;
    let held = |tr: &Trajectory| match tr.jerk {
        // The jerk model's acceleration is a state: straight lines between samples.
        Some(_) => t.iter().copied().zip(tr.a.iter().copied()).collect(),
        None => staircase(t, &tr.a),
    };
    draw_time_panel(
        &acceleration,
        "a [m/s^2]",
        &[(held(x), 0), (held(y), 1)],
        &[
            (f.acceleration_limits[0], colour(0)),
            (f.acceleration_limits[1], colour(1)),
        ],
        true,
    )?;
    Ok(())
}

fn draw_legend<DB: DrawingBackend>(area: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
    draw_entries(
        area,
        &[
            ("x axis (bridge)", colour(0)),
            ("y axis (trolley)", colour(1)),
            ("payload (top view), total swing", colour(2)),
            ("trolley (top view)", colour(9)),
        ],
    )
}

/// The legend's `entries` (name, colour) in a row.
fn draw_entries<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    entries: &[(&str, RGBColor)],
) -> DrawResult<DB> {
    let style =
        TextStyle::from((FONT, LEGEND_SIZE).into_font()).pos(Pos::new(HPos::Left, VPos::Center));
    let (mut x, y) = (
        Y_LABEL_AREA as i32 + 4,
        (HEADER_HEIGHT - TITLE_HEIGHT) as i32 / 2,
    );
    for &(name, c) in entries {
        area.draw(&PathElement::new(
            vec![(x, y), (x + 34, y)],
            c.stroke_width(LINE_WIDTH + 1),
        ))?;
        area.draw(&Text::new(name.to_string(), (x + 40, y), &style))?;
        let (w, _) = area.estimate_text_size(name, &style)?;
        x += 40 + (1.1 * w as f64) as i32 + 24;
    }
    Ok(())
}

fn draw_top_view<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    f: &TwoAxisFigure,
) -> DrawResult<DB> {
    let [x, y] = f.trajectories;
    let trolley: Vec<(f64, f64)> = x.x.iter().copied().zip(y.x.iter().copied()).collect();
    let payload = payload_path(f.trajectories, f.rope_length);
    draw_paths(area, &[(trolley, 9), (payload, 2)], f.target)
}

/// The top view (`y` against `x`) of `paths` (points, colour index), with the target's
/// lines dotted.
fn draw_paths<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    paths: &[(Vec<(f64, f64)>, usize)],
    target: Option<(f64, f64)>,
) -> DrawResult<DB> {
    let points = || paths.iter().flat_map(|(p, _)| p.iter().copied());
    let xs = extent(points().map(|p| p.0)).unwrap_or((0.0, 1.0));
    let ys = extent(points().map(|p| p.1)).unwrap_or((0.0, 1.0));
    let (x0, x1) = padded(xs, 0.05);
    let (y0, y1) = padded(ys, 0.08);
    let mut chart = ChartBuilder::on(area)
        .margin_top(PANEL_GAP)
        .margin_bottom(PANEL_GAP / 2)
        .margin_right(RIGHT_MARGIN)
        .x_label_area_size(AXIS_HEIGHT)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(x0..x1, y0..y1)?;
    let mut mesh = chart.configure_mesh();
    house_style(&mut mesh)
        .x_desc("x [m]")
        .y_desc("y [m]")
        .draw()?;
    for (path, index) in paths {
        chart.draw_series(LineSeries::new(
            path.iter().copied(),
            colour(*index).stroke_width(LINE_WIDTH),
        ))?;
    }
    if let Some((tx, ty)) = target {
        for line in [vec![(x0, ty), (x1, ty)], vec![(tx, y0), (tx, y1)]] {
            chart.draw_series(DashedLineSeries::new(
                line,
                DOT,
                DOT,
                LIMIT_COLOR.stroke_width(1),
            ))?;
        }
    }
    Ok(())
}

/// A panel over time of `curves` (points, colour index), with `±limit` dashed in its colour
/// for each of `limits`.
fn draw_time_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    label: &str,
    curves: &[(Vec<(f64, f64)>, usize)],
    limits: &[(f64, RGBColor)],
    last: bool,
) -> DrawResult<DB> {
    let times = extent(curves.iter().flat_map(|(c, _)| c.iter().map(|p| p.0)));
    let (t0, t1) = match times {
        Some((lo, hi)) if hi > lo => (lo, hi),
        Some((lo, _)) => (lo, lo + 1.0),
        None => (0.0, 1.0),
    };
    let values = curves
        .iter()
        .flat_map(|(c, _)| c.iter().map(|p| p.1))
        .chain(limits.iter().flat_map(|(l, _)| [*l, -*l]));
    let nonnegative = label.starts_with("total");
    let (lo, hi) = extent(values).unwrap_or((-1.0, 1.0));
    let (y0, y1) = padded((if nonnegative { 0.0 } else { lo }, hi), 0.08);
    let mut chart = ChartBuilder::on(area)
        .margin_top(PANEL_GAP / 2)
        .margin_bottom(PANEL_GAP / 2)
        .margin_right(RIGHT_MARGIN)
        .x_label_area_size(if last { AXIS_HEIGHT } else { 0 })
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(t0..t1, if nonnegative { 0.0 } else { y0 }..y1)?;
    let mut mesh = chart.configure_mesh();
    house_style(&mut mesh).y_desc(label);
    if last {
        mesh.x_desc("time [s]");
    }
    mesh.label_style((FONT, LABEL_SIZE).into_font()).draw()?;
    for &(limit, c) in limits {
        let levels: &[f64] = if nonnegative {
            &[limit]
        } else {
            &[limit, -limit]
        };
        for &level in levels {
            chart.draw_series(DashedLineSeries::new(
                vec![(t0, level), (t1, level)],
                DASH,
                DASH_GAP,
                c.mix(0.7).stroke_width(LINE_WIDTH),
            ))?;
        }
    }
    for (curve, index) in curves {
        chart.draw_series(LineSeries::new(
            curve.iter().copied(),
            colour(*index).stroke_width(LINE_WIDTH),
        ))?;
    }
    Ok(())
}

/// What a two-axis comparison figure shows: each way of moving both axes (`compare` on a
/// two-axis file) in its own colour, the payload's path in the top view and its total swing
/// over time, with the swing limit.
#[derive(Debug, Clone)]
pub struct ComparisonFigure<'a> {
    /// The title line.
    pub title: &'a str,
    /// Each method's name and its axes' trajectories, `[x, y]` (each axis's own times: the
    /// independent plans end apart).
    pub methods: Vec<(&'a str, [&'a Trajectory; 2])>,
    /// The rope length (m) for the payload's position; with hoisting each sample's.
    pub rope_length: f64,
    /// The swing limit (rad).
    pub swing_limit: f64,
    /// The target `(x, y)` (m), for a position target.
    pub target: Option<(f64, f64)>,
}

/// The comparison figure's size: the header, the top view and the total swing's panel.
pub fn comparison_size() -> (u32, u32) {
    let height = HEADER_HEIGHT + TOP_VIEW_HEIGHT + AXIS_HEIGHT + PANEL_HEIGHT + AXIS_HEIGHT;
    (WIDTH, height)
}

/// Draws `figure` to `path` (`.svg` or `.png`), whole or not at all.
pub fn plot_comparison(path: &Path, figure: &ComparisonFigure) -> Result<(), Error> {
    render(path, comparison_size(), figure)
}

impl Drawing for ComparisonFigure<'_> {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        let (legend, body) = header(root, self.title)?;
        let names: Vec<(&str, RGBColor)> = (0..self.methods.len())
            .map(|i| (self.methods[i].0, colour(i)))
            .collect();
        draw_entries(&legend, &names)?;
        let (top, swing) = body.split_vertically(TOP_VIEW_HEIGHT + AXIS_HEIGHT);
        let paths: Vec<(Vec<(f64, f64)>, usize)> = self
            .methods
            .iter()
            .enumerate()
            .map(|(i, (_, axes))| (payload_path(*axes, self.rope_length), i))
            .collect();
        draw_paths(&top, &paths, self.target)?;
        // Each axis holds its end after its own arrival: the total swing until the later.
        let totals: Vec<(Vec<(f64, f64)>, usize)> = self
            .methods
            .iter()
            .enumerate()
            .map(|(i, (_, [x, y]))| {
                let n = x.t.len().max(y.t.len());
                let at = |tr: &Trajectory, k: usize| tr.theta[k.min(tr.t.len() - 1)];
                let longer = if x.t.len() >= y.t.len() { x } else { y };
                let curve = (0..n)
                    .map(|k| (longer.t[k], at(x, k).hypot(at(y, k)).to_degrees()))
                    .collect();
                (curve, i)
            })
            .collect();
        let limit = self.swing_limit.to_degrees();
        draw_time_panel(
            &swing,
            "total swing [deg]",
            &totals,
            &[(limit, LIMIT_COLOR)],
            true,
        )
    }
}

/// The payload's linearized position `(x + l θ_x, y + l θ_y)` of both axes' trajectories at
/// every sample, each axis holding its end after its own arrival.
fn payload_path([x, y]: [&Trajectory; 2], rope_length: f64) -> Vec<(f64, f64)> {
    let n = x.t.len().max(y.t.len());
    let at = |tr: &Trajectory, k: usize| {
        let k = k.min(tr.t.len() - 1);
        let l = tr.rope_length.as_ref().map_or(rope_length, |l| l[k]);
        tr.x[k] + l * tr.theta[k]
    };
    (0..n).map(|k| (at(x, k), at(y, k))).collect()
}

//! Figures: SVG and PNG, with and without the jerk panel, one and three series; the format
//! by extension, and files that appear whole or not at all; the title, the target, dashed
//! series and the tick labels.

mod common;

use craneplan::io::plot::{
    image_size, plot, Figure, Series, Stroke, AXIS_HEIGHT, HEADER_HEIGHT, PANEL_HEIGHT, WIDTH,
};
use craneplan::problem::Limits;
use craneplan::{Error, Problem, Trajectory};
use std::path::Path;

const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];
const PANEL_LABELS: [&str; 5] = ["x [m]", "v [m/s]", "a [m/s^2]", "theta [deg]", "time [s]"];

/// A paper example planned with a coarse sample period (fast).
fn planned(name: &str) -> (Problem, Trajectory) {
    let problem = common::example_at(name, 0.1);
    let (_, optimal) = common::optimal(&problem);
    (problem, optimal.trajectory)
}

/// The limits of the hand-made moves: 0.1 rad, 2 m/s, 1 m/s², no jerk limit.
fn limits() -> Limits {
    Limits::new(0.1, 2.0, 1.0)
}

/// A figure of `series` under `limits`, with a title and no target.
fn figure<'a>(series: &'a [Series<'a>], limits: &'a Limits) -> Figure<'a> {
    Figure {
        title: "a test figure",
        series,
        limits,
        target: None,
        sensitivity: None,
    }
}

/// The figure of `series` for `problem`: its limits and its target.
fn problem_figure<'a>(
    title: &'a str,
    series: &'a [Series<'a>],
    problem: &'a Problem,
) -> Figure<'a> {
    Figure {
        title,
        series,
        limits: &problem.limits,
        target: problem.target.position,
        sensitivity: None,
    }
}

/// A slower hand-made move: accelerate at `a`, coast at `v`, brake, sampled every `dt`, with
/// the pendulum integrated step by step (good enough for a picture). With `jerk`, a jerk
/// column (the derivative of the acceleration) is added.
fn trapezoid(a: f64, v_max: f64, distance: f64, dt: f64, jerk: bool) -> Trajectory {
    let (g, l) = (9.8, 1.2);
    let ramp = v_max / a;
    let coast = distance / v_max - ramp;
    let end = 2.0 * ramp + coast;
    let n = (end / dt).ceil() as usize + 20;
    let mut tr = Trajectory::with_capacity(n + 1, false);
    let (mut x, mut v, mut th, mut om) = (0.0, 0.0, 0.0, 0.0);
    for k in 0..=n {
        let t = k as f64 * dt;
        let acc = if k == n {
            0.0
        } else if t < ramp {
            a
        } else if t < ramp + coast {
            0.0
        } else if t < end {
            -a
        } else {
            0.0
        };
        tr.t.push(t);
        tr.x.push(x);
        tr.v.push(v);
        tr.theta.push(th);
        tr.omega.push(om);
        tr.a.push(acc);
        let sub = 20;
        let h = dt / sub as f64;
        for _ in 0..sub {
            om += h * (-(g / l) * th - acc / l);
            th += h * om;
        }
        x += v * dt + 0.5 * acc * dt * dt;
        v += acc * dt;
    }
    if jerk {
        let mut j: Vec<f64> = tr.a.windows(2).map(|w| (w[1] - w[0]) / dt).collect();
        j.push(0.0);
        tr.jerk = Some(j);
    }
    tr
}

fn read_svg(path: &Path) -> String {
    let bytes = std::fs::read(path).unwrap();
    assert!(!bytes.is_empty(), "{} is empty", path.display());
    let text = String::from_utf8(bytes).expect("an SVG is text");
    assert!(
        text.contains("<svg"),
        "not an SVG: {}",
        &text[..text.len().min(200)]
    );
    assert!(text.trim_end().ends_with("</svg>"), "the SVG is cut short");
    text
}

/// Width and height from the PNG's IHDR chunk.
fn png_size(path: &Path) -> (u32, u32) {
    let bytes = std::fs::read(path).unwrap();
    assert!(
        bytes.len() > 33,
        "{} is too short for a PNG",
        path.display()
    );
    assert_eq!(bytes[..8], PNG_SIGNATURE, "no PNG signature");
    assert_eq!(&bytes[12..16], b"IHDR", "the first chunk is not IHDR");
    let be = |i: usize| u32::from_be_bytes(bytes[i..i + 4].try_into().unwrap());
    (be(16), be(20))
}

fn assert_labels(svg: &str, names: &[&str], jerk: bool) {
    for label in PANEL_LABELS {
        assert!(svg.contains(label), "no axis label {label:?}");
    }
    assert_eq!(
        svg.contains("jerk [m/s^3]"),
        jerk,
        "jerk panel shown: {}",
        !jerk
    );
    for name in names {
        assert!(svg.contains(name), "no legend entry {name:?}");
    }
    assert!(svg.contains("limits"), "no legend entry for the limits");
}

fn three<'a>(first: &'a Trajectory, others: &'a [Trajectory; 2]) -> Vec<Series<'a>> {
    vec![
        Series::solid("minimum-time", first),
        Series::solid("trapezoid 0.5 m/s^2", &others[0]),
        Series::solid("trapezoid 0.3 m/s^2", &others[1]),
    ]
}

#[test]
fn svg_with_one_series_and_no_jerk_panel() {
    let (problem, tr) = planned("paper-simulation");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("one.svg");
    let series = [Series::solid("minimum-time", &tr)];
    plot(&path, &problem_figure("a planned move", &series, &problem)).unwrap();
    let svg = read_svg(&path);
    assert_labels(&svg, &["minimum-time"], false);
    let (w, h) = image_size(&series, &problem.limits);
    assert_eq!(
        (w, h),
        (WIDTH, HEADER_HEIGHT + 4 * PANEL_HEIGHT + AXIS_HEIGHT)
    );
    assert!(svg.contains(&format!("width=\"{w}\"")) && svg.contains(&format!("height=\"{h}\"")));
    // Only the plot is left in the directory: no temporary file.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn svg_with_three_series_and_the_jerk_panel() {
    let (problem, tr) = planned("paper-simulation-jerk");
    let others = [
        trapezoid(0.5, 2.0, 10.0, 0.1, true),
        trapezoid(0.3, 1.5, 10.0, 0.1, true),
    ];
    let series = three(&tr, &others);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("three.svg");
    plot(&path, &problem_figure("a planned move", &series, &problem)).unwrap();
    let svg = read_svg(&path);
    assert_labels(
        &svg,
        &["minimum-time", "trapezoid 0.5 m/s^2", "trapezoid 0.3 m/s^2"],
        true,
    );
    // Each series has its own colour (as the first three of the palette, blue, red, green).
    for colour in ["#1F77B4", "#D62728", "#2CA02C"] {
        assert!(svg.to_uppercase().contains(colour), "no curve in {colour}");
    }
}

#[test]
fn the_jerk_panel_appears_for_a_jerk_limit_alone_or_a_jerk_column_alone() {
    let tr = trapezoid(0.5, 2.0, 10.0, 0.1, false);
    let with_column = trapezoid(0.5, 2.0, 10.0, 0.1, true);
    let limits = limits();
    let jerk_limits = limits.with_jerk(2.0);
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("none.svg", &tr, &limits, false),
        ("limit.svg", &tr, &jerk_limits, true),
        ("column.svg", &with_column, &limits, true),
    ];
    for (file, trajectory, limits, jerk) in cases {
        let path = dir.path().join(file);
        let series = [Series::solid("m", trajectory)];
        plot(&path, &figure(&series, limits)).unwrap();
        let svg = read_svg(&path);
        assert_eq!(svg.contains("jerk [m/s^3]"), jerk, "{file}");
        let panels = if jerk { 5 } else { 4 };
        assert_eq!(
            image_size(&series, limits).1,
            HEADER_HEIGHT + panels * PANEL_HEIGHT + AXIS_HEIGHT
        );
    }
}

#[test]
fn the_limits_are_drawn_as_dashed_lines() {
    let tr = trapezoid(0.5, 2.0, 10.0, 0.1, false);
    let limits = limits();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("limits.svg");
    let series = [Series::solid("m", &tr)];
    plot(&path, &figure(&series, &limits)).unwrap();
    let svg = read_svg(&path).to_uppercase();
    // The limit colour (grey #5A5A5A) in many short dashes: 6 lines (±v, ±a, ±theta) of a
    // dozen dashes or more each, plus the legend's swatch.
    let dashes = svg.matches("#5A5A5A").count();
    assert!(dashes > 6 * 12, "only {dashes} limit dashes");
}

#[test]
fn png_with_one_series_and_no_jerk_panel() {
    let (problem, tr) = planned("paper-simulation");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("one.png");
    let series = [Series::solid("minimum-time", &tr)];
    plot(&path, &problem_figure("a planned move", &series, &problem)).unwrap();
    assert_eq!(png_size(&path), (960, 842));
    assert_eq!(png_size(&path), image_size(&series, &problem.limits));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn png_with_three_series_and_the_jerk_panel() {
    let (problem, tr) = planned("paper-simulation-jerk");
    let others = [
        trapezoid(0.5, 2.0, 10.0, 0.1, true),
        trapezoid(0.3, 1.5, 10.0, 0.1, true),
    ];
    let series = three(&tr, &others);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("three.png");
    plot(&path, &problem_figure("a planned move", &series, &problem)).unwrap();
    assert_eq!(png_size(&path), (960, 1022));
    assert_eq!(png_size(&path), image_size(&series, &problem.limits));
    // A real picture, not a blank page: well over the size of a white 960x1022 image.
    assert!(std::fs::metadata(&path).unwrap().len() > 20_000);
}

#[test]
fn the_extension_is_case_insensitive() {
    let tr = trapezoid(0.5, 2.0, 10.0, 0.1, false);
    let limits = limits();
    let series = [Series::solid("m", &tr)];
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("UPPER.PNG");
    plot(&png, &figure(&series, &limits)).unwrap();
    assert_eq!(png_size(&png), (960, 842));
    let svg = dir.path().join("Mixed.Svg");
    plot(&svg, &figure(&series, &limits)).unwrap();
    read_svg(&svg);
}

#[test]
fn an_unknown_extension_is_an_invalid_option_and_writes_nothing() {
    let tr = trapezoid(0.5, 2.0, 10.0, 0.1, false);
    let limits = limits();
    let series = [Series::solid("m", &tr)];
    let dir = tempfile::tempdir().unwrap();
    for name in ["plot.pdf", "plot", "plot.svg.txt", "svg", "plot.jpeg"] {
        let path = dir.path().join(name);
        match plot(&path, &figure(&series, &limits)) {
            Err(Error::InvalidOption {
                option,
                value,
                rule,
            }) => {
                assert_eq!(option, "--plot");
                assert_eq!(value, path.display().to_string());
                assert_eq!(rule, "must end in .svg or .png");
            }
            other => panic!("{name}: expected InvalidOption, got {other:?}"),
        }
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn a_missing_directory_is_an_output_error_and_leaves_no_file() {
    let tr = trapezoid(0.5, 2.0, 10.0, 0.1, false);
    let limits = limits();
    let series = [Series::solid("m", &tr)];
    let dir = tempfile::tempdir().unwrap();
    for name in ["plot.svg", "plot.png"] {
        let path = dir.path().join("no/such").join(name);
        match plot(&path, &figure(&series, &limits)) {
            Err(Error::Output { path: p, .. }) => assert_eq!(p, path),
            other => panic!("{name}: expected Error::Output, got {other:?}"),
        }
        assert!(!path.exists());
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn a_plot_replaces_an_existing_file_whole() {
    let tr = trapezoid(0.5, 2.0, 10.0, 0.1, false);
    let limits = limits();
    let series = [Series::solid("m", &tr)];
    let dir = tempfile::tempdir().unwrap();
    for name in ["old.svg", "old.png"] {
        let path = dir.path().join(name);
        std::fs::write(&path, "stale contents that are not a plot").unwrap();
        plot(&path, &figure(&series, &limits)).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert!(!bytes.starts_with(b"stale"), "{name} not replaced");
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
}

#[test]
fn no_series_still_draws_the_axes_and_limits() {
    let limits = limits().with_jerk(2.0);
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("empty.svg");
    plot(&svg, &figure(&[], &limits)).unwrap();
    assert_labels(&read_svg(&svg), &[], true);
    let png = dir.path().join("empty.png");
    plot(&png, &figure(&[], &limits)).unwrap();
    assert_eq!(png_size(&png), (960, 1022));
}

// ---- The title, the target, dashed series and the tick labels ----

/// Every `<polyline>` of an SVG: its stroke colour (upper case) and its points.
fn polylines(svg: &str) -> Vec<(String, Vec<(f64, f64)>)> {
    let attribute = |element: &str, name: &str| -> Option<String> {
        let start = element.find(&format!(" {name}=\""))? + name.len() + 3;
        let end = start + element[start..].find('"')?;
        Some(element[start..end].to_string())
    };
    svg.split("<polyline")
        .skip(1)
        .map(|rest| {
            let element = &rest[..rest.find("/>").unwrap_or(rest.len())];
            let colour = attribute(element, "stroke").unwrap_or_default();
            let points = attribute(element, "points")
                .unwrap_or_default()
                .split_whitespace()
                .map(|pair| {
                    let (x, y) = pair.split_once(',').expect("x,y");
                    (x.parse().unwrap(), y.parse().unwrap())
                })
                .collect();
            (colour.to_uppercase(), points)
        })
        .collect()
}

/// The text of every `<text>` element, trimmed.
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text")
        .skip(1)
        .map(|rest| {
            let open = rest.find('>').unwrap() + 1;
            let close = rest.find("</text>").unwrap();
            rest[open..close].trim().to_string()
        })
        .collect()
}

/// The `y` of each `<text>` whose text is `label`.
fn label_heights(svg: &str, label: &str) -> Vec<f64> {
    svg.split("<text")
        .skip(1)
        .filter(|rest| {
            let open = rest.find('>').unwrap() + 1;
            let close = rest.find("</text>").unwrap();
            rest[open..close].trim() == label
        })
        .map(|rest| {
            let start = rest.find(" y=\"").unwrap() + 4;
            let end = start + rest[start..].find('"').unwrap();
            rest[start..end].parse().unwrap()
        })
        .collect()
}

fn draw_svg(dir: &Path, name: &str, figure: &Figure) -> String {
    let path = dir.join(name);
    plot(&path, figure).unwrap();
    read_svg(&path)
}

#[test]
fn the_header_holds_the_title_line_and_the_legend() {
    assert_eq!(HEADER_HEIGHT, 76);
    let tr = trapezoid(0.5, 2.0, 10.0, 0.1, false);
    let limits = limits();
    let series = [Series::solid("m", &tr)];
    assert_eq!(
        image_size(&series, &limits),
        (960, 76 + 4 * PANEL_HEIGHT + AXIS_HEIGHT)
    );
    let dir = tempfile::tempdir().unwrap();
    let title = "examples/paper-simulation.toml: minimum-time plan, arrives at 7.68 s";
    let svg = draw_svg(
        dir.path(),
        "title.svg",
        &Figure {
            title,
            series: &series,
            limits: &limits,
            target: None,
            sensitivity: None,
        },
    );
    let all = texts(&svg);
    assert_eq!(all.first().map(String::as_str), Some(title), "{all:?}");
    // Above the legend, both inside the header band.
    let title_y = label_heights(&svg, title)[0];
    let legend_y = label_heights(&svg, "m")[0];
    assert!(
        title_y < legend_y && legend_y < HEADER_HEIGHT as f64,
        "{title_y} {legend_y}"
    );
}

#[test]
fn the_target_is_a_dotted_line_on_the_x_panel() {
    let (problem, tr) = planned("paper-simulation");
    let series = [Series::solid("minimum-time plan", &tr)];
    let dir = tempfile::tempdir().unwrap();
    let with = draw_svg(
        dir.path(),
        "target.svg",
        &problem_figure("with the target", &series, &problem),
    );
    let without = draw_svg(
        dir.path(),
        "none.svg",
        &Figure {
            target: None,
            sensitivity: None,
            ..problem_figure("without", &series, &problem)
        },
    );
    // Short grey horizontal pieces inside the x panel (the first, below the header): the
    // x panel has no limit lines, so they are the target's dots.
    let x_panel = HEADER_HEIGHT as f64..(HEADER_HEIGHT + PANEL_HEIGHT) as f64;
    let dots = |svg: &str| -> Vec<(f64, f64)> {
        polylines(svg)
            .into_iter()
            .filter(|(colour, points)| {
                colour == "#5A5A5A"
                    && points.len() == 2
                    && points[0].1 == points[1].1
                    && x_panel.contains(&points[0].1)
            })
            .map(|(_, points)| (points[1].0 - points[0].0, points[0].1))
            .collect()
    };
    assert!(dots(&without).is_empty(), "{:?}", dots(&without));
    let dotted = dots(&with);
    assert!(dotted.len() > 50, "{} dots", dotted.len());
    // Dots, not dashes: no piece longer than 3 px (the limits' dashes are 9 px).
    assert!(
        dotted.iter().all(|&(length, _)| length <= 3.0),
        "{dotted:?}"
    );
    // All on one line, at the height of the tick labelled with the target, 10 m.
    let y = dotted[0].1;
    assert!(dotted.iter().all(|&(_, h)| h == y));
    let ten = label_heights(&with, "10");
    assert!(
        ten.iter().any(|&h| (h - y).abs() <= 1.0),
        "dots at y = {y}, labels 10 at {ten:?}"
    );
}

#[test]
fn a_dashed_series_is_drawn_in_dashes() {
    let (problem, tr) = planned("paper-simulation");
    let other = trapezoid(0.5, 2.0, 10.0, 0.1, false);
    let series = [
        Series::solid("plan", &tr),
        Series {
            name: "run",
            trajectory: &other,
            stroke: Stroke::Dashed,
        },
    ];
    let dir = tempfile::tempdir().unwrap();
    let svg = draw_svg(
        dir.path(),
        "dashed.svg",
        &problem_figure("dashed", &series, &problem),
    );
    let lines = polylines(&svg);
    let count = |colour: &str| lines.iter().filter(|(c, _)| c == colour).count();
    // The solid series: one line per panel and its legend swatch. The dashed one: many
    // short pieces (each dash a line of its own: plotters draws no stroke-dasharray), its
    // swatch too.
    let (solid, dashed) = (count("#1F77B4"), count("#D62728"));
    assert_eq!(solid, 4 + 1, "solid lines");
    assert!(dashed > 20 * solid, "{dashed} dashes");
    let swatch: Vec<_> = lines
        .iter()
        .filter(|(c, p)| c == "#D62728" && p.iter().all(|&(_, y)| y < HEADER_HEIGHT as f64))
        .collect();
    assert!(swatch.len() > 1, "the legend swatch is dashed: {swatch:?}");
    // Drawn solid instead, the same series is one line per panel again.
    let solid_again = [Series::solid("plan", &tr), Series::solid("run", &other)];
    let svg = draw_svg(
        dir.path(),
        "solid.svg",
        &problem_figure("solid", &solid_again, &problem),
    );
    let lines = polylines(&svg);
    assert_eq!(lines.iter().filter(|(c, _)| c == "#D62728").count(), 5);
}

#[test]
fn no_tick_label_is_a_negative_zero() {
    // Panels symmetric about zero (the limits), a flat one (a jerk panel of zeros), a swing
    // that starts at a tiny negative value, and the time axis.
    let mut tr = trapezoid(0.5, 2.0, 10.0, 0.1, true);
    tr.theta[1] = -1e-12;
    let (problem, planned) = planned("paper-simulation-jerk");
    let flat = Trajectory {
        jerk: Some(vec![0.0; tr.t.len()]),
        ..tr.clone()
    };
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, Vec<Series>, Limits); 3] = [
        ("limits.svg", vec![Series::solid("m", &tr)], limits()),
        (
            "jerk.svg",
            vec![Series::solid("plan", &planned), Series::solid("m", &tr)],
            problem.limits,
        ),
        ("flat.svg", vec![Series::solid("flat", &flat)], limits()),
    ];
    for (name, series, limits) in &cases {
        let svg = draw_svg(dir.path(), name, &figure(series, limits));
        let labels = texts(&svg);
        assert!(labels.iter().any(|l| l == "0"), "{name}: {labels:?}");
        for label in &labels {
            let negative_zero = label
                .strip_prefix('-')
                .is_some_and(|rest| rest.parse::<f64>().is_ok_and(|v| v == 0.0));
            assert!(!negative_zero, "{name}: tick label {label:?} in {labels:?}");
        }
    }
}

//! Figures: SVG and PNG, with and without the jerk panel, one and three series; the format
//! by extension, and files that appear whole or not at all.

use craneplan::io::plot::{
    image_size, plot, Series, AXIS_HEIGHT, HEADER_HEIGHT, PANEL_HEIGHT, WIDTH,
};
use craneplan::problem::Limits;
use craneplan::{Error, Problem, Trajectory};
use std::path::Path;

const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];
const PANEL_LABELS: [&str; 5] = ["x [m]", "v [m/s]", "a [m/s^2]", "theta [deg]", "time [s]"];

/// A paper example planned with a coarse sample period (fast).
fn planned(file: &str) -> (Problem, Trajectory) {
    let mut problem = craneplan::io::problem_file::load(Path::new(file)).unwrap();
    problem.planner.sample_period = 0.1;
    let plan = craneplan::plan(&problem).unwrap();
    let trajectory = plan.trajectory.expect("the paper case has a plan");
    (problem, trajectory)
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
    let mut tr = Trajectory {
        t: Vec::new(),
        x: Vec::new(),
        v: Vec::new(),
        theta: Vec::new(),
        omega: Vec::new(),
        a: Vec::new(),
        jerk: None,
    };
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
        Series {
            name: "minimum-time",
            trajectory: first,
        },
        Series {
            name: "trapezoid 0.5 m/s^2",
            trajectory: &others[0],
        },
        Series {
            name: "trapezoid 0.3 m/s^2",
            trajectory: &others[1],
        },
    ]
}

#[test]
fn svg_with_one_series_and_no_jerk_panel() {
    let (problem, tr) = planned("examples/paper-simulation.toml");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("one.svg");
    let series = [Series {
        name: "minimum-time",
        trajectory: &tr,
    }];
    plot(&path, &series, &problem.limits).unwrap();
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
    let (problem, tr) = planned("examples/paper-simulation-jerk.toml");
    let others = [
        trapezoid(0.5, 2.0, 10.0, 0.1, true),
        trapezoid(0.3, 1.5, 10.0, 0.1, true),
    ];
    let series = three(&tr, &others);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("three.svg");
    plot(&path, &series, &problem.limits).unwrap();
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
    let limits = Limits {
        swing_angle: 0.1,
        velocity: 2.0,
        acceleration: 1.0,
        jerk: None,
    };
    let jerk_limits = Limits {
        jerk: Some(2.0),
        ..limits
    };
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("none.svg", &tr, &limits, false),
        ("limit.svg", &tr, &jerk_limits, true),
        ("column.svg", &with_column, &limits, true),
    ];
    for (file, trajectory, limits, jerk) in cases {
        let path = dir.path().join(file);
        let series = [Series {
            name: "m",
            trajectory,
        }];
        plot(&path, &series, limits).unwrap();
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
    let limits = Limits {
        swing_angle: 0.1,
        velocity: 2.0,
        acceleration: 1.0,
        jerk: None,
    };
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("limits.svg");
    let series = [Series {
        name: "m",
        trajectory: &tr,
    }];
    plot(&path, &series, &limits).unwrap();
    let svg = read_svg(&path).to_uppercase();
    // The limit colour (grey #5A5A5A) in many short dashes: 6 lines (±v, ±a, ±theta) of a
    // dozen dashes or more each, plus the legend's swatch.
    let dashes = svg.matches("#5A5A5A").count();
    assert!(dashes > 6 * 12, "only {dashes} limit dashes");
}

#[test]
fn png_with_one_series_and_no_jerk_panel() {
    let (problem, tr) = planned("examples/paper-simulation.toml");
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("one.png");
    let series = [Series {
        name: "minimum-time",
        trajectory: &tr,
    }];
    plot(&path, &series, &problem.limits).unwrap();
    assert_eq!(png_size(&path), (960, 810));
    assert_eq!(png_size(&path), image_size(&series, &problem.limits));
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
}

#[test]
fn png_with_three_series_and_the_jerk_panel() {
    let (problem, tr) = planned("examples/paper-simulation-jerk.toml");
    let others = [
        trapezoid(0.5, 2.0, 10.0, 0.1, true),
        trapezoid(0.3, 1.5, 10.0, 0.1, true),
    ];
    let series = three(&tr, &others);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("three.png");
    plot(&path, &series, &problem.limits).unwrap();
    assert_eq!(png_size(&path), (960, 990));
    assert_eq!(png_size(&path), image_size(&series, &problem.limits));
    // A real picture, not a blank page: well over the size of a white 960x990 image.
    assert!(std::fs::metadata(&path).unwrap().len() > 20_000);
}

#[test]
fn the_extension_is_case_insensitive() {
    let tr = trapezoid(0.5, 2.0, 10.0, 0.1, false);
    let limits = Limits {
        swing_angle: 0.1,
        velocity: 2.0,
        acceleration: 1.0,
        jerk: None,
    };
    let series = [Series {
        name: "m",
        trajectory: &tr,
    }];
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("UPPER.PNG");
    plot(&png, &series, &limits).unwrap();
    assert_eq!(png_size(&png), (960, 810));
    let svg = dir.path().join("Mixed.Svg");
    plot(&svg, &series, &limits).unwrap();
    read_svg(&svg);
}

#[test]
fn an_unknown_extension_is_an_invalid_parameter_and_writes_nothing() {
    let tr = trapezoid(0.5, 2.0, 10.0, 0.1, false);
    let limits = Limits {
        swing_angle: 0.1,
        velocity: 2.0,
        acceleration: 1.0,
        jerk: None,
    };
    let series = [Series {
        name: "m",
        trajectory: &tr,
    }];
    let dir = tempfile::tempdir().unwrap();
    for name in ["plot.pdf", "plot", "plot.svg.txt", "svg", "plot.jpeg"] {
        let path = dir.path().join(name);
        match plot(&path, &series, &limits) {
            Err(Error::InvalidParameter { key, value, rule }) => {
                assert_eq!(key, "--plot");
                assert_eq!(value, path.display().to_string());
                assert_eq!(rule, "must end in .svg or .png");
            }
            other => panic!("{name}: expected InvalidParameter, got {other:?}"),
        }
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn a_missing_directory_is_an_output_error_and_leaves_no_file() {
    let tr = trapezoid(0.5, 2.0, 10.0, 0.1, false);
    let limits = Limits {
        swing_angle: 0.1,
        velocity: 2.0,
        acceleration: 1.0,
        jerk: None,
    };
    let series = [Series {
        name: "m",
        trajectory: &tr,
    }];
    let dir = tempfile::tempdir().unwrap();
    for name in ["plot.svg", "plot.png"] {
        let path = dir.path().join("no/such").join(name);
        match plot(&path, &series, &limits) {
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
    let limits = Limits {
        swing_angle: 0.1,
        velocity: 2.0,
        acceleration: 1.0,
        jerk: None,
    };
    let series = [Series {
        name: "m",
        trajectory: &tr,
    }];
    let dir = tempfile::tempdir().unwrap();
    for name in ["old.svg", "old.png"] {
        let path = dir.path().join(name);
        std::fs::write(&path, "stale contents that are not a plot").unwrap();
        plot(&path, &series, &limits).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        assert!(!bytes.starts_with(b"stale"), "{name} not replaced");
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
}

#[test]
fn no_series_still_draws_the_axes_and_limits() {
    let limits = Limits {
        swing_angle: 0.1,
        velocity: 2.0,
        acceleration: 1.0,
        jerk: Some(2.0),
    };
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("empty.svg");
    plot(&svg, &[], &limits).unwrap();
    assert_labels(&read_svg(&svg), &[], true);
    let png = dir.path().join("empty.png");
    plot(&png, &[], &limits).unwrap();
    assert_eq!(png_size(&png), (960, 990));
}

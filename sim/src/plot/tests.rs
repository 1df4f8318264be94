//! Tests of figure writing: files, formats, non-finite data, heatmaps.

use super::*;
use std::path::{Path, PathBuf};

/// Set to a directory to keep the test figures there for inspection.
const KEEP_VAR: &str = "WALKER_PLOT_KEEP";

/// A fresh directory under the system temp dir, unique per test and process
/// (or `$WALKER_PLOT_KEEP/TEST`, kept afterwards).
fn temp_dir(test: &str) -> PathBuf {
    if let Some(keep) = std::env::var_os(KEEP_VAR) {
        return PathBuf::from(keep).join(test);
    }
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos());
    let dir =
        std::env::temp_dir().join(format!("walker-plot-{test}-{}-{nanos}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

/// Removes a test directory unless it is being kept.
fn clean(dir: &Path) {
    if std::env::var_os(KEEP_VAR).is_none() {
        let _ = std::fs::remove_dir_all(dir);
    }
}

fn series(label: &str, x: Vec<f64>, y: Vec<f64>, style: SeriesStyle) -> Series {
    Series {
        label: label.into(),
        x,
        y,
        style,
    }
}

fn panel(title: &str, series: Vec<Series>) -> Panel {
    Panel {
        title: title.into(),
        x_label: "slope γ (rad)".into(),
        y_label: "step period T".into(),
        series,
    }
}

fn two_panel_figure(name: &str) -> Figure {
    let x: Vec<f64> = (0..20).map(|i| i as f64 * 0.001).collect();
    let y1: Vec<f64> = x.iter().map(|v| 1.0 + 30.0 * v).collect();
    let y2: Vec<f64> = x.iter().map(|v| 1.2 - 10.0 * v).collect();
    let y3: Vec<f64> = x.iter().map(|v| (100.0 * v).sin()).collect();
    Figure {
        name: name.into(),
        title: "Two panels".into(),
        chart: Chart::Panels(vec![
            panel(
                "Panel Alpha",
                vec![
                    series("stable", x.clone(), y1, SeriesStyle::Points),
                    series("unstable", x.clone(), y2, SeriesStyle::HollowPoints),
                ],
            ),
            panel(
                "Panel Beta",
                vec![series("angle", x, y3, SeriesStyle::Line)],
            ),
        ]),
    }
}

fn read(path: &Path) -> Vec<u8> {
    std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Equal up to float parsing (serde_json's default parser may be off by an ulp).
fn assert_same_figure(a: &Figure, b: &Figure) {
    let close = |p: &[f64], q: &[f64]| {
        p.len() == q.len()
            && p.iter().zip(q).all(|(u, v)| {
                (u.is_nan() && v.is_nan()) || (u - v).abs() <= 1e-15 * u.abs().max(v.abs())
            })
    };
    assert_eq!((&a.name, &a.title), (&b.name, &b.title));
    let (Chart::Panels(pa), Chart::Panels(pb)) = (&a.chart, &b.chart) else {
        panic!("expected panels");
    };
    assert_eq!(pa.len(), pb.len());
    for (p, q) in pa.iter().zip(pb) {
        assert_eq!(
            (&p.title, &p.x_label, &p.y_label),
            (&q.title, &q.x_label, &q.y_label)
        );
        assert_eq!(p.series.len(), q.series.len());
        for (s, t) in p.series.iter().zip(&q.series) {
            assert_eq!((&s.label, s.style), (&t.label, t.style));
            assert!(
                close(&s.x, &t.x) && close(&s.y, &t.y),
                "series {:?} differs",
                s.label
            );
        }
    }
}

const PNG_MAGIC: &[u8] = b"\x89PNG\r\n\x1a\n";

#[test]
fn plot_two_panels_writes_all_four_files() {
    let dir = temp_dir("two-panels");
    let fig = two_panel_figure("two");
    let written = write_figure(&fig, &dir).expect("write_figure");
    let names: Vec<_> = ["svg", "png", "csv", "json"]
        .iter()
        .map(|e| dir.join(format!("two.{e}")))
        .collect();
    assert_eq!(written.files, names);

    assert!(read(&names[1]).starts_with(PNG_MAGIC));

    let svg = String::from_utf8(read(&names[0])).expect("utf8 svg");
    assert!(svg.contains("<svg"));
    for t in ["Two panels", "Panel Alpha", "Panel Beta", "step period T"] {
        assert!(svg.contains(t), "SVG lacks text {t:?}");
    }

    let csv = String::from_utf8(read(&names[2])).expect("utf8 csv");
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("panel,series,x,y"));
    assert_eq!(lines.count(), 3 * 20);
    assert!(csv.contains("\nPanel Beta,angle,0.0,0.0\n"));

    let json = String::from_utf8(read(&names[3])).expect("utf8 json");
    let back: Figure = serde_json::from_str(&json).expect("JSON parses back");
    assert_same_figure(&back, &fig);
    clean(&dir);
}

#[test]
fn plot_nan_is_skipped_in_images_and_kept_as_nan_in_csv() {
    let dir = temp_dir("nan");
    let nan = f64::NAN;
    let fig = Figure {
        name: "nan".into(),
        title: String::new(),
        chart: Chart::Panels(vec![
            panel(
                "gaps",
                vec![
                    series(
                        "line",
                        vec![0.0, 1.0, nan, 3.0, 4.0, 5.0],
                        vec![1.0, nan, 2.0, 3.0, f64::INFINITY, 2.5],
                        SeriesStyle::Line,
                    ),
                    series(
                        "all nan",
                        vec![nan, nan],
                        vec![nan, nan],
                        SeriesStyle::Points,
                    ),
                ],
            ),
            panel(
                "nothing finite",
                vec![series("x", vec![nan], vec![nan], SeriesStyle::Line)],
            ),
            panel("no series", vec![]),
        ]),
    };
    let written = write_figure(&fig, &dir).expect("NaN must not fail");
    assert_eq!(written.files.len(), 4);
    assert!(read(&written.files[1]).starts_with(PNG_MAGIC));

    let csv = String::from_utf8(read(&written.files[2])).expect("utf8");
    assert_eq!(csv.lines().count(), 1 + 6 + 2 + 1);
    assert!(csv.contains("gaps,line,1.0,NaN\n"));
    assert!(csv.contains("gaps,line,4.0,inf\n"));
    assert!(csv.contains("gaps,all nan,NaN,NaN\n"));
    let parsed: Vec<f64> = csv
        .lines()
        .skip(1)
        .map(|l| l.rsplit(',').next().unwrap_or("").parse().expect("number"))
        .collect();
    assert!(parsed[1].is_nan());

    let json = String::from_utf8(read(&written.files[3])).expect("utf8");
    let value: serde_json::Value = serde_json::from_str(&json).expect("JSON");
    assert!(value["chart"]["Panels"][0]["series"][0]["y"][1].is_null());
    let back: Figure = serde_json::from_str(&json).expect("JSON parses back");
    let Chart::Panels(p) = back.chart else {
        panic!("not panels")
    };
    assert!(p[0].series[0].y[1].is_nan());
    clean(&dir);
}

#[test]
fn plot_heatmap_writes_its_files() {
    let dir = temp_dir("heatmap");
    let x: Vec<f64> = (0..30).map(|i| i as f64 * 0.1).collect();
    let y: Vec<f64> = (0..20).map(|i| -1.0 + i as f64 * 0.1).collect();
    let z: Vec<Vec<f64>> = y
        .iter()
        .map(|&b| {
            x.iter()
                .map(|&a| {
                    if a > 2.5 && b > 0.5 {
                        f64::NAN
                    } else {
                        (a * b).sin()
                    }
                })
                .collect()
        })
        .collect();
    let fig = Figure {
        name: "heat".into(),
        title: "Basin".into(),
        chart: Chart::Heatmap(Heatmap {
            title: "Eigenvalue magnitude".into(),
            x_label: "mass ratio".into(),
            y_label: "leg length".into(),
            z_label: "|λ| max".into(),
            x,
            y,
            z,
            contours: vec![0.5],
        }),
    };
    let written = write_figure(&fig, &dir).expect("heatmap");
    assert_eq!(written.files.len(), 4);
    assert!(read(&written.files[1]).starts_with(PNG_MAGIC));
    let svg = String::from_utf8(read(&written.files[0])).expect("utf8");
    assert!(svg.contains("Eigenvalue magnitude"));
    let csv = String::from_utf8(read(&written.files[2])).expect("utf8");
    assert_eq!(csv.lines().next(), Some("x,y,z"));
    assert_eq!(csv.lines().count(), 1 + 30 * 20);
    let back: Figure =
        serde_json::from_str(&String::from_utf8(read(&written.files[3])).expect("utf8"))
            .expect("JSON parses back");
    assert_eq!(back.name, "heat");
    clean(&dir);
}

#[test]
fn plot_bad_input_is_an_error_not_a_panic() {
    let dir = temp_dir("bad");
    let mut fig = two_panel_figure("bad/name");
    assert!(matches!(
        write_figure(&fig, &dir),
        Err(PlotError::BadName { .. })
    ));
    fig.name = "bad".into();
    if let Chart::Panels(p) = &mut fig.chart {
        p[0].series[0].y.pop();
    }
    assert!(matches!(
        write_figure(&fig, &dir),
        Err(PlotError::LengthMismatch {
            x_len: 20,
            y_len: 19,
            ..
        })
    ));
    fig.chart = Chart::Panels(vec![]);
    assert!(matches!(
        write_figure(&fig, &dir),
        Err(PlotError::Empty { .. })
    ));
    fig.chart = Chart::Heatmap(Heatmap {
        title: String::new(),
        x_label: String::new(),
        y_label: String::new(),
        z_label: String::new(),
        x: vec![0.0, 1.0],
        y: vec![0.0],
        z: vec![vec![1.0]],
        contours: vec![1.0],
    });
    assert!(matches!(
        write_figure(&fig, &dir),
        Err(PlotError::HeatmapShape { .. })
    ));
    clean(&dir);
}

#[test]
fn plot_degenerate_ranges_draw() {
    let dir = temp_dir("degenerate");
    let fig = Figure {
        name: "flat".into(),
        title: "Flat".into(),
        chart: Chart::Panels(vec![
            panel(
                "one point",
                vec![series("p", vec![2.0], vec![3.0], SeriesStyle::Points)],
            ),
            panel(
                "constant",
                vec![series(
                    "c",
                    vec![0.0, 0.0],
                    vec![0.0, 0.0],
                    SeriesStyle::Line,
                )],
            ),
            panel(
                "huge",
                vec![series(
                    "h",
                    vec![-1e308, 1e308],
                    vec![1e-300, 2e-300],
                    SeriesStyle::Line,
                )],
            ),
        ]),
    };
    write_figure(&fig, &dir).expect("degenerate ranges");
    let heat = Figure {
        name: "one-cell".into(),
        title: String::new(),
        chart: Chart::Heatmap(Heatmap {
            title: "one cell".into(),
            x_label: "a".into(),
            y_label: "b".into(),
            z_label: "c".into(),
            x: vec![1.0],
            y: vec![f64::NAN],
            z: vec![vec![f64::NAN]],
            contours: vec![],
        }),
    };
    write_figure(&heat, &dir).expect("one NaN cell");
    clean(&dir);
}

#[test]
fn plot_svg_shows_symbols_and_json_keeps_names() {
    let dir = temp_dir("symbols");
    let fig = Figure {
        name: "sym".into(),
        title: "eta = 0.2".into(),
        chart: Chart::Panels(vec![Panel {
            title: "(a) coordinates".into(),
            x_label: "time t [s]".into(),
            y_label: "theta1, theta2 [rad]".into(),
            series: vec![
                series(
                    "theta1_dot",
                    vec![0.0, 1.0],
                    vec![0.5, 2.0],
                    SeriesStyle::Line,
                ),
                Series::reference("|multiplier| = 1", 1.0, &[0.0, 1.0]),
            ],
        }]),
    };
    let written = write_figure(&fig, &dir).expect("write");
    let svg = String::from_utf8(read(&written.files[0])).expect("utf8");
    // The SVG escapes the prime as an XML entity.
    let svg = svg.replace("&apos;", "'").replace("&#39;", "'");
    for shown in ["η = 0.2", "θ₁, θ₂ [rad]", "θ₁'"] {
        assert!(svg.contains(shown), "SVG lacks {shown:?}");
    }
    let json = String::from_utf8(read(&written.files[3])).expect("utf8");
    assert!(json.contains("theta1_dot") && json.contains("\"Dashed\""));
    clean(&dir);
}

#[test]
fn plot_heatmap_contours_default_to_none() {
    let text =
        r#"{"title":"","x_label":"a","y_label":"b","z_label":"c","x":[0.0],"y":[0.0],"z":[[1.0]]}"#;
    let h: Heatmap = serde_json::from_str(text).expect("a heatmap without contours");
    assert!(h.contours.is_empty());
}

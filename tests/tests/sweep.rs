//! Sweeps (continuation, resumable points file, period-doubling detector) and the figure writers
//! of `walker reproduce --quick`.

use std::path::{Path, PathBuf};
use walker_cli::reproduce::{self, ReproduceOptions};
use walker_generated::crossed_frames::DEFAULT as CF;
use walker_sim::progress::NoProgress;
use walker_sim::sweep::{
    self, Curve, CurveResult, FailureKind, Grid, Method, PointFailure, PointOutcome, SweepOptions,
    SweepPoint,
};

/// `walker sweep MODEL --param PARAM --from A --to B --steps N --quiet`.
fn sweep_cli(
    model: &str,
    param: &str,
    [from, to, n]: [&str; 3],
) -> Result<String, walker_cli::cli::CliError> {
    walker_tests::cli::walker(&[
        "sweep", model, "--param", param, "--from", from, "--to", to, "--steps", n, "--quiet",
    ])
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("walker-sweep-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn r_curve(points: usize) -> Curve {
    Curve {
        label: "eta=0.2".into(),
        param: "r".into(),
        grid: Grid::new(0.2, 0.4, points).unwrap(),
        settings: vec![("eta".into(), 0.2), ("phi".into(), 0.3)],
    }
}

/// One curve of the crossed frames swept quietly with the default options, its points kept in
/// `file` if given.
fn sweep_one(curve: &Curve, file: Option<&Path>) -> Vec<CurveResult> {
    let opts = SweepOptions::default();
    sweep::run_curves(
        &CF,
        std::slice::from_ref(curve),
        &opts,
        file,
        &NoProgress,
        "t",
    )
    .unwrap()
}

fn close(a: Option<f64>, b: Option<f64>) -> bool {
    match (a, b) {
        (Some(x), Some(y)) => (x - y).abs() <= 1e-12 * x.abs().max(1.0),
        (None, None) => true,
        _ => false,
    }
}

fn same_point(a: &SweepPoint, b: &SweepPoint) -> bool {
    a.index == b.index
        && a.value == b.value
        && a.found() == b.found()
        && a.failure().map(|f| f.kind) == b.failure().map(|f| f.kind)
        && a.cycle().map(|c| &c.section_bits) == b.cycle().map(|c| &c.section_bits)
        && close(a.step_period(), b.step_period())
        && close(a.descriptor("alpha"), b.descriptor("alpha"))
        && close(a.speed(), b.speed())
        && close(a.max_multiplier(), b.max_multiplier())
        && a.stable() == b.stable()
}

#[test]
fn short_sweep_points_are_cycles_or_typed_failures() {
    let rs = sweep_one(&r_curve(4), None);
    let r = &rs[0];
    assert_eq!(r.points.len(), 4);
    assert_eq!(r.computed, 4);
    for p in &r.points {
        match &p.outcome {
            PointOutcome::Found(c) => {
                assert!(c.residual < 1e-10, "{p:?}");
                assert!(c.step_period > 0.0 && p.descriptor("alpha").unwrap() > 0.0);
                assert_eq!(c.stable, c.max_multiplier < 1.0);
            }
            PointOutcome::Failed(f) => assert!(!f.text.is_empty(), "{p:?}"),
        }
    }
    // The defaults' cycle (r = 0.3 is not on this grid, but nearby points all have one).
    assert!(r.points.iter().all(SweepPoint::found));
}

/// The one simulator option a curve's key leaves out, `record_every` (how often an observed run
/// records its trajectory), changes no point: a sweep's runs observe nothing. (Putting it in the
/// key would make every existing points file recompute.)
#[test]
fn a_points_key_leaves_out_only_what_no_point_depends_on() {
    let curve = r_curve(2);
    let mut fine = SweepOptions::default();
    fine.cycle.sim.record_every = 1e-5;
    let key = |o: &SweepOptions| curve.key("crossed_frames", o);
    assert_eq!(key(&fine), key(&SweepOptions::default()));
    let run = |o: &SweepOptions| {
        sweep::run_curves(&CF, std::slice::from_ref(&curve), o, None, &NoProgress, "t").unwrap()
    };
    let (a, b) = (run(&SweepOptions::default()), run(&fine));
    assert!(a[0].points.iter().all(SweepPoint::found));
    for (p, q) in a[0].points.iter().zip(&b[0].points) {
        assert!(same_point(p, q), "{p:?}\n{q:?}");
        assert_eq!(
            p.cycle().map(|c| c.max_multiplier),
            q.cycle().map(|c| c.max_multiplier)
        );
    }
}

#[test]
fn interrupted_sweep_resumes_without_recomputing() {
    let dir = temp_dir("resume");
    let file = sweep::points_path(&dir, "r");
    let curve = r_curve(3);
    let fresh = sweep_one(&curve, Some(&file));
    assert_eq!(fresh[0].computed, 3);
    let text = std::fs::read_to_string(&file).unwrap();
    assert_eq!(text.lines().count(), 3);
    let first = text.lines().next().unwrap().to_string();
    // Interrupt: keep only the first finished point.
    std::fs::write(&file, format!("{first}\n")).unwrap();
    let again = sweep_one(&curve, Some(&file));
    assert_eq!(again[0].reused, 1, "the first point is taken from the file");
    assert_eq!(again[0].computed, 2);
    let text2 = std::fs::read_to_string(&file).unwrap();
    assert_eq!(
        text2.lines().count(),
        3,
        "only the two missing points were appended"
    );
    assert_eq!(text2.lines().next().unwrap(), first, "first line unchanged");
    for (a, b) in fresh[0].points.iter().zip(&again[0].points) {
        assert!(same_point(a, b), "{a:?}\n{b:?}");
    }
    // A third run reuses everything.
    let third = sweep_one(&curve, Some(&file));
    assert_eq!((third[0].reused, third[0].computed), (3, 0));
    // A different grid does not reuse these points.
    let other = Curve {
        grid: Grid::new(0.2, 0.4, 2).unwrap(),
        ..r_curve(2)
    };
    let o = sweep_one(&other, Some(&file));
    assert_eq!(o[0].reused, 0);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn period_doubling_detector_on_synthetic_multipliers() {
    let x = [0.0, 0.1, 0.2, 0.3, 0.4, 0.5];
    // -0.8 -> -0.9 -> -1.1 (crossing between 0.1 and 0.2 at 0.15), gap, -1.2 -> -0.95 (crossing).
    let m = [
        Some(-0.8),
        Some(-0.9),
        Some(-1.1),
        None,
        Some(-1.2),
        Some(-0.95),
    ];
    let c = sweep::period_doubling(&x, &m);
    assert_eq!(c.len(), 2, "{c:?}");
    assert_eq!(c[0].between, [0.1, 0.2]);
    assert!((c[0].at - 0.15).abs() < 1e-12);
    assert_eq!(c[1].between, [0.4, 0.5]);
    assert!((c[1].at - 0.48).abs() < 1e-12);
    // No crossing: all beyond -1, or all inside.
    assert!(sweep::period_doubling(&x[..3], &[Some(-1.5), Some(-1.2), Some(-1.01)]).is_empty());
    assert!(sweep::period_doubling(&x[..2], &[Some(0.5), Some(-0.5)]).is_empty());
}

#[test]
fn bad_grids_are_errors() {
    assert!(Grid::new(0.5, 0.2, 3).is_err());
    assert!(Grid::new(0.2, 0.2, 3).is_err());
    assert!(Grid::new(0.2, 0.5, 0).is_err());
    // One point is one value: a range of one point would drop its last value.
    assert!(Grid::new(0.2, 0.5, 1).is_err());
    assert_eq!(Grid::new(0.2, 0.2, 1).unwrap().values(), vec![0.2]);
    assert!(Grid::new(f64::NAN, 0.5, 3).is_err());
    // Finite ends whose difference overflows gave NaN and inf grid values.
    assert!(Grid::new(-1e308, 1e308, 7).is_err());
    let g = Grid::new(0.05, 1.0, 20).unwrap().values();
    assert_eq!(g.len(), 20);
    assert_eq!((g[0], g[19]), (0.05, 1.0));
    assert!((g[5] - 0.3).abs() < 1e-12);
    let bad = Curve {
        param: "zz".into(),
        ..r_curve(2)
    };
    assert!(sweep::run_curves(
        &CF,
        &[bad],
        &SweepOptions::default(),
        None,
        &NoProgress,
        "t"
    )
    .is_err());
}

#[test]
fn trend_descriptions() {
    let x = [1.0, 2.0, 3.0];
    assert!(reproduce::trend(&x, &[Some(1.0), Some(2.0), Some(3.0)])
        .starts_with("monotonically increasing"));
    assert!(
        reproduce::trend(&x, &[Some(3.0), None, Some(1.0)]).starts_with("monotonically decreasing")
    );
    assert!(reproduce::trend(&x, &[Some(1.0), Some(3.0), Some(2.0)]).starts_with("not monotonic"));
}

#[test]
fn reproduce_quick_writes_every_figure_and_the_report() {
    let dir = temp_dir("reproduce");
    let o = ReproduceOptions {
        quick: true,
        progress: &NoProgress,
    };
    let report = reproduce::reproduce(&CF, &dir, &o).unwrap();
    for name in [
        "fig6_phi030",
        "fig6_phi050",
        "fig7",
        "fig9",
        "fig10",
        "fig11",
    ] {
        for ext in ["svg", "png", "csv", "json"] {
            let f = dir.join(format!("{name}.{ext}"));
            assert!(
                std::fs::metadata(&f).map(|m| m.len() > 0).unwrap_or(false),
                "{} missing",
                f.display()
            );
        }
    }
    assert!(dir.join("fig10.points.jsonl").is_file());
    let md = std::fs::read_to_string(dir.join("report.md")).unwrap();
    assert_eq!(md, report);
    for h in [
        "## Fig. 6",
        "## Fig. 7",
        "## Fig. 9",
        "## Fig. 10",
        "## Fig. 11",
    ] {
        assert!(md.contains(h), "report lacks {h}");
    }
    // The verdict table comes first; every figure has verdicts, each judged yes, partly or no.
    let (again, verdicts) = reproduce::reproduce_judged(&CF, &dir, &o).unwrap();
    assert!(again.contains("## Verdicts"));
    assert!(again.find("## Verdicts") < again.find("## Fig. 6"));
    for fig in ["fig6", "fig7", "fig9", "fig10", "fig11"] {
        assert!(
            verdicts.iter().any(|v| v.figure == fig),
            "no verdict for {fig}"
        );
    }
    let table = reproduce::plain_table(&verdicts);
    assert_eq!(table.lines().count(), verdicts.len() + 1);
    for v in &verdicts {
        assert!(
            again.contains(&format!("| {} | {} | ", v.claim, v.figure)),
            "report lacks the row of {:?}",
            v.claim
        );
        assert!(table.contains(&v.claim));
    }
    // eps(I = 0) = cos^2(2 alpha) at the default cycle's alpha, as the report states.
    assert!(md.contains("claim: eps(I=0) = cos^2(2 alpha)"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn fig9_heatmap_at_a_given_alpha() {
    let dir = temp_dir("fig9");
    let o = ReproduceOptions {
        quick: true,
        progress: &NoProgress,
    };
    let s = reproduce::fig9(&CF, &dir, &o, Some(0.3)).unwrap();
    let c2 = (0.6f64).cos().powi(2);
    assert!(s.contains(&format!("{c2:.6}")), "{s}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("fig9.json")).unwrap()).unwrap();
    let z = json["chart"]["Heatmap"]["z"].as_array().unwrap();
    assert_eq!(z.len(), 11);
    // Column I = 0: every nu gives cos^2(2 alpha).
    for row in z {
        assert!((row[0].as_f64().unwrap() - c2).abs() < 1e-12);
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Regression: points whose grid value does not survive a JSON round trip bit for bit (0.4 as
/// 0.05 + 7 * 0.05) were recomputed on every rerun; serde_json now parses floats exactly.
#[test]
fn rerun_reuses_every_point_of_an_uneven_grid() {
    use walker_sim::sweep::{self, Curve, Grid, SweepOptions};
    let dir = std::env::temp_dir().join(format!("walker-reuse-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let curve = Curve {
        label: "eta=0.2".into(),
        param: "r".into(),
        grid: Grid::new(0.05, 1.0, 20).unwrap(),
        settings: vec![("eta".into(), 0.2)],
    };
    let path = sweep::points_path(&dir, "reuse");
    let run = || {
        sweep::run_curves(
            &walker_generated::crossed_frames::DEFAULT,
            std::slice::from_ref(&curve),
            &SweepOptions::default(),
            Some(&path),
            &NoProgress,
            "reuse",
        )
        .unwrap()
    };
    let first = run();
    let again = run();
    assert_eq!(again[0].computed, 0, "every point is reused");
    assert_eq!(first[0].points, again[0].points);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A sweep's period doubling is located between its grid points, not interpolated: on a grid of
/// 0.01 rad the compass gait's flip multiplier is still one of a complex pair at 0.07, where the
/// smallest real multiplier is a structurally zero one, and the line through the two ends read
/// 0.07845 rad (an independent check found it). Bisected, it is the independent reference's
/// 0.0766356316 rad (bench/reference/compass_gait.py) to 1e-8 rad.
#[test]
fn a_coarse_sweep_locates_its_period_doubling() {
    use walker_sim::sweep::{self, Grid};
    let r = walker_tests::compass_gait_slope_sweep(Grid::new(0.05, 0.08, 4).unwrap());
    let located = sweep::locate_doublings(
        &walker_generated::compass_gait::DEFAULT,
        &r,
        &sweep::SweepOptions::default(),
    );
    assert_eq!(located.len(), 1, "{located:?}");
    let d = located[0];
    assert_eq!(d.between, [0.07, 0.08]);
    // The grid's own interpolation, from the structurally zero multiplier at 0.07.
    let values: Vec<f64> = r.points.iter().map(|p| p.value).collect();
    let min_re: Vec<Option<f64>> = r.points.iter().map(|p| p.min_real_multiplier()).collect();
    let linear = sweep::period_doubling(&values, &min_re)[0].at;
    let reference = walker_tests::reference("compass_gait.json")["first_flip"]["gamma"]
        .as_f64()
        .unwrap();
    assert!((linear - reference).abs() > 1e-3, "{linear} vs {reference}");
    assert!(d.located, "{d:?}");
    assert!(
        (d.at - reference).abs() < 1e-8,
        "located at {} rad, the reference's at {reference} rad",
        d.at
    );
}

/// Period doubling found along a real sweep, not a synthetic one: the compass gait of
/// models/compass_gait.toml loses its period-1 stability through a multiplier crossing -1
/// between 4.2 and 4.4 degrees (continued from 3 degrees in 0.2-degree steps), and a stable
/// period-2 gait exists past it. Goswami, Thuilot &
/// Espiau (INRIA RR-2996, 1996; ../shared/references.md) say "near 4.37 degrees"; where ours
/// falls is reported in docs/reproduction.md, not asserted to their digits.
#[test]
fn compass_gait_period_doubling_is_detected() {
    use walker_sim::sweep::{self, Grid};
    let deg = std::f64::consts::PI / 180.0;
    let r = walker_tests::compass_gait_slope_sweep(Grid::new(3.0 * deg, 4.6 * deg, 9).unwrap());
    let values: Vec<f64> = r.points.iter().map(|p| p.value).collect();
    let min_re: Vec<Option<f64>> = r
        .points
        .iter()
        .map(SweepPoint::min_real_multiplier)
        .collect();
    let crossings = sweep::period_doubling(&values, &min_re);
    assert_eq!(crossings.len(), 1, "{crossings:?}");
    let at = crossings[0].at / deg;
    assert!((4.2..4.4).contains(&at), "crossing at {at} degrees");
    let last = r.points.last().unwrap();
    assert_eq!(last.stable(), Some(false));
    let p2 = last.period2().expect("a period-2 check past the crossing");
    assert!(p2.cycle().is_some_and(|c| c.stable), "{p2:?}");
}

/// A non-UTF-8 byte in the points file made the sweep refuse to run, and a line cut short by a
/// kill got the next point appended onto it: damaged lines are now skipped and counted, the
/// valid points are reused, and new points start lines of their own.
#[test]
fn damaged_points_file_lines_are_skipped_and_reported() {
    let dir = temp_dir("damaged");
    let file = sweep::points_path(&dir, "r");
    let curve = r_curve(3);
    let run = || sweep_one(&curve, Some(&file));
    run();
    let text = std::fs::read_to_string(&file).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    // Line 2 gets a byte that is not UTF-8; line 3 is cut short with no newline.
    let mut bytes = format!("{}\n", lines[0]).into_bytes();
    bytes.extend_from_slice(b"\xff\xfe");
    bytes.extend_from_slice(lines[1].as_bytes());
    bytes.push(b'\n');
    bytes.extend_from_slice(&lines[2].as_bytes()[..lines[2].len() / 2]);
    std::fs::write(&file, bytes).unwrap();
    let again = run();
    assert_eq!(again[0].reused, 1, "the intact point is reused");
    assert_eq!(again[0].computed, 2);
    assert_eq!(again[0].unreadable_lines, 2);
    // A rerun now reads every appended point, each on a line of its own.
    let third = run();
    assert_eq!((third[0].reused, third[0].computed), (3, 0));
    assert_eq!(
        third[0].unreadable_lines, 2,
        "the damaged lines stay, skipped"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// A compass-gait sweep whose grid lies wholly above the model's own slope and around the period
/// doubling: the multi-start search finds no walking run there (hit-and-miss from 0.0745 on), so
/// the first point is continued from the model's own values (gamma = 3 degrees, where it walks)
/// and the rest from their neighbours; every point has a cycle, the same one a fine continuation
/// from 3 degrees gives.
#[test]
fn a_compass_gait_sweep_beyond_the_search_s_reach_is_continued_from_the_model_values() {
    use walker_sim::analysis::{self, CycleOptions};
    use walker_sim::model::Walker;
    let cg = walker_generated::compass_gait::DEFAULT;
    let curve = Curve {
        label: "compass".into(),
        param: "gamma".into(),
        grid: Grid::new(0.0750492, 0.0776672, 7).unwrap(),
        settings: vec![],
    };
    let r = sweep::run_curve(&cg, &curve, &SweepOptions::default(), None, &NoProgress).unwrap();
    for p in &r.points {
        assert!(p.found(), "gamma = {}: {:?}", p.value, p.failure());
    }
    assert_eq!(
        r.points[0].cycle().map(|c| c.method),
        Some(Method::FromModelValues)
    );
    // The same cycle from a continuation in 64 even steps of gamma, done here.
    let opts = CycleOptions::default();
    let mut w = cg.boxed();
    let mut c = analysis::cycle_at_model_values(&cg, &opts).unwrap();
    let g0 = cg.get("gamma").unwrap();
    for k in 1..=64 {
        w.set("gamma", g0 + (0.0750492 - g0) * k as f64 / 64.0)
            .unwrap();
        c = analysis::find_cycle(&*w, &c.section, &opts).unwrap();
    }
    let got = r.points[0].section().unwrap();
    let d = got
        .iter()
        .zip(c.section.iter())
        .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
    assert!(d < 1e-8, "{got:?} vs {:?}", c.section);
}

/// A failure kind's JSON name is the name tables, data files and colours use, and a simulation
/// outcome keeps its own kind name as a failure kind.
#[test]
fn failure_kinds_keep_their_names() {
    for k in FailureKind::ALL {
        let json = serde_json::to_string(&k).unwrap();
        assert_eq!(json, format!("\"{}\"", k.as_str()));
        assert_eq!(serde_json::from_str::<FailureKind>(&json).unwrap(), k);
    }
    let o = walker_sim::hybrid::Outcome::ContactViolation {
        step: 0,
        contact: "foot".into(),
        t: 0.0,
        scuff: true,
    };
    assert_eq!(FailureKind::of_outcome(&o).as_str(), o.kind());
}

/// A point is tagged by its outcome; a line of the earlier points-file shape (a `found` flag and
/// optional fields, no `outcome`) is not a point, so a sweep skips it and recomputes the point.
#[test]
fn a_point_round_trips_and_an_old_line_is_not_a_point() {
    let p = SweepPoint {
        curve: "k".into(),
        index: 3,
        value: 0.25,
        outcome: PointOutcome::Failed(PointFailure {
            kind: FailureKind::FellForward,
            text: "fell forward in step 1 at t = 0.1 s".into(),
        }),
    };
    let line = serde_json::to_string(&p).unwrap();
    assert!(line.contains("\"outcome\":\"failed\""), "{line}");
    assert!(line.contains("\"failure_kind\":\"fell_forward\""), "{line}");
    assert_eq!(serde_json::from_str::<SweepPoint>(&line).unwrap(), p);
    let old = r#"{"curve":"k","index":3,"value":0.25,"found":false,"method":null,"failure_kind":"fell_forward","failure":"x","section_bits":null,"step_period":null,"step_length":null,"speed":null,"alpha":null,"multipliers":[],"max_multiplier":null,"min_real_multiplier":null,"stable":null,"residual":null,"period2":null}"#;
    assert!(serde_json::from_str::<SweepPoint>(old).is_err());
    let old_found = r#"{"curve":"k","index":0,"value":0.25,"found":true,"method":"continuation","failure_kind":null,"failure":null,"section_bits":[1,2],"step_period":1.0,"step_length":0.5,"speed":0.5,"alpha":0.3,"multipliers":[[0.5,0.0]],"max_multiplier":0.5,"min_real_multiplier":0.5,"stable":true,"residual":1e-12,"period2":null}"#;
    assert!(serde_json::from_str::<SweepPoint>(old_found).is_err());
}

/// A points file holding lines of the earlier shape: they are counted as unreadable and their
/// points recomputed (not reused), and the file's new lines are read back on a rerun.
#[test]
fn an_old_points_file_is_recomputed_not_misread() {
    let dir = temp_dir("old-points");
    let file = dir.join("old.points.jsonl");
    let old = r#"{"curve":"k","index":0,"value":0.25,"found":true,"method":"continuation","failure_kind":null,"failure":null,"section_bits":[1,2],"step_period":1.0,"step_length":0.5,"speed":0.5,"alpha":0.3,"multipliers":[[0.5,0.0]],"max_multiplier":0.5,"min_real_multiplier":0.5,"stable":true,"residual":1e-12,"period2":null}"#;
    std::fs::write(&file, format!("{old}\n{old}\n")).unwrap();
    let store = sweep::PointsFile::<SweepPoint>::open(&file).unwrap();
    assert_eq!(store.unreadable_lines(), 2);
    assert!(store.lookup("k", 0).is_none());
    let _ = std::fs::remove_dir_all(&dir);
}

/// The library reports progress through `walker_sim::progress::Progress`; only the command line
/// (walker-cli, sim/cli) draws bars: no source file of the sim crate names indicatif.
#[test]
fn no_module_of_the_library_uses_indicatif() {
    fn walk(dir: &Path, out: &mut Vec<PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                walk(&p, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("../sim/src");
    let mut files = Vec::new();
    walk(&src, &mut files);
    assert!(files.len() > 10, "{}: {} files", src.display(), files.len());
    let users: Vec<String> = files
        .iter()
        .filter(|p| {
            let text = std::fs::read_to_string(p).unwrap();
            text.lines()
                .filter(|l| !l.trim_start().starts_with("//"))
                .any(|l| l.contains("indicatif"))
        })
        .map(|p| p.display().to_string())
        .collect();
    assert!(users.is_empty(), "indicatif in sim/src: {users:?}");
}

/// A rejected grid says what is wrong in the grid's terms (the library knows no command line);
/// `walker sweep` says it in its flags, and an atlas axis in its spec's `START:STOP:N`.
#[test]
fn grid_errors_speak_the_library_s_terms_and_each_command_its_own() {
    for (from, to, n) in [
        (0.5, 0.2, 3),
        (0.2, 0.5, 0),
        (0.2, 0.5, sweep::MAX_POINTS + 1),
    ] {
        let e = Grid::new(from, to, n).unwrap_err().to_string();
        assert!(!e.contains("--"), "{e}");
        assert!(e.contains("grid"), "{e}");
    }
    let sweep_err = |from: &str, to: &str, n: &str| {
        sweep_cli("crossed_frames", "r", [from, to, n])
            .unwrap_err()
            .to_string()
    };
    let e = sweep_err("0.5", "0.2", "3");
    assert!(e.contains("--from 0.5 must be below --to 0.2"), "{e}");
    let e = sweep_err("0.2", "0.5", "0");
    assert!(e.contains("--steps must be at least 1"), "{e}");
    let e = walker_tests::cli::walker(&[
        "atlas",
        "compass_gait",
        "--param",
        "gamma=0.09:0.02:5",
        "--param",
        "mh=8:12:3",
        "--quiet",
    ])
    .unwrap_err()
    .to_string();
    assert!(e.contains("START 0.09 must be below STOP 0.02"), "{e}");
}

/// A points file written with the ground holding (the model's bilateral contact) is not reused
/// by the same sweep with `--unilateral`: its points (cycles whose stance tip pulls before the
/// strike) are not the unilateral run's (`ground_pulls` at every point), and were reused under
/// its label before the ground mode was part of the points' key.
#[test]
fn a_points_file_of_the_other_ground_mode_is_not_reused() {
    use walker_tests::cli::{json, walker};
    let dir = temp_dir("ground_mode");
    let out = dir.to_str().unwrap();
    let run = |extra: &[&str]| {
        let mut args = vec![
            "sweep",
            "crossed_frames",
            "--param",
            "r",
            "--from",
            "0.05",
            "--to",
            "0.6",
            "--steps",
            "2",
            "--quiet",
            "--json",
        ];
        args.extend(extra);
        json(&walker(&args).unwrap())
    };
    let held = run(&["--out", out]);
    assert_eq!(held["computed"], 2);
    let pushing = run(&["--out", out, "--unilateral"]);
    assert_eq!(
        (&pushing["computed"], &pushing["reused"]),
        (&2.into(), &0.into())
    );
    let fresh = run(&["--unilateral"]);
    assert_eq!(pushing["points"], fresh["points"]);
    assert_ne!(pushing["points"], held["points"]);
    // Each mode's rerun reuses its own points.
    assert_eq!(run(&["--out", out])["reused"], 2);
    assert_eq!(run(&["--out", out, "--unilateral"])["reused"], 2);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_sweep_table_keeps_its_columns_for_large_and_small_values() {
    // g of 20000 m/s^2 (ten characters at five decimals) and slopes of 1e-4 rad (no digit at
    // five decimals): every row's `found` ends under the header's, and the small value reads
    // as itself.
    let table = |param: &str, from: &str, to: &str, n: &str| {
        sweep_cli("compass_gait", param, [from, to, n]).unwrap()
    };
    // Where the second column ends: the end of a line's second word.
    let second_end = |l: &str| {
        let start = l.len() - l.trim_start().len();
        let first = start + l[start..].find(' ').unwrap();
        let rest = &l[first..];
        let second = first + rest.len() - rest.trim_start().len();
        second + l[second..].find(' ').unwrap()
    };
    for out in [
        table("g", "9.81", "20000", "2"),
        table("gamma", "0", "0.0002", "3"),
    ] {
        let lines: Vec<&str> = out
            .lines()
            .skip(1)
            .take_while(|l| !l.starts_with("no ") && !l.starts_with('('))
            .collect();
        assert!(lines.len() >= 3, "{out}");
        assert!(
            lines.iter().all(|l| second_end(l) == second_end(lines[0])),
            "{out}"
        );
    }
    let small = table("gamma", "0", "0.0002", "3");
    assert!(
        small.contains("\n1.00000e-4 ") && small.contains("\n2.00000e-4 "),
        "{small}"
    );
}

#[test]
fn a_grid_is_read_back_through_its_checks() {
    let read = |text: &str| serde_json::from_str::<Grid>(text).map_err(|e| e.to_string());
    assert_eq!(
        read(r#"{"from":0.1,"to":0.5,"points":5}"#),
        Ok(Grid::new(0.1, 0.5, 5).unwrap())
    );
    for (text, says) in [
        (r#"{"from":0.5,"to":0.1,"points":5}"#, "must be below"),
        (r#"{"from":0.1,"to":0.5,"points":0}"#, "at least 1 point"),
        (
            r#"{"from":0.1,"to":0.5,"points":1000000}"#,
            "more than a sweep takes",
        ),
    ] {
        let e = read(text).unwrap_err();
        assert!(e.contains(says), "{text}: {e}");
    }
    // A one-point grid between two values, as shards written before it was refused hold it:
    // read as written (the value `from` alone; `to` is part of their points' key).
    let old = read(r#"{"from":0.1,"to":0.5,"points":1}"#).unwrap();
    assert_eq!((old.from, old.to, old.points), (0.1, 0.5, 1));
    assert_eq!(old.values(), vec![0.1]);
}

/// A points file edited by hand so that JSON still reads it (a step period of -5 s, a stable
/// flag the multipliers contradict) was reused as it stood: such a point is solved again, and
/// gives what it gave before the edit.
#[test]
fn an_implausible_point_read_back_is_solved_again() {
    let dir = temp_dir("implausible");
    let file = sweep::points_path(&dir, "r");
    let curve = r_curve(3);
    let run = || sweep_one(&curve, Some(&file));
    let first = run();
    let text = std::fs::read_to_string(&file).unwrap();
    let lines: Vec<String> = text.lines().map(String::from).collect();
    assert!(
        lines.iter().all(|l| l.contains("\"step_period\":")),
        "{text}"
    );
    let period = |l: &str| {
        let at = l.find("\"step_period\":").unwrap() + "\"step_period\":".len();
        l[at..].split(',').next().unwrap().to_string()
    };
    let flip = |l: &str| {
        if l.contains("\"stable\":true") {
            l.replace("\"stable\":true", "\"stable\":false")
        } else {
            l.replace("\"stable\":false", "\"stable\":true")
        }
    };
    let edited = [
        lines[0].replace(
            &format!("\"step_period\":{},", period(&lines[0])),
            "\"step_period\":-5.0,",
        ),
        flip(&lines[1]),
        lines[2].clone(),
    ];
    assert_ne!(edited[0], lines[0]);
    assert_ne!(edited[1], lines[1]);
    std::fs::write(&file, edited.join("\n") + "\n").unwrap();
    let again = run();
    assert_eq!((again[0].reused, again[0].computed), (1, 2));
    assert_eq!(again[0].points, first[0].points);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A swept value of 1e29 kg was printed as its 29 digits (99999999999999991433150857216.00000)
/// in the table and the header; values past 1e7 in their unit are printed in exponent form.
#[test]
fn a_sweep_prints_large_values_in_exponent_form() {
    let out = sweep_cli("compass_gait", "mh", ["1", "1e29", "2"]).unwrap();
    assert!(out.contains("mh from 1 to 1e29 (2 points"), "{out}");
    assert!(out.contains("1.00000e29"), "{out}");
    assert!(!out.contains("99999"), "{out}");
}

//! `walker bifurcation` on the compass gait: the located first flip against the sweep's period
//! doubling computed here on a fine grid, the period-2 branch's own flip above it, bad `--param`
//! specs as usage errors, and the resumable points file of the brute-force diagram.

use walker_cli::cli::CliError;
use walker_sim::sweep::Grid;
use walker_tests::cli::{json, walker};

const DEG: f64 = std::f64::consts::PI / 180.0;

fn temp_dir(name: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("walker-bif-test-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The sweep's period doubling (the most negative real multiplier crossing -1, interpolated
/// between grid points 1e-4 rad apart), in rad.
fn sweep_doubling() -> f64 {
    let r = walker_tests::compass_gait_slope_sweep(Grid::new(0.0760, 0.0772, 13).unwrap());
    assert_eq!(r.doublings.len(), 1, "{:?}", r.doublings);
    r.doublings[0].at
}

#[test]
fn the_compass_gait_s_first_flip_is_the_sweep_s_period_doubling() {
    let out = walker(&[
        "bifurcation",
        "compass_gait",
        "--param",
        "gamma=0.074:0.088:15",
        "--keep",
        "8",
        "--json",
        "--quiet",
    ])
    .unwrap();
    let v = json(&out);
    let flips = v["flips"].as_array().unwrap();
    assert_eq!(flips.len(), 1, "{:?}", v["flips"]);
    let flip = flips[0]["value"].as_f64().unwrap();
    let swept = sweep_doubling();
    assert!(
        (flip - swept).abs() < 0.01 * DEG,
        "flip at {} degrees, the sweep's at {} degrees",
        flip / DEG,
        swept / DEG
    );
    // The independent reference (bench/reference/compass_gait.py: continuation and a secant on
    // mu + 1 = 0 to 1e-10 rad) puts the flip at 0.0766356316 rad and the period-2 branch's at
    // 0.0857664701 rad; ours on this grid differ by about 1e-10 (docs/reproduction.md: the
    // located flips move by less than 1e-8 rad with the grid and the tolerance).
    let r = walker_tests::reference("compass_gait.json");
    let reference_flip = r["first_flip"]["gamma"].as_f64().unwrap();
    assert!(
        (flip - reference_flip).abs() < 1e-8,
        "flip at {flip} rad, the reference's at {reference_flip} rad"
    );
    // A real multiplier -1 there, the others inside the unit circle.
    let m = flips[0]["multipliers"].as_array().unwrap();
    let re = |i: usize| m[i][0].as_f64().unwrap();
    assert!((re(0) + 1.0).abs() < 1e-4, "{m:?}");
    assert!(m[1..]
        .iter()
        .all(|z| z[0].as_f64().unwrap().hypot(z[1].as_f64().unwrap()) < 1.0));
    assert!(v["folds"].as_array().unwrap().is_empty());
    // The period-1 branch: stable below the flip, unstable above.
    for p in v["branch"].as_array().unwrap() {
        let x = p["value"].as_f64().unwrap();
        if (x - flip).abs() > 1e-4 {
            assert_eq!(p["stable"].as_bool(), Some(x < flip), "{p}");
        }
    }
    // The period-2 branch starts at the flip and doubles again above it.
    let p2 = v["period2_flips"].as_array().unwrap();
    assert_eq!(p2.len(), 1, "{:?}", v["period2_flips"]);
    let p2 = p2[0]["value"].as_f64().unwrap();
    let reference_p2 = r["period2_branch"]["flip"]["gamma"].as_f64().unwrap();
    assert!(
        (p2 - reference_p2).abs() < 1e-8,
        "period-2 flip at {p2} rad, the reference's at {reference_p2} rad"
    );
    // The simulation agrees: one alpha below the flip, two between the flips.
    for p in v["diagram"].as_array().unwrap() {
        let x = p["value"].as_f64().unwrap();
        let n = p["distinct"].as_u64().unwrap();
        if x < flip - 0.001 {
            assert_eq!(n, 1, "{p}");
        } else if x > flip + 0.002 && x < p2 - 0.001 {
            assert_eq!(n, 2, "{p}");
        }
    }
}

#[test]
fn bad_param_specs_are_usage_errors() {
    for spec in [
        "gamma",
        "gamma=0.07:0.08",
        "gamma=0.07:0.08:0",
        "gamma=0.07:0.08:x",
        "gamma=nan:0.08:3",
        "gamma=0.07:inf:3",
        "gamma=0.08:0.07:3",
        "=0.07:0.08:3",
        "nope=0.07:0.08:3",
        "gamma=-1:0.08:3",
    ] {
        match walker(&["bifurcation", "compass_gait", "--param", spec, "--quiet"]) {
            Err(CliError::Usage(m)) => assert!(!m.is_empty()),
            r => panic!("--param {spec}: {r:?}"),
        }
    }
}

#[test]
fn the_diagram_s_points_file_is_reused_and_falls_are_typed() {
    let dir = temp_dir("resume");
    let d = dir.to_str().unwrap();
    // Past about 5.2 degrees the compass gait fails: those values carry the failure's kind. With
    // the ground only pushing (compass_gait declares no `[ground]`), the stance foot would have
    // to be pulled down before the walker falls forward; `--bilateral` gives the fall itself.
    let args = [
        "bifurcation",
        "compass_gait",
        "--param",
        "gamma=0.090:0.094:3",
        "--transient",
        "30",
        "--keep",
        "8",
        "--out",
        d,
        "--json",
        "--quiet",
    ];
    let first = json(&walker(&args).unwrap());
    assert_eq!(first["reused"], 0);
    let last = &first["diagram"][2];
    assert_eq!(last["failure_kind"], "ground_pulls", "{last}");
    let mut pinned = args.to_vec();
    pinned.retain(|a| *a != "--out" && *a != d);
    pinned.push("--bilateral");
    let bilateral = json(&walker(&pinned).unwrap());
    assert_eq!(bilateral["diagram"][2]["failure_kind"], "fell_forward");
    let again = json(&walker(&args).unwrap());
    assert_eq!(again["reused"], 3);
    assert_eq!(first["diagram"], again["diagram"]);
    // A run killed while writing its last value: that line is cut short, the others reused.
    let file = dir.join("compass_gait_gamma.bifurcation.jsonl");
    let text = std::fs::read_to_string(&file).unwrap();
    let cut = text.trim_end().len() - 20;
    std::fs::write(&file, &text[..cut]).unwrap();
    let resumed = json(&walker(&args).unwrap());
    assert_eq!(resumed["reused"], 2);
    assert_eq!(first["diagram"], resumed["diagram"]);
    assert_eq!(json(&walker(&args).unwrap())["reused"], 3);
    // Lines edited by hand so that JSON still reads them: a distinct count the values do not
    // have, a failed value that kept a descriptor. Both walked again, to the same diagram.
    let text = std::fs::read_to_string(&file).unwrap();
    let mut edited: Vec<String> = text.lines().map(String::from).collect();
    // The line read for a value is the last one of its index.
    let last_of = |lines: &[String], i: usize| {
        lines
            .iter()
            .rposition(|l| l.contains(&format!("\"index\":{i},")))
            .unwrap()
    };
    let (walked, failed) = (last_of(&edited, 0), last_of(&edited, 2));
    let before = (edited[walked].clone(), edited[failed].clone());
    edited[walked] = edited[walked].replace("\"distinct\":1,", "\"distinct\":7,");
    edited[failed] = edited[failed].replace("\"descriptors\":[]", "\"descriptors\":[0.1]");
    assert_ne!(edited[walked], before.0, "{text}");
    assert_ne!(edited[failed], before.1, "{text}");
    std::fs::write(&file, edited.join("\n") + "\n").unwrap();
    let checked = json(&walker(&args).unwrap());
    assert_eq!(checked["reused"], 1);
    assert_eq!(first["diagram"], checked["diagram"]);
    for ext in ["svg", "png", "csv", "json"] {
        assert!(dir
            .join(format!("compass_gait_bifurcation_gamma.{ext}"))
            .exists());
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// Garcia et al. (1998): the simplest walker's period-1 gait is stable for gamma < 0.0151, then
/// doubles, is chaotic near 0.0189 and does not walk above about 0.019. Checked to the precision
/// the paper gives its numbers with.
#[test]
fn the_simplest_walker_doubles_at_0_0151_is_chaotic_near_0_0189_and_falls_past_0_019() {
    let v = json(
        &walker(&[
            "bifurcation",
            "simplest_walker",
            "--param",
            "gamma=0.004:0.0195:63",
            "--json",
            "--quiet",
        ])
        .unwrap(),
    );
    let flip = v["flips"][0]["value"].as_f64().unwrap();
    assert!((flip - 0.0151).abs() < 5e-5, "first flip at gamma {flip}");
    let branch = v["branch"].as_array().unwrap();
    let below: Vec<_> = branch
        .iter()
        .filter(|p| p["value"].as_f64().unwrap() < flip - 1e-4)
        .collect();
    assert!(below.len() > 5, "{below:?}");
    assert!(below.iter().all(|p| p["stable"] == true), "{below:?}");
    let diagram = v["diagram"].as_array().unwrap();
    let at = |g: f64| {
        diagram
            .iter()
            .min_by(|a, b| {
                let d = |p: &serde_json::Value| (p["value"].as_f64().unwrap() - g).abs();
                d(a).total_cmp(&d(b))
            })
            .unwrap()
    };
    for g in [0.005, 0.01, 0.014] {
        assert_eq!(at(g)["distinct"], 1, "{}", at(g));
    }
    // Period doubling: two values between the flip and the period-2 branch's own flip (0.016
    // starts a block of the diagram, on the stable period-2 cycle).
    for g in [0.016, 0.017] {
        assert_eq!(at(g)["distinct"], 2, "{}", at(g));
    }
    // The grid value just below 0.0189 (0.01875): a spread of many values.
    let chaos = at(0.01875);
    assert!(chaos["distinct"].as_u64().unwrap() > 8, "{chaos}");
    let last = at(0.0195);
    assert!(last["failure_kind"].is_string(), "{last}");
}

/// The summary names the spread's grid value as the grid spells it (0.0185), not as the sum that
/// computed it (0.018500000000000003).
#[test]
fn the_summary_names_a_grid_value_as_written() {
    let out = walker(&[
        "bifurcation",
        "simplest_walker",
        "--param",
        "gamma=0.004:0.0195:63",
        "--quiet",
    ])
    .unwrap();
    assert!(out.contains("values (a spread): gamma = 0.0185\n"), "{out}");
}

/// On a coarse grid (two values, 0.07 and 0.08) the period-2 branch from the flip at 0.0766
/// leaves the range on its first step, and its flip was located on that step, at 0.0858, beyond
/// the range asked for, with a period-4 branch from it (0.091-0.101). Only what lies within the
/// range is located now.
#[test]
fn no_flip_is_reported_beyond_the_range_asked_for() {
    let v = json(
        &walker(&[
            "bifurcation",
            "compass_gait",
            "--param",
            "gamma=0.07:0.08:2",
            "--json",
            "--quiet",
        ])
        .unwrap(),
    );
    let flips: Vec<f64> = v["branches"]
        .as_array()
        .unwrap()
        .iter()
        .flat_map(|b| b["flips"].as_array().unwrap().iter())
        .map(|f| f["value"].as_f64().unwrap())
        .collect();
    assert!(!flips.is_empty(), "{v}");
    assert!(flips.iter().all(|g| (0.07..=0.08).contains(g)), "{flips:?}");
    // The period-1 flip is still there.
    assert!(flips.iter().any(|g| (g - 0.0766).abs() < 1e-3), "{flips:?}");
}

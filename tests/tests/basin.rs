//! `walker basin` on the compass gait (its stable cycle at 3 degrees): the fixed point reaches
//! the cycle, a nearby start reaches it after some steps, a far one falls; shards merge into the
//! unsharded result byte for byte, and an interrupted shard resumes.

use std::path::PathBuf;
use walker_tests::cli::{json, walker};
use walker_tests::grid::{assert_same_files, merge, run_shards, temp_dir, with_spec};

const FILES: [&str; 4] = ["csv", "json", "svg", "png"];

/// The compass gait's fixed point (theta1_dot, theta2_dot), as `walker cycle` prints it.
fn fixed_velocities() -> (f64, f64) {
    let v = json(&walker(&["cycle", "compass_gait", "--json"]).unwrap());
    let s = &v["section"];
    (
        s["theta1_dot"].as_f64().unwrap(),
        s["theta2_dot"].as_f64().unwrap(),
    )
}

#[test]
fn the_fixed_point_reaches_the_cycle_and_a_far_start_falls() {
    let (w1, w2) = fixed_velocities();
    // theta1_dot from the fixed point's own value up by 0.02 per cell to 0.5 above it.
    let a = format!("theta1_dot={w1}:{}:26", w1 + 0.5);
    let b = format!("theta2_dot={w2}:{w2}:1");
    let run = |extra: &[&str]| {
        let mut args = vec![
            "basin",
            "compass_gait",
            "--vary",
            &a,
            "--vary",
            &b,
            "--json",
            "--quiet",
        ];
        args.extend_from_slice(extra);
        json(&walker(&args).unwrap())
    };
    let v = run(&[]);
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 26);
    assert_eq!(v["fixed_point"]["theta1_dot"].as_f64(), Some(w1));
    assert_eq!(pts[0]["class"], "reached");
    assert_eq!(pts[0]["steps"], 0);
    assert_eq!(pts[1]["class"], "reached");
    assert!(pts[1]["steps"].as_u64().unwrap() > 0);
    // Half a rad/s faster, the stance foot would have to be pulled down (compass_gait declares
    // no `[ground]`: the ground only pushes); held with --bilateral, the walker falls instead.
    assert_eq!(pts[25]["class"], "ground_pulls");
    let pinned = run(&["--bilateral"]);
    let far = pinned["points"][25]["class"].as_str().unwrap();
    assert!(far.starts_with("fell"), "{far}");
    // Which ground each was walked on is in its data (it was only in the resume key).
    assert_eq!(
        (&v["unilateral"], &pinned["unilateral"]),
        (&true.into(), &false.into())
    );
    // The compass gait's cycle is stable, and said so.
    assert_eq!(v["fixed_point_stable"], true);
    assert!(v["fixed_point_max_multiplier"].as_f64().unwrap() < 1.0);
}

/// The basin of an unstable cycle (the paper's Fig. 7 gait, largest |multiplier| 1.68) is
/// empty: the map said nothing of the fixed point's stability, in text or JSON.
#[test]
fn the_basin_of_an_unstable_cycle_says_it_is_unstable() {
    let grid = [
        "basin",
        "crossed_frames",
        "--vary",
        "theta1_dot=2:2.5:2",
        "--vary",
        "theta2_dot=2.8:3.2:2",
        "--quiet",
    ];
    let text = walker(&grid).unwrap();
    assert!(
        text.contains("the fixed point is unstable (largest |multiplier| 1.68"),
        "{text}"
    );
    let v = json(&walker(&[&grid[..], &["--json"]].concat()).unwrap());
    assert_eq!(v["fixed_point_stable"], false);
    let mu = v["fixed_point_max_multiplier"].as_f64().unwrap();
    assert!((mu - 1.6844).abs() < 1e-3, "{mu}");
    assert!(v["points"]
        .as_array()
        .unwrap()
        .iter()
        .all(|p| p["class"] != "reached"));
}

const GRID: [&str; 6] = [
    "basin",
    "compass_gait",
    "--vary",
    "theta1_dot=0.8:1.4:6",
    "--vary",
    "theta2_dot=-0.2:1.0:4",
];
const STEM: &str = "compass_gait_basin_theta1_dot_theta2_dot";

#[test]
fn sharded_basin_merges_into_the_unsharded_one_and_resumes() {
    let whole = temp_dir("basin-whole");
    let mut a = GRID.to_vec();
    a.extend(["--out", whole.to_str().unwrap(), "--quiet"]);
    let said = walker(&a).unwrap();
    assert!(said.contains("reached"), "{said}");
    // Both axis labels carry the unit of the model file's coordinates (rad, per second for a
    // rate): the command reads it and hands it to the library's figure, which knows no file.
    let svg = std::fs::read_to_string(whole.join(format!("{STEM}.svg"))).unwrap();
    assert_eq!(svg.matches("heel strike [rad/s]").count(), 2, "{STEM}.svg");
    let dir = temp_dir("basin-shards");
    let files = run_shards(&GRID, &dir, 3);
    let out = temp_dir("basin-merged");
    merge(&out, &files).unwrap();
    assert_same_files(&whole, &out, STEM, &FILES);
    let e = merge(&out, &files[1..]).unwrap_err().to_string();
    assert!(e.contains("missing"), "{e}");
    // Headers edited alike to one axis, or to a component on both: refused, not indexed.
    let edited = temp_dir("basin-edited");
    let one = with_spec(&files, &edited, "one", |spec| {
        spec["axes"].as_array_mut().unwrap().pop();
    });
    let e = merge(&out, &one).unwrap_err().to_string();
    assert!(
        e.contains("the grid has 1 axis; this kind of grid has 2"),
        "{e}"
    );
    let twice = with_spec(&files, &edited, "twice", |spec| {
        let first = spec["axes"][0].clone();
        spec["axes"][1] = first;
    });
    let e = merge(&out, &twice).unwrap_err().to_string();
    assert!(
        e.contains("the grid varies `theta1_dot` on two axes"),
        "{e}"
    );

    // Shard 0 of 3 owns rows 0 and 3 (12 starts); cut it to its header and 4 points.
    let path: PathBuf = files[0].clone();
    let text = std::fs::read_to_string(&path).unwrap();
    let kept: Vec<&str> = text.lines().take(5).collect();
    std::fs::write(&path, kept.join("\n") + "\n").unwrap();
    let mut r = GRID.to_vec();
    r.extend([
        "--out",
        dir.to_str().unwrap(),
        "--quiet",
        "--shard",
        "0/3",
        "--json",
    ]);
    let again = json(&walker(&r).unwrap());
    assert_eq!(again["computed"], 8);
    assert_eq!(again["reused"], 4);
    let out2 = temp_dir("basin-merged-again");
    merge(&out2, &files).unwrap();
    assert_same_files(&whole, &out2, STEM, &FILES);

    // A point line with a class no run writes (edited, or from another program) is not read:
    // the rerun computes that start again, and the merge is the unsharded run's once more.
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let class = |l: &str| {
        l.split("\"class\":\"")
            .nth(1)
            .map(|r| r.split('"').next().unwrap().to_string())
    };
    let was = class(&lines[1]).expect("a point line");
    lines[1] = lines[1].replace(&format!("\"class\":\"{was}\""), "\"class\":\"flying\"");
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    let third = json(&walker(&r).unwrap());
    assert_eq!(
        (&third["computed"], &third["reused"]),
        (&1.into(), &11.into())
    );
    let out3 = temp_dir("basin-merged-third");
    merge(&out3, &files).unwrap();
    assert_same_files(&whole, &out3, STEM, &FILES);

    // A known class with a step count no run of this budget gives (the file's last point,
    // edited by hand) is not read either: walked again, and the merge is once more the
    // unsharded run's.
    let text = std::fs::read_to_string(&path).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let at = lines
        .iter()
        .rposition(|l| l.contains("\"class\":"))
        .expect("a point line");
    let steps = lines[at].split("\"steps\":").nth(1).unwrap();
    let steps: String = steps.chars().take_while(char::is_ascii_digit).collect();
    lines[at] = lines[at].replace(&format!("\"steps\":{steps}"), "\"steps\":1000000");
    std::fs::write(&path, lines.join("\n") + "\n").unwrap();
    let fourth = json(&walker(&r).unwrap());
    assert_eq!(
        (&fourth["computed"], &fourth["reused"]),
        (&1.into(), &11.into())
    );
    let out4 = temp_dir("basin-merged-fourth");
    merge(&out4, &files).unwrap();
    assert_same_files(&whole, &out4, STEM, &FILES);
}

#[test]
fn bad_basin_arguments_are_errors() {
    for args in [
        &["basin", "compass_gait", "--vary", "theta1_dot=0.8:1.4:6"][..],
        &[
            "basin",
            "compass_gait",
            "--vary",
            "nope=0:1:2",
            "--vary",
            "theta2_dot=0:1:2",
        ],
        &[
            "basin",
            "compass_gait",
            "--vary",
            "theta1_dot=0.8:1.4:6",
            "--vary",
            "theta2_dot=0:1:2",
            "--steps",
            "0",
        ],
    ] {
        assert!(walker(args).is_err(), "{args:?}");
    }
}

//! `walker atlas`, its shards and `walker merge`: sharded equals unsharded byte for byte, an
//! interrupted shard resumes, merge refuses missing, duplicate, foreign and incomplete shards.
//! The grids are small compass-gait grids (each point a cycle solve of milliseconds).

use std::path::PathBuf;
use walker_sim::grid::shard::Shard;
use walker_tests::cli::{json, walker};
use walker_tests::grid::{
    assert_same_files, edit_header, edited_copies, merge, run_shards, temp_dir, with_spec,
};
use walker_tests::TempDir;

const GRID: [&str; 6] = [
    "atlas",
    "compass_gait",
    "--param",
    "gamma=0.02:0.09:5",
    "--param",
    "mh=8:12:3",
];
const STEM: &str = "compass_gait_atlas_gamma_mh";
const FILES: [&str; 4] = ["csv", "json", "svg", "png"];

fn unsharded(args: &[&str], name: &str) -> TempDir {
    let d = temp_dir(name);
    let mut a = args.to_vec();
    a.extend(["--out", d.to_str().unwrap(), "--quiet"]);
    walker(&a).unwrap();
    d
}

#[test]
fn sharded_and_merged_equals_unsharded() {
    let whole = unsharded(&GRID, "atlas-whole");
    for n in [2, 3] {
        let dir = temp_dir(&format!("atlas-shards-{n}"));
        let files = run_shards(&GRID, &dir, n);
        let out = temp_dir(&format!("atlas-merged-{n}"));
        let said = merge(&out, &files).unwrap();
        assert!(said.contains("merged"), "{said}");
        assert_same_files(&whole, &out, STEM, &FILES);
        assert!(out.join(format!("{STEM}.points.jsonl")).exists());
    }
    // The data: every grid point, in grid order, each typed.
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(whole.join(format!("{STEM}.json"))).unwrap())
            .unwrap();
    let pts = v["points"].as_array().unwrap();
    assert_eq!(pts.len(), 15);
    assert_eq!(pts[1]["index"], serde_json::json!([1, 0]));
    assert!(pts.iter().all(
        |p| ["stable", "unstable"].contains(&p["kind"].as_str().unwrap())
            || !p["found"].as_bool().unwrap()
    ));
}

/// A merge into a folder whose points file holds another run's finished work (an unsharded
/// grid of the same name) adds the merged records after it: that run is still resumed from the
/// file (the merge replaced it, and a rerun computed every point again); merging twice adds
/// nothing.
#[test]
fn a_merge_keeps_the_finished_work_already_in_out() {
    let other = [
        "atlas",
        "compass_gait",
        "--param",
        "gamma=0.03:0.08:4",
        "--param",
        "mh=8:12:3",
    ];
    let out = unsharded(&other, "atlas-merge-keeps");
    let points = out.join(format!("{STEM}.points.jsonl"));
    let lines = |p: &std::path::Path| std::fs::read_to_string(p).unwrap().lines().count();
    let before = lines(&points);
    assert_eq!(before, 12);
    let shards = temp_dir("atlas-merge-keeps-shards");
    let files = run_shards(&GRID, &shards, 2);
    merge(&out, &files).unwrap();
    assert_eq!(lines(&points), before + 15);
    merge(&out, &files).unwrap();
    assert_eq!(lines(&points), before + 15, "merging again adds nothing");
    // Both grids are finished work in the file.
    for grid in [&other, &GRID] {
        let mut a = grid.to_vec();
        a.extend(["--out", out.to_str().unwrap(), "--quiet", "--json"]);
        let v = json(&walker(&a).unwrap());
        assert_eq!(v["computed"], 0, "{grid:?}");
    }
}

#[test]
fn three_axes_shard_and_merge() {
    let mut args = GRID.to_vec();
    args[3] = "gamma=0.03:0.06:3";
    args.extend(["--param", "a=0.45:0.5:2"]);
    let whole = unsharded(&args, "atlas3-whole");
    let dir = temp_dir("atlas3-shards");
    let files = run_shards(&args, &dir, 4);
    let out = temp_dir("atlas3-merged");
    merge(&out, &files).unwrap();
    assert_same_files(&whole, &out, "compass_gait_atlas_gamma_mh_a", &FILES);
}

#[test]
fn an_interrupted_shard_resumes_from_its_finished_lines() {
    let dir = temp_dir("atlas-resume");
    let out = dir.to_str().unwrap();
    let mut a = GRID.to_vec();
    a.extend(["--out", out, "--quiet", "--shard", "0/2", "--json"]);
    let first = json(&walker(&a).unwrap());
    // Shard 0 of 2 owns lines 0 and 2 (mh = 8 and 12): 10 points.
    assert_eq!(first["computed"], 10);
    let path = PathBuf::from(first["shard_file"].as_str().unwrap());
    let full = std::fs::read_to_string(&path).unwrap();
    // Keep the header and the points of one line (as if killed after it).
    let mut lines = full.lines();
    let header = lines.next().unwrap();
    let key = |l: &str| json(l)["curve"].as_str().unwrap().to_string();
    let points: Vec<&str> = lines.collect();
    let one = key(points[0]);
    let kept: Vec<&str> = points.iter().copied().filter(|l| key(l) == one).collect();
    assert_eq!(kept.len(), 5);
    std::fs::write(&path, format!("{header}\n{}\n", kept.join("\n"))).unwrap();
    let again = json(&walker(&a).unwrap());
    assert_eq!(again["computed"], 5);
    assert_eq!(again["reused"], 5);
    // The resumed shard merges into the unsharded result.
    let mut b = GRID.to_vec();
    b.extend(["--out", out, "--quiet", "--shard", "1/2"]);
    walker(&b).unwrap();
    let shard1 = dir.join(format!("{STEM}.shard-1-of-2.jsonl"));
    let merged = temp_dir("atlas-resume-merged");
    merge(&merged, &[path, shard1]).unwrap();
    let whole = unsharded(&GRID, "atlas-resume-whole");
    assert_same_files(&whole, &merged, STEM, &FILES);
}

#[test]
fn merge_rejects_missing_duplicate_foreign_and_incomplete_shards() {
    let dir = temp_dir("atlas-reject");
    let files = run_shards(&GRID, &dir, 3);
    let out = temp_dir("atlas-reject-out");
    let err = |fs: &[PathBuf]| merge(&out, fs).unwrap_err().to_string();

    let e = err(&files[..2]);
    assert!(e.contains("shard(s) 2 of 3 missing"), "{e}");
    let e = err(&[files[0].clone(), files[1].clone(), files[1].clone()]);
    assert!(e.contains("shard 1 of 3 given twice"), "{e}");

    // Another spec: shard 2 computed over another grid.
    let other = temp_dir("atlas-reject-other");
    let o = other.join("s2.jsonl");
    std::fs::copy(&files[2], &o).unwrap();
    edit_header(&o, "\"points\":5", "\"points\":6");
    let e = err(&[files[0].clone(), files[1].clone(), o.clone()]);
    assert!(e.contains("foreign") && e.contains("spec"), "{e}");

    // Another model hash on one shard: foreign; on all of them: not the compiled model.
    std::fs::copy(&files[2], &o).unwrap();
    let hash = json(std::fs::read_to_string(&o).unwrap().lines().next().unwrap())["model_hash"]
        .as_str()
        .unwrap()
        .to_string();
    edit_header(&o, &hash, "0123456789abcdef");
    let e = err(&[files[0].clone(), files[1].clone(), o.clone()]);
    assert!(e.contains("foreign") && e.contains("model hash"), "{e}");
    let all = edited_copies(&files, &other, "h", |p| {
        edit_header(p, &hash, "0123456789abcdef")
    });
    let e = err(&all);
    assert!(e.contains("the model file changed"), "{e}");

    // A point lost from shard 1: the merge names the incomplete line and its shard.
    let cut = other.join("s1.jsonl");
    let text = std::fs::read_to_string(&files[1]).unwrap();
    let kept: Vec<&str> = text.lines().take(text.lines().count() - 1).collect();
    std::fs::write(&cut, kept.join("\n") + "\n").unwrap();
    let e = err(&[files[0].clone(), cut.clone(), files[2].clone()]);
    assert!(
        e.contains("incomplete") && e.contains("shard 1 of 3"),
        "{e}"
    );
    assert!(!e.contains("not a point of this run"), "{e}");
    // A point line edited so that it is no point: the merge says so, and which line, where it
    // said only that the shard was unfinished.
    let lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut edited_lines = lines.clone();
    edited_lines[2] = edited_lines[2].replacen("\"index\":", "\"index\":\"x\",\"was\":", 1);
    assert_ne!(edited_lines[2], lines[2]);
    std::fs::write(&cut, edited_lines.join("\n") + "\n").unwrap();
    let e = err(&[files[0].clone(), cut.clone(), files[2].clone()]);
    assert!(
        e.contains("shard 1 of 3")
            && e.contains(
                "1 of its point lines is not a point of this run, the first line 2 after its header, blank lines not counted ("
            )
            && e.contains("edited or cut short"),
        "{e}"
    );
    // The last point cut short in a character (not UTF-8): counted too, where it was dropped
    // without a word.
    let mut bytes = lines[..lines.len() - 1].join("\n").into_bytes();
    bytes.extend_from_slice(b"\n{\"curve\":\"\xc3\n");
    std::fs::write(&cut, bytes).unwrap();
    let e = err(&[files[0].clone(), cut, files[2].clone()]);
    assert!(
        e.contains("incomplete") && e.contains("; 1 of its lines is not UTF-8 text"),
        "{e}"
    );

    // Headers edited alike to a grid no run would take: refused before anything is allocated,
    // an axis of more points than a sweep takes and a product of axes above the grid cap.
    let edited = |from: &str, to: &str, tag: &str| {
        edited_copies(&files, &other, tag, |p| edit_header(p, from, to))
    };
    let e = err(&edited("\"points\":5", "\"points\":1000000000000", "axis"));
    assert!(
        e.contains("spec is unreadable") && e.contains("more than a sweep takes"),
        "{e}"
    );
    let both: Vec<PathBuf> = edited("\"points\":5", "\"points\":100000", "grid");
    for p in &both {
        edit_header(p, "\"points\":3", "\"points\":100000");
    }
    let e = err(&both);
    assert!(
        e.contains("100000 x 100000 points is more than a run takes"),
        "{e}"
    );

    // Axes no atlas has, alike in every header: none, a name twice, four.
    let axes = |edit: fn(&mut Vec<serde_json::Value>), tag: &str| {
        let shards = with_spec(&files, &other, tag, |spec| {
            edit(spec["axes"].as_array_mut().unwrap())
        });
        err(&shards)
    };
    let e = axes(|a| a.clear(), "none");
    assert!(
        e.contains("the grid has 0 axes; this kind of grid has 2 to 3"),
        "{e}"
    );
    let e = axes(|a| a.push(a[1].clone()), "twice");
    assert!(e.contains("the grid varies `mh` on two axes"), "{e}");
    let e = axes(
        |a| {
            for name in ["m", "a"] {
                let mut x = a[1].clone();
                x["name"] = name.into();
                a.push(x);
            }
        },
        "four",
    );
    assert!(e.contains("the grid has 4 axes"), "{e}");

    // Not a shard file at all.
    let junk = other.join("junk.jsonl");
    std::fs::write(&junk, "hello\n").unwrap();
    let e = err(&[junk]);
    assert!(e.contains("not a shard file"), "{e}");
}

#[test]
fn a_shard_refuses_to_resume_another_run_s_file_and_needs_out() {
    let dir = temp_dir("atlas-foreign-resume");
    let files = run_shards(&GRID, &dir, 2);
    edit_header(&files[0], "\"points\":5", "\"points\":6");
    let mut a = GRID.to_vec();
    a.extend(["--out", dir.to_str().unwrap(), "--quiet", "--shard", "0/2"]);
    let e = walker(&a).unwrap_err().to_string();
    assert!(e.contains("another run"), "{e}");

    let mut b = GRID.to_vec();
    b.extend(["--shard", "0/2"]);
    let e = walker(&b).unwrap_err().to_string();
    assert!(e.contains("--out"), "{e}");
    for bad in ["2/2", "x", "1/0"] {
        let mut c = GRID.to_vec();
        c.extend(["--out", "/nonexistent", "--shard", bad]);
        assert!(walker(&c).is_err(), "--shard {bad}");
    }
    for axes in [
        &["atlas", "compass_gait", "--param", "gamma=0.02:0.09:5"][..],
        &[
            "atlas",
            "compass_gait",
            "--param",
            "gamma=0.02:0.09",
            "--param",
            "mh=8:12:3",
        ],
        &[
            "atlas",
            "compass_gait",
            "--param",
            "gamma=0.02:0.09:5",
            "--param",
            "gamma=0.02:0.09:5",
        ],
        &[
            "atlas",
            "compass_gait",
            "--param",
            "nope=0:1:2",
            "--param",
            "mh=8:12:3",
        ],
    ] {
        assert!(walker(axes).is_err(), "{axes:?}");
    }
    // Each axis within its limit, their product not: refused before anything is allocated (this
    // grid of 10^15 points aborted on a 960 GB allocation), for an atlas and a basin alike.
    for grid in [
        &[
            "atlas",
            "compass_gait",
            "--param",
            "gamma=0.07:0.08:100000",
            "--param",
            "m=1:5:100000",
            "--param",
            "mh=5:10:100000",
        ][..],
        &[
            "basin",
            "compass_gait",
            "--vary",
            "theta1_dot=0.6:1.6:1001",
            "--vary",
            "theta2_dot=0:1:1000",
        ],
    ] {
        let e = walker(grid).unwrap_err().to_string();
        assert!(e.contains("at most 1000000 in all"), "{grid:?}: {e}");
    }
}

#[test]
fn slurm_array_environment_names_the_shard() {
    let env = |vars: &'static [(&'static str, &'static str)]| {
        move |n: &str| {
            vars.iter()
                .find(|(k, _)| *k == n)
                .map(|(_, v)| v.to_string())
        }
    };
    assert_eq!(
        Shard::from_env(env(&[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "4")
        ])),
        Ok(Some(Shard { index: 3, count: 4 }))
    );
    assert_eq!(
        Shard::from_env(env(&[
            ("SLURM_ARRAY_TASK_ID", "7"),
            ("SLURM_ARRAY_TASK_MIN", "5"),
            ("SLURM_ARRAY_TASK_MAX", "8")
        ])),
        Ok(Some(Shard { index: 2, count: 4 }))
    );
    assert!(Shard::from_env(env(&[("SLURM_ARRAY_TASK_ID", "3")])).is_err());
    assert!(Shard::from_env(env(&[
        ("SLURM_ARRAY_TASK_ID", "three"),
        ("SLURM_ARRAY_TASK_COUNT", "4")
    ]))
    .is_err());
}

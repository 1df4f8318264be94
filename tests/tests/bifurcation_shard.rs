//! `walker bifurcation --shard I/N` and `walker merge`: the diagram's blocks computed in 2 or 3
//! shards merge into the unsharded run's files byte for byte, an interrupted shard resumes, and
//! merge refuses missing, foreign and incomplete shards.

use std::path::{Path, PathBuf};
use walker_tests::cli::{json, walker};
use walker_tests::grid::{assert_same_files, edit_header, merge, run_shards, temp_dir};
use walker_tests::TempDir;

/// 15 values in blocks of 4 (4 blocks, the last of 3), across the compass gait's first flip (at
/// 0.0766): the last block starts on the period-2 branch.
const GRID: [&str; 10] = [
    "bifurcation",
    "compass_gait",
    "--param",
    "gamma=0.070:0.080:15",
    "--block",
    "4",
    "--transient",
    "30",
    "--keep",
    "8",
];
const FIGURE: &str = "compass_gait_bifurcation_gamma";
const FILES: [&str; 4] = ["csv", "json", "svg", "png"];
const POINTS: &str = "compass_gait_gamma.bifurcation";

fn unsharded(name: &str) -> TempDir {
    let dir = temp_dir(name);
    let mut a = GRID.to_vec();
    a.extend(["--out", dir.to_str().unwrap(), "--quiet", "--json"]);
    let v = json(&walker(&a).unwrap());
    // The last block's first value (0.0786) starts on the stable period-2 cycle.
    assert_eq!(v["diagram"][12]["distinct"], 2, "{}", v["diagram"][12]);
    dir
}

fn assert_same_run(a: &Path, b: &Path) {
    assert_same_files(a, b, FIGURE, &FILES);
    assert_same_files(a, b, POINTS, &["jsonl"]);
}

#[test]
fn sharded_and_merged_equals_unsharded() {
    let whole = unsharded("bif-whole");
    for n in [2, 3] {
        let dir = temp_dir(&format!("bif-shards-{n}"));
        let files = run_shards(&GRID, &dir, n);
        let out = temp_dir(&format!("bif-merged-{n}"));
        let said = merge(&out, &files).unwrap();
        assert!(said.contains("bifurcation"), "{said}");
        assert_same_run(&whole, &out);
    }
}

#[test]
fn an_interrupted_shard_resumes_from_its_finished_lines() {
    let dir = temp_dir("bif-resume");
    let out = dir.to_str().unwrap();
    let mut a = GRID.to_vec();
    a.extend(["--out", out, "--quiet", "--shard", "0/2", "--json"]);
    let first = json(&walker(&a).unwrap());
    // Shard 0 of 2 owns blocks 0 and 2: values 0..4 and 8..12.
    assert_eq!(first["units"], 2);
    assert_eq!(first["computed"], 8);
    assert_eq!(first["reused"], 0);
    let path = PathBuf::from(first["shard_file"].as_str().unwrap());
    // Killed while writing its last value: that line is cut short, the others are kept.
    let text = std::fs::read_to_string(&path).unwrap();
    let cut = text.trim_end().len() - 20;
    std::fs::write(&path, &text[..cut]).unwrap();
    let resumed = json(&walker(&a).unwrap());
    assert_eq!(resumed["computed"], 1);
    assert_eq!(resumed["reused"], 7);
    let again = json(&walker(&a).unwrap());
    assert_eq!(
        (again["computed"].clone(), again["reused"].clone()),
        (0.into(), 8.into())
    );
    let mut b = GRID.to_vec();
    b.extend(["--out", out, "--quiet", "--shard", "1/2"]);
    let shard1 = PathBuf::from(walker(&b).unwrap().trim());
    let merged = temp_dir("bif-resume-merged");
    merge(&merged, &[path, shard1]).unwrap();
    let whole = unsharded("bif-resume-whole");
    assert_same_run(&whole, &merged);
}

#[test]
fn merge_rejects_missing_foreign_and_incomplete_shards() {
    let dir = temp_dir("bif-reject");
    let files = run_shards(&GRID, &dir, 3);
    let out = temp_dir("bif-reject-out");
    let err = |fs: &[PathBuf]| merge(&out, fs).unwrap_err().to_string();
    let e = err(&files[..2]);
    assert!(e.contains("shard(s) 2 of 3 missing"), "{e}");
    // Shard 2 of another run (another transient): foreign.
    let foreign = dir.join("foreign.jsonl");
    std::fs::copy(&files[2], &foreign).unwrap();
    edit_header(&foreign, "\"transient\":30", "\"transient\":31");
    let e = err(&[files[0].clone(), files[1].clone(), foreign]);
    assert!(e.contains("foreign") && e.contains("spec"), "{e}");
    // An atlas shard among bifurcation shards: foreign too.
    let atlas = dir.join("atlas.jsonl");
    std::fs::copy(&files[1], &atlas).unwrap();
    edit_header(&atlas, "\"kind\":\"bifurcation\"", "\"kind\":\"atlas\"");
    let e = err(&[files[0].clone(), atlas, files[2].clone()]);
    assert!(e.contains("foreign") && e.contains("kind"), "{e}");
    // A value lost from shard 1 (which owns block 1, values 4..8): that block is incomplete.
    let text = std::fs::read_to_string(&files[1]).unwrap();
    let kept: Vec<&str> = text
        .lines()
        .filter(|l| !l.contains("\"index\":5,"))
        .collect();
    assert_eq!(kept.len() + 1, text.lines().count());
    std::fs::write(&files[1], kept.join("\n") + "\n").unwrap();
    let e = err(&files);
    assert!(
        e.contains("block 1") && e.contains("incomplete") && e.contains("shard 1 of 3"),
        "{e}"
    );
    assert!(!out.join(format!("{FIGURE}.svg")).exists());
}

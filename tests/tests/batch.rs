//! `walker batch` and the batch core: many starts give, each, what `walker simulate` gives that
//! start alone (bit for bit, whatever the thread count); a hostile starts file is refused whole,
//! naming the line; `--rtol/--atol` are checked on every command that simulates.

use serde_json::Value;
use std::sync::atomic::{AtomicU64, Ordering};
use walker_cli::cli::CliError;
use walker_sim::batch;
use walker_sim::hybrid::Options;
use walker_sim::model::{State, Walker};
use walker_sim::progress::{NoProgress, Progress};
use walker_tests::alloc_count;
use walker_tests::cli::{cycle_section, json, walker, NAMES};
use walker_tests::{TempDir, TempFile};

#[global_allocator]
static GLOBAL: alloc_count::Counting = alloc_count::Counting;

/// Starts of crossed_frames: on the limit cycle, a push far too weak to pass mid-stance (falls
/// back), and the cycle's posture with 5 % more speed.
fn starts() -> Vec<[f64; 4]> {
    let c = cycle_section();
    vec![
        c,
        [-0.36, -1.2, 0.1, 0.1],
        [c[0], c[1], 1.05 * c[2], 1.05 * c[3]],
    ]
}

/// A temporary file with `text`, unique per test (removed when dropped).
fn file(name: &str, text: &str) -> TempFile {
    TempFile::new(name, text.as_bytes())
}

/// CSV of `rows` with the columns in the order `order` (indices into NAMES); numbers written
/// with Rust's shortest round-trip formatting.
fn csv(order: [usize; 4], rows: &[[f64; 4]]) -> String {
    let mut s = order.map(|i| NAMES[i]).join(",") + "\n";
    for r in rows {
        s += &order.map(|i| format!("{}", r[i])).join(",");
        s.push('\n');
    }
    s
}

fn batch_json(path: &std::path::Path, steps: &str, extra: &[&str]) -> Value {
    let mut args = vec![
        "batch",
        "crossed_frames",
        "--starts",
        path.to_str().unwrap(),
        "--steps",
        steps,
        "--json",
    ];
    args.extend_from_slice(extra);
    json(&walker(&args).unwrap())
}

fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .expect("array")
        .iter()
        .map(|x| x.as_f64().expect("number"))
        .collect()
}

#[test]
fn each_start_gives_what_simulate_gives_it_alone() {
    let rows = starts();
    // Columns in another order than the state's: mapped by name.
    let path = file("three.csv", &csv([3, 0, 2, 1], &rows));
    let v = batch_json(&path, "12", &[]);
    let per = v["starts"].as_array().expect("starts");
    assert_eq!(per.len(), 3);
    assert_eq!(per[0]["outcome"], "walking", "{}", per[0]);
    assert_eq!(per[0]["steps"], 12);
    assert_eq!(per[1]["outcome"], "fell_backward", "{}", per[1]);
    assert_eq!(per[1]["steps"], 0);
    let sum: u64 = per.iter().map(|s| s["steps"].as_u64().unwrap()).sum();
    assert_eq!(v["steps"].as_u64(), Some(sum));
    for (i, (r, s)) in rows.iter().zip(per).enumerate() {
        assert_eq!(s["index"], i);
        assert_eq!(s["line"], i + 2, "line of start {i}");
        let init = (0..4)
            .map(|k| format!("{}={}", NAMES[k], r[k]))
            .collect::<Vec<_>>()
            .join(",");
        let alone = json(
            &walker(&[
                "simulate",
                "crossed_frames",
                "--steps",
                "12",
                "--init",
                &init,
                "--json",
            ])
            .unwrap(),
        );
        assert_eq!(s["outcome"], alone["outcome"]["kind"], "start {i}");
        let steps = alone["steps"].as_array().unwrap();
        assert_eq!(s["steps"].as_u64(), Some(steps.len() as u64), "start {i}");
        let last = steps.last().map_or(&alone["initial"], |st| &st["post"]);
        let last: Vec<f64> = NAMES.iter().map(|n| last[n].as_f64().unwrap()).collect();
        // Bit for bit: the same loop over the same steps.
        assert_eq!(floats(&s["final"]), last, "start {i}");
        assert!(!s["detail"].as_str().unwrap().is_empty());
    }
}

/// Counts what a batch reports.
#[derive(Default)]
struct Count {
    total: AtomicU64,
    done: AtomicU64,
    finished: AtomicU64,
}

impl Progress for Count {
    fn start(&self, _: &str, total: u64) {
        self.total.store(total, Ordering::Relaxed);
        self.done.store(0, Ordering::Relaxed);
    }
    fn advance(&self, n: u64) {
        self.done.fetch_add(n, Ordering::Relaxed);
    }
    fn finish(&self) {
        self.finished.fetch_add(1, Ordering::Relaxed);
    }
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let w: &dyn Walker = &walker_generated::crossed_frames::DEFAULT;
    let mut xs: Vec<State> = Vec::new();
    // Enough starts that every thread gets several: the cycle's posture at speeds around it.
    let c = cycle_section();
    for k in 0..24 {
        let f = 0.9 + 0.01 * k as f64;
        xs.push(State::from_slice(&[c[0], c[1], f * c[2], f * c[3]]).unwrap());
    }
    let opts = Options::default();
    let count = Count::default();
    let one = batch::run_with_threads(1, w, &xs, 6, &opts, &count).unwrap();
    let budget = 6 * xs.len() as u64;
    assert_eq!(
        count.total.load(Ordering::Relaxed),
        budget,
        "the step budget"
    );
    assert_eq!(
        count.done.load(Ordering::Relaxed),
        budget,
        "walked steps and the steps a start that ended early did not walk"
    );
    assert_eq!(count.finished.load(Ordering::Relaxed), 1);
    for threads in [2, 3, 8] {
        let many = batch::run_with_threads(threads, w, &xs, 6, &opts, &NoProgress).unwrap();
        assert_eq!(many, one, "{threads} threads");
    }
    // Input order, not finishing order: start i's result is the walk of start i.
    for (x, r) in xs.iter().zip(&one) {
        assert_eq!(*r, batch::walk(w, x, 6, &opts, &mut || {}));
    }
}

#[test]
fn a_walk_allocates_nothing_per_step() {
    let w: &dyn Walker = &walker_generated::crossed_frames::DEFAULT;
    let x0 = State::from_slice(&cycle_section()).unwrap();
    let opts = Options::default();
    let before = alloc_count::on_this_thread();
    let r = batch::walk(w, &x0, 5, &opts, &mut || {});
    let after = alloc_count::on_this_thread();
    assert!(r.outcome.is_walking(), "{:?}", r.outcome);
    assert_eq!(r.steps, 5);
    assert_eq!(after - before, 0, "heap allocations during a 5-step walk");
}

#[test]
fn the_text_output_has_a_row_per_start_and_a_summary() {
    let path = file("text.csv", &csv([0, 1, 2, 3], &starts()));
    let out = walker(&[
        "batch",
        "crossed_frames",
        "--starts",
        path.to_str().unwrap(),
        "--steps",
        "4",
    ])
    .unwrap();
    assert!(out.contains("fell backward in step 0"), "{out}");
    assert!(out.contains("walked all 4 steps:"), "{out}");
    assert!(out.contains("fell backward"), "{out}");
    assert!(out.contains("steps/s"), "{out}");
    let rows = out
        .lines()
        .filter(|l| {
            l.split_whitespace()
                .next()
                .is_some_and(|f| f.parse::<usize>().is_ok())
        })
        .count();
    assert_eq!(rows, 3, "{out}");
}

/// What the starts file may carry besides rows: comments, blank lines, a byte-order mark and
/// Windows line ends.
#[test]
fn comments_blank_lines_and_windows_files_are_read() {
    let c = cycle_section();
    let text = format!(
        "\u{feff}# starts on the cycle\r\n\r\ntheta1, theta2, theta1_dot, theta2_dot\r\n  # one\r\n{},{},{},{}\r\n\r\n",
        c[0], c[1], c[2], c[3]
    );
    let v = batch_json(&file("crlf.csv", &text), "2", &[]);
    assert_eq!(v["starts"].as_array().unwrap().len(), 1);
    assert_eq!(v["starts"][0]["line"], 5);
    assert_eq!(v["starts"][0]["outcome"], "walking");
    assert_eq!(v["steps"], 2);
}

fn batch_error(name: &str, text: &str) -> String {
    batch_error_of_bytes(name, text.as_bytes())
}

/// The usage error of `walker batch` on a starts file of `bytes`.
fn batch_error_of_bytes(name: &str, bytes: &[u8]) -> String {
    let path = TempFile::new(name, bytes);
    let e = walker(&[
        "batch",
        "crossed_frames",
        "--starts",
        path.to_str().unwrap(),
        "--steps",
        "3",
    ])
    .unwrap_err();
    assert_eq!(e.exit_code(), 2, "{e}");
    e.to_string()
}

#[test]
fn a_bad_starts_file_is_refused_with_its_line() {
    let state = "theta1, theta2, theta1_dot, theta2_dot";
    let e = batch_error(
        "unknown.csv",
        "theta1,theta2,theta1_dot,omega\n-0.3,-1.2,2,3\n",
    );
    assert!(e.contains("`omega`") && e.contains(state), "{e}");
    let e = batch_error("missing.csv", "theta1,theta2,theta1_dot\n-0.3,-1.2,2\n");
    assert!(
        e.contains("no column for theta2_dot") && e.contains(state),
        "{e}"
    );
    let e = batch_error(
        "twice.csv",
        "theta1,theta2,theta1_dot,theta2_dot,theta1\n1,2,3,4,5\n",
    );
    assert!(e.contains("`theta1` appears twice"), "{e}");
    let e = batch_error("semicolons.csv", "theta1;theta2;theta1_dot;theta2_dot\n");
    assert!(e.contains("separated by commas"), "{e}");
    // A control character in a field is shown escaped, not echoed to the terminal.
    let e = batch_error(
        "nul.csv",
        "theta1,theta2,theta1_dot,theta2_dot\n-0.3\u{0},-1.2,2,3\n",
    );
    assert!(e.contains("`-0.3\\u{0}` is not a number"), "{e}");
    assert!(!e.contains('\u{0}'), "{e:?}");
    let e = batch_error(
        "esc.csv",
        "theta1\u{1b}[2J,theta2,theta1_dot,theta2_dot\n1,2,3,4\n",
    );
    assert!(
        e.contains("`theta1\\u{1b}[2J` is not a state component"),
        "{e}"
    );
    // Line numbers count every line of the file, comments and blanks included.
    let e = batch_error(
        "number.csv",
        "# a\ntheta1,theta2,theta1_dot,theta2_dot\n-0.36,-1.2,0.1,0.1\n\n-0.36,-1.2,fast,0.1\n",
    );
    assert!(e.contains("line 5") && e.contains("`fast`"), "{e}");
    assert!(e.contains("theta1_dot"), "the column is named: {e}");
    let e = batch_error(
        "blank.csv",
        "theta1,theta2,theta1_dot,theta2_dot\n-0.36,-1.2,,0.1\n",
    );
    assert!(
        e.contains("line 2") && e.contains("`theta1_dot`") && e.contains("empty"),
        "{e}"
    );
    let e = batch_error(
        "fields.csv",
        "theta1,theta2,theta1_dot,theta2_dot\n-0.36,-1.2,0.1\n",
    );
    assert!(e.contains("line 2") && e.contains("3 field"), "{e}");
    for bad in ["inf", "NaN", "1e999"] {
        let e = batch_error(
            "finite.csv",
            &format!(
                "theta1,theta2,theta1_dot,theta2_dot\n-0.36,-1.2,0.1,0.1\n-0.36,-1.2,{bad},0.1\n"
            ),
        );
        assert!(
            e.contains("line 3") && e.contains("not a finite number"),
            "{bad}: {e}"
        );
    }
    // Not 0 as written, but read as 0: refused, not walked from 0.
    let e = batch_error(
        "tiny.csv",
        "theta1,theta2,theta1_dot,theta2_dot\n-0.36,-1.2,1e-400,0.1\n",
    );
    assert!(
        e.contains("line 2") && e.contains("`theta1_dot`") && e.contains("would be read as 0"),
        "{e}"
    );
    let e = batch_error_of_bytes(
        "latin1.csv",
        b"theta1,theta2,theta1_dot,theta2_dot\n-0.36,-1.2,0.1,0.1 \xb0\n",
    );
    assert!(
        e.contains("line 2, column 20: not UTF-8 (byte 0xb0)"),
        "{e}"
    );
    // Columns count characters, not bytes: each `θ` (two bytes) is one column.
    let mut bytes = "θθθ ".as_bytes().to_vec();
    bytes.push(0xb0);
    let e = batch_error_of_bytes("theta.csv", &bytes);
    assert!(e.contains("line 1, column 5: not UTF-8"), "{e}");
    let e = batch_error("empty.csv", "");
    assert!(e.contains("no header"), "{e}");
    let e = batch_error("comments.csv", "# nothing\n\n");
    assert!(e.contains("no header"), "{e}");
    let e = batch_error("header.csv", "theta1,theta2,theta1_dot,theta2_dot\n");
    assert!(e.contains("no start"), "{e}");
    // The cycle guess's angles with theta2 off by 0.05 rad: a spoke tip under the ground
    // (simulate --init refuses the same start).
    let e = batch_error(
        "ground.csv",
        "theta1,theta2,theta1_dot,theta2_dot\n-0.36,-1.2,0.1,0.1\n-0.37,-1.25,2.3,3.0\n",
    );
    assert!(
        e.contains("line 3") && e.contains("below the ground"),
        "{e}"
    );
}

#[test]
fn missing_files_and_zero_steps_are_errors() {
    let e = walker(&[
        "batch",
        "crossed_frames",
        "--starts",
        "/nonexistent/starts.csv",
        "--steps",
        "3",
    ])
    .unwrap_err();
    assert!(e.to_string().contains("/nonexistent/starts.csv"), "{e}");
    let path = file("zero.csv", &csv([0, 1, 2, 3], &[[-0.36, -1.2, 0.1, 0.1]]));
    let e = walker(&[
        "batch",
        "crossed_frames",
        "--starts",
        path.to_str().unwrap(),
        "--steps",
        "0",
    ])
    .unwrap_err();
    assert_eq!(e.exit_code(), 2, "{e}");
    // A device that never ends is read to a limit, not until memory runs out.
    if std::path::Path::new("/dev/zero").exists() {
        let e = walker(&[
            "batch",
            "crossed_frames",
            "--starts",
            "/dev/zero",
            "--steps",
            "1",
        ])
        .unwrap_err();
        assert!(e.to_string().contains("not a starts file"), "{e}");
    }
}

#[test]
fn bad_tolerances_are_usage_errors() {
    let path = file("tol.csv", &csv([0, 1, 2, 3], &[[-0.36, -1.2, 0.1, 0.1]]));
    let p = path.to_str().unwrap();
    for (flag, bad) in [
        ("--rtol", "0"),
        ("--rtol", "-1"),
        ("--rtol", "nan"),
        ("--rtol", "1"),
        ("--rtol", "0.5"),
        ("--atol", "0.02"),
        ("--atol", "0"),
        ("--atol", "inf"),
    ] {
        let args = [
            "batch",
            "crossed_frames",
            "--starts",
            p,
            "--steps",
            "1",
            flag,
            bad,
        ];
        let e = walker(&args).unwrap_err();
        assert!(matches!(e, CliError::Usage(_)), "{args:?}: {e:?}");
        assert!(e.to_string().contains(flag), "{args:?}: {e}");
    }
    // A good one is used: it is in the output.
    let v = batch_json(&path, "1", &["--rtol", "1e-8", "--atol", "1e-9"]);
    assert_eq!(v["rtol"], 1e-8);
    assert_eq!(v["atol"], 1e-9);
}

/// The per-start part of a batch's JSON (what a resumed run must give as a fresh one does).
fn per_start(v: &Value) -> Vec<Value> {
    v["starts"].as_array().expect("starts").clone()
}

#[test]
fn a_batch_with_out_keeps_each_start_and_a_run_started_again_walks_only_the_missing_ones() {
    let path = file("kept.csv", &csv([0, 1, 2, 3], &starts()));
    let dir = TempDir::new("batch-kept");
    let out = ["--out", dir.to_str().unwrap()];
    let fresh = batch_json(&path, "6", &[]);
    let first = batch_json(&path, "6", &out);
    assert_eq!(per_start(&first), per_start(&fresh));
    assert_eq!(
        (first["walked"].as_u64(), first["reused"].as_u64()),
        (Some(3), Some(0))
    );
    let points = dir.join("crossed_frames_batch_kept.points.jsonl");
    let lines: Vec<String> = std::fs::read_to_string(&points)
        .unwrap()
        .lines()
        .map(String::from)
        .collect();
    assert_eq!(lines.len(), 3);
    let csv_out = std::fs::read_to_string(dir.join("crossed_frames_batch_kept.csv")).unwrap();
    assert!(
        csv_out.starts_with("index,line,outcome,steps,final_theta1,"),
        "{csv_out}"
    );
    assert_eq!(csv_out.lines().count(), 4, "{csv_out}");

    // Again: everything read back, nothing walked, the same results.
    let again = batch_json(&path, "6", &out);
    assert_eq!(per_start(&again), per_start(&fresh));
    assert_eq!(
        (again["walked"].as_u64(), again["reused"].as_u64()),
        (Some(0), Some(3))
    );

    // Interrupted after one start, in the middle of writing the second: one read back, the
    // cut line skipped, two walked, the same results.
    let start1 = lines.iter().find(|l| l.contains("\"index\":1,")).unwrap();
    std::fs::write(&points, format!("{start1}\n{}", &lines[0][..40])).unwrap();
    let resumed = batch_json(&path, "6", &out);
    assert_eq!(per_start(&resumed), per_start(&fresh));
    assert_eq!(
        (resumed["walked"].as_u64(), resumed["reused"].as_u64()),
        (Some(2), Some(1))
    );

    // A record edited by hand (walking, but after 3 of the 6 steps) is walked again.
    let edited: String = std::fs::read_to_string(&points)
        .unwrap()
        .lines()
        .filter(|l| l.starts_with('{') && l.ends_with('}'))
        .map(|l| l.replace("\"steps\":6,", "\"steps\":3,") + "\n")
        .collect();
    std::fs::write(&points, edited).unwrap();
    let checked = batch_json(&path, "6", &out);
    assert_eq!(per_start(&checked), per_start(&fresh));
    let walking = per_start(&fresh)
        .iter()
        .filter(|s| s["outcome"] == "walking")
        .count();
    assert!(walking >= 1);
    assert_eq!(checked["walked"].as_u64(), Some(walking as u64));

    // Other settings are another run: a parameter set, another step budget.
    let other = batch_json(
        &path,
        "6",
        &["--out", dir.to_str().unwrap(), "--set", "eta=0.05"],
    );
    assert_eq!(other["walked"].as_u64(), Some(3));
    let other = batch_json(&path, "5", &out);
    assert_eq!(other["walked"].as_u64(), Some(3));

    // A changed row of the starts file is walked again; the others are read back.
    let mut rows = starts();
    rows[2][2] *= 1.01;
    std::fs::write(&path, csv([0, 1, 2, 3], &rows)).unwrap();
    let changed = batch_json(&path, "6", &out);
    assert_eq!(
        (changed["walked"].as_u64(), changed["reused"].as_u64()),
        (Some(1), Some(2))
    );
}

/// Two starts files of one name, in two folders, run into one --out share its points file: each
/// run's starts are found again by their values, so neither run walks the other's away (keyed
/// by row alone, the third run walked all its starts again).
#[test]
fn starts_files_of_one_name_keep_their_starts_apart() {
    let base = TempDir::new("batch-samename");
    let mut other = starts();
    for r in &mut other {
        r[2] *= 1.02;
    }
    let write = |sub: &str, rows: &[[f64; 4]]| {
        let d = base.join(sub);
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join("starts.csv");
        std::fs::write(&p, csv([0, 1, 2, 3], rows)).unwrap();
        p
    };
    let (a, b) = (write("a", &starts()), write("b", &other));
    let out = base.join("out");
    let out = ["--out", out.to_str().unwrap()];
    let walked = |p: &std::path::Path| batch_json(p, "4", &out)["walked"].as_u64();
    assert_eq!(walked(&a), Some(3));
    assert_eq!(walked(&b), Some(3));
    assert_eq!(walked(&a), Some(0));
    assert_eq!(walked(&b), Some(0));
}

#[test]
fn the_text_output_says_where_the_starts_are_kept() {
    let path = file("kepttext.csv", &csv([0, 1, 2, 3], &starts()));
    let dir = TempDir::new("batch-kepttext");
    let args = [
        "batch",
        "crossed_frames",
        "--starts",
        path.to_str().unwrap(),
        "--steps",
        "2",
        "--out",
        dir.to_str().unwrap(),
    ];
    let first = walker(&args).unwrap();
    assert!(
        first.contains("3 start(s) walked now, 0 read back"),
        "{first}"
    );
    assert!(first.contains("steps/s"), "{first}");
    let again = walker(&args).unwrap();
    assert!(
        again.contains("0 start(s) walked now, 3 read back"),
        "{again}"
    );
    // No rate over steps this run did not take.
    assert!(!again.contains("steps/s"), "{again}");
}

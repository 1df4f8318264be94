//! `walker batch MODEL --starts FILE.csv --steps K [--set NAME=VALUE]... [--rtol R] [--atol A]
//! [--out DIR] [--json] [--quiet]`: every start of a CSV file walks for up to K steps, in
//! parallel.
//!
//! The file is read and checked whole (names, numbers, every start above the ground) before
//! anything runs, so a mistake on line 9000 does not cost the first 8999 walks. The work is
//! [`walker_sim::batch::kept::run`] on rayon's global pool (`RAYON_NUM_THREADS` sets its size); a
//! progress bar on stderr counts steps, hidden when stderr is not a terminal. With `--out DIR`
//! every finished start is appended to DIR/MODEL_batch_STARTS.points.jsonl as it finishes (a run
//! started again walks only the starts it had not finished) and the results are written to
//! DIR/MODEL_batch_STARTS.csv at the end.

use super::interrupt::Keeping;
use super::progress::Bar;
use super::simulate::{compiled, params};
use super::tolerance::ToleranceArgs;
use super::{CliError, ModelArg, Models};
use serde_json::{json, Value};
use std::path::PathBuf;
use walker_sim::batch::kept::{self, KeptRun, StartRecord};
use walker_sim::batch::starts;
use walker_sim::hybrid::Options;
use walker_sim::model::Walker;
use walker_sim::sweep::PointsFile;

#[derive(clap::Args, Debug)]
pub struct BatchArgs {
    /// The model: a name (e.g. crossed_frames; looked up in $WALKER_MODELS if set, else in
    /// ./models/ when the current folder has one, then in the models this binary was built from) or
    /// a model file's path (NAME.toml, with the contents the model was compiled from).
    pub model: ModelArg,
    /// CSV file of starts: a header naming the state components (any order, e.g.
    /// theta1,theta2,theta1_dot,theta2_dot), then one post-impact state a row; blank lines and
    /// lines starting with # are skipped.
    #[arg(long, value_name = "FILE.csv")]
    pub starts: PathBuf,
    /// Steps each start takes at most.
    #[arg(long, value_name = "K")]
    pub steps: usize,
    /// Set a parameter, e.g. --set eta=0.1 (repeatable, or comma-separated: m=3,mh=4); it holds for every start.
    #[arg(long = "set", value_name = "NAME=VALUE", value_delimiter = ',')]
    pub set: Vec<String>,
    /// Keep every finished start in DIR/MODEL_batch_STARTS.points.jsonl as it finishes (a run
    /// started again with the same settings walks only the starts not yet there) and write the
    /// results to DIR/MODEL_batch_STARTS.csv (a starts file of the same name from another folder
    /// shares these files: its starts are kept beside these, and the CSV holds the last run's).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    #[command(flatten)]
    pub tol: ToleranceArgs,
}

/// The largest starts file read [bytes]: a million starts of four components take about 80 MB;
/// a device or a wrong path to a large file (`--starts /dev/zero`) is refused at this size
/// rather than read until memory runs out.
const MAX_STARTS_BYTES: u64 = 256 << 20;

/// The starts of the file, checked against the model `w` (with its parameters set).
fn read_starts(w: &dyn Walker, path: &std::path::Path) -> Result<Vec<starts::Start>, CliError> {
    use std::io::Read;
    let shown = path.display().to_string();
    let io = |e: std::io::Error| CliError::Io {
        path: shown.clone(),
        message: e.to_string(),
    };
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .map_err(io)?
        .take(MAX_STARTS_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_STARTS_BYTES {
        return Err(CliError::Usage(format!(
            "{shown}: more than {} MiB: not a starts file (a million starts take about 80 MB); split a larger set of starts into several runs",
            MAX_STARTS_BYTES >> 20
        )));
    }
    let text = String::from_utf8(bytes).map_err(|e| {
        let at = e.utf8_error().valid_up_to();
        let line_start = e.as_bytes()[..at]
            .iter()
            .rposition(|b| *b == b'\n')
            .map_or(0, |i| i + 1);
        let line = 1 + e.as_bytes()[..at].iter().filter(|b| **b == b'\n').count();
        // The column in characters, as an editor counts it: the line up to the bad byte is
        // valid UTF-8 (`valid_up_to`), so its characters can be counted.
        let column = 1 + String::from_utf8_lossy(&e.as_bytes()[line_start..at])
            .chars()
            .count();
        CliError::Usage(format!(
            "{shown}: line {line}, column {column}: not UTF-8 (byte 0x{:02x}): a starts file is UTF-8 (or ASCII) text",
            e.as_bytes()[at]
        ))
    })?;
    let s = starts::parse(w, &text).map_err(|e| CliError::Usage(format!("{shown}: {e}")))?;
    for st in &s {
        if let Some(why) = super::start::problem(w, &st.state) {
            return Err(CliError::Usage(format!(
                "{shown}: line {}: the start {why}",
                st.line
            )));
        }
    }
    Ok(s)
}

/// A bar over the step budget (starts x K): a start that ends early fills in what it did not walk.
fn progress_bar(quiet: bool) -> Bar {
    Bar::with_template(
        quiet,
        "batch [{bar:30}] {percent}% of the step budget ({elapsed}, eta {eta})",
    )
}

/// Counts of each outcome kind, in order of first appearance.
fn kinds(results: &[StartRecord]) -> Vec<(&str, usize)> {
    let mut v: Vec<(&str, usize)> = Vec::new();
    for r in results {
        let k = r.outcome.as_str();
        match v.iter_mut().find(|(n, _)| *n == k) {
            Some((_, c)) => *c += 1,
            None => v.push((k, 1)),
        }
    }
    v
}

/// What a run did besides its results: where it kept them (points file, CSV, unreadable lines
/// skipped), which starts it walked now, its wall time.
struct RunInfo {
    kept: Option<(PathBuf, PathBuf, usize)>,
    run: KeptRun,
    seconds: f64,
}

fn json_output(
    w: &dyn Walker,
    a: &BatchArgs,
    opts: &Options,
    starts: &[starts::Start],
    info: &RunInfo,
) -> String {
    let results = &info.run.records;
    let per_start: Vec<Value> = results
        .iter()
        .zip(starts)
        .map(|(r, s)| {
            json!({
                "index": r.index,
                "line": s.line,
                "outcome": r.outcome,
                "detail": r.detail,
                "steps": r.steps,
                "final": r.last,
            })
        })
        .collect();
    let outcomes: serde_json::Map<String, Value> = kinds(results)
        .into_iter()
        .map(|(k, c)| (k.to_string(), json!(c)))
        .collect();
    let out = json!({
        "model": w.name(),
        "state_names": w.state_names(),
        "max_steps": a.steps,
        "rtol": opts.rtol,
        "atol": opts.atol,
        "threads": rayon::current_num_threads(),
        "steps": results.iter().map(|r| r.steps).sum::<usize>(),
        "outcomes": outcomes,
        "walked": info.run.computed(),
        "reused": results.len() - info.run.computed(),
        "points_file": info.kept.as_ref().map(|k| k.0.display().to_string()),
        "csv": info.kept.as_ref().map(|k| k.1.display().to_string()),
        "wall_seconds": info.seconds,
        "starts": per_start,
    });
    serde_json::to_string_pretty(&out).expect("JSON of numbers and strings") + "\n"
}

fn text_output(
    w: &dyn Walker,
    a: &BatchArgs,
    opts: &Options,
    starts: &[starts::Start],
    info: &RunInfo,
) -> String {
    let results = &info.run.records;
    let mut s = format!(
        "{}: {} start(s) from {}, up to {} step(s) each (rtol {:e}, atol {:e})\n",
        w.name(),
        results.len(),
        a.starts.display(),
        a.steps,
        opts.rtol,
        opts.atol
    );
    s.push_str(&format!(
        "{:>7} {:>7} {:>10}  outcome\n",
        "start", "line", "steps"
    ));
    for (r, st) in results.iter().zip(starts) {
        s.push_str(&format!(
            "{:>7} {:>7} {:>10}  {}\n",
            r.index, st.line, r.steps, r.detail
        ));
    }
    let counts = kinds(results);
    let walking = counts
        .iter()
        .find(|(k, _)| *k == "walking")
        .map_or(0, |(_, c)| *c);
    s.push_str(&format!(
        "walked all {} steps: {walking} of {}\n",
        a.steps,
        results.len()
    ));
    let ended: Vec<String> = counts
        .iter()
        .filter(|(k, _)| *k != "walking")
        .map(|(k, c)| format!("{c} {}", k.replace('_', " ")))
        .collect();
    if !ended.is_empty() {
        s.push_str(&format!(
            "ended early: {} ({})\n",
            results.len() - walking,
            ended.join(", ")
        ));
    }
    let threads = rayon::current_num_threads();
    let computed = info.run.computed();
    let reused = results.len() - computed;
    if let Some((points, csv, unreadable)) = &info.kept {
        s.push_str(&format!(
            "kept in {}: {} start(s) walked now, {reused} read back{}; results in {}\n",
            points.display(),
            computed,
            match unreadable {
                0 => String::new(),
                n => format!(" ({n} unreadable line(s) skipped)"),
            },
            csv.display()
        ));
    }
    // The rate over the starts walked now: those read back took no time in this run.
    let total: usize = results
        .iter()
        .zip(&info.run.walked)
        .filter(|(_, w)| **w)
        .map(|(r, _)| r.steps)
        .sum();
    if computed > 0 {
        let rate = total as f64 / info.seconds.max(1e-9);
        s.push_str(&format!(
            "total steps {total}{} in {:.3} s wall time on {threads} thread(s): {rate:.0} steps/s ({:.0} per thread)\n",
            if reused > 0 { " walked now" } else { "" },
            info.seconds,
            rate / threads as f64
        ));
    }
    s
}

/// The results as CSV: one row per start, its final post-impact state in the model's state order.
fn results_csv(w: &dyn Walker, starts: &[starts::Start], results: &[StartRecord]) -> String {
    let mut s = format!(
        "index,line,outcome,steps,{}\n",
        w.state_names()
            .iter()
            .map(|n| format!("final_{n}"))
            .collect::<Vec<_>>()
            .join(",")
    );
    for (r, st) in results.iter().zip(starts) {
        let last: Vec<String> = r.last.iter().map(|v| v.to_string()).collect();
        s.push_str(&format!(
            "{},{},{},{},{}\n",
            r.index,
            st.line,
            r.outcome,
            r.steps,
            last.join(",")
        ));
    }
    s
}

pub fn run(models: Models, a: &BatchArgs) -> Result<String, CliError> {
    let w = compiled(models, &a.model)?;
    super::limits::steps_per_start(
        a.steps,
        super::limits::MAX_BATCH_STEPS,
        "a billion steps take about an hour of one core for the crossed frames and eight for the compass gait",
    )?;
    let p = params(w, &a.set)?;
    let starts = read_starts(&*p, &a.starts)?;
    let opts = a.tol.options(w);
    let states: Vec<_> = starts.iter().map(|s| s.state).collect();
    let paths = a.out.as_ref().map(|d| {
        let stem = a
            .starts
            .file_stem()
            .map_or("starts".into(), |s| s.to_string_lossy().into_owned());
        // The starts file's stem, in characters a file name keeps on every system.
        let stem: String = stem
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || c == '-' {
                    c
                } else {
                    '_'
                }
            })
            .collect();
        let name = format!("{}_batch_{stem}", w.name());
        (
            d.join(format!("{name}.points.jsonl")),
            d.join(format!("{name}.csv")),
        )
    });
    let store = paths
        .as_ref()
        .map(|(points, _)| PointsFile::<StartRecord>::open(points))
        .transpose()
        .map_err(CliError::from)?;
    let t0 = std::time::Instant::now();
    let run = kept::run(
        &*p,
        &states,
        a.steps,
        &opts,
        store.as_ref(),
        &progress_bar(a.quiet).keeping(Keeping {
            file: paths.as_ref().map(|(points, _)| points.as_path()),
            record: ("start", "starts"),
            position: None,
            recomputed: "",
        }),
    )
    .map_err(CliError::from)?;
    let info = RunInfo {
        kept: paths.map(|(points, csv)| {
            (
                points,
                csv,
                store.as_ref().map_or(0, |s| s.unreadable_lines()),
            )
        }),
        run,
        seconds: t0.elapsed().as_secs_f64(),
    };
    if let Some((_, csv, _)) = &info.kept {
        std::fs::write(csv, results_csv(w, &starts, &info.run.records)).map_err(|e| {
            CliError::Io {
                path: csv.display().to_string(),
                message: e.to_string(),
            }
        })?;
    }
    Ok(if a.json {
        json_output(w, a, &opts, &starts, &info)
    } else {
        text_output(w, a, &opts, &starts, &info)
    })
}

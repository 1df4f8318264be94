//! What `walker atlas` and `walker basin` share around their computations: the shard a run
//! computes, its axes, what it prints, and the reading and writing of points in a merge.

use super::tolerance::ToleranceArgs;
use super::CliError;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};
use walker_sim::grid::atlas::Axis;
use walker_sim::grid::header::ShardFile;
use walker_sim::grid::shard::Shard;

/// The flags of every grid command after its axes and settings: output, shard, tolerances.
#[derive(clap::Args, Debug)]
pub struct GridRunArgs {
    /// Write the figure, data and resumable points file into DIR.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// No progress bar.
    #[arg(long)]
    pub quiet: bool,
    /// Compute only share I of N (0 <= I < N) into DIR/NAME.shard-I-of-N.jsonl (needs --out);
    /// without it, a Slurm array task's SLURM_ARRAY_TASK_* variables give the share.
    #[arg(long, value_name = "I/N")]
    pub shard: Option<String>,
    #[command(flatten)]
    pub tol: ToleranceArgs,
}

/// The shard of a grid command: `--shard`, else the Slurm array environment; it needs `--out`.
pub(crate) fn shard_of(flag: Option<&str>, out: Option<&Path>) -> Result<Option<Shard>, CliError> {
    let shard = Shard::resolve(flag, |n| std::env::var(n).ok()).map_err(|e| {
        CliError::Usage(match flag {
            Some(_) => format!("--shard: {e}"),
            None => e.to_string(),
        })
    })?;
    if shard.is_some() && out.is_none() {
        return Err(CliError::Usage(
            "a shard (--shard, or a Slurm array task) writes its points into DIR/NAME.shard-I-of-N.jsonl: give --out DIR".into(),
        ));
    }
    Ok(shard)
}

/// The axes of `flags` (`flag` NAME=START:STOP:N each), `counts.0..=counts.1` of them, names
/// distinct and not also fixed with --set.
pub(crate) fn axes(
    flags: &[String],
    flag: &str,
    counts: (usize, usize),
    set: &[(String, f64)],
) -> Result<Vec<Axis>, CliError> {
    let axes: Vec<Axis> = flags
        .iter()
        .map(|s| Axis::parse(s, flag))
        .collect::<Result<_, _>>()?;
    if axes.len() < counts.0 || axes.len() > counts.1 {
        let wanted = if counts.0 == counts.1 {
            format!("exactly {}", counts.0)
        } else {
            format!("{} to {}", counts.0, counts.1)
        };
        return Err(CliError::Usage(format!(
            "give {wanted} {flag} NAME=START:STOP:N axes (one {flag} per axis), not {}",
            axes.len()
        )));
    }
    walker_sim::grid::checked_size(&axes)?;
    for (i, a) in axes.iter().enumerate() {
        if axes[..i].iter().any(|b| b.name == a.name) {
            return Err(CliError::Usage(format!("{flag} {} is given twice", a.name)));
        }
        not_fixed(&a.name, flag, set)?;
    }
    Ok(axes)
}

/// Refuses a `--set` of a parameter the grid varies (`FLAG NAME`, settings as (name, value)):
/// each grid point would overwrite it without a word.
pub(crate) fn not_fixed(param: &str, flag: &str, set: &[(String, f64)]) -> Result<(), CliError> {
    if set.iter().any(|(n, _)| n == param) {
        return Err(CliError::Usage(format!(
            "--set {param} fixes the parameter the grid varies ({flag} {param}): leave it out, or vary another"
        )));
    }
    Ok(())
}

/// What a shard run prints: its file's path, or with `--json` the path, shard and counts.
pub(crate) fn shard_report(
    path: &Path,
    shard: Shard,
    units: usize,
    (computed, reused): (usize, usize),
    as_json: bool,
) -> String {
    if !as_json {
        return format!("{}\n", path.display());
    }
    let out = json!({
        "shard_file": path.display().to_string(),
        "shard": [shard.index, shard.count],
        "units": units,
        "computed": computed,
        "reused": reused,
    });
    serde_json::to_string_pretty(&out).expect("JSON") + "\n"
}

/// What an unsharded run prints: the data object with the counts and files added (`--json`),
/// or the summary, the counts and the files written.
pub(crate) fn run_report(
    data: Value,
    summary: String,
    (computed, reused): (usize, usize),
    files: &[PathBuf],
    points_file: Option<&Path>,
    as_json: bool,
) -> String {
    let shown: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
    if as_json {
        let mut out = data;
        out["computed"] = json!(computed);
        out["reused"] = json!(reused);
        out["files"] = json!(shown);
        out["points_file"] = json!(points_file.map(|p| p.display().to_string()));
        return serde_json::to_string_pretty(&out).expect("JSON") + "\n";
    }
    let mut s = summary;
    s.push_str(&format!(
        "{computed} computed, {reused} reused from the points file\n"
    ));
    for f in shown
        .iter()
        .cloned()
        .chain(points_file.map(|p| p.display().to_string()))
    {
        s.push_str(&format!("wrote {f}\n"));
    }
    s
}

/// The readable records of every shard file's point lines.
pub(crate) fn shard_points<T: serde::de::DeserializeOwned>(
    files: &[ShardFile],
) -> impl Iterator<Item = T> + '_ {
    files
        .iter()
        .flat_map(|f| f.lines.iter())
        .filter_map(|l| serde_json::from_str::<T>(l).ok())
}

/// Names the shard (and its file) that owns work unit `u` of an `n`-shard run, with the lines of
/// that file that are not a point (record `T`) where it has any: a line edited by hand or cut
/// short is left out of the merge, and the shard then looks unfinished ("rerun it") without
/// this saying why.
pub(crate) fn owner<T: serde::de::DeserializeOwned>(
    files: &[ShardFile],
    n: usize,
) -> impl Fn(usize) -> String + '_ {
    move |u| {
        let Some(f) = files.iter().find(|f| f.header.shard[0] == u % n) else {
            return format!("shard {} of {n}", u % n);
        };
        let bad: Vec<(usize, String)> = f
            .lines
            .iter()
            .enumerate()
            .filter_map(|(k, l)| {
                serde_json::from_str::<T>(l)
                    .err()
                    .map(|e| (k + 1, e.to_string()))
            })
            .collect();
        let mut note = match bad.first() {
            None => String::new(),
            Some((k, why)) => format!(
                "; {} of its point lines {} not a point of this run, the first line {k} after its header, blank lines not counted ({why}): edited or cut short",
                bad.len(),
                if bad.len() == 1 { "is" } else { "are" }
            ),
        };
        if f.not_text > 0 {
            note.push_str(&format!(
                "; {} of its lines {} not UTF-8 text (cut short in a character?)",
                f.not_text,
                if f.not_text == 1 { "is" } else { "are" }
            ));
        }
        format!("shard {} of {n} ({}{note})", u % n, f.path.display())
    }
}

/// Adds the merged records to the points file `path`, one a line in the order given, after the
/// records already in it: a points file in OUT may hold other runs' finished work (another grid
/// of the same name, computed unsharded), which a merge must not lose (it replaced the file,
/// and a 48-point atlas kept 6). A record already in the file, line for line, is not written
/// again, so merging twice adds nothing.
pub(crate) fn write_points<T: serde::Serialize>(
    path: &Path,
    records: &[T],
) -> Result<(), CliError> {
    use std::io::Write;
    let io = |e: std::io::Error| CliError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    };
    let old = if path.exists() {
        walker_sim::bounded_read::read_kept(path).map_err(io)?
    } else {
        Vec::new()
    };
    let present: std::collections::HashSet<&[u8]> = old.split(|b| *b == b'\n').collect();
    let mut text = String::new();
    if !old.is_empty() && !old.ends_with(b"\n") {
        // End a line cut short by a kill, so the first merged record starts a line of its own.
        text.push('\n');
    }
    for r in records {
        let line = serde_json::to_string(r).expect("JSON of a point");
        if !present.contains(line.as_bytes()) {
            text.push_str(&line);
            text.push('\n');
        }
    }
    std::fs::OpenOptions::new()
        .create(true)
        .append(true)
        .open(path)
        .and_then(|mut f| f.write_all(text.as_bytes()))
        .map_err(io)
}

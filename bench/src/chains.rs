//! `walker-bench chains`: the derivation's CPU time and output size on N-link chains, the
//! renamed twins, and SymPy's LagrangesMethod on the same chains, all in one run.

use crate::chain::Family;
use crate::measure::{derive, Time};
use crate::output::{same_equations, stance_ops};
use crate::rename::Names;
use crate::sympy::{self, Baseline};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Chains up to this length have our printed M, c, g compared with SymPy's M and forcing.
const COMPARE_UP_TO: usize = 8;

/// What to measure.
#[derive(clap::Args, Debug)]
pub struct ChainsArgs {
    /// The `walker` binary to measure [default: the one beside this binary].
    #[arg(long)]
    pub walker: Option<PathBuf>,
    /// Folder for the model files, the table, the raw results and the figure.
    #[arg(long, default_value = "out/chains")]
    pub out: PathBuf,
    /// Chain lengths of the point-mass chains (stance dynamics only); `none` for none.
    #[arg(long, value_parser = lengths, default_value = "2,4,6,8,12,16,20")]
    pub chains: Lengths,
    /// Chain lengths of the chains with inertias and a tip impact; `none` for none.
    #[arg(long, value_parser = lengths, default_value = "2,3,4,5,6")]
    pub impact_chains: Lengths,
    /// Skip the compass gait with leg inertias.
    #[arg(long)]
    pub no_compass_gait: bool,
    /// CPU-time limit of one `walker derive` run [s].
    #[arg(long, value_parser = seconds, default_value = "120")]
    pub timeout: f64,
    /// CPU-time limit of one SymPy run [s].
    #[arg(long, value_parser = seconds, default_value = "120")]
    pub sympy_timeout: f64,
    /// Fewest runs per model when a run takes under 2 s (the median is reported); runs of a few
    /// milliseconds are repeated further, until they add up to 0.5 s of CPU (at most 60).
    #[arg(long, default_value_t = 3)]
    pub repeat: usize,
    /// Skip the renamed twins.
    #[arg(long)]
    pub no_renamed: bool,
    /// Skip SymPy even when it is installed.
    #[arg(long)]
    pub no_sympy: bool,
    /// Another `walker` binary (e.g. built from the engine before a change) to time on the same
    /// models in the same run, with its equations compared to ours.
    #[arg(long)]
    pub against: Option<PathBuf>,
    /// The Python interpreter for the SymPy baseline.
    #[arg(long, default_value = "python3")]
    pub python: String,
    /// Only write the model files.
    #[arg(long)]
    pub models_only: bool,
}

/// A list of chain lengths.
pub type Lengths = Vec<usize>;

/// Parses `2,4,8` (or `none`) into chain lengths of at least 1 link.
fn lengths(s: &str) -> Result<Lengths, String> {
    if s.trim() == "none" || s.trim().is_empty() {
        return Ok(Vec::new());
    }
    s.split(',')
        .map(|t| match t.trim().parse::<usize>() {
            Ok(n) if n >= 1 => Ok(n),
            _ => Err(format!(
                "`{t}` is not a chain length (a whole number of links, >= 1)"
            )),
        })
        .collect()
}

/// Parses a time limit: a positive number of seconds, at most a day.
fn seconds(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v > 0.0 && v <= 86_400.0 => Ok(v),
        _ => Err(format!(
            "`{s}` is not a time limit (seconds, > 0 and <= 86400)"
        )),
    }
}

/// One model's results.
#[derive(Clone, Debug)]
pub struct Row {
    pub family: Family,
    pub links: usize,
    /// CPU time of `walker derive FILE`.
    pub cpu: Time,
    /// The same for the renamed twin (`None`: not measured).
    pub renamed: Option<Time>,
    /// Whether the twin printed the same equations: how many expressions agree, or where not.
    pub same: Option<Result<usize, String>>,
    /// Bytes of the text output.
    pub bytes: Option<usize>,
    /// Operations in the printed M, c and g.
    pub ops: Option<usize>,
    /// SymPy on the same chain (point-mass chains only).
    pub sympy: Option<Baseline>,
    /// The `--against` binary on the same model, and whether it printed the same equations.
    pub against: Option<(Time, Option<Result<usize, String>>)>,
}

/// Everything one run measured, with what it ran.
pub struct Results {
    pub walker: PathBuf,
    /// The `--against` binary.
    pub against: Option<PathBuf>,
    /// Runs per model when a run is short.
    pub repeat: usize,
    /// Whether times are CPU times (else wall times).
    pub cpu_time: bool,
    pub sympy_version: Option<String>,
    pub rows: Vec<Row>,
}

/// The walker binary: the given one, or `walker` beside this executable.
fn walker_binary(given: &Option<PathBuf>) -> Result<PathBuf, String> {
    let path = match given {
        Some(p) => p.clone(),
        None => std::env::current_exe()
            .map_err(|e| format!("cannot find this executable: {e}"))?
            .with_file_name(format!("walker{}", std::env::consts::EXE_SUFFIX)),
    };
    if path.is_file() {
        Ok(path)
    } else {
        Err(format!(
            "no walker binary at {}\nhelp: build it first (`cargo build --release -p walker-sim`) \
             or pass --walker PATH",
            path.display()
        ))
    }
}

/// Writes a model file (and its renamed twin) into `dir`; returns their paths and the names.
fn write_models(
    dir: &Path,
    family: Family,
    links: usize,
) -> Result<(PathBuf, PathBuf, Names), String> {
    let spec = family.spec(links);
    let stem = family.stem(links);
    let twin = format!("{stem}_renamed");
    let names = Names::reversed(spec.names());
    let write = |name: &str, text: String| -> Result<PathBuf, String> {
        let p = dir.join(format!("{name}.toml"));
        std::fs::write(&p, text).map_err(|e| format!("cannot write {}: {e}", p.display()))?;
        Ok(p)
    };
    let a = write(&stem, spec.to_toml(&stem, &Names::identity()))?;
    let b = write(&twin, spec.to_toml(&twin, &names))?;
    Ok((a, b, names))
}

/// The cases in run order: point-mass chains, impact chains, the compass gait with inertias.
fn cases(a: &ChainsArgs) -> Vec<(Family, usize)> {
    let mut v: Vec<(Family, usize)> = a.chains.iter().map(|&n| (Family::Chain, n)).collect();
    v.extend(a.impact_chains.iter().map(|&n| (Family::ImpactChain, n)));
    if !a.no_compass_gait {
        v.push((Family::CompassGaitInertia, 2));
    }
    v
}

/// Measures every case, printing progress to standard error.
pub fn measure_all(a: &ChainsArgs) -> Result<Option<Results>, String> {
    let models = a.out.join("models");
    std::fs::create_dir_all(&models)
        .map_err(|e| format!("cannot create {}: {e}", models.display()))?;
    let mut files = Vec::new();
    for (family, links) in cases(a) {
        files.push((family, links, write_models(&models, family, links)?));
    }
    if a.models_only {
        eprintln!("model files written to {}", models.display());
        return Ok(None);
    }
    let walker = walker_binary(&a.walker)?;
    let against = match &a.against {
        Some(p) => Some(walker_binary(&Some(p.clone()))?),
        None => None,
    };
    let limit = Duration::from_secs_f64(a.timeout);
    let sympy_version = if a.no_sympy {
        None
    } else {
        sympy::version(&a.python)
    };
    if sympy_version.is_none() && !a.no_sympy {
        eprintln!(
            "SymPy not found with `{}`: no SymPy baseline in this run",
            a.python
        );
    }
    let mut rows: Vec<Row> = Vec::new();
    for (family, links, (file, twin, names)) in files {
        // A longer chain of a family whose shorter chain was too slow is not run.
        let slower = rows
            .iter()
            .find(|r| r.family == family && r.links < links && r.cpu.too_slow())
            .map(|r| format!("N = {} ran past the limit", r.links));
        let skip_sympy = rows
            .iter()
            .find(|r| {
                r.family == family
                    && matches!(r.sympy, Some(Baseline::TimedOut(_) | Baseline::Skipped(_)))
            })
            .map(|r| Baseline::Skipped(format!("N = {} ran past the limit", r.links)));
        eprint!("{} ...", family.stem(links));
        let (cpu, out) = match &slower {
            Some(why) => (Time::Skipped(why.clone()), None),
            None => derive(&walker, &file, limit, a.repeat),
        };
        let (renamed, same) = if a.no_renamed || slower.is_some() {
            (None, None)
        } else if cpu.seconds().is_none() {
            let why = "the original did not finish".to_string();
            (Some(Time::Skipped(why)), None)
        } else {
            let (t, twin_out) = derive(&walker, &twin, limit, a.repeat);
            let same = match (&out, &twin_out) {
                (Some(x), Some(y)) => Some(same_equations(x, y, &names)),
                _ => None,
            };
            (Some(t), same)
        };
        // Our equations are held against SymPy's where that is quick.
        let compare = match &out {
            Some(text) if links <= COMPARE_UP_TO => {
                let p = models.join(format!("{}.derive.txt", family.stem(links)));
                std::fs::write(&p, text).ok().map(|_| p)
            }
            _ => None,
        };
        let sympy = match (&sympy_version, family) {
            (Some(_), Family::Chain) => Some(skip_sympy.unwrap_or_else(|| {
                let limit = Duration::from_secs_f64(a.sympy_timeout);
                sympy::chain(&a.python, links, limit, compare.as_deref())
            })),
            _ => None,
        };
        let against_run = against.as_ref().map(|bin| {
            let slow = rows.iter().find(|r| {
                r.family == family
                    && r.links < links
                    && r.against.as_ref().is_some_and(|(t, _)| t.too_slow())
            });
            if let Some(r) = slow {
                return (
                    Time::Skipped(format!("N = {} ran past the limit", r.links)),
                    None,
                );
            }
            let (t, other) = derive(bin, &file, limit, a.repeat);
            let same = match (&out, &other) {
                (Some(x), Some(y)) => Some(same_equations(x, y, &Names::identity())),
                _ => None,
            };
            (t, same)
        });
        let row = Row {
            against: against_run,
            family,
            links,
            bytes: out.as_ref().map(|o| o.len()),
            ops: out.as_deref().and_then(stance_ops),
            cpu,
            renamed,
            same,
            sympy,
        };
        eprintln!(" {}", crate::report::progress(&row));
        rows.push(row);
    }
    Ok(Some(Results {
        walker,
        against,
        repeat: a.repeat.max(1),
        cpu_time: crate::run::cpu_time_available(),
        sympy_version,
        rows,
    }))
}

#[cfg(test)]
mod tests {
    #[test]
    fn chain_lengths_parse_and_bad_ones_are_refused() {
        assert_eq!(super::lengths("2, 4,8"), Ok(vec![2, 4, 8]));
        assert_eq!(super::lengths("none"), Ok(vec![]));
        assert!(super::lengths("2,0").unwrap_err().contains("`0`"));
        assert!(super::lengths("two").is_err());
        assert_eq!(super::seconds("2.5"), Ok(2.5));
        for bad in ["-1", "0", "NaN", "inf", "1e9"] {
            assert!(super::seconds(bad).is_err(), "{bad}");
        }
    }
}

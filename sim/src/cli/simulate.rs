//! `walker simulate MODEL [--steps N] [--set NAME=VALUE]... [--init name=value,...] [--json]`.

use super::{model_path, CliError, ModelArg};
use crate::hybrid::{self, Options};
use serde_json::{json, Value};
use walker_generated::Walker;

/// Calls `$f::<M>($args)` with the generated model type `M` named `$name` (a model file stem),
/// through walker-generated's `dispatch!` registry; an unknown name is a usage error.
macro_rules! with_model {
    ($name:expr, $f:ident ( $($arg:expr),* )) => {
        match walker_generated::dispatch!($name, $f($($arg),*)) {
            Some(r) => r,
            None => Err(CliError::Usage(format!(
                "model `{}` has no generated dynamics in this build (simulated models: {}); \
                 a model file outside models/ must be copied there and the tool rebuilt",
                $name,
                walker_generated::MODELS.join(", ")
            ))),
        }
    };
}
pub(crate) use with_model;

#[derive(clap::Args, Debug)]
pub struct SimulateArgs {
    /// Model name in models/ (e.g. crossed_frames).
    pub model: ModelArg,
    /// Number of steps to take.
    #[arg(long, default_value_t = 10)]
    pub steps: usize,
    /// Set a parameter, e.g. --set eta=0.1 (repeatable).
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Post-impact initial state, e.g. --init theta1=-0.3,theta2=-1.2,theta1_dot=2,theta2_dot=3
    /// (components not given come from the model's cycle guess, or 0).
    #[arg(long)]
    pub init: Option<String>,
    /// Print one JSON object.
    #[arg(long)]
    pub json: bool,
    /// Also write the time history (coordinates, velocities, energy against time) to this folder
    /// as MODEL_simulation.svg/.png/.csv/.json.
    #[arg(long, value_name = "DIR")]
    pub plot: Option<std::path::PathBuf>,
}

/// The compiled walker a command-line model argument names. The simulator runs code generated
/// at build time, so the file must be the one that code came from: a path to another file of the
/// same name, or a model file edited since the last build, is an error, not a silent substitute.
pub(crate) fn model_stem(arg: &str) -> Result<String, CliError> {
    let path = model_path(arg)?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let Some((_, compiled)) = walker_generated::MODEL_HASHES
        .iter()
        .find(|(n, _)| *n == stem)
    else {
        return Ok(stem); // with_model! reports the unknown walker
    };
    let text = std::fs::read_to_string(&path).map_err(|e| CliError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    if walker_derive::model::source_hash(&text) != *compiled {
        return Err(CliError::Usage(format!(
            "{} differs from the model file `{stem}` was compiled from: the simulator runs generated code, \
             so copy the file to models/{stem}.toml and rebuild (cargo build --release), or give \
             parameters with --set",
            path.display()
        )));
    }
    Ok(stem)
}

fn parse_number(name: &str, v: &str) -> Result<f64, CliError> {
    v.trim()
        .parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| CliError::Usage(format!("`{name}={v}`: `{v}` is not a finite number")))
}

/// Parameters from `NAME=VALUE` settings, checked by `M::set`.
pub(crate) fn params<M: Walker>(set: &[String]) -> Result<M::Params, CliError> {
    let mut p = M::Params::default();
    for s in set {
        let (n, v) = s.split_once('=').ok_or_else(|| {
            CliError::Usage(format!("--set `{s}`: expected NAME=VALUE, e.g. eta=0.1"))
        })?;
        let n = n.trim();
        let v = parse_number(n, v)?;
        M::set(&mut p, n, v).map_err(|e| {
            let known: Vec<String> = M::parameters()
                .iter()
                .map(|i| {
                    if i.derived.is_empty() {
                        i.name.to_string()
                    } else {
                        format!("{} (derived)", i.name)
                    }
                })
                .collect();
            CliError::Usage(format!(
                "--set {n}: {e}; parameters of {}: {}",
                M::NAME,
                known.join(", ")
            ))
        })?;
    }
    Ok(p)
}

/// A state from `name=value,...` on top of `base`.
pub(crate) fn state<M: Walker>(
    spec: &str,
    base: M::State,
    flag: &str,
) -> Result<M::State, CliError> {
    let mut x = base;
    let names = M::state_names();
    for item in spec.split(',').filter(|s| !s.trim().is_empty()) {
        let (n, v) = item
            .split_once('=')
            .ok_or_else(|| CliError::Usage(format!("{flag} `{item}`: expected name=value")))?;
        let n = n.trim();
        let i = names.iter().position(|k| *k == n).ok_or_else(|| {
            CliError::Usage(format!(
                "{flag}: unknown state component `{n}`; the state of {} is {}",
                M::NAME,
                names.join(", ")
            ))
        })?;
        x.as_mut()[i] = parse_number(n, v)?;
    }
    Ok(x)
}

/// A state as a JSON object keyed by state names.
pub(crate) fn state_json<M: Walker>(x: &M::State) -> Value {
    let mut o = serde_json::Map::new();
    for (n, v) in M::state_names().iter().zip(x.as_ref()) {
        o.insert(n.to_string(), json!(v));
    }
    Value::Object(o)
}

pub(crate) fn descriptors_json<M: Walker>(d: &[f64]) -> Value {
    let mut o = serde_json::Map::new();
    for (n, v) in M::descriptor_names().iter().zip(d) {
        o.insert(n.to_string(), json!(v));
    }
    Value::Object(o)
}

fn outcome_json(o: &hybrid::Outcome) -> Value {
    use hybrid::Outcome::*;
    match o {
        Walking => json!({"kind": "walking"}),
        FellBackward { step, t } => json!({"kind": "fell_backward", "step": step, "t": t}),
        FellForward { step, t } => json!({"kind": "fell_forward", "step": step, "t": t}),
        ContactViolation { step, contact, t } => {
            json!({"kind": "contact_violation", "step": step, "contact": contact, "t": t})
        }
        ImpulsePulls { step } => json!({"kind": "impulse_pulls", "step": step}),
        StepLimit { step } => json!({"kind": "step_limit", "step": step}),
        IntegratorFailure { step, reason } => {
            json!({"kind": "integrator_failure", "step": step, "reason": reason})
        }
    }
}

fn run_model<M: Walker>(a: &SimulateArgs) -> Result<String, CliError> {
    let p = params::<M>(&a.set)?;
    let base = M::guess().unwrap_or_default();
    let x0 = match &a.init {
        Some(s) => state::<M>(s, base, "--init")?,
        None => base,
    };
    let x0 = if x0.as_ref().iter().all(|v| *v == 0.0) {
        // No guess and no --init: start from a walking state found from the impact posture.
        crate::analysis::posture_start::<M>(&p, &Options::default()).map_err(|e| {
            CliError::NoResult(format!(
                "{}: no [cycle] guess, and no walking start found from the impact posture ({e}); give one with --init {}",
                M::NAME,
                M::state_names()
                    .iter()
                    .map(|n| format!("{n}=..."))
                    .collect::<Vec<_>>()
                    .join(",")
            ))
        })?
    } else {
        x0
    };
    let sim = hybrid::simulate::<M>(&p, &x0, a.steps, &Options::default(), a.plot.is_some());
    let mut written = String::new();
    if let (Some(dir), Some(tr)) = (&a.plot, &sim.trajectory) {
        let name = format!("{}_simulation", M::NAME);
        let title = format!("{}: {} ({} steps)", M::NAME, sim.outcome, sim.steps.len());
        let fig = crate::reproduce::history_figure::<M>(&name, &title, tr);
        let w = crate::plot::write_figure(&fig, dir).map_err(|e| CliError::Io {
            path: dir.display().to_string(),
            message: e.to_string(),
        })?;
        for f in &w.files {
            written.push_str(&format!("wrote {}\n", f.display()));
        }
    }
    let alpha = M::descriptor_names().iter().position(|n| *n == "alpha");
    if a.json {
        let steps: Vec<Value> = sim
            .steps
            .iter()
            .enumerate()
            .map(|(k, r)| {
                json!({
                    "step": k,
                    "period": r.step_period,
                    "length": r.step_length,
                    "speed": r.speed,
                    "descriptors": descriptors_json::<M>(&r.descriptors),
                    "nu": if r.nu.is_finite() { json!(r.nu) } else { Value::Null },
                    "eps": r.eps,
                    "energy_before": r.energy_before,
                    "energy_after": r.energy_after,
                    "post": state_json::<M>(&r.post),
                })
            })
            .collect();
        let out = json!({
            "model": M::NAME,
            "initial": state_json::<M>(&x0),
            "steps": steps,
            "outcome": outcome_json(&sim.outcome),
            "plot_files": written.lines().map(|l| l.trim_start_matches("wrote ")).collect::<Vec<_>>(),
        });
        return Ok(serde_json::to_string_pretty(&out).expect("JSON of numbers") + "\n");
    }
    let mut s = format!(
        "{:>5} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12}\n",
        "step", "period[s]", "length[m]", "speed[m/s]", "alpha[rad]", "nu", "eps"
    );
    for (k, r) in sim.steps.iter().enumerate() {
        let al = alpha.map(|i| r.descriptors[i]).unwrap_or(f64::NAN);
        s.push_str(&format!(
            "{k:>5} {:>12.6} {:>12.6} {:>12.6} {:>12.6} {:>12.6} {:>12.6}\n",
            r.step_period, r.step_length, r.speed, al, r.nu, r.eps
        ));
    }
    s.push_str(&format!("outcome: {}\n", sim.outcome));
    s.push_str(&written);
    Ok(s)
}

pub fn run(a: &SimulateArgs) -> Result<String, CliError> {
    let stem = model_stem(&a.model)?;
    with_model!(stem.as_str(), run_model(a))
}

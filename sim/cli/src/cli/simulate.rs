//! `walker simulate MODEL [--steps N] [--set NAME=VALUE]... [--init name=value,...] [--json]`.

use super::tolerance::ToleranceArgs;
use super::{model_path, CliError, ModelArg, Models};
use serde_json::{json, Value};
use walker_sim::hybrid;
use walker_sim::model::{GaitDescriptor, State, Walker};

#[derive(clap::Args, Debug)]
pub struct SimulateArgs {
    /// The model: a name (e.g. crossed_frames; looked up in $WALKER_MODELS if set, else in
    /// ./models/ when the current folder has one, then in the models this binary was built from) or
    /// a model file's path (NAME.toml, with the contents the model was compiled from).
    pub model: ModelArg,
    /// Number of steps to take (1 to 1,000,000; a fall ends the run earlier).
    #[arg(long, default_value_t = 10)]
    pub steps: usize,
    /// Set a parameter, e.g. --set eta=0.1 (repeatable, or comma-separated: m=3,mh=4). The start
    /// stays the model file's [cycle] guess, made for the file's own values: at others, give
    /// --init too (the section `walker cycle MODEL --set ...` prints is the cycle's start).
    #[arg(long = "set", value_name = "NAME=VALUE", value_delimiter = ',')]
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
    /// No progress bar (it is drawn on stderr when stderr is a terminal).
    #[arg(long)]
    pub quiet: bool,
    #[command(flatten)]
    pub tol: ToleranceArgs,
}

/// The compiled walker a command-line model argument names. The simulator runs code generated
/// at build time, so the file must be the one that code came from: a path to another file of the
/// same name, or a model file edited since the last build, is an error, not a silent substitute.
/// An unknown name is a usage error that lists the compiled walkers.
pub(crate) fn compiled<'a>(models: Models<'a>, arg: &str) -> Result<&'a dyn Walker, CliError> {
    let path = model_path(arg)?;
    let stem = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let Some(w) = models.iter().copied().find(|w| w.name() == stem) else {
        let names: Vec<&str> = models.iter().map(|w| w.name()).collect();
        // A model file without an `[impact]` is derived (its equations) but has no step to
        // simulate: no walker is generated for it, wherever the file is.
        let derive_only = std::fs::read_to_string(&path)
            .ok()
            .and_then(|text| {
                walker_derive::model::parse_model(&path.display().to_string(), &text).ok()
            })
            .is_some_and(|m| m.impact.is_none());
        if derive_only {
            return Err(CliError::Usage(format!(
                "model `{stem}` declares no [impact], so it has no step to simulate: `walker derive \
                 {arg}` prints its equations (simulated models: {})",
                names.join(", ")
            )));
        }
        return Err(CliError::Usage(format!(
            "model `{stem}` has no generated dynamics in this build (simulated models: {}); \
             a model file outside models/ must be copied there and the tool rebuilt",
            names.join(", ")
        )));
    };
    let text = std::fs::read_to_string(&path).map_err(|e| CliError::Io {
        path: path.display().to_string(),
        message: e.to_string(),
    })?;
    if walker_derive::model::source_hash(&text) != w.model_hash() {
        // Shown without `..` (a name is looked up in `sim/cli/../../models`).
        let shown = std::fs::canonicalize(&path).unwrap_or_else(|_| path.clone());
        let what = if super::models::is_builtin_file(&path, &stem) {
            "was edited since the tool was built: the simulator runs the code generated from the \
             file at build time, so rebuild (cargo build --release) to derive the edit"
                .to_string()
        } else {
            format!(
                "differs from the model file `{stem}` was compiled from: the simulator runs \
                 generated code, so copy the file to models/{stem}.toml and rebuild (cargo build \
                 --release)"
            )
        };
        return Err(CliError::Usage(format!(
            "{} {what}, or give parameters with --set",
            shown.display()
        )));
    }
    Ok(w)
}

/// The model's `[cycle]` guess, or the zero state.
pub(crate) fn guess_or_zero(w: &dyn Walker) -> Result<State, CliError> {
    w.guess()
        .and_then(State::from_slice)
        .or_else(|| State::zeros(w.dof()))
        .ok_or_else(|| {
            CliError::Usage(format!(
                "model `{}` has more coordinates than the simulator supports ({})",
                w.name(),
                walker_sim::model::MAX_DOF
            ))
        })
}

fn parse_number(name: &str, v: &str) -> Result<f64, CliError> {
    walker_sim::number::finite(v).map_err(|why| CliError::Usage(format!("`{name}={v}`: {why}")))
}

/// ` --set A=1 --set B=2` for the settings given, to repeat them in a suggested command.
pub(crate) fn settings_text(set: &[String]) -> String {
    set.iter().map(|s| format!(" --set {s}")).collect()
}

/// `NAME=VALUE` settings, each name once, the values finite.
pub(crate) fn parse_settings(set: &[String]) -> Result<Vec<(&str, f64)>, CliError> {
    let mut given: Vec<(&str, f64)> = Vec::new();
    for s in set {
        let (n, v) = s.split_once('=').ok_or_else(|| {
            CliError::Usage(format!("--set `{s}`: expected NAME=VALUE, e.g. eta=0.1"))
        })?;
        let n = n.trim();
        if given.iter().any(|(g, _)| *g == n) {
            return Err(CliError::Usage(format!(
                "--set {n} is given twice; give each parameter once"
            )));
        }
        given.push((n, parse_number(n, v)?));
    }
    Ok(given)
}

/// The model with parameters from `NAME=VALUE` settings, checked by [`Walker::set_all`].
pub(crate) fn params(w: &dyn Walker, set: &[String]) -> Result<Box<dyn Walker>, CliError> {
    params_with(w, set, &[], "--set")
}

/// The model with the `NAME=VALUE` settings and the values `extra` (which option `flag` gives,
/// such as a grid's end) set as one change ([`Walker::set_all`]): the quantities that keep a
/// sign are checked with every value in, so neither the order of the settings nor the values
/// the others have alone matter (`--set ro=0.05` is an annulus only with the grid's ri).
pub(crate) fn params_with(
    w: &dyn Walker,
    set: &[String],
    extra: &[(&str, f64)],
    flag: &str,
) -> Result<Box<dyn Walker>, CliError> {
    let given = parse_settings(set)?;
    let mut all = given.clone();
    all.extend_from_slice(extra);
    let mut p = w.boxed();
    p.set_all(&all).map_err(|e| match e.parameter() {
        Some(n) if extra.iter().any(|(x, _)| *x == n) => set_error(w, flag, n, &e),
        Some(n) => set_error(w, "--set", n, &e),
        None => {
            // Refused together: named by where the values came from.
            let names: Vec<&str> = all.iter().map(|(n, _)| *n).collect();
            let from = match (given.is_empty(), extra.is_empty()) {
                (false, true) => "--set".to_string(),
                (true, false) => flag.to_string(),
                _ => format!("--set and {flag}"),
            };
            set_error(w, &from, &names.join(","), &e)
        }
    })?;
    Ok(p)
}

/// The model a grid command over parameter `name` starts from (its cycle, its guess): the model
/// with the `NAME=VALUE` settings, and where those alone break a sign rule that the grid's values
/// mend (`--set ro=0.05` with a grid of ri below it), the model with `name` at the grid's first
/// value `from` as well (the bool says so). Every error of the settings themselves is reported.
pub(crate) fn grid_base(
    w: &dyn Walker,
    set: &[String],
    name: &str,
    from: f64,
) -> Result<(Box<dyn Walker>, bool), CliError> {
    match params(w, set) {
        Ok(p) => Ok((p, false)),
        Err(e) => match params_with(w, set, &[(name, from)], "--param") {
            Ok(p) => Ok((p, true)),
            // Not mended by the grid's value either: the settings' own error.
            Err(_) => Err(e),
        },
    }
}

/// `FLAG NAME: why; parameters of MODEL: ...`: a value that `flag` gave parameter `name` and
/// `w` refused.
pub(crate) fn set_error(
    w: &dyn Walker,
    flag: &str,
    name: &str,
    e: &walker_sim::model::SetError,
) -> CliError {
    // A typo or a letter of the wrong case (`M` for `m`): the likely name first.
    let hint = match e {
        walker_sim::model::SetError::Unknown(_) => {
            walker_derive::model::suggest(name, w.parameters().iter().map(|i| i.name))
                .map(|k| format!(" (did you mean `{k}`?)"))
                .unwrap_or_default()
        }
        _ => String::new(),
    };
    CliError::Usage(format!(
        "{flag} {name}: {e}{hint}; parameters of {}: {}",
        w.name(),
        parameter_list(w)
    ))
}

/// The model's parameters for a message, comma-separated, each derived one marked
/// `(derived)` (it follows from the others and cannot be set).
pub(crate) fn parameter_list(w: &dyn Walker) -> String {
    let names: Vec<String> = w
        .parameters()
        .iter()
        .map(|i| {
            if i.derived.is_empty() {
                i.name.to_string()
            } else {
                format!("{} (derived)", i.name)
            }
        })
        .collect();
    names.join(", ")
}

/// A state from `name=value,...` on top of `base`.
pub(crate) fn state(
    w: &dyn Walker,
    spec: &str,
    base: State,
    flag: &str,
) -> Result<State, CliError> {
    let mut x = base;
    let names = w.state_names();
    let mut given: Vec<&str> = Vec::new();
    for item in spec.split(',').filter(|s| !s.trim().is_empty()) {
        let (n, v) = item
            .split_once('=')
            .ok_or_else(|| CliError::Usage(format!("{flag} `{item}`: expected name=value")))?;
        let n = n.trim();
        let i = names.iter().position(|k| *k == n).ok_or_else(|| {
            CliError::Usage(format!(
                "{flag}: unknown state component `{n}`; the state of {} is {}",
                w.name(),
                names.join(", ")
            ))
        })?;
        if given.contains(&n) {
            return Err(CliError::Usage(format!(
                "{flag}: `{n}` is given twice; give each state component once"
            )));
        }
        given.push(n);
        x[i] = parse_number(n, v)?;
    }
    if given.is_empty() {
        return Err(CliError::Usage(format!(
            "{flag} `{spec}`: no name=value given; the state of {} is {}",
            w.name(),
            names.join(", ")
        )));
    }
    Ok(x)
}

/// Refuses an impossible start (see [`super::start::problem`]).
fn check_start(w: &dyn Walker, x: &State) -> Result<(), CliError> {
    match super::start::problem(w, x) {
        Some(why) if w.guess().is_some() => Err(CliError::Usage(format!(
            "--init {why} (the components --init does not name come from the model's [cycle] guess)"
        ))),
        Some(why) => Err(CliError::Usage(format!(
            "--init {why} (the components --init does not name are 0)"
        ))),
        None => Ok(()),
    }
}

/// A state as a JSON object keyed by state names.
pub(crate) fn state_json(w: &dyn Walker, x: &State) -> Value {
    let mut o = serde_json::Map::new();
    for (n, v) in w.state_names().iter().zip(x.as_ref()) {
        o.insert(n.to_string(), json!(v));
    }
    Value::Object(o)
}

pub(crate) fn descriptors_json(w: &dyn Walker, d: &[f64]) -> Value {
    let mut o = serde_json::Map::new();
    for (n, v) in w.descriptor_names().iter().zip(d) {
        o.insert(n.to_string(), json!(v));
    }
    Value::Object(o)
}

fn outcome_json(o: &hybrid::Outcome) -> Value {
    use hybrid::Outcome::*;
    // The kind names come from `Outcome::kind`, the one list of them; the fields per variant.
    let mut v = match o {
        Walking => json!({}),
        FellBackward { step, t } | FellForward { step, t } => json!({"step": step, "t": t}),
        Fall { step, fall, doc, t } => json!({"step": step, "fall": fall, "doc": doc, "t": t}),
        ContactViolation {
            step,
            contact,
            t,
            scuff,
        } => json!({"step": step, "contact": contact, "t": t, "scuff": scuff}),
        GroundPulls { step, contact, t } => json!({"step": step, "contact": contact, "t": t}),
        ImpulsePulls { step } | StepLimit { step } => json!({"step": step}),
        TransitionPulls {
            step,
            transition,
            t,
        } => {
            json!({"step": step, "transition": transition, "t": t})
        }
        LiftOffSlips {
            step,
            contact,
            t,
            tangential,
        } => json!({"step": step, "contact": contact, "t": t, "tangential_force": tangential}),
        ImpactGainsEnergy { step, eps } => json!({"step": step, "eps": eps}),
        RelabelMismatch { step, distance } => json!({"step": step, "distance": distance}),
        IntegratorFailure { step, reason } => json!({"step": step, "reason": reason}),
    };
    v["kind"] = json!(o.kind());
    v
}

/// The most steps `walker simulate` takes: it keeps every step's record (and prints a row of
/// each), so a stable walker asked for 10^11 steps grew without bound (140 MB in 10 s) and
/// printed nothing.
const MAX_STEPS: usize = 1_000_000;

fn run_model(w: &dyn Walker, a: &SimulateArgs) -> Result<String, CliError> {
    if a.steps == 0 {
        return Err(CliError::Usage(
            "--steps must be at least 1 (the number of steps to take)".into(),
        ));
    }
    if a.steps > MAX_STEPS {
        return Err(CliError::Usage(format!(
            "--steps {} is more steps than simulate keeps (at most {MAX_STEPS}: each is a row of its output, about 1 kB in memory, and a walker on a stable gait walks them all); for a longer run use `walker batch {} --starts FILE --steps K`, which keeps each start's outcome alone",
            a.steps,
            w.name()
        )));
    }
    let p = params(w, &a.set)?;
    let opts = a.tol.options(w);
    let base = guess_or_zero(w)?;
    let x0 = match &a.init {
        Some(s) => {
            let x = state(w, s, base, "--init")?;
            check_start(&*p, &x)?;
            x
        }
        None => base,
    };
    // No --init and no guess: search (an --init of zeros is taken as given).
    let x0 = if a.init.is_none() && x0.as_ref().iter().all(|v| *v == 0.0) {
        // No guess and no --init: start from a walking state found from the impact posture.
        walker_sim::analysis::posture_start(&*p, &opts).map_err(|e| {
            CliError::NoResult(format!(
                "{}: no [cycle] guess, and no walking start found from the impact posture ({e}); give one with --init {}{}",
                w.name(),
                w.state_names()
                    .iter()
                    .map(|n| format!("{n}=..."))
                    .collect::<Vec<_>>()
                    .join(","),
                // With settings, `walker cycle` follows the cycle from the file's values, where
                // a search from the posture (the same as here) may find none.
                if a.set.is_empty() {
                    String::new()
                } else {
                    format!(
                        " (`walker cycle {}{} --json` also follows the cycle by continuation from the model file's parameter values, and prints its post-impact `section`)",
                        w.name(),
                        settings_text(&a.set)
                    )
                }
            ))
        })?
    } else {
        x0
    };
    let bar = super::progress::Bar::with_template(
        a.quiet,
        "{msg} [{bar:30}] {pos}/{len} steps ({elapsed}, eta {eta})",
    );
    let sim = hybrid::simulate_reporting(&*p, &x0, a.steps, &opts, a.plot.is_some(), &bar);
    let mut written = String::new();
    if let (Some(dir), Some(tr)) = (&a.plot, &sim.trajectory) {
        let name = format!("{}_simulation", w.name());
        let title = format!("{}: {} ({} steps)", w.name(), sim.outcome, sim.steps.len());
        let mut fig = crate::reproduce::history_figure(w, &name, &title, tr);
        crate::reproduce::add_spring_lengths(&mut fig, &*p, tr, &sim.steps);
        crate::reproduce::shade_phases(&mut fig, w, &sim.steps);
        let files = walker_sim::plot::write_figure(&fig, dir)?;
        for f in &files.files {
            written.push_str(&format!("wrote {}\n", f.display()));
        }
    }
    // The gait descriptor and the energy-loss ratio as the model file names them (alpha, nu for
    // the paper's walker); a model without one prints `-` in its column (null in the JSON).
    let gait = GaitDescriptor::of(w);
    let ratio = w.velocity_ratio();
    let ratio_name = ratio.map_or("nu", |r| r.name);
    if a.json {
        let steps: Vec<Value> = sim
            .steps
            .iter()
            .enumerate()
            .map(|(k, r)| {
                json!({
                    "step": k,
                    "step_period": r.step_period,
                    "length": r.step_length,
                    "speed": r.speed,
                    "descriptors": descriptors_json(w, &r.descriptors),
                    ratio_name: if r.nu.is_finite() { json!(r.nu) } else { Value::Null },
                    "eps": r.eps,
                    "energy_before": r.energy_before,
                    "energy_after": r.energy_after,
                    "impact_loss": r.impact_loss,
                    "post": state_json(w, &r.post),
                    "phases": r.phases.iter().map(|p| json!({"name": w.phase_names()[p.phase], "start": p.start, "end": p.end})).collect::<Vec<_>>(),
                })
            })
            .collect();
        let out = json!({
            "model": w.name(),
            "initial": state_json(w, &x0),
            "steps": steps,
            "outcome": outcome_json(&sim.outcome),
            "plot_files": written.lines().map(|l| l.trim_start_matches("wrote ")).collect::<Vec<_>>(),
        });
        return finished(
            &sim.outcome,
            serde_json::to_string_pretty(&out).expect("JSON of numbers") + "\n",
        );
    }
    let mut s = format!(
        "{:>5} {:>12} {:>12} {:>12} {:>12} {:>12} {:>12}\n",
        "step",
        "period[s]",
        "length[m]",
        "speed[m/s]",
        gait.map_or("descriptor".into(), |g| g.column()),
        ratio_name,
        "eps"
    );
    // A value the model does not have (no descriptor, no energy-loss ratio): `-`.
    let cell = |v: f64| {
        if v.is_nan() {
            format!("{:>12}", "-")
        } else {
            format!("{v:>12.6}")
        }
    };
    for (k, r) in sim.steps.iter().enumerate() {
        let al = gait.map_or(f64::NAN, |g| r.descriptors[g.index]);
        s.push_str(&format!(
            "{k:>5} {:>12.6} {:>12.6} {:>12.6} {} {} {}\n",
            r.step_period,
            r.step_length,
            r.speed,
            cell(al),
            cell(r.nu),
            cell(r.eps)
        ));
        if w.phase_names().len() > 1 {
            let spans: Vec<String> = r
                .phases
                .iter()
                .map(|p| format!("{} {:.6}-{:.6} s", w.phase_names()[p.phase], p.start, p.end))
                .collect();
            s.push_str(&format!("      phases: {}\n", spans.join(", ")));
        }
    }
    s.push_str(&format!("outcome: {}\n", sim.outcome));
    s.push_str(&written);
    finished(&sim.outcome, s)
}

/// The printed `output` of a run that ended in `outcome`: `Ok` for a walk and for the walker's
/// own ends (a fall), [`CliError::Failed`] (printed all the same, exit code 1) where the
/// computation or the model failed ([`hybrid::Outcome::is_failure`]).
fn finished(outcome: &hybrid::Outcome, output: String) -> Result<String, CliError> {
    if outcome.is_failure() {
        return Err(CliError::Failed {
            output,
            reason: format!(
                "the simulation stopped at a failure of the computation or the model, not of the \
                 walker: {} (the outcome and the steps before it are printed)",
                outcome.kind().replace('_', " ")
            ),
        });
    }
    Ok(output)
}

pub fn run(models: Models, a: &SimulateArgs) -> Result<String, CliError> {
    run_model(compiled(models, &a.model)?, a)
}

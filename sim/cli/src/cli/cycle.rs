//! `walker cycle MODEL [--set NAME=VALUE]... [--guess name=value,...] [--period K] [--json] [--quiet]`.

use super::progress::Bar;
use super::simulate::{compiled, descriptors_json, guess_or_zero, params, state, state_json};
use super::tolerance::ToleranceArgs;
use super::{CliError, ModelArg, Models};
use serde_json::json;
use walker_sim::analysis::{self, CycleOptions, CycleResult};
use walker_sim::hybrid;
use walker_sim::model::Walker;
use walker_sim::progress::Progress;

#[derive(clap::Args, Debug)]
pub struct CycleArgs {
    /// The model: a name (e.g. crossed_frames; looked up in $WALKER_MODELS if set, else in
    /// ./models/ when the current folder has one, then in the models this binary was built from) or
    /// a model file's path (NAME.toml, with the contents the model was compiled from).
    pub model: ModelArg,
    /// Set a parameter, e.g. --set eta=0.1 (repeatable, or comma-separated: m=3,mh=4).
    #[arg(long = "set", value_name = "NAME=VALUE", value_delimiter = ',')]
    pub set: Vec<String>,
    /// Starting post-impact state, e.g. --guess theta1=-0.37,theta2=-1.2,theta1_dot=2.3,theta2_dot=3
    /// (on top of the model's [cycle] guess).
    #[arg(long)]
    pub guess: Option<String>,
    /// Period k of the cycle: the number of steps per cycle (a fixed point of P^k); not the step
    /// period in seconds. `--steps-per-cycle` is the same flag.
    #[arg(long, alias = "steps-per-cycle", default_value_t = 1)]
    pub period: usize,
    /// Print one JSON object: `found` (how: `guess`, `model_guess`, `posture_search` or
    /// `continuation`), `steps_per_cycle` (the k of a period-k cycle), `section`,
    /// `step_period` [s] and `step_length` [m] (for --period K above 1, the K steps' totals: the
    /// cycle's period and length), `speed` [m/s], `descriptors` (at the first heel strike),
    /// `multipliers` (the eigenvalues of a central-difference Jacobian of the map integrated 100
    /// times more tightly than --rtol, to 1e-13 at most: good to 1e-9 to 1e-8 relative at the
    /// default; the section's structural zeros come out as noise of that size), `stable`, `residual`
    /// (|P^k(x) - x| of the map as integrated, near rounding: the cycle's own error is the
    /// integration's, set by --rtol), `ground_contact` (`unilateral`: the cycle was searched
    /// with the ground only pushing; `bilateral`: with the stance contact held whatever its force,
    /// from the model file or `--unilateral` / `--bilateral`), `min_normal_force` (`value` [N], `t`
    /// [s] from the cycle's start, `step`, `contact`: the smallest normal force of the stance
    /// contact over the cycle, or of the ground's total, contact "all ground contacts", where no
    /// contact is at the origin; below 0 the ground would have to pull), `phases` (each with its
    /// duration [s]); a model with springs adds `springs` (each spring's `rest_length` and largest
    /// `max_compression` [m] while it acts, with `t` and `step`), one with telescopic spokes
    /// `spokes` (each loaded tip's `min_normal_force` [N] and `max_friction_ratio`), one with
    /// spring legs `legs` (the same for each leg's foot while it acts), one with pinned contacts
    /// `pins` (the same for each while it is pinned), a conservative one `energy` [J] and
    /// `energy_multiplier`.
    #[arg(long)]
    pub json: bool,
    /// No progress bar (it is drawn on stderr, only when stderr is a terminal, while a cycle is
    /// continued from the model file's values to the --set ones).
    #[arg(long)]
    pub quiet: bool,
    #[command(flatten)]
    pub tol: ToleranceArgs,
}

/// How `walker cycle` found its cycle (what it says, since at other parameter values than the
/// model file's the start decides which gait is found).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Found {
    /// Newton from `--guess` (on top of the model file's guess).
    Guess,
    /// Newton from the model file's `[cycle] guess`.
    ModelGuess,
    /// A multi-start search from the impact posture (no guess anywhere).
    PostureSearch,
    /// Continuation from the model file's parameter values, after Newton from the model
    /// file's guess (or, `searched`, a multi-start search, the file having no guess) found none.
    Continuation { searched: bool },
}

impl Found {
    /// Its key in `--json`.
    fn key(self) -> &'static str {
        match self {
            Found::Guess => "guess",
            Found::ModelGuess => "model_guess",
            Found::PostureSearch => "posture_search",
            Found::Continuation { .. } => "continuation",
        }
    }

    /// The line `walker cycle` prints; `set`: whether parameters were set.
    fn said(self, set: bool) -> String {
        let how = match self {
            Found::Guess => "by Newton from --guess",
            Found::ModelGuess => "by Newton from the model file's [cycle] guess",
            Found::PostureSearch => {
                "by a multi-start search from the impact posture (the model file has no [cycle] \
                 guess)"
            }
            Found::Continuation { searched } if searched => {
                "by continuation from the model file's parameter values (a multi-start search from \
                 the impact posture found no cycle at these; the model file has no [cycle] guess)"
            }
            Found::Continuation { .. } => {
                "by continuation from the model file's parameter values (from its [cycle] guess no \
                 cycle was found at these)"
            }
        };
        let note = if set && self == Found::ModelGuess {
            "; the guess is for the model file's own parameter values, so at those set here it \
             may reach another gait than the one `walker sweep` follows from them (give --guess, \
             or sweep, to pick one)"
        } else {
            ""
        };
        format!("found {how}{note}\n")
    }
}

/// The cycle `walker cycle` finds, and how it found it: a search from `--guess` (on top of the
/// model's guess), from the model's guess, or (no guess at all) a multi-start search from the
/// impact posture; with settings and no `--guess`, continuation from the model file's values
/// when that fails. `w` is the model at its file's values, `p` with the settings applied.
pub(crate) fn find(
    w: &dyn Walker,
    p: &dyn Walker,
    guess: Option<&str>,
    has_settings: bool,
    opts: &CycleOptions,
    progress: &dyn Progress,
) -> Result<(CycleResult, Found), CliError> {
    let base = guess_or_zero(w)?;
    let x0 = match guess {
        Some(s) => state(w, s, base, "--guess")?,
        None => base,
    };
    // No guess in the model file and none given (a state of zeros given with `--guess` is a
    // guess like any other: it was taken for none, and the multi-start search ran unsaid).
    let no_guess = guess.is_none() && x0.as_ref().iter().all(|v| *v == 0.0);
    let searched = if no_guess {
        // No guess anywhere: a multi-start search from the impact posture.
        analysis::posture_start(p, &opts.sim)
            .map_err(|e| {
                format!(
                    "no [cycle] guess in the model file and the multi-start search found no walking start ({e}); give a start near the cycle: `--guess` to walker cycle, or a `[cycle] guess` in the model file for every command"
                )
            })
            .and_then(|x| analysis::search_cycle(p, &x, opts).map_err(|e| e.to_string()))
    } else {
        analysis::search_cycle(p, &x0, opts).map_err(|e| e.to_string())
    };
    // Why the start may have failed, where it is impossible (a guess in degrees: an angle past a
    // half turn), for the error: the search itself only says how the walker did not walk.
    let start_problem = || {
        let whose = if guess.is_some() {
            "--guess (on top of the model file's guess)"
        } else {
            "the model file's [cycle] guess"
        };
        (!no_guess)
            .then(|| super::start::problem(p, &x0))
            .flatten()
            .map(|why| format!("; the start, {whose}, {why}"))
            .unwrap_or_default()
    };
    let how = match (guess, no_guess) {
        (Some(_), _) => Found::Guess,
        (None, true) => Found::PostureSearch,
        (None, false) => Found::ModelGuess,
    };
    match searched {
        Ok(c) => Ok((c, how)),
        // With --set and no --guess: follow the cycle from where the model file's values walk
        // (past a period doubling no run settles, but the unstable cycle is there).
        Err(first) if guess.is_none() && has_settings => {
            let found = analysis::cycle_by_continuation_reporting(w, p, opts, progress);
            progress.finish();
            let how = Found::Continuation { searched: no_guess };
            found.map(|c| (c, how)).map_err(|e| {
                CliError::NoResult(format!(
                    "{}: no cycle found: {first}; and by continuation from the model file's parameter values: {e}{}",
                    w.name(),
                    start_problem()
                ))
            })
        }
        Err(first) => Err(CliError::NoResult(format!(
            "{}: {first}{}",
            w.name(),
            start_problem()
        ))),
    }
}

/// ` UNIT` after a printed value, or nothing where the unit is unknown or none.
/// The shortest proper period j of the period-k cycle `c` (a divisor of k) whose j steps
/// already bring the section state back (to 1e-6 in every component), with that distance.
fn shorter_period(w: &dyn Walker, c: &CycleResult, opts: &hybrid::Options) -> Option<(usize, f64)> {
    let k = c.period;
    (1..k).filter(|j| k.is_multiple_of(*j)).find_map(|j| {
        let mut x = c.section;
        for _ in 0..j {
            match hybrid::step(w, &x, opts) {
                hybrid::StepOutcome::Strike { post, .. } => x = post,
                _ => return None,
            }
        }
        let d = x
            .iter()
            .zip(c.section.iter())
            .fold(0.0_f64, |m, (a, b)| m.max((a - b).abs()));
        (d < 1e-6).then_some((j, d))
    })
}

fn run_model(w: &dyn Walker, a: &CycleArgs) -> Result<String, CliError> {
    if a.period == 0 {
        return Err(CliError::Usage("--period must be at least 1".into()));
    }
    super::limits::at_most(
        "--period",
        a.period,
        super::limits::MAX_PERIOD,
        "each Newton iteration on P^k walks k steps for every column of its Jacobian",
    )?;
    let p = params(w, &a.set)?;
    let opts = CycleOptions {
        period: a.period,
        sim: a.tol.options(w),
        ..CycleOptions::default()
    };
    let bar = Bar::fraction(a.quiet);
    let (c, how) = find(w, &*p, a.guess.as_deref(), !a.set.is_empty(), &opts, &bar)?;
    if let Some((j, d)) = shorter_period(&*p, &c, &opts.sim) {
        return Err(CliError::NoResult(format!(
            "{}: Newton on P^{k} returned a period-{j} cycle (|P^{j}(x*) - x*| = {d:.1e}), not a period-{k} one: `walker cycle {} --period {j}` with the same settings describes it; a period-{k} cycle needs a --guess near it (a post-impact state of a walk that has settled onto it: the `post` of a late step of `walker simulate {} --steps 100 --json` with the same settings, started a little off the period-1 cycle)",
            w.name(),
            w.name(),
            w.name(),
            k = c.period
        )));
    }
    if a.json {
        let mut out = json!({
            "found": how.key(),
            "steps_per_cycle": c.period,
            "section": state_json(w, &c.section),
            "step_period": c.step_period,
            "step_length": c.step_length,
            "speed": c.speed,
            "descriptors": descriptors_json(w, &c.descriptors),
            "multipliers": c.multipliers.iter().map(|(re, im)| json!({"re": re, "im": im})).collect::<Vec<_>>(),
            "stable": c.stable,
            "residual": c.residual,
            "min_normal_force": normal_force_json(&*p, &c, &opts),
            "let_through_ahead": let_through(&*p, &c, &opts).map_or(serde_json::Value::Null, |l| {
                json!({"contact": l.contact, "depth": l.depth, "ahead": l.ahead, "t": l.t, "step": l.step})
            }),
            "ground_contact": ground_contact(opts.sim.unilateral),
            "phases": phases(&*p, &c, &opts).iter().map(|(k, name, d)| json!({"step": k, "name": name, "duration": d})).collect::<Vec<_>>(),
        });
        if !p.spring_names().is_empty() {
            out["springs"] = springs_json(&*p, &c, &opts);
        }
        let ground =
            analysis::ground_forces(&*p, &c.section, c.period, &opts.sim).unwrap_or_default();
        for (key, forces) in [
            ("spokes", ground.spokes),
            ("legs", ground.legs),
            ("pins", ground.pins),
        ] {
            if !forces.is_empty() {
                out[key] = json!(forces
                    .iter()
                    .map(|k| {
                        let at = |a: &analysis::AtTime| json!({"value": a.value, "t": a.t, "step": a.step});
                        json!({"name": k.spoke, "min_normal_force": at(&k.min_normal), "max_friction_ratio": at(&k.max_friction_ratio)})
                    })
                    .collect::<Vec<_>>());
            }
        }
        if let Some((re, im)) = c.energy_multiplier {
            // A conservative model: its total energy on the section and the multiplier along it.
            let [kin, pot] = p.phase_energy(p.section_phase(), c.section.as_ref());
            out["energy"] = json!(kin + pot);
            out["energy_multiplier"] = json!({"re": re, "im": im});
        }
        return Ok(serde_json::to_string_pretty(&out).expect("JSON of numbers") + "\n");
    }
    let section = match p.section_phase() {
        0 => "post-impact".to_string(),
        k => format!("start of phase {}", p.phase_names()[k]),
    };
    let mut s = format!(
        "{} period-{} cycle ({} step{} per cycle)\n{}section ({section}):\n",
        w.name(),
        c.period,
        c.period,
        if c.period == 1 { "" } else { "s" },
        how.said(!a.set.is_empty())
    );
    let units = crate::reproduce::state_units(w);
    let places = decimals(opts.sim.rtol);
    for (k, (n, v)) in w.state_names().iter().zip(c.section.as_ref()).enumerate() {
        s.push_str(&format!(
            "  {n} = {v:.places$}{}\n",
            super::unit_suffix(units.get(k).map_or("", String::as_str))
        ));
    }
    if c.period == 1 {
        s.push_str(&format!(
            "step period {:.9} s, step length {:.9} m, speed {:.9} m/s\n",
            c.step_period, c.step_length, c.speed
        ));
    } else {
        // `step_period` and `step_length` of a period-k cycle are its k steps' totals.
        let k = c.period as f64;
        s.push_str(&format!(
            "cycle period {:.9} s and length {:.9} m over its {} steps (per step on average \
             {:.9} s and {:.9} m), speed {:.9} m/s\n",
            c.step_period,
            c.step_length,
            c.period,
            c.step_period / k,
            c.step_length / k,
            c.speed
        ));
    }
    // (Of a period-k cycle, at its first heel strike: the others' differ.)
    let at_first = if c.period > 1 {
        " (at the cycle's first heel strike)"
    } else {
        ""
    };
    for (k, (n, v)) in w.descriptor_names().iter().zip(&c.descriptors).enumerate() {
        let unit = w.descriptor_units().get(k).copied().unwrap_or("");
        s.push_str(&format!(
            "{n} = {v:.places$}{}{at_first}\n",
            super::unit_suffix(unit)
        ));
    }
    let spans = phases(&*p, &c, &opts);
    if spans.len() > c.period {
        s.push_str("phases:");
        for (k, name, d) in &spans {
            s.push_str(&format!(
                " {name} {d:.9} s{}",
                if c.period > 1 {
                    format!(" (step {k})")
                } else {
                    String::new()
                }
            ));
        }
        s.push('\n');
    }
    s.push_str("multipliers:");
    for (re, im) in &c.multipliers {
        let (re, im) = (
            super::unsigned_zero(format!("{re:.6}")),
            super::unsigned_zero(format!("{im:.6}")),
        );
        let sign = if im.starts_with('-') { "" } else { "+" };
        s.push_str(&format!(" {re}{sign}{im}i"));
    }
    if let Some((re, im)) = c.energy_multiplier {
        let [kin, pot] = p.phase_energy(p.section_phase(), c.section.as_ref());
        s.push_str(&format!(
            "\nenergy {:.9} J held; its multiplier {re:.6}{im:+.6}i (conservative: 1, not counted for stability)",
            kin + pot
        ));
    }
    // The residual measures Newton's solve on the map as integrated; how near that is to the
    // true cycle is the integrator's tolerance.
    s.push_str(&format!(
        "\nstable: {}\nresidual: {:.3e} after {} Newton iterations (on the map integrated at rtol {:e}, atol {:e}, which bound the cycle's accuracy)\n",
        c.stable, c.residual, c.iterations, opts.sim.rtol, opts.sim.atol
    ));
    for k in analysis::spring_compressions(&*p, &c.section, c.period, &opts.sim).unwrap_or_default()
    {
        s.push_str(&format!(
            "spring {}: largest compression {:.9} m of its rest length {} m (step {}, t = {:.6} s)\n",
            k.spring, k.max_compression, k.rest_length, k.step, k.t
        ));
    }
    let ground = analysis::ground_forces(&*p, &c.section, c.period, &opts.sim).unwrap_or_default();
    let kinds = ground.spokes.iter().map(|k| ("spoke", k));
    let kinds = kinds.chain(ground.legs.iter().map(|k| ("leg", k)));
    for (kind, k) in kinds.chain(ground.pins.iter().map(|k| ("pinned contact", k))) {
        let (n, r) = (k.min_normal, k.max_friction_ratio);
        s.push_str(&format!(
            "{kind} {}: smallest normal force {:.6} N (step {}, t = {:.6} s){}; largest friction ratio |F_t/F_n| {}\n",
            k.spoke,
            n.value,
            n.step,
            n.t,
            if n.value < 0.0 { ": the ground would have to pull" } else { "" },
            if r.value.is_nan() {
                "none: the normal force is never positive".to_string()
            } else {
                format!("{:.6} (step {}, t = {:.6} s)", r.value, r.step, r.t)
            }
        ));
    }
    if let Some(f) = analysis::min_normal_force(&*p, &c.section, c.period, &opts.sim) {
        let whose = if f.contact == analysis::TOTAL {
            "the ground's total"
        } else {
            "the stance contact's"
        };
        s.push_str(&format!(
            "ground contact: {}\n",
            if opts.sim.unilateral {
                "unilateral (the ground only pushes)"
            } else {
                "bilateral (held whatever its force)"
            }
        ));
        s.push_str(&format!(
            "smallest normal force, {whose}: {:.6} N ({}, step {}, t = {:.6} s){}\n",
            f.value,
            f.contact,
            f.step,
            f.t,
            if f.value < 0.0 {
                ": the ground would have to pull"
            } else {
                ""
            }
        ));
    }
    if let Some(l) = let_through(&*p, &c, &opts) {
        s.push_str(&format!(
            "let through below the ground ahead of the stance contact: {} down to {:.3e} m, \
             {:.6} m ahead of it (step {}, t = {:.6} s): scuffing = \"ignore\" leaves a contact \
             that passed under at the stance contact below the ground until it comes back up\n",
            l.contact, l.depth, l.ahead, l.step, l.t
        ));
    }
    Ok(s)
}

/// The deepest point below the ground of a let-through contact ahead of the stance contact over
/// the cycle's steps, if one goes there (`analysis::let_through_ahead`).
fn let_through(
    w: &dyn Walker,
    c: &CycleResult,
    opts: &CycleOptions,
) -> Option<analysis::LetThrough> {
    analysis::let_through_ahead(w, &c.section, c.period, &opts.sim).flatten()
}

/// Each step's phases over the cycle: (step from 0, phase name, duration \[s\]).
fn phases(w: &dyn Walker, c: &CycleResult, opts: &CycleOptions) -> Vec<(usize, &'static str, f64)> {
    let run = hybrid::simulate(w, &c.section, c.period, &opts.sim, false);
    let names = w.phase_names();
    run.steps
        .iter()
        .enumerate()
        .flat_map(|(k, r)| {
            r.phases
                .iter()
                .map(move |p| (k, names[p.phase], p.duration()))
        })
        .collect()
}

/// Each spring's largest compression over the cycle's steps, while it acts.
fn springs_json(w: &dyn Walker, c: &CycleResult, opts: &CycleOptions) -> serde_json::Value {
    let all = analysis::spring_compressions(w, &c.section, c.period, &opts.sim).unwrap_or_default();
    all.iter()
        .map(|k| {
            json!({"name": k.spring, "rest_length": k.rest_length, "max_compression": k.max_compression, "t": k.t, "step": k.step})
        })
        .collect()
}

/// The smallest stance normal force over the cycle's steps, or null without one.
fn normal_force_json(w: &dyn Walker, c: &CycleResult, opts: &CycleOptions) -> serde_json::Value {
    match analysis::min_normal_force(w, &c.section, c.period, &opts.sim) {
        Some(f) => json!({"value": f.value, "t": f.t, "step": f.step, "contact": f.contact}),
        None => serde_json::Value::Null,
    }
}

pub fn run(models: Models, a: &CycleArgs) -> Result<String, CliError> {
    run_model(compiled(models, &a.model)?, a)
}

/// The ground contact a cycle was searched with, as `--json` names it.
fn ground_contact(unilateral: bool) -> &'static str {
    if unilateral {
        "unilateral"
    } else {
        "bilateral"
    }
}

/// Decimals printed of the cycle's state and descriptors: as many as the map's integration
/// supports (a cycle's state is accurate to about `rtol`: 10-11 digits at the default 1e-10, by
/// an independent implementation of four models), 6 to 14. The JSON keeps every digit.
fn decimals(rtol: f64) -> usize {
    let d = -rtol.log10();
    if d.is_finite() {
        d.floor().clamp(6.0, 14.0) as usize
    } else {
        14
    }
}

#[cfg(test)]
mod tests {
    use super::decimals;

    #[test]
    fn the_printed_decimals_follow_the_tolerance() {
        assert_eq!(decimals(1e-10), 10);
        assert_eq!(decimals(1e-13), 13);
        assert_eq!(decimals(3e-9), 8);
        assert_eq!(decimals(1e-3), 6);
        assert_eq!(decimals(1e-20), 14);
        assert_eq!(decimals(0.0), 14);
    }
}

//! `walker-bench step`: one walker step and what is built from it, against baselines run in the
//! same process or by a script in the same run:
//!
//! 1. one full step of crossed_frames from its limit cycle (impact to impact, every contact
//!    watched) against SciPy's `solve_ivp` with DOP853, a closed-form right-hand side and one
//!    terminal event (`bench/scipy/crossed_frames_step.py`, run when python3 has scipy), at the
//!    same rtol and atol: CPU time per step, right-hand-side evaluations, and the strike time and
//!    pre-impact state of both (they solve the same problem, so these agree to the tolerance);
//! 2. the generated stance flow against the flow written by hand from the paper (`hand.rs`);
//! 3. Fig. 10's sweep at 300 points (3 eta x 100 r, Newton and multipliers at each): its CPU time;
//! 4. `walker batch`'s core (`walker_sim::batch`): steps per second over many starts, on one
//!    thread and on every core, per core and as the speed-up of all cores over one.
//!
//! CPU times are read with getrusage (process CPU: user + system) around repeated runs of at
//! least `--min-seconds` each; the ratios are what counts, and no test asserts a time.

use crate::hand::CrossedFrames;
use crate::run::self_cpu;
use crate::scipy::Scipy;
use std::hint::black_box;
use std::time::Instant;
use walker_generated::crossed_frames as cf;
use walker_sim::analysis::{find_cycle, CycleOptions};
use walker_sim::hybrid::{self, Options, StepOutcome};
use walker_sim::model::{State, Walker};
use walker_sim::sweep::{self, Curve, Grid, SweepOptions};

#[derive(clap::Args, Debug)]
pub struct StepArgs {
    /// Relative tolerances to measure (comma-separated).
    #[arg(long, value_delimiter = ',', default_values_t = vec![1e-10, 1e-6])]
    rtol: Vec<f64>,
    /// Absolute tolerance (rad, rad/s), the same for both.
    #[arg(long, default_value_t = 1e-12)]
    atol: f64,
    /// Each timing repeats its run for at least this much CPU time [s].
    #[arg(long, default_value_t = 0.5)]
    min_seconds: f64,
    /// Python with scipy for the baseline.
    #[arg(long, default_value = "python3")]
    python: String,
    /// Skip the SciPy baseline.
    #[arg(long)]
    no_scipy: bool,
    /// Passes over the tolerances: in each, SciPy's round and ours alternate five times per
    /// tolerance (rounds of `--min-seconds` / 5); each round's ratio is taken from the two rounds
    /// next to each other, and the median round is reported with the range.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=50))]
    pairs: u32,
    /// Skip the 300-point sweep.
    #[arg(long)]
    no_sweep: bool,
    /// Skip the flow comparison.
    #[arg(long)]
    no_flows: bool,
    /// Only take this many steps from the cycle at the first rtol and print nothing else: a
    /// steady run of the measured step alone, for a profiler (`perf record`, callgrind).
    #[arg(long)]
    profile_steps: Option<usize>,
}

/// CPU seconds now (wall seconds where CPU time cannot be read).
fn cpu_now(wall: &Instant) -> f64 {
    self_cpu().unwrap_or_else(|| wall.elapsed().as_secs_f64())
}

/// Rounds each timing is split into; the median round is reported (robust to another job
/// taking the core for part of the run).
const ROUNDS: usize = 5;

/// CPU seconds per call of `f`: the median over [`ROUNDS`] rounds of at least
/// `min_seconds / ROUNDS` each (see [`rounds`]).
pub(crate) fn per_call(min_seconds: f64, f: impl FnMut() -> f64) -> f64 {
    middle(&mut rounds(min_seconds / ROUNDS as f64, ROUNDS, f))
}

/// CPU seconds per call of `f` in each of `n` rounds of at least `seconds` each. Calls run in
/// batches that take about 10 ms (sized first by calls not timed, which also warm the caches),
/// so reading the clock (a system call) weighs nothing.
pub(crate) fn rounds(seconds: f64, n: usize, mut f: impl FnMut() -> f64) -> Vec<f64> {
    let wall = Instant::now();
    let mut acc = 0.0;
    let mut batch = 1usize;
    loop {
        let t = Instant::now();
        for _ in 0..batch {
            acc += f();
        }
        if t.elapsed().as_secs_f64() >= 0.01 || batch >= 1 << 30 {
            break;
        }
        batch *= 2;
    }
    let rounds = (0..n)
        .map(|_| {
            let (t0, mut calls) = (cpu_now(&wall), 0usize);
            loop {
                for _ in 0..batch {
                    acc += f();
                }
                calls += batch;
                let dt = cpu_now(&wall) - t0;
                if dt >= seconds {
                    break dt / calls as f64;
                }
            }
        })
        .collect();
    black_box(acc);
    rounds
}

/// The median of `v` (sorted here): its middle value, or the mean of the two middle values of an
/// even count; NaN when `v` is empty.
pub(crate) fn middle(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        return f64::NAN;
    }
    (v[(n - 1) / 2] + v[n / 2]) / 2.0
}

/// One timed step: the strike time [s] of the step from `x` (NaN when it does not end in a heel
/// strike), so that the step's result is used and not optimised away.
pub(crate) fn strike_time(w: &dyn Walker, x: &State, opts: &Options) -> f64 {
    match hybrid::step(w, black_box(x), opts) {
        StepOutcome::Strike { t, .. } => t,
        _ => f64::NAN,
    }
}

/// Our step at one tolerance.
struct Ours {
    rhs_evals: usize,
    accepted: usize,
    rejected: usize,
    t_strike: f64,
    pre: Vec<f64>,
}

/// Our step's counts, strike time and pre-impact state at one tolerance.
fn our_step(w: &dyn Walker, x: &State, opts: &Options) -> Result<Ours, String> {
    let (out, stats) = hybrid::step_with_stats(w, x, opts);
    let StepOutcome::Strike { t, pre, .. } = out else {
        return Err(format!(
            "the cycle's step does not end in a heel strike: {out:?}"
        ));
    };
    Ok(Ours {
        rhs_evals: stats.rhs_evals,
        accepted: stats.accepted,
        rejected: stats.rejected,
        t_strike: t,
        pre: pre.as_ref().to_vec(),
    })
}

/// The SciPy baseline started on our model's parameters and cycle state, or why it did not start.
fn start_scipy(a: &StepArgs, w: &dyn Walker, x: &State) -> Result<Scipy, String> {
    let get = |n: &str| {
        w.get(n)
            .ok_or(format!("crossed_frames has no parameter `{n}`"))
    };
    let input = serde_json::json!({
        "m": get("m")?, "l": get("l")?, "I": get("I")?, "g": get("g")?,
        "phi": get("phi")?, "eta": get("eta")?, "x0": x.as_ref(),
        "rtols": a.rtol, "atol": a.atol,
    });
    Scipy::start(&a.python, &input)
}

/// CPU seconds per step of ours in one round of at least `seconds`.
fn our_round(w: &dyn Walker, x: &State, opts: &Options, seconds: f64) -> f64 {
    rounds(seconds, 1, || strike_time(w, x, opts))[0]
}

/// The generated flow as one call, as the hand-written one is timed (`hand.rs`): the generated
/// functions are `#[inline]`, so that the model's `Walker` impl takes them in.
#[inline(never)]
fn generated_flow(p: &cf::Params, x: &cf::State, dx: &mut cf::State) {
    cf::flow(p, x, dx);
}

/// [`generated_flow`] with the contact heights and their rates.
#[inline(never)]
fn generated_flow_heights(
    p: &cf::Params,
    x: &cf::State,
    dx: &mut cf::State,
    z: &mut [f64; 8],
    zdot: &mut [f64; 8],
) {
    cf::flow_heights(p, x, dx, z, zdot);
}

/// Runs the measurements and prints them.
pub fn run(a: &StepArgs) -> Result<(), String> {
    let p = cf::Params::default();
    let w: &dyn Walker = &p;
    let guess =
        State::from_slice(w.guess().ok_or("crossed_frames has no guess")?).ok_or("bad guess")?;
    let cycle = find_cycle(w, &guess, &CycleOptions::default()).map_err(|e| e.to_string())?;
    let x = cycle.section;
    if let Some(steps) = a.profile_steps {
        let opts = Options {
            rtol: a.rtol.first().copied().unwrap_or(1e-10),
            atol: a.atol,
            ..Options::default()
        };
        let t: f64 = (0..steps).map(|_| strike_time(w, &x, &opts)).sum();
        black_box(t);
        return Ok(());
    }
    println!(
        "crossed_frames at the model file's parameters, from its limit cycle x* = {:?}\n",
        x.as_ref()
    );

    // SciPy's round, then ours, ROUNDS times per tolerance in each of `pairs` passes: the
    // machine's speed drifts over seconds (other jobs, its clock), and two rounds of a tenth of a
    // second next to each other see it in the same state (`scipy.rs`).
    let mut scipy = if a.no_scipy {
        Err("skipped (--no-scipy)".to_string())
    } else {
        start_scipy(a, w, &x)
    };
    // Its version, counts and strikes, read when it started.
    let header = scipy.as_ref().ok().map(|s| s.header.clone());
    let at = |rtol: f64| Options {
        rtol,
        atol: a.atol,
        ..Options::default()
    };
    let mut ours = Vec::new();
    for &rtol in &a.rtol {
        ours.push(our_step(w, &x, &at(rtol))?);
    }
    let passes = if scipy.is_ok() { a.pairs as usize } else { 1 };
    let round_s = a.min_seconds / ROUNDS as f64;
    // Per tolerance, per round: SciPy's CPU seconds per step (while it runs) and ours.
    let mut timed: Vec<Vec<(Option<f64>, f64)>> = vec![Vec::new(); a.rtol.len()];
    for _ in 0..passes {
        for (k, &rtol) in a.rtol.iter().enumerate() {
            for _ in 0..ROUNDS {
                let theirs = match scipy.as_mut() {
                    Ok(s) => match s.round(k, round_s) {
                        Ok(c) => Some(c),
                        Err(e) => {
                            scipy = Err(e);
                            None
                        }
                    },
                    Err(_) => None,
                };
                timed[k].push((theirs, our_round(w, &x, &at(rtol), round_s)));
            }
        }
    }
    println!(
        "## One step, impact to impact (all {} contacts watched; SciPy: one terminal event)\n",
        w.contact_names().len()
    );
    println!("| rtol | ours [us] | rhs evals (acc/rej steps) | SciPy DOP853 [us] | SciPy rhs evals | SciPy / ours (range over the rounds) | strike time diff | pre-impact state diff |");
    println!("|---|---|---|---|---|---|---|---|");
    // The median, where there is something to take it of.
    let median = |mut v: Vec<f64>| (!v.is_empty()).then(|| middle(&mut v));
    for (k, &rtol) in a.rtol.iter().enumerate() {
        let o = &ours[k];
        let s = header.as_ref().and_then(|v| v["runs"].get(k));
        let col = |f: &dyn Fn(&serde_json::Value) -> Option<String>| {
            s.and_then(f).unwrap_or_else(|| "-".into())
        };
        let rounds = &timed[k];
        let ours_cpu = middle(&mut rounds.iter().map(|p| p.1).collect::<Vec<_>>());
        let scipy_cpu = median(rounds.iter().filter_map(|p| p.0).collect());
        let ratios: Vec<f64> = rounds
            .iter()
            .filter_map(|&(sc, oc)| Some(sc? / oc))
            .collect();
        let (lo, hi) = ratios
            .iter()
            .fold((f64::INFINITY, 0.0_f64), |(l, h), &r| (l.min(r), h.max(r)));
        let ratio = median(ratios.clone()).map_or("-".into(), |r| {
            if ratios.len() > 1 {
                format!("{r:.0}x ({lo:.0}-{hi:.0}x, {} rounds)", ratios.len())
            } else {
                format!("{r:.0}x")
            }
        });
        println!(
            "| {rtol:.0e} | {:.2} | {} ({}/{}) | {} | {} | {} | {} | {} |",
            ours_cpu * 1e6,
            o.rhs_evals,
            o.accepted,
            o.rejected,
            scipy_cpu.map_or("-".into(), |c| format!("{:.1}", c * 1e6)),
            col(&|r| Some(r["nfev"].as_u64()?.to_string())),
            ratio,
            col(&|r| Some(format!(
                "{:.1e}",
                ((r["t_strike"].as_f64()? - o.t_strike) / o.t_strike).abs()
            ))),
            col(&|r| {
                let pre = r["pre"].as_array()?;
                let d = pre
                    .iter()
                    .zip(&o.pre)
                    .map(|(u, v)| Some((u.as_f64()? - v).abs()))
                    .try_fold(0.0_f64, |m, d| Some(m.max(d?)))?;
                Some(format!("{d:.1e}"))
            }),
        );
    }
    if let Some(v) = &header {
        println!(
            "\nSciPy {}; its CPU time per step from time.process_time. SciPy's rounds and ours alternate, {ROUNDS} of {round_s} s each per tolerance in each of {passes} passes (`--pairs`); the times are the medians over the rounds, the ratio the median round's (each SciPy round over our round right after it).",
            v["scipy"].as_str().unwrap_or("?")
        );
    }
    if let Err(e) = &scipy {
        let when = if header.is_some() {
            "stopped"
        } else {
            "not run"
        };
        println!("\nSciPy baseline {when}: {e}");
    }
    drop(scipy);

    let cg = walker_generated::compass_gait::Params::default();
    let cg_opts = CycleOptions::default();
    let cg_x = walker_sim::analysis::posture_start(&cg, &cg_opts.sim).map_err(|e| e.to_string())?;
    let cg_x = find_cycle(&cg, &cg_x, &cg_opts)
        .map_err(|e| e.to_string())?
        .section;
    crate::step_parts::report(
        &[("crossed_frames", w, &x), ("compass_gait", &cg, &cg_x)],
        &a.rtol,
        a.atol,
        a.min_seconds,
    )?;
    evaluations_by_method()?;
    if !a.no_flows {
        flows(&p, a.min_seconds);
    }
    if !a.no_sweep {
        fig10_sweep(w)?;
    }
    batch_throughput(w, &x)?;
    Ok(())
}

/// 4000 starts around the cycle (velocities moved by up to 1 %), 50 steps each, through the batch
/// core on one thread and on all cores: steps per wall second, and per CPU second (per core).
/// (At 400 starts a run took 0.02 s, so short that the threads' start-up and the machine's noise
/// decided the ratio.)
fn batch_throughput(w: &dyn Walker, x: &State) -> Result<(), String> {
    const BATCH_STARTS: usize = 4000;
    let dof = w.dof();
    let starts: Vec<State> = (0..BATCH_STARTS)
        .map(|k| {
            let mut s = *x;
            let f = 1.0 + 0.01 * ((k as f64 * 0.618_034).fract() * 2.0 - 1.0);
            for j in dof..2 * dof {
                s[j] *= f;
            }
            s
        })
        .collect();
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    println!("\n## walker batch core: {BATCH_STARTS} starts near the cycle, up to 50 steps each\n");
    println!("| threads | steps | wall [s] | CPU [s] | steps / s | steps / CPU s (per core) |");
    println!("|---|---|---|---|---|---|");
    let mut rate_one = None;
    for threads in [1, cores] {
        let wall = Instant::now();
        let c0 = cpu_now(&wall);
        let r = walker_sim::batch::run_with_threads(
            threads,
            w,
            &starts,
            50,
            &Options::default(),
            &walker_sim::progress::NoProgress,
        )
        .map_err(|e| e.to_string())?;
        let (dt, cpu) = (wall.elapsed().as_secs_f64(), cpu_now(&wall) - c0);
        let steps = walker_sim::batch::total_steps(&r);
        let rate = steps as f64 / dt;
        rate_one.get_or_insert(rate);
        println!(
            "| {threads} | {steps} | {dt:.3} | {cpu:.3} | {rate:.0} | {:.0} |",
            steps as f64 / cpu
        );
        if threads == cores && cores > 1 {
            println!(
                "\n{cores} threads against one: {:.2}x the steps per second",
                rate / rate_one.unwrap_or(rate)
            );
        }
    }
    Ok(())
}

/// The generated flow against the hand-written one, at the cycle's typical state.
fn flows(p: &cf::Params, min_seconds: f64) {
    let hand = CrossedFrames {
        m: p.m,
        l: p.l,
        inertia: p.I(),
        g: p.g,
        phi: p.phi,
        eta: p.eta,
    };
    let x: cf::State = [-0.366, -1.204, 2.28, 3.04];
    let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
    cf::flow(p, &x, &mut a);
    hand.flow(&x, &mut b);
    let diff = a
        .iter()
        .zip(&b)
        .fold(0.0_f64, |m, (u, v)| m.max((u - v).abs()));
    // Alternating rounds, so a load change on the machine hits both alike; the ratio is the
    // median of the per-round ratios.
    let mut ratios = Vec::new();
    let (mut t_gen, mut t_hand) = (Vec::new(), Vec::new());
    for _ in 0..9 {
        t_gen.push(per_call(min_seconds / 9.0, || {
            let mut d = [0.0; 4];
            generated_flow(black_box(p), black_box(&x), &mut d);
            d[2]
        }));
        t_hand.push(per_call(min_seconds / 9.0, || {
            let mut d = [0.0; 4];
            black_box(&hand).flow(black_box(&x), &mut d);
            d[2]
        }));
        ratios.push(t_gen[t_gen.len() - 1] / t_hand[t_hand.len() - 1]);
    }
    let (ratio, t_gen, t_hand) = (middle(&mut ratios), middle(&mut t_gen), middle(&mut t_hand));
    let (mut z, mut zdot) = ([0.0; 8], [0.0; 8]);
    let t_both = per_call(min_seconds, || {
        let mut d = [0.0; 4];
        generated_flow_heights(black_box(p), black_box(&x), &mut d, &mut z, &mut zdot);
        d[2] + z[4] + zdot[4]
    });
    println!("\n## Stance flow\n");
    println!(
        "generated {:.1} ns, hand-written from eq. 3 {:.1} ns: generated / hand = {ratio:.2} (median of 9 alternating rounds; largest difference of the two {diff:.1e}); flow with all 8 contact heights and their rates {:.1} ns",
        t_gen * 1e9,
        t_hand * 1e9,
        t_both * 1e9
    );
}

/// Fig. 10's sweep at 300 points, sequentially on one thread: its CPU time.
fn fig10_sweep(w: &dyn Walker) -> Result<(), String> {
    let grid = Grid::new(0.05, 1.0, 100).map_err(|e| e.to_string())?;
    let curves: Vec<Curve> = walker_cli::reproduce::ETAS
        .iter()
        .map(|&e| Curve {
            label: format!("eta={e}"),
            param: "r".into(),
            grid,
            settings: vec![("eta".into(), e), ("phi".into(), 0.3)],
        })
        .collect();
    let wall = Instant::now();
    let t0 = cpu_now(&wall);
    let mut found = 0;
    for c in &curves {
        let r = sweep::run_curve(
            w,
            c,
            &SweepOptions::default(),
            None,
            &walker_sim::progress::NoProgress,
        )
        .map_err(|e| e.to_string())?;
        found += r.points.iter().filter(|p| p.found()).count();
    }
    let dt = cpu_now(&wall) - t0;
    println!("\n## Fig. 10 sweep, 300 points (r = 0.05..1 m, eta = 0.1, 0.2, 0.3, slope 0.3 rad; one thread)\n");
    println!("{dt:.3} s CPU ({:.2} ms per point), {found} of 300 points with a cycle found (Newton, multipliers, period-2 check)", dt / 300.0 * 1e3);
    Ok(())
}

/// Right-hand-side evaluations per step (counted, not timed) of both methods over tolerances, on
/// the two walkers' cycles: what `Method::Auto`'s threshold is chosen from.
fn evaluations_by_method() -> Result<(), String> {
    use walker_sim::integrate::Method;
    let cf_p = cf::Params::default();
    let cg_p = walker_generated::compass_gait::Params::default();
    let opts = CycleOptions::default();
    let cf_x = State::from_slice(cf_p.guess().ok_or("no guess")?).ok_or("bad guess")?;
    let cf_x = find_cycle(&cf_p, &cf_x, &opts)
        .map_err(|e| e.to_string())?
        .section;
    let cg_x = walker_sim::analysis::posture_start(&cg_p, &opts.sim).map_err(|e| e.to_string())?;
    let cg_x = find_cycle(&cg_p, &cg_x, &opts)
        .map_err(|e| e.to_string())?
        .section;
    println!("\n## Right-hand-side evaluations per step, DOPRI5 / DOP853 (counted)\n");
    println!("| rtol | crossed_frames | compass_gait | Auto picks |");
    println!("|---|---|---|---|");
    for rtol in [1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-10, 1e-12] {
        let evals = |w: &dyn Walker, x: &State, method| {
            let o = Options {
                rtol,
                atol: rtol / 100.0,
                method,
                ..Options::default()
            };
            hybrid::step_with_stats(w, x, &o).1.rhs_evals
        };
        let pick = walker_sim::integrate::Tolerances {
            rtol,
            atol: rtol / 100.0,
        };
        println!(
            "| {rtol:.0e} | {} / {} | {} / {} | {:?} |",
            evals(&cf_p, &cf_x, Method::Dopri5),
            evals(&cf_p, &cf_x, Method::Dop853),
            evals(&cg_p, &cg_x, Method::Dopri5),
            evals(&cg_p, &cg_x, Method::Dop853),
            Method::Auto.pick(&pick)
        );
    }
    Ok(())
}

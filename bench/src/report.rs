//! The chain benchmark's report: markdown tables with the ratio to SymPy in the same run, and
//! the fitted growth exponents.

use crate::chain::Family;
use crate::chains::{Results, Row};
use crate::growth::{exponent, local, FIT_FROM};
use crate::measure::Time;
use crate::sympy::Baseline;

fn time(t: &Time) -> String {
    match t {
        Time::Done(s) => format!("{s:.3}"),
        Time::TimedOut(limit) => format!("> {limit:.0} s"),
        Time::Failed(why) => format!("failed ({why})"),
        Time::Skipped(why) => format!("not run ({why})"),
    }
}

fn opt<T: std::fmt::Display>(v: Option<T>) -> String {
    v.map_or_else(|| "-".into(), |v| v.to_string())
}

fn same(s: &Option<Result<usize, String>>) -> String {
    match s {
        None => "-".into(),
        Some(Ok(k)) => format!("yes ({k} expressions)"),
        Some(Err(why)) => format!("**no**: {why}"),
    }
}

fn sympy_time(b: &Option<Baseline>) -> String {
    match b {
        None => "-".into(),
        Some(Baseline::Done { cpu, .. }) => format!("{cpu:.3}"),
        Some(Baseline::TimedOut(limit)) => format!("> {limit:.0} s"),
        Some(Baseline::Skipped(why)) => format!("not run ({why})"),
        Some(Baseline::Failed(why)) => format!("failed ({why})"),
    }
}

/// SymPy's time over ours, when both finished; a lower bound when only SymPy ran out of time.
fn ratio(r: &Row) -> String {
    match (&r.sympy, r.cpu.seconds()) {
        (Some(Baseline::Done { cpu, .. }), Some(ours)) if ours > 0.0 => {
            format!("{:.1}x", cpu / ours)
        }
        (Some(Baseline::TimedOut(limit)), Some(ours)) if ours > 0.0 => {
            format!("> {:.0}x", limit / ours)
        }
        _ => "-".into(),
    }
}

/// A short line for the progress output.
pub fn progress(r: &Row) -> String {
    format!(
        "ours {}, renamed {}, same equations: {}, SymPy {}",
        time(&r.cpu),
        r.renamed.as_ref().map_or("-".into(), time),
        same(&r.same),
        sympy_time(&r.sympy)
    )
}

fn sympy_size(b: &Option<Baseline>) -> (String, String) {
    match b {
        Some(Baseline::Done { bytes, ops, .. }) => (bytes.to_string(), ops.to_string()),
        _ => ("-".into(), "-".into()),
    }
}

/// Whether our M, c, g matched SymPy's M and forcing.
fn sympy_agrees(b: &Option<Baseline>) -> &'static str {
    match b {
        Some(Baseline::Done {
            agrees: Some(true), ..
        }) => "yes",
        Some(Baseline::Done {
            agrees: Some(false),
            ..
        }) => "**no**",
        _ => "-",
    }
}

fn chain_table(rows: &[&Row]) -> String {
    let mut s = String::from(
        "| N | ours: CPU [s] | renamed: CPU [s] | same equations | output [bytes] | ops in M, c, g \
         | SymPy: CPU [s] | SymPy: bytes | SymPy: ops | same as SymPy's | SymPy / ours |\n\
         | ---: | ---: | ---: | --- | ---: | ---: | ---: | ---: | ---: | --- | ---: |\n",
    );
    for r in rows {
        let (sb, so) = sympy_size(&r.sympy);
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            r.links,
            time(&r.cpu),
            r.renamed.as_ref().map_or("-".into(), time),
            same(&r.same),
            opt(r.bytes),
            opt(r.ops),
            sympy_time(&r.sympy),
            sb,
            so,
            sympy_agrees(&r.sympy),
            ratio(r)
        ));
    }
    s
}

fn impact_table(rows: &[&Row]) -> String {
    let mut s = String::from(
        "| model | N | ours: CPU [s] | renamed: CPU [s] | same equations | output [bytes] \
         | ops in M, c, g |\n| --- | ---: | ---: | ---: | --- | ---: | ---: |\n",
    );
    for r in rows {
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} |\n",
            r.family.stem(r.links),
            r.links,
            time(&r.cpu),
            r.renamed.as_ref().map_or("-".into(), time),
            same(&r.same),
            opt(r.bytes),
            opt(r.ops)
        ));
    }
    s
}

fn against_table(rows: &[Row]) -> String {
    let mut s = String::from(
        "| model | N | ours: CPU [s] | other: CPU [s] | other / ours | same equations |\n\
         | --- | ---: | ---: | ---: | ---: | --- |\n",
    );
    for r in rows {
        let Some((t, eq)) = &r.against else { continue };
        let ratio = match (t.seconds(), r.cpu.seconds()) {
            (Some(o), Some(us)) if us > 0.0 => format!("{:.1}x", o / us),
            (None, Some(us)) if matches!(t, Time::TimedOut(_)) && us > 0.0 => {
                format!("> {:.0}x", t.limit().unwrap_or(0.0) / us)
            }
            _ => "-".into(),
        };
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} |\n",
            r.family.stem(r.links),
            r.links,
            time(&r.cpu),
            time(t),
            ratio,
            same(eq)
        ));
    }
    s
}

/// `(N, value)` of the rows where `f` gives a value.
pub fn points(rows: &[&Row], f: impl Fn(&Row) -> Option<f64>) -> Vec<(usize, f64)> {
    rows.iter()
        .filter_map(|r| f(r).map(|v| (r.links, v)))
        .collect()
}

/// The SymPy CPU time of a row, if it finished.
pub fn sympy_cpu(r: &Row) -> Option<f64> {
    match r.sympy {
        Some(Baseline::Done { cpu, .. }) => Some(cpu),
        _ => None,
    }
}

/// SymPy's operation count of a row, if it finished.
pub fn sympy_ops(r: &Row) -> Option<f64> {
    match r.sympy {
        Some(Baseline::Done { ops, .. }) => Some(ops as f64),
        _ => None,
    }
}

fn fit_line(what: &str, pts: &[(usize, f64)], from: usize) -> String {
    let locals: Vec<String> = pts
        .windows(2)
        .filter_map(|w| local(w[0], w[1]).map(|b| format!("{}->{}: {b:.2}", w[0].0, w[1].0)))
        .collect();
    let fit = match exponent(pts, from) {
        Some((b, k)) => format!("N^{b:.2} (least squares over {k} points with N >= {from})"),
        None => format!("too few points with N >= {from} to fit"),
    };
    if locals.is_empty() {
        return format!("- {what}: {fit}\n");
    }
    format!(
        "- {what}: {fit}; between successive N: {}\n",
        locals.join(", ")
    )
}

/// The whole report.
pub fn markdown(res: &Results, header: &str) -> String {
    let chains: Vec<&Row> = res
        .rows
        .iter()
        .filter(|r| r.family == Family::Chain)
        .collect();
    let impacts: Vec<&Row> = res
        .rows
        .iter()
        .filter(|r| r.family != Family::Chain)
        .collect();
    let clock = if res.cpu_time {
        "CPU time (user + system) of the whole `walker derive FILE` process"
    } else {
        "wall time (CPU time cannot be read on this platform) of the whole `walker derive FILE` process"
    };
    let mut s = format!(
        "{header}\nTimes: {clock}: the median of {} runs when under 2 s, and of as many as add up to 0.5 s (at most 60) when a run takes milliseconds. ",
        res.repeat
    );
    s.push_str(
        match &res.sympy_version {
            Some(v) => format!(
            "SymPy {v}: CPU time (time.process_time) of LagrangesMethod's mass matrix and forcing, \
             import excluded, one run.\n\n"
        ),
            None => "SymPy was not run.\n\n".into(),
        }
        .as_str(),
    );
    s.push_str("### Point-mass chains: stance dynamics\n\n");
    s.push_str(&chain_table(&chains));
    s.push_str(
        "\n### Chains with inertias and a tip impact; the compass gait with leg inertias\n\n",
    );
    s.push_str(&impact_table(&impacts));
    if let Some(other) = &res.against {
        s.push_str(&format!(
            "\n### Against the other walker binary {}\n\n",
            other.display()
        ));
        s.push_str(&against_table(&res.rows));
    }
    s.push_str("\n### Growth with N\n\n");
    let cpu = |r: &Row| r.cpu.seconds();
    let plain_impacts: Vec<&Row> = impacts
        .iter()
        .copied()
        .filter(|r| r.family == Family::ImpactChain)
        .collect();
    s.push_str(&fit_line(
        "ours, point-mass chains, CPU time",
        &points(&chains, cpu),
        FIT_FROM,
    ));
    s.push_str(&fit_line(
        "ours, point-mass chains, ops in M, c, g",
        &points(&chains, |r| r.ops.map(|o| o as f64)),
        FIT_FROM,
    ));
    s.push_str(&fit_line(
        "ours, point-mass chains, output bytes",
        &points(&chains, |r| r.bytes.map(|b| b as f64)),
        FIT_FROM,
    ));
    if res.sympy_version.is_some() {
        s.push_str(&fit_line(
            "SymPy, CPU time",
            &points(&chains, sympy_cpu),
            FIT_FROM,
        ));
        s.push_str(&fit_line(
            "SymPy, ops in M, forcing",
            &points(&chains, sympy_ops),
            FIT_FROM,
        ));
    }
    s.push_str(&fit_line(
        "ours, impact chains, CPU time",
        &points(&plain_impacts, cpu),
        2,
    ));
    s
}

fn time_json(t: &Time) -> serde_json::Value {
    use serde_json::json;
    match t {
        Time::Done(s) => json!({ "cpu_s": s }),
        Time::TimedOut(limit) => json!({ "timed_out_after_s": limit }),
        Time::Failed(why) => json!({ "failed": why }),
        Time::Skipped(why) => json!({ "not_run": why }),
    }
}

/// The raw results, one object per model.
pub fn json(res: &Results) -> serde_json::Value {
    use serde_json::json;
    let rows: Vec<serde_json::Value> = res
        .rows
        .iter()
        .map(|r| {
            let sympy = match &r.sympy {
                None => serde_json::Value::Null,
                Some(Baseline::Done {
                    cpu,
                    bytes,
                    ops,
                    agrees,
                }) => json!({ "cpu_s": cpu, "bytes": bytes, "ops": ops, "agrees": agrees }),
                Some(Baseline::TimedOut(limit)) => json!({ "timed_out_after_s": limit }),
                Some(Baseline::Skipped(why)) => json!({ "not_run": why }),
                Some(Baseline::Failed(why)) => json!({ "failed": why }),
            };
            json!({
                "model": r.family.stem(r.links),
                "links": r.links,
                "ours": time_json(&r.cpu),
                "renamed": r.renamed.as_ref().map(time_json),
                "same_equations": r.same.as_ref().map(|s| match s {
                    Ok(k) => json!({ "agree": k }),
                    Err(why) => json!({ "differ": why }),
                }),
                "bytes": r.bytes,
                "ops": r.ops,
                "sympy": sympy,
                "against": r.against.as_ref().map(|(t, eq)| json!({
                    "time": time_json(t),
                    "same_equations": eq.as_ref().map(|s| match s {
                        Ok(k) => json!({ "agree": k }),
                        Err(why) => json!({ "differ": why }),
                    }),
                })),
            })
        })
        .collect();
    json!({
        "walker": res.walker.display().to_string(),
        "against": res.against.as_ref().map(|p| p.display().to_string()),
        "cpu_time": res.cpu_time,
        "sympy": res.sympy_version,
        "rows": rows,
    })
}

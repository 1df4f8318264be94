//! The paper's names are data of the model file, not of the simulator: `compass_gait_renamed`
//! (the compass gait with its descriptor called `half_angle` and its energy-loss ratio `mu`) gets
//! every column `compass_gait` gets, labelled with its own names and equal in value;
//! `compass_gait_no_eps` (no `[impact] energy_loss`) walks the same but has no eps, no ratio, and
//! `walker surface` says why.

use walker_external::{compass_gait_no_eps as plain, compass_gait_renamed as renamed, MODELS};
use walker_generated::compass_gait as reference;
use walker_sim::hybrid::{self, Options};
use walker_sim::model::{GaitDescriptor, State, Walker};

fn walker(args: &[&str]) -> Result<String, walker_cli::cli::CliError> {
    walker_cli::cli::run(
        MODELS,
        std::iter::once("walker").chain(args.iter().copied()),
    )
}

/// A post-impact state near the compass gait's stable period-1 gait (`walker cycle compass_gait`:
/// theta1 = -0.27103, theta2 = 0.27103, rates 1.09238 and 0.37737); any state that walks a few
/// steps serves.
const START: &str = "theta1=-0.271,theta2=0.271,theta1_dot=1.092,theta2_dot=0.377";

fn start() -> State {
    State::from_slice(&[-0.271, 0.271, 1.092, 0.377]).unwrap()
}

#[test]
fn the_declarations_reach_the_walker_trait() {
    let (r, p) = (renamed::Params::default(), plain::Params::default());
    let g = GaitDescriptor::of(&r).unwrap();
    assert_eq!((g.index, g.name, g.unit), (0, "half_angle", "rad"));
    assert_eq!(g.column(), "half_angle[rad]");
    let vr = r.velocity_ratio().expect("declared");
    assert_eq!((vr.name, vr.rates), ("mu", [0, 1]));
    assert_eq!(vr.describe(r.state_names()), "mu = theta2'/theta1'");
    assert!(p.velocity_ratio().is_none());
    // Declared: the same eps as compass_gait's nu (same ratio, other name); undeclared: none.
    let c = reference::Params::default();
    for k in 0..10 {
        let (d, nu) = (0.1 + 0.03 * k as f64, -0.5 + 0.2 * k as f64);
        let want = c.energy_loss(&[d], nu).unwrap();
        let got = r.energy_loss(&[d], nu).unwrap();
        assert!(
            (got - want).abs() <= 1e-13,
            "d {d}, nu {nu}: {got} vs {want}"
        );
        assert_eq!(renamed::energy_loss(&r, &[d], nu), got);
        assert!(p.energy_loss(&[d], nu).is_none());
    }
}

#[test]
fn step_records_take_the_ratio_from_the_declaration() {
    let opts = Options::default();
    let sim_r = hybrid::simulate(&renamed::Params::default(), &start(), 3, &opts, false);
    let sim_p = hybrid::simulate(&plain::Params::default(), &start(), 3, &opts, false);
    assert_eq!(sim_r.steps.len(), 3, "{}", sim_r.outcome);
    assert_eq!(sim_p.steps.len(), 3, "{}", sim_p.outcome);
    for (a, b) in sim_r.steps.iter().zip(&sim_p.steps) {
        let nu = a.pre[3] / a.pre[2];
        assert_eq!(a.nu, nu);
        assert!(a.nu.is_finite());
        assert!(b.nu.is_nan(), "undeclared ratio recorded: {}", b.nu);
        // The dynamics are the same model's: the same steps.
        assert_eq!(a.step_period, b.step_period);
        assert_eq!(a.descriptors, b.descriptors);
    }
}

#[test]
fn simulate_labels_the_columns_with_the_declared_names() {
    let out = walker(&[
        "simulate",
        "compass_gait_renamed",
        "--steps",
        "3",
        "--init",
        START,
    ])
    .unwrap_or_else(|e| panic!("{e}"));
    let header = out.lines().next().unwrap();
    assert!(header.contains("half_angle[rad]"), "{out}");
    assert!(header.split_whitespace().any(|c| c == "mu"), "{out}");
    assert!(
        !header.contains("alpha") && !header.contains("nu "),
        "{out}"
    );
    let rows: Vec<Vec<f64>> = out
        .lines()
        .filter(|l| l.trim_start().starts_with(char::is_numeric))
        .map(|l| l.split_whitespace().map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 3, "{out}");
    for r in &rows {
        assert!(r[4].is_finite() && r[4] > 0.0, "half_angle column: {r:?}");
        assert!(r[5].is_finite(), "mu column: {r:?}");
    }
    let json = walker(&[
        "simulate",
        "compass_gait_renamed",
        "--steps",
        "3",
        "--init",
        START,
        "--json",
    ])
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    let s0 = &v["steps"][0];
    assert!(
        s0["descriptors"]["half_angle"].as_f64().unwrap() > 0.0,
        "{s0}"
    );
    let mu = s0["mu"].as_f64().unwrap();
    assert!(
        (mu - rows[0][5]).abs() < 1e-6,
        "JSON {mu} vs text {}",
        rows[0][5]
    );
    assert!(s0.get("nu").is_none(), "{s0}");
    // Without a declaration the ratio column is NaN (null in JSON), as for any model without one.
    let json = walker(&[
        "simulate",
        "compass_gait_no_eps",
        "--steps",
        "2",
        "--init",
        START,
        "--json",
    ])
    .unwrap();
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert!(v["steps"][0]["nu"].is_null(), "{}", v["steps"][0]);
    assert!(v["steps"][0]["descriptors"]["alpha"].as_f64().is_some());
}

#[test]
fn sweep_shows_the_gait_descriptor_by_its_name() {
    let out = walker(&[
        "sweep",
        "compass_gait_renamed",
        "--param",
        "mh",
        "--from",
        "9",
        "--to",
        "10",
        "--steps",
        "2",
        "--quiet",
    ])
    .unwrap_or_else(|e| panic!("{e}"));
    println!("{out}");
    let header = out
        .lines()
        .find(|l| l.contains("period[s]"))
        .expect("a table header");
    assert!(
        header.split_whitespace().any(|c| c == "half_angle[rad]"),
        "{out}"
    );
    let rows: Vec<&str> = out
        .lines()
        .filter(|l| l.trim_start().starts_with(char::is_numeric))
        .collect();
    assert_eq!(rows.len(), 2, "{out}");
    for r in rows {
        let cols: Vec<&str> = r.split_whitespace().collect();
        assert_eq!(cols[1], "true", "a cycle at every point: {r}");
        let d: f64 = cols[3]
            .parse()
            .unwrap_or_else(|_| panic!("half_angle column: {r}"));
        assert!(d > 0.0, "{r}");
        // The column is as wide as its head: the value ends under it.
        let head_end = header.find("half_angle[rad]").unwrap() + "half_angle[rad]".len();
        let value_end = r[..head_end].trim_end().len();
        assert!(
            value_end == head_end && r[..head_end].ends_with(cols[3]),
            "{header}\n{r}"
        );
    }
}

#[test]
fn surface_uses_the_declared_names_and_refuses_a_model_without_a_ratio() {
    let out = walker(&[
        "surface",
        "compass_gait_renamed",
        "--param",
        "mh",
        "--from",
        "1",
        "--to",
        "20",
        "--alpha",
        "0.2",
        "--quick",
        "--json",
    ])
    .unwrap_or_else(|e| panic!("{e}"));
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["half_angle"].as_f64(), Some(0.2));
    assert_eq!(v["mu"].as_array().map(Vec::len), Some(11));
    assert!(v.get("alpha").is_none() && v.get("nu").is_none(), "{v}");
    let e = walker(&["surface", "compass_gait_no_eps", "--param", "mh"]).unwrap_err();
    assert!(
        e.to_string().contains("declares no energy-loss ratio"),
        "{e}"
    );
    assert_eq!(e.exit_code(), 2);
}

/// A model whose parameters and coordinates are all Rust keywords (`type`, `self`, `fn`,
/// `crate`, `match`, `loop`) compiles (this crate's build would fail otherwise: the expressions
/// once used the bare keyword where the bindings had the trailing `_`), keeps its names at the
/// interface, and walks as the same model with ordinary names.
#[test]
fn keyword_names_compile_and_walk_as_ordinary_ones() {
    use walker_external::compass_gait_keywords as keywords;
    let k = keywords::Params::default();
    assert_eq!(
        k.state_names(),
        ["match", "loop", "match_dot", "loop_dot"].as_slice()
    );
    let names: Vec<&str> = k.parameters().iter().map(|p| p.name).collect();
    assert_eq!(names, ["crate", "type", "fn", "self", "g", "gamma"]);
    assert_eq!(k.get("type"), Some(10.0));
    let opts = Options::default();
    let a = hybrid::simulate(&k, &start(), 3, &opts, false);
    let b = hybrid::simulate(&plain::Params::default(), &start(), 3, &opts, false);
    assert_eq!(a.steps.len(), 3, "{}", a.outcome);
    // The same equations, their terms in another order (the canonical form orders symbols by
    // name): equal to rounding.
    for (x, y) in a.steps.iter().zip(&b.steps) {
        for (u, v) in x.post.iter().zip(y.post.iter()) {
            assert!((u - v).abs() < 1e-12, "{:?} vs {:?}", x.post, y.post);
        }
        assert!((x.step_period - y.step_period).abs() < 1e-12);
    }
    // And through the command line, by its names.
    let out = walker(&[
        "simulate",
        "compass_gait_keywords",
        "--steps",
        "2",
        "--set",
        "type=9",
    ]);
    assert!(out.is_ok(), "{out:?}");
}

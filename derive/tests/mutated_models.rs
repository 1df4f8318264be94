//! Generated hostile model files: byte flips of the reference models, deep nesting, random
//! expressions in every kind of expression field, random ranges and limits. The property: every
//! outcome of parsing (and, for random expressions, deriving) is a result or a located error
//! (`FILE:LINE:COLUMN: message` with a `help:`), each within the time bound of
//! `common::bounded`. Fixed seeds, so CI runs the same cases every time; the case counts keep
//! the whole file within a few seconds. `WALKER_PROPTEST_SCALE=N` runs N times as many cases
//! (and `WALKER_PROPTEST_SEED=S` other ones) for a longer search, and
//! `WALKER_PROPTEST_STATS=1` prints how many cases loaded, failed and derived, and
//! `WALKER_PROPTEST_SHRINK=0` reports a failing case at once (shrinking a case that runs into
//! the time bound takes 10 s a step; see docs/reliability.md).

mod common;

use common::{bounded, located};
use proptest::prelude::*;
use proptest::test_runner::{Config, FileFailurePersistence, RngSeed};
use std::cell::Cell;
use walker_derive::model;

const MODELS: [&str; 3] = ["crossed_frames", "compass_gait", "rimless_wheel"];

fn text(model: &str) -> String {
    let path = format!("{}/../models/{model}.toml", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(path).unwrap()
}

fn env(name: &str) -> Option<u64> {
    std::env::var(name).ok().and_then(|s| s.parse().ok())
}

fn config(cases: u32, seed: u64) -> Config {
    let scale = env("WALKER_PROPTEST_SCALE").unwrap_or(1) as u32;
    Config {
        cases: cases.saturating_mul(scale.max(1)),
        max_shrink_iters: env("WALKER_PROPTEST_SHRINK").unwrap_or(32) as u32,
        rng_seed: RngSeed::Fixed(seed ^ env("WALKER_PROPTEST_SEED").unwrap_or(0)),
        failure_persistence: Some(Box::new(FileFailurePersistence::WithSource("regressions"))),
        ..Config::default()
    }
}

thread_local! {
    /// Counts of outcomes in this test's thread: loaded, refused, derived.
    static COUNTS: Cell<[usize; 3]> = const { Cell::new([0; 3]) };
}

fn count(which: usize) {
    COUNTS.with(|c| {
        let mut v = c.get();
        v[which] += 1;
        c.set(v);
    });
}

/// Prints this test's counts so far with `WALKER_PROPTEST_STATS=1` (the last line of a test is
/// its total).
fn stats(test: &str) {
    if std::env::var_os("WALKER_PROPTEST_STATS").is_some() {
        let [loaded, refused, derived] = COUNTS.with(Cell::get);
        eprintln!(
            "{test}: loaded {loaded}, refused with a located error {refused}, derived {derived}"
        );
    }
}

/// Parses `bytes` as `models/NAME.toml` within the time bound; an error must be located.
fn parse_is_result_or_located(name: &str, bytes: Vec<u8>) -> Option<model::Model> {
    let file = format!("models/{name}.toml");
    let outcome = bounded(move || model::parse_model_bytes(&file, &bytes));
    match outcome {
        Ok(m) => {
            count(0);
            Some(m)
        }
        Err(e) => {
            count(1);
            located(&e.to_string());
            None
        }
    }
}

/// A byte edit: at `at` (modulo the length), replace, insert or delete.
#[derive(Clone, Debug)]
enum Mutation {
    Replace(usize, u8),
    Insert(usize, u8),
    Delete(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    // Bytes that matter to TOML and to expressions, and any byte at all.
    let byte = prop_oneof![
        prop::sample::select(b"\"'[]{}=,.#\n\r\t\x0c\\()^*/+-e0123456789".to_vec()),
        any::<u8>(),
    ];
    prop_oneof![
        (any::<usize>(), byte.clone()).prop_map(|(i, b)| Mutation::Replace(i, b)),
        (any::<usize>(), byte).prop_map(|(i, b)| Mutation::Insert(i, b)),
        any::<usize>().prop_map(Mutation::Delete),
    ]
}

fn apply(mut bytes: Vec<u8>, edits: &[Mutation]) -> Vec<u8> {
    for m in edits {
        let n = bytes.len().max(1);
        match *m {
            Mutation::Replace(i, b) if !bytes.is_empty() => bytes[i % n] = b,
            Mutation::Insert(i, b) => bytes.insert(i % (bytes.len() + 1), b),
            Mutation::Delete(i) if !bytes.is_empty() => {
                bytes.remove(i % n);
            }
            _ => {}
        }
    }
    bytes
}

/// Random expressions over `names`: numbers (some past the limits), calls, powers, nesting.
fn expression(names: &'static [&'static str]) -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        prop::sample::select(names).prop_map(String::from),
        (0u32..1000).prop_map(|n| n.to_string()),
        prop::sample::select(&["0.5", "1e-3", "2.5E+2", "1e308", "1e309", "0", "pi", "pi/2"][..])
            .prop_map(String::from),
    ];
    leaf.prop_recursive(6, 48, 3, |inner| {
        prop_oneof![
            (
                inner.clone(),
                prop::sample::select(&["+", "-", "*", "/", "^"][..]),
                inner.clone()
            )
                .prop_map(|(a, op, b)| format!("({a}) {op} ({b})")),
            (
                prop::sample::select(&["sin", "cos", "sqrt", "-", "tan"][..]),
                inner.clone()
            )
                .prop_map(|(f, a)| format!("{f}({a})")),
            (inner, -3i32..40).prop_map(|(a, k)| format!("({a})^{k}")),
        ]
    })
}

/// Token soup: what a parser sees from a garbled expression.
fn soup() -> impl Strategy<Value = String> {
    prop::collection::vec(
        prop::sample::select(
            &[
                "m",
                "l",
                "theta1",
                "frame2.theta",
                "(",
                ")",
                "+",
                "-",
                "*",
                "/",
                "^",
                "sin(",
                "sqrt(",
                ",",
                "1",
                "2.5",
                "1e99999",
                ".",
                " ",
                "pi",
                "#",
                "a.b.c",
                "9x",
            ][..],
        ),
        0..24,
    )
    .prop_map(|t| t.concat())
}

const PARAMS: &[&str] = &["m", "l", "r", "I", "eta", "phi", "g"];
const STATE: &[&str] = &["m", "l", "r", "I", "theta1", "theta2", "phi"];
const RELABEL: &[&str] = &["l", "frame1.theta", "frame2.theta", "frame1.x", "frame2.z"];

/// Fields of crossed_frames.toml, each `(text to replace, template with {} for the expression,
/// the names its scope knows)`.
const FIELDS: &[(&str, &str, &[&str])] = &[
    ("g = \"g\"\nslope", "g = \"{}\"\nslope", PARAMS),
    ("slope = \"phi\"", "slope = \"{}\"", PARAMS),
    (
        "mass = \"m\"\ninertia = \"I\"\nangle = \"theta1\"",
        "mass = \"{}\"\ninertia = \"I\"\nangle = \"theta1\"",
        PARAMS,
    ),
    (
        "inertia = \"I\"\nangle = \"theta1\"",
        "inertia = \"{}\"\nangle = \"theta1\"",
        PARAMS,
    ),
    ("angle = \"theta1\"", "angle = \"{}\"", STATE),
    ("expr = \"m*r^2\"", "expr = \"{}\"", PARAMS),
    ("coefficient = \"eta\"", "coefficient = \"{}\"", PARAMS),
    ("expr = \"(theta1 - theta2)/2\"", "expr = \"{}\"", STATE),
    ("\"frame1.theta - pi/2\"", "\"{}\"", RELABEL),
    (
        "theta2 = \"-alpha\"",
        "theta2 = \"{}\"",
        &["alpha", "pi", "l"],
    ),
];

fn with_field(field: usize, expr: &str) -> Vec<u8> {
    let (from, template, _) = FIELDS[field];
    let good = text("crossed_frames");
    assert_eq!(good.matches(from).count(), 1, "{from}");
    good.replace(from, &template.replace("{}", expr))
        .into_bytes()
}

proptest! {
    #![proptest_config(config(96, 0x5eed_0001))]
    #[test]
    fn byte_flips_give_a_result_or_a_located_error(
        model in 0..MODELS.len(),
        edits in prop::collection::vec(mutation(), 1..8),
    ) {
        let name = MODELS[model];
        parse_is_result_or_located(name, apply(text(name).into_bytes(), &edits));
        stats("byte flips");
    }
}

proptest! {
    #![proptest_config(config(24, 0x5eed_0002))]
    #[test]
    fn deep_nesting_gives_a_result_or_a_located_error(
        openers in prop_oneof![0usize..300, 0usize..3000].prop_flat_map(|n| {
            prop::collection::vec(
                prop::sample::select(&["(", "-", "sqrt(", "cos(", "-(", "2^("][..]),
                n,
            )
        }),
        field in 0..FIELDS.len(),
    ) {
        let names = FIELDS[field].2;
        let closers: String = openers.iter().map(|o| if o.ends_with('(') { ")" } else { "" }).collect();
        let expr = format!("{}{}{}", openers.concat(), names[0], closers);
        parse_is_result_or_located("crossed_frames", with_field(field, &expr));
        stats("deep nesting");
    }
}

proptest! {
    #![proptest_config(config(32, 0x5eed_0003))]
    #[test]
    fn random_expressions_parse_and_derive_or_give_a_located_error(
        (field, expr) in (0..FIELDS.len()).prop_flat_map(|f| (Just(f), expression(FIELDS[f].2))),
    ) {
        if let Some(m) = parse_is_result_or_located("crossed_frames", with_field(field, &expr)) {
            let outcome = bounded(move || walker_derive::derive_equations(&m).map(|_| ()));
            match outcome {
                Ok(()) => {
                    count(2);
                }
                // The derivation's own failures (a singular system) are named by file.
                Err(e) => prop_assert!(e.to_string().starts_with("models/crossed_frames.toml:"), "{e}"),
            }
        }
        stats("random expressions");
    }
}

proptest! {
    #![proptest_config(config(64, 0x5eed_0004))]
    #[test]
    fn token_soup_gives_a_result_or_a_located_error(
        field in 0..FIELDS.len(),
        expr in soup(),
    ) {
        parse_is_result_or_located("crossed_frames", with_field(field, &expr));
        stats("token soup");
    }
}

proptest! {
    #![proptest_config(config(64, 0x5eed_0005))]
    #[test]
    fn ranges_and_limits_give_a_result_or_a_located_error(
        range in prop_oneof![
            "[\\[\\](),0-9.pinf/ +*-]{0,16}",
            prop::sample::select(&["[0, pi/2)", "(0, 1)", "[0.3, 0.3]", "(-inf, inf)"][..])
                .prop_map(String::from),
        ],
        limit in prop::option::of((
            prop::sample::select(&["depth", "terms", "sqrt_nesting", "contacts", "x"][..]),
            prop_oneof![Just(-1i64), 0i64..5000, Just(i64::MAX)],
        )),
    ) {
        let from = "value = 0.3\nunit = \"rad\"\nrange = \"[0, pi/2)\"";
        let good = text("crossed_frames");
        assert_eq!(good.matches(from).count(), 1);
        let good = good.replace(from, &format!("value = 0.3\nunit = \"rad\"\nrange = \"{range}\""));
        let src = match limit {
            Some((key, value)) => format!("{good}\n[limits]\n{key} = {value}\n"),
            None => good,
        };
        parse_is_result_or_located("crossed_frames", src.into_bytes());
        stats("ranges and limits");
    }
}

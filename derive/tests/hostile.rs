//! Hostile model files: one regression test per input that once hung, overflowed the stack or
//! gave a poor error. Each asserts a located error (`FILE:LINE:COLUMN: ` and a `help:` line) or
//! a result within a time bound: here the bound is the property ("nothing runs unbounded"), so
//! each runs in a thread of its own with a 2 MiB stack and fails after 10 s.

mod common;

use common::{bounded, edit, edit_err, located, FILE};
use walker_derive::model::{self, Limits};

/// Frame 1's mass, inertia and angle: the place most edits below change.
const FRAME1: &str = "mass = \"m\"\ninertia = \"I\"\nangle = \"theta1\"";

/// Frame 1 with the mass `mass`.
fn mass(mass: &str) -> String {
    format!("mass = \"{mass}\"\ninertia = \"I\"\nangle = \"theta1\"")
}

#[test]
fn deep_parentheses_are_a_located_error() {
    let deep = format!("{}m{}", "(".repeat(10_000), ")".repeat(10_000));
    let e = edit_err(FRAME1, &mass(&deep));
    assert!(e.message.contains("limit of 256 levels (depth"), "{e}");
    assert!(e.help.contains("[limits] depth"), "{e}");
    // At the first parenthesis past the limit: column 8 of `mass = "` plus 256.
    assert_eq!(e.column, 9 + 256, "{e}");
}

#[test]
fn deep_unary_minus_is_a_located_error() {
    let deep = format!("{}m", "-".repeat(10_000));
    let e = edit_err(FRAME1, &mass(&deep));
    assert!(e.message.contains("(depth"), "{e}");
}

#[test]
fn long_chain_is_a_located_error_not_a_stack_overflow() {
    // A left-associative chain nests one level per operator in the tree every pass walks.
    let long = vec!["m"; 100_000].join(" + ");
    let e = edit_err(FRAME1, &mass(&long));
    assert!(e.message.contains("(depth"), "{e}");
}

#[test]
fn raised_depth_admits_a_deeper_expression() {
    let deep = format!("{}m{}", "(".repeat(300), ")".repeat(300));
    edit_err(FRAME1, &mass(&deep));
    let m =
        edit(FRAME1, &mass(&deep), "\n[limits]\ndepth = 400\n").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(m.limits.depth, 400);
}

#[test]
fn deepest_allowed_expression_fits_a_small_stack() {
    // At the ceiling of `depth`, parsing and conversion (and dropping the tree) fit 4 MiB, half
    // the 8 MiB main thread on which build scripts and the `walker` binary derive. Measured
    // (release build, 2026-12-24): 1023 nested parentheses need about 1.95 MiB (the parser's
    // six frames a level, 1.9 kB), the sqrt chain 1.45 MiB, the others 1.2 MiB. This said 1 MiB
    // until then and passed only in a full run, where glibc handed the thread a cached 2 MiB
    // stack of an earlier test's; run alone, or in another order, it overflowed.
    let max = Limits::ceiling("depth").unwrap().max;
    let limits = Limits {
        depth: max,
        ..Limits::default()
    };
    for text in [
        format!("{}m{}", "(".repeat(max - 1), ")".repeat(max - 1)),
        format!("{}m", "-".repeat(max - 1)),
        vec!["m"; max].join(" + "),
        vec!["m"; max].join(" / "),
        format!(
            "{}m{}",
            "sqrt(-".repeat(max / 2 - 1),
            ")".repeat(max / 2 - 1)
        ),
    ] {
        let t = text.clone();
        let ok = std::thread::Builder::new()
            .stack_size(4 << 20)
            .spawn(move || {
                use walker_derive::expr::{from_ast::from_ast_limited, parse::parse_with, Expr};
                let ast = parse_with(&t, &limits).map_err(|e| e.message)?;
                let sym = |s: &str| Some(Expr::symbol(s));
                let _ = from_ast_limited(&ast, &sym, &limits);
                Ok::<_, String>(())
            })
            .unwrap()
            .join()
            .expect("no stack overflow");
        ok.unwrap_or_else(|e| panic!("{}...: {e}", &text[..20]));
    }
}

#[test]
fn huge_decimal_exponent_is_refused_before_computing() {
    for (number, column) in [("1e99999", 9), ("1e3000", 9), ("2.5E-400", 9), ("1e309", 9)] {
        let e = edit_err(FRAME1, &mass(&format!("{number}*m")));
        assert!(e.message.contains("number_exponent"), "{e}");
        assert_eq!(e.column, column, "{e}");
    }
    // 1e308 is an f64, and exact: it loads.
    edit(FRAME1, &mass("1e308*m"), "").unwrap_or_else(|e| panic!("{e}"));
    let e = edit_err(FRAME1, &mass(&format!("{}*m", "1".repeat(41))));
    assert!(e.message.contains("41 digits"), "{e}");
}

#[test]
fn nested_sqrt_in_a_relabel_is_a_located_error() {
    let mut s = String::from("frame2.theta");
    for _ in 0..100 {
        s = format!("sqrt({s})");
    }
    let e = edit_err("theta1 = \"frame2.theta\"", &format!("theta1 = \"{s}\""));
    assert!(e.message.contains("sqrt_nesting"), "{e}");
    assert!(e.help.contains("[limits] sqrt_nesting"), "{e}");
}

#[test]
fn half_power_in_a_point_derives_in_bounded_time() {
    // `x^(1/2)` is `sqrt(x)`, the engine's rule for half-integer exponents.
    let from = "tip0 = [\"-l\", \"0\"], tip1 = [\"0\", \"-l\"], tip2 = [\"l\", \"0\"], tip3 = [\"0\", \"l\"] }\nattach = { point = \"tip0\", to = \"ground\" }";
    let to = "tip0 = [\"-l\", \"((I))^(1/2)\"], tip1 = [\"0\", \"-l\"], tip2 = [\"l\", \"0\"], tip3 = [\"0\", \"l\"] }\nattach = { point = \"tip0\", to = \"ground\" }";
    let m = edit(from, to, "").unwrap_or_else(|e| panic!("{e}"));
    let outcome = bounded(move || walker_derive::derive_equations(&m).map(|_| ()));
    if let Err(e) = outcome {
        located(&e.to_string());
    }
}

#[test]
fn expansion_past_the_term_limit_is_refused() {
    let e = edit_err(FRAME1, &mass("(m + l + r + eta + phi + g)^32"));
    assert!(e.message.contains("(terms)"), "{e}");
    assert!(e.help.contains("[limits] terms"), "{e}");
    // Column of the power's start.
    assert_eq!(e.column, 9, "{e}");
    // A small expansion is fine.
    edit(FRAME1, &mass("(m + l)^8"), "").unwrap_or_else(|e| panic!("{e}"));
    // Sums of fractions multiply out their denominators.
    let sum: Vec<String> = (1..=20).map(|k| format!("1/(m + {k}*l + r)")).collect();
    let e = edit_err(FRAME1, &mass(&sum.join(" + ")));
    assert!(e.message.contains("(terms)"), "{e}");
}

#[test]
fn towers_of_powers_and_huge_angle_factors_are_refused() {
    let e = edit_err(FRAME1, &mass("(((m^32)^32)^32)^32"));
    assert!(e.message.contains("(degree)"), "{e}");
    let e = edit_err(FRAME1, &mass("2^2^2^2^2"));
    assert!(e.message.contains("too large"), "{e}");
    let e = edit_err(FRAME1, &mass("((((10^32)^32)^32)^32)^32"));
    assert!(e.message.contains("coefficient_digits"), "{e}");
    let e = edit_err(
        "angle = \"theta1\"",
        "angle = \"theta1 + 0*sin(100000*theta1)\"",
    );
    assert!(e.message.contains("(degree)"), "{e}");
}

#[test]
fn non_utf8_byte_is_located_at_its_line_and_column() {
    let good = std::fs::read_to_string(common::GOOD).unwrap();
    let mut bytes = good.into_bytes();
    let line3 = bytes
        .iter()
        .enumerate()
        .filter(|(_, b)| **b == b'\n')
        .nth(1)
        .unwrap()
        .0;
    // Line 3 is `name = "crossed_frames"`; put a Latin-1 e-acute at its 5th character.
    bytes[line3 + 5] = 0xE9;
    let e = model::parse_model_bytes(FILE, &bytes).unwrap_err();
    assert_eq!((e.line, e.column), (3, 5), "{e}");
    assert!(e.message.contains("0xE9 is not valid UTF-8"), "{e}");
    assert!(e.help.contains("UTF-8"), "{e}");
    assert!(!e.help.contains("check the path"), "{e}");
}

#[test]
fn bare_cr_and_form_feed_have_a_message() {
    for (what, ch) in [
        ("carriage return", "\r"),
        ("form feed", "\u{c}"),
        ("NUL", "\0"),
    ] {
        let e = edit(
            "[[parameter]]\nname = \"l\"",
            &format!("[[parameter]]\nname = \"l\"{ch} # stray"),
            "",
        )
        .unwrap_err();
        assert!(e.message.contains(what), "{what}: {e}");
        assert!(!e.help.is_empty(), "{e}");
        assert_eq!(e.column, 11, "{e}");
    }
    // CR LF line endings are fine.
    let good = std::fs::read_to_string(common::GOOD).unwrap();
    model::parse_model(FILE, &good.replace('\n', "\r\n")).unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn division_by_zero_help_is_about_the_divisor() {
    let e = edit_err(FRAME1, &mass("m/(l - l)"));
    assert!(e.message.contains("division by zero"), "{e}");
    assert!(e.help.contains("divisor"), "{e}");
    assert!(!e.help.contains("trigonometric"), "{e}");
    assert_eq!(e.column, 11, "{e}");
}

#[test]
fn thirty_one_contacts_are_refused_at_the_thirty_first() {
    let extra: String = (0..23)
        .map(|k| format!("[[contact]]\nname = \"extra{k}\"\nat = \"frame1.hub\"\n"))
        .collect();
    let e = edit_err("[[descriptor]]", &format!("{extra}[[descriptor]]"));
    assert!(
        e.message
            .contains("31 contact points, more than the limit of 30"),
        "{e}"
    );
    let good = std::fs::read_to_string(common::GOOD).unwrap();
    let line = good[..good.find("[[descriptor]]").unwrap()]
        .matches('\n')
        .count()
        + 1;
    // The 31st contact is the 23rd extra one; its name is on its second line.
    assert_eq!(e.line, line + 22 * 3 + 1, "{e}");
}

#[test]
fn zero_mass_and_negative_inertia_are_located() {
    let e = edit_err(FRAME1, &mass("0"));
    assert!(e.message.contains("mass 0 kg"), "{e}");
    assert_eq!(e.column, 9, "{e}");
    // Through a parameter's default: its range says so first, at the value.
    let e = edit_err("value = 1.0\nunit = \"kg\"", "value = 0.0\nunit = \"kg\"");
    assert!(
        e.message
            .contains("`m` = 0 kg is outside its range (0, inf) kg"),
        "{e}"
    );
    assert_eq!((e.line, e.column), (8, 9), "{e}");
    // Without a range, at the body's mass.
    let e = edit_err(
        "value = 1.0\nunit = \"kg\"\nrange = \"(0, inf)\"",
        "value = 0.0\nunit = \"kg\"",
    );
    assert!(e.message.contains("with m = 0"), "{e}");
    let e = edit_err(
        "inertia = \"I\"\nangle = \"theta1\"",
        "inertia = \"-I\"\nangle = \"theta1\"",
    );
    assert!(e.message.contains("inertia"), "{e}");
    // A point mass (zero inertia) is fine.
    edit(
        "inertia = \"I\"\nangle = \"theta1\"",
        "inertia = \"0\"\nangle = \"theta1\"",
        "",
    )
    .unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn deep_toml_nesting_is_a_located_error() {
    let deep = format!("{}{}", "[".repeat(10_000), "]".repeat(10_000));
    let outcome =
        bounded(move || edit("[cycle]", &format!("junk = {deep}\n[cycle]"), "").map(|_| ()));
    located(&outcome.unwrap_err().to_string());
}

#[test]
fn limits_table_is_checked() {
    let cases = [
        ("depth = 5000", "outside 1..=1024"),
        ("depth = 0", "outside 1..=1024"),
        ("contacts = 40", "is fixed"),
        ("dpth = 3", "did you mean `depth`?"),
    ];
    for (entry, want) in cases {
        let e = edit("[cycle]", "[cycle]", &format!("\n[limits]\n{entry}\n")).unwrap_err();
        located(&e.to_string());
        assert!(e.to_string().contains(want), "{entry}: {e}");
    }
}

/// A default of a magnitude the equations cannot be computed at in double precision is refused
/// at its value, as a value set at run time is.
#[test]
fn a_default_beyond_the_magnitudes_is_located() {
    for v in ["1e-40", "1e40"] {
        let e = edit_err(
            "value = 1.0\nunit = \"kg\"",
            &format!("value = {v}\nunit = \"kg\""),
        );
        assert!(
            e.message
                .contains("is outside the magnitudes the equations are computed at"),
            "{v}: {e}"
        );
        assert_eq!(e.column, 9, "{e}");
    }
    assert_eq!(walker_derive::model::MAGNITUDES, (1e-30, 1e30));
}

#[test]
fn parameter_range_is_checked_with_its_unit() {
    let from = "value = 0.3\nunit = \"rad\"\nrange = \"[0, pi/2)\"";
    let e = edit_err(from, "value = 2.0\nunit = \"rad\"\nrange = \"[0, pi/2)\"");
    assert!(
        e.message
            .contains("`phi` = 2 rad is outside its range [0, pi/2) rad"),
        "{e}"
    );
    assert_eq!(e.column, 9, "{e}");
    let e = edit_err(from, "value = 0.3\nunit = \"rad\"\nrange = \"[0, slope)\"");
    assert!(e.message.contains("unknown symbol `slope`"), "{e}");
    assert_eq!(e.column, 14, "{e}");
    let m = edit(
        from,
        "value = 0.3\nunit = \"rad\"\nrange = \"[0, pi/2)\"",
        "",
    )
    .unwrap();
    let phi = m.parameters.iter().find(|p| p.name == "phi").unwrap();
    let range = phi.range.as_ref().unwrap();
    assert!(range.contains(0.0) && !range.contains(std::f64::consts::FRAC_PI_2));
    assert!(range.check("phi", -0.1, "rad").is_err());
}

#[test]
fn toml_error_without_text_gets_a_message() {
    // Found by fuzzing: the TOML reader reports `doc =` at the end of the file with no text.
    let good = std::fs::read_to_string(common::GOOD).unwrap();
    let cut = good.find("doc = ").unwrap() + "doc =".len();
    let e = model::parse_model(FILE, &good[..cut]).unwrap_err();
    located(&e.to_string());
    assert!(e.message.contains("the file ends here"), "{e}");
    assert_eq!((e.line, e.column), (4, 6), "{e}");
}

#[test]
fn constant_sqrt_mass_derives_in_bounded_time() {
    // Found by `mutated_models` (seed 7, scale 50): 47 s with the engine before its rewrite
    // (`sqrt(671/115)` alone 3.4 s).
    let m = edit(FRAME1, &mass("(sqrt(671/115))^11"), "").unwrap_or_else(|e| panic!("{e}"));
    let outcome = bounded(move || walker_derive::derive_equations(&m).map(|_| ()));
    if let Err(e) = outcome {
        located(&e.to_string());
    }
}

#[test]
fn pivot_off_the_centre_of_mass_derives_in_bounded_time() {
    // Found by the `derive` fuzz target (with `I = m*r`, which alone derives at once): minutes
    // with the engine before its rewrite. Frame 2 hangs from frame 1's hub by its own hub, here
    // at [0, 2] from its centre of mass.
    let good = std::fs::read_to_string(common::GOOD).unwrap();
    let points = "points = { hub = [\"0\", \"0\"],";
    let second = good.rfind(points).unwrap();
    let src = format!(
        "{}points = {{ hub = [\"0\", \"2\"],{}",
        &good[..second],
        &good[second + points.len()..]
    );
    let m = model::parse_model(FILE, &src).unwrap_or_else(|e| panic!("{e}"));
    let outcome = bounded(move || walker_derive::derive_equations(&m).map(|_| ()));
    if let Err(e) = outcome {
        located(&e.to_string());
    }
}

/// A derived parameter whose value at the defaults is not a number is refused at its expression,
/// range or none: an inertia 1/(r - 0.3) at r = 0.3 (inf) or sqrt(r - 1) (NaN) was read, and its
/// value printed as `null`.
#[test]
fn a_derived_parameter_that_is_not_a_number_at_the_defaults_is_refused() {
    for (expr, value) in [("m/(r - 0.3)", "inf"), ("m*sqrt(r - 1)", "NaN")] {
        for range in ["range = \"[0, inf)\"\n", ""] {
            let e = edit_err(
                "expr = \"m*r^2\"\nunit = \"kg m^2\"\nrange = \"[0, inf)\"\n",
                &format!("expr = \"{expr}\"\nunit = \"kg m^2\"\n{range}"),
            );
            let shown = e.to_string();
            assert!(
                shown.contains(&format!("`I` = {value} kg m^2")) && shown.contains("finite"),
                "{expr}, {range:?}: {shown}"
            );
        }
    }
}

/// The compass gait with its stance leg's hip point at `b*sin(k*theta1)`: its impact's
/// simplification ran 15 minutes without end for k = 1 (a pseudo-remainder sequence whose
/// coefficients grew without bound inside one gcd), and printing the k = 1000 energy took 13 s
/// (cos(theta1)^1000 by Chebyshev polynomials). With that leg alone the walker is another one
/// after each strike (the relabel swaps it with a plain leg) and its striking foot is not on the
/// ground at the mirrored posture; the derivation now refuses it, still inside the bound. With
/// both legs' hip points at `b*cos(theta)`, `b*(1 + theta^2)` or `b*cos(1000*theta)` (even in the
/// angle, so that the mirrored legs are of one length; the last prints cos(1000 alpha) terms) the
/// walker derives, emits and prints inside the bound (1.3 s for the last, 2026-12-24). (Both legs
/// at `sin(1000*theta)`, which is not a walker, took 16 s, most of it in big-integer gcds.)
#[test]
fn a_point_at_a_sine_of_its_angle_derives_and_prints_in_bounded_time() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/compass_gait.toml");
    let stance = "points = { foot = [\"-a\", \"0\"], hip = [\"b\", \"0\"] }\nattach = { point = \"foot\", to = \"ground\" }";
    let swing = "points = { foot = [\"-a\", \"0\"], hip = [\"b\", \"0\"] }\nattach = { point = \"hip\", to = \"leg1.hip\" }";
    let at =
        |points: &str, hip: &str| points.replace("[\"b\", \"0\"]", &format!("[\"{hip}\", \"0\"]"));
    let derived = |src: String| {
        bounded(move || {
            let m =
                model::parse_model("models/compass_gait.toml", &src).map_err(|e| e.to_string())?;
            let eq = walker_derive::derive_equations(&m).map_err(|e| e.to_string())?;
            walker_derive::emit::emit(&eq).unwrap_or_else(|e| panic!("{e}"));
            Ok::<_, String>(format!("{} {}", eq.kinetic, eq.potential))
        })
    };
    for hip in ["b*sin(theta1)", "b*(1+theta1)", "b*sin(1000*theta1)"] {
        let one_leg = common::edited_file(path, stance, &at(stance, hip));
        let e = derived(one_leg).expect_err(hip);
        // Refused at the posture (the striking foot cannot reach the ground with the legs
        // mirrored) or at the relabel (it can, but the walker is another one after it).
        assert!(
            (e.contains(":106:") && e.contains("on the ground apart from the stance contact"))
                || (e.contains(":102:") && e.contains("is not the walker before it")),
            "{hip}: {e}"
        );
    }
    // Both legs alike, with a hip point even in the leg's angle, so that the mirrored legs of
    // the posture are of one length and the relabel swaps like for like.
    for hip in ["b*cos(theta1)", "b*(1+theta1^2)", "b*cos(1000*theta1)"] {
        let both = common::edited_file(path, stance, &at(stance, hip))
            .replace(swing, &at(swing, &hip.replace("theta1", "theta2")));
        assert_eq!(
            (
                both.matches(hip).count(),
                both.matches(&hip.replace("theta1", "theta2")).count()
            ),
            (1, 1)
        );
        let text = derived(both).unwrap_or_else(|e| panic!("{hip}: {e}"));
        assert!(
            text.contains("theta1") && text.contains("theta2"),
            "{hip}: {text}"
        );
    }
}

/// The derivation as a whole has a work budget (20 times `[limits] derivation_budget`): a
/// compass gait whose leg point is `b*(1 + (four sines and cosines)^8)`, every expression within
/// its limits, derived for 94 s before it was refused for another reason; it is refused for its
/// budget now. Past a budget every polynomial operation gives zero until the work is abandoned,
/// so each shipped model is derived under budgets from 1 term operation up, threefold each time
/// (an enclosing budget bounds the derivation's own), until one is enough: each ends in a refusal
/// or, the first that is enough, in its equations, never in a panic.
#[test]
fn a_derivation_past_its_whole_budget_is_refused_and_never_panics() {
    use walker_derive::expr::budget::within;
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../models");
    for name in [
        "compass_gait",
        "crossed_frames",
        "simplest_walker",
        "kneed_walker",
        "crossed_frames_telescopic",
        "crossed_frames_flight",
        "spring_mass_walker",
        "rimless_wheel",
    ] {
        let m = model::load(std::path::Path::new(&format!("{dir}/{name}.toml")))
            .unwrap_or_else(|e| panic!("{e}"));
        let full = walker_derive::derive_equations(&m).unwrap_or_else(|e| panic!("{e}"));
        let mut refused = 0;
        let mut derived = false;
        let mut budget = 1u64;
        while budget < 100_000_000 {
            let m = m.clone();
            let outcome = bounded(move || {
                within(budget, || {
                    walker_derive::derive_equations(&m).map(|eq| eq.coordinates)
                })
            });
            match outcome {
                // Past the enclosing budget: refused, by it or by the derivation's own.
                None | Some(Err(_)) => refused += 1,
                Some(Ok(c)) => {
                    assert_eq!(c, full.coordinates, "{name}");
                    derived = true;
                    break;
                }
            }
            budget = budget * 3 + 1;
        }
        // The smallest budgets stop every model; one below the derivation's own is enough.
        assert!(
            refused >= 3 && derived,
            "{name}: {refused} budgets refused, derived {derived}"
        );
    }
}

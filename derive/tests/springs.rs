//! Springs (the compliant, telescopic variants): a point mass on a massless telescopic leg whose
//! length is a coordinate, with a linear spring along it. The derivation must give
//! `K = m (L'^2 + L^2 theta'^2) / 2`, `P = m g L cos(theta + phi) + k (L - l0)^2 / 2`, both for a
//! spring written with `length = "L"` and one written `between` two points (a sqrt atom).

use std::collections::BTreeMap;
use walker_derive::{derive_equations, model::parse_model};

const MODEL: &str = r#"
name = "pogo"
doc = "Point mass on a telescopic spring leg."
[[parameter]]
name = "m"
value = 80.0
unit = "kg"
doc = "Mass."
[[parameter]]
name = "k"
value = 13969.44
unit = "N/m"
doc = "Leg stiffness."
[[parameter]]
name = "l0"
value = 1.0
unit = "m"
doc = "Rest length."
[[parameter]]
name = "g"
value = 9.81
unit = "m/s^2"
doc = "Gravity."
[[parameter]]
name = "phi"
value = 0.0
unit = "rad"
doc = "Slope."
[[coordinate]]
name = "theta"
unit = "rad"
doc = "Leg angle from the slope normal."
[[coordinate]]
name = "L"
unit = "m"
doc = "Leg length."
[gravity]
g = "g"
slope = "phi"
[[body]]
name = "mass"
mass = "m"
inertia = "0"
angle = "theta"
points = { foot = ["-L", "0"] }
attach = { point = "foot", to = "ground" }
[[contact]]
name = "foot"
at = "mass.foot"
SPRING
"#;

fn check(spring: &str) {
    let src = MODEL.replace("SPRING", spring);
    let m = parse_model("pogo.toml", &src).unwrap_or_else(|e| panic!("{e}"));
    let eq = derive_equations(&m).unwrap_or_else(|e| panic!("{e}"));
    let mut rng = 0x2545_f491_4f6c_dd1du64;
    let mut next = || {
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        (rng >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..50 {
        let vals: BTreeMap<&str, f64> = [
            ("m", 50.0 + 50.0 * next()),
            ("k", 1e4 * (0.5 + next())),
            ("l0", 0.8 + 0.4 * next()),
            ("g", 9.81),
            ("phi", 0.2 * next()),
            ("theta", next() - 0.5),
            ("L", 0.7 + 0.5 * next()),
            ("theta_dot", 4.0 * next() - 2.0),
            ("L_dot", 2.0 * next() - 1.0),
        ]
        .into_iter()
        .collect();
        let v = |s: &str| vals.get(s).copied();
        let get = |s: &str| vals[s];
        let (mm, k, l0, g, phi, th, l) = (
            get("m"),
            get("k"),
            get("l0"),
            get("g"),
            get("phi"),
            get("theta"),
            get("L"),
        );
        let (thd, ld) = (get("theta_dot"), get("L_dot"));
        let kin = mm * (ld * ld + l * l * thd * thd) / 2.0;
        let pot = mm * g * l * (th + phi).cos() + k * (l - l0).powi(2) / 2.0;
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * (1.0 + b.abs());
        assert!(close(eq.kinetic.eval(&v).unwrap(), kin));
        assert!(close(eq.potential.eval(&v).unwrap(), pot));
        // M = diag(m L^2, m) in (theta, L); g = dP/dq.
        assert!(close(
            eq.mass_matrix.get(0, 0).eval(&v).unwrap(),
            mm * l * l
        ));
        assert!(close(eq.mass_matrix.get(1, 1).eval(&v).unwrap(), mm));
        assert!(close(eq.mass_matrix.get(0, 1).eval(&v).unwrap(), 0.0));
        assert!(close(
            eq.gravity.get(0, 0).eval(&v).unwrap(),
            -mm * g * l * (th + phi).sin()
        ));
        assert!(close(
            eq.gravity.get(1, 0).eval(&v).unwrap(),
            mm * g * (th + phi).cos() + k * (l - l0)
        ));
        // Centrifugal term of the leg length: c_L = -m L theta'^2.
        assert!(close(
            eq.coriolis.get(1, 0).eval(&v).unwrap(),
            -mm * l * thd * thd
        ));
    }
}

#[test]
fn spring_along_a_coordinate() {
    check("[[spring]]\nname = \"leg\"\nstiffness = \"k\"\nrest_length = \"l0\"\nlength = \"L\"\n");
}

#[test]
fn spring_between_two_points_uses_the_distance() {
    check("[[spring]]\nname = \"leg\"\nstiffness = \"k\"\nrest_length = \"l0\"\nbetween = [\"mass.foot\", \"mass.com\"]\n");
}

/// Regression: the derivation's time depended on the symbols' names (the gcd's main variable
/// followed name order; renaming m to w in the compass gait made it run for minutes). The
/// main variable is now the one of lowest degree; the renamed model must derive like the original
/// (a regression shows as this test running for minutes, not as a timed assertion).
#[test]
fn derivation_does_not_depend_on_symbol_names() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/compass_gait.toml");
    let src = std::fs::read_to_string(path).unwrap();
    let renamed = src
        .replace("name = \"compass_gait\"", "name = \"cgw\"")
        .replace("name = \"m\"\n", "name = \"w\"\n")
        .replace("mass = \"m\"", "mass = \"w\"");
    let a = derive_equations(&parse_model("compass_gait.toml", &src).unwrap()).unwrap();
    let b = derive_equations(&parse_model("cgw.toml", &renamed).unwrap()).unwrap();
    // The same Xi up to the renaming, at a point.
    let xa = a.impact.as_ref().unwrap().xi_posture.as_ref().unwrap();
    let xb = b.impact.as_ref().unwrap().xi_posture.as_ref().unwrap();
    fn at(leg_mass: &'static str) -> impl Fn(&str) -> Option<f64> {
        move |s: &str| match s {
            _ if s == leg_mass => Some(5.0),
            "mh" => Some(10.0),
            "a" => Some(0.5),
            "b" => Some(0.4),
            "alpha" => Some(0.27),
            _ => None,
        }
    }
    for (ea, eb) in xa.data.iter().zip(&xb.data) {
        let (va, vb) = (ea.eval(&at("m")).unwrap(), eb.eval(&at("w")).unwrap());
        assert!((va - vb).abs() < 1e-12 * (1.0 + va.abs()), "{va} vs {vb}");
    }
}

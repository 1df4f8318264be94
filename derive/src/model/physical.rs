//! The model's physical quantities that keep a sign: a body's mass and inertia, a damper's
//! coefficient, a spring's stiffness, rest length and damping. Validation checks them at the
//! parameters' defaults (refusing the file at the quantity's line); the generated `set` checks
//! them again at every value set at run time, so that a parameter without a `range` cannot make
//! a mass negative or a damper feed energy in (`walker cycle --set J=-0.1` reported a "stable"
//! cycle of a walker with a negative inertia). One list of rules serves both.

use super::{Expression, Model, SpringLength};

/// What sign a quantity must have, its name and unit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rule {
    /// The quantity's name in a message: `mass`, `inertia`, `stiffness`...
    pub what: &'static str,
    /// Its unit.
    pub unit: &'static str,
    /// Zero allowed (else it must be positive).
    pub zero_ok: bool,
}

impl Rule {
    /// Whether `v` breaks the rule (a value that is not finite does).
    pub fn broken_by(&self, v: f64) -> bool {
        !v.is_finite() || if self.zero_ok { v < 0.0 } else { v <= 0.0 }
    }

    /// What a value must be, for a message: `positive`, `zero or positive`, `a finite number`.
    pub fn need(&self, v: f64) -> &'static str {
        match (v.is_finite(), self.zero_ok) {
            (false, _) => "a finite number",
            (true, true) => "zero or positive",
            (true, false) => "positive",
        }
    }
}

/// A rule: the quantity `what` in `unit`, zero allowed or not.
const fn rule(what: &'static str, unit: &'static str, zero_ok: bool) -> Rule {
    Rule {
        what,
        unit,
        zero_ok,
    }
}

/// The gravitational acceleration: a negative g is a walk uphill, which a negative slope says.
pub const GRAVITY: Rule = rule("gravitational acceleration g", "m/s^2", true);
/// A body's mass: positive (a massless body makes the mass matrix singular).
pub const BODY_MASS: Rule = rule("mass", "kg", false);
/// A body's moment of inertia about its centre of mass: 0 for a point mass, never negative.
pub const BODY_INERTIA: Rule = rule("inertia", "kg m^2", true);
/// A rotational damper's coefficient: a negative one feeds energy in (dE/dt = -c w^2 > 0).
pub const DAMPER_COEFFICIENT: Rule = rule("coefficient", "N m s/rad", true);
/// A spring's stiffness where the spring may be off (between points, or of a length).
pub const SPRING_STIFFNESS: Rule = rule("stiffness", "N/m", true);
/// A telescopic spoke's or spring leg's stiffness: the walker bears on the ground through it.
pub const BEARING_STIFFNESS: Rule = rule("stiffness", "N/m", false);
/// A spring's rest length.
pub const REST_LENGTH: Rule = rule("rest length", "m", true);
/// A telescopic spoke's damping coefficient along it.
pub const SPRING_DAMPING: Rule = rule("damping coefficient", "N s/m", true);

/// The stiffness rule of a spring of this kind: a spoke or a leg bears the walker.
pub fn stiffness_rule(length: &SpringLength) -> Rule {
    match length {
        SpringLength::Spoke { .. } | SpringLength::Leg { .. } => BEARING_STIFFNESS,
        _ => SPRING_STIFFNESS,
    }
}

/// One quantity of a model under its rule.
#[derive(Clone, Debug)]
pub struct Quantity<'a> {
    /// Whose it is: ``body `leg1` ``, ``damper `hip` ``, ``spring `front` ``.
    pub owner: String,
    /// Its rule.
    pub rule: Rule,
    /// Its value, an expression of parameters.
    pub value: &'a Expression,
}

impl Model {
    /// Every quantity of the model that keeps a sign, in file order: gravity, bodies (mass,
    /// inertia), dampers, springs (stiffness, rest length, damping).
    pub fn physical_quantities(&self) -> Vec<Quantity<'_>> {
        fn q<'a>(owner: &str, rule: Rule, value: &'a Expression) -> Quantity<'a> {
            Quantity {
                owner: owner.to_string(),
                rule,
                value,
            }
        }
        let mut out = vec![q("`[gravity]`", GRAVITY, &self.gravity.g)];
        for b in &self.bodies {
            let owner = format!("body `{}`", b.name);
            out.push(q(&owner, BODY_MASS, &b.mass));
            out.push(q(&owner, BODY_INERTIA, &b.inertia));
        }
        for d in &self.dampers {
            let owner = format!("damper `{}`", d.name);
            out.push(q(&owner, DAMPER_COEFFICIENT, &d.coefficient));
        }
        for s in &self.springs {
            let owner = format!("spring `{}`", s.name);
            out.push(q(&owner, stiffness_rule(&s.length), &s.stiffness));
            out.push(q(&owner, REST_LENGTH, &s.rest_length));
            if let Some(c) = &s.damping {
                out.push(q(&owner, SPRING_DAMPING, c));
            }
        }
        out
    }
}

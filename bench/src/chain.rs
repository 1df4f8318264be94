//! The benchmark's walkers: planar N-link chains, with point masses or with inertias and a tip
//! impact, and the compass gait with leg inertias.
//!
//! A chain: link 1 is pinned at its foot to the ground, link k hangs by its foot from the top of
//! link k-1, and `q_k` is link k's absolute angle from the vertical (slope 0). Every link has its
//! own mass `m_k` [kg] and length `l_k` [m] as parameters, so no two links share a symbol and the
//! equations are those of a general chain.

use crate::model_file::{Body, Contact, Coord, Descriptor, Impact, ModelSpec, Param};

/// Which walker.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// Point masses at the link tops, no impact: the stance dynamics only.
    Chain,
    /// Links with mass and inertia about a mid-link centre of mass; link N's top strikes.
    ImpactChain,
    /// models/compass_gait.toml with `inertia = "J"` on both legs.
    CompassGaitInertia,
}

impl Family {
    /// The model's file stem for `links` links (the compass gait ignores `links`).
    pub fn stem(self, links: usize) -> String {
        match self {
            Family::Chain => format!("chain{links}"),
            Family::ImpactChain => format!("impact_chain{links}"),
            Family::CompassGaitInertia => "compass_gait_inertia".into(),
        }
    }

    /// The model.
    pub fn spec(self, links: usize) -> ModelSpec {
        match self {
            Family::Chain => chain(links, false),
            Family::ImpactChain => chain(links, true),
            Family::CompassGaitInertia => compass_gait_inertia(),
        }
    }
}

fn param(name: String, value: f64, unit: &'static str, doc: String) -> Param {
    Param {
        name,
        value,
        unit,
        doc,
    }
}

fn gravity_param() -> Param {
    param(
        "g".into(),
        9.81,
        "m/s^2",
        "Gravitational acceleration.".into(),
    )
}

/// An N-link chain; `impact`: bodies with inertia, com at mid-link, and a tip strike.
fn chain(n: usize, impact: bool) -> ModelSpec {
    let n = n.max(1);
    let mut params = Vec::new();
    for k in 1..=n {
        params.push(param(
            format!("m{k}"),
            1.0,
            "kg",
            format!("Mass of link {k}."),
        ));
        params.push(param(
            format!("l{k}"),
            1.0,
            "m",
            format!("Length of link {k}."),
        ));
        if impact {
            params.push(param(
                format!("I{k}"),
                1.0 / 12.0,
                "kg*m^2",
                format!("Moment of inertia of link {k} about its centre of mass."),
            ));
        }
    }
    params.push(gravity_param());
    let coords = (1..=n)
        .map(|k| Coord {
            name: format!("q{k}"),
            doc: format!("Absolute angle of link {k} (foot to top) from the vertical."),
        })
        .collect();
    let bodies = (1..=n)
        .map(|k| {
            // Point masses sit at the top: the com is the top, the foot is l_k below it. A link
            // with inertia has its com at mid-link.
            let points = if impact {
                vec![
                    ("foot".to_string(), [format!("-l{k}/2"), "0".into()]),
                    ("top".to_string(), [format!("l{k}/2"), "0".into()]),
                ]
            } else {
                vec![("foot".to_string(), [format!("-l{k}"), "0".into()])]
            };
            let top = if impact { "top" } else { "com" };
            Body {
                name: format!("link{k}"),
                mass: format!("m{k}"),
                inertia: if impact { format!("I{k}") } else { "0".into() },
                angle: format!("q{k}"),
                points,
                attach_point: "foot".into(),
                attach_to: (k > 1).then(|| (format!("link{}", k - 1), top.to_string())),
            }
        })
        .collect();
    let mut contacts = vec![Contact {
        name: "base".into(),
        body: "link1".into(),
        point: "foot".into(),
    }];
    let mut descriptors = Vec::new();
    let mut imp = None;
    if impact {
        contacts.push(Contact {
            name: "tip".into(),
            body: format!("link{n}"),
            point: "top".into(),
        });
        descriptors.push(Descriptor {
            name: "alpha".into(),
            expr: "q1".into(),
            doc: "Lean of link 1 from the vertical at impact.".into(),
        });
        // The chain reverses: link N, whose top is the new stance contact, becomes link 1, and
        // each angle turns by pi (it is now measured from the old top to the old foot).
        let relabel = (1..=n)
            .map(|k| (format!("q{k}"), format!("link{}.theta + pi", n + 1 - k)))
            .collect();
        // The tip on the ground ahead of the base: the first half of the links leans forward by
        // alpha going up, the second half comes down at pi - alpha (the heights cancel link by
        // link, the links being equal), and for odd N the middle link lies flat (pi/2). (The
        // zig-zag q_k = (-1)^(k+1) alpha of before puts the tip on the ground only flat, at
        // alpha = +-pi/2, and for even N then on the base: `derive` refuses such a posture.)
        let posture = (1..=n)
            .map(|k| {
                let a = match (2 * k).cmp(&(n + 1)) {
                    std::cmp::Ordering::Less => "alpha",
                    std::cmp::Ordering::Equal => "pi/2",
                    std::cmp::Ordering::Greater => "pi - alpha",
                };
                (format!("q{k}"), a.to_string())
            })
            .collect();
        imp = Some(Impact {
            strike: "tip".into(),
            relabel,
            posture,
            scuffing: None,
            energy_loss: (n == 2).then(|| ("nu".into(), ["q1".into(), "q2".into()])),
        });
    }
    let what = if impact {
        "links with mass and inertia (com at mid-link), the top of the last link strikes"
    } else {
        "point masses at the link tops"
    };
    ModelSpec {
        comment: format!(
            "Generated by `walker-bench chains` (bench/src/chain.rs): do not edit.\n\
             A planar {n}-link pendulum chain, {what}; absolute angles."
        ),
        doc: format!("Planar {n}-link chain: {what}."),
        params,
        coords,
        gravity: ("g".into(), "0".into()),
        bodies,
        contacts,
        descriptors,
        impact: imp,
    }
}

/// The compass gait of models/compass_gait.toml (Goswami et al. 1996), each leg with a moment of
/// inertia `J` about its mass point.
fn compass_gait_inertia() -> ModelSpec {
    let p = |name: &str, value: f64, unit: &'static str, doc: &str| {
        param(name.into(), value, unit, doc.into())
    };
    let leg = |name: &str, angle: &str, attach: &str, to: Option<(&str, &str)>| Body {
        name: name.into(),
        mass: "m".into(),
        inertia: "J".into(),
        angle: angle.into(),
        points: vec![
            ("foot".into(), ["-a".into(), "0".into()]),
            ("hip".into(), ["b".into(), "0".into()]),
        ],
        attach_point: attach.into(),
        attach_to: to.map(|(b, pt)| (b.to_string(), pt.to_string())),
    };
    let hip = Body {
        name: "hip".into(),
        mass: "mh".into(),
        inertia: "0".into(),
        angle: "0".into(),
        points: vec![],
        attach_point: "com".into(),
        attach_to: Some(("leg1".into(), "hip".into())),
    };
    let contact = |name: &str, body: &str| Contact {
        name: name.into(),
        body: body.into(),
        point: "foot".into(),
    };
    let coord = |name: &str, doc: &str| Coord {
        name: name.into(),
        doc: doc.into(),
    };
    let pairs = |v: [(&str, &str); 2]| -> Vec<(String, String)> {
        v.iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect()
    };
    ModelSpec {
        comment: "Generated by `walker-bench chains` (bench/src/chain.rs): do not edit.\n\
                  models/compass_gait.toml with a moment of inertia J on each leg."
            .into(),
        doc: "Compass-gait biped with leg inertias J about the leg masses.".into(),
        params: vec![
            p(
                "m",
                5.0,
                "kg",
                "Mass of one leg, at distance a from the foot.",
            ),
            p("mh", 10.0, "kg", "Hip mass, a point at the hip joint."),
            p("a", 0.5, "m", "Distance from the foot to the leg's mass."),
            p("b", 0.5, "m", "Distance from the leg's mass to the hip."),
            p(
                "J",
                0.1,
                "kg*m^2",
                "Moment of inertia of a leg about its mass point.",
            ),
            gravity_param(),
            p(
                "gamma",
                0.05235987755982988,
                "rad",
                "Slope angle (3 degrees).",
            ),
        ],
        coords: vec![
            coord(
                "theta1",
                "Stance leg angle (foot to hip) from the slope normal.",
            ),
            coord(
                "theta2",
                "Swing leg angle (foot to hip) from the slope normal.",
            ),
        ],
        gravity: ("g".into(), "gamma".into()),
        bodies: vec![
            leg("leg1", "theta1", "foot", None),
            hip,
            leg("leg2", "theta2", "hip", Some(("leg1", "hip"))),
        ],
        contacts: vec![contact("leg1_foot", "leg1"), contact("leg2_foot", "leg2")],
        descriptors: vec![Descriptor {
            name: "alpha".into(),
            expr: "(theta1 - theta2)/2".into(),
            doc: "Half inter-leg angle at impact.".into(),
        }],
        impact: Some(Impact {
            strike: "leg2_foot".into(),
            relabel: pairs([("theta1", "leg2.theta"), ("theta2", "leg1.theta")]),
            posture: pairs([("theta1", "alpha"), ("theta2", "-alpha")]),
            scuffing: Some("ignore"),
            energy_loss: Some(("nu".into(), ["theta1".into(), "theta2".into()])),
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rename::Names;

    /// Read under both namings, and the impact walkers derived: a file that only reads may still
    /// be refused by `walker derive` (the zig-zag posture of even chains was, unnoticed: the
    /// bench then timed a refusal).
    #[test]
    fn every_generated_model_is_accepted_under_both_namings() {
        let cases = [
            (Family::Chain, 1),
            (Family::Chain, 5),
            (Family::ImpactChain, 2),
            (Family::ImpactChain, 3),
            (Family::ImpactChain, 4),
            (Family::CompassGaitInertia, 2),
        ];
        for (family, n) in cases {
            let spec = family.spec(n);
            let stem = family.stem(n);
            let twin = format!("{stem}_renamed");
            let renamed = Names::reversed(spec.names());
            let load = |name: &str, names: &Names| {
                let text = spec.to_toml(name, names);
                walker_derive::model::parse_model(&format!("{name}.toml"), &text)
                    .unwrap_or_else(|e| panic!("{name}: {e}\n{text}"))
            };
            let a = load(&stem, &Names::identity());
            let b = load(&twin, &renamed);
            if family != Family::Chain {
                if let Err(e) = walker_derive::derive_equations(&a) {
                    panic!("{stem} is refused: {e}");
                }
            }
            assert_eq!(a.coordinates.len(), n);
            assert_eq!(a.bodies.len(), b.bodies.len());
            assert_eq!(a.impact.is_some(), family != Family::Chain);
            // Every name is new in the twin.
            for (p, q) in a.parameters.iter().zip(&b.parameters) {
                assert_ne!(p.name, q.name);
            }
            for (p, q) in a.coordinates.iter().zip(&b.coordinates) {
                assert_ne!(p.name, q.name);
            }
            for (p, q) in a.bodies.iter().zip(&b.bodies) {
                assert_ne!(p.name, q.name);
            }
        }
    }
}

//! A model described as data, written out as a model file (docs/model-format.md) under any
//! [`Names`]: the benchmark's models are generated, so that the same walker can be written with
//! N links or with every name changed.

use crate::rename::Names;

/// A parameter with its default value.
pub struct Param {
    pub name: String,
    /// Default value, in `unit`.
    pub value: f64,
    pub unit: &'static str,
    pub doc: String,
}

/// A generalized coordinate (an angle [rad]).
pub struct Coord {
    pub name: String,
    pub doc: String,
}

/// A rigid body; expressions are written in the model's own names.
pub struct Body {
    pub name: String,
    pub mass: String,
    pub inertia: String,
    pub angle: String,
    /// Named points `[u, w]` relative to the centre of mass [m], besides `com`.
    pub points: Vec<(String, [String; 2])>,
    /// The body's point that is attached.
    pub attach_point: String,
    /// `None`: pinned to the ground; `Some((body, point))`: hung from that body's point.
    pub attach_to: Option<(String, String)>,
}

/// A ground contact point `body.point`.
pub struct Contact {
    pub name: String,
    pub body: String,
    pub point: String,
}

/// A gait descriptor (an angle [rad]).
pub struct Descriptor {
    pub name: String,
    pub expr: String,
    pub doc: String,
}

/// The `[impact]` section.
pub struct Impact {
    pub strike: String,
    /// Each coordinate after impact, in extended coordinates (`body.theta`).
    pub relabel: Vec<(String, String)>,
    /// The configuration at impact, in descriptors.
    pub posture: Vec<(String, String)>,
    /// `Some("ignore")` lets the swing foot pass through the ground.
    pub scuffing: Option<&'static str>,
    /// The energy-loss ratio and its two rates (`nu`, `[theta1, theta2]`): eps is derived only
    /// where declared, as for the two-coordinate models before the declaration existed.
    pub energy_loss: Option<(String, [String; 2])>,
}

/// A whole model.
pub struct ModelSpec {
    /// A comment at the top of the file.
    pub comment: String,
    pub doc: String,
    pub params: Vec<Param>,
    pub coords: Vec<Coord>,
    /// Gravitational acceleration [m/s^2] and slope angle [rad], as expressions.
    pub gravity: (String, String),
    pub bodies: Vec<Body>,
    pub contacts: Vec<Contact>,
    pub descriptors: Vec<Descriptor>,
    pub impact: Option<Impact>,
}

/// A TOML basic string.
fn q(s: &str) -> String {
    format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""))
}

impl ModelSpec {
    /// Every name the file gives to something: parameters, coordinates, bodies, points,
    /// contacts and descriptors (`com` is fixed by the format).
    pub fn names(&self) -> Vec<&str> {
        let mut v: Vec<&str> = Vec::new();
        v.extend(self.params.iter().map(|p| p.name.as_str()));
        v.extend(self.coords.iter().map(|c| c.name.as_str()));
        for b in &self.bodies {
            v.push(&b.name);
            v.extend(b.points.iter().map(|(p, _)| p.as_str()));
        }
        v.extend(self.contacts.iter().map(|c| c.name.as_str()));
        v.extend(self.descriptors.iter().map(|d| d.name.as_str()));
        v.extend(
            self.impact
                .iter()
                .flat_map(|i| i.energy_loss.iter().map(|(r, _)| r.as_str())),
        );
        v
    }

    /// The model file under `names`, with model name `name`.
    pub fn to_toml(&self, name: &str, names: &Names) -> String {
        let n = |s: &str| q(&names.get(s));
        let e = |s: &str| q(&names.expr(s));
        let mut t = String::new();
        for line in self.comment.lines() {
            t.push_str(&format!("# {line}\n"));
        }
        t.push_str(&format!("name = {}\ndoc = {}\n", q(name), q(&self.doc)));
        for p in &self.params {
            t.push_str(&format!(
                "\n[[parameter]]\nname = {}\nvalue = {:?}\nunit = {}\ndoc = {}\n",
                n(&p.name),
                p.value,
                q(p.unit),
                q(&p.doc)
            ));
        }
        for c in &self.coords {
            t.push_str(&format!(
                "\n[[coordinate]]\nname = {}\nunit = \"rad\"\ndoc = {}\n",
                n(&c.name),
                q(&c.doc)
            ));
        }
        t.push_str(&format!(
            "\n[gravity]\ng = {}\nslope = {}\n",
            e(&self.gravity.0),
            e(&self.gravity.1)
        ));
        for b in &self.bodies {
            let points: Vec<String> = b
                .points
                .iter()
                .map(|(p, [u, w])| format!("{} = [{}, {}]", names.get(p), e(u), e(w)))
                .collect();
            let to = match &b.attach_to {
                None => q("ground"),
                Some((body, point)) => q(&format!("{}.{}", names.get(body), names.get(point))),
            };
            t.push_str(&format!(
                "\n[[body]]\nname = {}\nmass = {}\ninertia = {}\nangle = {}\n",
                n(&b.name),
                e(&b.mass),
                e(&b.inertia),
                e(&b.angle)
            ));
            if !points.is_empty() {
                t.push_str(&format!("points = {{ {} }}\n", points.join(", ")));
            }
            t.push_str(&format!(
                "attach = {{ point = {}, to = {to} }}\n",
                n(&b.attach_point)
            ));
        }
        for c in &self.contacts {
            t.push_str(&format!(
                "\n[[contact]]\nname = {}\nat = {}\n",
                n(&c.name),
                q(&format!("{}.{}", names.get(&c.body), names.get(&c.point)))
            ));
        }
        for d in &self.descriptors {
            t.push_str(&format!(
                "\n[[descriptor]]\nname = {}\nexpr = {}\nunit = \"rad\"\ndoc = {}\n",
                n(&d.name),
                e(&d.expr),
                q(&d.doc)
            ));
        }
        if let Some(imp) = &self.impact {
            let table = |rows: &[(String, String)]| {
                let r: Vec<String> = rows
                    .iter()
                    .map(|(c, x)| format!("{} = {}", names.get(c), e(x)))
                    .collect();
                format!("{{ {} }}", r.join(", "))
            };
            t.push_str(&format!("\n[impact]\nstrike = {}\n", n(&imp.strike)));
            t.push_str(&format!("relabel = {}\n", table(&imp.relabel)));
            if let Some(s) = imp.scuffing {
                t.push_str(&format!("scuffing = {}\n", q(s)));
            }
            t.push_str(&format!("posture = {}\n", table(&imp.posture)));
            if let Some((ratio, [a, b])) = &imp.energy_loss {
                t.push_str(&format!(
                    "energy_loss = {{ ratio = {}, rates = [{}, {}] }}\n",
                    n(ratio),
                    n(a),
                    n(b)
                ));
            }
        }
        t
    }
}

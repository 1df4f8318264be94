//! Walker model files: loading a TOML model (see `models/crossed_frames.toml`) and validating it
//! into a [`Model`] whose names, references and expressions are all known to be consistent.
//!
//! Units: every physical quantity is in the unit the model declares for it; the documented units
//! below are the SI units the reference models use.

mod error;
pub mod ident;
mod limits;
pub mod physical;
mod range;
mod raw;
mod text;
mod validate;

use std::path::Path;

use crate::expr::ast::Ast;

pub use error::ModelError;
pub use ident::rust_ident;
pub use limits::{Ceiling, Limits, RAISABLE};
pub use range::{within_magnitudes, Bound, Range, MAGNITUDES};
pub(crate) use validate::defaults as default_values;
pub use validate::suggest;

/// A line and column in a model file, both 1-based; the column counts characters.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct Position {
    /// Line, from 1.
    pub line: usize,
    /// Column, from 1, counting characters.
    pub column: usize,
}

/// An expression from a model file: its text, its parse tree, and where it is in the file.
/// Its symbols and functions have been checked against the scope it appears in.
#[derive(Clone, Debug, PartialEq)]
pub struct Expression {
    /// The expression's text, exactly as in the TOML string.
    pub source: String,
    /// The parsed expression; its spans are byte offsets into `source`.
    pub ast: Ast,
    /// Where the expression's first character is in the file. Exact for basic strings without
    /// escapes and for literal strings; for a multi-line string it is the opening quotes.
    pub position: Position,
}

/// A validated walker model.
#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    /// The model's name; equal to the file's stem.
    pub name: String,
    /// One-line description.
    pub doc: String,
    /// The file name the model was read from, as given.
    pub file: String,
    /// FNV-1a hash of the file's text: identifies the model's content (results computed from
    /// another version of the file are not reused).
    pub source_hash: u64,
    /// Named constants, in file order.
    pub parameters: Vec<Parameter>,
    /// Generalised coordinates, in file order; this is the state order.
    pub coordinates: Vec<Coordinate>,
    /// Gravity and slope.
    pub gravity: Gravity,
    /// Rigid bodies; the first is the stance root, attached to ground, and every other is
    /// attached to an earlier one.
    pub bodies: Vec<Body>,
    /// Rotational dampers between bodies.
    pub dampers: Vec<Damper>,
    /// Linear springs.
    pub springs: Vec<Spring>,
    /// Points that may touch the ground.
    pub contacts: Vec<Contact>,
    /// Named expressions of the coordinates, used to describe postures.
    pub descriptors: Vec<Descriptor>,
    /// Joints that phases lock and transitions watch (empty for a one-phase model).
    pub joints: Vec<Joint>,
    /// The continuous phases of a step, the first just after the heel strike (the Poincare
    /// section's); a model without `[[phase]]` has the one phase `stance`.
    pub phases: Vec<Phase>,
    /// Transitions inside the step (the heel strike `[impact]` ends it).
    pub transitions: Vec<Transition>,
    /// Guards that end the step as named falls (`[[fall]]`).
    pub falls: Vec<Fall>,
    /// The total energy \[J\] the cycle search holds (`[cycle] energy`), an expression of
    /// parameters; `None` for a model that loses energy at impact.
    pub cycle_energy: Option<Expression>,
    /// Whether a contact on the ground holds whatever its force (`[ground] contact =
    /// "bilateral"`, the crossed-frames paper's assumption); `false` (the default,
    /// "unilateral"): the ground only pushes, and the simulator watches the normal force.
    pub bilateral_ground: bool,
    /// Index in `phases` of the phase whose start is the Poincare section (`[cycle] section`;
    /// default 0, just after the heel strike).
    pub section: usize,
    /// The impact map, if the model has one.
    pub impact: Option<Impact>,
    /// A starting guess for a periodic cycle: state names (coordinates, then `NAME_dot`
    /// velocities, each in coordinate order) with their values, in the coordinate's unit
    /// (velocities: that unit per second).
    pub guess: Option<Vec<(String, f64)>>,
    /// The limits the file was checked against: the defaults, raised by its `[limits]` table.
    pub limits: Limits,
}

/// A parameter's value: given, or derived from other parameters.
#[derive(Clone, Debug, PartialEq)]
pub enum ParameterValue {
    /// A given number, in the parameter's unit.
    Value(f64),
    /// An expression of other parameters and `pi`, in the parameter's unit; derived parameters
    /// form no cycle.
    Derived(Expression),
    /// A parameter whose limit the derivation takes (`limit = 0` in the model file): the
    /// equations are the leading order as the parameter tends to the value (only 0 is
    /// supported), and neither it nor a derived parameter that depends on it exists at run time.
    Limit(f64),
}

/// A named constant.
#[derive(Clone, Debug, PartialEq)]
pub struct Parameter {
    /// Parameter name, as in the model file.
    pub name: String,
    /// The value, in `unit`.
    pub value: ParameterValue,
    /// The parameter's unit as written, e.g. `kg m^2`.
    pub unit: String,
    /// One-line description.
    pub doc: String,
    /// Where the parameter's name is in the file.
    pub position: Position,
    /// The values the parameter may take, in `unit` (`range = "(0, inf)"`); the default
    /// (a derived parameter: its value at the defaults) lies in it. `None`: any finite value.
    pub range: Option<Range>,
}

/// A generalised coordinate; its velocity is named `NAME_dot`.
#[derive(Clone, Debug, PartialEq)]
pub struct Coordinate {
    /// Coordinate name, as in the model file.
    pub name: String,
    /// The coordinate's unit as written, e.g. `rad`.
    pub unit: String,
    /// One-line description.
    pub doc: String,
    /// A ground anchor (`anchor = true`): the place of a foot on the ground, in the
    /// coordinate's unit. It is not a degree of freedom: the flow holds it (its rate is 0), the
    /// relabel sets it, and its row of the equations of motion is `q_a'' = 0`.
    pub anchor: bool,
}

/// Gravity in the slope's frame (x down the slope, z normal to it).
#[derive(Clone, Debug, PartialEq)]
pub struct Gravity {
    /// Gravitational acceleration, m/s^2; an expression of parameters.
    pub g: Expression,
    /// Slope angle, rad, positive downhill in +x; an expression of parameters.
    pub slope: Expression,
}

/// A rigid body in the plane.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    /// Body name, as in the model file.
    pub name: String,
    /// Mass, kg; an expression of parameters.
    pub mass: Expression,
    /// Moment of inertia about the centre of mass, kg m^2; an expression of parameters.
    pub inertia: Expression,
    /// Angle of the body axis from the slope normal, rad, positive forward; an expression of
    /// parameters and coordinates.
    pub angle: Expression,
    /// Named points in the body's frame relative to its centre of mass, as `[u, w]` in m
    /// (u along the body axis, w across it); expressions of parameters and coordinates.
    /// Sorted by name (inline tables keep no order). The implicit point `com` is not listed.
    pub points: Vec<(String, [Expression; 2])>,
    /// Where the body hangs on its parent.
    pub attach: Attach,
    /// The point whose position gives the body's extended coordinates `x`, `z`
    /// (`BODY.x`, `BODY.z`); `None` means the centre of mass.
    pub extended_reference: Option<String>,
    /// The root only: the ground point (x, z) \[m\] its attach point sits at, expressions of
    /// parameters and coordinates (`attach = { ..., at = ["x", "z"] }`: a floating base);
    /// `None` is the origin.
    pub ground_at: Option<[Expression; 2]>,
}

/// What a body is attached to.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum AttachTo {
    /// A fixed pivot on the ground (only the stance root).
    Ground,
    /// A point of an earlier body.
    Point {
        /// The earlier body.
        body: String,
        /// Its point, or `com`.
        point: String,
    },
}

/// A body's attachment: a pin joint from one of its points to ground or another body's point.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Attach {
    /// This body's point, or `com` for the centre of mass.
    pub point: String,
    /// The ground, or the point of an earlier body, it is pinned to.
    pub to: AttachTo,
}

/// A viscous rotational damper on the relative angular velocity of two bodies.
#[derive(Clone, Debug, PartialEq)]
pub struct Damper {
    /// Damper name, as in the model file.
    pub name: String,
    /// Damping coefficient, N m s/rad; an expression of parameters.
    pub coefficient: Expression,
    /// The two bodies whose relative angular velocity it damps.
    pub between: [String; 2],
}

/// A linear spring.
#[derive(Clone, Debug, PartialEq)]
pub struct Spring {
    /// Spring name, as in the model file.
    pub name: String,
    /// Stiffness, N/m; an expression of parameters.
    pub stiffness: Expression,
    /// Rest length, m; an expression of parameters.
    pub rest_length: Expression,
    /// The spring's current length.
    pub length: SpringLength,
    /// A telescopic spoke's viscous damper along the spoke, N s/m (an expression of
    /// parameters; `None`: undamped).
    pub damping: Option<Expression>,
}

/// How a spring's length is given.
#[derive(Clone, Debug, PartialEq)]
pub enum SpringLength {
    /// Length, m, as an expression of parameters and coordinates.
    Expression(Expression),
    /// The distance between two body points, each `(body, point)`.
    Between([(String, String); 2]),
    /// A telescopic spoke of `body` from its centre of mass towards `point` (the tip at rest
    /// length), whose tip is held at `(anchor, 0)` on the ground while the spring acts: the
    /// length is the hub's distance from the anchor along the spoke, and the hub stays on the
    /// spoke's line through the anchor (one constraint across the spoke).
    Spoke {
        /// The body the spoke belongs to.
        body: String,
        /// Its tip at rest length, a point of `body`.
        point: String,
        /// The tip's place x on the ground \[m\], an expression of parameters and coordinates.
        anchor: Expression,
    },
    /// A massless spring leg from a body point to its foot at `(foot, 0)` on the ground (a
    /// spring-mass walker's leg): the length is the point's distance from the foot, and the
    /// ground's force through the leg is the spring's, along it.
    Leg {
        /// The body the leg is attached to.
        body: String,
        /// The attachment point of `body` (`com` for its centre of mass).
        point: String,
        /// The foot's place x on the ground \[m\], an expression of parameters and anchors.
        foot: Expression,
    },
}

/// A point that may touch the ground.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Contact {
    /// Contact name, as in the model file.
    pub name: String,
    /// The body the point belongs to.
    pub body: String,
    /// A point of `body`, or `com`.
    pub point: String,
}

/// A named expression of parameters and coordinates, in `unit`.
#[derive(Clone, Debug, PartialEq)]
pub struct Descriptor {
    /// Descriptor name, as in the model file.
    pub name: String,
    /// The descriptor's expression, as parsed.
    pub expr: Expression,
    /// The descriptor's unit as written.
    pub unit: String,
    /// One-line description.
    pub doc: String,
}

/// The impact map: which contact strikes, and the coordinates after it.
#[derive(Clone, Debug, PartialEq)]
pub struct Impact {
    /// The name of the striking contact; it is not the stance contact.
    pub strike: String,
    /// Each coordinate after impact, in coordinate order, as an expression of parameters and
    /// the bodies' extended coordinates just after impact (`BODY.theta` in rad, `BODY.x` and
    /// `BODY.z` in m).
    pub relabel: Vec<(String, Expression)>,
    /// Each coordinate at the impact posture, in coordinate order, as an expression of
    /// parameters and descriptors; in the coordinate's unit.
    pub posture: Vec<(String, Expression)>,
    /// What a strike of the striking contact at or behind the stance contact (step length <= 0)
    /// means: `false` (the default, `scuffing = "violation"`) reports it as a contact violation;
    /// `true` (`scuffing = "ignore"`) lets the contact pass through the ground, the convention of
    /// compass-gait studies for the swing foot near mid-stance.
    pub ignore_scuffing: bool,
    /// The phase the heel strike ends.
    pub from: String,
    /// Further phases the same heel strike ends (`from = ["stance", "flight"]`): the
    /// extended-coordinate impact is the same map from each (empty: only `from`).
    pub also_from: Vec<String>,
    /// Joints held at their stops through the impact.
    pub hold: Vec<String>,
    /// `reset = "continuous"`: the event has no impulse (a massless spring leg touching down);
    /// the map is the relabel alone, velocities carried through it.
    pub continuous: bool,
    /// `reset = "telescopic"`: the striking contact is a telescopic spoke's tip (the spoke from
    /// its body's centre of mass to it) that engages across the spoke only, and the `from`
    /// phase's loaded spokes keep their constraints through the impact.
    pub telescopic: bool,
    /// The velocity ratio the energy-loss coefficient eps (eq. 18-22) is a function of, if the
    /// file declares one (`energy_loss = { ratio = "nu", rates = ["theta1", "theta2"] }`); without
    /// it no eps is derived.
    pub energy_loss: Option<VelocityRatio>,
}

/// The pre-impact velocity ratio of the energy-loss coefficient: `ratio = q_b' / q_a'` for
/// `rates = [a, b]` (dimensionless when both coordinates have one unit). The two coordinates are
/// all of the model's: the ratio fixes the pre-impact velocities up to their common scale, which
/// eps = K+/K- does not depend on.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct VelocityRatio {
    /// The ratio's name, a symbol of eps (`nu`); no parameter, coordinate or descriptor has it.
    pub ratio: String,
    /// Indices in [`Model::coordinates`] of the denominator's and the numerator's coordinate.
    pub rates: [usize; 2],
}

/// Which side of its stop at 0 a joint angle stays on.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stop {
    /// The angle stays >= 0; the stop is reached falling through 0.
    Min,
    /// The angle stays <= 0; the stop is reached rising through 0.
    Max,
}

/// A joint: the relative angle between two bodies \[rad\], `angle(between[1]) - angle(between[0])`,
/// with a one-sided stop at 0 (a knee that straightens and cannot hyperextend).
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// Joint name, as in the model file.
    pub name: String,
    /// The two bodies: the angle is the second's minus the first's.
    pub between: [String; 2],
    /// The side of 0 the angle stays on.
    pub stop: Stop,
    /// One-line description, from the model file.
    pub doc: String,
}

/// A continuous phase: the tree with `locked` joints held at their stops.
#[derive(Clone, Debug, PartialEq)]
pub struct Phase {
    /// Phase name, as in the model file.
    pub name: String,
    /// One-line description, from the model file.
    pub doc: String,
    /// Joints held at their stops in this phase.
    pub locked: Vec<String>,
    /// The springs acting in this phase (their potential counts in its flow and its energy);
    /// every spring unless the file lists them.
    pub springs: Vec<String>,
    /// The contacts watched in this phase (must stay above ground; the heel strike's contact
    /// strikes); every contact unless the file lists them.
    pub contacts: Vec<String>,
    /// Contacts held on the ground at the origin of the ground frame in this phase (their x and
    /// z, two constraint rows each, solved at run time): a rigid stance foot of a model whose
    /// root floats. Empty unless the file lists them.
    pub pinned: Vec<String>,
}

/// A guard that ends the step as a fall with a name: the walker leaves the gait the model
/// describes (a spring leg that would pull on the ground, say).
#[derive(Clone, Debug, PartialEq)]
pub struct Fall {
    /// Fall name, as in the model file.
    pub name: String,
    /// The phases it is watched in.
    pub phases: Vec<String>,
    /// What fires it: an expression of the coordinates crossing 0.
    pub guard: Guard,
    /// One-line description, from the model file.
    pub doc: String,
}

/// A transition inside the step: when its guard fires in phase `from`, the step goes on in phase
/// `to`, through a plastic impact when `to` locks a joint `from` does not (adding constraints),
/// continuously otherwise (releasing them).
#[derive(Clone, Debug, PartialEq)]
pub struct Transition {
    /// Transition name, as in the model file.
    pub name: String,
    /// The phase it ends.
    pub from: String,
    /// The phase it starts.
    pub to: String,
    /// What fires it.
    pub guard: Guard,
}

/// What fires a transition.
#[derive(Clone, Debug, PartialEq)]
pub enum Guard {
    /// The joint reaches its stop.
    Joint(String),
    /// An expression of the coordinates (and descriptors) crosses 0 in the given direction.
    Expr {
        /// The guard function.
        expr: Expression,
        /// Fires rising through 0 (`true`) or falling through it.
        rising: bool,
    },
    /// A telescopic spoke's spring (by name) is back at rest length while extending.
    LiftOff(String),
    /// A pinned contact (by name) lifts off: the ground's normal force on it falls through 0.
    Unpin(String),
}

/// Reads and validates the model file at `path`.
pub fn load(path: &Path) -> Result<Model, ModelError> {
    let file = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| ModelError {
        file: file.clone(),
        line: 1,
        column: 1,
        message: format!("cannot read the model file: {e}"),
        help: "check the path; model files live in models/ and end in .toml".into(),
    })?;
    parse_model_bytes(&file, &bytes)
}

/// Parses and validates a model from the bytes of its file: [`parse_model`] after checking that
/// they are UTF-8 (an invalid byte is reported at its line and column).
pub fn parse_model_bytes(file_name: &str, bytes: &[u8]) -> Result<Model, ModelError> {
    let src = text::utf8(file_name, bytes)?;
    parse_model(file_name, src)
}

/// Parses and validates a model from its text; `file_name` names it in errors and its stem
/// must equal the model's `name`.
pub fn parse_model(file_name: &str, src: &str) -> Result<Model, ModelError> {
    let source = error::Source {
        file: file_name,
        text: src,
    };
    text::control_characters(&source)?;
    let raw: raw::RawModel = toml::from_str(src).map_err(|e| source.toml_error(&e))?;
    let mut model = validate::validate(&source, raw)?;
    model.source_hash = fnv1a(src.as_bytes());
    Ok(model)
}

/// The content hash of a model file's text, as [`Model::source_hash`] records it.
pub fn source_hash(text: &str) -> u64 {
    fnv1a(text.as_bytes())
}

/// The same content hash of any bytes (the generator's cache keys, see `generate.rs`).
pub fn source_hash_bytes(bytes: &[u8]) -> u64 {
    fnv1a(bytes)
}

/// 64-bit FNV-1a: a small, stable content hash (not cryptographic).
fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

//! The model file exactly as written, before validation: what serde reads from the TOML.

use std::collections::BTreeMap;

use serde::de::Error as _;
use serde::{Deserialize, Deserializer};
use toml::Spanned;

/// A string with its TOML token's byte span.
pub(crate) type Str = Spanned<String>;

/// What a two-entry array must hold, as its length error says it (and `error.rs` reads it).
pub(crate) const POINT: &str = "an array of 2 expressions (x and z)";
pub(crate) const PAIR: &str = "an array of 2 names";

/// Exactly two entries: serde's `[T; 2]` reads the first two of a longer array and drops the
/// rest unread, so `["-a", "0", "zeta"]` derived as `["-a", "0"]` with `zeta` never checked.
fn exactly_two<'de, D: Deserializer<'de>>(d: D, what: &'static str) -> Result<[Str; 2], D::Error> {
    let v = Vec::<Str>::deserialize(d)?;
    let n = v.len();
    v.try_into().map_err(|_| D::Error::invalid_length(n, &what))
}

/// `[x, z]`: a point's two coordinates.
fn point<'de, D: Deserializer<'de>>(d: D) -> Result<[Str; 2], D::Error> {
    exactly_two(d, POINT)
}

/// `[A, B]`: two bodies' names.
fn pair<'de, D: Deserializer<'de>>(d: D) -> Result<[Str; 2], D::Error> {
    exactly_two(d, PAIR)
}

/// An optional `[x, z]`.
fn opt_point<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[Str; 2]>, D::Error> {
    point(d).map(Some)
}

/// An optional `[A, B]`.
fn opt_pair<'de, D: Deserializer<'de>>(d: D) -> Result<Option<[Str; 2]>, D::Error> {
    pair(d).map(Some)
}

/// A point of a body's `points` table, read by [`point`] (its error then at the entry).
struct Point([Str; 2]);

impl<'de> Deserialize<'de> for Point {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        point(d).map(Point)
    }
}

/// A body's `points = { name = [x, z], ... }`.
fn points<'de, D: Deserializer<'de>>(d: D) -> Result<BTreeMap<Str, [Str; 2]>, D::Error> {
    let map = BTreeMap::<Str, Point>::deserialize(d)?;
    Ok(map.into_iter().map(|(k, Point(v))| (k, v)).collect())
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawModel {
    pub name: Str,
    pub doc: String,
    pub parameter: Vec<RawParameter>,
    pub coordinate: Vec<RawCoordinate>,
    pub gravity: RawGravity,
    pub body: Vec<RawBody>,
    #[serde(default)]
    pub damper: Vec<RawDamper>,
    #[serde(default)]
    pub spring: Vec<RawSpring>,
    pub contact: Vec<RawContact>,
    #[serde(default)]
    pub descriptor: Vec<RawDescriptor>,
    #[serde(default)]
    pub joint: Vec<RawJoint>,
    #[serde(default)]
    pub phase: Vec<RawPhase>,
    #[serde(default)]
    pub transition: Vec<RawTransition>,
    #[serde(default)]
    pub fall: Vec<RawFall>,
    pub impact: Option<RawImpact>,
    pub cycle: Option<RawCycle>,
    /// `[ground] contact = "unilateral" | "bilateral"`: whether the ground may pull.
    pub ground: Option<RawGround>,
    /// Raised limits, `[limits] depth = 512` (see `limits.rs`).
    pub limits: Option<BTreeMap<Str, Spanned<i64>>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawParameter {
    pub name: Str,
    pub value: Option<Spanned<f64>>,
    pub expr: Option<Str>,
    /// `limit = 0`: the derivation takes the limit of this parameter (see `derive/limit.rs`).
    pub limit: Option<Spanned<f64>>,
    pub unit: String,
    pub doc: String,
    /// The valid range in interval notation, `"(0, inf)"` (see `range.rs`).
    pub range: Option<Str>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawCoordinate {
    pub name: Str,
    pub unit: String,
    pub doc: String,
    /// `anchor = true`: a ground anchor (a foot's place on the ground), held by the flow and set
    /// by the relabel (see `validate.rs`).
    #[serde(default)]
    pub anchor: bool,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawGravity {
    pub g: Str,
    pub slope: Str,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawBody {
    pub name: Str,
    pub mass: Str,
    pub inertia: Str,
    pub angle: Str,
    #[serde(default, deserialize_with = "points")]
    pub points: BTreeMap<Str, [Str; 2]>,
    pub attach: RawAttach,
    pub extended_reference: Option<Str>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawAttach {
    pub point: Str,
    pub to: Str,
    /// `at = ["x", "z"]`: the ground point the root's attach point sits at (default the origin;
    /// coordinates there make a floating base).
    #[serde(default, deserialize_with = "opt_point")]
    pub at: Option<[Str; 2]>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawDamper {
    pub name: Str,
    pub coefficient: Str,
    #[serde(deserialize_with = "pair")]
    pub between: [Str; 2],
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawSpring {
    pub name: Str,
    pub stiffness: Str,
    pub rest_length: Str,
    pub length: Option<Str>,
    #[serde(default, deserialize_with = "opt_pair")]
    pub between: Option<[Str; 2]>,
    /// `spoke = "BODY.POINT"`: a telescopic spoke from the body's centre of mass to that tip,
    /// whose tip is held at `anchor` on the ground while the spring acts.
    pub spoke: Option<Str>,
    /// The spoke tip's place x on the ground [m] while it is down.
    pub anchor: Option<Str>,
    /// A telescopic spoke's viscous damper along it [N s/m] (default none).
    pub damping: Option<Str>,
    /// `leg = "BODY.POINT"`: a massless spring leg from that point to its foot on the ground.
    pub leg: Option<Str>,
    /// The leg's foot's place x on the ground [m].
    pub foot: Option<Str>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawContact {
    pub name: Str,
    pub at: Str,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawDescriptor {
    pub name: Str,
    pub expr: Str,
    pub unit: String,
    pub doc: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawImpact {
    pub strike: Str,
    pub relabel: Spanned<BTreeMap<Str, Str>>,
    pub posture: Spanned<BTreeMap<Str, Str>>,
    pub scuffing: Option<Str>,
    /// The phase the heel strike ends (default: the only phase), or a list of phases it may
    /// end (`from = ["stance", "flight"]`): a string or an array of strings.
    pub from: Option<Spanned<toml::Value>>,
    /// Joints held at their stop through the impact.
    #[serde(default)]
    pub hold: Vec<Str>,
    /// The velocity ratio of the energy-loss coefficient eps (see `validate/energy_loss.rs`).
    pub energy_loss: Option<Spanned<RawEnergyLoss>>,
    /// `"plastic"` (default), `"continuous"` (no impulse: the map is the relabel alone) or
    /// `"telescopic"` (the striking spoke engages across itself only).
    pub reset: Option<Str>,
}

/// `energy_loss = { ratio = "nu", rates = ["theta1", "theta2"] }`: eps as a function of the
/// pre-impact velocity ratio `nu = theta2' / theta1'`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawEnergyLoss {
    pub ratio: Str,
    pub rates: Spanned<Vec<Str>>,
}

/// A joint whose relative angle phases can lock and transitions can watch (see `graph.rs`).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawJoint {
    pub name: Str,
    /// `[A, B]`: the joint angle is B's angle minus A's.
    #[serde(deserialize_with = "pair")]
    pub between: [Str; 2],
    /// `"min"` (the angle stays >= 0) or `"max"` (it stays <= 0): the one-sided stop at 0.
    pub stop: Str,
    #[serde(default)]
    pub doc: String,
}

/// A continuous phase: the model's tree with some joints locked at their stops.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawPhase {
    pub name: Str,
    #[serde(default)]
    pub doc: String,
    #[serde(default)]
    pub locked: Vec<Str>,
    /// The springs acting in this phase (default: every spring).
    pub springs: Option<Vec<Str>>,
    /// The contacts watched in this phase (default: every contact).
    pub contacts: Option<Vec<Str>>,
    /// Contacts held on the ground at the origin in this phase, x and z (default: none).
    #[serde(default)]
    pub pinned: Vec<Str>,
}

/// A guard that ends the step as a named fall (`[[fall]]`).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawFall {
    pub name: Str,
    /// The phases it is watched in.
    #[serde(rename = "in")]
    pub phases: Vec<Str>,
    pub guard: RawGuard,
    #[serde(default)]
    pub doc: String,
}

/// A transition inside the step: a guard and a plastic reset into another phase.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawTransition {
    pub name: Str,
    pub from: Str,
    pub to: Str,
    /// The joint whose stop is the guard (`guard = { joint = "knee2" }`).
    pub guard: RawGuard,
}

/// What fires a transition.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawGuard {
    /// A joint reaching its stop.
    pub joint: Option<Str>,
    /// Or an expression of the coordinates and descriptors crossing 0 ...
    pub expr: Option<Str>,
    /// ... `"rising"` or `"falling"`.
    pub direction: Option<Str>,
    /// Or a telescopic spoke's spring back at rest length while extending.
    pub lift_off: Option<Str>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawGround {
    /// `"unilateral"` (default: the ground only pushes) or `"bilateral"` (a stance contact holds
    /// whatever its force, as the crossed-frames paper assumes).
    pub contact: Option<Str>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct RawCycle {
    pub guess: Option<BTreeMap<Str, Spanned<f64>>>,
    /// The phase whose start is the Poincare section (default: the first, just after the heel
    /// strike).
    pub section: Option<Str>,
    /// The total energy \[J\] the cycle search holds, an expression of parameters (conservative
    /// models: their cycles form a family by energy).
    pub energy: Option<Str>,
}

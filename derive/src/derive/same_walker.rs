//! The heel strike's relabel checked with numbers at the parameters' defaults: the walker after
//! it is the walker before it.
//!
//! After the strike the relabel R renames the coordinates, and the walker is the same physical
//! object: seen from the new stance contact, its mass distribution and its contacts at `R(theta)`
//! are those at `theta` seen from the striking contact (`relabel.rs` proves the contacts'
//! identity symbolically where it can). The mass distribution is compared by its mass, first
//! moment and moment of inertia about that contact (sum of I + m |com|^2), which do not change
//! when rigidly joined bodies are written as one (a straight leg with the hip mass in it); the
//! contacts one to one. A relabel that makes a leg of mass 2 m the new swing leg while the
//! stance equations keep that mass on the stance leg simulates another walker after every
//! strike: its eps was 0.699 where the walker's kinetic energies give 0.753, and its centre of
//! mass moves through the relabel.
//!
//! Xi takes the velocities through dR/dq, so the relabel must hold beside the posture too, not
//! only at it: `theta2 = "-leg2.theta"` equals `leg1.theta` at the compass gait's posture
//! (theta2 = -theta1) but turns the wrong way, and gave another Xi and eps. So the identity is
//! also tried at the posture moved by 1e-3 (rad or m) either way along each direction the phase
//! that strikes can move in (its basis Z: every coordinate, or those a locked knee leaves), at
//! the postures of the descriptor values of the states near the cycle guess and its mirror
//! image (`at_defaults.rs`), to a billionth of the walker's size. A model is refused at the
//! first failure; where a value is missing (a parameter whose limit was taken) or not finite,
//! nothing is checked. The posture itself is checked first (`strike_posture.rs`).
//!
//! The stance contact, the contact at the origin at the posture, must be at the origin after the
//! relabel too: it is the striking contact renamed, and the stance equations pin or load it. A
//! relabel that puts it elsewhere is refused, even where another contact lands there (a cross
//! turned by a quarter looks the same). Floating walkers' relabels that turned the new stance
//! frame the wrong way or by a quarter, or shifted it the wrong way, derived before this: either
//! nothing was compared or any contact at the origin was taken. A walker whose stance point is
//! no contact is compared by its mass distribution alone, seen from the origin after the
//! relabel; where its contacts are says nothing without one at the stance point.
//!
//! The refusal points at the entry at fault where one alone is: the one entry that, replaced by
//! some body's angle (plain or negated; the bodies it names first; each with the entry's own
//! constant turn, such as a multiple of pi, kept before without it), passes the whole check with
//! something compared, every other entry kept. The error suggests that replacement, written as
//! a relabel entry (`theta2 = "-leg2.theta"` is named, with `theta2 = "leg1.theta"`;
//! `"-frame1.theta - pi/2"` with `"frame1.theta - pi/2"`). Where the walker has a symmetry the
//! check cannot see past, the suggestion passes but may differ from the entry meant by that
//! symmetry (the crossed frames' quarter turn: `"-frame1.theta + pi/2"` gets
//! `"frame1.theta + pi/2"`, a half turn from the shipped entry). Where no entry or several do
//! (swapped legs that differ, a leg straightened through a bent knee, two wrong entries), the
//! refusal is at the relabel's first entry and says what a relabel must do.
//!
//! Last, the kinetic energy about the centre of mass, moving with rates along the striking
//! phase's directions before the relabel and with the rates dR/dq gives after it
//! (`relabel_motion.rs`): it refuses two bodies of equal mass at mirrored places whose central
//! inertias differ (an inertia on one leg of the compass gait alone), which the mass
//! distribution cannot see, and not a point mass at a joint written into either body it joins.
//! It runs at each posture after the places have passed at every posture and beside each, so
//! that an entry wrong beside the posture alone (which also changes the kinetic energy at it) is
//! named where its places differ.

use super::at_defaults::{Values, NEAR_GUESS};
use super::at_posture::{apart, short, shown, Numbers, Point};
use super::relabel_motion::{generic_rates, Rates};
use super::{ContactEq, DeriveError, Equations};
use crate::expr::Expr;
use crate::model::{Expression, Model};

/// Agreement asked of lengths (a fraction of the walker's size at the posture) and of masses and
/// inertias (a fraction of the larger of the two).
const TOL: f64 = 1e-9;

/// How far beside the posture the relabel is tried [rad or m].
const BESIDE: f64 = 1e-3;

/// Refuses a posture that is not at its descriptors or does not strike, and a relabel after
/// which the walker is another one (see the module doc).
pub(crate) fn check(model: &Model, eq: &Equations) -> Result<(), DeriveError> {
    let (Some(imp), Some(spec)) = (&eq.impact, &model.impact) else {
        return Ok(());
    };
    let n = eq.coordinates.len();
    if imp.posture.len() != n
        || imp.relabel_stance.len() != n
        || spec.posture.is_empty()
        || spec.relabel.is_empty()
    {
        return Ok(());
    }
    let Some(strike) = eq.contacts.iter().find(|c| c.name == imp.strike) else {
        return Ok(());
    };
    let num = Numbers {
        eq,
        at: Values::new(model, eq),
    };
    super::strike_posture::check(&num, model, &spec.posture, strike)?;
    relabel(&num, model, &spec.relabel, strike)
}

/// What differs after the relabel.
enum Mismatch {
    /// The mass distribution.
    Mass { before: Moments, after: Moments },
    /// The stance contact (at the origin before it) away from the origin after it, where the
    /// striking contact was and the new stance contact must be: its name and place \[m\].
    Unplaced { stance: String, at: [f64; 2] },
    /// A contact after it that is where no contact was before it.
    Contact { name: String, at: [f64; 2] },
    /// The kinetic energy about the centre of mass [J] moving with the coordinate rates `u`
    /// before the relabel, and with the rates the relabel gives after it: a body turns with
    /// another angle after it (an inertia on one leg alone).
    Kinetic {
        u: Vec<f64>,
        before: f64,
        after: f64,
    },
}

/// How the walker is moved for the check: the directions the striking phase moves in (beside
/// the posture), and the rates its kinetic energy is compared at (`relabel_motion.rs`).
struct Moves {
    directions: Vec<(String, Vec<f64>)>,
    rates: Rates,
    velocities: Vec<Vec<f64>>,
}

fn relabel(
    num: &Numbers,
    model: &Model,
    entries: &[(String, Expression)],
    strike: &ContactEq,
) -> Result<(), DeriveError> {
    let eq = num.eq;
    let directions = directions(num);
    let moves = Moves {
        velocities: generic_rates(&directions),
        directions,
        rates: Rates::of(eq),
    };
    let Err(failure) = first_failure(num, strike, &moves, None) else {
        return Ok(());
    };
    let Failure {
        d,
        q,
        along,
        size,
        problem,
        ..
    } = &*failure;
    // Reported at the entry at fault where one alone is, else at the relabel's first.
    let fault = entry_at_fault(num, strike, &moves, &failure, entries).and_then(|f| {
        let entry = entries
            .iter()
            .find(|(c, _)| *c == eq.coordinates[f.swap.entry])?;
        Some((f, entry))
    });
    let (first, e) = fault.as_ref().map_or(&entries[0], |(_, entry)| *entry);
    let descriptors = shown(d, eq.descriptors.iter().map(|x| &x.name));
    let place = match along {
        None => format!(
            "at the posture for {descriptors} ({})",
            shown(q, &eq.coordinates)
        ),
        Some((c, step)) => format!(
            "beside the posture for {descriptors}, moved by {} along `{c}` ({}): the relabel \
             holds at the posture but not beside it, so the velocities it gives through dR/dq \
             are not the walker's",
            short(*step),
            shown(q, &eq.coordinates)
        ),
    };
    let what = match problem {
        Mismatch::Mass { before, after } => {
            // Digits enough to show a difference, where there is one.
            let [dm, dx, dz, dj] = before.differing(after, *size);
            let pair = |differ: bool, a: f64, b: f64| {
                if differ {
                    apart(a, b)
                } else {
                    (short(a), short(b))
                }
            };
            let (m0, m1) = pair(dm, before.mass, after.mass);
            let (x0, x1) = pair(dx, before.com()[0], after.com()[0]);
            let (z0, z1) = pair(dz, before.com()[1], after.com()[1]);
            let (j0, j1) = pair(dj, before.polar, after.polar);
            format!(
                "seen from the new stance contact, its mass is {m0} kg, its centre of mass at \
                 x = {x0} m, z = {z0} m and its moment of inertia {j0} kg m^2 before the \
                 relabel, but {m1} kg, x = {x1} m, z = {z1} m and {j1} kg m^2 after it"
            )
        }
        Mismatch::Unplaced { stance, at } => format!(
            "the stance contact `{stance}` is, after the relabel, at x = {} m, z = {} m from where \
             the striking contact `{}` was, where the new stance contact must be",
            short(at[0]),
            short(at[1]),
            strike.name
        ),
        Mismatch::Contact { name, at } => format!(
            "contact `{name}` is, after the relabel, at x = {} m, z = {} m from the new stance \
             contact, where no contact was before it",
            short(at[0]),
            short(at[1])
        ),
        Mismatch::Kinetic { u, before, after } => {
            let (t0, t1) = apart(*before, *after);
            let rates: Vec<String> = eq
                .coordinates
                .iter()
                .zip(u)
                .map(|(c, v)| format!("{c}' = {}", short(*v)))
                .collect();
            format!(
                "moving with the rates {}, its kinetic energy about its centre of mass is {t0} J \
                 before the relabel but {t1} J after it, so some body turns with another \
                 angle after it (an inertia on one leg alone, say), although its mass \
                 distribution and contacts are the same",
                rates.join(", ")
            )
        }
    };
    let (blame, help) = match &fault {
        Some((f, _)) => {
            let written = f.swap.written(eq);
            (
                format!(
                    "; the relabel entry `{first}` is the one at fault: it gives {} there, and \
                     `{first} = \"{written}\"` ({} there) passes this check at each posture \
                     tried and beside each, every other entry kept",
                    short(f.gives),
                    short(f.would),
                ),
                format!(
                    "change the relabel entry `{first}` (perhaps to `{first} = \"{written}\"`): \
                     the relabel must rename the coordinates so that each body and contact takes \
                     the place of one like it, seen from the striking contact, at the posture \
                     and beside it"
                ),
            )
        }
        None => (
            String::new(),
            format!(
                "the relabel (`{first}` = ... and the other coordinates) must rename the \
                 coordinates so that each body and contact takes the place of one like it, seen \
                 from the striking contact: the stance equations are the same after every \
                 strike. A walker whose swapped legs differ (in mass, inertia or length) cannot \
                 swap them; an entry with a wrong sign or turn puts a body elsewhere"
            ),
        ),
    };
    Err(DeriveError::Expression {
        file: model.file.clone(),
        position: e.position,
        message: format!(
            "after the heel strike the walker is not the walker before it: {what} ({place}){blame}"
        ),
        help,
    })
}

/// The directions the striking phase moves in, each named by a coordinate: the columns of its
/// basis Z (constant), or every coordinate.
fn directions(num: &Numbers) -> Vec<(String, Vec<f64>)> {
    let eq = num.eq;
    let n = eq.coordinates.len();
    let phase = eq.strike_phases.first().and_then(|&k| eq.phases.get(k));
    let none = Point::new();
    match phase {
        Some(p) if p.basis.rows == n && p.free.len() == p.basis.cols => (0..p.basis.cols)
            .filter_map(|k| {
                let z: Option<Vec<f64>> = (0..n)
                    .map(|i| num.value(p.basis.get(i, k), &none))
                    .collect();
                Some((eq.coordinates[p.free[k]].clone(), z?))
            })
            .collect(),
        _ => (0..n)
            .map(|k| {
                let z = (0..n).map(|i| f64::from(u8::from(i == k))).collect();
                (eq.coordinates[k].clone(), z)
            })
            .collect(),
    }
}

/// Where the relabel first makes the walker another one.
struct Failure {
    /// The descriptors of the posture.
    d: Point,
    /// The configuration: the posture or a point beside it.
    q: Point,
    /// The posture.
    q0: Point,
    /// Beside the posture: the direction's name and the step along it [rad or m].
    along: Option<(String, f64)>,
    /// The walker's size at the posture [m].
    size: f64,
    problem: Mismatch,
}

/// The first point where the relabel (with `swap`, one entry replaced) makes the walker after
/// the strike another walker: the places at every posture first, then beside each (a walker that
/// differs at the posture is named there, where the numbers say the most), then the kinetic
/// energy at each posture. Else how many points were
/// compared (none where every value was missing).
fn first_failure(
    num: &Numbers,
    strike: &ContactEq,
    moves: &Moves,
    swap: Option<&Swap>,
) -> Result<usize, Box<Failure>> {
    let eq = num.eq;
    let mut compared = 0;
    // Every posture, then beside each, then the kinetic energy at each: a relabel entry wrong
    // beside the posture alone also changes the kinetic energy at it (through dR/dq), and is
    // named where the places differ, beside it.
    let passes = [Pass::At, Pass::Beside, Pass::Kinetic];
    for (pass, s) in passes
        .into_iter()
        .flat_map(|pass| (0..NEAR_GUESS).map(move |s| (pass, s)))
    {
        let Some(d) = num.descriptors_at_state(s) else {
            continue;
        };
        let Some(q0) = num.posture_at(&d) else {
            continue;
        };
        let size = num.size(&q0);
        // A posture whose striking contact is at the stance contact (the compass gait's at
        // alpha = 0) says nothing about which contact is the new stance one.
        let struck = num.contact(strike, &q0);
        if struck.is_none_or(|p| p[0].abs() <= TOL * size && p[1].abs() <= TOL * size) {
            continue;
        }
        let partner = match placed(num, &q0, size, swap) {
            Placed::Missing => continue,
            Placed::Away { stance, at } => {
                return Err(Box::new(Failure {
                    d,
                    q: q0.clone(),
                    q0,
                    along: None,
                    size,
                    problem: Mismatch::Unplaced { stance, at },
                }))
            }
            Placed::Stance(partner) => partner,
        };
        let beside = moves
            .directions
            .iter()
            .filter(|_| pass == Pass::Beside)
            .flat_map(|(name, z)| {
                [BESIDE, -BESIDE].map(|step| {
                    let q: Point = eq
                        .coordinates
                        .iter()
                        .zip(z)
                        .map(|(c, zc)| (c.clone(), q0[c] + step * zc))
                        .collect();
                    (Some((name.clone(), step)), q)
                })
            });
        let at = (pass != Pass::Beside).then(|| (None, q0.clone()));
        let kinetic = pass == Pass::Kinetic;
        for (along, q) in at.into_iter().chain(beside) {
            let found = if kinetic {
                kinetic_mismatch(num, moves, &q, swap)
            } else {
                compare(num, strike, partner, &q, size, swap)
            };
            match Compared::from(found) {
                Compared::Same => compared += 1,
                Compared::Missing => {}
                Compared::Differs(problem) => {
                    return Err(Box::new(Failure {
                        d,
                        q,
                        q0,
                        along,
                        size,
                        problem,
                    }))
                }
            }
        }
    }
    Ok(compared)
}

/// A pass of [`first_failure`] over the postures.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Pass {
    /// The places at each posture.
    At,
    /// The places beside each posture.
    Beside,
    /// The kinetic energy at each posture (`relabel_motion.rs`).
    Kinetic,
}

/// Where the relabel at the posture leaves the stance contact.
enum Placed {
    /// A value is missing: nothing to check.
    Missing,
    /// The stance contact (`None`: the stance point is no contact) is at the origin after the
    /// relabel too, as the striking contact renamed.
    Stance(Option<usize>),
    /// It is elsewhere: its name and place \[m\].
    Away { stance: String, at: [f64; 2] },
}

/// Where the relabel (with `swap`) puts the stance contact, the contact at the origin at the
/// posture `q0`. The stance equations pin or load that contact, so after the strike it must be
/// where the striking contact was, at the origin: another contact there (a cross turned by a
/// quarter) is another walker.
fn placed(num: &Numbers, q0: &Point, size: f64, swap: Option<&Swap>) -> Placed {
    let Some(after) = relabelled(num, q0, swap) else {
        return Placed::Missing;
    };
    let Some(k) = partner_in(num, q0, size) else {
        return Placed::Stance(None);
    };
    let contact = &num.eq.contacts[k];
    match num.contact(contact, &after) {
        None => Placed::Missing,
        Some(p) if p[0].abs() <= TOL * size && p[1].abs() <= TOL * size => Placed::Stance(Some(k)),
        Some(at) => Placed::Away {
            stance: contact.name.clone(),
            at,
        },
    }
}

/// One relabel entry replaced by a body's angle, plain or negated, perhaps with the entry's own
/// constant turn kept: `coordinate = "body.theta"`, `coordinate = "-body.theta - pi/2"`.
struct Swap {
    /// The entry's index in the coordinates.
    entry: usize,
    /// The body's index.
    body: usize,
    /// 1 or -1.
    sign: f64,
    /// A constant turn added to the angle [rad]: its value and its text; `None` for none.
    turn: Option<(f64, String)>,
}

impl Swap {
    /// Its value at `q` [rad].
    fn value(&self, num: &Numbers, q: &Point) -> Option<f64> {
        let turn = self.turn.as_ref().map_or(0.0, |(v, _)| *v);
        Some(self.sign * num.value(&num.eq.bodies.get(self.body)?.angle, q)? + turn)
    }

    /// As written in a relabel entry.
    fn written(&self, eq: &Equations) -> String {
        let minus = if self.sign < 0.0 { "-" } else { "" };
        let turn = match &self.turn {
            None => String::new(),
            Some((_, text)) => match text.strip_prefix('-') {
                Some(rest) => format!(" - {rest}"),
                None => format!(" + {text}"),
            },
        };
        format!("{minus}{}.theta{turn}", eq.bodies[self.body].name)
    }
}

/// The constant turn of relabel entry `r` against `sign` times `angle` (a body's angle): their
/// difference with every coordinate at 0 (`r0`, `angle0`: `r` and `angle` there), where it is a
/// nonzero constant without parameters (`-pi/2` of `-frame1.theta - pi/2`); `None` otherwise (no
/// turn, or one in a parameter or a length). A candidate that keeps it mends a sign slipped in
/// front of a turned angle, which the bare angles cannot: where the walker looks the same turned
/// (the crossed frames by a quarter), a bare angle passes the check and strikes with another
/// spoke.
fn turn_of(r0: &Expr, angle0: &Expr, sign: f64) -> Option<(f64, String)> {
    let turn = r0.sub(&angle0.mul(&Expr::int(sign as i64)));
    let value = turn.eval(&|n| (n == "pi").then_some(std::f64::consts::PI))?;
    (value.is_finite() && value != 0.0).then(|| (value, turn.to_text()))
}

/// `e` with every coordinate of `eq` at 0.
fn at_zero(eq: &Equations, e: &Expr) -> Option<Expr> {
    let zero: std::collections::BTreeMap<String, Expr> = eq
        .coordinates
        .iter()
        .map(|c| (c.clone(), Expr::zero()))
        .collect();
    e.subst(&zero).ok()
}

/// The one relabel entry at fault.
struct Fault {
    /// The entry, and the body angle that passes in its place.
    swap: Swap,
    /// The entry's value at the failing point [rad or m].
    gives: f64,
    /// The body angle's value there [rad].
    would: f64,
}

/// The relabel entry at fault: the one entry that, replaced by some body's angle (plain or
/// negated), makes the relabel pass the whole check (every posture and beside each, with
/// something compared), every other entry kept. `None` where no entry does or more than one does: a walker whose swapped
/// legs differ has no entry to blame, and neither has a relabel wrong in two entries. Body
/// angles are what a relabel is written in, so the one found is also a way to write the entry;
/// the bodies the entry names are tried first (a sign slip is the likeliest), since where the
/// check cannot tell two bodies apart (a thigh and its shank with the knee locked) either
/// passes.
fn entry_at_fault(
    num: &Numbers,
    strike: &ContactEq,
    moves: &Moves,
    failure: &Failure,
    entries: &[(String, Expression)],
) -> Option<Fault> {
    let eq = num.eq;
    let after = relabelled(num, &failure.q, None)?;
    let mut found: Option<Fault> = None;
    for (entry, c) in eq.coordinates.iter().enumerate() {
        let Some(&gives) = after.get(c) else {
            continue;
        };
        let source = entries
            .iter()
            .find(|(name, _)| name == c)
            .map_or("", |(_, e)| e.source.as_str());
        let named = |b: &usize| source.contains(&format!("{}.theta", eq.bodies[*b].name));
        let (mut bodies, others): (Vec<usize>, Vec<usize>) = (0..eq.bodies.len()).partition(named);
        bodies.extend(others);
        // Bodies turning with the same angle give the same candidates: the first of them.
        let mut angles: Vec<&Expr> = Vec::new();
        bodies.retain(|&b| {
            let angle = &eq.bodies[b].angle;
            let new = !angles.contains(&angle);
            angles.push(angle);
            new
        });
        let r0 = at_zero(eq, &eq.impact.as_ref()?.relabel_stance[entry]);
        // Per body: the entry's own turn kept first (a slipped sign), then the bare angle.
        let fixing = bodies
            .into_iter()
            .flat_map(|body| {
                let angle0 = at_zero(eq, &eq.bodies[body].angle);
                let turned = [1.0, -1.0].map(|sign| {
                    let turn = turn_of(r0.as_ref()?, angle0.as_ref()?, sign);
                    turn.map(|turn| Swap {
                        entry,
                        body,
                        sign,
                        turn: Some(turn),
                    })
                });
                let bare = [1.0, -1.0].map(|sign| {
                    Some(Swap {
                        entry,
                        body,
                        sign,
                        turn: None,
                    })
                });
                turned.into_iter().chain(bare).flatten()
            })
            // One that changes nothing where the relabel fails cannot mend it.
            .filter_map(|swap| {
                let would = swap.value(num, &failure.q)?;
                ((would - gives).abs() > 1e-12 * (1.0 + gives.abs())).then_some((swap, would))
            })
            // Where the relabel fails first, then everywhere, with something compared.
            .filter(|(swap, _)| mends_at(num, moves, strike, failure, swap))
            .find(
                |(swap, _)| matches!(first_failure(num, strike, moves, Some(swap)), Ok(n) if n > 0),
            );
        if let Some((swap, would)) = fixing {
            if found.is_some() {
                return None;
            }
            found = Some(Fault { swap, gives, would });
        }
    }
    found
}

/// Whether `swap` makes the walker the same at the point where the relabel fails.
fn mends_at(
    num: &Numbers,
    moves: &Moves,
    strike: &ContactEq,
    failure: &Failure,
    swap: &Swap,
) -> bool {
    match placed(num, &failure.q0, failure.size, Some(swap)) {
        // The places the same, and the kinetic energy not different (a value missing there
        // compares nothing, as in `first_failure`).
        Placed::Stance(partner) => {
            matches!(
                Compared::from(compare(
                    num,
                    strike,
                    partner,
                    &failure.q,
                    failure.size,
                    Some(swap)
                )),
                Compared::Same
            ) && !matches!(
                Compared::from(kinetic_mismatch(num, moves, &failure.q, Some(swap))),
                Compared::Differs(_)
            )
        }
        Placed::Missing | Placed::Away { .. } => false,
    }
}

/// The first contact at the origin in the configuration `q` \[m\]; `None` where none is.
fn partner_in(num: &Numbers, q: &Point, size: f64) -> Option<usize> {
    let eq = num.eq;
    (0..eq.contacts.len()).find(|&k| {
        num.contact(&eq.contacts[k], q)
            .is_some_and(|p| p[0].abs() <= TOL * size && p[1].abs() <= TOL * size)
    })
}

/// The configuration after the relabel, `R(q)` (with `swap`, one entry replaced).
fn relabelled(num: &Numbers, q: &Point, swap: Option<&Swap>) -> Option<Point> {
    let eq = num.eq;
    let imp = eq.impact.as_ref()?;
    eq.coordinates
        .iter()
        .zip(&imp.relabel_stance)
        .enumerate()
        .map(|(k, (c, r))| {
            let v = match swap {
                Some(s) if s.entry == k => s.value(num, q)?,
                _ => num.value(r, q)?,
            };
            Some((c.clone(), v))
        })
        .collect()
}

/// The outcome of comparing the walker at a point with the walker after the relabel there.
enum Compared {
    /// The same walker.
    Same,
    /// A value is missing or not finite: nothing compared.
    Missing,
    /// Another walker: what differs.
    Differs(Mismatch),
}

impl From<Option<Option<Mismatch>>> for Compared {
    /// What [`compare`] found: nothing (a value missing), nothing different, or what differs.
    fn from(found: Option<Option<Mismatch>>) -> Self {
        match found {
            None => Compared::Missing,
            Some(None) => Compared::Same,
            Some(Some(problem)) => Compared::Differs(problem),
        }
    }
}

/// The walker at `q` against the walker at `R(q)`, the one moved so that its contact `partner`
/// is where the striking contact was. (A pinned walker's stance contact is at the origin, so
/// the walker before is seen from the striking contact; a floating walker's relabel moves it
/// along the slope only, and its new stance contact keeps the striking contact's height.) A
/// walker whose stance point is no contact (`partner` `None`) is compared by its mass
/// distribution alone, seen from the origin after the relabel: where its contacts are says
/// nothing without a contact of its own at the stance point. `None` where a value is missing,
/// else what differs, if anything (see [`Compared::from`]).
fn compare(
    num: &Numbers,
    strike: &ContactEq,
    partner: Option<usize>,
    q: &Point,
    size: f64,
    swap: Option<&Swap>,
) -> Option<Option<Mismatch>> {
    let eq = num.eq;
    let after = &relabelled(num, q, swap)?;
    let struck = num.contact(strike, q)?;
    let new_stance = match partner {
        Some(k) => num.contact(&eq.contacts[k], after)?,
        None => [0.0; 2],
    };
    let origin = [struck[0] - new_stance[0], struck[1] - new_stance[1]];
    let moments = |q: &Point, o: [f64; 2]| -> Option<Moments> {
        eq.bodies.iter().try_fold(Moments::default(), |m, b| {
            Some(m.add(
                num.value(&b.mass, q)?,
                num.value(&b.inertia, q)?,
                [
                    num.value(&b.com[0], q)? - o[0],
                    num.value(&b.com[1], q)? - o[1],
                ],
            ))
        })
    };
    let (before, moved) = (moments(q, origin)?, moments(after, [0.0; 2])?);
    if !before.agrees(&moved, size) {
        return Some(Some(Mismatch::Mass {
            before,
            after: moved,
        }));
    }
    if partner.is_none() {
        return Some(None);
    }
    let places = |q: &Point, o: [f64; 2]| -> Option<Vec<[f64; 2]>> {
        eq.contacts
            .iter()
            .map(|c| num.contact(c, q).map(|p| [p[0] - o[0], p[1] - o[1]]))
            .collect()
    };
    let (was, now) = (places(q, origin)?, places(after, [0.0; 2])?);
    let mut taken = vec![false; was.len()];
    for (c, p) in eq.contacts.iter().zip(&now) {
        let k = (0..was.len()).find(|&k| {
            !taken[k]
                && (was[k][0] - p[0]).abs() <= TOL * size
                && (was[k][1] - p[1]).abs() <= TOL * size
        });
        match k {
            Some(k) => taken[k] = true,
            None => {
                return Some(Some(Mismatch::Contact {
                    name: c.name.clone(),
                    at: *p,
                }))
            }
        }
    }
    Some(None)
}

/// The kinetic energy about the centre of mass at `q` against that at R(q), for each of the
/// check's rates u and the rates dR/dq u the relabel (with `swap`) gives: `None` where a value
/// is missing, else the first difference beyond a billionth of the larger whole kinetic energy,
/// if any (see `relabel_motion.rs`).
fn kinetic_mismatch(
    num: &Numbers,
    moves: &Moves,
    q: &Point,
    swap: Option<&Swap>,
) -> Option<Option<Mismatch>> {
    let after = &relabelled(num, q, swap)?;
    for u in &moves.velocities {
        let entry = match swap {
            Some(s) => Some((s.entry, s.sign * moves.rates.angle_rate(num, s.body, q, u)?)),
            None => None,
        };
        let u_after = moves.rates.relabelled(num, q, u, entry)?;
        let (before, whole0) = moves.rates.kinetic(num, q, u)?;
        let (moved, whole1) = moves.rates.kinetic(num, after, &u_after)?;
        if (before - moved).abs() > TOL * whole0.max(whole1) {
            return Some(Some(Mismatch::Kinetic {
                u: u.clone(),
                before,
                after: moved,
            }));
        }
    }
    Some(None)
}

/// A walker's mass distribution seen from a point: its mass [kg], first moment [kg m] and
/// moment of inertia about the point [kg m^2]. These are what lumping rigidly joined bodies into
/// one (a straight kneed leg written as one body) leaves unchanged, so comparing them refuses
/// no walker for how its bodies are split.
#[derive(Debug, Default, Clone, Copy, PartialEq)]
struct Moments {
    mass: f64,
    first: [f64; 2],
    polar: f64,
}

impl Moments {
    /// With a body of mass `m` [kg] and central inertia `i` [kg m^2] at `c` [m] added:
    /// the parallel-axis theorem, J = I + m |c|^2.
    fn add(self, m: f64, i: f64, c: [f64; 2]) -> Self {
        Moments {
            mass: self.mass + m,
            first: [self.first[0] + m * c[0], self.first[1] + m * c[1]],
            polar: self.polar + i + m * (c[0] * c[0] + c[1] * c[1]),
        }
    }

    /// The centre of mass [m] (the origin for a massless walker).
    fn com(&self) -> [f64; 2] {
        if self.mass == 0.0 {
            [0.0; 2]
        } else {
            [self.first[0] / self.mass, self.first[1] / self.mass]
        }
    }

    /// Equal to a billionth: the mass of the larger mass, the first moment of it times `size`
    /// [m], the inertia of it times `size`^2 (or of the larger inertia, for massless bodies).
    fn agrees(&self, other: &Moments, size: f64) -> bool {
        !self.differing(other, size).contains(&true)
    }

    /// Which of mass, first moment along x and along z, and moment of inertia differ by more
    /// than [`Moments::agrees`] allows.
    fn differing(&self, other: &Moments, size: f64) -> [bool; 4] {
        let m = self.mass.abs().max(other.mass.abs());
        let j = (m * size * size)
            .max(self.polar.abs())
            .max(other.polar.abs());
        let off = |a: f64, b: f64, scale: f64| (a - b).abs() > TOL * scale;
        [
            off(self.mass, other.mass, m),
            off(self.first[0], other.first[0], m * size),
            off(self.first[1], other.first[1], m * size),
            off(self.polar, other.polar, j),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::Moments;

    #[test]
    fn moments_see_swapped_legs_of_different_mass_but_not_a_lumped_leg() {
        let at = |parts: &[(f64, f64, [f64; 2])]| {
            parts
                .iter()
                .fold(Moments::default(), |m, &(mass, i, c)| m.add(mass, i, c))
        };
        // Two legs of 1 kg and 2 kg, their centres at x = -0.3 and 0.3: swapped, the centre of
        // mass moves.
        let before = at(&[(1.0, 0.1, [-0.3, 0.5]), (2.0, 0.1, [0.3, 0.5])]);
        let swapped = at(&[(2.0, 0.1, [-0.3, 0.5]), (1.0, 0.1, [0.3, 0.5])]);
        assert!(!before.agrees(&swapped, 1.0));
        // Equal legs swapped: the same.
        let equal = at(&[(1.0, 0.1, [-0.3, 0.5]), (1.0, 0.1, [0.3, 0.5])]);
        let equal_swapped = at(&[(1.0, 0.1, [0.3, 0.5]), (1.0, 0.1, [-0.3, 0.5])]);
        assert!(equal.agrees(&equal_swapped, 1.0));
        // Two point masses of 1 kg at z = 0.2 and 0.6 lumped into one body of 2 kg at z = 0.4
        // with their inertia about it, 2 * 0.2^2: the same distribution.
        let parts = at(&[(1.0, 0.0, [0.1, 0.2]), (1.0, 0.0, [0.1, 0.6])]);
        let lumped = at(&[(2.0, 2.0 * 0.04, [0.1, 0.4])]);
        assert!(parts.agrees(&lumped, 1.0));
        // The same lump with its inertia left out: not.
        assert!(!parts.agrees(&at(&[(2.0, 0.0, [0.1, 0.4])]), 1.0));
    }
}

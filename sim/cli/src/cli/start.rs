//! What makes a start impossible, checked before any step (`walker simulate --init` and the
//! starts of `walker batch`): a contact below the ground, a pinned contact off the origin, a
//! loaded telescopic spoke whose hub is off the spoke's line, a joint past its stop, or a spring
//! leg or loaded spoke stretched past its rest length (it would pull on the ground). Each is
//! checked in the section phase, the phase a start is in.

use walker_sim::model::{State, Walker};

/// Room for a start written to a few decimals \[m\]: a pinned contact or a spoke's hub may be
/// this far off (the simulator moves a pin's start onto it, and a spoke's drift control pulls
/// the hub back), a contact this far below the ground (the shipped guesses of kneed_walker and
/// crossed_frames_flight have one 2.4e-5 m and 2.9e-8 m below), a leg or spoke this far past its
/// rest length, per metre of it (a running gait's section has its spoke at rest length). Beyond
/// it the start is another state.
const ROOM: f64 = 1e-4;

/// The first contact point of a start below the ground (other than at the stance contact), with
/// its height z [m] (negative). Only the contacts the section phase watches count: a loaded
/// telescopic spoke's rest-length tip is below the ground while its spring is compressed.
fn below_ground(w: &dyn Walker, x: &State) -> Option<(&'static str, f64)> {
    let section = w.section_phase();
    first_contact(w, x, |c, p| p[1] < -ROOM && w.watches(section, c)).map(|(n, p)| (n, p[1]))
}

/// The first contact the section's phase pins that `x` puts more than 1e-4 m from the origin,
/// with its place (x, z) \[m\] (the simulator would move the start onto its pins).
fn off_pin(w: &dyn Walker, x: &State) -> Option<(&'static str, [f64; 2])> {
    if !w.pins_contacts() {
        return None;
    }
    let section = w.section_phase();
    first_contact(w, x, |c, p| {
        let d = p[0].hypot(p[1]);
        w.pinned(section, c) && (d > ROOM || d.is_nan())
    })
}

/// The first contact (by index) whose point at `x` passes `test`, with its name and point.
fn first_contact(
    w: &dyn Walker,
    x: &State,
    test: impl Fn(usize, [f64; 2]) -> bool,
) -> Option<(&'static str, [f64; 2])> {
    let names = w.contact_names();
    let mut pos = [[0.0; 2]; 32];
    let pos = &mut pos[..names.len().min(32)];
    w.contact_positions(x.as_ref(), pos);
    pos.iter()
        .zip(names)
        .enumerate()
        .find(|(c, (p, _))| test(*c, **p))
        .map(|(_, (p, n))| (*n, *p))
}

/// The first spoke loaded in the section phase whose no-slip constraint `x` misses by more
/// than 1e-4 m, with its name and the constraint's value C \[m\].
fn off_spoke(w: &dyn Walker, x: &State) -> Option<(&'static str, f64)> {
    let names = w.spring_names();
    let mut c = vec![f64::NAN; names.len()];
    w.spoke_offsets(w.section_phase(), x.as_ref(), &mut c);
    // A loaded spoke's C is a number (NaN for the others); a NaN start gives NaN everywhere and
    // is refused when it is read.
    names
        .iter()
        .zip(c)
        .find(|(_, c)| c.abs() > ROOM)
        .map(|(n, c)| (*n, c))
}

/// The first spring that bears on the ground in the section phase (a spring leg acting there,
/// or a loaded spoke) and that `x` stretches past its rest length, with its name, length and
/// rest length \[m\]: a stretched leg or spoke would pull on the ground.
fn stretched(w: &dyn Walker, x: &State) -> Option<(&'static str, f64, f64)> {
    let names = w.spring_names();
    let section = w.section_phase();
    let (mut len, mut rest) = (vec![f64::NAN; names.len()], vec![f64::NAN; names.len()]);
    let (mut legs, mut spokes) = (
        vec![[f64::NAN; 2]; names.len()],
        vec![f64::NAN; names.len()],
    );
    w.spring_lengths(x.as_ref(), &mut len);
    w.spring_rest_lengths(&mut rest);
    w.leg_forces(section, x.as_ref(), &mut legs);
    w.spoke_offsets(section, x.as_ref(), &mut spokes);
    (0..names.len())
        .find(|&k| {
            let bears = w.spring_acts(section, k) && (!legs[k][1].is_nan() || !spokes[k].is_nan());
            bears && len[k] > rest[k] + ROOM * rest[k].abs().max(1.0)
        })
        .map(|k| (names[k], len[k], rest[k]))
}

/// The first joint stop of the section phase (a transition out of it whose guard is a joint
/// reaching its stop) that `x` puts past the stop by more than 1e-4 rad, with the transition's
/// name and its guard's value \[rad\].
fn past_stop(w: &dyn Walker, x: &State) -> Option<(&'static str, f64)> {
    let section = w.section_phase();
    w.transitions().iter().enumerate().find_map(|(k, t)| {
        if t.from != section || !t.joint_stop {
            return None;
        }
        let g = w.transition_guard(k, x.as_ref())[0];
        let past = if t.rising { g > ROOM } else { g < -ROOM };
        past.then_some((t.name, g))
    })
}

/// The first angle coordinate (unit `rad` in the model file) of `x` more than a half turn from
/// 0, with its name and value \[rad\]. It is the posture of the angle a whole number of turns
/// back, but the descriptors read it as given (a swing leg a turn on puts alpha a half turn off).
fn turned(w: &dyn Walker, x: &State) -> Option<(&'static str, f64)> {
    let units = w.coordinate_units();
    let names = w.state_names();
    (0..units.len().min(x.len()))
        .find(|&i| units[i] == "rad" && x[i].abs() > std::f64::consts::PI)
        .map(|i| (names[i], x[i]))
}

/// What is impossible about a start, found by the checks above (in the order they are tried).
enum Problem {
    /// An angle more than a half turn from 0 [rad].
    Turned(&'static str, f64),
    /// A pinned contact off the origin [m].
    OffPin(&'static str, [f64; 2]),
    /// A contact below the ground, at height z [m].
    BelowGround(&'static str, f64),
    /// A loaded spoke's hub off its line, by C [m].
    OffSpoke(&'static str, f64),
    /// A joint past its stop: the guard's value [rad].
    PastStop(&'static str, f64),
    /// A spring stretched to L past its rest length L0 [m].
    Stretched(&'static str, f64, f64),
}

/// The first problem of the start `x`, or `None` for a possible start.
fn find_problem(w: &dyn Walker, x: &State) -> Option<Problem> {
    turned(w, x)
        .map(|(n, a)| Problem::Turned(n, a))
        .or_else(|| off_pin(w, x).map(|(n, p)| Problem::OffPin(n, p)))
        .or_else(|| below_ground(w, x).map(|(n, z)| Problem::BelowGround(n, z)))
        .or_else(|| off_spoke(w, x).map(|(n, c)| Problem::OffSpoke(n, c)))
        .or_else(|| past_stop(w, x).map(|(n, g)| Problem::PastStop(n, g)))
        .or_else(|| stretched(w, x).map(|(n, l, l0)| Problem::Stretched(n, l, l0)))
}

/// What is impossible about the start `x`, as the rest of a sentence that begins with the
/// start's name ("--init", "the start"); `None` for a possible start.
pub(crate) fn problem(w: &dyn Walker, x: &State) -> Option<String> {
    let problem = find_problem(w, x)?;
    let phase = w
        .phase_names()
        .get(w.section_phase())
        .copied()
        .unwrap_or("stance");
    Some(match problem {
        Problem::Turned(n, a) => {
            let within = a - (a / std::f64::consts::TAU).round() * std::f64::consts::TAU;
            let shown = walker_sim::model::exact(a);
            // Past a million turns the angle's last bit is more than a degree: no one posture.
            if a.abs() > 1e6 * std::f64::consts::TAU {
                format!(
                    "has the angle {n} = {shown} rad, more than a half turn from 0: give an angle within [-pi, pi]"
                )
            } else {
                format!(
                    "has the angle {n} = {shown} rad, more than a half turn from 0: give the same posture within [-pi, pi] ({n} = {within:.6} rad); the descriptors read an angle a turn off as another one"
                )
            }
        }
        Problem::OffPin(n, p) => format!(
            "puts contact `{n}` at x = {:.6}, z = {:.6} m, but phase `{phase}` pins it at the origin: give the coordinates that put it there",
            p[0], p[1]
        ),
        Problem::BelowGround(n, z) => format!(
            "puts contact `{n}` {} m below the ground (z = {} m): a start must have every contact at or above it",
            length(-z),
            length(z)
        ),
        Problem::OffSpoke(n, c) => format!(
            "puts the hub {} m off the line of spoke `{n}` through its tip on the ground (its no-slip constraint C = {} m in phase `{phase}`): give the coordinates that put the hub on it",
            length(c.abs()),
            length(c)
        ),
        Problem::PastStop(n, g) => format!(
            "puts a joint {:.6} rad past its stop (the guard of transition `{n}` is {g:.6} rad in phase `{phase}`, on the side it fires into): a joint cannot start past its stop",
            g.abs()
        ),
        Problem::Stretched(n, l, l0) => format!(
            "stretches spring `{n}` to {} m, {} m past its rest length {} m, in phase `{phase}`, where it bears on the ground: a leg or spoke cannot pull, so a start has it at most at its rest length",
            length(l),
            length(l - l0),
            length(l0)
        ),
    })
}

/// The class of a start that is no start, for a grid of starts (`walker basin`): `below_ground`
/// (a contact below the ground, or a pinned one off the origin) or `no_start` (any other
/// [`problem`]); `None` for a possible start. Each check runs once, and no message is built.
pub(crate) fn class(w: &dyn Walker, x: &State) -> Option<&'static str> {
    Some(match find_problem(w, x)? {
        Problem::OffPin(..) | Problem::BelowGround(..) => "below_ground",
        Problem::Turned(..)
        | Problem::OffSpoke(..)
        | Problem::PastStop(..)
        | Problem::Stretched(..) => "no_start",
    })
}

/// A length \[m\] for a message: six decimals, or three significant digits below a millimetre
/// (so that 2.4e-5 m does not read 0.000 m) and from a thousand kilometres up.
fn length(v: f64) -> String {
    if (1e-3..1e6).contains(&v.abs()) || v == 0.0 || !v.is_finite() {
        format!("{v:.6}")
    } else {
        format!("{v:.3e}")
    }
}

#[cfg(test)]
mod tests {
    use super::length;

    #[test]
    fn small_lengths_keep_their_digits() {
        assert_eq!(length(2.4e-5), "2.400e-5");
        assert_eq!(length(-0.618), "-0.618000");
        assert_eq!(length(0.0), "0.000000");
        assert_eq!(length(9.3e305), "9.300e305");
    }
}

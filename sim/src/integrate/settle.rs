//! Steps settled from their end points alone: the guards' values and rates at both ends of an
//! accepted step (they come with the flow, [`Guards::rhs_and_values`]) decide most steps without
//! the dense output, and a step whose only busy guards simply cross skips the full scan.
//!
//! The test is [`Cubic::suspects`] on each guard's Hermite cubic with a margin from the cubic's
//! own bend: its largest distance from the chord, about (|s0 - dg| + |s1 - dg|) / 4 for end
//! slopes s0, s1 and change dg. The interpolation error is of order h^2 g^(4) / (48 g'') of that
//! bend (0.2 % for a contact on a frame turning at 3 rad/s over a 0.1 s step), so a guard clear
//! of zero by several times its bend cannot reach it inside the step. Most steps of a walker are
//! far from every contact event and so cost no extra right-hand-side evaluations (DOP853's
//! three dense stages). Of the rest, most end at the striking contact: it crosses the ground
//! between the step's ends along a monotone cubic (no turn inside the step that comes within the
//! margin of zero on either side, which for a crossing cubic leaves no turn at all), every other
//! guard clear, and then the crossing is refined at once on the dense output. The full scan (its midpoint
//! sample, the error it measures there, the suspects) is left for the steps where some guard
//! turns near zero.

use super::crossing::Cubic;
use super::events::{
    locate, Arming, DenseOutput, Direction, GuardTrack, Guards, Scan, StepSpan, SUSPECT_FLOOR,
    SUSPECT_MARGIN,
};
use super::state::OdeState;

/// What the end points of an accepted step decide.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Settled {
    /// Decided without the dense output: `Quiet` (the track and arming moved to the step end)
    /// or `NonFinite`.
    Done(Scan),
    /// Every guard is clear except the armed guards of this mask (bit i: guard i): each goes
    /// from its pre-crossing side at the step start to its triggering side at the end along a
    /// monotone cubic, so it has one crossing in the step. They
    /// are refined on the dense output ([`refine_crossings`]) without a scan.
    Crossings(u32),
    /// The step needs the dense output and the full scan.
    Scan,
}

/// The step decided from its end points: see [`Settled`] and the module doc. `track` holds the
/// guards' values and rates at the step start.
pub(crate) fn settle_without_dense<S: OdeState, G: Guards<S> + ?Sized>(
    stepper: &impl DenseOutput<S>,
    guards: &G,
    span: StepSpan,
    track: &mut GuardTrack<'_>,
    arming: &mut Arming,
) -> Settled {
    let m = guards.count().min(super::events::MAX_GUARDS); // (the solve refuses more)
    let Some((g1, r1)) = stepper.guards_new() else {
        return Settled::Scan;
    };
    if !*track.rates_ok {
        return Settled::Scan;
    }
    let mut crossing = 0u32;
    let (armed_bits, threshold) = (arming.bits(), arming.threshold());
    // The hull bound first, for every guard in use, from the end values and slopes alone: most
    // guards of most steps end here. A guard firing one way is turned into one firing falling by
    // `side` (a negation, exact), so that this is a few comparisons of one kind, without a branch
    // per guard (`&` rather than `&&`). A guard it does not clear (bit i of `busy`: also a
    // non-finite value or rate, and every guard firing either way, whose `side` is NaN) goes
    // through the general tests below, in index order as before.
    //
    // Guard i's value at the step start, its end slopes per unit theta and its margin.
    let ends = |i: usize| {
        let (g0, s0, s1) = (track.values[i], span.h * track.rates[i], span.h * r1[i]);
        let dg = g1[i] - g0;
        let margin = SUSPECT_MARGIN * 0.25 * ((s0 - dg).abs() + (s1 - dg).abs()) + SUSPECT_FLOOR;
        (g0, s0, s1, margin)
    };
    let mut busy = 0u32;
    // Indexed: the iterator form of this loop measured 120 to 190 more instructions a step.
    // Branch-free: the armed bit selects with `if` on values (a blend, not a jump) and the
    // comparisons combine with `&`, so that every guard costs the same few instructions.
    #[allow(clippy::needless_range_loop)]
    for i in 0..m {
        let ((g0, s0, s1, margin), g1i) = (ends(i), g1[i]);
        let side = guards.direction(i).falling_side().unwrap_or(f64::NAN);
        let armed = armed_bits & (1 << i) != 0;
        // An armed guard is looked at on its triggering side; a disarmed one on the other, with
        // the clearance it must pass before it arms. (Negation is exact: `look * x` is the
        // value of the guard turned falling.)
        let look = if armed { side } else { -side };
        let lm = margin + if armed { 0.0 } else { threshold };
        let (a0, a1) = (look * g0, look * g1i);
        // An armed guard that goes from its pre-crossing side to its triggering side (for an
        // armed guard `look` is `side`).
        let crosses = armed & (a0 > 0.0) & (a1 <= 0.0);
        let clear = !crosses & Cubic::hermite_clear_falling(a0, a1, look * s0, look * s1, lm);
        busy |= u32::from(!clear) << i;
    }
    let mut bits = busy;
    let next = |bits: &mut u32| {
        (*bits != 0).then(|| {
            let i = bits.trailing_zeros() as usize;
            *bits &= *bits - 1;
            i
        })
    };
    while let Some(i) = next(&mut bits) {
        if !g1[i].is_finite() {
            return Settled::Done(Scan::NonFinite { t: span.t_new });
        }
        let (g0, s0, s1, margin) = ends(i);
        let dir = guards.direction(i);
        let armed = arming.is_armed(i);
        let (look, look_margin) = if armed {
            (dir, margin)
        } else {
            (dir.opposite(), margin + arming.threshold())
        };
        let crosses = armed && dir.crosses(g0, g1[i]);
        // (A guard firing one way is here because it failed this test in the pass above.)
        if dir == Direction::Either
            && !crosses
            && Cubic::hermite_clear(g0, g1[i], s0, s1, look, look_margin)
        {
            continue;
        }
        if !margin.is_finite() {
            // A rate that is not finite (a central difference through a bad state) bounds
            // nothing: the scan samples the step. (A NaN margin never passes the hull test.)
            return Settled::Scan;
        }
        let p = Cubic::hermite(g0, g1[i], s0, s1);
        if crosses {
            // One crossing when the cubic does not turn inside the step (every turn of a
            // crossing cubic is flagged here: a maximum lies above the start, a minimum comes
            // with a maximum): conservative, since only some turns hide two more crossings.
            if !p.monotone() && p.suspects(Direction::Either, margin) != [None, None] {
                return Settled::Scan;
            }
            crossing |= 1 << i;
        } else if !Cubic::hermite_turns_away(s0, s1, look)
            && !p.monotone()
            && p.suspects(look, look_margin)[0].is_some()
        {
            // A dip of an armed guard to its triggering side, or a disarmed one coming out of
            // it (it may arm and cross back within the step): the full scan samples it.
            return Settled::Scan;
        }
    }
    if crossing != 0 {
        return Settled::Crossings(crossing);
    }
    // Only the disarmed guards can arm (usually none or one).
    let mut disarmed = !armed_bits & u32::MAX.checked_shr(32 - m as u32).unwrap_or(0);
    while let Some(i) = next(&mut disarmed) {
        if guards.direction(i).cleared(g1[i], threshold) {
            arming.set(i, true);
        }
    }
    // Only the guards in use (a full copy moves 2 x 32 values).
    track.values[..m].copy_from_slice(&g1[..m]);
    track.rates[..m].copy_from_slice(&r1[..m]);
    Settled::Done(Scan::Quiet)
}

/// The earliest crossing of the guards in `crossing` (from [`settle_without_dense`]) on the
/// step's dense output: each refined by [`locate`] over the whole step from the root of its
/// cubic, the earliest root winning (roots within `tol_t` of each other: the lowest index), as
/// in the scan. `track` holds the values and rates at the step start.
pub(crate) fn refine_crossings<S: OdeState, G: Guards<S> + ?Sized>(
    stepper: &impl DenseOutput<S>,
    guards: &G,
    span: StepSpan,
    track: &GuardTrack<'_>,
    crossing: u32,
    tol_t: f64,
) -> Scan {
    let Some((g1, r1)) = stepper.guards_new() else {
        return Scan::Quiet;
    };
    let mut best: Option<(usize, f64, f64)> = None;
    let mut bits = crossing;
    while bits != 0 {
        let i = bits.trailing_zeros() as usize;
        bits &= bits - 1;
        let (g0, s0, s1) = (track.values[i], span.h * track.rates[i], span.h * r1[i]);
        let guess = Cubic::hermite(g0, g1[i], s0, s1).root_in(0.0, 1.0);
        let eval = |th: f64| guards.value(i, span.time(th), &stepper.state_at(th));
        let theta = locate(eval, 0.0, 1.0, g0, g1[i], guess, span.h, tol_t);
        let t = span.time(theta);
        if best.is_none_or(|(_, _, tb)| t < tb - tol_t) {
            best = Some((i, theta, t));
        }
    }
    match best {
        Some((guard, theta, _)) => Scan::Event { guard, theta },
        None => Scan::Quiet,
    }
}

//! Whether the reproduced gaits need the ground to pull: a check the paper does not make (its
//! model pins the stance tip whatever the force), judged from the smallest stance normal force
//! over each cycle's step ([`min_normal_force`], the derived momentum balance).

use super::verdict::{Agreement, Verdict};
use walker_sim::analysis::min_normal_force;
use walker_sim::hybrid::Options;
use walker_sim::model::{State, Walker};
use walker_sim::sweep::{self, CurveResult};

/// The claim every feasibility verdict checks.
pub(crate) const CLAIM: &str =
    "the gait needs no pull from the ground (added check: the paper pins the stance tip)";

/// The verdict on one cycle through its post-impact state `section`.
pub(crate) fn cycle_verdict(figure: &str, w: &dyn Walker, section: &State) -> Verdict {
    match min_normal_force(w, section, 1, &Options::default()) {
        Some(f) => Verdict::new(
            figure,
            CLAIM,
            format!(
                "smallest normal force of `{}` over the step {:.4} N at t = {:.5} s{}",
                f.contact,
                f.value,
                f.t,
                if f.value < 0.0 {
                    ": the stance tip would lift off"
                } else {
                    ""
                }
            ),
            Agreement::of(f.value > 0.0),
        ),
        None => Verdict::new(
            figure,
            CLAIM,
            "no normal force: the cycle's step does not end in a heel strike".into(),
            Agreement::No,
        ),
    }
}

/// The verdict on every cycle a sweep found: how many keep a pushing ground.
pub(crate) fn sweep_verdict(figure: &str, w: &dyn Walker, curves: &[CurveResult]) -> Verdict {
    let (mut found, mut pushing) = (0, 0);
    let mut lowest: Option<(f64, String)> = None;
    for c in curves {
        for p in &c.points {
            let Some(x) = p.section().and_then(|s| State::from_slice(&s)) else {
                continue;
            };
            let Ok(wp) = sweep::curve_params(w, &c.curve, p.value) else {
                continue;
            };
            found += 1;
            let Some(f) = min_normal_force(&*wp, &x, 1, &Options::default()) else {
                continue;
            };
            if f.value > 0.0 {
                pushing += 1;
            }
            if lowest.as_ref().is_none_or(|(v, _)| f.value < *v) {
                let at = format!("{} {}={}", c.curve.label, c.curve.param, p.value);
                lowest = Some((f.value, at));
            }
        }
    }
    let lowest = lowest.map_or(String::new(), |(v, at)| {
        format!("; smallest normal force {v:.4} N ({at})")
    });
    Verdict::new(
        figure,
        CLAIM,
        format!("{pushing} of {found} cycles keep a pushing ground{lowest}"),
        if found > 0 && pushing == found {
            Agreement::Yes
        } else if pushing > 0 {
            Agreement::Partly
        } else {
            Agreement::No
        },
    )
}

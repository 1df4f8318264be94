//! Starts and settings of the telescopic crossed-frames walker shared by its tests and the
//! reproduction document's check (the same starts bench/study/crossed_frames_telescopic.py uses).

use walker_generated::crossed_frames_telescopic as tel;
use walker_sim::analysis::{self, CycleOptions, CycleResult};
use walker_sim::model::{State, Walker};

/// The model at slope `phi` [rad], stiffness `k` [N/m] and spoke damping `c` [N s/m].
pub fn walker(phi: f64, k: f64, c: f64) -> tel::Params {
    let mut w = tel::Params::default();
    for (n, v) in [("phi", phi), ("k", k), ("c", c)] {
        w.set(n, v).expect("a valid parameter");
    }
    w
}

/// The rigid walker's (models/crossed_frames.toml) period-1 gait at slope `phi` [rad].
pub fn rigid_cycle(phi: f64) -> CycleResult {
    let mut rigid = walker_generated::crossed_frames::Params::default();
    rigid.set("phi", phi).unwrap();
    let g = crate::state(rigid.guess().unwrap());
    analysis::find_cycle(&rigid, &g, &CycleOptions::default()).expect("the rigid gait")
}

/// The rigid walker's gait at `w`'s slope put on the telescopic section: the front spoke
/// compressed by its static load, turning about its tip; the rear spoke's tip on the ground at
/// rest length.
pub fn start_from_rigid(w: &tel::Params) -> State {
    let c = rigid_cycle(w.phi);
    let (t1, w1, w2) = (c.section[0], c.section[2], c.section[3]);
    let s = w.l - (2.0 * w.m * w.g * t1.cos() * w.phi.cos() - 2.0 * w.m * w.l * w1 * w1) / w.k;
    let (x, z) = (s * t1.sin(), s * t1.cos());
    let t2 = (z / w.l).acos() - std::f64::consts::FRAC_PI_2;
    crate::state(&[
        x,
        z,
        t1,
        t2,
        0.0,
        s * w1 * t1.cos(),
        -s * w1 * t1.sin(),
        w1,
        w2,
        0.0,
    ])
}

/// The period-1 gait at `phi`, `k` with critically damped spokes (the hub, 2 m, bouncing on one
/// spoke: c = 2 sqrt(2 m k)), found from the rigid gait's start.
pub fn damped_cycle(phi: f64, k: f64) -> CycleResult {
    let m = tel::Params::default().m;
    let w = walker(phi, k, 2.0 * (2.0 * m * k).sqrt());
    analysis::find_cycle(&w, &start_from_rigid(&w), &CycleOptions::default())
        .unwrap_or_else(|e| panic!("k = {k}: {e}"))
}

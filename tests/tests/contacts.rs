//! Every contact's Jacobian J = d(x, z)/dq and J' q' as the generator emits them
//! (`contact_jacobians`, `contact_bias`), against central differences of the generated contact
//! positions on random states of every model: J by differencing along each coordinate, J' q' by
//! differencing J q' along q' (q moving with its velocity, q' held). Also the velocity J q'
//! against the positions differenced along the same motion.

use walker_tests::Rng;

/// Step of the central differences [rad or m]: truncation ~ h^2, rounding ~ 1e-16 / h.
const H: f64 = 1e-5;
/// Agreement asked, relative to max(1, |value|).
const TOL: f64 = 1e-7;

macro_rules! check_model {
    ($module:ident, $span:expr) => {{
        use walker_generated::$module as m;
        let p = m::Params::default();
        let n = m::DOF;
        let mut rng = Rng::new(0x5eed ^ n as u64);
        let close = |a: f64, b: f64, what: &str| {
            assert!(
                (a - b).abs() <= TOL * a.abs().max(b.abs()).max(1.0),
                "{}: {what}: emitted {a}, differences {b}",
                stringify!($module)
            );
        };
        for _ in 0..20 {
            let mut x: m::State = [0.0; 2 * m::DOF];
            for v in x.iter_mut() {
                *v = rng.range(-$span, $span);
            }
            let j = m::contact_jacobians(&p, &x);
            let bias = m::contact_bias(&p, &x);
            for k in 0..n {
                let (mut hi, mut lo) = (x, x);
                hi[k] += H;
                lo[k] -= H;
                let (ph, pl) = (m::contact_positions(&p, &hi), m::contact_positions(&p, &lo));
                for c in 0..m::CONTACTS.len() {
                    for axis in 0..2 {
                        let fd = (ph[c][axis] - pl[c][axis]) / (2.0 * H);
                        close(
                            j[c][axis][k],
                            fd,
                            &format!("J of {} row {axis} col {k}", m::CONTACTS[c]),
                        );
                    }
                }
            }
            // Along the motion q(t) = q + t q': d/dt (J q') = J' q' (q' held), and
            // d/dt position = J q'.
            let moved = |t: f64| {
                let mut y = x;
                for k in 0..n {
                    y[k] += t * x[n + k];
                }
                y
            };
            let jv = |y: &m::State| {
                let jy = m::contact_jacobians(&p, y);
                jy.map(|c| c.map(|row| (0..n).map(|k| row[k] * x[n + k]).sum::<f64>()))
            };
            let (fwd, back) = (moved(H), moved(-H));
            let (jf, jb, here) = (jv(&fwd), jv(&back), jv(&x));
            let (pf, pb) = (
                m::contact_positions(&p, &fwd),
                m::contact_positions(&p, &back),
            );
            for c in 0..m::CONTACTS.len() {
                for axis in 0..2 {
                    let name = m::CONTACTS[c];
                    close(
                        bias[c][axis],
                        (jf[c][axis] - jb[c][axis]) / (2.0 * H),
                        &format!("J' q' of {name} row {axis}"),
                    );
                    close(
                        here[c][axis],
                        (pf[c][axis] - pb[c][axis]) / (2.0 * H),
                        &format!("J q' of {name} row {axis}"),
                    );
                }
            }
        }
    }};
}

#[test]
fn contact_jacobians_and_bias_agree_with_differences_of_the_positions() {
    check_model!(crossed_frames, 2.0);
    check_model!(compass_gait, 2.0);
    check_model!(rimless_wheel, 2.0);
    check_model!(simplest_walker, 2.0);
    check_model!(kneed_walker, 2.0);
    check_model!(spring_mass_walker, 1.0);
    check_model!(crossed_frames_telescopic, 1.0);
    check_model!(crossed_frames_telescopic_running, 1.0);
}

/// `ORIGIN_CONTACT` (what lets a step skip computing every contact point to find its stance
/// contact) against the generated positions on random states: the contact it names is exactly
/// at the origin at each, and every earlier contact is away from it at some state, so the
/// search a step would otherwise make (the first contact at the origin) finds the same one.
macro_rules! check_origin {
    ($module:ident, $want:expr) => {{
        use walker_generated::$module as m;
        let p = m::Params::default();
        assert_eq!(m::ORIGIN_CONTACT, $want, "{}", stringify!($module));
        // What a step reads: the constant through the `Walker` trait.
        let w: &dyn walker_sim::model::Walker = &p;
        assert_eq!(
            w.origin_contact(),
            m::ORIGIN_CONTACT,
            "{}",
            stringify!($module)
        );
        let mut rng = Rng::new(0x0e1 ^ m::DOF as u64);
        let mut moved = [false; m::CONTACTS.len()];
        for _ in 0..50 {
            let mut x: m::State = [0.0; 2 * m::DOF];
            for v in x.iter_mut() {
                *v = rng.range(-2.0, 2.0);
            }
            let c = m::contact_positions(&p, &x);
            if let Some(k) = m::ORIGIN_CONTACT {
                assert_eq!(c[k], [0.0, 0.0], "{}: {x:?}", stringify!($module));
            }
            for (moved, c) in moved.iter_mut().zip(&c) {
                *moved |= c[0].abs() >= 1e-12 || c[1].abs() >= 1e-12;
            }
        }
        let first_fixed = moved.iter().position(|m| !m);
        assert_eq!(first_fixed, m::ORIGIN_CONTACT, "{}", stringify!($module));
    }};
}

#[test]
fn the_origin_contact_is_the_first_contact_at_the_origin_at_every_state() {
    check_origin!(crossed_frames, Some(0));
    check_origin!(compass_gait, Some(0));
    check_origin!(rimless_wheel, Some(0));
    check_origin!(simplest_walker, Some(0));
    check_origin!(kneed_walker, Some(0));
    check_origin!(crossed_frames_telescopic, None);
    check_origin!(spring_mass_walker, None);
    check_origin!(crossed_frames_flight, None);
    check_origin!(crossed_frames_telescopic_running, None);
}

/// `RELABEL_PARTNERS` (what lets a heel strike skip its numeric relabel check) against the
/// generated positions and impact on random states: where the derivation claims a pairing, each
/// contact after the impact is at its partner's point before it, moved to the striking contact,
/// to rounding; the trait reports the same claim. The models whose relabel holds only on a
/// phase's manifold (a locked knee, a spoke at rest length) or whose phase is not a multiple of
/// pi/2 claim none, and keep the run-time check.
macro_rules! check_relabel {
    ($module:ident, $want:expr) => {{
        use walker_generated::$module as m;
        let p = m::Params::default();
        let want: Option<&[usize]> = $want;
        assert_eq!(
            m::RELABEL_PARTNERS.as_ref().map(|k| &k[..]),
            want,
            "{}",
            stringify!($module)
        );
        let w: &dyn walker_sim::model::Walker = &p;
        assert_eq!(
            w.relabel_is_exact(),
            want.is_some(),
            "{}",
            stringify!($module)
        );
        if let Some(k) = m::RELABEL_PARTNERS {
            let mut rng = Rng::new(0x4e1 ^ m::DOF as u64);
            for _ in 0..50 {
                let mut x: m::State = [0.0; 2 * m::DOF];
                for v in x.iter_mut() {
                    *v = rng.range(-2.0, 2.0);
                }
                let (before, after) = (
                    m::contact_positions(&p, &x),
                    m::contact_positions(&p, &m::impact(&p, &x)),
                );
                let o = before[m::STRIKE];
                for (j, a) in after.iter().enumerate() {
                    let b = before[k[j]];
                    for (a, b) in a.iter().zip([b[0] - o[0], b[1] - o[1]]) {
                        assert!(
                            (a - b).abs() <= 1e-13 * b.abs().max(1.0),
                            "{}: contact {j} at {a}, contact {} before at {b}: {x:?}",
                            stringify!($module),
                            k[j]
                        );
                    }
                }
            }
        }
    }};
}

#[test]
fn a_relabel_the_derivation_proves_moves_every_contact_onto_its_partner() {
    check_relabel!(crossed_frames, Some(&[4, 5, 6, 7, 3, 0, 1, 2]));
    check_relabel!(compass_gait, Some(&[1, 0]));
    check_relabel!(simplest_walker, Some(&[1, 0]));
    check_relabel!(spring_mass_walker, Some(&[0, 1]));
    check_relabel!(rimless_wheel, None);
    check_relabel!(kneed_walker, None);
    check_relabel!(crossed_frames_telescopic, None);
    check_relabel!(crossed_frames_flight, None);
    check_relabel!(crossed_frames_telescopic_running, None);
}
